//! awr-control: the paper's kinematic control (§4) for any AWR at run time, working through
//! [`awr_core::ConstraintSystem`] so the same controllers run on generated and interpreted
//! models.
//!
//! - [`laws`]: error-space task laws, `ξ̇_d = K_ξ(ξ_r − ξ) + ξ̇_r`, `Ẋ_db = ᴮR_F ξ̇_d`,
//!   `η̇_d = K_η(η_r − η) + η̇_r` (Eq. 19, 20, 22), and the null-space vector of Scheme II
//!   ([`posture_gradient`], Eq. 24).
//! - [`GenericController`]: every [`Family`] of awr-core for any robot, dynamic matrices,
//!   group by group (`Q` is block-diagonal over groups of branches) — the same algorithms and
//!   kernels ([`awr_core::kernels`]) the generated steps specialise.
//! - [`twist_from_rates`]: the body twist that best explains joint rates (odometry, and the
//!   simulator's chassis motion) with the slip residual.
//! - [`joint_accelerations`]: the joint accelerations for a chassis acceleration, from the
//!   second-order constraints `P V̇ + Ṗ V = Q q̈ + Q̇ q̇` (WPILib's
//!   `toSwerveModuleAccelerations`, for any robot).
//! - [`TrackingFrame`]: path tracking that respects the robot's type — the tracking point
//!   of a nonholonomic chassis, derived from the constraints, and Kanayama's law there.
//! - [`GenericRover`]: the spatial rover step ([`awr_core::rover`]) of a spatial robot with
//!   passive suspension, dynamic matrices (the generated modules' `rover_step` with static
//!   sizes solves the same system).
//! - [`Pi`]: the per-joint PI velocity loop with anti-windup.
//! - [`skid`]: skid-steer kinematics with slip, Mandow's ICR model ([`IcrModel`]: its
//!   least-squares identification, the wheel rates of its inverse kinematics).
//!
//! Which families apply to a robot is decided with the derivation (awr-kin's
//! applicability check) and read here from [`awr_core::Structure::families`].
#![warn(missing_docs)]

mod accel;
mod generic;
pub mod laws;
mod pi;
mod rover;
pub mod skid;
mod solve;
pub mod tracking;

pub use accel::joint_accelerations;
pub use awr_core::{ControlError, Controller, Family, Schemes, StepInput, StepReport};
pub use generic::{GenericController, keep_within_limits_dyn, twist_from_rates};
pub use laws::posture_gradient;
pub use pi::Pi;
pub use rover::GenericRover;
pub use skid::{IcrModel, SkidSteer, TreadObservation};
pub use solve::solve_damped_dyn;
pub use tracking::{KanayamaGains, TrackingFrame};
