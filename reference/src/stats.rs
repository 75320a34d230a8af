//! The per-row statistics of the run-time-against-error report, computed
//! from one [`Sample`] per ray exactly as DESIGN.md defines them.

use crate::ulp::ulp_error;

/// What one ray gave: the f32 answer, the reference answer, and its
/// classification.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The f32 intersector's t (`None`: miss, or no answer if `exhausted`).
    pub t32: Option<f32>,
    /// The reference t (`None`: miss).
    pub t_ref: Option<f64>,
    /// The ray failed the conditioning test
    /// ([`is_ill_conditioned`](crate::conditioning::is_ill_conditioned)).
    pub ill_conditioned: bool,
    /// The f32 intersector ran out of its budget: neither a hit nor a miss.
    pub exhausted: bool,
}

/// One row of the report. Rates are fractions of `rays` (all 0 when there
/// are no rays).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    /// Number of rays.
    pub rays: usize,
    /// Fraction of rays where the f32 intersector hit.
    pub hit_rate: f64,
    /// Largest ULP error (see [`Stats::from_samples`] for which rays count);
    /// 0 if none count. NaN if any counted error is NaN.
    pub max_ulp: f64,
    /// The 99th percentile of the ULP errors: the value at index
    /// `ceil(0.99·n) − 1` of the n errors sorted ascending; 0 if none count.
    pub p99_ulp: f64,
    /// Fraction of rays where exactly one of f32 and reference hits (among
    /// the rays that count).
    pub wrong_class_rate: f64,
    /// Fraction of rays that are ill-conditioned (always over all rays).
    pub ill_conditioned_rate: f64,
    /// Fraction of rays where the f32 intersector was exhausted.
    pub exhausted_rate: f64,
}

impl Stats {
    /// The report's statistics, with ill-conditioned rays counted apart:
    /// `max_ulp` and `p99_ulp` are over the well-conditioned rays where both
    /// sides hit, and `wrong_class_rate` counts the well-conditioned rays
    /// where exactly one side hits. Exhausted rays are neither hits nor
    /// misses, so they count in `exhausted_rate` only, never as a wrong
    /// classification.
    pub fn from_samples(samples: &[Sample]) -> Stats {
        Stats::compute(samples, false)
    }

    /// The same statistics with every ray, ill-conditioned or not, counted in
    /// `max_ulp`, `p99_ulp` and `wrong_class_rate` (for rows whose bar is over
    /// all rays); `ill_conditioned_rate` is still reported.
    pub fn from_samples_all_rays(samples: &[Sample]) -> Stats {
        Stats::compute(samples, true)
    }

    fn compute(samples: &[Sample], include_ill_conditioned: bool) -> Stats {
        let counted = || {
            samples
                .iter()
                .filter(move |s| include_ill_conditioned || !s.ill_conditioned)
        };
        let errors = counted()
            .filter_map(|s| Some(ulp_error(s.t32?, s.t_ref?)))
            .collect();
        let (max_ulp, p99_ulp) = max_and_p99(errors);
        let wrong_class = counted()
            .filter(|s| !s.exhausted && s.t32.is_some() != s.t_ref.is_some())
            .count();
        let fraction = |count: usize| {
            if samples.is_empty() {
                0.0
            } else {
                count as f64 / samples.len() as f64
            }
        };
        Stats {
            rays: samples.len(),
            hit_rate: fraction(samples.iter().filter(|s| s.t32.is_some()).count()),
            max_ulp,
            p99_ulp,
            wrong_class_rate: fraction(wrong_class),
            ill_conditioned_rate: fraction(samples.iter().filter(|s| s.ill_conditioned).count()),
            exhausted_rate: fraction(samples.iter().filter(|s| s.exhausted).count()),
        }
    }
}

/// The 99th percentile of the relative error `|t32 − t_ref| / |t_ref|` over
/// every ray where both sides hit (ill-conditioned or not), with the same
/// index rule as [`Stats::p99_ulp`]; 0 if there are none. A zero `t_ref`
/// gives 0 if `t32` is zero too, else infinity.
pub fn p99_relative_error(samples: &[Sample]) -> f64 {
    let errors = samples
        .iter()
        .filter_map(|s| {
            let (t32, t_ref) = (f64::from(s.t32?), s.t_ref?);
            let difference = (t32 - t_ref).abs();
            Some(if difference == 0.0 {
                0.0
            } else {
                difference / t_ref.abs()
            })
        })
        .collect();
    max_and_p99(errors).1
}

/// The largest value and the value at index `ceil(0.99·n) − 1` after an
/// ascending sort (NaN sorts last, so it shows as the maximum); `(0, 0)` for
/// no values.
fn max_and_p99(mut values: Vec<f64>) -> (f64, f64) {
    if values.is_empty() {
        return (0.0, 0.0);
    }
    values.sort_by(f64::total_cmp);
    // Integer form of ceil(0.99·n) − 1, free of floating-point rounding.
    let index = (99 * values.len()).div_ceil(100) - 1;
    (values[values.len() - 1], values[index])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ulp::step_f32;

    fn hit(ulps: i32) -> Sample {
        Sample {
            t32: Some(step_f32(1.0, ulps)),
            t_ref: Some(1.0),
            ill_conditioned: false,
            exhausted: false,
        }
    }

    const MISS: Sample = Sample {
        t32: None,
        t_ref: None,
        ill_conditioned: false,
        exhausted: false,
    };

    #[test]
    fn handmade_samples() {
        let mut samples: Vec<Sample> = (0..10).map(hit).collect(); // 0..=9 ULPs
        samples.push(MISS);
        // A wrong classification each way.
        samples.push(Sample {
            t32: None,
            ..hit(0)
        });
        samples.push(Sample {
            t_ref: None,
            ..hit(0)
        });
        // An ill-conditioned ray with a huge error and a wrong class.
        samples.push(Sample {
            ill_conditioned: true,
            ..hit(1000)
        });
        samples.push(Sample {
            t_ref: None,
            ill_conditioned: true,
            ..hit(0)
        });
        // Exhausted: no answer, not a wrong classification.
        samples.push(Sample {
            t32: None,
            exhausted: true,
            ..hit(0)
        });
        let stats = Stats::from_samples(&samples);
        assert_eq!(stats.rays, 16);
        assert_eq!(stats.hit_rate, 13.0 / 16.0);
        assert_eq!(stats.max_ulp, 9.0);
        // Ten counted errors, 0..=9 ULPs: index ceil(9.9) − 1 = 9.
        assert_eq!(stats.p99_ulp, 9.0);
        assert_eq!(stats.wrong_class_rate, 2.0 / 16.0);
        assert_eq!(stats.ill_conditioned_rate, 2.0 / 16.0);
        assert_eq!(stats.exhausted_rate, 1.0 / 16.0);

        let all = Stats::from_samples_all_rays(&samples);
        assert_eq!(all.max_ulp, 1000.0);
        assert_eq!(all.wrong_class_rate, 3.0 / 16.0);
        assert_eq!(all.ill_conditioned_rate, 2.0 / 16.0);
        assert_eq!(all.hit_rate, stats.hit_rate);
    }

    #[test]
    fn p99_index_rule() {
        // 200 errors 0..=199: index ceil(198) − 1 = 197.
        let samples: Vec<Sample> = (0..200).map(hit).collect();
        let stats = Stats::from_samples(&samples);
        assert_eq!((stats.max_ulp, stats.p99_ulp), (199.0, 197.0));
        // 101 errors: index ceil(99.99) − 1 = 99.
        let samples: Vec<Sample> = (0..101).map(hit).collect();
        assert_eq!(Stats::from_samples(&samples).p99_ulp, 99.0);
        // A single error is its own percentile.
        assert_eq!(Stats::from_samples(&[hit(3)]).p99_ulp, 3.0);
    }

    #[test]
    fn empty_and_all_miss() {
        let empty = Stats::from_samples(&[]);
        assert_eq!(empty.rays, 0);
        assert_eq!(
            (empty.hit_rate, empty.max_ulp, empty.p99_ulp),
            (0.0, 0.0, 0.0)
        );
        let misses = Stats::from_samples(&[MISS, MISS]);
        assert_eq!(
            (misses.hit_rate, misses.max_ulp, misses.wrong_class_rate),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(p99_relative_error(&[MISS]), 0.0);
    }

    #[test]
    fn nan_error_is_not_hidden() {
        let nan = Sample {
            t32: Some(f32::NAN),
            ..hit(0)
        };
        assert!(Stats::from_samples(&[hit(1), nan]).max_ulp.is_nan());
    }

    #[test]
    fn relative_error_percentile() {
        let sample = |t32: f32, t_ref: f64| Sample {
            t32: Some(t32),
            t_ref: Some(t_ref),
            ill_conditioned: true,
            exhausted: false,
        };
        let samples: Vec<Sample> = (0..100)
            .map(|i| sample(1.0 + i as f32 / 100.0, 1.0))
            .collect();
        let p99 = p99_relative_error(&samples);
        assert!((p99 - 0.98).abs() < 1e-6, "{p99}");
        assert_eq!(p99_relative_error(&[sample(0.0, 0.0)]), 0.0);
        assert_eq!(p99_relative_error(&[sample(1.0, 0.0)]), f64::INFINITY);
        assert_eq!(p99_relative_error(&[sample(1.0, -2.0)]), 1.5);
    }
}
