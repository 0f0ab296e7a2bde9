//! awr-sim: simulate an AWR under awr's kinematic controllers, for any robot through the
//! runtime traits (`awr_core::ConstraintSystem`, `awr_control::Controller`), and reproduce
//! the paper's experiment (§5): the ROAMeR on a circle while it reconfigures.
//!
//! A [`Scenario`] (a YAML file) fixes the path, the posture schedule and every open choice.
//! [`simulate`] runs one scheme; [`output`] writes the CSV, `summary.json` and SVG plots.
#![warn(missing_docs)]

mod geometry;
pub mod output;
pub mod plant;
mod scenario;
mod sim;

pub use geometry::{Geometry, convex_hull, polygon_sides};
pub use plant::{KinematicPlant, Measurement, Plant, PlantState, StageLaw};
pub use scenario::{
    ActuatorModel, HeadingMode, LIMITS, Limits, PAPER_CIRCLE, Physics, PlantChoice, Scenario,
};
pub use sim::{Run, Sample, Scheme, SimError, Summary, body_motion, simulate, simulate_on};
