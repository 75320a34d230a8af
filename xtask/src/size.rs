//! Code size: `target/embedded/size.csv`, part of `cargo xtask embedded`.
//!
//! `examples/firmware/size` is the smallest firmware that builds a ray and
//! asks each enabled surface its default query, with inputs and outputs the
//! compiler cannot see through. It is built without features (the baseline)
//! and once per feature set, for each Cortex-M target, with the firmware's
//! flash profile (opt-level "s", LTO); each row is that set's `.text` and
//! `.rodata` over the baseline, from `arm-none-eabi-size -A`.

use crate::util::{output, root, run, target_dir, Result};
use std::fmt::Write as _;
use std::process::Command;

/// The targets, as in the firmware.
const TARGETS: [&str; 3] = [
    "thumbv7em-none-eabihf",
    "thumbv7m-none-eabi",
    "thumbv6m-none-eabi",
];

/// Feature sets of the probe, by the name the CSV gives them. `hw-sqrt` is
/// built only for the hard-float target, the one where it changes anything.
const SETS: [(&str, &str); 13] = [
    ("sphere", "sphere"),
    ("sphere,hw-sqrt", "sphere,hw-sqrt"),
    ("sphere,plane", "sphere,plane"),
    ("triangle", "triangle"),
    ("box", "box"),
    ("slab", "slab"),
    ("kdop", "kdop"),
    ("polygon", "polygon"),
    ("polyhedron", "polyhedron"),
    ("oriented_box", "oriented_box"),
    ("csg,sphere", "csg,sphere"),
    ("csg,box,sphere", "csg,box,sphere"),
    ("default", "rayhit-default"),
];

/// The bar: `sphere` alone adds at most this much `.text` on
/// thumbv7em. Reported, not enforced: see the README for where it stands.
const SPHERE_TEXT_BAR: u64 = 1024;

/// Builds every probe and writes `target/embedded/size.csv`.
pub fn run_size() -> Result {
    let probe = root().join("examples/firmware/size");
    let mut csv = String::from("target,features,text_bytes,rodata_bytes\n");
    let mut summary = String::new();
    for target in TARGETS {
        let measure = |features: &str| -> Result<(u64, u64)> {
            let mut build = Command::new("cargo");
            build
                .current_dir(&probe)
                .args(["build", "--quiet", "--release", "--target", target])
                .arg("--no-default-features");
            if !features.is_empty() {
                build.args(["--features", features]);
            }
            run(&mut build)?;
            let elf = target_dir(&probe).join(format!("{target}/release/rayhit-size"));
            sections(&output(
                Command::new("arm-none-eabi-size").arg("-A").arg(&elf),
            )?)
        };
        let (base_text, base_rodata) = measure("")?;
        writeln!(
            summary,
            "{target}: baseline .text {base_text} B, .rodata {base_rodata} B"
        )
        .unwrap();
        for (name, features) in SETS {
            if features.contains("hw-sqrt") && !target.ends_with("eabihf") {
                continue;
            }
            let (text, rodata) = measure(features)?;
            let (text, rodata) = (text - base_text, rodata.saturating_sub(base_rodata));
            writeln!(csv, "{target},\"{name}\",{text},{rodata}").unwrap();
            writeln!(summary, "  +{name}: .text {text} B, .rodata {rodata} B").unwrap();
            if target == TARGETS[0] && name == "sphere" {
                let verdict = if text <= SPHERE_TEXT_BAR {
                    "met"
                } else {
                    "NOT met"
                };
                writeln!(
                    summary,
                    "  bar (sphere ≤ {SPHERE_TEXT_BAR} B of .text): {verdict}"
                )
                .unwrap();
            }
        }
    }
    let dir = root().join("target/embedded");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join("size.csv");
    std::fs::write(&path, csv).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    eprintln!(
        "\ncode size over the baseline ({}):\n{summary}",
        path.display()
    );
    Ok(())
}

/// `.text` and `.rodata` from `size -A` (System V format: name, size, address).
fn sections(listing: &str) -> Result<(u64, u64)> {
    let size_of = |name: &str| -> Result<u64> {
        listing
            .lines()
            .find_map(|line| {
                let mut fields = line.split_whitespace();
                (fields.next() == Some(name)).then(|| fields.next()?.parse().ok())?
            })
            .ok_or_else(|| format!("no {name} section in:\n{listing}"))
    };
    // A probe with no constants may have no .rodata at all.
    Ok((size_of(".text")?, size_of(".rodata").unwrap_or(0)))
}
