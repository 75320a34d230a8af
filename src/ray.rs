//! Rays and the t interval of a query.

use crate::math::{self, Backend, DefaultBackend};
use glam::Vec3;

/// The largest coordinate magnitude rayhit accepts: 2⁴⁰ ≈ 1.1·10¹².
///
/// Every position (ray origins, centres, plane offsets) and every size (radii)
/// must be at most this in magnitude. It keeps squares of differences
/// (≤ 3·2⁸² ≈ 1.5·10²⁵) and the error-free splits of them far from f32
/// overflow, which is what lets a query on validated data promise never to
/// produce ∞ or NaN.
pub const MAX_COORD: f32 = 1_099_511_627_776.0;

/// A ray: an origin and a unit direction.
///
/// The direction is normalised once, in [`Ray::new`], to within one unit
/// roundoff of unit length (see [`math::unit_vector`]), so every intersector
/// can take `t` to be the distance along the ray.
///
/// ```
/// use rayhit::{Ray, glam::Vec3};
/// let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 2.0)).unwrap();
/// assert_eq!(ray.direction(), Vec3::Z);
/// assert_eq!(ray.at(3.0), Vec3::new(0.0, 0.0, 3.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    origin: Vec3,
    direction: Vec3,
}

/// Why [`Ray::new`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RayError {
    /// A component of the origin is NaN or infinite.
    OriginNotFinite,
    /// A component of the origin exceeds [`MAX_COORD`] in magnitude.
    OriginTooFar,
    /// A component of the direction is NaN or infinite.
    DirectionNotFinite,
    /// The direction is the zero vector.
    DirectionZero,
}

impl core::fmt::Display for RayError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            RayError::OriginNotFinite => "ray origin is not finite",
            RayError::OriginTooFar => "ray origin exceeds MAX_COORD",
            RayError::DirectionNotFinite => "ray direction is not finite",
            RayError::DirectionZero => "ray direction is zero",
        })
    }
}

impl core::error::Error for RayError {}

impl Ray {
    /// A ray from `origin` along `direction`, which need not be unit length.
    ///
    /// Errors: a non-finite or too distant origin, a non-finite or zero
    /// direction. Any non-zero finite direction is accepted, however tiny or
    /// huge its components: it is rescaled by a power of two before it is
    /// normalised.
    pub fn new(origin: Vec3, direction: Vec3) -> Result<Ray, RayError> {
        Self::new_with::<DefaultBackend>(origin, direction)
    }

    /// [`Ray::new`] with an explicit scalar backend for the normalisation.
    pub fn new_with<B: Backend>(origin: Vec3, direction: Vec3) -> Result<Ray, RayError> {
        if !origin.is_finite() {
            return Err(RayError::OriginNotFinite);
        }
        if math::max_abs(origin) > MAX_COORD {
            return Err(RayError::OriginTooFar);
        }
        if !direction.is_finite() {
            return Err(RayError::DirectionNotFinite);
        }
        match math::unit_vector::<B>(direction) {
            Some(direction) => Ok(Ray { origin, direction }),
            None => Err(RayError::DirectionZero),
        }
    }

    /// The origin.
    #[inline]
    pub fn origin(&self) -> Vec3 {
        self.origin
    }

    /// The unit direction.
    #[inline]
    pub fn direction(&self) -> Vec3 {
        self.direction
    }

    /// The point `origin + t·direction`, each component rounded twice (one
    /// product, one sum; no fused multiply-add). Hit error bounds are stated
    /// for exactly this point.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + self.direction * t
    }
}

/// The open interval (`min`, `max`) of ray parameters a query accepts.
///
/// A crossing at `t` counts when `min < t < max`. The default is the seed's
/// `t > 0`: (0, +∞). A bound that is NaN, or `min ≥ max`, makes the interval
/// empty, so such a query simply misses.
///
/// The interval is open at `min` so that a query restarted from a previous
/// hit's `t` finds the next crossing strictly beyond it, with no epsilon.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Interval {
    /// Exclusive lower bound.
    pub min: f32,
    /// Exclusive upper bound.
    pub max: f32,
}

impl Interval {
    /// (0, +∞), the notes' `t > 0`.
    pub const POSITIVE: Interval = Interval {
        min: 0.0,
        max: f32::INFINITY,
    };
    /// (−∞, +∞), the whole line.
    pub const ALL: Interval = Interval {
        min: f32::NEG_INFINITY,
        max: f32::INFINITY,
    };

    /// The open interval (`min`, `max`).
    #[inline]
    pub const fn new(min: f32, max: f32) -> Interval {
        Interval { min, max }
    }

    /// Whether `min < t < max`.
    #[inline]
    pub fn contains(&self, t: f32) -> bool {
        t > self.min && t < self.max
    }

    /// Whether no t lies inside: `min >= max`, or a bound is NaN.
    #[inline]
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN bounds are empty too
    pub fn is_empty(&self) -> bool {
        !(self.min < self.max)
    }

    /// Whether the closed span [`t0`, `t1`] meets this open interval.
    #[inline]
    pub fn overlaps(&self, t0: f32, t1: f32) -> bool {
        t1 > self.min && t0 < self.max && self.min < self.max
    }
}

impl Default for Interval {
    /// [`Interval::POSITIVE`].
    fn default() -> Self {
        Interval::POSITIVE
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Ray {
    fn format(&self, f: defmt::Formatter<'_>) {
        let (o, d) = (self.origin, self.direction);
        defmt::write!(
            f,
            "Ray {{ origin: [{=f32}, {=f32}, {=f32}], direction: [{=f32}, {=f32}, {=f32}] }}",
            o.x,
            o.y,
            o.z,
            d.x,
            d.y,
            d.z
        )
    }
}
