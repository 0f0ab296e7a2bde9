//! Joint accelerations for a chassis acceleration: the second-order constraints
//! `P V̇ + Ṗ V = Q q̈ + Q̇ q̇` (the time derivative of `P V = Q q̇`) solved for `q̈` by the least
//! squares of the inverse family — WPILib's `toSwerveModuleAccelerations`, for every robot
//! awr models, generated or interpreted (through [`ConstraintSystem::eval_dot_into`]).

use crate::generic::GenericController;
use awr_core::{ConstraintSystem, ControlError, check_len};
use nalgebra::{DMatrix, DVector};

/// The joint accelerations `q̈` that realise the chassis acceleration `vdot` at twist `v`,
/// with the joints at `q` moving at `qdot` (the rates that realise `v`, the inverse
/// family's, say) and the contact angles `gamma` changing at `gamma_dot` (spatial robots;
/// planar ones ignore both): `q̈ = Q⁺ (P V̇ + Ṗ V − Q̇ q̇)`, group by group as the inverse
/// family (`Q` is block-diagonal over the groups), damped near singularities. Returns `q̈`
/// and the residual `‖P V̇ + Ṗ V − Q q̈ − Q̇ q̇‖` (zero when the acceleration is feasible; a
/// skid-steer turning shows here as it does in the inverse family's report).
///
/// # Errors
///
/// [`ControlError::Dim`] when a length is wrong: `q` and `qdot` one value per joint,
/// `gamma` and `gamma_dot` one per wheel (spatial robots), `v` and `vdot` one per body-twist
/// component.
pub fn joint_accelerations(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    gamma: &[f64],
    qdot: &[f64],
    gamma_dot: &[f64],
    v: &[f64],
    vdot: &[f64],
) -> Result<(Vec<f64>, f64), ControlError> {
    let d = sys.dims();
    check_len("v", v.len(), d.body)?;
    check_len("vdot", vdot.len(), d.body)?;
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, gamma, &mut p, &mut qm)?;
    let (mut pd, mut qmd) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_dot_into(q, gamma, qdot, gamma_dot, &mut pd, &mut qmd)?;
    let m = |v: Vec<f64>, c: usize| DMatrix::from_vec(d.rows, c, v);
    let (p, qm, pd, qmd) = (
        m(p, d.body),
        m(qm, d.joints),
        m(pd, d.body),
        m(qmd, d.joints),
    );
    let rhs = &p * DVector::from_column_slice(vdot) + &pd * DVector::from_column_slice(v)
        - &qmd * DVector::from_column_slice(qdot);
    let mut qdd = vec![0.0; d.joints];
    for g in sys.structure().groups() {
        let t = DVector::from_fn(g.rows.len(), |i, _| rhs[g.rows[i]]);
        let (x, _, _) = GenericController::least_squares(&qm, g.rows, g.cols, &t);
        for (j, &c) in g.cols.iter().enumerate() {
            qdd[c] = x[j];
        }
    }
    let residual = (rhs - &qm * DVector::from_column_slice(&qdd)).norm();
    Ok((qdd, residual))
}
