//! The fuzz corpora replayed through the same functions as the libFuzzer targets
//! (`fuzz/src/harness.rs`), so CI keeps every input without nightly or libFuzzer: the
//! checked-in corpus (`fuzz/corpus/<target>/`, a minimised sample of what the fuzzers
//! found) and the seeds, which live where they always do (robots/, tests/fixtures/,
//! scenarios/). No input may panic.

#[path = "../../fuzz/src/harness.rs"]
mod harness;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

/// Seed directories of each target and the file-name ending they take.
const SEEDS: &[(&str, &str, &str)] = &[
    ("urdf", "robots", ".urdf"),
    ("urdf", "tests/fixtures/good", ".urdf"),
    ("urdf", "tests/fixtures/bad", ".urdf"),
    ("urdf", "tests/fixtures/bad", ".xacro"),
    ("urdf", "tests/fixtures/real-urdf", ".urdf"),
    ("urdf", "tests/fixtures/analyze", ".urdf"),
    ("yaml", "robots", ".yaml"),
    ("yaml", "tests/fixtures/good", ".yaml"),
    ("yaml", "tests/fixtures/bad", ".yaml"),
    ("yaml", "tests/fixtures/analyze", ".yaml"),
    ("overlay", "robots", ".overlay.yaml"),
    ("overlay", "tests/fixtures/good", ".overlay.yaml"),
    ("scenario", "scenarios", ".yaml"),
];

fn files(dir: &Path, ending: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.to_string_lossy().ends_with(ending))
        .collect();
    v.sort();
    v
}

#[test]
fn every_corpus_input_runs_without_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut failures = Vec::new();
    for (name, target) in harness::TARGETS {
        let mut inputs = files(&root.join("fuzz/corpus").join(name), "");
        assert!(!inputs.is_empty(), "{name}: empty corpus");
        for (t, dir, ending) in SEEDS {
            if *t == name {
                inputs.extend(files(&root.join(dir), ending));
            }
        }
        for f in inputs {
            let data = std::fs::read(&f).unwrap();
            if catch_unwind(AssertUnwindSafe(|| target(&data))).is_err() {
                failures.push(format!("{name}: {}", f.display()));
            }
        }
    }
    assert!(failures.is_empty(), "inputs that panic: {failures:#?}");
}
