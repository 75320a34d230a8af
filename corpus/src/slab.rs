//! The slab family: [`QUERIES`] rays against slabs `lo ≤ n·p ≤ hi`, in four
//! kinds taken in turn (query `i` is of kind `KINDS[i % 4]`).
//!
//! | kind | what | answer |
//! |---|---|---|
//! | `aimed` | at a point between the planes, the slab 2⁻¹⁰ … 2²¹ away | hit |
//! | `general` | any direction | about half |
//! | `inside` | origin between the planes, any direction | the exit |
//! | `parallel` | an axis-aligned slab and a direction exactly parallel to it, the origin inside, outside or on a face | miss; spans: the whole line or nothing |
//!
//! Normals are unnormalised (scaled by 2⁻⁸ … 2⁸) and thicknesses range over
//! 2⁻⁸ … 2⁸ of the distance scale.

use crate::rng::{ray_or_axis, Rng};
use crate::{Answer, Family, Variant, SPAN_CAPACITY};
use rayhit::glam::Vec3;
use rayhit::{Interval, Ray, Slab, Solid, Spans, Surface};

/// The number of slab queries.
pub const QUERIES: u32 = 1024;

/// The query kinds, in the order they take turns.
pub const KINDS: [&str; 4] = ["aimed", "general", "inside", "parallel"];

/// The family's seed (the bytes of "slab").
const SEED: u64 = 0x736c_6162;

/// One slab query: the arguments of every variant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlabQuery {
    /// Which row of the table in the module documentation built it.
    pub kind: &'static str,
    /// The slab.
    pub slab: Slab,
    /// The ray.
    pub ray: Ray,
    /// The t interval.
    pub range: Interval,
}

/// The slab family: its corpus and its variants.
pub const FAMILY: Family<SlabQuery> = Family {
    name: "slab",
    len: QUERIES,
    query,
    variants: &VARIANTS,
};

/// Every public slab query, under its report name.
pub const VARIANTS: [Variant<SlabQuery>; 4] = [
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

fn naive(q: &SlabQuery) -> Answer {
    Answer::Closest(q.slab.closest_hit_naive(&q.ray, q.range))
}

fn robust(q: &SlabQuery) -> Answer {
    Answer::Closest(q.slab.closest_hit(&q.ray, q.range))
}

fn any_hit(q: &SlabQuery) -> Answer {
    Answer::Any(q.slab.any_hit(&q.ray, q.range))
}

fn spans(q: &SlabQuery) -> Answer {
    let mut out = Spans::<SPAN_CAPACITY>::new();
    Answer::Spans(q.slab.spans(&q.ray, q.range, &mut out).map(|()| out))
}

/// Query `i` (any `i`; the corpus is `0..QUERIES`).
pub fn query(i: u32) -> SlabQuery {
    let mut rng = Rng::new(SEED, i);
    let kind = KINDS[i as usize % KINDS.len()];
    let origin = rng.cube() * rng.pow2(-4, 13);
    let (slab, origin, direction) = match kind {
        "aimed" | "general" | "inside" => {
            let n = rng.direction() * rng.pow2(-8, 9);
            let unit = rayhit::math::unit_vector::<rayhit::math::Libm>(n).unwrap_or(Vec3::X);
            let distance = rng.log_uniform(-10, 21);
            let thickness = distance * rng.log_uniform(-8, 8);
            // The slab's near face `distance` from the origin along ±n̂
            // (or, for `inside`, around the origin).
            let centre = match kind {
                "inside" => origin + unit * (thickness * 0.45 * rng.signed()),
                _ => origin + unit * (distance + 0.5 * thickness) * rng_sign(&mut rng),
            };
            let mid = n.dot(centre);
            let half = 0.5 * thickness * rayhit::math::max_abs(n) / rayhit::math::max_abs(unit);
            let slab = slab_or_unit(n, mid - half, mid + half);
            let direction = match kind {
                "aimed" => centre + rng.perpendicular(unit) * distance * rng.signed() - origin,
                _ => rng.direction(),
            };
            (slab, origin, direction)
        }
        _ => {
            // "parallel": x_j between two levels, a direction with x_j = ±0.
            let j = rng.below(3) as usize;
            let scale = rng.pow2(-8, 9);
            let mut n = Vec3::ZERO;
            n[j] = scale;
            let (a, b) = (
                rng.signed() * rng.pow2(-4, 13),
                rng.signed() * rng.pow2(-4, 13),
            );
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            let slab = slab_or_unit(n, lo * scale, hi * scale);
            let mut origin = origin;
            if rng.chance(1, 4) {
                origin[j] = if rng.chance(1, 2) { lo } else { hi };
            }
            let mut direction = rng.direction();
            direction[j] = if rng.chance(1, 2) { 0.0 } else { -0.0 };
            if direction == Vec3::ZERO {
                direction[(j + 1) % 3] = 1.0;
            }
            (slab, origin, direction)
        }
    };
    SlabQuery {
        kind,
        slab,
        ray: ray_or_axis(origin, direction),
        range: Interval::POSITIVE,
    }
}

/// ±1, evenly.
fn rng_sign(rng: &mut Rng) -> f32 {
    if rng.chance(1, 2) {
        1.0
    } else {
        -1.0
    }
}

/// `Slab::new`, or 0 ≤ y ≤ 1 if the draw was invalid (it never is; the
/// corpus test checks that no query is the fallback).
fn slab_or_unit(n: Vec3, lo: f32, hi: f32) -> Slab {
    Slab::new(n, lo, hi)
        .or_else(|_| Slab::new(Vec3::Y, 0.0, 1.0))
        .unwrap_or_else(|_| unreachable!("0 ≤ y ≤ 1 is a valid slab"))
}
