//! The simulator: chassis pose in the world and joint states, each joint driven by its PI
//! velocity loop around an actuator model; the chassis moves as the rolling constraints
//! allow (least squares on `P Ẋ = Q q̇_actual`, the slip residual recorded); RK4. The
//! controller is fed back the true chassis pose or awr's odometry ([`odometry_step`]),
//! whose drift from the truth every run records.

use crate::geometry::{Geometry, polygon_sides};
use crate::plant::{KinematicPlant, Plant, PlantState, StageLaw};
use crate::scenario::{ActuatorModel, Feedback, Scenario};
use awr_control::laws::{path_following, posture_regulation, wrap_angle};
use awr_control::{KanayamaGains, TrackingFrame, twist_from_rates};
use awr_core::{ConstraintSystem, Controller, Family, StepInput, StepReport, Structure};

/// One recorded instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// True chassis pose `[x, y, ψ]`.
    pub pose: [f64; 3],
    /// Reference pose.
    pub reference: [f64; 3],
    /// Position error ‖(x, y) − (x_r, y_r)‖ (m).
    pub path_error: f64,
    /// Heading error ψ_r − ψ, wrapped (rad).
    pub heading_error: f64,
    /// Joint values.
    pub q: Vec<f64>,
    /// Actual joint rates.
    pub qdot: Vec<f64>,
    /// Commanded joint rates (controller output).
    pub qdot_cmd: Vec<f64>,
    /// Posture errors θ − θ_r, one per posture joint (rad).
    pub posture_error: Vec<f64>,
    /// Slip: on the kinematic plant the residual ‖P V − Q q̇‖ of the actual motion (the
    /// largest over the RK4 stages of the step that led here); on a physical plant the
    /// largest speed of a wheel's material point at its contact (m/s).
    pub slip: f64,
    /// The model residual ‖P V − Q q̇‖ of the sampled rates (m/s).
    pub residual: f64,
    /// Per wheel, the speed of its material point at the contact (physical plants; m/s).
    pub wheel_slip: Vec<f64>,
    /// Joint drive torques (physical plants; N·m).
    pub torque: Vec<f64>,
    /// Norm of the part of the torques that does no work on any motion the rolling
    /// constraints allow: the actuators fighting each other (N·m).
    pub fight: f64,
    /// Side lengths of the support triangle as the paper draws it: the polygon through the
    /// leg ends (caster steering axes) (m).
    pub sides: Vec<f64>,
    /// Side lengths of the polygon of the wheel contact points (m).
    pub contact_sides: Vec<f64>,
    /// The controller damped its solve in this step.
    pub damped: bool,
    /// The controller scaled rates to the limits in this step.
    pub scaled: bool,
    /// The controller reduced a rate that would have carried its joint across a position
    /// limit in this step (`StepReport::limited`).
    pub limited: bool,
    /// The scale factor it applied (1 when none).
    pub scale: f64,
    /// The slip the controller expected from its command (`StepReport::residual`).
    pub expected_slip: f64,
    /// The odometry's chassis pose `[x, y, ψ]` ([`odometry_step`] from the start pose).
    pub odometry: [f64; 3],
    /// Odometry drift: ‖(x, y)_odometry − (x, y)_true‖ (m).
    pub odometry_drift: f64,
    /// Odometry heading drift ψ_odometry − ψ_true, wrapped (rad).
    pub odometry_heading_drift: f64,
    /// The drift of a second odometry restarted from the true pose at the end of the
    /// transient (the drift of the tracking phase alone; 0 before it) (m).
    pub steady_odometry_drift: f64,
    /// Its heading drift (rad).
    pub steady_odometry_heading_drift: f64,
    /// The robust odometry's pose `[x, y, ψ]` (awr-core's `Odometry`: slip detection,
    /// exact SE(2) integration), from the start pose.
    pub robust_odometry: [f64; 3],
    /// Its drift ‖(x, y)_robust − (x, y)_true‖ (m).
    pub robust_odometry_drift: f64,
    /// Its heading drift (rad).
    pub robust_odometry_heading_drift: f64,
    /// The drift of a robust odometry restarted from the true pose at the end of the
    /// transient (m; 0 before it).
    pub robust_steady_odometry_drift: f64,
    /// Its heading drift (rad).
    pub robust_steady_odometry_heading_drift: f64,
    /// Wheels the robust odometry flagged as slipped in this step.
    pub slipped_wheels: usize,
    /// Diagonal of its pose covariance, `x, y, yaw` (m², rad²).
    pub robust_odometry_variance: [f64; 3],
}

/// A whole run.
#[derive(Debug, Clone)]
pub struct Run {
    /// Controller family used.
    pub family: Family,
    /// Where the chassis was tracked, for robots whose fixed wheels restrict the twist.
    pub tracking: Option<TrackingFrame>,
    /// The plant the run ran on.
    pub plant: crate::PlantChoice,
    /// The pose the controller was fed back.
    pub feedback: Feedback,
    /// Joint names (columns of `q`).
    pub joint_names: Vec<String>,
    /// Posture joints (columns).
    pub posture: Vec<usize>,
    /// Wheel names (the `slip_…` columns of a physical plant; empty on the kinematic plant).
    pub wheel_names: Vec<String>,
    /// Samples at every step, t = 0 first.
    pub samples: Vec<Sample>,
    /// Every time a joint reached one of its position limits (within [`LIMIT_REACHED`]),
    /// in time order: the joints the run could not move further.
    pub limit_hits: Vec<LimitHit>,
    /// Whether the run tracked its path and if not why ([`crate::verdict`]); `None` until
    /// it is judged.
    pub verdict: Option<crate::verdict::Verdict>,
    /// A skid-steer run with the ICR model: its parameters and, when the run calibrated
    /// them, the calibration.
    pub skid_steer: Option<crate::skid::SkidSteerUse>,
}

/// A joint within this distance of a position limit (rad, or m) has reached it.
pub const LIMIT_REACHED: f64 = 1e-3;

/// A reference other than the scenario's circle and sine schedule, for
/// [`simulate_with`]: a planned trajectory (awr-plan's), with its own posture reference per
/// posture joint and, for Scheme II, an extra null-space term (the gradient of a
/// performance index).
pub trait Reference {
    /// Chassis reference pose `[x, y, ψ]` and its world rate at `t`.
    fn pose(&self, t: f64) -> ([f64; 3], [f64; 3]);
    /// Posture references and rates at `t`, one per posture joint (`Structure::posture`
    /// order).
    fn posture(&self, t: f64, eta: &mut [f64], eta_dot: &mut [f64]);
    /// Scheme II: added to `Z = −∇V` at joint values `q` and time `t` (one entry per
    /// joint); nothing by default.
    fn z(&self, _q: &[f64], _t: f64, _z: &mut [f64]) {}
}

/// A joint reaching one of its position limits in a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LimitHit {
    /// The joint's name.
    pub joint: String,
    /// When it reached the limit (s).
    pub t: f64,
    /// The limit (rad, or m).
    pub limit: f64,
    /// `"upper"` or `"lower"`.
    pub side: &'static str,
}

/// Why a simulation cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The path-following task is planar; the robot is not.
    #[error("the simulator's path-following task is planar; `{0}` is spatial")]
    NotPlanar(String),
    /// The chosen scheme does not apply.
    #[error("{0}")]
    Control(#[from] awr_core::ControlError),
    /// The model could not be evaluated.
    #[error("{0}")]
    Model(#[from] awr_core::DimError),
    /// The heading reference asks for a motion the robot cannot make.
    #[error(
        "this robot's fixed wheels keep it moving along its heading (tracked at ({x:.3}, {y:.3}) m in the chassis frame), so it cannot hold a constant heading on a circle: use `heading: {{mode: tangent, value: 0}}`"
    )]
    InfeasibleHeading {
        /// Tracking point x (m).
        x: f64,
        /// Tracking point y (m).
        y: f64,
    },
    /// The state stopped being finite (a model or scenario far outside its range).
    #[error(
        "the simulation diverged at t = {0} s (the state is no longer finite); check the gains, the step and the actuator limits"
    )]
    Diverged(f64),
    /// A plant could not do what was asked (an engine's internal structure missing).
    #[error("the plant failed: {0}")]
    Plant(String),
}

/// Deterministic Gaussian noise (xorshift + Box–Muller).
pub(crate) struct Noise(pub(crate) u64);
impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub(crate) fn gauss(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// Body twist that the actual joint rates produce (least squares), and the slip residual.
pub fn body_motion(
    plant: &dyn ConstraintSystem,
    q: &[f64],
    qdot: &[f64],
) -> Result<([f64; 3], f64), SimError> {
    let (v, slip) = twist_from_rates(plant, q, &[], qdot)?;
    Ok(([v[0], v[1], v[2]], slip))
}

/// One step of awr's odometry: the chassis pose `pose` advanced over a control step `dt` in
/// which the joint encoders went from `q0` to `q1`. The mean joint rates `(q1 − q0)/dt` at
/// the midpoint configuration give the body twist by least squares on `P V = Q q̇`
/// ([`twist_from_rates`], the motion that slips least), integrated at the midpoint heading
/// (second order in `dt`). Wheels that slide make it drift: it only sees the joints.
pub fn odometry_step(
    model: &dyn ConstraintSystem,
    pose: [f64; 3],
    q0: &[f64],
    q1: &[f64],
    dt: f64,
) -> Result<[f64; 3], SimError> {
    let mid: Vec<f64> = q0.iter().zip(q1).map(|(a, b)| 0.5 * (a + b)).collect();
    let rates: Vec<f64> = q0.iter().zip(q1).map(|(a, b)| (b - a) / dt).collect();
    let v = body_motion(model, &mid, &rates)?.0;
    Ok(integrate_twist(pose, v, dt))
}

/// `pose` moved by the body twist `v` over `dt`, at the midpoint heading.
fn integrate_twist(pose: [f64; 3], v: [f64; 3], dt: f64) -> [f64; 3] {
    let w = awr_control::laws::world_from_body(pose[2] + 0.5 * dt * v[2], v);
    std::array::from_fn(|i| pose[i] + dt * w[i])
}

/// Position and heading drift of an odometry pose from the true one.
fn drift(odometry: [f64; 3], truth: [f64; 3]) -> (f64, f64) {
    (
        ((odometry[0] - truth[0]).powi(2) + (odometry[1] - truth[1]).powi(2)).sqrt(),
        wrap_angle(odometry[2] - truth[2]),
    )
}

/// The controller's joint-rate command at state `s` and time `t`, with the pose sensed as
/// `s.pose + pose_noise`.
/// What the control law needs besides the state: the controller, the robot's structure,
/// the scenario (references, gains) and the scheme.
struct Law<'a> {
    controller: &'a dyn Controller,
    st: &'a Structure<'a>,
    sc: &'a Scenario,
    family: Family,
    /// Nonholonomic robots: the tracking frame and Kanayama's gains.
    tracking: Option<(TrackingFrame, KanayamaGains)>,
    /// Per posture joint, its trajectory column (`Scenario::posture_columns`).
    posture_columns: Vec<Option<usize>>,
    /// The scenario's drive layer (`drive:`), which then runs every control step, and the
    /// model it evaluates.
    drive: Option<(
        &'a std::cell::RefCell<crate::drive::SimDrive>,
        &'a dyn ConstraintSystem,
    )>,
    /// A reference replacing the scenario's ([`simulate_with`]).
    custom: Option<&'a dyn Reference>,
    /// Scheme II: the steering that moves posture joints its null space cannot
    /// ([`crate::posture_steering`]).
    posture_steering: Option<crate::posture_steering::PostureSteering<'a>>,
    /// A skid-steer on the inverse family with the ICR model: its treads, the ICR
    /// parameters and the model its expected slip is measured with.
    skid: Option<(
        awr_control::SkidSteer,
        awr_control::IcrModel,
        &'a dyn ConstraintSystem,
    )>,
}

impl Law<'_> {
    /// The posture references and rates at `t`, one per posture joint.
    fn posture(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        if let Some(r) = self.custom {
            let np = self.posture_columns.len();
            let (mut eta, mut eta_dot) = (vec![0.0; np], vec![0.0; np]);
            r.posture(t, &mut eta, &mut eta_dot);
            return (eta, eta_dot);
        }
        self.posture_columns
            .iter()
            .map(|&c| self.sc.posture_reference_of(t, c))
            .unzip()
    }
    /// The chassis reference pose and world velocity at `t`: the scenario's, or for a
    /// tracked robot the chassis pose whose tracking point follows the scenario's path
    /// facing along it (a feasible reference).
    fn reference(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let (xi, xi_dot) = match self.custom {
            Some(r) => r.pose(t),
            None => self.sc.reference(t),
        };
        match self.tracking {
            None => (xi, xi_dot),
            Some((frame, _)) => {
                let speed = (xi_dot[0] * xi_dot[0] + xi_dot[1] * xi_dot[1]).sqrt();
                frame.chassis_reference(xi, speed, xi_dot[2])
            }
        }
    }

    /// One step of `family`: the controller's, or through the drive layer at time `t`.
    fn step(
        &self,
        t: f64,
        family: Family,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, SimError> {
        match self.drive {
            None => Ok(self.controller.step_into(family, input, out)?),
            Some((d, sys)) => d.borrow_mut().step(t, self.controller, sys, input, out),
        }
    }
}

/// Half the time step of [`Law::twist_rate`]'s central difference (s).
const TWIST_RATE_STEP: f64 = 1e-4;

impl Law<'_> {
    /// The task law's desired body twist at the sensed pose `xi` and time `t`.
    fn twist(&self, xi: [f64; 3], t: f64) -> [f64; 3] {
        let (xi_r, xi_r_dot) = self.reference(t);
        match self.tracking {
            None => path_following(self.sc.gains.k_xi, xi, xi_r, xi_r_dot),
            Some((frame, gains)) => frame.twist(gains, xi, xi_r, xi_r_dot),
        }
    }

    /// The desired chassis acceleration `V̇_db` the steering feed-forward needs: the rate
    /// of the law's twist along the motion it commands — the pose moving at `xdot` (the
    /// twist at `xi`, `t`) while the reference runs on — by a central difference over
    /// ±[`TWIST_RATE_STEP`] of [`Self::twist`]. Any reference and either law (the
    /// paper's, Kanayama's) alike; the heading's turn is in it (the twist is in the body
    /// frame).
    fn twist_rate(&self, xi: [f64; 3], t: f64, xdot: [f64; 3]) -> [f64; 3] {
        let h = TWIST_RATE_STEP;
        let w = awr_control::laws::world_from_body(xi[2], xdot);
        let at = |s: f64| self.twist(std::array::from_fn(|i| xi[i] + s * h * w[i]), t + s * h);
        let (a, b) = (at(1.0), at(-1.0));
        std::array::from_fn(|i| (a[i] - b[i]) / (2.0 * h))
    }
}

fn command(
    law: &Law,
    s: &PlantState,
    t: f64,
    pose_noise: [f64; 3],
    out: &mut [f64],
) -> Result<StepReport, SimError> {
    let Law {
        st,
        sc,
        family,
        tracking,
        custom,
        ..
    } = *law;
    let n = s.q.len();
    let np = st.posture.len();
    let (xi_r, xi_r_dot) = law.reference(t);
    let (eta_r, eta_r_dot) = law.posture(t);
    let sensed: [f64; 3] = std::array::from_fn(|i| s.pose[i] + pose_noise[i]);
    let xdot = match tracking {
        None => path_following(sc.gains.k_xi, sensed, xi_r, xi_r_dot),
        Some((frame, gains)) => frame.twist(gains, sensed, xi_r, xi_r_dot),
    };
    if let (Family::Inverse, Some((skid, model, sys))) = (family, &law.skid) {
        return crate::skid::icr_step(*sys, skid, model, &s.q, xdot, out);
    }
    let eta: Vec<f64> = st.posture.iter().map(|&c| s.q[c]).collect();
    Ok(match family {
        Family::Scheme1 => {
            let mut eta_dot = vec![0.0; np];
            posture_regulation(sc.gains.k_eta, &eta, &eta_r, &eta_r_dot, &mut eta_dot);
            let input = StepInput {
                eta_dot: &eta_dot,
                ..StepInput::new(&s.q, &[], &xdot)
            };
            law.step(t, Family::Scheme1, &input, out)?
        }
        Family::Scheme2 => {
            let mut z = vec![0.0; n];
            awr_control::posture_gradient(st, &s.q, &eta_r, sc.gains.k_v, &mut z);
            if sc.gains.posture_feedforward {
                for (&c, rate) in st.posture.iter().zip(&eta_r_dot) {
                    z[c] += rate;
                }
            }
            if let Some(r) = custom {
                r.z(&s.q, t, &mut z);
            }
            if let Some(ps) = &law.posture_steering {
                let mut rates = vec![0.0; np];
                posture_regulation(sc.gains.k_eta, &eta, &eta_r, &eta_r_dot, &mut rates);
                let mut eta_dot = vec![0.0; n];
                for (&c, r) in st.posture.iter().zip(rates) {
                    eta_dot[c] = r;
                }
                ps.add(&s.q, &xdot, &eta_dot, sc.gains.k_steer, &mut z)?;
            }
            let input = StepInput {
                z: &z,
                ..StepInput::new(&s.q, &[], &xdot)
            };
            law.step(t, Family::Scheme2, &input, out)?
        }
        f => {
            let xddot = if f == Family::Steered && sc.gains.steering_feedforward {
                law.twist_rate(sensed, t, xdot)
            } else {
                [0.0; 3]
            };
            let input = StepInput {
                k_steer: sc.gains.k_steer,
                xddot: &xddot,
                ..StepInput::new(&s.q, &[], &xdot)
            };
            law.step(t, f, &input, out)?
        }
    })
}

/// Simulate one controller family on the kinematic plant of `plant`, the robot the
/// controller was derived from; `controller` commands joint rates; `geometry` gives the
/// support polygon. (A plant that differs from the controller's model, e.g. by a
/// wheel-radius error: [`simulate_on`] with a [`KinematicPlant`] of the true robot.)
pub fn simulate(
    plant: &dyn ConstraintSystem,
    controller: &dyn Controller,
    geometry: &Geometry,
    sc: &Scenario,
    family: Family,
) -> Result<Run, SimError> {
    let mut kinematic = KinematicPlant::new(plant, sc);
    simulate_on(
        &mut kinematic,
        plant,
        plant,
        controller,
        geometry,
        sc,
        family,
    )
}

/// Simulate one controller family on any [`Plant`]. `model` is the kinematic model of the
/// plant's true robot: the residual `‖P V − Q q̇‖` and the actuators' fighting torque are
/// measured with it (for the kinematic plant, the plant itself). `nominal` is the model the
/// controller knows (the description, without the scenario's wheel-radius error): the
/// tracking frame and awr's odometry ([`odometry_step`]) use it, as on a real robot.
pub fn simulate_on(
    plant_: &mut dyn Plant,
    model: &dyn ConstraintSystem,
    nominal: &dyn ConstraintSystem,
    controller: &dyn Controller,
    geometry: &Geometry,
    sc: &Scenario,
    family: Family,
) -> Result<Run, SimError> {
    simulate_with(
        plant_, model, nominal, controller, geometry, sc, family, None,
    )
}

/// [`simulate_on`] with the chassis and posture references (and Scheme II's extra
/// null-space term) of `custom` instead of the scenario's path and posture schedule; the
/// scenario still gives the step, gains, drives, noise and start pose.
#[allow(clippy::too_many_arguments)]
pub fn simulate_with(
    plant_: &mut dyn Plant,
    model: &dyn ConstraintSystem,
    nominal: &dyn ConstraintSystem,
    controller: &dyn Controller,
    geometry: &Geometry,
    sc: &Scenario,
    family: Family,
    custom: Option<&dyn Reference>,
) -> Result<Run, SimError> {
    let plant = model;
    if !plant.planar() {
        return Err(SimError::NotPlanar(plant.name().to_string()));
    }
    let d = plant.dims();
    let st = plant.structure();
    let n = d.joints;
    let mut q0 = vec![0.0; n];
    let posture_names: Vec<&str> = st.posture.iter().map(|&c| plant.joint_name(c)).collect();
    let posture_columns = sc.posture_columns(&posture_names);
    let eta0 = match custom {
        Some(r) => {
            let (mut e, mut d) = (vec![0.0; st.posture.len()], vec![0.0; st.posture.len()]);
            r.posture(0.0, &mut e, &mut d);
            e
        }
        None => posture_columns
            .iter()
            .map(|&c| sc.posture_reference_of(0.0, c).0)
            .collect(),
    };
    for (&c, e) in st.posture.iter().zip(&eta0) {
        q0[c] = *e;
    }
    plant_.reset(sc.start.pose, &q0)?;
    let mut loops = crate::loops::DriveLoops::new(sc, st.rate_limits);
    let mut noise = Noise(sc.noise.seed.max(1));
    let steps = (sc.duration / sc.dt).round() as usize;
    let mut samples = Vec::with_capacity(steps + 1);
    let mut cmd = vec![0.0; n];
    let mut out = vec![0.0; n];
    // A robot whose fixed wheels restrict its twist is tracked at its tracking point
    // (Kanayama), on a reference it can follow; the Schemes need no such care.
    let frame = match family {
        Family::Scheme1 | Family::Scheme2 => None,
        _ => TrackingFrame::of(nominal, &q0)?,
    };
    if let Some(f) = frame
        && (sc.heading.mode != crate::scenario::HeadingMode::Tangent || sc.heading.value != 0.0)
    {
        return Err(SimError::InfeasibleHeading {
            x: f.point[0],
            y: f.point[1],
        });
    }
    // A skid-steer on the inverse family: the ICR model's wheel rates (parameters from the
    // scenario, else calibrated on this plant first), tracked at the chassis' ICR line.
    let mut frame = frame;
    let skid = match frame {
        Some(f)
            if family == Family::Inverse
                && f.rank == 2
                && sc.skid_steer.model == crate::skid::SkidModel::Icr
                && sc.drive.is_none() =>
        {
            awr_control::SkidSteer::of(nominal, &q0)?
        }
        _ => None,
    };
    let skid_steer = match &skid {
        None => None,
        Some(treads) => {
            let use_ = match sc.skid_steer.given() {
                Some(model) => crate::skid::SkidSteerUse {
                    model,
                    calibration: None,
                    fell_back: false,
                },
                None => {
                    let c = crate::skid::calibrate(plant_, nominal, treads, sc)?;
                    plant_.reset(sc.start.pose, &q0)?;
                    crate::skid::SkidSteerUse::calibrated(c)
                }
            };
            // A calibration that does not fit: the minimum-slip rates at the axles' centre.
            if let Some(f) = frame.as_mut().filter(|_| !use_.fell_back) {
                f.point = [use_.model.x_v, 0.0];
            }
            Some(use_)
        }
    };
    let drive = match &sc.drive {
        Some(section) => Some(std::cell::RefCell::new(crate::drive::SimDrive::new(
            nominal, family, section,
        )?)),
        None => None,
    };
    let law = Law {
        controller,
        st: &st,
        sc,
        family,
        tracking: frame.map(|f| (f, sc.gains.kanayama(sc.speed()))),
        posture_columns,
        drive: drive.as_ref().map(|d| (d, nominal)),
        custom,
        posture_steering: match family {
            Family::Scheme2 => crate::posture_steering::PostureSteering::of(nominal, &st),
            _ => None,
        },
        skid: skid
            .zip(skid_steer.as_ref().filter(|u| !u.fell_back))
            .map(|(t, u)| (t, u.model, nominal)),
    };
    // Odometry starts at the start pose (known) and integrates the encoder increments.
    let mut odometry = plant_.state().pose;
    let mut steady: Option<[f64; 3]> = None;
    let mut robust = crate::odometry::OdometryRunner::planar(nominal, odometry);
    let mut robust_steady: Option<crate::odometry::OdometryRunner> = None;
    let mut gyro = sc.gyro.map(crate::gyro::SimGyro::new);
    let mut psi_prev = plant_.state().pose[2];
    let mut q_prev = plant_.state().q.clone();
    let mut limit_hits: Vec<LimitHit> = Vec::new();
    // Per joint: at a limit at the previous sample (a hit is recorded when it gets there).
    let mut at_limit = vec![false; n];
    for k in 0..=steps {
        let t = k as f64 * sc.dt;
        let (xi_r, _) = law.reference(t);
        let (eta_r, _) = law.posture(t);
        // Sensing: the pose, optionally noisy (one draw per control step).
        let pose_noise: [f64; 3] = std::array::from_fn(|_| {
            if sc.noise.pose_sigma > 0.0 {
                sc.noise.pose_sigma * noise.gauss()
            } else {
                0.0
            }
        });
        let s = plant_.state().clone();
        for (j, was_at_limit) in at_limit.iter_mut().enumerate() {
            let (lo, up) = (st.lower_limits[j], st.upper_limits[j]);
            // A locked joint (equal limits) sits at its value by design.
            let side = if lo == up {
                None
            } else if s.q[j] >= up - LIMIT_REACHED {
                Some(("upper", up))
            } else if s.q[j] <= lo + LIMIT_REACHED {
                Some(("lower", lo))
            } else {
                None
            };
            if let (Some((side, limit)), false) = (side, *was_at_limit) {
                limit_hits.push(LimitHit {
                    joint: plant.joint_name(j).to_string(),
                    t,
                    limit,
                    side,
                });
            }
            *was_at_limit = side.is_some();
        }
        if k > 0 {
            odometry = odometry_step(nominal, odometry, &q_prev, &s.q, sc.dt)?;
            if let Some(p) = steady {
                steady = Some(odometry_step(nominal, p, &q_prev, &s.q, sc.dt)?);
            }
            let imu = gyro.as_mut().map_or(awr_core::Gyro::None, |g| {
                awr_core::Gyro::YawRate(g.read(psi_prev, s.pose[2], sc.dt))
            });
            robust.step(nominal, &q_prev, &s.q, sc.dt, imu)?;
            if let Some(r) = robust_steady.as_mut() {
                r.step(nominal, &q_prev, &s.q, sc.dt, imu)?;
            }
            q_prev.copy_from_slice(&s.q);
            psi_prev = s.pose[2];
        }
        if steady.is_none() && t >= sc.transient - 1e-12 {
            steady = Some(s.pose);
            robust_steady = Some(crate::odometry::OdometryRunner::planar(nominal, s.pose));
        }
        // The pose fed back: the truth (plus the pose sensor's noise), or the odometry (no
        // pose sensor, so no noise); held as an offset from the truth inside the step.
        let (offset, pose_noise) = match sc.feedback {
            Feedback::Truth => ([0.0; 3], pose_noise),
            Feedback::Odometry => (std::array::from_fn(|i| odometry[i] - s.pose[i]), [0.0; 3]),
            Feedback::RobustOdometry => {
                let r = robust.pose2();
                (std::array::from_fn(|i| r[i] - s.pose[i]), [0.0; 3])
            }
        };
        let report = command(&law, &s, t, add3(pose_noise, offset), &mut out)?;
        // A non-finite reference or command ends the run as a non-finite state does.
        if !xi_r.iter().chain(&out).chain(&eta_r).all(|x| x.is_finite()) {
            return Err(SimError::Diverged(t));
        }
        cmd.copy_from_slice(&out);
        let m = plant_.measure(&cmd)?;
        let (_, residual) = body_motion(plant, &s.q, &m.rates)?;
        let fight = crate::plant::fighting_torque(plant, &s.q, &m.torque)?;
        let eta: Vec<f64> = st.posture.iter().map(|&c| s.q[c]).collect();
        let contacts = geometry.contacts(&s.q);
        samples.push(Sample {
            t,
            pose: s.pose,
            reference: xi_r,
            path_error: ((s.pose[0] - xi_r[0]).powi(2) + (s.pose[1] - xi_r[1]).powi(2)).sqrt(),
            heading_error: wrap_angle(xi_r[2] - s.pose[2]),
            q: s.q.clone(),
            qdot: m.rates,
            qdot_cmd: cmd.clone(),
            posture_error: eta.iter().zip(&eta_r).map(|(e, r)| e - r).collect(),
            slip: m.slip,
            residual,
            wheel_slip: m.wheel_slip,
            torque: m.torque,
            fight,
            sides: polygon_sides(&geometry.leg_ends(&s.q)),
            contact_sides: polygon_sides(&contacts),
            damped: report.damped,
            scaled: report.scaled,
            limited: report.limited,
            scale: report.scale,
            expected_slip: report.residual,
            odometry,
            odometry_drift: drift(odometry, s.pose).0,
            odometry_heading_drift: drift(odometry, s.pose).1,
            steady_odometry_drift: steady.map_or(0.0, |p| drift(p, s.pose).0),
            steady_odometry_heading_drift: steady.map_or(0.0, |p| drift(p, s.pose).1),
            robust_odometry: robust.pose2(),
            robust_odometry_drift: drift(robust.pose2(), s.pose).0,
            robust_odometry_heading_drift: drift(robust.pose2(), s.pose).1,
            robust_steady_odometry_drift: robust_steady
                .as_ref()
                .map_or(0.0, |r| drift(r.pose2(), s.pose).0),
            robust_steady_odometry_heading_drift: robust_steady
                .as_ref()
                .map_or(0.0, |r| drift(r.pose2(), s.pose).1),
            slipped_wheels: robust.slipped.iter().filter(|&&x| x).count(),
            robust_odometry_variance: {
                let c = robust.odometry.pose_covariance();
                [c[0], c[7], c[35]]
            },
        });
        if k == steps {
            break;
        }
        let u: Vec<f64> = match sc.actuator.model {
            ActuatorModel::Ideal => cmd.clone(),
            ActuatorModel::FirstOrder => {
                let torque = samples.last().map_or(&[][..], |x: &Sample| &x.torque);
                let mut u = loops.step(plant, &s.q, &cmd, &s.v, torque, plant_.efforts(), sc.dt)?;
                if sc.actuator.allocation != crate::scenario::Allocation::None {
                    crate::allocation::apply(
                        &mut loops,
                        plant,
                        sc.actuator.allocation,
                        &s.q,
                        &cmd,
                        &s.v,
                        plant_.drive_gains(),
                        plant_.efforts(),
                        st.rate_limits,
                        &mut u,
                    )?;
                }
                u
            }
        };
        let mut stage = |state: &PlantState, tt: f64| -> Result<Vec<f64>, SimError> {
            // The drive layer is sampled once per step (its command held, as on a robot).
            if law.drive.is_some() {
                return Ok(cmd.clone());
            }
            let mut o = vec![0.0; n];
            command(&law, state, tt, add3(pose_noise, offset), &mut o)?;
            Ok(o)
        };
        let stage: &mut StageLaw = &mut stage;
        plant_.advance(t, sc.dt, &u, stage)?;
    }
    Ok(Run {
        family,
        tracking: frame,
        plant: plant_.kind(),
        feedback: sc.feedback,
        joint_names: (0..n).map(|i| plant.joint_name(i).to_string()).collect(),
        posture: st.posture.to_vec(),
        wheel_names: if samples
            .first()
            .is_some_and(|s: &Sample| !s.wheel_slip.is_empty())
        {
            (0..d.wheels)
                .map(|i| plant.wheel_name(i).to_string())
                .collect()
        } else {
            Vec::new()
        },
        samples,
        limit_hits,
        verdict: None,
        skid_steer,
    })
}

/// Metrics of a run (summary.json keys; "after the transient" = t ≥ `transient`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Path position error RMS after the transient (m).
    pub path_rms_m: f64,
    /// Path position error max after the transient (m).
    pub path_max_m: f64,
    /// Path position error RMS over the whole run (m).
    pub path_rms_all_m: f64,
    /// Path position error max over the whole run (m).
    pub path_max_all_m: f64,
    /// Heading error RMS after the transient (rad).
    pub heading_rms_rad: f64,
    /// Heading error max after the transient (rad).
    pub heading_max_rad: f64,
    /// Heading error RMS over the whole run (rad).
    pub heading_rms_all_rad: f64,
    /// Posture (hip) error RMS over all posture joints after the transient (rad).
    pub hip_rms_rad: f64,
    /// Posture error max after the transient (rad).
    pub hip_max_rad: f64,
    /// Posture error RMS over the whole run (rad).
    pub hip_rms_all_rad: f64,
    /// Largest slip residual over the whole run.
    pub slip_max: f64,
    /// Largest slip residual after the transient (m/s for planar robots).
    pub slip_max_after_transient: f64,
    /// Largest model residual ‖P V − Q q̇‖ after the transient (m/s).
    pub residual_max_after_transient: f64,
    /// Largest joint torque magnitude after the transient (physical plants; N·m).
    pub torque_max_nm: f64,
    /// RMS over joints and samples of the torques after the transient (N·m).
    pub torque_rms_nm: f64,
    /// RMS of the fighting torque (see [`Sample::fight`]) after the transient (N·m).
    pub fight_rms_nm: f64,
    /// RMS of the slip residual after the transient (m/s).
    pub slip_rms_mps: f64,
    /// Largest slip the controller expected from its own command after the transient
    /// (`StepReport::residual`: a skid-steer turning, steered wheels not aligned yet).
    pub expected_slip_max_after_transient: f64,
    /// Least factor the commanded rates were scaled by to respect the joint-rate limits.
    pub scale_min: f64,
    /// Shortest side of the support triangle (leg ends) over the run (m).
    pub triangle_side_min_m: f64,
    /// Longest side of the support triangle (leg ends) over the run (m).
    pub triangle_side_max_m: f64,
    /// Shortest side of the wheel-contact polygon over the run (m).
    pub contact_side_min_m: f64,
    /// Longest side of the wheel-contact polygon over the run (m).
    pub contact_side_max_m: f64,
    /// Steps where the controller scaled rates to the limits.
    pub scaled_steps: usize,
    /// Steps where damping was active.
    pub damped_steps: usize,
    /// Largest odometry drift ‖(x, y)_odometry − (x, y)_true‖ over the whole run (m).
    pub odometry_drift_max_m: f64,
    /// Largest odometry heading drift |ψ_odometry − ψ_true| over the whole run (rad).
    pub odometry_heading_drift_max_rad: f64,
    /// Largest drift after the transient of an odometry restarted from the true pose at the
    /// transient (the tracking phase alone) (m).
    pub odometry_drift_after_transient_m: f64,
    /// Its largest heading drift (rad).
    pub odometry_heading_drift_after_transient_rad: f64,
    /// The robust odometry's (slip detection) largest drift over the whole run (m).
    pub robust_odometry_drift_max_m: f64,
    /// Its largest heading drift over the whole run (rad).
    pub robust_odometry_heading_drift_max_rad: f64,
    /// The largest drift after the transient of a robust odometry restarted from the true
    /// pose at its end (m).
    pub robust_odometry_drift_after_transient_m: f64,
    /// Its largest heading drift (rad).
    pub robust_odometry_heading_drift_after_transient_rad: f64,
    /// Steps in which the robust odometry flagged at least one wheel as slipped.
    pub slip_flagged_steps: usize,
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| a[i] + b[i])
}

fn rms(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 { 0.0 } else { (s / n as f64).sqrt() }
}

fn max_abs(xs: impl Iterator<Item = f64>) -> f64 {
    xs.fold(0.0, |m: f64, x| m.max(x.abs()))
}

impl Run {
    /// The metrics.
    pub fn summary(&self, transient: f64) -> Summary {
        let after = || {
            self.samples
                .iter()
                .filter(move |s| s.t >= transient - 1e-12)
        };
        let all = || self.samples.iter();
        let sides = || self.samples.iter().flat_map(|s| s.sides.iter().copied());
        let csides = || {
            self.samples
                .iter()
                .flat_map(|s| s.contact_sides.iter().copied())
        };
        Summary {
            path_rms_m: rms(after().map(|s| s.path_error)),
            path_max_m: max_abs(after().map(|s| s.path_error)),
            path_rms_all_m: rms(all().map(|s| s.path_error)),
            path_max_all_m: max_abs(all().map(|s| s.path_error)),
            heading_rms_rad: rms(after().map(|s| s.heading_error)),
            heading_max_rad: max_abs(after().map(|s| s.heading_error)),
            heading_rms_all_rad: rms(all().map(|s| s.heading_error)),
            hip_rms_rad: rms(after().flat_map(|s| s.posture_error.iter().copied())),
            hip_max_rad: max_abs(after().flat_map(|s| s.posture_error.iter().copied())),
            hip_rms_all_rad: rms(all().flat_map(|s| s.posture_error.iter().copied())),
            slip_max: max_abs(all().map(|s| s.slip)),
            slip_max_after_transient: max_abs(after().map(|s| s.slip)),
            residual_max_after_transient: max_abs(after().map(|s| s.residual)),
            torque_max_nm: max_abs(after().flat_map(|s| s.torque.iter().copied())),
            torque_rms_nm: rms(after().flat_map(|s| s.torque.iter().copied())),
            fight_rms_nm: rms(after().map(|s| s.fight)),
            slip_rms_mps: rms(after().map(|s| s.slip)),
            expected_slip_max_after_transient: max_abs(after().map(|s| s.expected_slip)),
            scale_min: all().map(|s| s.scale).fold(1.0, f64::min),
            triangle_side_min_m: sides().fold(f64::INFINITY, f64::min),
            triangle_side_max_m: sides().fold(0.0, f64::max),
            contact_side_min_m: csides().fold(f64::INFINITY, f64::min),
            contact_side_max_m: csides().fold(0.0, f64::max),
            scaled_steps: all().filter(|s| s.scaled).count(),
            damped_steps: all().filter(|s| s.damped).count(),
            odometry_drift_max_m: max_abs(all().map(|s| s.odometry_drift)),
            odometry_heading_drift_max_rad: max_abs(all().map(|s| s.odometry_heading_drift)),
            odometry_drift_after_transient_m: max_abs(after().map(|s| s.steady_odometry_drift)),
            odometry_heading_drift_after_transient_rad: max_abs(
                after().map(|s| s.steady_odometry_heading_drift),
            ),
            robust_odometry_drift_max_m: max_abs(all().map(|s| s.robust_odometry_drift)),
            robust_odometry_heading_drift_max_rad: max_abs(
                all().map(|s| s.robust_odometry_heading_drift),
            ),
            robust_odometry_drift_after_transient_m: max_abs(
                after().map(|s| s.robust_steady_odometry_drift),
            ),
            robust_odometry_heading_drift_after_transient_rad: max_abs(
                after().map(|s| s.robust_steady_odometry_heading_drift),
            ),
            slip_flagged_steps: all().filter(|s| s.slipped_wheels > 0).count(),
        }
    }
}
