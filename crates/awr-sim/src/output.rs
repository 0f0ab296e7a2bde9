//! Outputs of a simulation: a CSV time series per scheme, `summary.json`, and SVG plots
//! (plotters, no fonts needed): the path view with the robot drawn once a second (paper
//! Fig. 6, 8), the posture errors of both schemes (Fig. 7, 9), and path error, support
//! triangle and slip residual over time.

use crate::geometry::Geometry;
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
    h
}

/// The CSV text of a run.
pub fn csv(run: &Run) -> String {
    let mut out = csv_header(run).join(",");
    out.push('\n');
    for s in &run.samples {
        let mut row: Vec<String> = vec![format!("{:.4}", s.t)];
        let mut push = |x: f64| row.push(format!("{x:.9e}"));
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
        row.push((s.damped as u8).to_string());
        row.push((s.scaled as u8).to_string());
        out.push_str(&row.join(","));
        out.push('\n');
    }
    out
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
    let mut summary = serde_json::Map::new();
    summary.insert("robot".into(), robot.into());
    summary.insert("scenario".into(), scenario.into());
    let plant = runs.first().map_or("kinematic", |r| r.plant);
    summary.insert("plant".into(), plant.into());
    let feedback = runs.first().map_or("truth", |r| r.feedback.key());
    summary.insert("feedback".into(), feedback.into());
    summary.insert("transient_s".into(), transient.into());
    for run in runs {
        let key = run.family.name();
        let p = dir.join(format!("{key}.csv"));
        std::fs::write(&p, csv(run)).map_err(err(&p))?;
        files.push(p);
        let mut s = serde_json::to_value(run.summary(transient)).map_err(err(dir))?;
        if let (Some(obj), Some(f)) = (s.as_object_mut(), run.tracking) {
            obj.insert(
                "tracking_point_m".into(),
                serde_json::json!([f.point[0], f.point[1]]),
            );
        }
        summary.insert(key.into(), s);
        let p = dir.join(format!("path_{key}.svg"));
        path_plot(&p, run, geometry).map_err(err(&p))?;
        files.push(p);
    }
    let p = dir.join("summary.json");
    let text =
        serde_json::to_string_pretty(&serde_json::Value::Object(summary)).map_err(err(&p))?;
    std::fs::write(&p, text + "\n").map_err(err(&p))?;
    files.push(p);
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
    serde_json::json!({ "scheme": scheme_name(run), "frames": frames })
}

/// A static page (no network) that animates every run: chassis, legs, support triangle,
/// reference and track, with play/pause and a time slider.
pub fn animation_html(robot: &str, runs: &[Run], g: &Geometry) -> String {
    let data = serde_json::json!({
        "robot": robot,
        "radius": g.chassis_radius(),
        "runs": runs.iter().map(|r| frames(r, g, 0.02)).collect::<Vec<_>>(),
    });
    ANIMATION_TEMPLATE
        .replace("__TITLE__", &format!("{robot}: awr simulate"))
        .replace("__DATA__", &data.to_string().replace("</", "<\\/"))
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
const views = D.runs.map(run => {
  const c = document.createElement('canvas'); c.width = 520; c.height = 560;
  document.getElementById('views').appendChild(c);
  let xs = [], ys = [];
  run.frames.forEach(f => { xs.push(f.pose[0], f.ref[0]); ys.push(f.pose[1], f.ref[1]); });
  const pad = 0.8, x0 = Math.min(...xs) - pad, x1 = Math.max(...xs) + pad;
  const y0 = Math.min(...ys) - pad, y1 = Math.max(...ys) + pad;
  const s = Math.min(500 / (x1 - x0), 500 / (y1 - y0));
  const P = p => [10 + (p[0] - x0) * s, 550 - (p[1] - y0) * s];
  return {run, ctx: c.getContext('2d'), P, s};
});
const n = Math.max(...D.runs.map(r => r.frames.length));
const slider = document.getElementById('t'); slider.max = n - 1;
function line(ctx, pts, color, w) {
  ctx.strokeStyle = color; ctx.lineWidth = w; ctx.beginPath();
  pts.forEach((p, i) => i ? ctx.lineTo(p[0], p[1]) : ctx.moveTo(p[0], p[1])); ctx.stroke();
}
function draw(k) {
  views.forEach(({run, ctx, P, s}) => {
    const f = run.frames[Math.min(k, run.frames.length - 1)];
    ctx.clearRect(0, 0, 520, 560);
    ctx.fillStyle = '#000'; ctx.font = '14px sans-serif';
    ctx.fillText(run.scheme + '  t = ' + f.t.toFixed(2) + ' s  path error ' + (1000 * f.path_error).toFixed(2) + ' mm', 10, 18);
    line(ctx, run.frames.map(g => P(g.ref)), '#999', 1);
    line(ctx, run.frames.slice(0, k + 1).map(g => P(g.pose)), '#1f5fd0', 2);
    const tri = f.triangle.map(P); if (tri.length > 2) { line(ctx, tri.concat([tri[0]]), '#2a2', 1); }
    const c = P(f.pose); ctx.strokeStyle = '#c33'; ctx.lineWidth = 1.5; ctx.beginPath();
    ctx.arc(c[0], c[1], D.radius * s, 0, 2 * Math.PI); ctx.stroke();
    f.chains.forEach(ch => line(ctx, ch.map(P), '#c33', 3));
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
    let root = SVGBackend::new(path, (800, 800)).into_drawing_area();
    root.fill(&WHITE)?;
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &run.samples {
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
        "{}: path following{} (robot drawn every 1 s)",
        scheme_name(run),
        if run.posture.is_empty() {
            ""
        } else {
            " with reconfiguration"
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
    chart
        .draw_series(LineSeries::new(
            run.samples.iter().map(|s| (s.pose[0], s.pose[1])),
            BLUE.stroke_width(2),
        ))?
        .label("chassis track")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    let step = (1.0 / run.samples.get(1).map_or(1.0, |s| s.t).max(1e-9)).round() as usize;
    let shown: Vec<&Sample> = run.samples.iter().step_by(step.max(1)).collect();
    // The support polygon: through the leg ends (the paper's triangle) for a robot with
    // posture joints, through the wheel contacts otherwise.
    let legs = !run.posture.is_empty();
    let robot_colour = RGBColor(200, 60, 30);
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
                .label("chassis and legs (every 1 s)")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], robot_colour));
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
        if first {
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
            if first && w == 0 {
                series
                    .label("wheels (rolling direction)")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
            }
        }
        let label = format!("{:.0} s", s.t);
        let at = to_world(s.pose, [0.0, 0.0]);
        chart.draw_series(std::iter::once(Text::new(label, at, ("sans-serif", 12))))?;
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

fn series_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let t1 = lines
        .iter()
        .flat_map(|(_, v)| v.last().map(|p| p.0))
        .fold(0.0, f64::max);
    let t1 = if t1 > 0.0 { t1 } else { 1.0 };
    // At most ~1500 points per line: the pictures stay small, the shape stays exact enough.
    let thin = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
        let k = (v.len() / 1500).max(1);
        v.iter()
            .copied()
            .enumerate()
            .filter(|(i, _)| i % k == 0 || *i + 1 == v.len())
            .map(|(_, p)| p)
            .collect()
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, v) in lines {
        for &(_, y) in v {
            if y.is_finite() {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
    }
    // No finite data (a robot without posture joints): a unit range; a flat line: ±1 around it.
    if !(lo.is_finite() && hi.is_finite()) {
        (lo, hi) = (-1.0, 1.0);
    } else if hi - lo < 1e-12 {
        (lo, hi) = (lo - 1.0, hi + 1.0);
    }
    let m = 0.05 * (hi - lo);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t1, (lo - m)..(hi + m))?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_desc)
        .draw()?;
    for (i, (name, v)) in lines.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(thin(v), c.stroke_width(1)))?
            .label(name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;
    Ok(())
}

fn scheme_name(run: &Run) -> &'static str {
    run.family.title()
}

/// Posture errors of every scheme, one panel each (paper Fig. 7 and 9).
pub fn posture_plot(path: &Path, runs: &[Run]) -> DrawResult {
    let root = SVGBackend::new(path, (900, 330 * runs.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((runs.len().max(1), 1));
    for (run, area) in runs.iter().zip(&panels) {
        let lines: Vec<(String, Vec<(f64, f64)>)> = run
            .posture
            .iter()
            .enumerate()
            .map(|(k, &c)| {
                (
                    format!("{} − reference", run.joint_names[c]),
                    run.samples
                        .iter()
                        .map(|s| (s.t, s.posture_error[k]))
                        .collect(),
                )
            })
            .collect();
        series_panel(
            area,
            &format!("{}: posture (hip) errors", scheme_name(run)),
            "error [rad]",
            &lines,
        )?;
    }
    root.present()?;
    Ok(())
}

/// Path error, support-triangle sides and slip residual over time.
pub fn error_plot(path: &Path, runs: &[Run]) -> DrawResult {
    let root = SVGBackend::new(path, (900, 1000)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((3, 1));
    let path_lines: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|r| {
            (
                scheme_name(r).to_string(),
                r.samples.iter().map(|s| (s.t, s.path_error)).collect(),
            )
        })
        .collect();
    series_panel(&panels[0], "path position error", "error [m]", &path_lines)?;
    let mut side_lines = Vec::new();
    if let Some(r) = runs.first() {
        let n = r.samples.first().map_or(0, |s| s.sides.len());
        for i in 0..n {
            side_lines.push((
                format!("{}: side {}", scheme_name(r), i + 1),
                r.samples
                    .iter()
                    .map(|s| (s.t, s.sides.get(i).copied().unwrap_or(f64::NAN)))
                    .collect(),
            ));
        }
    }
    let sides = runs
        .first()
        .and_then(|r| r.samples.first())
        .map_or(0, |s| s.sides.len());
    let side_title = if sides == 3 {
        "support triangle sides (leg ends)"
    } else {
        "support polygon sides (leg ends)"
    };
    series_panel(&panels[1], side_title, "length [m]", &side_lines)?;
    let slip_lines: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|r| {
            (
                scheme_name(r).to_string(),
                r.samples.iter().map(|s| (s.t, s.slip)).collect(),
            )
        })
        .collect();
    series_panel(
        &panels[2],
        "slip residual ‖P V − Q q̇‖ of the actual joint rates",
        "residual [m/s]",
        &slip_lines,
    )?;
    root.present()?;
    Ok(())
}

/// A short text table of the summaries. Robots with posture joints (the ROAMeR) get the
/// paper's columns (hip RMS, support-triangle sides); the others the slip after the
/// transient, the slip their controller expected, and the least rate scale.
pub fn summary_table(runs: &[Run], transient: f64) -> String {
    let mut s = String::new();
    let posture = runs.iter().any(|r| !r.posture.is_empty());
    if posture {
        let _ = writeln!(
            s,
            "{:<10} {:>12} {:>14} {:>12} {:>11} {:>16}",
            "scheme", "path RMS", "heading RMS", "hip RMS", "slip max", "triangle side"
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
                "{:<10} {:>10.3} mm {:>10.3} mrad {:>8.2e} rad {:>11.2e} {:>6.3}–{:.3} m",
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
            "(RMS over t ≥ {transient} s; slip and triangle over the whole run)"
        )
    } else {
        write!(
            s,
            "(RMS and expected slip over t ≥ {transient} s; scale min: the least factor the rates were scaled by to respect the joint-rate limits)"
        )
    };
    s
}

/// Outputs of the rough-ground runs: `<controller>.csv` (t, pose, joints, contact angles,
/// slip), `summary.json` (one object per controller, plus `robot`, `scenario`, `plant`,
/// `slip_ratio_naive_over_spatial`), `rover_side.svg` (side view of the rover on the
/// terrain, every 2 s, for each controller) and `rover_slip.svg` (slip over time).
pub fn write_rover(
    dir: &Path,
    robot: &str,
    sc: &crate::rover::RoverScenario,
    runs: &[crate::rover::RoverRun],
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let mut files = Vec::new();
    let mut summary = serde_json::Map::new();
    summary.insert("robot".into(), robot.into());
    summary.insert("scenario".into(), sc.name.clone().into());
    summary.insert("plant".into(), "kinematic".into());
    summary.insert("transient_s".into(), sc.transient.into());
    for run in runs {
        let key = run.controller.name();
        let mut csv = String::from("t,x,y,z,roll,pitch,yaw");
        for j in &run.joint_names {
            let _ = write!(csv, ",q_{j}");
        }
        for w in 0..run.radii.len() {
            let _ = write!(csv, ",gamma_{}", w + 1);
        }
        csv.push_str(",slip_mps\n");
        for s in &run.samples {
            let _ = write!(csv, "{}", s.t);
            for v in s.pose.iter().chain(&s.q).chain(&s.gamma) {
                let _ = write!(csv, ",{v:.9}");
            }
            let _ = writeln!(csv, ",{:.9}", s.slip);
        }
        let p = dir.join(format!("{key}.csv"));
        std::fs::write(&p, csv).map_err(err(&p))?;
        files.push(p);
        let s = serde_json::to_value(run.summary(sc.transient)).map_err(err(dir))?;
        summary.insert(key.into(), s);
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
    let p = dir.join("summary.json");
    let text =
        serde_json::to_string_pretty(&serde_json::Value::Object(summary)).map_err(err(&p))?;
    std::fs::write(&p, text + "\n").map_err(err(&p))?;
    files.push(p);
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
