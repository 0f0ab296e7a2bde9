//! A spatial robot on rough ground (the paper's framework in 3D, which it lists as future
//! work): the rover's chassis pose in space, its passive suspension (rockers, bogies)
//! following the terrain, each wheel's contact angle γ from where it touches, and two
//! controllers compared on the same run:
//!
//! - `naive`: every wheel at the same speed `v / r`, steering by flat-ground Ackermann
//!   geometry — what a rover without its spatial model does;
//! - `spatial`: wheel and steering rates from the spatial `P(q, γ)`, `Q(q, γ)` with `Q` split
//!   into actuated and passive columns, the contact angles from the terrain: the task fixes
//!   the chassis' `(v_x, v_y, ω_z)`; the actuated rates are solved together with the passive
//!   rates and the chassis' `(v_z, ω_x, ω_y)` — the motion the terrain allows — from
//!   `Q_a q̇_a + Q_p q̇_p − P_free Ẋ_free = P_task Ẋ_task` (least norm among the exact
//!   solutions). Feeding back *measured* passive and pitch rates instead lets the rover's
//!   free motion (a rocker-bogie without a differential can pitch its chassis freely) loop
//!   back into the command: it drifted and slipped in our runs.
//!
//! Both share the steering and the outer loop: cross-track and heading feedback, and along
//! the track `k_x` ([`along_track_speed`]: the distance lost where the wheels spin is made
//! up). Two rockers on the chassis with parallel axes are a differential
//! ([`RoverColumns::differential`]): its row `q̇_l + s q̇_r = 0` is in the spatial solve and
//! in the kinematic plant, else the chassis pitch is free (and, the chassis frame off the
//! rocker axis, an exact solution with the wheels at rest exists).
//!
//! The loop runs against a [`RoverPlant`]: the ground truth (chassis pose in space, joint
//! values) comes from it, the contact angles from the terrain at the wheels' actual
//! positions. [`KinematicRover`] is awr's own; awr-physics has a rigid-body one on rapier
//! (a heightfield ground, gravity holding the suspension on it).
//!
//! The kinematic plant: given the actuated rates, the chassis twist and the passive rates
//! are the least-squares solution of `[P | −Q_p] (Ẋ, q̇_p) = Q_a q̇_a` — the motion that
//! slips least — and the residual is the slip. After each step, the wheels are put back on
//! the ground (Gauss–Newton on the chassis height, roll, pitch and the passive joints) so
//! the integration does not drift off the surface. Drives are ideal (joint rates follow the
//! commands): the comparison is about the model, not the actuators.

use crate::terrain::Terrain;
use awr_core::ConstraintSystem;
use awr_model::{Diagnostic, LoadErrors, Robot};
use nalgebra::{DMatrix, DVector, Matrix3, Rotation3, Vector3};
use serde::Deserialize;

/// The shipped rough-ground scenario (`scenarios/rover-terrain.yaml`).
pub const ROVER_TERRAIN: &str = include_str!("../../../scenarios/rover-terrain.yaml");

/// A rough-ground scenario: a straight run along world x over a terrain.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RoverScenario {
    /// Name.
    pub name: String,
    /// Duration (s).
    pub duration: f64,
    /// Step (s).
    pub dt: f64,
    /// Metrics after this time (s).
    pub transient: f64,
    /// Commanded forward speed (m/s, chassis x).
    pub speed: f64,
    /// Start position along x (m).
    pub start_x: f64,
    /// Cross-track gain (1/s) and heading gain (1/s) of both controllers.
    pub k_y: f64,
    /// Heading gain (1/s).
    pub k_psi: f64,
    /// Steering-angle gain of the naive controller (1/s).
    pub k_steer: f64,
    /// Along-track gain of both controllers (1/s; default 0: none): the forward speed
    /// commanded is `speed + k_x (x_ref − x)`, `x_ref` the start plus `speed · t`, the
    /// correction at most half the speed either way ([`along_track_speed`]), so distance
    /// lost where the wheels slip (a step's face, a ramp) is made up.
    #[serde(default)]
    pub k_x: f64,
    /// Integral gain of the wheel-rate loops around the plant's drives (1/s; default 0:
    /// none), both controllers alike: each wheel's command gains `k_i_wheel` times the
    /// integral of its desired rate less its measured one (the joint angle's change over the
    /// control step), the added term at most one nominal wheel rate `|speed| / r`
    /// (anti-windup). A drive that lags under load (a velocity loop without integral
    /// action) turns its wheel slower than commanded, the more the more it carries; ideal
    /// drives (the kinematic plant) leave the integral at zero.
    #[serde(default)]
    pub k_i_wheel: f64,
    /// Where the spatial controller's contact angles come from (default `terrain`).
    #[serde(default)]
    pub contact_angles: ContactAngles,
    /// The fastest the controller's contact angles may change (rad/s; 0: no limit): where
    /// a wheel meets a step's edge its contact jumps round the rim, and the command follows
    /// it at this rate, not in one step. Unset: the plant's
    /// ([`RoverPlant::default_gamma_rate`]: none on the kinematic plant, whose ideal drives
    /// follow any command; [`DEFAULT_GAMMA_RATE`] on a physical one).
    #[serde(default)]
    pub gamma_rate: Option<f64>,
    /// The fastest a wheel's rim may turn, as a multiple of the commanded forward speed
    /// (default 0: no cap; else at least 1): past it the whole joint-rate command is
    /// scaled down ([`crate::rover_cap::cap_wheel_speeds`]), both controllers alike.
    #[serde(default)]
    pub wheel_speed_cap: f64,
    /// The ground.
    pub terrain: Terrain,
}

/// The contact angles' rate limit on a physical plant when the scenario sets none
/// ([`RoverScenario::gamma_rate`], rad/s).
pub const DEFAULT_GAMMA_RATE: f64 = 5.0;

/// Where the spatial controller's contact angles come from (scenario key `contact_angles`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactAngles {
    /// The terrain model at the wheels' measured positions (the map is known).
    #[default]
    Terrain,
    /// Sensed: the direction of the ground's normal force on each wheel, as a force sensor
    /// on the wheel axle reads it (the plant's [`RoverPlant::sensed_contacts`]).
    Sensed,
    /// Estimated from the measured chassis pose and suspension angles: a wheel that rolls
    /// moves its centre along the ground, so its contact lies across the centre's velocity
    /// (finite differences over a control step), in the wheel plane, below the axle; held
    /// while the wheel barely moves.
    Estimated,
}

impl ContactAngles {
    /// `terrain` / `sensed` / `estimated`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            ContactAngles::Terrain => "terrain",
            ContactAngles::Sensed => "sensed",
            ContactAngles::Estimated => "estimated",
        }
    }
}

impl RoverScenario {
    /// Parse a rough-ground scenario; `file` names it in messages.
    pub fn parse(file: &str, text: &str) -> Result<RoverScenario, LoadErrors> {
        let s: RoverScenario = awr_model::spans::from_str(text).map_err(|e| {
            LoadErrors::single(Diagnostic::error(file, e.line, "scenario", &e.message))
        })?;
        let ok = s.duration > 0.0
            && s.duration <= 1e4
            && s.dt > 0.0
            && s.dt <= s.duration
            && s.duration / s.dt <= 1e6
            && s.transient >= 0.0
            && s.transient < s.duration
            && s.speed.is_finite()
            && s.speed.abs() <= 10.0
            && s.start_x.is_finite()
            && [
                s.k_y,
                s.k_psi,
                s.k_steer,
                s.k_x,
                s.k_i_wheel,
                s.gamma_rate.unwrap_or(0.0),
                s.wheel_speed_cap,
            ]
            .iter()
            .all(|k| k.is_finite() && *k >= 0.0 && *k <= 1e4)
            && (s.wheel_speed_cap == 0.0 || s.wheel_speed_cap >= 1.0);
        if !ok {
            return Err(LoadErrors::single(Diagnostic::error(
                file,
                None,
                "scenario",
                "duration, dt (at most 10⁶ steps), transient (< duration), speed (|v| ≤ 10 m/s), the gains and gamma_rate (0 to 10⁴) must be finite and in range, wheel_speed_cap 0 (none) or 1 to 10⁴",
            )));
        }
        Ok(s)
    }
    /// The shipped scenario.
    #[must_use]
    pub fn shipped() -> RoverScenario {
        RoverScenario::parse("scenarios/rover-terrain.yaml", ROVER_TERRAIN)
            .expect("the shipped scenario is valid")
    }
}

/// Which rover controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RoverController {
    /// Equal wheel speeds, flat Ackermann steering.
    Naive,
    /// The spatial model with measured passive rates and terrain contact angles.
    Spatial,
}

impl RoverController {
    /// `naive` / `spatial` (summary.json keys).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            RoverController::Naive => "naive",
            RoverController::Spatial => "spatial",
        }
    }
}

/// One instant of a rover run.
#[derive(Debug, Clone, PartialEq)]
pub struct RoverSample {
    /// Time (s).
    pub t: f64,
    /// Chassis `[x, y, z, roll, pitch, yaw]` (m, rad; yaw–pitch–roll).
    pub pose: [f64; 6],
    /// Joint values (assembled order).
    pub q: Vec<f64>,
    /// Contact angle of each wheel the controller used (rad; the scenario's
    /// `contact_angles` source, rate-limited).
    pub gamma: Vec<f64>,
    /// Contact angle of each wheel from the terrain where it is (rad).
    pub gamma_terrain: Vec<f64>,
    /// The joint-rate command held over the next step (assembled order; rad/s, m/s).
    pub command: Vec<f64>,
    /// Wheel centres in the world (m).
    pub centres: Vec<[f64; 3]>,
    /// Slip: `‖P Ẋ − Q q̇‖` of the motion (m/s).
    pub slip: f64,
    /// Largest |gap| between a wheel and the ground after the step's projection (m).
    pub gap: f64,
}

/// A rover run.
#[derive(Debug, Clone)]
pub struct RoverRun {
    /// Controller.
    pub controller: RoverController,
    /// Joint names (assembled order).
    pub joint_names: Vec<String>,
    /// Wheel radii (m).
    pub radii: Vec<f64>,
    /// The wheels' columns (assembled order).
    pub wheel_cols: Vec<usize>,
    /// The samples.
    pub samples: Vec<RoverSample>,
}

/// Metrics of a rover run (summary.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RoverSummary {
    /// Cross-track error RMS after the transient (m).
    pub path_rms_m: f64,
    /// Heading (yaw) RMS after the transient (rad).
    pub heading_rms_rad: f64,
    /// Largest slip after the transient (m/s).
    pub slip_max_after_transient: f64,
    /// Slip RMS after the transient (m/s).
    pub slip_rms_mps: f64,
    /// Distance travelled along x (m).
    pub progress_m: f64,
    /// Largest |gap| between a wheel and the ground after projection (m).
    pub gap_max_m: f64,
    /// Range of the chassis pitch over the run (rad).
    pub pitch_range_rad: [f64; 2],
    /// RMS after the transient, over the wheels, of the controller's contact angle less
    /// the terrain's where the wheel is (rad): 0 with `contact_angles: terrain` and no rate
    /// limit.
    pub gamma_error_rms_rad: f64,
    /// Largest change of a wheel's rate command from one control step to the next after
    /// the transient (rad/s).
    pub wheel_rate_jump_max_radps: f64,
}

impl RoverRun {
    /// The metrics.
    #[must_use]
    pub fn summary(&self, transient: f64) -> RoverSummary {
        let after: Vec<&RoverSample> = self
            .samples
            .iter()
            .filter(|s| s.t >= transient - 1e-12)
            .collect();
        let rms = |f: &dyn Fn(&RoverSample) -> f64| {
            let n = after.len().max(1) as f64;
            (after.iter().map(|s| f(s) * f(s)).sum::<f64>() / n).sqrt()
        };
        let first = self.samples.first().map_or(0.0, |s| s.pose[0]);
        let last = self.samples.last().map_or(0.0, |s| s.pose[0]);
        RoverSummary {
            path_rms_m: rms(&|s| s.pose[1]),
            heading_rms_rad: rms(&|s| s.pose[5]),
            slip_max_after_transient: after.iter().map(|s| s.slip).fold(0.0, f64::max),
            slip_rms_mps: rms(&|s| s.slip),
            progress_m: last - first,
            gap_max_m: self.samples.iter().map(|s| s.gap).fold(0.0, f64::max),
            pitch_range_rad: [
                self.samples
                    .iter()
                    .map(|s| s.pose[4])
                    .fold(f64::INFINITY, f64::min),
                self.samples
                    .iter()
                    .map(|s| s.pose[4])
                    .fold(f64::NEG_INFINITY, f64::max),
            ],
            gamma_error_rms_rad: rms(&|s| {
                let n = s.gamma.len().max(1) as f64;
                let sq: f64 = s
                    .gamma
                    .iter()
                    .zip(&s.gamma_terrain)
                    .map(|(a, b)| {
                        let e = (a - b + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                            - std::f64::consts::PI;
                        e * e
                    })
                    .sum();
                (sq / n).sqrt()
            }),
            wheel_rate_jump_max_radps: after
                .windows(2)
                .flat_map(|w| {
                    self.wheel_cols
                        .iter()
                        .map(move |&c| (w[1].command[c] - w[0].command[c]).abs())
                })
                .fold(0.0, f64::max),
        }
    }
}

/// The plant a rover run drives: ground truth, the slip it measures, one step.
pub trait RoverPlant {
    /// Which plant this is (summary.json's `"plant"` is its key).
    fn kind(&self) -> crate::PlantChoice;
    /// Chassis `[x, y, z, roll, pitch, yaw]` (m, rad; yaw–pitch–roll) now.
    fn pose(&self) -> [f64; 6];
    /// Joint values now (assembled order).
    fn q(&self) -> Vec<f64>;
    /// The slip at the current sample under the joint-rate command `u` (m/s; the kinematic
    /// plant's least-squares residual, a physical plant's contact velocities) and the
    /// largest |gap| between a wheel and the ground (m).
    fn measure(&mut self, u: &[f64]) -> Result<(f64, f64), crate::SimError>;
    /// Advance `dt` with the joint-rate command `u` held (passive columns ignored).
    fn advance(&mut self, dt: f64, u: &[f64]) -> Result<(), crate::SimError>;
    /// Per wheel, the unit direction (world) from the wheel's centre to where the ground
    /// pushes on it as the plant senses it — a force sensor on the wheel axle — or `None`
    /// for a wheel off the ground.
    fn sensed_contacts(&self) -> Vec<Option<[f64; 3]>>;
    /// The contact angles' rate limit when the scenario sets none (rad/s, 0: none): a
    /// physical plant's drives cannot follow a jump ([`DEFAULT_GAMMA_RATE`]).
    fn default_gamma_rate(&self) -> f64 {
        DEFAULT_GAMMA_RATE
    }
}

pub use awr_model::suspension::{RoverColumns, rover_columns};

/// A wheel's placement in the world ([`Rig::wheels`]).
struct WheelPose {
    centre: Vector3<f64>,
    axle: Vector3<f64>,
    /// Wheel joint frame → world.
    joint: Matrix3<f64>,
}

/// Where a wheel touches the terrain ([`Rig::contacts`]).
struct WheelContact {
    gap: f64,
    gamma: f64,
    centre: [f64; 3],
    direction: [f64; 3],
}

/// What the rover simulation needs of a robot, computed once.
#[derive(Clone)]
struct Rig<'a> {
    robot: &'a Robot,
    sys: &'a dyn ConstraintSystem,
    assembled: Vec<usize>,
    passive: Vec<usize>,
    /// The differential ([`RoverColumns::differential`]) by the rockers' places in
    /// `passive`.
    differential: Option<(usize, usize, f64)>,
    wheel_cols: Vec<usize>,
    steer_cols: Vec<usize>,
    radii: Vec<f64>,
    downs: Vec<[f64; 3]>,
}

fn rotation(pose: &[f64; 6]) -> Rotation3<f64> {
    Rotation3::from_euler_angles(pose[3], pose[4], pose[5])
}

impl<'a> Rig<'a> {
    fn new(robot: &'a Robot, sys: &'a dyn ConstraintSystem) -> Self {
        let cols = rover_columns(robot);
        let place = |c: usize| cols.passive.iter().position(|&p| p == c);
        Rig {
            robot,
            sys,
            differential: cols
                .differential
                .and_then(|(l, r, s)| Some((place(l)?, place(r)?, s))),
            passive: cols.passive,
            wheel_cols: cols.wheels,
            steer_cols: cols.steering,
            radii: robot
                .wheels
                .iter()
                .map(|w| robot.value(&w.radius))
                .collect(),
            downs: awr_model::geometry::reference_downs(robot),
            assembled: robot.assembled_joints(),
        }
    }

    /// Per wheel at `pose`, `q`: its centre and axle in the world and the rotation from its
    /// wheel joint's frame to the world.
    fn wheels(&self, pose: &[f64; 6], q: &[f64]) -> Vec<WheelPose> {
        let (motion, _) = self
            .robot
            .frames(&awr_model::geometry::by_joint(&self.assembled, q));
        let rot = rotation(pose);
        let p = Vector3::new(pose[0], pose[1], pose[2]);
        self.robot
            .wheels
            .iter()
            .map(|w| {
                let f = &motion[w.joint];
                let a_local = self.robot.joints[w.joint].axis;
                let centre_c = f.point(a_local.map(|x| x * w.axle_offset));
                let joint = rot.matrix() * Matrix3::from_fn(|k, m| f.r[k][m]);
                WheelPose {
                    centre: rot * Vector3::from(centre_c) + p,
                    axle: joint * Vector3::from(a_local),
                    joint,
                }
            })
            .collect()
    }

    /// Wheel `i`'s contact angle for the world direction `d` from its centre to the
    /// contact: from the reference down direction to `d`, about the axle (right-hand rule),
    /// in the wheel joint's frame.
    fn gamma(&self, i: usize, w: &WheelPose, d: [f64; 3]) -> f64 {
        let dl = w.joint.transpose() * Vector3::from(d);
        let d0 = Vector3::from(self.downs[i]);
        let al = Vector3::from(self.robot.joints[self.robot.wheels[i].joint].axis);
        d0.cross(&dl).dot(&al).atan2(d0.dot(&dl))
    }

    /// Per wheel: (gap, contact angle, centre in the world, unit direction from the centre
    /// to the contact in the world), where the terrain says it touches.
    fn contacts(&self, terrain: &Terrain, pose: &[f64; 6], q: &[f64]) -> Vec<WheelContact> {
        self.wheels(pose, q)
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let (gap, _, d) = terrain.contact(w.centre.into(), w.axle.into(), self.radii[i]);
                WheelContact {
                    gap,
                    gamma: self.gamma(i, w, d),
                    centre: w.centre.into(),
                    direction: d,
                }
            })
            .collect()
    }

    /// `P`, `Q` at `q`, `gamma`.
    fn matrices(
        &self,
        q: &[f64],
        gamma: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), crate::SimError> {
        let d = self.sys.dims();
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        self.sys.eval_into(q, gamma, &mut p, &mut qm)?;
        Ok((
            DMatrix::from_vec(d.rows, d.body, p),
            DMatrix::from_vec(d.rows, d.joints, qm),
        ))
    }

    /// Put the wheels back on the ground: Gauss–Newton (least norm) on the chassis height,
    /// roll, pitch and the passive joints. Returns the largest |gap| left.
    fn project(&self, terrain: &Terrain, pose: &mut [f64; 6], q: &mut [f64]) -> f64 {
        let nv = 3 + self.passive.len();
        // The wheels' gaps, and the differential's `q_l + s q_r` (held at 0).
        let gaps = |pose: &[f64; 6], q: &[f64]| -> Vec<f64> {
            let mut g: Vec<f64> = self
                .contacts(terrain, pose, q)
                .iter()
                .map(|c| c.gap)
                .collect();
            if let Some((l, r, s)) = self.differential {
                g.push(q[self.passive[l]] + s * q[self.passive[r]]);
            }
            g
        };
        let apply = |pose: &mut [f64; 6], q: &mut [f64], u: &[f64]| {
            pose[2] += u[0];
            pose[3] += u[1];
            pose[4] += u[2];
            for (k, &c) in self.passive.iter().enumerate() {
                q[c] += u[3 + k];
            }
        };
        let mut g = gaps(pose, q);
        for _ in 0..30 {
            if g.iter().all(|x| x.abs() < 1e-9) {
                break;
            }
            let eps = 1e-7;
            let mut j = DMatrix::zeros(g.len(), nv);
            for v in 0..nv {
                let (mut p2, mut q2) = (*pose, q.to_vec());
                let mut u = vec![0.0; nv];
                u[v] = eps;
                apply(&mut p2, &mut q2, &u);
                let g2 = gaps(&p2, &q2);
                for w in 0..g.len() {
                    j[(w, v)] = (g2[w] - g[w]) / eps;
                }
            }
            let Ok(pinv) = j.pseudo_inverse(1e-9) else {
                break;
            };
            let mut du = -(pinv * DVector::from_vec(g.clone()));
            // Limit the step (the gap is only piecewise smooth at a step's edge).
            let big = du.amax();
            if big > 0.02 {
                du *= 0.02 / big;
            }
            apply(pose, q, du.as_slice());
            g = gaps(pose, q);
        }
        g.iter()
            .take(self.radii.len())
            .fold(0.0, |m: f64, x| m.max(x.abs()))
    }
}

/// awr's kinematic rover plant: the least-squares motion of `[P | −Q_p] (Ẋ, q̇_p) = Q_a q̇_a`
/// (ideal drives), an explicit step, then every wheel put back on the ground.
pub struct KinematicRover<'a> {
    rig: Rig<'a>,
    terrain: &'a Terrain,
    pose: [f64; 6],
    q: Vec<f64>,
    gap: f64,
}

impl<'a> KinematicRover<'a> {
    /// The rover at rest on the scenario's terrain at `start_x`, heading along x.
    pub fn new(robot: &'a Robot, sys: &'a dyn ConstraintSystem, sc: &'a RoverScenario) -> Self {
        let rig = Rig::new(robot, sys);
        let terrain = &sc.terrain;
        let mut pose = [sc.start_x, 0.0, 0.0, 0.0, 0.0, 0.0];
        let mut q = vec![0.0; rig.assembled.len()];
        // Drop the chassis until the wheels touch, then put every wheel on the ground.
        let low = rig
            .contacts(terrain, &pose, &q)
            .iter()
            .map(|c| c.gap)
            .fold(f64::INFINITY, f64::min);
        pose[2] -= low;
        let gap = rig.project(terrain, &mut pose, &mut q);
        KinematicRover {
            rig,
            terrain,
            pose,
            q,
            gap,
        }
    }

    /// The chassis twist and passive rates that slip least under `u`, and the residual.
    fn solve(&self, u: &[f64]) -> Result<(DVector<f64>, f64), crate::SimError> {
        let rig = &self.rig;
        let contacts = rig.contacts(self.terrain, &self.pose, &self.q);
        let gamma: Vec<f64> = contacts.iter().map(|c| c.gamma).collect();
        let (p, qm) = rig.matrices(&self.q, &gamma)?;
        let np = rig.passive.len();
        // The contacts' rows, and the differential's `q̇_l + s q̇_r = 0` below them.
        let rows = p.nrows() + usize::from(rig.differential.is_some());
        let mut a = DMatrix::zeros(rows, 6 + np);
        a.view_mut((0, 0), (p.nrows(), 6)).copy_from(&p);
        for (k2, &c) in rig.passive.iter().enumerate() {
            for i in 0..p.nrows() {
                a[(i, 6 + k2)] = -qm[(i, c)];
            }
        }
        if let Some((l, r, s)) = rig.differential {
            a[(rows - 1, 6 + l)] = 1.0;
            a[(rows - 1, 6 + r)] = s;
        }
        let n = self.q.len();
        let ua = DVector::from_fn(n, |j, _| if rig.passive.contains(&j) { 0.0 } else { u[j] });
        let b = (&qm * ua).resize_vertically(rows, 0.0);
        let x = a
            .clone()
            .pseudo_inverse(1e-10)
            .map(|pi| pi * &b)
            .unwrap_or_else(|_| DVector::zeros(6 + np));
        let slip = (&a * &x - b).norm();
        Ok((x, slip))
    }
}

impl RoverPlant for KinematicRover<'_> {
    fn kind(&self) -> crate::PlantChoice {
        crate::PlantChoice::Kinematic
    }
    fn pose(&self) -> [f64; 6] {
        self.pose
    }
    fn q(&self) -> Vec<f64> {
        self.q.clone()
    }
    fn measure(&mut self, u: &[f64]) -> Result<(f64, f64), crate::SimError> {
        let (_, slip) = self.solve(u)?;
        Ok((slip, self.gap))
    }
    fn default_gamma_rate(&self) -> f64 {
        // Ideal drives: the rates follow the command, jumps included.
        0.0
    }
    fn sensed_contacts(&self) -> Vec<Option<[f64; 3]>> {
        // The wheels are on the terrain (projected): they touch where it says.
        self.rig
            .contacts(self.terrain, &self.pose, &self.q)
            .iter()
            .map(|c| (c.gap.abs() < 1e-3).then_some(c.direction))
            .collect()
    }
    fn advance(&mut self, h: f64, u: &[f64]) -> Result<(), crate::SimError> {
        let (x, _) = self.solve(u)?;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(crate::SimError::Diverged(0.0));
        }
        // Integrate: position by the world velocity, yaw–pitch–roll by the body rates.
        let pose = &mut self.pose;
        let rot = rotation(pose);
        let v = rot * Vector3::new(x[0], x[1], x[2]);
        let (wx, wy, wz_b) = (x[3], x[4], x[5]);
        let (sr, cr) = pose[3].sin_cos();
        let (tp, cp) = (pose[4].tan(), pose[4].cos());
        pose[0] += h * v[0];
        pose[1] += h * v[1];
        pose[2] += h * v[2];
        pose[3] += h * (wx + sr * tp * wy + cr * tp * wz_b);
        pose[4] += h * (cr * wy - sr * wz_b);
        pose[5] += h * (sr / cp * wy + cr / cp * wz_b);
        let passive = &self.rig.passive;
        for (j, (qj, uj)) in self.q.iter_mut().zip(u).enumerate() {
            *qj += h * match passive.iter().position(|&c| c == j) {
                Some(k) => x[6 + k],
                None => *uj,
            };
        }
        self.gap = self.rig.project(self.terrain, &mut self.pose, &mut self.q);
        Ok(())
    }
}

/// The forward speed both controllers command when the chassis is `behind` (m) the
/// reference's distance along x: `speed + k_x · behind`, the correction at most half of
/// `|speed|` either way (never stopping nor reversing the rover).
#[must_use]
pub fn along_track_speed(sc: &RoverScenario, behind: f64) -> f64 {
    let most = 0.5 * sc.speed.abs();
    sc.speed + (sc.k_x * behind).clamp(-most, most)
}

/// Simulate a spatial robot on a rough-ground scenario with one controller, on the
/// kinematic plant ([`KinematicRover`]).
pub fn simulate_rover(
    robot: &Robot,
    sys: &dyn ConstraintSystem,
    sc: &RoverScenario,
    controller: RoverController,
) -> Result<RoverRun, crate::SimError> {
    let mut plant = KinematicRover::new(robot, sys, sc);
    simulate_rover_on(robot, sys, sc, controller, &mut plant)
}

/// Simulate a spatial robot on a rough-ground scenario with one controller on `plant`
/// (already at its start): every `dt` the controller reads the plant's pose and joint
/// values, takes the contact angles from the terrain where the wheels are, and commands
/// the joint rates, held over the step. The spatial controller's solve is awr-control's
/// interpreted [`GenericRover`](awr_control::GenericRover) over `sys`.
pub fn simulate_rover_on(
    robot: &Robot,
    sys: &dyn ConstraintSystem,
    sc: &RoverScenario,
    controller: RoverController,
    plant: &mut dyn RoverPlant,
) -> Result<RoverRun, crate::SimError> {
    let cols = rover_columns(robot);
    let suspension = awr_core::rover::Suspension {
        wheels: &cols.wheels,
        steering: &cols.steering,
        passive: &cols.passive,
        differential: cols.differential,
    };
    let spatial = awr_control::GenericRover::new(sys, &suspension);
    simulate_rover_with(robot, sys, sc, controller, plant, &spatial)
}

/// [`simulate_rover_on`] with the spatial controller's solve given: a generated module's
/// spatial rover step (`awr_core::rover::SpatialRover`, static sizes, no allocation) or
/// the interpreted one, with `robot`'s columns by role ([`rover_columns`]).
pub fn simulate_rover_with(
    robot: &Robot,
    sys: &dyn ConstraintSystem,
    sc: &RoverScenario,
    controller: RoverController,
    plant: &mut dyn RoverPlant,
    spatial: &dyn awr_core::rover::SpatialRover,
) -> Result<RoverRun, crate::SimError> {
    let rig = Rig::new(robot, sys);
    let n = rig.assembled.len();
    let terrain = &sc.terrain;
    let steps = (sc.duration / sc.dt).round() as usize;
    let mut samples = Vec::with_capacity(steps + 1);
    // The contact-angle source's last values, the controller's last contact angles and
    // the wheel centres at the last sample.
    let (mut held, mut used): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut centres_before: Vec<Vector3<f64>> = Vec::new();
    // The wheel-rate loops: the joint values and desired rates of the last step, and each
    // wheel's integral of its rate error.
    let mut desired_before: Option<(Vec<f64>, Vec<f64>)> = None;
    let mut integral = vec![0.0; rig.wheel_cols.len()];
    let gamma_rate = sc.gamma_rate.unwrap_or_else(|| plant.default_gamma_rate());
    let x_start = plant.pose()[0];
    for k in 0..=steps {
        let t = k as f64 * sc.dt;
        let (pose, q) = (plant.pose(), plant.q());
        if !pose.iter().chain(&q).all(|v| v.is_finite()) {
            return Err(crate::SimError::Diverged(t));
        }
        let contacts = rig.contacts(terrain, &pose, &q);
        let gamma_terrain: Vec<f64> = contacts.iter().map(|c| c.gamma).collect();
        let wheels = rig.wheels(&pose, &q);
        let source = match sc.contact_angles {
            ContactAngles::Terrain => gamma_terrain.clone(),
            ContactAngles::Sensed => {
                let sensed = plant.sensed_contacts();
                (0..wheels.len())
                    .map(|i| match sensed.get(i).copied().flatten() {
                        Some(d) => rig.gamma(i, &wheels[i], d),
                        None => held.get(i).copied().unwrap_or(0.0),
                    })
                    .collect()
            }
            ContactAngles::Estimated => (0..wheels.len())
                .map(|i| {
                    let last = held.get(i).copied().unwrap_or(0.0);
                    let Some(before) = centres_before.get(i) else {
                        return last;
                    };
                    let w = &wheels[i];
                    let v = (w.centre - before) / sc.dt;
                    let a = w.axle.normalize();
                    let v = v - a * v.dot(&a);
                    if v.norm() < 0.25 * sc.speed.abs() || v.norm() < 1e-6 {
                        return last;
                    }
                    // Across the centre's velocity in the wheel plane, below the axle.
                    let mut d = a.cross(&v).normalize();
                    if d[2] > 0.0 {
                        d = -d;
                    }
                    rig.gamma(i, w, d.into())
                })
                .collect(),
        };
        // The contact angles the controller uses: the source's, changing at most
        // `gamma_rate`.
        let gamma: Vec<f64> = if k == 0 || gamma_rate == 0.0 {
            source.clone()
        } else {
            let step = gamma_rate * sc.dt;
            used.iter()
                .zip(&source)
                .map(|(g0, g)| g0 + (g - g0).clamp(-step, step))
                .collect()
        };
        held = source;
        used.clone_from(&gamma);
        centres_before = wheels.iter().map(|w| w.centre).collect();
        // The planar task: forward at `speed` (and back onto the reference's distance), back
        // onto y = 0 at heading 0.
        let v = along_track_speed(sc, x_start + sc.speed * t - pose[0]);
        let (yaw, y) = (pose[5], pose[1]);
        let vy = -sc.k_y * y * yaw.cos();
        let wz = -sc.k_psi * yaw;
        let mut u = vec![0.0; n];
        // Steering, both controllers: flat Ackermann — the chassis turns at the heading
        // and cross-track correction about a point on its y axis.
        let steer = |u: &mut [f64]| {
            let w_turn = wz - sc.k_y * y;
            let centres = awr_model::geometry::wheel_centres(robot, &q);
            for &c in &rig.steer_cols {
                let Some(b) = robot
                    .branches
                    .iter()
                    .find(|b| b.joints.contains(&rig.assembled[c]))
                else {
                    continue;
                };
                let wc = centres[b.wheel];
                let target = (w_turn * wc[0]).atan2(v - w_turn * wc[1]);
                let target = if target.abs() > std::f64::consts::FRAC_PI_2 {
                    0.0
                } else {
                    target
                };
                u[c] = sc.k_steer * (target - q[c]);
            }
        };
        match controller {
            RoverController::Naive => {
                for (i, &c) in rig.wheel_cols.iter().enumerate() {
                    u[c] = v / rig.radii[i];
                }
                steer(&mut u);
            }
            RoverController::Spatial => {
                // The steering as the naive controller's; the wheel rates from the spatial
                // rover step (`awr_core::rover`): the task fixes (vx, vy, wz), the wheel
                // rates, the chassis rates the task leaves free (vz, wx, wy) and the
                // passive rates solve `Q_w q̇_w + Q_p q̇_p − P_free Ẋ_free = P_task Ẋ_task
                // − Q_s β̇`, least norm among the exact solutions, with the differential's
                // row: without it the chassis pitch is free, and where the chassis frame
                // lies off the rocker axis (the Curio) pitching it about that axis moves
                // the frame forward — an exact solution with the wheels at rest.
                steer(&mut u);
                let input = awr_core::rover::RoverInput {
                    q: &q,
                    gamma: &gamma,
                    task: [v, vy, wz],
                    steering_rates: &u,
                };
                let mut out = vec![0.0; n];
                spatial.spatial_step_into(&input, &mut out)?;
                u = out;
            }
        }
        crate::rover_cap::cap_wheel_speeds(
            &mut u,
            &rig.wheel_cols,
            &rig.radii,
            &rig.passive,
            v,
            sc.wheel_speed_cap,
        );
        if sc.k_i_wheel > 0.0 {
            if let Some((q0, u0)) = &desired_before {
                for (i, &c) in rig.wheel_cols.iter().enumerate() {
                    let rate = (q[c] - q0[c]) / sc.dt;
                    let most = sc.speed.abs() / rig.radii[i] / sc.k_i_wheel;
                    integral[i] = (integral[i] + (u0[c] - rate) * sc.dt).clamp(-most, most);
                }
            }
            desired_before = Some((q.clone(), u.clone()));
            for (i, &c) in rig.wheel_cols.iter().enumerate() {
                u[c] += sc.k_i_wheel * integral[i];
            }
        }
        let (slip, gap) = plant.measure(&u)?;
        samples.push(RoverSample {
            t,
            pose,
            q: q.clone(),
            gamma,
            gamma_terrain,
            command: u.clone(),
            centres: contacts.iter().map(|c| c.centre).collect(),
            slip,
            gap,
        });
        if k == steps {
            break;
        }
        plant.advance(sc.dt, &u).map_err(|e| match e {
            crate::SimError::Diverged(_) => crate::SimError::Diverged(t),
            e => e,
        })?;
    }
    Ok(RoverRun {
        controller,
        joint_names: (0..n).map(|i| sys.joint_name(i).to_string()).collect(),
        radii: rig.radii.clone(),
        wheel_cols: rig.wheel_cols.clone(),
        samples,
    })
}
