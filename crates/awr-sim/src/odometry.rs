//! The simulator's and the `awr odometry` command's robust odometry: awr-core's
//! [`awr_core::Odometry`] (slip detection, exact SE(2)/SE(3) integration, covariance) with
//! its buffers owned, for one robot and one choice of measured joints.

use crate::sim::SimError;
use awr_core::{ConstraintSystem, Gyro, Odometry, OdometryConfig, OdometryInput, OdometryUpdate};

/// An [`Odometry`] with its workspace, slip flags and measured joints.
#[derive(Debug, Clone)]
pub struct OdometryRunner {
    /// The estimator.
    pub odometry: Odometry,
    work: Vec<f64>,
    /// Per wheel (wheel order): slipped in the last update.
    pub slipped: Vec<bool>,
    /// Per joint (assembled order): measured.
    pub measured: Vec<bool>,
    /// The last update (`None` before the first).
    pub last: Option<OdometryUpdate>,
}

impl OdometryRunner {
    /// An estimator of `sys` at `pose` (`[x, y, z, roll, pitch, yaw]`), every joint
    /// measured.
    pub fn new(sys: &dyn ConstraintSystem, config: OdometryConfig, pose: [f64; 6]) -> Self {
        let d = sys.dims();
        OdometryRunner {
            odometry: Odometry::new(config, pose),
            work: vec![0.0; Odometry::workspace_len(sys)],
            slipped: vec![false; d.wheels],
            measured: vec![true; d.joints],
            last: None,
        }
    }

    /// A planar estimator at `[x, y, ψ]`, every joint measured, the default configuration
    /// (slip detection on).
    pub fn planar(sys: &dyn ConstraintSystem, pose: [f64; 3]) -> Self {
        Self::new(
            sys,
            OdometryConfig::default(),
            [pose[0], pose[1], 0.0, 0.0, 0.0, pose[2]],
        )
    }

    /// One interval of encoder readings `q0 → q1` over `dt`, with an optional IMU reading.
    pub fn step(
        &mut self,
        sys: &dyn ConstraintSystem,
        q0: &[f64],
        q1: &[f64],
        dt: f64,
        gyro: Gyro,
    ) -> Result<OdometryUpdate, SimError> {
        self.step_with(sys, q0, q1, &[], dt, gyro)
    }

    /// [`OdometryRunner::step`] with the contact angles `gamma` (one per wheel; empty:
    /// zero, as on flat ground; a planar robot has none).
    pub fn step_with(
        &mut self,
        sys: &dyn ConstraintSystem,
        q0: &[f64],
        q1: &[f64],
        gamma: &[f64],
        dt: f64,
        gyro: Gyro,
    ) -> Result<OdometryUpdate, SimError> {
        let zeros;
        let gamma = if gamma.is_empty() && !sys.planar() {
            zeros = vec![0.0; sys.dims().wheels];
            &zeros
        } else {
            gamma
        };
        let input = OdometryInput {
            q0,
            q1,
            gamma,
            dt,
            measured: &self.measured,
            gyro,
        };
        let u = self
            .odometry
            .update(sys, &input, &mut self.work, &mut self.slipped)
            .map_err(|e| match e {
                awr_core::OdometryError::Dim(d) => SimError::Model(d),
                other => SimError::Plant(format!("odometry: {other}")),
            })?;
        self.last = Some(u);
        Ok(u)
    }

    /// The planar pose `[x, y, ψ]`.
    pub fn pose2(&self) -> [f64; 3] {
        self.odometry.pose2()
    }
}

/// How `awr odometry` replays a log.
#[derive(Debug, Clone, Default)]
pub struct ReplayOptions {
    /// The measured joints (names as in the description); empty: every joint. Each must
    /// be a column of the log.
    pub joints: Vec<String>,
    /// The column of an IMU reading, if any.
    pub gyro: Option<String>,
    /// The gyro column is an absolute heading (rad) rather than a yaw rate (rad/s).
    pub gyro_heading: bool,
    /// Fuse the gyro with the wheels (its standard deviation, rad/s) instead of replacing
    /// the wheels' yaw rate.
    pub gyro_sigma: Option<f64>,
    /// Plain least squares (no slip detection).
    pub least_squares: bool,
    /// The residual scale's floor (m/s; `OdometryConfig::min_sigma`), default 1 mm/s.
    pub min_sigma: Option<f64>,
}

/// Replay a log of joint positions (`text`, CSV with a `t` column in s and one column
/// per joint named as in the description) through the robust odometry from the origin:
/// the poses as CSV, `t,x,y,z,roll,pitch,yaw`, the pose covariance's diagonal
/// (`var_x … var_yaw`), then `slip_<wheel>` (0/1) per wheel. Every problem of the log is
/// collected, each naming `file`, the line and the column.
pub fn replay_csv(
    sys: &dyn ConstraintSystem,
    file: &str,
    text: &str,
    options: &ReplayOptions,
) -> Result<String, awr_model::LoadErrors> {
    use awr_model::Diagnostic;
    let mut errors: Vec<Diagnostic> = Vec::new();
    let mut error = |line: Option<usize>, element: &str, message: String| {
        errors.push(Diagnostic::error(file, line, element, &message));
    };
    let d = sys.dims();
    let joints: Vec<&str> = (0..d.joints).map(|j| sys.joint_name(j)).collect();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let header: Vec<String> = match records.next() {
        Some(Ok(r)) => r.iter().map(str::to_string).collect(),
        Some(Err(e)) => {
            error(Some(1), "header", format!("not CSV: {e}"));
            Vec::new()
        }
        None => {
            error(
                None,
                "header",
                "the log is empty: expected a header `t,<joint>,…`".into(),
            );
            Vec::new()
        }
    };
    // Columns: t, joints, the gyro; anything else is an error.
    let mut t_col = None;
    let mut gyro_col = None;
    let mut joint_col: Vec<Option<usize>> = vec![None; d.joints];
    for (c, name) in header.iter().enumerate() {
        let element = format!("column `{name}`");
        if name == "t" {
            t_col = Some(c);
        } else if options.gyro.as_deref() == Some(name.as_str()) {
            gyro_col = Some(c);
        } else if let Some(j) = joints.iter().position(|n| n == name) {
            if joint_col[j].is_some() {
                error(Some(1), &element, "appears twice".into());
            }
            joint_col[j] = Some(c);
        } else {
            error(
                Some(1),
                &element,
                format!(
                    "unknown column: not `t`, a joint of `{}` ({}) or the gyro column",
                    sys.name(),
                    joints.join(", ")
                ),
            );
        }
    }
    if !header.is_empty() && t_col.is_none() {
        error(
            Some(1),
            "column `t`",
            "missing: the log needs a time column `t` (s)".into(),
        );
    }
    if let (Some(g), None, false) = (&options.gyro, gyro_col, header.is_empty()) {
        error(
            Some(1),
            &format!("column `{g}`"),
            "missing: `--gyro` names it".into(),
        );
    }
    let mut measured = vec![options.joints.is_empty(); d.joints];
    for name in &options.joints {
        match joints.iter().position(|n| n == name) {
            Some(j) => measured[j] = true,
            None => error(
                None,
                &format!("joint `{name}`"),
                format!("not a joint of `{}` ({})", sys.name(), joints.join(", ")),
            ),
        }
    }
    for (j, &m) in measured.iter().enumerate() {
        if m && joint_col[j].is_none() && !header.is_empty() {
            error(
                Some(1),
                &format!("column `{}`", joints[j]),
                "missing: a measured joint has no column in the log".into(),
            );
        }
    }
    // Rows: every value a finite number, time strictly increasing.
    let mut rows: Vec<(f64, Vec<f64>, f64)> = Vec::new();
    let mut last_t: Option<f64> = None;
    for (i, rec) in records.enumerate() {
        let line = i + 2;
        let rec = match rec {
            Ok(r) => r,
            Err(e) => {
                error(Some(line), "row", format!("not CSV: {e}"));
                continue;
            }
        };
        if rec.len() != header.len() {
            error(
                Some(line),
                "row",
                format!("{} fields, the header has {}", rec.len(), header.len()),
            );
            continue;
        }
        let mut value = |c: Option<usize>| -> Option<f64> {
            let c = c?;
            let v = rec.get(c)?;
            match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Some(x),
                _ => {
                    error(
                        Some(line),
                        &format!("column `{}`", header[c]),
                        format!("`{v}` is not a finite number"),
                    );
                    Some(f64::NAN)
                }
            }
        };
        let t = value(t_col).unwrap_or(f64::NAN);
        let q: Vec<f64> = joint_col.iter().map(|&c| value(c).unwrap_or(0.0)).collect();
        let g = value(gyro_col).unwrap_or(0.0);
        if let Some(prev) = last_t
            && t.is_finite()
            && t <= prev
        {
            error(
                Some(line),
                "column `t`",
                format!("time {t} s does not increase (the row before has {prev} s)"),
            );
        }
        if t.is_finite() {
            last_t = Some(t);
        }
        rows.push((t, q, g));
    }
    if !errors.is_empty() {
        return Err(awr_model::LoadErrors {
            diagnostics: errors,
        });
    }
    let config = OdometryConfig {
        robust: !options.least_squares,
        min_sigma: options
            .min_sigma
            .unwrap_or(OdometryConfig::default().min_sigma),
        gyro: match options.gyro_sigma {
            Some(sigma) => awr_core::GyroMode::Fuse { sigma },
            None => awr_core::GyroMode::Replace,
        },
        ..OdometryConfig::default()
    };
    let mut runner = OdometryRunner::new(sys, config, [0.0; 6]);
    runner.measured = measured;
    let gyro = |g: f64| match (gyro_col, options.gyro_heading) {
        (None, _) => Gyro::None,
        (Some(_), false) => Gyro::YawRate(g),
        (Some(_), true) => Gyro::Heading(g),
    };
    let mut header_out: Vec<String> = ["t", "x", "y", "z", "roll", "pitch", "yaw"]
        .into_iter()
        .chain([
            "var_x",
            "var_y",
            "var_z",
            "var_roll",
            "var_pitch",
            "var_yaw",
        ])
        .map(String::from)
        .collect();
    header_out.extend((0..d.wheels).map(|w| format!("slip_{}", sys.wheel_name(w))));
    let mut out = vec![header_out];
    let planar = sys.planar();
    let mut line_of = |t: f64, r: &OdometryRunner| {
        let mut row = vec![format!("{t}")];
        let pose = r.odometry.pose(planar);
        let c = r.odometry.pose_covariance();
        row.extend(pose.iter().map(|x| format!("{x:.9e}")));
        row.extend((0..6).map(|i| format!("{:.9e}", c[7 * i])));
        row.extend(r.slipped.iter().map(|&s| u8::from(s).to_string()));
        out.push(row);
    };
    if let Some((t0, _, g0)) = rows.first() {
        // The first reading fixes an absolute heading's offset.
        if let Gyro::Heading(h) = gyro(*g0) {
            runner.odometry.set_gyro_heading(h);
        }
        line_of(*t0, &runner);
    }
    for (i, pair) in rows.windows(2).enumerate() {
        let ((t0, q0, _), (t1, q1, g1)) = (&pair[0], &pair[1]);
        let reading = gyro(*g1);
        runner.step(sys, q0, q1, t1 - t0, reading).map_err(|e| {
            awr_model::LoadErrors::single(Diagnostic::error(
                file,
                Some(i + 3),
                "row",
                &e.to_string(),
            ))
        })?;
        line_of(*t1, &runner);
    }
    crate::output::csv_text(&out).map_err(|e| {
        awr_model::LoadErrors::single(Diagnostic::error(file, None, "output", &e.to_string()))
    })
}
