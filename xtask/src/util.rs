//! What both tasks need: the repository root and running commands.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The error every task returns: a sentence saying what failed.
pub type Result<T = ()> = std::result::Result<T, String>;

/// The repository root (the parent of `xtask/`).
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the root")
        .to_path_buf()
}

/// Where cargo, run in `crate_dir`, puts that crate's build outputs:
/// `CARGO_TARGET_DIR` if set (relative to `crate_dir`, as cargo resolves
/// it there), else `crate_dir/target`. Looking anywhere else would copy a
/// stale binary whenever `CARGO_TARGET_DIR` is set.
pub fn target_dir(crate_dir: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) if !dir.is_empty() => crate_dir.join(dir),
        _ => crate_dir.join("target"),
    }
}

/// Runs `command`, echoing it, and fails unless it exits with status 0.
pub fn run(command: &mut Command) -> Result {
    eprintln!("+ {command:?}");
    let status = command
        .status()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{command:?} exited with {status}"))
    }
}

/// Runs `command`, echoing it, and returns its standard output; fails unless
/// it exits with status 0 (its standard error is passed through).
pub fn output(command: &mut Command) -> Result<String> {
    eprintln!("+ {command:?}");
    let out = command
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    if out.status.success() {
        String::from_utf8(out.stdout).map_err(|e| format!("{command:?}: output not UTF-8: {e}"))
    } else {
        Err(format!("{command:?} exited with {}", out.status))
    }
}
