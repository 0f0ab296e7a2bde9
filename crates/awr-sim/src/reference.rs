//! Reference motions of a scenario besides the circle (`reference:` in a scenario file):
//! smoothed waypoint paths and straight lines with turns, both timed by a speed profile
//! within the given speed and acceleration limits; a figure-eight; and trajectory files
//! (CSV of `t, x, y`, an optional `heading` and optional posture columns by joint name).
//!
//! Each gives the reference pose ξ_r = (x, y, ψ), its rate and its second derivative at
//! any t ([`ReferenceState`]). Waypoints and lines are a path of straight pieces and
//! circular arcs, parameterised by arc length `s` (tangent continuous: the waypoints'
//! corners are blended by arcs tangent to both sides), timed by a speed profile `s(t)`
//! made of pieces of constant acceleration: from rest to rest, at most `max_speed`, at
//! most `max_accel` along the path, and on an arc of curvature κ at most
//! `√(max_lateral_accel / κ)`.

use serde::Deserialize;
use std::f64::consts::PI;

/// The reference pose `[x, y, ψ]` at an instant, its rate and its second derivative.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReferenceState {
    /// ξ_r (m, m, rad).
    pub pose: [f64; 3],
    /// ξ̇_r (m/s, m/s, rad/s).
    pub rate: [f64; 3],
    /// ξ̈_r (m/s², m/s², rad/s²); piecewise continuous for paths (it jumps where a speed
    /// profile piece or a path piece starts).
    pub accel: [f64; 3],
}

/// One piece of a `lines` reference: `{forward: L}` or `{turn: φ, radius: r}`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Segment {
    /// Straight ahead this far (m).
    #[serde(default)]
    pub forward: Option<f64>,
    /// Turn by this angle (rad, positive = left) …
    #[serde(default)]
    pub turn: Option<f64>,
    /// … on an arc of this radius (m).
    #[serde(default)]
    pub radius: Option<f64>,
}

/// A scenario's `reference:` (instead of the circle of `path:`).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Reference {
    /// Straight lines through waypoints, the corners blended by arcs.
    Waypoints {
        /// The waypoints `[x, y]` (m), at least 2.
        points: Vec<[f64; 2]>,
        /// Radius of the arc blending each corner (m); smaller where the sides are short.
        corner_radius: f64,
        /// Speed limit (m/s).
        max_speed: f64,
        /// Acceleration limit along the path (m/s²).
        max_accel: f64,
        /// Lateral acceleration limit on the arcs (m/s²); default `max_accel`.
        #[serde(default)]
        max_lateral_accel: Option<f64>,
    },
    /// Straight lines and turns from a start pose.
    Lines {
        /// Start `[x, y, direction]` (m, m, rad).
        start: [f64; 3],
        /// The pieces, in order.
        segments: Vec<Segment>,
        /// Speed limit (m/s).
        max_speed: f64,
        /// Acceleration limit along the path (m/s²).
        max_accel: f64,
        /// Lateral acceleration limit on the arcs (m/s²); default `max_accel`.
        #[serde(default)]
        max_lateral_accel: Option<f64>,
    },
    /// The lemniscate of Gerono: `x = cx + (w/2) sin ωt`, `y = cy + (h/2) sin 2ωt`.
    FigureEight {
        /// Centre (m), the crossing point.
        center: [f64; 2],
        /// Width w along x (m).
        width: f64,
        /// Height h along y (m).
        height: f64,
        /// Time of one eight, 2π/ω (s).
        period: f64,
    },
    /// A trajectory file: CSV with a header `t,x,y[,heading][,JOINT…]`, interpolated by
    /// natural cubic splines; held at its first and last row outside its time span.
    Trajectory {
        /// The file, relative to the scenario file.
        file: String,
    },
}

/// A problem of a reference: in the scenario (`key`, a key path under `reference`) or in a
/// trajectory file (`file`, `line`).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Problem {
    /// Key path in the scenario (`reference.points.2`), when the problem is there.
    pub key: String,
    /// The trajectory file and its line, when the problem is in it.
    pub file: Option<(String, Option<usize>)>,
    /// What is wrong.
    pub message: String,
}

impl Problem {
    /// A problem at scenario key `key`.
    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Problem {
        Problem {
            key: key.into(),
            file: None,
            message: message.into(),
        }
    }
}

fn at(key: impl Into<String>, message: impl Into<String>) -> Problem {
    Problem::at(key, message)
}

/// A piece of a path: a straight line or an arc of signed curvature κ, from `p0` with
/// direction `theta0`, `length` long.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece {
    p0: [f64; 2],
    theta0: f64,
    kappa: f64,
    length: f64,
}

impl Piece {
    /// Position, direction and curvature at arc length `s` into the piece.
    fn at(&self, s: f64) -> ([f64; 2], f64) {
        let th = self.theta0 + self.kappa * s;
        let p = if self.kappa == 0.0 {
            [
                self.p0[0] + s * self.theta0.cos(),
                self.p0[1] + s * self.theta0.sin(),
            ]
        } else {
            [
                self.p0[0] + (th.sin() - self.theta0.sin()) / self.kappa,
                self.p0[1] - (th.cos() - self.theta0.cos()) / self.kappa,
            ]
        };
        (p, th)
    }
    fn end(&self) -> ([f64; 2], f64) {
        self.at(self.length)
    }
}

/// A piece of a speed profile: constant acceleration `a` from time `t0`, arc length `s0`,
/// speed `v0`, for `duration`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Motion {
    t0: f64,
    s0: f64,
    v0: f64,
    a: f64,
    duration: f64,
}

/// A path timed by its speed profile.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    pieces: Vec<Piece>,
    /// Arc length where each piece starts.
    starts: Vec<f64>,
    motions: Vec<Motion>,
    length: f64,
    max_speed: f64,
    max_accel: f64,
    max_lateral_accel: f64,
}

/// Tolerance of a speed profile on its limits (relative).
const PROFILE_TOLERANCE: f64 = 1e-9;

impl TimedPath {
    fn new(pieces: Vec<Piece>, max_speed: f64, max_accel: f64, max_lateral: f64) -> TimedPath {
        let mut starts = Vec::with_capacity(pieces.len());
        let mut s = 0.0;
        for p in &pieces {
            starts.push(s);
            s += p.length;
        }
        // Speed limit per piece, then the speeds where pieces meet: from rest, to rest.
        let cap: Vec<f64> = pieces
            .iter()
            .map(|p| {
                if p.kappa == 0.0 {
                    max_speed
                } else {
                    max_speed.min((max_lateral / p.kappa.abs()).sqrt())
                }
            })
            .collect();
        let n = pieces.len();
        let mut v = vec![0.0; n + 1];
        for i in 1..n {
            v[i] = cap[i - 1].min(cap[i]);
        }
        for i in 1..=n {
            v[i] = v[i].min((v[i - 1] * v[i - 1] + 2.0 * max_accel * pieces[i - 1].length).sqrt());
        }
        v[n] = 0.0;
        for i in (0..n).rev() {
            v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * max_accel * pieces[i].length).sqrt());
        }
        let mut motions = Vec::new();
        let (mut t, mut s) = (0.0, 0.0);
        let mut push = |a: f64, v0: f64, v1: f64, d: f64, t: &mut f64, s: &mut f64| {
            if d <= 0.0 {
                return;
            }
            let duration = if a == 0.0 { d / v0 } else { (v1 - v0) / a };
            if duration > 0.0 && duration.is_finite() {
                motions.push(Motion {
                    t0: *t,
                    s0: *s,
                    v0,
                    a,
                    duration,
                });
                *t += duration;
                *s += d;
            }
        };
        let a = max_accel;
        for i in 0..n {
            let (v0, v1, len) = (v[i], v[i + 1], pieces[i].length);
            let peak = cap[i]
                .min(((2.0 * a * len + v0 * v0 + v1 * v1) / 2.0).sqrt())
                .max(v0.max(v1));
            let d1 = ((peak * peak - v0 * v0) / (2.0 * a)).max(0.0);
            let d3 = ((peak * peak - v1 * v1) / (2.0 * a)).max(0.0);
            let d2 = (len - d1 - d3).max(0.0);
            push(a, v0, peak, d1, &mut t, &mut s);
            push(0.0, peak, peak, d2, &mut t, &mut s);
            push(-a, peak, v1, d3, &mut t, &mut s);
        }
        TimedPath {
            pieces,
            starts,
            motions,
            length: s,
            max_speed,
            max_accel,
            max_lateral_accel: max_lateral,
        }
    }

    /// Time from start to end (s).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.motions.last().map_or(0.0, |m| m.t0 + m.duration)
    }

    /// Arc length, speed and acceleration along the path at time `t` (at rest before 0 and
    /// after the end).
    #[must_use]
    pub fn progress(&self, t: f64) -> (f64, f64, f64) {
        if t <= 0.0 || self.motions.is_empty() {
            return (0.0, 0.0, 0.0);
        }
        let i = self.motions.partition_point(|m| m.t0 <= t) - 1;
        let m = self.motions[i];
        let tau = t - m.t0;
        if tau >= m.duration && i + 1 == self.motions.len() {
            return (self.length, 0.0, 0.0);
        }
        (
            m.s0 + m.v0 * tau + 0.5 * m.a * tau * tau,
            m.v0 + m.a * tau,
            m.a,
        )
    }

    /// Position, direction and signed curvature at arc length `s`.
    #[must_use]
    pub fn geometry(&self, s: f64) -> ([f64; 2], f64, f64) {
        let i = self.starts.partition_point(|&a| a <= s).max(1) - 1;
        let p = &self.pieces[i];
        let (pos, th) = p.at((s - self.starts[i]).clamp(0.0, p.length));
        (pos, th, p.kappa)
    }

    /// The limits the profile keeps: speed, acceleration along the path, lateral
    /// acceleration (m/s, m/s², m/s²).
    #[must_use]
    pub fn limits(&self) -> (f64, f64, f64) {
        (self.max_speed, self.max_accel, self.max_lateral_accel)
    }

    /// Whether the state at `t` keeps the limits (within a relative 1e-9).
    #[must_use]
    pub fn within_limits(&self, t: f64) -> bool {
        let (s, v, a) = self.progress(t);
        let (_, _, kappa) = self.geometry(s);
        let tol = 1.0 + PROFILE_TOLERANCE;
        v >= -1e-12
            && v <= self.max_speed * tol
            && a.abs() <= self.max_accel * tol
            && v * v * kappa.abs() <= self.max_lateral_accel * tol
    }
}

/// A cubic spline through `(t_i, y_i)` with zero second derivative at both ends.
#[derive(Debug, Clone, PartialEq)]
struct Spline {
    y: Vec<f64>,
    /// Second derivatives at the knots.
    m: Vec<f64>,
}

impl Spline {
    fn new(t: &[f64], y: &[f64]) -> Spline {
        let n = t.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Thomas algorithm on the interior knots.
            let k = n - 2;
            let (mut c, mut d) = (vec![0.0; k], vec![0.0; k]);
            for i in 0..k {
                let (h0, h1) = (t[i + 1] - t[i], t[i + 2] - t[i + 1]);
                let b = 2.0 * (h0 + h1);
                let r = 6.0 * ((y[i + 2] - y[i + 1]) / h1 - (y[i + 1] - y[i]) / h0);
                let (a, cc) = (if i > 0 { h0 } else { 0.0 }, h1);
                let den = b - if i > 0 { a * c[i - 1] } else { 0.0 };
                c[i] = if i + 1 < k { cc / den } else { 0.0 };
                d[i] = (r - if i > 0 { a * d[i - 1] } else { 0.0 }) / den;
            }
            for i in (0..k).rev() {
                m[i + 1] = d[i] - if i + 1 < k { c[i] * m[i + 2] } else { 0.0 };
            }
        }
        Spline { y: y.to_vec(), m }
    }
    /// Value and its first three derivatives in interval `i` at `t` (knots `ts`).
    fn eval(&self, ts: &[f64], i: usize, t: f64) -> [f64; 4] {
        let h = ts[i + 1] - ts[i];
        let (a, b) = ((ts[i + 1] - t) / h, (t - ts[i]) / h);
        let (m0, m1, y0, y1) = (self.m[i], self.m[i + 1], self.y[i], self.y[i + 1]);
        [
            a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0,
            a * m0 + b * m1,
            (m1 - m0) / h,
        ]
    }
}

/// A trajectory file, read and splined.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    t: Vec<f64>,
    x: Spline,
    y: Spline,
    heading: Option<Spline>,
    /// Posture columns: joint name (as in the file's header) and spline.
    posture: Vec<(String, Spline)>,
    /// The file as named in messages.
    file: String,
}

/// Largest trajectory file rows.
const MAX_ROWS: usize = 1_000_000;

impl Trajectory {
    /// Read a trajectory from CSV text; `file` names it in problems.
    fn parse(file: &str, text: &str) -> Result<Trajectory, Vec<Problem>> {
        let mut bad = Vec::new();
        let problem = |line: Option<usize>, message: String| Problem {
            key: "reference.file".into(),
            file: Some((file.to_string(), line)),
            message,
        };
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header: Vec<String> = match reader.headers() {
            Ok(h) => h.iter().map(str::to_string).collect(),
            Err(e) => return Err(vec![problem(Some(1), format!("unreadable header: {e}"))]),
        };
        let column = |name: &str| header.iter().position(|h| h == name);
        for (i, h) in header.iter().enumerate() {
            if header[..i].contains(h) {
                bad.push(problem(Some(1), format!("column `{h}` appears twice")));
            }
        }
        let (ct, cx, cy) = (column("t"), column("x"), column("y"));
        for (c, name) in [(ct, "t"), (cx, "x"), (cy, "y")] {
            if c.is_none() {
                bad.push(problem(
                    Some(1),
                    format!("no `{name}` column: the header must name t, x, y (and optionally heading and posture joints)"),
                ));
            }
        }
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); header.len()];
        let mut lines: Vec<usize> = Vec::new();
        for record in reader.records() {
            let record = match record {
                Ok(r) => r,
                Err(e) => {
                    let line = e.position().map(|p| p.line() as usize);
                    bad.push(problem(line, format!("unreadable row: {e}")));
                    continue;
                }
            };
            let line = record.position().map_or(0, |p| p.line() as usize);
            if lines.len() >= MAX_ROWS {
                bad.push(problem(Some(line), format!("more than {MAX_ROWS} rows")));
                break;
            }
            lines.push(line);
            for (c, col) in cols.iter_mut().enumerate() {
                let cell = record.get(c).unwrap_or("");
                let v = match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() && v.abs() <= 1e6 => v,
                    _ => {
                        bad.push(problem(
                            Some(line),
                            format!(
                                "column `{}`: `{cell}` is not a finite number (at most 1e6 in magnitude)",
                                header[c]
                            ),
                        ));
                        f64::NAN
                    }
                };
                col.push(v);
            }
        }
        if let Some(ct) = ct {
            let t = &cols[ct];
            if t.len() < 2 {
                bad.push(problem(
                    None,
                    format!("{} rows: a trajectory needs at least 2", t.len()),
                ));
            }
            for k in 1..t.len() {
                // NaN cells are reported already.
                let step = t[k] - t[k - 1];
                if step.is_finite() && step < MIN_RATE {
                    bad.push(problem(
                        Some(lines[k]),
                        format!(
                            "t = {} s does not increase by at least 1 µs (the row before has t = {} s)",
                            t[k],
                            t[k - 1]
                        ),
                    ));
                }
            }
        }
        let (Some(ct), Some(cx), Some(cy), true) = (ct, cx, cy, bad.is_empty()) else {
            // In the file's order.
            bad.sort_by_key(|p| p.file.as_ref().and_then(|f| f.1).unwrap_or(usize::MAX));
            return Err(bad);
        };
        let t = cols[ct].clone();
        let spline = |c: usize| Spline::new(&t, &cols[c]);
        let heading = column("heading").map(|c| {
            // Unwrapped, so the spline does not swing round at ±π.
            let mut h = cols[c].clone();
            for k in 1..h.len() {
                let d = (h[k] - h[k - 1] + PI).rem_euclid(2.0 * PI) - PI;
                h[k] = h[k - 1] + d;
            }
            Spline::new(&t, &h)
        });
        let posture = header
            .iter()
            .enumerate()
            .filter(|(_, h)| !["t", "x", "y", "heading"].contains(&h.as_str()))
            .map(|(c, h)| (h.clone(), spline(c)))
            .collect();
        Ok(Trajectory {
            x: spline(cx),
            y: spline(cy),
            heading,
            posture,
            t,
            file: file.to_string(),
        })
    }

    /// The interval of `t` and the time to evaluate at (clamped to the file's span), or
    /// `None` outside it (held: rates zero).
    fn locate(&self, t: f64) -> (usize, f64, bool) {
        let n = self.t.len();
        if t <= self.t[0] {
            (0, self.t[0], false)
        } else if t >= self.t[n - 1] {
            (n - 2, self.t[n - 1], false)
        } else {
            (self.t.partition_point(|&a| a <= t) - 1, t, true)
        }
    }

    fn value(&self, s: &Spline, t: f64) -> [f64; 4] {
        let (i, tt, inside) = self.locate(t);
        let v = s.eval(&self.t, i, tt);
        if inside { v } else { [v[0], 0.0, 0.0, 0.0] }
    }

    /// Whether the file has a `heading` column.
    #[must_use]
    pub fn has_heading(&self) -> bool {
        self.heading.is_some()
    }

    /// The file, as messages name it.
    #[must_use]
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The posture joints the file gives, as its header names them.
    pub fn posture_joints(&self) -> impl Iterator<Item = &str> {
        self.posture.iter().map(|(n, _)| n.as_str())
    }
}

/// How the built reference makes its heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Heading {
    Constant(f64),
    /// Direction of travel plus an offset.
    Tangent(f64),
    /// The trajectory file's heading column.
    Given,
}

/// A reference ready to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub enum Built {
    /// Waypoints or lines.
    Path(TimedPath),
    /// Figure-eight: centre, half width, half height, ω.
    FigureEight([f64; 2], f64, f64, f64),
    /// A trajectory file.
    Trajectory(Trajectory),
}

/// Largest number of waypoints or segments.
const MAX_PIECES: usize = 100_000;

/// Speed, acceleration and length bounds (m/s, m/s², m) of [`Reference::check`].
const MAX_SPEED: f64 = 1e3;
const MAX_ACCEL: f64 = 1e4;
const MAX_LENGTH: f64 = 1e4;
/// Least speed and acceleration limit (m/s, m/s²), and least time between trajectory rows (s).
const MIN_RATE: f64 = 1e-6;

impl Reference {
    /// Every problem of the reference's own values.
    pub(crate) fn check(&self) -> Vec<Problem> {
        let mut bad = Vec::new();
        let finite = |x: f64, max: f64| x.is_finite() && x.abs() <= max;
        let mut limits = |speed: f64, accel: f64, lateral: Option<f64>| {
            if !(MIN_RATE..=MAX_SPEED).contains(&speed) {
                bad.push(at(
                    "reference.max_speed",
                    format!("reference.max_speed must be in [{MIN_RATE:e}, {MAX_SPEED:e}] m/s"),
                ));
            }
            for (key, a) in [
                ("reference.max_accel", Some(accel)),
                ("reference.max_lateral_accel", lateral),
            ] {
                if let Some(a) = a
                    && !(MIN_RATE..=MAX_ACCEL).contains(&a)
                {
                    bad.push(at(
                        key,
                        format!("{key} must be in [{MIN_RATE:e}, {MAX_ACCEL:e}] m/s²"),
                    ));
                }
            }
        };
        match self {
            Reference::Waypoints {
                points,
                corner_radius,
                max_speed,
                max_accel,
                max_lateral_accel,
            } => {
                limits(*max_speed, *max_accel, *max_lateral_accel);
                if points.len() < 2 || points.len() > MAX_PIECES {
                    bad.push(at(
                        "reference.points",
                        format!(
                            "reference.points: {} given, a path needs between 2 and {MAX_PIECES} waypoints",
                            points.len()
                        ),
                    ));
                }
                for (i, p) in points.iter().enumerate() {
                    if !p.iter().all(|&c| finite(c, MAX_LENGTH)) {
                        bad.push(at(
                            format!("reference.points.{i}"),
                            format!("waypoint {i} must be finite, at most {MAX_LENGTH:e} m from the origin"),
                        ));
                    } else if i > 0 && points[i - 1] == *p {
                        bad.push(at(
                            format!("reference.points.{i}"),
                            format!("waypoint {i} repeats waypoint {}", i - 1),
                        ));
                    }
                }
                if !(corner_radius.is_finite() && (0.0..=MAX_LENGTH).contains(corner_radius)) {
                    bad.push(at(
                        "reference.corner_radius",
                        format!("reference.corner_radius must be in [0, {MAX_LENGTH:e}] m"),
                    ));
                }
                // Each corner whose three waypoints are finite and distinct.
                let usable = |p: &[f64; 2]| p.iter().all(|&c| finite(c, MAX_LENGTH));
                for (i, w) in points.windows(3).enumerate() {
                    if w.iter().all(usable) && w[0] != w[1] && w[1] != w[2] {
                        let turn = turn_angle(w[0], w[1], w[2]);
                        if turn.abs() > MAX_TURN {
                            bad.push(at(
                                format!("reference.points.{}", i + 1),
                                format!(
                                    "the path turns back at waypoint {} ({:.0}°, more than {:.0}°): add a waypoint to turn in two corners",
                                    i + 1,
                                    turn.abs().to_degrees(),
                                    MAX_TURN.to_degrees()
                                ),
                            ));
                        }
                    }
                }
            }
            Reference::Lines {
                start,
                segments,
                max_speed,
                max_accel,
                max_lateral_accel,
            } => {
                limits(*max_speed, *max_accel, *max_lateral_accel);
                if !start.iter().all(|&c| finite(c, MAX_LENGTH)) {
                    bad.push(at(
                        "reference.start",
                        format!("reference.start must be finite, at most {MAX_LENGTH:e}"),
                    ));
                }
                if segments.is_empty() || segments.len() > MAX_PIECES {
                    bad.push(at(
                        "reference.segments",
                        format!("reference.segments must have between 1 and {MAX_PIECES} pieces"),
                    ));
                }
                for (i, s) in segments.iter().enumerate() {
                    let key = format!("reference.segments.{i}");
                    let ok = match (s.forward, s.turn, s.radius) {
                        (Some(l), None, None) => l > 0.0 && l <= MAX_LENGTH,
                        (None, Some(a), Some(r)) => {
                            a != 0.0 && a.abs() <= 100.0 && r > 0.0 && r <= MAX_LENGTH
                        }
                        _ => false,
                    };
                    if !ok {
                        bad.push(at(
                            key,
                            format!(
                                "segment {i} must be `{{forward: L}}` with L in (0, {MAX_LENGTH:e}] m or `{{turn: φ, radius: r}}` with φ ≠ 0 (rad, |φ| ≤ 100) and r in (0, {MAX_LENGTH:e}] m"
                            ),
                        ));
                    }
                }
            }
            Reference::FigureEight {
                center,
                width,
                height,
                period,
            } => {
                if !center.iter().all(|&c| finite(c, MAX_LENGTH)) {
                    bad.push(at(
                        "reference.center",
                        format!("reference.center must be finite, at most {MAX_LENGTH:e} m"),
                    ));
                }
                for (key, v) in [("reference.width", width), ("reference.height", height)] {
                    if !(*v > 0.0 && *v <= MAX_LENGTH) {
                        bad.push(at(
                            key,
                            format!("{key} must be positive and at most {MAX_LENGTH:e} m"),
                        ));
                    }
                }
                if !(*period > 0.0 && *period <= 1e6) {
                    bad.push(at(
                        "reference.period",
                        "reference.period must be positive and at most 1e6 s",
                    ));
                } else {
                    let w = 2.0 * PI / period;
                    let top = w * (0.25 * width * width + height * height).sqrt();
                    if top > MAX_SPEED {
                        bad.push(at(
                            "reference.period",
                            format!("the figure-eight's top speed {top:.3e} m/s is above {MAX_SPEED:e} m/s: lengthen reference.period"),
                        ));
                    }
                }
            }
            Reference::Trajectory { file } => {
                if file.is_empty() {
                    bad.push(at("reference.file", "reference.file is empty"));
                }
            }
        }
        bad
    }

    /// The reference ready to evaluate; a trajectory file is read relative to `base` (the
    /// scenario file's directory) and named `shown` in problems. Call after
    /// [`Reference::check`] passed.
    pub(crate) fn build(
        &self,
        base: &std::path::Path,
        shown_base: &str,
    ) -> Result<Built, Vec<Problem>> {
        Ok(match self {
            Reference::Waypoints {
                points,
                corner_radius,
                max_speed,
                max_accel,
                max_lateral_accel,
            } => Built::Path(TimedPath::new(
                waypoint_pieces(points, *corner_radius),
                *max_speed,
                *max_accel,
                max_lateral_accel.unwrap_or(*max_accel),
            )),
            Reference::Lines {
                start,
                segments,
                max_speed,
                max_accel,
                max_lateral_accel,
            } => {
                let mut pieces = Vec::new();
                let (mut p, mut th) = ([start[0], start[1]], start[2]);
                for s in segments {
                    let piece = match (s.forward, s.turn, s.radius) {
                        (Some(l), _, _) => Piece {
                            p0: p,
                            theta0: th,
                            kappa: 0.0,
                            length: l,
                        },
                        (_, Some(a), Some(r)) => Piece {
                            p0: p,
                            theta0: th,
                            kappa: a.signum() / r,
                            length: r * a.abs(),
                        },
                        _ => continue,
                    };
                    (p, th) = piece.end();
                    pieces.push(piece);
                }
                Built::Path(TimedPath::new(
                    pieces,
                    *max_speed,
                    *max_accel,
                    max_lateral_accel.unwrap_or(*max_accel),
                ))
            }
            Reference::FigureEight {
                center,
                width,
                height,
                period,
            } => Built::FigureEight(*center, 0.5 * width, 0.5 * height, 2.0 * PI / period),
            Reference::Trajectory { file } => {
                let shown = if shown_base.is_empty() {
                    file.clone()
                } else {
                    format!("{shown_base}/{file}")
                };
                let text = std::fs::read_to_string(base.join(file)).map_err(|e| {
                    vec![at(
                        "reference.file",
                        format!("cannot read the trajectory file `{shown}`: {e}"),
                    )]
                })?;
                Built::Trajectory(Trajectory::parse(&shown, &text)?)
            }
        })
    }
}

/// Sharpest corner of a waypoint path (rad): beyond it the path turns back.
const MAX_TURN: f64 = 170.0 * PI / 180.0;

/// Signed turn (rad, left positive) at `b` from `a → b` to `b → c`.
fn turn_angle(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let t0 = (b[1] - a[1]).atan2(b[0] - a[0]);
    let t1 = (c[1] - b[1]).atan2(c[0] - b[0]);
    (t1 - t0 + PI).rem_euclid(2.0 * PI) - PI
}

/// Lines through the waypoints, each corner replaced by an arc of `radius` tangent to both
/// sides (smaller where a side is too short: the arcs take at most half of each side).
fn waypoint_pieces(points: &[[f64; 2]], radius: f64) -> Vec<Piece> {
    let n = points.len();
    let dir = |i: usize| {
        let (a, b) = (points[i], points[i + 1]);
        let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        ([(b[0] - a[0]) / l, (b[1] - a[1]) / l], l)
    };
    // Per waypoint: turn angle and tangent length (0 at the ends).
    let mut corner = vec![(0.0, 0.0); n];
    for (i, c) in corner.iter_mut().enumerate().take(n - 1).skip(1) {
        let phi = turn_angle(points[i - 1], points[i], points[i + 1]);
        let half = (0.5 * phi.abs()).tan();
        if half > 1e-12 {
            let room = 0.5 * dir(i - 1).1.min(dir(i).1);
            *c = (phi, (radius * half).min(room));
        }
    }
    let mut pieces = Vec::new();
    for i in 0..n - 1 {
        let (d, l) = dir(i);
        let th = d[1].atan2(d[0]);
        let (t0, t1) = (corner[i].1, corner[i + 1].1);
        let p0 = [points[i][0] + t0 * d[0], points[i][1] + t0 * d[1]];
        if l - t0 - t1 > 0.0 {
            pieces.push(Piece {
                p0,
                theta0: th,
                kappa: 0.0,
                length: l - t0 - t1,
            });
        }
        let (phi, t) = corner[i + 1];
        if t > 0.0 {
            let r = t / (0.5 * phi.abs()).tan();
            pieces.push(Piece {
                p0: [points[i + 1][0] - t * d[0], points[i + 1][1] - t * d[1]],
                theta0: th,
                kappa: phi.signum() / r,
                length: r * phi.abs(),
            });
        }
    }
    pieces
}

impl Built {
    /// The reference at `t` with the heading made as `heading` says.
    pub(crate) fn state(&self, t: f64, heading: Heading) -> ReferenceState {
        // Position, velocity, acceleration; direction of travel with its two rates.
        let (p, v, a, dir) = match self {
            Built::Path(path) => {
                let (s, sd, sdd) = path.progress(t);
                let (p, th, k) = path.geometry(s);
                let (sn, cs) = th.sin_cos();
                let (tan, nor) = ([cs, sn], [-sn, cs]);
                let v = [tan[0] * sd, tan[1] * sd];
                let a: [f64; 2] = std::array::from_fn(|i| tan[i] * sdd + nor[i] * k * sd * sd);
                (p, v, a, [th, k * sd, k * sdd])
            }
            Built::FigureEight(c, hw, hh, w) => {
                let (s1, c1) = (w * t).sin_cos();
                let (s2, c2) = (2.0 * w * t).sin_cos();
                let p = [c[0] + hw * s1, c[1] + hh * s2];
                let v = [hw * w * c1, 2.0 * hh * w * c2];
                let a = [-hw * w * w * s1, -4.0 * hh * w * w * s2];
                let j = [-hw * w.powi(3) * c1, -8.0 * hh * w.powi(3) * c2];
                (p, v, a, travel_direction(v, a, j))
            }
            Built::Trajectory(tr) => {
                let (x, y) = (tr.value(&tr.x, t), tr.value(&tr.y, t));
                let v = [x[1], y[1]];
                let a = [x[2], y[2]];
                ([x[0], y[0]], v, a, travel_direction(v, a, [x[3], y[3]]))
            }
        };
        let psi = match (heading, self) {
            (Heading::Constant(c), _) => [c, 0.0, 0.0],
            (Heading::Tangent(o), _) => [dir[0] + o, dir[1], dir[2]],
            (Heading::Given, Built::Trajectory(tr)) => tr.heading.as_ref().map_or([0.0; 3], |h| {
                let h = tr.value(h, t);
                [h[0], h[1], h[2]]
            }),
            (Heading::Given, _) => [0.0; 3],
        };
        ReferenceState {
            pose: [p[0], p[1], psi[0]],
            rate: [v[0], v[1], psi[1]],
            accel: [a[0], a[1], psi[2]],
        }
    }

    /// Highest speed of the reference (m/s).
    pub(crate) fn peak_speed(&self) -> f64 {
        match self {
            Built::Path(p) => p
                .motions
                .iter()
                .map(|m| m.v0.max(m.v0 + m.a * m.duration))
                .fold(0.0, f64::max),
            Built::FigureEight(_, hw, hh, w) => w * (hw * hw + 4.0 * hh * hh).sqrt(),
            Built::Trajectory(tr) => (0..tr.t.len() - 1)
                .flat_map(|i| (0..8).map(move |k| (i, k)))
                .map(|(i, k)| {
                    let t = tr.t[i] + (tr.t[i + 1] - tr.t[i]) * k as f64 / 8.0;
                    let (x, y) = (tr.value(&tr.x, t), tr.value(&tr.y, t));
                    x[1].hypot(y[1])
                })
                .fold(0.0, f64::max),
        }
    }

    /// When the reference comes to its end (s): the speed profile's end, a trajectory's last
    /// row; `None` for the figure-eight, which goes on.
    pub(crate) fn end_time(&self) -> Option<f64> {
        match self {
            Built::Path(p) => Some(p.duration()),
            Built::FigureEight(..) => None,
            Built::Trajectory(tr) => tr.t.last().copied(),
        }
    }

    /// Posture reference of the trajectory column `column` at `t`: value and rate.
    pub(crate) fn posture(&self, column: usize, t: f64) -> (f64, f64) {
        match self {
            Built::Trajectory(tr) => {
                let v = tr.value(&tr.posture[column].1, t);
                (v[0], v[1])
            }
            _ => (0.0, 0.0),
        }
    }
}

/// Direction of travel `atan2(v_y, v_x)` and its first two rates from velocity,
/// acceleration and jerk (rates 0 where the speed is below 1e-9 m/s).
fn travel_direction(v: [f64; 2], a: [f64; 2], j: [f64; 2]) -> [f64; 3] {
    let v2 = v[0] * v[0] + v[1] * v[1];
    let th = v[1].atan2(v[0]);
    if v2 < 1e-18 {
        return [th, 0.0, 0.0];
    }
    let c = v[0] * a[1] - v[1] * a[0];
    let cd = v[0] * j[1] - v[1] * j[0];
    let v2d = 2.0 * (v[0] * a[0] + v[1] * a[1]);
    [th, c / v2, (cd * v2 - c * v2d) / (v2 * v2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_natural_spline_interpolates_and_is_c2() {
        let t = [0.0, 0.5, 1.5, 2.0, 3.5];
        let y = [0.0, 1.0, -1.0, 0.5, 2.0];
        let s = Spline::new(&t, &y);
        for i in 0..4 {
            assert!((s.eval(&t, i, t[i])[0] - y[i]).abs() < 1e-12);
            assert!((s.eval(&t, i, t[i + 1])[0] - y[i + 1]).abs() < 1e-12);
        }
        for i in 0..3 {
            let (l, r) = (s.eval(&t, i, t[i + 1]), s.eval(&t, i + 1, t[i + 1]));
            assert!((l[1] - r[1]).abs() < 1e-12 && (l[2] - r[2]).abs() < 1e-12);
        }
        assert!(s.eval(&t, 0, 0.0)[2].abs() < 1e-12);
        assert!(s.eval(&t, 3, 3.5)[2].abs() < 1e-12);
    }

    #[test]
    fn waypoint_corners_are_tangent_arcs() {
        let pts = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let pieces = waypoint_pieces(&pts, 0.5);
        assert_eq!(pieces.len(), 5);
        for w in pieces.windows(2) {
            let (p, th) = w[0].end();
            assert!((p[0] - w[1].p0[0]).abs() < 1e-12 && (p[1] - w[1].p0[1]).abs() < 1e-12);
            assert!((th - w[1].theta0).abs() < 1e-12);
        }
        assert!((pieces[1].kappa - 2.0).abs() < 1e-12);
        // A short side shrinks its corners: the arcs take at most half of it.
        let pieces = waypoint_pieces(&[[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [3.0, 0.2]], 1.0);
        let arc = pieces.iter().find(|p| p.kappa != 0.0).unwrap();
        assert!((1.0 / arc.kappa - 0.1).abs() < 1e-12, "{arc:?}");
    }
}
