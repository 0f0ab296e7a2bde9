//! The fuzz targets' bodies, shared with the corpus replay test of the root package
//! (`tests/it/fuzz_corpus.rs` includes `harness.rs`), so CI replays the corpus without
//! nightly or libFuzzer.

#[path = "harness.rs"]
pub mod harness;
