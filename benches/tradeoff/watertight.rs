//! (being written for issue 4)

pub(super) fn write(_dir: &std::path::Path) {}
