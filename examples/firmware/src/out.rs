//! Output and exit. Text lines over semihosting (`hprintln!`), or, with the
//! `defmt` feature, defmt frames over semihosting; `say!` takes the same
//! format strings either way (only `{}`, `{:02}` and `{:016x}` are used,
//! which core::fmt and defmt both accept). The panic handler reports and
//! exits with a failure status, so a panic can never look like success.

#[cfg(not(feature = "defmt"))]
macro_rules! say {
    ($($arg:tt)*) => { cortex_m_semihosting::hprintln!($($arg)*) };
}

#[cfg(feature = "defmt")]
macro_rules! say {
    ($($arg:tt)*) => { defmt::println!($($arg)*) };
}

use cortex_m_semihosting::debug;

/// Ends the QEMU run with status 0 if `ok`, 1 otherwise.
pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    // Only reached without a debugger or emulator to exit to.
    loop {
        cortex_m::asm::bkpt();
    }
}

#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    #[cfg(not(feature = "defmt"))]
    cortex_m_semihosting::hprintln!("panic: {}", info);
    #[cfg(feature = "defmt")]
    defmt::println!("panic: {}", defmt::Display2Format(info));
    exit(false)
}
