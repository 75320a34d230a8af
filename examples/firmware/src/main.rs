//! rayhit on Cortex-M under QEMU: runs the corpus of `rayhit-corpus` and
//! prints, over semihosting,
//!
//! - one `digest` line per (family, variant): the FNV-1a digest of every
//!   answer's bits, which `cargo xtask embedded` compares with the host's;
//! - `icount` lines: instructions per query, mean and maximum, hits and
//!   misses apart, for every variant and parry3d's peers ([`clock`]);
//! - `stack` lines: the deepest stack use of every query ([`stack`]);
//!
//! then exits through semihosting with status 0, or non-zero if anything
//! failed (a panic included). With the `defmt` feature the same lines, and
//! rayhit's own types, go out as defmt frames instead (`show.rs`).
//!
//! `cargo run --release` runs it on the Cortex-M4F (mps2-an386); add
//! `--target thumbv7m-none-eabi` (lm3s6965evb) or `--target
//! thumbv6m-none-eabi` (microbit) for the M3 and the M0.
#![no_std]
#![no_main]

#[macro_use]
mod out;
mod clock;
mod peers;
#[cfg(feature = "defmt")]
mod show;
mod stack;

use clock::Clock;
use cortex_m_rt::entry;
use rayhit_corpus::{Family, Variant, Visitor};

// The defmt global logger: frames go out over semihosting's stdout.
#[cfg(feature = "defmt")]
use defmt_semihosting as _;

/// The Rust target this image was built for.
const TARGET: &str = env!("FIRMWARE_TARGET");
/// The QEMU machine that target runs on.
const MACHINE: &str = env!("FIRMWARE_MACHINE");
/// Whether rayhit's `hw-sqrt` backend is in (the variants' report names get
/// a `_hw_sqrt` suffix downstream).
const HW_SQRT: bool = cfg!(feature = "hw-sqrt");

#[entry]
fn main() -> ! {
    let ok = run();
    out::exit(ok)
}

/// Everything the firmware reports; `false` if a check failed.
fn run() -> bool {
    let Some(core) = cortex_m::Peripherals::take() else {
        say!("error: core peripherals already taken");
        return false;
    };
    say!(
        "rayhit-firmware target={} machine={} hw_sqrt={}",
        TARGET,
        MACHINE,
        u32::from(HW_SQRT)
    );

    // 1. The digests: rayhit's variants, then the peers (which do not use
    //    rayhit's square root, so the hw-sqrt image leaves them out).
    rayhit_corpus::visit(&mut Digests);
    if !HW_SQRT {
        peers::visit(&mut Digests);
    }

    // 2. Instructions per query.
    let Some(clock) = Clock::start(core.SYST) else {
        return false;
    };
    say!(
        "tick insns={}/{} reps={}",
        clock.insns_per_tick().0,
        clock.insns_per_tick().1,
        clock.reps()
    );
    let mut counts = Counts { clock, ok: true };
    rayhit_corpus::visit(&mut counts);
    if !HW_SQRT {
        peers::visit(&mut counts);
    }

    // 2b. The first queries once more, each alone between two marker calls,
    //     for a cross-check with the QEMU instruction-counting plugin.
    let mut probes = Probes {
        clock: &counts.clock,
    };
    rayhit_corpus::visit(&mut probes);
    if !HW_SQRT {
        peers::visit(&mut probes);
    }

    // 3. Stack depth.
    let mut stacks = Stacks { ok: true };
    rayhit_corpus::visit(&mut stacks);
    if !HW_SQRT {
        peers::visit(&mut stacks);
    }

    #[cfg(feature = "defmt")]
    show::values();

    let ok = counts.ok && stacks.ok;
    say!("done ok={}", u32::from(ok));
    ok
}

/// Prints `digest <family> <variant> <digest> <hits> <queries>`.
struct Digests;

impl Visitor for Digests {
    fn family<Q>(&mut self, family: &Family<Q>) {
        for variant in family.variants {
            let s = family.summary(variant);
            say!(
                "digest {} {} {:016x} {} {}",
                family.name,
                variant.name,
                s.digest.0,
                s.hits,
                s.queries
            );
        }
    }
}

/// Prints `icount <family> <variant> <hit|miss> <queries> <total> <max>
/// <mean>` for each outcome that occurs, the mean with two decimals.
struct Counts {
    clock: Clock,
    ok: bool,
}

/// What [`Counts`] sums for one outcome of one variant.
#[derive(Default)]
struct Tally {
    queries: u32,
    total: u64,
    max: u32,
}

impl Visitor for Counts {
    fn family<Q>(&mut self, family: &Family<Q>) {
        let empty = self.clock.baseline::<Q>(&(family.query)(0));
        for variant in family.variants {
            let (mut hits, mut misses) = (Tally::default(), Tally::default());
            for query in family.queries() {
                let Some(insns) = self.clock.instructions(variant.run, &query, empty) else {
                    say!(
                        "error: {} {}: a measurement overflowed SysTick",
                        family.name,
                        variant.name
                    );
                    self.ok = false;
                    return;
                };
                let tally = if (variant.run)(&query).is_hit() {
                    &mut hits
                } else {
                    &mut misses
                };
                tally.queries += 1;
                tally.total += u64::from(insns);
                tally.max = tally.max.max(insns);
            }
            for (outcome, t) in [("hit", &hits), ("miss", &misses)] {
                if t.queries == 0 {
                    continue;
                }
                // The mean in hundredths, rounded half up.
                let hundredths =
                    (t.total * 200 + u64::from(t.queries)) / (2 * u64::from(t.queries));
                say!(
                    "icount {} {} {} {} {} {} {}.{:02}",
                    family.name,
                    variant.name,
                    outcome,
                    t.queries,
                    t.total,
                    t.max,
                    hundredths / 100,
                    hundredths % 100
                );
            }
        }
    }
}

/// How many queries of each variant [`Probes`] runs.
const PROBES: u32 = 4;

/// Prints `probe <family> <variant> <index> <insns>` for the first
/// [`PROBES`] queries of each variant and of the empty query (variant
/// `empty`), each run once between [`icount_start`] and [`icount_stop`].
/// The plugin in `shared/tools/qemu-icount` counts each such region; its
/// count less the empty query's must equal `insns`.
struct Probes<'a> {
    clock: &'a Clock,
}

impl Visitor for Probes<'_> {
    fn family<Q>(&mut self, family: &Family<Q>) {
        let empty = self.clock.baseline::<Q>(&(family.query)(0));
        let empty_variant = Variant {
            name: "empty",
            run: clock::empty::<Q>,
        };
        for variant in family.variants.iter().chain([&empty_variant]) {
            for i in 0..PROBES {
                let query = (family.query)(i);
                let insns = self
                    .clock
                    .instructions(variant.run, &query, empty)
                    .unwrap_or(u32::MAX);
                icount_start();
                core::hint::black_box((variant.run)(core::hint::black_box(&query)));
                icount_stop();
                say!("probe {} {} {} {}", family.name, variant.name, i, insns);
            }
        }
    }
}

/// The QEMU plugin's start marker (one `nop`; its twin has two, so the
/// linker cannot merge them).
#[no_mangle]
#[inline(never)]
pub extern "C" fn icount_start() {
    cortex_m::asm::nop();
}

/// The QEMU plugin's stop marker.
#[no_mangle]
#[inline(never)]
pub extern "C" fn icount_stop() {
    cortex_m::asm::nop();
    cortex_m::asm::nop();
}

/// Prints `stack <family> <variant> <bytes>`: the deepest stack use of the
/// variant over the whole corpus.
struct Stacks {
    ok: bool,
}

impl Visitor for Stacks {
    fn family<Q>(&mut self, family: &Family<Q>) {
        for variant in family.variants {
            let mut deepest = 0;
            for query in family.queries() {
                match stack::depth(variant.run, &query) {
                    Some(bytes) => deepest = deepest.max(bytes),
                    None => {
                        say!(
                            "error: {} {}: stack use reached the painted limit",
                            family.name,
                            variant.name
                        );
                        self.ok = false;
                        return;
                    }
                }
            }
            say!("stack {} {} {}", family.name, variant.name, deepest as u32);
        }
    }
}
