//! The fuzz corpora (`fuzz/corpus/<target>/`) replayed through the same functions as the
//! libFuzzer targets (`fuzz/src/harness.rs`), so CI keeps every input the fuzzers found
//! interesting without nightly or libFuzzer: no input may panic.

#[path = "../../fuzz/src/harness.rs"]
mod harness;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

#[test]
fn every_corpus_input_runs_without_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut failures = Vec::new();
    let mut total = 0;
    for (name, target) in harness::TARGETS {
        let dir = root.join(name);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        assert!(!files.is_empty(), "{}: empty corpus", dir.display());
        for f in files {
            let data = std::fs::read(&f).unwrap();
            total += 1;
            if catch_unwind(AssertUnwindSafe(|| target(&data))).is_err() {
                failures.push(f.display().to_string());
            }
        }
    }
    assert!(total > 0);
    assert!(failures.is_empty(), "inputs that panic: {failures:#?}");
}
