//! The convex polyhedron family: [`QUERIES`] rays against convex polyhedra
//! of [`PLANES`] half-spaces (a box around a centre, its corners cut by four
//! planes in random directions), in four kinds taken in turn (query `i` is
//! of kind `KINDS[i % 4]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at the centre, moved by up to a quarter of the box, D/r = 2 … 2²¹ | hit |
//! | `inside` | origin within a quarter of the box around the centre, any direction | the exit |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//! | `parallel` | along a box axis (the other components exactly 0), from a face plane's level outside the box or through the centre's level | half |
//!
//! Half-sizes are 2⁻⁸ … 2⁹ (up to 4 : 1 aspect), centres up to 2¹² from the
//! coordinate origin; r is the largest half-size. Every cut keeps the points
//! within a quarter of the smallest half-size of the centre inside, so the
//! polyhedron is never empty, and the box bounds it.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::{ConvexPolyhedron, Interval, Ray, Solid, Spans, Surface};

/// The number of polyhedron queries.
pub const QUERIES: u32 = 1024;

/// The planes of each polyhedron: six of the box, four cuts.
pub const PLANES: usize = 10;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 4] = ["aimed", "inside", "general", "parallel"];

/// The family's seed (the bytes of "poly").
const SEED: u64 = 0x706f_6c79;

/// One polyhedron query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PolyhedronQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The polyhedron.
    pub polyhedron: ConvexPolyhedron<PLANES>,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The polyhedron family: its corpus and its variants.
pub const FAMILY: Family<PolyhedronQuery> = Family {
    name: "polyhedron",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public polyhedron query, under its report name.
pub const VARIANTS: [Variant<PolyhedronQuery>; 4] = [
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

fn naive(q: &PolyhedronQuery) -> Answer {
    Answer::Closest(q.polyhedron.closest_hit_naive(&q.ray, q.range))
}

fn robust(q: &PolyhedronQuery) -> Answer {
    Answer::Closest(q.polyhedron.closest_hit(&q.ray, q.range))
}

fn any_hit(q: &PolyhedronQuery) -> Answer {
    Answer::Any(q.polyhedron.any_hit(&q.ray, q.range))
}

fn spans(q: &PolyhedronQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.polyhedron.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// The fallback: the cube [−1, 1]³ (never used; the corpus test checks
/// that).
pub fn unit() -> ConvexPolyhedron<PLANES> {
    ConvexPolyhedron::from_planes(&cube_planes(Vec3::ZERO, Vec3::ONE))
        .unwrap_or_else(|_| unreachable!("the cube is a valid polyhedron"))
}

/// The six half-spaces of the box `centre ± half`.
fn cube_planes(centre: Vec3, half: Vec3) -> [[f32; 4]; 6] {
    let (lo, hi) = (centre - half, centre + half);
    [
        [-1.0, 0.0, 0.0, lo.x],
        [1.0, 0.0, 0.0, -hi.x],
        [0.0, -1.0, 0.0, lo.y],
        [0.0, 1.0, 0.0, -hi.y],
        [0.0, 0.0, -1.0, lo.z],
        [0.0, 0.0, 1.0, -hi.z],
    ]
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> PolyhedronQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let size = rng.log_uniform(-8, 9);
    let half = Vec3::new(
        size * (0.25 + 0.75 * rng.unit()),
        size,
        size * (0.25 + 0.75 * rng.unit()),
    );
    let smallest = if half.x < half.z { half.x } else { half.z };
    let centre = rng.cube() * rng.pow2(0, 13);
    let mut planes = [[0.0; 4]; PLANES];
    planes[..6].copy_from_slice(&cube_planes(centre, half));
    for plane in &mut planes[6..] {
        // n·x ≤ n·c + (½ … 1)·smallest·Σ|nⱼ|: every point within a quarter
        // of `smallest` of the centre (in each coordinate) stays inside by
        // at least that, and the box corner farthest along n is cut.
        let n = rng.direction();
        let reach = smallest * (0.5 + 0.5 * rng.unit()) * rayhit::math::sum_abs(n);
        *plane = [n.x, n.y, n.z, -(n.dot(centre) + reach)];
    }
    let near = |rng: &mut Rng| centre + rng.cube() * (0.25 * smallest);
    let (origin, direction) = match kind {
        "aimed" => {
            let target = near(&mut rng);
            let origin = target + rng.unit_vector() * (size * rng.log_uniform(1, 21));
            (origin, target - origin)
        }
        "inside" => (near(&mut rng), rng.direction()),
        "general" => (
            centre + rng.unit_vector() * (size * rng.log_uniform(1, 8)),
            rng.direction(),
        ),
        _ => {
            // "parallel": along axis j from a far point, at the centre's
            // level on the other axes, or at a level outside the box.
            let j = rng.below(3) as usize;
            let k = (j + 1 + rng.below(2) as usize) % 3;
            let mut origin = centre;
            origin[j] -= size * rng.log_uniform(2, 12);
            if rng.chance(1, 2) {
                origin[k] = centre[k] + (half[k] * (1.5 + rng.unit())) * sign(&mut rng);
            }
            let mut direction = Vec3::ZERO;
            direction[j] = 1.0;
            (origin, direction)
        }
    };
    PolyhedronQuery {
        kind,
        polyhedron: ConvexPolyhedron::from_planes(&planes).unwrap_or_else(|_| unit()),
        ray: ray_or_axis(origin, direction),
        range: Interval::POSITIVE,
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
