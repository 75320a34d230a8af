//! The planar polygon, convex or concave, borrowed from a vertex slice or
//! owned in a fixed-capacity array (issue 4; notes, slides 10–12).
//!
//! Two intersectors, both public so that the report can set them side by
//! side:
//!
//! - the default (`robust`, behind [`Surface::closest_hit`]): the inside test
//!   is made in the ray's own frame, as the watertight triangle's is
//!   ([`crate::shapes::triangle`], steps 1–4, whose code it shares), so that
//!   polygons and triangles sharing an edge or a vertex decide it
//!   consistently; t comes from the stored plane by compensated dot products;
//! - [`Polygon::closest_hit_dominant_axis`] (`dominant_axis`): the notes'
//!   method in plain f32, which is not watertight.
//!
//! # The plane (construction)
//!
//! An f32 polygon is planar only to within the rounding of its vertices, so
//! the plane is defined, here and in the reference, as the one with
//! **Newell's normal** N = ½·Σ vᵢ × vᵢ₊₁ (twice the vector area; robust for
//! concave polygons, and exact for planar ones) through the **centroid of the
//! vertices** c = Σ vᵢ / n. The constructor:
//!
//! 1. checks the vertices: at least 3 (at most [`MAX_VERTICES`], or the
//!    owned form's capacity), each finite and within [`MAX_COORD`], no two
//!    consecutive ones equal (the last and the first included), an extent
//!    (the largest side of the bounding box) of at least [`MIN_EXTENT`];
//! 2. forms pᵢ = vᵢ − v₀ exactly, as pairs of f32 (TwoSum), scaled by a power
//!    of two (exact) to bring the extent into [1, 4);
//! 3. sums Newell's cross terms with every product split exactly (TwoProduct)
//!    and every sum compensated, so N is known as a pair hi + lo to about
//!    4u·γ₃ₙ₊₂ of the magnitude of its terms, with a stated bound;
//!    |N| below [`MIN_AREA_RATIO`] of that magnitude is
//!    [`PolygonError::Degenerate`] (zero area, or all vertices collinear);
//! 4. computes the offset h = N·(c − v₀) and every vertex's distance from
//!    the plane by compensated dot products; a vertex farther than the
//!    planarity tolerance ([`Polygon::planarity_tolerance`]) is
//!    [`PolygonError::NotPlanar`]. The largest distance, rounded up, is kept
//!    as the polygon's *flatness* and added to every hit's error bound.
//!
//! The cost is linear in n; nothing is allocated, and the borrowed form
//! stores 96 bytes of plane and bounds besides the slice (120 bytes in all
//! on a 64-bit host).
//!
//! # The robust test, step by step
//!
//! For a ray o + t·d (|d| = 1) and vertices v₀ … vₙ₋₁:
//!
//! 1. **Ray frame** (the triangle's steps 1–2, `ShearedRay`): permute the
//!    axes so that d's largest component is z, translate every vertex to the
//!    origin and shear it so that the ray is the +z axis. Each vertex's
//!    sheared (x, y) depends only on the vertex and the ray, so every polygon
//!    or triangle that shares it computes the same bits.
//! 2. **Winding number** of the ray, the point (0, 0) of the sheared plane,
//!    taken as the perturbed point s = (−ε, ε²) (the triangle's step 4), around
//!    the sheared polygon (Sunday's crossing form). The edge p → q straddles
//!    the horizontal line through s iff (p_y > 0) ≠ (q_y > 0): for an f32
//!    y, y > ε² iff y > 0, so this is exactly the half-open rule for
//!    vertices, and it is s's rule. For a straddling edge, the side of s is
//!    the sign of the orientation (s, p, q), which `sign_of_edge` gives
//!    exactly (the f32 edge function p_x·q_y − p_y·q_x when it is not zero,
//!    the exact sign from two error-free products when it is, and the
//!    perturbation's when that is zero too); a straddling edge has
//!    p_y ≠ q_y, so that sign is never 0. An upward edge (q_y > 0 ≥ p_y)
//!    with s on its left (+) adds 1, a downward edge with s on its right (−)
//!    subtracts 1. Only straddling edges need their edge function: two
//!    products each.
//! 3. **Inside** iff the winding number w ≠ 0 (the non-zero rule: for a
//!    simple polygon, convex or concave, that is the interior; a
//!    self-intersecting one is filled by the non-zero rule). **Entering**
//!    iff w < 0: the projected outline runs clockwise around the ray, which
//!    is the triangle's σ < 0 (all edge functions negative), the ray going
//!    against the winding's normal. It is taken from the winding and not from
//!    the normal so that a polygon and its neighbours, seen nearly edge-on,
//!    still count front and back crossings consistently (the sign of n·d
//!    agrees with it except within the rounding of the sheared vertices).
//!    One-sided polygons report only entering crossings.
//! 4. **Distance** from the plane: t = (N·(v₀ − o) + h) / (N·d), with
//!    v₀ − o exact as a pair (TwoSum), N as its pair hi + lo and both dot
//!    products compensated ([`math::compensated_dot`]): each is rounded about
//!    once, so t is within a few u of the exact crossing of the f32 ray with
//!    the plane, even from far away (D/r = 10⁶) and near the world origin.
//!    N·d = 0 (parallel) or a t beyond [`MAX_DISTANCE`] is a miss.
//! 5. **Error of t**: δt bounds |t − t*| from the rounding of both dot
//!    products (u·|value| + 2γₖ²·Σ|terms|), the dropped N_lo·(v₀ − o)_lo,
//!    the bound on N and on h, and the quotient. If the query excludes
//!    negative t (`range.min ≥ 0`), a crossing with t ≤ δt is not reported:
//!    its sign is not known, and this is what keeps a secondary ray started
//!    at [`Hit::offset_origin`] from finding its polygon again.
//! 6. **Hit**: the unit normal N/|N| (the winding's, counter-clockwise seen
//!    from its tip), and a bound on the distance of `ray.at(t)` from the
//!    plane, plus the flatness.
//!
//! # Why it is watertight
//!
//! Steps 1–3 decide "inside" only from the f32 sheared vertices, which are
//! the same bits for every polygon and triangle sharing them, and from exact
//! signs, all taken at the one perturbed point s. The winding number of a
//! point is then the exact winding number of the f32 sheared outline around
//! s, and s lies on no edge or vertex (an infinitesimal perturbation along a
//! direction no edge has; an edge seen end-on, p = q, does not straddle and
//! adds nothing). Two faces sharing the edge p q traverse it in opposite
//! directions: the straddle test is symmetric and the edge function of
//! q → p is exactly −(that of p → q), so the edge adds +1 to exactly one of
//! their windings' differences across it and −1 to the other. For a closed,
//! consistently wound mesh of polygons and triangles, the windings of s
//! around its faces, summed, are the degree of the projected surface at s,
//! which is 0 for a closed surface: the signed count of crossings, front
//! minus back, is exact for every ray, and no ray leaks through an edge or
//! a vertex or is counted twice there, as long as the rounding of the
//! sheared vertices (about u·|vᵢ − o|) does not fold the projected mesh over
//! itself. The tests (`tests/polygon.rs`) aim rays exactly at f32 points on
//! shared edges and vertices of fans and grids of polygons, and of polygons
//! next to triangles. The `dominant_axis` variant has no such guarantee:
//! neighbours with different dominant axes project their shared edge
//! differently, and its crossings test rounds each intersection.
//!
//! No step assumes a fused multiply-add or double precision; every result is
//! the same bit pattern on every target. Memory: constant (no allocation, a
//! few f32 per query). Time: linear in n, about 8 flops per vertex (the
//! shear and the straddle test; two products more per straddling edge), and
//! for a ray inside the outline about 400 more (two compensated dot products
//! of 10 and 6 terms, δt, the error bound). Measured on x86-64 over the
//! report's rays (8.9 vertices on average, a third inside): 670 instructions
//! per ray, against 345 for `dominant_axis`.

use crate::hit::Hit;
use crate::math::{self, Backend, DefaultBackend, UNIT_ROUNDOFF};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Surface};
use crate::shapes::shear::{edge, sign_of_edge, ShearedRay};
use glam::Vec3;

/// The most vertices a [`Polygon`] accepts, 2¹⁶: it keeps the error bounds
/// of the sums over the vertices (γ₃ₙ₊₂) well below 1.
pub const MAX_VERTICES: usize = 1 << 16;

/// The smallest extent (largest side of the bounding box) a polygon
/// accepts, 2⁻⁴⁰ ≈ 9.1·10⁻¹³ (the triangle's `MIN_EDGE`): below it, edge
/// functions seen from a nearby origin fall into f32's subnormal range.
pub const MIN_EXTENT: f32 = 1.0 / MAX_COORD;

/// The smallest |N| a polygon accepts, relative to the magnitude of the cross
/// terms Newell's sum adds up (Σ over the edges of |p_i,a·p_j,b| + |p_i,b·p_j,a|
/// in the largest component): 2⁻¹⁸ ≈ 3.8·10⁻⁶ (the triangle's `MIN_SINE`).
/// The sum's own error is below 2⁻⁴³ of that magnitude for n ≤
/// [`MAX_VERTICES`], so the normal's direction is known to better than 2⁻²⁴
/// for every polygon accepted; a regular n-gon has the ratio of about 1/n.
pub const MIN_AREA_RATIO: f32 = 1.0 / 262_144.0;

/// The relative part of the planarity tolerance, 2⁻¹⁶ ≈ 1.5·10⁻⁵ of the
/// polygon's extent (see [`Polygon::planarity_tolerance`]).
pub const PLANARITY_TOLERANCE: f32 = 1.0 / 65_536.0;

/// The farthest crossing the polygon reports, 2¹⁰⁰ ≈ 1.3·10³⁰ (the plane's
/// `MAX_PLANE_DISTANCE`): beyond it the ray is parallel to within f32
/// precision, and the hit point would not be finite.
pub const MAX_DISTANCE: f32 = 1.267_650_6e30;

/// The allowance per rounding that may underflow in a dot product of tiny
/// values: 2⁻¹²⁶, the smallest normal f32, far above the 2⁻¹⁵⁰ such a
/// rounding can lose and still negligible. (Not a subnormal constant: on
/// x86 every operation on a subnormal operand takes a microcode assist,
/// which made each hit several times slower.)
const UNDERFLOW: f32 = f32::MIN_POSITIVE;

/// A planar polygon borrowed from a slice of vertices (which can live in
/// flash), optionally one-sided.
///
/// The vertices are in order around the outline; the front face is the side
/// from which they run counter-clockwise (the normal [`Polygon::normal`],
/// Newell's, points to it), as for [`Triangle`](crate::shapes::triangle). A
/// ray crossing against the normal is `entering`. Convex and concave
/// (simple) polygons are handled alike; a self-intersecting outline is
/// filled by the non-zero winding rule.
///
/// Queries take constant memory and time linear in the vertex count; the
/// default one is watertight against its neighbours (module docs).
///
/// ```
/// use rayhit::{Interval, Polygon, Ray, Surface, glam::Vec3};
/// // An L-shaped (concave) hexagon in the plane z = 2, facing +z.
/// let outline = [
///     Vec3::new(0.0, 0.0, 2.0),
///     Vec3::new(4.0, 0.0, 2.0),
///     Vec3::new(4.0, 1.0, 2.0),
///     Vec3::new(1.0, 1.0, 2.0),
///     Vec3::new(1.0, 4.0, 2.0),
///     Vec3::new(0.0, 4.0, 2.0),
/// ];
/// let l = Polygon::new(&outline).unwrap();
/// assert_eq!(l.normal(), Vec3::Z);
/// // Down onto the foot of the L: a front face at t = 3.
/// let down = Ray::new(Vec3::new(3.0, 0.5, 5.0), -Vec3::Z).unwrap();
/// let hit = l.closest_hit(&down, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (3.0, Vec3::Z, true));
/// // Into the notch: a miss, although the point is inside the bounding box.
/// let notch = Ray::new(Vec3::new(3.0, 3.0, 5.0), -Vec3::Z).unwrap();
/// assert!(l.closest_hit(&notch, Interval::POSITIVE).is_none());
/// // From below, a one-sided polygon is not there.
/// let up = Ray::new(Vec3::new(3.0, 0.5, 0.0), Vec3::Z).unwrap();
/// assert!(!l.closest_hit(&up, Interval::POSITIVE).unwrap().entering);
/// assert!(l.one_sided().closest_hit(&up, Interval::POSITIVE).is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Polygon<'a> {
    vertices: &'a [Vec3],
    plane: PolygonPlane,
    one_sided: bool,
}

/// A planar polygon that owns up to `N` vertices (in a `heapless::Vec`: 12·N
/// bytes plus a length), with the same plane and queries as [`Polygon`],
/// bit for bit.
///
/// ```
/// use rayhit::{Interval, OwnedPolygon, PolygonError, Ray, Surface, glam::Vec3};
/// // A unit square in the plane x = 1, facing +x.
/// let square = [
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(1.0, 1.0, 1.0),
///     Vec3::new(1.0, 0.0, 1.0),
/// ];
/// let owned = OwnedPolygon::<8>::new(&square).unwrap();
/// let ray = Ray::new(Vec3::new(3.0, 0.5, 0.5), -Vec3::X).unwrap();
/// let hit = owned.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (2.0, Vec3::X, true));
/// assert_eq!(owned.as_polygon().closest_hit(&ray, Interval::POSITIVE), Some(hit));
/// // Capacity is checked, not truncated.
/// assert_eq!(OwnedPolygon::<3>::new(&square), Err(PolygonError::TooManyVertices));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct OwnedPolygon<const N: usize> {
    vertices: heapless::Vec<Vec3, N>,
    plane: PolygonPlane,
    one_sided: bool,
}

/// The plane of a polygon and the bounds of its errors (96 bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
struct PolygonPlane {
    /// Newell's vector N (twice the vector area, scaled by a power of two so
    /// that its largest component lies in [1, 4)), as hi + lo.
    n_hi: Vec3,
    n_lo: Vec3,
    /// Bound on |N_hi + N_lo − N*| per component, N* the exact (scaled)
    /// Newell vector of the f32 vertices.
    n_error: f32,
    /// h = N·(c − v₀), c the centroid of the vertices: the plane is
    /// N·(x − v₀) = h. Its error bound, absolute.
    offset: f32,
    offset_error: f32,
    /// N/|N|, and a bound on its distance from the exact unit normal.
    normal: Vec3,
    tilt: f32,
    /// The plane's offset along the unit normal, h/|N|, and its error bound:
    /// the signed distance of v₀ below the plane.
    rho: f32,
    rho_error: f32,
    /// The notes' plane constant, −(n̂·v₀ + ρ), for `dominant_axis`.
    d: f32,
    /// Bound on the largest distance of a vertex from the plane.
    flatness: f32,
    /// The box of the vertices (exact).
    bounds: Bounds,
    /// The axis of the normal's largest component (`dominant_axis`).
    axis: u8,
}

/// Why a [`Polygon`] or [`OwnedPolygon`] was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PolygonError {
    /// Fewer than 3 vertices.
    TooFewVertices,
    /// More vertices than the capacity: `N` for an [`OwnedPolygon`],
    /// [`MAX_VERTICES`] for a [`Polygon`].
    TooManyVertices,
    /// A component of the vertex with this index is NaN or infinite.
    VertexNotFinite(usize),
    /// A component of the vertex with this index exceeds [`MAX_COORD`] in
    /// magnitude.
    VertexTooFar(usize),
    /// The vertex with this index equals the next one (for the last, the
    /// first): an edge of zero length.
    RepeatedVertex(usize),
    /// The extent (largest side of the bounding box) is below
    /// [`MIN_EXTENT`].
    TooSmall,
    /// The polygon has zero area, or its vertices are collinear: |N| is below
    /// [`MIN_AREA_RATIO`] of the magnitude of Newell's terms.
    Degenerate,
    /// The vertex with this index, the farthest from the polygon's plane,
    /// lies farther from it than the planarity tolerance
    /// ([`Polygon::planarity_tolerance`]).
    NotPlanar(usize),
}

impl core::fmt::Display for PolygonError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PolygonError::TooFewVertices => f.write_str("polygon has fewer than 3 vertices"),
            PolygonError::TooManyVertices => {
                f.write_str("polygon has more vertices than its capacity")
            }
            PolygonError::VertexNotFinite(i) => write!(f, "polygon vertex {i} is not finite"),
            PolygonError::VertexTooFar(i) => write!(f, "polygon vertex {i} exceeds MAX_COORD"),
            PolygonError::RepeatedVertex(i) => {
                write!(f, "polygon vertex {i} equals the next vertex")
            }
            PolygonError::TooSmall => f.write_str("polygon extent is below MIN_EXTENT"),
            PolygonError::Degenerate => f.write_str("polygon has zero area or collinear vertices"),
            PolygonError::NotPlanar(i) => {
                write!(
                    f,
                    "polygon vertex {i} is off the plane beyond the tolerance"
                )
            }
        }
    }
}

impl core::error::Error for PolygonError {}

impl<'a> Polygon<'a> {
    /// The polygon with these vertices in order, two-sided, its front face
    /// the side they run counter-clockwise from. Validates and stores the
    /// plane (module docs, "The plane"); time linear in the vertex count.
    ///
    /// Errors: fewer than 3 or more than [`MAX_VERTICES`] vertices; the
    /// first vertex that is not finite, then the first beyond [`MAX_COORD`];
    /// the first vertex equal to its successor; an extent below
    /// [`MIN_EXTENT`]; zero area or collinear vertices; a vertex off the
    /// plane beyond the planarity tolerance (the one farthest from it).
    pub fn new(vertices: &'a [Vec3]) -> Result<Polygon<'a>, PolygonError> {
        if vertices.len() > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices);
        }
        let plane = PolygonPlane::new(vertices)?;
        Ok(Polygon {
            vertices,
            plane,
            one_sided: false,
        })
    }

    /// This polygon with back faces culled: only `entering` crossings (the
    /// ray against the normal) count.
    pub fn one_sided(self) -> Self {
        Polygon {
            one_sided: true,
            ..self
        }
    }

    /// Whether back faces are culled.
    #[inline]
    pub fn is_one_sided(&self) -> bool {
        self.one_sided
    }

    /// The unit normal, Newell's N/|N|: the front face's side, from which the
    /// vertices run counter-clockwise. Unit to within
    /// [`normal_tolerance`](crate::normal_tolerance), and within
    /// [`Polygon::normal_error`] of the exact one.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.plane.normal
    }

    /// A bound on |n̂ − n*|, the distance of [`Polygon::normal`] from the
    /// exact unit Newell normal of the f32 vertices: a few u.
    #[inline]
    pub fn normal_error(&self) -> f32 {
        self.plane.tilt
    }

    /// A bound on the largest distance of a vertex from the polygon's plane
    /// (Newell's normal through the centroid of the vertices): about u·|v|
    /// for a polygon whose vertices were rounded to f32, never above
    /// [`Polygon::planarity_tolerance`]. Every hit's error bound includes it.
    #[inline]
    pub fn flatness(&self) -> f32 {
        self.plane.flatness
    }

    /// The planarity tolerance the constructor applied: a vertex may lie at
    /// most [`PLANARITY_TOLERANCE`]·extent + 8u·m from the plane, where the
    /// extent is the largest side of the bounding box and m the largest
    /// coordinate magnitude. The first term admits polygons made non-planar
    /// by their own construction (to 1.5·10⁻⁵ of their size), the second the
    /// rounding of the vertices to f32 (at most (√3/2)·u·m off any plane, so
    /// 8u leaves room for vertices computed by a few f32 operations, e.g. a
    /// rotation), which for a small polygon far from the world origin exceeds
    /// any relative tolerance.
    pub fn planarity_tolerance(&self) -> f32 {
        tolerance(&self.plane.bounds)
    }

    /// The vertices, as given.
    #[inline]
    pub fn vertices(&self) -> &'a [Vec3] {
        self.vertices
    }

    /// The number of vertices (at least 3).
    #[inline]
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Always false: a polygon has at least 3 vertices.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The notes' test, `dominant_axis` in the report: the ray meets the
    /// plane n̂·x + d = 0 at t = −(n̂·o + d)/(n̂·d) in plain f32; the hit point
    /// and the vertices are projected along the axis of n̂'s largest
    /// component, and a ray from the projected point along +u counts the
    /// edges it crosses, each vertex taken as lying above the ray (the
    /// half-open rule of slide 12); an odd count is inside. `entering` is
    /// n̂·d < 0. Not watertight: neighbours with different dominant axes
    /// project their shared edge differently, and each crossing's abscissa
    /// is rounded, so a ray through a shared edge can miss both or hit both.
    /// The hit's normal and error bound are computed as in the robust form.
    pub fn closest_hit_dominant_axis(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let pl = &self.plane;
        let (o, d) = (ray.origin(), ray.direction());
        let vd = pl.normal.dot(d);
        if vd == 0.0 || (self.one_sided && vd > 0.0) {
            return None;
        }
        let t = -(pl.normal.dot(o) + pl.d) / vd;
        if !range.contains(t) || !within(math::abs(t), MAX_DISTANCE) {
            return None;
        }
        let p = ray.at(t);
        // Project: drop the dominant axis.
        let (i, j) = match pl.axis {
            0 => (1, 2),
            1 => (2, 0),
            _ => (0, 1),
        };
        let uv = |v: Vec3| {
            let a = (v - p).to_array();
            (a[i % 3], a[j % 3])
        };
        let mut inside = false;
        let mut prev = uv(*self.vertices.last()?);
        for v in self.vertices {
            let q = uv(*v);
            // Half-open: a vertex on the line counts as above it.
            if (prev.1 >= 0.0) != (q.1 >= 0.0) {
                let u = prev.0 - prev.1 * (q.0 - prev.0) / (q.1 - prev.1);
                if u > 0.0 {
                    inside = !inside;
                }
            }
            prev = q;
        }
        if !inside {
            return None;
        }
        Some(self.hit_at(ray, t, vd < 0.0))
    }

    /// Steps 1–5 of the robust test: t and `entering`, or `None`.
    #[inline]
    fn cross(&self, ray: &Ray, range: Interval) -> Option<(f32, bool)> {
        let sheared = ShearedRay::new(ray);
        let w = winding(&sheared, self.vertices)?;
        if w == 0 {
            return None;
        }
        let entering = w < 0;
        if self.one_sided && !entering {
            return None;
        }
        let v0 = *self.vertices.first()?;
        self.plane.distance(ray, v0, range).map(|t| (t, entering))
    }

    /// Step 6: the hit at `t`.
    #[inline]
    fn hit_at(&self, ray: &Ray, t: f32, entering: bool) -> Hit {
        let v0 = self.vertices.first().copied().unwrap_or(Vec3::ZERO);
        self.plane.hit_at::<DefaultBackend>(ray, v0, t, entering)
    }
}

impl Surface for Polygon<'_> {
    /// The robust, watertight closest hit (module docs, steps 1–6): the one
    /// crossing in `range`, or `None`. Accuracy against the f64 reference on
    /// well-conditioned rays at D/r = 1 … 10⁶: p99 ≤ 4 ULP in t (measured in
    /// `tests/polygon.rs`). Time linear in the vertex count.
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (t, entering) = self.cross(ray, range)?;
        Some(self.hit_at(ray, t, entering))
    }

    /// The robust test without the normal and the error bound: the same
    /// answer as `closest_hit`.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.cross(ray, range).is_some()
    }

    /// The box of the vertices (exact: its corners are vertex coordinates).
    fn bounds(&self) -> Bounds {
        self.plane.bounds
    }
}

impl<const N: usize> OwnedPolygon<N> {
    /// A copy of `vertices` (at most `N`), validated as [`Polygon::new`]
    /// does, with the same errors; more than `N` (or [`MAX_VERTICES`])
    /// vertices is [`PolygonError::TooManyVertices`].
    pub fn new(vertices: &[Vec3]) -> Result<Self, PolygonError> {
        if vertices.len() > MAX_VERTICES {
            return Err(PolygonError::TooManyVertices);
        }
        let owned =
            heapless::Vec::from_slice(vertices).map_err(|_| PolygonError::TooManyVertices)?;
        let plane = PolygonPlane::new(&owned)?;
        Ok(OwnedPolygon {
            vertices: owned,
            plane,
            one_sided: false,
        })
    }

    /// The borrowed view, with the same plane and culling: its queries give
    /// the same bits.
    #[inline]
    pub fn as_polygon(&self) -> Polygon<'_> {
        Polygon {
            vertices: &self.vertices,
            plane: self.plane,
            one_sided: self.one_sided,
        }
    }

    /// This polygon with back faces culled.
    pub fn one_sided(self) -> Self {
        OwnedPolygon {
            one_sided: true,
            ..self
        }
    }

    /// The unit normal ([`Polygon::normal`]).
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.plane.normal
    }

    /// The vertices.
    #[inline]
    pub fn vertices(&self) -> &[Vec3] {
        &self.vertices
    }

    /// The capacity, `N`.
    pub const fn capacity(&self) -> usize {
        N
    }

    /// The notes' test ([`Polygon::closest_hit_dominant_axis`]).
    pub fn closest_hit_dominant_axis(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.as_polygon().closest_hit_dominant_axis(ray, range)
    }
}

impl<const N: usize> Surface for OwnedPolygon<N> {
    /// [`Polygon`]'s robust closest hit.
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.as_polygon().closest_hit(ray, range)
    }

    /// [`Polygon`]'s robust any-hit test.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.as_polygon().any_hit(ray, range)
    }

    /// The box of the vertices (exact).
    fn bounds(&self) -> Bounds {
        self.plane.bounds
    }
}

/// Steps 2–3: the winding number of the perturbed ray around the sheared
/// outline (`None` only for an empty slice, which validation excludes).
#[inline]
fn winding(sheared: &ShearedRay, vertices: &[Vec3]) -> Option<i32> {
    let mut p = sheared.shear(*vertices.last()?);
    let mut w = 0i32;
    for v in vertices {
        let q = sheared.shear(*v);
        let (up_p, up_q) = (p.y > 0.0, q.y > 0.0);
        if up_p != up_q {
            let s = sign_of_edge(edge(p, q), p, q);
            if up_q {
                // Upward: +1 with the point on its left.
                w += i32::from(s > 0);
            } else {
                // Downward: −1 with the point on its right.
                w -= i32::from(s < 0);
            }
        }
        p = q;
    }
    Some(w)
}

/// The componentwise smaller of two vectors, by comparisons (not `f32::min`).
#[inline]
fn lower(a: Vec3, b: Vec3) -> Vec3 {
    let m = |x: f32, y: f32| if y < x { y } else { x };
    Vec3::new(m(a.x, b.x), m(a.y, b.y), m(a.z, b.z))
}

/// The componentwise larger of two vectors, by comparisons.
#[inline]
fn upper(a: Vec3, b: Vec3) -> Vec3 {
    let m = |x: f32, y: f32| if y > x { y } else { x };
    Vec3::new(m(a.x, b.x), m(a.y, b.y), m(a.z, b.z))
}

/// x ≤ bound, false when either is NaN (so a NaN is refused where this
/// guards).
#[inline]
fn within(x: f32, bound: f32) -> bool {
    x <= bound
}

#[inline]
fn upper_scalar(x: f32, y: f32) -> f32 {
    if y > x {
        y
    } else {
        x
    }
}

/// The extent of a box: its largest side.
fn extent(b: &Bounds) -> f32 {
    math::max_abs(b.max - b.min)
}

/// The planarity tolerance of a polygon with this box
/// ([`Polygon::planarity_tolerance`]).
fn tolerance(b: &Bounds) -> f32 {
    let m = upper_scalar(math::max_abs(b.min), math::max_abs(b.max));
    PLANARITY_TOLERANCE * extent(b) + 8.0 * UNIT_ROUNDOFF * m
}

/// A compensated sum of exact products: Σ ± aᵢ·bᵢ for a, b given as pairs
/// hi + lo, the hi·hi products split exactly, the rest (relatively u and u²)
/// added on the side. `magnitude` is Σ|fl(a_hi·b_hi)|.
#[derive(Clone, Copy, Default)]
struct Sum {
    sum: f32,
    tail: f32,
    magnitude: f32,
}

impl Sum {
    #[inline]
    fn add(&mut self, (ah, al): (f32, f32), (bh, bl): (f32, f32), negate: bool) {
        let (p, e) = math::two_product(ah, bh);
        let small = (ah * bl + al * bh) + al * bl;
        let (p, e, small) = if negate {
            (-p, -e, -small)
        } else {
            (p, e, small)
        };
        let (s, f) = math::two_sum(self.sum, p);
        self.sum = s;
        self.tail += f + (e + small);
        self.magnitude += math::abs(p);
    }

    /// hi + lo = sum + tail, exactly.
    #[inline]
    fn pair(&self) -> (f32, f32) {
        math::two_sum(self.sum, self.tail)
    }
}

impl PolygonPlane {
    /// Validation and the plane (module docs, "The plane", 1–4).
    fn new(v: &[Vec3]) -> Result<PolygonPlane, PolygonError> {
        let n = v.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices);
        }
        // 1. Each vertex: finiteness first, for all, then range.
        if let Some(i) = v.iter().position(|p| !p.is_finite()) {
            return Err(PolygonError::VertexNotFinite(i));
        }
        if let Some(i) = v.iter().position(|p| math::max_abs(*p) > MAX_COORD) {
            return Err(PolygonError::VertexTooFar(i));
        }
        for (i, p) in v.iter().enumerate() {
            if v.get((i + 1) % n) == Some(p) {
                return Err(PolygonError::RepeatedVertex(i));
            }
        }
        let first = *v.first().ok_or(PolygonError::TooFewVertices)?;
        let mut bounds = Bounds {
            min: first,
            max: first,
        };
        for p in v {
            bounds.min = lower(bounds.min, *p);
            bounds.max = upper(bounds.max, *p);
        }
        let ext = extent(&bounds);
        if ext < MIN_EXTENT {
            return Err(PolygonError::TooSmall);
        }

        // 2. pᵢ = (vᵢ − v₀)·s exactly, as pairs per component.
        let s = math::rescale_factor(ext);
        let rel = |p: Vec3| {
            let c = |a: f32, b: f32| {
                let (h, l) = math::two_sum(a, -b);
                (h * s, l * s)
            };
            [c(p.x, first.x), c(p.y, first.y), c(p.z, first.z)]
        };

        // 3. Newell: N_x = Σ y_i z_j − z_i y_j, and cyclically, over the
        //    edges i → j (edges at v₀ have p₀ = 0 and add nothing).
        let mut acc = [Sum::default(); 3];
        let mut prev = rel(*v.last().ok_or(PolygonError::TooFewVertices)?);
        for p in v {
            let q = rel(*p);
            for (k, a) in acc.iter_mut().enumerate() {
                let (b, c) = ((k + 1) % 3, (k + 2) % 3);
                a.add(prev[b], q[c], false);
                a.add(prev[c], q[b], true);
            }
            prev = q;
        }
        let pairs = acc.map(|a| a.pair());
        let magnitude = upper_scalar(
            upper_scalar(acc[0].magnitude, acc[1].magnitude),
            acc[2].magnitude,
        );
        // The tail collects 3 values per product (at most 4u·|p| together)
        // and is rounded 2n times: γ₂ₙ of 4u·magnitude; the small products'
        // own roundings add 2u²; underflow of the split products' errors (a
        // tiny component) adds about 2⁻¹⁴⁹ each, 4n of them.
        let u = UNIT_ROUNDOFF;
        let gn = math::gamma(2 * n as u32 + 2);
        let underflow = (4 * n) as f32 * 1.5e-45;
        let n_error = ((4.0 * u * gn + 2.0 * u * u) * magnitude + underflow) * (1.0 + gn);
        let n_hi = Vec3::new(pairs[0].0, pairs[1].0, pairs[2].0);
        let n_lo = Vec3::new(pairs[0].1, pairs[1].1, pairs[2].1);
        let largest = math::max_abs(n_hi);
        if !within(MIN_AREA_RATIO * magnitude, largest) || within(largest, 4.0 * n_error) {
            return Err(PolygonError::Degenerate);
        }
        // Bring N's largest component into [1, 4) (exact, but for a lo part
        // that becomes subnormal: 2⁻¹⁴⁹, far below n_error's floor).
        let r = math::rescale_factor(largest);
        let (n_hi, n_lo, n_error) = (n_hi * r, n_lo * r, n_error * r + 1.5e-45);
        let normal = math::unit_vector::<math::Libm>(n_hi).ok_or(PolygonError::Degenerate)?;
        let length = math::sqrt(n_hi.dot(n_hi)) * (1.0 - math::gamma(3));
        // |N_hi − N*| ≤ √3·n_error + |N_lo| ≤ √3·n_error + u·|N_hi|;
        // normalising moves the direction by at most twice that over |N|.
        let dn = 1.8 * n_error + u * length;
        let tilt = (2.0 * dn / (length - dn) + math::gamma(8)) * (1.0 + math::gamma(4));

        // 4. Each vertex's level N·pᵢ (in the scaled units), compensated;
        //    h = Σ levels / n; flatness = max |level − h| / |N|.
        let level = |q: [(f32, f32); 3]| {
            math::compensated_dot(
                [
                    n_hi.x, n_hi.y, n_hi.z, n_hi.x, n_hi.y, n_hi.z, n_lo.x, n_lo.y, n_lo.z,
                ],
                [
                    q[0].0, q[1].0, q[2].0, q[0].1, q[1].1, q[2].1, q[0].0, q[1].0, q[2].0,
                ],
            )
        };
        // Each level's error: u·|level| + 2γ₉²·Σ|terms| (Σ|terms| ≤ 2·4·|p|₁,
        // |N|_∞ < 4), the dropped N_lo·p_lo (u²·4·|p|₁), and N's own error
        // along p (n_error·|p|₁), for |p|₁ the rounded-up 1-norm of p_hi.
        let g9 = math::gamma(9);
        let level_error = |q: [(f32, f32); 3], l: f32| {
            let norm1 = (math::abs(q[0].0) + math::abs(q[1].0) + math::abs(q[2].0))
                * (1.0 + math::gamma(3));
            (u * math::abs(l) + (8.0 * g9 * g9 + 4.0 * u * u + n_error) * norm1)
                * (1.0 + math::gamma(2))
                + 16.0 * UNDERFLOW
        };
        let mut total = Sum::default();
        let mut worst_level_error = 0.0f32;
        for p in v {
            let q = rel(*p);
            let l = level(q);
            total.add((l, 0.0), (1.0, 0.0), false);
            worst_level_error = upper_scalar(worst_level_error, level_error(q, l));
        }
        let (sum_hi, sum_lo) = total.pair();
        let h_scaled = (sum_hi + sum_lo) / n as f32;
        // The mean of the levels' errors, the sum's (γ₂ₙ₊₂ of u·Σ|levels|,
        // bounded generously by γ₂ₙ₊₂·Σ|levels|/n) and the division's.
        let h_error_scaled =
            (u * math::abs(h_scaled) + gn * total.magnitude / n as f32 + worst_level_error)
                * (1.0 + math::gamma(3));
        let mut far = 0.0f32;
        let mut worst = 0usize;
        for (i, p) in v.iter().enumerate() {
            let q = rel(*p);
            let l = level(q);
            let dist = math::abs(l - h_scaled) * (1.0 + u) + level_error(q, l);
            if dist > far {
                far = dist;
                worst = i;
            }
        }
        // Back to world units: levels are N·(p·s), so divide by s·|N|.
        let inv = 1.0 / (s * length);
        let flatness = ((far + h_error_scaled) * inv) * (1.0 + math::gamma(6)) + UNDERFLOW;
        if !within(flatness, tolerance(&bounds)) {
            return Err(PolygonError::NotPlanar(worst));
        }
        // The plane in the query's units: N·(v₀ − o) + h with h = h_s / s.
        let offset = h_scaled / s;
        let offset_error = h_error_scaled / s + UNDERFLOW;
        let rho = h_scaled * inv;
        let rho_error = (h_error_scaled * inv + math::abs(rho) * (tilt + math::gamma(6)))
            * (1.0 + math::gamma(3))
            + UNDERFLOW;
        let d = -(normal.dot(first) + rho);
        let an = normal.abs();
        let axis = if an.x > an.y {
            if an.x > an.z {
                0
            } else {
                2
            }
        } else if an.y > an.z {
            1
        } else {
            2
        };
        Ok(PolygonPlane {
            n_hi,
            n_lo,
            n_error,
            offset,
            offset_error,
            normal,
            tilt,
            rho,
            rho_error,
            d,
            flatness,
            bounds,
            axis,
        })
    }

    /// Steps 4–5: t of the crossing with the plane, if in `range`, not
    /// parallel, not beyond [`MAX_DISTANCE`], and (for `range.min ≥ 0`) not
    /// within its own error bound of 0.
    #[inline]
    fn distance(&self, ray: &Ray, v0: Vec3, range: Interval) -> Option<f32> {
        let (o, d) = (ray.origin(), ray.direction());
        let (nh, nl) = (self.n_hi, self.n_lo);
        let (ax, bx) = math::two_sum(v0.x, -o.x);
        let (ay, by) = math::two_sum(v0.y, -o.y);
        let (az, bz) = math::two_sum(v0.z, -o.z);
        let num = math::compensated_dot(
            [nh.x, nh.y, nh.z, nh.x, nh.y, nh.z, nl.x, nl.y, nl.z, 1.0],
            [ax, ay, az, bx, by, bz, ax, ay, az, self.offset],
        );
        let den = math::compensated_dot(
            [nh.x, nh.y, nh.z, nl.x, nl.y, nl.z],
            [d.x, d.y, d.z, d.x, d.y, d.z],
        );
        if den == 0.0 {
            return None;
        }
        let t = num / den;
        if !range.contains(t) || !within(math::abs(t), MAX_DISTANCE) {
            return None;
        }
        if range.min >= 0.0 {
            // δnum: the rounding (u·|num| + 2γ₁₀²·Σ|terms|, Σ|terms| ≤ 2M),
            // the dropped N_lo·(v₀ − o)_lo (u²·M), N's error along v₀ − o,
            // h's error; δden likewise. M = Σ|N_hi||a_hi| + |h|, rounded up.
            let u = UNIT_ROUNDOFF;
            let g = math::gamma(10);
            let a_abs = math::abs(ax) + math::abs(ay) + math::abs(az);
            let m = (math::abs(nh.x * ax)
                + math::abs(nh.y * ay)
                + math::abs(nh.z * az)
                + math::abs(self.offset))
                * (1.0 + math::gamma(4));
            let dnum = u * math::abs(num)
                + (2.0 * g * g + u * u) * 2.0 * m
                + self.n_error * a_abs * (1.0 + math::gamma(3))
                + self.offset_error
                + 8.0 * UNDERFLOW;
            let md = (math::abs(nh.x * d.x) + math::abs(nh.y * d.y) + math::abs(nh.z * d.z))
                * (1.0 + math::gamma(4));
            let d_abs = (math::abs(d.x) + math::abs(d.y) + math::abs(d.z)) * (1.0 + math::gamma(2));
            let dden =
                u * math::abs(den) + 4.0 * g * g * md + self.n_error * d_abs + 4.0 * UNDERFLOW;
            let ad = math::abs(den);
            // |num/den − num*/den*| ≤ (δnum + |t|·δden)/(|den| − δden), and
            // the quotient's own rounding; no division: compared as
            // t·(|den| − δden) ≤ (δnum + |t|·δden)·(1 + γ₄) + u·|t|·|den|.
            let at = math::abs(t);
            let lhs = at * (ad - dden);
            let rhs = ((dnum + at * dden) + 2.0 * u * at * ad) * (1.0 + math::gamma(4));
            // Not greater: within δt, or a NaN bound.
            if lhs.partial_cmp(&rhs) != Some(core::cmp::Ordering::Greater) {
                return None;
            }
        }
        Some(t)
    }

    /// Step 6: the hit at `t`, with a bound on the distance of p =
    /// `ray.at(t)` from the plane. With w = fl(p − v₀) and g = fl(n̂·w − ρ):
    /// the exact distance is at most |g| + γ₄·(Σ|n̂ᵢwᵢ| + |ρ|) (the rounding
    /// of w, the products and the sums) + tilt·|w| (the stored normal's
    /// error) + δρ, inflated by (1 + γ₄) for its own roundings; the flatness
    /// is added, since the vertices themselves lie that far from the plane.
    #[inline]
    fn hit_at<B: Backend>(&self, ray: &Ray, v0: Vec3, t: f32, entering: bool) -> Hit {
        let p = ray.at(t);
        let w = p - v0;
        let n = self.normal;
        let g = n.dot(w) - self.rho;
        let error = (math::abs(g)
            + (math::sum_abs(n * w) + math::abs(self.rho)) * math::gamma(B::ROUNDINGS + 4)
            + self.tilt * math::sum_abs(w) * (1.0 + math::gamma(1))
            + self.rho_error
            + 16.0 * UNDERFLOW)
            * (1.0 + math::gamma(4))
            + self.flatness;
        Hit {
            t,
            normal: n,
            error,
            entering,
        }
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Polygon<'_> {
    fn format(&self, f: defmt::Formatter<'_>) {
        let n = self.plane.normal;
        defmt::write!(
            f,
            "Polygon {{ vertices: {=usize}, normal: [{=f32}, {=f32}, {=f32}], one_sided: {=bool} }}",
            self.vertices.len(),
            n.x,
            n.y,
            n.z,
            self.one_sided
        )
    }
}

#[cfg(feature = "defmt")]
impl<const N: usize> defmt::Format for OwnedPolygon<N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Owned{}", self.as_polygon())
    }
}
