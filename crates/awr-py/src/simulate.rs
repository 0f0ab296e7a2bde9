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

/// A [`Run`] of `family` on `plant` with its CSV columns and its summary entry.
fn new_run(
    py: Python<'_>,
    family: &str,
    plant: &str,
    columns: Vec<(String, Vec<f64>)>,
    summary: Bound<'_, PyAny>,
) -> PyResult<Run> {
    let cols = PyDict::new(py);
    for (name, values) in columns {
        cols.set_item(name, PyArray1::from_vec(py, values))?;
    }
    Ok(Run {
        family: family.to_string(),
        plant: plant.to_string(),
        columns: cols.unbind(),
        summary: summary.unbind(),
    })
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
    /// The run of `family` (`"scheme1"`, `"naive"`, …), or of `(family, plant)` when
    /// several plants ran (`plant="both"`).
    fn __getitem__<'py>(
        &self,
        py: Python<'py>,
        key: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (family, plant): (String, Option<String>) = match key.extract::<String>() {
            Ok(f) => (f, None),
            Err(_) => {
                let (f, p) = key.extract::<(String, String)>().map_err(|_| {
                    pyo3::exceptions::PyTypeError::new_err(
                        "a run is indexed by its family's name or by (family, plant)",
                    )
                })?;
                (f, Some(p))
            }
        };
        let mut found = Vec::new();
        for r in self.runs.bind(py).iter() {
            let run = r.cast::<Run>()?.get();
            if run.family == family && plant.as_ref().is_none_or(|p| *p == run.plant) {
                found.push(r);
            }
        }
        match found.len() {
            1 => Ok(found.remove(0)),
            0 => Err(pyo3::exceptions::PyKeyError::new_err(match plant {
                None => format!("no run of `{family}`"),
                Some(p) => format!("no run of `{family}` on the {p} plant"),
            })),
            _ => Err(pyo3::exceptions::PyKeyError::new_err(format!(
                "`{family}` ran on several plants: index by (family, plant), e.g. result[\"{family}\", \"rapier\"]"
            ))),
        }
    }
}

/// `awr.simulate(robot, scenario=None, *, plant=None, families=None, feedback=None,
/// interpreted=False, **overrides)`: `awr simulate` of `robot` (its default scenario, or
/// the scenario file `scenario`) on one plant (`"kinematic"` or `"rapier"`) or `"both"` (default the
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
        Some("both") => Some(vec![PlantChoice::Kinematic, PlantChoice::Rapier]),
        Some(other) => {
            return Err(usage_error(
                py,
                format!("plant `{other}`: expected kinematic, rapier or both"),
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
    let model = outcome.model_kind.to_string();
    let here = std::path::Path::new("summary.json");
    let name = &r.robot().name;
    let json = |m: serde_json::Map<String, serde_json::Value>| {
        let text = serde_json::to_string(&serde_json::Value::Object(m))
            .map_err(|e| usage_error(py, e.to_string()))?;
        json_loads(py, &text)
    };
    let load = |d| crate::load_error(py, &awr_model::LoadErrors::single(d));
    let list = PyList::empty(py);
    let (scenario, summary) = match outcome.kind {
        awr_run::OutcomeKind::Planar {
            scenario: sc,
            plants,
            runs,
            ..
        } => {
            let summary = if plants.len() > 1 {
                awr_sim::output::comparison_summary(name, &sc.name, sc.transient, &runs, here)
            } else {
                awr_sim::output::summary(name, &sc.name, sc.transient, &runs, here)
            }
            .map_err(load)?;
            let summary = json(summary)?;
            for run in &runs {
                let key = run.family.name();
                let own = if plants.len() > 1 {
                    summary.get_item(run.plant.key())?.get_item(key)?
                } else {
                    summary.get_item(key)?
                };
                list.append(new_run(
                    py,
                    key,
                    run.plant.key(),
                    awr_sim::output::columns(run),
                    own,
                )?)?;
            }
            (sc.name.clone(), summary)
        }
        awr_run::OutcomeKind::Rover {
            scenario: sc,
            plants,
        } => {
            // One summary.json per plant, as the CLI writes them (`DIR/<plant>/` for both).
            let per = PyDict::new(py);
            for (plant, runs) in &plants {
                let summary = json(
                    awr_sim::output::rover_summary(name, &sc, *plant, runs, here).map_err(load)?,
                )?;
                for run in runs {
                    let key = run.controller.name();
                    list.append(new_run(
                        py,
                        key,
                        plant.key(),
                        awr_sim::output::rover_columns(run),
                        summary.get_item(key)?,
                    )?)?;
                }
                per.set_item(plant.key(), summary)?;
            }
            let summary = if plants.len() > 1 {
                per.into_any()
            } else {
                per.values().get_item(0)?
            };
            (sc.name.clone(), summary)
        }
        awr_run::OutcomeKind::Sweeps { .. } => {
            return Err(usage_error(
                py,
                "awr.simulate runs no sweeps: call it once per value",
            ));
        }
    };
    Ok(SimResult {
        scenario,
        model,
        summary: summary.unbind(),
        runs: list.unbind(),
        warnings,
    })
}
