//! The box family: [`QUERIES`] rays against axis-aligned boxes, in eight
//! kinds taken in turn (query `i` is of kind `KINDS[i % 8]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point up to 1.5 half-sizes off the centre, D/r = 1 … 2²¹ | mostly hit |
//! | `inside` | origin inside, any direction | the exit |
//! | `face` | origin exactly on a face plane (inside its rectangle or not), any direction | mixed |
//! | `parallel` | a direction component exactly ±0, the origin inside, outside or on that slab's planes | mixed |
//! | `edge` | at the f32 midpoint of an edge, or at a corner | hit (a tie between faces) |
//! | `grazing` | along a face, 2⁻²⁴ … 2⁻⁸ of the size inside or outside it | half |
//! | `range` | aimed, with a range that ends before the box, starts inside it, or takes the whole line pointing away | mixed |
//! | `flat` | a box of zero thickness on one axis (a rectangle) | mixed |
//!
//! Half-sizes are drawn 2⁻⁸ … 2⁹ per axis (up to 2⁶ : 1 aspect), centres up
//! to 2¹² from the coordinate origin, and distances log-uniformly, so every
//! decade of D/r from 1 to 10⁶ is present.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::{Aabb, Interval, Ray, Solid, Spans, Surface};

/// The number of box queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "aimed", "inside", "face", "parallel", "edge", "grazing", "range", "flat",
];

/// The family's seed (the bytes of "box").
const SEED: u64 = 0x62_6f78;

/// One box query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The box.
    pub aabb: Aabb,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The box family: its corpus and its variants.
pub const FAMILY: Family<BoxQuery> = Family {
    name: "box",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public box query, under its report name.
pub const VARIANTS: [Variant<BoxQuery>; 4] = [
    Variant {
        name: "naive",
        run: naive,
    },
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
    Variant {
        name: "spans",
        run: spans,
    },
];

fn naive(q: &BoxQuery) -> Answer {
    Answer::Closest(q.aabb.closest_hit_naive(&q.ray, q.range))
}

fn robust(q: &BoxQuery) -> Answer {
    Answer::Closest(q.aabb.closest_hit(&q.ray, q.range))
}

fn any_hit(q: &BoxQuery) -> Answer {
    Answer::Any(q.aabb.any_hit(&q.ray, q.range))
}

fn spans(q: &BoxQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.aabb.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> BoxQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let (aabb, origin, direction, range) = match kind {
        "aimed" => {
            let s = Scene::draw(&mut rng);
            let target = s.point_near(&mut rng, 1.5);
            (s.aabb, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "inside" => {
            // Within 2⁸ sizes of the coordinate origin, so that the origin's
            // rounding cannot put it on a face.
            let half = Vec3::new(
                rng.log_uniform(-8, 3),
                rng.log_uniform(-8, 3),
                rng.log_uniform(-8, 3),
            );
            let centre = rng.cube() * (rayhit::math::max_abs(half) * rng.pow2(0, 9));
            let s = Scene {
                aabb: aabb_or_unit(centre, half),
                centre,
                half,
                origin: centre,
            };
            let origin = s.point_near(&mut rng, 0.99);
            (s.aabb, origin, rng.direction(), Interval::POSITIVE)
        }
        "face" => {
            let s = Scene::draw(&mut rng);
            let mut origin = s.point_near(&mut rng, 1.25);
            let j = rng.below(3) as usize;
            origin[j] = if rng.chance(1, 2) {
                s.min()[j]
            } else {
                s.max()[j]
            };
            (s.aabb, origin, rng.direction(), Interval::POSITIVE)
        }
        "parallel" => {
            let s = Scene::draw(&mut rng);
            let j = rng.below(3) as usize;
            let mut direction = s.point_near(&mut rng, 1.5) - s.origin;
            direction[j] = if rng.chance(1, 2) { 0.0 } else { -0.0 };
            let mut origin = s.origin;
            // Inside the slab, outside it, or exactly on one of its planes.
            origin[j] = match rng.below(4) {
                0 => s.min()[j],
                1 => s.max()[j],
                2 => s.centre[j] + rng.signed() * s.half[j],
                _ => s.centre[j] + (1.0 + rng.unit()) * s.half[j],
            };
            if direction == Vec3::ZERO {
                direction[(j + 1) % 3] = 1.0;
            }
            (s.aabb, origin, direction, Interval::POSITIVE)
        }
        "edge" => {
            let s = Scene::draw(&mut rng);
            let (lo, hi) = (s.min(), s.max());
            let pick = |rng: &mut Rng, k: usize| if rng.chance(1, 2) { lo[k] } else { hi[k] };
            let mut target = Vec3::new(pick(&mut rng, 0), pick(&mut rng, 1), pick(&mut rng, 2));
            // Half the targets are corners; the rest move along one axis to
            // the f32 midpoint of that edge.
            if rng.chance(1, 2) {
                let k = rng.below(3) as usize;
                target[k] = 0.5 * (lo[k] + hi[k]);
            }
            (s.aabb, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "grazing" => {
            // Along a face: a direction in the face's plane, from an origin
            // just inside or outside that plane.
            let s = Scene::draw(&mut rng);
            let j = rng.below(3) as usize;
            let mut origin = s.origin;
            let offset = rng.signed() * rng.pow2(-24, -7) * s.half[j];
            origin[j] = s.max()[j] + offset;
            let mut direction = s.centre - s.origin;
            direction[j] = 0.0;
            if direction == Vec3::ZERO {
                direction[(j + 1) % 3] = 1.0;
            }
            (s.aabb, origin, direction, Interval::POSITIVE)
        }
        "range" => {
            let s = Scene::draw(&mut rng);
            let target = s.point_near(&mut rng, 0.9);
            let to = target - s.origin;
            let d = rayhit::math::max_abs(to);
            match rng.below(3) {
                0 => (s.aabb, s.origin, to, Interval::new(0.0, 0.25 * d)),
                1 => (s.aabb, target, to, Interval::new(0.0, f32::INFINITY)),
                _ => (s.aabb, s.origin, -to, Interval::ALL),
            }
        }
        _ => {
            // "flat"
            let mut s = Scene::draw(&mut rng);
            let j = rng.below(3) as usize;
            s.half[j] = 0.0;
            s.aabb = aabb_or_unit(s.centre, s.half);
            let target = s.point_near(&mut rng, 1.5);
            (s.aabb, s.origin, target - s.origin, Interval::POSITIVE)
        }
    };
    BoxQuery {
        kind,
        aabb,
        ray: ray_or_axis(origin, direction),
        range,
    }
}

/// A box of random shape at D/r = 1 … 2²¹ from an origin near the
/// coordinate origin (r its largest half-size).
struct Scene {
    aabb: Aabb,
    centre: Vec3,
    half: Vec3,
    origin: Vec3,
}

impl Scene {
    fn draw(rng: &mut Rng) -> Scene {
        let size = rng.log_uniform(-8, 3);
        let half = Vec3::new(
            size * rng.log_uniform(0, 6),
            size * rng.log_uniform(0, 6),
            size * rng.log_uniform(0, 6),
        );
        let r = rayhit::math::max_abs(half);
        let origin = rng.cube() * rng.pow2(-4, 13);
        let centre = origin + rng.unit_vector() * (r * rng.log_uniform(0, 21));
        Scene {
            aabb: aabb_or_unit(centre, half),
            centre,
            half,
            origin,
        }
    }

    fn min(&self) -> Vec3 {
        self.aabb.min()
    }

    fn max(&self) -> Vec3 {
        self.aabb.max()
    }

    /// A point of the box scaled by `spread` about its centre (inside for
    /// `spread` < 1, to within rounding).
    fn point_near(&self, rng: &mut Rng, spread: f32) -> Vec3 {
        self.centre + rng.cube() * self.half * spread
    }
}

/// `Aabb::new(c − h, c + h)`, or the unit cube if the draw was invalid (it
/// never is; the corpus test checks that no query is the fallback).
fn aabb_or_unit(centre: Vec3, half: Vec3) -> Aabb {
    Aabb::new(centre - half, centre + half)
        .or_else(|_| Aabb::new(Vec3::splat(-1.0), Vec3::ONE))
        .unwrap_or_else(|_| unreachable!("the unit cube is valid"))
}
