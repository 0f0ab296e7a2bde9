//! The CLI's own rules: a closed standard output (`awr … | head -1`) ends a command quietly
//! with status 0, `generate` takes absolute paths and keeps machine paths out of the header,
//! and `--q`/`--gamma`/`--wheel` values that cannot mean what the user meant are said so.

use crate::common::awr;
use std::io::BufRead as _;
use std::process::{Command, Stdio};

/// Spawn `awr ARGS…` with piped stdout/stderr in the workspace root.
fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_awr"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("awr binary runs")
}

/// Wait for the child; its exit code and standard error.
fn finish(child: std::process::Child) -> (Option<i32>, String) {
    let out = child.wait_with_output().expect("awr exits");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn head_one_does_not_panic() {
    let mut child = spawn(&["derive", "robots/rocker_bogie.urdf"]);
    let stdout = child.stdout.take().expect("piped stdout");
    let mut line = String::new();
    std::io::BufReader::new(stdout)
        .read_line(&mut line)
        .expect("one line");
    assert!(!line.is_empty());
    // The reader is dropped here: the rest of the output meets a closed pipe.
    let (code, stderr) = finish(child);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(code, Some(0), "{stderr}");
}

#[test]
fn a_reader_gone_before_any_output_is_not_an_error() {
    // Deterministic form of `| head -1`: the pipe is closed before awr writes its first
    // byte, so every command's first write meets EPIPE.
    for args in [
        &["derive", "robots/rocker_bogie.urdf"][..],
        &["check", "robots/roamer.yaml"],
        &["constraints", "robots/swerve.urdf"],
        &["constraints", "robots/swerve.urdf", "--json"],
        &["generate", "robots/tricycle.urdf"],
        &["analyze", "robots/diffdrive.urdf"],
    ] {
        let mut child = spawn(args);
        drop(child.stdout.take());
        let (code, stderr) = finish(child);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(code, Some(0), "{args:?}: {stderr}");
    }
}

#[test]
fn generate_takes_absolute_paths_and_writes_no_machine_path() {
    let root = env!("CARGO_MANIFEST_DIR");
    let abs = format!("{root}/robots/tricycle.urdf");
    let run = awr(&["generate", &abs]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let first = run.stdout.lines().next().unwrap_or_default();
    assert!(
        first.contains(" from robots/tricycle.urdf; "),
        "inside the current directory: the relative path: {first}"
    );
    // The same header as the relative spelling, so the checked-in module is reproduced.
    assert_eq!(
        run.stdout,
        awr(&["generate", "robots/tricycle.urdf"]).stdout
    );
    // Outside the current directory: the file name only, never the machine's path.
    let dir = std::env::temp_dir().join(format!("awr-cli-gen-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let outside = dir.join("tricycle.urdf");
    std::fs::copy(format!("{root}/robots/tricycle.urdf"), &outside).unwrap();
    let run = awr(&["generate", outside.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(run.code, 0, "{}", run.stderr);
    let first = run.stdout.lines().next().unwrap_or_default();
    assert!(first.contains(" from tricycle.urdf; "), "{first}");
    assert!(
        !run.stdout.contains(dir.to_str().unwrap()),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains(root), "{}", run.stdout);
}
