//! Helpers shared by the integration tests: the core's objects built from the
//! reference's f32 cases, and the bars of the issue as named constants.
#![allow(dead_code)] // each test file uses a different subset

use rayhit::glam::Vec3;
use rayhit::{Hit, Interval, Plane, Ray, Sphere};
use rayhit_reference::measure::Truth;
use rayhit_reference::rays::{PlaneCase, SphereCase};
use rayhit_reference::stats::Stats;
use std::sync::OnceLock;

/// The distance-to-size ratios every distribution sweeps.
pub const SCALES: [f64; 4] = [1.0, 1e2, 1e4, 1e6];

/// Rays per distribution: the wrong-classification bar of 1e-5 needs at least
/// 10⁵ rays to mean anything.
pub const RAYS: usize = 100_000;

/// A seeded distribution of cases and their reference truths.
pub type Distribution<C> = (Vec<C>, Vec<Truth>);

/// One [`Distribution`] per report scale, computed once per test binary
/// (each truth costs dozens of reference queries). Statics cannot be
/// generic, so each test file declares its own.
pub type PerScale<C> = [OnceLock<Distribution<C>>; 4];

/// The distribution at `scale` (one of [`SCALES`]), made on first use by
/// `make(scale, k)`, with k the scale's index, for the seeds.
pub fn per_scale<C>(
    cache: &'static PerScale<C>,
    scale: f64,
    make: impl FnOnce(f64, u64) -> Distribution<C>,
) -> &'static Distribution<C> {
    let k = SCALES
        .iter()
        .position(|&s| s == scale)
        .expect("a report scale");
    cache[k].get_or_init(|| make(scale, k as u64))
}

/// The t of each case's closest hit over (0, ∞), the core's shape and ray
/// built from the case by `build`: what the report's statistics compare
/// with the truths.
pub fn closest_ts<C, S>(
    cases: &[C],
    build: impl Fn(&C) -> (S, Ray),
    query: impl Fn(&S, &Ray, Interval) -> Option<Hit>,
) -> Vec<Option<f32>> {
    cases
        .iter()
        .map(|c| {
            let (shape, ray) = build(c);
            query(&shape, &ray, Interval::POSITIVE).map(|h| h.t)
        })
        .collect()
}

/// The core's sphere and ray for a case (the distributions only produce
/// valid inputs).
pub fn sphere_case(c: &SphereCase) -> (Sphere, Ray) {
    let sphere = Sphere::new(Vec3::from(c.centre), c.radius).expect("valid sphere");
    (sphere, ray_of(c.origin, c.direction))
}

/// The core's plane and ray for a case.
pub fn plane_case(c: &PlaneCase) -> (Plane, Ray) {
    let [a, b, cc, d] = c.coeffs;
    (
        Plane::new(a, b, cc, d).expect("valid plane"),
        ray_of(c.origin, c.direction),
    )
}

/// A ray from f32 arrays.
pub fn ray_of(origin: [f32; 3], direction: [f32; 3]) -> Ray {
    Ray::new(Vec3::from(origin), Vec3::from(direction)).expect("valid ray")
}

/// The hit point as the reference sees it: `ray.at(t)` computed in f32 (the
/// point the error bound speaks of), then widened exactly to f64.
pub fn point_f64(ray: &Ray, hit: &Hit) -> [f64; 3] {
    let p = hit.point(ray);
    [f64::from(p.x), f64::from(p.y), f64::from(p.z)]
}

/// | |v| − 1 | in f64.
pub fn unit_defect(v: Vec3) -> f64 {
    let l = (f64::from(v.x).powi(2) + f64::from(v.y).powi(2) + f64::from(v.z).powi(2)).sqrt();
    (l - 1.0).abs()
}

/// Prints a row in the report's format, so a failing bar shows its numbers.
pub fn show(what: &str, scale: f64, s: &Stats) {
    eprintln!(
        "{what:>28} scale {scale:>8.0e}: rays {} hit {:.3} p99 {:.2} max {:.2} wrong {:.2e} ill {:.3}",
        s.rays, s.hit_rate, s.p99_ulp, s.max_ulp, s.wrong_class_rate, s.ill_conditioned_rate
    );
}
