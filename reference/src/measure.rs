//! The reference's verdict on a set of cases, computed once and shared by
//! every f32 variant measured on the same rays (tests, the report, fuzzing).

use crate::conditioning::{is_ill_conditioned, PERTURBATIONS};
use crate::hit::RefHit;
use crate::rays::{PlaneCase, SphereCase};
use crate::stats::Sample;
use crate::{plane, sphere};

/// A query case: f32 inputs that the conditioning test can perturb, and the
/// reference answer for them.
pub trait Case: Sized + Sync {
    /// The inputs, in the order [`Case::from_inputs`] reads them (as many
    /// as the case has: ten for a sphere or a plane, fifteen for a triangle).
    fn inputs(&self) -> Vec<f32>;
    /// The case with these inputs.
    fn from_inputs(inputs: &[f32]) -> Self;
    /// The reference closest hit in the open interval (`t_min`, `t_max`).
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit>;
}

impl Case for SphereCase {
    fn inputs(&self) -> Vec<f32> {
        SphereCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        SphereCase::from_inputs(inputs)
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        sphere::closest_hit(
            self.origin,
            self.direction,
            self.centre,
            self.radius,
            t_min,
            t_max,
        )
    }
}

impl Case for PlaneCase {
    fn inputs(&self) -> Vec<f32> {
        PlaneCase::inputs(self).to_vec()
    }
    fn from_inputs(inputs: &[f32]) -> Self {
        PlaneCase::from_inputs(inputs)
    }
    fn reference(&self, t_min: f64, t_max: f64) -> Option<RefHit> {
        plane::closest_hit(self.origin, self.direction, self.coeffs, t_min, t_max)
    }
}

/// The reference answer to one case over t > 0, and whether it is
/// ill-conditioned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// The reference closest hit for t in (0, +∞).
    pub hit: Option<RefHit>,
    /// Whether ±2-ULP perturbations of the inputs flip the answer or move t
    /// by more than 16 ULPs.
    pub ill_conditioned: bool,
}

/// The closest reference t over (0, +∞) for the case with these inputs: the
/// query the conditioning test perturbs.
pub fn reference_t<C: Case>(inputs: &[f32]) -> Option<f64> {
    C::from_inputs(inputs)
        .reference(0.0, f64::INFINITY)
        .map(|h| h.t)
}

/// The trials per ray of a triangle's conditioning test: a ray within a few
/// ULPs of a vertex, outside the triangle, flips only when a perturbation
/// lands in the wedge of the triangle's corner (θ/2π of them, 1/12 for a 30°
/// corner); 32 trials miss that 6 % of the time, 128 one time in 70,000.
pub const TRIANGLE_PERTURBATIONS: usize = 128;

/// The [`Truth`] of one case, its perturbations seeded by `seed`.
pub fn truth<C: Case>(case: &C, seed: u64) -> Truth {
    truth_with(case, seed, PERTURBATIONS)
}

/// [`truth`] with `perturbations` (at least [`PERTURBATIONS`]) trials.
pub fn truth_with<C: Case>(case: &C, seed: u64, perturbations: usize) -> Truth {
    Truth {
        hit: case.reference(0.0, f64::INFINITY),
        ill_conditioned: is_ill_conditioned(&case.inputs(), perturbations, seed, reference_t::<C>),
    }
}

/// The [`Truth`] of every case (case `i` seeded by `seed + i`), computed on
/// all available cores: each needs 33 reference queries.
pub fn truths<C: Case>(cases: &[C], seed: u64) -> Vec<Truth> {
    truths_with(cases, seed, PERTURBATIONS)
}

/// [`truths`] with `perturbations` trials per ray. DESIGN.md asks for at
/// least 32; a triangle uses [`TRIANGLE_PERTURBATIONS`], because a ray
/// through the neighbourhood of a vertex is fragile only towards the
/// triangle's wedge there, which 32 random trials miss too often.
pub fn truths_with<C: Case>(cases: &[C], seed: u64, perturbations: usize) -> Vec<Truth> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = cases.len().div_ceil(threads).max(1);
    std::thread::scope(|scope| {
        let parts: Vec<_> = cases
            .chunks(chunk)
            .enumerate()
            .map(|(k, part)| {
                scope.spawn(move || {
                    let first = (k * chunk) as u64;
                    part.iter()
                        .enumerate()
                        .map(|(i, c)| {
                            truth_with(c, seed.wrapping_add(first + i as u64), perturbations)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        parts
            .into_iter()
            .flat_map(|p| p.join().expect("reference thread panicked"))
            .collect()
    })
}

/// One [`Sample`] per ray from the f32 answers `t32` and the truths.
///
/// # Panics
///
/// If the two slices differ in length.
pub fn samples(truths: &[Truth], t32: &[Option<f32>]) -> Vec<Sample> {
    assert_eq!(truths.len(), t32.len(), "one f32 answer per truth");
    truths
        .iter()
        .zip(t32)
        .map(|(truth, &t32)| Sample {
            t32,
            t_ref: truth.hit.map(|h| h.t),
            ill_conditioned: truth.ill_conditioned,
            exhausted: false,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rays;

    #[test]
    fn truths_are_deterministic_and_match_single_calls() {
        let cases = rays::sphere_cases(100.0, 64, 3);
        let all = truths(&cases, 11);
        assert_eq!(all.len(), cases.len());
        for (i, c) in cases.iter().enumerate() {
            assert_eq!(all[i], truth(c, 11 + i as u64));
        }
        assert!(all.iter().any(|t| t.hit.is_some()) && all.iter().any(|t| t.hit.is_none()));
    }

    #[test]
    fn samples_pair_answers_with_truths() {
        let cases = rays::plane_cases(1.0, 16, 5);
        let all = truths(&cases, 1);
        let t32: Vec<Option<f32>> = all.iter().map(|t| t.hit.map(|h| h.t as f32)).collect();
        let s = samples(&all, &t32);
        assert!(s
            .iter()
            .zip(&all)
            .all(|(s, t)| s.t_ref == t.hit.map(|h| h.t) && s.ill_conditioned == t.ill_conditioned));
    }
}
