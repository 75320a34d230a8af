//! The k-DOP `loᵢ ≤ Nᵢ·p ≤ hiᵢ` (i < K) from the user's f32 directions and
//! bounds, its test cases (14-DOPs: K = 7), and their [`Case`] impl.
//!
//! # Method and accuracy
//!
//! The k-DOP is the intersection of the 2K half-spaces `Nᵢ·p − hiᵢ ≤ 0` and
//! `−Nᵢ·p + loᵢ ≤ 0`, answered with [`crate::plane`]'s double-double
//! half-spaces (t within 2u, u = 2⁻⁵³, on every ray): the span is the
//! intersection of their spans, the "hit" its first end in the range.

use crate::hit::{RefHit, RefSpan};
use crate::measure::Case;
use crate::plane;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The number of directions of the test cases' k-DOPs (a 14-DOP).
pub const K: usize = 7;

/// The 14-DOP's directions: the box axes and the four cube diagonals.
pub const AXES: [[f32; 3]; K] = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, 0.0, 1.0],
    [1.0, 1.0, 1.0],
    [1.0, -1.0, 1.0],
    [1.0, 1.0, -1.0],
    [-1.0, 1.0, 1.0],
];

/// The k-DOP's interval along the whole line, or `None` if the line misses
/// it (or the input is invalid, `lo > hi` included).
pub fn span(
    origin: [f32; 3],
    direction: [f32; 3],
    normals: &[[f32; 3]],
    lo: &[f32],
    hi: &[f32],
) -> Option<RefSpan> {
    let all = (f64::NEG_INFINITY, f64::INFINITY);
    let mut out = RefSpan {
        t_enter: f64::NEG_INFINITY,
        t_exit: f64::INFINITY,
    };
    for ((n, &l), &h) in normals.iter().zip(lo).zip(hi) {
        if l > h || l.is_nan() || h.is_nan() {
            return None;
        }
        for coeffs in [[n[0], n[1], n[2], -h], [-n[0], -n[1], -n[2], l]] {
            let s = *plane::spans(origin, direction, coeffs, all.0, all.1).first()?;
            out.t_enter = out.t_enter.max(s.t_enter);
            out.t_exit = out.t_exit.min(s.t_exit);
        }
    }
    (out.t_enter <= out.t_exit).then_some(out)
}

/// A ray and a 14-DOP on [`AXES`], as the f32 values a user passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KdopCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The lower bounds, one per direction of [`AXES`].
    pub lo: [f32; K],
    /// The upper bounds.
    pub hi: [f32; K],
}

impl KdopCase {
    /// The reference's first end of the span in the open range: the entry
    /// if it lies there, else the exit (`entering` says which; the normal
    /// is not computed and left zero).
    pub fn first_end(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        let s = span(self.origin, self.direction, &AXES, &self.lo, &self.hi)?;
        let hit = |t, entering| RefHit {
            t,
            normal: [0.0; 3],
            entering,
        };
        if t_min < s.t_enter && s.t_enter < t_max {
            Some(hit(s.t_enter, true))
        } else if t_min < s.t_exit && s.t_exit < t_max {
            Some(hit(s.t_exit, false))
        } else {
            None
        }
    }
}

impl Case for KdopCase {
    /// Origin, direction, lo, hi: 20 values (the axes are fixed).
    fn inputs(&self) -> Vec<f32> {
        let mut v = Vec::with_capacity(6 + 2 * K);
        v.extend_from_slice(&self.origin);
        v.extend_from_slice(&self.direction);
        v.extend_from_slice(&self.lo);
        v.extend_from_slice(&self.hi);
        v
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        assert_eq!(inputs.len(), 6 + 2 * K, "a k-DOP case has 20 inputs");
        let mut lo = [0.0; K];
        let mut hi = [0.0; K];
        lo.copy_from_slice(&inputs[6..6 + K]);
        hi.copy_from_slice(&inputs[6 + K..]);
        KdopCase {
            origin: [inputs[0], inputs[1], inputs[2]],
            direction: [inputs[3], inputs[4], inputs[5]],
            lo,
            hi,
        }
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        self.first_end(t_min, t_max)
    }
}

/// Uniform on the unit sphere, by rejection from the cube.
fn unit_vector(rng: &mut Pcg64) -> [f64; 3] {
    loop {
        let p: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..1.0));
        let l2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
        if (1e-4..=1.0).contains(&l2) {
            return p.map(|x| x / l2.sqrt());
        }
    }
}

/// Rays toward 14-DOPs at distance-to-size ratio `scale`.
///
/// Per case: a size r = 0.5·4^u (log-uniform in [0.5, 2)) and a centre in
/// [−2, 2)³; the 14-DOP is the tightest one (in f64, each bound rounded
/// outward to f32) around 8 points uniform in the ball of radius r about the
/// centre; origin at distance `scale·r·(1 + u′)` in a uniform direction;
/// direction aimed at `centre + 1.5·r·q`, q uniform in the unit ball, in
/// f32. About half the far rays meet it.
pub fn kdop_cases(scale: f64, count: usize, seed: u64) -> Vec<KdopCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let r = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let c: [f64; 3] = [(); 3].map(|_| rng.random_range(-2.0..2.0));
            let points: Vec<[f64; 3]> = (0..8)
                .map(|_| {
                    let v = unit_vector(&mut rng);
                    let k = r * rng.random::<f64>().cbrt();
                    [0, 1, 2].map(|i| c[i] + k * v[i])
                })
                .collect();
            let mut lo = [0.0f32; K];
            let mut hi = [0.0f32; K];
            for (i, n) in AXES.iter().enumerate() {
                let dots = points.iter().map(|p| {
                    f64::from(n[0]) * p[0] + f64::from(n[1]) * p[1] + f64::from(n[2]) * p[2]
                });
                let (a, b) = dots.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x), b.max(x))
                });
                lo[i] = down(a);
                hi[i] = up(b);
            }
            let w = unit_vector(&mut rng);
            let distance = scale * r * (1.0 + rng.random::<f64>());
            let origin = [0, 1, 2].map(|i| (c[i] + distance * w[i]) as f32);
            let q = unit_vector(&mut rng);
            let k = 1.5 * r * rng.random::<f64>().cbrt();
            let target = [0, 1, 2].map(|i| (c[i] + k * q[i]) as f32);
            KdopCase {
                origin,
                direction: [0, 1, 2].map(|i| target[i] - origin[i]),
                lo,
                hi,
            }
        })
        .collect()
}

/// The greatest f32 at most x (x finite and within the f32 range).
fn down(x: f64) -> f32 {
    let y = x as f32;
    if f64::from(y) <= x {
        y
    } else if y > 0.0 {
        f32::from_bits(y.to_bits() - 1)
    } else if y == 0.0 {
        -f32::from_bits(1)
    } else {
        f32::from_bits(y.to_bits() + 1)
    }
}

/// The least f32 at least x.
fn up(x: f64) -> f32 {
    -down(-x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_as_a_kdop() {
        // The unit cube and its diagonal slabs, loose enough not to cut it.
        let lo = [0.0, 0.0, 0.0, 0.0, -1.0, -1.0, -1.0];
        let hi = [1.0, 1.0, 1.0, 3.0, 2.0, 2.0, 2.0];
        let s = span([0.5, 0.5, -2.0], [0.0, 0.0, 1.0], &AXES, &lo, &hi).unwrap();
        assert_eq!((s.t_enter, s.t_exit), (2.0, 3.0));
        // A diagonal slab that cuts the corner (1, 1, 1) off: x + y + z ≤ 2.5.
        let mut hi2 = hi;
        hi2[3] = 2.5;
        let s = span([-1.0; 3], [1.0; 3], &AXES, &lo, &hi2).unwrap();
        let third = 3f64.sqrt();
        assert!((s.t_exit - 5.5 / third).abs() < 1e-12);
        assert!(span([5.0, 5.0, 5.0], [1.0, 0.0, 0.0], &AXES, &lo, &hi).is_none());
    }

    #[test]
    fn cases_round_trip_and_hit_about_half() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = kdop_cases(scale, 2000, 3);
            let hits = cases
                .iter()
                .filter(|c| c.first_end(0.0, f64::INFINITY).is_some())
                .count() as f64
                / 2000.0;
            assert!((0.2..0.8).contains(&hits), "scale {scale}: {hits}");
            for c in &cases {
                assert_eq!(KdopCase::from_inputs(&c.inputs()), *c);
            }
        }
        assert!(down(0.1) as f64 <= 0.1 && up(0.1) as f64 >= 0.1);
    }
}
