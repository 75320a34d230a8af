//! The plane a·x + b·y + c·z + d = 0 (notes, "Ray/Plane Intersections"), and
//! as a solid the half-space a·x + b·y + c·z + d ≤ 0 below it.
//!
//! For a ray R_o + t·V, the notes' steps:
//!
//! 1. v_d = N·(−V). v_d = 0: the ray is parallel and misses. v_d < 0: the
//!    normal faces away from the ray, a back face, culled if the plane is
//!    one-sided.
//! 2. v_o = N·R_o + d, the signed distance of the origin.
//! 3. t = v_o / v_d; t outside the query's interval is no hit.
//! 4. The point R_o + t·V, with a bound on its distance from the plane.
//!
//! Two forms, both public:
//!
//! - [`Plane::closest_hit_naive`] (`naive` in the report) runs the steps in
//!   plain f32 on the normalised plane (|N| = 1, as the notes assume). The
//!   rounding of the normalisation and of the two dot products each adds
//!   about an ULP to t: p99 ≈ 3 ULP.
//! - The default (`robust`) runs them on the coefficients exactly as given
//!   (t = v_o/v_d does not change when (a, b, c, d) is scaled, so the plane
//!   need not be normalised for t; only the reported normal is), and takes
//!   v_o and v_d as compensated dot products ([`math::compensated_dot`]),
//!   each rounded once. What is left is the final division and the ray's own
//!   normalisation: p99 ≈ 1.5 ULP, at the cost of seven error-free products.
//!
//! Either way t is exact to within those few ULP unless v_o cancels (the
//! origin is near the plane) or v_d does (the ray grazes it); both are
//! ill-conditioned, not inaccurate.

use crate::hit::{Full, Hit, Span, SpanSink};
use crate::math::{self, Backend, DefaultBackend};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
use glam::Vec3;

/// The farthest hit a plane reports, 2¹⁰⁰ ≈ 1.3·10³⁰: beyond it the ray is
/// parallel to within f32 precision and is treated as parallel, so the hit
/// point and its bound stay finite.
pub const MAX_PLANE_DISTANCE: f32 = 1.267_650_6e30;

/// The plane a·x + b·y + c·z + d = 0 (36 bytes: the coefficients, the unit
/// normal and the normalised offset), optionally one-sided (back faces culled).
///
/// ```
/// use rayhit::{Interval, Plane, Ray, Surface, glam::Vec3};
/// // The ground y = 0, written 0x + 2y + 0z + 0 = 0: the normal is normalised.
/// let ground = Plane::new(0.0, 2.0, 0.0, 0.0).unwrap();
/// assert_eq!(ground.normal(), Vec3::Y);
/// let ray = Ray::new(Vec3::new(1.0, 3.0, 0.0), Vec3::new(0.0, -1.0, 0.0)).unwrap();
/// let hit = ground.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (3.0, Vec3::Y, true));
/// // Seen from below, a one-sided plane is not there.
/// let up = Ray::new(Vec3::new(1.0, -3.0, 0.0), Vec3::Y).unwrap();
/// assert!(ground.one_sided().closest_hit(&up, Interval::POSITIVE).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    /// (a, b, c, d) as given, times a power of two (an exact scaling) that
    /// brings max(|a|, |b|, |c|) into [1, 4): t is computed from these.
    coefficients: [f32; 4],
    /// (a, b, c) normalised, for the hit's normal and the error bound.
    normal: Vec3,
    /// d / |(a, b, c)|.
    offset: f32,
    one_sided: bool,
}

/// Why a [`Plane`] constructor refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PlaneError {
    /// A coefficient of the normal (a, b, c), or a component of a normal
    /// vector, is NaN or infinite.
    NormalNotFinite,
    /// The normal (a, b, c) is the zero vector.
    NormalZero,
    /// The offset d, or a point on the plane, is NaN or infinite.
    OffsetNotFinite,
    /// The plane lies farther than [`MAX_COORD`] from the origin.
    OffsetTooFar,
    /// A non-zero component of (a, b, c) is smaller than [`MIN_NORMAL_RATIO`]
    /// times the largest: its products with ray coordinates would underflow,
    /// so f32 cannot carry the tilt it gives the plane.
    NormalSkewed,
}

/// The smallest ratio of a non-zero normal component to the largest that a
/// [`Plane`] accepts, 2⁻¹⁰⁰ ≈ 7.9·10⁻³¹.
pub const MIN_NORMAL_RATIO: f32 = 7.888_609e-31;

/// 2⁶⁴: lifts a subnormal coefficient exactly, before [`math::rescale_factor`].
const TWO_TO_64: f32 = 18_446_744_073_709_551_616.0;

/// The absolute error that underflow can add to the evaluation of N·p + d:
/// four roundings of at most half the smallest subnormal each, and the
/// stored offset's, with margin (2⁻¹⁴⁶).
const UNDERFLOW_ERROR: f32 = 1.121e-44;

impl core::fmt::Display for PlaneError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PlaneError::NormalNotFinite => "plane normal is not finite",
            PlaneError::NormalZero => "plane normal is zero",
            PlaneError::OffsetNotFinite => "plane offset is not finite",
            PlaneError::OffsetTooFar => "plane lies farther than MAX_COORD from the origin",
            PlaneError::NormalSkewed => {
                "plane normal has a component below MIN_NORMAL_RATIO of the largest"
            }
        })
    }
}

impl core::error::Error for PlaneError {}

impl Plane {
    /// The plane a·x + b·y + c·z + d = 0, two-sided. (a, b, c) need not be
    /// unit: it is rescaled by a power of two and normalised, and d with it.
    ///
    /// Errors: a non-finite or zero (a, b, c); a non-zero component of
    /// (a, b, c) below [`MIN_NORMAL_RATIO`] of the largest; a non-finite d; a
    /// plane farther than [`MAX_COORD`] from the origin.
    pub fn new(a: f32, b: f32, c: f32, d: f32) -> Result<Plane, PlaneError> {
        let n = Vec3::new(a, b, c);
        if !n.is_finite() {
            return Err(PlaneError::NormalNotFinite);
        }
        if !d.is_finite() {
            return Err(PlaneError::OffsetNotFinite);
        }
        let m = math::max_abs(n);
        if m == 0.0 {
            return Err(PlaneError::NormalZero);
        }
        // Before the rescaling, which would flush such a component to zero;
        // |x|·2¹⁰⁰ is exact (or +∞, for an x that cannot be that small).
        let tiny = |x: f32| x != 0.0 && math::abs(x) * (1.0 / MIN_NORMAL_RATIO) < m;
        if tiny(a) || tiny(b) || tiny(c) {
            return Err(PlaneError::NormalSkewed);
        }
        // Rescaling (a, b, c, d) by powers of two is exact and changes nothing;
        // a subnormal largest coefficient takes two steps, since one factor
        // cannot exceed 2¹²⁷.
        let (n, d) = if m < f32::MIN_POSITIVE {
            (n * TWO_TO_64, d * TWO_TO_64)
        } else {
            (n, d)
        };
        let s = math::rescale_factor(math::max_abs(n));
        let (n, d) = (n * s, d * s);
        let normal = math::unit_vector::<math::Libm>(n).ok_or(PlaneError::NormalZero)?;
        let offset = d / math::sqrt(n.dot(n));
        if !offset.is_finite() || math::abs(offset) > MAX_COORD {
            return Err(PlaneError::OffsetTooFar);
        }
        Ok(Plane {
            coefficients: [n.x, n.y, n.z, d],
            normal,
            offset,
            one_sided: false,
        })
    }

    /// The plane through `point` with normal `normal` (any non-zero length),
    /// two-sided.
    pub fn through(point: Vec3, normal: Vec3) -> Result<Plane, PlaneError> {
        if !point.is_finite() {
            return Err(PlaneError::OffsetNotFinite);
        }
        if math::max_abs(point) > MAX_COORD {
            return Err(PlaneError::OffsetTooFar);
        }
        if !normal.is_finite() {
            return Err(PlaneError::NormalNotFinite);
        }
        let unit = math::unit_vector::<math::Libm>(normal).ok_or(PlaneError::NormalZero)?;
        Plane::new(unit.x, unit.y, unit.z, -unit.dot(point))
    }

    /// This plane with back faces culled: a ray crossing it along the normal
    /// (from below) does not hit it. The half-space's spans are unaffected.
    pub fn one_sided(self) -> Plane {
        Plane {
            one_sided: true,
            ..self
        }
    }

    /// The unit normal N, pointing out of the half-space.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.normal
    }

    /// The offset d of N·p + d = 0: minus the signed distance of the plane
    /// from the origin along N.
    #[inline]
    pub fn offset(&self) -> f32 {
        self.offset
    }

    /// Whether back faces are culled.
    #[inline]
    pub fn is_one_sided(&self) -> bool {
        self.one_sided
    }

    /// Steps 1–3 on the exact coefficients: the parameter of the crossing and
    /// whether the ray enters the half-space there, or `None` if the ray is
    /// parallel (or crosses farther than [`MAX_PLANE_DISTANCE`]). `v_o` is
    /// returned too: its sign says on which side the origin lies.
    #[inline]
    fn crossing<B: Backend>(&self, ray: &Ray) -> (Option<(f32, bool)>, f32) {
        let [a, b, c, d] = self.coefficients;
        let (o, v) = (ray.origin(), ray.direction());
        // 1. v_d = N·(−V), rounded once.
        let vd = -math::compensated_dot([a, b, c], [v.x, v.y, v.z]);
        // 2. v_o = N·R_o + d, rounded once.
        let vo = math::compensated_dot([a, b, c, d], [o.x, o.y, o.z, 1.0]);
        (Self::parameter::<B>(vo, vd), vo)
    }

    /// Step 3 and the parallel test: t = v_o / v_d, unless v_d = 0 or t lies
    /// beyond [`MAX_PLANE_DISTANCE`].
    #[inline]
    fn parameter<B: Backend>(vo: f32, vd: f32) -> Option<(f32, bool)> {
        if vd == 0.0 {
            return None;
        }
        let t = B::div(vo, vd);
        // Also refuses an infinite quotient of a v_d that underflowed.
        if t.is_nan() || math::abs(t) > MAX_PLANE_DISTANCE {
            return None;
        }
        Some((t, vd > 0.0))
    }

    /// The closest hit with an explicit scalar backend.
    ///
    /// Accuracy, measured against the f64 reference on well-conditioned rays:
    /// p99 ≤ 2 ULP in t.
    pub fn closest_hit_with<B: Backend>(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (t, entering) = self.crossing::<B>(ray).0?;
        self.hit_in(ray, range, t, entering)
    }

    /// The notes' steps in plain f32 on the normalised plane, `naive` in the
    /// report: two plain dot products and a division.
    pub fn closest_hit_naive(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        // 1. v_d = N·(−V)
        let vd = -self.normal.dot(ray.direction());
        // 2. v_o = N·R_o + d
        let vo = self.normal.dot(ray.origin()) + self.offset;
        // 3. t = v_o / v_d
        let (t, entering) = Self::parameter::<math::Libm>(vo, vd)?;
        self.hit_in(ray, range, t, entering)
    }

    /// The hit at `t` if the range and the culling let it count.
    #[inline]
    fn hit_in(&self, ray: &Ray, range: Interval, t: f32, entering: bool) -> Option<Hit> {
        if !self.faces(entering) || !range.contains(t) {
            return None;
        }
        Some(self.hit_at(ray, t, entering))
    }

    /// Whether a crossing in this direction counts: always for a two-sided
    /// plane; only entering ones (v_d > 0) for a one-sided plane.
    #[inline]
    fn faces(&self, entering: bool) -> bool {
        entering || !self.one_sided
    }

    /// Step 4: the hit at `t`. The bound on the distance of p = `ray.at(t)`
    /// from the plane as given: |fl(N·p + d)| plus the rounding of that
    /// evaluation (γ₄ of Σ|Nᵢpᵢ| + |d|, and [`UNDERFLOW_ERROR`] for products
    /// that fall below the normal range) plus the rounding of the stored N
    /// and d against the constructor's exact plane (3u of the same), the sum
    /// inflated by (1 + γ₃) for its own roundings.
    #[inline]
    fn hit_at(&self, ray: &Ray, t: f32, entering: bool) -> Hit {
        let p = ray.at(t);
        let g = self.normal.dot(p) + self.offset;
        let scale = math::sum_abs(self.normal * p) + math::abs(self.offset);
        let error =
            (math::abs(g) + scale * math::gamma(7) + UNDERFLOW_ERROR) * (1.0 + math::gamma(3));
        Hit {
            t,
            normal: self.normal,
            error,
            entering,
        }
    }

    /// A span end at infinity: no surface there, so no error.
    fn end_at_infinity(&self, t: f32, entering: bool) -> Hit {
        Hit {
            t,
            normal: self.normal,
            error: 0.0,
            entering,
        }
    }
}

impl Surface for Plane {
    /// The crossing in `range`, if the ray is not parallel (and, for a
    /// one-sided plane, crosses from the front).
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.closest_hit_with::<DefaultBackend>(ray, range)
    }

    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        match self.crossing::<DefaultBackend>(ray).0 {
            Some((t, entering)) => self.faces(entering) && range.contains(t),
            None => false,
        }
    }

    /// A plane is unbounded.
    fn bounds(&self) -> Bounds {
        Bounds::EVERYTHING
    }
}

impl Solid for Plane {
    /// The half-space N·p + d ≤ 0 along the ray: [t, +∞) if the ray enters it,
    /// (−∞, t] if it leaves, the whole line if the ray is parallel and starts
    /// inside (or on the plane), nothing if parallel and outside.
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        out.clear();
        let (crossing, vo) = self.crossing::<DefaultBackend>(ray);
        let (enter, exit) = match crossing {
            Some((t, true)) => (
                self.hit_at(ray, t, true),
                self.end_at_infinity(f32::INFINITY, false),
            ),
            Some((t, false)) => (
                self.end_at_infinity(f32::NEG_INFINITY, true),
                self.hit_at(ray, t, false),
            ),
            None if vo <= 0.0 => (
                self.end_at_infinity(f32::NEG_INFINITY, true),
                self.end_at_infinity(f32::INFINITY, false),
            ),
            None => return Ok(()),
        };
        if !range.overlaps(enter.t, exit.t) {
            return Ok(());
        }
        out.push(Span { enter, exit })
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Plane {
    fn format(&self, f: defmt::Formatter<'_>) {
        let n = self.normal;
        defmt::write!(
            f,
            "Plane {{ normal: [{=f32}, {=f32}, {=f32}], offset: {=f32}, one_sided: {=bool} }}",
            n.x,
            n.y,
            n.z,
            self.offset,
            self.one_sided
        )
    }
}
