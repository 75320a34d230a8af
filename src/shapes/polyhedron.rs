//! The convex polyhedron (notes, slide 15): the intersection of at most `N`
//! half-spaces aᵢ·x + bᵢ·y + cᵢ·z + dᵢ ≤ 0, each (aᵢ, bᵢ, cᵢ) the outward
//! normal of a face.
//!
//! Along the ray o + t·v each half-space is a half-line of t: with
//! gᵢ = nᵢ·o + dᵢ (the origin's level, > 0 outside) and vᵢ = nᵢ·v, the ray
//! crosses the plane at tᵢ = −gᵢ/vᵢ, entering the half-space if vᵢ < 0 and
//! leaving it if vᵢ > 0; with vᵢ = 0 it is parallel, inside for every t or
//! for none. The ray is inside the polyhedron from the largest entry to the
//! smallest exit (Haines 1991, the notes' loop: entering planes raise t_near,
//! exiting planes lower t_far, a parallel plane with the origin outside
//! rejects). Time is linear in the face count, memory constant.
//!
//! Two intersectors, both public so that the report can set them side by side:
//!
//! - [`ConvexPolyhedron::closest_hit_naive`] (`naive` in the report): that
//!   loop in plain f32 on the unit normals, no care for rounding.
//! - [`Surface::closest_hit`] (`robust`, the default), step by step:
//!
//! 0. A conservative slab test against the polyhedron's bounds, so that
//!    most misses cost a dozen operations.
//! 1. For a ray from afar, its origin moved along the line to the point
//!    nearest the bounds' centre, error-free but for one rounding (the
//!    rounding errors of the levels then scale with the polyhedron, not
//!    with the distance). Per face, in plain f32, gᵢ and vᵢ from the
//!    coefficients as given (rescaled by a power of two, which is exact),
//!    and bounds on their rounding errors: γ₇·(Σ|nⱼoⱼ| + |d|) (γ₅ for the
//!    dot product, γ₂ for the moved origin) and γ₄·Σ|nⱼvⱼ| (Higham's bound
//!    for a dot product, and one more u for the bound's own rounding), plus
//!    `UNDERFLOW` for products below the normal range.
//! 2. tᵢ = −gᵢ/vᵢ and a bound eᵢ on |tᵢ − exact|: the quotient of bounded
//!    operands, (|tᵢ|·e_v + e_g)/(|vᵢ| − e_v), inflated for its own
//!    roundings (one division: the reciprocal, then products). A face whose vᵢ might be zero
//!    or of either sign (|vᵢ| ≤ 2e_v) is parallel only if e_v's sum is zero
//!    (every product exactly zero): then the origin's side decides, and an
//!    origin certainly outside rejects. Otherwise the ray is too close to
//!    call in f32 and step 4 takes it.
//! 3. The interval, conservatively. The exact largest entry lies in
//!    [max(tᵢ − eᵢ), max(tᵢ + eᵢ)] over entering faces, the exact smallest
//!    exit in [min(tⱼ − eⱼ), min(tⱼ + eⱼ)] over exiting faces. If
//!    max(tᵢ − eᵢ) > min(tⱼ + eⱼ), or that outer interval misses the query's
//!    range, the ray certainly misses. If the entering face's band lies
//!    above every other entering face's, the exiting face's below every
//!    other exiting face's, and the two bands do not overlap, the ray
//!    certainly hits, through those faces. No NaN decides anything: every
//!    comparison is false for NaN, and a face of unknown sign goes to
//!    step 4.
//! 4. Otherwise (a ray within a few ULP of an edge or a vertex, two faces
//!    whose bands overlap, a face near-parallel to the ray), every face
//!    again with gᵢ and vᵢ evaluated exactly (each product split by
//!    TwoProduct, the terms summed into a nonoverlapping expansion by
//!    Shewchuk's Grow-Expansion) and rounded to unevaluated pairs within
//!    5u² of their own magnitude (Shewchuk's Compress, twice): however far
//!    the origin and however much gᵢ cancels, as a vertex far from the
//!    origin does. The faces are ranked by a tournament: two faces whose bands are apart by t,
//!    two whose bands overlap by the sign of gᵢvⱼ − gⱼvᵢ (the numerator of
//!    tⱼ − tᵢ), formed from the pairs with the high products exact
//!    (TwoProduct) and decided unless it lies within its own error bound,
//!    about 2⁻⁴² of the products. The same comparison decides whether the
//!    entry comes after the exit. So the query never rejects a ray whose
//!    line meets the closed polyhedron and never accepts one that misses,
//!    except within that relative band (a tie counts as a hit) and for a
//!    face whose vᵢ is within underflow (10⁻⁴³) of zero, taken as parallel
//!    (the origin's side of it decides).
//! 5. The reported t: the culling tᵢ of steps 1–2 can be thousands of ULP
//!    off when gᵢ cancels, so the chosen face's crossing is recomputed as
//!    −gᵢ/vᵢ with both compensated, or, where the compensated sum's bound
//!    is not within an ULP (gᵢ cancelling beyond 2⁻⁴⁴ of its terms), exact
//!    and rounded: three roundings, p99 ≤ 2 ULP against the reference (see
//!    `tests/polyhedron.rs`), and a crossing the query's range holds by
//!    more than those is never reported outside it.
//! 6. The hit: the entry if it lies in the query's range, else the exit (a
//!    ray starting inside), with the face's stored unit normal and a bound
//!    on the distance of `ray.at(t)` from that face's plane.
//!
//! **Faces, edges and vertices.** The entering face is the first (lowest
//! index) with the largest computed entry t; the exiting face the first with
//! the smallest exit t. A ray through an edge or a vertex therefore reports
//! one of the faces there, the same one for the same ray.
//!
//! **Bounded and non-empty.** Constructors refuse an intersection that is
//! unbounded (the normals do not surround the origin: some direction w has
//! nᵢ·w ≤ 0 for every face) or empty (no vertex of three planes lies in all
//! half-spaces), so every polyhedron has finite [`Bounds`], computed once
//! from its vertices.

use crate::hit::{Full, Hit, Span, SpanSink};
use crate::math::{self, gamma};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
use glam::Vec3;

/// The smallest ratio of a non-zero normal component to the largest that a
/// face may have, 2⁻¹⁰⁰ ≈ 7.9·10⁻³¹ (as for [`Plane`](crate::Plane)): a
/// smaller one would underflow in every product with a ray coordinate.
pub const MIN_NORMAL_RATIO: f32 = 7.888_609e-31;

/// The absolute error that underflow can add to the evaluation of gᵢ or vᵢ:
/// four products below the normal range, each off by at most half the
/// smallest subnormal, with margin (2⁻¹⁴⁶).
const UNDERFLOW: f32 = 1.121e-44;

/// 2⁶⁴: lifts a subnormal coefficient exactly, before [`math::rescale_factor`].
const TWO_TO_64: f32 = 18_446_744_073_709_551_616.0;

/// How far (in units of the unit normals' rounding) a direction may stick
/// out of every face before the constructor calls the polyhedron unbounded:
/// a direction w with nᵢ·w ≤ 8u for all i (w unit) is a recession direction.
const RECESSION_TOLERANCE: f32 = 8.0 * math::UNIT_ROUNDOFF;

/// Two hull faces whose unit normals differ by at most this (in the sum of
/// component differences) are one face: four coplanar points give two
/// triangles with the same plane, up to rounding (2⁻¹⁶).
const SAME_NORMAL: f32 = 1.0 / 65_536.0;

/// Why a [`ConvexPolyhedron`] constructor refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum PolyhedronError {
    /// More planes (or, from points, more hull faces) than the capacity.
    TooManyPlanes {
        /// The capacity `N`.
        capacity: usize,
    },
    /// A plane coefficient or a point coordinate is NaN or infinite.
    NotFinite {
        /// The index of the plane or point.
        index: usize,
    },
    /// A plane's normal (a, b, c) is zero.
    NormalZero {
        /// The index of the plane.
        index: usize,
    },
    /// A non-zero normal component is below [`MIN_NORMAL_RATIO`] of the
    /// largest.
    NormalSkewed {
        /// The index of the plane.
        index: usize,
    },
    /// A plane lies farther than [`MAX_COORD`] from the origin, or a point
    /// has a coordinate beyond it.
    TooFar {
        /// The index of the plane or point.
        index: usize,
    },
    /// The half-spaces do not bound a finite region (fewer than four, or
    /// their normals leave a direction that no face faces).
    Unbounded,
    /// The half-spaces have no common point: they bound nothing.
    Empty,
    /// Fewer than four points.
    TooFewPoints,
    /// A point equals an earlier one.
    RepeatedPoint {
        /// The index of the later copy.
        index: usize,
    },
    /// All points lie on one plane (or one line): they span no volume.
    Coplanar,
    /// Bounds given to [`ConvexPolyhedron::from_planes_and_bounds`] are
    /// neither finite and ordered (min ≤ max) nor [`Bounds::EVERYTHING`].
    BoundsInvalid,
}

impl core::fmt::Display for PolyhedronError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            PolyhedronError::TooManyPlanes { capacity } => {
                write!(f, "more polyhedron faces than the capacity {capacity}")
            }
            PolyhedronError::NotFinite { index } => {
                write!(f, "polyhedron plane or point {index} is not finite")
            }
            PolyhedronError::NormalZero { index } => {
                write!(f, "polyhedron plane {index} has a zero normal")
            }
            PolyhedronError::NormalSkewed { index } => write!(
                f,
                "polyhedron plane {index} has a normal component below MIN_NORMAL_RATIO"
            ),
            PolyhedronError::TooFar { index } => {
                write!(f, "polyhedron plane or point {index} exceeds MAX_COORD")
            }
            PolyhedronError::Unbounded => f.write_str("the half-spaces bound no finite region"),
            PolyhedronError::Empty => f.write_str("the half-spaces have no common point"),
            PolyhedronError::TooFewPoints => f.write_str("fewer than four points"),
            PolyhedronError::RepeatedPoint { index } => {
                write!(f, "point {index} repeats an earlier one")
            }
            PolyhedronError::Coplanar => f.write_str("the points span no volume"),
            PolyhedronError::BoundsInvalid => {
                f.write_str("the bounds are neither finite and ordered nor everything")
            }
        }
    }
}

impl core::error::Error for PolyhedronError {}

/// One face: the half-space n·p + d ≤ 0.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Face {
    /// (a, b, c, d) as given, times a power of two (exact) that brings
    /// max(|a|, |b|, |c|) into [1, 4): t is computed from these.
    coefficients: [f32; 4],
    /// (a, b, c) normalised: the hit's normal and its error bound.
    normal: Vec3,
    /// d / |(a, b, c)|.
    offset: f32,
}

impl Face {
    const ZERO: Face = Face {
        coefficients: [0.0; 4],
        normal: Vec3::ZERO,
        offset: 0.0,
    };
}

/// A convex polyhedron: the intersection of at most `N` half-spaces, a solid
/// (`32·N + 32` bytes: per face the coefficients, unit normal and offset;
/// the face count; the bounds).
///
/// A query costs one pass over the faces (about 30 f32 operations each),
/// plus, for rays whose faces the first pass cannot tell apart (within a
/// few ULP of an edge, or far away: most rays at D/r = 10⁶), a second pass
/// with exact sums (about 300 operations a face); no
/// allocation, no recursion, and a stack of `32·N` bytes for that pass.
///
/// ```
/// use rayhit::{ConvexPolyhedron, Interval, Ray, Solid, Spans, Surface, glam::Vec3};
/// // The tetrahedron with a vertex at the origin and three on the axes.
/// let tet = ConvexPolyhedron::<8>::from_points(&[
///     Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z,
/// ]).unwrap();
/// assert_eq!(tet.len(), 4);
/// // Along z through (0.25, 0.25): in through z = 0, out through x + y + z = 1.
/// let ray = Ray::new(Vec3::new(0.25, 0.25, -1.0), Vec3::Z).unwrap();
/// let hit = tet.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (1.0, -Vec3::Z, true));
/// let span = tet.span(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!(tet.normal(span.enter.face), Some(-Vec3::Z));
/// assert!((span.exit.hit.t - 1.5).abs() < 1e-6);
/// assert!((tet.normal(span.exit.face).unwrap() - Vec3::ONE / 3f32.sqrt()).length() < 1e-6);
/// // A solid: one span.
/// let mut spans = Spans::<1>::new();
/// tet.spans(&ray, Interval::POSITIVE, &mut spans).unwrap();
/// assert_eq!(spans.len(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConvexPolyhedron<const N: usize> {
    faces: [Face; N],
    len: usize,
    bounds: Bounds,
}

/// A crossing of a polyhedron's surface and the face it is on.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PolyhedronHit {
    /// The crossing: t, the face's unit normal, the error bound, `entering`.
    pub hit: Hit,
    /// The index of the face, in the order of the constructor's planes (or,
    /// from points, of [`ConvexPolyhedron::plane`]).
    pub face: usize,
}

/// Where a ray's line is inside a polyhedron: entering through one face and
/// leaving through another, `enter.hit.t ≤ exit.hit.t`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PolyhedronSpan {
    /// The entry: `hit.entering` is true.
    pub enter: PolyhedronHit,
    /// The exit: `hit.entering` is false.
    pub exit: PolyhedronHit,
}

/// The culling interval of steps 1–3: the entering face (largest entry t)
/// and the exiting face (smallest exit t), each with its bound, and what
/// step 3 needs of the others.
#[derive(Clone, Copy, Debug)]
struct Clip {
    near: f32,
    near_e: f32,
    near_face: usize,
    /// max(tᵢ − eᵢ) over entering faces: the exact entry is above it.
    near_lo: f32,
    /// max(tᵢ + eᵢ) over the other entering faces: if it reaches
    /// near − near_e, another face might be the exact entry.
    rival: f32,
    far: f32,
    far_e: f32,
    far_face: usize,
    /// min(tⱼ + eⱼ) over exiting faces: the exact exit is below it.
    far_hi: f32,
    /// min(tⱼ − eⱼ) over the other exiting faces.
    rival_far: f32,
    /// A face whose crossing could not be bounded (step 2).
    unknown: bool,
    /// τ: every t of this pass is measured from o + τ·v (step 1).
    shift: f32,
}

/// The verdict of the fast pass.
enum Verdict {
    Miss,
    Hit(Clip),
    /// Too close to call with these bounds.
    Unsure,
}

impl Clip {
    const EMPTY: Clip = Clip {
        near: f32::NEG_INFINITY,
        near_e: 0.0,
        near_face: usize::MAX,
        near_lo: f32::NEG_INFINITY,
        rival: f32::NEG_INFINITY,
        far: f32::INFINITY,
        far_e: 0.0,
        far_face: usize::MAX,
        far_hi: f32::INFINITY,
        rival_far: f32::INFINITY,
        unknown: false,
        shift: 0.0,
    };

    /// Step 3 for one face: t, its bound e, and whether it enters. The
    /// largest entry t wins (the first face at equal t).
    #[inline]
    fn add(&mut self, i: usize, t: f32, e: f32, entering: bool) {
        if entering {
            if t - e > self.near_lo {
                self.near_lo = t - e;
            }
            if t > self.near {
                let old = self.near + self.near_e;
                if old > self.rival {
                    self.rival = old;
                }
                (self.near, self.near_e, self.near_face) = (t, e, i);
            } else if t + e > self.rival {
                self.rival = t + e;
            }
        } else {
            if t + e < self.far_hi {
                self.far_hi = t + e;
            }
            if t < self.far {
                let old = self.far - self.far_e;
                if old < self.rival_far {
                    self.rival_far = old;
                }
                (self.far, self.far_e, self.far_face) = (t, e, i);
            } else if t - e < self.rival_far {
                self.rival_far = t - e;
            }
        }
    }

    /// Step 3's decision against `range`: a certain miss, a certain hit with
    /// a certain entering face (and exiting face, if `need_exit`), or
    /// neither.
    #[inline]
    fn verdict(self, range: Interval, need_exit: bool) -> Verdict {
        // The exact interval lies within [near_lo, far_hi] (moved by τ,
        // rounded outward: the sum's rounding is below γ₁ of it). NaN: a
        // miss.
        let lo = self.shift + self.near_lo;
        let hi = self.shift + self.far_hi;
        let (lo, hi) = (lo - math::abs(lo) * gamma(2), hi + math::abs(hi) * gamma(2));
        if !(self.near_lo <= self.far_hi && range.overlaps(lo, hi)) {
            return Verdict::Miss;
        }
        // A certain hit: the entry's band below every exit's band, the
        // other exits' too (one with a wide band, a face nearly parallel
        // to the ray, may be the exact first exit even when its computed t
        // is not the smallest: the fuzzer found one).
        let (near_hi, far_lo) = (self.near + self.near_e, self.far - self.far_e);
        let certain = !self.unknown
            && near_hi <= far_lo
            && near_hi <= self.rival_far
            && self.rival < self.near - self.near_e
            && (!need_exit || self.rival_far > self.far + self.far_e);
        if certain {
            Verdict::Hit(self)
        } else {
            Verdict::Unsure
        }
    }
}

/// Step 2: the crossing tᵢ = −g/v and its error bound, from g and v with
/// absolute error bounds eg and ev, |v| > 2·ev; `None` if |v| ≤ 2·ev (the
/// face may be parallel, or too near it for this bound).
///
/// One division: r = 1/v, t = −g·r (two roundings, γ₂ of |t|). The exact
/// −g/v differs from −ĝ/v̂ by at most (|t|·ev + eg)/(|v̂| − ev) ≤
/// (|t|·ev + eg)·|r|·(1 + 2x) with x = ev·|r| ≤ ½ (as 1/(1 − x) ≤ 1 + 2x
/// there). The bound's own arithmetic is six roundings, covered by the
/// factor (1 + γ₇); t's two and step 3's t ± e add γ₃·|t|.
#[inline]
fn crossing(g: f32, v: f32, eg: f32, ev: f32) -> Option<(f32, f32)> {
    let r = 1.0 / v;
    let ar = math::abs(r);
    let x = ev * ar;
    // NaN (an infinite bound) or x > ½: no bound.
    if x.is_nan() || x > 0.5 {
        return None;
    }
    let t = -g * r;
    let at = math::abs(t);
    let e = (at * ev + eg) * ar * (1.0 + 2.0 * x) * (1.0 + gamma(7)) + at * gamma(3);
    Some((t, e))
}

/// Room for an expansion: the eight terms of four products, and one more
/// for [`exact_pair`]'s remainder.
const TERMS: usize = 9;

/// An exact sum of f32 terms, as a nonoverlapping expansion (Shewchuk
/// 1997): `len` non-zero components in increasing magnitude, whose exact
/// sum is the value.
#[derive(Clone, Copy)]
struct Expansion {
    terms: [f32; TERMS],
    len: usize,
}

impl Expansion {
    /// Adds `b` exactly (Shewchuk's Grow-Expansion with zero elimination:
    /// one TwoSum per component). Past the capacity (never, for the sums
    /// here) the term would be dropped.
    #[inline]
    fn grow(&mut self, b: f32) {
        let mut q = b;
        let mut kept = 0;
        for k in 0..self.len {
            let (s, h) = math::two_sum(q, self.terms.get(k).copied().unwrap_or(0.0));
            q = s;
            if h != 0.0 {
                if let Some(slot) = self.terms.get_mut(kept) {
                    *slot = h;
                }
                kept += 1;
            }
        }
        if q != 0.0 {
            if let Some(slot) = self.terms.get_mut(kept) {
                *slot = q;
                kept += 1;
            }
        }
        self.len = kept;
    }

    /// The value rounded to one f32 with an error below one ULP of the
    /// result (Shewchuk's Compress, whose largest component has that
    /// property; 0 for an empty expansion).
    #[inline]
    fn approximate(&self) -> f32 {
        let mut g = [0.0f32; TERMS];
        let Some(top) = self.len.checked_sub(1) else {
            return 0.0;
        };
        // Downward: from the largest, keeping the non-zero errors.
        let mut q = self.terms.get(top).copied().unwrap_or(0.0);
        let mut bottom = top;
        for k in (0..top).rev() {
            let (s, e) = math::two_sum(q, self.terms.get(k).copied().unwrap_or(0.0));
            if e != 0.0 {
                if let Some(slot) = g.get_mut(bottom) {
                    *slot = s;
                }
                bottom -= 1;
                q = e;
            } else {
                q = s;
            }
        }
        if let Some(slot) = g.get_mut(bottom) {
            *slot = q;
        }
        // Upward: from the smallest kept, carrying the sum to the top.
        for k in bottom + 1..=top {
            let (s, _) = math::two_sum(g.get(k).copied().unwrap_or(0.0), q);
            q = s;
        }
        q
    }
}

/// The smallest product whose TwoProduct is certainly exact, 2⁻¹⁰⁰ (its
/// error term then lies on a grid of at least 2⁻¹⁴⁷, above the subnormal
/// spacing): below it, underflow may round the error term.
const EXACT_PRODUCT: f32 = 7.888_609e-31;

/// Σ aᵢ·bᵢ: each product split by TwoProduct, the 2K terms gathered in an
/// [`Expansion`] (TwoSum is exact even in the subnormal range), and whether
/// that expansion is exact: every product zero for a zero factor or at
/// least [`EXACT_PRODUCT`] (otherwise it is within [`UNDERFLOW`]).
#[inline]
fn exact_dot<const K: usize>(a: [f32; K], b: [f32; K]) -> (Expansion, bool) {
    let mut x = Expansion {
        terms: [0.0; TERMS],
        len: 0,
    };
    let mut exact = true;
    for (p, q) in a.iter().zip(b.iter()) {
        let (hi, lo) = math::two_product(*p, *q);
        exact &= if hi == 0.0 {
            *p == 0.0 || *q == 0.0
        } else {
            math::abs(hi) >= EXACT_PRODUCT
        };
        x.grow(hi);
        x.grow(lo);
    }
    (x, exact)
}

/// The level or rate of step 4: the exact sum as a pair and its error
/// bound, 8u² of the pair (5u² and this bound's own rounding), plus
/// [`UNDERFLOW`] unless the sum is exact and zero or normal enough
/// (at least [`EXACT_PRODUCT`], so that the pair's ULPs are relative).
/// An exact zero (an origin on a face's plane) has bound zero.
#[inline]
fn exact_level<const K: usize>(a: [f32; K], b: [f32; K]) -> ((f32, f32), f32) {
    let (x, exact) = exact_dot(a, b);
    let pair = exact_pair(x);
    let hi = math::abs(pair.0);
    let u2 = 8.0 * math::UNIT_ROUNDOFF * math::UNIT_ROUNDOFF;
    let resolved = exact && (hi == 0.0 || hi >= EXACT_PRODUCT);
    (pair, u2 * hi + if resolved { 0.0 } else { UNDERFLOW })
}

/// Σ aᵢ·bᵢ within two roundings of exact (barring underflow): the
/// compensated dot product (within u·|s| + γ_K²·Σ|aᵢbᵢ| of exact, Ogita,
/// Rump and Oishi), or, where that sum cancels so far that the second
/// term could exceed the first (a face through a far origin: the levels
/// of step 5), the exact sum rounded (within one ULP).
#[inline]
fn accurate_dot<const K: usize>(a: [f32; K], b: [f32; K]) -> f32 {
    let s = math::compensated_dot(a, b);
    let mut sum = 0.0;
    for (p, q) in a.iter().zip(b.iter()) {
        sum += math::abs(*p * *q);
    }
    // γ₅² rather than γ_K²: the magnitude's own roundings (K ≤ 4).
    if gamma(5) * gamma(5) * sum <= math::UNIT_ROUNDOFF * math::abs(s) {
        return s;
    }
    exact_dot(a, b).0.approximate()
}

/// The value of an expansion as an unevaluated pair hi + lo within
/// 5u²·|hi| of exact (plus underflow): hi within one ULP (2u·|hi|), the
/// remainder, formed exactly, within one ULP of itself (2u of at most
/// 2u·|hi|).
#[inline]
fn exact_pair(mut x: Expansion) -> (f32, f32) {
    let hi = x.approximate();
    x.grow(-hi);
    (hi, x.approximate())
}

/// One face along the ray in step 4's precision: the level g and rate v as
/// pairs with their error bounds, and the crossing with its bound.
#[derive(Clone, Copy, Debug)]
struct Level {
    g: (f32, f32),
    v: (f32, f32),
    eg: f32,
    ev: f32,
    t: f32,
    e: f32,
}

impl Level {
    const ZERO: Level = Level {
        g: (0.0, 0.0),
        v: (0.0, 0.0),
        eg: 0.0,
        ev: 0.0,
        t: 0.0,
        e: 0.0,
    };
}

/// The product of two pairs, (a + a′)(b + b′), as a pair: the high
/// product exact (TwoProduct), the cross terms rounded, a′b′ dropped.
#[inline]
fn pair_product(a: (f32, f32), b: (f32, f32)) -> (f32, f32) {
    let (p, e) = math::two_product(a.0, b.0);
    (p, e + (a.0 * b.1 + a.1 * b.0))
}

/// Step 4's exact comparison: the sign of tⱼ − tᵢ (+1, −1, or 0 when it is
/// within the rounding of the comparison itself, about 2⁻⁴² relative).
///
/// tⱼ − tᵢ = (gᵢvⱼ − gⱼvᵢ)/(vᵢvⱼ), so its sign is that of the cross
/// difference times those of vᵢ and vⱼ (both certain here). The cross
/// difference is formed from the pairs: each product's high part exactly,
/// the difference of the high parts by TwoSum. Its error is that of the
/// inputs, eg·|v| + |g|·ev for each product, plus 16u² of the products for
/// the dropped and rounded low terms; twice that is the tie band.
fn order(a: &Level, b: &Level) -> i32 {
    let (p1, q1) = pair_product(a.g, b.v);
    let (p2, q2) = pair_product(b.g, a.v);
    let (s, t) = math::two_sum(p1, -p2);
    let cross = s + (t + (q1 - q2));
    let (ga, gb, va, vb) = (
        math::abs(a.g.0),
        math::abs(b.g.0),
        math::abs(a.v.0),
        math::abs(b.v.0),
    );
    let u2 = math::UNIT_ROUNDOFF * math::UNIT_ROUNDOFF;
    let bound = 2.0
        * (a.eg * vb
            + ga * b.ev
            + b.eg * va
            + gb * a.ev
            + 16.0 * u2 * (ga * vb + gb * va)
            + UNDERFLOW);
    let sign = if (a.v.0 < 0.0) == (b.v.0 < 0.0) {
        1
    } else {
        -1
    };
    if cross > bound {
        sign
    } else if cross < -bound {
        -sign
    } else {
        0
    }
}

impl<const N: usize> ConvexPolyhedron<N> {
    /// The intersection of the half-spaces a·x + b·y + c·z + d ≤ 0, one per
    /// `[a, b, c, d]`, (a, b, c) the outward normal (any non-zero length).
    ///
    /// Errors, in the order checked: more than `N` planes
    /// ([`TooManyPlanes`](PolyhedronError::TooManyPlanes)); per plane, a
    /// non-finite coefficient, a zero or skewed normal, a plane farther than
    /// [`MAX_COORD`]; fewer than four planes or an unbounded intersection
    /// ([`Unbounded`](PolyhedronError::Unbounded)); an empty one
    /// ([`Empty`](PolyhedronError::Empty)).
    ///
    /// The checks are in f32 with tolerances: a recession direction is one
    /// within 8u of every face's plane (so shapes longer than about 10⁶
    /// times their width may be refused), and a vertex counts as inside a
    /// half-space within its rounding bound (so an intersection empty by
    /// less than that is accepted; a query then meets at most a sliver).
    /// Redundant planes and flat (zero-volume) intersections are accepted.
    ///
    /// Cost: O(N³) for the boundedness test and O(N⁴) for the vertices
    /// (each of the N³/6 plane triples checked against every plane):
    /// about 4·10⁵ dot products for N = 32, once.
    ///
    /// ```
    /// use rayhit::{ConvexPolyhedron, PolyhedronError};
    /// // The unit cube, as six half-spaces.
    /// let cube = ConvexPolyhedron::<6>::from_planes(&[
    ///     [-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, -1.0],
    ///     [0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, -1.0],
    ///     [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 1.0, -1.0],
    /// ]).unwrap();
    /// assert_eq!(cube.len(), 6);
    /// // x ≤ 0 and x ≥ 1 bound nothing.
    /// let empty = ConvexPolyhedron::<6>::from_planes(&[
    ///     [1.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 1.0],
    ///     [0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, -1.0],
    ///     [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 1.0, -1.0],
    /// ]);
    /// assert_eq!(empty, Err(PolyhedronError::Empty));
    /// ```
    pub fn from_planes(planes: &[[f32; 4]]) -> Result<Self, PolyhedronError> {
        if planes.len() > N {
            return Err(PolyhedronError::TooManyPlanes { capacity: N });
        }
        let mut faces = [Face::ZERO; N];
        for (index, (slot, p)) in faces.iter_mut().zip(planes).enumerate() {
            *slot = Self::face(*p, index)?;
        }
        let len = planes.len();
        let used = faces.get(..len).unwrap_or(&[]);
        if len < 4 || Self::unbounded(used) {
            return Err(PolyhedronError::Unbounded);
        }
        let bounds = Self::vertex_bounds(used).ok_or(PolyhedronError::Empty)?;
        Ok(ConvexPolyhedron { faces, len, bounds })
    }

    /// The polyhedron of `planes` again, given the bounds that
    /// [`from_planes`](Self::from_planes) computed for the same planes (its
    /// [`bounds`](Surface::bounds)): for planes stored with their bounds
    /// (in flash, or in a C record) and rebuilt before each use, at O(N)
    /// cost instead of O(N⁴).
    ///
    /// Each plane is checked and normalised as `from_planes` does, with
    /// the same errors, and fewer than four planes are
    /// [`Unbounded`](PolyhedronError::Unbounded). The bounds must be finite
    /// with min ≤ max, or [`Bounds::EVERYTHING`] ([`BoundsInvalid`](PolyhedronError::BoundsInvalid)
    /// otherwise). `EVERYTHING`, which `from_planes` gives only to slivers
    /// whose vertices f32 cannot place, is not trusted: those planes go
    /// through `from_planes` whole.
    ///
    /// Finite bounds are trusted, not checked against the planes: with the
    /// bounds `from_planes` computed, the result equals its result and
    /// every query gives the same bits; with others, rays that miss the
    /// given bounds miss, and boundedness and emptiness are those of the
    /// given bounds, not verified. Queries never panic either way.
    ///
    /// ```
    /// use rayhit::{ConvexPolyhedron, Surface};
    /// let planes = [
    ///     [-1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0, -1.0],
    ///     [0.0, -1.0, 0.0, 0.0], [0.0, 1.0, 0.0, -1.0],
    ///     [0.0, 0.0, -1.0, 0.0], [0.0, 0.0, 1.0, -1.0],
    /// ];
    /// let cube = ConvexPolyhedron::<6>::from_planes(&planes).unwrap();
    /// // Stored: the planes and the bounds. Rebuilt: the same polyhedron.
    /// let again = ConvexPolyhedron::<6>::from_planes_and_bounds(&planes, cube.bounds());
    /// assert_eq!(again, Ok(cube));
    /// ```
    pub fn from_planes_and_bounds(
        planes: &[[f32; 4]],
        bounds: Bounds,
    ) -> Result<Self, PolyhedronError> {
        if bounds == Bounds::EVERYTHING {
            return Self::from_planes(planes);
        }
        if planes.len() > N {
            return Err(PolyhedronError::TooManyPlanes { capacity: N });
        }
        let mut faces = [Face::ZERO; N];
        for (index, (slot, p)) in faces.iter_mut().zip(planes).enumerate() {
            *slot = Self::face(*p, index)?;
        }
        if planes.len() < 4 {
            return Err(PolyhedronError::Unbounded);
        }
        let (lo, hi) = (bounds.min.to_array(), bounds.max.to_array());
        let valid = lo
            .iter()
            .zip(&hi)
            .all(|(&a, &b)| a.is_finite() && b.is_finite() && a <= b);
        if !valid {
            return Err(PolyhedronError::BoundsInvalid);
        }
        Ok(ConvexPolyhedron {
            faces,
            len: planes.len(),
            bounds,
        })
    }

    /// The convex hull of `points`, as the intersection of its face planes.
    ///
    /// Each face plane is found as a triple of points with every other
    /// point on one side of it (within the rounding bound of that test);
    /// its normal is the triple's cross product, normalised, and its offset
    /// puts the plane through the outermost point in that direction (to
    /// within half an ULP of the coordinates: every point lies in the
    /// polyhedron to that precision). Triples giving the same plane (coplanar points: the
    /// two triangles of a quad) are kept once, the first in the order of
    /// the triples (i < j < k, lexicographic). Points inside the hull are
    /// allowed.
    ///
    /// Errors: fewer than four points; a non-finite point, a coordinate
    /// beyond [`MAX_COORD`], a repeated point (each with its index); all
    /// points on one plane or line ([`Coplanar`](PolyhedronError::Coplanar));
    /// more hull faces than `N`; then those of
    /// [`from_planes`](Self::from_planes).
    ///
    /// Cost: O(P⁴) for P points (each of the P³/6 triples tested against
    /// every point), plus that of [`from_planes`](Self::from_planes): fine
    /// for the few dozen points a firmware shape has, once.
    ///
    /// ```
    /// use rayhit::{ConvexPolyhedron, PolyhedronError, glam::Vec3};
    /// let corners: Vec<Vec3> = (0..8)
    ///     .map(|k| Vec3::new((k & 1) as f32, (k >> 1 & 1) as f32, (k >> 2) as f32))
    ///     .collect();
    /// let cube = ConvexPolyhedron::<6>::from_points(&corners).unwrap();
    /// assert_eq!(cube.len(), 6);
    /// assert_eq!(
    ///     ConvexPolyhedron::<6>::from_points(&corners[..4]),
    ///     Err(PolyhedronError::Coplanar)
    /// );
    /// assert_eq!(
    ///     ConvexPolyhedron::<4>::from_points(&corners),
    ///     Err(PolyhedronError::TooManyPlanes { capacity: 4 })
    /// );
    /// ```
    pub fn from_points(points: &[Vec3]) -> Result<Self, PolyhedronError> {
        if points.len() < 4 {
            return Err(PolyhedronError::TooFewPoints);
        }
        for (index, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(PolyhedronError::NotFinite { index });
            }
            if math::max_abs(*p) > MAX_COORD {
                return Err(PolyhedronError::TooFar { index });
            }
            if points.iter().take(index).any(|q| q == p) {
                return Err(PolyhedronError::RepeatedPoint { index });
            }
        }
        let mut planes = [[0.0f32; 4]; N];
        let mut len = 0;
        let mut volume = false;
        let n = points.len();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let Some((normal, flat)) = Self::hull_face(points, i, j, k) else {
                        continue;
                    };
                    if flat {
                        continue;
                    }
                    volume = true;
                    let used = planes.get(..len).unwrap_or(&[]);
                    let same = |p: &[f32; 4]| {
                        let q = Vec3::new(p[0], p[1], p[2]);
                        math::sum_abs(q - normal) <= SAME_NORMAL
                    };
                    if used.iter().any(same) {
                        continue;
                    }
                    let plane = Self::supporting_plane(points, normal);
                    match planes.get_mut(len) {
                        Some(slot) => *slot = plane,
                        None => return Err(PolyhedronError::TooManyPlanes { capacity: N }),
                    }
                    len += 1;
                }
            }
        }
        if !volume {
            return Err(PolyhedronError::Coplanar);
        }
        Self::from_planes(planes.get(..len).unwrap_or(&[]))
    }

    /// The triple (i, j, k) as a hull face: its outward unit normal, and
    /// whether every point lies on its plane (within rounding); `None` if
    /// the triple is collinear or points lie on both sides.
    ///
    /// The side of point m is the sign of s = n·(pₘ − pᵢ), n = (pⱼ − pᵢ) ×
    /// (pₖ − pᵢ). Each difference is one rounding, each cross component two
    /// more and a subtraction, the dot three: |s − exact| stays below
    /// γ₁₂·‖pⱼ − pᵢ‖₁·‖pₖ − pᵢ‖₁·‖pₘ − pᵢ‖₁, the tolerance used.
    fn hull_face(points: &[Vec3], i: usize, j: usize, k: usize) -> Option<(Vec3, bool)> {
        let (pi, pj, pk) = (*points.get(i)?, *points.get(j)?, *points.get(k)?);
        let (e1, e2) = (pj - pi, pk - pi);
        let n = e1.cross(e2);
        let scale = math::sum_abs(e1) * math::sum_abs(e2);
        // Collinear within rounding: no plane.
        if math::sum_abs(n) <= gamma(6) * scale {
            return None;
        }
        let (mut above, mut below) = (false, false);
        for (m, p) in points.iter().enumerate() {
            if m == i || m == j || m == k {
                continue;
            }
            let q = *p - pi;
            let s = n.dot(q);
            let tolerance = gamma(12) * scale * math::sum_abs(q);
            if s > tolerance {
                above = true;
            } else if s < -tolerance {
                below = true;
            }
            if above && below {
                return None;
            }
        }
        let outward = if above { -n } else { n };
        Some((math::unit_vector::<math::Libm>(outward)?, !above && !below))
    }

    /// The plane with unit normal `n` through the outermost of `points`:
    /// [n, −max(n·p)], each n·p a compensated dot product (within u·|n·p|
    /// plus γ₃²·Σ|nⱼpⱼ| of exact), so every point lies within about half
    /// an ULP of its coordinates of the plane's inner side, and a face
    /// whose dot products are exact (an axis-aligned one) is exact.
    fn supporting_plane(points: &[Vec3], n: Vec3) -> [f32; 4] {
        let mut top = f32::NEG_INFINITY;
        for p in points {
            let h = math::compensated_dot([n.x, n.y, n.z], [p.x, p.y, p.z]);
            if h > top {
                top = h;
            }
        }
        [n.x, n.y, n.z, -top]
    }

    /// Validates one plane and makes its face.
    fn face(p: [f32; 4], index: usize) -> Result<Face, PolyhedronError> {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(PolyhedronError::NotFinite { index });
        }
        let n = Vec3::new(p[0], p[1], p[2]);
        let m = math::max_abs(n);
        if m == 0.0 {
            return Err(PolyhedronError::NormalZero { index });
        }
        // Before the rescaling, which would flush such a component to zero.
        let tiny = |x: f32| x != 0.0 && math::abs(x) * (1.0 / MIN_NORMAL_RATIO) < m;
        if tiny(p[0]) || tiny(p[1]) || tiny(p[2]) {
            return Err(PolyhedronError::NormalSkewed { index });
        }
        // Scaling all four by a power of two is exact and changes neither
        // the half-space nor any t; a subnormal largest coefficient takes
        // two steps (one factor cannot exceed 2¹²⁷).
        let (n, d) = if m < f32::MIN_POSITIVE {
            (n * TWO_TO_64, p[3] * TWO_TO_64)
        } else {
            (n, p[3])
        };
        let s = math::rescale_factor(math::max_abs(n));
        let (n, d) = (n * s, d * s);
        let normal =
            math::unit_vector::<math::Libm>(n).ok_or(PolyhedronError::NormalZero { index })?;
        let offset = d / math::sqrt(n.dot(n));
        if !offset.is_finite() || math::abs(offset) > MAX_COORD {
            return Err(PolyhedronError::TooFar { index });
        }
        Ok(Face {
            coefficients: [n.x, n.y, n.z, d],
            normal,
            offset,
        })
    }

    /// Whether some direction w ≠ 0 has nᵢ·w ≤ 0 for every face (within
    /// [`RECESSION_TOLERANCE`]): the intersection, if not empty, then holds
    /// a half-line. Such a cone of directions, if not just {0}, has an edge
    /// along nᵢ × nⱼ for two faces (or is a whole plane or line, when the
    /// normals span less than space, which the same test finds), so trying
    /// ±nᵢ × nⱼ for every pair decides it.
    fn unbounded(faces: &[Face]) -> bool {
        let mut pair = false;
        for (i, a) in faces.iter().enumerate() {
            for b in faces.iter().skip(i + 1) {
                let Some(w) = math::unit_vector::<math::Libm>(a.normal.cross(b.normal)) else {
                    continue;
                };
                if math::sum_abs(a.normal.cross(b.normal)) <= gamma(4) {
                    continue; // parallel normals: no edge direction
                }
                pair = true;
                for w in [w, -w] {
                    if faces.iter().all(|f| f.normal.dot(w) <= RECESSION_TOLERANCE) {
                        return true;
                    }
                }
            }
        }
        !pair
    }

    /// The bounds of the vertices (triples of planes meeting at a point in
    /// every half-space), each widened by its error bound and rounded
    /// outward; `None` if there is no vertex (the intersection is empty).
    /// If a triple's vertex is ill-determined in f32 (its normals
    /// dependent within rounding, two of them nearly but not exactly
    /// parallel: a sliver's edge), [`Bounds::EVERYTHING`]: such a sliver
    /// has no trustworthy finite bound from its vertices (the queries then
    /// skip the bounds test of step 0). Dependent normals well apart
    /// pairwise (a prism's sides) have no vertex and are skipped.
    ///
    /// The vertex of planes i, j, k is p = −(dᵢ·(nⱼ × nₖ) + dⱼ·(nₖ × nᵢ) +
    /// dₖ·(nᵢ × nⱼ))/det, det = nᵢ·(nⱼ × nₖ), on the unit normals. The
    /// numerator's components and det have errors below γ₆ of their
    /// absolute sums, each cross component counted by the sum of its two
    /// products' magnitudes (which for nearly parallel normals far exceeds
    /// the component); the quotient's error is then (e_num + |p|·e_det)/(|det| −
    /// e_det), doubled for the rounding of the stored unit normals and
    /// offsets. A triple whose det is within its error of zero has no
    /// well-defined vertex and is skipped.
    fn vertex_bounds(faces: &[Face]) -> Option<Bounds> {
        let mut lo = Vec3::INFINITY;
        let mut hi = Vec3::NEG_INFINITY;
        let mut any = false;
        let mut degenerate = false;
        let n = faces.len();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let (Some(a), Some(b), Some(c)) = (faces.get(i), faces.get(j), faces.get(k))
                    else {
                        continue;
                    };
                    let Some((p, e)) = Self::vertex(a, b, c) else {
                        continue;
                    };
                    if !e.is_finite() {
                        // An ill-determined vertex (two nearly parallel
                        // faces, or three whose normals are nearly
                        // coplanar): no finite bound from vertices can be
                        // trusted, unless the approximate point is far
                        // outside another face (a prism's sides meeting
                        // beyond its caps: by the normals' size over their
                        // determinant, far more than this 1/8 of |p|).
                        let slack = math::max_abs(p) * 0.125;
                        let cut = faces.iter().any(|f| f.normal.dot(p) + f.offset > slack);
                        if !cut {
                            degenerate = true;
                        }
                        continue;
                    }
                    let inside = faces.iter().all(|f| {
                        let g = f.normal.dot(p) + f.offset;
                        let slack = math::sum_abs(e)
                            + (math::sum_abs(f.normal * p) + math::abs(f.offset)) * gamma(8);
                        g <= slack
                    });
                    if !inside {
                        continue;
                    }
                    any = true;
                    let (pl, ph) = (p - e, p + e);
                    lo = Vec3::new(
                        math::next_down(min(lo.x, pl.x)),
                        math::next_down(min(lo.y, pl.y)),
                        math::next_down(min(lo.z, pl.z)),
                    );
                    hi = Vec3::new(
                        math::next_up(max(hi.x, ph.x)),
                        math::next_up(max(hi.y, ph.y)),
                        math::next_up(max(hi.z, ph.z)),
                    );
                }
            }
        }
        if degenerate {
            return Some(Bounds::EVERYTHING);
        }
        any.then_some(Bounds { min: lo, max: hi })
    }

    /// The vertex of three faces and a per-component error bound (NaN and
    /// infinite for an ill-determined vertex), or `None` if there is none:
    /// two of the planes parallel, the three through parallel lines, or a
    /// vertex beyond f32.
    fn vertex(a: &Face, b: &Face, c: &Face) -> Option<(Vec3, Vec3)> {
        let (bc, ca, ab) = (
            b.normal.cross(c.normal),
            c.normal.cross(a.normal),
            a.normal.cross(b.normal),
        );
        // The magnitudes the cross products' rounding scales with: for
        // (nearly) parallel normals far above the products themselves.
        let across = |x: Vec3, y: Vec3| {
            let (x, y) = (x.abs(), y.abs());
            Vec3::new(
                x.y * y.z + x.z * y.y,
                x.z * y.x + x.x * y.z,
                x.x * y.y + x.y * y.x,
            )
        };
        let (mbc, mca, mab) = (
            across(b.normal, c.normal),
            across(c.normal, a.normal),
            across(a.normal, b.normal),
        );
        let det = a.normal.dot(bc);
        // Two roundings in each cross component, three in the dot, one
        // more for this bound: γ₆ of Σ|aᵢ|·(across)ᵢ.
        let e_det = gamma(6) * math::sum_abs(a.normal.abs() * mbc) + UNDERFLOW;
        let num = bc * a.offset + ca * b.offset + ab * c.offset;
        if math::abs(det) <= 2.0 * e_det {
            // Dependent within rounding: two parallel planes meet nowhere;
            // otherwise the vertex is ill-determined, and `vertex_bounds`
            // sees an infinite bound at the approximate point (NaN for a
            // zero det: three planes through parallel lines).
            let parallel = |x: Vec3| math::sum_abs(x) <= gamma(4);
            if parallel(bc) || parallel(ca) || parallel(ab) {
                return None;
            }
            // Three normals well apart pairwise but (nearly) coplanar:
            // planes through (nearly) parallel lines, as the sides of a
            // prism, meeting far away or nowhere (exactly parallel lines,
            // det = 0: no vertex); or the apex of a sliver, where they do
            // meet at a vertex. `vertex_bounds` tells them apart by the
            // approximate point (the fuzzer found such an apex dropped).
            let apart = |x: Vec3| math::sum_abs(x) > 1.0 / 1024.0;
            if apart(bc) && apart(ca) && apart(ab) {
                let p = -num / det;
                return p.is_finite().then_some((p, Vec3::INFINITY));
            }
            return Some((Vec3::NAN, Vec3::INFINITY));
        }
        let mag = mbc * math::abs(a.offset) + mca * math::abs(b.offset) + mab * math::abs(c.offset);
        let e_num = mag * gamma(6);
        let p = -num / det;
        let e = (e_num + p.abs() * e_det) / (math::abs(det) - e_det);
        // Doubled, for the stored normals' and offsets' own rounding, and a
        // few ULP of p for the division.
        let e = e * 2.0 + p.abs() * gamma(4);
        (p.is_finite() && e.is_finite()).then_some((p, e))
    }

    /// The number of faces.
    #[inline]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are no faces (never, for a constructed polyhedron: it
    /// has at least four).
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The faces in use.
    #[inline]
    fn faces(&self) -> &[Face] {
        self.faces.get(..self.len).unwrap_or(&[])
    }

    /// Face `i`'s unit outward normal, or `None` past the last face.
    #[inline]
    pub fn normal(&self, i: usize) -> Option<Vec3> {
        self.faces().get(i).map(|f| f.normal)
    }

    /// Face `i`'s plane as `[a, b, c, d]`, the half-space a·x + b·y + c·z +
    /// d ≤ 0 with (a, b, c) the coefficients the queries use (the
    /// constructor's, times a power of two), or `None` past the last face.
    #[inline]
    pub fn plane(&self, i: usize) -> Option<[f32; 4]> {
        self.faces().get(i).map(|f| f.coefficients)
    }

    /// Step 1's origin: for a ray from afar, the point o + τ·v of its line
    /// nearest the centre of the bounds (τ = (c − o)·v, any value would
    /// do), so that the levels are those of a nearby origin and their
    /// rounding errors scale with the polyhedron's size, not with the
    /// distance: at D/r = 10⁶ the bands of step 3 shrink a millionfold.
    /// The point is computed error-free (TwoProduct for τ·vⱼ, TwoSum with
    /// oⱼ) and rounded once: oⱼ′ = s + w with |oⱼ′ − exact| ≤ u·(|oⱼ′| +
    /// |w|). Returns o′, the magnitudes |o′| + |w| that the level's bound
    /// is taken over (γ₇ of them: γ₅ for the level, γ₂ for this point),
    /// and τ. A ray within 4 sizes of the centre is not moved.
    #[inline]
    fn shifted_origin(&self, ray: &Ray) -> (Vec3, Vec3, f32) {
        let (o, v) = (ray.origin(), ray.direction());
        let (lo, hi) = (self.bounds.min, self.bounds.max);
        let c = (lo + hi) * 0.5;
        let size = math::max_abs(hi - lo);
        let tau = (c - o).dot(v);
        // (τ is finite: origin and bounds are within MAX_COORD.)
        if math::abs(tau) <= 4.0 * size || tau.is_nan() {
            return (o, o.abs(), 0.0);
        }
        let (o, v) = (o.to_array(), v.to_array());
        let mut moved = [0.0; 3];
        let mut mag = [0.0; 3];
        for j in 0..3 {
            let (p, pe) = math::two_product(tau, v[j]);
            let (s, se) = math::two_sum(o[j], p);
            let w = se + pe;
            moved[j] = s + w;
            mag[j] = math::abs(moved[j]) + math::abs(w);
        }
        (Vec3::from(moved), Vec3::from(mag), tau)
    }

    /// Step 1 for one face: v, g, their bounds, and Σ|nⱼvⱼ|. `ao` holds
    /// the magnitudes of the origin's coordinates (and of their own
    /// error, see [`Self::shifted_origin`]), over which g's bound is γ₇.
    #[inline]
    fn fast_levels(f: &Face, o: Vec3, v: Vec3, ao: Vec3, av: Vec3) -> (f32, f32, f32, f32, f32) {
        let [a, b, c, d] = f.coefficients;
        let vd = a * v.x + b * v.y + c * v.z;
        let g = a * o.x + b * o.y + c * o.z + d;
        let (aa, ab, ac) = (math::abs(a), math::abs(b), math::abs(c));
        let sv = aa * av.x + ab * av.y + ac * av.z;
        let ev = gamma(4) * sv + UNDERFLOW;
        let eg = gamma(7) * (aa * ao.x + ab * ao.y + ac * ao.z + math::abs(d)) + UNDERFLOW;
        (vd, g, ev, eg, sv)
    }

    /// Steps 1–3 on every face, in plain f32; `None` for a certain miss.
    /// (The bands are not kept: step 4 recomputes the few it needs, which
    /// keeps this loop free of stores.)
    #[inline]
    fn clip_fast(&self, ray: &Ray) -> Option<Clip> {
        let v = ray.direction();
        let (o, ao, shift) = self.shifted_origin(ray);
        let av = v.abs();
        let mut clip = Clip::EMPTY;
        clip.shift = shift;
        for (i, f) in self.faces().iter().enumerate() {
            // 1. The levels and their rounding bounds.
            let (vd, g, ev, eg, sv) = Self::fast_levels(f, o, v, ao, av);
            // 2. The crossing, or the parallel face.
            if let Some((t, e)) = crossing(g, vd, eg, ev) {
                let entering = vd < 0.0;
                clip.add(i, t, e, entering);
                // Already certainly empty: the rest cannot help.
                if clip.near_lo > clip.far_hi {
                    return None;
                }
            } else if sv == 0.0 && g > eg {
                // Every product exactly zero: |v| ≤ 3·2⁻¹⁵⁰, parallel, and
                // the origin is certainly outside.
                return None;
            } else if sv != 0.0 || g >= -eg {
                // A face of unknown sign: step 3 cannot decide, but a
                // certain miss of the others is still a miss.
                clip.unknown = true;
            }
        }
        Some(clip)
    }

    /// Step 4: every face with its level and rate evaluated exactly and
    /// rounded to pairs within 5u² of themselves, and the entering and
    /// exiting faces decided exactly (to within about 2⁻⁴² relative of the
    /// compared products), or `None` for a miss.
    #[cold]
    #[inline(never)]
    fn clip_accurate(&self, ray: &Ray, fast: &Clip) -> Option<(usize, usize)> {
        let (o, v) = (ray.origin(), ray.direction());
        // The fast pass's values again, bit for bit.
        let (so, ao, _) = self.shifted_origin(ray);
        let av = v.abs();
        let mut levels = [Level::ZERO; N];
        let (mut near, mut far): (Option<usize>, Option<usize>) = (None, None);
        for (i, f) in self.faces().iter().enumerate() {
            let [a, b, c, d] = f.coefficients;
            let (vd, g, ev, eg, _) = Self::fast_levels(f, so, v, ao, av);
            if let Some((t, e)) = crossing(g, vd, eg, ev) {
                let entering = vd < 0.0;
                // A face the fast pass put certainly below the largest
                // entry (above the smallest exit) cannot be either.
                let out = if entering {
                    t + e < fast.near_lo
                } else {
                    t - e > fast.far_hi
                };
                if out {
                    continue;
                }
            }
            let (vp, ev) = exact_level([a, b, c], [v.x, v.y, v.z]);
            let (gp, eg) = exact_level([a, b, c, d], [o.x, o.y, o.z, 1.0]);
            // The pair rounded to one f32 adds u of it.
            let (vr, gr) = (vp.0 + vp.1, gp.0 + gp.1);
            let (evr, egr) = (ev + gamma(1) * math::abs(vr), eg + gamma(1) * math::abs(gr));
            let Some((t, e)) = crossing(gr, vr, egr, evr) else {
                // |v| within underflow of zero: parallel, and the origin's
                // side decides.
                if gr > egr {
                    return None;
                }
                continue;
            };
            let here = Level {
                g: gp,
                v: vp,
                eg,
                ev,
                t,
                e,
            };
            // The tournament: bands apart decide by t, overlapping bands by
            // the exact order; ties keep the earlier face.
            let entering = vr < 0.0;
            let best = if entering { near } else { far };
            let replace = match best.and_then(|k| levels.get(k)) {
                None => true,
                Some(other) => {
                    let ahead = if math::abs(t - other.t) > e + other.e {
                        if t > other.t {
                            1
                        } else {
                            -1
                        }
                    } else {
                        order(other, &here)
                    };
                    if entering {
                        ahead > 0
                    } else {
                        ahead < 0
                    }
                }
            };
            if let Some(slot) = levels.get_mut(i) {
                *slot = here;
            }
            if replace {
                if entering {
                    near = Some(i);
                } else {
                    far = Some(i);
                }
            }
        }
        let (i, j) = (near?, far?);
        let (a, b) = (levels.get(i)?, levels.get(j)?);
        // The entry after the exit: empty.
        let apart = math::abs(a.t - b.t) > a.e + b.e;
        let empty = if apart { a.t > b.t } else { order(a, b) < 0 };
        (!empty).then_some((i, j))
    }

    /// Steps 0–4: the entering and exiting faces, or `None` for a miss in
    /// `range`.
    /// With `need_exit` false the exiting face may be the fast pass's best
    /// guess (the closest hit of a ray from outside needs only the entry).
    #[inline]
    fn clip(&self, ray: &Ray, range: Interval, need_exit: bool) -> Option<(usize, usize)> {
        // Step 0: the bounds' conservative slab test.
        if self.bounds.misses(ray, range) {
            return None;
        }
        let fast = self.clip_fast(ray)?;
        let (i, j) = match fast.verdict(range, need_exit) {
            Verdict::Miss => return None,
            Verdict::Hit(c) => (c.near_face, c.far_face),
            Verdict::Unsure => self.clip_accurate(ray, &fast)?,
        };
        // A bounded polyhedron always has an entering and an exiting face
        // for a line (its normals surround the origin by more than the
        // parallel threshold), so this refuses nothing valid.
        (i < self.len && j < self.len).then_some((i, j))
    }

    /// Step 5: face i's crossing, its level and rate within a rounding each.
    #[inline]
    fn crossing_on(&self, ray: &Ray, i: usize) -> f32 {
        let Some(f) = self.faces().get(i) else {
            return f32::NAN;
        };
        let (o, v) = (ray.origin(), ray.direction());
        let [a, b, c, d] = f.coefficients;
        (-accurate_dot([a, b, c, d], [o.x, o.y, o.z, 1.0]))
            / accurate_dot([a, b, c], [v.x, v.y, v.z])
    }

    /// Steps 0–5 for both ends: the entering face (decided without the
    /// exit's), its crossing, and the exiting face (decided with it, when
    /// `exit` asks) with its crossing, never before the entry's (a line
    /// through an edge, where rounding would put it there, gets a zero
    /// length). The closest hit and the span share this, so they agree.
    #[inline]
    fn ends(&self, ray: &Ray, range: Interval, exit: bool) -> Option<(usize, f32, usize, f32)> {
        let (near, far) = self.clip(ray, range, false)?;
        let t0 = self.crossing_on(ray, near);
        if !exit {
            return Some((near, t0, far, f32::NAN));
        }
        // The exit face decided exactly (the first pass may have guessed
        // it); in a tie band where that pass finds no interval, the guess.
        let far = self.clip(ray, range, true).map_or(far, |(_, f)| f);
        let t1 = self.crossing_on(ray, far);
        let t1 = if t1 < t0 { t0 } else { t1 };
        Some((near, t0, far, t1))
    }

    /// Steps 5 and 6 for the closest hit: (t, face, entering).
    #[inline]
    fn closest(&self, ray: &Ray, range: Interval) -> Option<(f32, usize, bool)> {
        let (near, t0, _, _) = self.ends(ray, range, false)?;
        if range.contains(t0) {
            return Some((t0, near, true));
        }
        // The exit is wanted (a ray starting inside).
        let (_, _, far, t1) = self.ends(ray, range, true)?;
        range.contains(t1).then_some((t1, far, false))
    }

    /// Step 6: the hit at `t` on face `i`. The bound on the distance of
    /// p = `ray.at(t)` from the face's plane: |fl(N·p + d)| plus the
    /// rounding of that evaluation (γ₄ of Σ|Nⱼpⱼ| + |d|, and [`UNDERFLOW`])
    /// plus the rounding of the stored unit N and offset against the exact
    /// plane (3u of the same), the sum inflated by (1 + γ₃) for its own
    /// roundings.
    #[inline]
    fn hit_at(&self, ray: &Ray, t: f32, i: usize, entering: bool) -> PolyhedronHit {
        let f = self.faces().get(i).copied().unwrap_or(Face::ZERO);
        let p = ray.at(t);
        let g = f.normal.dot(p) + f.offset;
        let scale = math::sum_abs(f.normal * p) + math::abs(f.offset);
        let error = (math::abs(g) + scale * gamma(7) + UNDERFLOW) * (1.0 + gamma(3));
        PolyhedronHit {
            hit: Hit {
                t,
                normal: f.normal,
                error,
                entering,
            },
            face: i,
        }
    }

    /// The closest hit and the face it is on: the entering face's crossing,
    /// or for a ray starting inside the exiting face's.
    #[inline]
    pub fn closest_face_hit(&self, ray: &Ray, range: Interval) -> Option<PolyhedronHit> {
        let (t, i, entering) = self.closest(ray, range)?;
        Some(self.hit_at(ray, t, i, entering))
    }

    /// Where the ray's whole line is inside the polyhedron, with the
    /// entering and the exiting face, if that segment meets `range` (its
    /// ends are not clipped to it). Both ends are step 5's crossings; if
    /// rounding puts the exit before the entry (a line through an edge),
    /// the span has zero length at the entry.
    pub fn span(&self, ray: &Ray, range: Interval) -> Option<PolyhedronSpan> {
        let (near, t0, far, t1) = self.ends(ray, range, true)?;
        if !range.overlaps(t0, t1) {
            return None;
        }
        Some(PolyhedronSpan {
            enter: self.hit_at(ray, t0, near, true),
            exit: self.hit_at(ray, t1, far, false),
        })
    }

    /// The notes' loop in plain f32, `naive` in the report: per face, on the
    /// unit normal and offset, g = N·o + d and v = N·V; a parallel face
    /// (v = 0) with g > 0 rejects, otherwise t = −g/v raises t_near
    /// (v < 0) or lowers t_far (v > 0); then t_near ≤ t_far decides. No
    /// care for rounding or NaN; the hit's normal and bound are as in the
    /// robust form.
    pub fn closest_hit_naive(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (o, v) = (ray.origin(), ray.direction());
        let (mut near, mut near_face) = (f32::NEG_INFINITY, 0);
        let (mut far, mut far_face) = (f32::INFINITY, 0);
        for (i, f) in self.faces().iter().enumerate() {
            let g = f.normal.dot(o) + f.offset;
            let vd = f.normal.dot(v);
            if vd == 0.0 {
                if g > 0.0 {
                    return None;
                }
                continue;
            }
            let t = -g / vd;
            if vd < 0.0 {
                if t > near {
                    near = t;
                    near_face = i;
                }
            } else if t < far {
                far = t;
                far_face = i;
            }
        }
        if near > far {
            return None;
        }
        if range.contains(near) {
            Some(self.hit_at(ray, near, near_face, true).hit)
        } else if range.contains(far) {
            Some(self.hit_at(ray, far, far_face, false).hit)
        } else {
            None
        }
    }
}

/// The smaller of two, by comparison (no libm `fminf`).
#[inline]
fn min(a: f32, b: f32) -> f32 {
    if b < a {
        b
    } else {
        a
    }
}

/// The larger of two, by comparison.
#[inline]
fn max(a: f32, b: f32) -> f32 {
    if b > a {
        b
    } else {
        a
    }
}

impl<const N: usize> Surface for ConvexPolyhedron<N> {
    /// The robust closest hit (steps 1–6): the entering face's crossing, or
    /// for a ray starting inside the exiting face's. Whether the ray's line
    /// meets the closed polyhedron is decided exactly (to within about
    /// 2⁻⁴² relative, ties hit; faces within underflow of parallel to the
    /// ray aside).
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        self.closest_face_hit(ray, range).map(|h| h.hit)
    }

    /// The same decision as [`Surface::closest_hit`], without the normal and
    /// the bound.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.closest(ray, range).is_some()
    }

    /// The bounds of the vertices, computed by the constructor (each vertex
    /// widened by its error bound and rounded outward), or
    /// [`Bounds::EVERYTHING`] for a sliver whose vertices f32 cannot
    /// determine.
    fn bounds(&self) -> Bounds {
        self.bounds
    }
}

impl<const N: usize> Solid for ConvexPolyhedron<N> {
    /// At most one span, [`ConvexPolyhedron::span`]'s.
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        out.clear();
        match self.span(ray, range) {
            Some(s) => out.push(Span {
                enter: s.enter.hit,
                exit: s.exit.hit,
            }),
            None => Ok(()),
        }
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

#[cfg(feature = "defmt")]
impl<const N: usize> defmt::Format for ConvexPolyhedron<N> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(
            f,
            "ConvexPolyhedron {{ faces: {=usize}, bounds: {} }}",
            self.len,
            self.bounds
        )
    }
}
