//! A `#![no_std]` crate that uses generated robot modules: it builds only if the generated
//! code and awr-core need nothing from `std` (with nalgebra's `libm` feature and awr-core's
//! default `std` feature off). The workspace tests also check, with `cargo tree`, that no
//! `std` feature reaches this crate's dependency tree.
#![no_std]

/// The ROAMeR, generated from `robots/roamer.yaml`.
pub mod roamer {
    include!(concat!(env!("OUT_DIR"), "/roamer_yaml.rs"));
}

/// The rocker-bogie rover (spatial), generated from `robots/rocker_bogie.urdf` without
/// controller steps.
pub mod rocker_bogie {
    include!(concat!(env!("OUT_DIR"), "/rocker_bogie_urdf.rs"));
}

use awr_core::{ConstraintSystem, Controller, Family, StepInput};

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
