//! Shared pieces of the `sphere` and `plane` fuzz targets: decoding the
//! fuzzer's bytes into f32 geometry and t ranges, the checks every hit must
//! pass, and the agreement check against the f64 reference with its
//! conditioning margin.
//!
//! # Input format
//!
//! The first byte selects a mode: `0 mod 4` is raw, anything else is
//! structured (three inputs in four, since raw bits rarely make valid
//! geometry). Bytes past the end of the input read as zero, so every input
//! decodes.
//!
//! - Raw: the following bytes are f32 bit patterns (little endian), one per
//!   input, in the order origin (3), direction (3), shape parameters (sphere:
//!   centre (3), radius; plane: a, b, c, d), then `t_min`, `t_max`.
//! - Structured: each target documents its own layout; all of them start with
//!   a scale byte ([`Bytes::scale`]) and end with a range ([`Bytes::range`]).
//!
//! # What is checked
//!
//! Each target checks every query on the decoded range and, if that is not
//! (0, +∞), on (0, +∞) too; agreement with the reference
//! ([`check_agreement`]) only on (0, +∞), where the conditioning test is
//! defined.

use core::fmt::Debug;

use rayhit::glam::Vec3;
use rayhit::{Hit, Interval, Ray, RayError, MAX_COORD};
use rayhit_reference::conditioning::{is_fragile, is_ill_conditioned, PERTURBATIONS};
use rayhit_reference::ulp::ulp_error;
use rayhit_reference::RefHit;

/// The largest error in t, in f32 ULPs of the reference t, allowed on a
/// well-conditioned ray: the issue's `max_ulp` bar.
pub const MAX_ULPS: f64 = 64.0;

/// How far the margin test moves every input, in f32 ULPs: four times the
/// report's ±2.
pub const MARGIN_ULPS: i32 = 8;

/// How many perturbed recomputations the margin test makes.
pub const MARGIN_PERTURBATIONS: usize = 64;

/// Mixed into the seed of the margin test, so that its signs are not the
/// ±2-ULP test's.
const MARGIN_SEED_SALT: u64 = 0x6d61_7267_696e_0008;

/// The fuzzer's bytes as a stream of decoding decisions.
pub struct Bytes<'a> {
    rest: &'a [u8],
}

impl<'a> Bytes<'a> {
    /// Wraps the fuzzer's input.
    pub fn new(data: &'a [u8]) -> Self {
        Bytes { rest: data }
    }

    /// The next byte, or 0 past the end, so that every input decodes.
    pub fn byte(&mut self) -> u8 {
        match self.rest.split_first() {
            Some((&b, rest)) => {
                self.rest = rest;
                b
            }
            None => 0,
        }
    }

    /// One of `n` options (`n > 0`), so that a mode byte selects among them.
    pub fn choice(&mut self, n: u8) -> u8 {
        self.byte() % n
    }

    /// A fair yes/no decision.
    pub fn flag(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// The next four bytes, little endian: raw bits and fine fractions.
    pub fn word(&mut self) -> u32 {
        u32::from_le_bytes([self.byte(), self.byte(), self.byte(), self.byte()])
    }

    /// An f32 bit pattern: raw mode's whole input space (NaN, ±∞,
    /// subnormals, ±0, beyond `MAX_COORD`).
    pub fn raw(&mut self) -> f32 {
        f32::from_bits(self.word())
    }

    /// Three raw f32 values: a raw point or vector.
    pub fn raw3(&mut self) -> [f32; 3] {
        [self.raw(), self.raw(), self.raw()]
    }

    /// A fraction in [0, 1] with 32 bits of resolution, so that values
    /// rounded to f32 use the whole significand (not only "nice" numbers).
    pub fn unit(&mut self) -> f64 {
        f64::from(self.word()) / f64::from(u32::MAX)
    }

    /// A value in [−1, 1]: a coordinate at unit scale.
    pub fn signed(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }

    /// A vector in the cube [−1, 1]³: a point or direction at unit scale.
    pub fn signed3(&mut self) -> [f64; 3] {
        [self.signed(), self.signed(), self.signed()]
    }

    /// The structured modes' scale, 2^k with k in [−20, 40]: from tiny scenes
    /// up to `MAX_COORD` = 2⁴⁰.
    pub fn scale(&mut self) -> f64 {
        pow2(i32::from(self.choice(61)) - 20)
    }

    /// A power of two 2^j with j in [−20, 20], or zero (one time in four):
    /// one component of an exactly representable, possibly axis-aligned
    /// vector.
    pub fn pow2_or_zero(&mut self) -> f32 {
        let sign = if self.flag() { -1.0 } else { 1.0 };
        match self.choice(4) {
            0 => 0.0,
            _ => sign * pow2(i32::from(self.choice(41)) - 20) as f32,
        }
    }

    /// A vector whose components are zero or exact powers of two.
    pub fn pow2_vector(&mut self) -> [f32; 3] {
        [
            self.pow2_or_zero(),
            self.pow2_or_zero(),
            self.pow2_or_zero(),
        ]
    }

    /// The t range of a structured query: (0, +∞) ten times in sixteen,
    /// otherwise (−∞, +∞), raw bits, a range at the scene's scale (possibly
    /// negative or empty), a bounded shadow-ray range, a negative `t_min`, or
    /// special values (NaN, ±0, ±∞, subnormal, `f32::MAX`).
    pub fn range(&mut self, scale: f64) -> Interval {
        const SPECIAL: [f32; 8] = [
            f32::NAN,
            0.0,
            -0.0,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
            f32::from_bits(1),
            f32::MAX,
        ];
        let at_scale = |x: f64| (4.0 * scale * x) as f32;
        match self.choice(16) {
            0..=9 => Interval::POSITIVE,
            10 => Interval::ALL,
            11 => Interval::new(self.raw(), self.raw()),
            12 => Interval::new(at_scale(self.signed()), at_scale(self.signed())),
            13 => Interval::new(0.0, at_scale(self.unit())),
            14 => Interval::new(-at_scale(self.unit()), f32::INFINITY),
            _ => {
                let min = SPECIAL[usize::from(self.choice(8))];
                Interval::new(min, SPECIAL[usize::from(self.choice(8))])
            }
        }
    }
}

/// Whether raw mode is selected by the first byte (see the crate docs).
pub fn is_raw_mode(mode: u8) -> bool {
    mode.is_multiple_of(4)
}

/// 2^k exactly, for k in f64's normal exponent range: scales that do not
/// round.
pub fn pow2(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// A coordinate rounded to f32 once and clamped to ±`MAX_COORD`, so that a
/// structured case stays inside the constructors' domain.
pub fn position(x: f64) -> f32 {
    (x as f32).clamp(-MAX_COORD, MAX_COORD)
}

/// [`position`] for each component of a point.
pub fn position3(p: [f64; 3]) -> [f32; 3] {
    p.map(position)
}

/// An f32 point or vector widened exactly to f64, for geometry built in f64.
pub fn widen(v: [f32; 3]) -> [f64; 3] {
    v.map(f64::from)
}

/// x with its significand cleared: the power of two at or below |x|, with
/// x's sign (zero for zero and subnormals), for the exact-power-of-two cases.
pub fn snap_pow2(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0xff80_0000)
}

/// a + k·b in f64, the one vector operation the case builders need.
pub fn add_scaled(a: [f64; 3], k: f64, b: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + k * b[i])
}

/// a − b, in f32 as a user computes a direction from two points.
pub fn aim(from: [f32; 3], to: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|i| to[i] - from[i])
}

/// The dot product in f64, for building orthonormal frames.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The unit vector along `v` in f64, or `None` for the zero vector.
pub fn normalise(v: [f64; 3]) -> Option<[f64; 3]> {
    let len = dot(v, v).sqrt();
    (len > 0.0 && len.is_finite()).then(|| v.map(|x| x / len))
}

/// Two unit vectors perpendicular to the unit `n` and to each other: the
/// frame of a sphere's disc seen from the origin, or of a plane.
pub fn perpendicular_basis(n: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    // The axis least aligned with n gives a well-conditioned cross product.
    let a = n.map(f64::abs);
    let axis = if a[0] <= a[1] && a[0] <= a[2] {
        [1.0, 0.0, 0.0]
    } else if a[1] <= a[2] {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let e1 = normalise(cross(n, axis)).unwrap_or([1.0, 0.0, 0.0]);
    (e1, cross(n, e1))
}

/// The conditioning test's seed, FNV-1a of the input bytes, so that a crash
/// reproduces from its input alone.
pub fn seed(data: &[u8]) -> u64 {
    data.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Whether `range` is (0, +∞) (with either zero), the only range the
/// conditioning test is defined for.
pub fn is_positive(range: Interval) -> bool {
    range.min == 0.0 && range.max == f32::INFINITY
}

/// `Ray::new`, checking that it accepts exactly the documented domain and
/// names the first bad field otherwise.
pub fn make_ray(ctx: &dyn Debug, origin: [f32; 3], direction: [f32; 3]) -> Option<Ray> {
    let (o, d) = (Vec3::from(origin), Vec3::from(direction));
    let expected = if !o.is_finite() {
        Some(RayError::OriginNotFinite)
    } else if max_abs(origin) > MAX_COORD {
        Some(RayError::OriginTooFar)
    } else if !d.is_finite() {
        Some(RayError::DirectionNotFinite)
    } else if d == Vec3::ZERO {
        Some(RayError::DirectionZero)
    } else {
        None
    };
    let made = Ray::new(o, d);
    assert_eq!(
        made.err(),
        expected,
        "Ray::new gave the wrong verdict on {ctx:?}"
    );
    made.ok()
}

/// max(|x|, |y|, |z|) of finite values, for predicting constructor verdicts.
pub fn max_abs(v: [f32; 3]) -> f32 {
    v.iter().fold(0.0f32, |m, x| m.max(x.abs()))
}

/// The hit point as the error bound speaks of it: `ray.at(t)` computed in
/// f32, then widened exactly to f64.
pub fn point_f64(ray: &Ray, hit: &Hit) -> [f64; 3] {
    widen(hit.point(ray).to_array())
}

/// | |v| − 1 | in f64, to check that a normal is unit.
pub fn unit_defect(v: Vec3) -> f64 {
    let [x, y, z] = widen(v.to_array());
    ((x * x + y * y + z * z).sqrt() - 1.0).abs()
}

/// Invariants 2 and 3 on a surface crossing, the range aside (span ends are
/// not clipped to it): t finite, error finite and ≥ 0, normal finite and unit
/// to within `tolerance`, and `ray.at(t)` within `hit.error` of the exact
/// surface (`distance_to_surface` is the reference's, for the raw inputs).
pub fn check_crossing(
    what: &str,
    ctx: &dyn Debug,
    ray: &Ray,
    hit: &Hit,
    tolerance: f32,
    distance_to_surface: impl Fn([f64; 3]) -> f64,
) {
    assert!(
        hit.t.is_finite(),
        "{what}: t is not finite: {hit:?} on {ctx:?}"
    );
    assert!(
        hit.error.is_finite() && hit.error >= 0.0,
        "{what}: error bound is not finite and ≥ 0: {hit:?} on {ctx:?}"
    );
    assert!(
        hit.normal.is_finite(),
        "{what}: normal is not finite: {hit:?} on {ctx:?}"
    );
    let defect = unit_defect(hit.normal);
    assert!(
        defect <= f64::from(tolerance),
        "{what}: | |n| − 1 | = {defect:e} exceeds {tolerance:e}: {hit:?} on {ctx:?}"
    );
    let point = point_f64(ray, hit);
    let distance = distance_to_surface(point);
    assert!(
        distance <= f64::from(hit.error),
        "{what}: ray.at(t) = {point:?} is {distance:e} from the surface, beyond the bound {:e}: \
         {hit:?} on {ctx:?}",
        hit.error
    );
}

/// Invariant 2's range part and then [`check_crossing`], for a returned hit.
pub fn check_hit(
    what: &str,
    ctx: &dyn Debug,
    ray: &Ray,
    hit: &Hit,
    range: Interval,
    tolerance: f32,
    distance_to_surface: impl Fn([f64; 3]) -> f64,
) {
    assert!(
        range.min < hit.t && hit.t < range.max,
        "{what}: t = {:e} outside the range {range:?}: {hit:?} on {ctx:?}",
        hit.t
    );
    check_crossing(what, ctx, ray, hit, tolerance, distance_to_surface);
}

/// Invariant 6: on a well-conditioned ray, the robust hit agrees with the
/// reference over (0, +∞): the same hit/miss answer, and when both hit, t
/// within [`MAX_ULPS`] and the same `entering`.
///
/// `inputs` are the geometric inputs (origin, direction, shape parameters)
/// and `query` the reference t for them over (0, +∞); a reference hit beyond
/// `farthest` (the farthest crossing the shape reports, to within the
/// allowed error) may be a miss. The conditioning costs about 100 reference
/// queries, so it is computed only when the answers differ: the assertion
/// fails exactly when they differ on a well-conditioned ray either way.
pub fn check_agreement(
    ctx: &dyn Debug,
    hit: Option<Hit>,
    reference: Option<RefHit>,
    farthest: f64,
    inputs: &[f32],
    seed: u64,
    query: impl Fn(&[f32]) -> Option<f64>,
) {
    let agrees = match (hit, reference) {
        (None, None) => true,
        (Some(h), Some(r)) => ulp_error(h.t, r.t) <= MAX_ULPS && h.entering == r.entering,
        (None, Some(r)) => r.t >= farthest * (1.0 - MAX_ULPS * f64::from(f32::EPSILON)),
        (Some(_), None) => false,
    };
    if agrees || !is_well_conditioned(inputs, seed, &query) {
        return;
    }
    let ulps = match (hit, reference) {
        (Some(h), Some(r)) => ulp_error(h.t, r.t),
        _ => f64::NAN,
    };
    panic!(
        "robust closest_hit disagrees with the reference on a well-conditioned ray \
         (±{MARGIN_ULPS}-ULP margin): rayhit {hit:?}, reference {reference:?}, \
         error {ulps} ULP, on {ctx:?}"
    );
}

/// `values` scaled by the power of two that brings the largest magnitude of
/// `values[..leading]` into [1, 2), if that scaling is exact (no underflow);
/// otherwise unchanged.
///
/// The conditioning tests move every input by a number of ULPs. For a
/// scale-free input (a ray's direction, a plane's coefficients) that is only
/// meaningful at a fixed scale: a zero component of a direction of
/// magnitude 10⁻³⁸ moved by 8·2⁻¹⁴⁹ turns the ray by 10⁻⁶ radians, so every
/// perturbed ray misses whatever the ray's fragility, and the test would
/// call any grazing ray well-conditioned. Rayhit and the reference are both
/// invariant under exact power-of-two scaling of these inputs, so the
/// conditioning is computed on the scaled inputs.
pub fn prescaled<const N: usize>(mut values: [f32; N], leading: usize) -> [f32; N] {
    let m = values[..leading].iter().fold(0.0f32, |m, x| m.max(x.abs()));
    if !(m > 0.0 && m.is_finite()) {
        return values;
    }
    // 2^−e for m in [2^e, 2^(e+1)), from m's exponent in f64 (exact).
    let e = ((f64::from(m).to_bits() >> 52) & 0x7ff) as i32 - 1023;
    let factor = pow2(-e);
    let scaled = values.map(|x| (f64::from(x) * factor) as f32);
    let exact = values
        .iter()
        .zip(&scaled)
        .all(|(&x, &y)| f64::from(y) == f64::from(x) * factor);
    if exact {
        values = scaled;
    }
    values
}

/// Whether the ray is well-conditioned with a margin: neither the report's
/// test (±2 ULPs, [`PERTURBATIONS`] trials) nor the ±[`MARGIN_ULPS`] test
/// ([`is_ill_conditioned_with_margin`]) finds it fragile.
pub fn is_well_conditioned(
    inputs: &[f32],
    seed: u64,
    query: impl Fn(&[f32]) -> Option<f64>,
) -> bool {
    !is_ill_conditioned(inputs, PERTURBATIONS, seed, &query)
        && !is_ill_conditioned_with_margin(inputs, seed ^ MARGIN_SEED_SALT, &query)
}

/// The conditioning test of the report with every input moved by
/// ±[`MARGIN_ULPS`] instead of ±2, in [`MARGIN_PERTURBATIONS`] trials, with
/// the same 16-ULP threshold on the movement of t.
///
/// Why the margin: the report's test calls a ray well-conditioned when 32
/// random ±2-ULP perturbations neither flip hit/miss nor move t by more
/// than 16 ULPs. 32 random sign patterns sometimes miss the worst one, so a
/// small fraction of rays it passes are in fact fragile; the report counts
/// the resulting misclassifications as a rate with a bar (10⁻⁵ to 10⁻⁴), but
/// a fuzzer asserting per ray, which searches for exactly such rays, would
/// then flag correct behaviour. The f32 algorithm's own error is equivalent
/// to about one ULP of input perturbation (the rounding of the direction's
/// normalisation and of the first differences). A random ±8-ULP pattern
/// moves the answer along any direction that matters by well over that one
/// ULP's worst case (for ten inputs of equal weight, 8·√10 ≈ 25 ULPs against
/// 10), and 64 of them leave no room to miss it; so a ray that passes this
/// test is robust to every perturbation the algorithm can make, and a
/// disagreement on it is a real error.
///
/// The argument needs the answer to respond about linearly to perturbations
/// of a few ULPs, and the fuzzer found two ways it does not, which the
/// targets exclude before calling this: scale-free inputs at a tiny
/// magnitude, where a ULP of a zero component is a huge relative move (cured
/// by [`prescaled`]); and a sphere narrower than the test's own perturbation
/// of the line, which every perturbed ray jumps over (the sphere target's
/// `RESOLVABLE`).
pub fn is_ill_conditioned_with_margin(
    inputs: &[f32],
    seed: u64,
    query: impl Fn(&[f32]) -> Option<f64>,
) -> bool {
    is_fragile(inputs, MARGIN_PERTURBATIONS, MARGIN_ULPS, seed, query)
}
