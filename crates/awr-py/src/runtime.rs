//! The deployment runtime from Python: awr-core's drive layer ([`DriveLayer`]: chassis and
//! joint limits, command timeout, steering within the joints, feed-forward around a
//! controller family) and its robust odometry ([`Odometry`]: slip detection, exact SE(2) /
//! SE(3) integration, covariance shaped as nav_msgs/Odometry), the same code a robot and
//! `awr simulate` run. The drive layer takes the limits as a dict with the keys of a
//! scenario's `drive:` section, read and checked by the same code.

use crate::{Robot, usage_error};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The arrays of one controller step as owned vectors: the measured state and what the
/// families read besides the twist (absent: empty, the contact angles zero).
pub(crate) struct StepArrays {
    pub(crate) q: Vec<f64>,
    pub(crate) gamma: Vec<f64>,
    pub(crate) xdot: Vec<f64>,
    pub(crate) eta_dot: Vec<f64>,
    pub(crate) z: Vec<f64>,
    pub(crate) xddot: Vec<f64>,
}

/// An optional numpy array as a vector (absent: empty).
pub(crate) fn owned(a: Option<&PyReadonlyArray1<'_, f64>>) -> Vec<f64> {
    a.map_or_else(Vec::new, |a| a.as_array().to_vec())
}

impl StepArrays {
    /// The arrays of a step at `q` for a robot of `wheels` wheels (the contact angles zero
    /// when absent).
    pub(crate) fn new(
        q: &PyReadonlyArray1<'_, f64>,
        xdot: Vec<f64>,
        wheels: usize,
        [gamma, eta_dot, z, xddot]: [Option<&PyReadonlyArray1<'_, f64>>; 4],
    ) -> StepArrays {
        StepArrays {
            q: q.as_array().to_vec(),
            gamma: gamma.map_or_else(|| vec![0.0; wheels], |g| g.as_array().to_vec()),
            xdot,
            eta_dot: owned(eta_dot),
            z: owned(z),
            xddot: owned(xddot),
        }
    }
    /// The step's [`awr_core::StepInput`] with steering gain `k_steer`.
    pub(crate) fn input(&self, k_steer: f64) -> awr_core::StepInput<'_> {
        awr_core::StepInput {
            eta_dot: &self.eta_dot,
            z: &self.z,
            k_steer,
            xddot: &self.xddot,
            ..awr_core::StepInput::new(&self.q, &self.gamma, &self.xdot)
        }
    }
}

/// A controller step's report as a dict (`damped`, `scaled`, `scale`, `degraded`,
/// `limited`, `residual`).
pub(crate) fn report_dict<'py>(
    py: Python<'py>,
    report: &awr_core::StepReport,
) -> PyResult<Bound<'py, PyDict>> {
    let r = PyDict::new(py);
    r.set_item("damped", report.damped)?;
    r.set_item("scaled", report.scaled)?;
    r.set_item("scale", report.scale)?;
    r.set_item("degraded", report.degraded)?;
    r.set_item("limited", report.limited)?;
    r.set_item("residual", report.residual)?;
    Ok(r)
}

/// A 6×6 row-major covariance as a numpy array.
fn matrix6<'py>(py: Python<'py>, m: &[f64; 36]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = m.chunks(6).map(<[f64]>::to_vec).collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| usage_error(py, e.to_string()))
}

/// `Robot.drive_layer(family, limits=None)`: the drive layer of one controller family.
/// `limits` is a dict with the keys of a scenario's `drive:` section (`vx`, `vy`, `wz`,
/// each `{velocity, acceleration, deceleration, jerk}`; `timeout`, `joint_acceleration`);
/// `command_until` belongs to the simulator and is refused here.
pub(crate) fn drive_layer(
    robot: Bound<'_, Robot>,
    family: awr_core::Family,
    limits: Option<&Bound<'_, PyDict>>,
) -> PyResult<DriveLayer> {
    use awr_core::ConstraintSystem;
    let py = robot.py();
    let section: awr_sim::DriveSection = match limits {
        None => awr_sim::DriveSection::default(),
        Some(d) => {
            let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
            serde_json::from_str(&text)
                .map_err(|e| usage_error(py, format!("drive limits: {e}")))?
        }
    };
    let mut bad: Vec<String> = section.check().into_iter().map(|(_, m)| m).collect();
    if section.command_until.is_some() {
        bad.push(
            "drive.command_until is the simulator's (when its command stream stops); a drive \
             layer stops getting commands when `command` is no longer called"
                .into(),
        );
    }
    if !bad.is_empty() {
        return Err(usage_error(py, bad.join("; ")));
    }
    let numeric = robot.get().numeric();
    let layer = section
        .layer(numeric, family)
        .map_err(|e| usage_error(py, format!("drive layer: {e}")))?;
    let scratch = vec![0.0; layer.scratch_len(numeric)];
    let dims = numeric.dims();
    Ok(DriveLayer {
        robot: robot.unbind(),
        family,
        layer,
        scratch,
        body: dims.body,
        joints: dims.joints,
    })
}

/// The drive layer of one controller family of a robot (`Robot.drive_layer`).
#[pyclass(module = "awr")]
pub struct DriveLayer {
    robot: Py<Robot>,
    family: awr_core::Family,
    layer: awr_core::DriveLayer<{ awr_sim::DRIVE_JOINTS }>,
    scratch: Vec<f64>,
    body: usize,
    joints: usize,
}

#[pymethods]
impl DriveLayer {
    /// The family's name.
    #[getter]
    fn family(&self) -> &'static str {
        self.family.name()
    }

    /// The previous joint-rate command (`Robot.joints` order).
    #[getter]
    fn rates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.layer.rates())
    }

    /// A chassis command: the body twist `twist` wanted from time `t` (s) on.
    fn command(
        &mut self,
        py: Python<'_>,
        t: f64,
        twist: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let twist = twist.as_array().to_vec();
        self.layer
            .command(t, &twist)
            .map_err(|e| usage_error(py, e.to_string()))
    }

    /// One control period at time `t` (s) with the measured joint values `q`: the joint
    /// rates (`Robot.joints` order) and a report dict — the controller's (`damped`,
    /// `scaled`, `scale`, `degraded`, `limited`, `residual`) and the layer's: `twist` (the
    /// limited command handed to the controller), `stale`, `twist_limited`,
    /// `velocity_scale`, `acceleration_scale`, `steering_unfolded`. `feedforward` is one
    /// rate per joint added before the saturation; `xddot` the chassis acceleration for
    /// the steered family's steering-rate feed-forward.
    #[pyo3(signature = (t, q, *, gamma=None, eta_dot=None, z=None, k_steer=20.0, xddot=None, feedforward=None))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        q: PyReadonlyArray1<'py, f64>,
        gamma: Option<PyReadonlyArray1<'py, f64>>,
        eta_dot: Option<PyReadonlyArray1<'py, f64>>,
        z: Option<PyReadonlyArray1<'py, f64>>,
        k_steer: f64,
        xddot: Option<PyReadonlyArray1<'py, f64>>,
        feedforward: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        use awr_core::ConstraintSystem;
        let robot = self.robot.get();
        let numeric = robot.numeric();
        let arrays = StepArrays::new(
            &q,
            // Ignored by the layer (it hands the controller the limited command).
            vec![0.0; self.body],
            numeric.dims().wheels,
            [gamma.as_ref(), eta_dot.as_ref(), z.as_ref(), xddot.as_ref()],
        );
        let feedforward = owned(feedforward.as_ref());
        let controller = awr_control::GenericController::new(numeric);
        let mut out = vec![0.0; self.joints];
        let r = self
            .layer
            .step(
                t,
                &controller,
                numeric,
                &arrays.input(k_steer),
                &feedforward,
                &mut self.scratch,
                &mut out,
            )
            .map_err(|e| usage_error(py, e.to_string()))?;
        let d = report_dict(py, &r.step)?;
        d.set_item("twist", PyArray1::from_slice(py, &r.twist[..self.body]))?;
        d.set_item("stale", r.stale)?;
        d.set_item("twist_limited", r.twist_limited)?;
        d.set_item("velocity_scale", r.velocity_scale)?;
        d.set_item("acceleration_scale", r.acceleration_scale)?;
        d.set_item("steering_unfolded", r.steering_unfolded)?;
        Ok((PyArray1::from_vec(py, out).into_any(), d))
    }
}

/// Wheel odometry of a robot (`Robot.odometry`).
#[pyclass(module = "awr")]
pub struct Odometry {
    robot: Py<Robot>,
    runner: awr_sim::odometry::OdometryRunner,
}

impl Odometry {
    /// The estimator of `robot` that `runner` is.
    pub(crate) fn new(robot: Py<Robot>, runner: awr_sim::odometry::OdometryRunner) -> Self {
        Odometry { robot, runner }
    }
}

#[pymethods]
impl Odometry {
    /// The pose `[x, y, z, roll, pitch, yaw]` (REP-103; a planar robot's yaw unwrapped).
    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        use awr_core::ConstraintSystem;
        let planar = self.robot.get().numeric().planar();
        PyArray1::from_slice(py, &self.runner.odometry.pose(planar))
    }

    /// The pose covariance, 6×6 (nav_msgs/Odometry `pose.covariance`).
    #[getter]
    fn pose_covariance<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix6(py, &self.runner.odometry.pose_covariance())
    }

    /// Take `heading` (rad) as the IMU's reading at the current pose: later `heading=`
    /// readings of `update` are relative to it.
    fn set_gyro_heading(&mut self, heading: f64) {
        self.runner.odometry.set_gyro_heading(heading);
    }

    /// One interval of encoder readings `q0 → q1` (`Robot.joints` order) over `dt` (s),
    /// with an optional IMU reading (`yaw_rate` in rad/s or an absolute `heading` in rad):
    /// a dict with the body `twist` (6), its `twist_covariance` (6×6), the residual
    /// `scale` (m/s), `slipped` (one flag per wheel, `Robot.wheels` order), and the new
    /// `pose` and `pose_covariance`.
    #[pyo3(signature = (q0, q1, dt, *, gamma=None, yaw_rate=None, heading=None))]
    #[allow(clippy::too_many_arguments)]
    fn update<'py>(
        &mut self,
        py: Python<'py>,
        q0: PyReadonlyArray1<'py, f64>,
        q1: PyReadonlyArray1<'py, f64>,
        dt: f64,
        gamma: Option<PyReadonlyArray1<'py, f64>>,
        yaw_rate: Option<f64>,
        heading: Option<f64>,
    ) -> PyResult<Bound<'py, PyDict>> {
        use awr_core::ConstraintSystem;
        let gyro = match (yaw_rate, heading) {
            (Some(_), Some(_)) => {
                return Err(usage_error(py, "give yaw_rate or heading, not both"));
            }
            (Some(w), None) => awr_core::Gyro::YawRate(w),
            (None, Some(h)) => awr_core::Gyro::Heading(h),
            (None, None) => awr_core::Gyro::None,
        };
        let robot = self.robot.get();
        let numeric = robot.numeric();
        let (q0, q1) = (q0.as_array().to_vec(), q1.as_array().to_vec());
        let gamma = owned(gamma.as_ref());
        let u = self
            .runner
            .step_with(numeric, &q0, &q1, &gamma, dt, gyro)
            .map_err(|e| usage_error(py, e.to_string()))?;
        let d = PyDict::new(py);
        d.set_item("twist", PyArray1::from_slice(py, &u.twist))?;
        d.set_item("twist_covariance", matrix6(py, &u.twist_covariance)?)?;
        d.set_item("scale", u.scale)?;
        d.set_item("slipped", self.runner.slipped.clone())?;
        let planar = numeric.planar();
        d.set_item(
            "pose",
            PyArray1::from_slice(py, &self.runner.odometry.pose(planar)),
        )?;
        d.set_item(
            "pose_covariance",
            matrix6(py, &self.runner.odometry.pose_covariance())?,
        )?;
        Ok(d)
    }
}
