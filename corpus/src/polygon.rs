//! The polygon family: [`QUERIES`] rays against planar polygons owned in an
//! [`OwnedPolygon`] of capacity [`CAPACITY`], convex and concave, in four
//! kinds taken in turn (query `i` is of kind `KINDS[i % 4]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point well inside, D/r = 2 … 2²¹ | hit |
//! | `edge` | at the f32 point v_a + s·(v_b − v_a) of an edge | hit or miss by a rounding |
//! | `vertex` | at a vertex (of a convex corner or, in the concave shapes, a reflex one) | as `edge` |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//!
//! Each polygon is one of four outlines with integer coordinates (a convex
//! hexagon and pentagon, an L and an arrowhead, both concave), scaled by
//! 2⁻⁸ … 2⁹ and laid in a random plane through a centre up to 2¹² from the
//! coordinate origin; a quarter of them are one-sided. r is the scale.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant};
use rayhit::glam::Vec3;
use rayhit::{Interval, OwnedPolygon, Ray, Surface};

/// The number of polygon queries.
pub const QUERIES: u32 = 1024;

/// The polygons' vertex capacity.
pub const CAPACITY: usize = 8;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 4] = ["aimed", "edge", "vertex", "general"];

/// The family's seed (the bytes of "pgon").
const SEED: u64 = 0x7067_6f6e;

/// An outline in its own (x, y) frame, counter-clockwise, and a point well
/// inside it (at least 0.5 from every edge).
struct Outline {
    vertices: &'static [[f32; 2]],
    inside: [f32; 2],
}

/// The four outlines.
const OUTLINES: [Outline; 4] = [
    Outline {
        vertices: &[
            [2.0, 0.0],
            [1.0, 2.0],
            [-1.0, 2.0],
            [-2.0, 0.0],
            [-1.0, -2.0],
            [1.0, -2.0],
        ],
        inside: [0.0, 0.0],
    },
    Outline {
        vertices: &[
            [0.0, -2.0],
            [2.0, -1.0],
            [1.0, 2.0],
            [-1.0, 2.0],
            [-2.0, -1.0],
        ],
        inside: [0.0, 0.0],
    },
    // The L: concave at (1, 1).
    Outline {
        vertices: &[
            [0.0, 0.0],
            [4.0, 0.0],
            [4.0, 2.0],
            [2.0, 2.0],
            [2.0, 4.0],
            [0.0, 4.0],
        ],
        inside: [1.0, 2.0],
    },
    // The arrowhead: concave at (2, 2).
    Outline {
        vertices: &[[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 2.0], [0.0, 4.0]],
        inside: [2.0, 1.0],
    },
];

/// One polygon query: the arguments of every variant.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The polygon.
    pub polygon: OwnedPolygon<CAPACITY>,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The polygon family: its corpus and its variants.
pub const FAMILY: Family<PolygonQuery> = Family {
    name: "polygon",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public polygon query, under its report name.
pub const VARIANTS: [Variant<PolygonQuery>; 3] = [
    Variant {
        name: "robust",
        run: robust,
    },
    Variant {
        name: "dominant_axis",
        run: dominant_axis,
    },
    Variant {
        name: "any_hit",
        run: any_hit,
    },
];

fn robust(q: &PolygonQuery) -> Answer {
    Answer::Closest(q.polygon.closest_hit(&q.ray, q.range))
}

fn dominant_axis(q: &PolygonQuery) -> Answer {
    Answer::Closest(q.polygon.closest_hit_dominant_axis(&q.ray, q.range))
}

fn any_hit(q: &PolygonQuery) -> Answer {
    Answer::Any(q.polygon.any_hit(&q.ray, q.range))
}

/// The fallback: the unit square in z = 0 (never used; the corpus test
/// checks that).
pub fn unit() -> OwnedPolygon<CAPACITY> {
    OwnedPolygon::new(&[Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y])
        .unwrap_or_else(|_| unreachable!("the unit square is a valid polygon"))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> PolygonQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let outline = &OUTLINES[rng.below(OUTLINES.len() as u32) as usize];
    let scale = rng.log_uniform(-8, 9);
    let centre = rng.cube() * rng.pow2(0, 13);
    let u = rng.unit_vector();
    let v = rng.perpendicular(u);
    let place = |[x, y]: [f32; 2]| centre + u * (x * scale) + v * (y * scale);
    let mut vertices = [Vec3::ZERO; CAPACITY];
    let n = outline.vertices.len();
    for (slot, p) in vertices.iter_mut().zip(outline.vertices) {
        *slot = place(*p);
    }
    let vertices = &vertices[..n];
    let target = match kind {
        "aimed" => {
            let [x, y] = outline.inside;
            place([x + 0.4 * rng.signed(), y + 0.4 * rng.signed()])
        }
        "edge" => {
            let a = rng.below(n as u32) as usize;
            let (va, vb) = (vertices[a], vertices[(a + 1) % n]);
            va + (vb - va) * rng.unit()
        }
        "vertex" => vertices[rng.below(n as u32) as usize],
        _ => centre,
    };
    let origin = target + rng.unit_vector() * (scale * rng.log_uniform(1, 21));
    let direction = if kind == "general" {
        rng.direction()
    } else {
        target - origin
    };
    let polygon = OwnedPolygon::new(vertices).unwrap_or_else(|_| unit());
    let polygon = if rng.chance(1, 4) {
        polygon.one_sided()
    } else {
        polygon
    };
    PolygonQuery {
        kind,
        polygon,
        ray: ray_or_axis(origin, direction),
        range: Interval::POSITIVE,
    }
}
