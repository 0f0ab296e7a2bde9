//! The generic controllers: any [`ConstraintSystem`] at run time, dynamic matrices, group by
//! group — the same algorithms the generated steps specialise, on the same kernels.

use crate::solve_damped_dyn;
use awr_core::kernels::{
    LIMIT_GAIN, crosses_limits, finish_step_actuated, steering_error, steering_feedforward,
};
use awr_core::{
    ConstraintSystem, ControlError, Controller, Dims, Family, StepInput, StepReport, check_len,
};
use nalgebra::{DMatrix, DVector};

/// Every controller family the robot's structure admits, for any robot.
pub struct GenericController<'a> {
    sys: &'a dyn ConstraintSystem,
    dims: Dims,
}

/// `P` and `Q` of a system at `q`, `gamma` as dynamic matrices.
fn matrices(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    gamma: &[f64],
) -> Result<(DMatrix<f64>, DMatrix<f64>), ControlError> {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, gamma, &mut p, &mut qm)?;
    Ok((
        DMatrix::from_vec(d.rows, d.body, p),
        DMatrix::from_vec(d.rows, d.joints, qm),
    ))
}

/// The body twist that best explains joint rates `qdot`: least squares on `P V = Q q̇`
/// (damped as the controllers are), and the slip residual `‖P V − Q q̇‖`. Odometry, and the
/// chassis motion of the kinematic simulator.
pub fn twist_from_rates(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    gamma: &[f64],
    qdot: &[f64],
) -> Result<(Vec<f64>, f64), ControlError> {
    check_len("qdot", qdot.len(), sys.dims().joints)?;
    let (p, qm) = matrices(sys, q, gamma)?;
    let rhs = &qm * DVector::from_column_slice(qdot);
    let (v, _) = solve_damped_dyn(&(p.transpose() * &p), &(p.transpose() * &rhs));
    let residual = (&p * &v - rhs).norm();
    Ok((v.iter().copied().collect(), residual))
}

/// awr-core's `kernels::keep_within_limits` for dynamic matrices: every rate outside the
/// position-limit bounds (`LIMIT_GAIN` times the distance to the limit) reduced to its
/// bound and held, the change taken over by the free joints (least norm, damped), pass by
/// pass, then a last reduction. Returns whether some joint was held.
pub fn keep_within_limits_dyn(
    qdot: &mut [f64],
    q: &[f64],
    qm: &DMatrix<f64>,
    lower: &[f64],
    upper: &[f64],
) -> bool {
    let n = qdot.len();
    let mut held = vec![false; n];
    let mut any = false;
    for pass in 0..=n {
        let mut delta = DVector::zeros(n);
        let mut new = false;
        for j in 0..n {
            let (lo, hi) = (
                (lower[j] - q[j]) * LIMIT_GAIN,
                (upper[j] - q[j]) * LIMIT_GAIN,
            );
            let (over, under) = (qdot[j] - hi > 0.0, lo - qdot[j] > 0.0);
            let target = if over {
                hi
            } else if under {
                lo
            } else {
                qdot[j]
            };
            delta[j] = target - qdot[j];
            qdot[j] = target;
            held[j] |= over || under;
            new |= over || under;
        }
        any |= new;
        if pass == n || !new {
            break;
        }
        let qw = DMatrix::from_fn(qm.nrows(), n, |i, j| if held[j] { 0.0 } else { qm[(i, j)] });
        // Scaled to a unit diagonal, as the kernel.
        let a = &qw * qm.transpose();
        let r = qm * delta;
        let k = a.nrows();
        let top = (0..k).fold(
            0.0,
            |m: f64, i| if a[(i, i)] - m > 0.0 { a[(i, i)] } else { m },
        );
        let live: Vec<bool> = (0..k).map(|i| a[(i, i)] - top * 1e-12 > 0.0).collect();
        let sc: Vec<f64> = (0..k)
            .map(|i| if live[i] { a[(i, i)].sqrt() } else { 1.0 })
            .collect();
        let a = DMatrix::from_fn(k, k, |i, j| match (live[i], live[j]) {
            (true, true) => a[(i, j)] / (sc[i] * sc[j]),
            (false, _) if i == j => 1.0,
            _ => 0.0,
        });
        let r = DVector::from_fn(k, |i, _| if live[i] { r[i] / sc[i] } else { 0.0 });
        let (y, _) = solve_damped_dyn(&a, &r);
        let y = DVector::from_fn(k, |i, _| y[i] / sc[i]);
        let d = qw.transpose() * y;
        for j in 0..n {
            qdot[j] -= d[j];
        }
    }
    any
}

impl<'a> GenericController<'a> {
    /// The controllers of a robot.
    pub fn new(sys: &'a dyn ConstraintSystem) -> Self {
        GenericController {
            sys,
            dims: sys.dims(),
        }
    }

    /// The robot's block structure.
    pub fn structure(&self) -> awr_core::Structure<'_> {
        self.sys.structure()
    }

    /// Odometry: [`twist_from_rates`] of this robot.
    pub fn odometry(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
    ) -> Result<(Vec<f64>, f64), ControlError> {
        twist_from_rates(self.sys, q, gamma, qdot)
    }

    /// The end of every family's step: the position limits kept (the redundancy taking over
    /// what a held joint no longer does), passive joints not commanded, the rate limits.
    fn finish(
        &self,
        qm: &DMatrix<f64>,
        q: &[f64],
        out: &mut [f64],
        mut report: StepReport,
    ) -> StepReport {
        let st = self.sys.structure();
        if crosses_limits(out, q, st.lower_limits, st.upper_limits) {
            report.limited = keep_within_limits_dyn(out, q, qm, st.lower_limits, st.upper_limits);
        }
        finish_step_actuated(out, st.rate_limits, st.actuated, report)
    }

    fn scheme1(
        &self,
        p: &DMatrix<f64>,
        qm: &DMatrix<f64>,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let st = self.sys.structure();
        check_len("eta_dot", input.eta_dot.len(), st.posture.len())?;
        let xd = DVector::from_column_slice(input.xdot);
        out.iter_mut().for_each(|x| *x = 0.0);
        for (i, &c) in st.posture.iter().enumerate() {
            out[c] = input.eta_dot[i];
        }
        let mut report = StepReport::default();
        for g in st.groups() {
            let (solved, posture): (Vec<usize>, Vec<usize>) =
                g.cols.iter().partition(|&&c| !st.is_posture(c));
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
        Ok(self.finish(qm, input.q, out, report))
    }

    fn scheme2(
        &self,
        p: &DMatrix<f64>,
        qm: &DMatrix<f64>,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let st = self.sys.structure();
        check_len("z", input.z.len(), self.dims.joints)?;
        let xd = DVector::from_column_slice(input.xdot);
        out.copy_from_slice(input.z);
        let mut report = StepReport::default();
        // q̇ = Z + Q#(P Ẋ − Q Z), group by group (Eq. 23 rearranged).
        for g in st.groups() {
            let pg = DMatrix::from_fn(g.rows.len(), self.dims.body, |i, j| p[(g.rows[i], j)]);
            let qg = DMatrix::from_fn(g.rows.len(), g.cols.len(), |i, j| {
                qm[(g.rows[i], g.cols[j])]
            });
            let zg = DVector::from_fn(g.cols.len(), |j, _| input.z[g.cols[j]]);
            let r = &pg * &xd - &qg * zg;
            let (y, damped) = solve_damped_dyn(&(&qg * qg.transpose()), &r);
            let dq = qg.transpose() * y;
            for (j, &c) in g.cols.iter().enumerate() {
                out[c] += dq[j];
            }
            report.damped |= damped;
        }
        Ok(self.finish(qm, input.q, out, report))
    }
}

impl GenericController<'_> {
    /// Least squares `Q_g x ≈ t` of one group's columns `cols` (dynamic: normal equations
    /// on the narrow side, as the kernel), and the squared residual.
    pub(crate) fn least_squares(
        qm: &DMatrix<f64>,
        rows: &[usize],
        cols: &[usize],
        t: &DVector<f64>,
    ) -> (DVector<f64>, f64, bool) {
        let b = DMatrix::from_fn(rows.len(), cols.len(), |i, j| qm[(rows[i], cols[j])]);
        let (x, damped) = if cols.len() <= rows.len() {
            solve_damped_dyn(&(b.transpose() * &b), &(b.transpose() * t))
        } else {
            let (y, d) = solve_damped_dyn(&(&b * b.transpose()), t);
            (b.transpose() * y, d)
        };
        let r = (t - &b * &x).norm_squared();
        (x, r, damped)
    }

    fn inverse(
        &self,
        p: &DMatrix<f64>,
        qm: &DMatrix<f64>,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let st = self.sys.structure();
        let xd = DVector::from_column_slice(input.xdot);
        out.iter_mut().for_each(|x| *x = 0.0);
        let mut report = StepReport::default();
        let mut res2 = 0.0;
        for g in st.groups() {
            let t = DVector::from_fn(g.rows.len(), |i, _| (p.row(g.rows[i]) * &xd)[0]);
            let (x, r, damped) = Self::least_squares(qm, g.rows, g.cols, &t);
            for (j, &c) in g.cols.iter().enumerate() {
                out[c] = x[j];
            }
            res2 += r;
            report.damped |= damped;
        }
        report.residual = res2.sqrt();
        Ok(self.finish(qm, input.q, out, report))
    }

    fn steered(
        &self,
        p: &DMatrix<f64>,
        qm: &DMatrix<f64>,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        let st = self.sys.structure();
        let xd = DVector::from_column_slice(input.xdot);
        let t_all = p * &xd;
        // The feed-forward's rows (docs/control.md): `P V̇` and `Ṗ V` with every steering
        // joint at unit rate; none without a chassis acceleration.
        if !input.xddot.is_empty() {
            check_len("xddot", input.xddot.len(), self.dims.body)?;
        }
        let ff = if input.xddot.iter().any(|a| *a != 0.0) {
            let mut unit = vec![0.0; self.dims.joints];
            for s in st.steering {
                unit[s.joint] = 1.0;
            }
            let gamma_dot = vec![0.0; input.gamma.len()];
            let (mut pd, mut qd) = (vec![0.0; p.len()], vec![0.0; qm.len()]);
            self.sys
                .eval_dot_into(input.q, input.gamma, &unit, &gamma_dot, &mut pd, &mut qd)?;
            let pd = DMatrix::from_vec(p.nrows(), p.ncols(), pd);
            Some((p * DVector::from_column_slice(input.xddot), pd * &xd))
        } else {
            None
        };
        out.iter_mut().for_each(|x| *x = 0.0);
        // Steering: each joint towards the direction its wheels' contacts must move in.
        let mut k = 0;
        while k < st.steering.len() {
            let joint = st.steering[k].joint;
            let (mut tx, mut ty) = (0.0, 0.0);
            let (mut a, mut d) = ([0.0; 2], [0.0; 2]);
            let sign = st.steering[k].sign;
            while k < st.steering.len() && st.steering[k].joint == joint {
                let [x, y] = st.steering[k].rows;
                tx += t_all[x];
                ty += t_all[y];
                if let Some((pa, pdv)) = &ff {
                    a = [a[0] + pa[x], a[1] + pa[y]];
                    d = [d[0] + pdv[x], d[1] + pdv[y]];
                }
                k += 1;
            }
            out[joint] = sign * input.k_steer * steering_error(tx, ty);
            if ff.is_some() {
                out[joint] += steering_feedforward(
                    [tx, ty],
                    a,
                    d,
                    input.k_steer * core::f64::consts::FRAC_PI_2,
                );
            }
        }
        // The other joints: least squares at the current steering, less what the steering
        // rates already do.
        let mut report = StepReport::default();
        let mut res2 = 0.0;
        for g in st.groups() {
            let (steer, drive): (Vec<usize>, Vec<usize>) =
                g.cols.iter().partition(|&&c| st.is_steering(c));
            let t = DVector::from_fn(g.rows.len(), |i, _| {
                t_all[g.rows[i]]
                    - steer
                        .iter()
                        .map(|&c| qm[(g.rows[i], c)] * out[c])
                        .sum::<f64>()
            });
            let (x, r, damped) = Self::least_squares(qm, g.rows, &drive, &t);
            for (j, &c) in drive.iter().enumerate() {
                out[c] = x[j];
            }
            res2 += r;
            report.damped |= damped;
        }
        report.residual = res2.sqrt();
        Ok(self.finish(qm, input.q, out, report))
    }
}

impl Controller for GenericController<'_> {
    fn step_into(
        &self,
        family: Family,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, ControlError> {
        if !self.sys.structure().supports(family) {
            return Err(ControlError::NotApplicable(family));
        }
        check_len("xdot", input.xdot.len(), self.dims.body)?;
        check_len("out", out.len(), self.dims.joints)?;
        let (p, qm) = matrices(self.sys, input.q, input.gamma)?;
        match family {
            Family::Scheme1 => self.scheme1(&p, &qm, input, out),
            Family::Scheme2 => self.scheme2(&p, &qm, input, out),
            Family::Inverse => self.inverse(&p, &qm, input, out),
            Family::Steered => self.steered(&p, &qm, input, out),
            _ => Err(ControlError::NotApplicable(family)),
        }
    }
}
