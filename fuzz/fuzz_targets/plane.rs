//! Fuzz target `plane`: every plane query's contract (two-sided, one-sided
//! and as a half-space), and agreement of the closest hit with the f64
//! reference on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, the coefficients a, b, c, d of `Plane::new`, `t_min`, `t_max`
//! as f32 bits. Structured mode reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the normal's magnitude 2^m, m in [−20, 20] (1 byte), its mode (1 byte)
//!    and parameters (12 + 1 bytes): random (two modes in four), along an
//!    axis, or small integers; then a point p₀ at s·[−1, 1]³ (12 bytes), and
//!    d = −n·p₀ in f32, so that the plane passes near p₀;
//! 3. a snap byte: when its high nibble is zero, bits 0–2 round the
//!    coefficients, origin and direction to exact powers of two;
//! 4. the origin's mode (1 byte) and parameters (12 + 4 + 1 bytes): at
//!    p₀ + 2s·[−1, 1]³ (three modes in six), exactly on the plane (integer
//!    normal and origin on a power-of-two grid, d exact), near it (in the
//!    plane from p₀, rounded), or a small height 2^−i·s·[0, 1] above or
//!    below p₀;
//! 5. the direction's mode (1 byte) and parameters (12 + 1 bytes): aimed at
//!    a point of the plane (two modes in six), away from it, exactly
//!    parallel (n·D = 0 in exact arithmetic), random, or with power-of-two
//!    components;
//! 6. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! On every successfully constructed ray and plane, for the decoded range
//! and for (0, +∞): the hits of `closest_hit`, `closest_hit_naive` and
//! `closest_hit_with::<Fast>` are in range with a finite t, error and normal, a unit normal and
//! `ray.at(t)` within `error` of the plane of the raw coefficients;
//! `any_hit` agrees with `closest_hit`; the half-space's span is sorted,
//! has an infinite end, and its first end in range is the closest hit; the
//! one-sided plane returns exactly the entering hits and the same spans; a
//! secondary ray from `offset_origin` back to the side the ray came from
//! misses the plane. Over (0, +∞) only, the closest hit agrees with the
//! reference on rays that are well-conditioned with a margin.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::{Fast, Libm};
use rayhit::shapes::plane::MAX_PLANE_DISTANCE;
use rayhit::{
    normal_tolerance, Hit, Interval, Plane, PlaneError, Ray, Solid, Spans, Surface, MAX_COORD,
};
use rayhit_fuzz::{
    add_scaled, aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode,
    make_ray, normalise, perpendicular_basis, position3, pow2, prescaled, seed, snap_pow2, widen,
    Bytes,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::plane as reference;
use rayhit_reference::rays::PlaneCase;

/// The geometric inputs of the conditioning tests: the reference's order
/// (origin, direction, a, b, c, d) with the scale-free direction and
/// coefficients prescaled ([`prescaled`]; the coefficients jointly, by the
/// normal's largest component).
fn conditioning_inputs(g: &PlaneCase) -> [f32; 10] {
    let mut inputs = g.inputs();
    inputs[3..6].copy_from_slice(&prescaled(g.direction, 3));
    inputs[6..10].copy_from_slice(&prescaled(g.coeffs, 3));
    inputs
}

/// A decoded input: the geometry as raw f32 values (the reference's case,
/// with the coefficients as passed to `Plane::new`) and the t range.
#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: PlaneCase,
    range: Interval,
}

/// Decodes the fuzzer's bytes into a case, raw or structured.
fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        Case {
            geometry: PlaneCase {
                origin: b.raw3(),
                direction: b.raw3(),
                coeffs: [b.raw(), b.raw(), b.raw(), b.raw()],
            },
            range: Interval::new(b.raw(), b.raw()),
        }
    } else {
        structured(&mut b)
    }
}

/// Structured mode: plausible geometry at a chosen scale, with the special
/// cases of the module docs.
fn structured(b: &mut Bytes) -> Case {
    let scale = b.scale();
    let magnitude = pow2(i32::from(b.choice(41)) - 20);
    let normal_mode = b.choice(4);
    let v = b.signed3();
    let axis = b.byte();
    let integers = v.map(|x| (8.0 * x).round());
    let mut n = match normal_mode {
        0 | 1 => v.map(|x| (x * magnitude) as f32),
        2 => {
            let mut n = [0.0; 3];
            let sign = if axis & 4 != 0 { -1.0 } else { 1.0 };
            n[usize::from(axis % 3)] = (sign * magnitude) as f32;
            n
        }
        _ => integers.map(|x| (x * magnitude) as f32),
    };
    let p0 = position3(b.signed3().map(|x| x * scale));
    let snap_bits = b.byte();
    let snap = |bit: u8| snap_bits & 0xf0 == 0 && snap_bits & bit != 0;
    if snap(1) {
        n = n.map(snap_pow2);
    }
    let mut d = -Vec3::from(n).dot(Vec3::from(p0));
    if snap(1) {
        d = snap_pow2(d);
    }

    let origin_mode = b.choice(6);
    let p = b.signed3();
    let q = b.unit();
    let k = b.byte();
    let unit_normal = normalise(widen(n)).unwrap_or([0.0, 0.0, 1.0]);
    let (e1, e2) = perpendicular_basis(unit_normal);
    let origin = match origin_mode {
        3 => {
            // Exactly on the plane: with integer n (|nᵢ| ≤ 8) times 2^m and
            // the origin on the grid s·2⁻¹⁶·ℤ (|·| ≤ s), every product and
            // sum of n·o has at most 21 significant bits, so d is exact.
            let ints = if integers == [0.0; 3] {
                [1.0, 0.0, 0.0]
            } else {
                integers
            };
            n = ints.map(|x| (x * magnitude) as f32);
            let grid = scale * pow2(-16);
            let o = p.map(|x| ((x * pow2(16)).round() * grid) as f32);
            d = -(0..3)
                .map(|i| f64::from(n[i]) * f64::from(o[i]))
                .sum::<f64>() as f32;
            o
        }
        4 => position3(add_scaled(
            add_scaled(widen(p0), scale * p[0], e1),
            scale * p[1],
            e2,
        )),
        5 => {
            let height = pow2(-i32::from(k % 32)) * scale * q * p[2].signum();
            position3(add_scaled(widen(p0), height, unit_normal))
        }
        _ => {
            let o = position3(add_scaled(widen(p0), 2.0 * scale, p));
            if snap(2) {
                o.map(snap_pow2)
            } else {
                o
            }
        }
    };

    let direction_mode = b.choice(6);
    let w = b.signed3();
    let j = b.byte();
    let on_plane = position3(add_scaled(
        add_scaled(widen(p0), 2.0 * scale * w[0], e1),
        2.0 * scale * w[1],
        e2,
    ));
    let mut direction = match direction_mode {
        0 | 1 => aim(origin, on_plane),
        2 => aim(on_plane, origin),
        3 => {
            // n·D = 0 exactly: two components of n swapped, one negated,
            // times a power of two.
            let candidates = [[n[1], -n[0], 0.0], [0.0, n[2], -n[1]], [-n[2], 0.0, n[0]]];
            let first = usize::from(j % 3);
            let k = pow2(i32::from(j / 3 % 41) - 20) as f32;
            (0..3)
                .map(|i| candidates[(first + i) % 3])
                .find(|c| *c != [0.0; 3])
                .unwrap_or(candidates[first])
                .map(|x| x * k)
        }
        4 => w.map(|x| x as f32),
        _ => b.pow2_vector(),
    };
    if snap(4) {
        direction = direction.map(snap_pow2);
    }
    Case {
        geometry: PlaneCase {
            origin,
            direction,
            coeffs: [n[0], n[1], n[2], d],
        },
        range: b.range(scale),
    }
}

/// Whether a non-zero component is below `MIN_NORMAL_RATIO` of the largest
/// (exactly, in f64).
fn skewed(n: [f32; 3]) -> bool {
    let m = n.iter().map(|x| f64::from(x.abs())).fold(0.0, f64::max);
    let ratio = f64::from(rayhit::shapes::plane::MIN_NORMAL_RATIO);
    n.iter()
        .any(|&x| x != 0.0 && f64::from(x.abs()) < m * ratio)
}

/// `Plane::new`, checking that it accepts exactly the documented domain and
/// names the first bad field otherwise (the distance test allows the
/// constructor's rounding within 2⁻²⁰ of `MAX_COORD`).
fn make_plane(case: &Case) -> Option<Plane> {
    let [a, b, c, d] = case.geometry.coeffs;
    let n = Vec3::new(a, b, c);
    let made = Plane::new(a, b, c, d);
    let expected = if !n.is_finite() {
        Some(PlaneError::NormalNotFinite)
    } else if !d.is_finite() {
        Some(PlaneError::OffsetNotFinite)
    } else if n == Vec3::ZERO {
        Some(PlaneError::NormalZero)
    } else if skewed([a, b, c]) {
        Some(PlaneError::NormalSkewed)
    } else {
        let [a, b, c] = widen([a, b, c]);
        let distance = f64::from(d).abs() / (a * a + b * b + c * c).sqrt();
        let limit = f64::from(MAX_COORD);
        if distance > limit * (1.0 + pow2(-20)) {
            Some(PlaneError::OffsetTooFar)
        } else if distance < limit * (1.0 - pow2(-20)) {
            None
        } else {
            made.err()
        }
    };
    assert_eq!(
        made.err(),
        expected,
        "Plane::new gave the wrong verdict on {case:?}"
    );
    made.ok()
}

/// Invariant 5 for the half-space: at most one span (never Full), sorted,
/// meeting the range, with an infinite end; its finite ends are crossings
/// that pass the hit checks and its infinite ends carry no error.
fn check_spans(case: &Case, plane: &Plane, ray: &Ray, range: Interval, spans: &Spans<1>) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| reference::distance_to_surface(p, g.coeffs);
    for span in spans.iter() {
        let (enter, exit) = (span.enter, span.exit);
        assert!(
            enter.t <= exit.t && enter.entering && !exit.entering,
            "span not sorted or mislabelled: {span:?} on {case:?}"
        );
        assert!(
            enter.t == f32::NEG_INFINITY || exit.t == f32::INFINITY,
            "a half-space span without an infinite end: {span:?} on {case:?}"
        );
        assert!(
            range.overlaps(enter.t, exit.t),
            "span {span:?} does not meet {range:?} on {case:?}"
        );
        for end in [enter, exit] {
            if end.t.is_finite() {
                check_crossing(
                    "spans",
                    case,
                    ray,
                    &end,
                    normal_tolerance::<Libm>(),
                    distance,
                );
            } else {
                assert!(
                    end.error == 0.0 && end.normal == plane.normal(),
                    "a span end at infinity with an error or a foreign normal: {span:?} \
                     on {case:?}"
                );
            }
        }
    }
}

/// Invariants 1–5 and 7 for one range: every variant, `any_hit`, the spans,
/// the one-sided plane, and the secondary ray from the hit.
fn check_queries(case: &Case, plane: &Plane, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| reference::distance_to_surface(p, g.coeffs);

    // 1–3: every variant's hit, with its backend's normal tolerance.
    let libm = normal_tolerance::<Libm>();
    let hit = plane.closest_hit(ray, range);
    let naive = plane.closest_hit_naive(ray, range);
    let fast = plane.closest_hit_with::<Fast>(ray, range);
    let variants = [
        ("closest_hit", hit, libm),
        ("closest_hit_naive", naive, libm),
        ("closest_hit_with::<Fast>", fast, normal_tolerance::<Fast>()),
    ];
    for (what, h, tolerance) in variants {
        if let Some(h) = h {
            check_hit(what, case, ray, &h, range, tolerance, distance);
        }
    }

    // 4.
    assert_eq!(
        plane.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );

    // 5.
    let mut spans = Spans::<1>::new();
    assert!(
        plane.spans(ray, range, &mut spans).is_ok(),
        "a half-space's spans overflowed a list of one over {range:?} on {case:?}"
    );
    check_spans(case, plane, ray, range, &spans);
    assert_eq!(
        spans.first_hit(range),
        hit,
        "the span's first end in {range:?} is not the closest hit on {case:?}"
    );

    // The one-sided plane: exactly the entering crossings, the same spans.
    let one = plane.one_sided();
    let entering = |h: &Hit| h.entering;
    let one_hit = one.closest_hit(ray, range);
    assert_eq!(
        one_hit,
        hit.filter(entering),
        "one-sided closest_hit is not the entering two-sided hit over {range:?} on {case:?}"
    );
    assert_eq!(
        one.any_hit(ray, range),
        one_hit.is_some(),
        "one-sided any_hit disagrees with its closest_hit over {range:?} on {case:?}"
    );
    assert_eq!(
        one.closest_hit_with::<Fast>(ray, range),
        fast.filter(entering),
        "one-sided Fast hit is not the entering two-sided one over {range:?} on {case:?}"
    );
    assert_eq!(
        one.closest_hit_naive(ray, range),
        naive.filter(entering),
        "one-sided naive hit is not the entering two-sided one over {range:?} on {case:?}"
    );
    let mut one_spans = Spans::<1>::new();
    assert!(
        one.spans(ray, range, &mut one_spans).is_ok() && *one_spans == *spans,
        "one-sided spans {one_spans:?} differ from the half-space's {spans:?} on {case:?}"
    );

    // 7: back to the side the ray came from, from the offset origin, the
    // plane must not be hit again.
    if let Some(h) = hit {
        let away = if h.entering { h.normal } else { -h.normal };
        let origin = h.offset_origin(ray, away);
        if let Ok(secondary) = Ray::new(origin, away) {
            let again = plane.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray from offset origin {origin:?} along {away:?} hit again: \
                 {again:?}; first hit {h:?} over {range:?} on {case:?}"
            );
        }
    }
}

/// Every check of the module docs on one decoded case.
fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let plane = make_plane(case);
    let (Some(ray), Some(plane)) = (ray, plane) else {
        return;
    };
    check_queries(case, &plane, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &plane, &ray, Interval::POSITIVE);
    }

    // 6: agreement with the reference over (0, +∞). The core treats a
    // crossing beyond MAX_PLANE_DISTANCE as parallel, as documented.
    check_agreement(
        case,
        plane.closest_hit(&ray, Interval::POSITIVE),
        g.reference(0.0, f64::INFINITY),
        f64::from(MAX_PLANE_DISTANCE),
        &conditioning_inputs(g),
        seed,
        reference_t::<PlaneCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
