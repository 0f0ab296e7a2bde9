//! The performance indices Scheme II follows as well as its posture reference (scenario key
//! `follow:`): weights of the indices whose gradient is added to the null-space vector,
//! `Z = −∇V + Σ w ∇index`, so that only the part the path task leaves free acts.
//!
//! awr-sim holds the weights only; the indices and their analytic gradients are awr-plan's
//! (`awr_plan::index`, `awr_plan::singular`), which reach the simulator as a
//! [`crate::Reference`]'s `z` (`awr simulate` does this when a scenario weights an index).

use serde::Deserialize;

/// Weights of the indices Scheme II follows (0: not followed).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Follow {
    /// Distance from the joint limits, `−Σ ((η_i − m_i)/h_i)²` over the posture joints.
    #[serde(default)]
    pub joint_limits: f64,
    /// Stability margin of the support polygon (m), without payload or acceleration.
    #[serde(default)]
    pub stability: f64,
    /// Distance from the singular configurations `awr analyze` finds: the least normalised
    /// determinant of a group's `Q Qᵀ`, over every joint (Scheme II's projection keeps the
    /// part its null space can move).
    #[serde(default)]
    pub singularity: f64,
}

impl Follow {
    /// Whether any weight is set.
    #[must_use]
    pub fn any(&self) -> bool {
        self.joint_limits != 0.0 || self.stability != 0.0 || self.singularity != 0.0
    }

    /// The weights that are not finite or not within `[−1e6, 1e6]`, by key (`follow.…`).
    #[must_use]
    pub fn problems(&self) -> Vec<(&'static str, String)> {
        [
            ("follow.joint_limits", self.joint_limits),
            ("follow.stability", self.stability),
            ("follow.singularity", self.singularity),
        ]
        .into_iter()
        .filter(|(_, w)| !(w.is_finite() && w.abs() <= 1e6))
        .map(|(k, w)| {
            (
                k,
                format!("{k} must be a finite weight within ±1e6 (got {w})"),
            )
        })
        .collect()
    }
}
