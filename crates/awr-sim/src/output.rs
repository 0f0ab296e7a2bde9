//! Outputs of a simulation: a CSV time series per scheme, `summary.json`, and SVG plots
//! (plotters, no fonts needed): the path view with the robot drawn once a second (paper
//! Fig. 6, 8), the posture errors of both schemes (Fig. 7, 9), and path error, support
//! triangle and slip residual over time; the same figures with the runs of two plants
//! overlaid ([`write_comparison`]); `animation.html`.

use crate::geometry::Geometry;
use crate::scenario::PlantChoice;
use crate::sim::{Run, Sample};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The CSV header of a run (documented in docs/simulation.md).
pub fn csv_header(run: &Run) -> Vec<String> {
    let mut h: Vec<String> = [
        "t",
        "x",
        "y",
        "psi",
        "x_ref",
        "y_ref",
        "psi_ref",
        "path_error",
        "heading_error",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(run.joint_names.iter().map(|n| format!("q_{n}")));
    h.extend(run.joint_names.iter().map(|n| format!("qdot_{n}")));
    h.extend(run.joint_names.iter().map(|n| format!("qdot_cmd_{n}")));
    h.extend(
        run.posture
            .iter()
            .map(|&c| format!("posture_error_{}", run.joint_names[c])),
    );
    h.push("slip".into());
    h.push("residual".into());
    h.extend(run.wheel_names.iter().map(|w| format!("slip_{w}")));
    if run.samples.first().is_some_and(|s| !s.torque.is_empty()) {
        h.extend(run.joint_names.iter().map(|n| format!("torque_{n}")));
        h.push("fight".into());
    }
    h.extend(
        [
            "odo_x",
            "odo_y",
            "odo_psi",
            "odo_drift",
            "odo_heading_drift",
            "odo_drift_after_transient",
            "odo_heading_drift_after_transient",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let ns = run.samples.first().map_or(0, |s| s.sides.len());
    h.extend((1..=ns).map(|i| format!("side_{i}")));
    let nc = run.samples.first().map_or(0, |s| s.contact_sides.len());
    h.extend((1..=nc).map(|i| format!("contact_side_{i}")));
    h.push("damped".into());
    h.push("scaled".into());
    h.extend(
        [
            "robust_odo_x",
            "robust_odo_y",
            "robust_odo_psi",
            "robust_odo_drift",
            "robust_odo_heading_drift",
            "robust_odo_drift_after_transient",
            "robust_odo_heading_drift_after_transient",
            "slipped_wheels",
            "robust_odo_var_x",
            "robust_odo_var_y",
            "robust_odo_var_psi",
        ]
        .map(String::from),
    );
    h
}

/// Every CSV column of a run ([`csv_header`]'s names, in its order) and its values, one
/// per sample, unrounded (`damped`, `scaled` as 0 or 1).
pub fn columns(run: &Run) -> Vec<(String, Vec<f64>)> {
    let header = csv_header(run);
    let mut values: Vec<Vec<f64>> = vec![Vec::with_capacity(run.samples.len()); header.len()];
    for s in &run.samples {
        let mut c = values.iter_mut();
        let mut push = |x: f64| {
            if let Some(col) = c.next() {
                col.push(x);
            }
        };
        push(s.t);
        s.pose.iter().chain(&s.reference).for_each(|&x| push(x));
        push(s.path_error);
        push(s.heading_error);
        s.q.iter()
            .chain(&s.qdot)
            .chain(&s.qdot_cmd)
            .chain(&s.posture_error)
            .for_each(|&x| push(x));
        push(s.slip);
        push(s.residual);
        s.wheel_slip.iter().for_each(|&x| push(x));
        if !s.torque.is_empty() {
            s.torque.iter().for_each(|&x| push(x));
            push(s.fight);
        }
        s.odometry.iter().for_each(|&x| push(x));
        push(s.odometry_drift);
        push(s.odometry_heading_drift);
        push(s.steady_odometry_drift);
        push(s.steady_odometry_heading_drift);
        s.sides
            .iter()
            .chain(&s.contact_sides)
            .for_each(|&x| push(x));
        push(f64::from(u8::from(s.damped)));
        push(f64::from(u8::from(s.scaled)));
        s.robust_odometry.iter().for_each(|&x| push(x));
        push(s.robust_odometry_drift);
        push(s.robust_odometry_heading_drift);
        push(s.robust_steady_odometry_drift);
        push(s.robust_steady_odometry_heading_drift);
        push(s.slipped_wheels as f64);
        s.robust_odometry_variance.iter().for_each(|&x| push(x));
    }
    header.into_iter().zip(values).collect()
}

/// The columns written as integers: the flags and the count of slipped wheels.
const INTEGER_COLUMNS: [&str; 3] = ["damped", "scaled", "slipped_wheels"];

/// The CSV text of a run (RFC 4180: a name with a comma or a quote is quoted): the
/// [`columns`], time to 0.1 ms, the flags (0 or 1) and the slipped-wheel count as
/// integers, every other value to ten digits.
pub fn csv(run: &Run) -> Result<String, csv::Error> {
    let cols = columns(run);
    let mut rows = vec![csv_header(run)];
    for i in 0..run.samples.len() {
        let row: Vec<String> = cols
            .iter()
            .enumerate()
            .map(|(k, (name, v))| match k {
                0 => format!("{:.4}", v[i]),
                _ if INTEGER_COLUMNS.contains(&name.as_str()) => format!("{}", v[i] as usize),
                _ => format!("{:.9e}", v[i]),
            })
            .collect();
        rows.push(row);
    }
    csv_text(&rows)
}

/// `rows` (the header first) as CSV text with the `csv` crate: fields quoted where RFC
/// 4180 needs it (a comma, a quote, a line break), `\n` after every record.
pub(crate) fn csv_text<R: AsRef<[String]>>(rows: &[R]) -> Result<String, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    for row in rows {
        w.write_record(row.as_ref())?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| csv::Error::from(e.into_error()))?;
    // Every field is a `&str`, so the text is UTF-8.
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// `text` as HTML character data or an attribute value: `&`, `<`, `>`, `"` and `'` as
/// character references, so a name from a description file (`x</title><script>…`) stays
/// text.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A JSON document to embed in a `<script type="application/json">` block: `<`, `>` and
/// `&` written as the JSON escapes `\u003c`, `\u003e`, `\u0026` (the same document to a
/// JSON parser), so no text in it — `</script>`, `<!--` in a name — can end the block or
/// change how the page parses it.
pub fn script_json(value: &serde_json::Value) -> String {
    value
        .to_string()
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

pub(crate) fn err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> awr_model::Diagnostic + '_ {
    move |e| {
        awr_model::Diagnostic::error(
            &path.display().to_string(),
            None,
            "output file",
            &format!("cannot write: {e}"),
        )
    }
}

/// One run's summary.json object: [`Run::summary`], the joints that reached a position
/// limit (`limit_hits`), the verdict when the run was judged, for a tracked robot its
/// tracking point, and for a skid-steer with the ICR model its parameters (`skid_steer`).
fn run_summary(
    run: &Run,
    transient: f64,
    dir: &Path,
) -> Result<serde_json::Value, awr_model::Diagnostic> {
    let mut s = serde_json::to_value(run.summary(transient)).map_err(err(dir))?;
    if let (Some(obj), Some(f)) = (s.as_object_mut(), run.tracking) {
        obj.insert(
            "tracking_point_m".into(),
            serde_json::json!([f.point[0], f.point[1]]),
        );
    }
    if let Some(obj) = s.as_object_mut() {
        obj.insert(
            "limit_hits".into(),
            serde_json::to_value(&run.limit_hits).map_err(err(dir))?,
        );
        if let Some(v) = &run.verdict {
            obj.insert("verdict".into(), serde_json::to_value(v).map_err(err(dir))?);
        }
        if let Some(u) = &run.skid_steer {
            obj.insert("skid_steer".into(), u.summary_json());
        }
    }
    Ok(s)
}

/// Write `summary` as `dir/summary.json` (pretty, one trailing newline); returns its path.
fn write_summary(
    dir: &Path,
    summary: serde_json::Map<String, serde_json::Value>,
) -> Result<PathBuf, awr_model::Diagnostic> {
    let p = dir.join("summary.json");
    let text =
        serde_json::to_string_pretty(&serde_json::Value::Object(summary)).map_err(err(&p))?;
    std::fs::write(&p, text + "\n").map_err(err(&p))?;
    Ok(p)
}

/// The head of a summary.json object, before the runs: the robot, the scenario, the plant
/// entry (`"plant"` for one, `"plants"` for a comparison), the feedback and the transient.
fn summary_head(
    robot: &str,
    scenario: &str,
    (plant_key, plant): (&str, serde_json::Value),
    runs: &[Run],
    transient: f64,
) -> serde_json::Map<String, serde_json::Value> {
    let mut summary = serde_json::Map::new();
    summary.insert("robot".into(), robot.into());
    summary.insert("scenario".into(), scenario.into());
    summary.insert(plant_key.into(), plant);
    let feedback = runs.first().map_or("truth", |r| r.feedback.key());
    summary.insert("feedback".into(), feedback.into());
    summary.insert("transient_s".into(), transient.into());
    summary
}

/// The `summary.json` object of the runs of one plant (what [`write_all`] writes): the
/// robot, scenario, plant, feedback and transient, then each run's summary under its
/// family's name. `dir` names the directory in an error.
pub fn summary(
    robot: &str,
    scenario: &str,
    transient: f64,
    runs: &[Run],
    dir: &Path,
) -> Result<serde_json::Map<String, serde_json::Value>, awr_model::Diagnostic> {
    let plant = runs.first().map_or("kinematic", |r| r.plant.key());
    let mut summary = summary_head(robot, scenario, ("plant", plant.into()), runs, transient);
    for run in runs {
        summary.insert(run.family.name().into(), run_summary(run, transient, dir)?);
    }
    Ok(summary)
}

/// Write everything into `dir`; returns the files written.
pub fn write_all(
    dir: &Path,
    robot: &str,
    scenario: &str,
    transient: f64,
    runs: &[Run],
    geometry: &Geometry,
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let mut files = Vec::new();
    let summary = summary(robot, scenario, transient, runs, dir)?;
    for run in runs {
        let key = run.family.name();
        let p = dir.join(format!("{key}.csv"));
        std::fs::write(&p, csv(run).map_err(err(&p))?).map_err(err(&p))?;
        files.push(p);
        let p = dir.join(format!("path_{key}.svg"));
        path_plot(&p, run, geometry).map_err(err(&p))?;
        files.push(p);
    }
    files.push(write_summary(dir, summary)?);
    if runs.iter().any(|r| !r.posture.is_empty()) {
        let p = dir.join("posture_errors.svg");
        posture_plot(&p, runs).map_err(err(&p))?;
        files.push(p);
    }
    let p = dir.join("errors.svg");
    error_plot(&p, runs).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("animation.html");
    std::fs::write(&p, animation_html(robot, runs, geometry)).map_err(err(&p))?;
    files.push(p);
    Ok(files)
}

/// The `summary.json` object of the runs of several plants (what [`write_comparison`]
/// writes in its directory): robot, scenario, `"plants"` (their names in order), feedback
/// and transient, then per plant an object with each run's summary under its family's name.
/// `dir` names the directory in an error.
pub fn comparison_summary(
    robot: &str,
    scenario: &str,
    transient: f64,
    runs: &[Run],
    dir: &Path,
) -> Result<serde_json::Map<String, serde_json::Value>, awr_model::Diagnostic> {
    let plants = plants_of(runs);
    let keys = serde_json::json!(plants.iter().map(|p| p.key()).collect::<Vec<_>>());
    let mut summary = summary_head(robot, scenario, ("plants", keys), runs, transient);
    for &plant in &plants {
        let mut per = serde_json::Map::new();
        for run in runs.iter().filter(|r| r.plant == plant) {
            per.insert(run.family.name().into(), run_summary(run, transient, dir)?);
        }
        summary.insert(plant.key().into(), serde_json::Value::Object(per));
    }
    Ok(summary)
}

/// Write the runs of several plants on the same scenario and controllers (`awr simulate
/// --plant both`) into `dir`: each plant's complete single-plant output in `dir/<plant>/`
/// ([`write_all`]: CSVs, its own summary.json, figures, animation), and in `dir` itself
/// the overlays — `path_<family>.svg` (both tracks and robots), `posture_errors.svg`,
/// `errors.svg` ([`compare_error_plot`]), `animation.html` (one view per family, the
/// plants' robots drawn over each other on one timeline) — and a `summary.json` with every
/// plant's summaries under its name (`"plants"` lists them; `"feedback"` as in
/// [`write_all`]). Returns the files written.
pub fn write_comparison(
    dir: &Path,
    robot: &str,
    scenario: &str,
    transient: f64,
    runs: &[Run],
    geometry: &Geometry,
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let plants = plants_of(runs);
    let mut files = Vec::new();
    let summary = comparison_summary(robot, scenario, transient, runs, dir)?;
    for &plant in &plants {
        let own: Vec<Run> = runs.iter().filter(|r| r.plant == plant).cloned().collect();
        files.extend(write_all(
            &dir.join(plant.key()),
            robot,
            scenario,
            transient,
            &own,
            geometry,
        )?);
    }
    // One group per family, its runs in plant order.
    let mut groups: Vec<Vec<&Run>> = Vec::new();
    for run in runs {
        match groups.iter_mut().find(|g| g[0].family == run.family) {
            Some(g) => g.push(run),
            None => groups.push(vec![run]),
        }
    }
    for g in &mut groups {
        g.sort_by_key(|r| plants.iter().position(|&p| p == r.plant));
    }
    for group in &groups {
        let p = dir.join(format!("path_{}.svg", group[0].family.name()));
        path_plot_runs(&p, group, geometry).map_err(err(&p))?;
        files.push(p);
    }
    files.push(write_summary(dir, summary)?);
    if runs.iter().any(|r| !r.posture.is_empty()) {
        let p = dir.join("posture_errors.svg");
        posture_plot_groups(&p, &groups).map_err(err(&p))?;
        files.push(p);
    }
    let ordered: Vec<&Run> = groups.iter().flatten().copied().collect();
    let p = dir.join("errors.svg");
    compare_error_plot(&p, &ordered).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("animation.html");
    std::fs::write(&p, animation_html_views(robot, &groups, geometry)).map_err(err(&p))?;
    files.push(p);
    Ok(files)
}

/// Frames of the animation: every `step`-th sample, world coordinates rounded to 0.1 mm.
fn frames(run: &Run, g: &Geometry, every: f64) -> serde_json::Value {
    let dt = run
        .samples
        .get(1)
        .map_or(1.0, |s| s.t - run.samples[0].t)
        .max(1e-9);
    let step = ((every / dt).round() as usize).max(1);
    let r4 = |x: f64| (x * 1e4).round() / 1e4;
    let pt = |pose: [f64; 3], p: [f64; 2]| {
        let (x, y) = to_world(pose, p);
        serde_json::json!([r4(x), r4(y)])
    };
    let frames: Vec<serde_json::Value> = run
        .samples
        .iter()
        .step_by(step)
        .map(|s| {
            let chains: Vec<Vec<serde_json::Value>> = g
                .chains(&s.q)
                .iter()
                .map(|c| c.iter().map(|&p| pt(s.pose, p)).collect())
                .collect();
            let ends: Vec<serde_json::Value> = crate::geometry::convex_hull(&g.leg_ends(&s.q))
                .iter()
                .map(|&p| pt(s.pose, p))
                .collect();
            serde_json::json!({
                "t": r4(s.t),
                "pose": [r4(s.pose[0]), r4(s.pose[1]), r4(s.pose[2])],
                "ref": [r4(s.reference[0]), r4(s.reference[1])],
                "chains": chains,
                "triangle": ends,
                "path_error": s.path_error,
                "slip": s.slip,
            })
        })
        .collect();
    serde_json::json!({ "plant": run.plant.key(), "frames": frames })
}

/// A static page (no network) that animates every run: chassis, legs, support triangle,
/// reference and track, with play/pause and a time slider.
pub fn animation_html(robot: &str, runs: &[Run], g: &Geometry) -> String {
    let views: Vec<Vec<&Run>> = runs.iter().map(|r| vec![r]).collect();
    animation_html_views(robot, &views, g)
}

/// The animation page of [`animation_html`] with walls (world polygons) drawn in every view
/// (`awr plan`).
pub fn animation_html_with_walls(
    robot: &str,
    runs: &[Run],
    g: &Geometry,
    walls: &[Vec<[f64; 2]>],
) -> String {
    let views: Vec<Vec<&Run>> = runs.iter().map(|r| vec![r]).collect();
    animation_page(robot, &views, g, walls)
}

/// The animation page with one view per entry of `views`; a view with several runs (one
/// family on several plants) draws them over each other, on one timeline.
fn animation_html_views(robot: &str, views: &[Vec<&Run>], g: &Geometry) -> String {
    animation_page(robot, views, g, &[])
}

fn animation_page(
    robot: &str,
    views: &[Vec<&Run>],
    g: &Geometry,
    walls: &[Vec<[f64; 2]>],
) -> String {
    let views: Vec<serde_json::Value> = views
        .iter()
        .filter_map(|v| {
            let first = v.first()?;
            Some(serde_json::json!({
                "title": scheme_name(first),
                "layers": v.iter().map(|r| frames(r, g, 0.02)).collect::<Vec<_>>(),
            }))
        })
        .collect();
    let mut data = serde_json::json!({
        "robot": robot,
        "radius": g.chassis_radius(),
        "views": views,
    });
    if !walls.is_empty() {
        let r4 = |x: f64| (x * 1e4).round() / 1e4;
        data["walls"] = walls
            .iter()
            .map(|w| {
                w.iter()
                    .map(|p| serde_json::json!([r4(p[0]), r4(p[1])]))
                    .collect()
            })
            .collect::<Vec<Vec<serde_json::Value>>>()
            .into();
    }
    // One pass over the template: neither value is searched for the other's marker (a
    // robot named `__DATA__` stays its name).
    let title = escape_html(&format!("{robot}: awr simulate"));
    ANIMATION_TEMPLATE
        .split("__DATA__")
        .map(|part| part.replace("__TITLE__", &title))
        .collect::<Vec<_>>()
        .join(&script_json(&data))
}

const ANIMATION_TEMPLATE: &str = r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>body{font-family:sans-serif;margin:1em}canvas{border:1px solid #ccc;margin-right:1em}
.row{display:flex;flex-wrap:wrap}</style></head>
<body><h2>__TITLE__</h2>
<div><button id="play">pause</button> <input id="t" type="range" min="0" value="0" style="width:60%">
<span id="label"></span></div>
<div class="row" id="views"></div>
<script id="data" type="application/json">__DATA__</script>
<script>
const D = JSON.parse(document.getElementById('data').textContent);
// Per layer (plant): track and robot colours; the first are a single run's.
const COLOURS = [{track: '#1f5fd0', robot: '#c33'}, {track: '#e08a00', robot: '#7a3fc0'}];
const views = D.views.map(view => {
  const c = document.createElement('canvas'); c.width = 520; c.height = 560;
  document.getElementById('views').appendChild(c);
  let xs = [], ys = [];
  view.layers.forEach(l => l.frames.forEach(f => { xs.push(f.pose[0], f.ref[0]); ys.push(f.pose[1], f.ref[1]); }));
  const pad = 0.8, x0 = Math.min(...xs) - pad, x1 = Math.max(...xs) + pad;
  const y0 = Math.min(...ys) - pad, y1 = Math.max(...ys) + pad;
  const s = Math.min(500 / (x1 - x0), 500 / (y1 - y0));
  const P = p => [10 + (p[0] - x0) * s, 550 - (p[1] - y0) * s];
  return {view, ctx: c.getContext('2d'), P, s};
});
const n = Math.max(...D.views.flatMap(v => v.layers.map(l => l.frames.length)));
const slider = document.getElementById('t'); slider.max = n - 1;
function line(ctx, pts, color, w) {
  ctx.strokeStyle = color; ctx.lineWidth = w; ctx.beginPath();
  pts.forEach((p, i) => i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])); ctx.stroke();
}
function draw(k) {
  views.forEach(({view, ctx, P, s}) => {
    ctx.clearRect(0, 0, 520, 560);
    ctx.font = '14px sans-serif';
    const f0 = view.layers[0].frames[Math.min(k, view.layers[0].frames.length - 1)];
    ctx.fillStyle = '#000';
    ctx.fillText(view.title + '  t = ' + f0.t.toFixed(2) + ' s', 10, 18);
    line(ctx, view.layers[0].frames.map(g => P(g.ref)), '#999', 1);
    (D.walls || []).forEach(w => { const q = w.map(P); ctx.fillStyle = '#bbb'; ctx.beginPath();
      q.forEach((p, i) => i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])); ctx.closePath(); ctx.fill(); });
    view.layers.forEach((layer, li) => {
      const col = COLOURS[li % COLOURS.length];
      const f = layer.frames[Math.min(k, layer.frames.length - 1)];
      ctx.globalAlpha = li ? 0.75 : 1;
      ctx.fillStyle = col.robot;
      ctx.fillText(layer.plant + ': path error ' + (1000 * f.path_error).toFixed(2) + ' mm, slip ' + f.slip.toExponential(1) + ' m/s', 10, 36 + 18 * li);
      line(ctx, layer.frames.slice(0, k + 1).map(g => P(g.pose)), col.track, 2);
      const tri = f.triangle.map(P); if (tri.length > 2) { line(ctx, tri.concat([tri[0]]), '#2a2', 1); }
      const c = P(f.pose); ctx.strokeStyle = col.robot; ctx.lineWidth = 1.5; ctx.beginPath();
      ctx.arc(c[0], c[1], D.radius * s, 0, 2 * Math.PI); ctx.stroke();
      f.chains.forEach(ch => line(ctx, ch.map(P), col.robot, 3));
      ctx.globalAlpha = 1;
    });
  });
  document.getElementById('label').textContent = 'frame ' + k + ' / ' + (n - 1);
}
let k = 0, playing = true;
document.getElementById('play').onclick = () => { playing = !playing; document.getElementById('play').textContent = playing ? 'pause' : 'play'; };
slider.oninput = () => { k = +slider.value; draw(k); };
setInterval(() => { if (playing) { k = (k + 1) % n; slider.value = k; draw(k); } }, 20);
draw(0);
</script></body></html>
"#;

fn to_world(pose: [f64; 3], p: [f64; 2]) -> (f64, f64) {
    let (s, c) = pose[2].sin_cos();
    (pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1])
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// Path view: reference circle, chassis track, the robot at t = 0, 1, 2, … s.
pub fn path_plot(path: &Path, run: &Run, g: &Geometry) -> DrawResult {
    path_plot_runs(path, &[run], g)
}

/// Colours of the chassis track and the robot drawings of the first and further plants of
/// a comparison (the first are the single-plant figures' colours).
const TRACKS: [RGBColor; 2] = [BLUE, RGBColor(230, 130, 0)];
const ROBOTS: [RGBColor; 2] = [RGBColor(200, 60, 30), RGBColor(120, 60, 200)];

/// The plants of `runs`, in order of first appearance.
fn plants_of<'a>(runs: impl IntoIterator<Item = &'a Run>) -> Vec<PlantChoice> {
    let mut plants = Vec::new();
    for r in runs {
        if !plants.contains(&r.plant) {
            plants.push(r.plant);
        }
    }
    plants
}

/// `kinematic and rapier`: the plants' keys for titles.
fn plant_list(plants: &[PlantChoice]) -> String {
    plants
        .iter()
        .map(|p| p.key())
        .collect::<Vec<_>>()
        .join(" and ")
}

/// Path view of one family's runs on one or more plants, overlaid: the reference, each
/// plant's chassis track and its robot at t = 0, 1, 2, … s (the first plant in the
/// single-plant colours, the second in its own).
pub fn path_plot_runs(path: &Path, runs: &[&Run], g: &Geometry) -> DrawResult {
    let root = SVGBackend::new(path, (800, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let Some(&run) = runs.first() else {
        root.present()?;
        return Ok(());
    };
    let multi = runs.len() > 1;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in runs.iter().flat_map(|r| &r.samples) {
        for p in [s.pose, s.reference] {
            x0 = x0.min(p[0]);
            x1 = x1.max(p[0]);
            y0 = y0.min(p[1]);
            y1 = y1.max(p[1]);
        }
    }
    if !(x0.is_finite() && x1.is_finite() && y0.is_finite() && y1.is_finite()) {
        (x0, x1, y0, y1) = (-1.0, 1.0, -1.0, 1.0);
    }
    let pad = 0.7;
    let (cx, cy, half) = (
        (x0 + x1) / 2.0,
        (y0 + y1) / 2.0,
        ((x1 - x0).max(y1 - y0)) / 2.0 + pad,
    );
    let title = format!(
        "{}: path following{}{} (robot drawn every 1 s)",
        scheme_name(run),
        if run.posture.is_empty() {
            ""
        } else {
            " with reconfiguration"
        },
        if multi {
            format!(", {} plants", plant_list(&plants_of(runs.iter().copied())))
        } else {
            String::new()
        }
    );
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d((cx - half)..(cx + half), (cy - half)..(cy + half))?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    chart
        .draw_series(LineSeries::new(
            run.samples.iter().map(|s| (s.reference[0], s.reference[1])),
            BLACK.mix(0.5).stroke_width(1),
        ))?
        .label("reference")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.5)));
    for (i, r) in runs.iter().enumerate() {
        let c = TRACKS[i % TRACKS.len()];
        chart
            .draw_series(LineSeries::new(
                r.samples.iter().map(|s| (s.pose[0], s.pose[1])),
                c.stroke_width(2),
            ))?
            .label(if multi {
                format!("chassis track ({})", r.plant)
            } else {
                "chassis track".to_string()
            })
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    // The support polygon: through the leg ends (the paper's triangle) for a robot with
    // posture joints, through the wheel contacts otherwise.
    let legs = !run.posture.is_empty();
    for (i, r) in runs.iter().enumerate() {
        let step = (1.0 / r.samples.get(1).map_or(1.0, |s| s.t).max(1e-9)).round() as usize;
        let shown: Vec<&Sample> = r.samples.iter().step_by(step.max(1)).collect();
        let robot_colour = ROBOTS[i % ROBOTS.len()];
        for (k, s) in shown.iter().enumerate() {
            let shade = robot_colour.mix(0.35 + 0.65 * k as f64 / shown.len().max(1) as f64);
            let first = k == 0;
            let outline: Vec<(f64, f64)> = g
                .chassis_outline(&s.q)
                .iter()
                .map(|&p| to_world(s.pose, p))
                .collect();
            let series = chart.draw_series(std::iter::once(PathElement::new(
                outline,
                shade.stroke_width(1),
            )))?;
            if first {
                series
                    .label(if multi {
                        format!("{}: chassis and legs (every 1 s)", r.plant)
                    } else {
                        "chassis and legs (every 1 s)".to_string()
                    })
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], robot_colour)
                    });
            }
            for chain in g.chains(&s.q) {
                let pts: Vec<(f64, f64)> = chain.iter().map(|&p| to_world(s.pose, p)).collect();
                chart.draw_series(std::iter::once(PathElement::new(
                    pts,
                    shade.stroke_width(2),
                )))?;
            }
            let support = if legs {
                g.leg_ends(&s.q)
            } else {
                g.contacts(&s.q)
            };
            let mut ends: Vec<(f64, f64)> = crate::geometry::convex_hull(&support)
                .iter()
                .map(|&p| to_world(s.pose, p))
                .collect();
            if let Some(&f) = ends.first() {
                ends.push(f);
            }
            let green = GREEN.mix(0.8);
            let series = chart.draw_series(std::iter::once(PathElement::new(
                ends,
                green.stroke_width(1),
            )))?;
            if first && i == 0 {
                series
                    .label(if legs {
                        "support triangle (leg ends)"
                    } else {
                        "support polygon (contacts)"
                    })
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], green));
            }
            for (w, foot) in g.wheel_footprints(&s.q).into_iter().enumerate() {
                let pts: Vec<(f64, f64)> = foot.iter().map(|&p| to_world(s.pose, p)).collect();
                let series = chart.draw_series(std::iter::once(PathElement::new(
                    pts,
                    BLACK.stroke_width(2),
                )))?;
                if first && w == 0 && i == 0 {
                    series
                        .label("wheels (rolling direction)")
                        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
                }
            }
            if i == 0 {
                let label = format!("{:.0} s", s.t);
                let at = to_world(s.pose, [0.0, 0.0]);
                chart.draw_series(std::iter::once(Text::new(label, at, ("sans-serif", 12))))?;
            }
        }
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;
    root.present()?;
    Ok(())
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// The y axis of a time-series panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scale {
    /// Linear, signed values.
    Linear,
    /// Logarithmic, of the magnitudes (zeros drawn at the bottom of the axis).
    Log,
}

/// At most ~1500 points per line: the pictures stay small, the shape stays exact enough.
fn thin(v: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let k = (v.len() / 1500).max(1);
    v.iter()
        .copied()
        .enumerate()
        .filter(|(i, _)| i % k == 0 || *i + 1 == v.len())
        .map(|(_, p)| p)
        .collect()
}

/// One panel of time series (`(label, [(t, y)])` per line) on a linear axis, as the
/// simulator's figures draw them.
pub fn series_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    scaled_panel(area, title, y_desc, lines, Scale::Linear)
}

fn scaled_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
    scale: Scale,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let t1 = lines
        .iter()
        .flat_map(|(_, v)| v.last().map(|p| p.0))
        .fold(0.0, f64::max);
    let t1 = if t1 > 0.0 { t1 } else { 1.0 };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, v) in lines {
        for &(_, y) in v {
            let y = if scale == Scale::Log { y.abs() } else { y };
            if y.is_finite() && (scale == Scale::Linear || y > 0.0) {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(70);
    match scale {
        Scale::Linear => {
            // No finite data (a robot without posture joints): a unit range; a flat line:
            // ±1 around it.
            if !(lo.is_finite() && hi.is_finite()) {
                (lo, hi) = (-1.0, 1.0);
            } else if hi - lo < 1e-12 {
                (lo, hi) = (lo - 1.0, hi + 1.0);
            }
            let m = 0.05 * (hi - lo);
            let chart = builder.build_cartesian_2d(0.0..t1, (lo - m)..(hi + m))?;
            draw_lines(chart, y_desc, lines, |y| y, None)
        }
        Scale::Log => {
            // Six decades at most below the largest value; zeros and smaller values (a
            // sign change of the heading error) sit on the bottom of the axis.
            if !(lo.is_finite() && hi.is_finite()) {
                (lo, hi) = (1e-6, 1.0);
            }
            let lo = lo.max(hi * 1e-6) / 1.5;
            let hi = hi * 1.5;
            let chart = builder.build_cartesian_2d(0.0..t1, (lo..hi).log_scale())?;
            // Powers of ten as `1e-3`, not the axis' `9.999999e-4`.
            let label = |y: &f64| format!("{y:.0e}");
            draw_lines(
                chart,
                y_desc,
                lines,
                move |y: f64| {
                    if y.is_finite() { y.abs().max(lo) } else { y }
                },
                Some(&label),
            )
        }
    }
}

fn draw_lines<'a, DB, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    y_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
    map: impl Fn(f64) -> f64,
    y_labels: Option<&dyn Fn(&f64) -> String>,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    let mut mesh = chart.configure_mesh();
    mesh.x_desc("t [s]").y_desc(y_desc);
    if let Some(f) = y_labels {
        mesh.y_label_formatter(f);
    }
    mesh.draw()?;
    for (i, (name, v)) in lines.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let pts: Vec<(f64, f64)> = thin(v).into_iter().map(|(t, y)| (t, map(y))).collect();
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(1)))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    let mut legend = chart.configure_series_labels();
    legend.border_style(BLACK).background_style(WHITE.mix(0.8));
    if y_labels.is_some() {
        // Log panels: the data decay from the top left; the top right is free.
        legend.position(SeriesLabelPosition::UpperRight);
    }
    legend.draw()?;
    Ok(())
}

fn scheme_name(run: &Run) -> &'static str {
    run.family.title()
}

/// Posture errors of every scheme, one panel each (paper Fig. 7 and 9).
pub fn posture_plot(path: &Path, runs: &[Run]) -> DrawResult {
    let groups: Vec<Vec<&Run>> = runs.iter().map(|r| vec![r]).collect();
    posture_plot_groups(path, &groups)
}

/// The name of a run in a legend: its family, and its plant when several are shown.
fn run_label(run: &Run, multi: bool) -> String {
    if multi {
        format!("{}, {}", scheme_name(run), run.plant)
    } else {
        scheme_name(run).to_string()
    }
}

/// Posture errors, one panel per family; each panel overlays the family's runs (one per
/// plant).
fn posture_plot_groups(path: &Path, groups: &[Vec<&Run>]) -> DrawResult {
    let root = SVGBackend::new(path, (900, 330 * groups.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((groups.len().max(1), 1));
    for (group, area) in groups.iter().zip(&panels) {
        let Some(first) = group.first() else { continue };
        let multi = group.len() > 1;
        let mut lines: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
        for run in group {
            for (k, &c) in run.posture.iter().enumerate() {
                lines.push((
                    if multi {
                        format!("{} − reference ({})", run.joint_names[c], run.plant)
                    } else {
                        format!("{} − reference", run.joint_names[c])
                    },
                    run.samples
                        .iter()
                        .map(|s| (s.t, s.posture_error[k]))
                        .collect(),
                ));
            }
        }
        let title = if multi {
            format!(
                "{}: posture (hip) errors, {} plants",
                scheme_name(first),
                plant_list(&plants_of(group.iter().copied()))
            )
        } else {
            format!("{}: posture (hip) errors", scheme_name(first))
        };
        series_panel(area, &title, "error [rad]", &lines)?;
    }
    root.present()?;
    Ok(())
}

/// The title of a slip panel: what `slip` is on the plants shown.
fn slip_title(runs: &[&Run]) -> &'static str {
    let plants = plants_of(runs.iter().copied());
    match (plants.contains(&PlantChoice::Kinematic), plants.len()) {
        (true, 1) => "slip residual ‖P V − Q q̇‖ of the actual joint rates",
        (false, _) => "physical slip: largest speed of a wheel's material point at its contact",
        (true, _) => {
            "slip: residual ‖P V − Q q̇‖ (kinematic), wheel contact-point speed (physical plants)"
        }
    }
}

/// Path error, support-triangle sides and slip residual over time.
pub fn error_plot(path: &Path, runs: &[Run]) -> DrawResult {
    let root = SVGBackend::new(path, (900, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((3, 1));
    // One line per run of `f` over time.
    let lines = |f: fn(&Sample) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
        runs.iter()
            .map(|r| {
                (
                    scheme_name(r).to_string(),
                    r.samples.iter().map(|s| (s.t, f(s))).collect(),
                )
            })
            .collect()
    };
    let path_lines = lines(|s| s.path_error);
    series_panel(&panels[0], "path position error", "error [m]", &path_lines)?;
    let first: Vec<&Run> = runs.iter().take(1).collect();
    series_panel(
        &panels[1],
        side_title(runs.first()),
        "length [m]",
        &side_lines(&first),
    )?;
    let slip_lines = lines(|s| s.slip);
    let all: Vec<&Run> = runs.iter().collect();
    let kinematic = plants_of(runs.iter()) == [PlantChoice::Kinematic];
    let unit = if kinematic {
        "residual [m/s]"
    } else {
        "slip [m/s]"
    };
    series_panel(&panels[2], slip_title(&all), unit, &slip_lines)?;
    root.present()?;
    Ok(())
}

fn side_title(run: Option<&Run>) -> &'static str {
    let sides = run
        .and_then(|r| r.samples.first())
        .map_or(0, |s| s.sides.len());
    if sides == 3 {
        "support triangle sides (leg ends)"
    } else {
        "support polygon sides (leg ends)"
    }
}

/// The support-polygon sides of `runs` (one line per side and run).
fn side_lines(runs: &[&Run]) -> Vec<(String, Vec<(f64, f64)>)> {
    let mut lines = Vec::new();
    for r in runs {
        let n = r.samples.first().map_or(0, |s| s.sides.len());
        for i in 0..n {
            lines.push((
                format!("{}: side {}", scheme_name(r), i + 1),
                r.samples
                    .iter()
                    .map(|s| (s.t, s.sides.get(i).copied().unwrap_or(f64::NAN)))
                    .collect(),
            ));
        }
    }
    lines
}

/// The runs of several plants overlaid (`errors.svg` of `awr simulate --plant both`): path
/// position error, heading error and slip, on log axes (their magnitudes: the transient
/// and the sub-millimetre tracking after it in one picture).
pub fn compare_error_plot(path: &Path, runs: &[&Run]) -> DrawResult {
    let root = SVGBackend::new(path, (900, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((3, 1));
    let series = |f: &dyn Fn(&Sample) -> f64| -> Vec<(String, Vec<(f64, f64)>)> {
        runs.iter()
            .map(|r| {
                (
                    run_label(r, true),
                    r.samples.iter().map(|s| (s.t, f(s))).collect(),
                )
            })
            .collect()
    };
    let plants = plant_list(&plants_of(runs.iter().copied()));
    scaled_panel(
        &panels[0],
        &format!("path position error, {plants} plants"),
        "error [m]",
        &series(&|s| s.path_error),
        Scale::Log,
    )?;
    scaled_panel(
        &panels[1],
        "heading error |ψ_r − ψ|",
        "error [rad]",
        &series(&|s| s.heading_error),
        Scale::Log,
    )?;
    scaled_panel(
        &panels[2],
        slip_title(runs),
        "slip [m/s]",
        &series(&|s| s.slip),
        Scale::Log,
    )?;
    root.present()?;
    Ok(())
}

/// A short text table of the summaries, every value with its unit. Robots with posture
/// joints (the ROAMeR) get the paper's columns (posture-joint RMS, slip max, the range of
/// the support polygon's sides through the leg ends); the others the slip after the
/// transient, the slip their controller expected, and the least rate scale.
pub fn summary_table(runs: &[Run], transient: f64) -> String {
    let mut s = String::new();
    let posture = runs.iter().any(|r| !r.posture.is_empty());
    if posture {
        let _ = writeln!(
            s,
            "{:<10} {:>12} {:>14} {:>12} {:>12} {:>15}",
            "scheme", "path RMS", "heading RMS", "posture RMS", "slip max", "support side"
        );
    } else {
        let _ = writeln!(
            s,
            "{:<10} {:>12} {:>14} {:>14} {:>14} {:>10}",
            "family", "path RMS", "heading RMS", "slip RMS", "expected slip", "scale min"
        );
    }
    for r in runs {
        let m = r.summary(transient);
        if posture {
            let _ = writeln!(
                s,
                "{:<10} {:>10.3} mm {:>10.3} mrad {:>8.2e} rad {:>8.2e} m/s {:>6.3}–{:.3} m",
                r.family.name(),
                m.path_rms_m * 1e3,
                m.heading_rms_rad * 1e3,
                m.hip_rms_rad,
                m.slip_max,
                m.triangle_side_min_m,
                m.triangle_side_max_m
            );
        } else {
            let _ = writeln!(
                s,
                "{:<10} {:>10.3} mm {:>10.3} mrad {:>8.2e} m/s {:>8.2e} m/s {:>10.3}",
                r.family.name(),
                m.path_rms_m * 1e3,
                m.heading_rms_rad * 1e3,
                m.slip_rms_mps,
                m.expected_slip_max_after_transient,
                m.scale_min
            );
        }
    }
    let _ = if posture {
        write!(
            s,
            "(RMS over t ≥ {transient} s; slip and support sides over the whole run)"
        )
    } else {
        write!(
            s,
            "(RMS and expected slip over t ≥ {transient} s; scale min: the least factor the rates were scaled by to respect the joint-rate limits)"
        )
    };
    s
}

/// The columns of a rover run's CSV ([`write_rover`]): `t`, the chassis pose `x, y, z,
/// roll, pitch, yaw`, `q_<joint>` in assembled order, `gamma_<wheel>` (1-based), `slip_mps`.
#[must_use]
pub fn rover_header(run: &crate::rover::RoverRun) -> Vec<String> {
    let mut header: Vec<String> = ["t", "x", "y", "z", "roll", "pitch", "yaw"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    header.extend(run.joint_names.iter().map(|j| format!("q_{j}")));
    header.extend((1..=run.radii.len()).map(|w| format!("gamma_{w}")));
    header.push("slip_mps".into());
    header
}

/// A rover run's CSV columns ([`rover_header`]) by name, unrounded.
#[must_use]
pub fn rover_columns(run: &crate::rover::RoverRun) -> Vec<(String, Vec<f64>)> {
    let header = rover_header(run);
    let mut cols = vec![Vec::with_capacity(run.samples.len()); header.len()];
    for s in &run.samples {
        let row = std::iter::once(s.t)
            .chain(s.pose.iter().copied())
            .chain(s.q.iter().copied())
            .chain(s.gamma.iter().copied())
            .chain(std::iter::once(s.slip));
        for (c, v) in cols.iter_mut().zip(row) {
            c.push(v);
        }
    }
    header.into_iter().zip(cols).collect()
}

/// The `summary.json` object of a rover's runs on one plant (what [`write_rover`] writes):
/// robot, scenario, plant, transient, each controller's summary under its name, and
/// `slip_ratio_naive_over_spatial` when both ran. `dir` names the directory in an error.
pub fn rover_summary(
    robot: &str,
    sc: &crate::rover::RoverScenario,
    plant: PlantChoice,
    runs: &[crate::rover::RoverRun],
    dir: &Path,
) -> Result<serde_json::Map<String, serde_json::Value>, awr_model::Diagnostic> {
    let mut summary = serde_json::Map::new();
    summary.insert("robot".into(), robot.into());
    summary.insert("scenario".into(), sc.name.clone().into());
    summary.insert("plant".into(), plant.key().into());
    summary.insert("transient_s".into(), sc.transient.into());
    for run in runs {
        let s = serde_json::to_value(run.summary(sc.transient)).map_err(err(dir))?;
        summary.insert(run.controller.name().into(), s);
    }
    let slip = |c: crate::rover::RoverController| {
        runs.iter()
            .find(|r| r.controller == c)
            .map(|r| r.summary(sc.transient).slip_rms_mps)
    };
    if let (Some(a), Some(b)) = (
        slip(crate::rover::RoverController::Naive),
        slip(crate::rover::RoverController::Spatial),
    ) && b > 0.0
    {
        summary.insert("slip_ratio_naive_over_spatial".into(), (a / b).into());
    }
    Ok(summary)
}

/// Outputs of the rough-ground runs: `<controller>.csv` (t, pose, joints, contact angles,
/// slip), `summary.json` (one object per controller, plus `robot`, `scenario`, `plant`,
/// `slip_ratio_naive_over_spatial`), `rover_side.svg` (side view of the rover on the
/// terrain, every 2 s, for each controller) and `rover_slip.svg` (slip over time).
pub fn write_rover(
    dir: &Path,
    robot: &str,
    sc: &crate::rover::RoverScenario,
    plant: PlantChoice,
    runs: &[crate::rover::RoverRun],
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let mut files = Vec::new();
    for run in runs {
        let header = rover_header(run);
        let mut rows = vec![header];
        for s in &run.samples {
            let mut row = vec![s.t.to_string()];
            row.extend(
                s.pose
                    .iter()
                    .chain(&s.q)
                    .chain(&s.gamma)
                    .map(|v| format!("{v:.9}")),
            );
            row.push(format!("{:.9}", s.slip));
            rows.push(row);
        }
        let p = dir.join(format!("{}.csv", run.controller.name()));
        std::fs::write(&p, csv_text(&rows).map_err(err(&p))?).map_err(err(&p))?;
        files.push(p);
    }
    files.push(write_summary(
        dir,
        rover_summary(robot, sc, plant, runs, dir)?,
    )?);
    let p = dir.join("rover_side.svg");
    rover_side_plot(&p, sc, runs).map_err(err(&p))?;
    files.push(p);
    let p = dir.join("rover_slip.svg");
    let lines: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|r| {
            (
                r.controller.name().to_string(),
                r.samples.iter().map(|s| (s.t, s.slip)).collect(),
            )
        })
        .collect();
    let draw = || -> DrawResult {
        let root = SVGBackend::new(&p, (900, 360)).into_drawing_area();
        root.fill(&WHITE)?;
        series_panel(
            &root,
            "slip ‖P Ẋ − Q q̇‖ of the rover's motion",
            "slip [m/s]",
            &lines,
        )?;
        root.present()?;
        Ok(())
    };
    draw().map_err(err(&p))?;
    files.push(p);
    Ok(files)
}

/// Side view (x–z) of the terrain and the rover every 2 s: wheel rims, the chassis centre,
/// one panel per controller.
fn rover_side_plot(
    path: &Path,
    sc: &crate::rover::RoverScenario,
    runs: &[crate::rover::RoverRun],
) -> DrawResult {
    let root = SVGBackend::new(path, (1100, 300 * runs.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((runs.len().max(1), 1));
    for (run, area) in runs.iter().zip(&panels) {
        let xs = run
            .samples
            .iter()
            .flat_map(|s| s.centres.iter().map(|c| c[0]));
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (x0, x1) = if x0.is_finite() {
            (x0 - 0.3, x1 + 0.3)
        } else {
            (-1.0, 1.0)
        };
        let zs = run.samples.iter().map(|s| s.pose[2]);
        let z1 = zs.fold(0.5f64, f64::max) + 0.2;
        let z0 = -0.1;
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!(
                    "{} controller: side view on `{}` (every 2 s)",
                    run.controller.name(),
                    sc.name
                ),
                ("sans-serif", 16),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, z0..z1)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc("z [m]")
            .draw()?;
        let ground: Vec<(f64, f64)> = (0..=800)
            .map(|i| {
                let x = x0 + (x1 - x0) * i as f64 / 800.0;
                (x, sc.terrain.height(x, 0.0))
            })
            .collect();
        chart
            .draw_series(LineSeries::new(ground, BLACK.stroke_width(2)))?
            .label("terrain (y = 0)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        let every = (2.0 / sc.dt).round().max(1.0) as usize;
        let c = COLORS[0];
        for (k, s) in run.samples.iter().step_by(every).enumerate() {
            for (w, centre) in s.centres.iter().enumerate() {
                let r = run.radii[w];
                let rim: Vec<(f64, f64)> = (0..=48)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / 48.0;
                        (centre[0] + r * a.cos(), centre[2] + r * a.sin())
                    })
                    .collect();
                let series = chart.draw_series(LineSeries::new(rim, c.stroke_width(1)))?;
                if k == 0 && w == 0 {
                    series
                        .label("wheel rims")
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
                }
            }
        }
        let track: Vec<(f64, f64)> = run.samples.iter().map(|s| (s.pose[0], s.pose[2])).collect();
        let c2 = COLORS[1 % COLORS.len()];
        chart
            .draw_series(LineSeries::new(track, c2.stroke_width(1)))?
            .label("chassis origin")
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c2));
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_with_commas_quotes_and_newlines_read_back() {
        let rows = vec![
            vec!["t".to_string(), "q_a,\"b\"".into(), "q_c\nd".into()],
            vec!["0".to_string(), "1.5".into(), "-2".into()],
        ];
        let text = csv_text(&rows).unwrap();
        assert_eq!(text, "t,\"q_a,\"\"b\"\"\",\"q_c\nd\"\n0,1.5,-2\n");
        let mut r = csv::Reader::from_reader(text.as_bytes());
        let header: Vec<&str> = r.headers().unwrap().iter().collect();
        assert_eq!(header, rows[0]);
        let values: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
        assert_eq!(values.len(), 1);
        assert_eq!(values[0].iter().collect::<Vec<_>>(), rows[1]);
    }

    #[test]
    fn embedded_json_cannot_end_its_script_block() {
        let name = "</script><!--<script>&'\"";
        let v = serde_json::json!({ "robot": name });
        let text = script_json(&v);
        assert!(!text.contains('<') && !text.contains('>') && !text.contains('&'));
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["robot"], name);
        assert_eq!(
            escape_html(name),
            "&lt;/script&gt;&lt;!--&lt;script&gt;&amp;&#39;&quot;"
        );
    }
}
