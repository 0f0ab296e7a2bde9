//! awr-core: the small `no_std` runtime of awr. Generated robot modules implement its traits
//! and call its kernels; the interpreted model (awr-kin's `NumericModel`), the generic
//! controllers (awr-control), the simulator and the CLI use the same traits, so one consumer
//! serves every generated robot and the interpreted path alike.
//!
//! - [`ConstraintSystem`]: the rolling constraints `P(q, γ) V_B = Q(q, γ) q̇` of one robot.
//! - [`Structure`]: what controllers need beyond the matrices — rows per wheel (by wheel
//!   kind), groups of coupled branches (`Q` is block-diagonal over them), posture joints,
//!   rate limits, the controller families the robot admits. A borrowed view: generated
//!   modules hand out `static` data, the interpreted model its own vectors.
//! - [`Controller`] and [`Family`]: a controller family is a value of [`Family`]; a robot
//!   lists the families it supports and one object-safe method runs a step of any of them,
//!   so a new family needs neither a new trait method nor edits to existing modules.
//! - [`drive`]: the drive layer around any [`Controller`] — chassis limits, joint
//!   velocity/acceleration saturation by one common factor, command timeout, steering
//!   within the steering joints' limits, feed-forward — what runs on a robot.
//! - [`kernels`]: the damped solves and the per-group scheme algorithms as const-generic
//!   functions over nalgebra's static matrices (what generated steps call).
//! - [`rover`]: the spatial rover step of a spatial robot with passive suspension
//!   ([`rover::SpatialRover`]; the system it solves, for static or dynamic matrices).
//!
//! No allocation anywhere. Without the default `std` feature the crate is `#![no_std]`
//! (nalgebra with `default-features = false, features = ["libm"]`); `std` only adds
//! `std::error::Error` impls. Matrices cross the traits as column-major slices (nalgebra's
//! storage order).
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

mod control;
pub mod drive;
pub mod kernels;
pub mod odometry;
pub mod rover;
mod structure;

pub use control::{ControlError, Controller, Family, Schemes, StepInput, StepReport};
pub use drive::{AxisLimits, DriveConfig, DriveError, DriveLayer, DriveReport};
pub use odometry::{
    Gyro, GyroMode, Odometry, OdometryConfig, OdometryError, OdometryInput, OdometryUpdate,
};
pub use structure::{Group, Steering, Structure, WheelKind};

use core::fmt;

// The workspace denies `unsafe_code`; the SIMD modules are the exception: calling the
// `#[target_feature]` instances after the CPU detection, and the vector intrinsics (each
// block with its `SAFETY` note; docs/simd.md).
#[allow(unsafe_code)]
pub mod simd;
#[allow(unsafe_code)]
pub mod sincos;
pub use sincos::{REDUCE_LIMIT, sin_cos_n, sin_cos_n_portable, sin_cos_slice};

/// Sizes of the assembled system `P V_B = Q q̇`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// Constraint rows (per wheel: 2 planar / 3 spatial for conventional wheels, 1 / 2 for
    /// Swedish wheels; see [`WheelKind::rows`]).
    pub rows: usize,
    /// Body-twist components (3 planar, 6 spatial).
    pub body: usize,
    /// Assembled joints (columns of `Q`).
    pub joints: usize,
    /// Wheels (one contact angle each for spatial robots).
    pub wheels: usize,
}

/// A slice handed to a runtime function has the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DimError {
    /// Which argument (`"q"`, `"gamma"`, `"p"`, `"qm"`, …).
    pub argument: &'static str,
    /// Length expected.
    pub expected: usize,
    /// Length given.
    pub got: usize,
}

impl fmt::Display for DimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "argument `{}` has length {}, expected {}",
            self.argument, self.got, self.expected
        )
    }
}

#[cfg(feature = "std")]
impl std::error::Error for DimError {}

/// `(sin x, cos x)` with one argument reduction (the `libm` crate's port of musl's
/// `sincos`), what generated modules call: ≈8 ns here against ≈19 ns for `f64::sin_cos`,
/// which calls `sin` and `cos` separately (BENCHMARKS.md). Accurate to within 1 ulp.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// `sin x` (libm; generated code pairs sines with cosines through [`sin_cos`] where both
/// are needed).
#[inline]
#[must_use]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// `cos x` (libm).
#[inline]
#[must_use]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// An angle in (−π, π] (libm's `floor`, so `no_std`).
#[inline]
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    let t = core::f64::consts::TAU;
    let w = a - t * libm::floor((a + core::f64::consts::PI) / t);
    if w <= -core::f64::consts::PI {
        w + t
    } else {
        w
    }
}

/// `√x` (correctly rounded; `core` has no `f64::sqrt` without `std`).
#[inline]
#[must_use]
pub fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// Check a slice length.
pub fn check_len(argument: &'static str, got: usize, expected: usize) -> Result<(), DimError> {
    if got == expected {
        Ok(())
    } else {
        Err(DimError {
            argument,
            expected,
            got,
        })
    }
}

/// The rolling constraints of one robot: `P(q, γ) V_B = Q(q, γ) q̇`.
pub trait ConstraintSystem {
    /// Robot name.
    fn name(&self) -> &str;
    /// Planar robot (body `[vx, vy, wz]`).
    fn planar(&self) -> bool;
    /// Sizes.
    fn dims(&self) -> Dims;
    /// Name of body-twist component `i` (`vx`, …).
    fn body_name(&self, i: usize) -> &str;
    /// Name of row `i` (`wheel_1.x`, …).
    fn row_name(&self, i: usize) -> &str;
    /// Name of assembled joint `i`.
    fn joint_name(&self, i: usize) -> &str;
    /// Name of wheel `i` (its wheel joint).
    fn wheel_name(&self, i: usize) -> &str;
    /// Block structure, posture joints, rate limits and controller families (a view, no
    /// computation).
    fn structure(&self) -> Structure<'_>;
    /// Evaluate `P` (rows × body) and `Q` (rows × joints), column-major, at joint values `q`
    /// (assembled order) and contact angles `gamma` (one per wheel; ignored by planar robots).
    fn eval_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        p: &mut [f64],
        qm: &mut [f64],
    ) -> Result<(), DimError>;
    /// The time derivatives `Ṗ`, `Q̇` (column-major, as [`Self::eval_into`]) at joint values
    /// `q` moving at `qdot` and contact angles `gamma` changing at `gamma_dot`:
    /// `Ṗ = Σ_j ∂P/∂q_j q̇_j + Σ_w ∂P/∂γ_w γ̇_w`, likewise `Q̇` — the matrices of the
    /// acceleration-level constraints `P V̇ + Ṗ V = Q q̈ + Q̇ q̇` (docs/control.md). Planar
    /// robots ignore `gamma` and `gamma_dot`.
    ///
    /// # Errors
    ///
    /// [`DimError`] under the lengths rule of [`Self::eval_into`]: `qdot` as long as `q`,
    /// `gamma_dot` as long as `gamma`, `pdot` and `qmdot` the sizes of `p` and `qm`.
    fn eval_dot_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
        gamma_dot: &[f64],
        pdot: &mut [f64],
        qmdot: &mut [f64],
    ) -> Result<(), DimError>;
}
