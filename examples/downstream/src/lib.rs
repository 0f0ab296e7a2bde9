//! A downstream crate as a user would write it: `build.rs` runs awr-build on a robot
//! description, and the generated module is included here.
//!
//! ```
//! use awr_example_downstream::tricopy::{Tricopy, NUM_JOINTS};
//! let robot = Tricopy::default();
//! let (p, q) = robot.constraints(&[0.1; NUM_JOINTS]);
//! assert_eq!((p.nrows(), p.ncols(), q.ncols()), (6, 3, 6));
//! ```
// The generated module carries its own lint allow, so the including crate can lint as
// strictly as it likes.
#![deny(warnings)]
#![warn(clippy::pedantic, missing_docs)]

/// The `tricopy` robot, generated from `tests/fixtures/good/tricopy.yaml`.
pub mod tricopy {
    include!(concat!(env!("OUT_DIR"), "/tricopy_yaml.rs"));
}
