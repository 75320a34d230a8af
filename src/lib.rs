//! # rayhit
//!
//! Ray–object intersection for microcontrollers: `no_std`, no allocator, f32,
//! every query with a fixed memory and time budget, and every intersector
//! measured against an f64 reference.
//!
//! - **Right**: no false misses on far, tiny or grazing objects. Each
//!   intersector removes the f32 cancellations of its textbook form and
//!   reports a conservative bound on its hit point's error.
//! - **Small and fast**: a few dozen f32 operations a query; each family of
//!   surfaces is a cargo feature, so firmware compiles only what it names.
//! - **Predictable**: no panics, no heap, constant worst-case time for closed
//!   forms, and no fused multiply-add, so x86_64, a Cortex-M4F and a
//!   soft-float Cortex-M0 return the same bits.
//!
//! ## Quick start
//!
//! ```
//! use rayhit::{Interval, Plane, Ray, Sphere, Surface, glam::Vec3};
//!
//! let ball = Sphere::new(Vec3::new(0.0, 1.0, 0.0), 1.0)?;
//! let floor = Plane::new(0.0, 1.0, 0.0, 0.0)?;
//! let ray = Ray::new(Vec3::new(0.0, 1.0, -5.0), Vec3::new(0.0, -0.1, 1.0))?;
//!
//! let hit = ball.closest_hit(&ray, Interval::POSITIVE).expect("aimed at the ball");
//! assert!(hit.entering && (hit.normal.length() - 1.0).abs() < 1e-6);
//!
//! // A shadow ray towards a light, started off the surface by the hit's own
//! // error bound so that it cannot hit the ball again at t ≈ 0.
//! let light = Vec3::new(0.0, 10.0, -10.0);
//! let origin = hit.offset_origin(&ray, light - hit.point(&ray));
//! let shadow = Ray::new(origin, light - origin)?;
//! let lit = !ball.any_hit(&shadow, Interval::new(0.0, (light - origin).length()))
//!     && !floor.any_hit(&shadow, Interval::new(0.0, (light - origin).length()));
//! assert!(lit);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Features
//!
//! | feature | default | what it adds |
//! |---|---|---|
//! | `sphere` | yes | [`Sphere`] |
//! | `plane` | yes | [`Plane`] (and its half-space) |
//! | `triangle` | yes | [`Triangle`] (watertight `robust`, `moller_trumbore`, barycentrics) and [`TriangleMesh`] |
//! | `box` | yes | [`Aabb`], the axis-aligned box by slabs |
//! | `kdop` | yes | [`Kdop`] over shared [`KdopAxes`]: a conservative bounding volume of k slabs, with per-ray values shared by all k-DOPs ([`KdopRay`]) |
//! | `slab` | yes | [`Slab`], the solid between two parallel planes (enables `plane`) |
//! | `polygon` | yes | [`Polygon`] (borrowed vertices) and [`OwnedPolygon`] (const-generic capacity): planar, convex or concave, watertight `robust` and the notes' `dominant_axis` |
//! | `instance` | yes | [`Instance`]: any surface through an affine map (the ray into object space, t and the normal back); with `box`, [`OrientedBox`] |
//! | `polyhedron` | yes | [`ConvexPolyhedron`]: up to N half-spaces, from planes or from points, with entering and exiting faces |
//! | `csg` | yes | [`Csg`]: union, intersection and difference of any solids (`&dyn Solid` leaves), a postfix program in fixed memory with two evaluators; [`Expr`] builds one |
//! | `micromath` | no | the approximate backend `math::Fast`, for explicit use |
//! | `fast-math` | no | makes `math::Fast` the default backend |
//! | `hw-sqrt` | no | `vsqrt.f32` for square roots on hard-float Cortex-M (same bits as libm) |
//! | `defmt` | no | `defmt::Format` for every public type |
//!
//! ## The contract of every query
//!
//! - Constructors validate: non-finite values, zero directions and normals,
//!   non-positive radii and coordinates beyond [`MAX_COORD`] are typed errors
//!   naming the field, so a query on validated data cannot fail.
//! - A query takes an explicit open [`Interval`] of t and never panics, never
//!   returns NaN, and returns a unit normal ([`normal_tolerance`]).
//! - A [`Hit`] carries t, the outward normal, whether the ray entered, and a
//!   conservative bound on the distance of `ray.at(t)` from the surface.
//! - A [`Solid`] also answers its [`Spans`] along the ray, into a list of
//!   fixed capacity; running out is the error [`Full`], never a truncation.
#![no_std]
// Unsafe code is forbidden, except the one audited `vsqrt.f32` shim in
// `math::fpu` that the `hw-sqrt` feature compiles in.
#![cfg_attr(not(feature = "hw-sqrt"), forbid(unsafe_code))]
#![cfg_attr(feature = "hw-sqrt", deny(unsafe_code))]
#![warn(missing_docs)]

pub mod budget;
#[cfg(feature = "csg")]
pub mod csg;
pub mod hit;
#[cfg(feature = "instance")]
pub mod instance;
pub mod math;
pub mod ray;
pub mod shape;
pub mod shapes;

pub use budget::{Budget, Exhausted};
#[cfg(feature = "csg")]
pub use csg::{Csg, CsgError, CsgHit, Expr, Step};
pub use glam;
pub use hit::{normal_tolerance, Full, Hit, Span, SpanSink, Spans};
#[cfg(all(feature = "instance", feature = "box"))]
pub use instance::OrientedBox;
#[cfg(feature = "instance")]
pub use instance::{Instance, InstanceError};
pub use ray::{Interval, Ray, RayError, MAX_COORD};
pub use shape::{Bounds, Solid, Surface};
#[cfg(feature = "box")]
pub use shapes::boxes::{Aabb, AabbError};
#[cfg(feature = "kdop")]
pub use shapes::kdop::{Kdop, KdopAxes, KdopError, KdopRay};
#[cfg(feature = "plane")]
pub use shapes::plane::{Plane, PlaneError};
#[cfg(feature = "polygon")]
pub use shapes::polygon::{OwnedPolygon, Polygon, PolygonError};
#[cfg(feature = "polyhedron")]
pub use shapes::polyhedron::{ConvexPolyhedron, PolyhedronError, PolyhedronHit, PolyhedronSpan};
#[cfg(feature = "slab")]
pub use shapes::slab::{Slab, SlabError};
#[cfg(feature = "sphere")]
pub use shapes::sphere::{Sphere, SphereError};
#[cfg(feature = "triangle")]
pub use shapes::triangle::{
    MeshError, MeshHit, Triangle, TriangleError, TriangleHit, TriangleMesh,
};
