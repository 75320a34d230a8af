//! The deepest stack use of one query, by painting.
//!
//! [`depth`] fills the stack below its own frame with a pattern, calls the
//! query, and looks for the lowest word that no longer holds the pattern:
//! everything between it and the caller's stack pointer is what the query
//! (its call, its own frame and every frame below it) used. The answer's
//! slot is in the caller's frame and is not counted.

use rayhit_corpus::Answer;

/// The pattern painted below the stack pointer (a word a query is unlikely
/// to leave behind by chance; if it did, the figure would be low by that
/// word's depth at most, not silently wrong by more).
const PAINT: u32 = 0xdead_beef;

/// How far below the stack pointer to paint: more than any query here uses
/// (a few hundred bytes, but about 2.3 KiB for a CSG program's span
/// evaluator with its default lists), and little enough for the
/// micro:bit's 16 KiB.
const DEPTH: usize = 4096;

extern "C" {
    /// cortex-m-rt's start of the (unused) heap: the end of `.bss` and
    /// `.uninit`, so the lowest address the stack may grow down to.
    static __sheap: u32;
}

/// The bytes of stack `run(query)` used, or `None` if it reached the bottom
/// of the painted region (the figure would then be a lower bound only).
#[inline(never)]
pub fn depth<Q>(run: fn(&Q) -> Answer, query: &Q) -> Option<usize> {
    let sp = cortex_m::register::msp::read() as usize;
    // Never paint into static data, whatever DEPTH says.
    let floor = core::ptr::addr_of!(__sheap) as usize;
    let bottom = sp.saturating_sub(DEPTH).max(floor).next_multiple_of(4);
    let words = (sp - bottom) / 4;
    let base = bottom as *mut u32;
    for i in 0..words {
        // SAFETY: [bottom, sp) lies between the end of the static data and
        // this function's stack pointer: it is the free part of the stack,
        // which belongs to no Rust object (cortex-m-rt places no heap
        // there) and which no live frame uses, since this function calls
        // nothing while painting (volatile writes are never turned into a
        // memset call). No interrupt is enabled, so no exception frame
        // lands there either. The address is 4-aligned.
        unsafe { base.add(i).write_volatile(PAINT) };
    }
    core::hint::black_box(run(core::hint::black_box(query)));
    // The lowest word the call overwrote.
    let untouched = (0..words)
        // SAFETY: as above; the call has returned, so the region is free
        // again, and reading it only observes what the call left.
        .take_while(|&i| unsafe { base.add(i).read_volatile() } == PAINT)
        .count();
    if untouched == 0 {
        None
    } else {
        Some((words - untouched) * 4)
    }
}
