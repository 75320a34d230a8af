//! The k-DOP family: [`QUERIES`] rays against 14-DOPs (the box axes and the
//! four cube diagonals, [`AXES`], shared by every query as a scene's k-DOPs
//! share theirs), in eight kinds taken in turn (query `i` is of kind
//! `KINDS[i % 8]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at the midpoint of two enclosed points, D/r = 2 … 2²¹ | hit (conservative) |
//! | `inside` | origin at the midpoint of two enclosed points, any direction | hit |
//! | `vertex` | at one of the enclosed points (on the hull, often a corner) | hit |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//! | `parallel` | a direction with a box-axis component exactly ±0, the origin at the target's level on that axis or far outside its slab | half |
//! | `beside` | through a point 3 … 6 half-sizes from the centre, perpendicular to its offset | miss |
//! | `range` | aimed, with a range that ends before the k-DOP, starts inside it, or takes the whole line pointing away | mixed |
//! | `flat` | points in a plane z = c (a slab of zero thickness, widened by its rounding), aimed | hit |
//!
//! Each 14-DOP is [`KdopAxes::enclose`] of six points drawn in a box of
//! half-sizes 2⁻⁸ … 2⁹ (up to 4 : 1 aspect) centred up to 2¹² from the
//! coordinate origin; r is its largest half-size.
//!
//! The variants are those of the report: `robust` computes the per-ray
//! values ([`KdopRay::new`]) and the interval, `shared` the interval alone
//! from per-ray values computed when the query was built (the cost of each
//! further k-DOP a ray meets), and `any_hit` is [`Kdop::may_hit`].

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant};
use rayhit::glam::Vec3;
use rayhit::{Interval, Kdop, KdopAxes, KdopRay, Ray};

/// The number of k-DOP queries.
pub const QUERIES: u32 = 1024;

/// The number of slab directions (a 14-DOP has 2·7 faces).
pub const K: usize = 7;

/// The 14-DOP's directions: the box axes and the four cube diagonals (the
/// report's, `rayhit_reference::kdop::AXES`).
pub const AXES: [Vec3; K] = [
    Vec3::X,
    Vec3::Y,
    Vec3::Z,
    Vec3::new(1.0, 1.0, 1.0),
    Vec3::new(1.0, -1.0, 1.0),
    Vec3::new(1.0, 1.0, -1.0),
    Vec3::new(-1.0, 1.0, 1.0),
];

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "aimed", "inside", "vertex", "general", "parallel", "beside", "range", "flat",
];

/// How many points each k-DOP encloses.
const POINTS: usize = 6;

/// The family's seed (the bytes of "kdop").
const SEED: u64 = 0x6b64_6f70;

/// One k-DOP query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdopQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The shared directions, [`AXES`].
    pub axes: KdopAxes<K>,
    /// The k-DOP.
    pub kdop: Kdop<K>,
    /// The ray.
    pub ray: Ray,
    /// The ray's per-ray values on `axes`, for `shared`.
    pub per_ray: KdopRay<K>,
    /// The t interval.
    pub range: Interval,
}

/// The k-DOP family: its corpus and its variants.
pub const FAMILY: Family<KdopQuery> = Family {
    name: "kdop",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public k-DOP query, under its report name.
pub const VARIANTS: [Variant<KdopQuery>; 3] = [
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "shared",
        run: shared,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
];

fn robust(q: &KdopQuery) -> Answer {
    let per_ray = KdopRay::new(&q.axes, &q.ray);
    Answer::Interval(q.kdop.interval(&per_ray, q.range))
}

fn shared(q: &KdopQuery) -> Answer {
    Answer::Interval(q.kdop.interval(&q.per_ray, q.range))
}

fn any_hit(q: &KdopQuery) -> Answer {
    let per_ray = KdopRay::new(&q.axes, &q.ray);
    Answer::Any(q.kdop.may_hit(&per_ray, q.range))
}

/// The axes. [`AXES`] is valid (unit components), so this never falls back
/// to the box axes (the corpus test checks that).
pub fn axes() -> KdopAxes<K> {
    KdopAxes::new(AXES)
        .or_else(|_| {
            KdopAxes::new([
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
                Vec3::X,
            ])
        })
        .unwrap_or_else(|_| unreachable!("the box axes are valid"))
}

/// The points of one k-DOP and where it is.
struct Scene {
    points: [Vec3; POINTS],
    centre: Vec3,
    /// The largest half-size, r.
    size: f32,
}

impl Scene {
    fn draw(rng: &mut Rng, flat: bool) -> Scene {
        let size = rng.log_uniform(-8, 9);
        let half = Vec3::new(
            size * (0.25 + 0.75 * rng.unit()),
            size * (0.25 + 0.75 * rng.unit()),
            size,
        );
        let centre = rng.cube() * rng.pow2(0, 13);
        let mut points = [centre; POINTS];
        for p in &mut points {
            *p = centre + rng.cube() * half;
            if flat {
                p.z = centre.z;
            }
        }
        Scene {
            points,
            centre,
            size,
        }
    }

    /// The midpoint of two of the points (inside their hull).
    fn midpoint(&self, rng: &mut Rng) -> Vec3 {
        let a = self.points[rng.below(POINTS as u32) as usize];
        let b = self.points[rng.below(POINTS as u32) as usize];
        (a + b) * 0.5
    }

    /// An origin `self.size · 2^lo … 2^hi` from `target`.
    fn origin(&self, rng: &mut Rng, target: Vec3, lo: i32, hi: i32) -> Vec3 {
        target + rng.unit_vector() * (self.size * rng.log_uniform(lo, hi))
    }
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> KdopQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let s = Scene::draw(&mut rng, kind == "flat");
    let (origin, direction, range) = match kind {
        "aimed" | "flat" => {
            let target = s.midpoint(&mut rng);
            let origin = s.origin(&mut rng, target, 1, 21);
            (origin, target - origin, Interval::POSITIVE)
        }
        "inside" => (s.midpoint(&mut rng), rng.direction(), Interval::POSITIVE),
        "vertex" => {
            let target = s.points[rng.below(POINTS as u32) as usize];
            let origin = s.origin(&mut rng, target, 1, 21);
            (origin, target - origin, Interval::POSITIVE)
        }
        "general" => (
            s.origin(&mut rng, s.centre, 1, 8),
            rng.direction(),
            Interval::POSITIVE,
        ),
        "parallel" => {
            let j = rng.below(3) as usize;
            let target = s.midpoint(&mut rng);
            let mut origin = s.origin(&mut rng, target, 1, 12);
            origin[j] = target[j];
            if rng.chance(1, 2) {
                // Outside the slab of axis j by 4 … 8 half-sizes.
                origin[j] = s.centre[j] + s.size * (4.0 + 4.0 * rng.unit()) * sign(&mut rng);
            }
            let mut direction = target - origin;
            direction[j] = if rng.chance(1, 2) { 0.0 } else { -0.0 };
            if direction == Vec3::ZERO {
                direction[(j + 1) % 3] = 1.0;
            }
            (origin, direction, Interval::POSITIVE)
        }
        "beside" => {
            let out = rng.unit_vector();
            let past = s.centre + out * (s.size * (3.0 + 3.0 * rng.unit()));
            let along = rng.perpendicular(out);
            let origin = past - along * (s.size * rng.log_uniform(0, 12));
            (origin, along, Interval::POSITIVE)
        }
        _ => {
            // "range": aimed, then a range that ends well before the
            // k-DOP, one that starts at its target, or the whole line with
            // the direction reversed.
            let target = s.midpoint(&mut rng);
            let origin = s.origin(&mut rng, target, 3, 12);
            let to = target - origin;
            let d = to.length();
            match rng.below(3) {
                0 => (origin, to, Interval::new(0.0, 0.25 * d)),
                1 => (origin, to, Interval::new(d, f32::INFINITY)),
                _ => (origin, -to, Interval::ALL),
            }
        }
    };
    let axes = axes();
    let ray = ray_or_axis(origin, direction);
    KdopQuery {
        kind,
        axes,
        kdop: kdop_or_unit(&axes, &s.points),
        ray,
        per_ray: KdopRay::new(&axes, &ray),
        range,
    }
}

/// ±1, evenly.
fn sign(rng: &mut Rng) -> f32 {
    if rng.chance(1, 2) {
        1.0
    } else {
        -1.0
    }
}

/// The k-DOP enclosing `points`, or the 14-DOP of [−1, 1]³'s corners if
/// that failed (it never does; the corpus test checks that no query is the
/// fallback).
fn kdop_or_unit(axes: &KdopAxes<K>, points: &[Vec3]) -> Kdop<K> {
    match axes.enclose(points) {
        Some(Ok(kdop)) => kdop,
        _ => unit(),
    }
}

/// The fallback k-DOP: −3 ≤ Nᵢ·p ≤ 3 on every axis.
pub fn unit() -> Kdop<K> {
    Kdop::new([-3.0; K], [3.0; K]).unwrap_or_else(|_| unreachable!("a valid k-DOP"))
}
