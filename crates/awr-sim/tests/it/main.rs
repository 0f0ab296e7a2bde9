//! The simulator checked against methods that share none of its code: the motion it
//! integrates, seen through awr-model's forward kinematics, makes every wheel roll without
//! sliding; the support triangle matches its closed form; the reference rates are the time
//! derivatives of the reference.

use awr_core::Family;
use awr_kin::NumericModel;
use awr_sim::{ActuatorModel, Geometry, HeadingMode, Scenario, simulate};
use std::path::Path;

mod loops;
mod skid;

fn roamer() -> awr_model::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/roamer.yaml");
    awr_model::load(&path, &Default::default()).unwrap()
}

fn world(pose: [f64; 3], p: [f64; 2]) -> [f64; 2] {
    let (s, c) = pose[2].sin_cos();
    [pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1]]
}

/// Largest lateral velocity and largest `|v| − r|φ̇|` of the wheel centres over a run, from
/// finite differences of their world positions (awr-model's forward kinematics of the
/// integrated pose and joint angles), and the fastest wheel speed seen.
fn rolling_defects(scheme: Family, dt: f64) -> (f64, f64, f64) {
    let robot = roamer();
    let g = Geometry::new(&robot);
    let model = NumericModel::new(&robot);
    let controller = awr_control::GenericController::new(&model);
    let mut sc = Scenario::paper();
    sc.actuator.model = ActuatorModel::Ideal;
    sc.duration = 1.0;
    sc.transient = 0.5;
    sc.dt = dt;
    let r = 0.05;
    let run = simulate(&model, &controller, &g, &sc, scheme).unwrap();
    let wheels: Vec<usize> = ["wheel_1", "wheel_2", "wheel_3"]
        .iter()
        .map(|w| run.joint_names.iter().position(|n| n == w).unwrap())
        .collect();
    let (mut worst_lateral, mut worst_rolling, mut fastest) = (0.0f64, 0.0f64, 0.0f64);
    for pair in run.samples.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let dt = b.t - a.t;
        let (ca, cb) = (g.contacts(&a.q), g.contacts(&b.q));
        let (da, db) = (g.wheel_directions(&a.q), g.wheel_directions(&b.q));
        let psi_mid = 0.5 * (a.pose[2] + b.pose[2]);
        for (i, &w) in wheels.iter().enumerate() {
            let (pa, pb) = (world(a.pose, ca[i]), world(b.pose, cb[i]));
            let vel = [(pb[0] - pa[0]) / dt, (pb[1] - pa[1]) / dt];
            // Rolling direction at mid-step, in the world frame.
            let d = [0.5 * (da[i][0] + db[i][0]), 0.5 * (da[i][1] + db[i][1])];
            let (s, c) = psi_mid.sin_cos();
            let dw = [c * d[0] - s * d[1], s * d[0] + c * d[1]];
            let n = (dw[0] * dw[0] + dw[1] * dw[1]).sqrt();
            let dw = [dw[0] / n, dw[1] / n];
            let along = vel[0] * dw[0] + vel[1] * dw[1];
            let lateral = -vel[0] * dw[1] + vel[1] * dw[0];
            // The wheel's integrated rotation over the step.
            let spin = (b.q[w] - a.q[w]) / dt;
            worst_lateral = worst_lateral.max(lateral.abs());
            worst_rolling = worst_rolling.max((along.abs() - r * spin.abs()).abs());
            fastest = fastest.max(along.abs());
        }
    }
    (worst_lateral, worst_rolling, fastest)
}

/// With ideal drives every wheel centre moves along its rolling direction by r·Δφ and not
/// sideways. Comparing over a finite step carries a quadrature error (for a caster steering
/// at ω with wheel acceleration φ̈, about r φ̈ ω dt²/12 sideways), so the defect must shrink
/// as dt² (measured: ×1/15.5 for dt/4): a sliding wheel would leave a defect that does not.
#[test]
fn wheels_roll_without_sliding_in_the_integrated_motion() {
    for scheme in [Family::Scheme1, Family::Scheme2] {
        let (lat1, roll1, fast) = rolling_defects(scheme, 1e-3);
        let (lat2, roll2, _) = rolling_defects(scheme, 2.5e-4);
        assert!(
            fast > 0.5,
            "{scheme:?}: the wheels hardly moved ({fast} m/s)"
        );
        assert!(
            lat1 < 1e-2 && roll1 < 1e-2,
            "{scheme:?}: dt = 1 ms: {lat1}, {roll1} m/s"
        );
        assert!(
            lat2 < lat1 / 10.0 && lat2 < 5e-5,
            "{scheme:?}: lateral {lat1} → {lat2} m/s"
        );
        assert!(
            roll2 < roll1 / 10.0 && roll2 < 5e-5,
            "{scheme:?}: rolling {roll1} → {roll2} m/s"
        );
    }
}

/// The support triangle through the leg ends: side √3·√(l0² + l1² + 2 l0 l1 cos θ1) with all
/// hips at θ1 (l0 = 0.2, l1 = 0.3).
#[test]
fn support_triangle_matches_its_closed_form() {
    let robot = roamer();
    let g = Geometry::new(&robot);
    let (l0, l1) = (0.2f64, 0.3f64);
    for k in 0..=40 {
        let th = -2.0 + 4.0 * k as f64 / 40.0;
        let mut q = vec![0.7; 9];
        for hip in [0, 3, 6] {
            q[hip] = th;
        }
        let sides = awr_sim::polygon_sides(&g.leg_ends(&q));
        let exact = 3f64.sqrt() * (l0 * l0 + l1 * l1 + 2.0 * l0 * l1 * th.cos()).sqrt();
        assert_eq!(sides.len(), 3);
        for s in sides {
            assert!((s - exact).abs() < 1e-12, "θ1 = {th}: {s} vs {exact}");
        }
    }
}

/// ξ̇_r and η̇_r are the derivatives of ξ_r and η_r (central differences), in both heading modes.
#[test]
fn reference_rates_are_derivatives_of_the_reference() {
    let mut sc = Scenario::paper();
    for mode in [HeadingMode::Constant, HeadingMode::Tangent] {
        sc.heading.mode = mode;
        for k in 0..70 {
            let t = 0.1 * k as f64 + 0.013;
            let h = 1e-6;
            let (a, _) = sc.reference(t - h);
            let (b, _) = sc.reference(t + h);
            let (_, rate) = sc.reference(t);
            for i in 0..3 {
                let mut d = b[i] - a[i];
                if i == 2 {
                    d = (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                        - std::f64::consts::PI;
                }
                assert!(
                    (d / (2.0 * h) - rate[i]).abs() < 1e-6,
                    "{mode:?} t = {t} component {i}"
                );
            }
            let (ea, _) = sc.posture_reference(t - h);
            let (eb, _) = sc.posture_reference(t + h);
            let (_, er) = sc.posture_reference(t);
            assert!(((eb - ea) / (2.0 * h) - er).abs() < 1e-6);
        }
    }
}

/// The shipped scenario is the paper's, and bad scenarios name the file and the problem.
#[test]
fn scenario_files_are_checked() {
    let sc = Scenario::paper();
    assert_eq!(
        (
            sc.path.as_ref().unwrap().center,
            sc.path.as_ref().unwrap().radius,
            sc.duration
        ),
        ([0.5, 0.0], 1.0, 7.0)
    );
    assert!((sc.posture.amplitude - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-15);
    let bad = awr_sim::PAPER_CIRCLE.replace("dt: 0.001", "dt: -1");
    let e = Scenario::parse("my.yaml", &bad).unwrap_err().to_string();
    assert!(e.contains("my.yaml") && e.contains("dt"), "{e}");
    let unknown = awr_sim::PAPER_CIRCLE.replace("radius: 1.0", "radius: 1.0\n  radios: 2");
    let e = Scenario::parse("my.yaml", &unknown)
        .unwrap_err()
        .to_string();
    assert!(e.contains("my.yaml:") && e.contains("radios"), "{e}");
    // The rapier plant's solver keys and the feedback choice.
    let good = format!(
        "{}\nfeedback: odometry\nphysics: {{ drive: explicit, solver_iterations: 4, pgs_iterations: 1, friction_in_bias_pass: false }}\n",
        awr_sim::PAPER_CIRCLE
    );
    let sc = Scenario::parse("my.yaml", &good).unwrap();
    assert_eq!(sc.feedback, awr_sim::Feedback::Odometry);
    assert_eq!(sc.physics.drive.as_deref(), Some("explicit"));
    assert_eq!(sc.physics.friction_in_bias_pass, Some(false));
    for (bad, key) in [
        ("physics: { drive: magic }", "physics.drive"),
        (
            "physics: { solver_iterations: 0 }",
            "physics.solver_iterations",
        ),
        (
            "physics: { pgs_iterations: 1000 }",
            "physics.pgs_iterations",
        ),
        ("feedback: gps", "feedback"),
    ] {
        let text = format!("{}\n{bad}\n", awr_sim::PAPER_CIRCLE);
        let e = Scenario::parse("my.yaml", &text).unwrap_err().to_string();
        assert!(e.contains("my.yaml") && e.contains(key), "{bad}: {e}");
    }
}

/// Each problem of a scenario is reported at its key's line, found from the parser's
/// spans by the key's path: in flow mappings too (the text search before found only keys
/// that start a line).
#[test]
fn scenario_problems_are_at_their_keys_lines() {
    let line_of =
        |text: &str, needle: &str| text.lines().position(|l| l.contains(needle)).map(|i| i + 1);
    let text = format!(
        "{}physics: {{ substeps: 4, drive: magic }}\n",
        awr_sim::PAPER_CIRCLE
    );
    let e = Scenario::parse("my.yaml", &text).unwrap_err();
    assert_eq!(e.diagnostics.len(), 1, "{e}");
    assert_eq!(e.diagnostics[0].line, line_of(&text, "drive: magic"), "{e}");
    let text = awr_sim::PAPER_CIRCLE.replace("dt: 0.001", "dt: -1");
    let e = Scenario::parse("my.yaml", &text).unwrap_err();
    assert_eq!(e.diagnostics[0].line, Some(6), "{e}");
    // Unknown keys: the parser's own line, and where the key is.
    let text = awr_sim::PAPER_CIRCLE.replace("radius: 1.0", "radius: 1.0\n  radios: 2");
    let e = Scenario::parse("my.yaml", &text).unwrap_err();
    assert_eq!(e.diagnostics[0].line, Some(11), "{e}");
    assert!(
        e.diagnostics[0]
            .message
            .starts_with("path: unknown field `radios`"),
        "{e}"
    );
}

/// The rocker-bogie on the shipped rough ground: both controllers cross the step, the ramp
/// and the bumps with the wheels on the ground; the spatial model slips at least 10× less
/// than equal wheel speeds.
#[test]
fn rover_on_rough_ground_spatial_model_slips_ten_times_less() {
    use awr_sim::rover::{RoverController, RoverScenario, simulate_rover};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot =
        awr_model::load(&root.join("robots/rocker_bogie.urdf"), &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let sc = RoverScenario::shipped();
    let naive = simulate_rover(&robot, &num, &sc, RoverController::Naive).unwrap();
    let spatial = simulate_rover(&robot, &num, &sc, RoverController::Spatial).unwrap();
    let (a, b) = (naive.summary(sc.transient), spatial.summary(sc.transient));
    eprintln!("naive {a:?}\nspatial {b:?}");
    assert!(
        a.gap_max_m < 1e-6 && b.gap_max_m < 1e-6,
        "wheels on the ground"
    );
    assert!(b.progress_m > 2.8, "crossed the terrain: {}", b.progress_m);
    assert!(
        b.pitch_range_rad[1] - b.pitch_range_rad[0] > 0.05,
        "the chassis pitched"
    );
    assert!(
        a.slip_rms_mps > 10.0 * b.slip_rms_mps,
        "naive {} vs spatial {}",
        a.slip_rms_mps,
        b.slip_rms_mps
    );
}

/// The contact angles' sources and their rate limit on the kinematic plant, over the
/// shipped step (3 s from x = 0.3 m): sensed contacts are the terrain's there; the
/// estimate from the wheel centres' motion follows them after the edge; a rate limit
/// bounds the jump of the wheel commands at the edge that the terrain's angle makes.
#[test]
fn rover_contact_angles_sensed_estimated_and_rate_limited() {
    use awr_sim::rover::{ContactAngles, RoverController, RoverScenario, simulate_rover};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot =
        awr_model::load(&root.join("robots/rocker_bogie.urdf"), &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.duration = 3.0;
    sc.start_x = 0.3;
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Step { .. }));
    let run = |c: ContactAngles, rate: Option<f64>| {
        let mut sc = sc.clone();
        sc.contact_angles = c;
        sc.gamma_rate = rate;
        simulate_rover(&robot, &num, &sc, RoverController::Spatial)
            .unwrap()
            .summary(sc.transient)
    };
    let terrain = run(ContactAngles::Terrain, None);
    let sensed = run(ContactAngles::Sensed, None);
    let estimated = run(ContactAngles::Estimated, None);
    let limited = run(ContactAngles::Terrain, Some(5.0));
    eprintln!(
        "terrain {terrain:?}\nsensed {sensed:?}\nestimated {estimated:?}\nlimited {limited:?}"
    );
    assert!(terrain.gamma_error_rms_rad == 0.0 && sensed.gamma_error_rms_rad < 1e-9);
    assert!(estimated.gamma_error_rms_rad < 0.1, "{estimated:?}");
    // On the kinematic plant's ideal drives the terrain's angles are exact: no slip.
    assert!(terrain.slip_rms_mps < 1e-6, "{terrain:?}");
    // At the edge the terrain's angle jumps and the command with it; limited, it ramps.
    assert!(
        limited.wheel_rate_jump_max_radps < 0.5 * terrain.wheel_rate_jump_max_radps,
        "{} vs {}",
        limited.wheel_rate_jump_max_radps,
        terrain.wheel_rate_jump_max_radps
    );
    assert!(limited.gamma_error_rms_rad > 0.0);
}

/// The Curio (its chassis frame 12 mm above its rocker axis) on the kinematic plant from the
/// top of the shipped ramp onto the bumps: without the differential's row the chassis pitch
/// is free, pitching about the rocker axis moves the chassis frame forward, and the spatial
/// controller's least-norm solve found that exact solution with every wheel at rest — the
/// rover stalled at x = 2.313 m (0.11 m of the 0.3 m commanded here). With the row it rolls
/// on, its chassis pitch the rockers' mean.
#[test]
fn rover_differential_keeps_the_curio_spatial_controller_rolling() {
    use awr_sim::rover::{RoverController, RoverScenario, rover_columns, simulate_rover};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot = awr_model::load(
        &root.join("tests/fixtures/real-urdf/curio_sawppy_rocker_bogie.urdf"),
        &Default::default(),
    )
    .unwrap();
    let cols = rover_columns(&robot);
    let (l, r, s) = cols
        .differential
        .expect("the two rockers make a differential");
    assert_eq!(s, 1.0, "parallel rocker axes");
    let num = NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.start_x = 2.2;
    sc.duration = 1.5;
    let run = simulate_rover(&robot, &num, &sc, RoverController::Spatial).unwrap();
    let m = run.summary(sc.transient);
    eprintln!("{m:?}");
    assert!(
        m.progress_m > 0.97 * sc.speed * sc.duration,
        "stalled: {m:?}"
    );
    assert!(m.slip_rms_mps < 1e-2, "{m:?}");
    for smp in &run.samples {
        assert!(
            (smp.q[l] + s * smp.q[r]).abs() < 1e-6,
            "differential at t = {}",
            smp.t
        );
    }
}

/// Along-track feedback (`k_x`) is bounded: the correction never stops nor reverses the
/// rover. The wheel-rate loops' integral (`k_i_wheel`) stays at zero on the kinematic
/// plant's ideal drives: the run over the shipped step is the same with and without it.
/// (Both make up distance on rapier: awr-physics' rover tests.)
#[test]
fn rover_along_track_speed_is_bounded_and_ideal_drives_need_no_integral() {
    use awr_sim::rover::{RoverController, RoverScenario, along_track_speed, simulate_rover};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot =
        awr_model::load(&root.join("robots/rocker_bogie.urdf"), &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    assert_eq!(sc.k_x, 1.0);
    assert_eq!(along_track_speed(&sc, 10.0), 1.5 * sc.speed);
    assert_eq!(along_track_speed(&sc, -10.0), 0.5 * sc.speed);
    assert!((along_track_speed(&sc, 0.01) - (sc.speed + 0.01)).abs() < 1e-15);
    sc.duration = 2.0;
    sc.start_x = 0.3;
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Step { .. }));
    let run = |k_i: f64| {
        let mut sc = sc.clone();
        sc.k_i_wheel = k_i;
        simulate_rover(&robot, &num, &sc, RoverController::Naive).unwrap()
    };
    let (plain, integral) = (run(0.0), run(10.0));
    for (x, y) in integral.samples.iter().zip(&plain.samples) {
        for (u, w) in x.command.iter().zip(&y.command) {
            assert!((u - w).abs() < 1e-9, "t = {}: {u} vs {w}", x.t);
        }
    }
}

/// The wheel-speed cap through the step's edge on the kinematic plant: where the front
/// wheels meet the face the exact rates ask them for 2 → 25 rad/s in one control step;
/// with the shipped cap (2 × the commanded speed) the command is scaled as a whole, its
/// largest jump bounded, and the motion stays exact (the same direction, slower).
#[test]
fn rover_wheel_speed_cap_bounds_the_command_at_the_step_edge() {
    use awr_sim::rover::{RoverController, RoverScenario, simulate_rover};
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let robot =
        awr_model::load(&root.join("robots/rocker_bogie.urdf"), &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let mut sc = RoverScenario::shipped();
    sc.duration = 2.0;
    sc.terrain
        .features
        .retain(|f| matches!(f, awr_sim::terrain::Feature::Step { .. }));
    let run = |cap: f64| {
        let mut sc = sc.clone();
        sc.wheel_speed_cap = cap;
        let m = simulate_rover(&robot, &num, &sc, RoverController::Spatial)
            .unwrap()
            .summary(sc.transient);
        eprintln!("cap {cap}: {m:?}");
        m
    };
    let (free, capped) = (run(0.0), run(2.0));
    assert!(free.wheel_rate_jump_max_radps > 10.0, "{free:?}");
    assert!(capped.wheel_rate_jump_max_radps < 5.0, "{capped:?}");
    assert!(capped.slip_rms_mps < 1e-2, "{capped:?}");
    assert!(
        capped.progress_m > 0.9 * sc.speed * sc.duration,
        "{capped:?}"
    );
}

/// The rover scenario's contact-angle keys: a source by name, a rate limit ≥ 0; anything
/// else is a clear error naming the file (and the line, for an unknown source).
#[test]
fn rover_scenario_contact_angle_keys_are_checked() {
    use awr_sim::rover::{ContactAngles, ROVER_TERRAIN, RoverScenario};
    // The shipped scenario less its own `gamma_rate` and `wheel_speed_cap`, plus `extra`.
    let with = |extra: &str| {
        let text: String = ROVER_TERRAIN
            .lines()
            .filter(|l| !l.starts_with("gamma_rate:") && !l.starts_with("wheel_speed_cap:"))
            .map(|l| format!("{l}\n"))
            .collect();
        let text = text.replace("k_steer: 10.0", &format!("k_steer: 10.0\n{extra}"));
        RoverScenario::parse("s.yaml", &text)
    };
    let sc = with("contact_angles: estimated\ngamma_rate: 3.0").unwrap();
    assert_eq!(sc.contact_angles, ContactAngles::Estimated);
    assert_eq!(sc.gamma_rate, Some(3.0));
    assert_eq!(RoverScenario::shipped().gamma_rate, Some(0.0));
    assert_eq!(RoverScenario::shipped().wheel_speed_cap, 2.0);
    let e = with("gamma_rate: -1.0").unwrap_err().to_string();
    assert!(e.contains("s.yaml") && e.contains("gamma_rate"), "{e}");
    // A cap below 1 would forbid the commanded speed itself.
    let e = with("wheel_speed_cap: 0.5").unwrap_err().to_string();
    assert!(e.contains("s.yaml") && e.contains("wheel_speed_cap"), "{e}");
    let e = with("contact_angles: guessed").unwrap_err().to_string();
    assert!(e.contains("s.yaml:") && e.contains("guessed"), "{e}");
}

/// awr's odometry integrates the controller's nominal model, not the plant's: with the
/// wheels 2 % larger than the description says, the odometry under-reads the distance by
/// about e/(1 + e) of it, while with exact wheels it drifts only by the integration error.
#[test]
fn odometry_reads_the_nominal_wheels_not_the_true_ones() {
    let robot = roamer();
    let g = Geometry::new(&robot);
    let nominal = NumericModel::new(&robot);
    let controller = awr_control::GenericController::new(&nominal);
    let drift = |e: f64| {
        let mut sc = Scenario::paper();
        sc.duration = 3.0;
        sc.transient = 1.0;
        sc.wheel_radius_error = e;
        let true_robot = sc.plant_robot(&robot);
        let truth = NumericModel::new(&true_robot);
        let mut plant = awr_sim::KinematicPlant::new(&truth, &sc);
        let run = awr_sim::simulate_on(
            &mut plant,
            &truth,
            &nominal,
            &controller,
            &g,
            &sc,
            Family::Scheme1,
        )
        .unwrap();
        let travelled: f64 = run
            .samples
            .windows(2)
            .filter(|w| w[0].t >= 1.0)
            .map(|w| {
                let (a, b) = (w[0].pose, w[1].pose);
                ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
            })
            .sum();
        let last = run.samples.last().unwrap();
        (last.steady_odometry_drift, travelled)
    };
    let (exact, d) = drift(0.0);
    let (wrong, _) = drift(0.02);
    let expected = 0.02 / 1.02 * d;
    assert!(exact < 1e-5, "odometry of exact wheels drifted {exact} m");
    assert!(
        (0.8 * expected..1.2 * expected).contains(&wrong),
        "2 % larger wheels: odometry drift {wrong} m over {d} m travelled, expected ≈ {expected}"
    );
}

/// The steering-rate feed-forward: a swerve translating round a circle at a constant
/// heading turns its wheels at the path's angular rate; steered on the angle error alone
/// the wheels lag by `ω/k_steer` and the path error follows, with the feed-forward (the
/// task law's chassis acceleration) the lag is gone. Same scenario, kinematic plant.
#[test]
fn steering_feedforward_cuts_the_lag_of_a_turning_swerve() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/swerve.urdf");
    let robot = awr_model::load(&path, &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let c = awr_control::GenericController::new(&num);
    let g = Geometry::new(&robot);
    let rms = |ff: bool| {
        let mut sc = Scenario::circle(1.0, 0.5, false);
        sc.gains.k_steer = 5.0;
        sc.gains.steering_feedforward = ff;
        let run = simulate(&num, &c, &g, &sc, Family::Steered).unwrap();
        run.summary(sc.transient).path_rms_m
    };
    let (with, without) = (rms(true), rms(false));
    assert!(with * 5.0 < without, "with {with} m, without {without} m");
}
