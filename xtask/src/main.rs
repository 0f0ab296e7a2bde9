//! `cargo xtask`: project automation.
//!
//! - `cargo xtask generate [--check]`: write (or check) the checked-in copies of the
//!   generated modules of every robot in `robots/` (`crates/awr-robots/generated/`).
//! - `cargo xtask ci`: what `.ci/run` runs (fmt check, clippy with warnings denied, tests).

use anyhow::{Context, Result, bail};
use std::path::PathBuf;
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

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn generate(check: bool) -> Result<()> {
    let root = root().canonicalize().context("workspace root")?;
    let mode = if check {
        awr_build::SyncMode::Check
    } else {
        awr_build::SyncMode::Write
    };
    let dest = root.join("crates/awr-robots/generated");
    let stale = awr_build::sync(&root.join("robots"), &root, &dest, mode)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    match (check, stale.is_empty()) {
        (true, false) => bail!(
            "generated code is stale: {} (in crates/awr-robots/generated/); run `cargo xtask generate` and commit the result",
            stale.join(", ")
        ),
        (true, true) => println!("generated code is up to date"),
        (false, _) => println!("wrote {} file(s): {}", stale.len(), stale.join(", ")),
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["generate"] => generate(false),
        ["generate", "--check"] => generate(true),
        ["ci"] => {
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
        _ => bail!("usage: cargo xtask generate [--check] | cargo xtask ci"),
    }
}
