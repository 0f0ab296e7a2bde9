//! awr-plan: posture planning — choosing the posture of a robot's redundant (posture)
//! joints for a purpose, the paper's "reconfiguration planning": compact through a
//! doorway, spread out under an offset payload.
//!
//! [`index`] holds the performance indices in the posture directions with their analytic
//! gradients (stability margin with payload and tipping shift, distance from the joint
//! limits, footprint width), [`singular`] the distance from the singular configurations
//! `awr analyze` finds, [`aligned`] that distance with the wheels steered as Scheme II steers them; [`footprint`] the whole footprint (chassis, legs, wheels) and
//! its clearance from walls; [`scenario`] the planning scenario file; [`planner`] the
//! dynamic programme over a posture grid; [`execute`] the plan as awr-sim's
//! [`awr_sim::Reference`] for Scheme II and the measured figures of an executed run;
//! [`follow`] an awr-sim scenario's references following its weighted indices (`awr
//! simulate` with `follow:`); [`output`] the trajectory CSV, `summary.json`, figures and animation page.
#![warn(missing_docs)]

pub mod aligned;
pub mod execute;
pub mod follow;
pub mod footprint;
pub mod index;
pub mod output;
pub mod planner;
pub mod scenario;
pub mod singular;

pub use execute::{Execution, RunFigures, run_figures};
pub use index::{Follower, IndexFollow, Kinematics, Load};
pub use planner::{Context, Fixed, Plan, PlanError, plan};
pub use scenario::PlanScenario;
