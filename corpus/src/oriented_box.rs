//! The oriented box family: [`QUERIES`] rays against oriented boxes, the
//! cube [−1, 1]³ through an [`Instance`] x ↦ M·x + c whose columns are the
//! box's half-axes, in four kinds taken in turn (query `i` is of kind
//! `KINDS[i % 4]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point of the box (object coordinates within ±0.9), D/r = 2 … 2²¹ | hit |
//! | `inside` | origin at such a point, any direction | the exit |
//! | `general` | any direction from D/r = 2 … 2⁸ | mostly miss |
//! | `beside` | through a point 2 … 4 r from the centre, perpendicular to its offset | miss |
//!
//! The rotation is a rational one, so that every target builds the same
//! bits from integer arithmetic and correctly rounded divisions: the
//! quaternion (w, a, b, c) has integer components in [−3, 3], and
//! R = (the usual quadratic form in them)/(w² + a² + b² + c²). Half-sizes
//! are 2⁻⁸ … 2⁹ (up to 4 : 1 aspect), centres up to 2¹² from the coordinate
//! origin; r is the largest half-size.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::{Mat3, Vec3};
use rayhit::{Aabb, Instance, Interval, OrientedBox, Ray, Solid, Spans, Surface};

/// The number of oriented box queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 4] = ["aimed", "inside", "general", "beside"];

/// The family's seed (the bytes of "obox").
const SEED: u64 = 0x6f62_6f78;

/// One oriented box query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrientedBoxQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The box.
    pub obox: OrientedBox,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The oriented box family: its corpus and its variants.
pub const FAMILY: Family<OrientedBoxQuery> = Family {
    name: "oriented_box",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public oriented box query, under its report name.
pub const VARIANTS: [Variant<OrientedBoxQuery>; 3] = [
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

fn robust(q: &OrientedBoxQuery) -> Answer {
    Answer::Closest(q.obox.closest_hit(&q.ray, q.range))
}

fn any_hit(q: &OrientedBoxQuery) -> Answer {
    Answer::Any(q.obox.any_hit(&q.ray, q.range))
}

fn spans(q: &OrientedBoxQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.obox.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// The fallback: the cube [−1, 1]³ itself (never used; the corpus test
/// checks that).
pub fn unit() -> OrientedBox {
    Aabb::new(Vec3::NEG_ONE, Vec3::ONE)
        .ok()
        .and_then(|cube| Instance::new(cube, Mat3::IDENTITY, Vec3::ZERO).ok())
        .unwrap_or_else(|| unreachable!("the identity instance of the cube is valid"))
}

/// M·p, summed in a fixed order (M's columns are the half-axes).
fn apply(m: &[Vec3; 3], p: Vec3) -> Vec3 {
    m[0] * p.x + m[1] * p.y + m[2] * p.z
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> OrientedBoxQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    // The rotation: an integer quaternion, not zero.
    let mut q = [0i32; 4];
    while q == [0; 4] {
        q = [(); 4].map(|()| rng.below(7) as i32 - 3);
    }
    let [w, a, b, c] = q;
    let n2 = (w * w + a * a + b * b + c * c) as f32;
    let r = [
        [
            w * w + a * a - b * b - c * c,
            2 * (a * b - w * c),
            2 * (a * c + w * b),
        ],
        [
            2 * (a * b + w * c),
            w * w - a * a + b * b - c * c,
            2 * (b * c - w * a),
        ],
        [
            2 * (a * c - w * b),
            2 * (b * c + w * a),
            w * w - a * a - b * b + c * c,
        ],
    ];
    let size = rng.log_uniform(-8, 9);
    let half = [
        size,
        size * (0.25 + 0.75 * rng.unit()),
        size * (0.25 + 0.75 * rng.unit()),
    ];
    // Column j of M: column j of R times half[j] (each entry an exact
    // integer, one division and one product, both correctly rounded).
    let m: [Vec3; 3] = core::array::from_fn(|j| {
        Vec3::new(
            r[0][j] as f32 / n2 * half[j],
            r[1][j] as f32 / n2 * half[j],
            r[2][j] as f32 / n2 * half[j],
        )
    });
    let centre = rng.cube() * rng.pow2(0, 13);
    let obox = Aabb::new(Vec3::NEG_ONE, Vec3::ONE)
        .ok()
        .and_then(|cube| Instance::new(cube, Mat3::from_cols(m[0], m[1], m[2]), centre).ok())
        .unwrap_or_else(unit);
    let point = |rng: &mut Rng| centre + apply(&m, rng.cube() * 0.9);
    let (origin, direction) = match kind {
        "aimed" => {
            let target = point(&mut rng);
            let origin = target + rng.unit_vector() * (size * rng.log_uniform(1, 21));
            (origin, target - origin)
        }
        "inside" => (point(&mut rng), rng.direction()),
        "general" => (
            centre + rng.unit_vector() * (size * rng.log_uniform(1, 8)),
            rng.direction(),
        ),
        _ => {
            // "beside": the box lies within √3·r of its centre.
            let out = rng.unit_vector();
            let past = centre + out * (size * (2.0 + 2.0 * rng.unit()));
            let along = rng.perpendicular(out);
            (past - along * (size * rng.log_uniform(0, 12)), along)
        }
    };
    OrientedBoxQuery {
        kind,
        obox,
        ray: ray_or_axis(origin, direction),
        range: Interval::POSITIVE,
    }
}
