//! # rayhit-ffi
//!
//! The C API of rayhit: a `no_std` static library (`librayhit_ffi.a`) and
//! its header `include/rayhit.h`, generated from this crate by cbindgen.
//!
//! - **Records** ([`record`]): plain `#[repr(C)]` data that C fills in. A
//!   shape is a [`rh_shape`]: a `u32` tag naming its family, `u32` flags, and
//!   a union of the families' parameters. Nothing C writes is read as a Rust
//!   enum or `bool`, so every bit pattern a C program can store is a status,
//!   never undefined behaviour.
//! - **Queries** ([`query`]): the closest hit over an array of shapes
//!   ([`rh_intersect`]), whether any shape is crossed ([`rh_any_hit`]), one
//!   call per family on its own parameters ([`rh_sphere_intersect`],
//!   [`rh_plane_intersect`], [`rh_triangle_intersect`],
//!   [`rh_box_intersect`], [`rh_slab_intersect`],
//!   [`rh_oriented_box_intersect`]), and the validation of a record alone
//!   ([`rh_shape_check`]).
//! - **Shapes by pointer**: a polygon's vertices
//!   ([`rh_polygon_intersect`]) and a triangle mesh's vertices and indices
//!   ([`rh_mesh_intersect`]), validated on every call in one pass; a convex
//!   polyhedron built once into a sealed [`rh_polyhedron`]
//!   ([`rh_polyhedron_build`], [`rh_polyhedron_from_points`]), whose
//!   expensive validation a query does not repeat
//!   ([`rh_polyhedron_intersect`]).
//! - **CSG programs** ([`csg`]): the union, intersection and difference of
//!   solid records, a postfix list of [`rh_csg_step`]s over a shape array,
//!   validated on every call ([`rh_csg_intersect`], [`rh_csg_check`]).
//! - **Statuses** ([`status`]): every call returns an [`rh_status`]: a hit,
//!   a miss, or the reason its input was refused. Shapes and rays go through
//!   rayhit's constructors on every call, and each of their typed errors has
//!   its own status.
//!
//! The library has no global state, allocates nothing and never panics on
//! any input; a call's time is bounded by [`RH_MAX_SHAPES`] constant-time
//! shape queries, or for the calls by pointer by their documented counts. The panic handler (feature `panic-handler`) traps, so that
//! no unwinding can cross into C even if a panic were reached.
//!
//! ## Features
//!
//! | feature | default | what it does |
//! |---|---|---|
//! | `sphere` | yes | spheres (`rayhit/sphere`) |
//! | `plane` | yes | planes (`rayhit/plane`) |
//! | `triangle` | yes | triangles (`rayhit/triangle`) |
//! | `box` | yes | axis-aligned boxes (`rayhit/box`) |
//! | `slab` | yes | slabs between two parallel planes (`rayhit/slab`) |
//! | `oriented_box` | yes | oriented boxes (`rayhit/instance`, `rayhit/box`) |
//! | `polygon` | yes | planar polygons (`rayhit/polygon`) |
//! | `polyhedron` | yes | convex polyhedra (`rayhit/polyhedron`) |
//! | `csg` | yes | CSG programs over the solid records (`rayhit/csg`) |
//! | `panic-handler` | yes | the library's own trapping `#[panic_handler]`, for the static library |
//! | `std` | no | links std, for host programs that use the rlib; implies std's panic handler |
//!
//! A family left out keeps its functions and tag, which then answer
//! [`rh_status::RH_ERR_NOT_COMPILED_IN`]: the header is the same for every
//! build.
#![no_std]
#![deny(unsafe_op_in_unsafe_fn)]
#![deny(missing_docs)]
#![warn(clippy::undocumented_unsafe_blocks)]
// The C names are the Rust names, so that the header and these docs agree.
#![allow(non_camel_case_types)]

#[cfg(feature = "std")]
extern crate std;

pub mod query;
pub mod record;
pub mod status;
// After the others, whose checks and records it builds on (and so last in
// the header).
pub mod csg;

pub use csg::{
    rh_csg_check, rh_csg_intersect, rh_csg_step, RH_CSG_DIFFERENCE, RH_CSG_INTERSECTION,
    RH_CSG_LEAF, RH_CSG_UNION, RH_FAMILY_CSG, RH_MAX_CSG_LEAVES, RH_MAX_CSG_STEPS,
};
pub use query::{
    rh_any_hit, rh_box_intersect, rh_family_available, rh_intersect, rh_mesh_intersect,
    rh_oriented_box_intersect, rh_plane_intersect, rh_polygon_intersect, rh_polyhedron_build,
    rh_polyhedron_from_points, rh_polyhedron_intersect, rh_shape_check, rh_slab_intersect,
    rh_sphere_intersect, rh_status_name, rh_triangle_intersect,
};
pub use record::{
    rh_box, rh_hit, rh_oriented_box, rh_plane, rh_polyhedron, rh_quat, rh_ray, rh_shape,
    rh_shape_data, rh_slab, rh_sphere, rh_triangle, rh_vec3, RH_FAMILY_POLYGON,
    RH_FAMILY_POLYHEDRON, RH_FLAG_ONE_SIDED, RH_MAX_HULL_POINTS, RH_MAX_MESH_VERTICES,
    RH_MAX_POLYGON_VERTICES, RH_MAX_POLYHEDRON_PLANES, RH_MAX_SHAPES, RH_SHAPE_BOX,
    RH_SHAPE_ORIENTED_BOX, RH_SHAPE_PAYLOAD_WORDS, RH_SHAPE_PLANE, RH_SHAPE_SLAB, RH_SHAPE_SPHERE,
    RH_SHAPE_TRIANGLE,
};
pub use status::rh_status;

#[cfg(all(feature = "panic-handler", not(feature = "std"), not(test)))]
mod panic_handler;
