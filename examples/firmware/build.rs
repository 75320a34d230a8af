//! Writes `memory.x` for the target's QEMU machine and passes the linker
//! scripts (cortex-m-rt's `link.x`, and defmt's `defmt.x` in the defmt
//! build).

use std::env;
use std::fs;
use std::path::PathBuf;

fn main() {
    let target = env::var("TARGET").expect("cargo sets TARGET");
    // The memories of the three QEMU machines (QEMU's hw/arm/mps2.c,
    // stellaris.c, nrf51_soc.c).
    let (machine, memory) = match target.as_str() {
        // mps2-an386: 4 MiB of ZBT SSRAM1 for code, 4 MiB of SSRAM2/3 for data.
        "thumbv7em-none-eabihf" => (
            "mps2-an386",
            "FLASH : ORIGIN = 0x00000000, LENGTH = 4M\n  RAM : ORIGIN = 0x20000000, LENGTH = 4M",
        ),
        // lm3s6965evb: the LM3S6965's 256 KiB of flash and 64 KiB of SRAM.
        "thumbv7m-none-eabi" => (
            "lm3s6965evb",
            "FLASH : ORIGIN = 0x00000000, LENGTH = 256K\n  RAM : ORIGIN = 0x20000000, LENGTH = 64K",
        ),
        // microbit: the nRF51822's 256 KiB of flash and 16 KiB of RAM.
        "thumbv6m-none-eabi" => (
            "microbit",
            "FLASH : ORIGIN = 0x00000000, LENGTH = 256K\n  RAM : ORIGIN = 0x20000000, LENGTH = 16K",
        ),
        other => panic!("no QEMU machine for target {other}"),
    };
    let out = PathBuf::from(env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    fs::write(
        out.join("memory.x"),
        format!("MEMORY\n{{\n  {memory}\n}}\n"),
    )
    .expect("OUT_DIR is writable");
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rustc-link-arg=-Tlink.x");
    if env::var_os("CARGO_FEATURE_DEFMT").is_some() {
        println!("cargo:rustc-link-arg=-Tdefmt.x");
    }
    println!("cargo:rustc-env=FIRMWARE_TARGET={target}");
    println!("cargo:rustc-env=FIRMWARE_MACHINE={machine}");
    println!("cargo:rerun-if-changed=build.rs");
}
