//! The k-DOP: a bounding volume of K slabs `loᵢ ≤ Nᵢ·p ≤ hiᵢ` over K shared
//! directions Nᵢ (notes, slide 14; Kay and Kajiya 1986), tested
//! conservatively.
//!
//! Kay and Kajiya's point is that a scene's bounding volumes share their K
//! directions, so the per-ray values Nᵢ·o and 1/(Nᵢ·d) are computed once
//! ([`KdopRay::new`]) and every k-DOP the ray meets costs two subtractions,
//! two products and two comparisons per slab ([`Kdop::interval`]).
//!
//! **Conservative.** A bounding volume may accept a ray that misses what it
//! bounds, never reject one that hits. Every rounding is therefore bounded
//! and the interval widened by it, for the ray's own line (its f32 origin
//! and unit direction, the line every shape inside sees):
//!
//! 1. v_o = fl(N·o) is within e_o = γ₃·Σ|Nⱼoⱼ| of N·o, and v_d = fl(N·d)
//!    within e_d = γ₃·Σ|Nⱼdⱼ| of N·d (both bounds inflated to γ₅ to cover
//!    their own evaluation, plus a floor for products that underflow).
//! 2. If |v_d| ≤ 2e_d the ray may be (nearly) parallel to the slab: the slab
//!    constrains nothing (its interval could be any size), which is
//!    conservative; if every product Nⱼdⱼ is zero the ray is exactly
//!    parallel and is rejected when its origin lies outside the slab by more
//!    than e_o. Otherwise N·d has v_d's sign and a magnitude in
//!    [|v_d| − e_d, |v_d| + e_d]; the per-ray values are bounds on the
//!    reciprocals of both ends, from one division (r = 1/|v_d|,
//!    x = e_d·r ≤ ½: r(1 − x) below 1/(|v_d| + e_d), r(1 + x + 2x²) above
//!    1/(|v_d| − e_d)).
//! 3. Per slab, oriented so that N·d > 0 (negating N, lo and hi otherwise),
//!    the numerators a = lo − N·o and b = hi − N·o are lowered and raised by
//!    e_o and their own rounding; the entry is a/|N·d| at its smallest (the
//!    larger magnitude of N·d if a ≥ 0, the smaller if a < 0), the exit b/|N·d|
//!    at its largest.
//! 4. The largest entry against the smallest exit, by comparisons that skip
//!    NaN; the ends are then widened by γ₆ relative, which covers the
//!    roundings of the reciprocal, the magnitude bounds and the product.

use crate::math::{self, gamma};
use crate::ray::{Interval, Ray, MAX_COORD};
use glam::Vec3;

/// Why a k-DOP constructor refused its input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum KdopError {
    /// A direction has a NaN or infinite component.
    NormalNotFinite,
    /// A direction is the zero vector.
    NormalZero,
    /// A direction's largest component is outside [2⁻²⁰, 2²⁰] (its products
    /// with coordinates up to `MAX_COORD` must stay far from f32's limits).
    NormalOutOfRange,
    /// A bound is NaN or infinite.
    BoundNotFinite,
    /// A bound exceeds 2²⁰·`MAX_COORD` in magnitude.
    BoundTooFar,
    /// `lo > hi` on some slab.
    Inverted,
}

impl core::fmt::Display for KdopError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            KdopError::NormalNotFinite => "k-DOP direction is not finite",
            KdopError::NormalZero => "k-DOP direction is zero",
            KdopError::NormalOutOfRange => {
                "k-DOP direction's largest component is outside [2^-20, 2^20]"
            }
            KdopError::BoundNotFinite => "k-DOP bound is not finite",
            KdopError::BoundTooFar => "k-DOP bound exceeds 2^20 MAX_COORD",
            KdopError::Inverted => "k-DOP slab has lo > hi",
        })
    }
}

impl core::error::Error for KdopError {}

/// 2²⁰ and 2⁻²⁰, the range of a direction's largest component.
const NORMAL_MAX: f32 = 1_048_576.0;
const NORMAL_MIN: f32 = 1.0 / NORMAL_MAX;

/// The K directions shared by a family of k-DOPs (12·K bytes). They need
/// not be unit: each k-DOP's bounds are in units of its direction.
///
/// ```
/// use rayhit::{KdopAxes, glam::Vec3};
/// // The box axes and one diagonal: the directions of an 8-DOP.
/// let axes = KdopAxes::new([Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]).unwrap();
/// assert_eq!(axes.normals()[3], Vec3::ONE);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdopAxes<const K: usize> {
    normals: [Vec3; K],
}

impl<const K: usize> KdopAxes<K> {
    /// The axes `normals`. Errors: a non-finite or zero direction, or one
    /// whose largest component lies outside [2⁻²⁰, 2²⁰].
    pub fn new(normals: [Vec3; K]) -> Result<Self, KdopError> {
        for n in &normals {
            if !n.is_finite() {
                return Err(KdopError::NormalNotFinite);
            }
            let m = math::max_abs(*n);
            if m == 0.0 {
                return Err(KdopError::NormalZero);
            }
            if !(NORMAL_MIN..=NORMAL_MAX).contains(&m) {
                return Err(KdopError::NormalOutOfRange);
            }
        }
        Ok(KdopAxes { normals })
    }

    /// The directions.
    pub fn normals(&self) -> &[Vec3; K] {
        &self.normals
    }

    /// The tightest k-DOP on these axes around `points` (each slab from the
    /// least to the greatest Nᵢ·p, rounded outward by the dot product's
    /// error bound), or `None` for no points. Errors as [`Kdop::new`].
    pub fn enclose(&self, points: &[Vec3]) -> Option<Result<Kdop<K>, KdopError>> {
        let (first, rest) = points.split_first()?;
        let mut lo = [0.0; K];
        let mut hi = [0.0; K];
        for (i, n) in self.normals.iter().enumerate() {
            let (mut a, mut b) = (f32::INFINITY, f32::NEG_INFINITY);
            for p in core::iter::once(first).chain(rest) {
                let v = n.dot(*p);
                let e = math::sum_abs(*n * *p) * G5;
                let (l, h) = (math::next_down(v - e), math::next_up(v + e));
                if l < a {
                    a = l;
                }
                if h > b {
                    b = h;
                }
            }
            lo[i] = a;
            hi[i] = b;
        }
        Some(Kdop::new(lo, hi))
    }
}

/// A k-DOP: the slabs `lo[i] ≤ Nᵢ·p ≤ hi[i]` over the K directions of some
/// [`KdopAxes`] (8·K bytes; the axes are not stored, so a scene keeps one
/// copy of them).
///
/// ```
/// use rayhit::{Interval, KdopAxes, KdopRay, Ray, glam::Vec3};
/// let axes = KdopAxes::new([Vec3::X, Vec3::Y, Vec3::Z]).unwrap();
/// let unit_box = axes.enclose(&[Vec3::ZERO, Vec3::ONE]).unwrap().unwrap();
/// let ray = Ray::new(Vec3::new(0.5, 0.5, -2.0), Vec3::Z).unwrap();
/// let per_ray = KdopRay::new(&axes, &ray); // once per ray, for every k-DOP
/// let (t0, t1) = unit_box.interval(&per_ray, Interval::POSITIVE).unwrap();
/// assert!(t0 <= 2.0 && t1 >= 3.0 && t1 - t0 < 1.0 + 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kdop<const K: usize> {
    lo: [f32; K],
    hi: [f32; K],
}

impl<const K: usize> Kdop<K> {
    /// The slabs `lo[i] ≤ Nᵢ·p ≤ hi[i]`. Errors: a non-finite bound, one
    /// beyond 2²⁰·`MAX_COORD`, or `lo[i] > hi[i]`.
    pub fn new(lo: [f32; K], hi: [f32; K]) -> Result<Self, KdopError> {
        for i in 0..K {
            if !lo[i].is_finite() || !hi[i].is_finite() {
                return Err(KdopError::BoundNotFinite);
            }
            let limit = NORMAL_MAX * MAX_COORD;
            if math::abs(lo[i]) > limit || math::abs(hi[i]) > limit {
                return Err(KdopError::BoundTooFar);
            }
            if lo[i] > hi[i] {
                return Err(KdopError::Inverted);
            }
        }
        Ok(Kdop { lo, hi })
    }

    /// The lower bounds.
    pub fn lo(&self) -> &[f32; K] {
        &self.lo
    }

    /// The upper bounds.
    pub fn hi(&self) -> &[f32; K] {
        &self.hi
    }

    /// Steps 3–4: a conservative t interval of the ray inside the k-DOP,
    /// if it meets `range`: it contains every t at which the ray's line is
    /// inside, so `None` means the ray certainly misses (in `range`).
    /// `per_ray` must come from the axes this k-DOP was built on.
    pub fn interval(&self, per_ray: &KdopRay<K>, range: Interval) -> Option<(f32, f32)> {
        let (mut near, mut far) = (f32::NEG_INFINITY, f32::INFINITY);
        for i in 0..K {
            let s = &per_ray.slabs[i];
            if s.free {
                // Exactly parallel (N·d = 0 with no rounding): the line is
                // inside the slab for every t or for none; reject it if the
                // origin is certainly outside.
                let level = s.level;
                if s.parallel
                    && (level + s.level_error < self.lo[i] || level - s.level_error > self.hi[i])
                {
                    return None;
                }
                continue;
            }
            // Oriented so that N·d > 0.
            let (lo, hi) = if s.flip {
                (-self.hi[i], -self.lo[i])
            } else {
                (self.lo[i], self.hi[i])
            };
            let a = lo - s.level;
            let b = hi - s.level;
            // Exact a ≥ a − (u|a| + e_o), exact b ≤ b + (u|b| + e_o); the
            // extra u covers the rounding of the correction's sum.
            let a = a - (math::abs(a) * U2 + s.level_error);
            let b = b + (math::abs(b) * U2 + s.level_error);
            let entry = if a >= 0.0 {
                a * s.inv_small
            } else {
                a * s.inv_large
            };
            let exit = if b >= 0.0 {
                b * s.inv_large
            } else {
                b * s.inv_small
            };
            if entry > near {
                near = entry;
            }
            if exit < far {
                far = exit;
            }
        }
        let near = near - (math::abs(near) * WIDEN + UNDERFLOW);
        let far = far + (math::abs(far) * WIDEN + UNDERFLOW);
        (near <= far && range.overlaps(near, far)).then_some((near, far))
    }

    /// Whether the ray may meet the k-DOP in `range` (conservative: false
    /// only if it certainly does not).
    #[inline]
    pub fn may_hit(&self, per_ray: &KdopRay<K>, range: Interval) -> bool {
        self.interval(per_ray, range).is_some()
    }
}

/// γ₅, step 1's bound on a three-term dot product and its own evaluation.
const G5: f32 = gamma(5);

/// The absolute error underflow can add to a dot product of three terms, or
/// to a product and its widening, when results fall below the normal range
/// (each rounding there is absolute, at most 2⁻¹⁵⁰, so 8·2⁻¹⁴⁹ would do).
/// The fuzzer found a slab whose N·o underflowed to 0 with no error bound.
/// The floor is the least normal f32, 2⁻¹²⁶, rather than a subnormal, so
/// that no subnormal operand enters the common path (a microcode assist on
/// many x86 cores); it loosens nothing above that scale.
const UNDERFLOW: f32 = f32::MIN_POSITIVE;

/// 2u, the rounding of a difference plus that of its correction.
const U2: f32 = 2.0 * math::UNIT_ROUNDOFF;

/// Step 4's relative widening: the reciprocal, the magnitude bound of N·d,
/// the product, the widening itself (γ₄), with margin.
const WIDEN: f32 = gamma(6);

/// The per-ray values of one slab direction.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SlabRay {
    /// N·o, or −N·o when flipped.
    level: f32,
    /// Bound on the error of `level`.
    level_error: f32,
    /// 1/(|N·d| + e_d) and 1/(|N·d| − e_d).
    inv_small: f32,
    inv_large: f32,
    /// Whether N·d < 0 (the slab is then tested along −N).
    flip: bool,
    /// Whether N·d may be zero: the slab constrains nothing, unless
    /// `parallel`.
    free: bool,
    /// Whether N·d is exactly zero (every product Nⱼdⱼ is an exact zero):
    /// the origin's side decides. `level` is then N·o, not flipped.
    parallel: bool,
}

/// The values a ray needs for every k-DOP on the same axes (Kay and
/// Kajiya): per direction N·o, the reciprocal magnitudes of N·d, and their
/// error bounds (20·K bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdopRay<const K: usize> {
    slabs: [SlabRay; K],
}

impl<const K: usize> KdopRay<K> {
    /// Steps 1–2 for `ray` on `axes`: two dot products and two reciprocals
    /// per direction, once per ray.
    pub fn new(axes: &KdopAxes<K>, ray: &Ray) -> Self {
        let (o, d) = (ray.origin(), ray.direction());
        let slabs = axes.normals.map(|n| {
            let level = n.dot(o);
            let level_error = math::sum_abs(n * o) * G5 + UNDERFLOW;
            let rate = n.dot(d);
            let rate_error = math::sum_abs(n * d) * G5 + UNDERFLOW;
            let magnitude = math::abs(rate);
            // One division: with r = 1/|v_d| and x = e_d·r ≤ ½,
            // 1/(|v_d| + e_d) = r/(1 + x) ≥ r(1 − x) and
            // 1/(|v_d| − e_d) = r/(1 − x) ≤ r(1 + x + 2x²); the few
            // roundings of these are relative, inside step 4's widening.
            // x > ½ (nearly parallel) leaves the slab free, conservatively.
            let r = 1.0 / magnitude;
            let x = rate_error * r;
            let free = x.is_nan() || x > 0.5;
            // Exactly parallel: every product Nⱼdⱼ is an exact zero.
            let parallel = (n.x == 0.0 || d.x == 0.0)
                && (n.y == 0.0 || d.y == 0.0)
                && (n.z == 0.0 || d.z == 0.0);
            let flip = rate < 0.0;
            SlabRay {
                level: if flip { -level } else { level },
                level_error,
                inv_small: r * (1.0 - x),
                inv_large: r * (1.0 + x + 2.0 * x * x),
                flip,
                free,
                parallel,
            }
        });
        KdopRay { slabs }
    }
}

#[cfg(feature = "defmt")]
impl<const K: usize> defmt::Format for KdopAxes<K> {
    fn format(&self, f: defmt::Formatter<'_>) {
        // glam's Vec3 has no defmt impl: each normal as its components.
        defmt::write!(f, "KdopAxes [");
        for n in &self.normals {
            defmt::write!(f, " [{}, {}, {}]", n.x, n.y, n.z);
        }
        defmt::write!(f, " ]");
    }
}

#[cfg(feature = "defmt")]
impl<const K: usize> defmt::Format for Kdop<K> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "Kdop {{ lo: {}, hi: {} }}", &self.lo[..], &self.hi[..]);
    }
}

#[cfg(feature = "defmt")]
impl<const K: usize> defmt::Format for KdopRay<K> {
    fn format(&self, f: defmt::Formatter<'_>) {
        defmt::write!(f, "KdopRay [");
        for s in &self.slabs {
            defmt::write!(f, " {{ level: {}, parallel: {} }}", s.level, s.parallel);
        }
        defmt::write!(f, " ]");
    }
}
