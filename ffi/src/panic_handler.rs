//! The static library's panic handler: it traps.
//!
//! No input reaches a panic (rayhit's queries are total on validated data,
//! and the fuzz target `ffi` drives every entry point with arbitrary bytes),
//! but the handler decides what would happen if one were reached: an
//! undefined instruction, so that the fault is seen (a UsageFault or
//! HardFault on Cortex-M, SIGILL on a host) and nothing unwinds into C.

/// The permanently undefined instruction of the target architecture.
#[cfg(any(target_arch = "arm", target_arch = "aarch64"))]
macro_rules! undefined_instruction {
    () => {
        "udf #0"
    };
}

/// The permanently undefined instruction of the target architecture.
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
macro_rules! undefined_instruction {
    () => {
        "ud2"
    };
}

/// The permanently undefined instruction of the target architecture.
#[cfg(any(target_arch = "riscv32", target_arch = "riscv64"))]
macro_rules! undefined_instruction {
    () => {
        "unimp"
    };
}

/// Traps, through [`trap`].
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    trap()
}

/// Executes the undefined instruction, or spins where none is known.
#[inline(always)]
fn trap() -> ! {
    #[cfg(any(
        target_arch = "arm",
        target_arch = "aarch64",
        target_arch = "x86",
        target_arch = "x86_64",
        target_arch = "riscv32",
        target_arch = "riscv64"
    ))]
    // SAFETY: the instruction is permanently undefined on its architecture,
    // so it raises a fault and never returns, as `noreturn` promises; it
    // reads and writes no memory and does not touch the stack.
    unsafe {
        core::arch::asm!(undefined_instruction!(), options(noreturn, nomem, nostack))
    }
    #[cfg(not(any(
        target_arch = "arm",
        target_arch = "aarch64",
        target_arch = "x86",
        target_arch = "x86_64",
        target_arch = "riscv32",
        target_arch = "riscv64"
    )))]
    loop {
        core::hint::spin_loop();
    }
}

/// The personality routine that unwind tables name. A hosted target's
/// precompiled `core` (built for unwinding, unlike the bare-metal targets')
/// refers to it, so the static library must define it to link without std.
/// With `panic = "abort"` nothing unwinds, so it is never called.
#[cfg(not(target_os = "none"))]
#[no_mangle]
extern "C" fn rust_eh_personality() {}
