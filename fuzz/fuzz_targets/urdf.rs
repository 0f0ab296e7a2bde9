//! Fuzz target `urdf`: see `fuzz/src/harness.rs` and docs/fuzzing.md.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| awr_fuzz::harness::urdf(data));
