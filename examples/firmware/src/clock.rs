//! Instructions per query, counted exactly with SysTick.
//!
//! Under `qemu-system-arm -icount shift=2` every instruction advances the
//! virtual clock by 4 ns, so SysTick, clocked by the core clock, ticks once
//! every P instructions: P = 10 on mps2-an386 (25 MHz), 20 on lm3s6965evb
//! (12.5 MHz after reset), 15.625 on microbit (16 MHz). The firmware does
//! not take P on trust: [`Clock::start`] measures it against
//! `cortex_m::asm::delay`, whose loop is two instructions an iteration.
//!
//! One SysTick reading only places an instant within a tick, so a count N
//! of instructions between two readings Δ ticks apart satisfies
//! |N − P·Δ| < P⁺, where P⁺ = P for a whole P and ⌈P⌉ + 1 for a fractional
//! one (QEMU then spaces the ticks ⌊P⌋ and ⌈P⌉ apart). The query therefore
//! runs R times between the two readings, and so does an empty query (a
//! call through the same fn pointer that stores a trivial answer). The
//! difference of the two counts is exactly R·q for the query's q
//! instructions, and the readings give it to within 2P⁺, so they give q to
//! within 2P⁺/R. With R > 4P⁺ that is below ½, and rounding gives q
//! exactly: R = 41 on mps2-an386, 81 on lm3s6965evb, 69 on microbit. (The
//! shift sets P, and so R and the time a run takes: at shift 0, P and R
//! are four times these, for the same counts.)
//! The figure counts the query's own instructions (its call, its body, the
//! store of its answer) less the empty query's call and store.
//!
//! The firmware enables no interrupt, so nothing else runs in between, and
//! QEMU's instruction counting makes every run give the same figures.

use core::hint::black_box;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use rayhit_corpus::Answer;

/// SysTick's counter is 24 bits wide.
const MASK: u32 = 0x00ff_ffff;

/// The tick period is measured in eighths of an instruction.
const EIGHTHS: u32 = 8;

/// SysTick, running free, and the calibration that turns ticks into
/// instructions.
pub struct Clock {
    // Owned so that nothing else reconfigures it.
    _syst: SYST,
    /// P in eighths of an instruction.
    eighths: u32,
    /// R, the repetitions of each query between two readings.
    reps: u32,
}

impl Clock {
    /// Starts SysTick on the core clock with the full reload, no interrupt,
    /// and measures its period. `None` (after printing why) if the period is
    /// not a whole number of eighths of an instruction or is too long for
    /// a measurement to fit the counter.
    pub fn start(mut syst: SYST) -> Option<Clock> {
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(MASK);
        syst.clear_current();
        syst.disable_interrupt();
        syst.enable_counter();

        // 2²⁰ more iterations of delay's two-instruction loop: exactly 2²¹
        // more instructions, everything else being the same.
        const EXTRA: u32 = 1 << 20;
        let short = elapsed(|| cortex_m::asm::delay(1000));
        let long = elapsed(|| cortex_m::asm::delay(1000 + EXTRA));
        let ticks = long.wrapping_sub(short);
        if ticks == 0 {
            say!("error: SysTick does not count (is QEMU run with -icount?)");
            return None;
        }
        // P = 2²¹/ticks instructions; in eighths, rounded to nearest.
        let insns = 2 * u64::from(EXTRA) * u64::from(EIGHTHS);
        let eighths = ((2 * insns + u64::from(ticks)) / (2 * u64::from(ticks))) as u32;
        // Each reading is off by less than a tick, so the measured 2²¹
        // instructions must match eighths/8·ticks to within two periods.
        let residual = (u64::from(eighths) * u64::from(ticks)).abs_diff(insns);
        if residual > 2 * u64::from(eighths) + u64::from(ticks) / 2 {
            say!("error: SysTick period is not a multiple of 1/8 instruction ({} ticks for 2^21 instructions)", ticks);
            return None;
        }
        if eighths == 0 || eighths > 256 * EIGHTHS {
            say!(
                "error: SysTick period of {}/8 instructions is out of range",
                eighths
            );
            return None;
        }
        // R > 4P⁺.
        let p_plus = if eighths % EIGHTHS == 0 {
            eighths / EIGHTHS
        } else {
            eighths.div_ceil(EIGHTHS) + 1
        };
        let reps = 4 * p_plus + 1;
        Some(Clock {
            _syst: syst,
            eighths,
            reps,
        })
    }

    /// P as a fraction of instructions: (numerator, denominator).
    pub fn insns_per_tick(&self) -> (u32, u32) {
        (self.eighths, EIGHTHS)
    }

    /// R, the repetitions per measurement.
    pub fn reps(&self) -> u32 {
        self.reps
    }

    /// The ticks of R empty queries, the baseline of every count for
    /// queries of type `Q` (the loop below is generic over `Q`, so each
    /// family has its own copy of it and needs its own baseline).
    pub fn baseline<Q>(&self, query: &Q) -> u32 {
        repeat(empty::<Q>, query, self.reps)
    }

    /// The exact instructions of `run(query)`, given the [`baseline`]
    /// `empty` for its type; `None` if the R runs took longer than half the
    /// counter's range (the difference would then be ambiguous).
    ///
    /// [`baseline`]: Clock::baseline
    pub fn instructions<Q>(&self, run: fn(&Q) -> Answer, query: &Q, empty: u32) -> Option<u32> {
        let ticks = repeat(run, query, self.reps);
        if ticks > MASK / 2 {
            return None;
        }
        // q = P·(ticks − empty)/R, rounded to nearest (exact, see above).
        let delta = i64::from(ticks) - i64::from(empty);
        let num = delta * i64::from(self.eighths);
        let den = i64::from(EIGHTHS * self.reps);
        let insns = (2 * num + den).div_euclid(2 * den);
        u32::try_from(insns).ok()
    }
}

/// The SysTick ticks that `f` takes (SysTick counts down, modulo 2²⁴).
#[inline(always)]
fn elapsed(f: impl FnOnce()) -> u32 {
    let start = SYST::get_current();
    f();
    let end = SYST::get_current();
    start.wrapping_sub(end) & MASK
}

/// The ticks of `reps` calls of `run(query)`. Not inlined, so that the query
/// and the empty baseline run through the very same instructions, and the
/// fn pointer is opaque: the call cannot be hoisted out of the loop or
/// specialised.
#[inline(never)]
fn repeat<Q>(run: fn(&Q) -> Answer, query: &Q, reps: u32) -> u32 {
    elapsed(|| {
        for _ in 0..reps {
            black_box(run(black_box(query)));
        }
    })
}

/// The do-nothing query: the baseline whose cost (the call through a fn
/// pointer and the store of a trivial answer) is subtracted from every count.
pub fn empty<Q>(_: &Q) -> Answer {
    Answer::Any(false)
}
