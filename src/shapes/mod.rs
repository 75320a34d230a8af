//! Closed-form surfaces, one file each. Each is behind its own cargo feature.

#[cfg(feature = "box")]
pub mod boxes;
#[cfg(feature = "kdop")]
pub mod kdop;
#[cfg(feature = "plane")]
pub mod plane;
#[cfg(feature = "polygon")]
pub mod polygon;
#[cfg(feature = "polyhedron")]
pub mod polyhedron;
#[cfg(any(feature = "triangle", feature = "polygon"))]
mod shear;
#[cfg(feature = "slab")]
pub mod slab;
#[cfg(feature = "sphere")]
pub mod sphere;
#[cfg(feature = "triangle")]
pub mod triangle;
