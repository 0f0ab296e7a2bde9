//! `awr`: the command-line front end. Thin: parses arguments, loads the robot, calls the
//! library stages and prints. Exit codes (docs/conventions.md): 0 ok, 1 bad input, 2 bad usage.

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
    #[command(flatten)]
    pub load: LoadArgs,
}

/// What a robot file cannot say (every command that reads a robot takes these).
#[derive(Args, Clone, Default)]
pub struct LoadArgs {
    /// Radius of a wheel whose URDF link has only mesh geometry (repeatable).
    #[arg(long = "wheel", value_name = "JOINT=RADIUS")]
    pub wheels: Vec<String>,
    /// Overlay YAML with wheel radii and posture joints (see docs/yaml-format.md).
    #[arg(long, value_name = "FILE")]
    pub overlay: Option<PathBuf>,
    /// A posture joint (repeatable), for URDF files.
    #[arg(long = "posture", value_name = "JOINT")]
    pub posture: Vec<String>,
    /// A Swedish (mecanum, omni) wheel of a URDF: its roller angle in rad, e.g. pi/4
    /// (repeatable; 0 omni, ±pi/4 mecanum).
    #[arg(
        long = "roller",
        value_name = "JOINT=ANGLE",
        allow_hyphen_values = true
    )]
    pub rollers: Vec<String>,
    /// A directory searched for the packages of `package://` meshes, before
    /// ROS_PACKAGE_PATH and AMENT_PREFIX_PATH (repeatable).
    #[arg(long = "package-path", value_name = "DIR")]
    pub package_paths: Vec<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a description; print branches, wheels, joints and actuation.
    Check(RobotArgs),
    /// Print the rolling constraint matrices P and Q at one configuration.
    Constraints {
        #[command(flatten)]
        robot: RobotArgs,
        /// Joint value (repeatable); joints not given are 0.
        #[arg(long = "q", value_name = "NAME=VALUE")]
        q: Vec<String>,
        /// Contact angle of a wheel, by wheel joint name (spatial robots).
        #[arg(long = "gamma", value_name = "WHEEL=VALUE")]
        gamma: Vec<String>,
        /// Print JSON (the shape in docs/conventions.md); without it, aligned text.
        #[arg(long)]
        json: bool,
        /// Evaluate with the built-in generated module of this robot (robots/ files only)
        /// instead of the interpreted model.
        #[arg(long)]
        generated: bool,
    },
    /// Print (or write) the Rust module the build script would emit for a robot.
    Generate {
        #[command(flatten)]
        robot: RobotArgs,
        /// Write to FILE instead of standard output.
        #[arg(short = 'o', long = "output", value_name = "FILE")]
        output: Option<PathBuf>,
        /// Bake the parameters in as constants instead of a `Params` struct.
        #[arg(long)]
        bake_params: bool,
        /// Sines and cosines: `scalar` (one libm `sincos` per angle) or `simd` (every angle
        /// of a function in one vectorized `awr_core::sin_cos_n` call).
        #[arg(long, value_name = "MODE", value_enum, default_value_t)]
        sincos: commands::SinCosArg,
    },
    /// Simulate the controllers (default: the built-in generated ROAMeR on the paper's run;
    /// any other robot runs the controllers its structure admits on a default circle).
    Simulate {
        /// Robot description (default: the built-in ROAMeR, robots/roamer.yaml).
        robot: Option<PathBuf>,
        #[command(flatten)]
        load: LoadArgs,
        /// Which of the paper's schemes (robots that Scheme I/II control).
        #[arg(long, value_enum)]
        scheme: Option<commands::SchemeArg>,
        /// A controller family to run (repeatable): scheme1, scheme2, inverse, steered.
        /// Default: every family the robot's structure admits (the built-in ROAMeR's
        /// paper run: Scheme I and II); the first that tracks within the joints' limits
        /// is marked the default.
        #[arg(long = "family", value_name = "NAME", value_enum)]
        families: Vec<commands::FamilyArg>,
        /// Scenario file (default: the paper's for the ROAMeR, a circle chosen by the
        /// robot's type otherwise; docs/simulation.md).
        #[arg(long, value_name = "FILE")]
        scenario: Option<PathBuf>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out/simulate")]
        out: PathBuf,
        /// Use the interpreted model even for a built-in robot.
        #[arg(long)]
        interpreted: bool,
        /// The plant: `kinematic` (awr's integrator), `rapier` (rigid bodies, friction
        /// contact; crate awr-physics) or `both` (the two on the same scenario and
        /// controllers, figures and animation overlaid). Default: the scenario's `plant`
        /// key, else kinematic.
        #[arg(long, value_enum)]
        plant: Option<commands::PlantArg>,
        /// Sweep a physics setting on the rapier plant (repeatable): KEY=V1,V2,… with KEY
        /// one of mu, payload, substeps, drive_tau, armature,
        /// solver_iterations, pgs_iterations. Writes sweep_KEY.csv, .md and
        /// .svg (path RMS and slip max against the value, the kinematic plant for reference)
        /// instead of the single run's outputs.
        #[arg(long = "sweep", value_name = "KEY=V1,V2,…")]
        sweeps: Vec<String>,
        /// The chassis pose the controller is fed back: `truth` (the plant's), `odometry`
        /// (awr's least squares, from the joint encoders) or `robust-odometry` (with slip
        /// detection). Default: the scenario's `feedback` key, else truth. Every run records
        /// both odometries' drift either way.
        #[arg(long, value_enum)]
        feedback: Option<commands::FeedbackArg>,
        /// Targets every run must meet after the transient, KEY=VALUE[,…] with KEY one of
        /// path_rms (e.g. 2mm), heading_rms (5mrad), slip_rms (0.01m/s): the verdicts are
        /// judged by them and a run that misses one makes the exit status 3. Without it
        /// the verdicts use 2 mm and 5 mrad and the exit status does not depend on them.
        #[arg(long, value_name = "TARGETS")]
        require: Option<String>,
        /// Steered family: no steering-rate feed-forward (the steering joints turn at
        /// `k_steer` times their angle error alone), whatever the scenario's
        /// `gains.steering_feedforward`.
        #[arg(long)]
        no_steering_feedforward: bool,
    },
    /// Plan a posture trajectory through the walls of a scenario (footprint clear,
    /// stability margin maximised) and execute it with Scheme II (docs/planning.md).
    Plan {
        #[command(flatten)]
        robot: RobotArgs,
        /// Planning scenario file (scenarios/doorway.yaml).
        #[arg(long, value_name = "FILE")]
        scenario: PathBuf,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out/plan")]
        out: PathBuf,
        /// The plant(s) executing the plan: kinematic (default), rapier or both.
        #[arg(long, value_enum)]
        plant: Option<commands::PlantArg>,
    },
    /// Time the generated, interpreted, generic and hand-written code side by side
    /// (every built-in robot; with ROBOT, that robot: docs/generated-code.md).
    Bench {
        /// A robot description (.urdf or .yaml) to time instead of the built-in robots:
        /// interpreted, generated (when the file is a built-in robot) and the hand-written
        /// floor where one exists.
        robot: Option<PathBuf>,
        #[command(flatten)]
        load: LoadArgs,
        /// A short run (a few seconds).
        #[arg(long)]
        quick: bool,
        /// Print JSON (one object per built-in robot).
        #[arg(long)]
        json: bool,
    },
    /// Pose estimates from a log of joint positions (awr's robust odometry: slip
    /// detection, covariance; docs/odometry.md).
    Odometry {
        #[command(flatten)]
        robot: RobotArgs,
        /// The log: CSV with a `t` column (s) and one column per joint, named as in the
        /// description (rad, or m for a prismatic joint).
        #[arg(long, value_name = "FILE.csv")]
        encoders: PathBuf,
        /// A column of IMU yaw rate (rad/s) that replaces the wheels' (or is fused with it,
        /// `--gyro-sigma`).
        #[arg(long, value_name = "COLUMN")]
        gyro: Option<String>,
        /// The `--gyro` column is an absolute heading (rad), not a yaw rate.
        #[arg(long)]
        gyro_heading: bool,
        /// Fuse the gyro with the wheels, with this standard deviation (rad/s), instead of
        /// replacing the wheels' yaw rate.
        #[arg(long, value_name = "SIGMA")]
        gyro_sigma: Option<f64>,
        /// The measured joints, comma-separated (default: every joint); the others' rates
        /// are estimated (e.g. only unpowered wheels' encoders trusted).
        #[arg(long, value_name = "J1,J2,…", value_delimiter = ',')]
        joints: Vec<String>,
        /// Plain least squares: no slip detection.
        #[arg(long)]
        least_squares: bool,
        /// Floor of the wheels' residual scale (m/s, default 0.001): encoder and model
        /// noise; a wheel is flagged as slipping above twice the scale.
        #[arg(long, value_name = "M/S")]
        min_sigma: Option<f64>,
        /// Where to write the poses (default: standard output).
        #[arg(short = 'o', long = "output", value_name = "POSES.csv")]
        output: Option<PathBuf>,
    },
    /// DOF, redundancy, mobility type, singular configurations, support polygon.
    Analyze {
        #[command(flatten)]
        robot: RobotArgs,
        /// Print JSON instead of the text report.
        #[arg(long)]
        json: bool,
        /// Range swept by the posture joints, `LO,HI` in rad (default: their limits).
        #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
        posture_range: Option<String>,
    },
    /// Print each branch's P_i and Q_i symbolically, and the assembled structure.
    Derive {
        #[command(flatten)]
        robot: RobotArgs,
        /// Output format.
        #[arg(long, value_enum, default_value = "text")]
        format: commands::Format,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Check(r) => commands::check(r),
        Command::Constraints {
            robot,
            q,
            gamma,
            json,
            generated,
        } => commands::constraints(robot, q, gamma, *json, *generated),
        Command::Derive { robot, format } => commands::derive(robot, *format),
        Command::Bench {
            robot,
            load,
            quick,
            json,
        } => commands::bench(robot.as_deref(), load, *quick, *json),
        Command::Analyze {
            robot,
            json,
            posture_range,
        } => commands::analyze(robot, *json, posture_range.as_deref()),
        Command::Simulate {
            robot,
            load,
            scheme,
            families,
            scenario,
            out,
            interpreted,
            plant,
            sweeps,
            feedback,
            require,
            no_steering_feedforward,
        } => commands::simulate(
            robot.as_deref(),
            load,
            *scheme,
            families,
            scenario.as_deref(),
            out,
            *interpreted,
            *plant,
            sweeps,
            *feedback,
            require.as_deref(),
            *no_steering_feedforward,
        ),
        Command::Plan {
            robot,
            scenario,
            out,
            plant,
        } => commands::plan(robot, scenario, out, *plant),
        Command::Generate {
            robot,
            output,
            bake_params,
            sincos,
        } => commands::generate(robot, output.as_deref(), *bake_params, *sincos),
        Command::Odometry {
            robot,
            encoders,
            gyro,
            gyro_heading,
            gyro_sigma,
            joints,
            least_squares,
            min_sigma,
            output,
        } => commands::odometry(
            robot,
            encoders,
            &awr_sim::odometry::ReplayOptions {
                joints: joints.clone(),
                gyro: gyro.clone(),
                gyro_heading: *gyro_heading,
                gyro_sigma: *gyro_sigma,
                least_squares: *least_squares,
                min_sigma: *min_sigma,
            },
            output.as_deref(),
        ),
    };
    match result {
        Ok(()) | Err(commands::Failure::Closed) => ExitCode::SUCCESS,
        Err(commands::Failure::Input(msg)) => {
            eprintln!("{msg}");
            ExitCode::from(1)
        }
        Err(commands::Failure::Usage(msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(2)
        }
        Err(commands::Failure::Missed(msg)) => {
            eprintln!("{msg}");
            ExitCode::from(3)
        }
    }
}
