//! `cargo xtask embedded`: the firmware in `examples/firmware` on the
//! Cortex-M4F, M3 and M0 under QEMU, checked against the host.
//!
//! 1. Builds five images: each target, the M4F again with `hw-sqrt`, and
//!    the M4F once more with `defmt`.
//! 2. Runs them under QEMU (the runners of `examples/firmware/.cargo/
//!    config.toml`, so exactly what `cargo run` runs), two at a time, each
//!    with a timeout.
//! 3. Computes the host's digests in-process from `rayhit-corpus` and
//!    requires every image to print every one of them, equal; the peers'
//!    digests (parry3d), which have no host counterpart, must agree across
//!    the images.
//! 4. Writes `target/embedded/icount.csv` (instructions per query, hits and
//!    misses apart; the `hw-sqrt` image's variants carry a `_hw_sqrt`
//!    suffix), `target/embedded/stack.csv` and `icount.md`, the table for
//!    the README.
//! 5. Decodes the defmt image's log with `defmt-print` and checks it: the
//!    digests again, and rayhit's values printed by their `defmt::Format`
//!    impls, against the same values computed here.
//!
//! `--cross-check` also runs the three plain images under the QEMU
//! instruction-counting plugin (built from `../shared/tools/qemu-icount`, or
//! the `icount.c` that `RAYHIT_QEMU_ICOUNT` names) and requires its counts of
//! the firmware's `probe` queries to equal the firmware's SysTick counts.

use crate::util::{self, root, Result};
use rayhit::glam::Vec3;
use rayhit::{Interval, Plane, Ray, Solid, Spans, Sphere, Surface};
use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt::Write as _;
use std::io::{Read, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Variant names of peers: digests with no host counterpart, compared
/// across the images instead.
const PEERS: [&str; 1] = ["parry3d"];

/// Longest a QEMU run may take: a guard against a hung image, not a
/// budget. The M0 image is the longest: each query is timed R = 69 times
/// (at `-icount shift=2`), the CSG and polyhedron families most of it,
/// about three minutes of CPU time, and several times that on two cores
/// shared with other builds.
const QEMU_TIMEOUT: Duration = Duration::from_secs(1800);

/// One firmware image: a target and a feature set.
struct Image {
    /// The name in messages and file names.
    label: &'static str,
    target: &'static str,
    features: &'static str,
    /// Appended to rayhit's variant names in the CSV files.
    suffix: &'static str,
    /// Whether the image logs defmt frames rather than text.
    defmt: bool,
}

/// The images, in build order (the M4F's three feature sets in a row, so
/// that switching features rebuilds only rayhit and the firmware).
const IMAGES: [Image; 5] = [
    Image {
        label: "thumbv7em-none-eabihf",
        target: "thumbv7em-none-eabihf",
        features: "",
        suffix: "",
        defmt: false,
    },
    Image {
        label: "thumbv7em-none-eabihf+hw-sqrt",
        target: "thumbv7em-none-eabihf",
        features: "hw-sqrt",
        suffix: "_hw_sqrt",
        defmt: false,
    },
    Image {
        label: "thumbv7em-none-eabihf+defmt",
        target: "thumbv7em-none-eabihf",
        features: "defmt",
        suffix: "",
        defmt: true,
    },
    Image {
        label: "thumbv7m-none-eabi",
        target: "thumbv7m-none-eabi",
        features: "",
        suffix: "",
        defmt: false,
    },
    Image {
        label: "thumbv6m-none-eabi",
        target: "thumbv6m-none-eabi",
        features: "",
        suffix: "",
        defmt: false,
    },
];

/// A (family, variant) pair.
type Key = (String, String);

/// A `digest` line: the digest in hex, the hits, the queries.
#[derive(Clone, Debug, PartialEq, Eq)]
struct DigestLine {
    digest: String,
    hits: u32,
    queries: u32,
}

/// An `icount` line.
#[derive(Clone, Debug)]
struct Icount {
    family: String,
    variant: String,
    outcome: String,
    queries: u32,
    total: u64,
    max: u32,
}

/// A `probe` line: one query's count, for the plugin cross-check.
#[derive(Clone, Debug)]
struct Probe {
    family: String,
    variant: String,
    index: u32,
    insns: u32,
}

/// What one image printed.
#[derive(Default)]
struct Report {
    lines: Vec<String>,
    digests: Vec<(Key, DigestLine)>,
    icounts: Vec<Icount>,
    stacks: Vec<(Key, u32)>,
    probes: Vec<Probe>,
    done: bool,
}

/// Runs the task. Takes `--cross-check`.
pub fn run(args: &[String]) -> Result {
    let mut cross_check = false;
    for arg in args {
        match arg.as_str() {
            "--cross-check" => cross_check = true,
            other => return Err(format!("unknown argument {other:?} (takes --cross-check)")),
        }
    }
    let out_dir = root().join("target/embedded");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let defmt_print = find_defmt_print()?;

    let host = host_digests();
    let elfs = build_images(&out_dir)?;
    let jobs = (0..IMAGES.len())
        .map(|i| Job::new(i, &elfs[i], &[]))
        .collect::<Result<Vec<_>>>()?;
    let outputs = run_jobs(&jobs)?;

    let mut failures = Vec::new();
    let mut reports = Vec::new();
    for ((image, elf), out) in IMAGES.iter().zip(&elfs).zip(outputs) {
        let text = if image.defmt {
            match decode_defmt(&defmt_print, elf, &out.stdout) {
                Ok(text) => text,
                Err(e) => {
                    failures.push(format!("{}: {e}", image.label));
                    String::new()
                }
            }
        } else {
            String::from_utf8_lossy(&out.stdout).into_owned()
        };
        let report = parse(&text);
        check_run(image, &out, &report, &mut failures);
        reports.push(report);
    }

    compare_digests(&host, &reports, &mut failures);
    check_icounts(&host, &reports, &mut failures);
    check_defmt_values(&reports, &mut failures);
    write_csvs(&out_dir, &reports)?;

    if cross_check {
        if let Err(e) = plugin_cross_check(&out_dir, &elfs, &reports, &mut failures) {
            failures.push(format!("cross-check: {e}"));
        }
    }

    print_summary(&host, &reports);
    if failures.is_empty() {
        eprintln!(
            "embedded: all {} images match the host's {} digests; wrote {}",
            IMAGES.len(),
            host.len(),
            out_dir.display()
        );
        Ok(())
    } else {
        for f in &failures {
            eprintln!("embedded: FAIL: {f}");
        }
        Err(format!("{} check(s) failed", failures.len()))
    }
}

/// The digests the host computes from the corpus, in corpus order.
fn host_digests() -> Vec<(Key, DigestLine)> {
    let mut all = Vec::new();
    rayhit_corpus::digests(|family, variant, s| {
        all.push((
            (family.to_owned(), variant.to_owned()),
            DigestLine {
                digest: s.digest.to_string(),
                hits: s.hits,
                queries: s.queries,
            },
        ));
    });
    all
}

/// `defmt-print` on the PATH (or in cargo's bin directory).
fn find_defmt_print() -> Result<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).collect())
        .unwrap_or_default();
    if let Some(home) = std::env::var_os("CARGO_HOME") {
        dirs.push(PathBuf::from(home).join("bin"));
    }
    if let Some(home) = std::env::var_os("HOME") {
        dirs.push(PathBuf::from(home).join(".cargo/bin"));
    }
    dirs.into_iter()
        .map(|d| d.join("defmt-print"))
        .find(|p| p.is_file())
        .ok_or_else(|| "defmt-print not found: cargo install defmt-print --locked".to_owned())
}

/// The firmware crate's directory.
fn firmware_dir() -> PathBuf {
    root().join("examples/firmware")
}

/// Builds every image and copies each ELF to `out_dir/<label>.elf` (the
/// three M4F images share cargo's output path).
fn build_images(out_dir: &Path) -> Result<Vec<PathBuf>> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut elfs = Vec::new();
    for image in &IMAGES {
        let mut build = Command::new(&cargo);
        // Run from the firmware's directory so that its .cargo/config.toml
        // applies, as it does for `cargo run` there.
        build
            .current_dir(firmware_dir())
            .args(["build", "--release", "--target", image.target]);
        if !image.features.is_empty() {
            build.args(["--features", image.features]);
        }
        util::run(&mut build)?;
        let built = util::target_dir(&firmware_dir())
            .join(image.target)
            .join("release/rayhit-firmware");
        let elf = out_dir.join(format!("{}.elf", image.label));
        std::fs::copy(&built, &elf)
            .map_err(|e| format!("copying {} to {}: {e}", built.display(), elf.display()))?;
        elfs.push(elf);
    }
    Ok(elfs)
}

/// The QEMU command line of `target`'s runner in the firmware's
/// `.cargo/config.toml` (ending in `-kernel`).
fn runner(target: &str) -> Result<Vec<String>> {
    let path = firmware_dir().join(".cargo/config.toml");
    let config = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let table = format!("[target.{target}]");
    let mut lines = config.lines().skip_while(|l| l.trim() != table).skip(1);
    lines
        .find_map(|l| l.trim().strip_prefix("runner = \""))
        .and_then(|rest| rest.strip_suffix('"'))
        .map(|cmd| cmd.split_whitespace().map(str::to_owned).collect())
        .ok_or_else(|| format!("{}: no runner for {target}", path.display()))
}

/// What a QEMU run left.
struct Output {
    stdout: Vec<u8>,
    stderr: String,
    status: std::process::ExitStatus,
    seconds: f64,
}

/// One QEMU run to make: an image (its index in [`IMAGES`]) and the
/// command line.
struct Job {
    image: usize,
    args: Vec<String>,
}

impl Job {
    /// `elf` under its target's runner, with `extra` QEMU arguments before
    /// `-kernel`.
    fn new(image: usize, elf: &Path, extra: &[String]) -> Result<Job> {
        let target = IMAGES[image].target;
        let mut args = runner(target)?;
        let kernel = args
            .pop()
            .filter(|a| a == "-kernel")
            .ok_or_else(|| format!("the runner for {target} does not end in -kernel"))?;
        args.extend(extra.iter().cloned());
        args.push(kernel);
        args.push(elf.display().to_string());
        Ok(Job { image, args })
    }
}

/// Runs the jobs, as many at a time as there are cores, the slowest (the
/// soft-float targets) first. The outputs are in job order. Fails only if
/// QEMU cannot start or times out; exit statuses are for the caller to
/// judge.
fn run_jobs(jobs: &[Job]) -> Result<Vec<Output>> {
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by_key(|&j| match IMAGES[jobs[j].image].target {
        "thumbv6m-none-eabi" => 0,
        "thumbv7m-none-eabi" => 1,
        _ => 2,
    });
    let queue = Mutex::new(VecDeque::from(order));
    let results: Mutex<Vec<Option<Result<Output>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..workers.min(jobs.len()) {
            scope.spawn(|| loop {
                let Some(j) = queue.lock().expect("no worker panics").pop_front() else {
                    break;
                };
                let result = run_qemu(IMAGES[jobs[j].image].label, &jobs[j].args);
                results.lock().expect("no worker panics")[j] = Some(result);
            });
        }
    });
    results
        .into_inner()
        .expect("no worker panics")
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// One QEMU run with [`QEMU_TIMEOUT`].
fn run_qemu(label: &str, args: &[String]) -> Result<Output> {
    eprintln!("+ {label}: {}", args.join(" "));
    let start = Instant::now();
    let mut child = Command::new(&args[0])
        .args(&args[1..])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", args[0]))?;
    let mut stdout_pipe = child.stdout.take().expect("piped");
    let mut stderr_pipe = child.stderr.take().expect("piped");
    let stdout = std::thread::spawn(move || {
        let mut buf = Vec::new();
        stdout_pipe.read_to_end(&mut buf).map(|_| buf)
    });
    let stderr = std::thread::spawn(move || {
        let mut buf = String::new();
        stderr_pipe.read_to_string(&mut buf).map(|_| buf)
    });
    let status = loop {
        if let Some(status) = child.try_wait().map_err(|e| format!("{label}: {e}"))? {
            break status;
        }
        if start.elapsed() > QEMU_TIMEOUT {
            // Kill is best effort: the process may have just exited.
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("{label}: QEMU timed out after {QEMU_TIMEOUT:?}"));
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stdout = stdout
        .join()
        .expect("reader does not panic")
        .map_err(|e| format!("{label}: reading stdout: {e}"))?;
    let stderr = stderr
        .join()
        .expect("reader does not panic")
        .map_err(|e| format!("{label}: reading stderr: {e}"))?;
    let seconds = start.elapsed().as_secs_f64();
    eprintln!("  {label}: {status} after {seconds:.1} s");
    Ok(Output {
        stdout,
        stderr,
        status,
        seconds,
    })
}

/// The defmt frames in `log`, decoded by `defmt-print -e elf`.
fn decode_defmt(defmt_print: &Path, elf: &Path, log: &[u8]) -> Result<String> {
    let mut child = Command::new(defmt_print)
        .arg("-e")
        .arg(elf)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {}: {e}", defmt_print.display()))?;
    let mut stdin = child.stdin.take().expect("piped");
    let log = log.to_vec();
    // Fed from a thread so that a full stdout pipe cannot deadlock us.
    let feeder = std::thread::spawn(move || stdin.write_all(&log));
    let out = child
        .wait_with_output()
        .map_err(|e| format!("defmt-print: {e}"))?;
    feeder
        .join()
        .expect("feeder does not panic")
        .map_err(|e| format!("writing to defmt-print: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "defmt-print exited with {}: {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("defmt-print output is not UTF-8: {e}"))
}

/// Parses the firmware's lines (unknown lines are kept in `lines` only).
fn parse(text: &str) -> Report {
    let mut r = Report::default();
    for line in text.lines() {
        let line = line.trim_end();
        r.lines.push(line.to_owned());
        let f: Vec<&str> = line.split_whitespace().collect();
        let key = |i: usize| (f[i].to_owned(), f[i + 1].to_owned());
        match f.as_slice() {
            ["digest", _, _, digest, hits, queries] => {
                if let (Ok(hits), Ok(queries)) = (hits.parse(), queries.parse()) {
                    let digest = (*digest).to_owned();
                    r.digests.push((
                        key(1),
                        DigestLine {
                            digest,
                            hits,
                            queries,
                        },
                    ));
                }
            }
            ["icount", family, variant, outcome, queries, total, max, _mean] => {
                if let (Ok(queries), Ok(total), Ok(max)) =
                    (queries.parse(), total.parse(), max.parse())
                {
                    r.icounts.push(Icount {
                        family: (*family).to_owned(),
                        variant: (*variant).to_owned(),
                        outcome: (*outcome).to_owned(),
                        queries,
                        total,
                        max,
                    });
                }
            }
            ["stack", _, _, bytes] => {
                if let Ok(bytes) = bytes.parse() {
                    r.stacks.push((key(1), bytes));
                }
            }
            ["probe", family, variant, index, insns] => {
                if let (Ok(index), Ok(insns)) = (index.parse(), insns.parse()) {
                    r.probes.push(Probe {
                        family: (*family).to_owned(),
                        variant: (*variant).to_owned(),
                        index,
                        insns,
                    });
                }
            }
            ["done", "ok=1"] => r.done = true,
            _ => {}
        }
    }
    r
}

/// The run as a whole: exit status 0, the final `done ok=1`, no `error:`
/// or `panic:` line.
fn check_run(image: &Image, out: &Output, report: &Report, failures: &mut Vec<String>) {
    let label = image.label;
    if !out.status.success() {
        failures.push(format!("{label}: QEMU exited with {}", out.status));
    }
    if !report.done {
        failures.push(format!(
            "{label}: the firmware did not finish (no `done ok=1`)"
        ));
    }
    for line in &report.lines {
        if line.starts_with("error:") || line.starts_with("panic:") {
            failures.push(format!("{label}: {line}"));
        }
    }
    if !out.status.success() || !report.done {
        let tail: Vec<&str> = out.stderr.lines().rev().take(5).collect();
        if !tail.is_empty() {
            failures.push(format!("{label}: QEMU's stderr ends: {:?}", tail));
        }
    }
}

/// Every image prints every host digest, equal; peers agree across images.
fn compare_digests(host: &[(Key, DigestLine)], reports: &[Report], failures: &mut Vec<String>) {
    let host_map: BTreeMap<&Key, &DigestLine> = host.iter().map(|(k, d)| (k, d)).collect();
    let mut peers: BTreeMap<Key, Vec<(&str, &DigestLine)>> = BTreeMap::new();
    for (image, report) in IMAGES.iter().zip(reports) {
        let label = image.label;
        let mut seen = BTreeSet::new();
        for (key, line) in &report.digests {
            if !seen.insert(key) {
                failures.push(format!("{label}: {} {} printed twice", key.0, key.1));
            }
            match host_map.get(key) {
                Some(expected) if *expected != line => failures.push(format!(
                    "{label}: {} {} digest {} ({} hits of {}) differs from the host's {} ({} hits of {})",
                    key.0,
                    key.1,
                    line.digest,
                    line.hits,
                    line.queries,
                    expected.digest,
                    expected.hits,
                    expected.queries
                )),
                Some(_) => {}
                None if PEERS.contains(&key.1.as_str()) => {
                    peers.entry(key.clone()).or_default().push((label, line));
                }
                None => failures.push(format!("{label}: unknown variant {} {}", key.0, key.1)),
            }
        }
        for (key, _) in host {
            if !seen.contains(key) {
                failures.push(format!("{label}: no digest for {} {}", key.0, key.1));
            }
        }
    }
    // A peer's digest must come from every image but the hw-sqrt one (which
    // leaves the peers out) and be the same in all.
    let expected_images = IMAGES.iter().filter(|i| i.suffix.is_empty()).count();
    for (key, lines) in &peers {
        if lines.len() != expected_images {
            failures.push(format!(
                "peer {} {}: printed by {} images, expected {expected_images}",
                key.0,
                key.1,
                lines.len()
            ));
        }
        let (first_label, first) = lines[0];
        for (label, line) in &lines[1..] {
            if line != &first {
                failures.push(format!(
                    "peer {} {}: {label} digest {} differs from {first_label}'s {}",
                    key.0, key.1, line.digest, first.digest
                ));
            }
        }
    }
}

/// Every image with counts has rows for every variant (and the plain images
/// for the peers), and its hits and misses add up to the digest's.
fn check_icounts(host: &[(Key, DigestLine)], reports: &[Report], failures: &mut Vec<String>) {
    for (image, report) in IMAGES.iter().zip(reports) {
        if image.defmt {
            continue;
        }
        for (key, digest) in &report.digests {
            let rows: Vec<&Icount> = report
                .icounts
                .iter()
                .filter(|c| c.family == key.0 && c.variant == key.1)
                .collect();
            let hits: u32 = rows
                .iter()
                .filter(|c| c.outcome == "hit")
                .map(|c| c.queries)
                .sum();
            let all: u32 = rows.iter().map(|c| c.queries).sum();
            if rows.is_empty() || hits != digest.hits || all != digest.queries {
                failures.push(format!(
                    "{}: icount rows for {} {} count {hits} hits of {all}, the digest {} of {}",
                    image.label, key.0, key.1, digest.hits, digest.queries
                ));
            }
        }
        for (key, _) in host {
            if !report.stacks.iter().any(|(k, _)| k == key) {
                failures.push(format!(
                    "{}: no stack figure for {} {}",
                    image.label, key.0, key.1
                ));
            }
        }
    }
}

/// The mean of `total` over `queries` with two decimals, rounded half up,
/// as the firmware prints it.
fn mean(total: u64, queries: u32) -> String {
    let q = u64::from(queries.max(1));
    let hundredths = (total * 200 + q) / (2 * q);
    format!("{}.{:02}", hundredths / 100, hundredths % 100)
}

/// `icount.csv`, `stack.csv` and `icount.md` (the README's table).
fn write_csvs(out_dir: &Path, reports: &[Report]) -> Result {
    let mut icount = String::from("target,shape,variant,outcome,queries,mean_insns,max_insns\n");
    let mut stack = String::from("target,shape,query,stack_bytes\n");
    for (image, report) in IMAGES.iter().zip(reports) {
        if image.defmt {
            continue;
        }
        let name = |variant: &str| format!("{variant}{}", image.suffix);
        for c in &report.icounts {
            // The hw-sqrt image has no peers; were one there, it would not
            // be a hw-sqrt figure.
            if !image.suffix.is_empty() && PEERS.contains(&c.variant.as_str()) {
                continue;
            }
            let _ = writeln!(
                icount,
                "{},{},{},{},{},{},{}",
                image.target,
                c.family,
                name(&c.variant),
                c.outcome,
                c.queries,
                mean(c.total, c.queries),
                c.max
            );
        }
        for ((family, variant), bytes) in &report.stacks {
            if !image.suffix.is_empty() && PEERS.contains(&variant.as_str()) {
                continue;
            }
            let _ = writeln!(stack, "{},{family},{},{bytes}", image.target, name(variant));
        }
    }
    let write = |name: &str, text: &str| {
        let path = out_dir.join(name);
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("icount.csv", &icount)?;
    write("stack.csv", &stack)?;
    write("icount.md", &icount_table(reports, true))?;
    Ok(())
}

/// The column headers of the summary tables, one per image with counts.
fn columns() -> Vec<(usize, &'static str)> {
    IMAGES
        .iter()
        .enumerate()
        .filter(|(_, i)| !i.defmt)
        .map(|(k, i)| {
            let name = match (i.target, i.suffix.is_empty()) {
                ("thumbv7em-none-eabihf", true) => "M4F",
                ("thumbv7em-none-eabihf", false) => "M4F hw-sqrt",
                ("thumbv7m-none-eabi", _) => "M3",
                _ => "M0",
            };
            (k, name)
        })
        .collect()
}

/// Instructions per query, mean (max), one row per shape, variant and
/// outcome, one column per image: Markdown, or aligned text.
fn icount_table(reports: &[Report], markdown: bool) -> String {
    let cols = columns();
    let mut rows: Vec<(String, String, String)> = Vec::new();
    for c in reports.iter().flat_map(|r| &r.icounts) {
        let row = (c.family.clone(), c.variant.clone(), c.outcome.clone());
        if !rows.contains(&row) {
            rows.push(row);
        }
    }
    let cell = |k: usize, row: &(String, String, String)| {
        reports[k]
            .icounts
            .iter()
            .find(|c| c.family == row.0 && c.variant == row.1 && c.outcome == row.2)
            .map_or_else(
                || "–".to_owned(),
                |c| format!("{} ({})", mean(c.total, c.queries), c.max),
            )
    };
    let header: Vec<String> = ["shape", "variant", "outcome"]
        .into_iter()
        .map(str::to_owned)
        .chain(cols.iter().map(|(_, n)| (*n).to_owned()))
        .collect();
    let body: Vec<Vec<String>> = rows
        .iter()
        .map(|row| {
            [row.0.clone(), row.1.clone(), row.2.clone()]
                .into_iter()
                .chain(cols.iter().map(|&(k, _)| cell(k, row)))
                .collect()
        })
        .collect();
    table(&header, &body, markdown)
}

/// Stack bytes per shape and query, one column per image.
fn stack_table(reports: &[Report]) -> String {
    let cols = columns();
    let mut keys: Vec<&Key> = Vec::new();
    for (k, _) in reports.iter().flat_map(|r| &r.stacks) {
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    let header: Vec<String> = ["shape", "query"]
        .into_iter()
        .map(str::to_owned)
        .chain(cols.iter().map(|(_, n)| (*n).to_owned()))
        .collect();
    let body: Vec<Vec<String>> = keys
        .iter()
        .map(|key| {
            [key.0.clone(), key.1.clone()]
                .into_iter()
                .chain(cols.iter().map(|&(k, _)| {
                    reports[k]
                        .stacks
                        .iter()
                        .find(|(s, _)| s == *key)
                        .map_or_else(|| "–".to_owned(), |(_, b)| b.to_string())
                }))
                .collect()
        })
        .collect();
    table(&header, &body, false)
}

/// A table as Markdown or as space-aligned text.
fn table(header: &[String], body: &[Vec<String>], markdown: bool) -> String {
    let mut out = String::new();
    if markdown {
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(header.len()));
        for row in body {
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
        return out;
    }
    let widths: Vec<usize> = (0..header.len())
        .map(|i| {
            std::iter::once(&header[i])
                .chain(body.iter().map(|r| &r[i]))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for row in std::iter::once(header).chain(body.iter().map(Vec::as_slice)) {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(s, &w)| format!("{s}{}", " ".repeat(w - s.chars().count())))
            .collect();
        let _ = writeln!(out, "{}", cells.join("  ").trim_end());
    }
    out
}

/// The summary: digests, instructions, stack.
fn print_summary(host: &[(Key, DigestLine)], reports: &[Report]) {
    println!("\ndigests (host):");
    for ((family, variant), d) in host {
        println!(
            "  {family:7} {variant:13} {} {:4} hits of {}",
            d.digest, d.hits, d.queries
        );
    }
    if let Some((_, report)) = IMAGES
        .iter()
        .zip(reports)
        .find(|(i, _)| i.suffix.is_empty())
    {
        for ((family, variant), d) in &report.digests {
            if PEERS.contains(&variant.as_str()) {
                println!(
                    "  {family:7} {variant:13} {} {:4} hits of {} (peer, targets only)",
                    d.digest, d.hits, d.queries
                );
            }
        }
    }
    println!("\ninstructions per query, mean (max):");
    print!("{}", icount_table(reports, false));
    println!("\nstack bytes per query:");
    print!("{}", stack_table(reports));
}

/// The defmt image's log shows rayhit's values, formatted by their
/// `defmt::Format` impls, as the same values computed here read.
fn check_defmt_values(reports: &[Report], failures: &mut Vec<String>) {
    let Some((image, report)) = IMAGES.iter().zip(reports).find(|(i, _)| i.defmt) else {
        return;
    };
    let expected = match expected_defmt_lines() {
        Ok(lines) => lines,
        Err(e) => {
            failures.push(format!("{}: {e}", image.label));
            return;
        }
    };
    for line in expected {
        if !report.lines.contains(&line) {
            failures.push(format!("{}: the decoded log lacks {line:?}", image.label));
        }
    }
}

/// The lines `examples/firmware/src/show.rs` logs, computed on the host;
/// f32 as defmt-print shows it (Rust's `{:?}`).
fn expected_defmt_lines() -> Result<Vec<String>> {
    let ball = Sphere::new(Vec3::new(0.0, 0.0, 10.0), 2.0).map_err(|e| e.to_string())?;
    let ray = Ray::new(Vec3::ZERO, Vec3::Z).map_err(|e| e.to_string())?;
    let ground = Plane::new(0.0, 0.0, -1.0, 20.0)
        .map_err(|e| e.to_string())?
        .one_sided();
    let hit = ball
        .closest_hit(&ray, Interval::POSITIVE)
        .ok_or("the example ray misses on the host")?;
    let mut spans = Spans::<2>::new();
    ball.spans(&ray, Interval::POSITIVE, &mut spans)
        .map_err(|e| e.to_string())?;
    let v = |v: Vec3| format!("[{:?}, {:?}, {:?}]", v.x, v.y, v.z);
    let h = |h: &rayhit::Hit| {
        format!(
            "Hit {{ t: {:?}, normal: {}, error: {:?}, entering: {} }}",
            h.t,
            v(h.normal),
            h.error,
            h.entering
        )
    };
    let span = spans
        .first()
        .ok_or("the example ray has no span on the host")?;
    let span = format!(
        "Span {{ enter: {}, exit: {} }}",
        h(&span.enter),
        h(&span.exit)
    );
    let error = |e: &dyn std::fmt::Debug| format!("{e:?}");
    Ok(vec![
        format!(
            "show sphere Sphere {{ centre: {}, radius: {:?} }}",
            v(ball.centre()),
            ball.radius()
        ),
        format!(
            "show plane Plane {{ normal: {}, offset: {:?}, one_sided: {} }}",
            v(ground.normal()),
            ground.offset(),
            ground.is_one_sided()
        ),
        format!(
            "show ray Ray {{ origin: {}, direction: {} }}",
            v(ray.origin()),
            v(ray.direction())
        ),
        format!(
            "show interval Interval {{ min: {:?}, max: {:?} }}",
            Interval::POSITIVE.min,
            Interval::POSITIVE.max
        ),
        format!("show hit {}", h(&hit)),
        format!("show spans Spans [{span}]"),
        format!("show span {span}"),
        format!(
            "show sphere_error {}",
            error(&Sphere::new(Vec3::ZERO, -1.0).unwrap_err())
        ),
        format!(
            "show ray_error {}",
            error(&Ray::new(Vec3::ZERO, Vec3::ZERO).unwrap_err())
        ),
        format!(
            "show plane_error {}",
            error(&Plane::new(0.0, 0.0, 0.0, 1.0).unwrap_err())
        ),
    ])
}

/// Runs the plain images under the instruction-counting plugin and checks
/// that its count of each probed query, less the empty query's at the same
/// index, is the firmware's SysTick count.
fn plugin_cross_check(
    out_dir: &Path,
    elfs: &[PathBuf],
    reports: &[Report],
    failures: &mut Vec<String>,
) -> Result {
    let source = std::env::var_os("RAYHIT_QEMU_ICOUNT")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared/tools/qemu-icount/icount.c"));
    let plugin = out_dir.join("libicount.so");
    util::run(
        Command::new("gcc")
            .args(["-O2", "-shared", "-fPIC", "-fvisibility=hidden", "-o"])
            .arg(&plugin)
            .arg(&source),
    )?;
    // Only the plain images: the others' probes are the same code.
    let mut jobs = Vec::new();
    for (i, (image, elf)) in IMAGES.iter().zip(elfs).enumerate() {
        if image.defmt || !image.suffix.is_empty() {
            continue;
        }
        let nm = util::output(Command::new("arm-none-eabi-nm").arg(elf))?;
        let address = |name: &str| {
            nm.lines()
                .find_map(|l| {
                    let f: Vec<&str> = l.split_whitespace().collect();
                    (f.len() == 3 && f[2] == name).then(|| f[0].to_owned())
                })
                .ok_or_else(|| format!("{}: no symbol {name}", elf.display()))
        };
        let (start, stop) = (address("icount_start")?, address("icount_stop")?);
        let plugin_args = [
            "-plugin".to_owned(),
            format!("{},start=0x{start},stop=0x{stop}", plugin.display()),
            "-d".to_owned(),
            "plugin".to_owned(),
        ];
        jobs.push(Job::new(i, elf, &plugin_args)?);
    }
    let outputs = run_jobs(&jobs)?;
    for (job, out) in jobs.iter().zip(&outputs) {
        let (image, report) = (&IMAGES[job.image], &reports[job.image]);
        if !out.status.success() {
            failures.push(format!(
                "{}: QEMU with the plugin exited with {}",
                image.label, out.status
            ));
        }
        let regions: Vec<u64> = out
            .stderr
            .lines()
            .filter_map(|l| {
                l.strip_prefix("icount: region ")?
                    .strip_suffix(" insns")?
                    .parse()
                    .ok()
            })
            .collect();
        if regions.len() != report.probes.len() {
            failures.push(format!(
                "{}: the plugin counted {} regions for {} probes",
                image.label,
                regions.len(),
                report.probes.len()
            ));
            continue;
        }
        let empty = |family: &str, index: u32| {
            report
                .probes
                .iter()
                .zip(&regions)
                .find(|(p, _)| p.family == family && p.variant == "empty" && p.index == index)
                .map(|(_, &r)| r)
        };
        let mut equal = 0;
        for (p, &region) in report.probes.iter().zip(&regions) {
            let Some(base) = empty(&p.family, p.index) else {
                failures.push(format!(
                    "{}: no empty probe for {} {}",
                    image.label, p.family, p.index
                ));
                continue;
            };
            let plugin_count = region.wrapping_sub(base);
            if plugin_count == u64::from(p.insns) {
                equal += 1;
            } else {
                failures.push(format!(
                    "{}: {} {} query {}: SysTick says {}, the plugin {plugin_count}",
                    image.label, p.family, p.variant, p.index, p.insns
                ));
            }
        }
        eprintln!(
            "cross-check {}: {equal} of {} probes equal to the plugin's count ({:.1} s)",
            image.label,
            report.probes.len(),
            out.seconds
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(f: &str, v: &str) -> Key {
        (f.to_owned(), v.to_owned())
    }

    fn line(digest: &str, hits: u32) -> DigestLine {
        DigestLine {
            digest: digest.to_owned(),
            hits,
            queries: 1024,
        }
    }

    /// A report of every image printing `lines`.
    fn reports(lines: &str) -> Vec<Report> {
        IMAGES.iter().map(|_| parse(lines)).collect()
    }

    const GOOD: &str = "digest sphere robust 00000000000000aa 7 1024\n\
                        digest sphere parry3d 00000000000000bb 5 1024\n\
                        done ok=1\n";

    fn host() -> Vec<(Key, DigestLine)> {
        vec![(key("sphere", "robust"), line("00000000000000aa", 7))]
    }

    #[test]
    fn parses_the_firmware_lines() {
        let r = parse(
            "rayhit-firmware target=x\n\
             digest plane naive 0123456789abcdef 464 1024\n\
             icount plane naive hit 464 36388 80 78.42\n\
             stack plane naive 8\n\
             probe plane naive 3 39\n\
             done ok=1\n",
        );
        assert_eq!(
            r.digests,
            [(key("plane", "naive"), line("0123456789abcdef", 464))]
        );
        let c = &r.icounts[0];
        assert_eq!(
            (c.queries, c.total, c.max, c.outcome.as_str()),
            (464, 36388, 80, "hit")
        );
        assert_eq!(r.stacks, [(key("plane", "naive"), 8)]);
        assert_eq!((r.probes[0].index, r.probes[0].insns), (3, 39));
        assert!(r.done);
        assert!(!parse("done ok=0\n").done);
    }

    #[test]
    fn equal_digests_pass() {
        let mut failures = Vec::new();
        let mut all = reports(GOOD);
        // The hw-sqrt image prints no peers.
        all[1] = parse("digest sphere robust 00000000000000aa 7 1024\ndone ok=1\n");
        compare_digests(&host(), &all, &mut failures);
        assert!(failures.is_empty(), "{failures:?}");
    }

    #[test]
    fn a_different_missing_or_unknown_digest_fails() {
        for (bad, expect) in [
            (
                "digest sphere robust 00000000000000ab 7 1024\n",
                "differs from the host",
            ),
            (
                "digest sphere robust 00000000000000aa 8 1024\n",
                "differs from the host",
            ),
            (
                "digest sphere naive 00000000000000aa 7 1024\n",
                "unknown variant",
            ),
            ("done ok=1\n", "no digest for sphere robust"),
        ] {
            let mut all = reports(GOOD);
            all[3] = parse(bad);
            let mut failures = Vec::new();
            compare_digests(&host(), &all, &mut failures);
            assert!(
                failures.iter().any(|f| f.contains(expect)),
                "{bad}: {failures:?}"
            );
        }
    }

    #[test]
    fn peers_must_agree_across_images() {
        let mut all = reports(GOOD);
        all[1] = parse("digest sphere robust 00000000000000aa 7 1024\n");
        all[4] = parse(&GOOD.replace("00000000000000bb", "00000000000000bc"));
        let mut failures = Vec::new();
        compare_digests(&host(), &all, &mut failures);
        assert!(
            failures.iter().any(|f| f.contains("peer sphere parry3d")),
            "{failures:?}"
        );
    }

    #[test]
    fn icount_rows_must_add_up_to_the_digest() {
        let text = "digest sphere robust 00000000000000aa 7 1024\n\
                    icount sphere robust hit 7 700 100 100.00\n\
                    icount sphere robust miss 1017 1017 1 1.00\n\
                    stack sphere robust 64\n";
        let mut failures = Vec::new();
        check_icounts(&host(), &reports(text), &mut failures);
        assert!(failures.is_empty(), "{failures:?}");
        let short = text.replace("hit 7 700", "hit 6 600");
        check_icounts(&host(), &reports(&short), &mut failures);
        assert!(!failures.is_empty());
    }

    #[test]
    fn means_round_half_up_as_the_firmware_does() {
        assert_eq!(mean(156406, 631), "247.87");
        assert_eq!(mean(1, 8), "0.13");
        assert_eq!(mean(0, 3), "0.00");
    }

    #[test]
    fn every_target_has_a_runner_ending_in_kernel() {
        for image in &IMAGES {
            let args = runner(image.target).unwrap();
            assert_eq!(args.first().map(String::as_str), Some("qemu-system-arm"));
            assert_eq!(args.last().map(String::as_str), Some("-kernel"));
            assert!(
                args.windows(2).any(|w| w == ["-icount", "shift=2"]),
                "{args:?}"
            );
        }
    }

    #[test]
    fn the_expected_defmt_lines_are_computed() {
        let lines = expected_defmt_lines().unwrap();
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with("show hit Hit { t: 8.0, ")),
            "{lines:?}"
        );
        assert!(lines.contains(&"show sphere_error RadiusNotPositive".to_owned()));
    }
}
