//! Every constructor input that is NaN, infinite, zero, negative or out of
//! range is refused with a typed error naming the field.

use rayhit::glam::Vec3;
use rayhit::{Plane, PlaneError, Ray, RayError, Sphere, SphereError, MAX_COORD};

/// Bad values for a component of a ray origin, and the error each must give.
const BAD_COORDS: [(f32, RayError); 5] = [
    (f32::NAN, RayError::OriginNotFinite),
    (f32::INFINITY, RayError::OriginNotFinite),
    (f32::NEG_INFINITY, RayError::OriginNotFinite),
    (MAX_COORD * 2.0, RayError::OriginTooFar),
    (-MAX_COORD * 2.0, RayError::OriginTooFar),
];

fn with_component(v: Vec3, axis: usize, x: f32) -> Vec3 {
    let mut a = v.to_array();
    a[axis] = x;
    Vec3::from_array(a)
}

#[test]
fn ray_origin_components() {
    for axis in 0..3 {
        for (x, want) in BAD_COORDS {
            let o = with_component(Vec3::ONE, axis, x);
            assert_eq!(Ray::new(o, Vec3::Z), Err(want), "origin[{axis}] = {x}");
        }
        // The limits themselves, zero and negative zero are fine.
        for x in [MAX_COORD, -MAX_COORD, 0.0, -0.0, f32::from_bits(1)] {
            assert!(
                Ray::new(with_component(Vec3::ONE, axis, x), Vec3::Z).is_ok(),
                "origin[{axis}] = {x}"
            );
        }
    }
}

#[test]
fn ray_direction_components() {
    for axis in 0..3 {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let d = with_component(Vec3::ONE, axis, x);
            assert_eq!(
                Ray::new(Vec3::ZERO, d),
                Err(RayError::DirectionNotFinite),
                "direction[{axis}] = {x}"
            );
        }
    }
    assert_eq!(
        Ray::new(Vec3::ZERO, Vec3::ZERO),
        Err(RayError::DirectionZero)
    );
    assert_eq!(
        Ray::new(Vec3::ZERO, -Vec3::ZERO),
        Err(RayError::DirectionZero)
    );
    // The error for the origin comes first when both are bad.
    assert_eq!(
        Ray::new(Vec3::NAN, Vec3::ZERO),
        Err(RayError::OriginNotFinite)
    );
}

#[test]
fn ray_direction_of_any_finite_magnitude_is_normalised() {
    let tiny = f32::from_bits(1);
    for d in [
        Vec3::new(tiny, 0.0, 0.0),
        Vec3::new(tiny, tiny, -tiny),
        Vec3::new(1e-30, 3e-30, 0.0),
        Vec3::new(f32::MAX, f32::MAX, f32::MAX),
        Vec3::new(-f32::MAX, 1.0, tiny),
        Vec3::new(3.0, 4.0, 0.0),
    ] {
        let ray = Ray::new(Vec3::ZERO, d).unwrap();
        let u = ray.direction();
        let len = (f64::from(u.x).powi(2) + f64::from(u.y).powi(2) + f64::from(u.z).powi(2)).sqrt();
        // unit_vector's bound: one unit roundoff plus the components' rounding.
        assert!(
            (len - 1.0).abs() <= 2.0 * f64::from(rayhit::math::UNIT_ROUNDOFF),
            "{d} → {u}, |u| = {len}"
        );
        // Same direction: the cross product with the input vanishes (relative).
        let dn = d / d.abs().max_element();
        assert!(u.cross(dn.normalize()).length() < 1e-6, "{d} → {u}");
    }
    assert_eq!(
        Ray::new(Vec3::ZERO, Vec3::new(3.0, 4.0, 0.0))
            .unwrap()
            .direction(),
        Vec3::new(0.6, 0.8, 0.0)
    );
}

#[test]
fn sphere_centre_components() {
    for axis in 0..3 {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let c = with_component(Vec3::ZERO, axis, x);
            assert_eq!(
                Sphere::new(c, 1.0),
                Err(SphereError::CentreNotFinite),
                "centre[{axis}] = {x}"
            );
        }
        for x in [MAX_COORD * 2.0, -MAX_COORD * 2.0, f32::MAX] {
            let c = with_component(Vec3::ZERO, axis, x);
            assert_eq!(
                Sphere::new(c, 1.0),
                Err(SphereError::CentreTooFar),
                "centre[{axis}] = {x}"
            );
        }
        assert!(Sphere::new(with_component(Vec3::ZERO, axis, -MAX_COORD), 1.0).is_ok());
    }
}

#[test]
fn sphere_radius() {
    let c = Vec3::ZERO;
    for (r, want) in [
        (f32::NAN, SphereError::RadiusNotFinite),
        (f32::INFINITY, SphereError::RadiusNotFinite),
        (f32::NEG_INFINITY, SphereError::RadiusNotFinite),
        (0.0, SphereError::RadiusNotPositive),
        (-0.0, SphereError::RadiusNotPositive),
        (-1.0, SphereError::RadiusNotPositive),
        (-f32::from_bits(1), SphereError::RadiusNotPositive),
        (f32::from_bits(1), SphereError::RadiusTooSmall),
        (1e-20, SphereError::RadiusTooSmall),
        (MAX_COORD * 2.0, SphereError::RadiusTooLarge),
        (f32::MAX, SphereError::RadiusTooLarge),
    ] {
        assert_eq!(Sphere::new(c, r), Err(want), "radius {r}");
    }
    for r in [rayhit::shapes::sphere::MIN_RADIUS, 1.0, MAX_COORD] {
        assert_eq!(Sphere::new(c, r).map(|s| s.radius()), Ok(r));
    }
}

#[test]
fn plane_coefficients() {
    for axis in 0..3 {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let n = with_component(Vec3::Y, axis, x);
            assert_eq!(
                Plane::new(n.x, n.y, n.z, 0.0),
                Err(PlaneError::NormalNotFinite),
                "normal[{axis}] = {x}"
            );
        }
    }
    for d in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        assert_eq!(
            Plane::new(0.0, 1.0, 0.0, d),
            Err(PlaneError::OffsetNotFinite),
            "d = {d}"
        );
    }
    assert_eq!(Plane::new(0.0, 0.0, 0.0, 1.0), Err(PlaneError::NormalZero));
    assert_eq!(
        Plane::new(-0.0, 0.0, -0.0, 0.0),
        Err(PlaneError::NormalZero)
    );
    // d/|n| beyond MAX_COORD, directly or through a tiny normal.
    assert_eq!(
        Plane::new(0.0, 1.0, 0.0, MAX_COORD * 2.0),
        Err(PlaneError::OffsetTooFar)
    );
    assert_eq!(
        Plane::new(0.0, 1e-30, 0.0, 1.0),
        Err(PlaneError::OffsetTooFar)
    );
    assert_eq!(
        Plane::new(0.0, f32::from_bits(1), 0.0, 1e-30),
        Err(PlaneError::OffsetTooFar)
    );
    // A component that f32 cannot carry next to the largest is refused.
    assert_eq!(
        Plane::new(2f32.powi(100), 2f32.powi(-51), 0.0, 0.0),
        Err(PlaneError::NormalSkewed)
    );
    assert_eq!(
        Plane::new(2.7e-9, -6.6e-7, -1.17e38, 2.7e16),
        Err(PlaneError::NormalSkewed)
    );
    assert_eq!(
        Plane::new(1.0, 0.0, f32::from_bits(1), 0.0),
        Err(PlaneError::NormalSkewed)
    );
    assert!(Plane::new(1.0, 0.0, rayhit::shapes::plane::MIN_NORMAL_RATIO, 0.0).is_ok());
    assert!(
        Plane::new(1.0, 1e-20, 0.0, 0.0).is_ok(),
        "noise of 1e-20 is fine"
    );
    // Any finite non-zero normal is normalised, however tiny or huge.
    for n in [
        Vec3::new(0.0, f32::from_bits(1), 0.0),
        Vec3::new(0.0, f32::MAX, 0.0),
        Vec3::new(0.0, 1e-20, 0.0),
    ] {
        assert_eq!(
            Plane::new(n.x, n.y, n.z, 0.0).unwrap().normal(),
            Vec3::Y,
            "{n}"
        );
    }
    // Negative values are fine: they only flip the orientation.
    let p = Plane::new(0.0, -2.0, 0.0, 4.0).unwrap();
    assert_eq!((p.normal(), p.offset()), (-Vec3::Y, 2.0));
}

#[test]
fn plane_through_point() {
    assert_eq!(
        Plane::through(Vec3::NAN, Vec3::Y),
        Err(PlaneError::OffsetNotFinite)
    );
    assert_eq!(
        Plane::through(Vec3::new(0.0, f32::INFINITY, 0.0), Vec3::Y),
        Err(PlaneError::OffsetNotFinite)
    );
    assert_eq!(
        Plane::through(Vec3::splat(MAX_COORD * 2.0), Vec3::Y),
        Err(PlaneError::OffsetTooFar)
    );
    assert_eq!(
        Plane::through(Vec3::ZERO, Vec3::new(0.0, f32::NAN, 0.0)),
        Err(PlaneError::NormalNotFinite)
    );
    assert_eq!(
        Plane::through(Vec3::ZERO, Vec3::ZERO),
        Err(PlaneError::NormalZero)
    );
    let p = Plane::through(Vec3::new(5.0, 3.0, -2.0), Vec3::new(0.0, 7.0, 0.0)).unwrap();
    assert_eq!((p.normal(), p.offset()), (Vec3::Y, -3.0));
}

#[test]
fn errors_display_the_field() {
    assert!(format!("{}", SphereError::RadiusNotPositive).contains("radius"));
    assert!(format!("{}", SphereError::CentreNotFinite).contains("centre"));
    assert!(format!("{}", RayError::DirectionZero).contains("direction"));
    assert!(format!("{}", PlaneError::NormalZero).contains("normal"));
}
