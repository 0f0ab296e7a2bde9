//! The drives' PI velocity loops: one per joint, `u = q̇_cmd + K_p e + K_i ∫e` with
//! `e = q̇_cmd − q̇` (the paper's nine PI loops, one per actuator), and what their integrals
//! may integrate on a robot whose drives act on one rigid chassis through the ground.
//!
//! An actuation-redundant robot (more drives than the chassis has degrees of freedom: a
//! PR2's eight caster wheels and four caster rotations for three) can be commanded rates no
//! rigid motion of its chassis realises: a command that is not exactly consistent with the
//! measured configuration. The part of the rate error `e` in the row space of
//! `M = (I − P P⁺) Q` (the *fighting* directions: the joint-rate directions no motion the
//! rolling constraints allow has a component in) can then never be removed by moving; an
//! integral of it grows without bound and pushes the drives against each other through the
//! ground until they sit at their effort limits. With `actuator.integrate: allowed` the
//! integrals integrate only the *allowed* part of `e` (its projection on the null space of
//! `M`), and the proportional term acts on all of `e`. It is not the default: on the PR2 on
//! rapier it was measured worse than integrating all of `e` (docs/simulation.md), because
//! the casters' steering errors then persist and the commands grow less consistent.
//!
//! With `actuator.effort_anti_windup: true` (physical plants; off by default, as it made the
//! paper run's Scheme II on rapier slightly worse), per drive, at its effort limit (a torque
//! at [`EFFORT_HOLD`] of it or more) the integral stops growing in the
//! direction the torque is limited in (conditional integration, as [`Pi`] does at the rate
//! limit) and an integral that pushes the drive into the limit decays with the loop's
//! integral time `K_p / K_i` (back-calculation): a drive that cannot give more torque does
//! not wind up.

use crate::scenario::{Integrate, Scenario};
use crate::sim::SimError;
use awr_control::Pi;
use awr_core::ConstraintSystem;
use nalgebra::{DMatrix, DVector};

/// A drive torque at this fraction of its effort limit is at the limit (the integral of its
/// loop stops growing towards it).
pub const EFFORT_HOLD: f64 = 0.95;

/// An orthonormal basis (the rows) of the fighting directions at `q`: the row space of
/// `M = (I − P P⁺) Q`, the joint-rate directions orthogonal to every joint motion the
/// rolling constraints allow (some body twist `V` with `P V = Q q̇`). Zero rows when every
/// joint motion is allowed.
pub fn fighting_directions(
    sys: &dyn ConstraintSystem,
    q: &[f64],
) -> Result<DMatrix<f64>, SimError> {
    fighting_rows(sys, q, |m_max, _| 1e-9 * m_max.max(1e-300))
}

/// [`fighting_directions`] whose singular value in `M` is above `relative` times the
/// largest column norm of `Q` (the fastest a unit rate of one joint moves a contact): the
/// directions in which the contacts would slide at least that much. The others are allowed,
/// or nearly: the effort allocation uses 0.1, so that a configuration a little off a
/// consistent one (steering angles lagging their commands) still allows the motion it is
/// close to, and a robot with no fighting direction (`M` zero up to rounding) has none.
pub fn fighting_directions_above(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    relative: f64,
) -> Result<DMatrix<f64>, SimError> {
    fighting_rows(sys, q, |_, q_max| relative * q_max)
}

/// The fighting directions whose singular value in `M` is above `tol(σ_max(M), the largest
/// column norm of Q)`.
fn fighting_rows(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    tol: impl Fn(f64, f64) -> f64,
) -> Result<DMatrix<f64>, SimError> {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, &[], &mut p, &mut qm)?;
    let p = DMatrix::from_vec(d.rows, d.body, p);
    let qm = DMatrix::from_vec(d.rows, d.joints, qm);
    let svd_p = p.clone().svd(true, true);
    let tol_p = 1e-10 * svd_p.singular_values.max().max(1.0);
    let pinv = svd_p
        .pseudo_inverse(tol_p)
        .map_err(|e| SimError::Plant(format!("pseudo-inverse of P: {e}")))?;
    let q_max = qm.column_iter().map(|c| c.norm()).fold(0.0, f64::max);
    let m = (DMatrix::identity(d.rows, d.rows) - &p * pinv) * qm;
    let svd = m.svd(false, true);
    let vt = svd
        .v_t
        .as_ref()
        .ok_or_else(|| SimError::Plant("SVD without V".into()))?;
    let tol = tol(svd.singular_values.max(), q_max);
    let rows: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > tol)
        .collect();
    Ok(DMatrix::from_fn(rows.len(), d.joints, |i, j| {
        vt[(rows[i], j)]
    }))
}

/// The PI velocity loops of all joints (see the module doc).
#[derive(Debug, Clone)]
pub struct DriveLoops {
    pis: Vec<Pi>,
    /// Integrate only the allowed part of the rate error.
    allowed: bool,
    /// Hold a drive's integral at its effort limit.
    effort_hold: bool,
}

impl DriveLoops {
    /// The loops of joints with rate limits `rate_limits` (their outputs' limits) under the
    /// scenario's `actuator` gains and choices (`integrate`, `effort_anti_windup`).
    pub fn new(sc: &Scenario, rate_limits: &[f64]) -> DriveLoops {
        let a = &sc.actuator;
        DriveLoops {
            pis: rate_limits
                .iter()
                .map(|&l| Pi::new(a.kp, a.ki, l))
                .collect(),
            allowed: a.integrate == Integrate::Allowed,
            effort_hold: a.effort_anti_windup,
        }
    }

    /// Write a change `du` of the drive inputs made after [`Self::step`] (the effort
    /// allocation's, [`crate::allocation`]) back into the integrals, `∫e += du / K_i`, so the
    /// next step starts from the inputs that were applied (a loop without integral gain
    /// keeps its state).
    pub fn absorb(&mut self, du: &[f64]) {
        for (pi, d) in self.pis.iter_mut().zip(du) {
            if pi.ki > 0.0 {
                pi.integral += d / pi.ki;
            }
        }
    }

    /// The integral states (one per joint).
    pub fn integrals(&self) -> Vec<f64> {
        self.pis.iter().map(|p| p.integral).collect()
    }

    /// One control step of `dt`: the drive inputs for the command `cmd` at the measured
    /// joint values `q` and rates `v`, clamped to the rate limits. `torque` are the drives'
    /// torques at the sample and `efforts` their effort limits (both empty on a plant
    /// without torques: no hold).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        sys: &dyn ConstraintSystem,
        q: &[f64],
        cmd: &[f64],
        v: &[f64],
        torque: &[f64],
        efforts: &[f64],
        dt: f64,
    ) -> Result<Vec<f64>, SimError> {
        let e: Vec<f64> = cmd.iter().zip(v).map(|(c, v)| c - v).collect();
        let e_int = if self.allowed {
            let f = fighting_directions(sys, q)?;
            let ev = DVector::from_column_slice(&e);
            let fight = f.transpose() * (&f * &ev);
            (ev - fight).as_slice().to_vec()
        } else {
            e.clone()
        };
        Ok((0..cmd.len())
            .map(|j| {
                let pi = &mut self.pis[j];
                // The torque's direction when the drive is at its effort limit.
                let at_limit = match (torque.get(j), efforts.get(j)) {
                    (Some(&t), Some(&l))
                        if self.effort_hold
                            && l.is_finite()
                            && l > 0.0
                            && t.abs() >= EFFORT_HOLD * l =>
                    {
                        Some(t.signum())
                    }
                    _ => None,
                };
                // Back-calculation: an integral that pushes the drive into its limit
                // decays with the loop's integral time `K_p / K_i`.
                if let Some(sign) = at_limit
                    && pi.integral.signum() == sign
                    && pi.ki > 0.0
                {
                    pi.integral *= (1.0 - dt * pi.ki / pi.kp.max(pi.ki * dt)).max(0.0);
                }
                let hold = at_limit.is_some_and(|sign| sign == e_int[j].signum());
                (cmd[j] + pi.step_parts(e[j], e_int[j], dt, hold)).clamp(-pi.u_max, pi.u_max)
            })
            .collect())
    }
}
