//! Second-order kinematics: the time derivatives `Ṗ`, `Q̇` of the constraint matrices, so
//! the acceleration-level constraints `P V̇ + Ṗ V = Q q̈ + Q̇ q̇` (the derivative of
//! `P V = Q q̇` along a motion) can be written for every robot.
//!
//! `Ṗ = Σ_j ∂P/∂q_j q̇_j + Σ_w ∂P/∂γ_w γ̇_w` (the contact angles only for spatial robots),
//! likewise `Q̇`. Symbolically ([`ConstraintModel::p_dot`], [`ConstraintModel::q_dot`]) each
//! entry is differentiated by awr-sym's `diff` with one rate symbol per joint and contact
//! angle ([`rate_symbol`], [`gamma_rate_symbol`]); numerically
//! ([`NumericModel::matrices_dot`]) the same derivation ([`derive_branch`]) runs on dual
//! numbers `x + ẋ ε` (`ε² = 0`), whose `ε` part is exactly the directional derivative.
//! One derivation, two paths, held equal to 1e-12 by the tests, and both equal to central
//! differences of `P`, `Q` along a trajectory.
//!
//! The joint accelerations for a chassis acceleration (WPILib's
//! `toSwerveModuleAccelerations`) are awr-control's `joint_accelerations`, on any
//! `awr_core::ConstraintSystem` through `eval_dot_into`.

use crate::{ConstraintModel, Inputs, NumericModel, Scalar};
use awr_model::Value;
use awr_sym::{Expr, Kind, Symbol};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// A dual number `re + du ε`, `ε² = 0`: the derivation on it carries a directional
/// derivative along (forward-mode differentiation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual {
    re: f64,
    du: f64,
}

impl Scalar for Dual {
    fn constant(c: f64) -> Self {
        Dual { re: c, du: 0.0 }
    }
    fn named(_: &str, scale: f64, value: f64) -> Self {
        Dual::constant(scale * value)
    }
    fn add(&self, o: &Self) -> Self {
        Dual {
            re: self.re + o.re,
            du: self.du + o.du,
        }
    }
    fn sub(&self, o: &Self) -> Self {
        Dual {
            re: self.re - o.re,
            du: self.du - o.du,
        }
    }
    fn mul(&self, o: &Self) -> Self {
        Dual {
            re: self.re * o.re,
            du: self.du * o.re + self.re * o.du,
        }
    }
    fn sin(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        Dual {
            re: s,
            du: c * self.du,
        }
    }
    fn cos(&self) -> Self {
        let (s, c) = self.re.sin_cos();
        Dual {
            re: c,
            du: -s * self.du,
        }
    }
    fn neg(&self) -> Self {
        Dual {
            re: -self.re,
            du: -self.du,
        }
    }
}

/// The rate symbol of joint `joint` (kind [`Kind::Free`], `qdot_<joint>`): a name no
/// description symbol can take (joints, parameters and contact angles have their own kinds).
pub fn rate_symbol(joint: &str) -> Symbol {
    Symbol::with_kind(Kind::Free, &format!("qdot_{joint}"))
}

/// The rate symbol of a contact angle symbol (`gammadot_<wheel joint>`, kind
/// [`Kind::Free`]).
pub fn gamma_rate_symbol(gamma: &Symbol) -> Symbol {
    let wheel = gamma.name().strip_prefix("gamma_").unwrap_or(gamma.name());
    Symbol::with_kind(Kind::Free, &format!("gammadot_{wheel}"))
}

impl ConstraintModel {
    /// The rate symbols, joints first (assembled order), then contact angles (spatial
    /// robots), paired with the coordinate each is the rate of.
    pub fn rate_symbols(&self) -> Vec<(Symbol, Symbol)> {
        let joints = self
            .joint_symbols
            .iter()
            .map(|s| (s.clone(), rate_symbol(s.name())));
        let gammas = self
            .gamma_symbols
            .iter()
            .map(|s| (s.clone(), gamma_rate_symbol(s)));
        joints.chain(gammas).collect()
    }

    /// The time derivative of every entry of `m`: `Σ ∂m/∂x · ẋ` over the joints and contact
    /// angles (the rates as [`Self::rate_symbols`]).
    fn time_derivative(&self, m: Vec<Vec<Expr>>) -> Vec<Vec<Expr>> {
        let rates = self.rate_symbols();
        m.iter()
            .map(|row| {
                row.iter()
                    .map(|e| {
                        rates.iter().fold(Expr::zero(), |acc, (x, xd)| {
                            let d = e.diff(x);
                            if d.is_zero() {
                                acc
                            } else {
                                acc.add(&d.mul(&Expr::symbol(xd)))
                            }
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// `Ṗ` (rows × body): each entry of [`Self::p`] differentiated in time.
    pub fn p_dot(&self) -> Vec<Vec<Expr>> {
        self.time_derivative(self.p())
    }

    /// `Q̇` (rows × joints): each entry of [`Self::q`] differentiated in time.
    pub fn q_dot(&self) -> Vec<Vec<Expr>> {
        self.time_derivative(self.q())
    }

    /// `Ṗ`, `Q̇` evaluated at `q`, `gamma` moving at `qdot`, `gamma_dot` (parameters at their
    /// default values).
    ///
    /// # Errors
    ///
    /// [`awr_core::DimError`] under the lengths rule of [`Self::eval`], `qdot` as `q` and
    /// `gamma_dot` as `gamma`.
    pub fn eval_dot(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
        gamma_dot: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), awr_core::DimError> {
        let (nj, nw, planar) = (
            self.layout.joints.len(),
            self.gamma_symbols.len(),
            self.layout.planar,
        );
        crate::check_inputs(q, gamma, nj, nw, planar)?;
        crate::check_inputs(qdot, gamma_dot, nj, nw, planar)
            .map_err(|e| rename(e, "qdot", "gamma_dot"))?;
        let mut env: BTreeMap<Symbol, f64> = self.params.iter().cloned().collect();
        env.extend(self.joint_symbols.iter().cloned().zip(q.iter().copied()));
        env.extend(
            self.gamma_symbols
                .iter()
                .cloned()
                .zip(gamma.iter().copied()),
        );
        let rates = self.rate_symbols();
        let values = qdot.iter().chain(if planar { &[][..] } else { gamma_dot });
        env.extend(rates.into_iter().map(|(_, r)| r).zip(values.copied()));
        let look = |s: &Symbol| env.get(s).copied().unwrap_or(f64::NAN);
        let to = |m: Vec<Vec<Expr>>, cols: usize| {
            DMatrix::from_fn(m.len(), cols, |i, j| m[i][j].eval(&look))
        };
        Ok((
            to(self.p_dot(), self.layout.body.len()),
            to(self.q_dot(), self.layout.joints.len()),
        ))
    }
}

/// A lengths error of the rates named as the rates.
fn rename(e: awr_core::DimError, q: &'static str, gamma: &'static str) -> awr_core::DimError {
    awr_core::DimError {
        argument: if e.argument == "q" { q } else { gamma },
        ..e
    }
}

impl NumericModel<'_> {
    /// `Ṗ`, `Q̇` at joint values `q` moving at `qdot` and contact angles `gamma` changing at
    /// `gamma_dot` (per wheel; both ignored for planar robots): the derivation on dual
    /// numbers.
    ///
    /// # Errors
    ///
    /// [`awr_core::DimError`] under the lengths rule of [`Self::matrices`], `qdot` as `q`
    /// and `gamma_dot` as `gamma`.
    pub fn matrices_dot(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
        gamma_dot: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), awr_core::DimError> {
        let (nj, nw, planar) = (
            self.layout.joints.len(),
            self.robot.wheels.len(),
            self.layout.planar,
        );
        crate::check_inputs(q, gamma, nj, nw, planar)?;
        crate::check_inputs(qdot, gamma_dot, nj, nw, planar)
            .map_err(|e| rename(e, "qdot", "gamma_dot"))?;
        Ok(self.matrices_dot_unchecked(q, gamma, qdot, gamma_dot))
    }

    pub(crate) fn matrices_dot_unchecked(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
        gamma_dot: &[f64],
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let robot = self.robot;
        let pos: BTreeMap<usize, usize> = self
            .layout
            .joints
            .iter()
            .enumerate()
            .map(|(i, &j)| (j, i))
            .collect();
        let qf = |j: usize| {
            pos.get(&j).map_or(Dual::constant(0.0), |&i| Dual {
                re: q[i],
                du: qdot[i],
            })
        };
        let planar = self.layout.planar;
        let gf = |w: usize| {
            if planar {
                Dual::constant(0.0)
            } else {
                Dual {
                    re: gamma[w],
                    du: gamma_dot[w],
                }
            }
        };
        let vf = |v: &Value| Dual::constant(robot.value(v));
        let inputs = Inputs {
            q: &qf,
            gamma: &gf,
            value: &vf,
            down: &self.down,
        };
        self.assemble(&inputs, |d| d.du)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn robot(file: &str) -> awr_model::Robot {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots");
        awr_model::load(&path.join(file), &Default::default()).unwrap()
    }

    #[test]
    fn symbolic_and_dual_derivatives_agree_and_equal_differences() {
        for file in ["roamer.yaml", "swerve.urdf", "rocker_bogie.urdf"] {
            let r = robot(file);
            let (num, sym) = (NumericModel::new(&r), ConstraintModel::derive(&r).unwrap());
            let (nj, nw) = (num.layout.joints.len(), r.wheels.len());
            for k in 0..3 {
                let x = |i: usize, s: f64| ((i * 7 + k * 3) as f64 * 0.37).sin() * s;
                let q: Vec<f64> = (0..nj).map(|i| x(i, 2.0)).collect();
                let qd: Vec<f64> = (0..nj).map(|i| x(i + 11, 1.5)).collect();
                let g: Vec<f64> = (0..nw).map(|i| x(i + 5, 0.3)).collect();
                let gd: Vec<f64> = (0..nw).map(|i| x(i + 17, 1.0)).collect();
                let (pn, qn) = num.matrices_dot(&q, &g, &qd, &gd).unwrap();
                let (ps, qs) = sym.eval_dot(&q, &g, &qd, &gd).unwrap();
                assert!(
                    (&pn - &ps).amax() < 1e-12 && (&qn - &qs).amax() < 1e-12,
                    "{file}"
                );
                let h = 1e-6;
                let along = |s: f64| {
                    let q: Vec<f64> = (0..nj).map(|i| q[i] + s * h * qd[i]).collect();
                    let g: Vec<f64> = (0..nw).map(|i| g[i] + s * h * gd[i]).collect();
                    num.matrices(&q, &g).unwrap()
                };
                let ((pp, qp), (pm, qm)) = (along(1.0), along(-1.0));
                let fp = (pp - pm) / (2.0 * h);
                let fq = (qp - qm) / (2.0 * h);
                assert!(
                    (&pn - fp).amax() < 1e-7 && (&qn - fq).amax() < 1e-7,
                    "{file}"
                );
                assert!(pn.amax() > 0.01, "{file}: Ṗ is zero");
            }
            // The rates' lengths are checked as the coordinates' are.
            let e = num.matrices_dot(&vec![0.0; nj], &vec![0.0; nw], &[], &vec![0.0; nw]);
            assert_eq!(e.unwrap_err().argument, "qdot");
            let e = sym.eval_dot(&vec![0.0; nj], &vec![0.0; nw], &[], &vec![0.0; nw]);
            assert_eq!(e.unwrap_err().argument, "qdot");
        }
    }
}
