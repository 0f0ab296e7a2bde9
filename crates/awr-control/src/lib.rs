//! awr-control: the paper's kinematic control (§4) for any AWR, working through
//! [`awr_core::ConstraintSystem`] so the same controllers run on generated and interpreted
//! models.
//!
//! - [`laws`]: error-space task laws, `ξ̇_d = K_ξ(ξ_r − ξ) + ξ̇_r`, `Ẋ_db = ᴮR_F ξ̇_d`,
//!   `η̇_d = K_η(η_r − η) + η̇_r` (Eq. 19, 20, 22).
//! - [`GenericController`]: Scheme I (posture rates prescribed, the rest solved from
//!   `P_C Ẋ = Q_C q̇_C`, Eq. 17–21) and Scheme II (`q̇ = Q# P Ẋ_db + (I − Q# Q) Z`,
//!   Eq. 23–24), group by group (`Q` is block-diagonal over groups of branches), with damped
//!   least squares near singularities ([`damping`]) and rate limits by uniform scaling;
//!   odometry by least squares with the slip residual.
//! - [`Pi`]: the per-joint PI velocity loop with anti-windup.
//! - [`solve_damped`]: the small damped solve generated code calls.
//!
//! Generated robot modules implement [`Controller`] with specialized, allocation-free steps.
#![warn(missing_docs)]

mod generic;
pub mod laws;
mod pi;
mod solve;

pub use generic::{GenericController, generic_config};
pub use pi::Pi;
pub use solve::{LAMBDA_MAX2, MU0, damping, scale_to_limits, solve_damped, solve_damped_dyn};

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
}

impl Default for StepReport {
    fn default() -> Self {
        StepReport {
            damped: false,
            scaled: false,
            scale: 1.0,
            degraded: false,
        }
    }
}

/// Why a control step could not be taken.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ControlError {
    /// The scheme does not apply to this robot (the message says why).
    #[error("{0}")]
    NotApplicable(String),
    /// A slice has the wrong length.
    #[error("{0}")]
    Dim(#[from] awr_core::DimError),
}

/// The end of every control step: non-finite rates become zeros (`degraded`), then all
/// rates are scaled by one factor to respect the limits.
pub fn finish_step(rates: &mut [f64], limits: &[f64], mut report: StepReport) -> StepReport {
    if !rates.iter().all(|x| x.is_finite()) {
        rates.iter_mut().for_each(|x| *x = 0.0);
        report.degraded = true;
        return report;
    }
    let (scaled, f) = scale_to_limits(rates, limits);
    report.scaled = scaled;
    report.scale = f;
    report
}

/// The two control schemes, for any robot.
pub trait Controller {
    /// Scheme I: `eta_dot` are the posture joints' rates (in [`awr_core::Structure::posture`]
    /// order); the other joints are solved. Writes all joint rates into `out`.
    fn scheme1_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        eta_dot: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError>;
    /// Scheme II: `z` is the null-space vector (`−∇V`, one entry per joint).
    fn scheme2_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        z: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError>;
}

/// `Z = −∇V` for `V = K Σ (η_i − η_i^d)²` (Eq. 24): `−2K(η_i − η_i^d)` on posture joints,
/// zero elsewhere.
pub fn posture_gradient(
    structure: &awr_core::Structure,
    q: &[f64],
    eta_target: &[f64],
    k: f64,
    z: &mut [f64],
) {
    z.iter_mut().for_each(|x| *x = 0.0);
    for (i, &c) in structure.posture.iter().enumerate() {
        if let (Some(qc), Some(t), Some(zc)) = (q.get(c), eta_target.get(i), z.get_mut(c)) {
            *zc = -2.0 * k * (qc - t);
        }
    }
}

/// Why Scheme I does not apply, if it does not: each group needs as many solved
/// (non-posture) joints as constraint rows, and a non-singular `Q_C` block. `q` is `Q`
/// (rows × joints, column-major) at a generic configuration.
pub fn check_scheme1(
    structure: &awr_core::Structure,
    rows: usize,
    q: &[f64],
) -> Result<(), String> {
    for (gi, g) in structure.groups.iter().enumerate() {
        let solved: Vec<usize> = g
            .cols
            .iter()
            .copied()
            .filter(|c| !structure.posture.contains(c))
            .collect();
        if solved.len() != g.rows.len() {
            return Err(format!(
                "Scheme I does not apply: group {} (rows {:?}) has {} constraint rows but {} non-posture joints; Q_C must be square (choose posture joints so that every branch group keeps exactly as many solved joints as rows)",
                gi + 1,
                g.rows,
                g.rows.len(),
                solved.len()
            ));
        }
        let b = nalgebra::DMatrix::from_fn(g.rows.len(), solved.len(), |i, j| {
            q[solved[j] * rows + g.rows[i]]
        });
        if !full_row_rank(&b) {
            return Err(format!(
                "Scheme I does not apply: Q_C of group {} is singular at a generic configuration",
                gi + 1
            ));
        }
    }
    Ok(())
}

/// Why Scheme II does not apply, if it does not: every group's `Q_g` needs full row rank
/// (`Q Qᵀ` invertible), i.e. the joints can absorb any body motion.
pub fn check_scheme2(
    structure: &awr_core::Structure,
    rows: usize,
    q: &[f64],
) -> Result<(), String> {
    for (gi, g) in structure.groups.iter().enumerate() {
        let b = nalgebra::DMatrix::from_fn(g.rows.len(), g.cols.len(), |i, j| {
            q[g.cols[j] * rows + g.rows[i]]
        });
        if !full_row_rank(&b) {
            return Err(format!(
                "Scheme II does not apply: Q of group {} ({} rows, {} joints) loses rank at a generic configuration, so QQᵀ is singular: those wheels cannot absorb every body motion (a nonholonomic constraint)",
                gi + 1,
                g.rows.len(),
                g.cols.len()
            ));
        }
    }
    Ok(())
}

fn full_row_rank(b: &nalgebra::DMatrix<f64>) -> bool {
    if b.nrows() > b.ncols() {
        return false;
    }
    let sv = b.clone().svd(false, false).singular_values;
    let max = sv.iter().fold(0.0f64, |a, &x| a.max(x));
    let min = sv.iter().fold(f64::INFINITY, |a, &x| a.min(x));
    max > 0.0 && min > 1e-9 * max
}
