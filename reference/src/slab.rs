//! The slab `lo ≤ n·p ≤ hi` from the user's f32 normal `n = (a, b, c)` (not
//! normalised) and offsets, its test cases, and their [`Case`] impl.
//!
//! # Method and accuracy
//!
//! The slab is the intersection of the half-spaces `n·p − hi ≤ 0` and
//! `−n·p + lo ≤ 0`, and the reference answers it with [`crate::plane`]'s
//! double-double half-spaces (t within 2u, u = 2⁻⁵³, of the exact answer for
//! the f32 inputs, on every ray): the span is the intersection of the two
//! half-spaces' spans, the closest hit its first end in the range, the
//! normal that of the face the end lies on.

use crate::hit::{RefHit, RefSpan};
use crate::measure::Case;
use crate::plane;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// The coefficients of the two faces as half-spaces: `n·p − hi ≤ 0` (facing
/// +n) and `−n·p + lo ≤ 0` (facing −n).
fn faces(n: [f32; 3], lo: f32, hi: f32) -> [[f32; 4]; 2] {
    [[n[0], n[1], n[2], -hi], [-n[0], -n[1], -n[2], lo]]
}

/// The slab's interval along the whole line, and for each end the index of
/// the face it lies on (0: hi, 1: lo; `None` at infinity). `None` if the
/// line misses the slab or the input is invalid (lo > hi included).
fn span(
    origin: [f32; 3],
    direction: [f32; 3],
    n: [f32; 3],
    lo: f32,
    hi: f32,
) -> Option<(RefSpan, Option<usize>, Option<usize>)> {
    if lo > hi || lo.is_nan() || hi.is_nan() {
        return None;
    }
    let all = (f64::NEG_INFINITY, f64::INFINITY);
    let mut enter = (f64::NEG_INFINITY, None);
    let mut exit = (f64::INFINITY, None);
    for (k, coeffs) in faces(n, lo, hi).into_iter().enumerate() {
        let s = *plane::spans(origin, direction, coeffs, all.0, all.1).first()?;
        if s.t_enter > enter.0 {
            enter = (s.t_enter, Some(k));
        }
        if s.t_exit < exit.0 {
            exit = (s.t_exit, Some(k));
        }
    }
    (enter.0 <= exit.0).then_some((
        RefSpan {
            t_enter: enter.0,
            t_exit: exit.0,
        },
        enter.1,
        exit.1,
    ))
}

/// The face normal, `±n/|n|`.
fn normal(n: [f32; 3], face: usize) -> [f64; 3] {
    let v = n.map(f64::from);
    let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let s = if face == 0 { 1.0 } else { -1.0 };
    v.map(|x| s * x / len)
}

/// The crossing of a face with the least t in the open range
/// `(t_min, t_max)`: the span's entry if it lies there, else its exit.
/// `None` for a miss, a ray parallel to the faces, or invalid input.
pub fn closest_hit(
    origin: [f32; 3],
    direction: [f32; 3],
    n: [f32; 3],
    lo: f32,
    hi: f32,
    t_min: f64,
    t_max: f64,
) -> Option<RefHit> {
    let (s, enter_face, exit_face) = span(origin, direction, n, lo, hi)?;
    let inside = |t: f64| t_min < t && t < t_max;
    if let (true, Some(face)) = (inside(s.t_enter), enter_face) {
        return Some(RefHit {
            t: s.t_enter,
            normal: normal(n, face),
            entering: true,
        });
    }
    if let (true, Some(face)) = (inside(s.t_exit), exit_face) {
        return Some(RefHit {
            t: s.t_exit,
            normal: normal(n, face),
            entering: false,
        });
    }
    None
}

/// The slab's span along the whole line if it shares a point with the open
/// range; empty otherwise.
pub fn spans(
    origin: [f32; 3],
    direction: [f32; 3],
    n: [f32; 3],
    lo: f32,
    hi: f32,
    t_min: f64,
    t_max: f64,
) -> Vec<RefSpan> {
    span(origin, direction, n, lo, hi)
        .map(|(s, _, _)| s)
        .filter(|s| s.overlaps(t_min, t_max))
        .into_iter()
        .collect()
}

/// The distance from `point` to the nearer face's plane (the slab's
/// surface), in double-double; NaN for invalid input.
pub fn distance_to_surface(point: [f64; 3], n: [f32; 3], lo: f32, hi: f32) -> f64 {
    let [a, b] = faces(n, lo, hi);
    plane::distance_to_surface(point, a).min(plane::distance_to_surface(point, b))
}

/// A ray and a slab, as the f32 values a user passes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlabCase {
    /// The ray's origin.
    pub origin: [f32; 3],
    /// The ray's direction (nonzero, not normalised).
    pub direction: [f32; 3],
    /// The normal `(a, b, c)` (not normalised).
    pub normal: [f32; 3],
    /// The lower offset: `lo ≤ n·p`.
    pub lo: f32,
    /// The upper offset: `n·p ≤ hi`.
    pub hi: f32,
}

impl SlabCase {
    /// The eleven inputs in the order origin, direction, normal, lo, hi.
    pub fn inputs(&self) -> [f32; 11] {
        let mut v = [0.0; 11];
        v[0..3].copy_from_slice(&self.origin);
        v[3..6].copy_from_slice(&self.direction);
        v[6..9].copy_from_slice(&self.normal);
        v[9] = self.lo;
        v[10] = self.hi;
        v
    }

    /// The inverse of [`inputs`](Self::inputs).
    ///
    /// # Panics
    ///
    /// If `inputs` does not hold exactly eleven values.
    pub fn from_inputs(inputs: &[f32]) -> SlabCase {
        assert_eq!(inputs.len(), 11, "a slab case has 11 inputs");
        let v = |i: usize| [inputs[i], inputs[i + 1], inputs[i + 2]];
        SlabCase {
            origin: v(0),
            direction: v(3),
            normal: v(6),
            lo: inputs[9],
            hi: inputs[10],
        }
    }
}

impl Case for SlabCase {
    fn inputs(&self) -> Vec<f32> {
        SlabCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        SlabCase::from_inputs(inputs)
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        closest_hit(
            self.origin,
            self.direction,
            self.normal,
            self.lo,
            self.hi,
            t_min,
            t_max,
        )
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

/// Rays and slabs at distance-to-thickness ratio `scale`.
///
/// Per case: a raw normal with components uniform in [−1, 1) (redrawn while
/// `|n| < 0.1`); a mid-point c uniform in [−2, 2)³; a half-thickness
/// `w = 0.5·4^u` log-uniform in [0.5, 2); `lo, hi = n·c ∓ w·|n|` rounded to
/// f32; origin `c + h·n̂ + lateral`, with a height h = ±scale·w·(1 + u′) (fair
/// sign) and a lateral offset uniform in the disc of radius scale·w in the
/// mid-plane; direction uniform on the unit sphere, so about half the rays
/// head for the slab and hit it.
pub fn slab_cases(scale: f64, count: usize, seed: u64) -> Vec<SlabCase> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let (n, len) = loop {
                let n: [f64; 3] = [(); 3].map(|_| rng.random_range(-1.0..1.0));
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                if len >= 0.1 {
                    break (n.map(|x| x as f32).map(f64::from), len);
                }
            };
            let unit = n.map(|x| x / len);
            let c: [f64; 3] = [(); 3].map(|_| rng.random_range(-2.0..2.0));
            let w = 0.5 * (2.0 * rng.random::<f64>()).exp2();
            let mid = n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
            let side = if rng.random::<bool>() { 1.0 } else { -1.0 };
            let h = side * scale * w * (1.0 + rng.random::<f64>());
            // A lateral direction: a uniform vector with its normal part removed.
            let v = unit_vector(&mut rng);
            let along = v[0] * unit[0] + v[1] * unit[1] + v[2] * unit[2];
            let lateral = [0, 1, 2].map(|i| v[i] - along * unit[i]);
            let reach = scale * w * rng.random::<f64>();
            let origin = [0, 1, 2].map(|i| (c[i] + h * unit[i] + reach * lateral[i]) as f32);
            SlabCase {
                origin,
                direction: unit_vector(&mut rng).map(|x| x as f32),
                normal: n.map(|x| x as f32),
                lo: (mid - w * len) as f32,
                hi: (mid + w * len) as f32,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: (f64, f64) = (f64::NEG_INFINITY, f64::INFINITY);

    #[test]
    fn through_and_from_inside_and_parallel() {
        let n = [0.0, 2.0, 0.0]; // 1 ≤ y ≤ 3
        let h = closest_hit([0.0; 3], [0.0, 1.0, 0.0], n, 2.0, 6.0, 0.0, ALL.1).unwrap();
        assert_eq!((h.t, h.normal, h.entering), (1.0, [0.0, -1.0, 0.0], true));
        let h = closest_hit([0.0, 2.0, 0.0], [0.0, 1.0, 0.0], n, 2.0, 6.0, 0.0, ALL.1).unwrap();
        assert_eq!((h.t, h.normal, h.entering), (1.0, [0.0, 1.0, 0.0], false));
        let s = spans([0.0, 2.0, 0.0], [1.0, 0.0, 0.0], n, 2.0, 6.0, ALL.0, ALL.1);
        assert_eq!(
            s,
            vec![RefSpan {
                t_enter: f64::NEG_INFINITY,
                t_exit: f64::INFINITY
            }]
        );
        assert!(closest_hit([0.0, 2.0, 0.0], [1.0, 0.0, 0.0], n, 2.0, 6.0, ALL.0, ALL.1).is_none());
        assert!(spans([0.0; 3], [1.0, 0.0, 0.0], n, 2.0, 6.0, ALL.0, ALL.1).is_empty());
        assert!(closest_hit([0.0; 3], [0.0, 1.0, 0.0], n, 6.0, 2.0, 0.0, ALL.1).is_none());
        let flat = spans([0.0; 3], [0.0, 1.0, 0.0], n, 2.0, 2.0, ALL.0, ALL.1);
        assert_eq!(flat[0].t_enter, flat[0].t_exit);
        assert_eq!(distance_to_surface([0.0, 1.5, 0.0], n, 2.0, 6.0), 0.5);
    }

    #[test]
    fn cases_follow_their_description() {
        for scale in [1.0, 1e2, 1e4, 1e6] {
            let cases = slab_cases(scale, 4000, 5);
            let hits = cases
                .iter()
                .filter(|c| c.reference(0.0, f64::INFINITY).is_some())
                .count() as f64
                / 4000.0;
            assert!((0.4..0.6).contains(&hits), "scale {scale}: {hits}");
            for c in &cases {
                assert_eq!(SlabCase::from_inputs(&c.inputs()), *c);
                assert!(c.lo < c.hi);
            }
        }
    }
}
