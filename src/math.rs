//! The scalar backend and the error-free transformations the intersectors use.
//!
//! Everything here is plain IEEE-754 binary32 arithmetic with round-to-nearest:
//! no fused multiply-add is assumed or emitted, so every result is the same bit
//! pattern on x86_64, on a Cortex-M4F (hardware f32) and on a Cortex-M0 (soft
//! float).
//!
//! Two backends provide square root and division:
//!
//! | backend | `sqrt`, `div` | error |
//! |---|---|---|
//! | [`Libm`] (default) | [`sqrt`], the `/` operator | correctly rounded (½ ULP) |
//! | `Fast` (feature `micromath`) | micromath's bit-trick seeds, then Newton steps | ≤ `Fast::ULPS` ULP |
//!
//! With the feature `fast-math`, [`DefaultBackend`] is `Fast`; otherwise it is
//! [`Libm`]. Every intersector also has a `*_with::<B>` form that takes the
//! backend as a type parameter, so both can be measured in one build.
//!
//! [`sqrt`] is `libm::sqrtf`, software on every target. With the feature
//! `hw-sqrt`, on targets with a hard-float FPU (`target_abi = "eabihf"`, e.g.
//! thumbv7em-none-eabihf) it is the FPU's `vsqrt.f32` instead. Both are
//! correctly rounded, so the results are the same bits; the firmware digest
//! check (`cargo xtask embedded`) compares them.

/// The unit roundoff of f32, u = 2⁻²⁴: a correctly rounded operation has a
/// relative error of at most u.
pub const UNIT_ROUNDOFF: f32 = 1.0 / 16_777_216.0;

/// γₙ = n·u / (1 − n·u), Higham's bound on the relative error of n rounded
/// operations in sequence (pbrt-v4 calls it `gamma(n)`).
///
/// The result is rounded up by one ULP so that it stays an upper bound.
pub const fn gamma(n: u32) -> f32 {
    let nu = n as f32 * UNIT_ROUNDOFF;
    next_up(nu / (1.0 - nu))
}

/// A source of square roots and quotients. Implemented by [`Libm`] and (with
/// the feature `micromath`) `Fast`.
pub trait Backend {
    /// Bound on the relative error of [`Backend::sqrt`] and [`Backend::div`],
    /// in units of [`UNIT_ROUNDOFF`] (1 for a correctly rounded backend). The
    /// error bounds that the intersectors report scale with it.
    const ROUNDINGS: u32;
    /// √x for x ≥ 0 (finite); 0 for x = 0.
    fn sqrt(x: f32) -> f32;
    /// a / b for finite b ≠ 0.
    fn div(a: f32, b: f32) -> f32;
}

/// The correctly rounded backend: [`sqrt`] (the same bits on every target) and
/// IEEE division.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Libm;

impl Backend for Libm {
    const ROUNDINGS: u32 = 1;
    #[inline]
    fn sqrt(x: f32) -> f32 {
        sqrt(x)
    }
    #[inline]
    fn div(a: f32, b: f32) -> f32 {
        a / b
    }
}

/// The approximate backend: micromath's bit-trick reciprocal and reciprocal
/// square root, each refined by Newton steps to within [`Fast::ULPS`] ULP.
///
/// It avoids the software square root and (on cores without a divider) the
/// software division; whether that pays is in the run-time-against-error
/// report.
#[cfg(feature = "micromath")]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Fast;

#[cfg(feature = "micromath")]
impl Fast {
    /// Measured bound on the error of [`Backend::sqrt`] and [`Backend::div`]
    /// in ULPs, over every f32 in the ranges the intersectors use (see the
    /// exhaustive-sample test `fast_backend_error` in `tests/math.rs`).
    pub const ULPS: u32 = 3;
}

#[cfg(feature = "micromath")]
impl Backend for Fast {
    const ROUNDINGS: u32 = 2 * Fast::ULPS;
    #[inline]
    fn sqrt(x: f32) -> f32 {
        use micromath::F32Ext;
        // The bit-trick seed is only meaningful for normal numbers.
        if x.is_nan() || x < f32::MIN_POSITIVE {
            return sqrt(x);
        }
        // The seed is within 3.5 % of 1/√x; three Newton steps for 1/√x
        // square the relative error each time (0.035 → 1.8e-3 → 5e-6 → 4e-11).
        let mut y = x.invsqrt();
        let half = 0.5 * x;
        y = y * (1.5 - half * y * y);
        y = y * (1.5 - half * y * y);
        y = y * (1.5 - half * y * y);
        // √x = x·(1/√x); one Heron correction removes the seed's last bias.
        let s = x * y;
        s + 0.5 * y * (x - s * s)
    }
    #[inline]
    fn div(a: f32, b: f32) -> f32 {
        use micromath::F32Ext;
        // The seed 0x7f000000 − bits(b) is meaningful for positive normal b
        // whose reciprocal is normal too; elsewhere divide plainly.
        let m = abs(b);
        if !(f32::MIN_POSITIVE..=8.5e37).contains(&m) {
            return a / b;
        }
        // Within 8 % of 1/|b|; each Newton step y(2 − |b|y) squares the
        // relative error (0.08 → 6.4e-3 → 4e-5 → 1.7e-9 → rounding).
        let mut y = m.inv();
        y = y * (2.0 - m * y);
        y = y * (2.0 - m * y);
        y = y * (2.0 - m * y);
        y = y * (2.0 - m * y);
        let q = a * y;
        if b < 0.0 {
            -q
        } else {
            q
        }
    }
}

/// The correctly rounded square root: `libm::sqrtf`, or with the feature
/// `hw-sqrt` on a hard-float target the FPU's `vsqrt.f32` (same bits: IEEE-754
/// requires square root to be correctly rounded). NaN for x < 0.
#[inline]
pub fn sqrt(x: f32) -> f32 {
    #[cfg(all(feature = "hw-sqrt", target_arch = "arm", target_abi = "eabihf"))]
    {
        fpu::sqrt(x)
    }
    #[cfg(not(all(feature = "hw-sqrt", target_arch = "arm", target_abi = "eabihf")))]
    {
        libm::sqrtf(x)
    }
}

/// The one piece of unsafe code in the crate (DESIGN.md allows exactly this):
/// `vsqrt.f32` by inline assembly, since `f32::sqrt` is not in `core` on
/// stable and `libm::sqrtf` is a ~60-instruction software loop even on the
/// M4F.
#[cfg(all(feature = "hw-sqrt", target_arch = "arm", target_abi = "eabihf"))]
#[allow(unsafe_code)]
mod fpu {
    /// √x by the FPU, correctly rounded in the FPSCR's rounding mode
    /// (round-to-nearest unless the firmware changed it).
    #[inline]
    pub fn sqrt(x: f32) -> f32 {
        let root: u32;
        // SAFETY: the block moves x into s0, takes its square root there and
        // moves it out: it touches no memory (`nomem`) and no stack
        // (`nostack`), its result depends only on its input (`pure`), and
        // it declares s0 clobbered. The eabihf ABI guarantees an enabled FPU
        // (the runtime enables CP10/CP11 before `main`), so the instruction
        // cannot fault. It may set FPSCR's cumulative exception bits
        // (inexact; invalid for x < 0), which is why `preserves_flags` is not
        // claimed; rayhit never reads them.
        //
        // The value travels through a core register because rustc accepts
        // f32 operands in `sreg` only with its `vfp2` feature, which includes
        // double precision and so is not set for the single-precision FPU of
        // the M4F; naming s0 as a clobber needs no feature. The two `vmov`s
        // cost a cycle each beside the 14 of `vsqrt.f32`.
        unsafe {
            core::arch::asm!(
                "vmov s0, {x}",
                "vsqrt.f32 s0, s0",
                "vmov {root}, s0",
                x = in(reg) x.to_bits(),
                root = lateout(reg) root,
                out("s0") _,
                options(pure, nomem, nostack),
            );
        }
        f32::from_bits(root)
    }
}

/// The backend of the plain query methods: [`Fast`] with the feature
/// `fast-math`, [`Libm`] otherwise.
#[cfg(feature = "fast-math")]
pub type DefaultBackend = Fast;
/// The backend of the plain query methods: `Fast` with the feature
/// `fast-math`, [`Libm`] otherwise.
#[cfg(not(feature = "fast-math"))]
pub type DefaultBackend = Libm;

/// |x|, by clearing the sign bit (no libm call, no branch).
#[inline]
pub const fn abs(x: f32) -> f32 {
    f32::from_bits(x.to_bits() & 0x7fff_ffff)
}

/// The next f32 above x (towards +∞); +∞ and NaN are returned unchanged.
pub const fn next_up(x: f32) -> f32 {
    let bits = x.to_bits();
    if x.is_nan() || bits == 0x7f80_0000 {
        return x;
    }
    if bits & 0x7fff_ffff == 0 {
        return f32::from_bits(1);
    }
    if bits >> 31 == 0 {
        f32::from_bits(bits + 1)
    } else {
        f32::from_bits(bits - 1)
    }
}

/// The next f32 below x (towards −∞); −∞ and NaN are returned unchanged.
pub const fn next_down(x: f32) -> f32 {
    -next_up(-x)
}

/// s + e = a + b exactly, with s = fl(a + b) (Knuth's TwoSum: six operations,
/// no ordering of |a| and |b| needed).
#[inline]
pub fn two_sum(a: f32, b: f32) -> (f32, f32) {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    (s, e)
}

/// hi + lo = a exactly, each half holding at most 12 significant bits
/// (Veltkamp's split with the factor 2¹² + 1), so that products of halves
/// are exact. Valid for |a| < 2¹¹⁵ (the factor must not overflow).
#[inline]
fn split(a: f32) -> (f32, f32) {
    let c = 4097.0 * a;
    let hi = c - (c - a);
    (hi, a - hi)
}

/// p + e = a·b exactly, with p = fl(a·b) (Dekker's TwoProduct, which needs no
/// fused multiply-add). Valid while no partial product over- or underflows.
#[inline]
pub fn two_product(a: f32, b: f32) -> (f32, f32) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
    (p, e)
}

/// p + e = a² exactly, with p = fl(a²): [`two_product`] specialised to a square.
#[inline]
pub fn two_square(a: f32) -> (f32, f32) {
    let p = a * a;
    let (h, l) = split(a);
    let e = ((h * h - p) + 2.0 * h * l) + l * l;
    (p, e)
}

/// Σ aᵢ·bᵢ as accurately as if it were computed in twice the precision and
/// rounded once (Ogita, Rump and Oishi's Dot2): each product is split exactly
/// by [`two_product`], each partial sum by [`two_sum`], and the rounding
/// errors are summed on the side. The error is at most u·|Σ aᵢbᵢ| +
/// γₙ²·Σ|aᵢbᵢ|, so unless the sum cancels by a factor near 2²⁴ the result is
/// within about half an ULP.
#[inline]
pub fn compensated_dot<const N: usize>(a: [f32; N], b: [f32; N]) -> f32 {
    let (mut sum, mut tail) = (0.0, 0.0);
    for i in 0..N {
        let (p, e) = two_product(a[i], b[i]);
        let (s, f) = two_sum(sum, p);
        sum = s;
        tail += e + f;
    }
    sum + tail
}

/// max(|x|, |y|, |z|), NaN if any component is NaN.
///
/// Compared as integers: the bits of non-negative floats order as their
/// values do, with NaN above infinity. That propagates NaN, and it avoids
/// `f32::max`, which is a libm call (`fmaxf`) on cores without `vmaxnm`.
#[inline]
pub fn max_abs(v: glam::Vec3) -> f32 {
    let bits = |x: f32| x.to_bits() & 0x7fff_ffff;
    f32::from_bits(bits(v.x).max(bits(v.y)).max(bits(v.z)))
}

/// |x| + |y| + |z|, rounded; callers inflate it by a γ factor.
#[inline]
pub fn sum_abs(v: glam::Vec3) -> f32 {
    abs(v.x) + abs(v.y) + abs(v.z)
}

/// The power of two s such that m·s lies in [1, 4), for a normal m = `max_abs`
/// of a vector: multiplying by it is exact, so it rescales the vector without
/// changing its direction and keeps squares clear of overflow and underflow.
/// One f32 factor cannot exceed 2¹²⁷, so a subnormal m is only lifted into
/// [2⁻²², 2⁻¹) (squares still normal); a caller that needs [1, 4) multiplies
/// by 2⁶⁴ first. m must be finite and non-zero.
pub fn rescale_factor(m: f32) -> f32 {
    let biased = ((m.to_bits() >> 23) & 0xff) as i32;
    // 2^(127 − e) has the biased exponent 254 − e; clamp it into the normal
    // range (a subnormal m has e = 0 and is lifted by 2¹²⁷).
    let exp = (254 - biased).clamp(1, 254) as u32;
    f32::from_bits(exp << 23)
}

/// The unit vector along v, or `None` if v is zero or not finite.
///
/// The result is unit to within one unit roundoff: `| |u| − 1 | ≤ 2⁻²⁴` plus
/// the rounding of its own three components, which no f32 vector can avoid.
/// Steps:
/// 1. rescale by a power of two (exact), so tiny and huge inputs behave alike;
/// 2. divide by the f32 norm, which leaves |u| within a few u of 1;
/// 3. measure ρ = 1 − |u|² exactly (error-free squares and sums) and scale u by
///    1 + ρ/2, the first-order correction, leaving only the components'
///    final rounding.
pub fn unit_vector<B: Backend>(v: glam::Vec3) -> Option<glam::Vec3> {
    let m = max_abs(v);
    if !(m > 0.0 && m <= f32::MAX) {
        return None;
    }
    let v = v * rescale_factor(m);
    let u = v * B::div(1.0, B::sqrt(v.dot(v)));
    let (sx, ex) = two_square(u.x);
    let (sy, ey) = two_square(u.y);
    let (sz, ez) = two_square(u.z);
    let (s, e1) = two_sum(sx, sy);
    let (s, e2) = two_sum(s, sz);
    // 1 − s is exact (Sterbenz: s is within a few u of 1).
    let rho = (1.0 - s) - (((e1 + e2) + (ex + ey)) + ez);
    Some(u + u * (0.5 * rho))
}

/// v / |v| and |v| for a v of any finite length, or `None` for the zero
/// vector: one square root and one reciprocal when |v|² is comfortably normal
/// (no component's square can then spoil it), [`unit_vector`]'s rescaling
/// otherwise. The unit vector is unit to within `(4 + 2·B::ROUNDINGS)·u`
/// ([`normal_tolerance`](crate::normal_tolerance)); the length is within
/// `(2 + B::ROUNDINGS)·u` of |v| relative (γ₃/2 for |v|², then the root), plus
/// 2⁻⁷⁴ absolute when |v|² underflows.
#[inline]
pub fn normalize<B: Backend>(v: glam::Vec3) -> Option<(glam::Vec3, f32)> {
    let len2 = v.dot(v);
    if (7.9e-31..=1.2e30).contains(&len2) {
        // 2⁻¹⁰⁰ ≤ |v|² ≤ 2¹⁰⁰
        let len = B::sqrt(len2);
        return Some((v * B::div(1.0, len), len));
    }
    let unit = unit_vector::<B>(v)?;
    // The length of the rescaled vector, scaled back (both scalings exact
    // unless the length itself leaves the f32 range).
    let s = rescale_factor(max_abs(v));
    let w = v * s;
    Some((unit, B::sqrt(w.dot(w)) / s))
}

/// |p − c|² − r², accurate even when p lies near the sphere of centre c and
/// radius r, and even when c is huge and p is near the origin.
///
/// Plain f32 loses both ways: p − c drops the low bits of a small p next to
/// a large c (a ground sphere of radius 10⁶ under a camera 10⁻² above it), and
/// |p − c|² − r² cancels to noise near the surface. Here:
/// 1. p − c = h + l exactly (TwoSum per axis);
/// 2. |h|² and r² as exact sums of f32 pairs (TwoSquare), added with
///    compensation (TwoSum), so the cancellation is exact;
/// 3. the cross terms (2h + l)·l, small, in plain arithmetic.
///
/// Returns the value and a bound on its absolute error:
/// `4u·|value| + 32u²·(|p − c|² + r²)` (the first term is the rounding of the
/// final sums, the second that of the compensation terms).
pub fn sphere_excess(p: glam::Vec3, c: glam::Vec3, r: f32) -> (f32, f32) {
    let (hx, lx) = two_sum(p.x, -c.x);
    let (hy, ly) = two_sum(p.y, -c.y);
    let (hz, lz) = two_sum(p.z, -c.z);
    let (sx, ex) = two_square(hx);
    let (sy, ey) = two_square(hy);
    let (sz, ez) = two_square(hz);
    let (sr, er) = two_square(r);
    let (s, e1) = two_sum(sx, sy);
    let (s, e2) = two_sum(s, sz);
    let (s, e3) = two_sum(s, -sr);
    let tails = ((e1 + e2) + e3) + (((ex + ey) + ez) - er);
    let cross = ((2.0 * hx + lx) * lx + (2.0 * hy + ly) * ly) + (2.0 * hz + lz) * lz;
    let value = s + (tails + cross);
    let magnitude = (sx + sy) + (sz + sr);
    let u = UNIT_ROUNDOFF;
    let error = 4.0 * u * abs(value) + 32.0 * u * u * magnitude;
    (value, error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_sum_is_exact() {
        let (s, e) = two_sum(1.0e6, 0.01);
        assert_eq!(s, 1.0e6);
        assert_eq!(f64::from(s) + f64::from(e), 1.0e6_f64 + f64::from(0.01_f32));
    }

    #[test]
    fn two_product_is_exact() {
        for &(a, b) in &[
            (1.0e6_f32, 1.0e6_f32),
            (0.1, 0.3),
            (-3.7e5, 1.2345e-3),
            (16_777_215.0, 3.0),
        ] {
            let (p, e) = two_product(a, b);
            assert_eq!(
                f64::from(p) + f64::from(e),
                f64::from(a) * f64::from(b),
                "{a} * {b}"
            );
            let (p, e) = two_square(a);
            assert_eq!(
                f64::from(p) + f64::from(e),
                f64::from(a) * f64::from(a),
                "{a}²"
            );
        }
    }

    #[test]
    fn next_up_and_down() {
        assert_eq!(next_up(0.0), f32::from_bits(1));
        assert_eq!(next_up(-0.0), f32::from_bits(1));
        assert_eq!(next_down(0.0), -f32::from_bits(1));
        assert_eq!(next_up(1.0), 1.0 + f32::EPSILON);
        assert_eq!(next_up(-1.0), -1.0 + f32::EPSILON / 2.0);
        assert_eq!(next_up(f32::MAX), f32::INFINITY);
        assert_eq!(next_up(f32::INFINITY), f32::INFINITY);
        assert_eq!(next_down(f32::NEG_INFINITY), f32::NEG_INFINITY);
    }

    #[test]
    fn gamma_is_an_upper_bound() {
        let g3 = f64::from(gamma(3));
        let u = f64::from(UNIT_ROUNDOFF);
        assert!(g3 >= 3.0 * u / (1.0 - 3.0 * u));
        assert!(g3 < 3.1 * u);
    }

    #[test]
    fn rescale_factor_brings_into_one_to_four() {
        for &m in &[f32::from_bits(1), 1e-30, 0.3, 1.0, 3.99, 1e30, f32::MAX] {
            let s = rescale_factor(m);
            let scaled = m * s;
            assert!(scaled.is_finite() && scaled > 0.0, "{m}");
            // A subnormal can only be lifted by 2¹²⁷, which leaves it below 1.
            if m >= f32::MIN_POSITIVE {
                assert!((1.0..4.0).contains(&scaled), "{m} → {scaled}");
            }
        }
    }

    #[test]
    fn sphere_excess_of_the_ground_keeps_the_height() {
        // A camera 10⁻² above a ground sphere of radius 10⁶: plain f32 says
        // the camera is on the surface.
        let r = 1.0e6_f32;
        let (value, error) = sphere_excess(
            glam::Vec3::new(0.5, 0.01, -0.25),
            glam::Vec3::new(0.0, -r, 0.0),
            r,
        );
        let exact = {
            let y = f64::from(0.01_f32) + f64::from(r);
            0.25 + 0.0625 + y * y - f64::from(r) * f64::from(r)
        };
        assert!(
            (f64::from(value) - exact).abs() <= f64::from(error),
            "{value} vs {exact}"
        );
        assert!((f64::from(value) - exact).abs() / exact < 1e-6);
    }
}
