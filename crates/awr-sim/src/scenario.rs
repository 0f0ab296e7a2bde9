//! Scenario files (`scenarios/*.yaml`): the path, the posture schedule, and every choice the
//! paper leaves open — start pose, speed, heading reference, gains, actuator, step.

use crate::reference::{Built, Heading as BuiltHeading, Problem, Reference, ReferenceState};
use awr_model::{Diagnostic, LoadErrors};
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
    /// The heading a trajectory file gives (its `heading` column).
    Given,
}

/// Start state.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Start {
    /// Chassis pose `[x, y, ψ]`.
    pub pose: [f64; 3],
}

/// Posture schedule: every posture joint follows `A sin(ω t)` (absent: held at 0).
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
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
    /// Kanayama's `[k_x, k_y, k_θ]` (1/s, 1/m², 1/m) for robots whose fixed wheels restrict
    /// the twist (differential drive, skid-steer, car). Default: critically damped
    /// cross-track error at 3 rad/s for the path's speed
    /// (`awr_control::KanayamaGains::critically_damped`).
    #[serde(default)]
    pub k_track: Option<[f64; 3]>,
    /// Steered family: gain on the steering-angle error (1/s).
    #[serde(default = "default_k_steer")]
    pub k_steer: f64,
    /// Steered family: add the steering-rate feed-forward, the rate each steering joint
    /// must turn at for the desired twist's change (the task law's chassis acceleration;
    /// docs/control.md). Default true; `false` steers on the angle error alone.
    #[serde(default = "default_true")]
    pub steering_feedforward: bool,
}

fn default_true() -> bool {
    true
}

fn default_k_steer() -> f64 {
    awr_core::StepInput::K_STEER
}

impl Gains {
    /// Kanayama's gains of this scenario for a path speed (m/s).
    #[must_use]
    pub fn kanayama(&self, speed: f64) -> awr_control::KanayamaGains {
        match self.k_track {
            Some([kx, ky, ktheta]) => awr_control::KanayamaGains { kx, ky, ktheta },
            None => awr_control::KanayamaGains::critically_damped(3.0, speed),
        }
    }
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
    /// Which part of the rate error the PI loops integrate (default `all`).
    #[serde(default)]
    pub integrate: Integrate,
    /// At a drive's effort limit its integral stops growing and unwinds (physical plants;
    /// default off).
    #[serde(default)]
    pub effort_anti_windup: bool,
    /// How the drives' commands are shared out among the drives that move the same joints
    /// through the contacts (physical plants; `crate::allocation`).
    #[serde(default)]
    pub allocation: Allocation,
}

/// How the drive inputs are allocated among actuation-redundant drives (`actuator.allocation`).
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Allocation {
    /// As the PI loops give them.
    #[default]
    None,
    /// At every step the internal (fighting) torque that minimises the drives' shares of
    /// their effort limits is added (`crate::allocation`).
    Effort,
}

/// Which part of the rate error `e = q̇_cmd − q̇` the drives' PI loops integrate.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Integrate {
    /// All of it (the default).
    #[default]
    All,
    /// Only the part a motion the rolling constraints allow can remove (the fighting part,
    /// the row space of `(I − P P⁺) Q`, left out). Measured worse on the PR2 on rapier: see
    /// docs/simulation.md.
    Allowed,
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
    /// Reference path: a circle. A scenario has this or [`Scenario::reference`].
    #[serde(default)]
    pub path: Option<Path>,
    /// Any other reference: waypoints, lines and turns, a figure-eight, a trajectory file
    /// ([`crate::reference`]).
    #[serde(default)]
    pub reference: Option<crate::reference::Reference>,
    /// `reference` ready to evaluate (set by [`Scenario::parse`] and [`Scenario::checked`]).
    #[serde(skip)]
    pub(crate) built: Option<std::sync::Arc<crate::reference::Built>>,
    /// Heading reference.
    pub heading: Heading,
    /// Start state.
    pub start: Start,
    /// Posture schedule (joints a trajectory file has a column for follow it instead).
    #[serde(default)]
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
    /// Which plant runs the scenario (`kinematic`, the default, or `rapier`); `awr simulate
    /// --plant` overrides it.
    #[serde(default)]
    pub plant: PlantChoice,
    /// Settings of the rapier plant (ignored by the kinematic plant).
    #[serde(default)]
    pub physics: Physics,
    /// Where the controller's chassis pose comes from (`truth`, the default, or
    /// `odometry`); `awr simulate --feedback` overrides it.
    #[serde(default)]
    pub feedback: Feedback,
    /// Run the controller through the drive layer (chassis and joint limits, command
    /// timeout; docs/simulation.md). Absent: the controller is called directly.
    #[serde(default)]
    pub drive: Option<crate::drive::DriveSection>,
    /// A simulated gyro the robust odometry takes its yaw rate from (the plant's, with
    /// bias and noise; `crate::gyro`). Absent: no gyro.
    #[serde(default)]
    pub gyro: Option<crate::gyro::GyroSection>,
    /// Scheme II: the performance indices it follows as well as its posture reference
    /// (weights; docs/planning.md). Absent: none.
    #[serde(default)]
    pub follow: crate::follow::Follow,
    /// Skid-steer robots on the inverse family: the wheel-rate model and its ICR
    /// parameters (`crate::skid`); absent: the ICR model, calibrated on the plant before
    /// each run.
    #[serde(default)]
    pub skid_steer: crate::skid::SkidSteerSection,
}

/// The chassis pose the controller is fed back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedback {
    /// The plant's ground truth (with the scenario's pose noise).
    #[default]
    Truth,
    /// awr's odometry: the chassis twist estimated from the joint encoders by least squares
    /// on the rolling constraints, integrated from the start pose.
    Odometry,
    /// awr's robust odometry (awr-core's `Odometry`): the same constraints solved by
    /// iteratively reweighted least squares that down-weights slipping wheels, integrated
    /// exactly on SE(2).
    RobustOdometry,
}

impl Feedback {
    /// `"truth"` / `"odometry"`.
    pub fn key(self) -> &'static str {
        match self {
            Feedback::Truth => "truth",
            Feedback::Odometry => "odometry",
            Feedback::RobustOdometry => "robust_odometry",
        }
    }
}

/// The plant a scenario runs on, and the plant a run ran on ([`crate::Run::plant`],
/// `Plant::kind`); its [`PlantChoice::key`] is summary.json's `"plant"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlantChoice {
    /// awr's kinematic integrator.
    #[default]
    Kinematic,
    /// The rigid-body plant on rapier3d (crate awr-physics).
    Rapier,
}

impl PlantChoice {
    /// `"kinematic"` / `"rapier"`.
    pub fn key(self) -> &'static str {
        match self {
            PlantChoice::Kinematic => "kinematic",
            PlantChoice::Rapier => "rapier",
        }
    }
}

impl std::fmt::Display for PlantChoice {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// The rapier plant's settings in a scenario file (`physics:`); absent keys keep
/// awr-physics' defaults (docs/simulation.md).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Wheel–ground friction coefficient μ.
    pub mu: Option<f64>,
    /// Physics substeps per control step.
    pub substeps: Option<usize>,
    /// Wheel collider: `sphere` or `cylinder`.
    pub wheel_shape: Option<String>,
    /// Extra chassis mass (kg).
    pub payload: Option<f64>,
    /// Drive time constant of the rapier plant's joint drives (s); default: `actuator.tau`.
    pub drive_tau: Option<f64>,
    /// Reflected rotor inertia of each drive (kg·m²).
    pub armature: Option<f64>,
    /// rapier's solver iterations per physics step.
    pub solver_iterations: Option<usize>,
    /// Gauss–Seidel sweeps inside each solver iteration.
    pub pgs_iterations: Option<usize>,
    /// Drive model: `implicit` (rapier's joint motors) or `explicit` (awr's torques).
    pub drive: Option<String>,
    /// Solve friction in the solver's biased pass too (rapier's `friction_in_bias_pass`).
    pub friction_in_bias_pass: Option<bool>,
}

/// Bounds of scenario values: beyond these no run is meaningful (and some break the
/// plots: a path radius of 1e308 hangs the axis tick computation).
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    /// Longest duration, and longest actuator time constant (s).
    pub duration: f64,
    /// Largest length: path centre and radius, start position, noise (m).
    pub length: f64,
    /// Largest angle (rad).
    pub angle: f64,
    /// Largest angular rate: path and posture (rad/s).
    pub rate: f64,
    /// Largest reference speed along the path (m/s).
    pub speed: f64,
    /// Largest gain (1/s, or the PI gains).
    pub gain: f64,
}

/// The bounds [`Scenario::parse`] applies.
pub const LIMITS: Limits = Limits {
    duration: 1e6,
    length: 1e4,
    angle: 1e4,
    rate: 1e3,
    speed: 1e3,
    gain: 1e6,
};

/// The paper's scenario, as shipped in `scenarios/paper-circle.yaml`.
pub const PAPER_CIRCLE: &str = include_str!("../../../scenarios/paper-circle.yaml");

impl Scenario {
    /// Parse and check a scenario; `file` names it in messages. Every value must be
    /// finite, positive where it must be and within [`LIMITS`]; all problems of the file
    /// are reported together, each with the line of its key when it can be found.
    ///
    /// A `reference:` trajectory file is read relative to the scenario file's directory;
    /// its problems name it and their rows.
    pub fn parse(file: &str, text: &str) -> Result<Scenario, LoadErrors> {
        let mut s: Scenario = awr_model::spans::from_str(text).map_err(|e| {
            LoadErrors::single(Diagnostic::error(file, e.line, "scenario", &e.message))
        })?;
        let problems = s.check();
        let dir = std::path::Path::new(file)
            .parent()
            .unwrap_or(std::path::Path::new(""));
        let reference = s.build_reference(dir, &dir.to_string_lossy());
        if problems.is_empty() && reference.is_empty() {
            return Ok(s);
        }
        let keys = awr_model::spans::KeyLines::new(text);
        let diagnostics = problems
            .iter()
            .map(|(key, what)| Diagnostic::error(file, keys.line(key), "scenario", what))
            .chain(reference.iter().map(|p| match &p.file {
                Some((csv, line)) => Diagnostic::error(csv, *line, "trajectory", &p.message),
                None => Diagnostic::error(file, keys.line(&p.key), "scenario", &p.message),
            }))
            .collect();
        Err(LoadErrors { diagnostics })
    }

    /// Check `reference:` (and the heading it needs) and build it (a trajectory file from
    /// `dir`, named under `shown` in messages); the problems.
    fn build_reference(&mut self, dir: &std::path::Path, shown: &str) -> Vec<Problem> {
        let mut bad = match &self.reference {
            Some(r) => r.check(),
            None => Vec::new(),
        };
        let trajectory = matches!(self.reference, Some(Reference::Trajectory { .. }));
        if self.heading.mode == HeadingMode::Given && !trajectory {
            bad.push(Problem::at(
                "heading.mode",
                "heading.mode `given` takes the heading of a trajectory file (reference: {kind: trajectory}); use `constant` or `tangent`",
            ));
        }
        if let (Some(r), true) = (&self.reference, bad.is_empty()) {
            match r.build(dir, shown) {
                Ok(b) => {
                    if let (HeadingMode::Given, Built::Trajectory(t)) = (self.heading.mode, &b)
                        && !t.has_heading()
                    {
                        bad.push(Problem::at(
                            "heading.mode",
                            "heading.mode `given` needs a `heading` column in the trajectory file",
                        ));
                    }
                    self.built = Some(std::sync::Arc::new(b));
                }
                Err(p) => bad.extend(p),
            }
        }
        bad
    }

    /// Each trajectory column other than `t`, `x`, `y`, `heading` must name one of the
    /// robot's posture joints `posture` (as the description names them); `file` names the
    /// scenario when the file is not known.
    pub fn check_posture_joints(&self, posture: &[&str]) -> Result<(), LoadErrors> {
        let Some(Built::Trajectory(t)) = self.built.as_deref() else {
            return Ok(());
        };
        let diagnostics: Vec<Diagnostic> = t
            .posture_joints()
            .filter(|j| !posture.contains(j))
            .map(|j| {
                let known = if posture.is_empty() {
                    "this robot has none".to_string()
                } else {
                    format!("this robot's are {}", posture.join(", "))
                };
                Diagnostic::error(
                    t.file(),
                    Some(1),
                    "trajectory",
                    &format!("column `{j}` is not a posture joint ({known})"),
                )
            })
            .collect();
        if diagnostics.is_empty() {
            Ok(())
        } else {
            Err(LoadErrors { diagnostics })
        }
    }

    /// The same checks as [`Scenario::parse`]'s, for a scenario made in code (the default
    /// one a robot gets, a sweep's): `Err` names `file` and `what` (`default scenario
    /// `circle-r3-v0.5``), so a scenario no file could hold — more than 5 million steps,
    /// a path beyond [`LIMITS`] — never runs.
    /// A trajectory file of its `reference:` is read relative to the working directory.
    pub fn checked(mut self, file: &str, what: &str) -> Result<Scenario, LoadErrors> {
        let mut problems: Vec<String> = self.check().into_iter().map(|(_, m)| m).collect();
        if self.built.is_none() {
            let reference = self.build_reference(std::path::Path::new(""), "");
            problems.extend(reference.into_iter().map(|p| p.message));
        }
        if problems.is_empty() {
            return Ok(self);
        }
        let element = format!("{what} `{}`", self.name);
        let diagnostics = problems
            .iter()
            .map(|m| {
                Diagnostic::error(file, None, &element, m).with_help(
                    "give a scenario of your own with --scenario FILE (docs/simulation.md)",
                )
            })
            .collect();
        Err(LoadErrors { diagnostics })
    }

    /// Every problem of a parsed scenario: (key path, e.g. `path.radius`, message).
    pub(crate) fn check(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        let mut need = |key: &'static str, ok: bool, what: String| {
            if !ok {
                bad.push((key, what));
            }
        };
        let within = |x: f64, max: f64| x.is_finite() && x.abs() <= max;
        let lim = &LIMITS;
        need(
            "duration",
            self.duration > 0.0 && self.duration <= lim.duration,
            format!("duration must be positive and at most {:e} s", lim.duration),
        );
        let dt_ok = self.dt > 0.0 && self.dt.is_finite() && self.dt <= self.duration;
        need(
            "dt",
            dt_ok,
            "dt must be positive and at most the duration".into(),
        );
        if dt_ok && self.duration.is_finite() && self.duration / self.dt > 5e6 {
            need(
                "dt",
                false,
                "more than 5 million steps: increase dt or shorten the run".into(),
            );
        }
        need(
            "transient",
            self.transient >= 0.0 && self.transient < self.duration,
            "transient must be in [0, duration): the metrics after it need samples".into(),
        );
        need(
            "path",
            self.path.is_some() != self.reference.is_some(),
            "give the reference as one of `path:` (a circle) or `reference:` (waypoints, lines, figure_eight, trajectory)".into(),
        );
        let unit = Path {
            center: [0.0; 2],
            radius: 1.0,
            angular_speed: 0.0,
            start_angle: 0.0,
        };
        let p = self.path.as_ref().unwrap_or(&unit);
        need(
            "path.center",
            p.center.iter().all(|&c| within(c, lim.length)),
            format!(
                "path.center must be finite, at most {:e} m from the origin",
                lim.length
            ),
        );
        need(
            "path.radius",
            p.radius > 0.0 && p.radius <= lim.length,
            format!(
                "path.radius must be positive and at most {:e} m",
                lim.length
            ),
        );
        need(
            "path.angular_speed",
            within(p.angular_speed, lim.rate) && (p.angular_speed * p.radius).abs() <= lim.speed,
            format!(
                "path.angular_speed must be finite, at most {:e} rad/s, and radius · angular_speed at most {:e} m/s",
                lim.rate, lim.speed
            ),
        );
        need(
            "path.start_angle",
            within(p.start_angle, lim.angle),
            format!(
                "path.start_angle must be finite, at most {:e} rad",
                lim.angle
            ),
        );
        need(
            "heading.value",
            within(self.heading.value, lim.angle),
            format!("heading.value must be finite, at most {:e} rad", lim.angle),
        );
        let ph = &self.physics;
        need(
            "physics.mu",
            ph.mu
                .is_none_or(|m| m.is_finite() && (0.0..=10.0).contains(&m)),
            "physics.mu must be in [0, 10]".into(),
        );
        need(
            "physics.substeps",
            ph.substeps.is_none_or(|n| (1..=1000).contains(&n)),
            "physics.substeps must be in 1..=1000".into(),
        );
        need(
            "physics.wheel_shape",
            ph.wheel_shape
                .as_deref()
                .is_none_or(|w| w == "sphere" || w == "cylinder"),
            "physics.wheel_shape must be `sphere` or `cylinder`".into(),
        );
        need(
            "physics.payload",
            ph.payload
                .is_none_or(|m| m.is_finite() && (0.0..=1e4).contains(&m)),
            "physics.payload must be in [0, 1e4] kg".into(),
        );
        need(
            "physics.drive_tau",
            ph.drive_tau
                .is_none_or(|g| g.is_finite() && g > 0.0 && g <= 1.0),
            "physics.drive_tau must be in (0, 1] s".into(),
        );
        need(
            "physics.armature",
            ph.armature
                .is_none_or(|a| a.is_finite() && (0.0..=100.0).contains(&a)),
            "physics.armature must be in [0, 100] kg·m²".into(),
        );
        need(
            "physics.solver_iterations",
            ph.solver_iterations.is_none_or(|n| (1..=100).contains(&n)),
            "physics.solver_iterations must be in 1..=100".into(),
        );
        need(
            "physics.pgs_iterations",
            ph.pgs_iterations.is_none_or(|n| (1..=100).contains(&n)),
            "physics.pgs_iterations must be in 1..=100".into(),
        );
        need(
            "physics.drive",
            ph.drive
                .as_deref()
                .is_none_or(|d| d == "implicit" || d == "explicit"),
            "physics.drive must be `implicit` or `explicit`".into(),
        );
        let [x, y, psi] = self.start.pose;
        need(
            "start.pose",
            within(x, lim.length) && within(y, lim.length) && within(psi, lim.angle),
            format!(
                "start.pose must be finite: x, y at most {:e} m, ψ at most {:e} rad",
                lim.length, lim.angle
            ),
        );
        need(
            "posture.amplitude",
            within(self.posture.amplitude, lim.angle),
            format!(
                "posture.amplitude must be finite, at most {:e} rad",
                lim.angle
            ),
        );
        need(
            "posture.frequency",
            within(self.posture.frequency, lim.rate),
            format!(
                "posture.frequency must be finite, at most {:e} rad/s",
                lim.rate
            ),
        );
        let g = &self.gains;
        let gain = |k: f64| k >= 0.0 && k <= lim.gain;
        need(
            "gains.k_xi",
            g.k_xi.iter().all(|&k| gain(k)),
            format!("gains.k_xi must be in [0, {:e}]", lim.gain),
        );
        need(
            "gains.k_eta",
            gain(g.k_eta),
            format!("gains.k_eta must be in [0, {:e}]", lim.gain),
        );
        need(
            "gains.k_v",
            gain(g.k_v),
            format!("gains.k_v must be in [0, {:e}]", lim.gain),
        );
        need(
            "gains.k_track",
            g.k_track.is_none_or(|k| k.iter().all(|&k| gain(k))),
            format!("gains.k_track must be three gains in [0, {:e}]", lim.gain),
        );
        need(
            "gains.k_steer",
            gain(g.k_steer),
            format!("gains.k_steer must be in [0, {:e}]", lim.gain),
        );
        for (key, what) in self.follow.problems() {
            need(key, false, what);
        }
        let a = &self.actuator;
        if a.model == ActuatorModel::FirstOrder {
            need(
                "actuator.tau",
                a.tau > 0.0 && a.tau <= lim.duration,
                "actuator.tau and actuator.accel_limit must be positive".into(),
            );
            need(
                "actuator.accel_limit",
                a.accel_limit > 0.0 && a.accel_limit.is_finite(),
                "actuator.tau and actuator.accel_limit must be positive".into(),
            );
        } else {
            need(
                "actuator.tau",
                a.tau.is_finite() && a.accel_limit.is_finite(),
                "actuator.tau and actuator.accel_limit must be finite".into(),
            );
        }
        need(
            "actuator.kp",
            gain(a.kp) && gain(a.ki),
            format!("actuator.kp and actuator.ki must be in [0, {:e}]", lim.gain),
        );
        need(
            "noise.pose_sigma",
            self.noise.pose_sigma >= 0.0 && self.noise.pose_sigma <= lim.length,
            "noise.pose_sigma must be ≥ 0 and wheel_radius_error > -1".into(),
        );
        need(
            "wheel_radius_error",
            self.wheel_radius_error > -1.0 && self.wheel_radius_error <= 10.0,
            "noise.pose_sigma must be ≥ 0 and wheel_radius_error > -1".into(),
        );
        if let Some(d) = &self.drive {
            bad.extend(d.check());
        }
        if let Some(g) = &self.gyro {
            bad.extend(g.check());
        }
        bad.extend(self.skid_steer.check());
        bad.dedup_by(|a, b| a.1 == b.1);
        bad
    }

    /// What may make this scenario misbehave without being invalid: a step too long for
    /// the fastest rate of the closed loop. With λ the largest of the task gains K_ξ, K_η,
    /// the posture frequency and, for first-order drives, (1 + kp)/τ (the sampled PI loop
    /// around the lag), λ·dt above 2 is past the stability limit of the sampled drive loop
    /// and near RK4's (≈ 2.8). K of Scheme II is left out: only its null-space part acts.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        let g = &self.gains;
        let mut rates = vec![g.k_eta, self.posture.frequency.abs()];
        rates.extend(g.k_xi);
        if self.actuator.model == ActuatorModel::FirstOrder {
            rates.push((1.0 + self.actuator.kp) / self.actuator.tau);
        }
        if let Some(end) = self.built.as_deref().and_then(Built::end_time)
            && end > self.duration + 1e-9
        {
            w.push(format!(
                "the reference ends at t = {end:.3} s, after the run's duration {} s: the run stops before it",
                self.duration
            ));
        }
        let fastest = rates.iter().copied().fold(0.0, f64::max);
        if fastest * self.dt > 2.0 {
            w.push(format!(
                "dt = {} s is too long for the fastest rate of the loop ({fastest} 1/s): the run may be unstable; use dt ≤ {:.1e} s",
                self.dt,
                2.0 / fastest
            ));
        }
        w
    }
    /// The default scenario of a robot that is not the ROAMeR: one lap of a circle of
    /// `radius` (m) at `speed` (m/s) counter-clockwise, centred at `(0, radius)` so the
    /// reference starts at the origin heading along +x, the robot starting 0.1 m behind and
    /// 0.1 m to the right of it; `tangent` heading (face along the path) or a constant
    /// heading 0 (omnidirectional robots translate); no posture schedule; the paper's
    /// drives, step and gains otherwise; metrics after 3 s.
    #[must_use]
    pub fn circle(radius: f64, speed: f64, tangent: bool) -> Scenario {
        let mut s = Scenario::paper();
        let omega = speed / radius;
        s.name = format!(
            "circle-r{radius}-v{speed}{}",
            if tangent { "-tangent" } else { "" }
        );
        s.path = Some(Path {
            center: [0.0, radius],
            radius,
            angular_speed: omega,
            start_angle: -std::f64::consts::FRAC_PI_2,
        });
        s.heading = Heading {
            mode: if tangent {
                HeadingMode::Tangent
            } else {
                HeadingMode::Constant
            },
            value: 0.0,
        };
        s.start.pose = [-0.1, -0.1, 0.0];
        s.posture = Posture {
            amplitude: 0.0,
            frequency: 0.0,
        };
        s.duration = (std::f64::consts::TAU / omega * 1000.0).round() / 1000.0;
        s.transient = 3.0_f64.min(s.duration / 2.0);
        s
    }
    /// The path's speed (m/s): the circle's, or the highest speed of the reference.
    #[must_use]
    pub fn speed(&self) -> f64 {
        match (&self.built, &self.path) {
            (Some(b), _) => b.peak_speed(),
            (None, Some(p)) => (p.radius * p.angular_speed).abs(),
            (None, None) => 0.0,
        }
    }
    /// The paper's scenario.
    pub fn paper() -> Scenario {
        Scenario::parse("scenarios/paper-circle.yaml", PAPER_CIRCLE)
            .expect("the shipped scenario is valid")
    }
    /// Reference pose and its rate at time `t`.
    pub fn reference(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let r = self.reference_state(t);
        (r.pose, r.rate)
    }
    /// Reference pose, its rate and its second derivative at time `t` (the acceleration
    /// feed-forward's input).
    pub fn reference_state(&self, t: f64) -> ReferenceState {
        if let Some(b) = &self.built {
            let heading = match self.heading.mode {
                HeadingMode::Constant => BuiltHeading::Constant(self.heading.value),
                HeadingMode::Tangent => BuiltHeading::Tangent(self.heading.value),
                HeadingMode::Given => BuiltHeading::Given,
            };
            return b.state(t, heading);
        }
        let Some(p) = &self.path else {
            return ReferenceState {
                pose: [0.0; 3],
                rate: [0.0; 3],
                accel: [0.0; 3],
            };
        };
        let a = p.start_angle + p.angular_speed * t;
        let (s, c) = a.sin_cos();
        let pos = [p.center[0] + p.radius * c, p.center[1] + p.radius * s];
        let vel = [
            -p.radius * s * p.angular_speed,
            p.radius * c * p.angular_speed,
        ];
        let w2 = p.angular_speed * p.angular_speed;
        let acc = [-p.radius * c * w2, -p.radius * s * w2];
        let (psi, psi_dot) = match self.heading.mode {
            HeadingMode::Constant | HeadingMode::Given => (self.heading.value, 0.0),
            HeadingMode::Tangent => (vel[1].atan2(vel[0]) + self.heading.value, p.angular_speed),
        };
        ReferenceState {
            pose: [pos[0], pos[1], psi],
            rate: [vel[0], vel[1], psi_dot],
            accel: [acc[0], acc[1], 0.0],
        }
    }
    /// For each posture joint named in `joints`, the trajectory file's column that gives its
    /// reference (`None`: it follows the `posture:` schedule).
    #[must_use]
    pub fn posture_columns(&self, joints: &[&str]) -> Vec<Option<usize>> {
        let columns: Vec<&str> = match self.built.as_deref() {
            Some(Built::Trajectory(t)) => t.posture_joints().collect(),
            _ => Vec::new(),
        };
        joints
            .iter()
            .map(|j| columns.iter().position(|c| c == j))
            .collect()
    }
    /// Posture reference and rate at time `t` of a joint whose trajectory column is
    /// `column` ([`Scenario::posture_columns`]), else of the `posture:` schedule.
    #[must_use]
    pub fn posture_reference_of(&self, t: f64, column: Option<usize>) -> (f64, f64) {
        match (column, self.built.as_deref()) {
            (Some(c), Some(b)) => b.posture(c, t),
            _ => self.posture_reference(t),
        }
    }
    /// Posture reference and rate at time `t` of the `posture:` schedule (every posture
    /// joint alike).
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

#[cfg(test)]
mod tests {
    use super::*;

    fn with(replace: &[(&str, &str)]) -> Result<Scenario, String> {
        with_diagnostics(replace).map_err(|e| {
            e.diagnostics
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join("\n")
        })
    }

    fn with_diagnostics(replace: &[(&str, &str)]) -> Result<Scenario, LoadErrors> {
        let mut t = PAPER_CIRCLE.to_string();
        for (a, b) in replace {
            assert!(t.contains(a), "{a}");
            t = t.replacen(a, b, 1);
        }
        Scenario::parse("s.yaml", &t)
    }

    #[test]
    fn the_paper_scenario_is_valid_and_quiet() {
        assert!(Scenario::paper().warnings().is_empty());
    }

    #[test]
    fn absurd_values_are_errors_with_their_line() {
        // 1e308 hung the plots' tick computation; the speed wrote NaN metrics.
        let e = with(&[("radius: 1.0", "radius: 1e308")]).unwrap_err();
        assert!(
            e.contains("s.yaml:10: scenario: path.radius must be positive"),
            "{e}"
        );
        let e = with(&[("angular_speed: 0.8975979010256552", "angular_speed: 1e308")]).unwrap_err();
        assert!(e.contains("s.yaml:13: scenario: path.angular_speed"), "{e}");
        // All problems at once.
        let e = with(&[
            ("radius: 1.0", "radius: .nan"),
            ("center: [0.5, 0.0]", "center: [.inf, 0.0]"),
            ("k_eta: 10.0", "k_eta: -1"),
            ("pose_sigma: 0.0", "pose_sigma: .nan"),
            ("amplitude: 2.0943951023931953", "amplitude: 1e300"),
        ])
        .unwrap_err();
        assert_eq!(e.lines().count(), 6, "{e}"); // a NaN radius also fails the speed bound
        assert!(e.lines().all(|l| l.starts_with("error: s.yaml:")), "{e}");
    }

    #[test]
    fn a_long_step_warns() {
        let s = with(&[("dt: 0.001", "dt: 0.01")]).unwrap();
        let w = s.warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("dt = 0.01 s is too long"), "{}", w[0]);
    }
}
