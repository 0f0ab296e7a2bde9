//! The plant the controller loop drives: a [`Plant`] holds the true state (chassis pose,
//! joint angles, joint rates), takes the drive input of each control step and reports what
//! was measured on it. [`KinematicPlant`] is awr's own integrator (the rolling constraints
//! by least squares, first-order or ideal drives, RK4); awr-physics implements the trait on
//! a rigid-body engine (rapier3d), so awr-sim never compiles one.

use crate::scenario::{ActuatorModel, PlantChoice, Scenario};
use crate::sim::{SimError, body_motion};
use awr_control::laws::world_from_body;
use awr_core::ConstraintSystem;

/// The true state of a plant.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantState {
    /// Chassis pose `[x, y, ψ]` in the world frame.
    pub pose: [f64; 3],
    /// Joint values (assembled order).
    pub q: Vec<f64>,
    /// Joint rates.
    pub v: Vec<f64>,
}

/// The controller's command at an intermediate state and time (see [`Plant::advance`]).
pub type StageLaw<'a> = dyn FnMut(&PlantState, f64) -> Result<Vec<f64>, SimError> + 'a;

/// What a plant measures at a sample, beyond its state.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measurement {
    /// The joint rates acting at the sample (ideal drives: the command).
    pub rates: Vec<f64>,
    /// The slip of the sample: the model residual `‖P V − Q q̇‖` on the kinematic plant, the
    /// largest speed of a wheel's material point at its contact on a physical plant (m/s).
    pub slip: f64,
    /// Per wheel, the speed of its material point at the contact (m/s); empty on the
    /// kinematic plant.
    pub wheel_slip: Vec<f64>,
    /// Joint drive torques (N·m, N for prismatic joints); empty on the kinematic plant.
    pub torque: Vec<f64>,
}

/// A plant: the robot the controllers act on.
pub trait Plant {
    /// Which plant this is (summary.json's `"plant"` is its key).
    fn kind(&self) -> PlantChoice;
    /// Put the robot at rest at chassis pose `pose` with joint values `q`.
    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError>;
    /// The true state (ground truth).
    fn state(&self) -> &PlantState;
    /// What is measured at the current sample; `cmd` is the controller's command of it.
    fn measure(&mut self, cmd: &[f64]) -> Result<Measurement, SimError>;
    /// The drives' effort limits (N·m, N for prismatic joints; per joint), empty on a plant
    /// without torques (the drives' PI loops hold their integrals at these limits).
    fn efforts(&self) -> &[f64] {
        &[]
    }
    /// The drives' gains `K_d` of their law `τ = K_d (u − q̇)` (N·m·s per joint, 0 for a
    /// joint without a drive), empty on a plant without torques (the effort allocation
    /// predicts the torques with them).
    fn drive_gains(&self) -> &[f64] {
        &[]
    }
    /// Advance one control step `dt` from time `t` with the drive input `u` held (the PI
    /// loops' output: the rate each drive is asked for). `law` gives the controller's
    /// command at an intermediate state and time (used by the kinematic plant with ideal
    /// drives, which closes the loop in continuous time).
    fn advance(
        &mut self,
        t: f64,
        dt: f64,
        u: &[f64],
        law: &mut StageLaw<'_>,
    ) -> Result<(), SimError>;
}

/// awr's kinematic plant: the chassis moves as the rolling constraints allow
/// (`V = (PᵀP)⁻¹PᵀQ v` with the actual joint rates), the drives are first-order lags or
/// ideal (the scenario's `actuator`), RK4 over pose, joint angles and drive rates. Passive
/// joints move as the constraints require and position limits are hard stops
/// ([`joint_motion`]), as on a physical plant.
pub struct KinematicPlant<'a> {
    sys: &'a dyn ConstraintSystem,
    sc: &'a Scenario,
    s: PlantState,
    /// The largest residual at the RK4 stages of the last step.
    stage_slip: f64,
}

impl<'a> KinematicPlant<'a> {
    /// The kinematic plant of `sys` under the scenario's actuator model.
    pub fn new(sys: &'a dyn ConstraintSystem, sc: &'a Scenario) -> Self {
        let n = sys.dims().joints;
        KinematicPlant {
            sys,
            sc,
            s: PlantState {
                pose: [0.0; 3],
                q: vec![0.0; n],
                v: vec![0.0; n],
            },
            stage_slip: 0.0,
        }
    }
}

/// State derivative with the drive input `u` (ideal drives: the joint rates themselves), and
/// the slip residual of the motion at this state.
fn derivative(
    plant: &dyn ConstraintSystem,
    s: &PlantState,
    u: &[f64],
    sc: &Scenario,
) -> Result<(PlantState, f64), SimError> {
    let rates: Vec<f64> = match sc.actuator.model {
        ActuatorModel::Ideal => u.to_vec(),
        ActuatorModel::FirstOrder => s.v.clone(),
    };
    let (body, rates, slip) = joint_motion(plant, &s.q, &rates)?;
    let w = world_from_body(s.pose[2], body);
    let vdot = match sc.actuator.model {
        ActuatorModel::Ideal => vec![0.0; u.len()],
        ActuatorModel::FirstOrder => u
            .iter()
            .zip(&s.v)
            .map(|(u, v)| {
                ((u - v) / sc.actuator.tau).clamp(-sc.actuator.accel_limit, sc.actuator.accel_limit)
            })
            .collect(),
    };
    Ok((
        PlantState {
            pose: w,
            q: rates,
            v: vdot,
        },
        slip,
    ))
}

/// Whether a joint at `q` moving at `rate` pushes against one of its position limits
/// (it sits at or past the limit and moves outwards): a hard stop holds it.
fn stopped(st: &awr_core::Structure<'_>, q: &[f64], j: usize, rate: f64) -> bool {
    let (lo, up) = (st.lower_limits[j], st.upper_limits[j]);
    (q[j] >= up && rate > 0.0) || (q[j] <= lo && rate < 0.0)
}

/// The motion the kinematic plant makes at `q` when its drives turn at `drive`: a joint
/// pushing against a position limit is held there (rate 0, as an engine's joint limit
/// does); passive joints (no actuator) move as the rolling constraints require, solved with
/// the chassis twist by least squares, `[P | −Q_p] [V; q̇_p] = Q_a q̇_a` (a passive joint
/// that reaches a limit is held too, and the rest solved again). Returns the body twist,
/// every joint's rate and the slip residual. A robot with every joint actuated and none at
/// a limit moves by [`body_motion`] of the drive rates, exactly.
pub fn joint_motion(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    drive: &[f64],
) -> Result<([f64; 3], Vec<f64>, f64), SimError> {
    use nalgebra::{DMatrix, DVector};
    let st = sys.structure();
    let n = drive.len();
    let mut rates = drive.to_vec();
    for (j, r) in rates.iter_mut().enumerate() {
        if st.is_actuated(j) && stopped(&st, q, j, *r) {
            *r = 0.0;
        }
    }
    let passive: Vec<usize> = (0..n).filter(|&j| !st.is_actuated(j)).collect();
    if passive.is_empty() {
        let (body, slip) = body_motion(sys, q, &rates)?;
        return Ok((body, rates, slip));
    }
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, &[], &mut p, &mut qm)?;
    let p = DMatrix::from_vec(d.rows, d.body, p);
    let qm = DMatrix::from_vec(d.rows, d.joints, qm);
    let mut free = passive.clone();
    loop {
        for &j in &passive {
            rates[j] = 0.0;
        }
        let b = &qm * DVector::from_column_slice(&rates);
        let a = DMatrix::from_fn(d.rows, d.body + free.len(), |i, k| {
            if k < d.body {
                p[(i, k)]
            } else {
                -qm[(i, free[k - d.body])]
            }
        });
        // Undamped least squares (SVD): the passive columns' scale (a castor's radius) is
        // far from the chassis columns', which a damping schedule would misread.
        let svd = a.clone().svd(true, true);
        let tol = 1e-12 * svd.singular_values.max().max(1e-300);
        let x = svd
            .solve(&b, tol)
            .map_err(|e| SimError::Plant(format!("passive joints' least squares: {e}")))?;
        let slip = (&a * &x - &b).norm();
        for (k, &j) in free.iter().enumerate() {
            rates[j] = x[d.body + k];
        }
        let held: Vec<usize> = free
            .iter()
            .copied()
            .filter(|&j| stopped(&st, q, j, rates[j]))
            .collect();
        if held.is_empty() {
            return Ok(([x[0], x[1], x[2]], rates, slip));
        }
        free.retain(|j| !held.contains(j));
    }
}

fn add(s: &PlantState, k: &PlantState, h: f64) -> PlantState {
    PlantState {
        pose: std::array::from_fn(|i| s.pose[i] + h * k.pose[i]),
        q: s.q.iter().zip(&k.q).map(|(a, b)| a + h * b).collect(),
        v: s.v.iter().zip(&k.v).map(|(a, b)| a + h * b).collect(),
    }
}

impl Plant for KinematicPlant<'_> {
    fn kind(&self) -> PlantChoice {
        PlantChoice::Kinematic
    }

    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError> {
        self.s.pose = pose;
        self.s.q.copy_from_slice(q);
        self.s.v.iter_mut().for_each(|v| *v = 0.0);
        self.stage_slip = 0.0;
        Ok(())
    }

    fn state(&self) -> &PlantState {
        &self.s
    }

    fn measure(&mut self, cmd: &[f64]) -> Result<Measurement, SimError> {
        let rates: Vec<f64> = match self.sc.actuator.model {
            ActuatorModel::Ideal => cmd.to_vec(),
            ActuatorModel::FirstOrder => self.s.v.clone(),
        };
        let (_, rates, slip) = joint_motion(self.sys, &self.s.q, &rates)?;
        Ok(Measurement {
            rates,
            // The slip inside the step is reported with the sample that ends it.
            slip: slip.max(self.stage_slip),
            ..Measurement::default()
        })
    }

    // RK4. Ideal drives: the joint rates are the controller's command, evaluated at every
    // stage (the continuous-time closed loop, so the rates always satisfy the rolling
    // constraints of the state they act at). First-order drives: the controller and the PI
    // loop are sampled once per step and the drive input is held over it.
    fn advance(
        &mut self,
        t: f64,
        h: f64,
        u: &[f64],
        law: &mut StageLaw<'_>,
    ) -> Result<(), SimError> {
        let (sys, sc) = (self.sys, self.sc);
        let mut stage_input = |state: &PlantState, tt: f64| -> Result<Vec<f64>, SimError> {
            match sc.actuator.model {
                ActuatorModel::Ideal => law(state, tt),
                ActuatorModel::FirstOrder => Ok(u.to_vec()),
            }
        };
        let s = &self.s;
        let (k1, s1) = derivative(sys, s, u, sc)?;
        let x2 = add(s, &k1, h / 2.0);
        let (k2, s2) = derivative(sys, &x2, &stage_input(&x2, t + h / 2.0)?, sc)?;
        let x3 = add(s, &k2, h / 2.0);
        let (k3, s3) = derivative(sys, &x3, &stage_input(&x3, t + h / 2.0)?, sc)?;
        let x4 = add(s, &k3, h);
        let (k4, s4) = derivative(sys, &x4, &stage_input(&x4, t + h)?, sc)?;
        self.stage_slip = s1.max(s2).max(s3).max(s4);
        let s = &mut self.s;
        s.pose = std::array::from_fn(|i| {
            s.pose[i] + h / 6.0 * (k1.pose[i] + 2.0 * k2.pose[i] + 2.0 * k3.pose[i] + k4.pose[i])
        });
        for j in 0..s.q.len() {
            s.q[j] += h / 6.0 * (k1.q[j] + 2.0 * k2.q[j] + 2.0 * k3.q[j] + k4.q[j]);
            s.v[j] += h / 6.0 * (k1.v[j] + 2.0 * k2.v[j] + 2.0 * k3.v[j] + k4.v[j]);
        }
        if !(s.pose.iter().chain(&s.q).chain(&s.v).all(|x| x.is_finite())) {
            return Err(SimError::Diverged(t + h));
        }
        // The position limits are hard stops: a joint the step carried past one sits at it,
        // its drive stopped against it.
        let st = sys.structure();
        for j in 0..s.q.len() {
            let (lo, up) = (st.lower_limits[j], st.upper_limits[j]);
            if s.q[j] > up || s.q[j] < lo {
                s.q[j] = s.q[j].max(lo).min(up);
                if stopped(&st, &s.q, j, s.v[j]) {
                    s.v[j] = 0.0;
                }
            }
        }
        Ok(())
    }
}

/// The actuators fighting each other: the norm of the part of the joint torques `tau` that
/// does no work on any motion the rolling constraints allow at `q`. The allowed joint
/// motions are the `q̇` for which some body twist `V` satisfies `P V = Q q̇`, i.e. the null
/// space of `M = (I − P P⁺) Q`; torques in the row space of `M` are orthogonal to all of
/// them (their power is zero on every allowed motion) and only load the wheels against the
/// ground and each other. Returns 0 for an empty `tau` (the kinematic plant has no torques).
pub fn fighting_torque(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    tau: &[f64],
) -> Result<f64, SimError> {
    if tau.is_empty() {
        return Ok(0.0);
    }
    let f = crate::loops::fighting_directions(sys, q)?;
    Ok((f * nalgebra::DVector::from_column_slice(tau)).norm())
}
