//! Fuzz target `instance`: affine instances of the cube (the oriented box)
//! and of the unit sphere (an ellipsoid): every query (`closest_hit`,
//! `any_hit`, spans), the constructor's verdicts, and agreement of the
//! oriented box with the f64 reference on well-conditioned rays.
//!
//! # Input
//!
//! Byte 0 selects the mode (see the crate docs); raw mode reads origin,
//! direction, the 9 entries of M (column-major), the translation c,
//! `t_min`, `t_max` as f32 bits. Structured mode reads, in order:
//!
//! 1. the scale s = 2^k, k in [−20, 40] (1 byte);
//! 2. the centre c at s·[−1, 1]³ (12 bytes);
//! 3. the map's mode (1 byte): a rotation (a quaternion from 16 bytes,
//!    normalised in f64) times half extents s·2^−j·u per axis (3 × 5
//!    bytes), or (one time in four) a general matrix s·[−1, 1]⁹ (36
//!    bytes); bit 7 negates a column (a mirror);
//! 4. the origin's mode and parameters (1 + 12 + 1 bytes): near the box at
//!    c + M·(2·p), inside (c + M·p), on a face, or far away at up to 2²⁰
//!    box sizes;
//! 5. the direction's mode and parameters (1 + 12 + 1 bytes): aimed at
//!    c + M·(0.75·q), at an edge, at a corner, along a column of M, random
//!    with one component ±0, or aimed with one component scaled by
//!    2⁻³⁰…2⁻¹⁴⁹;
//! 6. the t range ([`Bytes::range`]).
//!
//! # Invariants
//!
//! `Instance::new` names the first bad field of non-finite or too distant
//! input and never panics. On every valid ray and instance, for the decoded
//! range and for (0, +∞), for both objects: hits are in range, with finite
//! t and error, a unit normal (within `normal_tolerance`), and, for the
//! box, `ray.at(t)` within `error` of the exact parallelepiped's surface
//! (for the ellipsoid, of its surface when κ ≤ 16 and the bound is below
//! 10⁻³ of the shortest half-axis, where the reference's foot-point
//! distance is reliable); `any_hit` agrees with `closest_hit`;
//! the box's span list holds at most one sorted span that meets the range,
//! its ends pass the same checks, and its first end in range is the
//! closest hit; a secondary ray from `offset_origin` out along the normal
//! misses the box. Over (0, +∞), on rays well-conditioned with a margin
//! and not within 10⁻⁵ of an edge (`edge_clearance`), for boxes with
//! κ_F ≤ 16, the box's closest hit agrees with the reference.

#![no_main]

use libfuzzer_sys::fuzz_target;
use rayhit::glam::{Mat3, Vec3};
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Aabb, Instance, InstanceError, Interval, Ray, Solid, Spans, Sphere, Surface,
    MAX_COORD,
};
use rayhit_fuzz::{
    aim, check_agreement, check_crossing, check_hit, is_positive, is_raw_mode, make_ray, max_abs,
    pow2, prescaled, seed, Bytes,
};
use rayhit_reference::instance::{
    self as reference, box_distance_to_surface, ellipsoid_distance_to_surface, OrientedBoxCase,
};
use rayhit_reference::measure::{reference_t, Case as _};

/// Agreement is checked only for boxes whose smallest half-axis is at
/// least 2⁻²⁰ of the scene's coordinates (the box target's `RESOLVABLE`):
/// thinner boxes are below the conditioning test's own resolution.
const RESOLVABLE: f64 = 1_048_576.0;

#[derive(Clone, Copy, Debug)]
struct Case {
    geometry: OrientedBoxCase,
    range: Interval,
}

fn conditioning_inputs(g: &OrientedBoxCase) -> [f32; 18] {
    let mut inputs = g.inputs();
    inputs[3..6].copy_from_slice(&prescaled(g.direction, 3));
    inputs
}

fn decode(data: &[u8]) -> Case {
    let mut b = Bytes::new(data);
    if is_raw_mode(b.byte()) {
        let origin = b.raw3();
        let direction = b.raw3();
        let mut linear = [0.0; 9];
        for v in linear.iter_mut() {
            *v = b.raw();
        }
        Case {
            geometry: OrientedBoxCase {
                origin,
                direction,
                linear,
                translation: b.raw3(),
            },
            range: Interval::new(b.raw(), b.raw()),
        }
    } else {
        structured(&mut b)
    }
}

/// Rows of M (f64) times v.
fn apply(m: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

fn structured(b: &mut Bytes) -> Case {
    let scale = b.scale();
    let centre = b.signed3().map(|x| x * scale);
    let mode = b.byte();
    let mut m = [[0.0f64; 3]; 3];
    if mode.is_multiple_of(4) {
        for row in m.iter_mut() {
            for v in row.iter_mut() {
                *v = scale * b.signed();
            }
        }
    } else {
        let q = [b.signed(), b.signed(), b.signed(), b.signed()];
        let l = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        let [x, y, z, w] = if l > 1e-3 {
            q.map(|v| v / l)
        } else {
            [0.0, 0.0, 0.0, 1.0]
        };
        let rot = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - w * z),
                2.0 * (x * z + w * y),
            ],
            [
                2.0 * (x * y + w * z),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - w * x),
            ],
            [
                2.0 * (x * z - w * y),
                2.0 * (y * z + w * x),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        let mut h = [0.0; 3];
        for hj in h.iter_mut() {
            let j = b.byte();
            *hj = scale * pow2(-i32::from(j % 24)) * (0.01 + b.unit());
        }
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = rot[i][j] * h[j];
            }
        }
    }
    if mode & 128 != 0 {
        let j = usize::from(mode / 4 % 3);
        for row in m.iter_mut() {
            row[j] = -row[j];
        }
    }
    let mut linear = [0.0f32; 9];
    for j in 0..3 {
        for i in 0..3 {
            linear[3 * j + i] = m[i][j] as f32;
        }
    }
    let clamp = |x: f64| (x as f32).clamp(-MAX_COORD, MAX_COORD);
    let translation = centre.map(clamp);
    let at = |p: [f64; 3]| {
        let l = apply(&m, p);
        [0, 1, 2].map(|i| clamp(centre[i] + l[i]))
    };
    let size = m
        .iter()
        .flatten()
        .map(|v| v.abs())
        .fold(0.0, f64::max)
        .max(scale * 1e-6);
    let pm = |x: f64| if x < 0.0 { -1.0 } else { 1.0 };

    let origin_mode = b.choice(5);
    let p = b.signed3();
    let k = b.byte();
    let axis = usize::from(k % 3);
    let origin = match origin_mode {
        1 => at(p),
        2 => {
            let mut p = p;
            p[axis] = pm(p[axis]);
            at(p)
        }
        3 => {
            let far = size * pow2(i32::from(k / 3 % 21));
            [0, 1, 2].map(|i| clamp(centre[i] + far * p[i]))
        }
        _ => at(p.map(|x| 2.0 * x)),
    };

    let direction_mode = b.choice(7);
    let w = b.signed3();
    let j = b.byte();
    let ja = usize::from(j % 3);
    let direction = match direction_mode {
        2 => {
            let mut q = w.map(pm);
            q[ja] = w[ja];
            aim(origin, at(q))
        }
        3 => aim(origin, at(w.map(pm))),
        4 => [0, 1, 2].map(|i| pm(w[0]) as f32 * linear[3 * ja + i]),
        5 => {
            let mut d = w.map(|x| x as f32);
            d[ja] = if j & 128 != 0 { -0.0 } else { 0.0 };
            d
        }
        6 => {
            let mut d = aim(origin, at(w.map(|x| 0.75 * x)));
            d[ja] *= pow2(-30 - i32::from(j / 3 % 90)) as f32;
            d
        }
        _ => aim(origin, at(w.map(|x| 0.75 * x))),
    };
    Case {
        geometry: OrientedBoxCase {
            origin,
            direction,
            linear,
            translation,
        },
        range: b.range(scale),
    }
}

/// `Instance::new`, checking the verdicts that can be predicted exactly
/// (the first bad field of non-finite or too distant input).
fn make<S: Copy>(case: &Case, shape: S) -> Option<Instance<S>> {
    let g = &case.geometry;
    let m = Mat3::from_cols_array(&g.linear);
    let c = Vec3::from(g.translation);
    let expected = if !g.linear.iter().all(|v| v.is_finite()) {
        Some(InstanceError::LinearNotFinite)
    } else if !c.is_finite() {
        Some(InstanceError::TranslationNotFinite)
    } else if max_abs(g.translation) > MAX_COORD {
        Some(InstanceError::TranslationTooFar)
    } else {
        None
    };
    let made = Instance::new(shape, m, c);
    if let Some(e) = expected {
        assert_eq!(made.err(), Some(e), "wrong verdict on {case:?}");
    }
    made.ok()
}

/// The Frobenius condition number of M, in f64.
fn condition(g: &OrientedBoxCase) -> f64 {
    reference::condition_number(g.linear)
}

/// The shortest column of M (a half-axis of the box), in f64.
fn smallest_axis(g: &OrientedBoxCase) -> f64 {
    (0..3)
        .map(|j| {
            let c = &g.linear[3 * j..3 * j + 3];
            c.iter().map(|v| f64::from(*v).powi(2)).sum::<f64>().sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

fn check_box(case: &Case, b: &Instance<Aabb>, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let distance = |p: [f64; 3]| box_distance_to_surface(p, g.linear, g.translation);
    let tolerance = normal_tolerance::<Libm>();
    let hit = b.closest_hit(ray, range);
    if let Some(h) = hit {
        check_hit("box closest_hit", case, ray, &h, range, tolerance, distance);
    }
    assert_eq!(
        b.any_hit(ray, range),
        hit.is_some(),
        "any_hit disagrees with closest_hit {hit:?} over {range:?} on {case:?}"
    );
    let mut spans = Spans::<1>::new();
    assert!(
        b.spans(ray, range, &mut spans).is_ok(),
        "an oriented box's spans overflowed a list of one on {case:?}"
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
        }
    }
    assert_eq!(
        spans.first_hit(range).map(|h| h.t),
        hit.map(|h| h.t),
        "the span's first end in {range:?} is not the closest hit on {case:?}"
    );
    if let Some(h) = hit {
        let out = h.normal;
        if let Ok(secondary) = Ray::new(h.offset_origin(ray, out), out) {
            let again = b.closest_hit(&secondary, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "secondary ray {secondary:?} hit again: {again:?}; first hit {h:?} on {case:?}"
            );
        }
    }
}

fn check_ellipsoid(case: &Case, e: &Instance<Sphere>, ray: &Ray, range: Interval) {
    let g = &case.geometry;
    let tolerance = normal_tolerance::<Libm>();
    let hit = e.closest_hit(ray, range);
    let smallest = smallest_axis(g);
    if let Some(h) = hit {
        // The reference's foot-point distance is reliable for a
        // well-conditioned M and a point near the surface; a hit point far
        // inside (beyond D/r = 10¹², `ray.at(t)` rounds by more than the
        // ellipsoid's size) would get only the coarse bound, no distance.
        let reliable = condition(g) <= 16.0 && f64::from(h.error) <= 1e-3 * smallest;
        let distance = |p: [f64; 3]| {
            if reliable {
                ellipsoid_distance_to_surface(p, g.linear, g.translation, [0.0; 3], 1.0)
            } else {
                0.0
            }
        };
        check_hit(
            "ellipsoid closest_hit",
            case,
            ray,
            &h,
            range,
            tolerance,
            distance,
        );
    }
    assert_eq!(
        e.any_hit(ray, range),
        hit.is_some(),
        "ellipsoid any_hit disagrees with closest_hit {hit:?} on {case:?}"
    );
    let mut spans = Spans::<1>::new();
    assert!(e.spans(ray, range, &mut spans).is_ok());
    for span in spans.iter() {
        assert!(span.enter.t <= span.exit.t, "{span:?} on {case:?}");
    }
}

fn check(case: &Case, seed: u64) {
    let g = &case.geometry;
    let ray = make_ray(case, g.origin, g.direction);
    let cube = Aabb::new(Vec3::NEG_ONE, Vec3::ONE).expect("the cube");
    let ball = Sphere::new(Vec3::ZERO, 1.0).expect("the unit sphere");
    let (Some(ray), Some(b), Some(e)) = (ray, make(case, cube), make(case, ball)) else {
        return;
    };
    let bounds = b.bounds();
    assert!(
        bounds.min.is_finite() && bounds.max.is_finite(),
        "{bounds:?} on {case:?}"
    );
    for range in [case.range, Interval::POSITIVE] {
        check_box(case, &b, &ray, range);
        check_ellipsoid(case, &e, &ray, range);
        if is_positive(case.range) {
            break;
        }
    }

    // Agreement with the reference, for a box the conditioning test can
    // resolve and a direction whose unit vector has no subnormal component
    // (as in the box target).
    let smallest = smallest_axis(g);
    let reach = f64::from(max_abs(g.origin)) + f64::from(max_abs(g.translation));
    // And for a well-shaped box (κ_F ≤ 16): a sheared box has sliver
    // corners, and the fuzzer found rays (κ = 873) missing one by less
    // than `Ray::new`'s rounding of the direction moves the line there,
    // that 96 random perturbations never turned into hits (the core was
    // right for its own f32 line: t to 0.2 ULP of the reference's).
    if reach > RESOLVABLE * smallest || condition(g) > 16.0 {
        return;
    }
    // Nor for a line within 10⁻⁵ of an edge (relative to the object
    // coordinates): the fuzzer found a corner-grazing miss, by 2.5·10⁻⁸,
    // that 96 random perturbations never turned into a hit, while the
    // transform's rounding (≈ u of the object coordinates) did.
    if reference::edge_clearance(g) < 1e-5 {
        return;
    }
    let d = ray.direction().to_array();
    if (0..3).any(|i| g.direction[i] != 0.0 && rayhit::math::abs(d[i]) < f32::MIN_POSITIVE) {
        return;
    }
    let hit = b.closest_hit(&ray, Interval::POSITIVE);
    check_agreement(
        case,
        hit,
        g.reference(0.0, f64::INFINITY),
        f64::INFINITY,
        &conditioning_inputs(g),
        seed,
        reference_t::<OrientedBoxCase>,
    );
}

fuzz_target!(|data: &[u8]| {
    check(&decode(data), seed(data));
});
