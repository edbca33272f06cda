#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| flexnav_fuzz::log_rows(data));
