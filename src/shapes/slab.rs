//! The slab `lo ≤ a·x + b·y + c·z ≤ hi` between two parallel planes (notes,
//! slide 14), a solid.
//!
//! A slab is the intersection of two half-spaces, `n·p − hi ≤ 0` (outward
//! normal +n) and `lo − n·p ≤ 0` (outward normal −n), with n = (a, b, c).
//! Along a ray each half-space is one interval of t, bounded by its plane's
//! crossing; the slab's span is their intersection.
//!
//! Two forms, both public:
//!
//! - [`Slab::closest_hit_naive`] (`naive` in the report): the notes' form on
//!   the normalised planes: t₀ = (lo′ − n̂·o)/(n̂·d) in plain f32, and the
//!   parallel plane "just one addition" away, t₁ = t₀ + (hi′ − lo′)/(n̂·d).
//! - The default (`robust`): each face is a [`Plane`] and its crossing is
//!   the robust plane's: the levels n·o − lo and n·o − hi and the rate n·d
//!   as compensated dot products on the coefficients as given, each rounded
//!   once, so t is within about 1.5 ULP (the plane's figure). The two levels
//!   are rounded from exact values in the same order, so the crossings can
//!   never swap: t(lo) and t(hi) are ordered as exactly. The notes' trick
//!   would lose that: it adds the rounding of (hi − lo)/(n·d) to t₀'s.
//!
//! A ray parallel to the planes (n·d = 0 exactly, or a crossing beyond
//! [`MAX_PLANE_DISTANCE`](crate::shapes::plane::MAX_PLANE_DISTANCE)) is
//! inside for every t or for none, by the side of its origin.

use crate::hit::{Full, Hit, Span, SpanSink, Spans};
use crate::math::{self, gamma};
use crate::ray::{Interval, Ray};
use crate::shape::{Bounds, Solid, Surface};
use crate::shapes::plane::{Plane, PlaneError};
use glam::Vec3;

/// The slab `lo ≤ n·p ≤ hi` (72 bytes: its two face planes).
///
/// ```
/// use rayhit::{Interval, Ray, Slab, Solid, Spans, Surface, glam::Vec3};
/// // 1 ≤ y ≤ 3, written with n = (0, 2, 0): 2 ≤ 2y ≤ 6.
/// let shelf = Slab::new(Vec3::new(0.0, 2.0, 0.0), 2.0, 6.0).unwrap();
/// let ray = Ray::new(Vec3::ZERO, Vec3::Y).unwrap();
/// let hit = shelf.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (1.0, -Vec3::Y, true));
/// let mut spans = Spans::<1>::new();
/// shelf.spans(&ray, Interval::POSITIVE, &mut spans).unwrap();
/// assert_eq!((spans[0].enter.t, spans[0].exit.t), (1.0, 3.0));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slab {
    /// n·p − hi = 0, facing +n.
    upper: Plane,
    /// −n·p + lo = 0, facing −n.
    lower: Plane,
}

/// Why [`Slab::new`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SlabError {
    /// `lo > hi`: the slab would be empty.
    Inverted,
    /// A face plane is invalid (the same checks as [`Plane::new`]: a
    /// non-finite, zero or skewed normal, a non-finite offset, a plane
    /// farther than `MAX_COORD` from the origin).
    Plane(PlaneError),
}

impl core::fmt::Display for SlabError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SlabError::Inverted => f.write_str("slab has lo > hi"),
            SlabError::Plane(e) => write!(f, "slab face: {e}"),
        }
    }
}

impl core::error::Error for SlabError {}

impl From<PlaneError> for SlabError {
    fn from(e: PlaneError) -> Self {
        SlabError::Plane(e)
    }
}

/// The absolute error underflow can add to N·p + d (the plane's floor).
const UNDERFLOW_ERROR: f32 = 1.121e-44;

/// γ₇ and 1 + γ₃ of the plane's bound, as constants.
const G7: f32 = gamma(7);
const INFLATE: f32 = 1.0 + gamma(3);

impl Slab {
    /// The slab `lo ≤ n·p ≤ hi`; `n` need not be unit. `lo == hi` (a single
    /// plane, as a solid of zero thickness) is accepted.
    ///
    /// Errors: the [`Plane::new`] errors of either face (checked first, so
    /// a NaN `lo` is `OffsetNotFinite`), then `lo > hi`.
    ///
    /// ```
    /// use rayhit::{Slab, SlabError, PlaneError, glam::Vec3};
    /// assert_eq!(Slab::new(Vec3::X, 1.0, 0.0), Err(SlabError::Inverted));
    /// assert_eq!(
    ///     Slab::new(Vec3::ZERO, 0.0, 1.0),
    ///     Err(SlabError::Plane(PlaneError::NormalZero))
    /// );
    /// ```
    pub fn new(n: Vec3, lo: f32, hi: f32) -> Result<Slab, SlabError> {
        let upper = Plane::new(n.x, n.y, n.z, -hi)?;
        let lower = Plane::new(-n.x, -n.y, -n.z, lo)?;
        // Both are finite here: Plane::new checked them.
        if lo > hi {
            return Err(SlabError::Inverted);
        }
        Ok(Slab { upper, lower })
    }

    /// The unit normal n̂, pointing from the `lo` face to the `hi` face.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.upper.normal()
    }

    /// The face `n·p = hi`, as a plane facing out of the slab (+n̂).
    #[inline]
    pub fn upper(&self) -> Plane {
        self.upper
    }

    /// The face `n·p = lo`, as a plane facing out of the slab (−n̂).
    #[inline]
    pub fn lower(&self) -> Plane {
        self.lower
    }

    /// The slab's span along the whole line: the intersection of its two
    /// half-spaces' spans (each a ray's crossing of a face, or the whole
    /// line, or nothing, for a ray parallel to the faces).
    #[inline]
    fn span(&self, ray: &Ray) -> Option<Span> {
        let mut a = Spans::<1>::new();
        let mut b = Spans::<1>::new();
        // A half-space has at most one span: a list of one cannot be full.
        self.upper.spans(ray, Interval::ALL, &mut a).ok()?;
        self.lower.spans(ray, Interval::ALL, &mut b).ok()?;
        let (a, b) = (a.first()?, b.first()?);
        let enter = if a.enter.t >= b.enter.t {
            a.enter
        } else {
            b.enter
        };
        let exit = if a.exit.t <= b.exit.t { a.exit } else { b.exit };
        (enter.t <= exit.t).then_some(Span { enter, exit })
    }

    /// The notes' form, `naive` in the report: plain f32 on the normalised
    /// planes, the far face one addition from the near one. The hit's
    /// normal and error bound are computed as the plane computes them.
    ///
    /// ```
    /// use rayhit::{Interval, Ray, Slab, glam::Vec3};
    /// let s = Slab::new(Vec3::Z, -1.0, 1.0).unwrap();
    /// let ray = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap();
    /// assert_eq!(s.closest_hit_naive(&ray, Interval::POSITIVE).map(|h| h.t), Some(4.0));
    /// ```
    pub fn closest_hit_naive(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let n = self.upper.normal();
        // n̂·p = −offset(upper) on the hi face, = offset(lower) on the lo face.
        let (hi, lo) = (-self.upper.offset(), self.lower.offset());
        let vd = n.dot(ray.direction());
        if vd == 0.0 {
            return None;
        }
        let vo = n.dot(ray.origin());
        let t0 = (lo - vo) / vd;
        let t1 = t0 + (hi - lo) / vd;
        // Moving along +n̂ the ray enters at lo; against it, at hi.
        let (enter, exit, enter_plane, exit_plane) = if vd > 0.0 {
            (t0, t1, self.lower, self.upper)
        } else {
            (t1, t0, self.upper, self.lower)
        };
        if range.contains(enter) {
            Some(Self::plane_hit(&enter_plane, ray, enter, true))
        } else if range.contains(exit) {
            Some(Self::plane_hit(&exit_plane, ray, exit, false))
        } else {
            None
        }
    }

    /// A hit at `t` on `plane`, with the plane's error bound for the point
    /// p = `ray.at(t)`: |n̂·p + d| plus the rounding of that evaluation
    /// (γ₄ of Σ|n̂ᵢpᵢ| + |d| and the underflow floor) and of the stored n̂
    /// and d (3u of the same), inflated by (1 + γ₃) (`Plane`'s `hit_at`).
    fn plane_hit(plane: &Plane, ray: &Ray, t: f32, entering: bool) -> Hit {
        let (n, d) = (plane.normal(), plane.offset());
        let p = ray.at(t);
        let g = n.dot(p) + d;
        let scale = math::sum_abs(n * p) + math::abs(d);
        let error = (math::abs(g) + scale * G7 + UNDERFLOW_ERROR) * INFLATE;
        Hit {
            t,
            normal: n,
            error,
            entering,
        }
    }
}

impl Surface for Slab {
    /// The robust closest hit: the slab's span's first end in `range`.
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let s = self.span(ray)?;
        if range.contains(s.enter.t) {
            Some(s.enter)
        } else if range.contains(s.exit.t) {
            Some(s.exit)
        } else {
            None
        }
    }

    /// A slab is unbounded (unless its normal is an axis, it extends to
    /// infinity in every direction but one).
    fn bounds(&self) -> Bounds {
        Bounds::EVERYTHING
    }
}

impl Solid for Slab {
    /// At most one span: between the two faces' crossings, or the whole
    /// line for a ray parallel to the faces whose origin lies between them
    /// (ends at ±∞ with no error).
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        out.clear();
        match self.span(ray) {
            Some(s) if range.overlaps(s.enter.t, s.exit.t) => out.push(s),
            _ => Ok(()),
        }
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Slab {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Slab {{ upper: {}, lower: {} }}", self.upper, self.lower)
    }
}
