//! Scenario files (`scenarios/*.yaml`): the path, the posture schedule, and every choice the
//! paper leaves open — start pose, speed, heading reference, gains, actuator, step.

use serde::Deserialize;

/// Circular reference path.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Path {
    /// Centre (m).
    pub center: [f64; 2],
    /// Radius (m).
    pub radius: f64,
    /// Angular speed along the circle (rad/s, positive = counter-clockwise).
    pub angular_speed: f64,
    /// Angle of the reference point at t = 0 (rad).
    pub start_angle: f64,
}

/// Heading reference.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Heading {
    /// `constant` (ψ_r = value) or `tangent` (ψ_r = direction of travel + value).
    pub mode: HeadingMode,
    /// The constant heading, or the offset from the tangent (rad).
    #[serde(default)]
    pub value: f64,
}

/// How the heading reference is made.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum HeadingMode {
    /// Keep a fixed heading (omnidirectional robots).
    Constant,
    /// Face along the path.
    Tangent,
}

/// Start state.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Chassis pose `[x, y, ψ]`.
    pub pose: [f64; 3],
}

/// Posture schedule: every posture joint follows `A sin(ω t)`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Posture {
    /// Amplitude A (rad).
    pub amplitude: f64,
    /// ω (rad/s).
    pub frequency: f64,
}

/// Controller gains.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// K_ξ per component of `(x, y, ψ)` (1/s).
    pub k_xi: [f64; 3],
    /// K_η (1/s), Scheme I posture regulation.
    pub k_eta: f64,
    /// K of Scheme II's potential V.
    pub k_v: f64,
    /// Add the reference posture rate to Z on the posture joints (Scheme II).
    #[serde(default)]
    pub posture_feedforward: bool,
}

/// Joint drive model.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ActuatorModel {
    /// Joint rates follow the commands exactly.
    Ideal,
    /// First-order lag on the joint rate, with rate and acceleration limits.
    FirstOrder,
}

/// Actuators and their PI loops.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Actuator {
    /// Model.
    pub model: ActuatorModel,
    /// Time constant (s).
    pub tau: f64,
    /// Acceleration limit (rad/s² or m/s²).
    pub accel_limit: f64,
    /// PI proportional gain.
    pub kp: f64,
    /// PI integral gain.
    pub ki: f64,
}

/// Sensor noise.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// Standard deviation of the sensed pose (m, rad).
    pub pose_sigma: f64,
    /// Seed of the deterministic generator.
    pub seed: u64,
}

/// A complete scenario.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name.
    pub name: String,
    /// Duration (s).
    pub duration: f64,
    /// Integration and control step (s).
    pub dt: f64,
    /// Metrics "after the transient" use t ≥ this (s).
    pub transient: f64,
    /// Reference path.
    pub path: Path,
    /// Heading reference.
    pub heading: Heading,
    /// Start state.
    pub start: Start,
    /// Posture schedule.
    pub posture: Posture,
    /// Gains.
    pub gains: Gains,
    /// Actuators.
    pub actuator: Actuator,
    /// Sensor noise.
    pub noise: Noise,
    /// Relative error of the true wheel radius (plant vs controller model).
    #[serde(default)]
    pub wheel_radius_error: f64,
}

/// The paper's scenario, as shipped in `scenarios/paper-circle.yaml`.
pub const PAPER_CIRCLE: &str = include_str!("../../../scenarios/paper-circle.yaml");

impl Scenario {
    /// Parse and check a scenario; `file` names it in messages.
    pub fn parse(file: &str, text: &str) -> Result<Scenario, String> {
        let s: Scenario = serde_yaml::from_str(text).map_err(|e| {
            let line = e
                .location()
                .map(|l| format!(":{}", l.line()))
                .unwrap_or_default();
            format!("error: {file}{line}: scenario: {e}")
        })?;
        let bad = |what: &str| Err(format!("error: {file}: scenario: {what}"));
        if !(s.duration > 0.0 && s.duration.is_finite()) {
            return bad("duration must be positive");
        }
        if !(s.dt > 0.0 && s.dt <= s.duration) {
            return bad("dt must be positive and at most the duration");
        }
        if s.duration / s.dt > 5e6 {
            return bad("more than 5 million steps: increase dt or shorten the run");
        }
        if !(s.transient >= 0.0 && s.transient < s.duration) {
            return bad("transient must be in [0, duration): the metrics after it need samples");
        }
        if s.path.radius.is_nan() || s.path.radius <= 0.0 {
            return bad("path.radius must be positive");
        }
        if s.actuator.model == ActuatorModel::FirstOrder
            && !(s.actuator.tau > 0.0 && s.actuator.accel_limit > 0.0)
        {
            return bad("actuator.tau and actuator.accel_limit must be positive");
        }
        if s.noise.pose_sigma.is_nan()
            || s.noise.pose_sigma < 0.0
            || s.wheel_radius_error.is_nan()
            || s.wheel_radius_error <= -1.0
        {
            return bad("noise.pose_sigma must be ≥ 0 and wheel_radius_error > -1");
        }
        Ok(s)
    }
    /// The paper's scenario.
    pub fn paper() -> Scenario {
        Scenario::parse("scenarios/paper-circle.yaml", PAPER_CIRCLE)
            .expect("the shipped scenario is valid")
    }
    /// Reference pose and its rate at time `t`.
    pub fn reference(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let p = &self.path;
        let a = p.start_angle + p.angular_speed * t;
        let (s, c) = a.sin_cos();
        let pos = [p.center[0] + p.radius * c, p.center[1] + p.radius * s];
        let vel = [
            -p.radius * s * p.angular_speed,
            p.radius * c * p.angular_speed,
        ];
        let (psi, psi_dot) = match self.heading.mode {
            HeadingMode::Constant => (self.heading.value, 0.0),
            HeadingMode::Tangent => (vel[1].atan2(vel[0]) + self.heading.value, p.angular_speed),
        };
        ([pos[0], pos[1], psi], [vel[0], vel[1], psi_dot])
    }
    /// Posture reference and rate at time `t` (every posture joint alike).
    pub fn posture_reference(&self, t: f64) -> (f64, f64) {
        let w = self.posture.frequency;
        (
            self.posture.amplitude * (w * t).sin(),
            self.posture.amplitude * w * (w * t).cos(),
        )
    }
}

impl Scenario {
    /// The robot the plant simulates: `robot` with every wheel radius scaled by
    /// `1 + wheel_radius_error` (a constant radius directly, a named one through its
    /// parameter), so the controller's model and the plant differ as a real robot's would.
    /// Build the plant passed to [`crate::simulate`] from it (for the interpreted path,
    /// `awr_kin::NumericModel::new(&scenario.plant_robot(&robot))`).
    pub fn plant_robot(&self, robot: &awr_model::Robot) -> awr_model::Robot {
        let e = self.wheel_radius_error;
        let mut r = robot.clone();
        let mut scaled: Vec<String> = Vec::new();
        for w in &mut r.wheels {
            match &mut w.radius {
                awr_model::Value::Const(c) => *c *= 1.0 + e,
                awr_model::Value::Param { name, .. } => {
                    if !scaled.contains(name) {
                        scaled.push(name.clone());
                    }
                }
            }
        }
        for p in &mut r.params {
            if scaled.contains(&p.name) {
                p.value *= 1.0 + e;
            }
        }
        r
    }
}
