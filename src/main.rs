//! `awr`: the command-line front end. Thin: parses arguments, loads the robot, calls the
//! library stages and prints. Exit codes (SPEC §5): 0 ok, 1 bad input, 2 bad usage.

mod commands;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Model, derive and control articulated wheeled robots.
#[derive(Parser)]
#[command(name = "awr", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// How to read a robot file.
#[derive(Args, Clone)]
pub struct RobotArgs {
    /// Robot description: a .urdf or .yaml file.
    pub robot: PathBuf,
    /// Radius of a wheel whose URDF link has only mesh geometry (repeatable).
    #[arg(long = "wheel", value_name = "JOINT=RADIUS")]
    pub wheels: Vec<String>,
    /// Overlay YAML with wheel radii and posture joints (see docs/yaml-format.md).
    #[arg(long, value_name = "FILE")]
    pub overlay: Option<PathBuf>,
    /// A posture joint (repeatable), for URDF files.
    #[arg(long = "posture", value_name = "JOINT")]
    pub posture: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a description; print branches, wheels, joints and actuation.
    Check(RobotArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check(r) => commands::check(r),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(commands::Failure::Input(msg)) => {
            eprintln!("{msg}");
            ExitCode::from(1)
        }
        Err(commands::Failure::Usage(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
    }
}
