//! The plane family: [`QUERIES`] rays against planes (and their
//! half-spaces), in eight kinds taken in turn (query `i` is of kind
//! `KINDS[i % 8]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `general` | any direction, the plane 2⁻¹⁰ … 2²¹ away | half |
//! | `aimed` | at a point of the plane | hit |
//! | `parallel` | an axis-aligned plane and a direction exactly parallel to it, the origin above, below or on it | miss; spans: the whole line or nothing |
//! | `grazing` | parallel to within 2⁻²⁴ … 2⁻⁸ rad | a far hit, or none beyond `MAX_PLANE_DISTANCE` |
//! | `one_sided` | as `general`, back faces culled | a quarter |
//! | `on_plane` | origin on the plane (rounded), any direction | t ≈ 0, either side |
//! | `range` | aimed, with a range that ends before the crossing, brackets it, or takes the whole line pointing away | mixed |
//! | `skewed` | a normal with components 2⁻²⁰ of the largest, the plane 2²⁰ … 2³⁰ away | half |
//!
//! Normals are given unnormalised (scaled by 2⁻⁸ … 2⁸), as raw
//! coefficients (a, b, c, d) with d = −N·P for a point P of the plane.

use crate::rng::ray_or_axis;
use crate::rng::Rng;
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::math::Fast;
use rayhit::{Interval, Plane, Ray, Solid, Spans, Surface};

/// The number of plane queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "general",
    "aimed",
    "parallel",
    "grazing",
    "one_sided",
    "on_plane",
    "range",
    "skewed",
];

/// The family's seed (the bytes of "plane").
const SEED: u64 = 0x70_6c61_6e65;

/// One plane query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlaneQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The plane (two-sided unless the kind is `one_sided`).
    pub plane: Plane,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The plane family: its corpus and its variants.
pub const FAMILY: Family<PlaneQuery> = Family {
    name: "plane",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public plane query, under its report name.
pub const VARIANTS: [Variant<PlaneQuery>; 5] = [
    Variant {
        name: "naive",
        run: naive,
    },
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "fast_math",
        run: fast_math,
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

fn naive(q: &PlaneQuery) -> Answer {
    Answer::Closest(q.plane.closest_hit_naive(&q.ray, q.range))
}

fn robust(q: &PlaneQuery) -> Answer {
    Answer::Closest(q.plane.closest_hit(&q.ray, q.range))
}

fn fast_math(q: &PlaneQuery) -> Answer {
    Answer::Closest(q.plane.closest_hit_with::<Fast>(&q.ray, q.range))
}

fn any_hit(q: &PlaneQuery) -> Answer {
    Answer::Any(q.plane.any_hit(&q.ray, q.range))
}

fn spans(q: &PlaneQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.plane.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> PlaneQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let (plane, origin, direction, range) = match kind {
        "general" => {
            let s = Scene::draw(&mut rng);
            (s.plane, s.origin, rng.direction(), Interval::POSITIVE)
        }
        "aimed" => {
            let s = Scene::draw(&mut rng);
            let target = s.point_on(&mut rng);
            (s.plane, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "parallel" => {
            // The plane x_j = h, written ±2^k·x_j ∓ 2^k·h = 0 (exact), and a
            // direction whose j-th component is exactly zero.
            let j = rng.below(3) as usize;
            let scale = rng.pow2(-8, 9);
            let sign = if rng.chance(1, 2) { 1.0 } else { -1.0 };
            let h = rng.signed() * rng.pow2(-4, 13);
            let mut n = [0.0; 3];
            n[j] = sign * scale;
            let plane = plane_or_ground(n[0], n[1], n[2], -(n[j] * h));
            let mut origin = rng.cube() * rng.pow2(-4, 13);
            // A quarter of the origins lie exactly on the plane.
            if rng.chance(1, 4) {
                origin[j] = h;
            }
            let mut direction = rng.direction();
            direction[j] = 0.0;
            if direction == Vec3::ZERO {
                direction[(j + 1) % 3] = 1.0;
            }
            (plane, origin, direction, Interval::POSITIVE)
        }
        "grazing" => {
            let n = rng.direction();
            let s = Scene::with_normal(&mut rng, n);
            let along = rng.perpendicular(n);
            let tilt = rng.signed() * rng.pow2(-24, -7);
            let unit_n = s.plane.normal();
            (s.plane, s.origin, along + unit_n * tilt, Interval::POSITIVE)
        }
        "one_sided" => {
            let s = Scene::draw(&mut rng);
            (
                s.plane.one_sided(),
                s.origin,
                rng.direction(),
                Interval::POSITIVE,
            )
        }
        "on_plane" => {
            let s = Scene::draw(&mut rng);
            let origin = s.point_on(&mut rng);
            (s.plane, origin, rng.direction(), Interval::POSITIVE)
        }
        "range" => {
            let s = Scene::draw(&mut rng);
            let target = s.point_on(&mut rng);
            let d = target - s.origin;
            // |d|∞ ≤ t ≤ √3·|d|∞ for the crossing at the target.
            let t = rayhit::math::max_abs(d);
            match rng.below(3) {
                0 => (s.plane, s.origin, d, Interval::new(0.0, 0.5 * t)),
                1 => (s.plane, s.origin, d, Interval::new(0.5 * t, 2.0 * t)),
                _ => (s.plane, s.origin, -d, Interval::ALL),
            }
        }
        _ => {
            // "skewed"
            let mut n = rng.direction();
            let j = rng.below(3) as usize;
            n[j] = rng.signed() * rng.pow2(-20, -19) * rayhit::math::max_abs(n);
            let mut s = Scene::with_normal(&mut rng, n);
            let distance = rng.log_uniform(20, 30);
            let p = s.origin + rng.unit_vector() * distance;
            let n = s.normal;
            s.plane = plane_or_ground(n.x, n.y, n.z, -n.dot(p));
            (s.plane, s.origin, rng.direction(), Interval::POSITIVE)
        }
    };
    PlaneQuery {
        kind,
        plane,
        ray: ray_or_axis(origin, direction),
        range,
    }
}

/// A plane with the given normal direction (rescaled by 2⁻⁸ … 2⁸), passing
/// 2⁻¹⁰ … 2²¹ from an origin that lies up to 2¹² from the coordinate origin.
struct Scene {
    plane: Plane,
    /// The raw normal (a, b, c) the plane was built from.
    normal: Vec3,
    origin: Vec3,
}

impl Scene {
    /// A plane of random orientation.
    fn draw(rng: &mut Rng) -> Scene {
        let direction = rng.direction();
        Scene::with_normal(rng, direction)
    }

    fn with_normal(rng: &mut Rng, direction: Vec3) -> Scene {
        let n = direction * rng.pow2(-8, 9);
        let origin = rng.cube() * rng.pow2(-4, 13);
        let p = origin + rng.unit_vector() * rng.log_uniform(-10, 21);
        Scene {
            plane: plane_or_ground(n.x, n.y, n.z, -n.dot(p)),
            normal: n,
            origin,
        }
    }

    /// A point of the plane (to within rounding) near the foot of the
    /// origin: the foot, moved along the plane by up to the origin's
    /// distance.
    fn point_on(&self, rng: &mut Rng) -> Vec3 {
        let n = self.plane.normal();
        let height = n.dot(self.origin) + self.plane.offset();
        let foot = self.origin - n * height;
        foot + rng.perpendicular(n) * (height * rng.signed())
    }
}

/// `Plane::new`, or the ground y = 0 if the draw was invalid (it never is;
/// the corpus test checks that no query is the fallback).
fn plane_or_ground(a: f32, b: f32, c: f32, d: f32) -> Plane {
    Plane::new(a, b, c, d)
        .or_else(|_| Plane::new(0.0, 1.0, 0.0, 0.0))
        .unwrap_or_else(|_| unreachable!("y = 0 is a valid plane"))
}
