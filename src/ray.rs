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
/// can take `t` to be the distance along the ray. The direction as given
/// is kept too (scaled by a power of two): its rounding to a unit vector
/// turns the line by up to a unit roundoff, 0.1 at a distance of 10⁶, and
/// what must resolve features that far away (a CSG program's slivers)
/// recovers the exact line from it.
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
    /// The direction as given, times a power of two that brings its
    /// largest component into [1, 2): the exact line's direction.
    given: Vec3,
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
            Some(unit) => Ok(Ray {
                origin,
                direction: unit,
                given: direction * math::rescale_factor(math::max_abs(direction)),
            }),
            None => Err(RayError::DirectionZero),
        }
    }

    /// The ray from `origin` along `direction`, taken as already unit (a
    /// validated ray's), so that a ray moved along its own line keeps its
    /// direction's bits. The caller keeps `origin` finite and within
    /// [`MAX_COORD`].
    #[inline]
    #[cfg_attr(not(feature = "csg"), allow(dead_code))]
    pub(crate) fn with_unit_direction(origin: Vec3, direction: Vec3) -> Ray {
        Ray {
            origin,
            direction,
            given: direction,
        }
    }

    /// The low part r of the exact unit direction: `direction() + r` is
    /// the given direction divided by its length to within about 2u² (its
    /// length as a pair, by error-free squares, sums and a Newton step;
    /// each component's residual by an error-free product). About 40 flops:
    /// for the few queries that need the exact line.
    #[cfg_attr(not(feature = "csg"), allow(dead_code))]
    pub(crate) fn direction_residual(&self) -> Vec3 {
        let (w, v) = (self.given.to_array(), self.direction.to_array());
        // |w|² as a pair (s, e), its largest term in [1, 4).
        let (s0, e0) = math::two_square(w[0]);
        let (s1, e1) = math::two_square(w[1]);
        let (s2, e2) = math::two_square(w[2]);
        let (s, f0) = math::two_sum(s0, s1);
        let (s, f1) = math::two_sum(s, s2);
        let e = ((e0 + e1) + e2) + (f0 + f1);
        // |w| = n + m: n = √s, m = (s − n² + e)/(2n), s − n² exact-ish
        // (Sterbenz: n² is within a rounding of s).
        let n = math::sqrt(s);
        let (q, qe) = math::two_square(n);
        let m = (((s - q) - qe) + e) / (2.0 * n);
        // rⱼ = (wⱼ − vⱼ·(n + m))/n, with wⱼ − vⱼ·n exact (vⱼ·n is within a
        // few roundings of wⱼ).
        Vec3::from([0, 1, 2].map(|j| {
            let (p, pe) = math::two_product(v[j], n);
            (((w[j] - p) - pe) - v[j] * m) / n
        }))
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
