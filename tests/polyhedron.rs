//! The convex polyhedron against the f64 reference: the accuracy bars at
//! every scale, the conservative-culling promise (never a miss of a ray
//! whose own line the reference says hits), the hard cases, the entering
//! and exiting faces, spans, error bounds, bounds, the constructors (every
//! error variant) and agreement of `from_points`, `from_planes` and `Aabb`.
#![cfg(feature = "polyhedron")]

mod common;

use common::{closest_ts, per_scale, point_f64, ray_of, show, Distribution, PerScale, SCALES};
use rayhit::glam::Vec3;
use rayhit::{
    Aabb, Bounds, ConvexPolyhedron, Hit, Interval, PolyhedronError, Ray, Solid, Spans, Surface,
    MAX_COORD,
};
use rayhit_reference::boxes;
use rayhit_reference::measure::{samples, truths, Truth};
use rayhit_reference::polyhedron::{
    self as reference, PolyhedronCase, FAMILIES, HARD_KINDS, UNIT_CUBE,
};
use rayhit_reference::stats::Stats;
use rayhit_reference::ulp::ulp_error;
use std::sync::OnceLock;

/// The capacity used throughout: the hulls of ≤ 10 points have ≤ 16 faces.
type Poly = ConvexPolyhedron<32>;

/// Rays per scale. The box and the triangle use 10⁵; a polyhedron case has
/// 6 + 4·(up to 16) inputs, and its conditioning test costs 33 reference
/// queries of up to 16 faces each, so 10⁵ rays here are the price of ten
/// box distributions. The wrong-classification bar of 1e-5 needs 10⁵.
const RAYS: usize = 100_000;

fn poly_case(c: &PolyhedronCase) -> (Poly, Ray) {
    let p = Poly::from_planes(&c.planes).expect("valid polyhedron");
    (p, ray_of(c.origin, c.direction))
}

fn distribution(scale: f64) -> &'static Distribution<PolyhedronCase> {
    static CACHE: PerScale<PolyhedronCase> = [const { OnceLock::new() }; 4];
    per_scale(&CACHE, scale, |scale, k| {
        let cases = reference::polyhedron_cases(scale, RAYS, 7000 + k);
        let truth = truths(&cases, 8000 + k);
        (cases, truth)
    })
}

fn hard() -> &'static (Vec<PolyhedronCase>, Vec<Truth>) {
    static CACHE: OnceLock<(Vec<PolyhedronCase>, Vec<Truth>)> = OnceLock::new();
    CACHE.get_or_init(|| {
        let cases = reference::polyhedron_hard_cases(8 * 5_000, 7100);
        let truth = truths(&cases, 7200);
        (cases, truth)
    })
}

type Query = fn(&Poly, &Ray, Interval) -> Option<Hit>;

fn robust(p: &Poly, r: &Ray, range: Interval) -> Option<Hit> {
    p.closest_hit(r, range)
}

fn naive(p: &Poly, r: &Ray, range: Interval) -> Option<Hit> {
    p.closest_hit_naive(r, range)
}

fn answers(query: Query, cases: &[PolyhedronCase]) -> Vec<Option<f32>> {
    closest_ts(cases, poly_case, query)
}

/// The conservative-culling promise on every ray, ill-conditioned or not:
/// rays whose line as the query sees it (the `Ray`'s f32 origin and unit
/// direction) meets the polyhedron per the reference, that the query
/// misses.
fn false_misses(query: Query, cases: &[PolyhedronCase]) -> usize {
    cases
        .iter()
        .filter(|c| {
            let (p, r) = poly_case(c);
            let want = reference::closest_hit(
                r.origin().to_array(),
                r.direction().to_array(),
                &c.planes,
                0.0,
                f64::INFINITY,
            );
            want.is_some() && query(&p, &r, Interval::POSITIVE).is_none()
        })
        .count()
}

#[test]
fn robust_meets_the_accuracy_bars_and_never_misses_at_every_scale() {
    for scale in SCALES {
        let (cases, truth) = distribution(scale);
        let s = Stats::from_samples(&samples(truth, &answers(robust, cases)));
        show("polyhedron robust", scale, &s);
        let n = Stats::from_samples(&samples(truth, &answers(naive, cases)));
        show("polyhedron naive", scale, &n);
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

/// Each family on its own meets the bars (the far-from-origin family is
/// the one whose levels cancel).
#[test]
fn every_family_meets_the_bars() {
    for scale in [1.0, 1e6] {
        let (cases, truth) = distribution(scale);
        let t32 = answers(robust, cases);
        for (f, family) in FAMILIES.iter().enumerate() {
            let idx: Vec<usize> = (f..cases.len()).step_by(FAMILIES.len()).collect();
            let tr: Vec<Truth> = idx.iter().map(|&i| truth[i]).collect();
            let t: Vec<Option<f32>> = idx.iter().map(|&i| t32[i]).collect();
            let s = Stats::from_samples(&samples(&tr, &t));
            show(family, scale, &s);
            assert!(s.p99_ulp <= 4.0, "{family} at {scale}: p99 {}", s.p99_ulp);
            let wrong_bar = if scale >= 1e6 { 1e-4 } else { 1e-5 };
            // 25,000 rays a family: the bar is an expectation of 0.25 (2.5)
            // wrong rays, so at most one (three) is allowed.
            let allowed = (wrong_bar * idx.len() as f64).ceil() + 1.0;
            assert!(
                s.wrong_class_rate * idx.len() as f64 <= allowed,
                "{family} at {scale}: wrong class {}",
                s.wrong_class_rate
            );
        }
    }
}

#[test]
fn hard_cases_never_miss_and_stay_accurate() {
    let (cases, truth) = hard();
    let t32 = answers(robust, cases);
    let n = HARD_KINDS.len();
    for (k, kind) in HARD_KINDS.iter().enumerate() {
        let idx: Vec<usize> = (k..cases.len()).step_by(n).collect();
        let c: Vec<PolyhedronCase> = idx.iter().map(|&i| cases[i].clone()).collect();
        let tr: Vec<Truth> = idx.iter().map(|&i| truth[i]).collect();
        let t: Vec<Option<f32>> = idx.iter().map(|&i| t32[i]).collect();
        let s = Stats::from_samples(&samples(&tr, &t));
        show(kind, 0.0, &s);
        assert_eq!(false_misses(robust, &c), 0, "{kind}: a false miss");
        if s.ill_conditioned_rate < 1.0 {
            assert!(s.p99_ulp <= 4.0, "{kind}: p99 {}", s.p99_ulp);
            assert!(s.max_ulp <= 64.0, "{kind}: max {}", s.max_ulp);
            assert!(s.wrong_class_rate <= 1e-3, "{kind}: {}", s.wrong_class_rate);
        }
    }
}

/// Every hit: t in range and finite, a unit normal equal to the reported
/// face's, facing the way `entering` says, `ray.at(t)` within `hit.error`
/// of that face's plane, and inside every other half-space to within the
/// same bound plus the point's own rounding.
#[test]
fn hits_lie_on_their_face_within_the_error_bound() {
    let mut all: Vec<&PolyhedronCase> = SCALES
        .iter()
        .flat_map(|&s| distribution(s).0.iter().take(20_000))
        .collect();
    all.extend(hard().0.iter());
    for c in &all {
        let (p, r) = poly_case(c);
        for range in [Interval::POSITIVE, Interval::ALL] {
            let Some(fh) = p.closest_face_hit(&r, range) else {
                continue;
            };
            let hit = fh.hit;
            assert!(range.contains(hit.t) && hit.t.is_finite(), "{c:?}");
            assert_eq!(Some(hit.normal), p.normal(fh.face));
            assert!((hit.normal.length() - 1.0).abs() <= 6.0 * f32::EPSILON / 2.0);
            assert_eq!(hit.normal.dot(r.direction()) < 0.0, hit.entering, "{c:?}");
            let q = point_f64(&r, &hit);
            let plane = c.planes[fh.face];
            let d = reference::signed_distance(q, &plane).abs();
            assert!(
                d <= f64::from(hit.error) && hit.error.is_finite(),
                "{d} from the face plane, bound {} ({c:?})",
                hit.error
            );
            // Inside the others: t is off by a few ULP (well-conditioned)
            // or more near edges, so the slack is the bound plus 2⁻¹⁸ of
            // the point's magnitude and t (the point's own rounding and
            // 64 ULP of t, the max-ULP bar).
            let scale = q
                .iter()
                .map(|x| x.abs())
                .fold(f64::from(hit.t.abs()), f64::max);
            for (i, other) in c.planes.iter().enumerate() {
                let out = reference::signed_distance(q, other);
                assert!(
                    i == fh.face || out <= f64::from(hit.error) + scale * 2f64.powi(-18),
                    "{out} outside face {i} ({c:?})"
                );
            }
        }
    }
}

/// The entering and exiting faces are the reference's, except where the
/// line passes within a few ULP of an edge (where either face is right:
/// the check is then that the reported face's plane holds the point).
#[test]
fn entering_and_exiting_faces_are_the_references() {
    let mut compared = 0;
    let mut differ = 0;
    for scale in [1.0, 1e2] {
        let (cases, truth) = distribution(scale);
        for (c, t) in cases.iter().zip(truth).take(50_000) {
            if t.ill_conditioned {
                continue;
            }
            let (p, r) = poly_case(c);
            let (Some(span), Some(want)) = (
                p.span(&r, Interval::ALL),
                reference::interval(c.origin, c.direction, &c.planes),
            ) else {
                continue;
            };
            for (got, want) in [(span.enter, want.enter), (span.exit, want.exit)] {
                compared += 1;
                if got.face != want.face {
                    differ += 1;
                    // The other face passes through the same point.
                    let q = point_f64(&r, &got.hit);
                    let d = reference::signed_distance(q, &c.planes[want.face]).abs();
                    assert!(
                        d <= 1e-5 * (1.0 + q[0].abs()),
                        "face {} vs {}: {c:?}",
                        got.face,
                        want.face
                    );
                }
            }
        }
    }
    eprintln!("faces: {differ} of {compared} differ from the reference's (at edges)");
    assert!(compared > 40_000);
    // An edge within a few ULP of the line: about 10⁻⁶ of the rays.
    assert!(
        (differ as f64) < 1e-4 * compared as f64,
        "{differ} faces differ"
    );
}

/// `any_hit` is the same decision; spans agree with the reference on
/// well-conditioned rays, and their first end in range is the closest hit.
#[test]
fn any_hit_and_spans_agree() {
    let mut errors = Vec::new();
    let mut sets: Vec<&(Vec<PolyhedronCase>, Vec<Truth>)> =
        SCALES.iter().map(|&s| distribution(s)).collect();
    sets.push(hard());
    for (cases, truth) in sets {
        let mut wrong = 0;
        for (c, t) in cases.iter().zip(truth).take(30_000) {
            let (p, r) = poly_case(c);
            let hit = p.closest_hit(&r, Interval::POSITIVE);
            assert_eq!(p.any_hit(&r, Interval::POSITIVE), hit.is_some());
            let mut spans = Spans::<1>::new();
            p.spans(&r, Interval::ALL, &mut spans).unwrap();
            if let Some(s) = spans.first() {
                assert!(s.enter.entering && !s.exit.entering && s.enter.t <= s.exit.t);
            }
            let mut ahead = Spans::<1>::new();
            p.spans(&r, Interval::POSITIVE, &mut ahead).unwrap();
            assert_eq!(ahead.first_hit(Interval::POSITIVE), hit, "{c:?}");
            if t.ill_conditioned {
                continue;
            }
            let want = reference::spans(
                c.origin,
                c.direction,
                &c.planes,
                f64::NEG_INFINITY,
                f64::INFINITY,
            );
            if spans.len() != want.len() {
                // Only where rounding the direction moves the line across
                // an edge: on the ray's own line the reference agrees.
                let own = reference::spans(
                    r.origin().to_array(),
                    r.direction().to_array(),
                    &c.planes,
                    f64::NEG_INFINITY,
                    f64::INFINITY,
                );
                assert_eq!(spans.len(), own.len(), "{spans:?} vs {own:?} on {c:?}");
                wrong += 1;
            }
            if let (Some(got), Some(want), Some(_)) = (spans.first(), want.first(), t.hit) {
                errors.push(ulp_error(got.enter.t, want.t_enter));
                errors.push(ulp_error(got.exit.t, want.t_exit));
            }
        }
        // Lines through an edge or a vertex whose conditioning test (32
        // random trials, of the closest hit) missed the flipping
        // perturbation: the bars allow 10⁻⁴ of the rays of a distribution
        // (plus one) and 10⁻³ of the hard cases, built on edges.
        let allowed = if std::ptr::eq(cases, &hard().0) {
            1e-3
        } else {
            1e-4
        };
        let allowed = (allowed * cases.len().min(30_000) as f64).ceil() as usize + 1;
        assert!(wrong <= allowed, "{wrong} spans missing or extra");
    }
    errors.sort_by(f64::total_cmp);
    let p99 = errors[(errors.len() as f64 * 0.99).ceil() as usize - 1];
    eprintln!("span ends: {} p99 {p99:.2}", errors.len());
    assert!(p99 <= 4.0, "span ends p99 {p99}");
}

/// The bounds hold every vertex of the reference.
#[test]
fn bounds_contain_the_vertices() {
    for scale in [1.0, 1e4] {
        for c in distribution(scale).0.iter().take(5_000) {
            let (p, _) = poly_case(c);
            let b = p.bounds();
            for v in reference::vertices(&c.planes) {
                for i in 0..3 {
                    assert!(
                        f64::from(b.min[i]) <= v[i] && v[i] <= f64::from(b.max[i]),
                        "{v:?} outside {b:?}"
                    );
                }
            }
        }
    }
}

/// Secondary rays from `offset_origin` out through the face they hit do
/// not find the polyhedron again.
#[test]
fn secondary_rays_do_not_hit_again() {
    let mut checked = 0;
    for scale in SCALES {
        for c in distribution(scale).0.iter().take(20_000) {
            let (p, r) = poly_case(c);
            let Some(hit) = p.closest_hit(&r, Interval::POSITIVE) else {
                continue;
            };
            let out = hit.normal;
            let secondary = Ray::new(hit.offset_origin(&r, out), out).unwrap();
            assert!(
                p.closest_hit(&secondary, Interval::POSITIVE).is_none(),
                "{c:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 20_000);
}

fn cube_points(min: Vec3, max: Vec3) -> Vec<Vec3> {
    (0..8)
        .map(|k| {
            Vec3::new(
                if k & 1 == 1 { max.x } else { min.x },
                if k & 2 == 2 { max.y } else { min.y },
                if k & 4 == 4 { max.z } else { min.z },
            )
        })
        .collect()
}

fn box_planes(min: Vec3, max: Vec3) -> [[f32; 4]; 6] {
    [
        [-1.0, 0.0, 0.0, min.x],
        [1.0, 0.0, 0.0, -max.x],
        [0.0, -1.0, 0.0, min.y],
        [0.0, 1.0, 0.0, -max.y],
        [0.0, 0.0, -1.0, min.z],
        [0.0, 0.0, 1.0, -max.z],
    ]
}

/// A box built both ways gives the `Aabb`'s answers: the same hit or
/// miss, and t within 3 ULP of the box's (the box recomputes t as
/// (face − oᵢ)/dᵢ, two roundings, ≤ 1 ULP; the polyhedron as −g/v with g
/// and v compensated, ½ ULP each, and the division, ½ ULP: 2.5 ULP apart
/// at most), the two polyhedra the same t exactly (their planes are the
/// same f32 values).
#[test]
fn a_box_from_points_and_from_planes_is_the_aabb() {
    let cases = boxes::box_cases(3.0, 20_000, 11);
    let hard = boxes::box_hard_cases(9 * 2_000, 12);
    let mut differ = 0;
    for c in cases.iter().chain(&hard) {
        let (min, max) = (Vec3::from(c.min), Vec3::from(c.max));
        let aabb = Aabb::new(min, max).unwrap();
        let planes = ConvexPolyhedron::<6>::from_planes(&box_planes(min, max)).unwrap();
        let points = ConvexPolyhedron::<6>::from_points(&cube_points(min, max));
        let r = ray_of(c.origin, c.direction);
        let want = aabb.closest_hit(&r, Interval::POSITIVE);
        let got = planes.closest_hit(&r, Interval::POSITIVE);
        if want.is_some() != got.is_some() {
            // The box decides a ray within rounding of an edge exactly; the
            // polyhedron keeps what its compensated pass cannot resolve
            // as a hit. So it may hit where the box misses, never the
            // reverse.
            assert!(got.is_some(), "polyhedron missed: {c:?}");
            let own = boxes::closest_hit(
                r.origin().to_array(),
                r.direction().to_array(),
                c.min,
                c.max,
                0.0,
                f64::INFINITY,
            );
            assert!(own.is_none());
            differ += 1;
            continue;
        }
        if let (Some(w), Some(g)) = (want, got) {
            assert!(
                ulp_error(g.t, f64::from(w.t)) <= 3.0,
                "t {} vs box {} ({c:?})",
                g.t,
                w.t
            );
            assert_eq!(g.entering, w.entering);
        }
        // Flat boxes have no volume: from_points refuses them.
        if (0..3).all(|i| c.min[i] < c.max[i]) {
            let points = points.expect("a box from its corners");
            assert_eq!(points.len(), 6);
            let h = points.closest_hit(&r, Interval::POSITIVE);
            assert_eq!(h.map(|h| h.t), got.map(|h| h.t), "{c:?}");
        }
    }
    eprintln!(
        "box vs polyhedron: {differ} of {} classifications differ (edge rays)",
        cases.len() + hard.len()
    );
}

#[test]
fn the_hard_geometry_by_hand() {
    let cube = ConvexPolyhedron::<6>::from_planes(&UNIT_CUBE).unwrap();
    let hit = |o: [f32; 3], d: [f32; 3]| cube.closest_face_hit(&ray_of(o, d), Interval::POSITIVE);
    // Head on, from inside, on a face going in and out.
    let h = hit([0.5, 0.5, -1.0], [0.0, 0.0, 1.0]).unwrap();
    assert_eq!((h.hit.t, h.face, h.hit.entering), (1.0, 4, true));
    let h = hit([0.5, 0.5, 0.5], [1.0, 0.0, 0.0]).unwrap();
    assert_eq!((h.hit.t, h.face, h.hit.entering), (0.5, 1, false));
    let h = hit([0.5, 0.5, 0.0], [0.0, 0.0, 1.0]).unwrap();
    assert_eq!((h.hit.t, h.face, h.hit.entering), (1.0, 5, false));
    assert!(hit([0.5, 0.5, 0.0], [0.0, 0.0, -1.0]).is_none());
    // Along an edge (y = z = 0) and through a corner: hits, the first face.
    let h = hit([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]).unwrap();
    assert_eq!((h.hit.t, h.face), (1.0, 0));
    let h = hit([-1.0, -1.0, -1.0], [1.0, 1.0, 1.0]).unwrap();
    assert!(ulp_error(h.hit.t, 3f64.sqrt()) <= 1.0 && h.face == 0);
    // In the plane of a face, outside it, parallel: a miss (−0 too).
    assert!(hit([-1.0, 1.5, 0.5], [1.0, 0.0, 0.0]).is_none());
    assert!(hit([-1.0, 1.5, 0.5], [1.0, -0.0, 0.0]).is_none());
    assert!(hit([-1.0, 1.0, 0.5], [1.0, -0.0, -0.0]).is_some());
    // Parallel, inside the slab: a chord.
    assert_eq!(hit([-1.0, 0.5, 0.5], [1.0, 0.0, -0.0]).unwrap().hit.t, 1.0);
    // Tiny and huge direction components.
    let h = hit([0.5, 0.5, -1.0], [1e-30, -1e-38, 1.0]).unwrap();
    assert_eq!(h.hit.t, 1.0);
    let h = hit([0.5, 0.5, -1.0], [0.0, 0.0, 1e30]).unwrap();
    assert_eq!(h.hit.t, 1.0);
    // Huge and tiny polyhedra.
    let s = 1e9f32;
    let big = ConvexPolyhedron::<6>::from_planes(&UNIT_CUBE.map(|p| [p[0], p[1], p[2], p[3] * s]))
        .unwrap();
    let h = big
        .closest_hit(
            &ray_of([0.5 * s, 0.5 * s, -s], [0.0, 0.0, 1.0]),
            Interval::POSITIVE,
        )
        .unwrap();
    assert_eq!(h.t, s);
    let s = 1e-9f32;
    let small =
        ConvexPolyhedron::<6>::from_planes(&UNIT_CUBE.map(|p| [p[0], p[1], p[2], p[3] * s]))
            .unwrap();
    let h = small
        .closest_hit(
            &ray_of([0.5 * s, 0.5 * s, -s], [0.0, 0.0, 1.0]),
            Interval::POSITIVE,
        )
        .unwrap();
    assert_eq!(h.t, s);
    // Empty and NaN ranges miss; an explicit range selects the exit.
    let r = ray_of([0.5, 0.5, -1.0], [0.0, 0.0, 1.0]);
    assert!(cube.closest_hit(&r, Interval::new(f32::NAN, 5.0)).is_none());
    assert!(cube.closest_hit(&r, Interval::new(3.0, 2.0)).is_none());
    assert_eq!(
        cube.closest_hit(&r, Interval::new(1.5, 5.0)).unwrap().t,
        2.0
    );
    assert!(cube.closest_hit(&r, Interval::new(2.0, 5.0)).is_none());
    // Spans, including the whole line from inside.
    let s = cube
        .span(&ray_of([0.5, 0.5, 0.5], [0.0, 1.0, 0.0]), Interval::ALL)
        .unwrap();
    assert_eq!(
        (s.enter.hit.t, s.enter.face, s.exit.hit.t, s.exit.face),
        (-0.5, 2, 0.5, 3)
    );
    let mut spans = Spans::<1>::new();
    cube.spans(&r, Interval::new(5.0, 6.0), &mut spans).unwrap();
    assert!(spans.is_empty());
}

#[test]
fn every_constructor_error() {
    type P = ConvexPolyhedron<6>;
    let mut planes = UNIT_CUBE;
    assert!(P::from_planes(&planes).is_ok());
    let seven = [UNIT_CUBE.as_slice(), &UNIT_CUBE[..1]].concat();
    assert_eq!(
        P::from_planes(&seven),
        Err(PolyhedronError::TooManyPlanes { capacity: 6 })
    );
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for j in 0..4 {
            planes = UNIT_CUBE;
            planes[3][j] = bad;
            assert_eq!(
                P::from_planes(&planes),
                Err(PolyhedronError::NotFinite { index: 3 })
            );
        }
    }
    planes = UNIT_CUBE;
    planes[2] = [0.0, 0.0, 0.0, 1.0];
    assert_eq!(
        P::from_planes(&planes),
        Err(PolyhedronError::NormalZero { index: 2 })
    );
    planes = UNIT_CUBE;
    planes[1] = [1.0, 1e-35, 0.0, -1.0];
    assert_eq!(
        P::from_planes(&planes),
        Err(PolyhedronError::NormalSkewed { index: 1 })
    );
    planes = UNIT_CUBE;
    planes[5][3] = -2.0 * MAX_COORD;
    assert_eq!(
        P::from_planes(&planes),
        Err(PolyhedronError::TooFar { index: 5 })
    );
    // Three half-spaces, or six leaving +z open, bound nothing finite.
    assert_eq!(
        P::from_planes(&UNIT_CUBE[..3]),
        Err(PolyhedronError::Unbounded)
    );
    planes = UNIT_CUBE;
    planes[5] = planes[4];
    assert_eq!(P::from_planes(&planes), Err(PolyhedronError::Unbounded));
    // x ≥ 2 and x ≤ 1: empty.
    planes = UNIT_CUBE;
    planes[0][3] = 2.0;
    assert_eq!(P::from_planes(&planes), Err(PolyhedronError::Empty));
    // A tiny subnormal normal is fine (rescaled exactly).
    let tiny = f32::from_bits(3);
    planes = UNIT_CUBE;
    planes[0] = [-tiny, 0.0, 0.0, 0.0];
    assert!(P::from_planes(&planes).is_ok());

    let corners = cube_points(Vec3::ZERO, Vec3::ONE);
    assert_eq!(
        P::from_points(&corners[..3]),
        Err(PolyhedronError::TooFewPoints)
    );
    let mut pts = corners.clone();
    pts[4] = Vec3::new(0.0, f32::NAN, 0.0);
    assert_eq!(
        P::from_points(&pts),
        Err(PolyhedronError::NotFinite { index: 4 })
    );
    pts = corners.clone();
    pts[6].z = f32::INFINITY;
    assert_eq!(
        P::from_points(&pts),
        Err(PolyhedronError::NotFinite { index: 6 })
    );
    pts = corners.clone();
    pts[2].x = 2.0 * MAX_COORD;
    assert_eq!(
        P::from_points(&pts),
        Err(PolyhedronError::TooFar { index: 2 })
    );
    pts = corners.clone();
    pts[5] = pts[1];
    assert_eq!(
        P::from_points(&pts),
        Err(PolyhedronError::RepeatedPoint { index: 5 })
    );
    // The bottom face's four corners, and four points on a line.
    assert_eq!(
        P::from_points(&corners[..4]),
        Err(PolyhedronError::Coplanar)
    );
    let line: Vec<Vec3> = (0..5).map(|k| Vec3::splat(k as f32)).collect();
    assert_eq!(P::from_points(&line), Err(PolyhedronError::Coplanar));
    assert_eq!(
        ConvexPolyhedron::<5>::from_points(&corners),
        Err(PolyhedronError::TooManyPlanes { capacity: 5 })
    );
    // An interior point changes nothing.
    pts = corners.clone();
    pts.push(Vec3::splat(0.5));
    assert_eq!(P::from_points(&pts).unwrap().len(), 6);
    // Every error has a message.
    assert!(!PolyhedronError::Empty.to_string().is_empty());
}

/// The hull of random points contains every point (the supporting planes
/// are moved out by their rounding bound) and agrees with the hull of the
/// same points built in f64.
#[test]
fn hulls_of_random_points_contain_them() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    for _ in 0..300 {
        let n = rng.random_range(5..=12);
        let centre = Vec3::new(
            rng.random_range(-1e3..1e3),
            rng.random_range(-1e3..1e3),
            rng.random_range(-1e3..1e3),
        );
        let pts: Vec<Vec3> = (0..n)
            .map(|_| {
                let v = Vec3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                );
                centre + v
            })
            .collect();
        let p = ConvexPolyhedron::<32>::from_points(&pts).unwrap();
        for q in &pts {
            let q = [q.x, q.y, q.z].map(f64::from);
            // Within half an ULP of the coordinates (≤ 2⁻²⁴·|q|₁, the
            // rounding of the compensated n·q and of the offset) inside.
            let slack = 2f64.powi(-23) * q.iter().map(|x| x.abs()).sum::<f64>();
            for i in 0..p.len() {
                assert!(reference::signed_distance(q, &p.plane(i).unwrap()) <= slack);
            }
            let (b, pt) = (p.bounds(), Vec3::new(q[0] as f32, q[1] as f32, q[2] as f32));
            let w = Vec3::splat(slack as f32);
            assert!((pt + w).cmpge(b.min).all() && (pt - w).cmple(b.max).all());
        }
        let exact = reference::hull_planes(
            &pts.iter()
                .map(|v| v.to_array().map(f64::from))
                .collect::<Vec<_>>(),
        );
        assert_eq!(p.len(), exact.len(), "{pts:?}");
    }
}

/// A closest crossing's t and face, if any.
type FaceT<T> = Option<(T, usize)>;

/// The exact crossing of `ray` per the reference (its own f32 line) and
/// the robust query's, over (0, +∞), with the faces.
fn own_line(p: &Poly, r: &Ray) -> (FaceT<f64>, FaceT<f32>) {
    let planes: Vec<[f32; 4]> = (0..p.len()).filter_map(|i| p.plane(i)).collect();
    let want = reference::closest_face_hit(
        r.origin().to_array(),
        r.direction().to_array(),
        &planes,
        0.0,
        f64::INFINITY,
    );
    let got = p.closest_face_hit(r, Interval::POSITIVE);
    (want.map(|(h, f)| (h.t, f)), got.map(|h| (h.hit.t, h.face)))
}

/// Found by the fuzzer: a ray from a hull vertex near 3.9·10⁶ whose exit
/// face passes through that vertex at a grazing angle. The exit face's
/// level gᵢ cancels to about 10⁻¹⁴ of its terms, beyond a compensated
/// (double-f32) sum's γ₄²·Σ, which made the exit t = 0.586 come out as 0,
/// outside (0, +∞): a false miss. Exact levels (an expansion) fix it; t
/// is then the quotient of two values within an ULP each, so within 4 ULP
/// of the reference (three roundings and the reference's own).
#[test]
fn regression_far_vertex_grazing_exit_is_not_a_miss() {
    let points = [
        [4315076.5, 4316014.0, 4503820.0],
        [4500126.0, 4423308.0, 4424200.5],
        [4195533.5, 4195533.5, 4195533.0],
        [3880822.3, 3880808.0, 3880807.5],
        [3880808.0, 3880808.0, 3880807.5],
        [3880808.0, 3880808.0, 3895502.8],
    ]
    .map(Vec3::from);
    let p = Poly::from_points(&points).unwrap();
    let r = ray_of([3880822.3, 3880808.0, 3880807.5], [1608.5, 1608.5, 1608.5]);
    let (want, got) = own_line(&p, &r);
    let (t, face) = want.expect("the reference hits");
    assert!((t - 0.5858).abs() < 1e-3, "{t}");
    let (gt, gface) = got.expect("a false miss");
    assert_eq!(gface, face);
    assert!(ulp_error(gt, t) <= 4.0, "{gt} vs {t}");
    let s = p.span(&r, Interval::POSITIVE).expect("the span");
    assert_eq!((s.exit.hit.t, s.exit.face), (gt, gface));
}

/// Found by the fuzzer: a box near −`MAX_COORD`, the ray starting on its
/// bottom plane z = z_min, outside in x and y, and rising from it by 10⁻²⁰
/// per unit. The bottom face's level is exactly 0, but the second pass
/// bounded it by γ₄²·Σ (about 0.25 at 10¹²), a band that tied it with the
/// real entry face (y = y_min, at t ≈ 5.5·10¹¹), and the tie kept the
/// bottom face: an entry at t = 0 outside the box. Exact levels carry no
/// such band: the entry is the reference's face and t.
#[test]
fn regression_origin_on_a_far_face_plane_enters_through_the_right_face() {
    let (lo, hi) = (
        Vec3::new(-873175200000.0, -606887300000.0, -1099511600000.0),
        Vec3::new(-474873100000.0, -208581330000.0, -964476200000.0),
    );
    let p = Poly::from_points(&cube_points(lo, hi)).unwrap();
    let r = ray_of(
        [-1099511600000.0, -1099511600000.0, -1099511600000.0],
        [241967890000.0, 504939940000.0, 8.235588e-9],
    );
    let (want, got) = own_line(&p, &r);
    let (t, face) = want.expect("the reference hits");
    assert!(t > 5e11, "{t}");
    let (gt, gface) = got.expect("a false miss");
    assert_eq!(gface, face);
    assert_eq!(p.normal(gface), Some(-Vec3::Y));
    assert!(ulp_error(gt, t) <= 4.0, "{gt} vs {t}");
    // From below the range's start too, as the fuzzer asked.
    let range = Interval::new(-4380906500000.0, f32::INFINITY);
    let h = p.closest_face_hit(&r, range).unwrap();
    assert_eq!((h.hit.t, h.face), (gt, gface));
}

/// Found by the fuzzer: a ray from a hull vertex along −x, whose line
/// misses: it leaves the nearly flat bottom face (normal within 10⁻⁵ of
/// −z, so vᵢ ≈ 8·10⁻¹⁰) at t ≈ −167, long before entering at t ≈ −2.36.
/// The first pass's band for that face is ±10⁴ wide, and the certain-hit
/// test compared the entry only with the exit of the smallest computed t
/// (another face's, at t ≈ 5·10⁻⁸): a span [−2.36, 0.006] outside a face.
/// Every exit's band must lie above the entry's for a certain hit.
#[test]
fn regression_a_nearly_parallel_exit_before_the_entry_is_a_miss() {
    let points = [
        [-3.3841193, 10.850546, -1.2178022],
        [10.880379, -3.2456465, -7.603333],
        [2.896141, 0.54084814, -11.561087],
        [0.5369274, 0.54072, -11.561087],
        [-3.3837965, -3.3803267, -11.561143],
    ]
    .map(Vec3::from);
    let p = Poly::from_points(&points).unwrap();
    let r = ray_of([0.5369274, 0.54072, -11.561087], [-1.0, -0.0, -0.0]);
    let planes: Vec<[f32; 4]> = (0..p.len()).filter_map(|i| p.plane(i)).collect();
    assert!(
        reference::interval(r.origin().to_array(), r.direction().to_array(), &planes).is_none()
    );
    assert_eq!(own_line(&p, &r), (None, None));
    assert!(p.span(&r, Interval::ALL).is_none());
    assert!(!p.any_hit(&r, Interval::ALL));
}

/// Found by the fuzzer: a polyhedron 4·10⁻⁸ across near 2·10⁻⁶, a ray from
/// a vertex whose direction's x is 1.7·10⁻³⁵ (subnormal before
/// normalisation). Face 0 (x = x₀, through the origin) has level exactly
/// 0 and rate 1.7·10⁻³⁵; the second pass bounded its level by the
/// underflow allowance 10⁻⁴⁴, which divided by the rate is a band of
/// 6·10⁻¹⁰ around t = 0, tying it with the real first exit (t ≈ −9·10⁻¹⁴)
/// and so hiding that the exits all come before the entry (t ≈ 3.5·10⁻¹⁰).
/// An exact zero level now has bound zero: the line misses, as the
/// reference says.
#[test]
fn regression_an_exactly_zero_level_with_a_tiny_rate_has_no_band() {
    let points = [
        [-1.8700929e-6, -9.887157e-7, 1.9331756e-6],
        [-1.8700929e-6, -9.887157e-7, 1.8588121e-6],
        [-1.8856331e-6, -1.027121e-6, 1.9331756e-6],
        [-1.8700929e-6, -1.0269906e-6, 1.8949005e-6],
        [-1.9082463e-6, -1.0268624e-6, 1.8949005e-6],
    ]
    .map(Vec3::from);
    let p = Poly::from_points(&points).unwrap();
    let r = ray_of(
        [-1.8700929e-6, -9.887157e-7, 1.9331756e-6],
        [4.2531e-41, 1.7581724e-6, 1.7579398e-6],
    );
    let planes: Vec<[f32; 4]> = (0..p.len()).filter_map(|i| p.plane(i)).collect();
    assert!(
        reference::interval(r.origin().to_array(), r.direction().to_array(), &planes).is_none()
    );
    assert_eq!(own_line(&p, &r), (None, None));
    assert!(p.span(&r, Interval::ALL).is_none());
}

/// Found by the fuzzer: a sliver tetrahedron near 10¹², three points close
/// together and the fourth 10¹² away. The three faces meeting at the far
/// apex have nearly coplanar normals, and the bounds skipped their vertex
/// as if they were a prism's sides (meeting nowhere near the solid): the
/// bounds missed the apex, and step 0 would cull rays that hit it. Such an
/// approximate vertex that no face cuts off now makes the bounds
/// everything (a prism's sides still meet far outside a cap).
#[test]
fn regression_the_apex_of_a_far_sliver_is_inside_the_bounds() {
    let points = [
        [449509850000.0, 443879230000.0, -1000213000000.0],
        [449509360000.0, 443872700000.0, -997683800000.0],
        [449506100000.0, 443869000000.0, -996728050000.0],
        [1086758450000.0, 1081129200000.0, 299793120000.0],
    ]
    .map(Vec3::from);
    let p = Poly::from_points(&points).unwrap();
    let b = p.bounds();
    for q in points {
        assert!(
            q.cmpge(b.min).all() && q.cmple(b.max).all(),
            "{q} outside {b:?}"
        );
    }
    // A ray through the sliver a tenth of the way from the apex to the
    // base (a million units wide there, the point's rounding 6·10⁴) hits,
    // per the reference and the query (step 0 no longer culls it).
    let base = (points[0] + points[1] + points[2]) / 3.0;
    let target = points[3] + 0.1 * (base - points[3]);
    let r = ray_of(
        (target + Vec3::new(0.0, 0.0, 1e11)).to_array(),
        [0.0, 0.0, -1.0],
    );
    let (want, got) = own_line(&p, &r);
    assert!(want.is_some(), "the reference misses");
    assert_eq!(got.map(|g| g.1), want.map(|w| w.1));
}

/// `from_planes_and_bounds` on a polyhedron's own planes and bounds gives
/// that polyhedron (equal faces, length and bounds, so equal bits from
/// every query), for polyhedra built from planes at every scale and from
/// points (whose stored planes are the hull's, scaled by powers of two).
#[test]
fn rebuilt_from_planes_and_bounds_is_the_same_polyhedron() {
    for &scale in &SCALES {
        for c in distribution(scale).0.iter().take(2_000) {
            let (p, _) = poly_case(c);
            assert_eq!(
                Poly::from_planes_and_bounds(&c.planes, p.bounds()),
                Ok(p),
                "{c:?}"
            );
        }
    }
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
    for _ in 0..200 {
        let pts: Vec<Vec3> = (0..rng.random_range(5..=12))
            .map(|_| {
                Vec3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                ) * 1e3
            })
            .collect();
        let p = Poly::from_points(&pts).unwrap();
        let planes: Vec<[f32; 4]> = (0..p.len()).map(|i| p.plane(i).unwrap()).collect();
        assert_eq!(Poly::from_planes_and_bounds(&planes, p.bounds()), Ok(p));
    }
}

/// Its errors: the planes' own, in `from_planes`' order, then bounds that
/// are not finite and ordered; `EVERYTHING` sends the planes through
/// `from_planes` whole, so unbounded and empty planes are refused there.
#[test]
fn from_planes_and_bounds_errors() {
    let cube = box_planes(Vec3::ZERO, Vec3::ONE);
    let b = Poly::from_planes(&cube).unwrap().bounds();
    let with = |planes: &[[f32; 4]], bounds| Poly::from_planes_and_bounds(planes, bounds);
    let mut nan = cube;
    nan[2][1] = f32::NAN;
    assert_eq!(with(&nan, b), Err(PolyhedronError::NotFinite { index: 2 }));
    let mut zero = cube;
    zero[4] = [0.0, 0.0, 0.0, 1.0];
    assert_eq!(
        with(&zero, b),
        Err(PolyhedronError::NormalZero { index: 4 })
    );
    assert_eq!(with(&cube[..3], b), Err(PolyhedronError::Unbounded));
    assert_eq!(
        ConvexPolyhedron::<4>::from_planes_and_bounds(&cube, b),
        Err(PolyhedronError::TooManyPlanes { capacity: 4 })
    );
    for bad in [
        Bounds {
            min: Vec3::ONE,
            max: Vec3::ZERO,
        },
        Bounds {
            min: Vec3::new(0.0, f32::NAN, 0.0),
            max: Vec3::ONE,
        },
        Bounds {
            min: Vec3::ZERO,
            max: Vec3::new(1.0, 1.0, f32::INFINITY),
        },
        Bounds {
            min: Vec3::NEG_INFINITY,
            max: Vec3::ONE,
        },
    ] {
        assert_eq!(
            with(&cube, bad),
            Err(PolyhedronError::BoundsInvalid),
            "{bad:?}"
        );
    }
    // A flat box of bounds is accepted: the bounds are trusted.
    let flat = Bounds {
        min: Vec3::ZERO,
        max: Vec3::new(1.0, 1.0, 0.0),
    };
    assert_eq!(with(&cube, flat).map(|p| p.bounds()), Ok(flat));
    let mut open = cube;
    open[5] = open[4];
    assert_eq!(
        with(&open, Bounds::EVERYTHING),
        Err(PolyhedronError::Unbounded)
    );
    assert_eq!(with(&cube, Bounds::EVERYTHING), Poly::from_planes(&cube));
}
