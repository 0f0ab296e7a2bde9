//! awr-physics tests: validation of the rapier plant itself (driven wheels roll at r·ω, a
//! diff drive turns in place about its axle centre, a robot at rest stays at rest, runs are
//! deterministic, the measured rates and slip are finite differences of the poses) and the
//! plant under the controller loop.

mod allocation;
mod drive;
mod measurement;
mod payload;
mod rover;
mod skid;
mod swedish;

use awr_physics::{PhysicsOptions, RapierPlant, WheelShape};
use awr_sim::{Plant, PlantState, Scenario, SimError};

pub(crate) fn robot(path: &str) -> awr_model::Robot {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    awr_model::load(
        &std::path::Path::new(root).join(path),
        &awr_model::LoadOptions::default(),
    )
    .unwrap()
}

pub(crate) fn column(r: &awr_model::Robot, joint: &str) -> usize {
    let j = r.joint(joint).unwrap();
    r.assembled_joints().iter().position(|&c| c == j).unwrap()
}

/// Drive the plant open loop with drive rates `u` for `steps` control steps of 1 ms.
fn drive(p: &mut RapierPlant, u: &[f64], steps: usize) {
    let n = u.len();
    let mut law = |_: &PlantState, _: f64| -> Result<Vec<f64>, SimError> { Ok(vec![0.0; n]) };
    for k in 0..steps {
        p.advance(k as f64 * 1e-3, 1e-3, u, &mut law).unwrap();
    }
}

#[test]
fn driven_wheels_roll_at_r_omega() {
    for shape in [WheelShape::Sphere, WheelShape::Cylinder] {
        let r = robot("robots/diffdrive.urdf");
        let o = PhysicsOptions {
            wheel_shape: shape,
            ..PhysicsOptions::default()
        };
        let mut p = RapierPlant::new(&r, &o).unwrap();
        let n = p.state().q.len();
        let (wl, wr) = (
            column(&r, "left_wheel_joint"),
            column(&r, "right_wheel_joint"),
        );
        let omega = 5.0;
        let mut u = vec![0.0; n];
        u[wl] = omega;
        u[wr] = omega;
        drive(&mut p, &u, 500);
        let (x0, phi0) = (p.state().pose[0], p.state().q[wl]);
        drive(&mut p, &u, 500);
        let (dx, dphi) = (p.state().pose[0] - x0, p.state().q[wl] - phi0);
        // The wheel turned at ω and the chassis moved by r·Δφ (r = 0.08 m), within 1 %.
        assert!(
            (dphi / 0.5 - omega).abs() < 0.01 * omega,
            "{shape:?}: ω {}",
            dphi / 0.5
        );
        assert!(
            (dx - 0.08 * dphi).abs() < 0.01 * 0.08 * dphi,
            "{shape:?}: Δx {dx}, r Δφ {}",
            0.08 * dphi
        );
        assert!(p.state().pose[1].abs() < 1e-3 && p.state().pose[2].abs() < 1e-3);
    }
}

#[test]
fn diff_drive_turns_in_place_about_its_axle_centre() {
    let r = robot("robots/diffdrive.urdf");
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    let n = p.state().q.len();
    let mut u = vec![0.0; n];
    let omega = 4.0;
    u[column(&r, "left_wheel_joint")] = -omega;
    u[column(&r, "right_wheel_joint")] = omega;
    drive(&mut p, &u, 300);
    let psi0 = p.state().pose[2];
    drive(&mut p, &u, 1000);
    let s = p.state();
    // Yaw rate 2 r ω / track = 2 · 0.08 · 4 / 0.4 = 1.6 rad/s, within 1 %.
    let rate = s.pose[2] - psi0;
    assert!((rate - 1.6).abs() < 0.016, "yaw rate {rate}");
    // The axle centre (the chassis origin) stays where it was.
    let drift = (s.pose[0].powi(2) + s.pose[1].powi(2)).sqrt();
    assert!(drift < 2e-3, "axle centre moved {drift} m");
}

/// A chassis whose centre of mass is off its origin (a 4 kg payload on a fixed link 0.12 m
/// behind the axle, merged into the chassis body, as the racecar's `chassis_inertia`) still
/// turns in place about its axle centre. rapier moves a free multibody root's origin with
/// its centre of mass's velocity, so a root with its centre of mass 0.037 m off its origin
/// slid by ω × 0.037 m (the racecar crabbed at 0.13 rad on rapier); the plant hangs such a
/// chassis from an anchor at its origin.
#[test]
fn an_off_centre_chassis_turns_in_place_about_its_axle_centre() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let text =
        std::fs::read_to_string(std::path::Path::new(root).join("robots/diffdrive.urdf")).unwrap();
    let payload = "<link name=\"payload\"><inertial><origin xyz=\"-0.12 0 0\"/><mass value=\"4\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link><joint name=\"payload\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"payload\"/></joint>\n</robot>";
    let text = text.replace("</robot>", payload);
    let r = awr_model::load_urdf_str("offcentre.urdf", &text, &Default::default()).unwrap();
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    // The payload is merged into the chassis body; the anchor is one body more.
    let centred = robot("robots/diffdrive.urdf");
    let plain = RapierPlant::new(&centred, &PhysicsOptions::default()).unwrap();
    assert_eq!(p.body_count(), plain.body_count() + 1);
    let n = p.state().q.len();
    let mut u = vec![0.0; n];
    let omega = 4.0;
    u[column(&r, "left_wheel_joint")] = -omega;
    u[column(&r, "right_wheel_joint")] = omega;
    drive(&mut p, &u, 1000);
    let s = p.state();
    // 1.6 rad/s for 1 s; the axle centre drifted 0.054 m without the anchor.
    assert!(s.pose[2] > 1.0, "turned {} rad", s.pose[2]);
    let drift = (s.pose[0].powi(2) + s.pose[1].powi(2)).sqrt();
    assert!(drift < 2e-3, "axle centre moved {drift} m");
}

#[test]
fn a_robot_at_rest_stays_at_rest() {
    // The ROAMeR on its wheels for 5 s, every drive commanded to rest through the
    // simulator's PI velocity loops (the paper scenario's K_p, K_i).
    let r = robot("robots/roamer.yaml");
    let sc = Scenario::paper();
    let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
    let n = p.state().q.len();
    let mut pis: Vec<awr_control::Pi> = (0..n)
        .map(|_| awr_control::Pi::new(sc.actuator.kp, sc.actuator.ki, 60.0))
        .collect();
    let mut law = |_: &PlantState, _: f64| -> Result<Vec<f64>, SimError> { Ok(vec![0.0; n]) };
    for k in 0..5000 {
        let u: Vec<f64> = (0..n).map(|j| pis[j].step(-p.state().v[j], 1e-3)).collect();
        p.advance(k as f64 * 1e-3, 1e-3, &u, &mut law).unwrap();
    }
    let s = p.state();
    let drift = (s.pose[0].powi(2) + s.pose[1].powi(2)).sqrt();
    eprintln!(
        "at rest, 5 s: drift {drift} m, heading {} rad, joints {:?}",
        s.pose[2], s.q
    );
    // The bound is 1 mm; measured with the implicit drives: 5.0 µm and 10 µrad in
    // 5 s (the explicit drives of the first version let the heading creep by 1.9 mrad), so
    // the test holds 0.1 mm and 0.1 mrad to catch a drive that starts to creep.
    assert!(drift < 1e-4, "drift {drift} m in 5 s");
    assert!(s.pose[2].abs() < 1e-4, "heading drift {}", s.pose[2]);
    assert!(
        s.q.iter().all(|q| q.abs() < 1e-2),
        "joints moved: {:?}",
        s.q
    );
}

/// `family` of the interpreted model's generic controller, run on `plant` through the
/// simulator's loop (the model is also the nominal one: odometry, tracking frame).
fn run_on(
    plant: &mut dyn Plant,
    r: &awr_model::Robot,
    sc: &Scenario,
    family: awr_core::Family,
) -> awr_sim::Run {
    let numeric = awr_kin::NumericModel::new(r);
    let controller = awr_control::GenericController::new(&numeric);
    let g = awr_sim::Geometry::new(r);
    awr_sim::simulate_on(plant, &numeric, &numeric, &controller, &g, sc, family).unwrap()
}

fn short_paper_run() -> String {
    short_paper_runs(&[awr_core::Family::Scheme1]).remove(0)
}

/// The paper scenario's first 0.3 s (metrics after 0.1 s).
fn short_paper_scenario() -> Scenario {
    let mut sc = Scenario::paper();
    sc.duration = 0.3;
    sc.transient = 0.1;
    sc
}

/// The paper scenario's first 0.3 s, `families` one after the other on one plant: each
/// run's CSV.
fn short_paper_runs(families: &[awr_core::Family]) -> Vec<String> {
    let r = robot("robots/roamer.yaml");
    let sc = short_paper_scenario();
    let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
    families
        .iter()
        .map(|&f| {
            let run = run_on(&mut p, &r, &sc, f);
            assert_eq!(run.plant, awr_sim::PlantChoice::Rapier);
            awr_sim::output::csv(&run).unwrap()
        })
        .collect()
}

/// `reset` leaves nothing of a previous run behind (rapier's contact pairs and their
/// warm-start impulses survive placing the bodies): Scheme II after Scheme I on one plant
/// is Scheme II on a fresh plant, byte for byte.
#[test]
fn a_reused_plant_runs_as_a_fresh_one() {
    use awr_core::Family::{Scheme1, Scheme2};
    let after = short_paper_runs(&[Scheme1, Scheme2]).remove(1);
    let fresh = short_paper_runs(&[Scheme2]).remove(0);
    assert!(
        after == fresh,
        "Scheme II after Scheme I differs from a fresh run"
    );
}

#[test]
fn two_identical_runs_give_identical_output() {
    let a = short_paper_run();
    let b = short_paper_run();
    assert_eq!(a, b);
    // The physical columns are there: per-wheel slip, torques, the fighting torque.
    let header = csv::Reader::from_reader(a.as_bytes())
        .headers()
        .unwrap()
        .clone();
    for col in [
        "slip_wheel_1",
        "torque_hip_1",
        "torque_wheel_3",
        "fight",
        "residual",
    ] {
        assert!(header.iter().any(|c| c == col), "{col} missing: {header:?}");
    }
}

#[test]
fn a_turtlebot_rests_on_its_skid_and_rolls_at_r_omega() {
    // Two wheels and a collision box at the back (a fixed skid, which awr-model does not
    // count as a castor): on rapier the box is a frictionless contact, so the robot neither
    // tips over nor drags it.
    let r = robot("tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf");
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    let n = p.state().q.len();
    let (wl, wr) = (
        column(&r, "wheel_left_joint"),
        column(&r, "wheel_right_joint"),
    );
    let mut u = vec![0.0; n];
    u[wl] = 5.0;
    u[wr] = 5.0;
    drive(&mut p, &u, 500);
    let (x0, phi0, (_, z0)) = (p.state().pose[0], p.state().q[wl], p.chassis_pose());
    drive(&mut p, &u, 500);
    let (dx, dphi) = (p.state().pose[0] - x0, p.state().q[wl] - phi0);
    let (_, z1) = p.chassis_pose();
    // r = 0.033 m.
    assert!(
        (dx - 0.033 * dphi).abs() < 0.02 * 0.033 * dphi,
        "Δx {dx}, r Δφ {}",
        0.033 * dphi
    );
    assert!(
        (z1 - z0).abs() < 1e-3,
        "the chassis moved vertically by {}",
        z1 - z0
    );
    assert!(
        p.state().pose[2].abs() < 1e-2,
        "heading {}",
        p.state().pose[2]
    );
}

#[test]
fn wheels_without_an_effort_limit_get_one_sized_for_traction() {
    // The Husky's URDF gives no effort: 2 μ m g r / n (m from its inertials, 44.0 kg).
    let r = robot("tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf");
    let o = PhysicsOptions::default();
    let p = RapierPlant::new(&r, &o).unwrap();
    let mass: f64 = r
        .links
        .iter()
        .map(|l| {
            l.inertial
                .as_ref()
                .map_or(awr_physics::MIN_MASS, |i| i.mass)
        })
        .sum();
    assert!((mass - 44.0).abs() < 0.1, "mass {mass}");
    let radius = r.value(&r.wheels[0].radius);
    let want = 2.0 * o.mu * mass * o.gravity * radius / 4.0;
    eprintln!("husky: wheel radius {radius} m, wheel effort {want} N·m");
    for w in &r.wheels {
        let c = column(&r, &r.joints[w.joint].name);
        assert!((p.efforts()[c] - want).abs() < 1e-9, "{}", p.efforts()[c]);
    }
    // The ROAMeR (a light robot on three 5 cm wheels) keeps the 5 N·m floor.
    let r = robot("robots/roamer.yaml");
    let p = RapierPlant::new(&r, &o).unwrap();
    for w in &r.wheels {
        assert_eq!(p.efforts()[column(&r, &r.joints[w.joint].name)], 5.0);
    }
}
/// A short paper run (Scheme I, the interpreted model) with the odometry fed back, on the
/// kinematic plant (`None`) or the rapier plant.
fn odometry_run(rapier: bool, feedback: awr_sim::Feedback) -> awr_sim::Run {
    let r = robot("robots/roamer.yaml");
    let mut sc = Scenario::paper();
    sc.duration = 0.4;
    sc.transient = 0.3;
    sc.feedback = feedback;
    let family = awr_core::Family::Scheme1;
    if rapier {
        let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
        run_on(&mut p, &r, &sc, family)
    } else {
        let numeric = awr_kin::NumericModel::new(&r);
        let controller = awr_control::GenericController::new(&numeric);
        let g = awr_sim::Geometry::new(&r);
        awr_sim::simulate(&numeric, &controller, &g, &sc, family).unwrap()
    }
}

#[test]
fn odometry_feedback_drifts_only_where_wheels_slide() {
    // The scenario key.
    let text = format!("{}\nfeedback: odometry\n", awr_sim::PAPER_CIRCLE);
    let sc = Scenario::parse("odometry.yaml", &text).unwrap();
    assert_eq!(sc.feedback, awr_sim::Feedback::Odometry);
    // Kinematic plant: the odometry integrates the same least-squares twist the plant
    // moves by, so it drifts only by its quadrature error, even through the initial caster
    // swing where the model residual is 1 m/s.
    let run = odometry_run(false, awr_sim::Feedback::Odometry);
    assert_eq!(run.feedback, awr_sim::Feedback::Odometry);
    let m = run.summary(0.3);
    eprintln!(
        "kinematic: drift {} m, {} rad",
        m.odometry_drift_max_m, m.odometry_heading_drift_max_rad
    );
    assert!(m.slip_max > 0.5, "the transient slides: {}", m.slip_max);
    assert!(m.odometry_drift_max_m < 1e-5, "{}", m.odometry_drift_max_m);
    assert!(m.odometry_heading_drift_max_rad < 1e-5);
    // rapier: the wheels slide during the caster swing and the odometry cannot see it; it
    // drifts by centimetres, not metres, and the controller followed the odometry (its run
    // differs from the one fed the truth).
    let run = odometry_run(true, awr_sim::Feedback::Odometry);
    let m = run.summary(0.3);
    eprintln!(
        "rapier: drift {} m, {} rad; restarted at 0.3 s: {} m",
        m.odometry_drift_max_m,
        m.odometry_heading_drift_max_rad,
        m.odometry_drift_after_transient_m
    );
    assert!(
        (0.01..0.5).contains(&m.odometry_drift_max_m),
        "{}",
        m.odometry_drift_max_m
    );
    assert!(m.odometry_heading_drift_max_rad < 0.5);
    // After the swing the wheels roll: an odometry restarted at 0.3 s drifts < 1 mm in 0.1 s.
    assert!(m.odometry_drift_after_transient_m < 1e-3);
    let last = run.samples.last().unwrap();
    let (dx, dy) = (
        last.odometry[0] - last.pose[0],
        last.odometry[1] - last.pose[1],
    );
    assert!(((dx * dx + dy * dy).sqrt() - last.odometry_drift).abs() < 1e-12);
    let truth = odometry_run(true, awr_sim::Feedback::Truth);
    assert_eq!(truth.feedback, awr_sim::Feedback::Truth);
    let d = (truth.samples.last().unwrap().pose[0] - last.pose[0]).abs();
    assert!(d > 1e-3, "odometry feedback changed nothing: {d}");
}

/// The two wheels of a PR2 caster (spheres of radius 0.079 m, centres 0.098 m apart) do not
/// touch each other, only the ground: driven differentially, they turn the caster about its
/// rotation joint at `r (φ̇_r − φ̇_l) / (2 · 0.049)` with its own drive at rest. While the
/// overlapping spheres collided, they rubbed against each other and the caster stayed put
/// (the PR2 drifted 1.69 m off its path on rapier).
#[test]
fn a_pr2_caster_is_steered_by_its_wheels_differential() {
    let r = robot("tests/fixtures/real-urdf/pr2_powered_casters.urdf");
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    let n = p.state().q.len();
    let (steer, left, right) = (
        column(&r, "fl_caster_rotation_joint"),
        column(&r, "fl_caster_l_wheel_joint"),
        column(&r, "fl_caster_r_wheel_joint"),
    );
    let mut u = vec![0.0; n];
    u[left] = -2.0;
    u[right] = 2.0;
    drive(&mut p, &u, 100);
    let s0 = p.state().q[steer];
    drive(&mut p, &u, 200);
    let s = p.state();
    let radius = r.value(&r.wheels[0].radius);
    let want = radius * (s.v[right] - s.v[left]) / (2.0 * 0.049);
    let turned = (s.q[steer] - s0) / 0.2;
    eprintln!(
        "caster rate {turned} rad/s, wheels {} {}, expected {want}",
        s.v[left], s.v[right]
    );
    assert!(
        want > 1.0,
        "the wheels did not turn: {} {}",
        s.v[left],
        s.v[right]
    );
    assert!(
        (turned - want).abs() < 0.05 * want,
        "caster rate {turned}, expected {want}"
    );
}

/// A two-steered-wheel base whose centre of mass lies on the line of its two steered wheels
/// (one castor at the side): a warning names the edge before it runs, and when it tips over
/// the run ends with an error saying so, instead of driving on upside down (6.6 m off).
#[test]
fn a_robot_that_tips_over_is_warned_of_and_stopped() {
    let r = robot("tests/fixtures/analyze/twosteer.yaml");
    let w = awr_physics::physical_warnings(&r);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("stability margin 0.000 m")
            && w[0].contains("`front`")
            && w[0].contains("`back`"),
        "{}",
        w[0]
    );
    // Its castors on both sides: no warning; nor for the robots that track on rapier (the
    // TurtleBot stands on its two wheels and a box skid).
    for path in [
        "tests/fixtures/good/twosteer_base.urdf",
        "tests/fixtures/good/tricycle_offset.urdf",
        "robots/roamer.yaml",
        "robots/diffdrive.urdf",
        "robots/tricycle.urdf",
        "robots/swerve.yaml",
        "robots/mecanum.yaml",
        "tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf",
        "tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf",
        "tests/fixtures/real-urdf/racecar_ackermann_pybullet.urdf",
        "tests/fixtures/real-urdf/neobotix_mpo700_steered_modules.urdf",
        "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
    ] {
        let w = awr_physics::physical_warnings(&robot(path));
        assert!(w.is_empty(), "{path}: {w:?}");
    }
    let mut sc = awr_sim::default_scenario(
        &r,
        &awr_kin::NumericModel::new(&r),
        awr_core::Family::Steered,
    )
    .unwrap();
    sc.duration = 1.0;
    let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
    let numeric = awr_kin::NumericModel::new(&r);
    let controller = awr_control::GenericController::new(&numeric);
    let g = awr_sim::Geometry::new(&r);
    let e = awr_sim::simulate_on(
        &mut p,
        &numeric,
        &numeric,
        &controller,
        &g,
        &sc,
        awr_core::Family::Steered,
    )
    .unwrap_err();
    assert!(e.to_string().contains("tipped over at t = 0."), "{e}");
}

/// A conventional wheel link without an inertial is a uniform disk of its radius and width
/// at 500 kg/m³ (not the 1 g of other massless links, 10⁴ times lighter than the chassis,
/// which rapier's solver spun against the ground): its drive gain is
/// `(m r² / 2 + armature) / τ`.
#[test]
fn a_wheel_without_an_inertial_is_a_disk() {
    let r = robot("tests/fixtures/analyze/twosteer.yaml");
    let o = PhysicsOptions::default();
    let p = RapierPlant::new(&r, &o).unwrap();
    let c = column(&r, "front");
    // r = 0.05 m, no collision cylinder: width r / 5.
    let (radius, width) = (0.05, 0.01);
    let m = 500.0 * std::f64::consts::PI * radius * radius * width;
    let axle = p.drive_gains()[c] * o.drive_tau - o.armature;
    assert!(
        (axle - 0.5 * m * radius * radius).abs() < 1e-9,
        "axle inertia {axle}"
    );
}

/// The ROAMeR URDF with `n` extra massless fixed frames: `n - 1` leaves on the chassis and
/// on a leg, and one inside leg 1's chain (the steering joint re-parented to a frame fixed
/// to the leg at an offset and a yaw, its origin expressed in that frame, so the geometry
/// is the same).
fn roamer_with_fixed_frames(n: usize) -> awr_model::Robot {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let text =
        std::fs::read_to_string(std::path::Path::new(root).join("robots/roamer.urdf")).unwrap();
    let mut extra = String::new();
    for k in 1..n {
        let (parent, z) = if k % 2 == 0 {
            ("chassis", 0.01 * k as f64)
        } else {
            ("leg_2", -0.001 * k as f64)
        };
        extra += &format!(
            "<link name=\"frame_{k}\"/><joint name=\"frame_{k}\" type=\"fixed\"><origin xyz=\"0.01 0.02 {z}\" rpy=\"0.1 0.2 0.3\"/><parent link=\"{parent}\"/><child link=\"frame_{k}\"/></joint>\n"
        );
    }
    let mut text = text.replace("</robot>", &format!("{extra}</robot>"));
    if n > 0 {
        // steer_1: origin (0.3, 0, 0) in leg_1; the frame at (0.1, 0, 0) yawed by 0.3.
        let (s, c) = 0.3f64.sin_cos();
        let (x, y) = (0.2 * c, -0.2 * s);
        let old = "<joint name=\"steer_1\" type=\"continuous\">\n    <origin xyz=\"0.3 0 0\"/>\n    <parent link=\"leg_1\"/>";
        assert!(text.contains(old));
        text = text.replace(
            old,
            &format!(
                "<link name=\"mid_1\"/><joint name=\"mid_1\" type=\"fixed\"><origin xyz=\"0.1 0 0\" rpy=\"0 0 0.3\"/><parent link=\"leg_1\"/><child link=\"mid_1\"/></joint>\n  <joint name=\"steer_1\" type=\"continuous\">\n    <origin xyz=\"{x} {y} 0\" rpy=\"0 0 -0.3\"/>\n    <parent link=\"mid_1\"/>"
            ),
        );
    }
    let options = awr_model::LoadOptions {
        posture_joints: vec!["hip_1".into(), "hip_2".into(), "hip_3".into()],
        ..Default::default()
    };
    awr_model::load_urdf_str("roamer-frames.urdf", &text, &options).unwrap()
}

/// Fixed links are merged into their parents' bodies: extra massless fixed frames (leaves,
/// and one inside a leg's chain) change neither the body count nor the trajectory.
#[test]
fn fixed_frames_are_merged_into_their_parents() {
    let sc = short_paper_scenario();
    let options = PhysicsOptions::from_scenario(&sc);
    let run = |r: &awr_model::Robot| {
        let mut p = RapierPlant::new(r, &options).unwrap();
        let bodies = p.body_count();
        (bodies, run_on(&mut p, r, &sc, awr_core::Family::Scheme1))
    };
    let (plain, with) = (roamer_with_fixed_frames(0), roamer_with_fixed_frames(40));
    assert_eq!(with.links.len(), plain.links.len() + 40);
    let ((nb0, r0), (nb1, r1)) = (run(&plain), run(&with));
    // Chassis (with its three fixed mounts), and per leg: leg, caster, wheel.
    assert_eq!((nb0, nb1), (10, 10));
    assert_eq!(r0.samples.len(), r1.samples.len());
    let mut worst: f64 = 0.0;
    for (a, b) in r0.samples.iter().zip(&r1.samples) {
        for (x, y) in a.pose.iter().zip(&b.pose).chain(a.q.iter().zip(&b.q)) {
            assert!(x.is_finite() && y.is_finite());
            worst = worst.max((x - y).abs());
        }
    }
    // Measured 6.6e-6 (the re-expressed steering origin's rounding, grown over 300 steps
    // of contact dynamics); docs/simulation.md ("Fixed links").
    assert!(worst < 1e-5, "trajectories differ by {worst:e}");
    eprintln!("fixed frames: largest pose/joint difference {worst:e}");
}
