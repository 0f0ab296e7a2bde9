//! `awr.simulate`: awr-run's orchestration (the code `awr simulate` runs) from Python, with
//! the GIL released; the result's runs expose every CSV column as a numpy array and the
//! summary as the dict `summary.json` holds.

use crate::{Robot, family_named, json_loads, run_error, usage_error};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// One run: a controller family on a plant.
#[pyclass(frozen, module = "awr")]
pub struct Run {
    /// The family's name (`scheme1`, …).
    #[pyo3(get)]
    family: String,
    /// The plant (`kinematic`, `rapier`).
    #[pyo3(get)]
    plant: String,
    /// Every CSV column by its header name, as a numpy array (unrounded).
    #[pyo3(get)]
    columns: Py<PyDict>,
    /// The run's entry of `summary.json`.
    #[pyo3(get)]
    summary: Py<PyAny>,
}

#[pymethods]
impl Run {
    /// The column `name` (`t`, `x`, `path_error`, `q_<joint>`, …).
    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let cols = self.columns.bind(py);
        cols.get_item(name)?
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(format!("no column `{name}`")))
    }

    fn __repr__(&self) -> String {
        format!("<awr.Run {} on the {} plant>", self.family, self.plant)
    }
}

/// What `awr.simulate` returns.
#[pyclass(frozen, module = "awr", name = "Result")]
pub struct SimResult {
    /// The scenario's name.
    #[pyo3(get)]
    scenario: String,
    /// The constraint model that ran: `generated` or `interpreted`.
    #[pyo3(get)]
    model: String,
    /// The summary (`summary.json`'s content) as a dict.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The runs, in order.
    #[pyo3(get)]
    runs: Py<PyList>,
    /// The warnings `awr simulate` prints on standard error, in order.
    #[pyo3(get)]
    warnings: Vec<String>,
}

#[pymethods]
impl SimResult {
    /// The run of `family` (`"scheme1"`, …).
    fn __getitem__<'py>(&self, py: Python<'py>, family: &str) -> PyResult<Bound<'py, PyAny>> {
        for r in self.runs.bind(py).iter() {
            if r.cast::<Run>()?.get().family == family {
                return Ok(r);
            }
        }
        Err(pyo3::exceptions::PyKeyError::new_err(format!(
            "no run of `{family}`"
        )))
    }
}

/// `awr.simulate(robot, scenario=None, *, plant=None, families=None, feedback=None,
/// interpreted=False, **overrides)`: `awr simulate` of `robot` (its default scenario, or
/// the scenario file `scenario`) on one plant (`"kinematic"` or `"rapier"`; default the
/// scenario's), the `families` by name (default the robot's), the pose fed back
/// (`"truth"`, `"odometry"`); `overrides` set the scenario's physics (`mu`, `payload`,
/// `substeps`, `drive_tau`, `armature`, `solver_iterations`, `pgs_iterations`) as a sweep
/// value does. Runs with the GIL released.
#[pyfunction]
#[pyo3(signature = (robot, scenario=None, *, plant=None, families=None, feedback=None, interpreted=false, **overrides))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    robot: &Bound<'_, Robot>,
    scenario: Option<std::path::PathBuf>,
    plant: Option<&str>,
    families: Option<Vec<String>>,
    feedback: Option<&str>,
    interpreted: bool,
    overrides: Option<&Bound<'_, PyDict>>,
) -> PyResult<SimResult> {
    use awr_sim::PlantChoice;
    let r = robot.get();
    let mut req = awr_run::Request::new(r.robot(), r.builtin_module());
    req.interpreted = interpreted;
    for f in families.unwrap_or_default() {
        req.families.push(family_named(py, &f)?);
    }
    if let Some(p) = &scenario {
        req.scenario = awr_run::ScenarioSource::File(p);
    }
    req.plants = match plant {
        None => None,
        Some("kinematic") => Some(vec![PlantChoice::Kinematic]),
        Some("rapier") => Some(vec![PlantChoice::Rapier]),
        Some(other) => {
            return Err(usage_error(
                py,
                format!("plant `{other}`: expected kinematic or rapier"),
            ));
        }
    };
    req.feedback = match feedback {
        None => None,
        Some("truth") => Some(awr_sim::Feedback::Truth),
        Some("odometry") => Some(awr_sim::Feedback::Odometry),
        Some("robust_odometry") => Some(awr_sim::Feedback::RobustOdometry),
        Some(other) => {
            return Err(usage_error(
                py,
                format!("feedback `{other}`: expected truth, odometry or robust_odometry"),
            ));
        }
    };
    if let Some(o) = overrides {
        use awr_sim::sweep::SweepKey;
        for (k, v) in o.iter() {
            let k: String = k.extract()?;
            let key = SweepKey::ALL
                .into_iter()
                .find(|s| s.name() == k)
                .ok_or_else(|| {
                    let names: Vec<&str> = SweepKey::ALL.iter().map(|s| s.name()).collect();
                    usage_error(
                        py,
                        format!(
                            "`{k}`: not a setting simulate takes (settings: {})",
                            names.join(", ")
                        ),
                    )
                })?;
            req.overrides.push((key, v.extract()?));
        }
    }
    let mut warnings = Vec::new();
    let outcome = py
        .detach(|| awr_run::simulate(&req, &mut |m| warnings.push(m.to_string())))
        .map_err(|e| run_error(py, &e))?;
    let awr_run::OutcomeKind::Planar {
        scenario: sc, runs, ..
    } = outcome.kind
    else {
        return Err(usage_error(
            py,
            format!(
                "{} is spatial: its rover loop runs from the CLI (`awr simulate`); awr.simulate runs planar robots",
                r.robot().file
            ),
        ));
    };
    let summary = awr_sim::output::summary(
        &r.robot().name,
        &sc.name,
        sc.transient,
        &runs,
        std::path::Path::new("summary.json"),
    )
    .map_err(|d| crate::load_error(py, &awr_model::LoadErrors::single(d)))?;
    let text = serde_json::to_string(&serde_json::Value::Object(summary))
        .map_err(|e| usage_error(py, e.to_string()))?;
    let summary = json_loads(py, &text)?;
    let list = PyList::empty(py);
    for run in &runs {
        let cols = PyDict::new(py);
        for (name, values) in awr_sim::output::columns(run) {
            cols.set_item(name, PyArray1::from_vec(py, values))?;
        }
        let own = summary.get_item(run.family.name())?;
        list.append(Run {
            family: run.family.name().to_string(),
            plant: run.plant.key().to_string(),
            columns: cols.unbind(),
            summary: own.unbind(),
        })?;
    }
    Ok(SimResult {
        scenario: sc.name.clone(),
        model: outcome.model_kind.to_string(),
        summary: summary.unbind(),
        runs: list.unbind(),
        warnings,
    })
}
