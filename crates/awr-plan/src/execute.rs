//! Executing a plan: the planned trajectory as the reference Scheme II follows
//! ([`awr_sim::Reference`]: the path, the planned posture of every posture joint, and the
//! gradients of the indices the scenario's `follow` weights), and the figures of an
//! executed run measured from its samples — clearance of the whole footprint from the
//! walls, stability margin with the payload of each instant, path RMS.

use crate::footprint::{bounding_radius, clearance, footprint, placed, point_to_wall};
use crate::index::{Follower, Kinematics, stability};
use crate::planner::Plan;
use crate::scenario::PlanScenario;
use awr_sim::{Geometry, Run};

/// The plan as a reference for awr-sim's [`awr_sim::simulate_with`].
pub struct Execution<'a> {
    /// The scenario (path, loads).
    pub scenario: &'a PlanScenario,
    /// The plan.
    pub plan: &'a Plan,
    /// Indices Scheme II follows as well, and what their gradients need.
    pub follower: Follower<'a>,
}

impl awr_sim::Reference for Execution<'_> {
    fn pose(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let (p, v, _) = self.scenario.reference(t);
        (p, v)
    }
    fn posture(&self, t: f64, eta: &mut [f64], eta_dot: &mut [f64]) {
        let (e, d) = self.plan.posture(t);
        for (o, x) in eta.iter_mut().zip(e) {
            *o = x;
        }
        for (o, x) in eta_dot.iter_mut().zip(d) {
            *o = x;
        }
    }
    fn z(&self, q: &[f64], t: f64, z: &mut [f64]) {
        if self.follower.follow.any() {
            self.follower.add_to(q, &self.scenario.load(t), z);
        }
    }
}

/// What an executed run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFigures {
    /// Least clearance of the footprint from the walls over the run (m).
    pub min_clearance_m: f64,
    /// Least stability margin over the run (m), as [`crate::index::stability`] defines it,
    /// with the payload and tipping shift of each instant.
    pub min_stability_margin_m: f64,
    /// Path error RMS over the whole run (m).
    pub path_rms_m: f64,
    /// `(t, clearance, margin)` every `every`-th sample.
    pub series: Vec<(f64, f64, f64)>,
    /// Least distance from the singular configurations while the reference moves
    /// ([`run_singularity`]), where measured.
    pub min_singularity: Option<f64>,
    /// The rapier plant's own least support margin (its centre of pressure from the
    /// ground's normal forces, against the hull of its contact points), where measured.
    pub measured_support_margin_m: Option<f64>,
    /// The same while a payload phase holds, where measured.
    pub measured_support_margin_loaded_m: Option<f64>,
}

/// The least singularity index ([`crate::singular`]) over the samples of `run` while the
/// reference moves (before the path's end), at the executed joint values.
pub fn run_singularity(
    model: &dyn awr_core::ConstraintSystem,
    sc: &PlanScenario,
    run: &Run,
) -> f64 {
    let t_end = sc.travel_time();
    run.samples
        .iter()
        .filter(|s| s.t < t_end)
        .filter_map(|s| crate::singular::singularity_value(model, &s.q).ok())
        .fold(f64::INFINITY, f64::min)
}

/// The figures of `run` (every sample for the least values; the series every 10th).
pub fn run_figures(
    kin: &Kinematics,
    geometry: &Geometry,
    sc: &PlanScenario,
    walls: &[Vec<[f64; 2]>],
    run: &Run,
) -> RunFigures {
    let mut min_c = f64::INFINITY;
    let mut min_m = f64::INFINITY;
    let mut sq = 0.0;
    let mut series = Vec::new();
    for (i, s) in run.samples.iter().enumerate() {
        let shapes = footprint(kin.robot(), geometry, &s.q);
        let r = bounding_radius(&shapes);
        let near: Vec<Vec<[f64; 2]>> = walls
            .iter()
            .filter(|w| point_to_wall([s.pose[0], s.pose[1]], w) <= r + sc.clearance + 0.1)
            .cloned()
            .collect();
        let c = if near.is_empty() {
            f64::INFINITY
        } else {
            clearance(&placed(&shapes, s.pose), &near)
        };
        let m = stability(kin, &kin.state(&s.q), &sc.load(s.t)).value;
        min_c = min_c.min(c);
        min_m = min_m.min(m);
        sq += s.path_error * s.path_error;
        if i % 10 == 0 {
            series.push((s.t, c, m));
        }
    }
    RunFigures {
        min_clearance_m: min_c,
        min_stability_margin_m: min_m,
        path_rms_m: (sq / run.samples.len().max(1) as f64).sqrt(),
        series,
        min_singularity: None,
        measured_support_margin_m: None,
        measured_support_margin_loaded_m: None,
    }
}
