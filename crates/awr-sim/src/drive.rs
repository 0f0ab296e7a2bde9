//! The drive layer in `awr simulate`: a scenario's `drive:` section (chassis limits per
//! axis, joint acceleration limit, command timeout, and when the chassis command stream
//! stops) and the glue that runs every control step of a run through
//! [`awr_core::DriveLayer`] instead of calling the controller directly. The path-following
//! law's twist is the chassis command, sent with the step's time until `command_until`;
//! after that no command arrives, so the layer's timeout brings the robot to rest within
//! the deceleration limits (a lost connection, as on a real robot).

use crate::sim::SimError;
use awr_core::{
    AxisLimits, ConstraintSystem, Controller, DriveConfig, DriveLayer, Family, StepInput,
    StepReport,
};
use serde::Deserialize;

/// The most joints a simulated robot may have with a drive layer (its state is fixed-size).
pub const DRIVE_JOINTS: usize = 64;

/// Limits of one chassis axis (a magnitude each; absent: none). The deceleration defaults
/// to the acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSection {
    /// Largest speed (m/s, or rad/s for `wz`).
    pub velocity: Option<f64>,
    /// Largest acceleration while speeding up (per s).
    pub acceleration: Option<f64>,
    /// Largest deceleration while slowing down (per s); the acceleration when absent.
    pub deceleration: Option<f64>,
    /// Largest jerk (per s², ros2_controllers' convention: the velocity change of
    /// consecutive steps differs by at most `2 · jerk · dt²`).
    pub jerk: Option<f64>,
}

impl AxisSection {
    fn limits(&self) -> AxisLimits {
        let inf = f64::INFINITY;
        AxisLimits {
            max_velocity: self.velocity.unwrap_or(inf),
            max_acceleration: self.acceleration.unwrap_or(inf),
            max_deceleration: self.deceleration.or(self.acceleration).unwrap_or(inf),
            max_jerk: self.jerk.unwrap_or(inf),
        }
    }
    fn values(&self) -> [Option<f64>; 4] {
        [
            self.velocity,
            self.acceleration,
            self.deceleration,
            self.jerk,
        ]
    }
}

/// A scenario's `drive:` section: run the controller through the drive layer.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSection {
    /// Forward speed limits (body x).
    #[serde(default)]
    pub vx: AxisSection,
    /// Sideways speed limits (body y).
    #[serde(default)]
    pub vy: AxisSection,
    /// Yaw rate limits.
    #[serde(default)]
    pub wz: AxisSection,
    /// A command older than this (s) is stale: the robot is brought to rest. Absent: none.
    pub timeout: Option<f64>,
    /// Acceleration limit of every actuated joint (rad/s² or m/s²). Absent: none.
    pub joint_acceleration: Option<f64>,
    /// The chassis command stream stops at this time (s): no command is sent after it.
    /// Absent: commands all run long.
    pub command_until: Option<f64>,
}

impl DriveSection {
    /// Problems of the section: (key, message).
    pub fn check(&self) -> Vec<(&'static str, String)> {
        let mut bad = Vec::new();
        let axes: [(&'static str, &AxisSection); 3] = [
            ("drive.vx", &self.vx),
            ("drive.vy", &self.vy),
            ("drive.wz", &self.wz),
        ];
        for (key, a) in axes {
            if a.values()
                .iter()
                .flatten()
                .any(|x| !(x.is_finite() && *x > 0.0))
            {
                bad.push((
                    key,
                    format!("{key}: every limit must be finite and positive"),
                ));
            }
        }
        let positive = |x: Option<f64>| x.is_none_or(|x| x.is_finite() && x > 0.0);
        if !positive(self.timeout) {
            bad.push((
                "drive.timeout",
                "drive.timeout must be finite and positive (s)".into(),
            ));
        }
        if !positive(self.joint_acceleration) {
            bad.push((
                "drive.joint_acceleration",
                "drive.joint_acceleration must be finite and positive".into(),
            ));
        }
        if !self.command_until.is_none_or(|t| t.is_finite() && t >= 0.0) {
            bad.push((
                "drive.command_until",
                "drive.command_until must be finite and not negative (s)".into(),
            ));
        }
        bad
    }
}

impl DriveSection {
    /// The drive layer this section configures for `family` on robot `sys` (planar: axes
    /// vx, vy, wz; the joint acceleration limit on every actuated joint). `command_until`
    /// is the simulator's, not the layer's.
    pub fn layer(
        &self,
        sys: &dyn ConstraintSystem,
        family: Family,
    ) -> Result<DriveLayer<DRIVE_JOINTS>, awr_core::DriveError> {
        let config = DriveConfig::new(family)
            .with_axis(0, self.vx.limits())
            .with_axis(1, self.vy.limits())
            .with_axis(2, self.wz.limits())
            .with_timeout(self.timeout.unwrap_or(f64::INFINITY));
        let mut layer = DriveLayer::new(sys.dims(), config)?;
        if let Some(a) = self.joint_acceleration {
            let st = sys.structure();
            let limits: Vec<f64> = (0..sys.dims().joints)
                .map(|j| if st.is_actuated(j) { a } else { f64::INFINITY })
                .collect();
            layer.set_joint_accelerations(&limits)?;
        }
        Ok(layer)
    }
}

/// A run's drive layer: the layer, its scratch buffer and when the commands stop.
pub(crate) struct SimDrive {
    layer: DriveLayer<DRIVE_JOINTS>,
    scratch: Vec<f64>,
    until: f64,
}

impl SimDrive {
    /// The drive layer of `section` for `family` on robot `sys` (planar: axes vx, vy, wz).
    pub(crate) fn new(
        sys: &dyn ConstraintSystem,
        family: Family,
        section: &DriveSection,
    ) -> Result<SimDrive, SimError> {
        let layer = section
            .layer(sys, family)
            .map_err(|e| SimError::Plant(e.to_string()))?;
        let scratch = vec![0.0; layer.scratch_len(sys)];
        Ok(SimDrive {
            layer,
            scratch,
            until: section.command_until.unwrap_or(f64::INFINITY),
        })
    }

    /// One control step at `t`: `input.xdot` is the chassis command (sent while `t` is
    /// not past `command_until`); the joint-rate command goes to `out`. The report is the
    /// controller's, with the drive layer's joint saturation counted as scaling.
    pub(crate) fn step(
        &mut self,
        t: f64,
        controller: &dyn Controller,
        sys: &dyn ConstraintSystem,
        input: &StepInput<'_>,
        out: &mut [f64],
    ) -> Result<StepReport, SimError> {
        if t <= self.until {
            self.layer.command(t, input.xdot)?;
        }
        let r = self
            .layer
            .step(t, controller, sys, input, &[], &mut self.scratch, out)
            .map_err(|e| match e {
                awr_core::DriveError::Control(c) => SimError::Control(c),
                e => SimError::Plant(e.to_string()),
            })?;
        let mut step = r.step;
        let f = r.velocity_scale * r.acceleration_scale;
        if f < 1.0 {
            step.scaled = true;
            step.scale *= f;
        }
        Ok(step)
    }
}

#[cfg(test)]
mod tests {
    use crate::{PAPER_CIRCLE, Scenario};

    #[test]
    fn drive_section_problems_name_their_keys_and_lines() {
        let text = format!(
            "{PAPER_CIRCLE}drive:\n  vx: {{deceleration: -1.0}}\n  timeout: 0.0\n  joint_acceleration: .nan\n"
        );
        let e = Scenario::parse("s.yaml", &text).unwrap_err().to_string();
        for want in ["drive.vx", "drive.timeout", "drive.joint_acceleration"] {
            assert!(e.contains(want), "{want} in {e}");
        }
        let lines = PAPER_CIRCLE.lines().count();
        assert!(e.contains(&format!("s.yaml:{}", lines + 3)), "{e}");
        let ok = format!("{PAPER_CIRCLE}drive:\n  vx: {{acceleration: 2.0}}\n  timeout: 0.1\n");
        let sc = Scenario::parse("s.yaml", &ok).unwrap();
        let d = sc.drive.unwrap();
        assert_eq!(d.vx.limits().max_deceleration, 2.0);
        assert_eq!(d.timeout, Some(0.1));
        assert!(
            Scenario::parse("s.yaml", &format!("{PAPER_CIRCLE}drive: {{speed: 1}}\n")).is_err()
        );
    }
}
