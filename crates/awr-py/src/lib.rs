//! The `awr` Python module: a robot loaded from URDF or YAML ([`Robot`]), its constraint
//! matrices `P`, `Q` as numpy arrays (one configuration or a batch computed with the GIL
//! released), the derivation, generated code, the analysis, a controller, and
//! [`simulate`](simulate::simulate) (awr-run's orchestration, the code `awr simulate` runs).
//! Errors are Python exceptions carrying the CLI's diagnostics (file, element, line).

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

mod runtime;
mod simulate;

pyo3::create_exception!(
    awr,
    AwrError,
    PyException,
    "Every error awr raises: its `diagnostics` list the CLI's diagnostics."
);
pyo3::create_exception!(
    awr,
    LoadError,
    AwrError,
    "Bad input: a description, scenario or value is wrong (file, element, line in `diagnostics`)."
);
pyo3::create_exception!(
    awr,
    UsageError,
    AwrError,
    "Bad usage: an argument is wrong (the CLI's exit code 2)."
);

/// A `LoadError` carrying every diagnostic of `e` (each a dict: severity, file, line,
/// element, message, help) and, as its message, the CLI's rendering.
pub(crate) fn load_error(py: Python<'_>, e: &awr_model::LoadErrors) -> PyErr {
    let err = LoadError::new_err(e.to_string());
    let list = PyList::empty(py);
    for d in &e.diagnostics {
        let item = PyDict::new(py);
        let fill = || -> PyResult<()> {
            let severity = match d.severity {
                awr_model::Severity::Error => "error",
                awr_model::Severity::Warning => "warning",
            };
            item.set_item("severity", severity)?;
            item.set_item("file", &d.file)?;
            item.set_item("line", d.line)?;
            item.set_item("element", &d.element)?;
            item.set_item("message", &d.message)?;
            item.set_item("help", d.help.as_deref())?;
            list.append(&item)
        };
        if let Err(e) = fill() {
            return e;
        }
    }
    if let Err(e) = err.value(py).setattr("diagnostics", list) {
        return e;
    }
    err
}

/// A `UsageError` with `message` (and no diagnostics).
pub(crate) fn usage_error(py: Python<'_>, message: impl Into<String>) -> PyErr {
    let err = UsageError::new_err(message.into());
    match err.value(py).setattr("diagnostics", PyList::empty(py)) {
        Ok(()) => err,
        Err(e) => e,
    }
}

pub(crate) fn run_error(py: Python<'_>, e: &awr_run::RunError) -> PyErr {
    match e {
        awr_run::RunError::Input(e) => load_error(py, e),
        awr_run::RunError::Usage(m) => usage_error(py, m.clone()),
    }
}

type Numeric<'a> = awr_kin::NumericModel<'a>;

self_cell::self_cell!(
    /// A loaded robot and its interpreted constraint model (which borrows it).
    struct Loaded {
        owner: awr_model::Robot,
        #[covariant]
        dependent: Numeric,
    }
);

/// A robot loaded from a URDF or YAML description (`awr.load`).
#[pyclass(frozen, module = "awr")]
pub struct Robot {
    loaded: Loaded,
    /// The built-in module it is (its file as generated, no loading option), which
    /// `simulate` runs as `awr simulate` does.
    builtin: Option<&'static awr_robots::Builtin>,
    /// Warnings of the loader, in order.
    warnings: Vec<String>,
}

impl Robot {
    pub(crate) fn robot(&self) -> &awr_model::Robot {
        self.loaded.borrow_owner()
    }
    pub(crate) fn numeric(&self) -> &awr_kin::NumericModel<'_> {
        self.loaded.borrow_dependent()
    }
    pub(crate) fn builtin_module(&self) -> Option<&'static awr_robots::Builtin> {
        self.builtin
    }
}

/// `awr.load(path, *, wheels=None, rollers=None, posture=None, overlay=None,
/// package_paths=None)`: the CLI's loading options, merged with the overlay as `awr` does.
#[pyfunction]
#[pyo3(signature = (path, *, wheels=None, rollers=None, posture=None, overlay=None, package_paths=None))]
fn load(
    py: Python<'_>,
    path: std::path::PathBuf,
    wheels: Option<Vec<String>>,
    rollers: Option<Vec<String>>,
    posture: Option<Vec<String>>,
    overlay: Option<std::path::PathBuf>,
    package_paths: Option<Vec<std::path::PathBuf>>,
) -> PyResult<Robot> {
    use awr_model::LoadOptions;
    let given = wheels.is_some()
        || rollers.is_some()
        || posture.is_some()
        || overlay.is_some()
        || package_paths.is_some();
    let mut explicit = LoadOptions::default().with_ros_environment();
    for w in wheels.unwrap_or_default() {
        let o = LoadOptions::parse_wheel_flag(&w).map_err(|e| usage_error(py, e))?;
        explicit.wheels.push(o);
    }
    for r in rollers.unwrap_or_default() {
        let o = LoadOptions::parse_roller_flag(&r).map_err(|e| usage_error(py, e))?;
        explicit.rollers.push(o);
    }
    explicit.posture_joints.extend(posture.unwrap_or_default());
    explicit
        .package_paths
        .extend(package_paths.unwrap_or_default());
    let (options, _) = LoadOptions::merged_for_file(&path, overlay.as_deref(), &explicit)
        .map_err(|e| load_error(py, &e))?;
    let robot = awr_model::load(&path, &options).map_err(|e| load_error(py, &e))?;
    let warnings = robot.warnings.iter().map(|w| w.to_string()).collect();
    let builtin = awr_run::builtin_for(&path, &robot, given);
    Ok(Robot {
        loaded: Loaded::new(robot, |r| awr_kin::NumericModel::new(r)),
        builtin,
        warnings,
    })
}

/// Joint values from `q`: `None` (zeros), a dict by joint name, or a sequence/array in
/// `names` order.
fn values(
    py: Python<'_>,
    q: Option<&Bound<'_, PyAny>>,
    len: usize,
    names: &dyn Fn() -> Vec<String>,
    what: &str,
) -> PyResult<Vec<f64>> {
    let Some(q) = q else {
        return Ok(vec![0.0; len]);
    };
    if let Ok(d) = q.cast::<PyDict>() {
        // The names only when a dict needs them (an array is the fast path).
        let names = names();
        let mut v = vec![0.0; len];
        for (k, x) in d.iter() {
            let k: String = k.extract()?;
            let i = names.iter().position(|n| *n == k).ok_or_else(|| {
                usage_error(
                    py,
                    format!(
                        "{what}: no `{k}` in the constraint model ({what} names: {})",
                        names.join(", ")
                    ),
                )
            })?;
            v[i] = x.extract()?;
        }
        return Ok(v);
    }
    let v: Vec<f64> = match q.extract::<PyReadonlyArray1<'_, f64>>() {
        Ok(a) => a.as_array().to_vec(),
        Err(_) => q.extract()?,
    };
    if v.len() != len {
        return Err(usage_error(
            py,
            format!(
                "{what}: {} values given, the model has {len} ({})",
                v.len(),
                names().join(", ")
            ),
        ));
    }
    Ok(v)
}

/// Column-major `m` (`rows` × `cols`) into `out` row-major.
fn transpose_into(m: &[f64], rows: usize, cols: usize, out: &mut [f64]) {
    for i in 0..rows {
        for j in 0..cols {
            out[i * cols + j] = m[j * rows + i];
        }
    }
}

/// `P` and `Q` row-major at each of `count` configurations (`q_flat` joints per row,
/// `gs` wheels per row): what `constraints_batch` returns, without Python.
fn batch(
    numeric: &awr_kin::NumericModel<'_>,
    q_flat: &[f64],
    gs: &[f64],
    count: usize,
) -> Result<(Vec<f64>, Vec<f64>), awr_core::DimError> {
    use awr_core::ConstraintSystem;
    let d = numeric.dims();
    let (pn, qn) = (d.rows * d.body, d.rows * d.joints);
    let (mut p_out, mut q_out) = (vec![0.0; count * pn], vec![0.0; count * qn]);
    let (mut p, mut qm) = (vec![0.0; pn], vec![0.0; qn]);
    for k in 0..count {
        let q = &q_flat[k * d.joints..(k + 1) * d.joints];
        let g = &gs[k * d.wheels..(k + 1) * d.wheels];
        numeric.eval_into(q, g, &mut p, &mut qm)?;
        transpose_into(&p, d.rows, d.body, &mut p_out[k * pn..(k + 1) * pn]);
        transpose_into(&qm, d.rows, d.joints, &mut q_out[k * qn..(k + 1) * qn]);
    }
    Ok((p_out, q_out))
}

#[pymethods]
impl Robot {
    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        &self.robot().name
    }
    /// The description file, as named.
    #[getter]
    fn file(&self) -> &str {
        &self.robot().file
    }
    /// Whether the robot is planar (body twist `[vx, vy, wz]`).
    #[getter]
    fn planar(&self) -> bool {
        awr_core::ConstraintSystem::planar(self.numeric())
    }
    /// The constraint model's joints (the columns of `Q`), in assembled order.
    #[getter]
    fn joints(&self) -> Vec<String> {
        let n = self.numeric();
        let d = awr_core::ConstraintSystem::dims(n);
        (0..d.joints)
            .map(|i| awr_core::ConstraintSystem::joint_name(n, i).to_string())
            .collect()
    }
    /// The wheels (their wheel joints' names).
    #[getter]
    fn wheels(&self) -> Vec<String> {
        let n = self.numeric();
        let d = awr_core::ConstraintSystem::dims(n);
        (0..d.wheels)
            .map(|i| awr_core::ConstraintSystem::wheel_name(n, i).to_string())
            .collect()
    }
    /// The branches (chassis to wheel), by name.
    #[getter]
    fn branches(&self) -> Vec<String> {
        self.robot()
            .branches
            .iter()
            .map(|b| b.name.clone())
            .collect()
    }
    /// The rows of `P` and `Q` (`wheel_1.x`, …).
    #[getter]
    fn rows(&self) -> Vec<String> {
        let n = self.numeric();
        let d = awr_core::ConstraintSystem::dims(n);
        (0..d.rows)
            .map(|i| awr_core::ConstraintSystem::row_name(n, i).to_string())
            .collect()
    }
    /// The body twist's components (the columns of `P`: `vx`, `vy`, `wz`, …).
    #[getter]
    fn body_axes(&self) -> Vec<String> {
        let n = self.numeric();
        let d = awr_core::ConstraintSystem::dims(n);
        (0..d.body)
            .map(|i| awr_core::ConstraintSystem::body_name(n, i).to_string())
            .collect()
    }
    /// The loader's warnings.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }
    /// Whether this is a built-in robot, whose generated module `simulate` runs.
    #[getter]
    fn builtin(&self) -> bool {
        self.builtin.is_some()
    }

    /// `P` (rows × body) and `Q` (rows × joints) at joint values `q` (a dict by joint name or
    /// an array in `joints` order; zeros when omitted) and contact angles `gamma` (per wheel,
    /// spatial robots only), from the interpreted model (`awr constraints`).
    #[pyo3(signature = (q=None, gamma=None))]
    fn constraints<'py>(
        &self,
        py: Python<'py>,
        q: Option<&Bound<'py, PyAny>>,
        gamma: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        use awr_core::ConstraintSystem;
        let n = self.numeric();
        let d = n.dims();
        let qv = values(py, q, d.joints, &|| self.joints(), "q")?;
        let gv = values(py, gamma, d.wheels, &|| self.wheels(), "gamma")?;
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        n.eval_into(&qv, &gv, &mut p, &mut qm)
            .map_err(|e| usage_error(py, e.to_string()))?;
        // Straight into the (C-ordered) arrays: no intermediate copies, no reshape.
        let pa = PyArray2::<f64>::zeros(py, [d.rows, d.body], false);
        let qa = PyArray2::<f64>::zeros(py, [d.rows, d.joints], false);
        transpose_into(&p, d.rows, d.body, pa.readwrite().as_slice_mut()?);
        transpose_into(&qm, d.rows, d.joints, qa.readwrite().as_slice_mut()?);
        Ok((pa.into_any(), qa.into_any()))
    }

    /// `P` and `Q` at each row of `qs` (`(n, joints)`): `(n, rows, body)` and
    /// `(n, rows, joints)` arrays, computed with the GIL released. `gammas` (`(n, wheels)`)
    /// for spatial robots.
    #[pyo3(signature = (qs, gammas=None))]
    fn constraints_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'py, f64>,
        gammas: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        use awr_core::ConstraintSystem;
        let d = self.numeric().dims();
        let qs = qs.as_array();
        let count = qs.nrows();
        if qs.ncols() != d.joints {
            return Err(usage_error(
                py,
                format!(
                    "qs: {} columns, the model has {} joints",
                    qs.ncols(),
                    d.joints
                ),
            ));
        }
        let gs = match &gammas {
            Some(g) => {
                let g = g.as_array();
                if g.nrows() != count || g.ncols() != d.wheels {
                    return Err(usage_error(
                        py,
                        format!(
                            "gammas: shape ({}, {}), expected ({count}, {})",
                            g.nrows(),
                            g.ncols(),
                            d.wheels
                        ),
                    ));
                }
                g.iter().copied().collect()
            }
            None => vec![0.0; count * d.wheels],
        };
        let q_flat: Vec<f64> = qs.iter().copied().collect();
        let numeric = self.numeric();
        let result = py.detach(|| batch(numeric, &q_flat, &gs, count));
        let (p_out, q_out) = result.map_err(|e| usage_error(py, e.to_string()))?;
        let pa = PyArray1::from_vec(py, p_out).reshape([count, d.rows, d.body])?;
        let qa = PyArray1::from_vec(py, q_out).reshape([count, d.rows, d.joints])?;
        Ok((pa.into_any(), qa.into_any()))
    }

    /// The symbolic derivation (`awr derive`): `format` is `"text"`, `"markdown"` or
    /// `"latex"`.
    #[pyo3(signature = (format="text"))]
    fn derive(&self, py: Python<'_>, format: &str) -> PyResult<String> {
        let f = match format {
            "text" => awr_kin::print::Format::Text,
            "markdown" => awr_kin::print::Format::Markdown,
            "latex" => awr_kin::print::Format::Latex,
            other => {
                return Err(usage_error(
                    py,
                    format!("format `{other}`: expected text, markdown or latex"),
                ));
            }
        };
        let robot = self.robot();
        let model = awr_kin::ConstraintModel::derive(robot).map_err(|e| {
            load_error(
                py,
                &awr_model::LoadErrors::single(e.diagnostic(&robot.file)),
            )
        })?;
        Ok(awr_kin::print::render(&model, f))
    }

    /// The generated Rust module (`awr generate`): `bake_params` bakes the parameters in,
    /// `sincos` is `"scalar"` or `"simd"`. The header names the description by its file
    /// name.
    #[pyo3(signature = (*, bake_params=false, sincos="scalar"))]
    fn generate(&self, py: Python<'_>, bake_params: bool, sincos: &str) -> PyResult<String> {
        let sincos: awr_codegen::SinCos = sincos.parse().map_err(|e| usage_error(py, e))?;
        let robot = self.robot();
        let source = std::path::Path::new(&robot.file)
            .file_name()
            .map_or_else(|| "robot".to_string(), |n| n.to_string_lossy().into_owned());
        let options = awr_codegen::Options {
            bake_params,
            sincos,
            ..awr_codegen::Options::new(source)
        };
        let module = awr_codegen::generate_robot(robot, &options, &robot.file)
            .map_err(|d| load_error(py, &awr_model::LoadErrors::single(d)))?;
        Ok(module.text)
    }

    /// The analysis (`awr analyze --json`, the same content) as a dict; `posture_range`
    /// `(lo, hi)` as `--posture-range`.
    #[pyo3(signature = (*, posture_range=None))]
    fn analyze<'py>(
        &self,
        py: Python<'py>,
        posture_range: Option<(f64, f64)>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut options = awr_analyze::Options::default();
        if let Some((lo, hi)) = posture_range {
            let m = awr_model::MAX_LENGTH;
            if !(lo.is_finite() && hi.is_finite() && lo < hi && lo.abs() <= m && hi.abs() <= m) {
                return Err(usage_error(
                    py,
                    format!(
                        "posture_range ({lo}, {hi}): expected lo < hi, finite, each at most {m:e} in magnitude"
                    ),
                ));
            }
            options.posture_range = Some((lo, hi));
        }
        let robot = self.robot();
        let a = py.detach(|| awr_analyze::analyze(robot, &options));
        let text = serde_json::to_string(&a).map_err(|e| usage_error(py, e.to_string()))?;
        json_loads(py, &text)
    }

    /// A controller of `family` (`"scheme1"`, `"scheme2"`, `"inverse"`, `"steered"`) on the
    /// interpreted model.
    fn controller(slf: Bound<'_, Self>, family: &str) -> PyResult<Controller> {
        let py = slf.py();
        let f = family_named(py, family)?;
        slf.get().numeric().applicability(f).map_err(|why| {
            let e = awr_run::RunError::input(&slf.get().robot().file, "controller", why);
            run_error(py, &e)
        })?;
        Ok(Controller {
            robot: slf.unbind(),
            family: f,
        })
    }

    /// The drive layer of controller family `family` (`awr_core::DriveLayer`: chassis
    /// limits, joint velocity and acceleration limits, command timeout, steering within the
    /// joints, feed-forward). `limits` is a dict with the keys of a scenario's `drive:`
    /// section: `vx`, `vy`, `wz` (each `{velocity, acceleration, deceleration, jerk}`),
    /// `timeout` (s), `joint_acceleration`.
    #[pyo3(signature = (family, limits=None))]
    fn drive_layer(
        slf: Bound<'_, Self>,
        family: &str,
        limits: Option<Bound<'_, PyDict>>,
    ) -> PyResult<runtime::DriveLayer> {
        let py = slf.py();
        let f = family_named(py, family)?;
        slf.get().numeric().applicability(f).map_err(|why| {
            let e = awr_run::RunError::input(&slf.get().robot().file, "drive_layer", why);
            run_error(py, &e)
        })?;
        runtime::drive_layer(slf, f, limits.as_ref())
    }

    /// Wheel odometry (`awr_core::Odometry`, the estimator of `awr simulate` and `awr
    /// odometry`) at `pose` (`[x, y, z, roll, pitch, yaw]`, default the origin).
    /// `measured` names the joints whose encoders are read (default: every joint);
    /// `least_squares` turns slip detection off; `gyro_sigma` fuses an IMU yaw rate
    /// (its standard deviation, rad/s) instead of letting it replace the wheels'.
    #[pyo3(signature = (*, measured=None, pose=None, least_squares=false, huber_k=2.0, min_sigma=1e-3, iterations=8, gyro_sigma=None))]
    #[allow(clippy::too_many_arguments)]
    fn odometry(
        slf: Bound<'_, Self>,
        measured: Option<Vec<String>>,
        pose: Option<[f64; 6]>,
        least_squares: bool,
        huber_k: f64,
        min_sigma: f64,
        iterations: usize,
        gyro_sigma: Option<f64>,
    ) -> PyResult<runtime::Odometry> {
        use awr_core::ConstraintSystem;
        let py = slf.py();
        let numeric = slf.get().numeric();
        let d = numeric.dims();
        let names: Vec<&str> = (0..d.joints).map(|j| numeric.joint_name(j)).collect();
        let mut is_measured = vec![measured.is_none(); d.joints];
        let unknown: Vec<String> = measured
            .iter()
            .flatten()
            .filter(|n| match names.iter().position(|x| x == n) {
                Some(i) => {
                    is_measured[i] = true;
                    false
                }
                None => true,
            })
            .map(|n| format!("`{n}`"))
            .collect();
        if !unknown.is_empty() {
            return Err(usage_error(
                py,
                format!(
                    "measured: no joint {} (joints: {})",
                    unknown.join(", "),
                    names.join(", ")
                ),
            ));
        }
        let ok = huber_k.is_finite()
            && huber_k > 0.0
            && min_sigma.is_finite()
            && min_sigma > 0.0
            && gyro_sigma.is_none_or(|s| s.is_finite() && s > 0.0)
            && pose.is_none_or(|p| p.iter().all(|x| x.is_finite()));
        if !ok {
            return Err(usage_error(
                py,
                "odometry: huber_k, min_sigma and gyro_sigma must be finite and positive, the pose finite",
            ));
        }
        let config = awr_core::OdometryConfig {
            robust: !least_squares,
            huber_k,
            min_sigma,
            iterations,
            gyro: gyro_sigma.map_or(awr_core::GyroMode::Replace, |sigma| {
                awr_core::GyroMode::Fuse { sigma }
            }),
        };
        let mut runner =
            awr_sim::odometry::OdometryRunner::new(numeric, config, pose.unwrap_or([0.0; 6]));
        runner.measured = is_measured;
        Ok(runtime::Odometry::new(slf.unbind(), runner))
    }

    /// For examples/python/bench.py: seconds per call of the Rust work of `constraints`
    /// (evaluation and the row-major copy, no Python), the mean over `repeats` calls at `q`.
    fn _rust_constraints_seconds(
        &self,
        py: Python<'_>,
        q: Vec<f64>,
        repeats: usize,
    ) -> PyResult<f64> {
        let d = awr_core::ConstraintSystem::dims(self.numeric());
        let g = vec![0.0; d.wheels];
        let t = std::time::Instant::now();
        for _ in 0..repeats {
            let r = batch(self.numeric(), std::hint::black_box(&q), &g, 1);
            std::hint::black_box(r.map_err(|e| usage_error(py, e.to_string()))?);
        }
        Ok(t.elapsed().as_secs_f64() / repeats.max(1) as f64)
    }

    /// For examples/python/bench.py: seconds of the Rust batch of `constraints_batch` on
    /// `qs` (`(n, joints)`, contact angles 0), no Python.
    fn _rust_batch_seconds(&self, py: Python<'_>, qs: PyReadonlyArray2<'_, f64>) -> PyResult<f64> {
        let d = awr_core::ConstraintSystem::dims(self.numeric());
        let qs = qs.as_array();
        let count = qs.nrows();
        let q_flat: Vec<f64> = qs.iter().copied().collect();
        let gs = vec![0.0; count * d.wheels];
        let t = std::time::Instant::now();
        let r = batch(self.numeric(), &q_flat, &gs, count);
        let secs = t.elapsed().as_secs_f64();
        std::hint::black_box(r.map_err(|e| usage_error(py, e.to_string()))?);
        Ok(secs)
    }

    fn __repr__(&self) -> String {
        format!(
            "<awr.Robot {} from {}>",
            self.robot().name,
            self.robot().file
        )
    }
}

/// The family named `name`, or a `UsageError` listing them.
pub(crate) fn family_named(py: Python<'_>, name: &str) -> PyResult<awr_core::Family> {
    awr_core::Family::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = awr_core::Family::ALL.iter().map(|f| f.name()).collect();
        usage_error(
            py,
            format!("family `{name}`: expected one of {}", names.join(", ")),
        )
    })
}

/// `json.loads(text)`.
pub(crate) fn json_loads<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (text,))
}

/// One controller family of a robot (`Robot.controller`).
#[pyclass(frozen, module = "awr")]
pub struct Controller {
    robot: Py<Robot>,
    family: awr_core::Family,
}

#[pymethods]
impl Controller {
    /// The family's name.
    #[getter]
    fn family(&self) -> &'static str {
        self.family.name()
    }

    /// One control step: the joint rates (an array in `Robot.joints` order) for the body
    /// twist `xdot` at joint values `q`, and the step's report as a dict (`damped`,
    /// `scaled`, `scale`, `degraded`, `limited`, `residual`). `eta_dot` are Scheme I's
    /// posture rates, `z` Scheme II's null-space vector, `gamma` the contact angles.
    #[pyo3(signature = (q, xdot, *, gamma=None, eta_dot=None, z=None, k_steer=20.0, xddot=None))]
    #[allow(clippy::too_many_arguments)]
    fn step<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'py, f64>,
        xdot: PyReadonlyArray1<'py, f64>,
        gamma: Option<PyReadonlyArray1<'py, f64>>,
        eta_dot: Option<PyReadonlyArray1<'py, f64>>,
        z: Option<PyReadonlyArray1<'py, f64>>,
        k_steer: f64,
        xddot: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyDict>)> {
        use awr_core::{ConstraintSystem, Controller as _};
        let robot = self.robot.get();
        let numeric = robot.numeric();
        let d = numeric.dims();
        let arrays = runtime::StepArrays::new(
            &q,
            xdot.as_array().to_vec(),
            d.wheels,
            [gamma.as_ref(), eta_dot.as_ref(), z.as_ref(), xddot.as_ref()],
        );
        let mut out = vec![0.0; d.joints];
        let report = awr_control::GenericController::new(numeric)
            .step_into(self.family, &arrays.input(k_steer), &mut out)
            .map_err(|e| usage_error(py, e.to_string()))?;
        let r = runtime::report_dict(py, &report)?;
        Ok((PyArray1::from_vec(py, out).into_any(), r))
    }
}

/// The module.
#[pymodule]
fn awr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AwrError", py.get_type::<AwrError>())?;
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("UsageError", py.get_type::<UsageError>())?;
    m.add_class::<Robot>()?;
    m.add_class::<Controller>()?;
    m.add_class::<runtime::DriveLayer>()?;
    m.add_class::<runtime::Odometry>()?;
    m.add_class::<simulate::SimResult>()?;
    m.add_class::<simulate::Run>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    Ok(())
}
