//! Fuzz target `slab`: every query of the slab `lo ≤ n·p ≤ hi` (`robust`,
//! `naive`, `any_hit`, spans), and agreement of the closest hit with the
//! f64 reference on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, the normal n, `lo`, `hi` and `t_min`, `t_max` as f32 bits.
//! Structured mode reads: the scale s = 2^k (1 byte); the normal, random in
//! [−1, 1]³ or along an axis (1 + 12 bytes); a mid-point at s·[−1, 1]³
//! (12 bytes) and a half-thickness s·2^−j·[0, 1] (1 + 4 bytes; zero one time
//! in eight, a flat slab), giving lo and hi in f32; the origin, at
//! mid + 2s·[−1, 1]³ or exactly on a face for an axis normal (1 + 12 bytes);
//! the direction, random, aimed at the mid-point, or exactly parallel to the
//! faces (n·D = 0 in exact arithmetic) (1 + 12 bytes); the t range.
//!
//! # Invariants
//!
//! On every valid ray and slab, for the decoded range and for (0, +∞): the
//! hits of `closest_hit` and `closest_hit_naive` are in range with a finite
//! t and error, a unit normal facing the ray exactly when `entering` (for
//! a ray not grazing the faces), and
//! `ray.at(t)` within `error` of the nearer face; `any_hit` agrees with
//! `closest_hit`; the span list holds at most one sorted span that meets the
//! range, whose first end in range is the closest hit. Over (0, +∞) the
//! closest hit agrees with the reference on rays well-conditioned with a
//! margin.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::shapes::plane::MAX_PLANE_DISTANCE;
use rayhit::{normal_tolerance, Interval, Ray, Slab, Solid, Spans, Surface};
use rayhit_fuzz::{
    aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode, make_ray, pow2,
    prescaled, seed, Bytes,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::slab::{self as reference, SlabCase};

#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: SlabCase,
    range: Interval,
}

/// The conditioning inputs with the scale-free direction prescaled, and the
/// normal with lo and hi prescaled jointly (the slab does not change when
/// all three are scaled by the same power of two).
fn conditioning_inputs(g: &SlabCase) -> [f32; 11] {
    let mut inputs = g.inputs();
    inputs[3..6].copy_from_slice(&prescaled(g.direction, 3));
    inputs[6..11].copy_from_slice(&prescaled(
        [g.normal[0], g.normal[1], g.normal[2], g.lo, g.hi],
        3,
    ));
    inputs
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        return Case {
            geometry: SlabCase {
                origin: b.raw3(),
                direction: b.raw3(),
                normal: b.raw3(),
                lo: b.raw(),
                hi: b.raw(),
            },
            range: Interval::new(b.raw(), b.raw()),
        };
    }
    let scale = b.scale();
    let axial = b.choice(3) == 0;
    let v = b.signed3();
    let normal = if axial {
        let mut n = [0.0f32; 3];
        n[usize::from(b.byte() % 3)] = if v[0] < 0.0 { -1.0 } else { 1.0 };
        n
    } else {
        v.map(|x| x as f32)
    };
    let mid = b.signed3().map(|x| x * scale);
    let j = b.byte();
    let w = if j.is_multiple_of(8) {
        0.0
    } else {
        scale * pow2(-i32::from(j / 8 % 24)) * b.unit()
    };
    let n = normal.map(f64::from);
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    let centre = n[0] * mid[0] + n[1] * mid[1] + n[2] * mid[2];
    let (lo, hi) = ((centre - w * len) as f32, (centre + w * len) as f32);
    let origin_mode = b.choice(3);
    let p = b.signed3();
    let mut origin = [0, 1, 2].map(|i| (mid[i] + 2.0 * scale * p[i]) as f32);
    if origin_mode == 0 && axial {
        // Exactly on a face: the axis coordinate is lo or hi over ±1.
        let k = normal.iter().position(|x| *x != 0.0).unwrap_or(0);
        let face = if p[k] < 0.0 { lo } else { hi };
        origin[k] = face * normal[k];
    }
    let direction_mode = b.choice(3);
    let w3 = b.signed3();
    let direction = match direction_mode {
        0 => aim(origin, mid.map(|x| x as f32)),
        1 => {
            // n·D = 0 exactly: two components of n swapped, one negated.
            let c = [[normal[1], -normal[0], 0.0], [0.0, normal[2], -normal[1]]];
            if c[0] != [0.0; 3] {
                c[0]
            } else {
                c[1]
            }
        }
        _ => w3.map(|x| x as f32),
    };
    Case {
        geometry: SlabCase {
            origin,
            direction,
            normal,
            lo,
            hi,
        },
        range: b.range(scale),
    }
}

fn check_queries(case: &Case, slab: &Slab, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| reference::distance_to_surface(p, g.normal, g.lo, g.hi);
    let tolerance = normal_tolerance::<Libm>();
    let hit = slab.closest_hit(ray, range);
    for (what, h) in [
        ("closest_hit", hit),
        ("closest_hit_naive", slab.closest_hit_naive(ray, range)),
    ] {
        if let Some(h) = h {
            check_hit(what, case, ray, &h, range, tolerance, distance);
            // The side the ray crosses from is decided on the exact
            // coefficients; the plain f32 n̂·d of a grazing ray may round to
            // either sign, so only a clear crossing is checked.
            let facing = h.normal.dot(ray.direction());
            assert!(
                facing.abs() <= 8.0 * f32::EPSILON || (facing < 0.0) == h.entering,
                "{what}: the normal does not face the ray exactly when entering: {h:?} on {case:?}"
            );
        }
    }
    assert_eq!(
        slab.any_hit(ray, range),
        hit.is_some(),
        "any_hit on {case:?}"
    );
    let mut spans = Spans::<1>::new();
    assert!(
        slab.spans(ray, range, &mut spans).is_ok(),
        "spans overflowed on {case:?}"
    );
    for span in spans.iter() {
        assert!(
            span.enter.t <= span.exit.t && span.enter.entering && !span.exit.entering,
            "span not sorted or mislabelled: {span:?} on {case:?}"
        );
        assert!(
            range.overlaps(span.enter.t, span.exit.t),
            "span misses the range on {case:?}"
        );
        for end in [span.enter, span.exit] {
            if end.t.is_finite() {
                check_crossing("spans", case, ray, &end, tolerance, distance);
            } else {
                assert_eq!(
                    end.error, 0.0,
                    "an end at infinity with an error on {case:?}"
                );
            }
        }
    }
    assert_eq!(
        spans.first_hit(range),
        hit,
        "first span end is not the closest hit on {case:?}"
    );
}

fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let slab = Slab::new(Vec3::from(g.normal), g.lo, g.hi);
    let (Some(ray), Ok(slab)) = (ray, slab) else {
        return;
    };
    check_queries(case, &slab, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &slab, &ray, Interval::POSITIVE);
    }
    // Agreement needs the query's line to be the user's: not when a unit
    // direction component fell below the normal range (or to zero), where
    // `Ray::new`'s rounding is far above u (the fuzzer found d_z =
    // 3.5·10⁻⁵³ stored as 0: parallel for the query, a crossing at 4·10²⁸
    // for the reference). Each face treats a crossing beyond
    // MAX_PLANE_DISTANCE as parallel.
    let d = ray.direction().to_array();
    if (0..3).any(|i| g.direction[i] != 0.0 && rayhit::math::abs(d[i]) < f32::MIN_POSITIVE) {
        return;
    }
    // Nor when the reference's first crossing lies below half the least
    // f32 subnormal: it rounds to t = 0, outside (0, +∞) (the fuzzer found
    // an entry at 1.6·10⁻⁵⁸, from a face 3·10⁻⁴³ over a rate of 2·10¹⁵).
    let want = g.reference(0.0, f64::INFINITY);
    if want.is_some_and(|h| h.t < 0.5 * f64::from(f32::from_bits(1))) {
        return;
    }
    check_agreement(
        case,
        slab.closest_hit(&ray, Interval::POSITIVE),
        want,
        f64::from(MAX_PLANE_DISTANCE),
        &conditioning_inputs(g),
        seed,
        reference_t::<SlabCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
