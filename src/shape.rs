//! The traits every surface implements, and the bounds they report.

use crate::hit::{Full, Hit, SpanSink};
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
/// `&dyn Solid`, whatever their types.
pub trait Solid: Surface {
    /// Clears `out` and writes the sorted, disjoint spans of the whole line
    /// that meet `range` (their ends are not clipped to it), in order.
    /// Returns [`Full`] if `out` cannot take them all (a [`Spans<N>`](crate::Spans)
    /// holds N).
    fn spans(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full>;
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
