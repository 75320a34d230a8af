//! The axis-aligned box against the f64 reference: the accuracy bars at
//! every scale, the conservative-culling promise (never a miss of a ray the
//! reference says hits, ill-conditioned rays included), the hard cases,
//! spans, error bounds, secondary rays, and bad input.

mod common;

use common::{
    closest_ts, per_scale, point_f64, ray_of, show, Distribution, PerScale, RAYS, SCALES,
};
use rayhit::glam::Vec3;
use rayhit::{Aabb, AabbError, Full, Hit, Interval, Ray, Solid, Spans, Surface, MAX_COORD};
use rayhit_reference::boxes::{self as reference, BoxCase, HARD_KINDS};
use rayhit_reference::measure::{samples, truths, Truth};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use std::sync::OnceLock;

/// The core's box and ray for a case (the distributions give valid input).
fn box_case(c: &BoxCase) -> (Aabb, Ray) {
    let b = Aabb::new(Vec3::from(c.min), Vec3::from(c.max)).expect("valid box");
    (b, ray_of(c.origin, c.direction))
}

fn distribution(scale: f64) -> &'static Distribution<BoxCase> {
    static CACHE: PerScale<BoxCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = reference::box_cases(scale, RAYS, 5000 + k);
        let truth = truths(&cases, 6000 + k);
        (cases, truth)
    })
}

fn hard() -> &'static (Vec<BoxCase>, Vec<Truth>) {
    static CACHE: OnceLock<(Vec<BoxCase>, Vec<Truth>)> = OnceLock::new();
    CACHE.get_or_init(|| {
        let cases = reference::box_hard_cases(9 * 10_000, 5100);
        let truth = truths(&cases, 5200);
        (cases, truth)
    })
}

type Query = fn(&Aabb, &Ray, Interval) -> Option<Hit>;

fn robust(b: &Aabb, r: &Ray, range: Interval) -> Option<Hit> {
    b.closest_hit(r, range)
}

fn naive(b: &Aabb, r: &Ray, range: Interval) -> Option<Hit> {
    b.closest_hit_naive(r, range)
}

fn answers(query: Query, cases: &[BoxCase]) -> Vec<Option<f32>> {
    closest_ts(cases, box_case, query)
}

/// The conservative-culling promise on every ray, ill-conditioned or not:
/// the number of rays whose line, as the query sees it (the `Ray`'s f32
/// origin and unit direction), meets the box per the reference, that the
/// query misses. (Against the user's unnormalised direction the lines
/// differ by `Ray::new`'s rounding, ≤ 3u per component: see
/// `misses_against_the_users_line_are_ill_conditioned`.)
fn false_misses(query: Query, cases: &[BoxCase]) -> usize {
    cases
        .iter()
        .filter(|c| {
            let (b, r) = box_case(c);
            let want = reference::closest_hit(
                r.origin().to_array(),
                r.direction().to_array(),
                c.min,
                c.max,
                0.0,
                f64::INFINITY,
            );
            want.is_some() && query(&b, &r, Interval::POSITIVE).is_none()
        })
        .count()
}

/// Against the reference on the user's own direction, a miss of a ray that
/// hits happens only where `Ray::new`'s rounding of the direction moves the
/// line across an edge: on ill-conditioned rays, never on well-conditioned
/// ones (that is the wrong-classification bar, asserted on its own).
#[test]
fn misses_against_the_users_line_are_ill_conditioned() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let mut missed = 0;
        for (c, t) in cases.iter().zip(truth) {
            let (b, r) = box_case(c);
            if t.hit.is_some() && b.closest_hit(&r, Interval::POSITIVE).is_none() {
                assert!(t.ill_conditioned, "a well-conditioned miss: {c:?}");
                missed += 1;
            }
        }
        eprintln!("D/r = {scale:e}: {missed} ill-conditioned rays missed against the user's line");
    }
}

#[test]
fn robust_meets_the_accuracy_bars_and_never_misses_at_every_scale() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let s = Stats::from_samples(&samples(truth, &answers(robust, cases)));
        show("box robust", scale, &s);
        assert!(s.p99_ulp <= 4.0, "p99 {} ULP at D/r = {scale}", s.p99_ulp);
        assert!(s.max_ulp <= 64.0, "max {} ULP at D/r = {scale}", s.max_ulp);
        let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
        assert!(
            s.wrong_class_rate <= wrong_bar,
            "wrong class {} at D/r = {scale}",
            s.wrong_class_rate
        );
        assert!(
            s.hit_rate > 0.2 && s.hit_rate < 0.8,
            "hit rate {}",
            s.hit_rate
        );
        assert_eq!(false_misses(robust, cases), 0, "a false miss at {scale}");
    }
}

#[test]
fn hard_cases_never_miss_and_stay_accurate() {
    let (cases, truth) = hard();
    let t32 = answers(robust, cases);
    let n = HARD_KINDS.len();
    for (k, kind) in HARD_KINDS.iter().enumerate() {
        let pick = |i: &usize| i % n == k;
        let idx: Vec<usize> = (0..cases.len()).filter(pick).collect();
        let c: Vec<BoxCase> = idx.iter().map(|&i| cases[i]).collect();
        let tr: Vec<Truth> = idx.iter().map(|&i| truth[i]).collect();
        let t: Vec<Option<f32>> = idx.iter().map(|&i| t32[i]).collect();
        let s = Stats::from_samples(&samples(&tr, &t));
        show(kind, 0.0, &s);
        assert_eq!(false_misses(robust, &c), 0, "{kind}: a false miss");
        // Well-conditioned rays of every kind: the same bars as the
        // distributions (the edge and corner rays are mostly
        // ill-conditioned, by construction; the rest are measured).
        if s.ill_conditioned_rate < 1.0 {
            assert!(s.p99_ulp <= 4.0, "{kind}: p99 {}", s.p99_ulp);
            assert!(s.max_ulp <= 64.0, "{kind}: max {}", s.max_ulp);
            assert!(s.wrong_class_rate <= 1e-4, "{kind}: {}", s.wrong_class_rate);
        }
    }
}

#[test]
fn the_notes_form_fails_where_the_robust_form_does_not() {
    // Rays in the plane of a face with a zero direction component: 0·∞ is
    // NaN, and the plain comparisons misplace it.
    let (cases, truth) = hard();
    let idx: Vec<usize> = (0..cases.len())
        .filter(|i| HARD_KINDS[i % HARD_KINDS.len()] == "parallel_on_slab_plane")
        .collect();
    let c: Vec<BoxCase> = idx.iter().map(|&i| cases[i]).collect();
    let tr: Vec<Truth> = idx.iter().map(|&i| truth[i]).collect();
    let s = Stats::from_samples(&samples(&tr, &answers(naive, &c)));
    show("parallel naive", 0.0, &s);
    let missed = false_misses(naive, &c);
    eprintln!("naive misses {missed} of {} rays in a face plane", c.len());
    assert!(missed > 0);
    assert_eq!(false_misses(robust, &c), 0);
}

/// Every hit on every distribution and hard case: t in range and finite, a
/// unit axis normal facing the way `entering` says, and `ray.at(t)` within
/// `hit.error` of the exact surface.
#[test]
fn error_bounds_cover_the_hit_point_and_normals_are_axes() {
    let mut all: Vec<&BoxCase> = SCALES
        .iter()
        .flat_map(|&s| distribution(s).0.iter().take(30_000))
        .collect();
    all.extend(hard().0.iter());
    for (name, query) in [("robust", robust as Query), ("naive", naive as Query)] {
        for c in &all {
            let (b, r) = box_case(c);
            for range in [Interval::POSITIVE, Interval::ALL] {
                let Some(hit) = query(&b, &r, range) else {
                    continue;
                };
                assert!(range.contains(hit.t) && hit.t.is_finite(), "{name} {c:?}");
                let n = hit.normal.to_array();
                assert_eq!(n.iter().filter(|x| **x == 0.0).count(), 2, "{name}");
                assert_eq!(hit.normal.length(), 1.0);
                if name == "robust" {
                    // The entry face faces the ray; the exit face faces away.
                    assert_eq!(hit.normal.dot(r.direction()) < 0.0, hit.entering, "{c:?}");
                }
                let distance = reference::distance_to_surface(point_f64(&r, &hit), c.min, c.max);
                assert!(
                    distance <= f64::from(hit.error) && hit.error.is_finite(),
                    "{name}: {distance} from the surface, bound {} ({c:?})",
                    hit.error
                );
            }
        }
    }
}

/// `any_hit` is the same decision; spans agree with the reference on
/// well-conditioned rays, and their first end in range is the closest hit.
#[test]
fn any_hit_and_spans_agree() {
    let mut errors = Vec::new();
    let mut sets: Vec<&(Vec<BoxCase>, Vec<Truth>)> =
        SCALES.iter().map(|&s| distribution(s)).collect();
    sets.push(hard());
    for (cases, truth) in sets {
        let mut wrong = 0;
        for (c, t) in cases.iter().zip(truth).take(50_000) {
            let (b, r) = box_case(c);
            let hit = b.closest_hit(&r, Interval::POSITIVE);
            assert_eq!(b.any_hit(&r, Interval::POSITIVE), hit.is_some());
            let mut spans = Spans::<1>::new();
            b.spans(&r, Interval::ALL, &mut spans).unwrap();
            if let Some(s) = spans.first() {
                assert!(s.enter.entering && !s.exit.entering && s.enter.t <= s.exit.t);
            }
            let mut ahead = Spans::<1>::new();
            b.spans(&r, Interval::POSITIVE, &mut ahead).unwrap();
            assert_eq!(ahead.first_hit(Interval::POSITIVE), hit, "{c:?}");
            if t.ill_conditioned {
                continue;
            }
            let want = reference::spans(
                c.origin,
                c.direction,
                c.min,
                c.max,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            if spans.len() != want.len() {
                wrong += 1;
            }
            if let (Some(got), Some(want), Some(_)) = (spans.first(), want.first(), t.hit) {
                errors.push(ulp_error(got.enter.t, want.t_enter));
                errors.push(ulp_error(got.exit.t, want.t_exit));
            }
        }
        assert!(wrong <= 1, "{wrong} spans missing or extra");
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    eprintln!("span ends: {} p99 {p99:.2}", errors.len());
    assert!(p99 <= 4.0, "span ends p99 {p99}");
}

/// Secondary rays from `offset_origin` out through the face they hit do
/// not find the box again.
#[test]
fn secondary_rays_do_not_hit_the_box_again() {
    let mut checked = 0;
    for scale in SCALES {
        for c in distribution(scale).0.iter().take(20_000) {
            let (b, r) = box_case(c);
            let Some(hit) = b.closest_hit(&r, Interval::POSITIVE) else {
                continue;
            };
            let d = r.direction();
            let n = hit.normal;
            let mirror = if hit.entering {
                d - n * (2.0 * d.dot(n))
            } else {
                d
            };
            for out in [mirror, n] {
                if out.dot(n) <= 0.0 {
                    continue;
                }
                let spawned = Ray::new(hit.offset_origin(&r, out), out).unwrap();
                assert_eq!(b.closest_hit(&spawned, Interval::POSITIVE), None, "{c:?}");
                assert!(!b.any_hit(&spawned, Interval::POSITIVE));
            }
            checked += 1;
        }
    }
    assert!(checked > 20_000, "only {checked}");
}

#[test]
fn zero_and_negative_zero_directions_and_origins_on_slab_planes() {
    let unit = Aabb::new(Vec3::ZERO, Vec3::ONE).unwrap();
    // Along an edge of the box, with ±0 in the other components.
    for (o, d) in [
        ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
        ([-1.0, 0.0, 0.0], [1.0, -0.0, -0.0]),
        ([-1.0, 1.0, 1.0], [1.0, -0.0, 0.0]),
        ([2.0, 1.0, 0.0], [-1.0, 0.0, -0.0]),
        ([0.5, 1.0, -3.0], [-0.0, 0.0, 1.0]),
    ] {
        let r = ray_of(o, d);
        let hit = unit
            .closest_hit(&r, Interval::POSITIVE)
            .unwrap_or_else(|| panic!("{o:?} {d:?} misses"));
        let want = reference::closest_hit(o, d, [0.0; 3], [1.0; 3], 0.0, f64::INFINITY).unwrap();
        assert_eq!(f64::from(hit.t), want.t, "{o:?} {d:?}");
        assert!(hit.entering);
        assert_eq!(hit.normal.to_array().map(f64::from), want.normal);
    }
    // Just outside a face plane, parallel: a miss, whatever the zero's sign.
    for d in [[1.0, 0.0, 0.0], [1.0, -0.0, 0.0]] {
        let r = ray_of([-1.0, -1e-7, 0.5], d);
        assert_eq!(unit.closest_hit(&r, Interval::ALL), None);
        let mut spans = Spans::<1>::new();
        unit.spans(&r, Interval::ALL, &mut spans).unwrap();
        assert!(spans.is_empty());
    }
    // The origin on a face, leaving the box or entering it.
    let r = ray_of([0.0, 0.5, 0.5], [-1.0, 0.0, 0.0]);
    assert_eq!(unit.closest_hit(&r, Interval::POSITIVE), None);
    let hit = unit.closest_hit(&r, Interval::ALL).unwrap();
    assert_eq!((hit.t, hit.entering), (-1.0, true));
    let r = ray_of([0.0, 0.5, 0.5], [1.0, 0.0, 0.0]);
    let hit = unit.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.normal, hit.entering), (1.0, Vec3::X, false));
    // A subnormal direction component: 1/d overflows to ∞, still no NaN.
    let tiny = f32::from_bits(3);
    let r = ray_of([0.0, 0.5, -1.0], [tiny, 0.0, 1.0]);
    let hit = unit.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.normal), (1.0, -Vec3::Z));
}

#[test]
fn edges_and_corners_report_the_lowest_axis() {
    let unit = Aabb::new(Vec3::ZERO, Vec3::ONE).unwrap();
    // Through the corner (0, 0, 0) along the diagonal: all three faces tie.
    let r = ray_of([-1.0; 3], [1.0; 3]);
    let hit = unit.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!(hit.normal, -Vec3::X);
    // Through the edge x = 1, z = 1 from (2, 0.5, 2) towards −x, −z.
    let r = ray_of([2.0, 0.5, 2.0], [-1.0, 0.0, -1.0]);
    let hit = unit.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.normal, hit.entering), (Vec3::X, true));
    // Out through the far corner: the exit face is x's too.
    let r = ray_of([0.5; 3], [1.0; 3]);
    let hit = unit.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.normal, hit.entering), (Vec3::X, false));
}

#[test]
fn flat_boxes_are_rectangles() {
    let flat = Aabb::new(Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 1.0, 2.0)).unwrap();
    let r = ray_of([0.5, 0.5, 0.0], [0.0, 0.0, 1.0]);
    let hit = flat.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.normal, hit.entering), (2.0, -Vec3::Z, true));
    let mut spans = Spans::<1>::new();
    flat.spans(&r, Interval::POSITIVE, &mut spans).unwrap();
    assert_eq!((spans[0].enter.t, spans[0].exit.t), (2.0, 2.0));
    // In its plane: through the rectangle's edge.
    let r = ray_of([-1.0, 0.5, 2.0], [1.0, 0.0, 0.0]);
    let hit = flat.closest_hit(&r, Interval::POSITIVE).unwrap();
    assert_eq!((hit.t, hit.normal), (1.0, -Vec3::X));
}

#[test]
fn spans_respect_the_range_and_the_capacity() {
    let b = Aabb::new(Vec3::new(-1.0, -1.0, 4.0), Vec3::new(1.0, 1.0, 6.0)).unwrap();
    let r = ray_of([0.0; 3], [0.0, 0.0, 1.0]);
    let mut none = Spans::<0>::new();
    assert_eq!(b.spans(&r, Interval::POSITIVE, &mut none), Err(Full));
    let mut one = Spans::<1>::new();
    b.spans(&r, Interval::new(4.5, 5.0), &mut one).unwrap();
    assert_eq!((one[0].enter.t, one[0].exit.t), (4.0, 6.0));
    b.spans(&r, Interval::new(6.0, 9.0), &mut one).unwrap();
    assert!(one.is_empty());
    b.spans(&r, Interval::new(0.0, 4.0), &mut one).unwrap();
    assert!(one.is_empty());
    let t = |range| b.closest_hit(&r, range).map(|h| (h.t, h.entering));
    assert_eq!(t(Interval::POSITIVE), Some((4.0, true)));
    assert_eq!(t(Interval::new(4.0, 100.0)), Some((6.0, false)));
    assert_eq!(t(Interval::new(6.0, 100.0)), None);
    assert_eq!(t(Interval::new(f32::NAN, 100.0)), None);
    assert_eq!(t(Interval::new(0.0, f32::NAN)), None);
    assert_eq!(t(Interval::new(5.0, 5.0)), None);
}

#[test]
fn constructor_rejects_bad_input() {
    let ok = Vec3::ONE;
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for i in 0..3 {
            let mut v = Vec3::ZERO;
            v[i] = bad;
            assert_eq!(Aabb::new(v, ok), Err(AabbError::MinNotFinite));
            assert_eq!(Aabb::new(-ok, v), Err(AabbError::MaxNotFinite));
        }
    }
    let far = 2.0 * MAX_COORD;
    assert_eq!(
        Aabb::new(Vec3::new(-far, 0.0, 0.0), ok),
        Err(AabbError::TooFar)
    );
    assert_eq!(
        Aabb::new(Vec3::ZERO, Vec3::new(0.0, far, 0.0)),
        Err(AabbError::TooFar)
    );
    assert_eq!(Aabb::new(ok, Vec3::ZERO), Err(AabbError::Inverted));
    assert_eq!(
        Aabb::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 1.0, 0.5)),
        Err(AabbError::Inverted)
    );
    let limit = Vec3::splat(MAX_COORD);
    let huge = Aabb::new(-limit, limit).unwrap();
    assert_eq!(huge.bounds().min, -limit);
    // A ray at the coordinate limit into the largest box: finite answers.
    let r = ray_of([MAX_COORD, MAX_COORD, MAX_COORD], [-1.0, -1.0, -1e-30]);
    let hit = huge.closest_hit(&r, Interval::ALL).unwrap();
    assert!(hit.t.is_finite() && hit.error.is_finite());
}

/// Inputs the fuzzer found (fuzz/, target `boxes`), decoded.
#[test]
fn fuzz_findings() {
    // An origin on the face z = max with a subnormal d_z leaving through
    // it: 1/d_z overflows and 0·∞ was NaN, discarded as if the ray lay in
    // the face's plane, so the box was hit at y's face (z = 8.8e-43 > max).
    let c = BoxCase {
        origin: [4e-45, 0.000_946_044_9, 0.0],
        direction: [9.440_747e-38, -0.371_094_38, 3.4371e-40],
        min: [-0.372_543_33, -0.372_549, -0.372_549],
        max: [1.751_717e-38, 1.102_031_3e-38, 0.0],
    };
    let (b, r) = box_case(&c);
    let want = reference::closest_hit(c.origin, c.direction, c.min, c.max, 0.0, f64::INFINITY);
    assert_eq!(want, None);
    assert_eq!(b.closest_hit(&r, Interval::POSITIVE), None);
    assert!(!b.any_hit(&r, Interval::POSITIVE));
    // Behind the origin the ray does cross the box: at t = 0 it leaves
    // through z = max, which the reference agrees is the span's exit.
    let mut spans = Spans::<1>::new();
    b.spans(&r, Interval::ALL, &mut spans).unwrap();
    let want = reference::spans(
        c.origin,
        c.direction,
        c.min,
        c.max,
        f64::NEG_INFINITY,
        f64::INFINITY,
    );
    assert_eq!(spans.len(), want.len());
}

/// The second finding: a subnormal d_z and an origin a subnormal away from
/// the face z = max, so the crossing is at t = 0.5 although 1/d_z = −∞
/// made the product +∞ (a false miss of the ray's own line).
#[test]
fn fuzz_finding_subnormal_crossing() {
    let c = BoxCase {
        origin: [4e-45, 1.102_026e-38, 1e-45],
        direction: [9.440_748e-38, -3.674_034_4e28, -1.142_685_6e-16],
        min: [-0.372_543_33, -389_640.0, -0.390_127_12],
        max: [1.751_717e-38, 1.102_031_3e-38, 0.0],
    };
    let (b, r) = box_case(&c);
    let own = reference::closest_hit(
        r.origin().to_array(),
        r.direction().to_array(),
        c.min,
        c.max,
        0.0,
        f64::INFINITY,
    )
    .unwrap();
    let hit = b
        .closest_hit(&r, Interval::POSITIVE)
        .expect("the ray's line enters at t = 0.5");
    assert_eq!((f64::from(hit.t), hit.entering), (own.t, true));
    assert_eq!(hit.normal, Vec3::Z);
}
