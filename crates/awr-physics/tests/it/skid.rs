//! The skid-steer on the rapier plant: the Husky with its treads held at constant speeds
//! (PI loops around the drives, as the simulator runs them). A sliding wheel's friction
//! must oppose its slip (Coulomb), which rapier's friction solve gives only when the
//! wheel's contact is about as heavy along its rolling direction as sideways (the wheel
//! drives' armature, [`awr_physics::default_wheel_armature`]); with the 0.01 kg·m²
//! default the friction pointed up to 55° off the slip and the turn at constant tread
//! speeds swung between 0.13 and 0.71 rad/s, its pivot swapping between the rear wheels.

use crate::{column, robot};
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::{Plant, PlantState, SimError};

const HUSKY: &str = "tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf";

/// One 1 ms control step per sample, for `seconds`, with the treads commanded at `left`
/// and `right` rad/s through PI loops (`k_p = 5`, `k_i = 50` 1/s, the scenarios'); `each`
/// is called every 100 ms with the time, the plant and its yaw rate over those 100 ms.
fn turn_at_constant_treads(
    left: f64,
    right: f64,
    seconds: f64,
    each: &mut dyn FnMut(f64, &RapierPlant, f64),
) {
    let r = robot(HUSKY);
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    let n = p.state().q.len();
    let mut cmd = vec![0.0; n];
    for w in &r.wheels {
        let name = &r.joints[w.joint].name;
        cmd[column(&r, name)] = if name.contains("left") { left } else { right };
    }
    let mut pis: Vec<awr_control::Pi> = (0..n)
        .map(|_| awr_control::Pi::new(5.0, 50.0, 100.0))
        .collect();
    let mut law = |_: &PlantState, _: f64| -> Result<Vec<f64>, SimError> { Ok(vec![0.0; n]) };
    let mut psi0 = p.state().pose[2];
    let steps = (seconds * 1000.0).round() as usize;
    for k in 0..steps {
        let v = p.state().v.clone();
        let u: Vec<f64> = (0..n)
            .map(|j| cmd[j] + pis[j].step(cmd[j] - v[j], 1e-3))
            .collect();
        p.advance(k as f64 * 1e-3, 1e-3, &u, &mut law).unwrap();
        if (k + 1) % 100 == 0 {
            let psi = p.state().pose[2];
            each((k + 1) as f64 * 1e-3, &p, (psi - psi0) / 0.1);
            psi0 = psi;
        }
    }
}

#[test]
fn a_sliding_wheels_friction_opposes_its_slip() {
    // The feed-forward of the default circle (1.15 m at 0.5 m/s): 1.3 and 4.7 rad/s.
    let mut worst = 1.0f64;
    let mut samples = 0;
    turn_at_constant_treads(1.3, 4.7, 2.0, &mut |t, p, _| {
        if t < 0.3 {
            return;
        }
        let forces = p.wheel_contact_forces();
        for (i, (f, s)) in forces.iter().zip(p.wheel_slip_vectors()).enumerate() {
            let slip = s[0].hypot(s[1]);
            let friction = f[0].hypot(f[1]);
            if slip < 0.05 {
                continue;
            }
            // Sliding: μ N against the slip.
            assert!(
                (friction / f[2] - 0.8).abs() < 0.02,
                "t {t}: wheel {i} friction {friction} N on {} N",
                f[2]
            );
            let cos = -(f[0] * s[0] + f[1] * s[1]) / (friction * slip);
            worst = worst.min(cos);
            samples += 1;
        }
    });
    eprintln!("husky: friction against slip, worst cos {worst:.3} over {samples} samples");
    assert!(samples > 40, "{samples} sliding samples");
    // Within 18° (measured 15°); with the armature at 0.01 kg·m² the worst was cos 0.57
    // (55°).
    assert!(worst > 0.95, "worst cos {worst}");
}

#[test]
fn a_skid_steer_at_constant_treads_turns_without_its_pivot_swapping() {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut stuck = Vec::new();
    turn_at_constant_treads(1.3, 4.7, 6.0, &mut |t, p, yaw_rate| {
        if t <= 1.5 {
            return;
        }
        lo = lo.min(yaw_rate);
        hi = hi.max(yaw_rate);
        // Every wheel slides (the turn of a skid-steer): none pivots the robot.
        for (i, s) in p.wheel_slip_vectors().iter().enumerate() {
            if s[0].hypot(s[1]) < 0.02 {
                stuck.push((t, i));
            }
        }
    });
    eprintln!("husky at 1.3 / 4.7 rad/s: yaw rate {lo:.3}..{hi:.3} rad/s after 1.5 s");
    // A rigid body on four Coulomb contacts turns at 0.675 rad/s here (a planar model with
    // these loads); with the armature at 0.01 kg·m² the yaw rate swung 0.13..0.71 rad/s
    // and a rear wheel stuck for a second at a time.
    assert!(lo > 0.55 && hi < 0.85, "yaw rate {lo}..{hi}");
    assert!(stuck.is_empty(), "wheels sticking (t, wheel): {stuck:?}");
}

#[test]
fn wheel_drives_get_the_robots_mass_reflected_to_their_axles() {
    let o = PhysicsOptions::default();
    // The Husky: 44.0 kg on r = 0.178 m wheels, m r² = 1.39 kg·m².
    let r = robot(HUSKY);
    let p = RapierPlant::new(&r, &o).unwrap();
    for w in &r.wheels {
        let c = column(&r, &r.joints[w.joint].name);
        let a = p.armatures()[c];
        assert!((a - 1.39).abs() < 0.01, "husky wheel armature {a}");
    }
    // A light robot keeps the default on every drive (the TurtleBot3: 1 kg on r = 0.033 m
    // wheels, m r² = 0.001 kg·m²).
    let r = robot("tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf");
    let p = RapierPlant::new(&r, &o).unwrap();
    assert!(
        p.armatures().iter().all(|&a| a == o.armature),
        "{:?}",
        p.armatures()
    );
    // Wheels on legs or casters keep it too (the ROAMeR's, the PR2's: a caster turned by
    // its wheels' differential could not spin the armature with its drives).
    for file in [
        "robots/roamer.yaml",
        "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
    ] {
        let r = robot(file);
        let p = RapierPlant::new(&r, &o).unwrap();
        assert!(
            p.armatures().iter().all(|&a| a == o.armature),
            "{file}: {:?}",
            p.armatures()
        );
    }
}
