//! The drive layer on both plants: when the chassis command stream stops, the command
//! timeout brings the robot to rest within the configured deceleration, on the kinematic
//! plant and on the rapier plant alike (a scenario's `drive:` section).

use crate::robot;
use awr_core::Family;
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::{AxisSection, DriveSection, KinematicPlant, Plant, Run, Scenario};

const DEC: f64 = 1.0; // m/s², vx and vy
const TIMEOUT: f64 = 0.1; // s
const UNTIL: f64 = 2.0; // s: the last command
const WZ_MAX: f64 = 2.0; // rad/s
const WZ_DEC: f64 = 2.0; // rad/s²

fn scenario(r: &awr_model::Robot, sys: &dyn awr_core::ConstraintSystem) -> Scenario {
    let mut sc = awr_sim::default_scenario(r, sys, Family::Steered).unwrap();
    sc.duration = 3.5;
    sc.transient = 1.0;
    let axis = AxisSection {
        acceleration: Some(2.0),
        deceleration: Some(DEC),
        ..AxisSection::default()
    };
    sc.drive = Some(DriveSection {
        vx: axis,
        vy: axis,
        wz: AxisSection {
            velocity: Some(WZ_MAX),
            acceleration: Some(WZ_DEC),
            deceleration: Some(WZ_DEC),
            jerk: None,
        },
        timeout: Some(TIMEOUT),
        joint_acceleration: Some(200.0),
        command_until: Some(UNTIL),
    });
    sc
}

/// Body-frame chassis velocity `[vx, vy]` between consecutive samples, averaged over
/// windows of `w` samples: (window end time, velocity).
fn body_velocities(run: &Run, w: usize) -> Vec<(f64, [f64; 2])> {
    run.samples
        .windows(w + 1)
        .step_by(w)
        .map(|s| {
            let (a, b) = (&s[0], &s[w]);
            let dt = b.t - a.t;
            let v = [(b.pose[0] - a.pose[0]) / dt, (b.pose[1] - a.pose[1]) / dt];
            let (sn, c) = (0.5 * (a.pose[2] + b.pose[2])).sin_cos();
            (b.t, [c * v[0] + sn * v[1], -sn * v[0] + c * v[1]])
        })
        .collect()
}

/// Moving before the stop; after it, no axis slows faster than `DEC` (beyond `slack` m/s of
/// the plant's own transients; checked where the chassis moves as commanded, `holonomic`)
/// and the robot is at rest once the slowest axis could be.
fn check_stop(run: &Run, what: &str, slack: f64, holonomic: bool) {
    let v = body_velocities(run, 20);
    let before = v.iter().rfind(|(t, _)| *t <= UNTIL).unwrap().1;
    let speed = before[0].hypot(before[1]);
    assert!(speed > 0.2, "{what}: moving before the stop ({before:?})");
    for pair in v.windows(2) {
        let (t, a, b) = (pair[1].0, pair[0].1, pair[1].1);
        // From the first window wholly after the last command's timeout: before it, the
        // tracking law's own commands (also within the limits) are being followed.
        if !holonomic || pair[0].0 < UNTIL + TIMEOUT {
            continue;
        }
        let dt = pair[1].0 - pair[0].0;
        for i in 0..2 {
            let slowed = a[i].abs() - b[i].abs();
            assert!(
                slowed <= DEC * dt + slack,
                "{what}: axis {i} slowed by {slowed} m/s in {dt} s at t = {t} (limit {DEC} m/s²)"
            );
        }
    }
    // The slowest axis: vx, vy at `DEC` from at most the speed, wz at `WZ_DEC` from at most
    // `WZ_MAX`.
    let rest = UNTIL + TIMEOUT + (speed / DEC).max(WZ_MAX / WZ_DEC) + 0.15;
    for (t, b) in v.iter().filter(|(t, _)| *t >= rest) {
        assert!(
            b[0].hypot(b[1]) < 5e-3,
            "{what}: still moving at t = {t} ({b:?}), rest expected from {rest} s"
        );
    }
    let last = run.samples.last().unwrap();
    assert!(
        last.qdot_cmd.iter().all(|x| x.abs() < 1e-9),
        "{what}: {:?}",
        last.qdot_cmd
    );
}

#[test]
fn a_stale_command_stops_the_robot_within_the_deceleration_on_both_plants() {
    // The swerve base moves as commanded, so its motion shows the deceleration limit; the
    // tricycle's fixed rear wheels turn the commanded twist into the nearest feasible
    // motion, which may change faster than the twist does: it is only checked to stop.
    for (file, holonomic) in [
        ("robots/swerve.urdf", true),
        ("robots/tricycle.urdf", false),
    ] {
        let r = robot(file);
        let numeric = awr_kin::NumericModel::new(&r);
        let controller = awr_control::GenericController::new(&numeric);
        let g = awr_sim::Geometry::new(&r);
        let sc = scenario(&r, &numeric);
        let mut kinematic = KinematicPlant::new(&numeric, &sc);
        let mut rapier = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
        let plants: [(&mut dyn Plant, f64); 2] = [(&mut kinematic, 5e-3), (&mut rapier, 0.02)];
        for (plant, slack) in plants {
            let run = awr_sim::simulate_on(
                plant,
                &numeric,
                &numeric,
                &controller,
                &g,
                &sc,
                Family::Steered,
            )
            .unwrap();
            check_stop(
                &run,
                &format!("{file} on {:?}", run.plant),
                slack,
                holonomic,
            );
        }
    }
}
