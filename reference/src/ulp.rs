//! Units in the last place of f32, measured in f64.

/// The spacing of f32 numbers at `|x|`: `2^(e−23)` for `|x|` in
/// `[2^e, 2^(e+1))` with `e ≥ −126`, and `2⁻¹⁴⁹` (the subnormal spacing) for
/// `|x| < 2⁻¹²⁶`, including zero. Beyond the f32 range (`|x| ≥ 2¹²⁸`,
/// infinity included) it stays `2¹⁰⁴`, the spacing of the top binade. NaN
/// gives NaN. Exact: the result is a power of two built from `x`'s exponent.
pub fn f32_spacing(x: f64) -> f64 {
    let a = x.abs();
    if a.is_nan() {
        return f64::NAN;
    }
    if a < pow2(-126) {
        return pow2(-149);
    }
    if a >= pow2(128) {
        return pow2(104);
    }
    // 2^e: a with its significand bits cleared (a is a normal f64 here).
    let binade = f64::from_bits(a.to_bits() & 0x7ff0_0000_0000_0000);
    binade * pow2(-23)
}

/// `2^e` exactly, for `e` in f64's normal exponent range.
const fn pow2(e: i32) -> f64 {
    f64::from_bits(((1023 + e) as u64) << 52)
}

/// The error of an f32 result in f32 ULPs of the reference:
/// `|t32 − t_ref| / f32_spacing(t_ref)`. Infinite if `t32` is infinite and
/// `t_ref` finite; NaN if either is NaN.
pub fn ulp_error(t32: f32, t_ref: f64) -> f64 {
    (f64::from(t32) - t_ref).abs() / f32_spacing(t_ref)
}

/// `x` moved by exactly `|ulps|` representable f32 values, up for `ulps > 0`
/// and down for `ulps < 0`.
///
/// Zero is one point: `−0` and `+0` both step up to the smallest positive
/// subnormal and down to its negative. Stepping past `±f32::MAX` gives
/// `±∞`; infinities are returned unchanged, and NaN stays NaN, so a finite
/// input never gives NaN.
pub fn step_f32(x: f32, ulps: i32) -> f32 {
    if !x.is_finite() {
        return x;
    }
    // Map f32 to a signed integer in value order, with ±0 both at 0; +∞ is
    // the key right after f32::MAX.
    const INFINITY_KEY: i64 = 0x7f80_0000;
    let magnitude = i64::from(x.to_bits() & 0x7fff_ffff);
    let key = if x.is_sign_negative() {
        -magnitude
    } else {
        magnitude
    };
    let moved = (key + i64::from(ulps)).clamp(-INFINITY_KEY, INFINITY_KEY);
    let bits = u32::try_from(moved.unsigned_abs()).expect("clamped to the f32 range");
    let magnitude = f32::from_bits(bits);
    if moved < 0 {
        -magnitude
    } else {
        magnitude
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: f32 = f32::from_bits(1); // 2⁻¹⁴⁹

    #[test]
    fn spacing_at_powers_of_two() {
        assert_eq!(f32_spacing(1.0), 2f64.powi(-23));
        assert_eq!(f32_spacing(-1.0), 2f64.powi(-23));
        assert_eq!(f32_spacing(2.0), 2f64.powi(-22));
        assert_eq!(f32_spacing(1.999_999_999), 2f64.powi(-23));
        assert_eq!(f32_spacing(0.75), 2f64.powi(-24));
        assert_eq!(f32_spacing(1.0 - f64::EPSILON / 2.0), 2f64.powi(-24));
        assert_eq!(f32_spacing(1024.0), 2f64.powi(-13));
        assert_eq!(f32_spacing(2f64.powi(127)), 2f64.powi(104));
        assert_eq!(f32_spacing(f64::INFINITY), 2f64.powi(104));
        assert!(f32_spacing(f64::NAN).is_nan());
    }

    #[test]
    fn spacing_at_and_below_the_normal_range() {
        let min_normal = 2f64.powi(-126);
        assert_eq!(f32_spacing(min_normal), 2f64.powi(-149));
        assert_eq!(f32_spacing(2.0 * min_normal), 2f64.powi(-148));
        assert_eq!(f32_spacing(min_normal * 0.5), 2f64.powi(-149));
        assert_eq!(f32_spacing(1e-300), 2f64.powi(-149));
        assert_eq!(f32_spacing(0.0), 2f64.powi(-149));
        assert_eq!(f32_spacing(-0.0), 2f64.powi(-149));
    }

    #[test]
    fn spacing_matches_the_next_f32() {
        let mut x = TINY;
        while x < f32::MAX / 3.0 {
            let next = step_f32(x, 1);
            assert_eq!(
                f64::from(next) - f64::from(x),
                f32_spacing(f64::from(x)),
                "at {x:e}"
            );
            x = x * 3.3 + TINY;
        }
    }

    #[test]
    fn ulp_error_counts_steps() {
        assert_eq!(ulp_error(step_f32(1.0, 3), 1.0), 3.0);
        assert_eq!(ulp_error(step_f32(1.0, -3), 1.0), 1.5);
        assert_eq!(ulp_error(1.0, 1.0 + 2f64.powi(-25)), 0.25);
        assert_eq!(ulp_error(f32::INFINITY, 1.0), f64::INFINITY);
    }

    #[test]
    fn steps_cross_zero_as_one_point() {
        assert_eq!(step_f32(0.0, 1).to_bits(), TINY.to_bits());
        assert_eq!(step_f32(-0.0, 1).to_bits(), TINY.to_bits());
        assert_eq!(step_f32(0.0, -1).to_bits(), (-TINY).to_bits());
        assert_eq!(step_f32(TINY, -2).to_bits(), (-TINY).to_bits());
        assert_eq!(step_f32(-TINY, 2).to_bits(), TINY.to_bits());
        assert_eq!(step_f32(TINY, -1), 0.0);
        assert_eq!(step_f32(0.0, 2), 2.0 * TINY);
    }

    #[test]
    fn steps_through_subnormals_and_normals() {
        let largest_subnormal = f32::from_bits(0x007f_ffff);
        assert_eq!(step_f32(f32::MIN_POSITIVE, -1), largest_subnormal);
        assert_eq!(step_f32(largest_subnormal, 1), f32::MIN_POSITIVE);
        assert_eq!(step_f32(1.0, 1), 1.0 + f32::EPSILON);
        assert_eq!(step_f32(1.0, -1), 1.0 - f32::EPSILON / 2.0);
        assert_eq!(step_f32(-1.0, 1), -1.0 + f32::EPSILON / 2.0);
        assert_eq!(step_f32(-1.0, -2), -1.0 - 2.0 * f32::EPSILON);
        assert_eq!(step_f32(1.5, 0), 1.5);
        assert_eq!(step_f32(step_f32(0.1, 1000), -1000), 0.1);
    }

    #[test]
    fn steps_at_the_ends_of_the_range() {
        assert_eq!(step_f32(f32::MAX, 1), f32::INFINITY);
        assert_eq!(step_f32(f32::MAX, i32::MAX), f32::INFINITY);
        assert_eq!(step_f32(-f32::MAX, -1), f32::NEG_INFINITY);
        assert_eq!(step_f32(f32::INFINITY, -5), f32::INFINITY);
        assert_eq!(step_f32(f32::NEG_INFINITY, 5), f32::NEG_INFINITY);
        assert_eq!(step_f32(f32::MAX, -1).to_bits(), f32::MAX.to_bits() - 1);
        assert_eq!(step_f32(0.0, i32::MIN), f32::NEG_INFINITY);
        assert!(step_f32(f32::NAN, 1).is_nan());
    }
}
