//! Step budgets for the numerical methods.
//!
//! A numerical intersector (root finders, implicit and parametric surfaces)
//! takes a `&mut Budget` and spends one unit per step. When the budget runs
//! out it returns [`Exhausted`], which is distinct from a miss: the answer is
//! unknown, not "no hit". Closed-form surfaces need no budget.

/// A number of steps a query may still take.
///
/// ```
/// use rayhit::{Budget, Exhausted};
/// let mut budget = Budget::new(2);
/// assert_eq!(budget.spend(1), Ok(()));
/// assert_eq!(budget.spend(1), Ok(()));
/// assert_eq!(budget.spend(1), Err(Exhausted));
/// assert_eq!(budget.remaining(), 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Budget {
    remaining: u32,
}

impl Budget {
    /// A budget of `steps` steps.
    pub const fn new(steps: u32) -> Budget {
        Budget { remaining: steps }
    }

    /// The steps left.
    pub const fn remaining(&self) -> u32 {
        self.remaining
    }

    /// Spends `steps`, or returns [`Exhausted`] (and spends everything left)
    /// when fewer remain.
    pub fn spend(&mut self, steps: u32) -> Result<(), Exhausted> {
        match self.remaining.checked_sub(steps) {
            Some(left) => {
                self.remaining = left;
                Ok(())
            }
            None => {
                self.remaining = 0;
                Err(Exhausted)
            }
        }
    }
}

/// A numerical query ran out of its [`Budget`] before it could decide.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Exhausted;

impl core::fmt::Display for Exhausted {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("step budget exhausted")
    }
}

impl core::error::Error for Exhausted {}
