//! The posture planner: dynamic programming over a grid of postures per time sample.
//!
//! Every posture joint gets `grid` values over its range; a time sample is as long as the
//! slowest joint needs to move one grid cell at its allowed rate (`rate_fraction` of its
//! limit), so the transitions from one sample to the next — at most one cell per joint —
//! hold every rate limit. A posture is feasible at a sample when the whole footprint keeps
//! the clearance from every wall at five poses spread over the sample's span; its value is
//! the least stability margin over those poses (payload and tipping shift of that instant).
//! The dynamic programme maximises the least margin over the run (ties: the larger sum),
//! and the chosen postures become the control points of a uniform quadratic B-spline (its
//! rate bounded by the control points' differences, so the limits still hold): the smooth
//! trajectory Scheme II tracks. The best single fixed posture that fits is searched on the
//! same grid and refined by a pattern search, for comparison.

use crate::footprint::{
    Shape, bounding_radius, circles, clearance_within, footprint, keeps_clear, point_to_wall,
    to_chassis,
};
use crate::index::{Kinematics, Load, loaded_point, margin_of, support_edges};
use crate::scenario::PlanScenario;
use awr_sim::Geometry;

/// Sub-poses per sample at which a posture is checked, as fractions of the sample.
const SPAN: [f64; 5] = [-0.5, -0.25, 0.0, 0.25, 0.5];

/// Postures with a footprint and a stability margin, over time.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Posture joint names.
    pub joints: Vec<String>,
    /// Time of each control point (s): the sample times.
    pub times: Vec<f64>,
    /// Control points of the quadratic B-spline (one posture per sample).
    pub points: Vec<Vec<f64>>,
    /// The sample (s).
    pub sample: f64,
    /// Grid values per joint.
    pub grid: usize,
    /// Least stability margin at the samples' sub-poses, as planned (m).
    pub planned_margin: f64,
    /// Postures the programme searched per sample.
    pub states: usize,
}

/// The best single fixed posture that keeps the clearance over the whole run.
#[derive(Debug, Clone)]
pub struct Fixed {
    /// The posture.
    pub eta: Vec<f64>,
    /// Its least stability margin over the run's sub-poses (m).
    pub margin: f64,
}

/// Why no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// No posture on the grid keeps the clearance at some time.
    #[error(
        "no posture on the grid keeps the footprint {clearance} m clear of the walls (and plan.singularity, where given) at t = {t:.2} s (the reference at ({x:.3}, {y:.3}) m): widen the passage, lower the clearance or the bound, or refine plan.grid"
    )]
    Blocked {
        /// Time (s).
        t: f64,
        /// Reference x (m).
        x: f64,
        /// Reference y (m).
        y: f64,
        /// The clearance asked (m).
        clearance: f64,
    },
    /// The grid's postures cannot follow each other: some sample has feasible postures
    /// but none reachable from the previous sample's.
    #[error(
        "at t = {0:.2} s no feasible posture is reachable from the previous sample's within the rate limits"
    )]
    Unreachable(f64),
}

/// A posture's evaluation context: the run's sub-sample poses and loads, with the walls
/// near each.
pub struct Context<'a> {
    kin: &'a Kinematics<'a>,
    geometry: &'a Geometry<'a>,
    sc: &'a PlanScenario,
    walls: Vec<Vec<[f64; 2]>>,
    /// Lower and upper bound of every posture joint on the grid.
    pub bounds: Vec<[f64; 2]>,
    /// Allowed rate per posture joint.
    pub rates: Vec<f64>,
    /// The model for the singularity bound (`plan.singularity`; [`Context::with_model`]).
    model: Option<&'a dyn awr_core::ConstraintSystem>,
    /// The chassis twists (unit speed, chassis frame) the run drives at, for the
    /// singularity bound.
    directions: Vec<[f64; 3]>,
}

/// One posture's footprint and what the margin needs.
struct Candidate {
    shapes: Vec<Shape>,
    /// The shapes' bounding circles ([`circles`]).
    circles: Vec<([f64; 2], f64)>,
    radius: f64,
    state: crate::index::PostureState,
    edges: Vec<crate::index::Edge>,
    reach: f64,
    /// Per direction of [`Context::directions`], the singularity index with the wheels
    /// aligned ([`crate::aligned`]); empty without the bound.
    mu: Vec<f64>,
}

/// One instant of the run: the reference pose, the load, and the walls near, each with
/// its distance from the reference point and its polygon in the chassis frame (so a
/// posture's footprint is measured as it is, never placed).
struct Instant {
    load: Load,
    /// While the reference moves, its direction ([`Context::directions`]).
    dir: Option<usize>,
    near: Vec<(f64, Vec<[f64; 2]>)>,
}

impl<'a> Context<'a> {
    /// The context of a scenario.
    pub fn new(kin: &'a Kinematics<'a>, geometry: &'a Geometry<'a>, sc: &'a PlanScenario) -> Self {
        let r = kin.robot();
        let bounds = kin
            .posture
            .iter()
            .map(|&c| {
                let l = &r.joints[kin.assembled[c]].limits;
                let (mut lo, mut hi) = (l.lower, l.upper);
                if !lo.is_finite() {
                    lo = -std::f64::consts::PI;
                }
                if !hi.is_finite() {
                    hi = std::f64::consts::PI;
                }
                // Kept off the limits themselves, where the controller's limit keeping
                // would take over from the plan: 2 % of the range in from each.
                let inset = 0.02 * (hi - lo);
                lo += inset;
                hi -= inset;
                if let Some([a, b]) = sc.plan.range {
                    lo = lo.max(a);
                    hi = hi.min(b);
                }
                [lo, hi.max(lo)]
            })
            .collect();
        let rates = kin
            .posture
            .iter()
            .map(|&c| {
                let v = r.joints[kin.assembled[c]].limits.velocity;
                sc.plan.rate_fraction * if v.is_finite() && v > 0.0 { v } else { 1.0 }
            })
            .collect();
        Context {
            kin,
            geometry,
            sc,
            walls: sc.wall_polygons(),
            bounds,
            rates,
            model: None,
            directions: Vec::new(),
        }
    }

    /// The context with `model` for the singularity bound (`plan.singularity`): while the
    /// reference moves, a posture is feasible only where the singularity index with the
    /// wheels aligned ([`crate::aligned`]) keeps the bound. Without a model (or a bound)
    /// the bound is not applied.
    pub fn with_model(mut self, model: &'a dyn awr_core::ConstraintSystem) -> Self {
        if self.sc.plan.singularity.is_some() {
            self.model = Some(model);
            let n = 200;
            let t_end = self.sc.travel_time();
            for k in 0..=n {
                let x = self.chassis_direction(t_end * k as f64 / n as f64);
                if !self
                    .directions
                    .iter()
                    .any(|d| (d[0] - x[0]).hypot(d[1] - x[1]) < 1e-6)
                {
                    self.directions.push(x);
                }
            }
        }
        self
    }

    /// The direction of the path at `t` as a unit chassis twist (chassis frame).
    fn chassis_direction(&self, t: f64) -> [f64; 3] {
        let (s, _, _) = self.sc.progress(t);
        let (_, d) = self.sc.at(s);
        let (sn, c) = self.sc.path.heading.sin_cos();
        [c * d[0] + sn * d[1], -sn * d[0] + c * d[1], 0.0]
    }

    /// The least distance from the singular configurations over the run's directions of
    /// travel of posture `eta`, its wheels aligned ([`crate::aligned`]); `None` without
    /// the bound.
    pub fn aligned_singularity(&self, eta: &[f64]) -> Option<f64> {
        self.model
            .and_then(|_| self.candidate(eta).mu.iter().copied().reduce(f64::min))
    }

    fn candidate(&self, eta: &[f64]) -> Candidate {
        let q = self.kin.q_of(eta);
        let shapes = footprint(self.kin.robot(), self.geometry, &q);
        let state = self.kin.state(&q);
        let (edges, reach) = support_edges(self.kin, &state);
        let mu = match self.model {
            Some(m) => self
                .directions
                .iter()
                .map(|&x| crate::aligned::aligned_singularity(m, &mut q.clone(), x).unwrap_or(0.0))
                .collect(),
            None => Vec::new(),
        };
        Candidate {
            mu,
            radius: bounding_radius(&shapes),
            circles: circles(&shapes),
            state,
            shapes,
            edges,
            reach,
        }
    }

    /// The instant `t` of the run, with the walls within `radius` and the clearance.
    fn instant(&self, t: f64, radius: f64) -> Instant {
        let (pose, _, _) = self.sc.reference(t);
        let dir = if self.directions.is_empty() || t >= self.sc.travel_time() {
            None
        } else {
            let x = self.chassis_direction(t);
            self.directions
                .iter()
                .enumerate()
                .min_by(|a, b| {
                    let d = |v: &[f64; 3]| (v[0] - x[0]).hypot(v[1] - x[1]);
                    d(a.1).total_cmp(&d(b.1))
                })
                .map(|(i, _)| i)
        };
        Instant {
            load: self.sc.load(t),
            dir,
            near: self
                .walls
                .iter()
                .map(|w| (point_to_wall([pose[0], pose[1]], w), w))
                .filter(|(d, _)| *d <= radius + self.sc.clearance)
                .map(|(d, w)| (d, to_chassis(w, pose)))
                .collect(),
        }
    }

    /// Clearance (m) and stability margin (m) of posture `eta` at time `t`.
    pub fn evaluate(&self, eta: &[f64], t: f64) -> (f64, f64) {
        let c = self.candidate(eta);
        self.judge(&c, &self.instant(t, c.radius))
    }

    /// The walls of `at` near enough to `c` to matter.
    fn near<'i>(&self, c: &Candidate, at: &'i Instant) -> impl Iterator<Item = &'i Vec<[f64; 2]>> {
        let reach = c.radius + self.sc.clearance;
        at.near
            .iter()
            .filter(move |(d, _)| *d <= reach)
            .map(|(_, w)| w)
    }

    fn judge(&self, c: &Candidate, at: &Instant) -> (f64, f64) {
        let d = clearance_within(&c.shapes, &c.circles, self.near(c, at));
        (d, self.margin(c, at))
    }

    /// Stability margin of `c` under the load of `at`.
    fn margin(&self, c: &Candidate, at: &Instant) -> f64 {
        margin_of(&c.edges, c.reach, loaded_point(&c.state, &at.load))
    }

    /// Whether `c` keeps the clearance at `at` ([`keeps_clear`]: no least distance needed)
    /// and, while the reference moves, the singularity bound.
    fn fits(&self, c: &Candidate, at: &Instant) -> bool {
        let bound = self.sc.plan.singularity.unwrap_or(0.0);
        at.dir
            .is_none_or(|d| c.mu.get(d).is_none_or(|&m| m >= bound))
            && keeps_clear(&c.shapes, &c.circles, self.near(c, at), self.sc.clearance)
    }

    /// The walls.
    pub fn walls(&self) -> &[Vec<[f64; 2]>] {
        &self.walls
    }
    /// The robot's posture kinematics.
    pub fn kinematics(&self) -> &'a Kinematics<'a> {
        self.kin
    }
}

/// Mixed-radix index → grid indices.
fn decode(mut s: usize, g: usize, np: usize) -> Vec<usize> {
    (0..np)
        .map(|_| {
            let i = s % g;
            s /= g;
            i
        })
        .collect()
}

fn value_of(ctx: &Context, idx: &[usize], g: usize) -> Vec<f64> {
    idx.iter()
        .zip(&ctx.bounds)
        .map(|(&i, b)| b[0] + (b[1] - b[0]) * i as f64 / (g - 1) as f64)
        .collect()
}

/// Plan the scenario: the posture trajectory and the best fixed posture.
pub fn plan(ctx: &Context) -> Result<(Plan, Fixed), PlanError> {
    let np = ctx.kin.posture.len();
    let g = ctx.sc.plan.grid.unwrap_or_else(|| {
        let g = (3000f64.powf(1.0 / np as f64)).floor() as usize;
        g.clamp(3, 33)
    });
    let n_states = g.pow(np as u32);
    let sample = ctx
        .bounds
        .iter()
        .zip(&ctx.rates)
        .map(|(b, r)| (b[1] - b[0]) / (g - 1) as f64 / r)
        .fold(1e-3, f64::max);
    let duration = ctx.sc.duration();
    let k_n = (duration / sample).ceil() as usize + 1;
    let times: Vec<f64> = (0..k_n).map(|k| k as f64 * sample).collect();
    let candidates: Vec<Candidate> = (0..n_states)
        .map(|s| ctx.candidate(&value_of(ctx, &decode(s, g, np), g)))
        .collect();
    let r_max = candidates.iter().map(|c| c.radius).fold(0.0, f64::max);
    // The sub-poses of every sample, once (the walls kept within twice the largest
    // footprint's radius, enough for the refined fixed posture's too).
    let instants: Vec<Vec<Instant>> = times
        .iter()
        .map(|&t| {
            SPAN.iter()
                .map(|f| ctx.instant((t + f * sample).clamp(0.0, duration), 2.0 * r_max))
                .collect()
        })
        .collect();
    // Per sample: the least margin of every state that keeps the clearance.
    let mut node: Vec<Vec<Option<f64>>> = Vec::with_capacity(k_n);
    for (&t, subs) in times.iter().zip(&instants) {
        let row: Vec<Option<f64>> = candidates
            .iter()
            .map(|c| {
                let mut m = f64::INFINITY;
                for at in subs {
                    if !ctx.fits(c, at) {
                        return None;
                    }
                    m = m.min(ctx.margin(c, at));
                }
                Some(m)
            })
            .collect();
        if row.iter().all(Option::is_none) {
            let (p, _, _) = ctx.sc.reference(t);
            return Err(PlanError::Blocked {
                t,
                x: p[0],
                y: p[1],
                clearance: ctx.sc.clearance,
            });
        }
        node.push(row);
    }
    // Best fixed posture on the grid.
    let mut fixed: Option<(f64, usize)> = None;
    for s in 0..n_states {
        let m = node
            .iter()
            .map(|row| row[s])
            .try_fold(f64::INFINITY, |a, x| x.map(|x| a.min(x)));
        if let Some(m) = m
            && fixed.is_none_or(|(b, _)| m > b)
        {
            fixed = Some((m, s));
        }
    }
    // The programme: (least margin, sum of margins), lexicographic.
    let neighbours: Vec<Vec<usize>> = (0..n_states)
        .map(|s| {
            let idx = decode(s, g, np);
            let mut out = vec![0usize];
            let mut strides = Vec::with_capacity(np);
            let mut stride = 1usize;
            for _ in 0..np {
                strides.push(stride);
                stride *= g;
            }
            for (j, &i) in idx.iter().enumerate() {
                let mut next = Vec::with_capacity(out.len() * 3);
                for &o in &out {
                    for d in [-1i64, 0, 1] {
                        let ii = i as i64 + d;
                        if ii >= 0 && ii < g as i64 {
                            next.push(o + ii as usize * strides[j]);
                        }
                    }
                }
                out = next;
            }
            out
        })
        .collect();
    let better = |a: (f64, f64), b: (f64, f64)| a.0 > b.0 || (a.0 == b.0 && a.1 > b.1);
    let mut value: Vec<Option<(f64, f64)>> = node[0].iter().map(|m| m.map(|m| (m, m))).collect();
    let mut back: Vec<Vec<usize>> = vec![vec![0; n_states]];
    // With the singularity bound the posture is held once the reference stands (from the
    // B-spline segment holding the path's end on): standing, a posture joint of a centred
    // steered wheel moves its contact across the leg, which the wheel can only follow
    // rolling across its leg — the singular configuration the bound keeps away from.
    let hold_from = if ctx.model.is_some() {
        (ctx.sc.travel_time() / sample + 0.5).floor() as usize
    } else {
        usize::MAX
    };
    for (k, row) in node.iter().enumerate().skip(1) {
        let mut next = vec![None; n_states];
        let mut from = vec![0usize; n_states];
        for s in 0..n_states {
            let Some(m) = row[s] else { continue };
            let mut best: Option<((f64, f64), usize)> = None;
            for &p in &neighbours[s] {
                if k >= hold_from && p != s {
                    continue;
                }
                if let Some(v) = value[p] {
                    let cand = (v.0.min(m), v.1 + m);
                    if best.is_none_or(|(b, _)| better(cand, b)) {
                        best = Some((cand, p));
                    }
                }
            }
            if let Some((v, p)) = best {
                next[s] = Some(v);
                from[s] = p;
            }
        }
        if next.iter().all(Option::is_none) {
            return Err(PlanError::Unreachable(times[k]));
        }
        value = next;
        back.push(from);
    }
    let (mut s, best) = value
        .iter()
        .enumerate()
        .filter_map(|(s, v)| v.map(|v| (s, v)))
        .fold(None, |acc: Option<(usize, (f64, f64))>, (s, v)| match acc {
            Some((_, b)) if !better(v, b) => acc,
            _ => Some((s, v)),
        })
        .ok_or(PlanError::Unreachable(duration))?;
    let mut states = vec![s; k_n];
    for k in (1..k_n).rev() {
        states[k] = s;
        s = back[k][s];
    }
    states[0] = s;
    let points = states
        .iter()
        .map(|&s| value_of(ctx, &decode(s, g, np), g))
        .collect();
    let r = ctx.kin.robot();
    let joints = ctx
        .kin
        .posture
        .iter()
        .map(|&c| r.joints[ctx.kin.assembled[c]].name.clone())
        .collect();
    let fixed =
        fixed.map(|(m, s)| refine_fixed(ctx, value_of(ctx, &decode(s, g, np), g), m, &instants, g));
    Ok((
        Plan {
            joints,
            times,
            points,
            sample,
            grid: g,
            planned_margin: best.0,
            states: n_states,
        },
        fixed.unwrap_or(Fixed {
            eta: Vec::new(),
            margin: f64::NEG_INFINITY,
        }),
    ))
}

/// Least margin of a fixed posture over every sub-pose of the run; `None` where it does
/// not keep the clearance.
fn fixed_margin(ctx: &Context, eta: &[f64], instants: &[Vec<Instant>]) -> Option<f64> {
    let c = ctx.candidate(eta);
    let mut m = f64::INFINITY;
    for at in instants.iter().flatten() {
        if !ctx.fits(&c, at) {
            return None;
        }
        m = m.min(ctx.margin(&c, at));
    }
    Some(m)
}

/// Pattern search from the best grid posture: steps of a quarter cell halved four times,
/// every joint up and down, kept while the least margin rises and the posture fits.
fn refine_fixed(
    ctx: &Context,
    mut eta: Vec<f64>,
    mut margin: f64,
    instants: &[Vec<Instant>],
    g: usize,
) -> Fixed {
    let cells: Vec<f64> = ctx
        .bounds
        .iter()
        .map(|b| (b[1] - b[0]) / (g - 1) as f64)
        .collect();
    for level in 0..4 {
        let scale = 0.5f64.powi(level + 1);
        let mut improved = true;
        while improved {
            improved = false;
            for j in 0..eta.len() {
                for dir in [-1.0, 1.0] {
                    let mut e = eta.clone();
                    e[j] =
                        (e[j] + dir * scale * cells[j]).clamp(ctx.bounds[j][0], ctx.bounds[j][1]);
                    if let Some(m) = fixed_margin(ctx, &e, instants)
                        && m > margin + 1e-9
                    {
                        eta = e;
                        margin = m;
                        improved = true;
                    }
                }
            }
        }
    }
    Fixed { eta, margin }
}

impl Plan {
    /// The planned posture and its rate at `t` (uniform quadratic B-spline of the control
    /// points; the first and last held beyond the ends).
    pub fn posture(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.points.len();
        let np = self.joints.len();
        if n == 0 {
            return (vec![0.0; np], vec![0.0; np]);
        }
        // segment i spans [t_i − Δ/2, t_i + Δ/2], u = 0 at its start
        let x = t / self.sample + 0.5;
        let i = x.floor().clamp(0.0, n as f64 - 1.0) as usize;
        let u = (x - i as f64).clamp(0.0, 1.0);
        let p = |k: i64| &self.points[k.clamp(0, n as i64 - 1) as usize];
        let (a, b, c) = (p(i as i64 - 1), p(i as i64), p(i as i64 + 1));
        let w = [0.5 * (1.0 - u) * (1.0 - u), -u * u + u + 0.5, 0.5 * u * u];
        let dw = [u - 1.0, 1.0 - 2.0 * u, u];
        let eta = (0..np)
            .map(|j| w[0] * a[j] + w[1] * b[j] + w[2] * c[j])
            .collect();
        let rate = (0..np)
            .map(|j| (dw[0] * a[j] + dw[1] * b[j] + dw[2] * c[j]) / self.sample)
            .collect();
        (eta, rate)
    }
}
