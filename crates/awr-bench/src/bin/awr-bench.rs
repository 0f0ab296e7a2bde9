//! `awr-bench [--quick] [--json]`: time the generated, interpreted, generic-nalgebra and
//! hand-written code side by side for the built-in robots (BENCHMARKS.md); the same
//! measurement as `awr bench` (`awr_bench::report`), without the rest of the CLI.

use std::io::Write as _;
use std::process::ExitCode;

const USAGE: &str = "usage: awr-bench [--quick] [--json]";

fn main() -> ExitCode {
    let (mut quick, mut json) = (false, false);
    for a in std::env::args().skip(1) {
        match a.as_str() {
            "--quick" => quick = true,
            "--json" => json = true,
            "-h" | "--help" => {
                println!(
                    "{USAGE}\n  --quick  a short run (a few seconds)\n  --json   one object per built-in robot"
                );
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("error: unknown argument `{other}`\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    if cfg!(debug_assertions) {
        eprintln!(
            "note: this is a debug build; run `cargo run --release -p awr-bench` for meaningful numbers"
        );
    }
    let text = match awr_bench::report(quick, json) {
        Ok(t) => t,
        Err(d) => {
            eprintln!("{d}");
            return ExitCode::from(1);
        }
    };
    // A closed pipe (`awr-bench | head`) ends quietly.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: standard output: {e}");
            ExitCode::from(1)
        }
    }
}
