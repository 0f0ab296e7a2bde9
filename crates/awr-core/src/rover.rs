//! The spatial rover step: the wheel rates of a spatial robot with passive suspension
//! (rockers, bogies) on rough ground, from its spatial `P(q, γ)`, `Q(q, γ)` with the contact
//! angles γ where the wheels touch.
//!
//! The columns of `Q` split by role ([`Suspension`]): drive wheels, steering joints (their
//! rates given, as the rover loop's flat-ground Ackermann steering sets them) and passive
//! suspension joints, which the terrain moves. The task fixes the chassis' `(v_x, v_y, ω_z)`;
//! the wheel rates are solved together with the passive rates and the chassis' free
//! `(v_z, ω_x, ω_y)` — the motion the terrain allows — from
//!
//! ```text
//! Q_w q̇_w + Q_p q̇_p − P_free Ẋ_free = P_task Ẋ_task − Q_s q̇_s
//! ```
//!
//! least norm among the exact solutions (the pseudo-inverse, singular values below
//! [`RANK_TOL`] times the Frobenius norm dropped). Two rockers on the chassis with parallel
//! axes are a differential: its row `q̇_l + s q̇_r = 0` sits below the contacts' rows, else
//! the chassis pitch is free.
//!
//! [`spatial_rover_system`] builds that system and [`spatial_rover_finish`] writes the
//! joint rates from its solution, for any nalgebra storage: generated modules call them
//! with static sizes (no allocation; `…::rover_step`, the [`SpatialRover`] impl) and
//! awr-control's `GenericRover` with dynamic ones, so both solve the same system in the
//! same order of operations.

use crate::{ControlError, StepReport};
use nalgebra::{Dim, Matrix, RawStorage, RawStorageMut, U1};

/// Singular values of the spatial rover system below `RANK_TOL` times its Frobenius norm
/// are dropped by the pseudo-inverse.
pub const RANK_TOL: f64 = 1e-6;

/// A spatial robot's columns (assembled order) by role in the spatial rover step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension<'a> {
    /// The drive wheels' columns, wheel order: the rates the step solves.
    pub wheels: &'a [usize],
    /// Steering joints (turning about the chassis z at the reference configuration): their
    /// rates are the step's input.
    pub steering: &'a [usize],
    /// Every other joint: passive suspension that the terrain moves (never commanded).
    pub passive: &'a [usize],
    /// The differential: two passive columns on the chassis with parallel axes (the
    /// rockers) and the sign `s` of their axes' dot product; the row `q̇_l + s q̇_r = 0`.
    pub differential: Option<(usize, usize, f64)>,
}

impl Suspension<'_> {
    /// The differential by the rockers' places in [`Suspension::passive`] (`None` without
    /// one, or with a rocker that is not passive).
    #[must_use]
    pub fn differential_places(&self) -> Option<(usize, usize, f64)> {
        let (l, r, s) = self.differential?;
        let place = |c: usize| self.passive.iter().position(|&p| p == c);
        Some((place(l)?, place(r)?, s))
    }
    /// Rows of the system for `constraint_rows` rows of `P`, `Q`: those, and the
    /// differential's.
    #[must_use]
    pub fn rows(&self, constraint_rows: usize) -> usize {
        constraint_rows + usize::from(self.differential_places().is_some())
    }
    /// Unknowns of the system: the wheel rates, the chassis' `(v_z, ω_x, ω_y)` and the
    /// passive rates, in that order.
    #[must_use]
    pub fn unknowns(&self) -> usize {
        self.wheels.len() + 3 + self.passive.len()
    }
}

/// What a spatial rover step gets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoverInput<'a> {
    /// Joint values, assembled order.
    pub q: &'a [f64],
    /// Contact angles, one per wheel.
    pub gamma: &'a [f64],
    /// The task: the chassis' `(v_x, v_y, ω_z)` (body frame; m/s, rad/s).
    pub task: [f64; 3],
    /// Joint rates, one per joint, of which the steering columns' are read (the steering
    /// the caller chose); the others are ignored.
    pub steering_rates: &'a [f64],
}

/// Runs spatial rover steps (a generated module of a spatial robot, awr-control's
/// `GenericRover` for any `ConstraintSystem`).
pub trait SpatialRover {
    /// The columns by role.
    fn suspension(&self) -> Suspension<'_>;
    /// One step: writes every joint rate into `out` (one per joint) — the wheels' solved,
    /// the steering joints' as given, the passive joints' zero. The report's `residual` is
    /// `‖M x − b‖` of the system's solution (0 when the task is exactly feasible).
    fn spatial_step_into(
        &self,
        input: &RoverInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError>;
}

/// Fill the spatial rover system `m x = b` from `P` (`p`, rows × 6) and `Q` (`qm`, rows ×
/// joints): columns of `m` are the wheels' `Q`, the free chassis components' `−P`
/// (`v_z, ω_x, ω_y`), the passive joints' `Q`; the differential's row below the contacts'.
/// `m` and `b` must be `s.rows(rows) × s.unknowns()` and `s.rows(rows)` long and zero.
pub fn spatial_rover_system<R, C1, S1, C2, S2, R3, C3, S3, S4>(
    p: &Matrix<f64, R, C1, S1>,
    qm: &Matrix<f64, R, C2, S2>,
    s: &Suspension<'_>,
    input: &RoverInput<'_>,
    m: &mut Matrix<f64, R3, C3, S3>,
    b: &mut Matrix<f64, R3, U1, S4>,
) where
    R: Dim,
    C1: Dim,
    C2: Dim,
    R3: Dim,
    C3: Dim,
    S1: RawStorage<f64, R, C1>,
    S2: RawStorage<f64, R, C2>,
    S3: RawStorageMut<f64, R3, C3>,
    S4: RawStorageMut<f64, R3, U1>,
{
    let (na, rows) = (s.wheels.len(), p.nrows());
    if let Some((l, r, sign)) = s.differential_places() {
        m[(rows, na + 3 + l)] = 1.0;
        m[(rows, na + 3 + r)] = sign;
    }
    for i in 0..rows {
        for (j, &c) in s.wheels.iter().enumerate() {
            m[(i, j)] = qm[(i, c)];
        }
        for (j, &c) in [2usize, 3, 4].iter().enumerate() {
            m[(i, na + j)] = -p[(i, c)];
        }
        for (j, &c) in s.passive.iter().enumerate() {
            m[(i, na + 3 + j)] = qm[(i, c)];
        }
    }
    let [v, vy, wz] = input.task;
    for i in 0..rows {
        b[i] = p[(i, 0)] * v + p[(i, 1)] * vy + p[(i, 5)] * wz
            - s.steering
                .iter()
                .map(|&c| qm[(i, c)] * input.steering_rates[c])
                .sum::<f64>();
    }
}

/// The joint rates from the solution `x` of the system [`spatial_rover_system`] filled:
/// the wheels' from `x`, the steering joints' from the input, every other joint's zero;
/// the report with the residual `‖m x − b‖`.
pub fn spatial_rover_finish<R3, C3, S3, S4, S5>(
    s: &Suspension<'_>,
    input: &RoverInput<'_>,
    m: &Matrix<f64, R3, C3, S3>,
    b: &Matrix<f64, R3, U1, S4>,
    x: &Matrix<f64, C3, U1, S5>,
    out: &mut [f64],
) -> StepReport
where
    R3: Dim,
    C3: Dim,
    S3: RawStorage<f64, R3, C3>,
    S4: RawStorage<f64, R3, U1>,
    S5: RawStorage<f64, C3, U1>,
{
    out.fill(0.0);
    for &c in s.steering {
        out[c] = input.steering_rates[c];
    }
    for (j, &c) in s.wheels.iter().enumerate() {
        out[c] = x[j];
    }
    let mut res2 = 0.0;
    for i in 0..m.nrows() {
        let mut e = -b[i];
        for j in 0..m.ncols() {
            e += m[(i, j)] * x[j];
        }
        res2 += e * e;
    }
    StepReport {
        residual: crate::sqrt(res2),
        ..StepReport::default()
    }
}

/// Check a spatial rover step's slices: `q` and `steering_rates` one per joint, `gamma` one
/// per wheel, `out` one per joint.
pub fn check_input(
    input: &RoverInput<'_>,
    out: &[f64],
    joints: usize,
    wheels: usize,
) -> Result<(), ControlError> {
    crate::check_len("q", input.q.len(), joints)?;
    crate::check_len("gamma", input.gamma.len(), wheels)?;
    crate::check_len("steering_rates", input.steering_rates.len(), joints)?;
    crate::check_len("out", out.len(), joints)?;
    Ok(())
}
