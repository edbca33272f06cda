#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| flexnav_fuzz::trajectory_row(data));
