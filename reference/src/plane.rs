//! The plane `a·x + b·y + c·z + d = 0` from the user's raw f32 coefficients
//! (`n = (a, b, c)` any nonzero vector, not normalised). As a solid it is the
//! half-space `n·x + d ≤ 0`, with outward normal `n/|n|`.
//!
//! # Method and accuracy
//!
//! Along the exact ray `o + s·D` (D the f32 direction), `n·(o + s·D) + d = 0`
//! at `s = −(n·o + d)/(n·D)`, and `t = s·|D|`. No normalisation of `n` is
//! needed for t, so none is done. Every product of two f32 values is exact in
//! f64, so both dot products are computed exactly to double-double by
//! summing exact products: the level `n·o + d` keeps its accuracy when the
//! origin is near the plane, and `n·D` is zero exactly when the ray is
//! parallel. The quotient is formed in double-double too, so the only
//! roundings of size u = 2⁻⁵³ are those of `|D|` (about one) and of the
//! final product (one half): t has a relative error below 2u ≈ 2.2·10⁻¹⁶ of
//! the exact answer for the f32 inputs, on every ray, grazing ones included.

use crate::dd::{dot, norm, Dd};
use crate::hit::{RefHit, RefSpan};
use crate::ray::ExactRay;

/// The crossing of the plane with `t_min < t < t_max` (open range), t being
/// the distance along the ray; `entering` is `n·D < 0` (the ray goes into the
/// half-space) and `normal` is `n/|n|`.
///
/// Returns `None` for a ray parallel to the plane (`n·D = 0` exactly), a
/// crossing outside the range, or invalid input (zero or non-finite
/// direction or normal, non-finite values).
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    coeffs: [f32; 4],
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    let (half_space, crossing) = crossing(origin, direction, coeffs)?;
    match crossing {
        Crossing::At { t, entering } if t_min < t && t < t_max => Some(RefHit {
            t,
            normal: half_space.normal(),
            entering,
        }),
        _ => None,
    }
}

/// The half-space's interval along the whole line, if it shares a point
/// with the open range `(t_min, t_max)`: `[t, +∞)` for a ray entering at t,
/// `(−∞, t]` for one leaving, `(−∞, +∞)` for a parallel ray whose origin is
/// inside (`n·o + d ≤ 0`); empty for a parallel ray outside, no overlap, or
/// invalid input.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    coeffs: [f32; 4],
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    let Some((_, crossing)) = crossing(origin, direction, coeffs) else {
        return Vec::new();
    };
    let (t_enter, t_exit) = match crossing {
        Crossing::At { t, entering: true } => (t, f64::INFINITY),
        Crossing::At { t, entering: false } => (f64::NEG_INFINITY, t),
        Crossing::Parallel { inside: true } => (f64::NEG_INFINITY, f64::INFINITY),
        Crossing::Parallel { inside: false } => return Vec::new(),
    };
    let span = RefSpan { t_enter, t_exit };
    Some(span)
        .filter(|span| span.overlaps(t_min, t_max))
        .into_iter()
        .collect()
}

/// The distance `|n·p + d| / |n|` from `point` to the plane, within a few f64
/// ULPs (the level is computed in double-double). NaN for invalid
/// coefficients or a non-finite point.
pub fn distance_to_surface(point: [f64; 3], coeffs: [f32; 4]) -> f64 {
    match (HalfSpace::new(coeffs), point.iter().all(|x| x.is_finite())) {
        (Some(half_space), true) => half_space.level(point).to_f64().abs() / norm(half_space.n),
        _ => f64::NAN,
    }
}

/// Whether `point` is in the closed half-space `n·p + d ≤ 0`, decided
/// from the double-double level (exact in sign unless the level is below
/// ~10⁻³⁰ of its terms). False for invalid coefficients or a non-finite point.
pub fn contains(point: [f64; 3], coeffs: [f32; 4]) -> bool {
    match (HalfSpace::new(coeffs), point.iter().all(|x| x.is_finite())) {
        (Some(half_space), true) => half_space.level(point).signum() <= 0.0,
        _ => false,
    }
}

/// Valid coefficients in f64: finite, with a nonzero normal.
struct HalfSpace {
    n: [f64; 3],
    d: f64,
}

impl HalfSpace {
    fn new(coeffs: [f32; 4]) -> Option<HalfSpace> {
        let [a, b, c, d] = coeffs.map(f64::from);
        let valid = coeffs.iter().all(|x| x.is_finite()) && [a, b, c] != [0.0; 3];
        valid.then_some(HalfSpace { n: [a, b, c], d })
    }

    /// `n·p + d` in double-double: the products are exact (TwoProduct), so
    /// the only errors are the double-double sums'.
    fn level(&self, p: [f64; 3]) -> Dd {
        dot(self.n, p) + Dd::from_f64(self.d)
    }

    /// The outward unit normal `n/|n|`.
    fn normal(&self) -> [f64; 3] {
        let len = norm(self.n);
        self.n.map(|x| x / len)
    }
}

/// Where the line `o + s·D` meets the plane.
enum Crossing {
    /// `n·D = 0`: the whole line is inside or outside.
    Parallel { inside: bool },
    /// A single crossing at distance `t` (any sign).
    At { t: f64, entering: bool },
}

/// `None` for invalid input.
fn crossing(
    origin: [f32; 3],
    direction: [f32; 3],
    coeffs: [f32; 4],
) -> Option<(HalfSpace, Crossing)> {
    let ray = ExactRay::from_f32(origin, direction)?;
    let half_space = HalfSpace::new(coeffs)?;
    // Level of the origin: cancels when the origin is near the plane.
    let level = half_space.level(ray.origin);
    // Rate of change of the level along D: exact zero test for parallel rays.
    let rate = dot(half_space.n, ray.dir);
    let crossing = if rate.signum() == 0.0 {
        Crossing::Parallel {
            inside: level.signum() <= 0.0,
        }
    } else {
        Crossing::At {
            // The quotient in double-double: only |D| and the last product round.
            t: -(level / rate).mul_f64(ray.len).to_f64(),
            entering: rate.signum() < 0.0,
        }
    };
    Some((half_space, crossing))
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: (f64, f64) = (0.0, f64::INFINITY);

    #[test]
    fn head_on_with_unnormalised_coefficients() {
        // 2z = 0, i.e. z = 0; from z = 5 straight down.
        let h = closest_hit(
            [1.0, 2.0, 5.0],
            [0.0, 0.0, -3.0],
            [0.0, 0.0, 2.0, 0.0],
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert_eq!(h.t, 5.0);
        assert_eq!(h.normal, [0.0, 0.0, 1.0]);
        assert!(h.entering);
    }

    #[test]
    fn leaving_the_half_space() {
        // x + y − 2 = 0; from the origin (inside) along +x.
        let coeffs = [1.0, 1.0, 0.0, -2.0];
        let h = closest_hit([0.0; 3], [1.0, 0.0, 0.0], coeffs, ALL.0, ALL.1).unwrap();
        assert_eq!(h.t, 2.0);
        assert!(!h.entering);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        assert!((h.normal[0] - s).abs() <= f64::EPSILON && (h.normal[1] - s).abs() <= f64::EPSILON);
        // Slanted: along (1, 1, 0)/√2 the plane is √2 away.
        let h = closest_hit([0.0; 3], [1.0, 1.0, 0.0], coeffs, ALL.0, ALL.1).unwrap();
        assert!((h.t - 2f64.sqrt()).abs() <= f64::EPSILON);
        let spans = spans([0.0; 3], [1.0, 0.0, 0.0], coeffs, ALL.0, ALL.1);
        assert_eq!(
            spans,
            vec![RefSpan {
                t_enter: f64::NEG_INFINITY,
                t_exit: 2.0
            }]
        );
    }

    #[test]
    fn entering_span_and_range() {
        let coeffs = [0.0, 0.0, 2.0, 0.0];
        let (o, d) = ([0.0, 0.0, 5.0], [0.0, 0.0, -1.0]);
        assert_eq!(
            spans(o, d, coeffs, ALL.0, ALL.1),
            vec![RefSpan {
                t_enter: 5.0,
                t_exit: f64::INFINITY
            }]
        );
        // Behind the origin: no hit forward, but the span still overlaps.
        let up = [0.0, 0.0, 1.0];
        assert!(closest_hit(o, up, coeffs, ALL.0, ALL.1).is_none());
        assert!(spans(o, up, coeffs, ALL.0, ALL.1).is_empty());
        assert_eq!(spans(o, up, coeffs, -10.0, ALL.1).len(), 1);
        assert!(closest_hit(o, d, coeffs, 5.0, 9.0).is_none());
        assert!(closest_hit(o, d, coeffs, 0.0, 5.0).is_none());
    }

    #[test]
    fn parallel_rays() {
        let coeffs = [1.0, 1.0, 0.0, -2.0];
        let d = [1.0, -1.0, 0.0];
        assert!(closest_hit([0.0; 3], d, coeffs, ALL.0, ALL.1).is_none());
        let inside = spans([0.0; 3], d, coeffs, ALL.0, ALL.1);
        assert_eq!(
            inside,
            vec![RefSpan {
                t_enter: f64::NEG_INFINITY,
                t_exit: f64::INFINITY
            }]
        );
        // On the plane counts as inside; beyond it, outside.
        assert_eq!(spans([1.0, 1.0, 0.0], d, coeffs, ALL.0, ALL.1).len(), 1);
        assert!(spans([3.0, 0.0, 0.0], d, coeffs, ALL.0, ALL.1).is_empty());
    }

    #[test]
    fn origin_near_the_plane_keeps_full_accuracy() {
        // Plane 3x − 1 = 0; origin x = fl32(1/3) = 1/3 + 2⁻²⁵/3, so the
        // level is 3·x − 1 = 2⁻²⁵ exactly.
        let coeffs = [3.0, 0.0, 0.0, -1.0];
        let o = [1.0f32 / 3.0, 0.0, 0.0];
        let h = closest_hit(o, [-1.0, 0.0, 0.0], coeffs, ALL.0, ALL.1).unwrap();
        let expected = 2f64.powi(-25) / 3.0;
        assert!(((h.t - expected) / expected).abs() < 1e-15);
        assert!(h.entering);
        let h = closest_hit(o, [-1.0, 1.0, 0.0], coeffs, ALL.0, ALL.1).unwrap();
        let expected = 2f64.powi(-25) * 2f64.sqrt() / 3.0;
        assert!(((h.t - expected) / expected).abs() < 1e-15);
    }

    #[test]
    fn nearly_parallel_ray_is_still_a_crossing() {
        // n·D = 2⁻¹⁴⁹ exactly: a crossing very far away, not a parallel miss.
        let tiny = f32::from_bits(1);
        let h = closest_hit(
            [0.0, 0.0, -1.0],
            [1.0, 0.0, tiny],
            [0.0, 0.0, 1.0, 0.0],
            ALL.0,
            ALL.1,
        )
        .unwrap();
        assert!(((h.t - 2f64.powi(149)) / h.t).abs() < 1e-15);
    }

    #[test]
    fn distance_and_containment() {
        let coeffs = [0.0, 0.0, 2.0, -2.0]; // z = 1
        assert_eq!(distance_to_surface([5.0, 5.0, 3.0], coeffs), 2.0);
        assert_eq!(distance_to_surface([5.0, 5.0, -1.0], coeffs), 2.0);
        assert!(contains([0.0; 3], coeffs));
        assert!(contains([0.0, 0.0, 1.0], coeffs));
        assert!(!contains([0.0, 0.0, 1.0 + f64::EPSILON], coeffs));
        let d = distance_to_surface([0.0, 0.0, 1.0 + f64::EPSILON], coeffs);
        assert_eq!(d, f64::EPSILON);
        assert!(distance_to_surface([0.0; 3], [0.0, 0.0, 0.0, 1.0]).is_nan());
        assert!(!contains([0.0; 3], [0.0, 0.0, 0.0, -1.0]));
        assert!(closest_hit([0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0], 0.0, 1.0).is_none());
    }
}
