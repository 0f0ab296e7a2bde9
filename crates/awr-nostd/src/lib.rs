//! A `#![no_std]` crate that uses generated robot modules: it builds only if the generated
//! code and awr-core need nothing from `std` (with nalgebra's `libm` feature and awr-core's
//! default `std` feature off). The workspace tests also check, with `cargo tree`, that no
//! `std` feature reaches this crate's dependency tree.
#![no_std]

/// The ROAMeR, generated from `robots/roamer.yaml`.
pub mod roamer {
    include!(concat!(env!("OUT_DIR"), "/roamer_yaml.rs"));
}

/// The rocker-bogie rover (spatial), generated from `robots/rocker_bogie.urdf` with its
/// controllers (the inverse family and the spatial rover step).
pub mod rocker_bogie {
    include!(concat!(env!("OUT_DIR"), "/rocker_bogie_urdf.rs"));
}

/// The tricycle, generated from `robots/tricycle.urdf` (steered family; its steering joint
/// has position limits): the drive-loop example of docs/deploy.md.
pub mod tricycle {
    include!(concat!(env!("OUT_DIR"), "/tricycle_urdf.rs"));
}

use awr_core::{
    AxisLimits, ConstraintSystem, Controller, DriveConfig, DriveError, DriveLayer, DriveReport,
    Family, StepInput,
};

/// One Scheme I step of the ROAMeR through the object-safe runtime traits, as firmware
/// would run it: `P`, `Q` evaluated, the step taken, the rates written into `out`.
///
/// # Errors
/// When a slice has the wrong length.
pub fn roamer_step(
    q: &[f64],
    xdot: &[f64],
    eta_dot: &[f64],
    out: &mut [f64],
) -> Result<awr_core::StepReport, awr_core::ControlError> {
    let robot = roamer::Roamer::default();
    let mut p = [0.0; roamer::NUM_ROWS * roamer::NUM_BODY];
    let mut qm = [0.0; roamer::NUM_ROWS * roamer::NUM_JOINTS];
    robot.eval_into(q, &[], &mut p, &mut qm)?;
    let input = StepInput {
        eta_dot,
        ..StepInput::new(q, &[], xdot)
    };
    robot.step_into(Family::Scheme1, &input, out)
}

/// `P`, `Q` of the rover at `q` and contact angles `gamma`.
#[must_use]
pub fn rover_constraints(
    q: &rocker_bogie::Joints,
    gamma: &rocker_bogie::Gammas,
) -> (rocker_bogie::PMatrix, rocker_bogie::QMatrix) {
    rocker_bogie::RockerBogie::default().constraints(q, gamma)
}

/// One spatial rover step of the rocker-bogie (`awr_core::rover`): the wheel rates for the
/// chassis' `(v_x, v_y, ω_z)` `task` over rough ground (contact angles `gamma`), the
/// steering rates given, the passive suspension free — the pseudo-inverse of a static
/// matrix, no allocation, no `std`.
#[must_use]
pub fn rover_step(
    q: &rocker_bogie::Joints,
    gamma: &rocker_bogie::Gammas,
    task: &[f64; 3],
    steering_rates: &rocker_bogie::Joints,
) -> (rocker_bogie::Joints, awr_core::StepReport) {
    rocker_bogie::RockerBogie::default().rover_step(q, gamma, task, steering_rates)
}

/// The tricycle's 1 kHz drive loop, as firmware holds it (docs/deploy.md): the generated
/// controller, the drive layer with chassis limits, joint acceleration limits and a 0.1 s
/// command timeout, and the scratch its steering check needs. Fixed size, no allocation.
pub struct TricycleDrive {
    robot: tricycle::Tricycle,
    layer: DriveLayer<{ tricycle::NUM_JOINTS }>,
    scratch: [f64; tricycle::NUM_ROWS * (tricycle::NUM_BODY + tricycle::NUM_JOINTS)],
}

impl TricycleDrive {
    /// At rest: 1 m/s forward at 1 m/s² (2 m/s² braking), 1.5 rad/s yaw at 3 rad/s², every
    /// joint at 50 rad/s², stale after 0.1 s.
    ///
    /// # Errors
    /// Never for these limits (the layer checks them).
    pub fn new() -> Result<TricycleDrive, DriveError> {
        let robot = tricycle::Tricycle::default();
        let config = DriveConfig::new(Family::Steered)
            .with_axis(
                0,
                AxisLimits {
                    max_velocity: 1.0,
                    max_acceleration: 1.0,
                    max_deceleration: 2.0,
                    max_jerk: 20.0,
                },
            )
            .with_axis(
                2,
                AxisLimits {
                    max_velocity: 1.5,
                    max_acceleration: 3.0,
                    max_deceleration: 3.0,
                    max_jerk: f64::INFINITY,
                },
            )
            .with_timeout(0.1);
        let mut layer = DriveLayer::new(robot.dims(), config)?;
        layer.set_joint_accelerations(&[50.0; tricycle::NUM_JOINTS])?;
        Ok(TricycleDrive {
            robot,
            layer,
            scratch: [0.0; tricycle::NUM_ROWS * (tricycle::NUM_BODY + tricycle::NUM_JOINTS)],
        })
    }

    /// A chassis command `[vx, vy, wz]` received at time `t` (s).
    ///
    /// # Errors
    /// Never (the length is fixed).
    pub fn on_command(&mut self, t: f64, twist: &[f64; 3]) -> Result<(), DriveError> {
        Ok(self.layer.command(t, twist)?)
    }

    /// One period at time `t` (s): the measured joint angles `q` in, the joint-rate command
    /// out (passive joints at zero).
    ///
    /// # Errors
    /// When `q` or `out` has the wrong length.
    pub fn update(
        &mut self,
        t: f64,
        q: &[f64],
        out: &mut [f64],
    ) -> Result<DriveReport, DriveError> {
        let input = StepInput::new(q, &[], &[]);
        self.layer.step(
            t,
            &self.robot,
            &self.robot,
            &input,
            &[],
            &mut self.scratch,
            out,
        )
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_drive_loop_ramps_up_then_stops_when_the_commands_do() {
        let mut d = super::TricycleDrive::new().unwrap();
        let (q, mut out) = (
            [0.0; super::tricycle::NUM_JOINTS],
            [0.0; super::tricycle::NUM_JOINTS],
        );
        let mut fastest: f64 = 0.0;
        for k in 0..3000 {
            let t = f64::from(k) * 1e-3;
            if k < 1000 {
                d.on_command(t, &[2.0, 0.0, 0.0]).unwrap();
            }
            let r = d.update(t, &q, &mut out).unwrap();
            // The chassis never asked for more than 1 m/s nor faster than the ramps.
            assert!(r.twist[0] <= 1.0 && r.twist[0] <= 1.0 * t + 1e-12);
            fastest = fastest.max(r.twist[0]);
            // Stale from 1.1 s; 0.5 s at 2 m/s² plus the jerk-limited onset (50 ms).
            if k > 1700 {
                assert!(r.stale && r.twist[0] == 0.0, "{k}: {r:?}");
            }
        }
        assert_eq!(fastest, 1.0);
        assert!(out.iter().all(|x| *x == 0.0), "{out:?}");
    }
}
