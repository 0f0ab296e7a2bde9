//! `awr simulate` with an awr-sim scenario that weights performance indices (`follow:`):
//! the scenario's own path and posture references, unchanged, as an
//! [`awr_sim::Reference`] whose `z` adds the weighted indices' gradients to Scheme II's
//! null-space vector ([`Follower`]), so Scheme II follows them as well as — or, with
//! `gains.k_v: 0`, instead of — its posture reference.

use crate::index::{Follower, Load};
use awr_sim::Scenario;

/// The scenario's references, following the indices of its `follow:` key.
pub struct ScenarioFollow<'a> {
    /// The scenario.
    pub scenario: &'a Scenario,
    /// Per posture joint (the model's `Structure::posture` order), its trajectory column
    /// ([`Scenario::posture_columns`]).
    pub columns: Vec<Option<usize>>,
    /// The indices and what their gradients need.
    pub follower: Follower<'a>,
}

impl<'a> ScenarioFollow<'a> {
    /// The scenario's references for `follower`'s robot (its model's posture joints).
    pub fn new(scenario: &'a Scenario, follower: Follower<'a>) -> Self {
        let m = follower.model;
        let names: Vec<&str> = m
            .structure()
            .posture
            .iter()
            .map(|&c| m.joint_name(c))
            .collect();
        ScenarioFollow {
            columns: scenario.posture_columns(&names),
            scenario,
            follower,
        }
    }
}

impl awr_sim::Reference for ScenarioFollow<'_> {
    fn pose(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        self.scenario.reference(t)
    }
    fn posture(&self, t: f64, eta: &mut [f64], eta_dot: &mut [f64]) {
        for ((e, d), &c) in eta.iter_mut().zip(eta_dot.iter_mut()).zip(&self.columns) {
            (*e, *d) = self.scenario.posture_reference_of(t, c);
        }
    }
    fn z(&self, q: &[f64], _t: f64, z: &mut [f64]) {
        self.follower.add_to(q, &Load::NONE, z);
    }
}
