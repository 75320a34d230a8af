//! f64 reference answers for the `rayhit` ray queries, the ill-conditioning
//! test, the shared test-ray distributions and the report's statistics.
//!
//! The reference takes every f32 input as exact (f32 → f64 is exact) and
//! answers the same query as the f32 core, far more accurately, by formulas
//! independent of the core's: the measure of the core's error in f32 ULPs is
//! only as good as this crate. It uses double-double arithmetic (TwoSum and
//! TwoProduct) where the f64 formulas cancel, so it stays accurate for
//! origins on or near a surface, huge spheres seen from just above, and far
//! spheres.
//!
//! # Accuracy of the reference
//!
//! The sphere and plane answers come with derivations of their error in
//! [`sphere`] and [`plane`]: t is within about 2u (u = 2⁻⁵³) relative of the
//! exact answer for the f32 inputs, except for sphere rays within a
//! half-chord of about 2u·r of tangency. Measured against 500-bit arithmetic
//! (mpmath, with the f32 inputs as exact rationals) on 3,000 rays of every
//! distribution of [`rays`], 3,000 rays starting on a sphere's surface,
//! 3,000 near-tangent rays, 80 rays with a discriminant down to 2⁻⁵⁰·r², and
//! 40,000 rays with magnitudes spread over 2⁻¹⁴⁰ … 2¹²⁰: the largest
//! relative error of t was 2.2·10⁻¹⁶ (2.7·10⁻⁹ f32 ULP) for spheres and
//! 2.1·10⁻¹⁶ for planes, with no hit/miss disagreement. A sample of those
//! rays, with their 500-bit answers, is kept as a test; other tests check
//! closed forms and that every root of every distribution lies on its
//! surface to within 10⁻³ f32 ULP of t (the naive f64 formulas fail that by
//! up to 0.16 f32 ULP on the huge ground spheres).
//!
//! # Example
//!
//! One row of the report, with the f32 answer stood in for by the rounded
//! reference (which is within half an f32 ULP by construction):
//!
//! ```
//! use rayhit_reference::conditioning::{is_ill_conditioned, PERTURBATIONS};
//! use rayhit_reference::rays::{sphere_cases, SphereCase};
//! use rayhit_reference::sphere;
//! use rayhit_reference::stats::{Sample, Stats};
//!
//! let reference_t = |inputs: &[f32]| {
//!     let c = SphereCase::from_inputs(inputs);
//!     sphere::closest_hit(c.origin, c.direction, c.centre, c.radius, 0.0, f64::INFINITY)
//!         .map(|hit| hit.t)
//! };
//! let samples: Vec<Sample> = sphere_cases(1e2, 200, 1)
//!     .iter()
//!     .enumerate()
//!     .map(|(i, case)| {
//!         let inputs = case.inputs();
//!         let t_ref = reference_t(&inputs);
//!         Sample {
//!             t32: t_ref.map(|t| t as f32),
//!             t_ref,
//!             ill_conditioned: is_ill_conditioned(&inputs, PERTURBATIONS, i as u64, reference_t),
//!             exhausted: false,
//!         }
//!     })
//!     .collect();
//! let stats = Stats::from_samples(&samples);
//! assert!(stats.max_ulp <= 0.5 && stats.wrong_class_rate == 0.0);
//! assert!(stats.hit_rate > 0.3 && stats.ill_conditioned_rate < 0.1);
//! ```
//!
//! # Modules
//!
//! - [`ray`], [`hit`]: the reference ray (unit direction, t is the distance)
//!   and what queries return;
//! - [`sphere`], [`plane`]: the reference intersectors, spans, distance to
//!   the surface and containment;
//! - [`triangle`]: the reference triangle (Plücker signs and the plane
//!   level in double-double), its test cases and its conditioning test;
//! - [`ulp`]: f32 spacing, ULP error and exact f32 stepping;
//! - [`csg`]: the reference CSG solid (point-membership classification
//!   along the ray), its scenes, cases and inside/outside samples;
//! - [`conditioning`]: whether a ray's answer is fragile under ±2-ULP input
//!   perturbation;
//! - [`rays`]: seeded test-ray distributions;
//! - [`stats`]: the per-row statistics of the run-time-against-error report;
//! - [`measure`]: the reference's verdict on a set of cases, shared by every
//!   variant measured on them.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod dd;

#[cfg(test)]
mod accuracy;

pub mod boxes;
pub mod conditioning;
pub mod csg;
pub mod hit;
pub mod instance;
pub mod kdop;
pub mod measure;
pub mod plane;
pub mod polygon;
pub mod polyhedron;
pub mod ray;
pub mod rays;
pub mod slab;
pub mod sphere;
pub mod stats;
pub mod triangle;
pub mod ulp;
mod vec3;
pub mod watertight;

pub use hit::{RefHit, RefSpan};
pub use ray::RefRay;
