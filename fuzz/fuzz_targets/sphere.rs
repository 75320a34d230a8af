//! Fuzz target `sphere`: every sphere query's contract, and agreement of the
//! robust closest hit with the f64 reference on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, centre, radius, `t_min`, `t_max` as f32 bits. Structured mode
//! reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the centre, s·[−1, 1]³ (12 bytes); the radius s·2^−j·[1, 2], j in
//!    [0, 20], so that distance over radius reaches 10⁶ (1 + 4 bytes);
//! 3. a snap byte: when its high nibble is zero, bits 0–3 round the centre,
//!    radius, origin and direction to exact powers of two;
//! 4. the origin's mode (1 byte) and parameters (12 + 4 + 2 bytes): at
//!    c + 2s·[−1, 1]³ (four modes in eight), exactly on the surface (an
//!    integer Pythagorean offset on a power-of-two grid), near the surface
//!    (rounded), inside (or at the centre), or above a huge ground sphere
//!    (centre (0, −R, 0), R up to 10⁶, a height 2^−i·[0, 1] above it);
//! 5. the direction's mode (1 byte) and parameters (12 + 4 + 1 bytes): aimed
//!    at the disc through the centre facing the origin, at ρ·(tangent radius)
//!    with ρ in [0, 2] so that about half the rays hit (three modes in eight),
//!    away from such a point, exactly at the tangent radius, along an axis
//!    at an offset of exactly r (a tangent ray that also moves the origin),
//!    random, or with power-of-two components or nearly horizontal;
//! 6. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! On every successfully constructed ray and sphere, for the decoded range
//! and for (0, +∞): each variant's hit is in range with a finite t, error
//! and normal, unit normal and `ray.at(t)` within `error` of the sphere;
//! `any_hit` agrees with `closest_hit`; the spans are at most one, sorted,
//! finite and equal to the closest hit at their first end in range; a
//! secondary ray from `offset_origin` along the normal misses the sphere.
//! Over (0, +∞) only, the robust hit agrees with the reference on rays
//! that are well-conditioned with a margin.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::{Fast, Libm};
use rayhit::shapes::sphere::MIN_RADIUS;
use rayhit::{
    normal_tolerance, Interval, Ray, Solid, Spans, Sphere, SphereError, Surface, MAX_COORD,
};
use rayhit_fuzz::{
    add_scaled, aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode,
    make_ray, max_abs, normalise, perpendicular_basis, position, position3, pow2, prescaled, seed,
    snap_pow2, widen, Bytes,
};
use rayhit_reference::measure::{reference_t, Case as _};
use rayhit_reference::rays::SphereCase;
use rayhit_reference::sphere as reference;

/// Pythagorean quadruples (R; a, b, c), a² + b² + c² = R²: integer offsets
/// that put an origin exactly on a sphere of radius R on an integer grid.
const QUADRUPLES: [[i32; 4]; 10] = [
    [1, 1, 0, 0],
    [3, 1, 2, 2],
    [5, 3, 4, 0],
    [7, 2, 3, 6],
    [9, 1, 4, 8],
    [9, 4, 4, 7],
    [11, 2, 6, 9],
    [13, 3, 4, 12],
    [15, 2, 5, 14],
    [17, 8, 9, 12],
];

/// The largest ratio of the scene's coordinates, |o|∞ + |c|∞, to the radius
/// for which the sphere's agreement with the reference is asserted: 2²⁰, the
/// documented accuracy domain (D/r up to 10⁶).
///
/// Beyond it the conditioning tests are blind: their ±2- and ±8-ULP
/// perturbations move the line by about k·2⁻²³ of the coordinates, more than
/// r, and |a + δ|² − r² is then dominated by |δ|², so every perturbed ray
/// misses and a fragile ray looks well-conditioned (a sphere of radius
/// 0.0115 at 2·10⁵, narrower than one ULP of its coordinates, whose hit/miss
/// answer flips with a 1-ULP move of one centre coordinate, passes both
/// tests).
const RESOLVABLE: f32 = 1_048_576.0;

/// The geometric inputs of the conditioning tests: the reference's order
/// (origin, direction, centre, radius) with the direction, which is
/// scale-free, prescaled ([`prescaled`]).
fn conditioning_inputs(g: &SphereCase) -> [f32; 10] {
    let mut inputs = g.inputs();
    let direction = prescaled(g.direction, 3);
    inputs[3..6].copy_from_slice(&direction);
    inputs
}

/// A decoded input: the geometry as raw f32 values (the reference's case)
/// and the t range of the query.
#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: SphereCase,
    range: Interval,
}

/// Decodes the fuzzer's bytes into a case, raw or structured.
fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        Case {
            geometry: SphereCase {
                origin: b.raw3(),
                direction: b.raw3(),
                centre: b.raw3(),
                radius: b.raw(),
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
    let centre_at = b.signed3();
    let shrink = pow2(-i32::from(b.choice(21)));
    let radius_at = 1.0 + b.unit();
    let snap_bits = b.byte();
    let snap = |bit: u8| snap_bits & 0xf0 == 0 && snap_bits & bit != 0;
    let mut centre = position3(centre_at.map(|x| x * scale));
    let mut radius = position(scale * shrink * radius_at);
    if snap(1) {
        centre = centre.map(snap_pow2);
    }
    if snap(2) {
        radius = snap_pow2(radius);
    }

    let origin_mode = b.choice(8);
    let p = b.signed3();
    let q = b.unit();
    let (k, k2) = (b.byte(), b.byte());
    let mut origin = match origin_mode {
        3 => {
            // Exactly on the surface: centre on the grid g·ℤ (|·| ≤ 2²³ g),
            // radius R·g and offset g·(a, b, c) are all exact in f32.
            let [big_r, a, bb, c] = QUADRUPLES[usize::from(k % 10)];
            let g = f64::from(snap_pow2(radius / big_r as f32).max(f32::MIN_POSITIVE));
            let mut offset = [a, bb, c].map(f64::from);
            offset.rotate_left(usize::from(k2 % 3));
            for (i, o) in offset.iter_mut().enumerate() {
                if k2 & (8 << i) != 0 {
                    *o = -*o;
                }
            }
            let grid = pow2(23);
            centre = centre.map(|x| ((f64::from(x) / g).round().clamp(-grid, grid) * g) as f32);
            radius = (f64::from(big_r) * g) as f32;
            position3(add_scaled(widen(centre), g, offset))
        }
        4 => {
            let u = normalise(p).unwrap_or([1.0, 0.0, 0.0]);
            position3(add_scaled(widen(centre), f64::from(radius), u))
        }
        5 if k % 8 == 0 => centre,
        5 => {
            let u = normalise(p).unwrap_or([1.0, 0.0, 0.0]);
            position3(add_scaled(widen(centre), 0.999 * q * f64::from(radius), u))
        }
        6 => {
            // The ground: a huge sphere under a camera near the origin.
            let big_r = 1e6 * pow2(-i32::from(k % 20)) * (0.5 + 0.5 * q);
            radius = big_r as f32;
            centre = [0.0, -radius, 0.0];
            let height = pow2(-i32::from(k2 % 24)) * p[1].abs();
            position3([16.0 * p[0], height, 16.0 * p[2]])
        }
        _ => {
            let o = position3(add_scaled(widen(centre), 2.0 * scale, p));
            if snap(4) {
                o.map(snap_pow2)
            } else {
                o
            }
        }
    };

    let direction_mode = b.choice(8);
    let w = b.signed3();
    let rho = b.unit();
    let j = b.byte();
    // The disc through the centre facing the origin, and the radius in it at
    // which a ray from the origin is tangent.
    let (o64, c64, r64) = (widen(origin), widen(centre), f64::from(radius));
    let axis = [0, 1, 2].map(|i| c64[i] - o64[i]);
    let distance = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (e1, e2) = perpendicular_basis(normalise(axis).unwrap_or([0.0, 0.0, 1.0]));
    let tangent_rho = if distance > r64 {
        distance / (distance * distance - r64 * r64).sqrt()
    } else {
        1.0
    };
    let [cos, sin] = match normalise([w[0], w[1], 0.0]) {
        Some([x, y, _]) => [x, y],
        None => [1.0, 0.0],
    };
    let target = |rho: f64| {
        let k = r64 * rho * tangent_rho;
        position3(add_scaled(add_scaled(c64, k * cos, e1), k * sin, e2))
    };
    let mut direction = match direction_mode {
        0..=2 => aim(origin, target(2.0 * rho)),
        3 => aim(target(2.0 * rho), origin),
        4 => aim(origin, target(1.0)),
        5 => {
            // Along axis `along`, offset by exactly ±r on axis `across`.
            let across = usize::from(j % 3);
            let along = (across + 1 + usize::from((j / 3) % 2)) % 3;
            origin = centre;
            origin[across] = if j & 64 != 0 {
                centre[across] + radius
            } else {
                centre[across] - radius
            };
            origin[along] = position(c64[along] - 2.0 * scale * (0.1 + rho));
            let mut d = [0.0; 3];
            d[along] = 1.0;
            d
        }
        6 => w.map(|x| x as f32),
        _ if j & 1 == 0 => b.pow2_vector(),
        _ => [
            w[0] as f32,
            -(pow2(-i32::from(j % 48) / 2) * w[1].abs()) as f32,
            w[2] as f32,
        ],
    };
    if snap(8) {
        direction = direction.map(snap_pow2);
    }
    Case {
        geometry: SphereCase {
            origin,
            direction,
            centre,
            radius,
        },
        range: b.range(scale),
    }
}

/// `Sphere::new`, checking that it accepts exactly the documented domain and
/// names the first bad field otherwise.
fn make_sphere(case: &Case) -> Option<Sphere> {
    let (c, r) = (case.geometry.centre, case.geometry.radius);
    let expected = if !Vec3::from(c).is_finite() {
        Some(SphereError::CentreNotFinite)
    } else if max_abs(c) > MAX_COORD {
        Some(SphereError::CentreTooFar)
    } else if !r.is_finite() {
        Some(SphereError::RadiusNotFinite)
    } else if r <= 0.0 {
        Some(SphereError::RadiusNotPositive)
    } else if r < MIN_RADIUS {
        Some(SphereError::RadiusTooSmall)
    } else if r > MAX_COORD {
        Some(SphereError::RadiusTooLarge)
    } else {
        None
    };
    let made = Sphere::new(Vec3::from(c), r);
    assert_eq!(
        made.err(),
        expected,
        "Sphere::new gave the wrong verdict on {case:?}"
    );
    made.ok()
}

/// Invariants 1–5 and 7 for one range: every variant, `any_hit`, the spans,
/// and the secondary ray from the robust hit.
fn check_queries(case: &Case, sphere: &Sphere, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| reference::distance_to_surface(p, g.centre, g.radius);
    let libm = normal_tolerance::<Libm>();

    // 1–3: every variant's hit, with its backend's normal tolerance.
    let robust = sphere.closest_hit(ray, range);
    let variants = [
        ("closest_hit", robust, libm),
        (
            "closest_hit_naive",
            sphere.closest_hit_naive(ray, range),
            libm,
        ),
        (
            "closest_hit_early_reject",
            sphere.closest_hit_early_reject(ray, range),
            libm,
        ),
        (
            "closest_hit_with::<Fast>",
            sphere.closest_hit_with::<Fast>(ray, range),
            normal_tolerance::<Fast>(),
        ),
    ];
    for (what, hit, tolerance) in variants {
        if let Some(hit) = hit {
            check_hit(what, case, ray, &hit, range, tolerance, distance);
        }
    }

    // 4.
    assert_eq!(
        sphere.any_hit(ray, range),
        robust.is_some(),
        "any_hit disagrees with closest_hit {robust:?} over {range:?} on {case:?}"
    );

    // 5: at most one span, never Full, sorted, finite, and its first end in
    // range is the closest hit.
    let mut spans = Spans::<1>::new();
    assert!(
        sphere.spans(ray, range, &mut spans).is_ok(),
        "a sphere's spans overflowed a list of one over {range:?} on {case:?}"
    );
    for span in spans.iter() {
        let (enter, exit) = (span.enter, span.exit);
        assert!(
            enter.t <= exit.t && enter.entering && !exit.entering,
            "span not sorted or mislabelled: {span:?} on {case:?}"
        );
        assert!(
            range.overlaps(enter.t, exit.t),
            "span {span:?} does not meet {range:?} on {case:?}"
        );
        check_crossing("spans (enter)", case, ray, &enter, libm, distance);
        check_crossing("spans (exit)", case, ray, &exit, libm, distance);
    }
    assert_eq!(
        spans.first_hit(range),
        robust,
        "the spans' first end in {range:?} is not the closest hit on {case:?}"
    );

    // 7: a secondary ray leaving along the outward normal from the offset
    // origin must not find the sphere again. (An offset origin beyond
    // MAX_COORD cannot make a ray, and is not checked.)
    if let Some(hit) = robust {
        let n = hit.normal;
        let origin = hit.offset_origin(ray, n);
        if let Ok(secondary) = Ray::new(origin, n) {
            let again = sphere.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray from offset origin {origin:?} along the normal hit again: \
                 {again:?}; first hit {hit:?} over {range:?} on {case:?}"
            );
        }
    }
}

/// Every check of the module docs on one decoded case.
fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let sphere = make_sphere(case);
    let (Some(ray), Some(sphere)) = (ray, sphere) else {
        return;
    };
    check_queries(case, &sphere, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &sphere, &ray, Interval::POSITIVE);
    }

    // 6: agreement with the reference over (0, +∞), for a sphere that the
    // conditioning tests can resolve (see RESOLVABLE).
    if max_abs(g.origin) + max_abs(g.centre) > RESOLVABLE * g.radius {
        return;
    }
    check_agreement(
        case,
        sphere.closest_hit(&ray, Interval::POSITIVE),
        g.reference(0.0, f64::INFINITY),
        f64::INFINITY,
        &conditioning_inputs(g),
        seed,
        reference_t::<SphereCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
