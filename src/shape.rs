//! The traits every surface implements, and the bounds they report.

use crate::hit::{Full, Hit, SpanSink};
use crate::math::{self, gamma};
use crate::ray::{Interval, Ray};
use glam::Vec3;

/// A surface a ray can cross: the closest hit, any hit, and a bound.
///
/// Closed-form surfaces answer in constant worst-case time. A query on a
/// validated shape and ray never panics and never returns NaN; a returned hit
/// has `range.min < t < range.max`, a unit normal and a finite error bound.
pub trait Surface {
    /// The crossing with the smallest `t` inside `range`, or `None`.
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit>;

    /// Whether any crossing lies inside `range` (a shadow or occlusion test).
    /// It may skip the work of the normal and the error bound.
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.closest_hit(ray, range).is_some()
    }

    /// An axis-aligned box that contains the whole surface (rounded outward,
    /// so it is conservative). Unbounded surfaces return [`Bounds::EVERYTHING`].
    fn bounds(&self) -> Bounds;
}

/// A surface that encloses a region: it also answers where along the ray the
/// ray is inside, which is what CSG, bounding volumes and any-hit queries are
/// built on.
///
/// The trait is object-safe: a CSG program holds its leaves as
/// `&dyn Solid`, whatever their types, and calls
/// [`spans_dyn`](Self::spans_dyn) on them. A caller that knows the type
/// calls [`spans`](Self::spans), generic over the sink, so that the pushes
/// are direct calls the compiler can inline.
pub trait Solid: Surface {
    /// Clears `out` and writes the sorted, disjoint spans of the whole line
    /// that meet `range` (their ends are not clipped to it), in order.
    /// Returns [`Full`] if `out` cannot take them all (a [`Spans<N>`](crate::Spans)
    /// holds N).
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full>
    where
        Self: Sized;

    /// [`spans`](Self::spans) through a `&mut dyn SpanSink`, callable on a
    /// `&dyn Solid` (a CSG program's leaves); each implementation forwards
    /// to `spans`.
    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full>;
}

/// An axis-aligned box `min ≤ p ≤ max`; components may be infinite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The lower corner.
    pub min: Vec3,
    /// The upper corner.
    pub max: Vec3,
}

impl Bounds {
    /// All of space, the bound of an unbounded surface.
    pub const EVERYTHING: Bounds = Bounds {
        min: Vec3::NEG_INFINITY,
        max: Vec3::INFINITY,
    };

    /// Whether `p` lies in the box (boundary included).
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The smallest box holding both.
    pub fn union(&self, other: &Bounds) -> Bounds {
        let pick = |a: f32, b: f32, low: bool| if (a < b) == low { a } else { b };
        Bounds {
            min: Vec3::from(componentwise(self.min, other.min, |a, b| pick(a, b, true))),
            max: Vec3::from(componentwise(self.max, other.max, |a, b| pick(a, b, false))),
        }
    }

    /// The box both boxes hold; empty (min > max on some axis) if they are
    /// disjoint, which [`misses`](Self::misses) then reports for every ray
    /// that crosses the gap's axis obliquely (and a box that bounds nothing
    /// may be met anyway: the test stays conservative).
    pub fn intersection(&self, other: &Bounds) -> Bounds {
        let pick = |a: f32, b: f32, low: bool| if (a < b) == low { a } else { b };
        Bounds {
            min: Vec3::from(componentwise(self.min, other.min, |a, b| pick(a, b, false))),
            max: Vec3::from(componentwise(self.max, other.max, |a, b| pick(a, b, true))),
        }
    }

    /// Whether the ray certainly misses the box inside `range`: a slab test
    /// with each crossing widened by γ₄ of its magnitude (its three
    /// roundings and the widening's own), so that it never reports a miss
    /// for a ray that meets the box. A NaN crossing (an origin on a slab
    /// plane with a zero direction component, or the widening of an
    /// infinite crossing) constrains nothing; a subnormal direction
    /// component, whose reciprocal can overflow where the crossing is
    /// finite, skips the test. Cost: three divisions and a few
    /// comparisons.
    #[inline]
    pub fn misses(&self, ray: &Ray, range: Interval) -> bool {
        let (o, d) = (ray.origin().to_array(), ray.direction().to_array());
        let (lo, hi) = (self.min.to_array(), self.max.to_array());
        let (mut near, mut far) = (f32::NEG_INFINITY, f32::INFINITY);
        for i in 0..3 {
            if (d[i].to_bits() & 0x7fff_ffff).wrapping_sub(1) < 0x007f_ffff {
                return false;
            }
            let inv = 1.0 / d[i];
            let (a, b) = ((lo[i] - o[i]) * inv, (hi[i] - o[i]) * inv);
            let (a, b) = if d[i].is_sign_negative() {
                (b, a)
            } else {
                (a, b)
            };
            let (a, b) = (a - math::abs(a) * gamma(4), b + math::abs(b) * gamma(4));
            if a > near {
                near = a;
            }
            if b < far {
                far = b;
            }
        }
        !(near <= far && range.overlaps(near, far))
    }
}

/// `f` on each pair of components.
fn componentwise(a: Vec3, b: Vec3, f: impl Fn(f32, f32) -> f32) -> [f32; 3] {
    [f(a.x, b.x), f(a.y, b.y), f(a.z, b.z)]
}

#[cfg(feature = "defmt")]
impl defmt::Format for Bounds {
    fn format(&self, f: defmt::Formatter<'_>) {
        let (a, b) = (self.min, self.max);
        defmt::write!(
            f,
            "Bounds {{ min: [{=f32}, {=f32}, {=f32}], max: [{=f32}, {=f32}, {=f32}] }}",
            a.x,
            a.y,
            a.z,
            b.x,
            b.y,
            b.z
        )
    }
}
