//! `awr-bench [--quick] [--json]`: time the generated, interpreted, generic-nalgebra and
//! hand-written code side by side for the built-in robots (BENCHMARKS.md); the same
//! measurement as `awr bench` (`awr_bench::report`), without the rest of the CLI.

use std::io::Write as _;
use std::process::ExitCode;

/// Time the generated, interpreted, generic-nalgebra and hand-written code side by side
/// for the built-in robots (BENCHMARKS.md).
#[derive(clap::Parser)]
#[command(name = "awr-bench")]
struct Args {
    /// A short run (a few seconds).
    #[arg(long)]
    quick: bool,
    /// One object per built-in robot.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    let Args { quick, json } = clap::Parser::parse();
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
