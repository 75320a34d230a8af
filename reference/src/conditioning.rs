//! The ill-conditioning test of the accuracy report: is the exact answer
//! fragile under a few ULPs of input perturbation?
//!
//! A ray is ill-conditioned when moving every f32 input by exactly
//! [`PERTURBATION_ULPS`] ULPs, with random signs, in any of (at least)
//! [`PERTURBATIONS`] trials flips the reference's hit/miss answer or moves
//! its t by more than [`THRESHOLD_ULPS`] f32 ULPs of t. Such rays graze a
//! silhouette, an edge or a double root; the report counts them apart.

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::ulp::{f32_spacing, step_f32};

/// The least number of perturbed recomputations per ray: fewer miss the
/// worst direction of perturbation too often.
pub const PERTURBATIONS: usize = 32;

/// How far every input is moved, in f32 ULPs (with a random sign each).
pub const PERTURBATION_ULPS: i32 = 2;

/// How far t may move, in f32 ULPs of the unperturbed t, before the ray
/// counts as ill-conditioned.
pub const THRESHOLD_ULPS: f64 = 16.0;

/// Whether the answer of `query` at `inputs` is ill-conditioned.
///
/// `query` maps the f32 inputs to the reference t (`None` for a miss). It is
/// evaluated at `inputs`, then `perturbations` times at a copy in which
/// every input is moved by exactly [`PERTURBATION_ULPS`] representable f32
/// values ([`step_f32`]), up or down with independent fair signs. The answer
/// is `true` as soon as one perturbed answer differs in hit/miss from the
/// unperturbed one, or both hit and t moved by more than
/// [`THRESHOLD_ULPS`]` · f32_spacing(t)` (a NaN t counts as moved).
///
/// Deterministic: the signs come from `Pcg64` seeded with `seed`.
///
/// # Panics
///
/// If `perturbations < PERTURBATIONS`.
pub fn is_ill_conditioned(
    inputs: &[f32],
    perturbations: usize,
    seed: u64,
    query: impl Fn(&[f32]) -> Option<f64>,
) -> bool {
    assert!(
        perturbations >= PERTURBATIONS,
        "the conditioning test needs at least {PERTURBATIONS} perturbations, got {perturbations}"
    );
    is_fragile(inputs, perturbations, PERTURBATION_ULPS, seed, query)
}

/// The test behind [`is_ill_conditioned`], with the size of the move as a
/// parameter: whether `perturbations` random moves of every input by exactly
/// `ulps` f32 steps flip hit/miss or move t by more than [`THRESHOLD_ULPS`].
/// A fuzzer uses a larger `ulps` to pick rays that are well-conditioned with
/// a margin. Deterministic for a given `seed`.
pub fn is_fragile(
    inputs: &[f32],
    perturbations: usize,
    ulps: i32,
    seed: u64,
    query: impl Fn(&[f32]) -> Option<f64>,
) -> bool {
    let base = query(inputs);
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut moved = inputs.to_vec();
    for _ in 0..perturbations {
        for (m, &x) in moved.iter_mut().zip(inputs) {
            let sign = if rng.random::<bool>() { 1 } else { -1 };
            *m = step_f32(x, sign * ulps);
        }
        let fragile = match (base, query(&moved)) {
            (None, None) => false,
            (Some(t), Some(t_moved)) => {
                let moved_by = (t_moved - t).abs();
                moved_by > THRESHOLD_ULPS * f32_spacing(t) || moved_by.is_nan()
            }
            _ => true,
        };
        if fragile {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sphere;
    use std::cell::RefCell;

    /// The unit sphere at the origin, ray from inputs[0..6].
    fn unit_sphere_t(inputs: &[f32]) -> Option<f64> {
        let o = [inputs[0], inputs[1], inputs[2]];
        let d = [inputs[3], inputs[4], inputs[5]];
        sphere::closest_hit(o, d, [0.0; 3], 1.0, 0.0, f64::INFINITY).map(|h| h.t)
    }

    #[test]
    fn tangent_ray_is_ill_conditioned() {
        let tangent = [1.0, 0.0, -5.0, 0.0, 0.0, 1.0];
        assert!(unit_sphere_t(&tangent).is_some());
        assert!(is_ill_conditioned(
            &tangent,
            PERTURBATIONS,
            1,
            unit_sphere_t
        ));
    }

    #[test]
    fn head_on_hit_is_well_conditioned() {
        let head_on = [0.0, 0.0, -5.0, 0.0, 0.0, 1.0];
        assert!(!is_ill_conditioned(
            &head_on,
            PERTURBATIONS,
            1,
            unit_sphere_t
        ));
        let clear_miss = [0.0, 3.0, -5.0, 0.0, 0.0, 1.0];
        assert!(!is_ill_conditioned(&clear_miss, 64, 7, unit_sphere_t));
    }

    #[test]
    fn moved_t_beyond_the_threshold_is_ill_conditioned() {
        // t doubles an input: 2 ULPs of the input is 4 ULPs of t.
        let scaled = |k: f64| move |x: &[f32]| Some(k * f64::from(x[0]));
        assert!(!is_ill_conditioned(&[1.5], PERTURBATIONS, 3, scaled(2.0)));
        // Scaling the input's movement by 9 exceeds 16 ULPs of t.
        let amplified = |x: &[f32]| Some(9.0 * f64::from(x[0]) - 8.0 * 1.5);
        assert!(is_ill_conditioned(&[1.5], PERTURBATIONS, 3, amplified));
        let nan = |x: &[f32]| Some(if x[0] == 1.5 { 1.0 } else { f64::NAN });
        assert!(is_ill_conditioned(&[1.5], PERTURBATIONS, 3, nan));
    }

    #[test]
    fn every_input_moves_by_exactly_two_ulps_with_both_signs() {
        let inputs = [0.0f32, -0.0, 1.0, -3.5, 1e-40, f32::MAX / 2.0];
        let seen = RefCell::new(Vec::new());
        let record = |x: &[f32]| {
            seen.borrow_mut().push(x.to_vec());
            Some(1.0)
        };
        assert!(!is_ill_conditioned(&inputs, 40, 11, record));
        let seen = seen.into_inner();
        assert_eq!(seen.len(), 41);
        assert_eq!(seen[0], inputs);
        for (i, &x) in inputs.iter().enumerate() {
            let (up, down) = (step_f32(x, 2), step_f32(x, -2));
            assert!(seen[1..].iter().all(|p| p[i] == up || p[i] == down));
            assert!(seen[1..].iter().any(|p| p[i] == up));
            assert!(seen[1..].iter().any(|p| p[i] == down));
        }
    }

    #[test]
    fn deterministic_for_a_seed_and_varies_across_seeds() {
        let trace = |seed| {
            let seen = RefCell::new(Vec::new());
            is_ill_conditioned(&[1.0, 2.0, 3.0], PERTURBATIONS, seed, |x| {
                seen.borrow_mut().push(x.to_vec());
                None
            });
            seen.into_inner()
        };
        assert_eq!(trace(5), trace(5));
        assert_ne!(trace(5), trace(6));
    }

    #[test]
    fn stops_at_the_first_flip() {
        let calls = RefCell::new(0);
        let flips = |x: &[f32]| {
            *calls.borrow_mut() += 1;
            (x[0] == 1.0).then_some(1.0)
        };
        assert!(is_ill_conditioned(&[1.0], 100, 0, flips));
        assert_eq!(*calls.borrow(), 2);
    }

    #[test]
    #[should_panic(expected = "at least 32")]
    fn too_few_perturbations_panic() {
        is_ill_conditioned(&[1.0], 8, 0, |_| None);
    }
}
