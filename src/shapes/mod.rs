//! Closed-form surfaces, one file each. Each is behind its own cargo feature.

#[cfg(feature = "plane")]
pub mod plane;
#[cfg(feature = "sphere")]
pub mod sphere;
