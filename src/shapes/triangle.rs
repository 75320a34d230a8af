//! The triangle, and meshes of triangles borrowed from vertex and index
//! slices (issue 4; notes, slides 10–12).
//!
//! Two intersectors, both public so that the report can set them side by side:
//!
//! - [`Triangle::closest_hit_barycentric`] (`robust`, the default, behind
//!   [`Surface::closest_hit`]): watertight edge functions in the manner of
//!   Woop, Benthin and Wald, "Watertight ray/triangle intersection" (JCGT 2,
//!   2013), with pbrt-v4's conservative bound on t, and a tie-break for
//!   exactly zero edge functions that needs no double precision;
//! - [`Triangle::closest_hit_moller_trumbore`] (`moller_trumbore`): Möller and
//!   Trumbore's 1997 test, the textbook form, which is not watertight.
//!
//! # The robust test, step by step
//!
//! For a ray o + t·d (|d| = 1) and vertices v₀, v₁, v₂:
//!
//! 1. **Permute** the axes so that the ray's dominant axis kz (largest |d|,
//!    ties to the later axis as pbrt does) becomes z; kx, ky follow
//!    cyclically, and are swapped when d_kz < 0 so that the 2-D orientation of
//!    a triangle says on which side of it the ray passes (step 5).
//! 2. **Translate** every vertex to the ray origin, pᵢ = vᵢ − o, and **shear**
//!    it so that the ray becomes the +z axis: xᵢ = p_kx + S_x·p_kz,
//!    yᵢ = p_ky + S_y·p_kz, with S_x = −d_kx/d_kz, S_y = −d_ky/d_kz (|S| ≤ 1).
//!    (Folding the translation into the shear, xᵢ = ((v_kx + S_x·v_kz) −
//!    (o_kx + S_x·o_kz)) + S_x,lo·pᵢ_kz with the origin's part an exact
//!    double-f32 sum computed once per ray, cuts the error of a far origin
//!    from about 4u·|o| to u·|v|; measured once, with an earlier bound on t,
//!    it lowered the misclassified rays at D/r = 10⁴ from 1.0·10⁻⁴ to
//!    7·10⁻⁵, at twice the cost of the per-ray setup, which the bar of 1.3×
//!    Möller–Trumbore does not leave. Woop's order is kept; see
//!    `tests/triangle.rs` for where those rays come from.)
//!    Each vertex's sheared (xᵢ, yᵢ) depends only on the vertex and the ray,
//!    so every triangle sharing a vertex computes the same bits for it.
//! 3. **Edge functions**: eᵢ = x_j·y_k − y_j·x_k for (i, j, k) cyclic, the
//!    signed double area of the 2-D triangle (origin, p_j, p_k), plainly in
//!    f32. The edge from p_j to p_k computed by the neighbouring triangle,
//!    which runs it from p_k to p_j, is x_k·y_j − y_k·x_j: the same two
//!    products, subtracted the other way, so exactly −eᵢ (round-to-nearest
//!    is symmetric).
//! 4. **Exact signs.** Rounding is monotonic, so fl(a·b) ≤ fl(c·d) whenever
//!    a·b ≤ c·d; with gradual underflow fl(x − y) = 0 only for x = y. Hence a
//!    non-zero f32 eᵢ has the sign of the exact edge function of the sheared
//!    points, and eᵢ = 0 means fl(a·b) = fl(c·d). Only then the sign is
//!    recomputed: a·b = P + E and c·d = P + F exactly ([`math::two_product`],
//!    no FMA), so a·b − c·d = E − F, whose sign a comparison of E and F gives
//!    exactly. Where E = F too, the exact value is zero: the ray passes
//!    exactly through the edge's line, and the tie is broken by **simulation
//!    of simplicity**: the ray is taken to pass through the point
//!    (−ε, ε²) of the sheared plane, ε → 0⁺, instead of (0, 0). The edge
//!    function of (p_j, p_k) at a point s is e + D × s with D = p_k − p_j,
//!    and D × (−ε, ε²) = D_x·ε² + D_y·ε, so the tie takes the sign of D_y,
//!    or of D_x when D_y = 0: a top-left rule. fl(p_k − p_j) has the sign of
//!    p_k − p_j exactly, and the neighbour's D is exactly −D, so of the two
//!    triangles sharing an edge exactly one claims it. At a vertex, the one
//!    perturbed point lies inside exactly one triangle of the fan around it
//!    (a perturbation of infinitesimal size along a direction no edge has).
//!    If D = 0 (the edge is seen end-on, along the ray) the sign is 0 and the
//!    triangle is missed: it is seen edge-on, its projected area is zero.
//!    In all, the sign of every edge function is the exact sign for the f32
//!    sheared points, perturbed consistently; both triangles at an edge see
//!    it negated. The products inside [`math::two_product`] take their
//!    operands in a fixed order (by bit pattern), so that even where one
//!    underflows and the split is no longer exact, the two triangles still
//!    compute the same E and F.
//! 5. **Inside test**: the ray passes through the triangle if the three signs
//!    are equal. The common sign σ is the orientation of the projected
//!    triangle: σ < 0 when the ray crosses against the winding's normal
//!    (the front face: `entering`), σ > 0 from behind. det = e₀ + e₁ + e₂
//!    (a sum of like signs, no cancellation) is the projected double area;
//!    det = 0 (a projected area below f32's range) is a miss.
//! 6. **Distance**: t = (e₀·z₀ + e₁·z₁ + e₂·z₂) / (det·d_kz), the barycentric
//!    interpolation of the vertices' depths pᵢ_kz, divided by the ray's
//!    z-component (the points are not scaled by 1/d_kz first, as pbrt does:
//!    two fewer roundings per vertex). Where Σ eᵢzᵢ is below 2⁻¹⁰⁰ its
//!    products may have underflowed (a crossing very near the origin), and it
//!    is recomputed with the tiny factors scaled by 2⁶⁴, exactly. If the
//!    query's range excludes negative
//!    t (`range.min ≥ 0`), a crossing with t ≤ δt, a conservative bound on
//!    the error of t after pbrt-v4's, is not reported: its sign is not known.
//!    That is what keeps a secondary ray started at [`Hit::offset_origin`]
//!    from finding its own triangle again. δt is about 10u of the vertices'
//!    depths, so a crossing that close to the origin (relative to the
//!    triangle's extent along the ray) is missed: its t is not known to
//!    better than that.
//! 7. **Barycentrics** bᵢ = eᵢ/det, clamped into [0, 1] (each is within 4u of
//!    that interval before the clamp; zero exactly on a tied edge); the hit's
//!    normal, error bound and `entering` flag come from the triangle's stored
//!    frame ([`Triangle::normal`]) and the point `ray.at(t)` itself.
//!
//! # What watertight means here
//!
//! Every decision of steps 3–5 is the exact, consistently perturbed
//! orientation of the f32 sheared vertices, which all triangles sharing a
//! vertex compute identically. For a closed, consistently wound mesh, the
//! number of crossings of a ray's line counted with sign (front minus back)
//! is then exactly zero for every ray: no ray leaks through an edge or a
//! vertex, and none is counted twice, as long as the rounding of the sheared
//! vertices (about u·|vᵢ − o|) does not fold the projected mesh over itself,
//! which needs faces thinner than that rounding seen from the ray. The tests
//! (`tests/triangle.rs`) aim rays exactly at f32 points on the shared edges
//! and vertices of closed meshes, near the origin and around 10³, and count
//! every hit: none leaks and none is counted twice. The textbook test,
//! `closest_hit_moller_trumbore`, has neither guarantee.
//!
//! No step assumes a fused multiply-add or double precision; every result is
//! the same bit pattern on every target, the soft-float Cortex-M0 included.
//! (It assumes gradual underflow, the IEEE default; a core set to flush
//! subnormals to zero could tie where the exact sign is not zero.)

use crate::hit::Hit;
use crate::math::{self, Backend, DefaultBackend};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Surface};
use crate::shapes::shear::{edge, sign_of_edge, Sheared, ShearedRay};
use glam::Vec3;

/// 2⁻¹⁰⁰: below it, Σ eᵢzᵢ may have lost bits to underflow.
const TINY: f32 = 7.888_609e-31;

/// 2⁶⁴, the exact rescaling for that case.
const BIG: f32 = 18_446_744_073_709_551_616.0;

/// The smallest subnormal f32, 2⁻¹⁴⁹: twice the most that underflow adds to
/// one rounding.
const UNDERFLOW_ULP: f32 = 1.0e-45;

/// The absolute error that underflow can add to the evaluation of a point's
/// distance from the triangle's plane (four roundings of at most half the
/// smallest subnormal, with margin): 2⁻¹⁴⁶.
const UNDERFLOW_ERROR: f32 = 1.121e-44;

/// A triangle v₀ v₁ v₂ (56 bytes: the vertices, the unit normal, its error
/// bound and the culling flag), optionally one-sided.
///
/// The winding gives the front face: the normal is (v₁ − v₀) × (v₂ − v₀)
/// normalised, and a ray crossing against it is `entering` (for a closed mesh
/// wound counter-clockwise seen from outside, it goes into the solid).
///
/// ```
/// use rayhit::{Interval, Ray, Surface, Triangle, glam::Vec3};
/// let tri = Triangle::new(
///     Vec3::new(0.0, 0.0, 5.0),
///     Vec3::new(4.0, 0.0, 5.0),
///     Vec3::new(0.0, 4.0, 5.0),
/// )
/// .unwrap();
/// assert_eq!(tri.normal(), Vec3::Z);
/// // From below, along +z: against nothing, with the normal: a back face.
/// let ray = Ray::new(Vec3::new(1.0, 1.0, 0.0), Vec3::Z).unwrap();
/// let hit = tri.closest_hit_barycentric(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.hit.t, hit.hit.entering), (5.0, false));
/// assert_eq!(hit.barycentrics, [0.5, 0.25, 0.25]);
/// // The point is b₀v₀ + b₁v₁ + b₂v₂, and a one-sided triangle culls it.
/// assert!(tri.one_sided().closest_hit(&ray, Interval::POSITIVE).is_none());
/// // A ray through the shared edge of two triangles hits exactly one.
/// let other = Triangle::new(
///     Vec3::new(4.0, 0.0, 5.0),
///     Vec3::new(4.0, 4.0, 5.0),
///     Vec3::new(0.0, 4.0, 5.0),
/// )
/// .unwrap();
/// let edge = Ray::new(Vec3::new(2.0, 2.0, 0.0), Vec3::Z).unwrap();
/// let hits = [tri, other].iter().filter(|t| t.any_hit(&edge, Interval::POSITIVE)).count();
/// assert_eq!(hits, 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle {
    vertices: [Vec3; 3],
    frame: Frame,
    one_sided: bool,
}

/// The triangle's unit normal and a bound on its angle from the exact one.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Frame {
    normal: Vec3,
    /// Bound on |n̂ − n*| (Euclidean), n* the exact unit normal.
    tilt: f32,
}

/// Why a [`Triangle`] (or a triangle of a [`TriangleMesh`]) was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum TriangleError {
    /// A component of the vertex with this index (0, 1 or 2) is NaN or
    /// infinite.
    VertexNotFinite(u8),
    /// A component of the vertex with this index exceeds [`MAX_COORD`] in
    /// magnitude.
    VertexTooFar(u8),
    /// Two vertices are equal.
    RepeatedVertex,
    /// Every edge is shorter than [`MIN_EDGE`] (in its largest component).
    TooSmall,
    /// The vertices are collinear, or so nearly that f32 cannot tell which
    /// way the triangle faces: the sine of some corner's angle,
    /// |(v₁ − v₀) × (v₂ − v₀)| over the product of the two edges at it, is
    /// below [`MIN_SINE`] (the rounding of the f32 edges and cross product
    /// alone is about 5·2⁻²⁴).
    Collinear,
}

/// The smallest edge a [`Triangle`] accepts, 2⁻⁴⁰ ≈ 9.1·10⁻¹³ in the largest
/// component of its longest edge (the sphere's `MIN_RADIUS`): with every
/// corner's sine at least [`MIN_SINE`], the edge functions of such a
/// triangle seen from anywhere stay clear of f32's subnormal range unless it
/// is seen edge-on to within 2⁻²⁰, and products of them with depths stay
/// normal unless the crossing is within about 2⁻⁴⁰ of the origin. A smaller
/// triangle near a nearby origin would be decided by underflowed products.
pub const MIN_EDGE: f32 = 1.0 / MAX_COORD;

/// The smallest sine of a corner's angle that a [`Triangle`] accepts,
/// 2⁻¹⁸ ≈ 3.8·10⁻⁶: twice the relative error of the f32 cross product
/// (bounded by γ₇), with a margin, so that the normal's direction is known to
/// within a few degrees even for the thinnest triangle accepted, and to
/// within a few u for any reasonable one ([`Triangle::normal_error`]).
pub const MIN_SINE: f32 = 1.0 / 262_144.0;

impl core::fmt::Display for TriangleError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            TriangleError::VertexNotFinite(i) => write!(f, "triangle vertex {i} is not finite"),
            TriangleError::VertexTooFar(i) => write!(f, "triangle vertex {i} exceeds MAX_COORD"),
            TriangleError::RepeatedVertex => f.write_str("triangle has two equal vertices"),
            TriangleError::TooSmall => f.write_str("triangle edges are below MIN_EDGE"),
            TriangleError::Collinear => f.write_str("triangle vertices are collinear"),
        }
    }
}

impl core::error::Error for TriangleError {}

/// A robust hit with the barycentric coordinates of its point.
///
/// `barycentrics[i]` is the weight of vertex i: the hit point is
/// b₀v₀ + b₁v₁ + b₂v₂, each bᵢ in [0, 1] and their sum within 4·2⁻²⁴ of 1
/// (Möller–Trumbore's within a few more roundings). A hit exactly on an edge
/// (a tie, step 4) has the opposite vertex's weight exactly 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TriangleHit {
    /// The crossing: t, the triangle's normal, the error bound, `entering`.
    pub hit: Hit,
    /// The weights of v₀, v₁, v₂.
    pub barycentrics: [f32; 3],
}

impl TriangleHit {
    /// (u, v) = (b₁, b₂), the usual texture-interpolation pair: the point is
    /// v₀ + u·(v₁ − v₀) + v·(v₂ − v₀).
    #[inline]
    pub fn uv(&self) -> (f32, f32) {
        (self.barycentrics[1], self.barycentrics[2])
    }
}

impl Triangle {
    /// The triangle v₀ v₁ v₂, two-sided, its front face the side that the
    /// winding v₀ → v₁ → v₂ is counter-clockwise from.
    ///
    /// Errors: the first vertex that is not finite or lies beyond
    /// [`MAX_COORD`] (naming it), two equal vertices, edges all below
    /// [`MIN_EDGE`], a corner whose sine is below [`MIN_SINE`]
    /// ([`TriangleError::Collinear`]).
    pub fn new(v0: Vec3, v1: Vec3, v2: Vec3) -> Result<Triangle, TriangleError> {
        let vertices = [v0, v1, v2];
        let frame = frame(&vertices)?;
        Ok(Triangle {
            vertices,
            frame,
            one_sided: false,
        })
    }

    /// This triangle with back faces culled: only `entering` crossings (the
    /// ray against the normal) count.
    pub fn one_sided(self) -> Triangle {
        Triangle {
            one_sided: true,
            ..self
        }
    }

    /// Whether back faces are culled.
    #[inline]
    pub fn is_one_sided(&self) -> bool {
        self.one_sided
    }

    /// The vertices, as given.
    #[inline]
    pub fn vertices(&self) -> [Vec3; 3] {
        self.vertices
    }

    /// The unit geometric normal, (v₁ − v₀) × (v₂ − v₀) normalised: unit to
    /// within [`normal_tolerance`](crate::normal_tolerance), and within
    /// [`Triangle::normal_error`] of the exact one.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        self.frame.normal
    }

    /// A bound on |n̂ − n*|, the distance of [`Triangle::normal`] from the
    /// exact unit normal of the f32 vertices: about 2γ₇/sin θ + γ₈ for the
    /// angle θ at v₀, so a few u for a well-shaped triangle.
    #[inline]
    pub fn normal_error(&self) -> f32 {
        self.frame.tilt
    }

    /// The robust closest hit (`robust` in the report) with its barycentric
    /// coordinates: the crossing with the smallest t in `range`, or `None`.
    ///
    /// Watertight (module docs): of two triangles sharing an edge or a
    /// vertex, a ray through it hits exactly as many as the closed surface
    /// requires. Accuracy against the f64 reference on well-conditioned rays
    /// at D/r = 1 … 10⁶: p99 ≤ 4 ULP in t. t interpolates the vertices'
    /// depths, so its error grows with the aspect ratio (longest edge² over
    /// twice the area) of a thin triangle. Constant time: about 15
    /// multiplications and one division for a miss, 60 and three for a hit
    /// (with the bound δt, the normal's error bound and the barycentrics);
    /// an exactly zero edge function adds two error-free products.
    #[inline]
    pub fn closest_hit_barycentric(&self, ray: &Ray, range: Interval) -> Option<TriangleHit> {
        let sheared = ShearedRay::new(ray);
        let c = sheared.cross(&self.vertices, range, self.one_sided)?;
        Some(TriangleHit {
            hit: hit_at::<DefaultBackend>(&self.vertices, &self.frame, ray, c.t, c.entering),
            barycentrics: c.barycentrics(),
        })
    }

    /// Möller and Trumbore's test, `moller_trumbore` in the report: the
    /// barycentrics (u, v) and t by Cramer's rule on the edges from v₀,
    /// in plain f32, with the notes' inclusive tests 0 ≤ u, 0 ≤ v,
    /// u + v ≤ 1. Not watertight: the edge tests of two triangles sharing an
    /// edge are computed from different quantities, so a ray through the
    /// edge can miss both or hit both. The hit's normal and error bound are
    /// computed as in the robust form.
    pub fn closest_hit_moller_trumbore(&self, ray: &Ray, range: Interval) -> Option<TriangleHit> {
        let [v0, v1, v2] = self.vertices;
        let (o, d) = (ray.origin(), ray.direction());
        let e1 = v1 - v0;
        let e2 = v2 - v0;
        let p = d.cross(e2);
        // det = e₁·(d × e₂) = −d·(e₁ × e₂): positive for a ray against the
        // normal.
        let det = e1.dot(p);
        if det == 0.0 || (self.one_sided && det < 0.0) {
            return None;
        }
        let inv = 1.0 / det;
        let s = o - v0;
        let u = s.dot(p) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let q = s.cross(e1);
        let v = d.dot(q) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = e2.dot(q) * inv;
        if !range.contains(t) || !t.is_finite() {
            return None;
        }
        let entering = det > 0.0;
        Some(TriangleHit {
            hit: hit_at::<DefaultBackend>(&self.vertices, &self.frame, ray, t, entering),
            // 1 − u − v can round below 0 when u + v rounds to 1.
            barycentrics: [upper_scalar(0.0, 1.0 - u - v), u, v],
        })
    }
}

impl Surface for Triangle {
    /// The robust closest hit, without the barycentrics
    /// ([`Triangle::closest_hit_barycentric`]).
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.closest_hit_barycentric(ray, range).map(|h| h.hit)
    }

    /// The robust test (steps 1–6), without the normal, the error bound or
    /// the barycentrics: the same answer as `closest_hit`.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        ShearedRay::new(ray)
            .cross(&self.vertices, range, self.one_sided)
            .is_some()
    }

    /// The box of the three vertices (exact: its corners are vertex
    /// coordinates).
    fn bounds(&self) -> Bounds {
        bounds_of(&self.vertices)
    }
}

/// The componentwise smaller of two vectors, by comparisons (not `f32::min`,
/// a libm call on Cortex-M whose choice between −0 and +0 is unspecified).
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

fn bounds_of(v: &[Vec3; 3]) -> Bounds {
    Bounds {
        min: lower(lower(v[0], v[1]), v[2]),
        max: upper(upper(v[0], v[1]), v[2]),
    }
}

/// Validates the vertices and computes the frame: the unit normal of the f32
/// cross product of the f32 edges, and the bound on its error.
///
/// With a = fl(v₁ − v₀), b = fl(v₂ − v₀) (each component within u of the
/// exact edge) and c = fl(a × b) (each component within γ₂ of the sum of its
/// two products' magnitudes), |c − c*| ≤ (2u(1 + u) + √3·γ₂)·|a||b| ≤
/// γ₆·|a||b|. Normalising moves a vector by at most 2|c − c*|/|c*| in
/// direction, and [`math::unit_vector`] adds a few u: tilt =
/// 2γ₇|a||b|/(|c| − γ₇|a||b|) + γ₈, with γ₇ absorbing the rounding of the
/// f32 lengths. The edges are first scaled by a power of two (exact), so tiny
/// and huge triangles behave alike.
fn frame(v: &[Vec3; 3]) -> Result<Frame, TriangleError> {
    for (i, p) in v.iter().enumerate() {
        if !p.is_finite() {
            return Err(TriangleError::VertexNotFinite(i as u8));
        }
        if math::max_abs(*p) > MAX_COORD {
            return Err(TriangleError::VertexTooFar(i as u8));
        }
    }
    if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
        return Err(TriangleError::RepeatedVertex);
    }
    let (a, b) = (v[1] - v[0], v[2] - v[0]);
    // Distinct f32 values have a non-zero f32 difference (gradual
    // underflow), so both edges are non-zero here.
    let m = upper_scalar(
        upper_scalar(math::max_abs(a), math::max_abs(b)),
        math::max_abs(b - a),
    );
    if m < MIN_EDGE {
        return Err(TriangleError::TooSmall);
    }
    let s = math::rescale_factor(m);
    let (a, b) = (a * s, b * s);
    let c = a.cross(b);
    let (la, lb) = (math::sqrt(a.dot(a)), math::sqrt(b.dot(b)));
    let ld = math::sqrt((b - a).dot(b - a));
    let lc = math::sqrt(c.dot(c));
    let ab = la * lb;
    // The sine at every corner: |c| over the products of the edges at it.
    let widest = upper_scalar(upper_scalar(ab, la * ld), lb * ld);
    // Also refuses a NaN (never expected: the rescaled values are in range).
    if lc.is_nan() || lc < MIN_SINE * widest {
        return Err(TriangleError::Collinear);
    }
    let normal = math::unit_vector::<math::Libm>(c).ok_or(TriangleError::Collinear)?;
    let g7 = math::gamma(7) * ab;
    let tilt = (2.0 * g7 / (lc - g7) + math::gamma(8)) * (1.0 + math::gamma(4));
    Ok(Frame { normal, tilt })
}

#[inline]
fn upper_scalar(x: f32, y: f32) -> f32 {
    if y > x {
        y
    } else {
        x
    }
}

/// The hit at `t` (step 7): the triangle's normal and a bound on the
/// distance of p = `ray.at(t)` from the triangle's plane.
///
/// With w = fl(p − v₀) and g = fl(n̂·w): the exact distance |n*·(p − v₀)| is
/// at most |g| + γ₄·Σ|n̂ᵢwᵢ| (the rounding of w, of the products and of the
/// sum) + tilt·|p − v₀| (the stored normal's error, [`Triangle::normal_error`];
/// |p − v₀| ≤ Σ|wᵢ|·(1 + u)), plus [`UNDERFLOW_ERROR`], the whole inflated by
/// (1 + γ₄) for its own roundings. The bound speaks of the plane: how far the
/// point lies inside the triangle is what the barycentrics say.
#[inline]
fn hit_at<B: Backend>(v: &[Vec3; 3], frame: &Frame, ray: &Ray, t: f32, entering: bool) -> Hit {
    let p = ray.at(t);
    let w = p - v[0];
    let n = frame.normal;
    let g = n.dot(w);
    let error = (math::abs(g)
        + math::sum_abs(n * w) * math::gamma(B::ROUNDINGS + 4)
        + frame.tilt * math::sum_abs(w) * (1.0 + math::gamma(1))
        + UNDERFLOW_ERROR)
        * (1.0 + math::gamma(4));
    Hit {
        t,
        normal: n,
        error,
        entering,
    }
}

/// What steps 3–6 found: t, the edge functions, their sum, the side.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    t: f32,
    e: [f32; 3],
    det: f32,
    entering: bool,
}

impl Crossing {
    /// Step 7's barycentrics bᵢ = eᵢ/det, clamped into [0, 1].
    #[inline]
    fn barycentrics(&self) -> [f32; 3] {
        // A det below 2⁻¹⁰⁰ (a tiny or edge-on projection) would make 1/det
        // overflow; scaling e and det by 2¹⁰⁰ is exact and changes nothing.
        let k = if math::abs(self.det) < 7.888_609e-31 {
            1.267_650_6e30
        } else {
            1.0
        };
        let inv = 1.0 / (self.det * k);
        self.e.map(|e| {
            let b = (e * k) * inv;
            if b > 1.0 {
                1.0
            } else if b > 0.0 {
                b
            } else {
                // Also maps −0 (a zero edge over a negative det) to +0.
                0.0
            }
        })
    }
}

impl ShearedRay {
    /// Steps 2–6 on one triangle: the crossing in `range` (and, when
    /// `one_sided`, against the normal), or `None`.
    #[inline]
    fn cross(&self, v: &[Vec3; 3], range: Interval, one_sided: bool) -> Option<Crossing> {
        let p0 = self.shear(v[0]);
        let p1 = self.shear(v[1]);
        let p2 = self.shear(v[2]);
        // 3–5. The edge opposite each vertex and its exact sign; inside when
        //    the signs agree (and are not the 0 of an edge seen end-on), so
        //    a disagreement of the first two already misses. σ < 0 is the
        //    front face.
        let (e0, e1, e2) = (edge(p1, p2), edge(p2, p0), edge(p0, p1));
        // The common case, three non-zero f32 values, with no branch per
        // edge; a zero takes the exact path.
        let (n0, n1, n2) = if e0 != 0.0 && e1 != 0.0 && e2 != 0.0 {
            (e0 < 0.0, e1 < 0.0, e2 < 0.0)
        } else {
            let s = [
                sign_of_edge(e0, p1, p2),
                sign_of_edge(e1, p2, p0),
                sign_of_edge(e2, p0, p1),
            ];
            if s.contains(&0) {
                return None;
            }
            (s[0] < 0, s[1] < 0, s[2] < 0)
        };
        if n0 != n1 || n1 != n2 {
            return None;
        }
        let entering = n0;
        if one_sided && !entering {
            return None;
        }
        let det = e0 + e1 + e2;
        if det == 0.0 {
            return None;
        }
        // 6. t, the depths interpolated, over det·d_kz.
        let scaled = e0 * p0.z + e1 * p1.z + e2 * p2.z;
        let t = if math::abs(scaled) >= TINY {
            scaled / (det * self.dz)
        } else {
            // The products may have underflowed (a crossing very near the
            // origin): again with the weights scaled by 2⁶⁴ if det is below
            // 2⁻⁴⁰, and the depths if they all are (exact, and far from
            // overflow), t scaled back at the end.
            let small = |x: f32| math::abs(x) < 1.0 / MAX_COORD;
            let ke = if small(det) { BIG } else { 1.0 };
            let kz = if small(p0.z) && small(p1.z) && small(p2.z) {
                BIG
            } else {
                1.0
            };
            let e = [e0, e1, e2].map(|x| x * ke);
            let z = [p0.z, p1.z, p2.z].map(|x| x * kz);
            let scaled = e[0] * z[0] + e[1] * z[1] + e[2] * z[2];
            scaled / ((det * ke) * self.dz) * (1.0 / kz)
        };
        if !range.contains(t) || !t.is_finite() {
            return None;
        }
        // (Not skipped when every vertex lies ahead of the origin: that
        // makes the exact crossing's t positive only if the f32 inside test
        // was right, and near the plane, where the bound matters, it may
        // not be; the fuzzer found a secondary ray that hit its triangle
        // again that way.)
        if range.min >= 0.0 && self.within_error(&[p0, p1, p2], det, t) {
            return None;
        }
        Some(Crossing {
            t,
            e: [e0, e1, e2],
            det,
            entering,
        })
    }

    /// A conservative bound δt on the error of t, after pbrt-v4's
    /// (`Triangle::IntersectTriangle`), made per vertex and per edge where
    /// pbrt takes maxima over the triangle, and with one change that matters
    /// far from the triangle:
    ///
    /// - δxᵢ = γ₅·(|xᵢ| + |S_x|·|zᵢ|), δyᵢ likewise: the translation, the
    ///   rounding of S_x (two: the reciprocal and the product), the product
    ///   and the sum (pbrt uses max|xᵢ| + max|zᵢ|: |S| ≤ 1 bounds the factor,
    ///   which keeps the bound tight for a grazing ray, whose S is tiny);
    /// - δe for the edge j → k: γ₂·(|x_j·y_k| + |y_j·x_k|) + δx_j·|y_k| +
    ///   |x_j|·δy_k + δy_j·|x_k| + |y_j|·δx_k, its two products and
    ///   difference and its inputs' errors; Σδe over the three edges;
    /// - 2⁻¹⁴⁹ for every rounding that may underflow (nine in the edge
    ///   functions, four in Σ eᵢzᵢ);
    /// - t = Σ bᵢzᵢ/d_kz with bᵢ = eᵢ/det. The computed weights sum to 1 as
    ///   the exact ones do, and Σ|δbᵢ| ≤ 2·Σδe/|det|, so their errors move t
    ///   only through the spread of the depths: by 2·(Σδe/|det|)·(max zᵢ −
    ///   min zᵢ)/|d_kz|. pbrt multiplies its δe by max|zᵢ| instead, which at
    ///   D/r = 10⁶ exceeds t itself and would reject every hit. The depths'
    ///   own rounding and the sum, products and division of t add
    ///   γ₇·max|zᵢ|/|d_kz|.
    ///
    /// Whether t ≤ δt, tested as t·|det| ≤ δt·|det| (no division); a NaN
    /// bound (never expected on validated input) rejects.
    #[inline]
    fn within_error(&self, p: &[Sheared; 3], det: f32, t: f32) -> bool {
        let (z0, z1, z2) = (p[0].z, p[1].z, p[2].z);
        let zt = upper_scalar(upper_scalar(math::abs(z0), math::abs(z1)), math::abs(z2));
        let zhi = upper_scalar(upper_scalar(z0, z1), z2);
        let zlo = -upper_scalar(upper_scalar(-z0, -z1), -z2);
        let spread = (zhi - zlo) + math::gamma(3) * zt;
        let (sx, sy) = (math::abs(self.sx), math::abs(self.sy));
        let g5 = math::gamma(5);
        // |x|, |y| and their error bounds per vertex.
        let m = p.map(|q| {
            let (ax, ay, az) = (math::abs(q.x), math::abs(q.y), math::abs(q.z));
            (ax, ay, g5 * (ax + sx * az), g5 * (ay + sy * az))
        });
        let edge = |j: usize, k: usize| {
            let ((xj, yj, dxj, dyj), (xk, yk, dxk, dyk)) = (m[j % 3], m[k % 3]);
            math::gamma(2) * (xj * yk + yj * xk) + dxj * yk + xj * dyk + dyj * xk + yj * dxk
        };
        // Underflow adds up to half the smallest subnormal to each rounding:
        // three per edge function, four in Σ eᵢzᵢ. Tiny, except for a
        // crossing so near the origin that the products eᵢzᵢ themselves are
        // subnormal (the fuzzer found one 10⁻¹⁹ from a 10⁻¹² sliver).
        let de = edge(1, 2) + edge(2, 0) + edge(0, 1) + 9.0 * UNDERFLOW_ULP;
        let ad = math::abs(det);
        let bound = (math::gamma(7) * zt * ad + 2.0 * de * spread + 4.0 * UNDERFLOW_ULP)
            * math::abs(self.inv_dz)
            * (1.0 + math::gamma(4));
        // Not greater: at most δt, or a NaN bound.
        (t * ad).partial_cmp(&bound) != Some(core::cmp::Ordering::Greater)
    }
}

/// A triangle mesh borrowed from a vertex slice and an index slice (both can
/// live in flash), validated once.
///
/// Queries test every triangle (brute force: no acceleration structure), so
/// they take time proportional to `indices.len()`, a constant per triangle
/// (the robust test's: about 15 multiplications for a miss, 35 for a
/// crossing, the ray's setup shared), and no memory. Every
/// triangle uses the watertight test of [`Triangle`], so a ray through an
/// edge or vertex shared by two triangles of the mesh is never lost between
/// them nor counted twice (module docs).
///
/// ```
/// use rayhit::{Interval, Ray, TriangleMesh, glam::Vec3};
/// // A unit square of two triangles in the plane z = 0, facing +z.
/// let vertices = [
///     Vec3::new(0.0, 0.0, 0.0),
///     Vec3::new(1.0, 0.0, 0.0),
///     Vec3::new(1.0, 1.0, 0.0),
///     Vec3::new(0.0, 1.0, 0.0),
/// ];
/// let indices = [[0, 1, 2], [0, 2, 3]];
/// let mesh = TriangleMesh::new(&vertices, &indices).unwrap();
/// // Straight down onto the shared diagonal: exactly one triangle answers.
/// let ray = Ray::new(Vec3::new(0.5, 0.5, 3.0), -Vec3::Z).unwrap();
/// let hit = mesh.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.hit.hit.t, hit.hit.hit.entering), (3.0, true));
/// assert!(hit.triangle < 2);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleMesh<'a> {
    vertices: &'a [Vec3],
    indices: &'a [[u32; 3]],
    one_sided: bool,
}

/// Why a [`TriangleMesh`] was refused: which triangle (its position in the
/// index slice) and what is wrong with it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MeshError {
    /// The triangle names a vertex index beyond the vertex slice.
    IndexOutOfRange {
        /// The triangle's position in the index slice.
        triangle: usize,
    },
    /// The triangle's vertices do not make a valid [`Triangle`].
    Triangle {
        /// The triangle's position in the index slice.
        triangle: usize,
        /// What [`Triangle::new`] said.
        error: TriangleError,
    },
}

impl core::fmt::Display for MeshError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            MeshError::IndexOutOfRange { triangle } => {
                write!(
                    f,
                    "mesh triangle {triangle} has a vertex index out of range"
                )
            }
            MeshError::Triangle { triangle, error } => {
                write!(f, "mesh triangle {triangle}: {error}")
            }
        }
    }
}

impl core::error::Error for MeshError {}

/// A hit on a [`TriangleMesh`]: which triangle, and the hit with its
/// barycentrics (weights of that triangle's three vertices, in index order).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MeshHit {
    /// The triangle's position in the index slice.
    pub triangle: usize,
    /// The hit and its barycentrics.
    pub hit: TriangleHit,
}

impl<'a> TriangleMesh<'a> {
    /// The mesh of the triangles `indices` over `vertices`, two-sided.
    ///
    /// Errors name the first bad triangle: an index out of range, or vertices
    /// that [`Triangle::new`] refuses. Validation takes one pass over the
    /// triangles; queries then cannot fail.
    pub fn new(vertices: &'a [Vec3], indices: &'a [[u32; 3]]) -> Result<Self, MeshError> {
        for (triangle, idx) in indices.iter().enumerate() {
            let v = Self::fetch(vertices, *idx).ok_or(MeshError::IndexOutOfRange { triangle })?;
            frame(&v).map_err(|error| MeshError::Triangle { triangle, error })?;
        }
        Ok(TriangleMesh {
            vertices,
            indices,
            one_sided: false,
        })
    }

    /// This mesh with back faces culled.
    pub fn one_sided(self) -> Self {
        TriangleMesh {
            one_sided: true,
            ..self
        }
    }

    /// The number of triangles.
    #[inline]
    pub fn len(&self) -> usize {
        self.indices.len()
    }

    /// Whether the mesh has no triangles.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.indices.is_empty()
    }

    /// Triangle `i` as a [`Triangle`] (with the mesh's culling), or `None`
    /// if `i` is out of range.
    pub fn triangle(&self, i: usize) -> Option<Triangle> {
        let v = Self::fetch(self.vertices, *self.indices.get(i)?)?;
        let frame = frame(&v).ok()?;
        Some(Triangle {
            vertices: v,
            frame,
            one_sided: self.one_sided,
        })
    }

    /// The three vertices of a triangle, if its indices are in range.
    #[inline]
    fn fetch(vertices: &[Vec3], [a, b, c]: [u32; 3]) -> Option<[Vec3; 3]> {
        let get = |i: u32| vertices.get(usize::try_from(i).ok()?).copied();
        Some([get(a)?, get(b)?, get(c)?])
    }

    /// The closest crossing in `range` over all triangles: which triangle,
    /// t, normal, error bound and barycentrics. Ties in t go to the first
    /// triangle in index order. The ray is prepared once; each triangle costs
    /// the robust test; only the winner's normal and bound are computed.
    pub fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<MeshHit> {
        let sheared = ShearedRay::new(ray);
        let mut best: Option<(usize, [Vec3; 3], Crossing)> = None;
        let mut range = range;
        for (i, idx) in self.indices.iter().enumerate() {
            let Some(v) = Self::fetch(self.vertices, *idx) else {
                continue;
            };
            if let Some(c) = sheared.cross(&v, range, self.one_sided) {
                range.max = c.t;
                best = Some((i, v, c));
            }
        }
        let (triangle, v, c) = best?;
        // Validated at construction, so the frame exists.
        let frame = frame(&v).ok()?;
        Some(MeshHit {
            triangle,
            hit: TriangleHit {
                hit: hit_at::<DefaultBackend>(&v, &frame, ray, c.t, c.entering),
                barycentrics: c.barycentrics(),
            },
        })
    }

    /// Whether any triangle is crossed in `range`: the robust test, stopping
    /// at the first crossing found.
    pub fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        let sheared = ShearedRay::new(ray);
        self.indices.iter().any(|idx| {
            Self::fetch(self.vertices, *idx)
                .is_some_and(|v| sheared.cross(&v, range, self.one_sided).is_some())
        })
    }

    /// Calls `each(triangle, t, entering)` for every crossing in `range`, in
    /// index order (not sorted by t): what a counting test, a CSG evaluator
    /// or a transparency pass needs. Returns the number of crossings.
    pub fn for_each_hit(
        &self,
        ray: &Ray,
        range: Interval,
        mut each: impl FnMut(usize, f32, bool),
    ) -> usize {
        let sheared = ShearedRay::new(ray);
        let mut count = 0;
        for (i, idx) in self.indices.iter().enumerate() {
            let Some(v) = Self::fetch(self.vertices, *idx) else {
                continue;
            };
            if let Some(c) = sheared.cross(&v, range, self.one_sided) {
                each(i, c.t, c.entering);
                count += 1;
            }
        }
        count
    }

    /// The box of all vertices the triangles use (exact), or `None` for an
    /// empty mesh.
    pub fn bounds(&self) -> Option<Bounds> {
        let mut all: Option<Bounds> = None;
        for idx in self.indices {
            let Some(v) = Self::fetch(self.vertices, *idx) else {
                continue;
            };
            let b = bounds_of(&v);
            all = Some(match all {
                None => b,
                Some(a) => Bounds {
                    min: lower(a.min, b.min),
                    max: upper(a.max, b.max),
                },
            });
        }
        all
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Triangle {
    fn format(&self, f: defmt::Formatter<'_>) {
        let [a, b, c] = self.vertices;
        defmt::write!(
            f,
            "Triangle {{ v0: [{=f32}, {=f32}, {=f32}], v1: [{=f32}, {=f32}, {=f32}], v2: [{=f32}, {=f32}, {=f32}], one_sided: {=bool} }}",
            a.x,
            a.y,
            a.z,
            b.x,
            b.y,
            b.z,
            c.x,
            c.y,
            c.z,
            self.one_sided
        )
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for TriangleMesh<'_> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "TriangleMesh {{ vertices: {=usize}, triangles: {=usize}, one_sided: {=bool} }}",
            self.vertices.len(),
            self.indices.len(),
            self.one_sided
        )
    }
}
