//! The defmt build's extra lines: rayhit's own values through their
//! `defmt::Format` impls, so that the impls run on the target and the log
//! decodes (`cargo xtask embedded` checks the decoded text).

use rayhit::glam::Vec3;
use rayhit::{Interval, Plane, Ray, Solid, Spans, Sphere, Surface};

/// Logs one value of every public kind: a sphere, a plane, a ray, an
/// interval, a hit, the spans, and each constructor's error.
pub fn values() {
    // The README's example: the ball at z = 10 of radius 2, hit at t = 8.
    let (Ok(ball), Ok(ray), Ok(ground)) = (
        Sphere::new(Vec3::new(0.0, 0.0, 10.0), 2.0),
        Ray::new(Vec3::ZERO, Vec3::Z),
        Plane::new(0.0, 0.0, -1.0, 20.0),
    ) else {
        defmt::println!("error: the example shapes did not build");
        return;
    };
    defmt::println!("show sphere {}", ball);
    defmt::println!("show plane {}", ground.one_sided());
    defmt::println!("show ray {}", ray);
    defmt::println!("show interval {}", Interval::POSITIVE);
    match ball.closest_hit(&ray, Interval::POSITIVE) {
        Some(hit) => defmt::println!("show hit {}", hit),
        None => defmt::println!("error: the example ray missed"),
    }
    let mut spans = Spans::<2>::new();
    match ball.spans(&ray, Interval::POSITIVE, &mut spans) {
        Ok(()) => defmt::println!("show spans {}", spans),
        Err(full) => defmt::println!("error: {}", full),
    }
    if let Some(span) = spans.first() {
        defmt::println!("show span {}", span);
    }
    if let Err(e) = Sphere::new(Vec3::ZERO, -1.0) {
        defmt::println!("show sphere_error {}", e);
    }
    if let Err(e) = Ray::new(Vec3::ZERO, Vec3::ZERO) {
        defmt::println!("show ray_error {}", e);
    }
    if let Err(e) = Plane::new(0.0, 0.0, 0.0, 1.0) {
        defmt::println!("show plane_error {}", e);
    }
}
