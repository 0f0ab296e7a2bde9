//! The generic controllers: any [`ConstraintSystem`] at run time, dynamic matrices, group by
//! group — the same algorithm the generated steps specialise.

use crate::{
    ControlError, Controller, StepReport, check_scheme1, check_scheme2, finish_step,
    solve_damped_dyn,
};
use awr_core::{ConstraintSystem, Dims, Structure, check_len};
use nalgebra::{DMatrix, DVector};

/// Scheme I, Scheme II and odometry for any robot.
pub struct GenericController<'a> {
    sys: &'a dyn ConstraintSystem,
    dims: Dims,
    structure: Structure,
    scheme1: Result<(), String>,
    scheme2: Result<(), String>,
}

/// A fixed, generic test configuration for applicability checks (irrational-ish values so
/// no accidental symmetry makes a generic matrix singular). Contact angles are 0.1.
pub fn generic_config(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.3 + 0.7 * ((i as f64 + 1.0) * 0.618_033_988_75).fract())
        .collect()
}

impl<'a> GenericController<'a> {
    /// Prepare the controllers of a robot (checks which schemes apply).
    pub fn new(sys: &'a dyn ConstraintSystem) -> Self {
        let dims = sys.dims();
        let structure = sys.structure();
        let (mut p, mut q) = (
            vec![0.0; dims.rows * dims.body],
            vec![0.0; dims.rows * dims.joints],
        );
        let ok = sys
            .eval_into(
                &generic_config(dims.joints),
                &vec![0.1; dims.wheels],
                &mut p,
                &mut q,
            )
            .is_ok();
        let (scheme1, scheme2) = if ok {
            (
                check_scheme1(&structure, dims.rows, &q),
                check_scheme2(&structure, dims.rows, &q),
            )
        } else {
            (
                Err("the model could not be evaluated".into()),
                Err("the model could not be evaluated".into()),
            )
        };
        GenericController {
            sys,
            dims,
            structure,
            scheme1,
            scheme2,
        }
    }
    /// The block structure used.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }
    /// Whether Scheme I applies (and why not).
    pub fn scheme1_applies(&self) -> Result<(), String> {
        self.scheme1.clone()
    }
    /// Whether Scheme II applies (and why not).
    pub fn scheme2_applies(&self) -> Result<(), String> {
        self.scheme2.clone()
    }

    fn matrices(
        &self,
        q: &[f64],
        gamma: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
        let d = self.dims;
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        self.sys.eval_into(q, gamma, &mut p, &mut qm)?;
        Ok((
            DMatrix::from_vec(d.rows, d.body, p),
            DMatrix::from_vec(d.rows, d.joints, qm),
        ))
    }

    fn finish(&self, out: &mut [f64], report: StepReport) -> StepReport {
        finish_step(out, &self.structure.rate_limits, report)
    }

    /// Odometry: the body twist that best explains measured joint rates, by least squares on
    /// `P V = Q q̇` (damped as the controllers are), and the slip residual `‖P V − Q q̇‖`.
    pub fn odometry(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
    ) -> Result<(Vec<f64>, f64), ControlError> {
        check_len("qdot", qdot.len(), self.dims.joints)?;
        let (p, qm) = self.matrices(q, gamma)?;
        let rhs = &qm * DVector::from_column_slice(qdot);
        let (v, _) = solve_damped_dyn(&(p.transpose() * &p), &(p.transpose() * &rhs));
        let residual = (&p * &v - rhs).norm();
        Ok((v.iter().copied().collect(), residual))
    }
}

impl Controller for GenericController<'_> {
    fn scheme1_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        eta_dot: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        self.scheme1.clone().map_err(ControlError::NotApplicable)?;
        check_len("xdot", xdot.len(), self.dims.body)?;
        check_len("eta_dot", eta_dot.len(), self.structure.posture.len())?;
        check_len("out", out.len(), self.dims.joints)?;
        let (p, qm) = self.matrices(q, gamma)?;
        let xd = DVector::from_column_slice(xdot);
        out.iter_mut().for_each(|x| *x = 0.0);
        for (i, &c) in self.structure.posture.iter().enumerate() {
            out[c] = eta_dot[i];
        }
        let mut report = StepReport::default();
        for g in &self.structure.groups {
            let solved: Vec<usize> = g
                .cols
                .iter()
                .copied()
                .filter(|c| !self.structure.posture.contains(c))
                .collect();
            let posture: Vec<usize> = g
                .cols
                .iter()
                .copied()
                .filter(|c| self.structure.posture.contains(c))
                .collect();
            let pg = DMatrix::from_fn(g.rows.len(), self.dims.body, |i, j| p[(g.rows[i], j)]);
            let qh = DMatrix::from_fn(g.rows.len(), posture.len(), |i, j| {
                qm[(g.rows[i], posture[j])]
            });
            let eh = DVector::from_fn(posture.len(), |j, _| out[posture[j]]);
            let rhs = &pg * &xd - &qh * eh;
            let b = DMatrix::from_fn(g.rows.len(), solved.len(), |i, j| {
                qm[(g.rows[i], solved[j])]
            });
            let (y, damped) = solve_damped_dyn(&(&b * b.transpose()), &rhs);
            let x = b.transpose() * y;
            for (j, &c) in solved.iter().enumerate() {
                out[c] = x[j];
            }
            report.damped |= damped;
        }
        Ok(self.finish(out, report))
    }

    fn scheme2_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        xdot: &[f64],
        z: &[f64],
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        self.scheme2.clone().map_err(ControlError::NotApplicable)?;
        check_len("xdot", xdot.len(), self.dims.body)?;
        check_len("z", z.len(), self.dims.joints)?;
        check_len("out", out.len(), self.dims.joints)?;
        let (p, qm) = self.matrices(q, gamma)?;
        let xd = DVector::from_column_slice(xdot);
        out.copy_from_slice(z);
        let mut report = StepReport::default();
        // q̇ = Z + Q#(P Ẋ − Q Z), group by group (Eq. 23 rearranged).
        for g in &self.structure.groups {
            let pg = DMatrix::from_fn(g.rows.len(), self.dims.body, |i, j| p[(g.rows[i], j)]);
            let qg = DMatrix::from_fn(g.rows.len(), g.cols.len(), |i, j| {
                qm[(g.rows[i], g.cols[j])]
            });
            let zg = DVector::from_fn(g.cols.len(), |j, _| z[g.cols[j]]);
            let r = &pg * &xd - &qg * zg;
            let (y, damped) = solve_damped_dyn(&(&qg * qg.transpose()), &r);
            let dq = qg.transpose() * y;
            for (j, &c) in g.cols.iter().enumerate() {
                out[c] += dq[j];
            }
            report.damped |= damped;
        }
        Ok(self.finish(out, report))
    }
}
