//! `cargo xtask embedded`.

use crate::util::Result;

/// Runs the task.
pub fn run(_args: &[String]) -> Result {
    Err("not written yet".into())
}
