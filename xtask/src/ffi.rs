//! `cargo xtask ffi`: the C static library, its header, and the C programs
//! that link it.
//!
//! In order, failing on the first problem:
//!
//! 1. `cargo fmt --check`, `cargo clippy -D warnings` and `cargo doc` on
//!    the `ffi/` workspace (not part of the main one), clippy for the host
//!    and for thumbv7em-none-eabihf, with each family alone, none, and
//!    `std`;
//! 2. the header: regenerated with cbindgen (the library, pinned by the
//!    root Cargo.lock) into `target/ffi/rayhit.h` and compared with
//!    `ffi/include/rayhit.h`; any difference fails, and there is no flag to
//!    skip it; it must also compile as strict C99;
//! 3. the static libraries, release: the host's with every family and with
//!    spheres alone, and thumbv7em-none-eabihf's;
//! 4. the test vectors: scenes and rays with rayhit's own answers, as bits,
//!    and tables of polygons, meshes and polyhedra for the calls by pointer,
//!    in `target/ffi/vectors.c`;
//! 5. the C host test (`ffi/tests/c/host_test.c`, with `checks.c` and
//!    `pointer_vectors.c`), built with gcc under
//!    AddressSanitizer and UBSan and run against both host libraries;
//! 6. the C firmware (`ffi/tests/c/firmware/`), built with arm-none-eabi-gcc
//!    and newlib's semihosting, run under qemu-system-arm on mps2-an386
//!    (Cortex-M4F) with a timeout.

mod vectors;

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::util::{self, Result};

/// The Cortex-M4F target of the firmware's static library.
const THUMB: &str = "thumbv7em-none-eabihf";

/// How long the firmware may run under QEMU (it needs about a second).
const QEMU_TIMEOUT: Duration = Duration::from_secs(120);

/// The compiler flags of every C file, host and firmware.
const C_FLAGS: &[&str] = &[
    "-std=c11",
    "-O2",
    "-g",
    "-Wall",
    "-Wextra",
    "-Wpedantic",
    "-Wshadow",
    "-Wstrict-prototypes",
    "-Werror",
];

/// The Cortex-M4F code-generation flags, matching thumbv7em-none-eabihf.
const M4F_FLAGS: &[&str] = &[
    "-mcpu=cortex-m4",
    "-mthumb",
    "-mfloat-abi=hard",
    "-mfpu=fpv4-sp-d16",
];

/// The feature sets clippy checks on the host: all, none, each family
/// alone, and the rlib for std programs.
const HOST_FEATURE_SETS: &[&[&str]] = &[
    &[],
    &["--no-default-features", "--features", "panic-handler"],
    &[
        "--no-default-features",
        "--features",
        "sphere,panic-handler",
    ],
    &["--no-default-features", "--features", "plane,panic-handler"],
    &[
        "--no-default-features",
        "--features",
        "triangle,panic-handler",
    ],
    &["--no-default-features", "--features", "box,panic-handler"],
    &["--no-default-features", "--features", "slab,panic-handler"],
    &[
        "--no-default-features",
        "--features",
        "oriented_box,panic-handler",
    ],
    &[
        "--no-default-features",
        "--features",
        "polygon,panic-handler",
    ],
    &[
        "--no-default-features",
        "--features",
        "polyhedron,panic-handler",
    ],
    &["--no-default-features", "--features", "csg,panic-handler"],
    &[
        "--no-default-features",
        "--features",
        "csg,sphere,panic-handler",
    ],
    &[
        "--no-default-features",
        "--features",
        "std,sphere,plane,triangle,box,slab,oriented_box,polygon,polyhedron,csg",
    ],
];

/// The feature sets clippy checks for the Cortex-M target.
const THUMB_FEATURE_SETS: &[&[&str]] = &[
    &[],
    &[
        "--no-default-features",
        "--features",
        "sphere,panic-handler",
    ],
];

/// The places the task reads and writes.
struct Paths {
    root: PathBuf,
    /// `ffi/`, the crate and its own workspace.
    ffi: PathBuf,
    /// `target/ffi/`: the regenerated header, the vectors, the C binaries.
    out: PathBuf,
}

impl Paths {
    fn new() -> Paths {
        let root = util::root();
        Paths {
            ffi: root.join("ffi"),
            out: root.join("target").join("ffi"),
            root,
        }
    }

    /// The C test sources.
    fn c_tests(&self) -> PathBuf {
        self.ffi.join("tests").join("c")
    }

    /// The host library: every family (`ffi/target/release`), or spheres
    /// alone (`ffi/target/sphere-only/release`).
    fn host_library(&self, sphere_only: bool) -> PathBuf {
        let target = self.ffi.join("target");
        let dir = if sphere_only {
            target.join("sphere-only")
        } else {
            target
        };
        dir.join("release").join("librayhit_ffi.a")
    }

    /// The Cortex-M4F library.
    fn thumb_library(&self) -> PathBuf {
        self.ffi
            .join("target")
            .join(THUMB)
            .join("release")
            .join("librayhit_ffi.a")
    }
}

/// Runs the task.
pub fn run(args: &[String]) -> Result {
    if !args.is_empty() {
        return Err(format!(
            "unexpected arguments {args:?}: `cargo xtask ffi` takes none, and none of its \
             checks can be skipped"
        ));
    }
    let started = Instant::now();
    let paths = Paths::new();
    std::fs::create_dir_all(&paths.out)
        .map_err(|e| format!("cannot create {}: {e}", paths.out.display()))?;

    step("cargo fmt --check (ffi/)");
    util::run(cargo(&paths).args(["fmt", "--check"]))?;

    step("cargo clippy -D warnings (ffi/, host and thumbv7em)");
    for features in HOST_FEATURE_SETS {
        util::run(
            cargo(&paths)
                .args(["clippy", "--quiet", "--all-targets"])
                .args(*features)
                .args(["--", "-D", "warnings"]),
        )?;
    }
    for features in THUMB_FEATURE_SETS {
        util::run(
            cargo(&paths)
                .args(["clippy", "--quiet", "--target", THUMB])
                .args(*features)
                .args(["--", "-D", "warnings"]),
        )?;
    }

    step("cargo doc -D warnings (ffi/)");
    util::run(
        cargo(&paths)
            .args(["doc", "--quiet", "--no-deps"])
            .env("RUSTDOCFLAGS", "-D warnings"),
    )?;

    step("header: regenerate with cbindgen, compare with ffi/include/rayhit.h");
    check_header(&paths)?;

    step("static libraries (release): host, host with spheres alone, thumbv7em");
    util::run(cargo(&paths).args(["build", "--quiet", "--release"]))?;
    util::run(cargo(&paths).args([
        "build",
        "--quiet",
        "--release",
        "--no-default-features",
        "--features",
        "sphere,panic-handler",
        "--target-dir",
        "target/sphere-only",
    ]))?;
    util::run(cargo(&paths).args(["build", "--quiet", "--release", "--target", THUMB]))?;

    step("test vectors from rayhit's Rust API");
    let (source, summary) = vectors::generate()?;
    let vectors = paths.out.join("vectors.c");
    write(&vectors, &source)?;
    eprintln!(
        "{} cases over {} shapes: {} hits ({} with another shape at the same t), {} \
         single-shape answers -> {}",
        summary.cases,
        summary.shapes,
        summary.hits,
        summary.tied_hits,
        summary.singles,
        vectors.display()
    );
    let p = &summary.pointer;
    eprintln!(
        "pointer calls: {} polygon cases ({} hits), {} mesh cases ({} hits), {} polyhedra with \
         {} cases ({} hits)",
        p.polygon_cases,
        p.polygon_hits,
        p.mesh_cases,
        p.mesh_hits,
        p.polyhedra,
        p.polyhedron_cases,
        p.polyhedron_hits
    );

    let c = &summary.csg;
    eprintln!(
        "csg: {} programs with {} cases ({} hits)",
        c.programs, c.cases, c.hits
    );

    step("C host test (gcc, AddressSanitizer, UBSan)");
    // RH_TEST_FAMILIES: the families each library holds, as bits 1 << tag
    // (tags 1-6, RH_FAMILY_POLYGON 7, RH_FAMILY_POLYHEDRON 8, RH_FAMILY_CSG 9).
    for (sphere_only, families, name) in [
        (false, "1022", "host_test"),
        (true, "2", "host_test_sphere_only"),
    ] {
        let binary = paths.out.join(name);
        util::run(
            Command::new("gcc")
                .args(C_FLAGS)
                .args(["-fsanitize=address,undefined", "-fno-sanitize-recover=all"])
                .arg(format!("-DRH_TEST_FAMILIES={families}"))
                .arg("-I")
                .arg(paths.ffi.join("include"))
                .arg("-I")
                .arg(paths.c_tests())
                .arg(paths.c_tests().join("host_test.c"))
                .arg(paths.c_tests().join("checks.c"))
                .arg(paths.c_tests().join("pointer_vectors.c"))
                .arg(&vectors)
                .arg(paths.host_library(sphere_only))
                .arg("-o")
                .arg(&binary),
        )?;
        let output = run_with_timeout(&mut Command::new(&binary), QEMU_TIMEOUT)?;
        expect_pass("host", &output)?;
    }

    step("C firmware (arm-none-eabi-gcc, newlib semihosting) under QEMU mps2-an386");
    let firmware = paths.out.join("firmware.elf");
    let firmware_dir = paths.c_tests().join("firmware");
    util::run(
        Command::new("arm-none-eabi-gcc")
            .args(C_FLAGS)
            .args(M4F_FLAGS)
            .args(["-ffunction-sections", "-fdata-sections"])
            .args(["--specs=rdimon.specs", "-nostartfiles"])
            .arg("-DRH_TEST_FAMILIES=1022")
            .arg("-I")
            .arg(paths.ffi.join("include"))
            .arg("-I")
            .arg(paths.c_tests())
            .arg("-T")
            .arg(firmware_dir.join("mps2-an386.ld"))
            .arg(firmware_dir.join("startup.c"))
            .arg(firmware_dir.join("main.c"))
            .arg(paths.c_tests().join("checks.c"))
            .arg(paths.c_tests().join("pointer_vectors.c"))
            .arg(&vectors)
            .arg(paths.thumb_library())
            .args(["-Wl,--gc-sections", "-Wl,--no-warn-execstack", "-Wl,-Map"])
            .arg(paths.out.join("firmware.map"))
            .arg("-o")
            .arg(&firmware),
    )?;
    util::run(Command::new("arm-none-eabi-size").arg(&firmware))?;
    let output = run_with_timeout(
        Command::new("qemu-system-arm")
            .args(["-machine", "mps2-an386", "-cpu", "cortex-m4"])
            .args(["-nographic", "-monitor", "none", "-serial", "none"])
            .args(["-semihosting-config", "enable=on,target=native"])
            .arg("-kernel")
            .arg(&firmware),
        QEMU_TIMEOUT,
    )?;
    expect_pass("firmware", &output)?;

    eprintln!(
        "\nxtask ffi: all checks passed in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Prints a step's heading.
fn step(what: &str) {
    eprintln!("\n=== ffi: {what}");
}

/// Cargo, in the `ffi/` workspace, building into `ffi/target` whatever
/// `CARGO_TARGET_DIR` says. (`CARGO` is the cargo running the task, so the
/// toolchain is the same.)
fn cargo(paths: &Paths) -> Command {
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command
        .current_dir(&paths.ffi)
        .env("CARGO_TARGET_DIR", paths.ffi.join("target"));
    command
}

/// Writes `contents` to `path`.
fn write(path: &Path, contents: &str) -> Result {
    std::fs::write(path, contents).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Regenerates the header into `target/ffi/rayhit.h` and fails, showing the
/// first difference, unless it equals the checked-in one; then compiles it
/// alone as strict C99.
fn check_header(paths: &Paths) -> Result {
    let config_path = paths.ffi.join("cbindgen.toml");
    let config = cbindgen::Config::from_file(&config_path)
        .map_err(|e| format!("{}: {e}", config_path.display()))?;
    let bindings = cbindgen::Builder::new()
        .with_crate(&paths.ffi)
        .with_config(config)
        .generate()
        .map_err(|e| format!("cbindgen could not generate the header: {e}"))?;
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let generated =
        String::from_utf8(generated).map_err(|e| format!("cbindgen wrote non-UTF-8: {e}"))?;
    let fresh = paths.out.join("rayhit.h");
    write(&fresh, &generated)?;

    let checked_in_path = paths.ffi.join("include").join("rayhit.h");
    let checked_in = std::fs::read_to_string(&checked_in_path)
        .map_err(|e| format!("cannot read {}: {e}", checked_in_path.display()))?;
    if checked_in != generated {
        let (line, ours, theirs) = first_difference(&checked_in, &generated);
        return Err(format!(
            "{} is not what ffi/src/ generates (first difference at line {line}):\n  \
             checked in: {ours}\n  generated:  {theirs}\n\
             The generated header is {}; if the change is intended, copy it over \
             the checked-in one:\n  cp {} {}",
            checked_in_path.display(),
            fresh.display(),
            rel(paths, &fresh),
            rel(paths, &checked_in_path),
        ));
    }
    eprintln!("{} is up to date", rel(paths, &checked_in_path));
    util::run(
        Command::new("gcc")
            .args([
                "-std=c99",
                "-pedantic-errors",
                "-Wall",
                "-Wextra",
                "-Werror",
            ])
            .args(["-fsyntax-only", "-x", "c"])
            .arg(&checked_in_path),
    )
}

/// The first line (1-based) where `a` and `b` differ, and the two lines
/// (`<end of file>` past one's end).
fn first_difference(a: &str, b: &str) -> (usize, String, String) {
    let (mut a_lines, mut b_lines) = (a.lines(), b.lines());
    let mut line = 1;
    loop {
        match (a_lines.next(), b_lines.next()) {
            (Some(x), Some(y)) if x == y => line += 1,
            (None, None) => {
                return (
                    line,
                    "<same lines, different line endings>".into(),
                    String::new(),
                )
            }
            (x, y) => {
                let show = |l: Option<&str>| l.map_or("<end of file>".into(), |l| format!("{l:?}"));
                return (line, show(x), show(y));
            }
        }
    }
}

/// `path` relative to the repository root, for messages.
fn rel(paths: &Paths, path: &Path) -> String {
    path.strip_prefix(&paths.root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Runs `command` with its standard output captured (and echoed) and its
/// standard error passed through, killing it after `timeout`; returns the
/// output if it exits with status 0.
fn run_with_timeout(command: &mut Command, timeout: Duration) -> Result<String> {
    eprintln!("+ {command:?}");
    let mut child = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(|e| format!("cannot start {command:?}: {e}"))?;
    let mut stdout = child.stdout.take().expect("stdout is piped");
    let reader = std::thread::spawn(move || {
        let mut text = Vec::new();
        let _ = stdout.read_to_end(&mut text);
        text
    });
    let deadline = Instant::now() + timeout;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(20)),
            Ok(None) => {
                let _ = child.kill();
                let _ = child.wait();
                let text = reader.join().unwrap_or_default();
                eprint!("{}", String::from_utf8_lossy(&text));
                return Err(format!(
                    "{command:?} did not finish within {} s and was killed",
                    timeout.as_secs()
                ));
            }
            Err(e) => return Err(format!("cannot wait for {command:?}: {e}")),
        }
    };
    let text = String::from_utf8_lossy(&reader.join().unwrap_or_default()).into_owned();
    eprint!("{text}");
    if status.success() {
        Ok(text)
    } else {
        Err(format!("{command:?} exited with {status}"))
    }
}

/// Fails unless the C program's last line is `<name>: N passed, 0 failed`
/// with N > 0, so that a program that exits 0 early does not pass.
fn expect_pass(name: &str, output: &str) -> Result {
    let last = output.lines().last().unwrap_or("");
    let passed = last
        .strip_prefix(&format!("{name}: "))
        .and_then(|rest| rest.strip_suffix(" passed, 0 failed"))
        .and_then(|n| n.parse::<u64>().ok());
    match passed {
        Some(n) if n > 0 => Ok(()),
        _ => Err(format!(
            "{name}: the last line of its output is {last:?}, not \"{name}: N passed, 0 failed\""
        )),
    }
}
