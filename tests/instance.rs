//! Affine instances against the f64 reference: the oriented box at every
//! scale (the box's bars), its hard cases, an ellipsoid (a sphere
//! instance), normals against the exact inverse transpose, spans, error
//! bounds, the identity instance against the bare shape, and bad input.
#![cfg(all(feature = "instance", feature = "box", feature = "sphere"))]

mod common;

use common::{closest_ts, per_scale, point_f64, ray_of, show, unit_defect, PerScale, SCALES};
use rayhit::glam::{Mat3, Quat, Vec3};
use rayhit::instance::{MAX_CONDITION, MAX_SCALE};
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Aabb, Full, Hit, Instance, InstanceError, Interval, OrientedBox, Ray, Solid,
    Spans, Sphere, Surface, MAX_COORD,
};
use rayhit_reference::instance::{
    self as reference, box_distance_to_surface, ellipsoid_distance_to_surface, EllipsoidCase,
    Object, OrientedBoxCase, HARD_KINDS,
};
use rayhit_reference::measure::{samples, truths, Truth};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use std::sync::OnceLock;

/// Rays per scale: as many as the box's tests (10⁵, so that the 10⁻⁵ bar
/// means something).
const RAYS: usize = common::RAYS;

fn cube() -> Aabb {
    Aabb::new(Vec3::NEG_ONE, Vec3::ONE).unwrap()
}

fn box_case(c: &OrientedBoxCase) -> (OrientedBox, Ray) {
    let m = Mat3::from_cols_array(&c.linear);
    let b = Instance::new(cube(), m, Vec3::from(c.translation)).expect("valid instance");
    (b, ray_of(c.origin, c.direction))
}

fn ellipsoid_case(c: &EllipsoidCase) -> (Instance<Sphere>, Ray) {
    let p = &c.placed;
    let s = Sphere::new(Vec3::from(c.centre), c.radius).unwrap();
    let e = Instance::new(
        s,
        Mat3::from_cols_array(&p.linear),
        Vec3::from(p.translation),
    )
    .expect("valid instance");
    (e, ray_of(p.origin, p.direction))
}

fn distribution(scale: f64) -> &'static (Vec<OrientedBoxCase>, Vec<Truth>) {
    static CACHE: PerScale<OrientedBoxCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = reference::oriented_box_cases(scale, RAYS, 7000 + k);
        let truth = truths(&cases, 8000 + k);
        (cases, truth)
    })
}

fn hard() -> &'static (Vec<OrientedBoxCase>, Vec<Truth>) {
    static CACHE: OnceLock<(Vec<OrientedBoxCase>, Vec<Truth>)> = OnceLock::new();
    CACHE.get_or_init(|| {
        let cases = reference::oriented_box_hard_cases(10 * 5_000, 7100);
        let truth = truths(&cases, 7200);
        (cases, truth)
    })
}

fn robust(b: &OrientedBox, r: &Ray, range: Interval) -> Option<Hit> {
    b.closest_hit(r, range)
}

/// The bars of the issue for the box (DESIGN.md): p99 ≤ 4 ULP at every
/// scale; wrong classification ≤ 10⁻⁵ up to D/r = 10⁴, ≤ 10⁻⁴ at 10⁶.
#[test]
fn oriented_box_meets_the_box_bars_at_every_scale() {
    let mut failed = Vec::new();
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let s = Stats::from_samples(&samples(truth, &closest_ts(cases, box_case, robust)));
        show("oriented_box robust", scale, &s);
        let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
        if s.p99_ulp > 4.0 || s.wrong_class_rate > wrong_bar {
            failed.push((scale, s.p99_ulp, s.wrong_class_rate));
        }
        assert!(
            s.hit_rate > 0.2 && s.hit_rate < 0.8,
            "hit rate {}",
            s.hit_rate
        );
    }
    assert!(
        failed.is_empty(),
        "bars missed (scale, p99, wrong): {failed:?}"
    );
}

/// The hard cases by kind: measured; the well-conditioned rays of every
/// kind meet the distributions' p99 bar and a 10⁻⁴ wrong-class rate.
#[test]
fn hard_cases_stay_accurate() {
    let (cases, truth) = hard();
    let t32 = closest_ts(cases, box_case, robust);
    let n = HARD_KINDS.len();
    for (k, kind) in HARD_KINDS.iter().enumerate() {
        let idx: Vec<usize> = (0..cases.len()).filter(|i| i % n == k).collect();
        let tr: Vec<Truth> = idx.iter().map(|&i| truth[i]).collect();
        let t: Vec<Option<f32>> = idx.iter().map(|&i| t32[i]).collect();
        let s = Stats::from_samples(&samples(&tr, &t));
        show(kind, 0.0, &s);
        if s.ill_conditioned_rate < 1.0 {
            assert!(s.p99_ulp <= 4.0, "{kind}: p99 {}", s.p99_ulp);
            assert!(s.wrong_class_rate <= 1e-4, "{kind}: {}", s.wrong_class_rate);
        }
    }
}

/// Every hit on the distributions and the hard cases: t in range and
/// finite, a unit normal (within `normal_tolerance`), the normal facing the
/// ray exactly when entering, and `ray.at(t)` within `hit.error` of the
/// exact parallelepiped's surface (distance in f64).
#[test]
fn error_bounds_cover_the_hit_point() {
    let mut all: Vec<&OrientedBoxCase> = SCALES
        .iter()
        .flat_map(|&s| distribution(s).0.iter().take(20_000))
        .collect();
    all.extend(hard().0.iter());
    let tol = f64::from(normal_tolerance::<Libm>());
    let mut checked = 0;
    for c in all {
        let (b, r) = box_case(c);
        for range in [Interval::POSITIVE, Interval::ALL] {
            let Some(hit) = b.closest_hit(&r, range) else {
                continue;
            };
            assert!(range.contains(hit.t) && hit.t.is_finite(), "{c:?}");
            assert!(unit_defect(hit.normal) <= tol, "{hit:?}");
            let d = box_distance_to_surface(point_f64(&r, &hit), c.linear, c.translation);
            assert!(
                d <= f64::from(hit.error) && hit.error.is_finite(),
                "{d} from the surface, bound {} ({c:?})",
                hit.error
            );
            checked += 1;
        }
    }
    assert!(checked > 50_000, "only {checked}");
}

/// The normal of the oriented box is a face's: normalise(M⁻ᵀ·(±eᵢ)) with
/// the exact (f64) inverse, for the face the core chose (the one nearest
/// its normal), to within 16u per component: the stored inverse is within
/// a few u of exact (refined) and the normalisation adds 6u. At an edge or
/// a corner the core and the reference may choose different faces (both
/// are right there): counted and reported, and rare. `entering` agrees
/// with the reference on every well-conditioned ray.
#[test]
fn normals_are_the_exact_inverse_transpose_and_entering_agrees() {
    let mut worst = 0.0f64;
    for scale in SCALES {
        let (mut other_face, mut n) = (0, 0);
        let (cases, truth) = distribution(scale);
        for (c, t) in cases.iter().zip(truth).take(30_000) {
            let (b, r) = box_case(c);
            let (Some(hit), Some(want)) = (b.closest_hit(&r, Interval::POSITIVE), t.hit) else {
                continue;
            };
            if t.ill_conditioned {
                continue;
            }
            n += 1;
            assert_eq!(hit.entering, want.entering, "{c:?}");
            let got = hit.normal.to_array().map(f64::from);
            let err = |w: [f64; 3]| (0..3).map(|i| (got[i] - w[i]).abs()).fold(0.0, f64::max);
            let faces = (0..6).map(|k| {
                let mut e = [0.0; 3];
                e[k / 2] = if k % 2 == 0 { -1.0 } else { 1.0 };
                reference::world_normal(c.linear, e)
            });
            let best = faces.map(err).fold(f64::INFINITY, f64::min);
            worst = worst.max(best);
            if err(want.normal) > 1e-3 {
                other_face += 1;
            }
        }
        eprintln!("D/r = {scale:e}: {other_face} of {n} hits on another face than the reference's");
        // The face at an edge is decided by the ray's own f32 line, which
        // `Ray::new`'s rounding of the direction moves by ~u·D: at D/r ≤ 10²
        // that is within 10⁻⁵ of the box size, so the faces agree.
        if scale <= 1e2 {
            assert!(other_face as f64 <= 1e-3 * n as f64, "{other_face} of {n}");
        }
    }
    eprintln!("normal: worst component error {worst:e} against the chosen face's exact normal");
    assert!(worst <= 16.0 * f64::from(f32::EPSILON) / 2.0, "{worst}");
}

/// Non-uniform scale with a shear: the normal against the exact inverse
/// transpose of the object normal, and the mirror's normals outward.
#[test]
fn non_uniform_shear_and_mirror_normals() {
    let m = Mat3::from_cols(
        Vec3::new(3.0, 0.5, 0.0),
        Vec3::new(0.25, 1.0, -0.75),
        Vec3::new(0.0, 0.125, 0.5),
    );
    let tol = 64.0 * f64::from(f32::EPSILON) / 2.0;
    for mirror in [false, true] {
        let m = if mirror {
            Mat3::from_cols(-m.x_axis, m.y_axis, m.z_axis)
        } else {
            m
        };
        let c = Vec3::new(1.0, -2.0, 3.0);
        let b = Instance::new(cube(), m, c).unwrap();
        let ball = Instance::new(Sphere::new(Vec3::ZERO, 1.0).unwrap(), m, c).unwrap();
        let cols = m.to_cols_array();
        let mut n_hits = 0;
        for k in 0..2000 {
            let a = k as f32 * 0.618_034;
            let origin = c + 20.0 * Vec3::new(a.cos(), a.sin(), (3.0 * a).sin());
            let target =
                c + m * (0.5 * Vec3::new((5.0 * a).sin(), (7.0 * a).cos(), (2.0 * a).sin()));
            let r = Ray::new(origin, target - origin).unwrap();
            let o = origin.to_array();
            let d = (target - origin).to_array();
            if let Some(h) = b.closest_hit(&r, Interval::POSITIVE) {
                let want = reference::closest_hit(
                    o,
                    d,
                    cols,
                    c.to_array(),
                    Object::Cube,
                    0.0,
                    f64::INFINITY,
                )
                .expect("the reference hits too");
                let n = h.normal.to_array().map(f64::from);
                let e = (0..3)
                    .map(|i| (n[i] - want.normal[i]).abs())
                    .fold(0.0, f64::max);
                assert!(e <= tol, "{e} {h:?} {want:?}");
                assert!(h.entering && h.normal.dot(r.direction()) < 0.0);
                n_hits += 1;
            }
            let h = ball
                .closest_hit(&r, Interval::POSITIVE)
                .expect("aimed inside");
            let want = reference::closest_hit(
                o,
                d,
                cols,
                c.to_array(),
                Object::Sphere([0.0; 3], 1.0),
                0.0,
                f64::INFINITY,
            )
            .unwrap();
            // The sphere's own normal is (p′ − k)/ρ, carrying the object hit
            // point's rounding, a few u of |o′| ≤ ‖M⁻¹‖·|w| ≈ 4·5 here, then
            // M⁻ᵀ (κ_F ≈ 12): 4u·20·12/ρ ≈ 1000u is the bound asserted.
            let n = h.normal.to_array().map(f64::from);
            let e = (0..3)
                .map(|i| (n[i] - want.normal[i]).abs())
                .fold(0.0, f64::max);
            assert!(e <= 1000.0 * f64::from(f32::EPSILON) / 2.0, "{e}");
            assert!(
                h.entering && h.normal.dot(r.direction()) < 0.0,
                "mirror {mirror}"
            );
            assert!(ulp_error(h.t, want.t) <= 8.0, "{} vs {}", h.t, want.t);
        }
        assert!(n_hits > 1500, "{n_hits}");
    }
}

/// The ellipsoid (a sphere instance) against the reference at every scale.
#[test]
fn ellipsoid_against_the_reference() {
    let tol = f64::from(normal_tolerance::<Libm>());
    for (k, scale) in SCALES.into_iter().enumerate() {
        let cases = reference::ellipsoid_cases(scale, 20_000, 9000 + k as u64);
        let truth = truths(&cases, 9100 + k as u64);
        let s = Stats::from_samples(&samples(
            &truth,
            &closest_ts(&cases, ellipsoid_case, |e, r, range| {
                e.closest_hit(r, range)
            }),
        ));
        show("ellipsoid", scale, &s);
        assert!(s.p99_ulp <= 4.0, "ellipsoid p99 {} at {scale}", s.p99_ulp);
        assert!(
            s.wrong_class_rate <= 1e-4,
            "ellipsoid wrong {}",
            s.wrong_class_rate
        );
        for c in cases.iter().take(5000) {
            let (e, r) = ellipsoid_case(c);
            if let Some(h) = e.closest_hit(&r, Interval::POSITIVE) {
                assert!(unit_defect(h.normal) <= tol);
                let p = &c.placed;
                let d = ellipsoid_distance_to_surface(
                    point_f64(&r, &h),
                    p.linear,
                    p.translation,
                    c.centre,
                    c.radius,
                );
                assert!(d <= f64::from(h.error), "{d} > {} on {c:?}", h.error);
            }
        }
    }
}

/// Spans of the oriented box: one sorted span, its ends against the
/// reference's (p99 ≤ 4 ULP on well-conditioned rays), its first end in
/// range the closest hit; `any_hit` is the same decision.
#[test]
fn spans_and_any_hit_agree() {
    let mut errors = Vec::new();
    let mut sets: Vec<&(Vec<OrientedBoxCase>, Vec<Truth>)> =
        SCALES.iter().map(|&s| distribution(s)).collect();
    sets.push(hard());
    for (cases, truth) in sets {
        let mut wrong = 0;
        let mut n = 0;
        for (c, t) in cases.iter().zip(truth).take(30_000) {
            let (b, r) = box_case(c);
            let hit = b.closest_hit(&r, Interval::POSITIVE);
            assert_eq!(b.any_hit(&r, Interval::POSITIVE), hit.is_some(), "{c:?}");
            let mut spans = Spans::<1>::new();
            b.spans(&r, Interval::ALL, &mut spans).unwrap();
            if let Some(s) = spans.first() {
                assert!(s.enter.entering && !s.exit.entering && s.enter.t <= s.exit.t);
            }
            let mut ahead = Spans::<1>::new();
            b.spans(&r, Interval::POSITIVE, &mut ahead).unwrap();
            if let (Some(a), Some(h)) = (ahead.first_hit(Interval::POSITIVE), hit) {
                assert_eq!(a.t, h.t, "{c:?}");
            }
            if t.ill_conditioned {
                continue;
            }
            n += 1;
            let want = reference::spans(
                c.origin,
                c.direction,
                c.linear,
                c.translation,
                Object::Cube,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            if spans.len() != want.len() {
                wrong += 1;
            }
            if let (Some(got), Some(want)) = (spans.first(), want.first()) {
                errors.push(ulp_error(got.enter.t, want.t_enter));
                errors.push(ulp_error(got.exit.t, want.t_exit));
            }
        }
        assert!(
            wrong as f64 <= 1e-4 * n as f64 + 1.0,
            "{wrong} of {n} spans missing or extra"
        );
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    eprintln!("span ends: {} p99 {p99:.2}", errors.len());
    assert!(p99 <= 4.0, "span ends p99 {p99}");
}

/// The identity instance against the bare shape: X = I exactly, but the
/// origin is moved to the line's point nearest c = 0 (step 1) and d is
/// renormalised (≤ 1 u a component) with L = |d| within 1.5 u of 1, so the
/// instance is not bit-identical. The move changes the shape's own
/// rounding: for the box t = t₀ + s/L carries about 3 roundings more than
/// the bare (face − oᵢ)/dᵢ, so at most 4 ULP; for the sphere the
/// direction's renormalisation turns the ray by ≤ 2u, which moves t by
/// ≤ 4/cos θ ULP at incidence θ, so 4 + 4/cos θ ULP. Normals: the box's
/// are the same axis; the sphere's come from the hit point, whose rounding
/// (≤ 3u·|p|, |p| ≤ 6 here) over r = 0.75 moves them by ≤ 8·10⁻⁶, plus
/// the t difference over r. Hit/miss agree on all these rays.
#[test]
fn identity_instance_is_the_bare_shape() {
    let bare = Aabb::new(Vec3::new(-1.0, -0.5, 2.0), Vec3::new(1.0, 0.5, 3.0)).unwrap();
    let id = Instance::new(bare, Mat3::IDENTITY, Vec3::ZERO).unwrap();
    let ball = Sphere::new(Vec3::new(0.0, 0.0, 2.5), 0.75).unwrap();
    let id_ball = Instance::new(ball, Mat3::IDENTITY, Vec3::ZERO).unwrap();
    let (mut same, mut n, mut worst_box) = (0, 0, 0.0f64);
    for k in 0..20_000 {
        let a = k as f32 * 0.618_034;
        let origin = Vec3::new(3.0 * a.sin(), 2.0 * (1.3 * a).cos(), -5.0 + (0.7 * a).sin());
        let target = Vec3::new(1.2 * (2.1 * a).sin(), 0.7 * (3.3 * a).cos(), 2.5);
        let r = Ray::new(origin, target - origin).unwrap();
        for (is_box, x, y) in [
            (
                true,
                bare.closest_hit(&r, Interval::POSITIVE),
                id.closest_hit(&r, Interval::POSITIVE),
            ),
            (
                false,
                ball.closest_hit(&r, Interval::POSITIVE),
                id_ball.closest_hit(&r, Interval::POSITIVE),
            ),
        ] {
            assert_eq!(x.is_some(), y.is_some(), "{r:?}");
            let (Some(x), Some(y)) = (x, y) else { continue };
            let ulps = ulp_error(y.t, f64::from(x.t));
            assert_eq!(x.entering, y.entering);
            if is_box {
                worst_box = worst_box.max(ulps);
                assert!(ulps <= 4.0, "{ulps} ULP: {x:?} {y:?}");
                assert_eq!(x.normal, y.normal);
            } else {
                let cos = f64::from(x.normal.dot(r.direction()).abs());
                assert!(
                    ulps <= 4.0 + 4.0 / cos,
                    "{ulps} ULP at cos {cos}: {x:?} {y:?}"
                );
                let dn = (x.normal - y.normal).abs().max_element();
                assert!(dn <= 8e-6 + (x.t - y.t).abs() / 0.75, "{dn}");
            }
            same += usize::from(x.t == y.t);
            n += 1;
        }
    }
    eprintln!("identity: {same} of {n} hits bit-identical in t; box worst {worst_box} ULP");
    assert!(n > 10_000);
}

/// Rays with huge, tiny and zero direction components, origins far away
/// (through step 3's move of the object origin), and NaN/∞ ranges.
#[test]
fn extreme_rays_and_ranges() {
    let b = Instance::oriented_box(
        Vec3::new(1.0, 2.0, 3.0),
        Vec3::new(0.5, 1.0, 2.0),
        Quat::from_rotation_y(0.3),
    )
    .unwrap();
    let c = Vec3::new(1.0, 2.0, 3.0);
    for d in [
        Vec3::new(1e-30, 1e-30, 1.0),
        Vec3::new(0.0, -0.0, 1.0),
        Vec3::new(f32::from_bits(1), 0.0, 1e-38),
        Vec3::new(3e38, 1e38, 2e38),
    ] {
        // The unit direction as rayhit normalises it (glam's underflows).
        let o = c - Ray::new(Vec3::ZERO, d).unwrap().direction() * 50.0;
        let r = Ray::new(o, d).unwrap();
        let h = b
            .closest_hit(&r, Interval::POSITIVE)
            .expect("through the centre");
        assert!(
            h.t.is_finite() && h.t > 40.0 && h.t < 50.0 && h.error.is_finite(),
            "{d} {o} {h:?}"
        );
        assert!(unit_defect(h.normal) <= f64::from(normal_tolerance::<Libm>()));
    }
    // A tiny box (scale 2⁻²⁰) seen from 10¹² away: its object origin is far
    // beyond MAX_COORD, so step 3 moves it; the hit is still found.
    let tiny = Instance::new(
        cube(),
        Mat3::from_diagonal(Vec3::splat(1.0 / 1_048_576.0)),
        Vec3::ZERO,
    )
    .unwrap();
    let r = Ray::new(Vec3::new(0.0, 0.0, -MAX_COORD), Vec3::Z).unwrap();
    let h = tiny
        .closest_hit(&r, Interval::POSITIVE)
        .expect("straight at it");
    assert!((h.t - MAX_COORD).abs() <= MAX_COORD * 1e-6, "{}", h.t);
    let miss = Ray::new(Vec3::new(1.0, 0.0, -MAX_COORD), Vec3::Z).unwrap();
    assert!(tiny.closest_hit(&miss, Interval::POSITIVE).is_none());
    // Ranges.
    let r = Ray::new(c - Vec3::Z * 10.0, Vec3::Z).unwrap();
    for range in [
        Interval::new(f32::NAN, 100.0),
        Interval::new(0.0, f32::NAN),
        Interval::new(5.0, 5.0),
        Interval::new(100.0, 200.0),
        Interval::new(f32::INFINITY, f32::INFINITY),
    ] {
        assert!(b.closest_hit(&r, range).is_none(), "{range:?}");
        assert!(!b.any_hit(&r, range));
        let mut s = Spans::<1>::new();
        b.spans(&r, range, &mut s).unwrap();
        if range.min.is_nan() || range.max.is_nan() || range.min >= range.max {
            assert!(s.is_empty());
        }
    }
    // From inside: the exit; a range starting between the faces.
    let h = b
        .closest_hit(&r, Interval::new(10.0, f32::INFINITY))
        .unwrap();
    assert!(!h.entering && h.t > 10.0);
    let h = b.closest_hit(&r, Interval::ALL).unwrap();
    assert!(h.entering && h.t < 10.0);
}

/// Spans: the capacity is respected, and ends are unclipped.
#[test]
fn spans_respect_the_range_and_the_capacity() {
    let b = Instance::oriented_box(Vec3::new(0.0, 0.0, 5.0), Vec3::ONE, Quat::IDENTITY).unwrap();
    let r = Ray::new(Vec3::ZERO, Vec3::Z).unwrap();
    let mut none = Spans::<0>::new();
    assert_eq!(b.spans(&r, Interval::POSITIVE, &mut none), Err(Full));
    let mut one = Spans::<1>::new();
    b.spans(&r, Interval::new(4.5, 5.0), &mut one).unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (4.0, 6.0));
    assert_eq!(
        (one[0].enter.normal, one[0].exit.normal),
        (-Vec3::Z, Vec3::Z)
    );
    b.spans(&r, Interval::new(6.0, 9.0), &mut one).unwrap();
    assert!(one.is_empty());
    let t = |range| b.closest_hit(&r, range).map(|h| (h.t, h.entering));
    assert_eq!(t(Interval::POSITIVE), Some((4.0, true)));
    assert_eq!(t(Interval::new(4.0, 100.0)), Some((6.0, false)));
    assert_eq!(t(Interval::new(6.0, 100.0)), None);
}

/// Bounds contain the transformed object, and are tight for a box.
#[test]
fn bounds_are_conservative() {
    let q = Quat::from_euler(rayhit::glam::EulerRot::XYZ, 0.3, -1.1, 2.0);
    let b =
        Instance::oriented_box(Vec3::new(10.0, -3.0, 1e4), Vec3::new(0.5, 2.0, 1.0), q).unwrap();
    let bounds = b.bounds();
    let m = b.linear();
    for k in 0..8 {
        let s = Vec3::new(
            if k & 1 == 0 { -1.0 } else { 1.0 },
            if k & 2 == 0 { -1.0 } else { 1.0 },
            if k & 4 == 0 { -1.0 } else { 1.0 },
        );
        assert!(bounds.contains(b.translation() + m * s), "corner {k}");
    }
    let ext = bounds.max - bounds.min;
    assert!(ext.max_element() < 2.0 * (0.5f32 + 2.0 + 1.0) + 1e-2);
    let ball = Instance::new(Sphere::new(Vec3::ONE, 2.0).unwrap(), m, Vec3::ZERO).unwrap();
    let bb = ball.bounds();
    assert!(bb.contains(m * (Vec3::ONE + Vec3::new(2.0, 0.0, 0.0))));
    // An unbounded object: everything.
    let plane = rayhit::Plane::new(0.0, 0.0, 1.0, 0.0).unwrap();
    let p = Instance::new(plane, m, Vec3::ZERO).unwrap();
    assert_eq!(p.bounds(), rayhit::Bounds::EVERYTHING);
}

/// Secondary rays from `offset_origin` out through the face they hit do
/// not find the box again.
#[test]
fn secondary_rays_do_not_hit_again() {
    let mut checked = 0;
    for scale in SCALES {
        for c in distribution(scale).0.iter().take(10_000) {
            let (b, r) = box_case(c);
            let Some(hit) = b.closest_hit(&r, Interval::POSITIVE) else {
                continue;
            };
            let n = hit.normal;
            let spawned = Ray::new(hit.offset_origin(&r, n), n).unwrap();
            assert!(!b.any_hit(&spawned, Interval::POSITIVE), "{c:?}");
            checked += 1;
        }
    }
    assert!(checked > 10_000, "{checked}");
}

#[test]
fn constructor_rejects_bad_input() {
    let s = cube();
    let ok = Mat3::IDENTITY;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for i in 0..9 {
            let mut a = ok.to_cols_array();
            a[i] = bad;
            let m = Mat3::from_cols_array(&a);
            assert_eq!(
                Instance::new(s, m, Vec3::ZERO).err(),
                Some(InstanceError::LinearNotFinite)
            );
        }
        for i in 0..3 {
            let mut c = Vec3::ZERO;
            c[i] = bad;
            assert_eq!(
                Instance::new(s, ok, c).err(),
                Some(InstanceError::TranslationNotFinite)
            );
            assert_eq!(
                Instance::oriented_box(c, Vec3::ONE, Quat::IDENTITY).err(),
                Some(InstanceError::TranslationNotFinite)
            );
            let mut h = Vec3::ONE;
            h[i] = bad;
            assert_eq!(
                Instance::oriented_box(Vec3::ZERO, h, Quat::IDENTITY).err(),
                Some(InstanceError::HalfExtentsInvalid)
            );
        }
        assert_eq!(
            Instance::oriented_box(Vec3::ZERO, Vec3::ONE, Quat::from_xyzw(bad, 0.0, 0.0, 1.0))
                .err(),
            Some(InstanceError::RotationNotUnit)
        );
    }
    let far = Vec3::new(0.0, 2.0 * MAX_COORD, 0.0);
    assert_eq!(
        Instance::new(s, ok, far).err(),
        Some(InstanceError::TranslationTooFar)
    );
    // Singular: a zero column, two equal columns, rank 2 by a combination.
    for m in [
        Mat3::from_cols(Vec3::X, Vec3::ZERO, Vec3::Z),
        Mat3::from_cols(Vec3::X, Vec3::X, Vec3::Z),
        Mat3::from_cols(Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)),
        Mat3::ZERO,
    ] {
        assert_eq!(
            Instance::new(s, m, Vec3::ZERO).err(),
            Some(InstanceError::NotInvertible),
            "{m}"
        );
    }
    // Ill-conditioned: κ beyond 2¹⁶ (a 1 : 10⁵ scale), and a near-singular shear.
    let thin = Mat3::from_diagonal(Vec3::new(1.0, 1.0, 1e-5));
    assert_eq!(
        Instance::new(s, thin, Vec3::ZERO).err(),
        Some(InstanceError::IllConditioned)
    );
    let sheared = Mat3::from_cols(Vec3::X, Vec3::new(1.0, 1e-6, 0.0), Vec3::Z);
    assert_eq!(
        Instance::new(s, sheared, Vec3::ZERO).err(),
        Some(InstanceError::IllConditioned)
    );
    // Just inside the bound: a 1 : 10⁴ scale is accepted (κ_F ≈ 1.4·10⁴).
    let plank = Mat3::from_diagonal(Vec3::new(1.0, 1.0, 1e-4));
    assert!(Instance::new(s, plank, Vec3::ZERO).is_ok());
    // At the bound: diag(1, 1, ε) has κ_F = √(2 + ε²)·√(2 + ε⁻²) ≈ √2/ε,
    // 0.71·MAX_CONDITION for ε = 2⁻¹⁵ (accepted), 1.41·MAX_CONDITION for
    // ε = 2⁻¹⁶ (refused).
    let kappa = |e: f32| 2f32.sqrt() / e / MAX_CONDITION;
    let (e15, e16) = (1.0 / 32_768.0, 1.0 / 65_536.0);
    assert!(kappa(e15) < 1.0 && kappa(e16) > 1.0);
    assert!(Instance::new(s, Mat3::from_diagonal(Vec3::new(1.0, 1.0, e15)), Vec3::ZERO).is_ok());
    assert_eq!(
        Instance::new(s, Mat3::from_diagonal(Vec3::new(1.0, 1.0, e16)), Vec3::ZERO).err(),
        Some(InstanceError::IllConditioned)
    );
    // Scale out of range, either way.
    let huge = Mat3::from_diagonal(Vec3::splat(2.0 * MAX_SCALE));
    assert_eq!(
        Instance::new(s, huge, Vec3::ZERO).err(),
        Some(InstanceError::ScaleOutOfRange)
    );
    let small = Mat3::from_diagonal(Vec3::splat(0.5 / MAX_SCALE));
    assert_eq!(
        Instance::new(s, small, Vec3::ZERO).err(),
        Some(InstanceError::ScaleOutOfRange)
    );
    // Oriented box: non-positive half extents, non-unit rotation.
    for h in [Vec3::new(0.0, 1.0, 1.0), Vec3::new(1.0, -1.0, 1.0)] {
        assert_eq!(
            Instance::oriented_box(Vec3::ZERO, h, Quat::IDENTITY).err(),
            Some(InstanceError::HalfExtentsInvalid)
        );
    }
    assert_eq!(
        Instance::oriented_box(Vec3::ZERO, Vec3::ONE, Quat::from_xyzw(0.0, 0.0, 0.0, 2.0)).err(),
        Some(InstanceError::RotationNotUnit)
    );
    assert_eq!(
        Instance::oriented_box(Vec3::ZERO, Vec3::ONE, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)).err(),
        Some(InstanceError::RotationNotUnit)
    );
    // The stored inverse is accurate: max |I − M·M⁻¹| within 8u for a
    // rotated, non-uniformly scaled box (refined; measured exactly in f64).
    let q = Quat::from_euler(rayhit::glam::EulerRot::XYZ, 0.7, 0.2, -1.3);
    let b = Instance::oriented_box(Vec3::ZERO, Vec3::new(1.0, 1e-3, 30.0), q).unwrap();
    let (m, x) = (b.linear().to_cols_array(), b.inverse().to_cols_array());
    for i in 0..3 {
        for j in 0..3 {
            let v: f64 = (0..3)
                .map(|k| f64::from(m[3 * k + i]) * f64::from(x[3 * j + k]))
                .sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!(
                (v - want).abs() <= 8.0 * f64::from(f32::EPSILON) / 2.0,
                "{i}{j}: {v}"
            );
        }
    }
}

/// Inputs the fuzzer found (fuzz/, target `instance`), decoded.
#[test]
fn fuzz_findings() {
    // A general matrix with κ_F = 957: with the f32 inverse alone (residual
    // ≈ κ·u) the box the query saw was off by 6·10⁻⁵ of its size, and a
    // ray that misses it by 5.7·10⁻⁵ (in the object parameter) was
    // reported as a hit 975 units early; the low part of the inverse
    // (construction step 4) fixes it.
    let c = OrientedBoxCase {
        origin: [-4_886_673.5, 17_468_468.0, 21_729_468.0],
        direction: [6_600_378.5, -17_507_936.0, -17_535_164.0],
        linear: [
            -1_430_998.0,
            4_170_145.8,
            4_194_304.0,
            4_166_786.8,
            4_177_920.0,
            4_194_304.0,
            -1_987_946.4,
            4_194_304.0,
            4_194_304.0,
        ],
        translation: [-3_010_030.0, -4_193_228.8, 0.000_976_562_5],
    };
    let (b, r) = box_case(&c);
    assert_eq!(c.closest_hit(0.0, f64::INFINITY), None);
    assert_eq!(b.closest_hit(&r, Interval::POSITIVE), None);
    // A second one (κ_F = 873): a ray missing a sliver corner by less than
    // `Ray::new`'s rounding of the direction moves the line there. The
    // query is right for its own f32 line (the reference on the `Ray`'s
    // origin and unit direction), to within 1 ULP; against the user's
    // direction it is a hit where the reference says miss, on a ray the
    // conditioning test cannot call fragile (random perturbations miss the
    // corner's thin wedge), so the fuzzer checks agreement for κ_F ≤ 16.
    let c2 = OrientedBoxCase {
        origin: [-12_720_830.0, 20_924_278.0, 20_971_520.0],
        direction: [8_831_292.0, -20_947_362.0, -20_971_520.0],
        linear: [
            -1_436_541.5,
            4_170_145.8,
            4_194_304.0,
            -1_430_912.4,
            4_194_304.0,
            4_194_304.0,
            -1_987_946.4,
            4_194_304.0,
            4_194_304.0,
        ],
        translation: [-3_010_030.0, -4_193_228.8, -4_194_304.0],
    };
    let (b2, r2) = box_case(&c2);
    assert_eq!(c2.closest_hit(0.0, f64::INFINITY), None);
    let own = reference::closest_hit(
        r2.origin().to_array(),
        r2.direction().to_array(),
        c2.linear,
        c2.translation,
        Object::Cube,
        0.0,
        f64::INFINITY,
    )
    .expect("the f32 line hits");
    let hit = b2
        .closest_hit(&r2, Interval::POSITIVE)
        .expect("so does the query");
    assert!(ulp_error(hit.t, own.t) <= 1.0, "{hit:?} {own:?}");
    // The pair's residual, exactly (f64 from the stored parts is not
    // available; the high part alone is within κ·u).
    let (m, x) = (b.linear().to_cols_array(), b.inverse().to_cols_array());
    let kappa = reference::condition_number(c.linear);
    for i in 0..3 {
        for j in 0..3 {
            let v: f64 = (0..3)
                .map(|k| f64::from(m[3 * k + i]) * f64::from(x[3 * j + k]))
                .sum();
            let want = if i == j { 1.0 } else { 0.0 };
            assert!((v - want).abs() <= 4.0 * kappa * f64::from(f32::EPSILON) / 2.0);
        }
    }
}
