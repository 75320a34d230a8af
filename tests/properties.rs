//! Properties over the whole input space: whatever f32 values a caller
//! passes, a constructor either refuses them with an error or every query on
//! the result is total: no panic, no NaN, t inside the range, a finite error
//! bound, a unit normal.

use proptest::prelude::*;
use rayhit::glam::Vec3;
use rayhit::math::{Backend, Fast, Libm};
use rayhit::{
    normal_tolerance, Hit, Interval, Plane, Ray, Solid, Spans, Sphere, Surface, MAX_COORD,
};

/// Any f32 at all (NaN, infinities, subnormals, ±0 included), mixed with
/// values of plausible magnitudes and with the limits, so that the valid
/// inputs are not all rejected and some rays do hit.
fn scalar() -> impl Strategy<Value = f32> {
    prop_oneof![
        3 => proptest::num::f32::ANY,
        3 => -4.0_f32..4.0,
        2 => -1e6_f32..1e6,
        1 => Just(0.0_f32),
        1 => Just(-0.0_f32),
        1 => Just(MAX_COORD),
        1 => Just(-MAX_COORD),
        1 => Just(f32::MIN_POSITIVE),
        1 => Just(1.0_f32),
    ]
}

fn vec3() -> impl Strategy<Value = Vec3> {
    (scalar(), scalar(), scalar()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// A ray that is either arbitrary or aimed near `target`.
fn ray_towards(origin: Vec3, direction: Vec3, target: Vec3, aim: bool) -> Option<Ray> {
    let d = if aim {
        target - origin + direction * 1e-3
    } else {
        direction
    };
    Ray::new(origin, d).ok()
}

fn ranges(min: f32, max: f32) -> [Interval; 3] {
    [Interval::new(min, max), Interval::POSITIVE, Interval::ALL]
}

/// The contract of a hit, for backend `B`.
fn check_hit<B: Backend>(hit: Option<Hit>, range: Interval) -> Result<(), TestCaseError> {
    let Some(h) = hit else { return Ok(()) };
    prop_assert!(range.contains(h.t), "t = {} outside {:?}", h.t, range);
    prop_assert!(
        h.t.is_finite() && h.error.is_finite() && h.error >= 0.0,
        "{h:?}"
    );
    prop_assert!(h.normal.is_finite(), "{h:?}");
    let len = f64::from(h.normal.length_squared()).sqrt();
    prop_assert!(
        (len - 1.0).abs() <= f64::from(normal_tolerance::<B>()) * 1.01,
        "|n| = {len}"
    );
    Ok(())
}

/// The contract of a span list: sorted, entry before exit, no NaN.
fn check_spans<const N: usize>(spans: &Spans<N>) -> Result<(), TestCaseError> {
    for s in spans.iter() {
        prop_assert!(s.enter.entering && !s.exit.entering);
        prop_assert!(s.enter.t <= s.exit.t, "{s:?}");
        prop_assert!(!s.enter.t.is_nan() && !s.exit.t.is_nan());
        prop_assert!(s.enter.normal.is_finite() && s.exit.normal.is_finite());
        prop_assert!(s.enter.error.is_finite() && s.exit.error.is_finite());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 20_000, ..ProptestConfig::default() })]

    #[test]
    fn sphere_queries_are_total(
        origin in vec3(), direction in vec3(), centre in vec3(), radius in scalar(),
        aim: bool, min in scalar(), max in scalar(),
    ) {
        let Ok(sphere) = Sphere::new(centre, radius) else { return Ok(()) };
        let Some(ray) = ray_towards(origin, direction, centre, aim) else { return Ok(()) };
        for range in ranges(min, max) {
            check_hit::<Libm>(sphere.closest_hit(&ray, range), range)?;
            check_hit::<Libm>(sphere.closest_hit_naive(&ray, range), range)?;
            check_hit::<Libm>(sphere.closest_hit_early_reject(&ray, range), range)?;
            check_hit::<Fast>(sphere.closest_hit_with::<Fast>(&ray, range), range)?;
            prop_assert_eq!(sphere.any_hit(&ray, range), sphere.closest_hit(&ray, range).is_some());
            let mut spans = Spans::<1>::new();
            prop_assert!(sphere.spans(&ray, range, &mut spans).is_ok(), "a sphere has at most one span");
            check_spans(&spans)?;
            prop_assert_eq!(spans.first_hit(range), sphere.closest_hit(&ray, range));
        }
        let b = sphere.bounds();
        prop_assert!(b.contains(centre) && !b.min.is_nan() && !b.max.is_nan());
    }

    #[test]
    fn plane_queries_are_total(
        origin in vec3(), direction in vec3(), normal in vec3(), d in scalar(), aim: bool,
        one_sided: bool, min in scalar(), max in scalar(),
    ) {
        let Ok(mut plane) = Plane::new(normal.x, normal.y, normal.z, d) else { return Ok(()) };
        if one_sided {
            plane = plane.one_sided();
        }
        let Some(ray) = ray_towards(origin, direction, plane.normal() * -plane.offset(), aim) else { return Ok(()) };
        for range in ranges(min, max) {
            check_hit::<Libm>(plane.closest_hit(&ray, range), range)?;
            check_hit::<Libm>(plane.closest_hit_naive(&ray, range), range)?;
            check_hit::<Fast>(plane.closest_hit_with::<Fast>(&ray, range), range)?;
            prop_assert_eq!(plane.any_hit(&ray, range), plane.closest_hit(&ray, range).is_some());
            let mut spans = Spans::<1>::new();
            prop_assert!(plane.spans(&ray, range, &mut spans).is_ok(), "a half-space has at most one span");
            check_spans(&spans)?;
        }
    }

    #[test]
    fn rays_are_unit_or_refused(origin in vec3(), direction in vec3()) {
        let Ok(ray) = Ray::new(origin, direction) else { return Ok(()) };
        let d = ray.direction();
        let len = (f64::from(d.x).powi(2) + f64::from(d.y).powi(2) + f64::from(d.z).powi(2)).sqrt();
        prop_assert!((len - 1.0).abs() <= 2.0 * f64::from(rayhit::math::UNIT_ROUNDOFF), "|d| = {len}");
        prop_assert_eq!(ray.origin(), origin);
    }
}
