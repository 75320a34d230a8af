//! (being written for issue 4)
#![no_main]
libfuzzer_sys::fuzz_target!(|_data: \&[u8]| {});
