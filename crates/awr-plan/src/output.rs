//! What `awr plan` writes: the posture trajectory (`posture.csv`, the columns
//! `t,x,y,heading,<posture joints>` of a trajectory reference), `summary.json`, the figures
//! (`footprint.svg`: the footprint against the walls over time; `margin.svg`: stability
//! margin and clearance over time beside the best fixed posture that fits; `posture.svg`:
//! the posture angles planned and executed), each executed run's CSV (awr-sim's columns)
//! and `animation.html` (awr-sim's page with the walls).

use crate::execute::RunFigures;
use crate::footprint::{Shape, footprint, placed};
use crate::planner::{Context, Fixed, Plan};
use crate::scenario::PlanScenario;
use awr_sim::{Geometry, Run};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Time between rows of `posture.csv` and points of the planned curves (s).
pub const OUTPUT_STEP: f64 = 0.02;

/// The planned trajectory and the best fixed posture evaluated every [`OUTPUT_STEP`]:
/// `(t, clearance, margin)`.
#[derive(Debug, Clone)]
pub struct Evaluated {
    /// The plan's.
    pub planned: Vec<(f64, f64, f64)>,
    /// The best fixed posture's.
    pub fixed: Vec<(f64, f64, f64)>,
}

impl Evaluated {
    /// Evaluate the plan and the fixed posture over the run.
    pub fn new(ctx: &Context, sc: &PlanScenario, plan: &Plan, fixed: &Fixed) -> Evaluated {
        let n = (sc.duration() / OUTPUT_STEP).round() as usize;
        let times = (0..=n).map(|k| k as f64 * OUTPUT_STEP);
        let planned = times
            .clone()
            .map(|t| {
                let (c, m) = ctx.evaluate(&plan.posture(t).0, t);
                (t, c, m)
            })
            .collect();
        let fixed = if fixed.eta.is_empty() {
            Vec::new()
        } else {
            times
                .map(|t| {
                    let (c, m) = ctx.evaluate(&fixed.eta, t);
                    (t, c, m)
                })
                .collect()
        };
        Evaluated { planned, fixed }
    }
    /// Least clearance and least margin of a series.
    pub fn least(series: &[(f64, f64, f64)]) -> (f64, f64) {
        series
            .iter()
            .fold((f64::INFINITY, f64::INFINITY), |(c, m), s| {
                (c.min(s.1), m.min(s.2))
            })
    }
}

fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> awr_model::Diagnostic + '_ {
    move |e| {
        awr_model::Diagnostic::error(
            &path.display().to_string(),
            None,
            "output file",
            &format!("cannot write: {e}"),
        )
    }
}

/// A number for summary.json: `null` when not finite (no wall near: infinite clearance).
fn num(x: f64) -> serde_json::Value {
    if x.is_finite() {
        x.into()
    } else {
        serde_json::Value::Null
    }
}

/// `posture.csv`: `t,x,y,heading,<posture joint names>` every [`OUTPUT_STEP`].
pub fn posture_csv(sc: &PlanScenario, plan: &Plan) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t".to_string(), "x".into(), "y".into(), "heading".into()];
    header.extend(plan.joints.iter().cloned());
    w.write_record(&header)?;
    let n = (sc.duration() / OUTPUT_STEP).round() as usize;
    for k in 0..=n {
        let t = k as f64 * OUTPUT_STEP;
        let (p, _, _) = sc.reference(t);
        let mut row = vec![
            format!("{t:.3}"),
            p[0].to_string(),
            p[1].to_string(),
            p[2].to_string(),
        ];
        row.extend(plan.posture(t).0.iter().map(|x| x.to_string()));
        w.write_record(&row)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Everything `awr plan` writes into `dir`; returns the files written.
#[allow(clippy::too_many_arguments)]
pub fn write_all(
    dir: &Path,
    robot: &str,
    scenario: &str,
    ctx: &Context,
    sc: &PlanScenario,
    plan: &Plan,
    fixed: &Fixed,
    evaluated: &Evaluated,
    runs: &[(Run, RunFigures)],
    geometry: &Geometry,
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let mut files = Vec::new();
    let p = dir.join("posture.csv");
    std::fs::write(&p, posture_csv(sc, plan).map_err(err(&p))?).map_err(err(&p))?;
    files.push(p);
    let (pc, pm) = Evaluated::least(&evaluated.planned);
    let (fc, fm) = Evaluated::least(&evaluated.fixed);
    let mut s = serde_json::Map::new();
    s.insert("robot".into(), robot.into());
    s.insert("scenario".into(), scenario.into());
    s.insert("clearance_required_m".into(), sc.clearance.into());
    s.insert("best_fixed_margin_m".into(), num(fm));
    s.insert(
        "best_fixed_posture".into(),
        plan.joints
            .iter()
            .zip(&fixed.eta)
            .map(|(n, v)| (n.clone(), serde_json::Value::from(*v)))
            .collect::<serde_json::Map<_, _>>()
            .into(),
    );
    s.insert("best_fixed_min_clearance_m".into(), num(fc));
    s.insert(
        "plan".into(),
        serde_json::json!({
            "grid": plan.grid,
            "postures": plan.states,
            "sample_s": plan.sample,
            "samples": plan.times.len(),
            "min_clearance_m": num(pc),
            "min_stability_margin_m": num(pm),
        }),
    );
    let t_end = sc.travel_time();
    let planned_mu = (0..)
        .map(|k| f64::from(k) * 0.02)
        .take_while(|&t| t < t_end)
        .filter_map(|t| ctx.aligned_singularity(&plan.posture(t).0))
        .reduce(f64::min);
    if let (Some(m), Some(serde_json::Value::Object(o))) = (planned_mu, s.get_mut("plan")) {
        o.insert("min_singularity".into(), num(m));
    }
    s.insert(
        "plants".into(),
        runs.iter()
            .map(|(r, _)| serde_json::Value::from(r.plant.key()))
            .collect::<Vec<_>>()
            .into(),
    );
    for (run, f) in runs {
        s.insert(
            run.plant.key().into(),
            serde_json::json!({
                "family": run.family.name(),
                "min_clearance_m": num(f.min_clearance_m),
                "min_stability_margin_m": num(f.min_stability_margin_m),
                "path_rms_m": num(f.path_rms_m),
                "limit_hits": run.limit_hits.len(),
            }),
        );
        if let Some(serde_json::Value::Object(o)) = s.get_mut(run.plant.key()) {
            if let Some(m) = f.min_singularity {
                o.insert("min_singularity".into(), num(m));
            }
            if let Some(m) = f.measured_support_margin_m {
                o.insert("measured_support_margin_m".into(), num(m));
            }
            if let Some(m) = f.measured_support_margin_loaded_m {
                o.insert("measured_support_margin_loaded_m".into(), num(m));
            }
        }
        let p = dir.join(format!("run_{}.csv", run.plant.key()));
        std::fs::write(&p, awr_sim::output::csv(run).map_err(err(&p))?).map_err(err(&p))?;
        files.push(p);
    }
    let p = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(s)).map_err(err(&p))?;
    std::fs::write(&p, text + "\n").map_err(err(&p))?;
    files.push(p);
    let p = dir.join("footprint.svg");
    footprint_plot(&p, ctx, sc, plan, geometry).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("margin.svg");
    margin_plot(&p, sc, evaluated, runs).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("posture.svg");
    posture_plot(&p, sc, plan, runs).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("animation.html");
    let plain: Vec<Run> = runs.iter().map(|(r, _)| r.clone()).collect();
    std::fs::write(
        &p,
        awr_sim::output::animation_html_with_walls(robot, &plain, geometry, ctx.walls()),
    )
    .map_err(err(&p))?;
    files.push(p);
    Ok(files)
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

fn outline(s: &Shape) -> Vec<(f64, f64)> {
    if s.points.len() == 1 {
        let c = s.points[0];
        return (0..=32)
            .map(|i| {
                let a = i as f64 / 32.0 * std::f64::consts::TAU;
                (c[0] + s.radius * a.cos(), c[1] + s.radius * a.sin())
            })
            .collect();
    }
    let mut v: Vec<(f64, f64)> = s.points.iter().map(|p| (p[0], p[1])).collect();
    if s.closed
        && let Some(&f) = v.first()
    {
        v.push(f);
    }
    v
}

/// The footprint against the walls: the planned posture drawn along the path every 0.5 s
/// (darker later), walls grey.
pub fn footprint_plot(
    path: &Path,
    ctx: &Context,
    sc: &PlanScenario,
    plan: &Plan,
    geometry: &Geometry,
) -> DrawResult {
    let root = SVGBackend::new(path, (1000, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for p in &sc.path.waypoints {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let pad = 0.8;
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    // equal scales: widen the shorter axis
    let (w, h) = (x1 - x0, y1 - y0);
    let aspect = 1000.0 / 600.0;
    let (x0, x1, y0, y1) = if w / h > aspect {
        let e = (w / aspect - h) / 2.0;
        (x0, x1, y0 - e, y1 + e)
    } else {
        let e = (h * aspect - w) / 2.0;
        (x0 - e, x1 + e, y0, y1)
    };
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{}: footprint against the walls (planned posture every 0.5 s)",
                sc.name
            ),
            ("sans-serif", 18),
        )
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    for w in ctx.walls() {
        chart.draw_series(std::iter::once(Polygon::new(
            w.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>(),
            RGBColor(170, 170, 170).filled(),
        )))?;
    }
    chart.draw_series(LineSeries::new(
        sc.path.waypoints.iter().map(|p| (p[0], p[1])),
        BLACK.mix(0.4).stroke_width(1),
    ))?;
    let duration = sc.duration();
    let n = (duration / 0.5).floor() as usize;
    for k in 0..=n {
        let t = k as f64 * 0.5;
        let (pose, _, _) = sc.reference(t);
        let q = ctx_q(ctx, plan, t);
        let shapes = placed(&footprint(ctx_robot(ctx), geometry, &q), pose);
        let shade = 0.25 + 0.75 * t / duration.max(1e-9);
        let colour = RGBColor(30, 80, 200).mix(shade);
        for s in &shapes {
            chart.draw_series(std::iter::once(PathElement::new(
                outline(s),
                colour.stroke_width(1),
            )))?;
        }
    }
    root.present()?;
    Ok(())
}

fn ctx_q(ctx: &Context, plan: &Plan, t: f64) -> Vec<f64> {
    ctx.kinematics().q_of(&plan.posture(t).0)
}

fn ctx_robot<'a>(ctx: &Context<'a>) -> &'a awr_model::Robot {
    ctx.kinematics().robot()
}

/// Stability margin over time (planned, best fixed posture, each executed run) and the
/// clearance from the walls with the clearance required.
pub fn margin_plot(
    path: &Path,
    sc: &PlanScenario,
    ev: &Evaluated,
    runs: &[(Run, RunFigures)],
) -> DrawResult {
    let root = SVGBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((2, 1));
    let mut margins = vec![
        (
            "planned".to_string(),
            ev.planned.iter().map(|s| (s.0, s.2)).collect::<Vec<_>>(),
        ),
        (
            "best fixed posture that fits".to_string(),
            ev.fixed.iter().map(|s| (s.0, s.2)).collect(),
        ),
    ];
    let mut clear = vec![
        (
            "planned".to_string(),
            ev.planned
                .iter()
                .map(|s| (s.0, s.1.min(1.0)))
                .collect::<Vec<_>>(),
        ),
        (
            "required".to_string(),
            vec![(0.0, sc.clearance), (sc.duration(), sc.clearance)],
        ),
    ];
    for (run, f) in runs {
        margins.push((
            format!("executed, {}", run.plant),
            f.series.iter().map(|s| (s.0, s.2)).collect(),
        ));
        clear.push((
            format!("executed, {}", run.plant),
            f.series.iter().map(|s| (s.0, s.1.min(1.0))).collect(),
        ));
    }
    awr_sim::output::series_panel(
        &panels[0],
        "stability margin (payload and tipping shift included)",
        "margin [m]",
        &margins,
    )?;
    awr_sim::output::series_panel(
        &panels[1],
        "clearance of the footprint from the walls (cut at 1 m)",
        "clearance [m]",
        &clear,
    )?;
    root.present()?;
    Ok(())
}

/// The posture angles: planned and executed.
pub fn posture_plot(
    path: &Path,
    sc: &PlanScenario,
    plan: &Plan,
    runs: &[(Run, RunFigures)],
) -> DrawResult {
    let root = SVGBackend::new(path, (900, 400)).into_drawing_area();
    root.fill(&WHITE)?;
    let n = (sc.duration() / OUTPUT_STEP).round() as usize;
    let mut lines = Vec::new();
    for (j, name) in plan.joints.iter().enumerate() {
        lines.push((
            format!("{name} planned"),
            (0..=n)
                .map(|k| {
                    let t = k as f64 * OUTPUT_STEP;
                    (t, plan.posture(t).0[j])
                })
                .collect::<Vec<_>>(),
        ));
    }
    for (run, _) in runs {
        for (j, &c) in run.posture.iter().enumerate() {
            lines.push((
                format!(
                    "{} executed, {}",
                    plan.joints.get(j).map_or("", |s| s),
                    run.plant
                ),
                run.samples
                    .iter()
                    .step_by(20)
                    .map(|s| (s.t, s.q[c]))
                    .collect(),
            ));
        }
    }
    awr_sim::output::series_panel(&root, "posture joints", "angle [rad]", &lines)?;
    root.present()?;
    Ok(())
}
