//! The sphere: the solid ball |p − c| ≤ r (notes, slides 3–8).
//!
//! Three intersectors, all public so that the report can set them side by side:
//!
//! - [`Sphere::closest_hit_naive`]: the quadratic formula of slides 3–5;
//! - [`Sphere::closest_hit_early_reject`]: the eight steps of slides 6–8;
//! - [`Sphere::closest_hit`] (`robust`, the default): the same eight steps, with
//!   each f32 cancellation removed.
//!
//! The robust form, step by step, with f = o − c and b = f·d (= −t_c):
//!
//! 1. c = |f|² − r². When the origin is near the surface (|c| < (|f|² + r²)/64,
//!    that is |f| within about 1.6 % of r), the plain value has cancelled, and
//!    for a huge sphere near the origin o − c has even dropped the low bits of
//!    o; c is then recomputed with error-free sums and squares
//!    ([`math::sphere_excess`]).
//! 2. b = f·d.
//! 3. An outside origin (c > 0) with the ray pointing away (b > 0) is rejected
//!    with this one comparison, before any square root.
//! 4. h² = b² − c, the squared half-chord. Far from the surface b² and c are
//!    nearly equal and huge, so it is taken instead as r² − |f × d|², r² less
//!    the squared distance of the line from the centre, which does not cancel
//!    unless the ray grazes (Hearn and Baker; Ray Tracing Gems, ch. 7, which
//!    writes the distance as |f − (f·d)d|: the cross product gives the same
//!    vector's length without waiting for b, a third shorter dependency
//!    chain). Near the surface c is exact and b² − c is the better form.
//! 5. h² < 0: the line misses.
//! 6. h = √h².
//! 7. The roots are −b ± h. The one whose terms have the same sign,
//!    q = −(b + sign(b)·h), is summed without cancellation; the other is c/q
//!    (the product of the roots is c), unless h ≤ |b|/2, where the direct
//!    difference loses at most one bit and saves the division.
//! 8. The hit point, normal and error bound come from `ray.at(t)` itself
//!    ([`Sphere`]'s `hit_at`), so the bound speaks of the point the caller sees.
//!
//! No step assumes a fused multiply-add; every result is the same bit
//! pattern on every target.

use crate::hit::{Full, Hit, Span, SpanSink};
use crate::math::{self, Backend, DefaultBackend};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
use glam::Vec3;

/// The smallest radius a [`Sphere`] accepts, 2⁻⁴⁰ ≈ 9.1·10⁻¹³: r² stays a
/// normal f32, so the discriminant keeps its precision.
pub const MIN_RADIUS: f32 = 1.0 / MAX_COORD;

/// A solid ball of centre `centre` and radius `radius` (16 bytes).
///
/// ```
/// use rayhit::{Interval, Ray, Sphere, Surface, glam::Vec3};
/// let ball = Sphere::new(Vec3::new(0.0, 0.0, 10.0), 2.0).unwrap();
/// let ray = Ray::new(Vec3::ZERO, Vec3::Z).unwrap();
/// let hit = ball.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!(hit.t, 8.0);
/// assert_eq!(hit.normal, -Vec3::Z);
/// assert!(hit.entering);
/// // A secondary ray leaving the surface does not find it again.
/// let back = Ray::new(hit.offset_origin(&ray, -Vec3::Z), -Vec3::Z).unwrap();
/// assert!(ball.closest_hit(&back, Interval::POSITIVE).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    centre: Vec3,
    radius: f32,
}

/// Why [`Sphere::new`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SphereError {
    /// A component of the centre is NaN or infinite.
    CentreNotFinite,
    /// A component of the centre exceeds [`MAX_COORD`] in magnitude.
    CentreTooFar,
    /// The radius is NaN or infinite.
    RadiusNotFinite,
    /// The radius is zero or negative.
    RadiusNotPositive,
    /// The radius is below [`MIN_RADIUS`].
    RadiusTooSmall,
    /// The radius exceeds [`MAX_COORD`].
    RadiusTooLarge,
}

impl core::fmt::Display for SphereError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            SphereError::CentreNotFinite => "sphere centre is not finite",
            SphereError::CentreTooFar => "sphere centre exceeds MAX_COORD",
            SphereError::RadiusNotFinite => "sphere radius is not finite",
            SphereError::RadiusNotPositive => "sphere radius is not positive",
            SphereError::RadiusTooSmall => "sphere radius is below MIN_RADIUS",
            SphereError::RadiusTooLarge => "sphere radius exceeds MAX_COORD",
        })
    }
}

impl core::error::Error for SphereError {}

impl Sphere {
    /// The ball of centre `centre` and radius `radius`.
    ///
    /// Errors name the bad field: a non-finite or too distant centre; a
    /// radius that is not finite, not positive, below [`MIN_RADIUS`] or above
    /// [`MAX_COORD`].
    pub fn new(centre: Vec3, radius: f32) -> Result<Sphere, SphereError> {
        if !centre.is_finite() {
            return Err(SphereError::CentreNotFinite);
        }
        if math::max_abs(centre) > MAX_COORD {
            return Err(SphereError::CentreTooFar);
        }
        if !radius.is_finite() {
            return Err(SphereError::RadiusNotFinite);
        }
        if radius <= 0.0 {
            return Err(SphereError::RadiusNotPositive);
        }
        if radius < MIN_RADIUS {
            return Err(SphereError::RadiusTooSmall);
        }
        if radius > MAX_COORD {
            return Err(SphereError::RadiusTooLarge);
        }
        Ok(Sphere { centre, radius })
    }

    /// The centre.
    #[inline]
    pub fn centre(&self) -> Vec3 {
        self.centre
    }

    /// The radius.
    #[inline]
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The robust closest hit (the default, `robust` in the report) with an
    /// explicit scalar backend.
    ///
    /// Accuracy, measured against the f64 reference on well-conditioned rays
    /// at D/r = 1 … 10⁶: p99 ≤ 4 ULP and max ≤ 64 ULP in t (see the README's
    /// report excerpt).
    pub fn closest_hit_with<B: Backend>(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (t0, t1) = self.roots::<B>(ray, range.min >= 0.0)?;
        self.first_hit::<B>(ray, range, t0, t1)
    }

    /// The quadratic formula of slides 3–5, `naive` in the report: b² − 4c
    /// and (−b ± √(b² − 4c))/2 in plain f32. It loses the discriminant to
    /// cancellation once the sphere is a few hundred radii away. The hit's
    /// normal and error bound are computed as in the robust form.
    pub fn closest_hit_naive(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (o, v) = (ray.origin(), ray.direction());
        let f = o - self.centre;
        // Slide 4: a = |V|² = 1, b = 2 (R_o − C)·V, c = |R_o − C|² − r².
        let b = 2.0 * f.dot(v);
        let c = f.dot(f) - self.radius * self.radius;
        // Slide 5: no intersection if b² − 4c < 0, else t = (−b ∓ √(b² − 4c))/2.
        let disc = b * b - 4.0 * c;
        if disc < 0.0 {
            return None;
        }
        let s = math::sqrt(disc);
        self.first_hit::<math::Libm>(ray, range, (-b - s) * 0.5, (-b + s) * 0.5)
    }

    /// The eight steps of slides 6–8 exactly as written, `early_reject` in
    /// the report. Step 3 (outside and pointing away) applies only when
    /// `range.min ≥ 0`, the notes' `t > 0`.
    pub fn closest_hit_early_reject(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (o, v) = (ray.origin(), ray.direction());
        let l = self.centre - o;
        // 1. c = (C − R_o)·(C − R_o) − r²
        let c = l.dot(l) - self.radius * self.radius;
        // 2. t_c = (C − R_o)·V
        let tc = l.dot(v);
        // 3. outside and pointing away: done.
        if c > 0.0 && tc < 0.0 && range.min >= 0.0 {
            return None;
        }
        // 4. h² = t_c² − c
        let h2 = tc * tc - c;
        // 5. h² < 0: no intersection.
        if h2 < 0.0 {
            return None;
        }
        // 6. h = √h²
        let h = math::sqrt(h2);
        // 7. outside: t = t_c − h; inside: t = t_c + h (both roots are kept
        //    so that a range that excludes the first still finds the second).
        // 8. the point, normal and bound.
        self.first_hit::<math::Libm>(ray, range, tc - h, tc + h)
    }

    /// The two roots t0 ≤ t1 of |o + t·d − c|² = r², or `None` if the line
    /// misses (or, with `reject_behind`, if the origin is outside and the ray
    /// points away, so both roots are negative). Steps 1–7 of the module
    /// documentation.
    #[inline]
    fn roots<B: Backend>(&self, ray: &Ray, reject_behind: bool) -> Option<(f32, f32)> {
        let (o, d, r) = (ray.origin(), ray.direction(), self.radius);
        let r2 = r * r;
        // 1. f and c; near the surface, c again without cancellation.
        let f = o - self.centre;
        let ff = f.dot(f);
        let mut c = ff - r2;
        // The plain c is good to about (|f|² + r²)/|c| rounding errors. Past
        // 64 (|f| within 1.6 % of r) recompute it; below, its error is at
        // most 2⁻¹⁶ relative, less than one ULP of input perturbation causes.
        let near = 64.0 * math::abs(c) < ff + r2;
        if near {
            c = math::sphere_excess(o, self.centre, r).0;
        }
        // 2. b = f·d = −t_c.
        let b = f.dot(d);
        // 3. Outside and pointing away.
        if reject_behind && c > 0.0 && b > 0.0 {
            return None;
        }
        // 4. The squared half-chord, in the form that does not cancel.
        let h2 = if near {
            b * b - c
        } else {
            let v = f.cross(d);
            r2 - v.dot(v)
        };
        // 5. The line misses.
        if h2 < 0.0 {
            return None;
        }
        // 6.
        let h = B::sqrt(h2);
        // 7. One root by a sum of like signs, the other by Vieta (t0·t1 = c)
        //    unless the direct difference cannot lose more than one bit.
        let q = -(b + h.copysign(b));
        let other = if 4.0 * h2 <= b * b {
            -b + h.copysign(b)
        } else {
            B::div(c, q)
        };
        // Rounding can swap two nearly equal roots of a grazing ray. (Both
        // are finite here. A comparison, not f32::min/max: those are libm
        // calls on Cortex-M, and may order −0 and +0 differently per target.)
        Some(if q <= other { (q, other) } else { (other, q) })
    }

    /// The first of the roots t0 ≤ t1 inside `range`, as a hit.
    #[inline]
    fn first_hit<B: Backend>(&self, ray: &Ray, range: Interval, t0: f32, t1: f32) -> Option<Hit> {
        if range.contains(t0) {
            Some(self.hit_at::<B>(ray, t0, true))
        } else if range.contains(t1) {
            Some(self.hit_at::<B>(ray, t1, false))
        } else {
            None
        }
    }

    /// Step 8: the hit at `t`: the normal of the point `ray.at(t)` and a
    /// bound on that point's distance from the sphere.
    ///
    /// With w = fl(p − c) and L = fl(|w|), the exact distance | |p − c| − r |
    /// is at most |L − r| + γ·L, where γ covers the rounding of p − c (u), of
    /// |w|² (γ₃) and of the square root; the sum is then inflated by (1 + γ₃)
    /// for its own three roundings. That bound cannot fall below γ·r, which is
    /// loose when the point's coordinates are much smaller than r (a huge
    /// ground sphere under a camera near the origin); there the distance is
    /// |g|/(|p − c| + r) ≤ |g|/r with g = |p − c|² − r² computed error-free.
    /// ([`math::normalize`] rescales a w whose |w|² would under- or overflow,
    /// so L keeps its relative accuracy at any length.)
    #[inline]
    fn hit_at<B: Backend>(&self, ray: &Ray, t: f32, entering: bool) -> Hit {
        let r = self.radius;
        let p = ray.at(t);
        let w = p - self.centre;
        let (normal, len) = match math::normalize::<B>(w) {
            Some(unit_and_length) => unit_and_length,
            // p rounded onto the centre (a sphere far smaller than the
            // spacing of its coordinates): face the ray.
            None if entering => (-ray.direction(), 0.0),
            None => (ray.direction(), 0.0),
        };
        let error = if math::max_abs(p) * 16.0 < r {
            let (g, g_error) = math::sphere_excess(p, self.centre, r);
            B::div(math::abs(g) + g_error, r) * (1.0 + math::gamma(B::ROUNDINGS + 2))
        } else {
            (math::abs(len - r) + len * math::gamma(B::ROUNDINGS + 4)) * (1.0 + math::gamma(3))
        };
        Hit {
            t,
            normal,
            error,
            entering,
        }
    }
}

impl Surface for Sphere {
    /// The robust closest hit ([`Sphere::closest_hit_with`] with the default
    /// backend). A ray starting inside returns the exit.
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.closest_hit_with::<DefaultBackend>(ray, range)
    }

    /// Whether a root lies in `range`, without the normal or the bound.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        match self.roots::<DefaultBackend>(ray, range.min >= 0.0) {
            Some((t0, t1)) => range.contains(t0) || range.contains(t1),
            None => false,
        }
    }

    /// The cube c ± r, rounded outward.
    fn bounds(&self) -> Bounds {
        let r = Vec3::splat(self.radius);
        let (lo, hi) = (self.centre - r, self.centre + r);
        Bounds {
            min: Vec3::new(
                math::next_down(lo.x),
                math::next_down(lo.y),
                math::next_down(lo.z),
            ),
            max: Vec3::new(
                math::next_up(hi.x),
                math::next_up(hi.y),
                math::next_up(hi.z),
            ),
        }
    }
}

impl Solid for Sphere {
    /// At most one span, [t0, t1], from the robust roots; a tangent ray gives
    /// a span of zero length.
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        out.clear();
        let Some((t0, t1)) = self.roots::<DefaultBackend>(ray, range.min >= 0.0) else {
            return Ok(());
        };
        if !range.overlaps(t0, t1) {
            return Ok(());
        }
        out.push(Span {
            enter: self.hit_at::<DefaultBackend>(ray, t0, true),
            exit: self.hit_at::<DefaultBackend>(ray, t1, false),
        })
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Sphere {
    fn format(&self, f: defmt::Formatter<'_>) {
        let c = self.centre;
        defmt::write!(
            f,
            "Sphere {{ centre: [{=f32}, {=f32}, {=f32}], radius: {=f32} }}",
            c.x,
            c.y,
            c.z,
            self.radius
        )
    }
}
