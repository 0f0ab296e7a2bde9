//! Skid-steer robots in the simulator: the scenario's `skid_steer:` section, the
//! calibration that identifies Mandow's ICR parameters ([`awr_control::IcrModel`]) on the
//! plant itself, and the inverse family's step with the ICR inverse kinematics
//! (docs/simulation.md, "Skid-steer: the ICR model"; docs/control.md).
//!
//! [`calibrate`] drives the robot through turning manoeuvres at the scenario's speed and
//! turn rates — each tread at a constant speed for [`HOLD`] s, from a start at rest — and
//! records, after [`SETTLE`] s of each, the measured tread speeds (the wheel joints' rates)
//! and the chassis twist (finite differences of the true pose); the parameters are their
//! least-squares fit. On the kinematic plant this recovers the least-squares turning of its
//! rolling constraints; on rapier, the scrubbing of real contact.

use crate::loops::DriveLoops;
use crate::plant::{Plant, PlantState};
use crate::scenario::ActuatorModel;
use crate::scenario::Scenario;
use crate::sim::SimError;
use awr_control::laws::wrap_angle;
use awr_control::{IcrModel, SkidSteer, TreadObservation};
use awr_core::{ConstraintSystem, StepReport};
use serde::Deserialize;

/// How a skid-steer's wheel rates are made (`skid_steer.model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SkidModel {
    /// Mandow's ICR model: the treads at `v_x − ω y_l`, `v_x − ω y_r`, tracked at the
    /// line `x = x_v` (the default).
    #[default]
    Icr,
    /// The inverse family's least-squares rates (the wheels' geometric track, no slip
    /// model), tracked at the axles' centre.
    MinimumSlip,
}

/// A scenario's `skid_steer:` section (read only for skid-steer robots on the inverse
/// family). With the three ICR parameters given they are used as they are; without them
/// the run calibrates them on its plant first ([`calibrate`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkidSteerSection {
    /// The wheel-rate model.
    #[serde(default)]
    pub model: SkidModel,
    /// The left tread's ICR, lateral coordinate in the chassis frame (m).
    pub y_l: Option<f64>,
    /// The right tread's ICR, lateral coordinate (m).
    pub y_r: Option<f64>,
    /// The chassis' ICR, longitudinal coordinate (m).
    pub x_v: Option<f64>,
}

impl SkidSteerSection {
    /// The given ICR parameters, if all three are.
    #[must_use]
    pub fn given(&self) -> Option<IcrModel> {
        Some(IcrModel {
            y_l: self.y_l?,
            y_r: self.y_r?,
            x_v: self.x_v?,
        })
    }

    /// The section's problems (key, message), as [`Scenario::parse`] reports them.
    pub(crate) fn check(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        let values = [
            ("skid_steer.y_l", self.y_l),
            ("skid_steer.y_r", self.y_r),
            ("skid_steer.x_v", self.x_v),
        ];
        let given = values.iter().filter(|(_, v)| v.is_some()).count();
        if given != 0 && given != 3 {
            let missing = values.iter().find(|(_, v)| v.is_none()).map_or("", |k| k.0);
            bad.push((
                missing,
                "skid_steer: give all three ICR parameters y_l, y_r, x_v, or none (then they are calibrated on the plant)".into(),
            ));
        }
        let max = crate::scenario::LIMITS.length;
        for (key, v) in values {
            if let Some(v) = v
                && !(v.is_finite() && v.abs() <= max)
            {
                bad.push((
                    key,
                    format!("{key} must be a finite length within ±{max:e} m"),
                ));
            }
        }
        if let (Some(l), Some(r)) = (self.y_l, self.y_r)
            && l.is_finite()
            && r.is_finite()
            && l <= r
        {
            bad.push((
                "skid_steer.y_l",
                format!("skid_steer.y_l ({l}) must be greater than y_r ({r}): the left tread's ICR lies left of the right one's"),
            ));
        }
        if self.model == SkidModel::MinimumSlip && given > 0 {
            bad.push((
                "skid_steer.model",
                "skid_steer: the ICR parameters belong to `model: icr`; `minimum_slip` uses none"
                    .into(),
            ));
        }
        bad
    }
}

/// Seconds each calibration manoeuvre holds its tread speeds.
pub const HOLD: f64 = 3.0;
/// Seconds of each manoeuvre left out before its twist is measured (the drives and the
/// turning settle).
pub const SETTLE: f64 = 1.5;
/// The turn rates of the calibration manoeuvres, as multiples of the scenario's largest
/// reference turn rate, each driven both ways.
pub const TURN_FACTORS: [f64; 4] = [0.5, 1.0, 2.0, 3.0];

/// The largest calibration fit residual RMS (m/s, rad/s) a run uses the calibrated ICR
/// model with: above it the plant's turning is not the single ICR model the fit assumes
/// (the rapier Husky at 8·10⁻² while its turn at constant tread speeds oscillated; a plant
/// that turns as an ICR model fits to < 10⁻⁶, the rapier Husky now 1.9·10⁻²), and the run
/// falls back to the minimum-slip rates with a warning ([`SkidSteerUse::warning`]).
pub const RESIDUAL_LIMIT: f64 = 5e-2;

/// What a calibration found.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The identified ICR parameters.
    pub model: IcrModel,
    /// One observation per manoeuvre: mean tread speeds and chassis twist after
    /// [`SETTLE`].
    pub observations: Vec<TreadObservation>,
    /// RMS of the fitted model's twist less the measured one (m/s, rad/s).
    pub residual_rms: f64,
}

/// The ICR model a skid-steer run used ([`crate::Run::skid_steer`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SkidSteerUse {
    /// Its parameters.
    pub model: IcrModel,
    /// The calibration that identified them (`None`: the scenario gave them).
    pub calibration: Option<Calibration>,
    /// The calibration's residual exceeded [`RESIDUAL_LIMIT`]: the run used the minimum-slip
    /// rates (tracked at the axles' centre), not this model.
    pub fell_back: bool,
}

impl SkidSteerUse {
    /// The parameters as a scenario's `skid_steer:` section (YAML flow mapping, mm
    /// precision), so a run can reuse a calibration.
    #[must_use]
    pub fn scenario_yaml(&self) -> String {
        let m = &self.model;
        format!(
            "skid_steer: {{y_l: {:.4}, y_r: {:.4}, x_v: {:.4}}}",
            m.y_l, m.y_r, m.x_v
        )
    }
}

impl SkidSteerUse {
    /// The ICR model of a calibration, or — its residual above [`RESIDUAL_LIMIT`] — the
    /// fallback to the minimum-slip rates.
    #[must_use]
    pub fn calibrated(c: Calibration) -> SkidSteerUse {
        SkidSteerUse {
            model: c.model,
            fell_back: c.residual_rms > RESIDUAL_LIMIT,
            calibration: Some(c),
        }
    }

    /// The warning of a run that fell back to the minimum-slip rates, naming the robot, the
    /// plant and the residual; `None` for a run that used its ICR model.
    #[must_use]
    pub fn warning(&self, robot: &str, plant: &str) -> Option<String> {
        let c = self.calibration.as_ref().filter(|_| self.fell_back)?;
        Some(format!(
            "warning: {robot} ({plant} plant): the skid-steer ICR calibration does not fit (residual {:.2e} > {RESIDUAL_LIMIT:.0e}: the plant does not turn as one ICR model, y_l = {:.4}, y_r = {:.4}, x_v = {:.4} m, says); running the minimum-slip rates instead (give `skid_steer: {{y_l, y_r, x_v}}` to force a model)",
            c.residual_rms, self.model.y_l, self.model.y_r, self.model.x_v
        ))
    }

    /// summary.json's `skid_steer` object: `model` (`"icr"`, or `"minimum_slip"` for a run
    /// that fell back), `y_l_m`, `y_r_m`, `x_v_m` (the calibrated ones for a fallback),
    /// `calibrated`, and for a calibrated run the fit's `calibration_residual_rms` and its
    /// `observations` (`treads_mps`, `twist`).
    #[must_use]
    pub fn summary_json(&self) -> serde_json::Value {
        let m = &self.model;
        let mut v = serde_json::json!({
            "model": if self.fell_back { "minimum_slip" } else { "icr" },
            "y_l_m": m.y_l,
            "y_r_m": m.y_r,
            "x_v_m": m.x_v,
            "calibrated": self.calibration.is_some(),
        });
        if let (Some(c), Some(obj)) = (&self.calibration, v.as_object_mut()) {
            obj.insert(
                "calibration_residual_rms".into(),
                serde_json::json!(c.residual_rms),
            );
            let obs: Vec<serde_json::Value> = c
                .observations
                .iter()
                .map(|o| serde_json::json!({"treads_mps": o.treads, "twist": o.twist}))
                .collect();
            obj.insert("observations".into(), serde_json::Value::Array(obs));
        }
        v
    }
}

/// Identify the ICR parameters of the skid-steer `skid` (the treads of `nominal`, the
/// controller's model) on `plant`: from rest at the scenario's start pose, manoeuvres at
/// the scenario's speed `v` (0.5 m/s when it has none) and turn rates `± f ω_ref` for `f`
/// in [`TURN_FACTORS`] (`ω_ref` the largest reference turn rate of the scenario, `v / 1 m`
/// for a straight path), each tread commanded by the no-slip model of the wheels' own track
/// ([`SkidSteer::geometric`]) and held for [`HOLD`] s through the scenario's PI loops
/// ([`DriveLoops`], as the run drives them) and drives; the mean tread speeds and chassis twist of each manoeuvre's last
/// `HOLD − SETTLE` s, fitted by least squares ([`IcrModel::fit`]). The plant is left where
/// the manoeuvres took it (reset it before a run).
pub fn calibrate(
    plant: &mut dyn Plant,
    nominal: &dyn ConstraintSystem,
    skid: &SkidSteer,
    sc: &Scenario,
) -> Result<Calibration, SimError> {
    let n = nominal.dims().joints;
    let st = nominal.structure();
    plant.reset(sc.start.pose, &vec![0.0; n])?;
    let v = if sc.speed() > 0.0 { sc.speed() } else { 0.5 };
    let samples = 200;
    let w_ref = (0..=samples)
        .map(|k| sc.reference(sc.duration * k as f64 / samples as f64).1[2].abs())
        .fold(0.0, f64::max);
    let w_ref = if w_ref > 1e-6 { w_ref } else { v / 1.0 };
    let geometric = skid.geometric();
    let mut loops = DriveLoops::new(sc, st.rate_limits);
    let hold = (HOLD / sc.dt).round() as usize;
    let settle = (SETTLE / sc.dt).round() as usize;
    let mut cmd = vec![0.0; n];
    let mut observations = Vec::new();
    let mut t = 0.0;
    for f in TURN_FACTORS {
        for sign in [1.0, -1.0] {
            let [vl, vr] = geometric.tread_speeds(v, sign * f * w_ref);
            skid.rates_for_treads(vl, vr, &mut cmd)?;
            scale_to_limits(&mut cmd, st.rate_limits);
            let (mut treads, mut twist, mut count) = ([0.0; 2], [0.0; 3], 0usize);
            for k in 0..hold {
                let s0: PlantState = plant.state().clone();
                let m = plant.measure(&cmd)?;
                let u = match sc.actuator.model {
                    ActuatorModel::Ideal => cmd.clone(),
                    ActuatorModel::FirstOrder => loops.step(
                        nominal,
                        &s0.q,
                        &cmd,
                        &s0.v,
                        &m.torque,
                        plant.efforts(),
                        sc.dt,
                    )?,
                };
                let held = cmd.clone();
                plant.advance(t, sc.dt, &u, &mut |_, _| Ok(held.clone()))?;
                t += sc.dt;
                if k < settle {
                    continue;
                }
                let s1 = plant.state();
                let tw = body_twist(s0.pose, s1.pose, sc.dt);
                let tr = skid.treads(&m.rates);
                for i in 0..3 {
                    twist[i] += tw[i];
                }
                treads[0] += tr[0];
                treads[1] += tr[1];
                count += 1;
            }
            let c = count.max(1) as f64;
            let o = TreadObservation {
                treads: [treads[0] / c, treads[1] / c],
                twist: twist.map(|x| x / c),
            };
            if !o.treads.iter().chain(&o.twist).all(|x| x.is_finite()) {
                return Err(SimError::Diverged(t));
            }
            observations.push(o);
        }
    }
    let model = IcrModel::fit(&observations).map_err(|e| SimError::Plant(e.to_string()))?;
    Ok(Calibration {
        residual_rms: model.residual_rms(&observations),
        model,
        observations,
    })
}

/// The chassis body twist that moves pose `a` to pose `b` in `dt` (the chord at the mid
/// heading: exact for a constant twist's arc up to second order).
fn body_twist(a: [f64; 3], b: [f64; 3], dt: f64) -> [f64; 3] {
    let dpsi = wrap_angle(b[2] - a[2]);
    let mid = a[2] + 0.5 * dpsi;
    let (s, c) = mid.sin_cos();
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    [(c * dx + s * dy) / dt, (-s * dx + c * dy) / dt, dpsi / dt]
}

/// Every rate scaled by one factor so that none exceeds its limit; the factor.
fn scale_to_limits(rates: &mut [f64], limits: &[f64]) -> f64 {
    let factor = rates
        .iter()
        .zip(limits)
        .map(|(r, l)| if r.abs() > *l { l / r.abs() } else { 1.0 })
        .fold(1.0, f64::min);
    if factor < 1.0 {
        rates.iter_mut().for_each(|r| *r *= factor);
    }
    factor
}

/// The inverse family's step for a skid-steer with the ICR model: the wheel rates of the
/// ICR inverse kinematics for the body twist `xdot` ([`SkidSteer::wheel_rates`]), scaled
/// by one factor to the joints' rate limits; the report's `residual` is the rolling
/// constraints' `‖P Ẋ − Q q̇‖` of the rates before scaling (the slip the description's
/// constraints expect, as the minimum-slip step reports it).
pub(crate) fn icr_step(
    sys: &dyn ConstraintSystem,
    skid: &SkidSteer,
    model: &IcrModel,
    q: &[f64],
    xdot: [f64; 3],
    out: &mut [f64],
) -> Result<StepReport, SimError> {
    skid.wheel_rates(model, xdot, out)?;
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, &[], &mut p, &mut qm)?;
    let residual = (0..d.rows)
        .map(|i| {
            let pv: f64 = (0..d.body).map(|j| p[i + j * d.rows] * xdot[j]).sum();
            let qq: f64 = (0..d.joints).map(|j| qm[i + j * d.rows] * out[j]).sum();
            (pv - qq).powi(2)
        })
        .sum::<f64>()
        .sqrt();
    let scale = scale_to_limits(out, sys.structure().rate_limits);
    Ok(StepReport {
        scaled: scale < 1.0,
        scale,
        residual,
        ..StepReport::default()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::PAPER_CIRCLE;

    fn parse(extra: &str) -> Result<Scenario, String> {
        Scenario::parse("s.yaml", &format!("{PAPER_CIRCLE}{extra}")).map_err(|e| e.to_string())
    }

    #[test]
    fn the_section_is_read_and_checked() {
        let sc = parse("skid_steer: {y_l: 0.52, y_r: -0.5, x_v: -0.07}\n").unwrap();
        assert_eq!(
            sc.skid_steer.given(),
            Some(IcrModel {
                y_l: 0.52,
                y_r: -0.5,
                x_v: -0.07
            })
        );
        assert_eq!(sc.skid_steer.model, SkidModel::Icr);
        let sc = parse("skid_steer: {model: minimum_slip}\n").unwrap();
        assert_eq!(sc.skid_steer.model, SkidModel::MinimumSlip);
        assert_eq!(parse("").unwrap().skid_steer, SkidSteerSection::default());
        // Every problem, each with its key's line.
        let e = parse("skid_steer: {y_l: -0.5, y_r: 0.5}\n").unwrap_err();
        assert!(
            e.contains("all three") && e.contains("greater than y_r"),
            "{e}"
        );
        assert!(e.contains("s.yaml:"), "{e}");
        let e =
            parse("skid_steer: {model: minimum_slip, y_l: 1, y_r: 0, x_v: .nan}\n").unwrap_err();
        assert!(
            e.contains("skid_steer.x_v must be") && e.contains("minimum_slip"),
            "{e}"
        );
        assert!(parse("skid_steer: {track: 1}\n").is_err());
    }

    #[test]
    fn the_yaml_it_prints_is_a_scenario_section() {
        let u = SkidSteerUse {
            model: IcrModel {
                y_l: 0.61234,
                y_r: -0.5,
                x_v: -0.0712,
            },
            calibration: None,
            fell_back: false,
        };
        let sc = parse(&format!("{}\n", u.scenario_yaml())).unwrap();
        let m = sc.skid_steer.given().unwrap();
        assert!((m.y_l - 0.6123).abs() < 1e-12 && (m.x_v + 0.0712).abs() < 1e-12);
    }
}
