//! A spatial robot's joints by role on rough ground: drive wheels, steering joints (turning
//! about the chassis z at the reference configuration) and passive suspension (rockers,
//! bogies), with the differential two rockers imply. awr-kin hands it to the generator (the
//! generated spatial rover step), awr-sim to its rover loop and kinematic rover plant.

use crate::Robot;

/// A rover's columns (assembled order) by role.
#[derive(Debug, Clone, PartialEq)]
pub struct RoverColumns {
    /// The wheels' columns (in wheel order).
    pub wheels: Vec<usize>,
    /// Steering joints: turning about the chassis z at the reference configuration.
    pub steering: Vec<usize>,
    /// Every other joint: passive suspension (rockers, bogies) that the terrain moves,
    /// whatever transmissions the description declares for a simulator.
    pub passive: Vec<usize>,
    /// The differential: two passive joints on the chassis with parallel axes (the two
    /// rockers) and the sign `s` of their axes' dot product: `q_l + s q_r = 0` holds the
    /// chassis pitch at the rockers' mean. A URDF tree cannot close the differential's loop
    /// (its brace is a joint on no branch, or missing), so it is implied from the rockers;
    /// without it the chassis could pitch freely about the rocker axis.
    pub differential: Option<(usize, usize, f64)>,
}

/// Split a spatial robot's columns into wheels, steering and passive suspension.
#[must_use]
pub fn rover_columns(robot: &Robot) -> RoverColumns {
    let assembled = robot.assembled_joints();
    let n = assembled.len();
    let wheels: Vec<usize> = robot
        .wheels
        .iter()
        .filter_map(|w| assembled.iter().position(|&j| j == w.joint))
        .collect();
    let (motion, _) = robot.frames(&|_| 0.0);
    let vertical = |c: usize| {
        let j = assembled[c];
        let a = motion[j].rotate(robot.joints[j].axis);
        a[2].abs() > 0.99
    };
    let steering = (0..n)
        .filter(|&c| !wheels.contains(&c) && vertical(c))
        .collect();
    let passive: Vec<usize> = (0..n)
        .filter(|&c| !wheels.contains(&c) && !vertical(c))
        .collect();
    let on_chassis: Vec<usize> = passive
        .iter()
        .copied()
        .filter(|&c| robot.joints[assembled[c]].parent == robot.chassis)
        .collect();
    let differential = match on_chassis[..] {
        [l, r] => {
            let axis = |c: usize| motion[assembled[c]].rotate(robot.joints[assembled[c]].axis);
            let (a, b) = (axis(l), axis(r));
            let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            (dot.abs() > 0.99).then_some((l, r, dot.signum()))
        }
        _ => None,
    };
    RoverColumns {
        wheels,
        steering,
        passive,
        differential,
    }
}
