//! Planning scenarios (`scenarios/doorway.yaml`): the path (a polyline driven at a speed
//! with smooth starts and stops, a constant heading), the walls as 2-D polygons or a
//! corridor of varying width, the clearance, payload phases, the planner's settings, and
//! the simulation settings of awr-sim's scenarios (step, gains, drives) for the run that
//! executes the plan.

use awr_model::{Diagnostic, LoadErrors};
use serde::Deserialize;

use crate::index::{IndexFollow, Load};

/// The path: straight segments through `waypoints`, driven at `speed`, accelerating from
/// rest and stopping at the end over `ramp` seconds (a half-cosine speed profile).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PathSpec {
    /// Waypoints (x, y; m), at least two.
    pub waypoints: Vec<[f64; 2]>,
    /// Cruise speed (m/s).
    pub speed: f64,
    /// Duration of the speed-up and of the slow-down (s).
    #[serde(default = "default_ramp")]
    pub ramp: f64,
    /// Constant chassis heading (rad).
    #[serde(default)]
    pub heading: f64,
}

fn default_ramp() -> f64 {
    1.0
}

/// A corridor along the path: walls at `width/2` on each side of the polyline, the width
/// given at distances along the path (linear in between, constant beyond the ends).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Corridor {
    /// `[s, width]` pairs (m), `s` increasing.
    pub width: Vec<[f64; 2]>,
    /// Thickness of the corridor's walls (m).
    #[serde(default = "default_thickness")]
    pub thickness: f64,
}

fn default_thickness() -> f64 {
    0.1
}

/// A wall or obstacle.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Name (in messages).
    #[serde(default)]
    pub name: Option<String>,
    /// Polygon vertices (x, y; m), at least three.
    pub polygon: Vec<[f64; 2]>,
}

/// A payload carried over a time span.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    /// Mass (kg).
    pub mass: f64,
    /// Position on the chassis (x, y, chassis frame; m).
    pub offset: [f64; 2],
    /// Height above the chassis frame's origin where the rapier plant carries it (m,
    /// default 0; the stability index reads `com_height` for the tipping shift).
    #[serde(default)]
    pub height: f64,
    /// From (s).
    pub from: f64,
    /// To (s).
    pub to: f64,
}

/// The planner's settings.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlanSettings {
    /// Grid points per posture joint (the grid has `grid^n` postures); the default keeps
    /// it at about 3000 postures.
    #[serde(default)]
    pub grid: Option<usize>,
    /// Range of every posture joint on the grid `[lo, hi]` (rad or m), cut to its limits.
    #[serde(default)]
    pub range: Option<[f64; 2]>,
    /// Fraction of each posture joint's rate limit the plan may use (the rest is left to
    /// the controller).
    #[serde(default = "default_rate_fraction")]
    pub rate_fraction: f64,
    /// Least distance from the singular configurations (the normalised determinant `μ`,
    /// [`crate::aligned`]) a posture must keep while the robot moves, its wheels steered as
    /// Scheme II steers them; none by default.
    #[serde(default)]
    pub singularity: Option<f64>,
}

fn default_rate_fraction() -> f64 {
    0.4
}

impl Default for PlanSettings {
    fn default() -> Self {
        PlanSettings {
            grid: None,
            range: None,
            rate_fraction: default_rate_fraction(),
            singularity: None,
        }
    }
}

/// A planning scenario.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlanScenario {
    /// Name.
    pub name: String,
    /// The path.
    pub path: PathSpec,
    /// Walls and obstacles.
    #[serde(default)]
    pub walls: Vec<Wall>,
    /// A corridor along the path (adds two walls).
    #[serde(default)]
    pub corridor: Option<Corridor>,
    /// Least distance from the footprint to any wall (m).
    pub clearance: f64,
    /// Payload phases.
    #[serde(default)]
    pub payload: Vec<Payload>,
    /// Height of the centre of mass above the ground for the tipping shift `h · a / g` (m).
    #[serde(default)]
    pub com_height: f64,
    /// Time after the end of the path the run continues, standing (s).
    #[serde(default = "default_settle")]
    pub settle: f64,
    /// The planner.
    #[serde(default)]
    pub plan: PlanSettings,
    /// Indices Scheme II follows as well as the plan ([`IndexFollow`]).
    #[serde(default)]
    pub follow: IndexFollow,
    /// Integration and control step of the executing run (s).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Gains of the executing run (awr-sim's scenario keys); default the paper's.
    #[serde(default)]
    pub gains: Option<awr_sim::Gains>,
    /// Drives of the executing run; default the paper's.
    #[serde(default)]
    pub actuator: Option<awr_sim::Actuator>,
    /// The rapier plant's settings.
    #[serde(default)]
    pub physics: Option<awr_sim::Physics>,
}

fn default_settle() -> f64 {
    1.0
}

fn default_dt() -> f64 {
    0.001
}

impl PlanScenario {
    /// Parse and check a planning scenario; `file` names it in messages, with the line of
    /// each problem's key; every problem of the file is reported.
    pub fn parse(file: &str, text: &str) -> Result<PlanScenario, LoadErrors> {
        let s: PlanScenario = awr_model::spans::from_str(text).map_err(|e| {
            LoadErrors::single(Diagnostic::error(
                file,
                e.line,
                "planning scenario",
                &e.message,
            ))
        })?;
        let problems = s.check();
        if problems.is_empty() {
            return Ok(s);
        }
        let keys = awr_model::spans::KeyLines::new(text);
        Err(LoadErrors {
            diagnostics: problems
                .iter()
                .map(|(key, what)| {
                    Diagnostic::error(file, keys.line(key), "planning scenario", what)
                })
                .collect(),
        })
    }

    fn check(&self) -> Vec<(String, String)> {
        let mut bad = Vec::new();
        let mut need = |key: String, ok: bool, what: &str| {
            if !ok {
                bad.push((key, what.to_string()));
            }
        };
        let fin = |p: &[f64; 2]| p.iter().all(|x| x.is_finite() && x.abs() <= 1e4);
        let p = &self.path;
        need(
            "path.waypoints".into(),
            p.waypoints.len() >= 2 && p.waypoints.iter().all(fin),
            "path.waypoints must be at least two finite points within 1e4 m",
        );
        need(
            "path.waypoints".into(),
            self.length() > 1e-6,
            "path.waypoints must not all be the same point",
        );
        need(
            "path.speed".into(),
            p.speed > 0.0 && p.speed <= 10.0,
            "path.speed must be in (0, 10] m/s",
        );
        need(
            "path.ramp".into(),
            p.ramp > 0.0 && p.ramp <= 100.0,
            "path.ramp must be in (0, 100] s",
        );
        need(
            "path.heading".into(),
            p.heading.is_finite() && p.heading.abs() <= 1e4,
            "path.heading must be finite",
        );
        for (i, w) in self.walls.iter().enumerate() {
            need(
                format!("walls.{i}.polygon"),
                w.polygon.len() >= 3 && w.polygon.iter().all(fin),
                "a wall's polygon must be at least three finite points within 1e4 m",
            );
        }
        if let Some(c) = &self.corridor {
            need(
                "corridor.width".into(),
                !c.width.is_empty()
                    && c.width.iter().all(|w| fin(w) && w[1] > 0.0)
                    && c.width.windows(2).all(|w| w[1][0] > w[0][0]),
                "corridor.width must be [s, width] pairs, s increasing, widths positive",
            );
            need(
                "corridor.thickness".into(),
                c.thickness > 0.0 && c.thickness <= 1e3,
                "corridor.thickness must be positive",
            );
        }
        need(
            "clearance".into(),
            self.clearance >= 0.0 && self.clearance <= 10.0,
            "clearance must be in [0, 10] m",
        );
        for (i, l) in self.payload.iter().enumerate() {
            need(
                format!("payload.{i}.mass"),
                l.mass.is_finite() && (0.0..=1e4).contains(&l.mass),
                "a payload's mass must be in [0, 1e4] kg",
            );
            need(
                format!("payload.{i}.offset"),
                fin(&l.offset),
                "a payload's offset must be finite",
            );
            need(
                format!("payload.{i}.height"),
                l.height.is_finite() && l.height.abs() <= 1e4,
                "a payload's height must be finite",
            );
            need(
                format!("payload.{i}.to"),
                l.from.is_finite() && l.to.is_finite() && l.to > l.from,
                "a payload's span must be finite with to > from",
            );
        }
        need(
            "com_height".into(),
            self.com_height.is_finite() && (0.0..=100.0).contains(&self.com_height),
            "com_height must be in [0, 100] m",
        );
        need(
            "settle".into(),
            self.settle.is_finite() && (0.0..=1e3).contains(&self.settle),
            "settle must be in [0, 1e3] s",
        );
        need(
            "plan.singularity".into(),
            self.plan
                .singularity
                .is_none_or(|m| m.is_finite() && (0.0..1.0).contains(&m)),
            "plan.singularity must be in [0, 1)",
        );
        need(
            "plan.grid".into(),
            self.plan.grid.is_none_or(|g| (2..=64).contains(&g)),
            "plan.grid must be in 2..=64",
        );
        need(
            "plan.range".into(),
            self.plan
                .range
                .is_none_or(|r| r.iter().all(|x| x.is_finite()) && r[1] > r[0]),
            "plan.range must be [lo, hi] with lo < hi",
        );
        need(
            "plan.rate_fraction".into(),
            self.plan.rate_fraction > 0.0 && self.plan.rate_fraction <= 1.0,
            "plan.rate_fraction must be in (0, 1]",
        );
        for (key, what) in self.follow.problems() {
            need(key.into(), false, &what);
        }
        need(
            "dt".into(),
            self.dt > 0.0 && self.dt <= 0.1,
            "dt must be in (0, 0.1] s",
        );
        if self.dt > 0.0 && self.duration() / self.dt > 5e6 {
            need(
                "dt".into(),
                false,
                "more than 5 million steps: increase dt or shorten the path",
            );
        }
        bad
    }

    /// Length of the path (m).
    pub fn length(&self) -> f64 {
        self.path
            .waypoints
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum()
    }

    /// Time the reference takes along the path (s): the cruise plus half of each ramp.
    pub fn travel_time(&self) -> f64 {
        self.length() / self.path.speed + self.path.ramp
    }

    /// Duration of the run (s): the travel, then `settle`.
    pub fn duration(&self) -> f64 {
        self.travel_time() + self.settle
    }

    /// Distance along the path, speed and acceleration at `t` (m, m/s, m/s²): the speed
    /// rises as a half cosine over `ramp`, cruises, and falls the same way to stop at the
    /// end. A path too short to reach the cruise speed is driven slower.
    pub fn progress(&self, t: f64) -> (f64, f64, f64) {
        let l = self.length();
        let tr = self.path.ramp;
        // cruise speed so that the path is covered: l = v (T − tr) with T ≥ 2 tr
        let v = self.path.speed.min(l / tr);
        let total = l / v + tr;
        let pi = std::f64::consts::PI;
        // distance covered by the rise over [0, τ]: v/2 (τ − tr/π sin(π τ / tr))
        let rise = |tau: f64| 0.5 * v * (tau - tr / pi * (pi * tau / tr).sin());
        if t <= 0.0 {
            (0.0, 0.0, 0.0)
        } else if t < tr {
            let (s, c) = (pi * t / tr).sin_cos();
            (rise(t), 0.5 * v * (1.0 - c), 0.5 * v * pi / tr * s)
        } else if t <= total - tr {
            (rise(tr) + v * (t - tr), v, 0.0)
        } else if t < total {
            let tau = total - t;
            let (s, c) = (pi * tau / tr).sin_cos();
            (l - rise(tau), 0.5 * v * (1.0 - c), -0.5 * v * pi / tr * s)
        } else {
            (l, 0.0, 0.0)
        }
    }

    /// Position and unit direction on the path at distance `s` along it.
    pub fn at(&self, s: f64) -> ([f64; 2], [f64; 2]) {
        let w = &self.path.waypoints;
        let mut left = s.max(0.0);
        for pair in w.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let len = (b[0] - a[0]).hypot(b[1] - a[1]);
            if len < 1e-12 {
                continue;
            }
            let d = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
            if left <= len {
                return ([a[0] + d[0] * left, a[1] + d[1] * left], d);
            }
            left -= len;
        }
        let n = w.len();
        let (a, b) = (w[n - 2], w[n - 1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]).max(1e-12);
        (b, [(b[0] - a[0]) / len, (b[1] - a[1]) / len])
    }

    /// Reference pose, its world rate, and the world acceleration at `t` (along the
    /// segment: corners are driven through at speed, their turn is not in the acceleration).
    pub fn reference(&self, t: f64) -> ([f64; 3], [f64; 3], [f64; 2]) {
        let (s, v, a) = self.progress(t);
        let (p, d) = self.at(s);
        (
            [p[0], p[1], self.path.heading],
            [v * d[0], v * d[1], 0.0],
            [a * d[0], a * d[1]],
        )
    }

    /// The load at `t`: the payloads whose span holds `t` (their mass added, at their
    /// mass-weighted offset), the reference's acceleration in the chassis frame, and
    /// `com_height`.
    pub fn load(&self, t: f64) -> Load {
        let (pose, _, a) = self.reference(t);
        let (s, c) = pose[2].sin_cos();
        let accel = [c * a[0] + s * a[1], -s * a[0] + c * a[1]];
        let mut mass = 0.0;
        let mut m = [0.0; 2];
        for p in self.payload.iter().filter(|p| p.from <= t && t <= p.to) {
            mass += p.mass;
            m[0] += p.mass * p.offset[0];
            m[1] += p.mass * p.offset[1];
        }
        Load {
            mass,
            offset: if mass > 0.0 {
                m.map(|x| x / mass)
            } else {
                [0.0; 2]
            },
            accel,
            height: self.com_height,
        }
    }

    /// Every wall as a polygon: the `walls`, then the corridor's two sides.
    pub fn wall_polygons(&self) -> Vec<Vec<[f64; 2]>> {
        let mut out: Vec<Vec<[f64; 2]>> = self.walls.iter().map(|w| w.polygon.clone()).collect();
        if let Some(c) = &self.corridor {
            let l = self.length();
            let n = ((l / 0.05).ceil() as usize).clamp(2, 4000);
            let width = |s: f64| {
                let w = &c.width;
                if s <= w[0][0] {
                    return w[0][1];
                }
                for p in w.windows(2) {
                    if s <= p[1][0] {
                        let u = (s - p[0][0]) / (p[1][0] - p[0][0]);
                        return p[0][1] + u * (p[1][1] - p[0][1]);
                    }
                }
                w[w.len() - 1][1]
            };
            for side in [1.0, -1.0] {
                let mut inner = Vec::new();
                let mut outer = Vec::new();
                for i in 0..=n {
                    let s = l * i as f64 / n as f64;
                    let (p, d) = self.at(s);
                    let nrm = [-d[1] * side, d[0] * side];
                    let h = 0.5 * width(s);
                    inner.push([p[0] + nrm[0] * h, p[1] + nrm[1] * h]);
                    let o = h + c.thickness;
                    outer.push([p[0] + nrm[0] * o, p[1] + nrm[1] * o]);
                }
                outer.reverse();
                inner.extend(outer);
                out.push(inner);
            }
        }
        out
    }

    /// The awr-sim scenario that executes the plan: the paper's settings with this file's
    /// step, gains, drives and physics, the run's duration, the start pose on the path's
    /// first point, metrics over the whole run (transient 0); checked as awr-sim checks a
    /// scenario file (`file` names it).
    pub fn sim_scenario(&self, file: &str) -> Result<awr_sim::Scenario, LoadErrors> {
        let mut s = awr_sim::Scenario::paper();
        s.name = self.name.clone();
        s.dt = self.dt;
        s.duration = (self.duration() / self.dt).round() * self.dt;
        s.transient = 0.0;
        let (pose, _, _) = self.reference(0.0);
        s.start.pose = pose;
        s.posture.amplitude = 0.0;
        s.posture.frequency = 0.0;
        if let Some(g) = &self.gains {
            s.gains = g.clone();
        }
        if let Some(a) = &self.actuator {
            s.actuator = a.clone();
        }
        if let Some(p) = &self.physics {
            s.physics = p.clone();
        }
        s.checked(file, "planning scenario")
    }
}
