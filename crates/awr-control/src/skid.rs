//! Skid-steer kinematics that know the wheels slip when the chassis turns: the
//! instantaneous-centre-of-rotation (ICR) model of Mandow et al. 2007 ("Experimental
//! kinematics for wheeled skid-steer mobile robots", IROS 2007).
//!
//! A skid-steer's wheels on one side turn together, like a tread. When the chassis turns,
//! each tread's contact slides: seen from the chassis, the ground under the left tread
//! turns about a point `(x_v, y_l)`, under the right one about `(x_v, y_r)`, and the chassis
//! itself about `(x_v, v_x/ω)`. With the tread speeds `V_l`, `V_r` (wheel rate × radius)
//! and the chassis twist `(v_x, v_y, ω)` at the chassis origin ([`IcrModel`]):
//!
//! ```text
//! V_l = v_x − ω y_l,   V_r = v_x − ω y_r,   v_y = −ω x_v
//! ω = (V_r − V_l) / (y_l − y_r),   v_x = (V_r y_l − V_l y_r) / (y_l − y_r)
//! ```
//!
//! A wheel that rolled without slipping would give `y_l`, `y_r` at the treads' own lateral
//! positions and `x_v` anywhere; a real skid-steer scrubs, so `y_l − y_r` is wider than its
//! track and `x_v` moves towards the axle that carries more weight. The three parameters are
//! identified from measured tread speeds and chassis twists by least squares
//! ([`IcrModel::fit`]); [`SkidSteer`] maps treads onto a robot's wheel joints (from the
//! rolling constraints) and gives the wheel rates of the ICR inverse kinematics.

use awr_core::{ConstraintSystem, ControlError};

/// The ICR parameters of a skid-steer, in the chassis frame (m): `y_l`, `y_r` the lateral
/// coordinates of the left and right treads' ICRs, `x_v` the longitudinal coordinate of the
/// chassis' (and both treads') ICR.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IcrModel {
    /// Left tread's ICR, lateral coordinate (m; left of the right one).
    pub y_l: f64,
    /// Right tread's ICR, lateral coordinate (m).
    pub y_r: f64,
    /// The chassis' ICR, longitudinal coordinate (m): the chassis line `x = x_v` has no
    /// lateral velocity.
    pub x_v: f64,
}

/// One observation for [`IcrModel::fit`]: tread speeds and the chassis twist they gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TreadObservation {
    /// `[V_l, V_r]`: the mean rolling speed of the left and right wheels (m/s).
    pub treads: [f64; 2],
    /// The chassis body twist `[v_x, v_y, ω]` at the chassis origin (m/s, rad/s).
    pub twist: [f64; 3],
}

/// Why [`IcrModel::fit`] found no model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FitError {
    /// The observations do not turn the chassis: the ICRs are not observable.
    #[error(
        "the calibration observations do not turn the chassis (Σω² = {0:e}): the ICR positions cannot be identified"
    )]
    NoTurning(f64),
    /// The fit is not a skid-steer: the left tread's ICR is not left of the right one's,
    /// or a value is not finite.
    #[error(
        "the identified ICRs are not a skid-steer's (y_l = {y_l}, y_r = {y_r}, x_v = {x_v}): the left tread's must lie left of the right one's"
    )]
    NotSkidSteer {
        /// Left tread (m).
        y_l: f64,
        /// Right tread (m).
        y_r: f64,
        /// Chassis ICR (m).
        x_v: f64,
    },
}

impl IcrModel {
    /// Tread speeds `[V_l, V_r]` for chassis forward speed `vx` and turn rate `omega`.
    #[must_use]
    pub fn tread_speeds(&self, vx: f64, omega: f64) -> [f64; 2] {
        [vx - omega * self.y_l, vx - omega * self.y_r]
    }

    /// The chassis twist `[v_x, v_y, ω]` the model predicts for tread speeds `vl`, `vr`.
    #[must_use]
    pub fn twist(&self, vl: f64, vr: f64) -> [f64; 3] {
        let w = (vr - vl) / (self.y_l - self.y_r);
        [vl + w * self.y_l, -w * self.x_v, w]
    }

    /// The least-squares ICR parameters of observations: each of `V_l = v_x − ω y_l`,
    /// `V_r = v_x − ω y_r`, `v_y = −ω x_v` over all observations is linear in one
    /// parameter, so `y_l = Σ ω (v_x − V_l) / Σ ω²`, likewise `y_r`, and
    /// `x_v = −Σ ω v_y / Σ ω²`. Straight runs (`ω = 0`) carry no weight.
    pub fn fit(obs: &[TreadObservation]) -> Result<IcrModel, FitError> {
        let ww: f64 = obs.iter().map(|o| o.twist[2] * o.twist[2]).sum();
        let scale: f64 = obs.iter().map(|o| o.twist[0] * o.twist[0]).sum::<f64>() + ww;
        if !ww.is_finite() || ww <= 1e-12 * scale.max(1e-300) {
            return Err(FitError::NoTurning(ww));
        }
        let sum = |f: &dyn Fn(&TreadObservation) -> f64| -> f64 { obs.iter().map(f).sum() };
        let y_l = sum(&|o| o.twist[2] * (o.twist[0] - o.treads[0])) / ww;
        let y_r = sum(&|o| o.twist[2] * (o.twist[0] - o.treads[1])) / ww;
        let x_v = -sum(&|o| o.twist[2] * o.twist[1]) / ww;
        let m = IcrModel { y_l, y_r, x_v };
        if ![y_l, y_r, x_v].iter().all(|v| v.is_finite()) || y_l <= y_r {
            return Err(FitError::NotSkidSteer { y_l, y_r, x_v });
        }
        Ok(m)
    }

    /// RMS over observations of the twist the model predicts from the treads less the
    /// measured one (`v_x`, `v_y` in m/s and `ω` in rad/s stacked).
    #[must_use]
    pub fn residual_rms(&self, obs: &[TreadObservation]) -> f64 {
        if obs.is_empty() {
            return 0.0;
        }
        let s: f64 = obs
            .iter()
            .map(|o| {
                let p = self.twist(o.treads[0], o.treads[1]);
                (0..3).map(|i| (p[i] - o.twist[i]).powi(2)).sum::<f64>()
            })
            .sum();
        (s / (3 * obs.len()) as f64).sqrt()
    }
}

/// One wheel of a skid-steer as its tread sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TreadWheel {
    /// The wheel joint's column.
    joint: usize,
    /// On the left tread.
    left: bool,
    /// Joint rate per m/s of rolling speed (`P_x / Q` of its rolling row: the sign and
    /// `1/r`).
    gain: f64,
    /// Its contact's lateral coordinate in the chassis frame (m).
    y: f64,
}

/// A skid-steer's wheels grouped into a left and a right tread, read from the rolling
/// constraints: every branch is one fixed wheel joint rolling along the chassis x axis
/// ([`SkidSteer::of`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SkidSteer {
    wheels: Vec<TreadWheel>,
    joints: usize,
}

impl SkidSteer {
    /// The treads of a planar robot at joint values `q`, or `None` when it is no
    /// skid-steer of this kind: a branch with another joint than its wheel's, a steering
    /// joint, a wheel that does not roll along the chassis x axis, or no wheel on one side.
    pub fn of(sys: &dyn ConstraintSystem, q: &[f64]) -> Result<Option<SkidSteer>, ControlError> {
        if !sys.planar() {
            return Ok(None);
        }
        let d = sys.dims();
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        sys.eval_into(q, &[], &mut p, &mut qm)?;
        let st = sys.structure();
        let mut wheels = Vec::new();
        for g in st.groups() {
            let [col] = g.cols[..] else { return Ok(None) };
            if st.is_steering(col) {
                return Ok(None);
            }
            // The rolling row: the group's row with the largest Q entry.
            let Some(&row) = g.rows.iter().max_by(|&&a, &&b| {
                qm[a + col * d.rows]
                    .abs()
                    .total_cmp(&qm[b + col * d.rows].abs())
            }) else {
                return Ok(None);
            };
            let qv = qm[row + col * d.rows];
            let px = |j: usize| p[row + j * d.rows];
            let (ax, ay, aw) = (px(0), px(1), px(2));
            if qv.abs() < 1e-12 || ax.abs() < 1e-9 || ay.abs() > 1e-6 * ax.abs() {
                return Ok(None);
            }
            wheels.push(TreadWheel {
                joint: col,
                left: false,
                gain: ax / qv,
                y: -aw / ax,
            });
        }
        if wheels.len() < 2 {
            return Ok(None);
        }
        let mid = wheels.iter().map(|w| w.y).sum::<f64>() / wheels.len() as f64;
        for w in &mut wheels {
            w.left = w.y > mid;
        }
        let left = wheels.iter().filter(|w| w.left).count();
        if left == 0 || left == wheels.len() {
            return Ok(None);
        }
        Ok(Some(SkidSteer {
            wheels,
            joints: d.joints,
        }))
    }

    /// The model of wheels that roll without slipping at their treads' mean lateral
    /// positions, turning about the chassis origin's line (`x_v = 0`): what a calibration
    /// starts from.
    #[must_use]
    pub fn geometric(&self) -> IcrModel {
        let mean = |left: bool| {
            let ys: Vec<f64> = self
                .wheels
                .iter()
                .filter(|w| w.left == left)
                .map(|w| w.y)
                .collect();
            ys.iter().sum::<f64>() / ys.len() as f64
        };
        IcrModel {
            y_l: mean(true),
            y_r: mean(false),
            x_v: 0.0,
        }
    }

    /// The treads' speeds `[V_l, V_r]` of joint rates `qdot`: each side's mean rolling
    /// speed (joint rate / gain).
    #[must_use]
    pub fn treads(&self, qdot: &[f64]) -> [f64; 2] {
        let mean = |left: bool| {
            let (s, n) = self
                .wheels
                .iter()
                .filter(|w| w.left == left)
                .fold((0.0, 0usize), |(s, n), w| {
                    (s + qdot[w.joint] / w.gain, n + 1)
                });
            s / n as f64
        };
        [mean(true), mean(false)]
    }

    /// Joint rates driving the left treads at `vl` and the right ones at `vr` (m/s); every
    /// other joint 0. `out` has one entry per joint.
    pub fn rates_for_treads(&self, vl: f64, vr: f64, out: &mut [f64]) -> Result<(), ControlError> {
        if out.len() != self.joints {
            return Err(awr_core::DimError {
                argument: "out",
                expected: self.joints,
                got: out.len(),
            }
            .into());
        }
        out.fill(0.0);
        for w in &self.wheels {
            out[w.joint] = w.gain * if w.left { vl } else { vr };
        }
        Ok(())
    }

    /// The ICR inverse kinematics: the joint rates for the body twist `[v_x, v_y, ω]` —
    /// the treads at `v_x − ω y_l` and `v_x − ω y_r`. The model allows only `v_y = −ω x_v`;
    /// a twist's other lateral velocity is not produced.
    pub fn wheel_rates(
        &self,
        model: &IcrModel,
        twist: [f64; 3],
        out: &mut [f64],
    ) -> Result<(), ControlError> {
        let [vl, vr] = model.tread_speeds(twist[0], twist[2]);
        self.rates_for_treads(vl, vr, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_and_inverse_kinematics_agree() {
        let m = IcrModel {
            y_l: 0.61,
            y_r: -0.47,
            x_v: -0.08,
        };
        let [vl, vr] = m.tread_speeds(0.5, 0.4);
        let t = m.twist(vl, vr);
        assert!(
            (t[0] - 0.5).abs() < 1e-12 && (t[2] - 0.4).abs() < 1e-12,
            "{t:?}"
        );
        // The line x = x_v has no lateral velocity.
        assert!((t[1] + t[2] * m.x_v).abs() < 1e-12, "{t:?}");
    }

    #[test]
    fn fit_recovers_known_parameters() {
        let m = IcrModel {
            y_l: 0.61,
            y_r: -0.47,
            x_v: -0.08,
        };
        let obs: Vec<TreadObservation> = [(0.5, 0.0), (0.5, 0.4), (0.5, -0.3), (0.2, 0.9)]
            .iter()
            .map(|&(vx, w)| {
                let treads = m.tread_speeds(vx, w);
                TreadObservation {
                    treads,
                    twist: m.twist(treads[0], treads[1]),
                }
            })
            .collect();
        let f = IcrModel::fit(&obs).unwrap();
        for (a, b) in [(f.y_l, m.y_l), (f.y_r, m.y_r), (f.x_v, m.x_v)] {
            assert!((a - b).abs() < 1e-12, "{f:?}");
        }
        assert!(f.residual_rms(&obs) < 1e-12);
        // Straight runs alone identify nothing.
        assert!(matches!(
            IcrModel::fit(&obs[..1]),
            Err(FitError::NoTurning(_))
        ));
        // Treads swapped: not a skid-steer.
        let swapped: Vec<TreadObservation> = obs
            .iter()
            .map(|o| TreadObservation {
                treads: [o.treads[1], o.treads[0]],
                twist: o.twist,
            })
            .collect();
        assert!(matches!(
            IcrModel::fit(&swapped),
            Err(FitError::NotSkidSteer { .. })
        ));
    }
}
