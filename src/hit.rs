//! What a query returns: hits, and for solids the spans of t inside them.

use crate::math::{self, Backend};
use crate::ray::{Interval, Ray};
use glam::Vec3;

/// A crossing of a ray with a surface.
///
/// - `t`: the distance along the ray (its direction is unit);
/// - `normal`: the unit geometric normal, facing out of the solid (or along
///   the surface's orientation), whichever side the ray came from; unit to
///   within [`normal_tolerance`] (6·2⁻²⁴ with the default backend);
/// - `entering`: whether the ray goes from outside to inside here;
/// - `error`: a conservative bound on the distance between the point
///   [`Ray::at`]`(t)`, as computed in f32, and the exact surface. Offsetting
///   that point by `error` along ±`normal` (see [`Hit::offset_origin`]) puts
///   it strictly on the chosen side, so a secondary ray does not hit the same
///   surface again at t ≈ 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Distance along the ray.
    pub t: f32,
    /// Unit outward normal.
    pub normal: Vec3,
    /// Bound on the distance from `ray.at(t)` to the surface.
    pub error: f32,
    /// Whether the ray enters the solid (or crosses against the surface's
    /// orientation) here.
    pub entering: bool,
}

impl Hit {
    /// The hit point, `ray.at(self.t)`, which `error` bounds.
    #[inline]
    pub fn point(&self, ray: &Ray) -> Vec3 {
        ray.at(self.t)
    }

    /// An origin for a secondary ray leaving this hit along `direction`: the
    /// hit point moved by `error` along the normal, to the side `direction`
    /// points into, then each coordinate rounded one more f32 step away from
    /// the surface so that the offset survives the rounding of the addition.
    ///
    /// A ray from this origin into the outer side of a convex solid does not
    /// hit it again; one into the inner side finds the far side, not this
    /// point.
    pub fn offset_origin(&self, ray: &Ray, direction: Vec3) -> Vec3 {
        let n = if direction.dot(self.normal) >= 0.0 {
            self.normal
        } else {
            -self.normal
        };
        let p = self.point(ray) + n * self.error;
        let away = |x: f32, n: f32| {
            if n > 0.0 {
                math::next_up(x)
            } else if n < 0.0 {
                math::next_down(x)
            } else {
                x
            }
        };
        Vec3::new(away(p.x, n.x), away(p.y, n.y), away(p.z, n.z))
    }
}

/// The bound on | |n| − 1 | for the normal of every [`Hit`] computed with
/// backend `B`: 6u for [`math::Libm`] (½γ₃ for the squared length, then the
/// square root, the reciprocal and one product), more for an approximate
/// backend.
pub const fn normal_tolerance<B: Backend>() -> f32 {
    (4 + 2 * B::ROUNDINGS) as f32 * math::UNIT_ROUNDOFF
}

/// An interval of t over which the ray is inside a solid: it enters at
/// `enter.t` and leaves at `exit.t`, with `enter.t ≤ exit.t`.
///
/// The ends are the solid's own crossings, not clipped to the query's
/// interval; an end that does not exist (a half-space seen edge-on, or from
/// the side it extends to) has `t` = ±∞, a zero error and the surface's
/// normal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Where the ray enters (`entering` is true).
    pub enter: Hit,
    /// Where the ray leaves (`entering` is false).
    pub exit: Hit,
}

impl Span {
    /// Whether `t` lies in [`enter.t`, `exit.t`].
    #[inline]
    pub fn contains(&self, t: f32) -> bool {
        t >= self.enter.t && t <= self.exit.t
    }
}

/// A span list is full: a solid had more spans along the ray than the list's
/// capacity. The list holds the first ones and the answer is incomplete, so
/// this is an error, never a silent truncation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Full;

impl core::fmt::Display for Full {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("span list is full")
    }
}

impl core::error::Error for Full {}

/// The sorted, disjoint spans of one solid along a ray, in a list of fixed
/// capacity `N` (no allocation; `N` spans of 48 bytes each plus a length).
///
/// ```
/// use rayhit::{Interval, Ray, Solid, Spans, Sphere, glam::Vec3};
/// let ball = Sphere::new(Vec3::ZERO, 1.0).unwrap();
/// let ray = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap();
/// let mut spans = Spans::<2>::new();
/// ball.spans(&ray, Interval::POSITIVE, &mut spans).unwrap();
/// assert_eq!(spans.len(), 1);
/// assert_eq!((spans[0].enter.t, spans[0].exit.t), (4.0, 6.0));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Spans<const N: usize> {
    list: heapless::Vec<Span, N>,
}

impl<const N: usize> Spans<N> {
    /// An empty list.
    pub const fn new() -> Self {
        Spans {
            list: heapless::Vec::new(),
        }
    }

    /// The capacity, `N`.
    pub const fn capacity(&self) -> usize {
        N
    }

    /// Empties the list.
    pub fn clear(&mut self) {
        self.list.clear();
    }

    /// Appends a span, or returns [`Full`] and leaves the list unchanged.
    /// Callers keep the list sorted: the solids push their spans in order.
    pub fn push(&mut self, span: Span) -> Result<(), Full> {
        self.list.push(span).map_err(|_| Full)
    }

    /// The first crossing of any span end inside `range`: the nearest entry or
    /// exit, which is the closest hit of the solid these spans describe.
    pub fn first_hit(&self, range: Interval) -> Option<Hit> {
        self.list
            .iter()
            .flat_map(|s| [s.enter, s.exit])
            .find(|h| range.contains(h.t))
    }

    /// Whether `t` lies inside one of the spans.
    pub fn contains(&self, t: f32) -> bool {
        self.list.iter().any(|s| s.contains(t))
    }
}

/// Where a [`Solid`](crate::Solid) writes its spans: a [`Spans`] list, or
/// an adapter that converts them on the way (an instance's, to world t).
/// A solid calls [`clear`](Self::clear) once, then
/// [`push`](Self::push) for each span in order of t.
pub trait SpanSink {
    /// Removes every span written so far.
    fn clear(&mut self);

    /// Appends a span after the others, or returns [`Full`] and changes
    /// nothing.
    fn push(&mut self, span: Span) -> Result<(), Full>;
}

impl<const N: usize> SpanSink for Spans<N> {
    fn clear(&mut self) {
        Spans::clear(self);
    }

    fn push(&mut self, span: Span) -> Result<(), Full> {
        Spans::push(self, span)
    }
}

impl<const N: usize> core::ops::Deref for Spans<N> {
    type Target = [Span];
    fn deref(&self) -> &[Span] {
        &self.list
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Hit {
    fn format(&self, f: defmt::Formatter<'_>) {
        let n = self.normal;
        defmt::write!(
            f,
            "Hit {{ t: {=f32}, normal: [{=f32}, {=f32}, {=f32}], error: {=f32}, entering: {=bool} }}",
            self.t,
            n.x,
            n.y,
            n.z,
            self.error,
            self.entering
        )
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Span {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Span {{ enter: {}, exit: {} }}", self.enter, self.exit)
    }
}

#[cfg(feature = "defmt")]
impl<const N: usize> defmt::Format for Spans<N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Spans {}", &self.list[..])
    }
}
