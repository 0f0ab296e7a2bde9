//! Helpers shared by the end-to-end tests: run the `awr` binary from the workspace root.

#![allow(dead_code)]

use std::process::Command;

/// Output of one `awr` run.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Run `awr ARGS…` in the workspace root (so paths in messages stay relative).
pub fn awr(args: &[&str]) -> Run {
    awr_in(std::path::Path::new(env!("CARGO_MANIFEST_DIR")), args)
}

/// Run `awr ARGS…` in `dir` (for files whose relative path matters).
pub fn awr_in(dir: &std::path::Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_awr"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("awr binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A CSV file read with the `csv` crate: its header and its records.
pub fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}
