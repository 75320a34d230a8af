//! Project tasks that are more than one cargo command, run the same way by
//! users, CI and reviewers. Each exits non-zero when anything it checks fails.

mod embedded;
mod ffi;
mod size;
mod util;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <task>

tasks:
  embedded   build and run the firmware under QEMU on Cortex-M4F, M3 and M0,
             compare its digests with the host's, write target/embedded/
             icount.csv and size.csv
  size       only the code-size part of `embedded`: target/embedded/size.csv
  ffi        build the C static library, check include/rayhit.h, run the C
             host test and the C firmware under QEMU";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("embedded") => embedded::run(&args[1..]).and_then(|()| size::run_size()),
        Some("ffi") => ffi::run(&args[1..]),
        Some("size") => size::run_size(),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("xtask {}: FAILED: {error}", args[0]);
            ExitCode::FAILURE
        }
    }
}
