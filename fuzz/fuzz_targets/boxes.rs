//! Fuzz target `boxes`: every query of the axis-aligned box (`robust`,
//! `naive`, `any_hit`, spans), the conservative-culling promise, and
//! agreement of the closest hit with the f64 reference on well-conditioned
//! rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, the corners `min` and `max` of `Aabb::new`, `t_min`, `t_max`
//! as f32 bits. Structured mode reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the box: a centre at s·[−1, 1]³ (12 bytes) and per axis a half-size
//!    s·2^−j·[0, 1] (3 × (1 + 4) bytes), zero one time in eight (a flat box);
//! 3. a snap byte: when its high nibble is zero, bit 0 rounds the corners
//!    and bit 1 the origin to exact powers of two;
//! 4. the origin's mode (1 byte) and parameters (12 + 1 bytes): outside at
//!    centre + 2s·[−1, 1]³ (two modes in six), inside, exactly on a face,
//!    exactly on an edge, or far away at up to 2²⁰ box sizes;
//! 5. the direction's mode (1 byte) and parameters (12 + 1 bytes): aimed at a
//!    point in or around the box (two modes in seven), at a point of an
//!    edge, at a corner, axis-aligned (two components ±0), random with one
//!    component exactly ±0, or aimed and then one component scaled by
//!    2⁻³⁰…2⁻¹⁴⁹;
//! 6. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! On every valid ray and box, for the decoded range and for (0, +∞): the
//! hits of `closest_hit` and `closest_hit_naive` are in range, with finite
//! t and error, a unit axis normal, and `ray.at(t)` within `error` of the
//! box's surface; the robust normal faces the ray exactly when `entering`;
//! `any_hit` agrees with `closest_hit`; the span list holds at most one
//! sorted span that meets the range, its ends pass the same checks, and its
//! first end in range is the closest hit; a secondary ray from
//! `offset_origin` out along the normal misses the box. Over (0, +∞): if the
//! reference says the ray's own line (its f32 origin and unit direction)
//! meets the box, the robust query hits (the culling promise), and on rays
//! well-conditioned with a margin the closest hit agrees with the reference
//! for the user's direction.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{normal_tolerance, Aabb, AabbError, Interval, Ray, Solid, Spans, Surface, MAX_COORD};
use rayhit_fuzz::{
    aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode, make_ray, max_abs,
    position, position3, pow2, prescaled, seed, snap_pow2, Bytes,
};
use rayhit_reference::boxes::{self as reference, BoxCase};
use rayhit_reference::measure::{reference_t, Case as _};

/// Agreement is checked only for boxes at least 2⁻²⁰ of the scene's
/// coordinates across on every axis: a box thinner than the conditioning
/// test's own perturbation of the line (a flat box, or one a few ULP thick,
/// which the ±8-ULP moves of its corners also invert half the time) is
/// "well-conditioned" for a miss that the rounding of the direction alone
/// can turn into a hit. The fuzzer found one: a box 1 ULP thick in y and
/// flat in z, seen almost edge-on. (The sphere target's `RESOLVABLE`.)
const RESOLVABLE: f32 = 1_048_576.0;

/// A decoded input: the geometry as raw f32 values and the t range.
#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: BoxCase,
    range: Interval,
}

/// The conditioning inputs: the reference's order with the scale-free
/// direction prescaled.
fn conditioning_inputs(g: &BoxCase) -> [f32; 12] {
    let mut inputs = g.inputs();
    inputs[3..6].copy_from_slice(&prescaled(g.direction, 3));
    inputs
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        Case {
            geometry: BoxCase {
                origin: b.raw3(),
                direction: b.raw3(),
                min: b.raw3(),
                max: b.raw3(),
            },
            range: Interval::new(b.raw(), b.raw()),
        }
    } else {
        structured(&mut b)
    }
}

fn structured(b: &mut Bytes) -> Case {
    let scale = b.scale();
    let centre = b.signed3().map(|x| x * scale);
    let mut half = [0.0; 3];
    for h in half.iter_mut() {
        let j = b.byte();
        let u = b.unit();
        *h = if j.is_multiple_of(8) {
            0.0
        } else {
            scale * pow2(-i32::from(j / 8 % 24)) * u
        };
    }
    let mut min = position3([0, 1, 2].map(|i| centre[i] - half[i]));
    let mut max = position3([0, 1, 2].map(|i| centre[i] + half[i]));
    let snap_bits = b.byte();
    let snap = |bit: u8| snap_bits & 0xf0 == 0 && snap_bits & bit != 0;
    if snap(1) {
        min = min.map(snap_pow2);
        max = max.map(snap_pow2);
    }
    let size = (0..3)
        .map(|i| f64::from(max[i]) - f64::from(min[i]))
        .fold(0.0, f64::max);
    let size = if size > 0.0 { size } else { scale };
    let c = [0, 1, 2].map(|i| 0.5 * (f64::from(min[i]) + f64::from(max[i])));
    let pick = |x: f64, i: usize| if x < 0.0 { min[i] } else { max[i] };
    let within = |x: f64, i: usize| {
        position(f64::from(min[i]) + (0.5 * x + 0.5) * (f64::from(max[i]) - f64::from(min[i])))
    };

    let origin_mode = b.choice(6);
    let p = b.signed3();
    let k = b.byte();
    let axis = usize::from(k % 3);
    let mut origin = match origin_mode {
        2 => [0, 1, 2].map(|i| within(p[i], i)),
        3 => {
            let mut o = [0, 1, 2].map(|i| within(p[i], i));
            o[axis] = pick(p[axis], axis);
            o
        }
        4 => {
            let mut o = [0, 1, 2].map(|i| pick(p[i], i));
            o[axis] = within(p[axis], axis);
            o
        }
        5 => {
            let far = size * pow2(i32::from(k / 3 % 21));
            position3([0, 1, 2].map(|i| c[i] + far * p[i]))
        }
        _ => position3([0, 1, 2].map(|i| c[i] + 2.0 * size * p[i])),
    };
    if snap(2) {
        origin = origin.map(snap_pow2);
    }

    let direction_mode = b.choice(7);
    let w = b.signed3();
    let j = b.byte();
    let ja = usize::from(j % 3);
    let target_in = position3([0, 1, 2].map(|i| c[i] + 0.75 * size * w[i]));
    let direction = match direction_mode {
        0 | 1 => aim(origin, target_in),
        2 => {
            let mut t = [0, 1, 2].map(|i| pick(w[i], i));
            t[ja] = within(w[ja], ja);
            aim(origin, t)
        }
        3 => aim(origin, [0, 1, 2].map(|i| pick(w[i], i))),
        4 => {
            let zero = |x: f64| if x < 0.0 { -0.0 } else { 0.0 };
            let mut d = w.map(zero);
            d[ja] = if w[ja] < 0.0 { -1.0 } else { 1.0 };
            d
        }
        5 => {
            let mut d = w.map(|x| x as f32);
            d[ja] = if j & 128 != 0 { -0.0 } else { 0.0 };
            d
        }
        _ => {
            let mut d = aim(origin, target_in);
            d[ja] *= pow2(-30 - i32::from(j / 3 % 90)) as f32;
            d
        }
    };
    Case {
        geometry: BoxCase {
            origin,
            direction,
            min,
            max,
        },
        range: b.range(scale),
    }
}

/// `Aabb::new`, checking that it accepts exactly the documented domain and
/// names the first bad field otherwise.
fn make_box(case: &Case) -> Option<Aabb> {
    let g = &case.geometry;
    let (min, max) = (Vec3::from(g.min), Vec3::from(g.max));
    let expected = if !min.is_finite() {
        Some(AabbError::MinNotFinite)
    } else if !max.is_finite() {
        Some(AabbError::MaxNotFinite)
    } else if max_abs(g.min) > MAX_COORD || max_abs(g.max) > MAX_COORD {
        Some(AabbError::TooFar)
    } else if (0..3).any(|i| g.min[i] > g.max[i]) {
        Some(AabbError::Inverted)
    } else {
        None
    };
    let made = Aabb::new(min, max);
    assert_eq!(
        made.err(),
        expected,
        "Aabb::new gave the wrong verdict on {case:?}"
    );
    made.ok()
}

/// Checks of a face crossing beyond the generic ones: the normal is an axis.
fn check_axis_normal(what: &str, case: &Case, n: Vec3) {
    let zeros = n.to_array().iter().filter(|x| **x == 0.0).count();
    assert!(
        zeros == 2 && n.length() == 1.0,
        "{what}: normal {n:?} is not an axis on {case:?}"
    );
}

fn check_queries(case: &Case, aabb: &Aabb, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| reference::distance_to_surface(p, g.min, g.max);
    let tolerance = normal_tolerance::<Libm>();
    let hit = aabb.closest_hit(ray, range);
    let naive = aabb.closest_hit_naive(ray, range);
    for (what, h) in [("closest_hit", hit), ("closest_hit_naive", naive)] {
        if let Some(h) = h {
            check_hit(what, case, ray, &h, range, tolerance, distance);
            check_axis_normal(what, case, h.normal);
        }
    }
    if let Some(h) = hit {
        assert_eq!(
            h.normal.dot(ray.direction()) < 0.0,
            h.entering,
            "the normal does not face the ray exactly when entering: {h:?} on {case:?}"
        );
    }
    assert_eq!(
        aabb.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );

    let mut spans = Spans::<1>::new();
    assert!(
        aabb.spans(ray, range, &mut spans).is_ok(),
        "a box's spans overflowed a list of one on {case:?}"
    );
    for span in spans.iter() {
        assert!(
            span.enter.t <= span.exit.t && span.enter.entering && !span.exit.entering,
            "span not sorted or mislabelled: {span:?} on {case:?}"
        );
        assert!(
            range.overlaps(span.enter.t, span.exit.t),
            "span {span:?} does not meet {range:?} on {case:?}"
        );
        for end in [span.enter, span.exit] {
            check_crossing("spans", case, ray, &end, tolerance, distance);
            check_axis_normal("spans", case, end.normal);
        }
    }
    assert_eq!(
        spans.first_hit(range),
        hit,
        "the span's first end in {range:?} is not the closest hit on {case:?}"
    );

    // Out through the face that was hit, from the offset origin: no hit.
    if let Some(h) = hit {
        let out = h.normal;
        if let Ok(secondary) = Ray::new(h.offset_origin(ray, out), out) {
            let again = aabb.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray {secondary:?} hit again: {again:?}; first hit {h:?} on {case:?}"
            );
        }
    }
}

fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let aabb = make_box(case);
    let (Some(ray), Some(aabb)) = (ray, aabb) else {
        return;
    };
    check_queries(case, &aabb, &ray, case.range);
    if !is_positive(case.range) {
        check_queries(case, &aabb, &ray, Interval::POSITIVE);
    }

    // The culling promise, for the line the query sees.
    let hit = aabb.closest_hit(&ray, Interval::POSITIVE);
    let own = reference::closest_hit(
        ray.origin().to_array(),
        ray.direction().to_array(),
        g.min,
        g.max,
        0.0,
        f64::INFINITY,
    );
    assert!(
        own.is_none() || hit.is_some(),
        "a false miss: the reference hits the ray's own line at {own:?} on {case:?}"
    );

    // Agreement with the reference for the user's direction, for a box the
    // conditioning tests can resolve.
    let extent = (0..3)
        .map(|i| g.max[i] - g.min[i])
        .fold(f32::INFINITY, |m, x| if x < m { x } else { m });
    if max_abs(g.origin) + max_abs(g.max) + max_abs(g.min) > RESOLVABLE * extent {
        return;
    }
    // Nor when the unit direction has a component below the normal range:
    // `Ray::new` can only round it to a subnormal, with a relative error far
    // above u (the fuzzer found d_x = −6.5·10⁻⁴⁶ stored as −1.4·10⁻⁴⁵, which
    // over t = 10⁷ moves the line past a face at 10⁻³⁸), so the query's
    // line is not the user's to within the conditioning test's resolution.
    let d = ray.direction().to_array();
    if (0..3).any(|i| g.direction[i] != 0.0 && rayhit::math::abs(d[i]) < f32::MIN_POSITIVE) {
        return;
    }
    check_agreement(
        case,
        hit,
        g.reference(0.0, f64::INFINITY),
        f64::INFINITY,
        &conditioning_inputs(g),
        seed,
        reference_t::<BoxCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
