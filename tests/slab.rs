//! The slab against the f64 reference: the accuracy bars at every scale,
//! rays from inside and parallel to the faces, spans, error bounds, flat
//! slabs and bad input.

mod common;

use common::{
    closest_ts, per_scale, point_f64, ray_of, show, unit_defect, Distribution, PerScale, RAYS,
    SCALES,
};
use rayhit::glam::Vec3;
use rayhit::math::Libm;
use rayhit::{
    normal_tolerance, Hit, Interval, PlaneError, Ray, Slab, SlabError, Solid, Spans, Surface,
};
use rayhit_reference::measure::{samples, truths, Truth};
use rayhit_reference::slab::{self as reference, SlabCase};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use std::sync::OnceLock;

fn slab_case(c: &SlabCase) -> (Slab, Ray) {
    let s = Slab::new(Vec3::from(c.normal), c.lo, c.hi).expect("valid slab");
    (s, ray_of(c.origin, c.direction))
}

fn distribution(scale: f64) -> &'static Distribution<SlabCase> {
    static CACHE: PerScale<SlabCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = reference::slab_cases(scale, RAYS, 7000 + k);
        let truth = truths(&cases, 8000 + k);
        (cases, truth)
    })
}

type Query = fn(&Slab, &Ray, Interval) -> Option<Hit>;

fn robust(s: &Slab, r: &Ray, range: Interval) -> Option<Hit> {
    s.closest_hit(r, range)
}

fn naive(s: &Slab, r: &Ray, range: Interval) -> Option<Hit> {
    s.closest_hit_naive(r, range)
}

fn stats_of(query: Query, cases: &[SlabCase], truth: &[Truth]) -> Stats {
    Stats::from_samples(&samples(truth, &closest_ts(cases, slab_case, query)))
}

#[test]
fn robust_meets_the_accuracy_bars_at_every_scale() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let s = stats_of(robust, cases, truth);
        show("slab robust", scale, &s);
        // The robust plane's figure: p99 ≤ 2 ULP (each face is one).
        assert!(s.p99_ulp <= 2.0, "p99 {} ULP at {scale}", s.p99_ulp);
        assert!(s.max_ulp <= 64.0, "max {} ULP at {scale}", s.max_ulp);
        let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
        assert!(
            s.wrong_class_rate <= wrong_bar,
            "wrong {}",
            s.wrong_class_rate
        );
        assert!(
            s.hit_rate > 0.3 && s.hit_rate < 0.7,
            "hit rate {}",
            s.hit_rate
        );
        let n = stats_of(naive, cases, truth);
        show("slab naive", scale, &n);
    }
}

#[test]
fn error_bounds_cover_the_hit_point_and_normals_are_unit() {
    let tolerance = f64::from(normal_tolerance::<Libm>());
    for scale in SCALES {
        for c in distribution(scale).0.iter().take(30_000) {
            let (s, r) = slab_case(c);
            for (name, query) in [("robust", robust as Query), ("naive", naive as Query)] {
                for range in [Interval::POSITIVE, Interval::ALL] {
                    let Some(hit) = query(&s, &r, range) else {
                        continue;
                    };
                    assert!(range.contains(hit.t) && hit.t.is_finite());
                    let distance =
                        reference::distance_to_surface(point_f64(&r, &hit), c.normal, c.lo, c.hi);
                    assert!(
                        distance <= f64::from(hit.error),
                        "{name}: {distance} > {} ({c:?})",
                        hit.error
                    );
                    assert!(unit_defect(hit.normal) <= tolerance);
                    assert_eq!(
                        hit.entering,
                        hit.normal.dot(r.direction()) < 0.0,
                        "{name} {c:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn any_hit_and_spans_agree_with_the_reference() {
    let mut errors = Vec::new();
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        for (c, t) in cases.iter().zip(truth).take(50_000) {
            let (s, r) = slab_case(c);
            let hit = s.closest_hit(&r, Interval::POSITIVE);
            assert_eq!(s.any_hit(&r, Interval::POSITIVE), hit.is_some());
            let mut spans = Spans::<1>::new();
            s.spans(&r, Interval::POSITIVE, &mut spans).unwrap();
            assert_eq!(spans.first_hit(Interval::POSITIVE), hit);
            s.spans(&r, Interval::ALL, &mut spans).unwrap();
            let want = reference::spans(
                c.origin,
                c.direction,
                c.normal,
                c.lo,
                c.hi,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            if t.ill_conditioned {
                continue;
            }
            assert_eq!(spans.len(), want.len(), "{c:?}");
            if let (Some(g), Some(w)) = (spans.first(), want.first()) {
                assert!(g.enter.entering && !g.exit.entering && g.enter.t <= g.exit.t);
                errors.push(ulp_error(g.enter.t, w.t_enter));
                errors.push(ulp_error(g.exit.t, w.t_exit));
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    eprintln!("slab span ends: {} p99 {p99:.2}", errors.len());
    assert!(p99 <= 2.0, "span ends p99 {p99}");
}

#[test]
fn parallel_inside_and_flat() {
    // 1 ≤ y ≤ 3.
    let s = Slab::new(Vec3::new(0.0, 2.0, 0.0), 2.0, 6.0).unwrap();
    let mut spans = Spans::<1>::new();
    for (y, inside) in [
        (2.0, true),
        (1.0, true),
        (3.0, true),
        (0.5, false),
        (3.5, false),
    ] {
        let r = ray_of([0.0, y, 0.0], [1.0, 0.0, 1.0]);
        assert_eq!(s.closest_hit(&r, Interval::ALL), None);
        assert_eq!(s.closest_hit_naive(&r, Interval::ALL), None);
        s.spans(&r, Interval::ALL, &mut spans).unwrap();
        assert_eq!(spans.len(), usize::from(inside), "y = {y}");
        if inside {
            assert_eq!(
                (spans[0].enter.t, spans[0].exit.t),
                (f32::NEG_INFINITY, f32::INFINITY)
            );
        }
    }
    // From inside: the exit, facing along the ray.
    let r = ray_of([0.0, 2.0, 0.0], [0.0, -1.0, 0.0]);
    let hit = s.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.normal, hit.entering), (1.0, -Vec3::Y, false));
    // Restart past the entry finds the exit; open ranges.
    let r = ray_of([0.0; 3], [0.0, 1.0, 0.0]);
    let t = |range| s.closest_hit(&r, range).map(|h| (h.t, h.entering));
    assert_eq!(t(Interval::new(1.0, 10.0)), Some((3.0, false)));
    assert_eq!(t(Interval::new(3.0, 10.0)), None);
    assert_eq!(t(Interval::new(f32::NAN, 10.0)), None);
    // A flat slab: a zero-length span.
    let flat = Slab::new(Vec3::Y, 1.0, 1.0).unwrap();
    flat.spans(&r, Interval::POSITIVE, &mut spans).unwrap();
    assert_eq!((spans[0].enter.t, spans[0].exit.t), (1.0, 1.0));
    assert_eq!(
        flat.closest_hit(&r, Interval::POSITIVE).map(|h| h.t),
        Some(1.0)
    );
}

#[test]
fn constructor_rejects_bad_input() {
    assert_eq!(Slab::new(Vec3::X, 1.0, 0.0), Err(SlabError::Inverted));
    assert_eq!(
        Slab::new(Vec3::ZERO, 0.0, 1.0),
        Err(SlabError::Plane(PlaneError::NormalZero))
    );
    for bad in [f32::NAN, f32::INFINITY] {
        assert_eq!(
            Slab::new(Vec3::new(bad, 0.0, 0.0), 0.0, 1.0),
            Err(SlabError::Plane(PlaneError::NormalNotFinite))
        );
        assert_eq!(
            Slab::new(Vec3::X, bad, 1.0),
            Err(SlabError::Plane(PlaneError::OffsetNotFinite))
        );
        assert_eq!(
            Slab::new(Vec3::X, 0.0, bad),
            Err(SlabError::Plane(PlaneError::OffsetNotFinite))
        );
    }
    assert_eq!(
        Slab::new(Vec3::X, 0.0, 1e13),
        Err(SlabError::Plane(PlaneError::OffsetTooFar))
    );
}
