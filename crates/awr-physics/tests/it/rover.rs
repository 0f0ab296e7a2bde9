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

/// Along-track feedback on rapier: over the shipped step alone (2 s from x = 0.3 m) the
/// wheels spin against the step's face until the suspension lifts them, and a velocity-only
/// command leaves the rover behind the commanded distance (measured: naive 0.264, spatial
/// 0.363 of 0.4 m). With `k_x` both controllers make the distance up (0.318, 0.384 m).
#[test]
fn rover_on_rapier_along_track_feedback_makes_up_the_step() {
    let robot = super::robot("robots/rocker_bogie.urdf");
    let num = awr_kin::NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.duration = 2.0;
    sc.start_x = 0.3;
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Step { .. }));
    let run = |c, k_x: f64| {
        let mut sc = sc.clone();
        sc.k_x = k_x;
        let mut plant = RapierRover::new(&robot, &PhysicsOptions::default(), &sc).unwrap();
        simulate_rover_on(&robot, &num, &sc, c, &mut plant)
            .unwrap()
            .summary(sc.transient)
    };
    let commanded = sc.speed * sc.duration;
    for c in [RoverController::Naive, RoverController::Spatial] {
        let (without, with) = (run(c, 0.0), run(c, 1.0));
        eprintln!("{c:?}: k_x = 0 {without:?}\nk_x = 1 {with:?}");
        assert!(
            with.progress_m > without.progress_m + 0.015,
            "{c:?}: {} vs {}",
            with.progress_m,
            without.progress_m
        );
        assert!(with.progress_m > 0.75 * commanded, "{c:?}: {with:?}");
    }
}

/// The wheel-speed cap on rapier where the front wheels meet the step's face (1.6 s from
/// the start, the step alone; contact angles followed as they are): without the cap the
/// spatial rates ask the front wheels for 25 rad/s at once and they spin on the face
/// (by its own traction, friction 0.8 carries a wheel up no contact steeper than 39°; the
/// face is 56°); with it the whole command is scaled and the rover slows while they climb.
#[test]
fn rover_on_rapier_wheel_speed_cap_keeps_the_front_wheels_from_spinning_on_the_face() {
    let robot = super::robot("robots/rocker_bogie.urdf");
    let num = awr_kin::NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.duration = 1.6;
    sc.gamma_rate = Some(0.0);
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Step { .. }));
    let run = |c, cap: f64| {
        let mut sc = sc.clone();
        sc.wheel_speed_cap = cap;
        let mut plant = RapierRover::new(&robot, &PhysicsOptions::default(), &sc).unwrap();
        let m = simulate_rover_on(&robot, &num, &sc, c, &mut plant)
            .unwrap()
            .summary(sc.transient);
        eprintln!("{c:?}, cap {cap}: {m:?}");
        m
    };
    let naive = run(RoverController::Naive, 2.0);
    let (free, capped) = (
        run(RoverController::Spatial, 0.0),
        run(RoverController::Spatial, 2.0),
    );
    assert!(
        capped.slip_rms_mps < 0.5 * free.slip_rms_mps,
        "{capped:?} vs {free:?}"
    );
    assert!(
        capped.slip_rms_mps < naive.slip_rms_mps / 3.0,
        "{capped:?} vs {naive:?}"
    );
    assert!(
        capped.progress_m > 0.9 * sc.speed * sc.duration,
        "{capped:?}"
    );
}
