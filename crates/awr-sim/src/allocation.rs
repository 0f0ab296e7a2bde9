//! Effort-aware allocation of the drives' commands (`actuator.allocation: effort`).
//!
//! On an actuation-redundant robot (more drives than the chassis has degrees of freedom:
//! the PR2's eight caster wheels and four caster rotations for three) the drive torques are
//! not fixed by the motion: a torque in the row space of `M = (I − P P⁺) Q` (the *fighting*
//! directions of [`crate::loops::fighting_directions`]) is held by internal contact forces
//! (`τ = Qᵀ f` with `Pᵀ f = 0`: no net force or moment on the chassis) and moves nothing
//! the rolling constraints allow. Which joints' torques such an internal load couples is
//! read from the constraint rows: for a PR2 caster, the torque turning the caster can come
//! from its rotation drive or from the differential of its two wheels' drives, the ground
//! closing the loop.
//!
//! The allocation uses that freedom. At each control step the drives' demand is predicted
//! from the drive law `τ = K_d (u − q̇)` (`K_d` the plant's drive gains, `u` the PI loops'
//! output, `q̇` the measured rates), and an internal torque `Δτ = G β` (`G` a basis of the
//! fighting torques the drives can give: zero on joints without a drive) is added that
//! minimises `Σ_j (τ_j / effort_j)²` — each drive's share of its effort, so a weak
//! steering drive hands its load to the wheels' differential. The motion the drives ask
//! for (the torque's part on every allowed motion) is unchanged. The inputs become
//! `u + Δτ / K_d`, and the change is written back into the loops' integrals
//! ([`crate::loops::DriveLoops::absorb`]) so they do not wind the removed load up again.
//! A plant without torques (the kinematic plant: no gains, no efforts) is left alone.

use crate::loops::{DriveLoops, fighting_directions_above};
use crate::scenario::Allocation;
use crate::sim::SimError;
use awr_core::ConstraintSystem;
use nalgebra::{DMatrix, DVector};

/// A direction of `M = (I − P P⁺) Q` whose singular value is below this fraction of the
/// largest is (nearly) an allowed motion and gets no internal torque. On the PR2 the
/// internal directions have singular values of 0.05–0.10 m/rad against 0.10 at most, while
/// the motion a chassis with its casters 0.01 rad off their consistent angles is close to
/// has 2·10⁻⁴: with an exact null space every motion of a robot whose steering lags is
/// "fighting", and its driving torque would be taken away.
pub const NEARLY_ALLOWED: f64 = 0.1;

/// The change of the drive inputs `u` (one per joint) that moves the drives' predicted
/// torques `K_d (u − v)` by an internal torque minimising `Σ (τ_j / effort_j)²`, at the
/// measured joint values `q` and rates `v`. `kd` are the drive gains and `efforts` the
/// effort limits (per joint; a joint with `K_d = 0` or no finite positive effort has no
/// drive the allocation can load). `None` when there is nothing to allocate: no torques on
/// this plant, or no internal torque the drives can give.
#[allow(clippy::too_many_arguments)]
pub fn reallocation(
    sys: &dyn ConstraintSystem,
    mode: Allocation,
    q: &[f64],
    cmd: &[f64],
    u: &[f64],
    v: &[f64],
    kd: &[f64],
    efforts: &[f64],
) -> Result<Option<Vec<f64>>, SimError> {
    let n = u.len();
    if kd.len() != n || efforts.len() != n || v.len() != n {
        return Ok(None);
    }
    let drive = |j: usize| kd[j] > 0.0 && efforts[j].is_finite() && efforts[j] > 0.0;
    if !(0..n).any(drive) {
        return Ok(None);
    }
    let tau = DVector::from_fn(n, |j, _| if drive(j) { kd[j] * (u[j] - v[j]) } else { 0.0 });
    if mode == Allocation::None {
        return Ok(None);
    }
    let f = fighting_directions_above(sys, q, NEARLY_ALLOWED)?;
    // A command with a fighting part asks the contacts to slide (a skid-steer's turn): its
    // internal torques then do work through the slip, and are left as they are.
    let c = DVector::from_column_slice(cmd);
    if f.nrows() == 0 || (&f * &c).norm() > NEARLY_ALLOWED * c.norm() {
        return Ok(None);
    }
    let g = match internal_torques(&f, &(0..n).map(drive).collect::<Vec<_>>()) {
        Some(g) => g,
        None => return Ok(None),
    };
    // Weighted least squares: minimise ‖W (τ + G β)‖, W = diag(1 / effort).
    let w: Vec<f64> = (0..n)
        .map(|j| if drive(j) { 1.0 / efforts[j] } else { 0.0 })
        .collect();
    let a = DMatrix::from_fn(n, g.ncols(), |i, k| w[i] * g[(i, k)]);
    let b = DVector::from_fn(n, |i, _| w[i] * tau[i]);
    let svd = a.svd(true, true);
    let tol = 1e-10 * svd.singular_values.max().max(1e-300);
    let beta = svd
        .solve(&(-b), tol)
        .map_err(|e| SimError::Plant(format!("effort allocation: {e}")))?;
    let dtau = &g * beta;
    Ok(Some(
        (0..n)
            .map(|j| if drive(j) { dtau[j] / kd[j] } else { 0.0 })
            .collect(),
    ))
}

/// Allocate the drive inputs `u` in place ([`reallocation`], each input kept within its
/// rate limit) and write the change back into the loops' integrals.
#[allow(clippy::too_many_arguments)]
pub fn apply(
    loops: &mut DriveLoops,
    sys: &dyn ConstraintSystem,
    mode: Allocation,
    q: &[f64],
    cmd: &[f64],
    v: &[f64],
    kd: &[f64],
    efforts: &[f64],
    rate_limits: &[f64],
    u: &mut [f64],
) -> Result<(), SimError> {
    if let Some(du) = reallocation(sys, mode, q, cmd, u, v, kd, efforts)? {
        let applied: Vec<f64> = (0..u.len())
            .map(|j| {
                let limit = rate_limits.get(j).copied().unwrap_or(f64::INFINITY);
                let new = (u[j] + du[j]).clamp(-limit, limit);
                let d = new - u[j];
                u[j] = new;
                d
            })
            .collect();
        loops.absorb(&applied);
    }
    Ok(())
}

/// A basis (the columns) of the internal torques the drives can give: the combinations
/// `Fᵀ α` of the fighting directions `f` (rows) that are zero on every joint without a
/// drive. `None` when there is none.
fn internal_torques(f: &DMatrix<f64>, drive: &[bool]) -> Option<DMatrix<f64>> {
    let k = f.nrows();
    if k == 0 {
        return None;
    }
    let passive: Vec<usize> = (0..drive.len()).filter(|&j| !drive[j]).collect();
    // α in the null space of the passive joints' columns of F (transposed).
    let alpha = if passive.is_empty() {
        DMatrix::identity(k, k)
    } else {
        let fp = DMatrix::from_fn(passive.len(), k, |i, a| f[(a, passive[i])]);
        let svd = fp.svd(false, true);
        let vt = svd.v_t?;
        let tol = 1e-9 * svd.singular_values.max().max(1e-300);
        let rank = svd.singular_values.iter().filter(|&&s| s > tol).count();
        // The rows of Vᵀ past the rank span the null space (Vᵀ is k × k when np ≥ k, else
        // only np rows are returned: complete the basis).
        let full = complete_rows(&vt, k);
        if rank >= k {
            return None;
        }
        DMatrix::from_fn(k, k - rank, |a, c| full[(rank + c, a)])
    };
    Some(f.transpose() * alpha)
}

/// `vt`'s orthonormal rows completed to an orthonormal basis of ℝᵏ (rows), by Gram–Schmidt
/// on the unit vectors.
fn complete_rows(vt: &DMatrix<f64>, k: usize) -> DMatrix<f64> {
    let mut rows: Vec<DVector<f64>> = (0..vt.nrows()).map(|i| vt.row(i).transpose()).collect();
    for e in 0..k {
        if rows.len() == k {
            break;
        }
        let mut x = DVector::from_fn(k, |i, _| if i == e { 1.0 } else { 0.0 });
        for r in &rows {
            x -= r * r.dot(&x);
        }
        let norm = x.norm();
        if norm > 1e-6 {
            rows.push(x / norm);
        }
    }
    DMatrix::from_fn(rows.len(), k, |i, j| rows[i][j])
}
