//! Double-double arithmetic: an unevaluated sum `hi + lo` of two f64 values,
//! about 106 significant bits.
//!
//! Built on the error-free transformations TwoSum (Knuth) and TwoProduct (one
//! fused multiply-add), with the addition and multiplication algorithms
//! analysed by Joldes, Muller and Popescu, "Tight and rigorous error bounds
//! for basic building blocks of double-word arithmetic" (ACM TOMS 44, 2017):
//! relative error below 3u² for a sum and 7u² for a product, u = 2⁻⁵³.
//! TwoProduct is exact as long as the product's rounding error is above
//! f64's subnormal range (|a·b| ≥ 2⁻⁹⁶⁹); f32 data and the distances built
//! from it stay far above that.
//!
//! `f64::mul_add` is a correctly rounded fused multiply-add on every target
//! (in software where the hardware has none), so the reference is
//! bit-reproducible.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Dd {
    /// The f64 nearest the value.
    pub hi: f64,
    /// The remainder, `value − hi`.
    pub lo: f64,
}

/// `a + b` exactly, as `(fl(a + b), error)`; no ordering of `a`, `b` needed.
pub(crate) fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let b_virtual = s - a;
    let a_virtual = s - b_virtual;
    let lo = (a - a_virtual) + (b - b_virtual);
    Dd { hi: s, lo }
}

/// `a + b` exactly, given `|a| ≥ |b|` (or `a == 0`).
fn fast_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

/// `a · b` exactly, as `(fl(a · b), error)`: the fused multiply-add returns
/// the rounding error of the product without rounding it again.
pub(crate) fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd {
        hi: p,
        lo: a.mul_add(b, -p),
    }
}

impl Dd {
    /// The double-double equal to `x`.
    pub fn from_f64(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    /// The f64 nearest the value (`hi + lo` rounded once).
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// `self · x` for an f64 `x` (relative error ≤ 2u²).
    pub fn mul_f64(self, x: f64) -> Dd {
        let p = two_prod(self.hi, x);
        // The low part's product is small; one rounding of it costs only u².
        let lo = self.lo.mul_add(x, p.lo);
        fast_two_sum(p.hi, lo)
    }

    /// `self²`, a special case of the product.
    pub fn square(self) -> Dd {
        self * self
    }

    /// Sign of the value: −1, 0 or +1 (`hi` carries it, since `|lo| ≤ ulp(hi)/2`).
    pub fn signum(self) -> f64 {
        let v = if self.hi != 0.0 { self.hi } else { self.lo };
        if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
}

impl Add for Dd {
    type Output = Dd;
    /// Sum with relative error ≤ 3u² (the "accurate" algorithm, which stays
    /// accurate under cancellation, unlike the one-TwoSum "sloppy" sum).
    fn add(self, other: Dd) -> Dd {
        let s = two_sum(self.hi, other.hi);
        let t = two_sum(self.lo, other.lo);
        let v = fast_two_sum(s.hi, s.lo + t.hi);
        fast_two_sum(v.hi, t.lo + v.lo)
    }
}

impl Neg for Dd {
    type Output = Dd;
    /// Exact negation.
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    /// Difference, as the sum with the exact negation.
    fn sub(self, other: Dd) -> Dd {
        self + (-other)
    }
}

impl Mul for Dd {
    type Output = Dd;
    /// Product with relative error < 7u²: the exact product of the high
    /// parts plus the two cross terms (`lo · lo` is below u² and dropped).
    fn mul(self, other: Dd) -> Dd {
        let p = two_prod(self.hi, other.hi);
        let cross = self.hi.mul_add(other.lo, self.lo * other.hi);
        fast_two_sum(p.hi, p.lo + cross)
    }
}

impl Div for Dd {
    type Output = Dd;
    /// Quotient with relative error of order u²: the f64 quotient of the
    /// high parts, corrected by the quotient of the double-double remainder.
    fn div(self, other: Dd) -> Dd {
        let q1 = self.hi / other.hi;
        let remainder = self - other.mul_f64(q1);
        let q2 = remainder.hi / other.hi;
        fast_two_sum(q1, q2)
    }
}

/// `Σ aᵢ·bᵢ` with each product exact and the sum in double-double: the
/// compensated dot product, accurate even when the sum cancels.
pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> Dd {
    two_prod(a[0], b[0]) + two_prod(a[1], b[1]) + two_prod(a[2], b[2])
}

/// The Euclidean norm of `v`, within about one f64 ULP.
///
/// `v` is first scaled by the power of two nearest its largest component
/// (exact), so squaring neither overflows nor underflows for any finite `v`;
/// the sum of squares is then exact to double-double precision, and one
/// Newton correction of the square root brings it to the nearest f64 or its
/// neighbour. Returns 0 for the zero vector.
pub(crate) fn norm(v: [f64; 3]) -> f64 {
    let largest = v[0].abs().max(v[1].abs()).max(v[2].abs());
    if largest == 0.0 || !largest.is_finite() {
        return largest;
    }
    let scale = power_of_two_near(largest);
    let w = v.map(|x| x / scale); // exact: division by a power of two
    let sum = dot(w, w);
    let root = sum.hi.sqrt();
    // Newton on s² = sum: the residual sum − root² is exact via mul_add.
    let residual = (-root).mul_add(root, sum.hi) + sum.lo;
    (root + residual / (2.0 * root)) * scale
}

/// `2^e` with `2^e ≤ x < 2^(e+1)`, for finite `x > 0` (subnormal `x` maps to
/// `2^-1022`, which is close enough for scaling).
fn power_of_two_near(x: f64) -> f64 {
    // Keep only the exponent bits: the result is x with its significand set to 1.
    let bits = x.to_bits() & 0x7ff0_0000_0000_0000;
    if bits == 0 {
        f64::MIN_POSITIVE
    } else {
        f64::from_bits(bits)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_sum_recovers_the_lost_low_bits() {
        let s = two_sum(1.0, 1e-20);
        assert_eq!(s.hi, 1.0);
        assert_eq!(s.lo, 1e-20);
        let s = two_sum(1e-20, -1.0);
        assert_eq!((s.hi, s.lo), (-1.0, 1e-20));
    }

    #[test]
    fn two_prod_is_exact() {
        // (1 + 2⁻³⁰)² = 1 + 2⁻²⁹ + 2⁻⁶⁰: the last term is the rounding error.
        let x = 1.0 + 2f64.powi(-30);
        let p = two_prod(x, x);
        assert_eq!(p.hi, 1.0 + 2f64.powi(-29));
        assert_eq!(p.lo, 2f64.powi(-60));
    }

    #[test]
    fn sum_survives_cancellation() {
        // (1 + 2⁻⁶⁰) − 1 in double-double is 2⁻⁶⁰ exactly.
        let a = two_sum(1.0, 2f64.powi(-60));
        let d = a - Dd::from_f64(1.0);
        assert_eq!(d.to_f64(), 2f64.powi(-60));
        assert_eq!(d.signum(), 1.0);
        assert_eq!((a - a).signum(), 0.0);
    }

    #[test]
    fn product_keeps_106_bits() {
        // (1 + 2⁻⁴⁰)(1 − 2⁻⁴⁰) = 1 − 2⁻⁸⁰.
        let a = Dd::from_f64(1.0 + 2f64.powi(-40));
        let b = Dd::from_f64(1.0 - 2f64.powi(-40));
        let p = a * b - Dd::from_f64(1.0);
        assert_eq!(p.to_f64(), -(2f64.powi(-80)));
        let q = a.mul_f64(1.0 - 2f64.powi(-40)) - Dd::from_f64(1.0);
        assert_eq!(q.to_f64(), -(2f64.powi(-80)));
    }

    #[test]
    fn quotient_keeps_106_bits() {
        // 1/3 in double-double times 3 is 1 to within 2⁻¹⁰⁴.
        let third = Dd::from_f64(1.0) / Dd::from_f64(3.0);
        let error = third.mul_f64(3.0) - Dd::from_f64(1.0);
        assert!(error.to_f64().abs() < 2f64.powi(-104));
        assert!(third.lo != 0.0);
        // (1 − 2⁻⁸⁰)/(1 + 2⁻⁴⁰) = 1 − 2⁻⁴⁰ exactly.
        let num = two_sum(1.0, -(2f64.powi(-80)));
        let q = num / Dd::from_f64(1.0 + 2f64.powi(-40));
        assert_eq!((q - Dd::from_f64(1.0 - 2f64.powi(-40))).to_f64(), 0.0);
    }

    #[test]
    fn norm_is_accurate_and_scale_free() {
        assert_eq!(norm([3.0, 4.0, 0.0]), 5.0);
        assert_eq!(norm([0.0, 0.0, 0.0]), 0.0);
        assert_eq!(norm([3e300, 4e300, 0.0]), 5e300);
        let tiny = 2f64.powi(-1040); // subnormal
        assert_eq!(norm([3.0 * tiny, 4.0 * tiny, 0.0]), 5.0 * tiny);
        assert_eq!(norm([-2.0, 0.0, 0.0]), 2.0);
        let s = norm([1.0, 1.0, 1.0]);
        assert!((s - 3f64.sqrt()).abs() <= f64::EPSILON * s);
    }
}
