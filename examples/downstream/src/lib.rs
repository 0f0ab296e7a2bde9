//! A downstream crate as a user would write it: `build.rs` runs awr-build on a robot
//! description, and the generated module is included here.
//!
//! ```
//! use awr_example_downstream::tricopy::{Tricopy, NUM_JOINTS};
//! let robot = Tricopy::default();
//! let (p, q) = robot.constraints(&[0.1; NUM_JOINTS]);
//! assert_eq!((p.nrows(), p.ncols(), q.ncols()), (6, 3, 6));
//! ```
//!
//! A controller step: the measured joints and the wanted twist, defaults for the rest
//! (`with_eta_dot`, `with_z`, `with_k_steer` set what a family reads besides), and the
//! same step inside the drive layer (chassis limits, joint acceleration limits, a command
//! timeout), as a robot's control loop runs it (docs/deploy.md):
//!
//! ```
//! use awr_core::{AxisLimits, ConstraintSystem, Controller, DriveConfig, DriveLayer, StepInput};
//! use awr_example_downstream::tricopy::{FAMILIES, NUM_JOINTS, Tricopy};
//! let robot = Tricopy::default();
//! let family = FAMILIES[FAMILIES.len() - 1];
//! let q = [0.1; NUM_JOINTS];
//! let mut rates = [0.0; NUM_JOINTS];
//! let input = StepInput::new(&q, &[], &[0.2, 0.0, 0.1]).with_k_steer(10.0);
//! let report = robot.step_into(family, &input, &mut rates)?;
//! assert!(!report.degraded);
//!
//! let limits = AxisLimits { max_velocity: 0.5, max_acceleration: 1.0, max_deceleration: 2.0, max_jerk: 20.0 };
//! let config = DriveConfig::new(family).with_axis(0, limits).with_axis(1, limits).with_timeout(0.1);
//! let mut drive = DriveLayer::<NUM_JOINTS>::new(robot.dims(), config)?;
//! drive.set_joint_accelerations(&[50.0; NUM_JOINTS])?;
//! let mut scratch = vec![0.0; drive.scratch_len(&robot)];
//! for k in 0..1000 {
//!     let t = f64::from(k) * 1e-3; // a 1 kHz loop
//!     drive.command(t, &[0.2, 0.0, 0.1])?; // the latest chassis command
//!     let input = StepInput::new(&q, &[], &[]).with_k_steer(10.0);
//!     drive.step(t, &robot, &robot, &input, &[], &mut scratch, &mut rates)?;
//! }
//! // After 1 s the twist is the command (the ramps took 0.2 s).
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
// The generated module carries its own lint allow, so the including crate can lint as
// strictly as it likes.
#![deny(warnings)]
#![warn(clippy::pedantic, missing_docs)]

/// The `tricopy` robot, generated from `tests/fixtures/good/tricopy.yaml`.
pub mod tricopy {
    include!(concat!(env!("OUT_DIR"), "/tricopy_yaml.rs"));
}
