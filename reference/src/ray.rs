//! The reference ray: the f32 ray converted exactly to f64, with a unit
//! direction, so that the parameter t is the Euclidean distance from the
//! origin.

use crate::dd::norm;

/// A ray in f64 with a unit direction: the points `origin + t·dir`, t being
/// the distance from `origin`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefRay {
    /// The origin, exactly the f32 origin it was made from.
    pub origin: [f64; 3],
    /// The direction, the f32 direction divided by its length; each
    /// component is within 1.5 f64 ULPs of the exact unit vector.
    pub dir: [f64; 3],
}

impl RefRay {
    /// The reference ray for an f32 origin and (not necessarily unit)
    /// direction.
    ///
    /// The conversion to f64 is exact; the direction is divided by its
    /// length, which is computed to about one f64 ULP after an exact
    /// power-of-two prescaling by the largest component, so that squaring
    /// neither underflows nor overflows.
    /// Returns `None` if the direction is zero or any value is not finite.
    pub fn from_f32(origin: [f32; 3], direction: [f32; 3]) -> Option<RefRay> {
        ExactRay::from_f32(origin, direction).map(|ray| ray.unit())
    }

    /// The point at distance `t` along the ray, `origin + t·dir`, each
    /// component rounded once (a fused multiply-add).
    pub fn at(&self, t: f64) -> [f64; 3] {
        [0, 1, 2].map(|i| t.mul_add(self.dir[i], self.origin[i]))
    }
}

/// The ray exactly as the user gave it: f64 copies of the f32 origin and
/// direction (both exact), and the direction's length. The intersectors
/// solve for the parameter `s` along the exact direction and return the
/// distance `t = s·len`, so the only rounding of the ray is that of `len`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ExactRay {
    /// The origin.
    pub origin: [f64; 3],
    /// The direction as given, not normalised.
    pub dir: [f64; 3],
    /// `|dir|`, within about one f64 ULP.
    pub len: f64,
}

impl ExactRay {
    /// Converts; `None` if the direction is zero or any value is not finite.
    pub fn from_f32(origin: [f32; 3], direction: [f32; 3]) -> Option<ExactRay> {
        let origin = origin.map(f64::from);
        let dir = direction.map(f64::from);
        let finite = origin.iter().chain(&dir).all(|x| x.is_finite());
        let len = norm(dir);
        (finite && len > 0.0).then_some(ExactRay { origin, dir, len })
    }

    /// The same ray with a unit direction.
    pub fn unit(&self) -> RefRay {
        RefRay {
            origin: self.origin,
            dir: self.dir.map(|x| x / self.len),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converts_exactly_and_normalises() {
        let ray = RefRay::from_f32([0.1, -2.0, 3.0], [0.0, 3.0, 4.0]).unwrap();
        assert_eq!(ray.origin, [f64::from(0.1f32), -2.0, 3.0]);
        assert_eq!(ray.dir, [0.0, 0.6, 0.8]);
        let p = ray.at(5.0);
        assert_eq!(p[0], f64::from(0.1f32));
        assert!((p[1] - 1.0).abs() <= f64::EPSILON && (p[2] - 7.0).abs() <= 8.0 * f64::EPSILON);
        let ray = RefRay::from_f32([1.0, 2.0, 3.0], [0.0, -8.0, 0.0]).unwrap();
        assert_eq!(ray.at(2.5), [1.0, -0.5, 3.0]);
    }

    #[test]
    fn tiny_and_huge_directions_normalise() {
        let tiny = f32::from_bits(1); // 2⁻¹⁴⁹
        let ray = RefRay::from_f32([0.0; 3], [tiny, 0.0, 0.0]).unwrap();
        assert_eq!(ray.dir, [1.0, 0.0, 0.0]);
        let ray = RefRay::from_f32([0.0; 3], [f32::MAX, -f32::MAX, 0.0]).unwrap();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!((ray.dir[0] - h).abs() <= f64::EPSILON && (ray.dir[1] + h).abs() <= f64::EPSILON);
    }

    #[test]
    fn rejects_zero_and_non_finite() {
        assert!(RefRay::from_f32([0.0; 3], [0.0, -0.0, 0.0]).is_none());
        assert!(RefRay::from_f32([f32::NAN, 0.0, 0.0], [1.0, 0.0, 0.0]).is_none());
        assert!(RefRay::from_f32([0.0; 3], [f32::INFINITY, 0.0, 0.0]).is_none());
    }
}
