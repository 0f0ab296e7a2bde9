//! `cargo xtask`: project automation.
//!
//! - `cargo xtask generate [--check]`: write (or check) the checked-in copies of the
//!   generated modules of every robot in `robots/` (`crates/awr-robots/generated/`).
//! - `cargo xtask ci`: what `.ci/run` runs (fmt check, clippy with warnings denied, tests).
//!
//! Exit status: 0 success (also for `--help`), 1 a failure (stale code, a failed step),
//! 2 bad usage (the usage on stderr).

use std::path::PathBuf;
use std::process::{Command, ExitCode};

const USAGE: &str = "\
usage: cargo xtask <command>

commands:
  generate          write the checked-in copies of the generated modules of robots/
                    into crates/awr-robots/generated/
  generate --check  only compare them; fail naming each stale, missing or extra file
  ci                what .ci/run runs: cargo fmt --check, clippy -D warnings, tests
  help, --help, -h  this text
";

/// A failed step, as the message printed after `error: `.
type Failed = String;

fn cargo(args: &[&str]) -> Result<(), Failed> {
    let status = Command::new(env!("CARGO"))
        .args(args)
        .env("INSTA_UPDATE", "no")
        .status()
        .map_err(|e| format!("running cargo {}: {e}", args.join(" ")))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("cargo {} failed", args.join(" ")))
    }
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn generate(check: bool) -> Result<(), Failed> {
    let root = root()
        .canonicalize()
        .map_err(|e| format!("workspace root: {e}"))?;
    let mode = if check {
        awr_build::SyncMode::Check
    } else {
        awr_build::SyncMode::Write
    };
    let dest = root.join("crates/awr-robots/generated");
    let report =
        awr_build::sync(&root.join("robots"), &root, &dest, mode).map_err(|e| e.to_string())?;
    let lines = report.lines(mode);
    match (check, report.is_current()) {
        (true, false) => Err(format!(
            "generated code in crates/awr-robots/generated/ is not current:\n  {}\nrun `cargo xtask generate` and commit the result",
            lines.join("\n  ")
        )),
        (_, true) => {
            println!(
                "generated code is up to date ({} module(s) in crates/awr-robots/generated/){}",
                report.modules,
                if check { "" } else { "; nothing written" }
            );
            Ok(())
        }
        (false, false) => {
            println!("crates/awr-robots/generated/:\n  {}", lines.join("\n  "));
            Ok(())
        }
    }
}

fn ci() -> Result<(), Failed> {
    cargo(&["fmt", "--all", "--", "--check"])?;
    cargo(&[
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ])?;
    cargo(&["test", "--workspace"])
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let result = match args.as_slice() {
        ["help" | "--help" | "-h"] | ["generate" | "ci", "--help" | "-h"] => {
            print!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        ["generate"] => generate(false),
        ["generate", "--check"] => generate(true),
        ["ci"] => ci(),
        _ => {
            let given = if args.is_empty() {
                "no command given".to_string()
            } else {
                format!("unknown arguments `{}`", args.join(" "))
            };
            eprint!("error: {given}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
