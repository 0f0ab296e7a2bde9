//! WPILib's kinematics and odometry test vectors (allwpilib, `wpimath/src/test/java/org/
//! wpilib/math/…`), ported as tests of awr's general model: each layout is a description
//! (tests/fixtures/wpilib: swerve, mecanum through Swedish rollers, differential), the
//! readings go through awr-core's `Odometry` (the estimator `awr simulate` and
//! `awr odometry` run), and each test names its source file and test and keeps WPILib's
//! own tolerance. Numbers are WPILib's; the code is awr's.
//!
//! Conventions: WPILib's axes are NWU (x forward, y left, z up), REP-103's for the chassis;
//! its module and wheel order is front-left, front-right, back(rear)-left, back-right, the
//! order of the fixtures' branches. The fixtures' wheels have radius 1, so a wheel angle
//! (rad) is WPILib's distance and a wheel rate its speed. WPILib's odometry reads a swerve
//! module's angle at the end of an update and applies it to the whole interval: the ported
//! logs hold the steering at that angle over the interval.

use awr_core::{ConstraintSystem, Gyro, OdometryConfig};
use awr_sim::odometry::OdometryRunner;
use std::f64::consts::{FRAC_PI_2, PI};

/// The interpreted model of fixture `tests/fixtures/wpilib/NAME.yaml`.
pub(crate) fn model(name: &str) -> awr_kin::NumericModel<'static> {
    model_with(name, |_| {})
}

/// [`model`] of the description as `edit` changes it after loading.
fn model_with(
    name: &str,
    edit: impl FnOnce(&mut awr_model::Robot),
) -> awr_kin::NumericModel<'static> {
    let path = format!(
        "{}/tests/fixtures/wpilib/{name}.yaml",
        env!("CARGO_MANIFEST_DIR")
    );
    let mut robot = awr_model::load(std::path::Path::new(&path), &Default::default())
        .unwrap_or_else(|e| panic!("{path}: {e}"));
    edit(&mut robot);
    awr_kin::NumericModel::new(Box::leak(Box::new(robot)))
}

/// Joint values by name (the others 0).
fn q(sys: &dyn ConstraintSystem, values: &[(&str, f64)]) -> Vec<f64> {
    let mut q = vec![0.0; sys.dims().joints];
    for (name, v) in values {
        let j = (0..q.len())
            .find(|&j| sys.joint_name(j) == *name)
            .unwrap_or_else(|| panic!("no joint `{name}`"));
        q[j] = *v;
    }
    q
}

/// Swerve module states `(distance or speed, angle in degrees)`, WPILib's order, as joint
/// values; `roll` scales the distances (0: the steering alone).
fn swerve(sys: &dyn ConstraintSystem, modules: [(f64, f64); 4], roll: f64) -> Vec<f64> {
    let names = ["fl", "fr", "bl", "br"];
    let mut v: Vec<(String, f64)> = Vec::new();
    for (n, (d, a)) in names.iter().zip(modules) {
        v.push((format!("steer_{n}"), a.to_radians()));
        v.push((format!("wheel_{n}"), roll * d));
    }
    let v: Vec<(&str, f64)> = v.iter().map(|(n, x)| (n.as_str(), *x)).collect();
    q(sys, &v)
}

fn mecanum(sys: &dyn ConstraintSystem, w: [f64; 4]) -> Vec<f64> {
    q(
        sys,
        &[
            ("wheel_fl", w[0]),
            ("wheel_fr", w[1]),
            ("wheel_rl", w[2]),
            ("wheel_rr", w[3]),
        ],
    )
}

fn runner(sys: &dyn ConstraintSystem) -> OdometryRunner {
    OdometryRunner::new(sys, OdometryConfig::default(), [0.0; 6])
}

fn close(what: &str, got: f64, want: f64, tol: f64) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: {got}, WPILib expects {want} ± {tol}"
    );
}

fn pose_is(r: &OdometryRunner, want: [f64; 3], tol_xy: f64, tol_deg: f64) {
    let p = r.pose2();
    close("x", p[0], want[0], tol_xy);
    close("y", p[1], want[1], tol_xy);
    close("heading (deg)", p[2].to_degrees(), want[2], tol_deg);
}

/// The body twist the odometry estimates from the readings `q0 → q1` over 1 s, no gyro.
fn twist(sys: &dyn ConstraintSystem, q0: &[f64], q1: &[f64]) -> [f64; 6] {
    runner(sys)
        .step(sys, q0, q1, 1.0, Gyro::None)
        .unwrap()
        .twist
}

// --- SwerveDriveOdometryTest ---

/// SwerveDriveOdometryTest.testTwoIterations.
#[test]
fn swerve_odometry_two_iterations() {
    let sys = model("swerve");
    let mut r = runner(&sys);
    let zero = swerve(&sys, [(0.0, 0.0); 4], 1.0);
    r.odometry.set_gyro_heading(0.0);
    r.step(&sys, &zero, &zero, 0.02, Gyro::Heading(0.0))
        .unwrap();
    let moved = swerve(&sys, [(0.5, 0.0); 4], 1.0);
    r.step(&sys, &zero, &moved, 0.1, Gyro::Heading(0.0))
        .unwrap();
    pose_is(&r, [0.5, 0.0, 0.0], 0.01, 0.01);
}

/// SwerveDriveOdometryTest.test90degreeTurn: a quarter turn about the point between the
/// left modules.
#[test]
fn swerve_odometry_90_degree_turn() {
    let sys = model("swerve");
    let mut r = runner(&sys);
    let modules = [
        (18.85, 90.0),
        (42.15, 26.565),
        (18.85, -90.0),
        (42.15, -26.565),
    ];
    // The modules turn to their angles (no rolling), then roll.
    let zero = swerve(&sys, [(0.0, 0.0); 4], 1.0);
    let steered = swerve(&sys, modules, 0.0);
    let rolled = swerve(&sys, modules, 1.0);
    r.odometry.set_gyro_heading(0.0);
    r.step(&sys, &zero, &steered, 1.0, Gyro::Heading(0.0))
        .unwrap();
    r.step(&sys, &steered, &rolled, 1.0, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    pose_is(&r, [12.0, 12.0, 90.0], 0.01, 0.01);
}

/// SwerveDriveOdometryTest.testGyroAngleReset: the gyro reads 90° where the field angle is
/// 0; driving forward then moves along the field's x.
#[test]
fn swerve_odometry_gyro_angle_reset() {
    let sys = model("swerve");
    let mut r = runner(&sys);
    r.odometry.set_gyro_heading(FRAC_PI_2);
    let zero = swerve(&sys, [(0.0, 0.0); 4], 1.0);
    r.step(&sys, &zero, &zero, 0.02, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    let moved = swerve(&sys, [(1.0, 0.0); 4], 1.0);
    r.step(&sys, &zero, &moved, 0.02, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    let p = r.pose2();
    close("x", p[0], 1.0, 0.1);
    close("y", p[1], 0.0, 0.1);
    close("heading (rad)", p[2], 0.0, 0.1);
}

// --- SwerveDriveKinematicsTest (forward kinematics: the twist from module states) ---

/// SwerveDriveKinematicsTest.testStraightLineForwardKinematics and
/// testStraightLineForwardKinematicsWithDeltas (one awr estimate: rates over 1 s).
#[test]
fn swerve_kinematics_straight_line_forward() {
    let sys = model("swerve");
    let m = [(5.0, 0.0); 4];
    let v = twist(&sys, &swerve(&sys, m, 0.0), &swerve(&sys, m, 1.0));
    close("vx", v[0], 5.0, 1e-9);
    close("vy", v[1], 0.0, 1e-9);
    close("omega", v[5], 0.0, 1e-9);
}

/// SwerveDriveKinematicsTest.testStraightStrafeForwardKinematics and …WithDeltas.
#[test]
fn swerve_kinematics_straight_strafe_forward() {
    let sys = model("swerve");
    let m = [(5.0, 90.0); 4];
    let v = twist(&sys, &swerve(&sys, m, 0.0), &swerve(&sys, m, 1.0));
    close("vx", v[0], 0.0, 1e-9);
    close("vy", v[1], 5.0, 1e-9);
    close("omega", v[5], 0.0, 1e-9);
}

/// SwerveDriveKinematicsTest.testTurnInPlaceForwardKinematics and …WithDeltas.
#[test]
fn swerve_kinematics_turn_in_place_forward() {
    let sys = model("swerve");
    let m = [
        (106.629, 135.0),
        (106.629, 45.0),
        (106.629, -135.0),
        (106.629, -45.0),
    ];
    let v = twist(&sys, &swerve(&sys, m, 0.0), &swerve(&sys, m, 1.0));
    close("vx", v[0], 0.0, 1e-9);
    close("vy", v[1], 0.0, 1e-9);
    close("omega", v[5], 2.0 * PI, 0.1);
}

/// SwerveDriveKinematicsTest.testOffCenterCORRotationForwardKinematics and …WithDeltas.
#[test]
fn swerve_kinematics_off_center_rotation_forward() {
    let sys = model("swerve");
    let m = [
        (0.0, 0.0),
        (150.796, 0.0),
        (150.796, -90.0),
        (213.258, -45.0),
    ];
    let v = twist(&sys, &swerve(&sys, m, 0.0), &swerve(&sys, m, 1.0));
    close("vx", v[0], 75.398, 0.1);
    close("vy", v[1], -75.398, 0.1);
    close("omega", v[5], 2.0 * PI, 0.1);
}

/// SwerveDriveKinematicsTest.testOffCenterCORRotationAndTranslationForwardKinematics and
/// …WithDeltas (WPILib's pseudoinverse; awr's least squares on the same rows).
#[test]
fn swerve_kinematics_off_center_rotation_and_translation_forward() {
    let sys = model("swerve");
    let m = [
        (23.43, -140.19),
        (23.43, -39.81),
        (54.08, -109.44),
        (54.08, -70.56),
    ];
    let v = twist(&sys, &swerve(&sys, m, 0.0), &swerve(&sys, m, 1.0));
    close("vx", v[0], 0.0, 0.1);
    close("vy", v[1], -33.0, 0.1);
    close("omega", v[5], 1.5, 0.1);
}

// --- MecanumDriveOdometryTest ---

/// MecanumDriveOdometryTest.testMultipleConsecutiveUpdates: unchanged readings, no motion.
#[test]
fn mecanum_odometry_multiple_consecutive_updates() {
    let sys = model("mecanum");
    let mut r = runner(&sys);
    let w = mecanum(&sys, [3.536; 4]);
    r.odometry.set_gyro_heading(0.0);
    r.step(&sys, &w, &w, 0.02, Gyro::Heading(0.0)).unwrap();
    r.step(&sys, &w, &w, 0.02, Gyro::Heading(0.0)).unwrap();
    pose_is(&r, [0.0, 0.0, 0.0], 0.01, 0.01);
}

/// MecanumDriveOdometryTest.testTwoIterations.
#[test]
fn mecanum_odometry_two_iterations() {
    let sys = model("mecanum");
    let mut r = runner(&sys);
    let zero = mecanum(&sys, [0.0; 4]);
    r.odometry.set_gyro_heading(0.0);
    r.step(&sys, &zero, &zero, 0.02, Gyro::Heading(0.0))
        .unwrap();
    let w = mecanum(&sys, [0.3536; 4]);
    r.step(&sys, &zero, &w, 0.1, Gyro::Heading(0.0)).unwrap();
    pose_is(&r, [0.3536, 0.0, 0.0], 0.01, 0.01);
}

/// MecanumDriveOdometryTest.test90degreeTurn: a quarter turn about the point between the
/// left wheels.
#[test]
fn mecanum_odometry_90_degree_turn() {
    let sys = model("mecanum");
    let mut r = runner(&sys);
    let zero = mecanum(&sys, [0.0; 4]);
    r.odometry.set_gyro_heading(0.0);
    r.step(&sys, &zero, &zero, 0.02, Gyro::Heading(0.0))
        .unwrap();
    let w = mecanum(&sys, [-13.328, 39.986, -13.329, 39.986]);
    r.step(&sys, &zero, &w, 1.0, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    pose_is(&r, [8.4855, 8.4855, 90.0], 0.01, 0.01);
}

/// MecanumDriveOdometryTest.testGyroAngleReset.
#[test]
fn mecanum_odometry_gyro_angle_reset() {
    let sys = model("mecanum");
    let mut r = runner(&sys);
    r.odometry.set_gyro_heading(FRAC_PI_2);
    let zero = mecanum(&sys, [0.0; 4]);
    r.step(&sys, &zero, &zero, 0.02, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    let w = mecanum(&sys, [3.536; 4]);
    r.step(&sys, &zero, &w, 0.02, Gyro::Heading(FRAC_PI_2))
        .unwrap();
    let p = r.pose2();
    close("x", p[0], 3.536, 0.1);
    close("y", p[1], 0.0, 0.1);
    close("heading (rad)", p[2], 0.0, 0.1);
}

// --- DifferentialDriveOdometryTest ---

/// DifferentialDriveOdometryTest.testOdometryWithEncoderDistances: the gyro reads 45° at
/// the reset (field heading 0) and 135° after the left wheel stood and the right one went
/// 5π: a quarter circle of radius 5.
#[test]
fn differential_odometry_with_encoder_distances() {
    let sys = model("differential");
    let mut r = runner(&sys);
    r.odometry.set_gyro_heading(45f64.to_radians());
    let zero = q(&sys, &[]);
    let w = q(&sys, &[("wheel_left", 0.0), ("wheel_right", 5.0 * PI)]);
    r.step(&sys, &zero, &w, 1.0, Gyro::Heading(135f64.to_radians()))
        .unwrap();
    pose_is(&r, [5.0, 5.0, 90.0], 1e-9, 1e-9);
}

// --- ChassisVelocitiesTest ---

/// ChassisVelocitiesTest.testDiscretize: the discretized twist, held over 100 steps of
/// 0.01 s and integrated exactly, lands where the target twist points after 1 s.
#[test]
fn chassis_velocities_discretize() {
    let target = [1.0, 0.0, 0.5];
    let (duration, dt) = (1.0, 0.01);
    let v = awr_core::odometry::discretize(target, duration);
    let mut pose = [0.0; 3];
    let mut time = 0.0;
    while time < duration {
        pose = awr_core::odometry::se2_exp(pose, v, dt);
        time += dt;
    }
    close("x", pose[0], target[0] * duration, 1e-9);
    close("y", pose[1], target[1] * duration, 1e-9);
    close("theta", pose[2], target[2] * duration, 1e-9);
}

// --- SwerveDriveKinematicsTest: desaturateWheelSpeeds, through awr's drive layer ---
//
// WPILib's desaturate tests scale arrays of module speeds that no single chassis twist
// gives (front-left 5 and back-left 4 at the same angle and x), so here they stand for a
// controller step's output (`States`): the drive layer's joint velocity saturation — one
// common factor over all joints, WPILib's `desaturateWheelSpeeds` — scales them, with every
// wheel joint's `<limit velocity>` set to WPILib's attainable module speed (the fixture's
// wheels have radius 1, so a wheel rate is a module speed).

/// A controller whose step is WPILib's module states: the steering joints still, the
/// wheel joints at the given speeds (front-left, front-right, back-left, back-right).
struct States(Vec<f64>);

impl awr_core::Controller for States {
    fn step_into(
        &self,
        _: awr_core::Family,
        _: &awr_core::StepInput<'_>,
        out: &mut [f64],
    ) -> Result<awr_core::StepReport, awr_core::ControlError> {
        out.copy_from_slice(&self.0);
        Ok(awr_core::StepReport::default())
    }
}

/// The swerve fixture with every wheel joint's rate limited to `max_module` (m/s).
fn swerve_limited(max_module: f64) -> awr_kin::NumericModel<'static> {
    model_with("swerve", |robot| {
        for j in robot
            .joints
            .iter_mut()
            .filter(|j| j.name.starts_with("wheel_"))
        {
            j.limits.velocity = max_module;
        }
    })
}

/// WPILib's module `speeds` (its order) through a drive layer on the swerve fixture whose
/// wheels are limited to `max_module`, commanded the chassis twist `command` (`[vx, vy,
/// wz]`) under the chassis `limits` (`[translational, rotational]` attainable speeds, on
/// vx, vy and on wz); returns the wheel rates in WPILib's order and the layer's report.
fn desaturate(
    speeds: [f64; 4],
    max_module: f64,
    command: [f64; 3],
    limits: Option<[f64; 2]>,
) -> ([f64; 4], awr_core::DriveReport) {
    use awr_core::{AxisLimits, DriveConfig, DriveLayer, Family, StepInput};
    let sys = swerve_limited(max_module);
    let modules = speeds.map(|s| (s, 0.0));
    let controller = States(swerve(&sys, modules, 1.0));
    let mut config = DriveConfig::new(Family::Steered);
    if let Some([translational, rotational]) = limits {
        let axis = |v| AxisLimits {
            max_velocity: v,
            ..AxisLimits::NONE
        };
        config = config
            .with_axis(0, axis(translational))
            .with_axis(1, axis(translational))
            .with_axis(2, axis(rotational));
    }
    let mut layer = DriveLayer::<8>::new(sys.dims(), config).unwrap();
    layer.command(0.0, &command).unwrap();
    let q = swerve(&sys, [(0.0, 0.0); 4], 0.0);
    let mut out = vec![0.0; sys.dims().joints];
    let report = layer
        .step(
            0.0,
            &controller,
            &sys,
            &StepInput::new(&q, &[], &[]),
            &[],
            &mut [],
            &mut out,
        )
        .unwrap();
    let wheel = |n: &str| {
        let j = (0..out.len())
            .find(|&j| sys.joint_name(j) == format!("wheel_{n}"))
            .unwrap();
        out[j]
    };
    (["fl", "fr", "bl", "br"].map(wheel), report)
}

/// SwerveDriveKinematicsTest.testDesaturate: speeds 5, 6, 4, 7 at most 5.5 → each times
/// 5.5/7 (kEpsilon 1e-9).
#[test]
fn swerve_desaturate() {
    let (w, r) = desaturate([5.0, 6.0, 4.0, 7.0], 5.5, [0.0; 3], None);
    let factor = 5.5 / 7.0;
    for (got, want) in w.iter().zip([5.0, 6.0, 4.0, 7.0]) {
        close("module speed", *got, want * factor, 1e-9);
    }
    close("the layer's velocity scale", r.velocity_scale, factor, 1e-9);
}

/// SwerveDriveKinematicsTest.testDesaturateSmooth: the overload with the desired chassis
/// speeds (WPILib: `toChassisSpeeds` of the states; here awr's model's least-squares twist
/// of the same states) and attainable module 5.5, translational 5.5 and rotational 3.5:
/// the chassis speeds are within the attainable ones, so the result is the plain
/// desaturation's, each speed times 5.5/7 (kEpsilon 1e-9). awr applies the chassis limits
/// per axis to the twist (unchanged here) and the module limit to the joints.
#[test]
fn swerve_desaturate_smooth() {
    let speeds = [5.0, 6.0, 4.0, 7.0];
    let probe = model("swerve");
    let m = speeds.map(|s| (s, 0.0));
    let v = twist(&probe, &swerve(&probe, m, 0.0), &swerve(&probe, m, 1.0));
    let chassis = [v[0], v[1], v[5]];
    let (w, r) = desaturate(speeds, 5.5, chassis, Some([5.5, 3.5]));
    assert!(!r.twist_limited, "{:?} within 5.5 m/s, 3.5 rad/s", r.twist);
    assert_eq!(&r.twist[..3], &chassis);
    let factor = 5.5 / 7.0;
    for (got, want) in w.iter().zip(speeds) {
        close("module speed", *got, want * factor, 1e-9);
    }
}

/// SwerveDriveKinematicsTest.testDesaturateNegativeSpeed: speeds 1, 1, −2, −2 at most 1 →
/// 0.5, 0.5, −1, −1 (kEpsilon 1e-9): the factor comes from the largest magnitude.
#[test]
fn swerve_desaturate_negative_speed() {
    let (w, _) = desaturate([1.0, 1.0, -2.0, -2.0], 1.0, [0.0; 3], None);
    for (got, want) in w.iter().zip([0.5, 0.5, -1.0, -1.0]) {
        close("module speed", *got, want, 1e-9);
    }
}
