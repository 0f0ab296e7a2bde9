//! `cargo xtask`: project automation. `cargo xtask ci` runs what `.ci/run` runs
//! (fmt check, clippy with warnings denied, the workspace tests).

use anyhow::{Context, Result, bail};
use std::process::Command;

fn cargo(args: &[&str]) -> Result<()> {
    let status = Command::new(env!("CARGO"))
        .args(args)
        .env("INSTA_UPDATE", "no")
        .status()
        .with_context(|| format!("running cargo {}", args.join(" ")))?;
    if !status.success() {
        bail!("cargo {} failed", args.join(" "));
    }
    Ok(())
}

fn main() -> Result<()> {
    let task = std::env::args().nth(1);
    match task.as_deref() {
        Some("ci") => {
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
        _ => bail!("usage: cargo xtask ci"),
    }
}
