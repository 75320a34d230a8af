//! The axis-aligned box `min ≤ p ≤ max` (notes, slide 13), by slabs.
//!
//! A box is the intersection of three slabs `minᵢ ≤ pᵢ ≤ maxᵢ`. Along the ray
//! o + t·d each slab is the t interval between its two face planes, at
//! `(face − oᵢ)/dᵢ`; the ray meets the box where the three intervals overlap,
//! from the largest entry to the smallest exit (Kay and Kajiya 1986).
//!
//! Two intersectors, both public so that the report can set them side by side:
//!
//! - [`Aabb::closest_hit_naive`] (`naive` in the report): the notes' form,
//!   t₀ = (minᵢ − oᵢ)/dᵢ and the far face one addition away,
//!   t₁ = t₀ + (maxᵢ − minᵢ)/dᵢ, ordered by a comparison, in plain f32.
//!   A zero direction component turns `0·∞` into NaN, which the comparisons
//!   then silently drop or keep depending on where it lands; rounding can
//!   reject a ray through an edge.
//! - [`Aabb::closest_hit`] (`robust`, the default), step by step:
//!
//! 1. The reciprocal direction `1/dᵢ` (±∞ for dᵢ = ±0), and per axis the
//!    entry face (minᵢ if dᵢ ≥ +0, maxᵢ if dᵢ ≤ −0, chosen by the sign bit,
//!    so −0 picks the faces that −∞ orders correctly) and the exit face.
//! 2. Per axis `t = (face − oᵢ)·(1/dᵢ)`. The only NaN is `0·∞`, an origin on
//!    a face plane with dᵢ = ±0: the ray lies in the plane of that face,
//!    inside the closed slab for every t, so the slab constrains nothing.
//!    (For a non-zero dᵢ below 2⁻¹²⁸, whose reciprocal overflows, the two
//!    crossings are divided instead: face − oᵢ may be as tiny as dᵢ.)
//! 3. The largest entry and the smallest exit, reduced by comparisons that
//!    are false for NaN, so a NaN is discarded and never decides the result
//!    (Williams, Barrus, Morley and Shirley 2005). No `f32::min`/`max`: those
//!    are libm calls on Cortex-M, and their choice between −0 and +0 varies.
//! 4. The conservative interval. "Conservative" is for the ray's own line,
//!    o + t·d with the f32 origin and unit direction the [`Ray`] holds: the
//!    line every other query on the same `Ray` (the shapes a box bounds)
//!    sees. Each t of step 2 carries three roundings (difference,
//!    reciprocal, product), a relative error below γ₃; the entry is lowered
//!    and the exit raised by γ₄·|t| (γ₃ and the widening's own rounding). This is Ize's (2013) 1 + 2γ₃ on t_far, made symmetric and
//!    valid for negative t. A widened interval that is empty or outside the
//!    range is a certain miss. The two ends are also weighed together: if
//!    far − near, computed, exceeds γ₃·(|near| + |far|) (with room for the
//!    test's own roundings) the exact ends are in order, a certain hit; if
//!    near − far does, a certain miss. That leaves step 5 a band three
//!    quarters as wide as widening each end alone would.
//! 5. Between the two (a ray within a few ULP of an edge or a corner), each
//!    pair (entry of axis i, exit of axis j) that step 4 could not decide
//!    is decided exactly, as a comparison of error-free products (TwoSum
//!    for the differences, TwoProduct for the cross-multiplication by the
//!    direction components): usually one pair, at a corner two or three.
//!    A filter comes first: with the differences exact, products rounded
//!    once each are within u·(|p₁| + |p₂|) of the exact comparison, which
//!    settles all but the rays within about u·|t| of the edge; only those
//!    pay for TwoProduct. This step is out of line (`#[cold]`): below
//!    D/r = 10⁴ almost no ray reaches it.
//!    So a ray whose line meets the closed box is never rejected, and none
//!    that misses it is accepted. Against the user's unnormalised direction
//!    (the reference's input) what is left is `Ray::new`'s rounding of the
//!    direction (≤ 3u per component), which at D/r = 10⁶ can move the line
//!    across an edge on rays the conditioning test calls ill-conditioned.
//! 6. The reported t: the box test's slab t is a culling value, three
//!    roundings off. The crossing is recomputed on the chosen face's plane
//!    as `(face − oᵢ)/dᵢ`, a division rather than a product with the
//!    reciprocal: two roundings instead of three, about one ULP less
//!    (p99 well under 4 ULP against the reference, see `tests/boxes.rs`).
//! 7. The hit: the entry if it lies in the query's range, else the exit (a
//!    ray starting inside), with the face's normal and a bound on the
//!    distance of `ray.at(t)` from that face's rectangle.
//!
//! **Faces, edges and corners.** The entry face is the axis of the largest
//! entry t; when two or three axes give the same computed value (a ray
//! through an edge or corner), the first of x, y, z wins. The exit face
//! likewise is the first axis with the smallest exit t. A ray starting
//! inside reports the exit face.
//!
//! **The notes' trick t₁ = t₀ + 1/x_v.** For the unit cube the far face is
//! one addition away. For a general box it is t₀ + sizeᵢ·(1/dᵢ): a
//! multiplication and an addition, the same count as the direct
//! (maxᵢ − oᵢ)·(1/dᵢ), with one more rounding (the stored size) and a far t
//! that inherits t₀'s error. It does not pay here, and the report's `naive`
//! row (which uses it) measures what it gives.
//!
//! **Flat boxes** (minᵢ = maxᵢ on an axis: a rectangle, the bounds of a
//! planar shape) are accepted. A ray through one enters and leaves at the
//! same t (a span of zero length); a ray in its plane meets it along a
//! segment, entering through an edge.

use crate::hit::{Full, Hit, Span, SpanSink};
use crate::math::{self, gamma};
use crate::ray::{Interval, Ray, MAX_COORD};
use crate::shape::{Bounds, Solid, Surface};
use glam::Vec3;

/// The axis-aligned box `min ≤ p ≤ max`, a solid (24 bytes).
///
/// ```
/// use rayhit::{Aabb, Interval, Ray, Surface, glam::Vec3};
/// let crate_ = Aabb::new(Vec3::new(-1.0, -1.0, 4.0), Vec3::new(1.0, 1.0, 6.0)).unwrap();
/// let ray = Ray::new(Vec3::ZERO, Vec3::Z).unwrap();
/// let hit = crate_.closest_hit(&ray, Interval::POSITIVE).unwrap();
/// assert_eq!((hit.t, hit.normal, hit.entering), (4.0, -Vec3::Z, true));
/// // From inside, the exit face.
/// let inside = Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::X).unwrap();
/// let exit = crate_.closest_hit(&inside, Interval::POSITIVE).unwrap();
/// assert_eq!((exit.t, exit.normal, exit.entering), (1.0, Vec3::X, false));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    min: Vec3,
    max: Vec3,
}

/// Why [`Aabb::new`] refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AabbError {
    /// A component of `min` is NaN or infinite.
    MinNotFinite,
    /// A component of `max` is NaN or infinite.
    MaxNotFinite,
    /// A component of `min` or `max` exceeds [`MAX_COORD`] in magnitude.
    TooFar,
    /// `min` exceeds `max` on some axis.
    Inverted,
}

impl core::fmt::Display for AabbError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            AabbError::MinNotFinite => "box min corner is not finite",
            AabbError::MaxNotFinite => "box max corner is not finite",
            AabbError::TooFar => "box corner exceeds MAX_COORD",
            AabbError::Inverted => "box min exceeds max on an axis",
        })
    }
}

impl core::error::Error for AabbError {}

/// Step 4's widening of a slab t computed with the reciprocal: γ₃ for its
/// three roundings, and one more u for the widening's own (the product
/// |t|·g is within u of its 4u, the sum within u of the result:
/// t̂(1 − γ₄(1 − u))(1 + u) ≤ t̂(1 − γ₃) for t̂ > 0, and likewise below 0).
const WIDEN_FAST: f32 = gamma(4);

/// Step 4's certain hit and certain miss, which weigh the two ends of the
/// slab interval together: γ₃ for the three roundings of each end, times
/// 1 + 2⁻¹⁸ (rounded up) for the test's own three roundings. If the computed
/// |far − near| is at least this times the computed |near| + |far|, the
/// exact ends are ordered the same way: the exact |far − near| is at least
/// (1 − u)²/(1 + u)·(1 + 2⁻¹⁸)·γ₃·(|near| + |far|) ≥ γ₃·(|near| + |far|),
/// which the ends' errors cannot close. The band left to step 5 is three
/// quarters of the one that widening each end by γ₄ alone leaves (at
/// D/r = 10⁶, 35% of the report's rays reach step 5 instead of 44%).
const WIDEN_GAP: f32 = math::next_up(gamma(3) * (1.0 + 1.0 / 262_144.0));

/// Step 7's inflation of the summed distance terms, 1 + γ₄ (a constant,
/// so that it is folded at compile time).
const HIT_INFLATE: f32 = 1.0 + gamma(4);

/// The slab interval along a ray: the largest entry, the smallest exit, and
/// the axes they come from.
#[derive(Clone, Copy, Debug)]
struct Slabs {
    near: f32,
    near_axis: usize,
    far: f32,
    far_axis: usize,
}

impl Slabs {
    /// Step 3: the largest of the entries and the smallest of the exits, NaN
    /// discarded (a comparison with NaN is false), ties to the first axis.
    #[inline]
    fn reduce(entry: [f32; 3], exit: [f32; 3]) -> Slabs {
        let mut s = Slabs {
            near: f32::NEG_INFINITY,
            near_axis: 0,
            far: f32::INFINITY,
            far_axis: 0,
        };
        for i in 0..3 {
            if entry[i] > s.near {
                s.near = entry[i];
                s.near_axis = i;
            }
            if exit[i] < s.far {
                s.far = exit[i];
                s.far_axis = i;
            }
        }
        s
    }
}

/// Whether the interval [lo, hi] is non-empty and meets the range. A NaN
/// end (the widening of an infinite t) makes it empty.
#[inline]
fn meets(lo: f32, hi: f32, range: Interval) -> bool {
    lo <= hi && range.overlaps(lo, hi)
}

/// t lowered by `g·|t|` (an infinite t gives NaN, which the callers' `<=`
/// treats as empty: an entry at +∞ or an exit at −∞ is a miss anyway).
#[inline]
fn lower(t: f32, g: f32) -> f32 {
    t - math::abs(t) * g
}

/// t raised by `g·|t|`.
#[inline]
fn raise(t: f32, g: f32) -> f32 {
    t + math::abs(t) * g
}

/// How far x lies outside [lo, hi] (0 inside), each difference rounded once.
#[inline]
fn excess(x: f32, lo: f32, hi: f32) -> f32 {
    if x < lo {
        lo - x
    } else if x > hi {
        x - hi
    } else {
        0.0
    }
}

/// Component `i` of `v` (0, 1, anything else: 2): an axis chosen at run
/// time, read without a bounds check that could panic.
#[inline]
fn at(v: [f32; 3], i: usize) -> f32 {
    match i {
        0 => v[0],
        1 => v[1],
        _ => v[2],
    }
}

/// The unit vector of axis `i` with the given sign.
#[inline]
fn axis_normal(i: usize, positive: bool) -> Vec3 {
    let s = if positive { 1.0 } else { -1.0 };
    match i {
        0 => Vec3::new(s, 0.0, 0.0),
        1 => Vec3::new(0.0, s, 0.0),
        _ => Vec3::new(0.0, 0.0, s),
    }
}

impl Aabb {
    /// The box with corners `min` and `max`.
    ///
    /// Errors: a non-finite corner (named), a coordinate beyond
    /// [`MAX_COORD`], or `min > max` on an axis. `min == max` on an axis (a
    /// flat box) is accepted.
    ///
    /// ```
    /// use rayhit::{Aabb, AabbError, glam::Vec3};
    /// assert_eq!(Aabb::new(Vec3::ONE, Vec3::ZERO), Err(AabbError::Inverted));
    /// assert_eq!(
    ///     Aabb::new(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ONE),
    ///     Err(AabbError::MinNotFinite)
    /// );
    /// // A rectangle in the plane z = 2 is a (flat) box.
    /// let flat = Aabb::new(Vec3::new(0.0, 0.0, 2.0), Vec3::new(1.0, 1.0, 2.0)).unwrap();
    /// assert_eq!(flat.min().z, flat.max().z);
    /// ```
    pub fn new(min: Vec3, max: Vec3) -> Result<Aabb, AabbError> {
        if !min.is_finite() {
            return Err(AabbError::MinNotFinite);
        }
        if !max.is_finite() {
            return Err(AabbError::MaxNotFinite);
        }
        if math::max_abs(min) > MAX_COORD || math::max_abs(max) > MAX_COORD {
            return Err(AabbError::TooFar);
        }
        if min.x > max.x || min.y > max.y || min.z > max.z {
            return Err(AabbError::Inverted);
        }
        Ok(Aabb { min, max })
    }

    /// The lower corner.
    #[inline]
    pub fn min(&self) -> Vec3 {
        self.min
    }

    /// The upper corner.
    #[inline]
    pub fn max(&self) -> Vec3 {
        self.max
    }

    /// Step 1: per axis the entry and exit face coordinates, by the sign bit
    /// of the direction (so dᵢ = −0 takes maxᵢ as its entry, as −∞ orders).
    #[inline]
    fn faces(&self, d: Vec3) -> ([f32; 3], [f32; 3]) {
        let (lo, hi, d) = (self.min.to_array(), self.max.to_array(), d.to_array());
        let mut entry = lo;
        let mut exit = hi;
        for i in 0..3 {
            if d[i].is_sign_negative() {
                entry[i] = hi[i];
                exit[i] = lo[i];
            }
        }
        (entry, exit)
    }

    /// Steps 1–5: the slab interval, or `None` when it is empty (or, given
    /// `range`, certainly outside it). The interval's ends are the step-2
    /// values, unwidened.
    #[inline]
    fn slabs(&self, ray: &Ray, range: Interval) -> Option<Slabs> {
        let (o, d) = (ray.origin().to_array(), ray.direction().to_array());
        let (entry, exit) = self.faces(ray.direction());
        // 1–2. The reciprocal and the six plane crossings.
        let mut tn = [0.0; 3];
        let mut tf = [0.0; 3];
        for i in 0..3 {
            let inv = 1.0 / d[i];
            tn[i] = (entry[i] - o[i]) * inv;
            tf[i] = (exit[i] - o[i]) * inv;
        }
        // A non-zero dᵢ below the normal range can have an infinite
        // reciprocal, and the product then says ±∞ (or NaN, for an origin
        // on the face) where a face − oᵢ as tiny as dᵢ crosses at a finite t
        // (the fuzzer found both): divide instead, two roundings, within γ₃
        // too. Only a true dᵢ = ±0 leaves ±∞ and NaN to step 3. Tested once
        // on the bits, off the common path.
        let subnormal = |x: f32| (x.to_bits() & 0x7fff_ffff).wrapping_sub(1) < 0x007f_ffff;
        if subnormal(d[0]) | subnormal(d[1]) | subnormal(d[2]) {
            Self::divide_subnormal(o, d, entry, exit, &mut tn, &mut tf);
        }
        // 3.
        let s = Slabs::reduce(tn, tf);
        // 4. Certain miss: the widened interval is empty or outside the
        //    range, or its ends are certainly in the wrong order (the ends'
        //    difference beyond their summed error bound, see `WIDEN_GAP`).
        let (lo, hi) = (lower(s.near, WIDEN_FAST), raise(s.far, WIDEN_FAST));
        let gap = s.far - s.near;
        let slack = (math::abs(s.near) + math::abs(s.far)) * WIDEN_GAP;
        if !meets(lo, hi, range) || gap < -slack {
            return None;
        }
        // Certain hit: the ends certainly in order. (A NaN gap, from
        // infinite ends, decides neither and goes to step 5.)
        if gap >= slack {
            return Some(s);
        }
        // 5. Too close to call: out of line (`#[cold]`), so that the common
        //    path keeps its registers and its code compact.
        if Self::close_call(o, d, entry, exit, tn, tf, s.near_axis, s.far_axis) {
            Some(s)
        } else {
            None
        }
    }

    /// Step 5 (a ray within a few ULP of an edge or a corner, where step 4
    /// could not decide): decide exactly each pair (entry i, exit j) that
    /// step 4 left open, the binding pair (near axis `n`, far axis `f`)
    /// first, so that most misses fail at once. An entry certainly below the
    /// largest, or an exit certainly above the smallest, needs no pair of its
    /// own: entryᵢ ≤ entry_n ≤ exitⱼ follows from the near pair. A pair with
    /// a zero direction component needs none either: that slab holds the
    /// whole line or none of it, and step 4 has decided which.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn close_call(
        o: [f32; 3],
        d: [f32; 3],
        entry: [f32; 3],
        exit: [f32; 3],
        tn: [f32; 3],
        tf: [f32; 3],
        n: usize,
        f: usize,
    ) -> bool {
        // The binding pair: step 4 found it open (else no call).
        if n != f
            && at(d, n) != 0.0
            && at(d, f) != 0.0
            && !Self::le_exactly(
                at(entry, n),
                at(o, n),
                at(d, n),
                at(exit, f),
                at(o, f),
                at(d, f),
            )
        {
            return false;
        }
        // Step 4's widened ends: entries raised, exits lowered.
        let up = tn.map(|t| raise(t, WIDEN_FAST));
        let down = tf.map(|t| lower(t, WIDEN_FAST));
        let (near_down, far_up) = (lower(at(tn, n), WIDEN_FAST), raise(at(tf, f), WIDEN_FAST));
        for i in 0..3 {
            // Entry i certainly at most the largest: covered by (n, j).
            if d[i] == 0.0 || (i != n && up[i] <= near_down) {
                continue;
            }
            for j in 0..3 {
                if i == j
                    || (i, j) == (n, f)
                    || d[j] == 0.0
                    || up[i] <= down[j]
                    || (j != f && far_up <= down[j])
                {
                    continue;
                }
                if !Self::le_exactly(entry[i], o[i], d[i], exit[j], o[j], d[j]) {
                    return false;
                }
            }
        }
        true
    }

    /// Step 2 again, by division, for the axes whose direction component is
    /// subnormal (see `slabs`).
    #[cold]
    #[inline(never)]
    fn divide_subnormal(
        o: [f32; 3],
        d: [f32; 3],
        entry: [f32; 3],
        exit: [f32; 3],
        tn: &mut [f32; 3],
        tf: &mut [f32; 3],
    ) {
        for i in 0..3 {
            if math::abs(d[i]) < f32::MIN_POSITIVE && d[i] != 0.0 {
                tn[i] = (entry[i] - o[i]) / d[i];
                tf[i] = (exit[i] - o[i]) / d[i];
            }
        }
    }

    /// Whether the entry eᵢ of axis i is at most the exit xⱼ of axis j,
    /// decided exactly for the ray's line: (eᵢ − oᵢ)/dᵢ ≤ (xⱼ − oⱼ)/dⱼ multiplied
    /// through by |dᵢ|·|dⱼ| > 0 into (eᵢ − oᵢ)·sign(dᵢ)·|dⱼ| ≤
    /// (xⱼ − oⱼ)·sign(dⱼ)·|dᵢ|, each difference split exactly by TwoSum and
    /// each product by TwoProduct, the sign taken from the compensated sum
    /// (wrong only if the two sides agree to within about u², a tie the
    /// closed box counts as a hit anyway). A product small enough that
    /// TwoProduct could underflow answers "yes", the conservative side.
    /// Before TwoProduct, a filter with the products rounded once settles
    /// every pair whose two sides differ by more than about u relative (the
    /// same answer, as the sign is then certain), so that only pairs within
    /// about u·|t| of a tie pay for the splits.
    #[inline(never)]
    fn le_exactly(ei: f32, oi: f32, di: f32, xj: f32, oj: f32, dj: f32) -> bool {
        // TwoProduct of a difference (≤ 2⁴¹) and a direction component
        // (≤ 1) is exact while the product stays above 2⁻¹⁰⁰.
        const TINY: f32 = 7.888_609e-31;
        // u·(1 + 2⁻¹⁸): the filter's relative bound with room for its own
        // rounding; 2⁻¹²⁰ covers underflowed products.
        const FILTER: f32 = 5.960_487e-8;
        const SLACK: f32 = 7.523_164e-37;
        let mi = if di < 0.0 {
            -math::abs(dj)
        } else {
            math::abs(dj)
        };
        let mj = if dj < 0.0 {
            -math::abs(di)
        } else {
            math::abs(di)
        };
        // The differences exactly: eᵢ − oᵢ = h1 + l1, xⱼ − oⱼ = h2 + l2.
        let (h1, l1) = math::two_sum(ei, -oi);
        let (h2, l2) = math::two_sum(xj, -oj);
        // A filter first: the products rounded once each, the rest of the
        // sum tiny. Its error is below u·(|q1| + |q2|)(1 + 9u) + 2u·|dd| (and
        // a few underflow halves of 2⁻¹⁴⁹, below the absolute slack), so a
        // |dd| above the bound has the sign of the exact value. This decides
        // all but the rays within about u·|t| of the edge.
        let (q1, q2) = (h1 * mi, h2 * mj);
        let tiny = |p: f32| p != 0.0 && math::abs(p) < TINY;
        if tiny(q1) || tiny(q2) {
            return true;
        }
        let dd = (q1 - q2) + (l1 * mi - l2 * mj);
        if math::abs(dd) > (math::abs(q1) + math::abs(q2)) * FILTER + SLACK {
            return dd < 0.0;
        }
        let (p1, e1) = math::two_product(h1, mi);
        let (p2, e2) = math::two_product(h2, mj);
        let (t1, t2) = (e1 + l1 * mi, e2 + l2 * mj);
        let (s, e) = math::two_sum(p1, -p2);
        s + (e + (t1 - t2)) <= 0.0
    }

    /// Step 6: the crossing with the entry (`entering`) or exit face of axis
    /// `i`, recomputed on its plane by a division.
    #[inline]
    fn crossing_on(&self, ray: &Ray, i: usize, entering: bool) -> f32 {
        let (o, d) = (
            at(ray.origin().to_array(), i),
            at(ray.direction().to_array(), i),
        );
        let on_max = d.is_sign_negative() == entering;
        let face = if on_max {
            at(self.max.to_array(), i)
        } else {
            at(self.min.to_array(), i)
        };
        (face - o) / d
    }

    /// Steps 6–7 without the hit's normal and bound: the t, the axis and
    /// whether the ray enters, for the first crossing in `range`.
    // Out of line: inlined into a caller's loop, the whole test competes
    // for its registers and measured slower.
    #[inline(never)]
    fn crossing(&self, ray: &Ray, range: Interval) -> Option<(f32, usize, bool)> {
        let s = self.slabs(ray, range)?;
        let enter = self.crossing_on(ray, s.near_axis, true);
        if range.contains(enter) {
            return Some((enter, s.near_axis, true));
        }
        // As in the spans: rounding may put the exit of a ray through an
        // edge before its entry; the exit is then taken at the entry.
        let exit = self.crossing_on(ray, s.far_axis, false);
        let exit = if exit < enter { enter } else { exit };
        if range.contains(exit) {
            return Some((exit, s.far_axis, false));
        }
        None
    }

    /// Step 7: the hit at `t` on the entry (`entering`) or exit face of axis
    /// `i`: the face's outward normal, and a bound on the distance of the
    /// point p = `ray.at(t)` from the box's surface.
    ///
    /// The face's rectangle is part of the surface, so the distance is at
    /// most that from p to the rectangle, which is at most
    /// |pᵢ − face| + Σⱼ≠ᵢ (how far pⱼ lies outside [minⱼ, maxⱼ]). Each of the
    /// three terms is one rounded difference and they are summed twice: the
    /// sum is inflated by (1 + γ₄) to cover those four roundings and its
    /// own. At an edge or a corner p is within the bound of each face there.
    #[inline]
    fn hit_at(&self, ray: &Ray, t: f32, i: usize, entering: bool) -> Hit {
        let d = at(ray.direction().to_array(), i);
        let on_max = d.is_sign_negative() == entering;
        let (lo, hi) = (self.min.to_array(), self.max.to_array());
        let face = if on_max { at(hi, i) } else { at(lo, i) };
        let p = ray.at(t).to_array();
        let mut sum = math::abs(at(p, i) - face);
        for j in 0..3 {
            if j != i {
                sum += excess(at(p, j), at(lo, j), at(hi, j));
            }
        }
        Hit {
            t,
            normal: axis_normal(i, on_max),
            error: sum * HIT_INFLATE,
            entering,
        }
    }

    /// The notes' form, `naive` in the report: per axis t₀ = (minᵢ − oᵢ)/dᵢ,
    /// t₁ = t₀ + (maxᵢ − minᵢ)/dᵢ (slide 13's "one more addition"), swapped
    /// if t₀ > t₁, then the largest t₀ against the smallest t₁, all plain
    /// f32 with no care for NaN or rounding. The hit's normal and error
    /// bound are computed as in the robust form.
    ///
    /// ```
    /// use rayhit::{Aabb, Interval, Ray, Surface, glam::Vec3};
    /// let unit = Aabb::new(Vec3::ZERO, Vec3::ONE).unwrap();
    /// // Along the edge y = z = 0: (0 − 0)·∞ is NaN on two axes.
    /// let edge = Ray::new(Vec3::new(-1.0, 0.0, 0.0), Vec3::X).unwrap();
    /// assert_eq!(unit.closest_hit(&edge, Interval::POSITIVE).map(|h| h.t), Some(1.0));
    /// let _maybe = unit.closest_hit_naive(&edge, Interval::POSITIVE); // whatever NaN decides
    /// ```
    pub fn closest_hit_naive(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (o, d) = (ray.origin().to_array(), ray.direction().to_array());
        let (lo, hi) = (self.min.to_array(), self.max.to_array());
        let (mut near, mut near_axis) = (f32::NEG_INFINITY, 0);
        let (mut far, mut far_axis) = (f32::INFINITY, 0);
        for i in 0..3 {
            let t0 = (lo[i] - o[i]) / d[i];
            let t1 = t0 + (hi[i] - lo[i]) / d[i];
            let (t0, t1) = if t0 > t1 { (t1, t0) } else { (t0, t1) };
            if t0 > near {
                near = t0;
                near_axis = i;
            }
            if t1 < far {
                far = t1;
                far_axis = i;
            }
        }
        if near > far {
            return None;
        }
        if range.contains(near) {
            Some(self.hit_at(ray, near, near_axis, true))
        } else if range.contains(far) {
            Some(self.hit_at(ray, far, far_axis, false))
        } else {
            None
        }
    }
}

impl Surface for Aabb {
    /// The robust closest hit (steps 1–7): the entry face's crossing, or for
    /// a ray starting inside the exit face's. It never misses a ray that
    /// meets the box in `range` (a ray within a few ULP of the silhouette
    /// may be reported as a hit there although it passes by).
    #[inline]
    fn closest_hit(&self, ray: &Ray, range: Interval) -> Option<Hit> {
        let (t, axis, entering) = self.crossing(ray, range)?;
        Some(self.hit_at(ray, t, axis, entering))
    }

    /// The same decision as [`Surface::closest_hit`], without the normal and
    /// the bound.
    #[inline]
    fn any_hit(&self, ray: &Ray, range: Interval) -> bool {
        self.crossing(ray, range).is_some()
    }

    /// The box itself (its corners are f32 already, so exact).
    fn bounds(&self) -> Bounds {
        Bounds {
            min: self.min,
            max: self.max,
        }
    }
}

impl Solid for Aabb {
    /// At most one span: from the entry face's crossing to the exit face's
    /// (step 6 for both ends), if the conservative slab interval is not
    /// empty and meets `range`. If rounding puts the exit before the entry
    /// (a ray through an edge), the span has zero length at the entry.
    fn spans<S: SpanSink + ?Sized>(
        &self,
        ray: &Ray,
        range: Interval,
        out: &mut S,
    ) -> Result<(), Full> {
        out.clear();
        let Some(s) = self.slabs(ray, range) else {
            return Ok(());
        };
        let t0 = self.crossing_on(ray, s.near_axis, true);
        let t1 = self.crossing_on(ray, s.far_axis, false);
        let t1 = if t1 < t0 { t0 } else { t1 };
        if !range.overlaps(t0, t1) {
            return Ok(());
        }
        out.push(Span {
            enter: self.hit_at(ray, t0, s.near_axis, true),
            exit: self.hit_at(ray, t1, s.far_axis, false),
        })
    }

    fn spans_dyn(&self, ray: &Ray, range: Interval, out: &mut dyn SpanSink) -> Result<(), Full> {
        self.spans(ray, range, out)
    }
}

#[cfg(feature = "defmt")]
impl defmt::Format for Aabb {
    fn format(&self, f: defmt::Formatter<'_>) {
        let (a, b) = (self.min, self.max);
        defmt::write!(
            f,
            "Aabb {{ min: [{=f32}, {=f32}, {=f32}], max: [{=f32}, {=f32}, {=f32}] }}",
            a.x,
            a.y,
            a.z,
            b.x,
            b.y,
            b.z
        )
    }
}
