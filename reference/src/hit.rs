//! What a reference query returns: a crossing of the surface, or an interval
//! of the ray inside a solid.

/// A crossing of a surface by a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefHit {
    /// Distance from the ray origin to the crossing.
    pub t: f64,
    /// Unit normal at the crossing, pointing out of the solid (whichever way
    /// the ray goes).
    pub normal: [f64; 3],
    /// `true` if the ray goes from outside to inside the solid here.
    pub entering: bool,
}

/// An interval of the ray inside a solid: the ray is inside for
/// `t_enter ≤ t ≤ t_exit`. Either end may be infinite (half-spaces).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RefSpan {
    /// Where the ray enters (may be −∞).
    pub t_enter: f64,
    /// Where the ray leaves (may be +∞); never less than `t_enter`.
    pub t_exit: f64,
}

impl RefSpan {
    /// Whether the closed span `[t_enter, t_exit]` shares a point with the
    /// open range `(t_min, t_max)`; false for an empty range (and for NaN
    /// bounds).
    pub fn overlaps(&self, t_min: f64, t_max: f64) -> bool {
        t_min < t_max && self.t_enter < t_max && self.t_exit > t_min
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlap_is_against_an_open_range() {
        let span = RefSpan {
            t_enter: 1.0,
            t_exit: 2.0,
        };
        assert!(span.overlaps(0.0, 1.5));
        assert!(span.overlaps(1.5, f64::INFINITY));
        assert!(!span.overlaps(2.0, 3.0));
        assert!(!span.overlaps(0.0, 1.0));
        assert!(!span.overlaps(1.5, 1.5));
        assert!(!span.overlaps(f64::NAN, 3.0));
        let point = RefSpan {
            t_enter: 1.0,
            t_exit: 1.0,
        };
        assert!(point.overlaps(0.5, 1.5));
        let line = RefSpan {
            t_enter: f64::NEG_INFINITY,
            t_exit: f64::INFINITY,
        };
        assert!(line.overlaps(0.0, f64::INFINITY));
    }
}
