//! Controllers as data: a [`Family`] names one way of turning a desired chassis twist into
//! joint rates (the paper's Scheme I and II, inverse kinematics, steered-wheel
//! coordination); a robot's [`Structure`](crate::Structure)
//! lists the families it admits, and [`Controller::step_into`] runs one step of any of them.
//! Adding a family adds a variant here and an algorithm in the generator and in awr-control;
//! no trait method and no existing module changes.

use crate::DimError;
use core::fmt;

/// A controller family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Family {
    /// Scheme I (paper Eq. 17–21): posture joints prescribed (`eta_dot`), the other joints
    /// solve `P_C Ẋ = Q_C q̇_C` group by group.
    Scheme1,
    /// Scheme II (paper Eq. 23–24): `q̇ = Q# P Ẋ_db + (I − Q# Q) Z` group by group, `Z` the
    /// null-space vector.
    Scheme2,
    /// Inverse kinematics: every joint rate from the twist by least squares, group by group
    /// (`q̇_g = Q_g⁺ P_g Ẋ_db`): exact for Swedish and castor wheels, the unique rates of a
    /// differential drive, and the minimum-slip rates of a skid-steer vehicle (whose
    /// constraints cannot all hold while it turns; [`StepReport::residual`] says how much
    /// they fail).
    Inverse,
    /// Steered wheels (car-like, tricycle, swerve and caster modules): each steering joint
    /// turns its wheel towards the direction its contact point must move in (the
    /// instantaneous centre of rotation, read off the constraint rows), the shorter way —
    /// reversing the wheel rather than steering more than 90° — at `k_steer` times the
    /// error; the other joints by least squares at the current steering, so a wheel not yet
    /// aligned is driven at the cosine of its error.
    Steered,
}

impl Family {
    /// Every family, in order.
    pub const ALL: [Family; 4] = [
        Family::Scheme1,
        Family::Scheme2,
        Family::Inverse,
        Family::Steered,
    ];
    /// Short name (`scheme1`), as in summary.json and on the command line.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Family::Scheme1 => "scheme1",
            Family::Scheme2 => "scheme2",
            Family::Inverse => "inverse",
            Family::Steered => "steered",
        }
    }
    /// Name for people (`Scheme I`).
    #[must_use]
    pub const fn title(self) -> &'static str {
        match self {
            Family::Scheme1 => "Scheme I",
            Family::Scheme2 => "Scheme II",
            Family::Inverse => "inverse kinematics",
            Family::Steered => "steered-wheel coordination",
        }
    }
    /// The family with a short name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == name)
    }
}

impl fmt::Display for Family {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.title())
    }
}

/// What a control step gets. Every family reads `q`, `gamma` and `xdot`; the rest is read
/// by the families that need it (documented per field) and may be empty otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInput<'a> {
    /// Joint values, assembled order.
    pub q: &'a [f64],
    /// Contact angles, one per wheel (spatial robots; empty for planar ones).
    pub gamma: &'a [f64],
    /// Desired body twist `Ẋ_db` (body frame).
    pub xdot: &'a [f64],
    /// Scheme I: posture-joint rates, in `Structure::posture` order.
    pub eta_dot: &'a [f64],
    /// Scheme II: the null-space vector `Z = −∇V`, one entry per joint.
    pub z: &'a [f64],
    /// Steered: gain on each steering joint's angle error (1/s); the steering joints turn
    /// at `k_steer · Δ` (before the common scaling to the rate limits).
    pub k_steer: f64,
    /// Steered: the desired chassis acceleration `V̇_db` (the time derivative of `xdot`'s
    /// body-frame components), from which the steering-rate feed-forward is computed
    /// (`kernels::steering_feedforward`, docs/control.md). Empty (the default): no
    /// feed-forward, the steering joints turn at `k_steer · Δ` alone; a zero acceleration
    /// gives the same rates.
    pub xddot: &'a [f64],
}

impl<'a> StepInput<'a> {
    /// The input every family reads (`q`, `gamma`, `xdot`), with no posture rates, no
    /// null-space vector and the default steering gain [`StepInput::K_STEER`].
    #[must_use]
    pub const fn new(q: &'a [f64], gamma: &'a [f64], xdot: &'a [f64]) -> StepInput<'a> {
        StepInput {
            q,
            gamma,
            xdot,
            eta_dot: &[],
            z: &[],
            k_steer: StepInput::K_STEER,
            xddot: &[],
        }
    }
    /// Default steering gain (1/s).
    pub const K_STEER: f64 = 20.0;
    /// The same with Scheme I's posture-joint rates.
    #[must_use]
    pub const fn with_eta_dot(mut self, eta_dot: &'a [f64]) -> StepInput<'a> {
        self.eta_dot = eta_dot;
        self
    }
    /// The same with Scheme II's null-space vector.
    #[must_use]
    pub const fn with_z(mut self, z: &'a [f64]) -> StepInput<'a> {
        self.z = z;
        self
    }
    /// The same with the steering gain (1/s).
    #[must_use]
    pub const fn with_k_steer(mut self, k_steer: f64) -> StepInput<'a> {
        self.k_steer = k_steer;
        self
    }
    /// The same with another desired twist (the drive layer hands the controller its
    /// limited twist this way).
    #[must_use]
    pub const fn with_xdot(mut self, xdot: &'a [f64]) -> StepInput<'a> {
        self.xdot = xdot;
        self
    }
}

/// What a control step had to do besides the plain law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Damped least squares was active in some group (near-singular `QQᵀ` or `Q_C`).
    pub damped: bool,
    /// The rates were scaled down to respect the joint-rate limits.
    pub scaled: bool,
    /// The scale factor applied (1 when none).
    pub scale: f64,
    /// The result was not finite and was replaced by zero rates (non-finite inputs).
    pub degraded: bool,
    /// A rate that would have carried its joint across a position limit was reduced
    /// (`awr_core::kernels::keep_within_limits`), the other joints taking over what they
    /// could.
    pub limited: bool,
    /// Expected slip: `‖P Ẋ_db − Q q̇‖` of the commanded rates before scaling (the unit of
    /// `Ẋ`, m/s for planar robots). Zero when the twist is feasible; a skid-steer turning
    /// or a steered wheel not aligned yet shows here instead of being hidden. Reported by
    /// the inverse and steered families (0 for Schemes I/II, which solve exactly).
    pub residual: f64,
}

impl Default for StepReport {
    fn default() -> Self {
        StepReport {
            damped: false,
            scaled: false,
            scale: 1.0,
            degraded: false,
            limited: false,
            residual: 0.0,
        }
    }
}

/// Why a control step could not be taken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ControlError {
    /// The family does not apply to this robot (awr-kin's applicability check says why).
    NotApplicable(Family),
    /// A slice has the wrong length.
    Dim(DimError),
}

impl From<DimError> for ControlError {
    fn from(e: DimError) -> Self {
        ControlError::Dim(e)
    }
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::NotApplicable(family) => {
                write!(f, "{family} does not apply to this robot")
            }
            ControlError::Dim(e) => e.fmt(f),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ControlError {}

/// Runs control steps of the families a robot supports.
pub trait Controller {
    /// One step of `family`: writes every joint rate into `out` (one per joint).
    fn step_into(
        &self,
        family: Family,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError>;
}

/// The paper's two schemes as plain calls on any [`Controller`] (a convenience over
/// [`Controller::step_into`]).
pub trait Schemes: Controller {
    /// Scheme I: `eta_dot` are the posture joints' rates (in `Structure::posture` order);
    /// the other joints are solved. Writes all joint rates into `out`.
    fn scheme1_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        eta_dot: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let input = StepInput {
            eta_dot,
            ..StepInput::new(q, gamma, xdot)
        };
        self.step_into(Family::Scheme1, &input, out)
    }
    /// Scheme II: `z` is the null-space vector (`−∇V`, one entry per joint).
    fn scheme2_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        z: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let input = StepInput {
            z,
            ..StepInput::new(q, gamma, xdot)
        };
        self.step_into(Family::Scheme2, &input, out)
    }
}

impl<T: Controller + ?Sized> Schemes for T {}
