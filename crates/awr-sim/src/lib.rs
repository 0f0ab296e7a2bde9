//! awr-sim: simulate an AWR under awr's kinematic controllers, for any robot through the
//! runtime traits (`awr_core::ConstraintSystem`, `awr_control::Controller`), and reproduce
//! the paper's experiment (§5): the ROAMeR on a circle while it reconfigures.
//!
//! A [`Scenario`] (a YAML file) fixes the path, the posture schedule and every open choice.
//! [`simulate`] runs one controller family (Scheme I/II, inverse kinematics, steered
//! wheels; robots whose fixed wheels restrict the twist are tracked with Kanayama's law at
//! their tracking point); [`default_families`] and [`default_scenario`] choose what a robot
//! runs when told nothing else; [`output`] writes the CSV, `summary.json` and SVG plots
//! (also of two plants overlaid); [`sweep`] the parameter sweeps' table and figure.
#![warn(missing_docs)]

pub mod allocation;
mod defaults;
mod drive;
pub mod follow;
mod geometry;
pub mod gyro;
pub mod loops;
pub mod odometry;
pub mod output;
pub mod plant;
mod posture_steering;
pub mod reference;
pub mod rover;
pub mod rover_cap;
mod scenario;
mod sim;
pub mod skid;
pub mod sweep;
pub mod terrain;
pub mod verdict;

pub use defaults::{default_families, default_scenario, undrivable_twists};
pub use drive::{AxisSection, DRIVE_JOINTS, DriveSection};
pub use follow::Follow;
pub use geometry::{Geometry, convex_hull, polygon_sides};
pub use plant::{KinematicPlant, Measurement, Plant, PlantState, StageLaw, joint_motion};
pub use scenario::{
    Actuator, ActuatorModel, Allocation, Feedback, Gains, HeadingMode, Integrate, LIMITS, Limits,
    PAPER_CIRCLE, Physics, PlantChoice, Scenario,
};
pub use sim::{
    LIMIT_REACHED, LimitHit, Reference, Run, Sample, SimError, Summary, body_motion, odometry_step,
    simulate, simulate_on, simulate_with,
};
