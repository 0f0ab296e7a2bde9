//! The drives' PI loops on an actuation-redundant robot: commanded rates no rigid motion
//! realises do not wind the integrals up (only the allowed part of the rate error is
//! integrated), and a drive at its effort limit does not wind up.

use awr_core::ConstraintSystem;
use awr_kin::NumericModel;
use awr_sim::loops::{DriveLoops, fighting_directions};
use awr_sim::{Integrate, Scenario};
use nalgebra::{DMatrix, DVector};
use std::path::Path;

fn swerve() -> awr_model::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/swerve.yaml");
    awr_model::load(&path, &Default::default()).unwrap()
}

fn column(sys: &dyn ConstraintSystem, name: &str) -> usize {
    (0..sys.dims().joints)
        .find(|&j| sys.joint_name(j) == name)
        .unwrap()
}

/// The swerve base (modules at 0, 90, 180 and 270° on a circle) with every wheel steered to
/// roll along the chassis' x axis (so a rigid chassis can only translate along x, its four
/// wheels at one rate), its wheels commanded rates no rigid motion realises (front and rear
/// at 1.0 and 2.0 rad/s, the side wheels at 1.5), on a plant whose chassis and ground realise only the allowed part of what the
/// drives ask (the rates follow `N u` with the drives' 5 ms lag, `N` the projection on the
/// allowed motions). Returns, over the last of 5 s, the largest drive input beyond the
/// command and the largest integral.
fn inconsistent_run(integrate: Integrate) -> (f64, f64) {
    let robot = swerve();
    let model = NumericModel::new(&robot);
    let n = model.dims().joints;
    let mut q = vec![0.0; n];
    for (k, steer) in [0.0, -0.5, -1.0, 0.5].iter().enumerate() {
        q[column(&model, &format!("steer_{}", k + 1))] = steer * std::f64::consts::PI;
    }
    let mut sc = Scenario::paper();
    sc.actuator.integrate = integrate;
    let f = fighting_directions(&model, &q).unwrap();
    assert_eq!(
        f.nrows(),
        3,
        "three fighting directions: the wheels' differences"
    );
    let allowed = DMatrix::identity(n, n) - f.transpose() * &f;
    let mut cmd = vec![0.0; n];
    for (w, rate) in [
        ("wheel_1", 1.0),
        ("wheel_2", 1.5),
        ("wheel_3", 2.0),
        ("wheel_4", 1.5),
    ] {
        cmd[column(&model, w)] = rate;
    }
    let limits = vec![60.0; n];
    let mut loops = DriveLoops::new(&sc, &limits);
    let mut v = vec![0.0; n];
    let (mut beyond, mut integral) = (0.0f64, 0.0f64);
    for k in 0..5000 {
        let u = loops.step(&model, &q, &cmd, &v, &[], &[], 1e-3).unwrap();
        if k >= 4000 {
            beyond = u
                .iter()
                .zip(&cmd)
                .fold(beyond, |a, (u, c)| a.max((u - c).abs()));
            integral = loops
                .integrals()
                .iter()
                .fold(integral, |a, i| a.max(i.abs()));
        }
        let target = &allowed * DVector::from_column_slice(&u);
        for (v, t) in v.iter_mut().zip(target.iter()) {
            *v += (t - *v) * 1e-3 / sc.actuator.tau;
        }
    }
    (beyond, integral)
}

#[test]
fn drives_commanded_inconsistently_on_one_rigid_body_do_not_wind_up() {
    let (beyond_all, integral_all) = inconsistent_run(Integrate::All);
    let (beyond, integral) = inconsistent_run(Integrate::Allowed);
    eprintln!(
        "integrating all: input beyond the command {beyond_all}, integral {integral_all}; \
         the allowed part: {beyond}, {integral}"
    );
    // Integrating all of the error, the fighting part (0.5 rad/s on the front and rear
    // wheels) winds the integrals up until the inputs reach the 60 rad/s rate limit.
    assert!(beyond_all > 50.0, "{beyond_all}");
    // The allowed part only: the inputs stay at the proportional term of the fighting
    // error (K_p · 0.5 = 2.5 rad/s) and the integrals do not grow.
    assert!(beyond < 3.0, "{beyond}");
    assert!(integral < 1e-2, "{integral}");
}

#[test]
fn a_drive_at_its_effort_limit_does_not_wind_up() {
    let robot = swerve();
    let model = NumericModel::new(&robot);
    let n = model.dims().joints;
    let q = vec![0.0; n];
    let w = column(&model, "wheel_1");
    let mut cmd = vec![0.0; n];
    cmd[w] = 1.0;
    // The wheel does not move although its drive gives all it can (+5 N·m of 5 N·m).
    let (v, efforts) = (vec![0.0; n], vec![5.0; n]);
    let mut torque = vec![0.0; n];
    torque[w] = 5.0;
    let integral = |anti_windup: bool, torque: &[f64]| {
        let mut sc = Scenario::paper();
        sc.actuator.integrate = Integrate::All;
        sc.actuator.effort_anti_windup = anti_windup;
        let mut loops = DriveLoops::new(&sc, &vec![60.0; n]);
        for _ in 0..1000 {
            loops
                .step(&model, &q, &cmd, &v, torque, &efforts, 1e-3)
                .unwrap();
        }
        loops.integrals()[w]
    };
    // Held at the effort limit; without the hold it integrates the 1 rad/s error for 1 s.
    assert_eq!(integral(true, &torque), 0.0);
    assert!((integral(false, &torque) - 1.0).abs() < 1e-9);
    // Below the limit it integrates as before.
    torque[w] = 4.0;
    assert!((integral(true, &torque) - 1.0).abs() < 1e-9);
    // At the limit the other way (the error would unwind it): not held.
    torque[w] = -5.0;
    assert!((integral(true, &torque) - 1.0).abs() < 1e-9);
    // Wound up first (1 s below the limit), then at the limit: the integral decays with the
    // integral time K_p / K_i = 0.1 s (back-calculation), e^-10 in 1 s.
    let mut sc = Scenario::paper();
    sc.actuator.effort_anti_windup = true;
    let mut loops = DriveLoops::new(&sc, &vec![60.0; n]);
    for k in 0..2000 {
        torque[w] = if k < 1000 { 4.0 } else { 5.0 };
        loops
            .step(&model, &q, &cmd, &v, &torque, &efforts, 1e-3)
            .unwrap();
        if k == 999 {
            assert!((loops.integrals()[w] - 1.0).abs() < 1e-9);
        }
    }
    assert!(loops.integrals()[w] < 1e-4, "{}", loops.integrals()[w]);
}

#[test]
fn the_integrate_key_is_read_and_checked() {
    let text = awr_sim::PAPER_CIRCLE.replace("  ki: 50.0", "  ki: 50.0\n  integrate: allowed");
    let sc = Scenario::parse("s.yaml", &text).unwrap();
    assert_eq!(sc.actuator.integrate, Integrate::Allowed);
    assert!(!sc.actuator.effort_anti_windup);
    let bad = awr_sim::PAPER_CIRCLE.replace("  ki: 50.0", "  ki: 50.0\n  integrate: some");
    let e = Scenario::parse("s.yaml", &bad).unwrap_err().to_string();
    assert!(e.contains("s.yaml") && e.contains("integrate"), "{e}");
}
