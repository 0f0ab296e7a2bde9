//! Parameter sweeps of the physical plant (`awr simulate --sweep mu=0.1,0.2,…`): the sweep
//! specification and how it changes a scenario, and the outputs — `sweep_<key>.csv` (one
//! row per value, family and plant), `sweep_<key>.md` (the table docs/simulation.md shows)
//! and `sweep_<key>.svg` (path RMS and slip max after the transient against the value, log
//! axes, with the kinematic plant's values and the paper run's targets as lines).
//! Running the plants is the caller's (the CLI): awr-sim does not compile the engine.

use crate::output::err;
use crate::scenario::Scenario;
use crate::sim::Summary;
use awr_core::Family;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A scenario setting a sweep varies (the `physics:` keys with numeric values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepKey {
    /// Wheel–ground friction coefficient μ (`physics.mu`).
    Mu,
    /// Extra chassis mass (`physics.payload`, kg).
    Payload,
    /// Physics substeps per control step (`physics.substeps`).
    Substeps,
    /// Drive time constant (`physics.drive_tau`, s).
    DriveTau,
    /// Reflected rotor inertia of each drive (`physics.armature`, kg·m²).
    Armature,
    /// rapier's solver iterations per physics step (`physics.solver_iterations`).
    SolverIterations,
    /// Gauss–Seidel sweeps per solver iteration (`physics.pgs_iterations`).
    PgsIterations,
}

impl SweepKey {
    /// Every key, in the order the messages list them.
    pub const ALL: [SweepKey; 7] = [
        SweepKey::Mu,
        SweepKey::Payload,
        SweepKey::Substeps,
        SweepKey::DriveTau,
        SweepKey::Armature,
        SweepKey::SolverIterations,
        SweepKey::PgsIterations,
    ];

    /// The key as written (`mu`, `payload`, …): the scenario's `physics.<key>`.
    pub fn name(self) -> &'static str {
        match self {
            SweepKey::Mu => "mu",
            SweepKey::Payload => "payload",
            SweepKey::Substeps => "substeps",
            SweepKey::DriveTau => "drive_tau",
            SweepKey::Armature => "armature",
            SweepKey::SolverIterations => "solver_iterations",
            SweepKey::PgsIterations => "pgs_iterations",
        }
    }

    /// Whether the setting is a count (its values must be whole numbers).
    fn integer(self) -> bool {
        matches!(
            self,
            SweepKey::Substeps | SweepKey::SolverIterations | SweepKey::PgsIterations
        )
    }

    /// What the key is, in a title.
    pub fn title(self) -> &'static str {
        match self {
            SweepKey::Mu => "friction μ",
            SweepKey::Payload => "payload",
            SweepKey::Substeps => "substeps",
            SweepKey::DriveTau => "drive time constant",
            SweepKey::Armature => "drive armature",
            SweepKey::SolverIterations => "solver iterations",
            SweepKey::PgsIterations => "Gauss–Seidel sweeps",
        }
    }

    /// The axis label of the figure.
    pub fn axis(self) -> &'static str {
        match self {
            SweepKey::Mu => "friction coefficient μ",
            SweepKey::Payload => "payload on the chassis [kg]",
            SweepKey::Substeps => "physics substeps per control step",
            SweepKey::DriveTau => "drive time constant [s]",
            SweepKey::Armature => "drive armature [kg·m²]",
            SweepKey::SolverIterations => "solver iterations per physics step",
            SweepKey::PgsIterations => "Gauss–Seidel sweeps per solver iteration",
        }
    }

    /// The setting in a table row (`μ = 0.4`, `payload 10 kg`).
    pub fn setting(self, v: f64) -> String {
        match self {
            SweepKey::Mu => format!("μ = {v}"),
            SweepKey::Payload => format!("payload {v} kg"),
            SweepKey::Substeps if v == 1.0 => "1 substep".to_string(),
            SweepKey::Substeps => format!("{v} substeps"),
            SweepKey::DriveTau => format!("drive τ = {v} s"),
            SweepKey::Armature => format!("armature {v} kg·m²"),
            SweepKey::SolverIterations => format!("{v} solver iterations"),
            SweepKey::PgsIterations => format!("{v} PGS sweeps"),
        }
    }

    /// `sc` with this setting at `v`, checked as a scenario file's value is (the message
    /// names the key and its range).
    pub fn apply(self, sc: &Scenario, v: f64) -> Result<Scenario, String> {
        let mut s = sc.clone();
        let p = &mut s.physics;
        // A count: a whole number (its range is the scenario check's).
        let n = if v.fract() == 0.0 && (0.0..=1e6).contains(&v) {
            v as usize
        } else if self.integer() {
            return Err(format!(
                "{}={v}: physics.{} is a count (a whole number)",
                self.name(),
                self.name()
            ));
        } else {
            0
        };
        match self {
            SweepKey::Mu => p.mu = Some(v),
            SweepKey::Payload => p.payload = Some(v),
            SweepKey::Substeps => p.substeps = Some(n),
            SweepKey::DriveTau => p.drive_tau = Some(v),
            SweepKey::Armature => p.armature = Some(v),
            SweepKey::SolverIterations => p.solver_iterations = Some(n),
            SweepKey::PgsIterations => p.pgs_iterations = Some(n),
        }
        let key = format!("physics.{}", self.name());
        match s.check().into_iter().find(|(k, _)| *k == key) {
            Some((_, what)) => Err(format!("{}={v}: {what}", self.name())),
            None => Ok(s),
        }
    }
}

/// A sweep: one key and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// The setting varied.
    pub key: SweepKey,
    /// Its values, in the order given.
    pub values: Vec<f64>,
}

impl Sweep {
    /// Parse `KEY=V1,V2,…` (e.g. `mu=0.1,0.2,0.4`). Values must be distinct numbers.
    pub fn parse(spec: &str) -> Result<Sweep, String> {
        let keys = SweepKey::ALL.map(|k| k.name()).join(", ");
        let (key, values) = spec
            .split_once('=')
            .ok_or_else(|| format!("`{spec}`: expected KEY=V1,V2,… with KEY one of {keys}"))?;
        let key = SweepKey::ALL
            .into_iter()
            .find(|k| k.name() == key.trim())
            .ok_or_else(|| format!("`{spec}`: unknown key `{key}`; the keys are {keys}"))?;
        let mut vs = Vec::new();
        for v in values.split(',') {
            let x: f64 = v
                .trim()
                .parse()
                .map_err(|_| format!("`{spec}`: `{v}` is not a number"))?;
            if !x.is_finite() {
                return Err(format!("`{spec}`: `{v}` is not finite"));
            }
            if vs.contains(&x) {
                return Err(format!("`{spec}`: {x} is given twice"));
            }
            vs.push(x);
        }
        Ok(Sweep { key, values: vs })
    }
}

/// One run of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The value of the swept setting; `None` for the kinematic plant's reference run
    /// (which no physics setting changes).
    pub value: Option<f64>,
    /// The plant.
    pub plant: crate::PlantChoice,
    /// The controller family.
    pub family: Family,
    /// Its metrics.
    pub summary: Summary,
}

const CSV_HEADER: [&str; 14] = [
    "key",
    "value",
    "plant",
    "family",
    "path_rms_m",
    "path_max_m",
    "heading_rms_rad",
    "hip_rms_rad",
    "slip_max_after_transient",
    "slip_rms_mps",
    "residual_max_after_transient",
    "torque_max_nm",
    "torque_rms_nm",
    "fight_rms_nm",
];

/// The CSV of a sweep: one row per point (the kinematic reference rows have an empty
/// value).
pub fn csv(key: SweepKey, points: &[SweepPoint]) -> Result<String, csv::Error> {
    let mut rows = vec![CSV_HEADER.map(String::from).to_vec()];
    for p in points {
        let m = &p.summary;
        let mut row = vec![
            key.name().to_string(),
            p.value.map_or(String::new(), |v| v.to_string()),
            p.plant.to_string(),
            p.family.name().to_string(),
        ];
        row.extend(
            [
                m.path_rms_m,
                m.path_max_m,
                m.heading_rms_rad,
                m.hip_rms_rad,
                m.slip_max_after_transient,
                m.slip_rms_mps,
                m.residual_max_after_transient,
                m.torque_max_nm,
                m.torque_rms_nm,
                m.fight_rms_nm,
            ]
            .iter()
            .map(|x| format!("{x:.6e}")),
        );
        rows.push(row);
    }
    crate::output::csv_text(&rows)
}

/// Three significant digits, plain below 10⁵ and from 10⁻³, else scientific.
fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.2e}");
    }
    let digits = (2 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// The markdown table of a sweep (the one docs/simulation.md shows): per value and family,
/// path and heading RMS, slip and residual max, torque max and fighting RMS, after the
/// transient; the kinematic reference rows last.
pub fn table(key: SweepKey, points: &[SweepPoint]) -> String {
    let mut s = String::from(
        "| setting | family | path RMS | heading RMS | slip max | model residual max | torque max | fighting RMS |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut rows: Vec<&SweepPoint> = points.iter().collect();
    rows.sort_by(|a, b| {
        (a.value.is_none(), a.value.unwrap_or(0.0), a.family.name())
            .partial_cmp(&(b.value.is_none(), b.value.unwrap_or(0.0), b.family.name()))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    for p in rows {
        let m = &p.summary;
        let setting = match p.value {
            Some(v) => key.setting(v),
            None => format!("{} plant", p.plant),
        };
        // A plant without torques (the kinematic one) has none to show.
        let torque = |x: f64| {
            if p.plant == crate::PlantChoice::Kinematic {
                "—".to_string()
            } else {
                format!("{} N·m", sig(x))
            }
        };
        let _ = writeln!(
            s,
            "| {setting} | {} | {} mm | {} mrad | {} m/s | {} m/s | {} | {} |",
            p.family.title(),
            sig(m.path_rms_m * 1e3),
            sig(m.heading_rms_rad * 1e3),
            sig(m.slip_max_after_transient),
            sig(m.residual_max_after_transient),
            torque(m.torque_max_nm),
            torque(m.fight_rms_nm),
        );
    }
    s
}

const COLORS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
];

/// The paper run's targets on a physical plant, after the 2 s transient: path position
/// error RMS (m).
pub const PAPER_PATH_RMS_MAX_M: f64 = 2e-3;
/// The paper run's heading error RMS target on a physical plant (rad).
pub const PAPER_HEADING_RMS_MAX_RAD: f64 = 5e-3;
/// The paper run's physical slip target on a physical plant: the largest wheel
/// contact-point speed after the transient (m/s).
pub const PAPER_SLIP_MAX_MPS: f64 = 0.01;

/// The sweep figure: path RMS and slip max after the transient against the value, one line
/// per family (log axes), the kinematic plant's value of each family dashed, and, when
/// `targets`, the paper run's targets (path RMS < 2 mm, slip max < 0.01 m/s) in grey.
pub fn figure(
    path: &Path,
    title: &str,
    key: SweepKey,
    points: &[SweepPoint],
    targets: bool,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (900, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, rest) = root.split_vertically(40);
    top.draw(&Text::new(
        title.to_string(),
        (10, 12),
        ("sans-serif", 18).into_font(),
    ))?;
    let panels = rest.split_evenly((2, 1));
    let mut families: Vec<Family> = Vec::new();
    for p in points {
        if !families.contains(&p.family) {
            families.push(p.family);
        }
    }
    let values: Vec<f64> = points.iter().filter_map(|p| p.value).collect();
    let (v0, v1) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (v0, v1) = if v0.is_finite() && v1 > v0 {
        let m = 0.04 * (v1 - v0);
        (v0 - m, v1 + m)
    } else if v0.is_finite() {
        (v0 - 1.0, v0 + 1.0)
    } else {
        (0.0, 1.0)
    };
    type Metric = fn(&Summary) -> f64;
    let metrics: [(&str, &str, Metric, f64); 2] = [
        (
            "path position error RMS after the transient",
            "path RMS [m]",
            |m| m.path_rms_m,
            PAPER_PATH_RMS_MAX_M,
        ),
        (
            "slip max after the transient (physical on rapier; residual on the kinematic plant)",
            "slip max [m/s]",
            |m| m.slip_max_after_transient,
            PAPER_SLIP_MAX_MPS,
        ),
    ];
    for ((caption, y_desc, metric, target), area) in metrics.iter().zip(&panels) {
        let ys: Vec<f64> = points
            .iter()
            .map(|p| metric(&p.summary))
            .chain(targets.then_some(*target))
            .filter(|y| y.is_finite() && *y > 0.0)
            .collect();
        let hi = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = ys.iter().copied().fold(f64::INFINITY, f64::min);
        let (lo, hi) = if hi.is_finite() {
            (lo.max(hi * 1e-9) / 2.0, hi * 2.0)
        } else {
            (1e-9, 1.0)
        };
        let floor = |y: f64| if y.is_finite() { y.max(lo) } else { y };
        let mut chart = ChartBuilder::on(area)
            .caption(*caption, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(v0..v1, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(key.axis())
            .y_desc(*y_desc)
            .draw()?;
        for (i, &f) in families.iter().enumerate() {
            let c = COLORS[i % COLORS.len()];
            let mut pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| p.family == f)
                .filter_map(|p| Some((p.value?, floor(metric(&p.summary)))))
                .collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let plant = points
                .iter()
                .find(|p| p.value.is_some())
                .map_or("physical", |p| p.plant.key());
            chart
                .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
                .label(format!("{}, {plant}", f.title()))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
            chart.draw_series(
                pts.iter()
                    .map(|&p| Circle::new(p, 3, c.filled()).into_dyn()),
            )?;
            if let Some(k) = points.iter().find(|p| p.family == f && p.value.is_none()) {
                let y = floor(metric(&k.summary));
                chart
                    .draw_series(DashedLineSeries::new(
                        [(v0, y), (v1, y)],
                        6,
                        4,
                        c.mix(0.7).stroke_width(1),
                    ))?
                    .label(format!("{}, {} plant", f.title(), k.plant))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 8, y)], c.mix(0.7)));
            }
        }
        if targets {
            let grey = BLACK.mix(0.45);
            chart
                .draw_series(DashedLineSeries::new(
                    [(v0, *target), (v1, *target)],
                    2,
                    3,
                    grey.stroke_width(2),
                ))?
                .label("target of the paper run")
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], grey));
        }
        // The legend goes in the corner with the fewest data points (upper right on a tie).
        let (ly0, ly1) = (lo.ln(), hi.ln());
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        let count = |right: bool, upper: bool| {
            points
                .iter()
                .filter_map(|p| Some((p.value?, floor(metric(&p.summary)))))
                .filter(|&(v, y)| {
                    let fx = (v - v0) / (v1 - v0);
                    let fy = (y.ln() - ly0) / (ly1 - ly0);
                    (if right { fx > 0.55 } else { fx < 0.45 })
                        && (if upper { fy > 0.6 } else { fy < 0.4 })
                })
                .count()
        };
        let corner = corners
            .iter()
            .min_by_key(|&&(_, right, upper)| count(right, upper))
            .map_or(SeriesLabelPosition::UpperRight, |c| c.0.clone());
        chart
            .configure_series_labels()
            .position(corner)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.85))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Write `sweep_<key>.csv`, `sweep_<key>.md` and `sweep_<key>.svg` into `dir`; returns the
/// files. `targets`: draw the paper run's targets (the ROAMeR on the paper scenario).
pub fn write(
    dir: &Path,
    title: &str,
    key: SweepKey,
    points: &[SweepPoint],
    targets: bool,
) -> Result<Vec<PathBuf>, awr_model::Diagnostic> {
    std::fs::create_dir_all(dir).map_err(err(dir))?;
    let mut files = Vec::new();
    let p = dir.join(format!("sweep_{}.csv", key.name()));
    std::fs::write(&p, csv(key, points).map_err(err(&p))?).map_err(err(&p))?;
    files.push(p);
    let p = dir.join(format!("sweep_{}.md", key.name()));
    std::fs::write(&p, table(key, points)).map_err(err(&p))?;
    files.push(p);
    let p = dir.join(format!("sweep_{}.svg", key.name()));
    figure(&p, title, key, points, targets).map_err(err(&p))?;
    files.push(p);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_bad_ones_say_why() {
        let s = Sweep::parse("mu=0.1, 0.2,1").unwrap();
        assert_eq!(s.key, SweepKey::Mu);
        assert_eq!(s.values, [0.1, 0.2, 1.0]);
        for (bad, says) in [
            ("mu", "expected KEY=V1,V2"),
            ("friction=0.1", "unknown key `friction`"),
            ("mu=0.1,x", "`x` is not a number"),
            ("mu=0.1,0.1", "given twice"),
            ("payload=inf", "not finite"),
        ] {
            let e = Sweep::parse(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn values_are_checked_as_the_scenario_file_checks_them() {
        let sc = Scenario::paper();
        assert_eq!(SweepKey::Mu.apply(&sc, 0.3).unwrap().physics.mu, Some(0.3));
        assert_eq!(
            SweepKey::Substeps.apply(&sc, 2.0).unwrap().physics.substeps,
            Some(2)
        );
        let e = SweepKey::Mu.apply(&sc, -1.0).unwrap_err();
        assert!(e.contains("physics.mu must be in [0, 10]"), "{e}");
        let e = SweepKey::Substeps.apply(&sc, 1.5).unwrap_err();
        assert!(e.contains("physics.substeps is a count"), "{e}");
        let e = SweepKey::SolverIterations.apply(&sc, 0.0).unwrap_err();
        assert!(
            e.contains("physics.solver_iterations must be in 1..=100"),
            "{e}"
        );
        assert_eq!(
            SweepKey::PgsIterations
                .apply(&sc, 3.0)
                .unwrap()
                .physics
                .pgs_iterations,
            Some(3)
        );
        let e = SweepKey::Payload.apply(&sc, 2e4).unwrap_err();
        assert!(e.contains("physics.payload"), "{e}");
    }

    #[test]
    fn significant_digits() {
        assert_eq!(sig(1460.2), "1460");
        assert_eq!(sig(115.04), "115");
        assert_eq!(sig(0.4213), "0.421");
        assert_eq!(sig(0.00641), "0.00641");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(2.4e-4), "2.40e-4");
    }
}
