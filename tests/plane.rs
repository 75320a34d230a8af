//! The plane and its half-space against the f64 reference.

mod common;

use common::{
    closest_ts, per_scale, plane_case, point_f64, ray_of, show, unit_defect, Distribution,
    PerScale, RAYS, SCALES,
};
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::shapes::plane::MAX_PLANE_DISTANCE;
use rayhit::{normal_tolerance, Interval, Plane, Ray, Solid, Spans, Surface};
use rayhit_reference::measure::{samples, truths};
use rayhit_reference::plane as reference;
use rayhit_reference::rays::{self, PlaneCase};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use std::sync::OnceLock;

fn distribution(scale: f64) -> &'static Distribution<PlaneCase> {
    static CACHE: PerScale<PlaneCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = rays::plane_cases(scale, RAYS, 3000 + k);
        let truth = truths(&cases, 4000 + k);
        (cases, truth)
    })
}

#[test]
fn meets_the_accuracy_bar_at_every_scale() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let t32 = closest_ts(cases, plane_case, Plane::closest_hit);
        let s = Stats::from_samples(&samples(truth, &t32));
        show("plane robust", scale, &s);
        assert!(s.p99_ulp <= 2.0, "p99 {} ULP at scale {scale}", s.p99_ulp);
        assert!(s.max_ulp <= 64.0, "max {} ULP at scale {scale}", s.max_ulp);
        assert!(
            s.wrong_class_rate <= 1e-5,
            "wrong class {}",
            s.wrong_class_rate
        );
        assert!(
            s.hit_rate > 0.3 && s.hit_rate < 0.7,
            "hit rate {}",
            s.hit_rate
        );
    }
}

#[test]
fn error_bounds_cover_the_hit_point_and_the_normal_is_unit() {
    let tolerance = f64::from(normal_tolerance::<Libm>());
    for scale in SCALES {
        for c in &distribution(scale).0 {
            let (p, r) = plane_case(c);
            let Some(hit) = p.closest_hit(&r, Interval::POSITIVE) else {
                continue;
            };
            let distance = reference::distance_to_surface(point_f64(&r, &hit), c.coeffs);
            assert!(
                distance <= f64::from(hit.error),
                "{distance} > {} ({c:?})",
                hit.error
            );
            assert!(unit_defect(hit.normal) <= tolerance);
            assert_eq!(hit.entering, hit.normal.dot(r.direction()) < 0.0);
        }
    }
}

#[test]
fn secondary_rays_do_not_hit_the_plane_again() {
    let mut checked = 0;
    for scale in SCALES {
        for c in distribution(scale).0.iter().take(20_000) {
            let (p, r) = plane_case(c);
            let Some(hit) = p.closest_hit(&r, Interval::POSITIVE) else {
                continue;
            };
            // Back to the side the ray came from: the mirror direction and
            // the (facing) normal.
            let d = r.direction();
            let facing = if hit.entering {
                hit.normal
            } else {
                -hit.normal
            };
            for out in [d - hit.normal * (2.0 * d.dot(hit.normal)), facing] {
                if out.dot(facing) <= 0.0 {
                    continue;
                }
                let spawned = Ray::new(hit.offset_origin(&r, out), out).unwrap();
                assert_eq!(p.closest_hit(&spawned, Interval::POSITIVE), None, "{c:?}");
            }
            // Onward, through the plane: the spawned origin is on the far side.
            let spawned = Ray::new(hit.offset_origin(&r, d), d).unwrap();
            assert_eq!(p.closest_hit(&spawned, Interval::POSITIVE), None, "{c:?}");
            let mut spans = Spans::<1>::new();
            p.spans(&spawned, Interval::ALL, &mut spans).unwrap();
            let inside = spans.contains(0.0);
            assert_eq!(
                inside, hit.entering,
                "the spawned origin lies beyond the plane"
            );
            checked += 1;
        }
    }
    assert!(checked > 30_000, "only {checked}");
}

#[test]
fn spans_of_the_half_space_agree_with_the_reference() {
    let mut errors = Vec::new();
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        for (c, t) in cases.iter().zip(truth) {
            let (p, r) = plane_case(c);
            let mut spans = Spans::<1>::new();
            p.spans(&r, Interval::ALL, &mut spans).unwrap();
            let want = reference::spans(
                c.origin,
                c.direction,
                c.coeffs,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            assert_eq!(spans.len(), want.len(), "{c:?}");
            let (Some(got), Some(want)) = (spans.first(), want.first()) else {
                continue;
            };
            assert!(got.enter.entering && !got.exit.entering);
            // The conditioning is that of the crossing ahead of the origin.
            if t.ill_conditioned || t.hit.is_none() {
                continue;
            }
            // One end is the crossing, the other is at infinity on both sides.
            for (g, w) in [(got.enter.t, want.t_enter), (got.exit.t, want.t_exit)] {
                if w.is_infinite() {
                    assert_eq!(f64::from(g), w);
                } else {
                    errors.push(ulp_error(g, w));
                }
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    let max = *errors.last().unwrap();
    assert!(p99 <= 2.0 && max <= 64.0, "p99 {p99} max {max}");
}

#[test]
fn parallel_rays_miss_and_the_half_space_is_all_or_nothing() {
    let ground = Plane::new(0.0, 1.0, 0.0, 0.0).unwrap();
    let mut spans = Spans::<1>::new();
    for (y, inside) in [(1.0, false), (-1.0, true), (0.0, true)] {
        let r = ray_of([0.0, y, 0.0], [1.0, 0.0, 1.0]);
        assert_eq!(ground.closest_hit(&r, Interval::ALL), None);
        assert!(!ground.any_hit(&r, Interval::ALL));
        ground.spans(&r, Interval::ALL, &mut spans).unwrap();
        assert_eq!(spans.len(), usize::from(inside), "y = {y}");
        if inside {
            assert_eq!(
                (spans[0].enter.t, spans[0].exit.t),
                (f32::NEG_INFINITY, f32::INFINITY)
            );
            assert_eq!(
                (spans[0].enter.error, spans[0].enter.normal),
                (0.0, Vec3::Y)
            );
        }
    }
    // Nearly parallel: a crossing beyond MAX_PLANE_DISTANCE counts as parallel.
    let r = ray_of([0.0, 1.0, 0.0], [1.0, -1e-35, 0.0]);
    assert_eq!(ground.closest_hit(&r, Interval::POSITIVE), None);
    let r = ray_of([0.0, 1.0, 0.0], [1.0, -1e-20, 0.0]);
    let hit = ground
        .closest_hit(&r, Interval::POSITIVE)
        .expect("1e20 away is within range");
    assert!(hit.t <= MAX_PLANE_DISTANCE && hit.error.is_finite());
}

#[test]
fn back_faces_are_culled_on_request() {
    let wall = Plane::new(0.0, 0.0, -1.0, 5.0).unwrap(); // z = 5, facing −z
    let front = ray_of([0.0; 3], [0.0, 0.0, 1.0]);
    let back = ray_of([0.0, 0.0, 10.0], [0.0, 0.0, -1.0]);
    for p in [wall, wall.one_sided()] {
        let hit = p.closest_hit(&front, Interval::POSITIVE).unwrap();
        assert_eq!((hit.t, hit.normal, hit.entering), (5.0, -Vec3::Z, true));
        assert!(p.any_hit(&front, Interval::POSITIVE));
    }
    let hit = wall.closest_hit(&back, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.entering), (5.0, false));
    assert_eq!(
        wall.one_sided().closest_hit(&back, Interval::POSITIVE),
        None
    );
    assert!(!wall.one_sided().any_hit(&back, Interval::POSITIVE));
    // Spans of the solid are unaffected by culling.
    let mut spans = Spans::<1>::new();
    wall.one_sided()
        .spans(&back, Interval::POSITIVE, &mut spans)
        .unwrap();
    assert_eq!(
        (spans[0].enter.t, spans[0].exit.t),
        (f32::NEG_INFINITY, 5.0)
    );
}

#[test]
fn ranges_are_open() {
    let wall = Plane::new(0.0, 0.0, 1.0, -5.0).unwrap();
    let r = ray_of([0.0; 3], [0.0, 0.0, 1.0]);
    let t = |range| wall.closest_hit(&r, range).map(|h| h.t);
    assert_eq!(t(Interval::POSITIVE), Some(5.0));
    assert_eq!(t(Interval::new(0.0, 5.0)), None);
    assert_eq!(t(Interval::new(5.0, 9.0)), None);
    assert_eq!(t(Interval::new(f32::NAN, 9.0)), None);
    // The origin on the plane: t = 0 is excluded from (0, ∞).
    let on = ray_of([0.0, 0.0, 5.0], [0.0, 1.0, 1.0]);
    assert_eq!(wall.closest_hit(&on, Interval::POSITIVE), None);
    assert_eq!(wall.closest_hit(&on, Interval::ALL).map(|h| h.t), Some(0.0));
}

#[test]
fn huge_and_tiny_components() {
    // A plane far out, rays with tiny and huge direction components.
    let far = Plane::new(1e-30, 2e-30, -3e-30, 1e-19).unwrap();
    for d in [
        [1e-38_f32, 0.0, 0.0],
        [3e38, -3e38, 3e38],
        [0.0, 0.0, -f32::from_bits(1)],
        [1.0, 1e-30, 1e30],
    ] {
        let r = ray_of([1.0, 2.0, 3.0], d);
        let want = reference::closest_hit(
            [1.0, 2.0, 3.0],
            d,
            [1e-30, 2e-30, -3e-30, 1e-19],
            0.0,
            f64::INFINITY,
        );
        let got = far.closest_hit(&r, Interval::POSITIVE);
        assert_eq!(got.is_some(), want.is_some(), "{d:?}");
        if let (Some(g), Some(w)) = (got, want) {
            assert!(ulp_error(g.t, w.t) <= 4.0, "{} vs {}", g.t, w.t);
        }
    }
    let limit = rayhit::MAX_COORD;
    let p = Plane::new(1.0, 1.0, 1.0, -limit).unwrap();
    let r = ray_of([-limit, limit, -limit], [1.0, 1.0, 1.0]);
    let hit = p.closest_hit(&r, Interval::POSITIVE).unwrap();
    let want = reference::closest_hit(
        [-limit, limit, -limit],
        [1.0, 1.0, 1.0],
        [1.0, 1.0, 1.0, -limit],
        0.0,
        f64::INFINITY,
    );
    assert!(ulp_error(hit.t, want.unwrap().t) <= 2.0);
}

#[test]
fn through_a_point() {
    let p = Plane::through(Vec3::new(0.0, 3.0, 0.0), Vec3::new(0.0, 1.0, 1.0)).unwrap();
    let r = ray_of([0.0, 3.0, -4.0], [0.0, 0.0, 1.0]);
    let hit = p.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert!((hit.t - 4.0).abs() <= 4.0 * f32::EPSILON);
    // The origin is below the plane, and the ray leaves along the normal.
    assert!(!hit.entering);
}

/// Inputs the fuzzer found (fuzz/, target `plane`), decoded: each once broke
/// the error bound or the agreement with the reference.
#[test]
fn fuzz_findings() {
    // A subnormal normal and a subnormal origin: the coefficients must be
    // lifted all the way into [1, 4), or v_o underflows (10⁴ ULP off).
    let coeffs = [2.05e-43_f32, 0.0, 0.0, 0.0];
    let (o, d) = (
        [1.745232e-39_f32, 4.5598e-41, -9.264185e-28],
        [-1.0633824e37_f32, 5.83e-43, 2.05e-43],
    );
    let p = Plane::new(coeffs[0], coeffs[1], coeffs[2], coeffs[3]).unwrap();
    let r = ray_of(o, d);
    let want = reference::closest_hit(o, d, coeffs, 0.0, f64::INFINITY).unwrap();
    let got = p.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert!(ulp_error(got.t, want.t) <= 4.0, "{} vs {}", got.t, want.t);
    assert!(reference::distance_to_surface(point_f64(&r, &got), coeffs) <= f64::from(got.error));
    // Hit points near the smallest subnormals: the bound keeps a floor for
    // the underflow of N·p + d, so a span end at t ≈ −7.4e-40 is covered.
    let coeffs = [-3.9443045e-31_f32, 2.96e-43, 0.0, 0.0];
    let (o, d) = (
        [7.44779e-40_f32, 1.747784e-39, 0.0],
        [9.371057e37_f32, 2.96e-43, -1.0932873e12],
    );
    let p = Plane::new(coeffs[0], coeffs[1], coeffs[2], coeffs[3]).unwrap();
    let r = ray_of(o, d);
    let mut spans = Spans::<1>::new();
    p.spans(&r, Interval::ALL, &mut spans).unwrap();
    for end in [spans[0].enter, spans[0].exit]
        .into_iter()
        .filter(|h| h.t.is_finite())
    {
        assert!(
            reference::distance_to_surface(point_f64(&r, &end), coeffs) <= f64::from(end.error)
        );
        assert!(end.error > 0.0);
    }
}
