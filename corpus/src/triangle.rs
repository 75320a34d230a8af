//! The triangle family: [`QUERIES`] rays against triangles, in eight kinds
//! taken in turn (query `i` is of kind `KINDS[i % 8]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point of barycentric weights in (−0.25, 1.25), D/r = 1 … 2²¹ | about ⅔ hit |
//! | `edge` | at the f32 point v_a + s·(v_b − v_a) of an edge | hit or miss by a rounding: the tie rule decides |
//! | `vertex` | at a vertex | as `edge` |
//! | `sliver` | a needle 2⁻¹² … 2⁻⁴ as wide as it is long, aimed near it | mixed |
//! | `grazing` | at an interior point from 2⁻²⁴ … 2⁻⁸ rad above the plane | mostly hit, far |
//! | `parallel` | a triangle in a plane z = c and a direction with z exactly ±0 | miss |
//! | `one_sided` | as `aimed`, back faces culled | a third |
//! | `range` | aimed, with a range that ends before the crossing, brackets it, or takes the whole line pointing away | mixed |
//!
//! r is the triangle's size (its longest edge); centres lie up to 2¹² from
//! the coordinate origin.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant};
use rayhit::glam::Vec3;
use rayhit::math::{unit_vector, Libm};
use rayhit::{Interval, Ray, Surface, Triangle, TriangleHit};

/// The number of triangle queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 8] = [
    "aimed",
    "edge",
    "vertex",
    "sliver",
    "grazing",
    "parallel",
    "one_sided",
    "range",
];

/// The family's seed (the bytes of "tri").
const SEED: u64 = 0x74_7269;

/// One triangle query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The triangle (two-sided unless the kind is `one_sided`).
    pub triangle: Triangle,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The triangle family: its corpus and its variants.
pub const FAMILY: Family<TriangleQuery> = Family {
    name: "triangle",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public triangle query, under its report name. `robust` is
/// `closest_hit_barycentric` (what `closest_hit` returns, plus the weights).
pub const VARIANTS: [Variant<TriangleQuery>; 3] = [
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "moller_trumbore",
        run: moller_trumbore,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
];

fn weighted(hit: Option<TriangleHit>) -> Answer {
    Answer::Barycentric(hit.map(|h| (h.hit, h.barycentrics)))
}

fn robust(q: &TriangleQuery) -> Answer {
    weighted(q.triangle.closest_hit_barycentric(&q.ray, q.range))
}

fn moller_trumbore(q: &TriangleQuery) -> Answer {
    weighted(q.triangle.closest_hit_moller_trumbore(&q.ray, q.range))
}

fn any_hit(q: &TriangleQuery) -> Answer {
    Answer::Any(q.triangle.any_hit(&q.ray, q.range))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> TriangleQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let (triangle, origin, direction, range) = match kind {
        "aimed" => {
            let s = Scene::draw(&mut rng);
            let target = s.point(&mut rng, 0.25);
            (s.triangle, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "edge" => {
            let s = Scene::draw(&mut rng);
            let a = rng.below(3) as usize;
            let (va, vb) = (s.v[a], s.v[(a + 1) % 3]);
            let target = va + (vb - va) * rng.unit();
            (s.triangle, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "vertex" => {
            let s = Scene::draw(&mut rng);
            let target = s.v[rng.below(3) as usize];
            (s.triangle, s.origin, target - s.origin, Interval::POSITIVE)
        }
        "sliver" => {
            // Centred within 2⁸ sizes of the coordinate origin, so that the
            // vertices' rounding (2⁻¹⁶ of the size) stays below the width.
            let size = rng.log_uniform(-8, 9);
            let centre = rng.cube() * (size * rng.pow2(0, 9));
            let long = rng.unit_vector() * size;
            let wide = rng.perpendicular(long) * (size * rng.pow2(-12, -3));
            let v = [centre - long, centre + long, centre + wide];
            let origin = centre + rng.unit_vector() * (size * rng.log_uniform(0, 12));
            let target = centre + long * rng.signed() + wide * (0.5 * rng.signed());
            (
                triangle_or_unit(v),
                origin,
                target - origin,
                Interval::POSITIVE,
            )
        }
        "grazing" => {
            let s = Scene::draw(&mut rng);
            let target = s.point(&mut rng, 0.0);
            let n = s.triangle.normal();
            let along = rng.perpendicular(n);
            let tilt = rng.pow2(-24, -7);
            let direction = along + n * if rng.chance(1, 2) { tilt } else { -tilt };
            let origin = target - direction * (s.size * rng.log_uniform(0, 8));
            (s.triangle, origin, direction, Interval::POSITIVE)
        }
        "parallel" => {
            let size = rng.log_uniform(-8, 9);
            let c = rng.cube() * rng.pow2(-4, 13);
            let corner = |rng: &mut Rng| c + Vec3::new(rng.signed(), rng.signed(), 0.0) * size;
            let v = [corner(&mut rng), corner(&mut rng), corner(&mut rng)];
            let mut origin = c + rng.cube() * (4.0 * size);
            // A quarter of the origins lie exactly in the triangle's plane.
            if rng.chance(1, 4) {
                origin.z = c.z;
            }
            let mut direction = rng.direction();
            direction.z = if rng.chance(1, 2) { 0.0 } else { -0.0 };
            if direction == Vec3::ZERO {
                direction.x = 1.0;
            }
            (triangle_or_unit(v), origin, direction, Interval::POSITIVE)
        }
        "one_sided" => {
            let s = Scene::draw(&mut rng);
            let target = s.point(&mut rng, 0.25);
            let t = s.triangle.one_sided();
            (t, s.origin, target - s.origin, Interval::POSITIVE)
        }
        _ => {
            // "range"
            let s = Scene::draw(&mut rng);
            let target = s.point(&mut rng, 0.0);
            let d = target - s.origin;
            let t = rayhit::math::max_abs(d);
            match rng.below(3) {
                0 => (s.triangle, s.origin, d, Interval::new(0.0, 0.5 * t)),
                1 => (s.triangle, s.origin, d, Interval::new(0.5 * t, 2.0 * t)),
                _ => (s.triangle, s.origin, -d, Interval::ALL),
            }
        }
    };
    TriangleQuery {
        kind,
        triangle,
        ray: ray_or_axis(origin, direction),
        range,
    }
}

/// A triangle of random shape (no angle far below 10°, most well shaped)
/// and size r = 2⁻⁸ … 2⁹, at D/r = 1 … 2²¹ from the origin.
struct Scene {
    triangle: Triangle,
    v: [Vec3; 3],
    size: f32,
    origin: Vec3,
}

impl Scene {
    fn draw(rng: &mut Rng) -> Scene {
        let size = rng.log_uniform(-8, 9);
        let origin = rng.cube() * rng.pow2(-4, 13);
        let centre = origin + rng.unit_vector() * (size * rng.log_uniform(0, 21));
        // Three points of a sphere of radius `size` around the centre, the
        // second and third pushed apart from the first so that the
        // triangle is not a sliver (the `sliver` kind has those).
        let a = rng.unit_vector();
        let unit = |v: Vec3, or: Vec3| unit_vector::<Libm>(v).unwrap_or(or);
        let b = unit(rng.perpendicular(a) * 1.5 - a, Vec3::Y);
        let c = unit(-(a + b), Vec3::Z);
        let v = [centre + a * size, centre + b * size, centre + c * size];
        Scene {
            triangle: triangle_or_unit(v),
            v,
            size,
            origin,
        }
    }

    /// A point b₀v₀ + b₁v₁ + b₂v₂ with each weight in (−spread, 1 + spread)
    /// and their sum 1 (to within rounding): inside for `spread` = 0.
    fn point(&self, rng: &mut Rng, spread: f32) -> Vec3 {
        let (mut u, mut v) = (rng.unit(), rng.unit());
        if u + v > 1.0 {
            (u, v) = (1.0 - u, 1.0 - v);
        }
        let grow = 1.0 + 3.0 * spread;
        let (u, v) = (
            (u - 1.0 / 3.0) * grow + 1.0 / 3.0,
            (v - 1.0 / 3.0) * grow + 1.0 / 3.0,
        );
        let [v0, v1, v2] = self.v;
        v0 + (v1 - v0) * u + (v2 - v0) * v
    }
}

/// `Triangle::new`, or a unit right triangle in z = 0 if the draw was
/// invalid (it never is; the corpus test checks that no query is the
/// fallback).
fn triangle_or_unit(v: [Vec3; 3]) -> Triangle {
    Triangle::new(v[0], v[1], v[2])
        .or_else(|_| Triangle::new(Vec3::ZERO, Vec3::X, Vec3::Y))
        .unwrap_or_else(|_| unreachable!("the unit right triangle is valid"))
}
