//! awr-core: the small runtime that generated robot modules implement and that the CLI,
//! the controllers and the simulator use, so one consumer serves every generated robot and
//! the interpreted (numeric) model alike. No dependencies, no allocation.
//!
//! Matrices cross the trait as column-major slices (nalgebra's storage order).
#![warn(missing_docs)]

use std::fmt;

/// Sizes of the assembled system `P V_B = Q q̇`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// Constraint rows (2 per wheel for planar robots, 3 for spatial ones).
    pub rows: usize,
    /// Body-twist components (3 planar, 6 spatial).
    pub body: usize,
    /// Assembled joints (columns of `Q`).
    pub joints: usize,
    /// Wheels (one contact angle each for spatial robots).
    pub wheels: usize,
}

/// A slice handed to [`ConstraintSystem::eval_into`] has the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DimError {
    /// Which argument (`"q"`, `"gamma"`, `"p"`, `"qm"`).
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

impl std::error::Error for DimError {}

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
    /// Planar robot (body `[vx, vy, wz]`, two rows per wheel).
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
    /// Evaluate `P` (rows × body) and `Q` (rows × joints), column-major, at joint values `q`
    /// (assembled order) and contact angles `gamma` (one per wheel; ignored by planar robots).
    fn eval_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        p: &mut [f64],
        qm: &mut [f64],
    ) -> Result<(), DimError>;
}
