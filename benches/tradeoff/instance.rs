//! (being written for issue 4)
use super::Row;

pub(super) fn rows(_n: usize) -> Vec<Row> {
    Vec::new()
}
