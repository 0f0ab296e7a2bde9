//! The rover on rapier over the analytic terrain: gravity keeps the passive suspension on
//! the ground, on flat ground it does not creep, and on the bumps the spatial controller
//! slips less than equal wheel speeds.

use awr_physics::PhysicsOptions;
use awr_physics::rover::RapierRover;
use awr_sim::rover::{RoverController, RoverPlant, RoverScenario, simulate_rover_on};

/// 2 s onto the shipped scenario's bumps (left and right different), alone.
fn bumps() -> RoverScenario {
    let mut sc = RoverScenario::shipped();
    sc.duration = 2.0;
    sc.transient = 0.0;
    sc.start_x = 2.5;
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Bumps { .. }));
    assert_eq!(sc.terrain.features.len(), 1);
    sc
}

#[test]
fn rover_on_rapier_bumps_stays_on_the_ground_and_spatial_slips_less() {
    let robot = super::robot("robots/rocker_bogie.urdf");
    let num = awr_kin::NumericModel::new(&robot);
    let sc = bumps();
    let run = |c| {
        let mut plant = RapierRover::new(&robot, &PhysicsOptions::default(), &sc).unwrap();
        assert_eq!(plant.kind(), awr_sim::PlantChoice::Rapier);
        simulate_rover_on(&robot, &num, &sc, c, &mut plant).unwrap()
    };
    let naive = run(RoverController::Naive);
    let spatial = run(RoverController::Spatial);
    let (a, b) = (naive.summary(0.0), spatial.summary(0.0));
    eprintln!("naive {a:?}\nspatial {b:?}");
    for m in [&a, &b] {
        // Resting on every wheel (within the contact's compliance) the whole run.
        assert!(m.gap_max_m < 3e-3, "a wheel left the ground: {m:?}");
        assert!(m.progress_m > 0.25, "stalled: {m:?}");
    }
    // The bumps differ left and right: the chassis rolls, the suspension moves.
    let roll = spatial
        .samples
        .iter()
        .map(|s| s.pose[3].abs())
        .fold(0.0, f64::max);
    assert!(roll > 5e-3, "no roll: {roll}");
    assert!(
        b.slip_rms_mps < 0.85 * a.slip_rms_mps,
        "naive {} vs spatial {}",
        a.slip_rms_mps,
        b.slip_rms_mps
    );
}

/// On flat ground the rover's wheels roll without creeping: the ground's contacts come
/// from the analytic terrain, every step (no contact recycling), and the slip is measured by
/// central differences. Each of the three alone left 4·10⁻³ to 3·10⁻² m/s.
#[test]
fn rover_on_rapier_flat_ground_does_not_creep() {
    let robot = super::robot("robots/rocker_bogie.urdf");
    let num = awr_kin::NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.duration = 1.5;
    sc.terrain.features.clear();
    let mut plant = RapierRover::new(&robot, &PhysicsOptions::default(), &sc).unwrap();
    let run = simulate_rover_on(&robot, &num, &sc, RoverController::Naive, &mut plant).unwrap();
    let m = run.summary(sc.transient);
    eprintln!("{m:?}");
    assert!(m.slip_rms_mps < 1e-3, "creeps: {m:?}");
    // The chassis keeps up with its wheels.
    let commanded = sc.speed * sc.duration;
    assert!(m.progress_m > 0.97 * commanded, "{m:?}");
}
