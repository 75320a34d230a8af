//! The sphere against the f64 reference: accuracy bars at every scale, the
//! huge ground, rays from inside, spans, error bounds, secondary rays, and the
//! hard cases.

mod common;

use common::{
    closest_ts, per_scale, point_f64, ray_of, show, sphere_case, unit_defect, Distribution,
    PerScale, RAYS, SCALES,
};
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Full, Hit, Interval, Ray, Solid, Spans, Sphere, Surface, MAX_COORD,
};
use rayhit_reference::measure::{samples, truths, Truth};
use rayhit_reference::rays::{self, SphereCase};
use rayhit_reference::stats::{p99_relative_error, Stats};
use rayhit_reference::ulp::{f32_spacing, ulp_error};
use rayhit_reference::{sphere as reference, RefRay};
use std::sync::OnceLock;

/// The seeded distributions and their reference truths, computed once per
/// test binary (each truth costs 33 reference queries).
fn distribution(scale: f64) -> &'static Distribution<SphereCase> {
    static CACHE: PerScale<SphereCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = rays::sphere_cases(scale, RAYS, 1000 + k);
        let truth = truths(&cases, 2000 + k);
        (cases, truth)
    })
}

fn ground(radius: f32) -> Vec<SphereCase> {
    rays::sphere_ground_cases(radius, 20_000, radius as u64)
}

fn inside() -> &'static (Vec<SphereCase>, Vec<Truth>) {
    static CACHE: OnceLock<(Vec<SphereCase>, Vec<Truth>)> = OnceLock::new();
    CACHE.get_or_init(|| {
        let cases = rays::sphere_inside_cases(RAYS, 77);
        let truth = truths(&cases, 78);
        (cases, truth)
    })
}

type Query = fn(&Sphere, &Ray, Interval) -> Option<Hit>;

fn robust(s: &Sphere, r: &Ray, range: Interval) -> Option<Hit> {
    s.closest_hit(r, range)
}

fn naive(s: &Sphere, r: &Ray, range: Interval) -> Option<Hit> {
    s.closest_hit_naive(r, range)
}

fn early_reject(s: &Sphere, r: &Ray, range: Interval) -> Option<Hit> {
    s.closest_hit_early_reject(r, range)
}

fn stats_of(query: Query, cases: &[SphereCase], truth: &[Truth]) -> Stats {
    Stats::from_samples(&samples(truth, &closest_ts(cases, sphere_case, query)))
}

#[test]
fn robust_meets_the_accuracy_bars_at_every_scale() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let s = stats_of(robust, cases, truth);
        show("sphere robust", scale, &s);
        assert!(s.p99_ulp <= 4.0, "p99 {} ULP at D/r = {scale}", s.p99_ulp);
        assert!(s.max_ulp <= 64.0, "max {} ULP at D/r = {scale}", s.max_ulp);
        let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
        assert!(
            s.wrong_class_rate <= wrong_bar,
            "wrong class {} at D/r = {scale}",
            s.wrong_class_rate
        );
        // The distribution must hit and miss, or the bars say nothing.
        assert!(
            s.hit_rate > 0.2 && s.hit_rate < 0.9,
            "hit rate {}",
            s.hit_rate
        );
    }
}

#[test]
fn the_textbook_forms_fail_where_the_robust_form_does_not() {
    // The distribution does exercise the cancellation the robust form removes:
    // the notes' formulas misclassify a large share of the rays at D/r = 10⁴.
    let (cases, truth) = distribution(1e4);
    for (name, query) in [
        ("naive", naive as Query),
        ("early_reject", early_reject as Query),
    ] {
        let s = stats_of(query, cases, truth);
        show(name, 1e4, &s);
        assert!(
            s.wrong_class_rate > 0.1,
            "{name} misclassifies only {}",
            s.wrong_class_rate
        );
    }
    // At D/r = 1 they are merely less accurate, and classify correctly.
    let (cases, truth) = distribution(1.0);
    for query in [naive as Query, early_reject as Query] {
        let s = stats_of(query, cases, truth);
        assert!(s.wrong_class_rate <= 1e-4, "{}", s.wrong_class_rate);
    }
}

#[test]
fn huge_ground_sphere_under_a_camera_near_the_origin() {
    for radius in [1e4_f32, 1e5, 1e6] {
        let cases = ground(radius);
        let truth = truths(&cases, 5);
        let t32: Vec<Option<f32>> = cases
            .iter()
            .map(|c| {
                let (s, r) = sphere_case(c);
                s.closest_hit(&r, Interval::POSITIVE).map(|h| h.t)
            })
            .collect();
        let all = samples(&truth, &t32);
        // Every ray points at the ground; none may miss it.
        assert!(
            all.iter().all(|s| s.t_ref.is_some()),
            "the distribution aims every ray at the ground"
        );
        let missed = all.iter().filter(|s| s.t32.is_none()).count();
        assert_eq!(missed, 0, "r = {radius}: {missed} rays missed the ground");
        let rel = p99_relative_error(&all);
        let s = Stats::from_samples_all_rays(&all);
        show("sphere_ground robust", f64::from(radius), &s);
        assert!(rel <= 1e-4, "r = {radius}: p99 relative error {rel}");
        assert!(s.p99_ulp <= 800.0, "r = {radius}: p99 {} ULP", s.p99_ulp);
        assert_eq!(s.wrong_class_rate, 0.0);
        // Why the ground row is measured over all rays: a ±2-ULP move of the
        // centre (0.125 at r = 10⁶) dwarfs the camera's height, so by the
        // definition almost every ground ray is ill-conditioned.
        if radius >= 1e5 {
            assert!(
                s.ill_conditioned_rate > 0.9,
                "ill-conditioned {}",
                s.ill_conditioned_rate
            );
        }
    }
}

#[test]
fn rays_from_inside_return_the_exit() {
    let (cases, truth) = inside();
    let mut t32 = Vec::with_capacity(cases.len());
    for c in cases {
        let (s, r) = sphere_case(c);
        let hit = s
            .closest_hit(&r, Interval::POSITIVE)
            .expect("a ray from inside always leaves");
        assert!(!hit.entering);
        assert!(
            hit.normal.dot(r.direction()) > 0.0,
            "the exit normal faces along the ray"
        );
        t32.push(Some(hit.t));
    }
    let s = Stats::from_samples(&samples(truth, &t32));
    show("sphere inside robust", 0.0, &s);
    assert_eq!(s.wrong_class_rate, 0.0);
    assert!(
        s.p99_ulp <= 4.0 && s.max_ulp <= 64.0,
        "p99 {} max {}",
        s.p99_ulp,
        s.max_ulp
    );
}

/// Every hit of every variant on every distribution: the point `ray.at(t)`
/// lies within `hit.error` of the exact sphere, and the normal is unit and
/// outward. This holds for ill-conditioned rays too: the bound is computed
/// from the point, whatever t was.
#[test]
fn error_bounds_cover_the_hit_point_and_normals_are_unit() {
    let mut all: Vec<&SphereCase> = SCALES
        .iter()
        .flat_map(|&s| distribution(s).0.iter())
        .collect();
    all.extend(inside().0.iter());
    let grounds: Vec<SphereCase> = [1e4_f32, 1e6].into_iter().flat_map(ground).collect();
    all.extend(grounds.iter());
    let tolerance = f64::from(normal_tolerance::<Libm>());
    for (name, query) in [
        ("robust", robust as Query),
        ("naive", naive as Query),
        ("early_reject", early_reject as Query),
    ] {
        let mut worst_ratio: f64 = 0.0;
        for c in &all {
            let (s, r) = sphere_case(c);
            for range in [Interval::POSITIVE, Interval::ALL] {
                let Some(hit) = query(&s, &r, range) else {
                    continue;
                };
                assert!(range.contains(hit.t) && hit.t.is_finite());
                let distance =
                    reference::distance_to_surface(point_f64(&r, &hit), c.centre, c.radius);
                assert!(
                    distance <= f64::from(hit.error),
                    "{name}: point {distance} from the surface, bound {} ({c:?})",
                    hit.error
                );
                worst_ratio = worst_ratio.max(distance / f64::from(hit.error));
                assert!(
                    unit_defect(hit.normal) <= tolerance,
                    "{name}: |n| − 1 = {}",
                    unit_defect(hit.normal)
                );
                let outward = hit.normal.dot(hit.point(&r) - s.centre());
                assert!(outward > 0.0, "{name}: normal points inward");
            }
        }
        eprintln!("{name}: the largest distance / bound is {worst_ratio:.3}");
    }
}

/// Secondary rays from `offset_origin`: into the outer side they miss the
/// sphere; into the inner side they cross it and find the far side.
#[test]
fn secondary_rays_do_not_hit_the_surface_again() {
    let mut cases: Vec<SphereCase> = SCALES
        .iter()
        .flat_map(|&s| distribution(s).0.iter().copied().take(20_000))
        .collect();
    cases.extend([1e4_f32, 1e5, 1e6].into_iter().flat_map(ground));
    cases.extend(inside().0.iter().copied().take(20_000));
    let mut checked = 0;
    for c in &cases {
        let (s, r) = sphere_case(c);
        let Some(hit) = s.closest_hit(&r, Interval::POSITIVE) else {
            continue;
        };
        let n = hit.normal;
        // Outward: the mirror direction (for an exit, the ray's own
        // direction, which already points out) and the normal itself.
        let d = r.direction();
        let mirror = if hit.entering {
            d - n * (2.0 * d.dot(n))
        } else {
            d
        };
        for out in [mirror, n] {
            if out.dot(n) <= 0.0 {
                continue; // a grazing reflection that rounding turned inward
            }
            let spawned = Ray::new(hit.offset_origin(&r, out), out).unwrap();
            let again = s.closest_hit(&spawned, Interval::POSITIVE);
            assert!(
                again.is_none(),
                "hit again at {:?} from {:?} ({c:?})",
                again.map(|h| h.t),
                spawned
            );
            assert!(!s.any_hit(&spawned, Interval::POSITIVE));
        }
        // Inward, through the centre: the exit on the far side, where the
        // reference puts it. The spawned origin is as far from the world
        // origin as the hit, so f = o − c rounds by up to ½ ULP of |o| per
        // axis, which moves t by as much; on top comes t's own few ULPs.
        let origin = hit.offset_origin(&r, -n);
        let spawned = Ray::new(origin, -n).unwrap();
        let through = s
            .closest_hit(&spawned, Interval::POSITIVE)
            .expect("a ray into the sphere leaves it");
        assert!(!through.entering);
        let want = reference::closest_hit(
            origin.to_array(),
            (-n).to_array(),
            c.centre,
            c.radius,
            0.0,
            f64::INFINITY,
        )
        .expect("the reference agrees that the spawned origin is inside");
        assert!(!want.entering, "the spawned origin is inside");
        let tolerance =
            2.0 * f32_spacing(f64::from(rayhit::math::max_abs(origin))) + 8.0 * f32_spacing(want.t);
        assert!(
            (f64::from(through.t) - want.t).abs() <= tolerance,
            "left after {} instead of {} ({c:?})",
            through.t,
            want.t
        );
        checked += 1;
    }
    assert!(checked > 50_000, "only {checked} hits were checked");
}

/// Spans over the whole line: both ends agree with the reference's roots.
#[test]
fn spans_agree_with_the_reference() {
    let mut errors = Vec::new();
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let mut wrong = 0;
        for (c, t) in cases.iter().zip(truth) {
            let (s, r) = sphere_case(c);
            let mut spans = Spans::<1>::new();
            s.spans(&r, Interval::ALL, &mut spans).unwrap();
            let want = reference::spans(
                c.origin,
                c.direction,
                c.centre,
                c.radius,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            if t.ill_conditioned {
                continue;
            }
            if spans.len() != want.len() {
                wrong += 1;
            }
            if let (Some(got), Some(want)) = (spans.first(), want.first()) {
                assert!(got.enter.entering && !got.exit.entering && got.enter.t <= got.exit.t);
                errors.push(ulp_error(got.enter.t, want.t_enter));
                errors.push(ulp_error(got.exit.t, want.t_exit));
            }
        }
        // The same classification bar as the closest hit.
        let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
        assert!(
            wrong as f64 / cases.len() as f64 <= wrong_bar,
            "{wrong} spans missing or extra at D/r = {scale}"
        );
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    let max = *errors.last().unwrap();
    eprintln!("span ends: {} p99 {p99:.2} max {max:.2}", errors.len());
    assert!(p99 <= 4.0 && max <= 64.0, "span ends p99 {p99} max {max}");
}

#[test]
fn spans_respect_the_range_and_the_capacity() {
    let ball = Sphere::new(Vec3::new(0.0, 0.0, 10.0), 2.0).unwrap();
    let ray = ray_of([0.0; 3], [0.0, 0.0, 1.0]);
    let mut none = Spans::<0>::new();
    assert_eq!(ball.spans(&ray, Interval::POSITIVE, &mut none), Err(Full));
    let mut one = Spans::<1>::new();
    ball.spans(&ray, Interval::POSITIVE, &mut one).unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (8.0, 12.0));
    assert!(one.contains(10.0) && !one.contains(7.9));
    // A range that ends before the ball, or starts after it: no span (and a
    // zero-capacity list is then fine).
    ball.spans(&ray, Interval::new(0.0, 8.0), &mut one).unwrap();
    assert!(one.is_empty());
    ball.spans(&ray, Interval::new(12.0, 100.0), &mut none)
        .unwrap();
    // Unclipped ends: a range inside the ball still reports 8 and 12.
    ball.spans(&ray, Interval::new(9.0, 11.0), &mut one)
        .unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (8.0, 12.0));
    // From inside, the entry lies behind the origin.
    let inside = ray_of([0.0, 0.0, 10.0], [0.0, 0.0, 1.0]);
    ball.spans(&inside, Interval::POSITIVE, &mut one).unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (-2.0, 2.0));
    assert_eq!(
        one.first_hit(Interval::POSITIVE).map(|h| (h.t, h.entering)),
        Some((2.0, false))
    );
    // Pointing away from outside: nothing ahead, the whole span behind.
    let away = ray_of([0.0; 3], [0.0, 0.0, -1.0]);
    ball.spans(&away, Interval::POSITIVE, &mut one).unwrap();
    assert!(one.is_empty());
    ball.spans(&away, Interval::ALL, &mut one).unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (-12.0, -8.0));
}

#[test]
fn ranges_are_open_and_restarts_find_the_next_crossing() {
    let ball = Sphere::new(Vec3::new(0.0, 0.0, 10.0), 2.0).unwrap();
    let ray = ray_of([0.0; 3], [0.0, 0.0, 3.0]);
    let t = |range: Interval| ball.closest_hit(&ray, range).map(|h| (h.t, h.entering));
    assert_eq!(t(Interval::POSITIVE), Some((8.0, true)));
    assert_eq!(
        t(Interval::new(8.0, f32::INFINITY)),
        Some((12.0, false)),
        "restart strictly past 8"
    );
    assert_eq!(t(Interval::new(12.0, f32::INFINITY)), None);
    assert_eq!(t(Interval::new(0.0, 8.0)), None, "open at max");
    assert_eq!(t(Interval::new(8.0, 12.0)), None, "open at both ends");
    assert_eq!(t(Interval::new(0.0, 12.5)), Some((8.0, true)));
    assert_eq!(t(Interval::new(f32::NAN, f32::INFINITY)), None);
    assert_eq!(t(Interval::new(0.0, f32::NAN)), None);
    assert_eq!(t(Interval::new(20.0, 5.0)), None);
    // A negative range minimum turns the early rejection off.
    let away = ray_of([0.0; 3], [0.0, 0.0, -1.0]);
    assert_eq!(ball.closest_hit(&away, Interval::POSITIVE), None);
    assert_eq!(
        ball.closest_hit(&away, Interval::ALL).map(|h| h.t),
        Some(-12.0)
    );
    assert_eq!(
        ball.closest_hit_early_reject(&away, Interval::ALL)
            .map(|h| h.t),
        Some(-12.0)
    );
    assert_eq!(
        ball.closest_hit_naive(&away, Interval::ALL).map(|h| h.t),
        Some(-12.0)
    );
}

#[test]
fn any_hit_agrees_with_closest_hit() {
    let ranges = [
        Interval::POSITIVE,
        Interval::ALL,
        Interval::new(0.0, 1.0),
        Interval::new(1.0, 1e3),
    ];
    for scale in [1.0, 1e4] {
        let (cases, _) = distribution(scale);
        for c in cases.iter().take(20_000) {
            let (s, r) = sphere_case(c);
            for range in ranges {
                assert_eq!(
                    s.any_hit(&r, range),
                    s.closest_hit(&r, range).is_some(),
                    "{c:?} {range:?}"
                );
            }
        }
    }
}

#[test]
fn origin_on_the_surface() {
    let ball = Sphere::new(Vec3::ZERO, 1.0).unwrap();
    let on = Vec3::new(1.0, 0.0, 0.0);
    // Outward and tangent: the roots are 0 and ≤ 0, and t = 0 is excluded.
    for d in [Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)] {
        assert_eq!(
            ball.closest_hit(&Ray::new(on, d).unwrap(), Interval::POSITIVE),
            None,
            "{d}"
        );
    }
    // Inward: the exit, a chord away.
    let hit = ball
        .closest_hit(&Ray::new(on, -Vec3::X).unwrap(), Interval::POSITIVE)
        .unwrap();
    assert_eq!((hit.t, hit.normal, hit.entering), (2.0, -Vec3::X, false));
    let slant = Ray::new(on, Vec3::new(-1.0, 1.0, 0.0)).unwrap();
    let hit = ball.closest_hit(&slant, Interval::POSITIVE).unwrap();
    assert!(
        (hit.t - core::f32::consts::SQRT_2).abs() <= 2.0 * f32::EPSILON,
        "{}",
        hit.t
    );
    // The same on a sphere whose surface point is not representable exactly:
    // ray origins on either side within an ULP classify by the exact c.
    let big = Sphere::new(Vec3::new(0.0, -1e6, 0.0), 1e6).unwrap();
    let above = ray_of([0.25, 1e-3, 0.0], [0.0, 1.0, 0.0]);
    let below = ray_of([0.25, -1e-3, 0.0], [0.0, 1.0, 0.0]);
    assert_eq!(big.closest_hit(&above, Interval::POSITIVE), None);
    assert!(big
        .closest_hit(&below, Interval::POSITIVE)
        .is_some_and(|h| !h.entering && h.t > 1e-3 * 0.99));
}

#[test]
fn tangent_and_grazing_rays() {
    let ball = Sphere::new(Vec3::ZERO, 1.0).unwrap();
    let at =
        |y: f32| ball.closest_hit(&ray_of([-5.0, y, 0.0], [1.0, 0.0, 0.0]), Interval::POSITIVE);
    // Exactly tangent: h² = 0, a touch at t = 5 with the normal +y.
    let touch = at(1.0).expect("an exact tangent touches");
    assert_eq!((touch.t, touch.normal), (5.0, Vec3::Y));
    // Clearly inside and outside the silhouette.
    assert!(at(1.001).is_none());
    let h = at(0.999).unwrap();
    let exact = 5.0 - (1.0 - 0.999_f64.powi(2)).sqrt();
    assert!(ulp_error(h.t, exact) <= 4.0, "{} vs {exact}", h.t);
    // The reference agrees where it is well-conditioned.
    for y in [0.999_f32, 0.9999, 1.0001, 1.001] {
        let want = reference::closest_hit(
            [-5.0, y, 0.0],
            [1.0, 0.0, 0.0],
            [0.0; 3],
            1.0,
            0.0,
            f64::INFINITY,
        );
        assert_eq!(at(y).is_some(), want.is_some(), "y = {y}");
    }
}

#[test]
fn huge_and_tiny_components() {
    // A sphere and a ray at the coordinate limit: no overflow, no NaN.
    let far = Sphere::new(Vec3::splat(MAX_COORD), MAX_COORD).unwrap();
    for (o, d) in [
        ([-MAX_COORD; 3], [1.0, 1.0, 1.0]),
        ([-MAX_COORD, MAX_COORD, -MAX_COORD], [1.0, 0.0, 1.0]),
        ([MAX_COORD; 3], [0.0, 0.0, 1.0]),
        ([0.0; 3], [1e-30, 1e-30, 1e-30]),
    ] {
        let r = ray_of(o, d);
        let want = reference::closest_hit(o, d, [MAX_COORD; 3], MAX_COORD, 0.0, f64::INFINITY);
        let got = far.closest_hit(&r, Interval::POSITIVE);
        assert_eq!(got.is_some(), want.is_some(), "{o:?} {d:?}");
        if let (Some(got), Some(want)) = (got, want) {
            assert!(got.t.is_finite() && got.error.is_finite());
            assert!(ulp_error(got.t, want.t) <= 4.0, "{} vs {}", got.t, want.t);
        }
    }
    // The smallest sphere, near the origin, hit head-on by a ray whose
    // direction has tiny and huge components alike.
    let tiny = Sphere::new(
        Vec3::new(0.0, 0.0, 1e-9),
        rayhit::shapes::sphere::MIN_RADIUS,
    )
    .unwrap();
    for d in [
        [0.0, 0.0, 1e-38],
        [0.0, 0.0, 3e38],
        [0.0, 0.0, f32::from_bits(1)],
    ] {
        let hit = tiny
            .closest_hit(&ray_of([0.0; 3], d), Interval::POSITIVE)
            .expect("head-on");
        let want = reference::closest_hit(
            [0.0; 3],
            d,
            [0.0, 0.0, 1e-9],
            rayhit::shapes::sphere::MIN_RADIUS,
            0.0,
            f64::INFINITY,
        )
        .unwrap();
        assert!(ulp_error(hit.t, want.t) <= 4.0, "{} vs {}", hit.t, want.t);
        assert!(unit_defect(hit.normal) <= 1e-6);
    }
    // A sphere much smaller than the spacing of its coordinates: the point
    // rounds onto the centre, and the normal still is a unit vector.
    let speck = Sphere::new(Vec3::new(1e9, 0.0, 0.0), 1e-3).unwrap();
    if let Some(h) = speck.closest_hit(&ray_of([0.0; 3], [1.0, 0.0, 0.0]), Interval::POSITIVE) {
        assert!(unit_defect(h.normal) <= 1e-6 && h.error.is_finite());
        let d = reference::distance_to_surface(
            point_f64(&ray_of([0.0; 3], [1.0, 0.0, 0.0]), &h),
            [1e9, 0.0, 0.0],
            1e-3,
        );
        assert!(d <= f64::from(h.error));
    }
}

#[test]
fn the_reference_ray_matches_the_core_ray() {
    // The core normalises in f32 to within an ULP; the reference in f64.
    for c in rays::sphere_cases(1.0, 1000, 9) {
        let core = ray_of(c.origin, c.direction).direction();
        let exact = RefRay::from_f32(c.origin, c.direction).unwrap().dir;
        for k in 0..3 {
            let e = (f64::from(core[k]) - exact[k]).abs();
            assert!(
                e <= 2.0 * f64::from(f32::EPSILON) * exact[k].abs().max(1e-30),
                "{core} vs {exact:?}"
            );
        }
    }
}
