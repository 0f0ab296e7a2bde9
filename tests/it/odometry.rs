//! awr's robust odometry: slip detection, covariance, SE(3) integration (through
//! awr-core's `Odometry` on the WPILib fixtures), and `awr odometry` end to end: a log
//! written by `awr simulate` replayed gives the simulator's own odometry, and a bad log is
//! refused with every problem named by file, line and column.

use crate::common::{awr, read_csv};
use crate::wpilib::model;
use awr_core::{ConstraintSystem, Gyro, GyroMode, OdometryConfig};
use awr_sim::odometry::OdometryRunner;
use std::path::Path;

/// The swerve fixture driving straight ahead, every module at 0°, wheels read `w`.
fn straight(sys: &dyn ConstraintSystem, w: [f64; 4]) -> Vec<f64> {
    let mut q = vec![0.0; sys.dims().joints];
    for (name, v) in ["fl", "fr", "bl", "br"].iter().zip(w) {
        let j = (0..q.len())
            .find(|&j| sys.joint_name(j) == format!("wheel_{name}"))
            .unwrap();
        q[j] = v;
    }
    q
}

fn run(sys: &dyn ConstraintSystem, robust: bool, w: [f64; 4]) -> OdometryRunner {
    let config = OdometryConfig {
        robust,
        ..OdometryConfig::default()
    };
    let mut r = OdometryRunner::new(sys, config, [0.0; 6]);
    let zero = straight(sys, [0.0; 4]);
    r.step(sys, &zero, &straight(sys, w), 1.0, Gyro::None)
        .unwrap();
    r
}

#[test]
fn a_slipping_wheel_is_down_weighted_and_reported() {
    let sys = model("swerve");
    // Three wheels read 5, the front-right one spins to 10 (it slips).
    let w = [5.0, 10.0, 5.0, 5.0];
    let ls = run(&sys, false, w);
    let robust = run(&sys, true, w);
    let (vl, vr) = (ls.last.unwrap().twist, robust.last.unwrap().twist);
    // Least squares spreads the slip: 6.25 forward and a spurious turn.
    assert!((vl[0] - 6.25).abs() < 1e-9, "{vl:?}");
    assert!(vl[5].abs() > 0.01, "{vl:?}");
    assert_eq!(ls.slipped, [false; 4]);
    // Robust: the slipping wheel flagged, the others' motion kept.
    assert_eq!(robust.slipped, [false, true, false, false]);
    assert_eq!(robust.last.unwrap().slipped, 1);
    assert!((vr[0] - 5.0).abs() < 0.1, "{vr:?}");
    assert!(vr[5].abs() < 0.1 * vl[5].abs(), "{vr:?} vs {vl:?}");
    // Consistent wheels: nothing flagged, the exact twist.
    let clean = run(&sys, true, [5.0; 4]);
    assert_eq!(clean.slipped, [false; 4]);
    assert!((clean.last.unwrap().twist[0] - 5.0).abs() < 1e-9);
}

#[test]
fn the_twist_covariance_grows_with_the_residual_and_is_nav_msgs_shaped() {
    let sys = model("swerve");
    let clean = run(&sys, false, [5.0; 4]).last.unwrap();
    let noisy = run(&sys, false, [5.0, 5.2, 4.9, 5.1]).last.unwrap();
    let c = clean.twist_covariance;
    // Planar: vz, wx, wy fixed (zero variance); vx, vy, wz positive, symmetric.
    for i in [2, 3, 4] {
        assert_eq!(c[7 * i], 0.0);
    }
    for i in [0, 1, 5] {
        assert!(c[7 * i] > 0.0, "{i}: {}", c[7 * i]);
        assert!(noisy.twist_covariance[7 * i] > 10.0 * c[7 * i]);
    }
    for i in 0..6 {
        for j in 0..6 {
            let (a, b) = (c[6 * i + j], c[6 * j + i]);
            assert!((a - b).abs() <= 1e-12 * a.abs().max(1e-30), "({i},{j})");
        }
    }
    // Consistent wheels sit at the floor: min_sigma² (AᵀA)⁻¹; four modules along x give
    // vx variance min_sigma²/4.
    let floor = OdometryConfig::default().min_sigma;
    assert!((c[0] - floor * floor / 4.0).abs() < 1e-15, "{}", c[0]);
}

#[test]
fn the_pose_covariance_grows_as_the_robot_drives() {
    let sys = model("swerve");
    let mut r = OdometryRunner::new(&sys, OdometryConfig::default(), [0.0; 6]);
    let mut q0 = straight(&sys, [0.0; 4]);
    let mut last = 0.0;
    for k in 1..=10 {
        let x = k as f64 * 0.1;
        let q1 = straight(&sys, [x, x + 0.01, x, x - 0.01]);
        r.step(&sys, &q0, &q1, 0.1, Gyro::None).unwrap();
        let c = r.odometry.pose_covariance();
        assert!(c[0] > last, "step {k}: var x {} ≤ {last}", c[0]);
        // Heading uncertainty turns into lateral (y) uncertainty while driving along x.
        assert!(c[7] > 0.0 && c[35] > 0.0);
        last = c[0];
        q0 = q1;
    }
}

#[test]
fn a_fused_gyro_pulls_the_heading_towards_it_and_a_replacing_one_sets_it() {
    let sys = model("differential");
    let wheels = |l: f64, r: f64| {
        (0..sys.dims().joints)
            .map(|j| {
                if sys.joint_name(j) == "wheel_left" {
                    l
                } else {
                    r
                }
            })
            .collect::<Vec<f64>>()
    };
    let yaw = |gyro: GyroMode, reading: Gyro| {
        let config = OdometryConfig {
            gyro,
            ..OdometryConfig::default()
        };
        let mut r = OdometryRunner::new(&sys, config, [0.0; 6]);
        r.step(&sys, &wheels(0.0, 0.0), &wheels(0.97, 1.03), 0.1, reading)
            .unwrap();
        r.pose2()[2]
    };
    // Wheels alone: (1.03 − 0.97)/0.6 = 0.1 rad.
    let wheels_only = yaw(GyroMode::Replace, Gyro::None);
    assert!((wheels_only - 0.1).abs() < 1e-9, "{wheels_only}");
    // The IMU says 0.5 rad/s over 0.1 s: replaced → 0.05 rad exactly.
    let replaced = yaw(GyroMode::Replace, Gyro::YawRate(0.5));
    assert!((replaced - 0.05).abs() < 1e-12, "{replaced}");
    // Fused with a very good IMU: close to it; with a poor one: close to the wheels.
    let good = yaw(GyroMode::Fuse { sigma: 1e-6 }, Gyro::YawRate(0.5));
    let poor = yaw(GyroMode::Fuse { sigma: 1e3 }, Gyro::YawRate(0.5));
    assert!((good - 0.05).abs() < 1e-3, "{good}");
    assert!((poor - 0.1).abs() < 1e-3, "{poor}");
}

#[test]
fn se3_integration_matches_se2_for_a_planar_twist_and_rotates_about_the_body_axis() {
    use awr_core::odometry::{from_rpy, rpy, se2_exp, se3_exp};
    let start = [0.3, -0.2, 0.7];
    let v = [1.0, 0.4, 0.9];
    let planar = se2_exp(start, v, 0.8);
    let (r, p) = se3_exp(
        from_rpy([0.0, 0.0, start[2]]),
        [start[0], start[1], 0.0],
        [v[0], v[1], 0.0, 0.0, 0.0, v[2]],
        0.8,
    );
    assert!((p[0] - planar[0]).abs() < 1e-12 && (p[1] - planar[1]).abs() < 1e-12);
    assert!((rpy(&r)[2] - planar[2]).abs() < 1e-12 && p[2].abs() < 1e-15);
    // Rolling about body x at 1 rad/s for 0.5 s while moving along body y at 1 m/s: an arc
    // in the y-z plane of radius 1.
    let (r, p) = se3_exp(
        from_rpy([0.0; 3]),
        [0.0; 3],
        [0.0, 1.0, 0.0, 1.0, 0.0, 0.0],
        0.5,
    );
    assert!((rpy(&r)[0] - 0.5).abs() < 1e-12);
    assert!((p[1] - 0.5f64.sin()).abs() < 1e-12);
    assert!((p[2] - (1.0 - 0.5f64.cos())).abs() < 1e-12);
}

/// The paper scenario cut short, as a file in `dir`.
fn short_paper(dir: &Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-circle.yaml"),
    )
    .unwrap()
    .replace("duration: 7.0", "duration: 0.6")
    .replace("transient: 2.0", "transient: 0.3");
    let p = dir.join("short.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

/// `awr simulate` of the ROAMeR, Scheme I, on scenario `sc`, into `out`.
fn roamer_scheme1(sc: &Path, out: &Path) -> crate::common::Run {
    awr(&[
        "simulate",
        "robots/roamer.yaml",
        "--scheme",
        "1",
        "--scenario",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn a_log_written_by_simulate_replays_to_the_simulators_odometry() {
    let tmp = tempfile::tempdir().unwrap();
    let sc = short_paper(tmp.path());
    let out = tmp.path().join("sim");
    let r = roamer_scheme1(&sc, &out);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("robust odometry (slip detection) drift"),
        "{}",
        r.stdout
    );
    let (header, rows) = read_csv(&out.join("scheme1.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    // The encoder log: t and every q_<joint>, renamed to the joint.
    let joints: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("q_"))
        .collect();
    let mut log = String::from("t");
    for &c in &joints {
        log.push(',');
        log.push_str(&header[c][2..]);
    }
    log.push('\n');
    for row in &rows {
        log.push_str(&row[col("t")]);
        for &c in &joints {
            log.push(',');
            log.push_str(&row[c]);
        }
        log.push('\n');
    }
    let enc = tmp.path().join("encoders.csv");
    std::fs::write(&enc, log).unwrap();
    let poses = tmp.path().join("poses.csv");
    let r = awr(&[
        "odometry",
        "robots/roamer.yaml",
        "--encoders",
        enc.to_str().unwrap(),
        "-o",
        poses.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let (ph, prows) = read_csv(&poses);
    assert_eq!(
        ph[..13],
        [
            "t",
            "x",
            "y",
            "z",
            "roll",
            "pitch",
            "yaw",
            "var_x",
            "var_y",
            "var_z",
            "var_roll",
            "var_pitch",
            "var_yaw"
        ]
    );
    assert!(ph[13..].iter().all(|h| h.starts_with("slip_")), "{ph:?}");
    assert_eq!(prows.len(), rows.len());
    let f = |s: &str| s.parse::<f64>().unwrap();
    let mut moved: f64 = 0.0;
    for (p, s) in prows.iter().zip(&rows) {
        let (x, y, yaw) = (f(&p[1]), f(&p[2]), f(&p[6]));
        let (sx, sy, spsi) = (
            f(&s[col("robust_odo_x")]),
            f(&s[col("robust_odo_y")]),
            f(&s[col("robust_odo_psi")]),
        );
        // The CSV keeps 10 significant digits of q: the replay agrees to micrometres.
        assert!(
            (x - sx).abs() < 1e-6 && (y - sy).abs() < 1e-6,
            "t {}: {x},{y} vs {sx},{sy}",
            p[0]
        );
        assert!((yaw - spsi).abs() < 1e-6, "t {}", p[0]);
        moved = moved.max(x.hypot(y));
    }
    assert!(moved > 0.1, "the run moved {moved} m");
}

#[test]
fn a_bad_log_is_refused_with_every_problem_named() {
    let tmp = tempfile::tempdir().unwrap();
    let enc = tmp.path().join("bad.csv");
    // `wheel_right` missing, an unknown column, a NaN, time going back.
    std::fs::write(
        &enc,
        "t,wheel_left,speed\n0.0,0.0,1\n0.1,NaN,1\n0.05,0.2,1\n",
    )
    .unwrap();
    let r = awr(&[
        "odometry",
        "tests/fixtures/wpilib/differential.yaml",
        "--encoders",
        enc.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stdout);
    let e = &r.stderr;
    let file = enc.to_str().unwrap();
    assert!(
        e.contains(&format!("{file}:1: column `speed`: unknown column")),
        "{e}"
    );
    assert!(
        e.contains(&format!("{file}:1: column `wheel_right`: missing")),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "{file}:3: column `wheel_left`: `NaN` is not a finite number"
        )),
        "{e}"
    );
    assert!(
        e.contains(&format!(
            "{file}:4: column `t`: time 0.05 s does not increase"
        )),
        "{e}"
    );
    assert!(e.contains("4 errors"), "{e}");
    assert!(r.stdout.is_empty(), "no poses from a bad log: {}", r.stdout);
    // A gyro column named but absent, and an unknown measured joint.
    std::fs::write(&enc, "t,wheel_left,wheel_right\n0,0,0\n0.1,0.1,0.1\n").unwrap();
    let r = awr(&[
        "odometry",
        "tests/fixtures/wpilib/differential.yaml",
        "--encoders",
        enc.to_str().unwrap(),
        "--gyro",
        "imu_yaw_rate",
        "--joints",
        "wheel_left,caster",
    ]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("column `imu_yaw_rate`: missing"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains("joint `caster`: not a joint"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_good_log_with_a_gyro_gives_the_wpilib_quarter_circle() {
    // DifferentialDriveOdometryTest.testOdometryWithEncoderDistances through the CLI: the
    // gyro heading column, 45° at the start and 135° at the end.
    let tmp = tempfile::tempdir().unwrap();
    let enc = tmp.path().join("log.csv");
    let (h0, h1) = (45f64.to_radians(), 135f64.to_radians());
    std::fs::write(
        &enc,
        format!(
            "t,wheel_left,wheel_right,heading\n0,0,0,{h0}\n1,0,{},{h1}\n",
            5.0 * std::f64::consts::PI
        ),
    )
    .unwrap();
    let r = awr(&[
        "odometry",
        "tests/fixtures/wpilib/differential.yaml",
        "--encoders",
        enc.to_str().unwrap(),
        "--gyro",
        "heading",
        "--gyro-heading",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let last: Vec<f64> = r
        .stdout
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(
        (last[1] - 5.0).abs() < 1e-9 && (last[2] - 5.0).abs() < 1e-9,
        "{last:?}"
    );
    assert!(
        (last[6] - std::f64::consts::FRAC_PI_2).abs() < 1e-9,
        "{last:?}"
    );
}

#[test]
fn awr_odometry_reports_the_slipping_wheel_per_row_and_min_sigma_sets_the_floor() {
    // The swerve fixture straight ahead; the front-right wheel spins twice as far.
    let tmp = tempfile::tempdir().unwrap();
    let enc = tmp.path().join("log.csv");
    std::fs::write(
        &enc,
        "t,steer_fl,wheel_fl,steer_fr,wheel_fr,steer_bl,wheel_bl,steer_br,wheel_br\n0,0,0,0,0,0,0,0,0\n1,0,5,0,10,0,5,0,5\n",
    )
    .unwrap();
    let slip_flags = |extra: &[&str]| -> Vec<String> {
        let mut args = vec![
            "odometry",
            "tests/fixtures/wpilib/swerve.yaml",
            "--encoders",
            enc.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let r = awr(&args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let header: Vec<&str> = r.stdout.lines().next().unwrap().split(',').collect();
        assert_eq!(
            header[13..],
            [
                "slip_wheel_fl",
                "slip_wheel_fr",
                "slip_wheel_bl",
                "slip_wheel_br"
            ]
        );
        let last = r.stdout.lines().last().unwrap();
        last.split(',').skip(13).map(String::from).collect()
    };
    assert_eq!(slip_flags(&[]), ["0", "1", "0", "0"]);
    // A floor above the slip (5 m/s) flags nothing; plain least squares never flags.
    assert_eq!(slip_flags(&["--min-sigma", "100"]), ["0"; 4]);
    assert_eq!(slip_flags(&["--least-squares"]), ["0"; 4]);
    let r = awr(&[
        "odometry",
        "tests/fixtures/wpilib/swerve.yaml",
        "--encoders",
        enc.to_str().unwrap(),
        "--min-sigma",
        "0",
    ]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("--min-sigma 0"), "{}", r.stderr);
}

#[test]
fn a_scenario_gyro_gives_the_robust_odometry_its_heading_and_nothing_else() {
    let tmp = tempfile::tempdir().unwrap();
    let plain = short_paper(tmp.path());
    // A gyro with a bias of 0.05 rad/s and no noise: the robust odometry's heading drifts by
    // the bias times the time; the least-squares odometry (no gyro) does not change.
    let biased = tmp.path().join("gyro.yaml");
    let text = std::fs::read_to_string(&plain).unwrap();
    std::fs::write(&biased, format!("{text}\ngyro:\n  bias: 0.05\n")).unwrap();
    let run = |sc: &Path, name: &str| {
        let out = tmp.path().join(name);
        let r = roamer_scheme1(sc, &out);
        assert_eq!(r.code, 0, "{}", r.stderr);
        read_csv(&out.join("scheme1.csv"))
    };
    let (header, without) = run(&plain, "plain");
    let (_, with) = run(&biased, "gyro");
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let f = |s: &str| s.parse::<f64>().unwrap();
    let (last0, last1) = (without.last().unwrap(), with.last().unwrap());
    let t = f(&last1[col("t")]);
    let heading_drift = |row: &Vec<String>| f(&row[col("robust_odo_psi")]) - f(&row[col("psi")]);
    // Without the gyro the kinematic plant's odometry drifts micro-radians.
    assert!(
        heading_drift(last0).abs() < 1e-4,
        "{}",
        heading_drift(last0)
    );
    // With it, the bias over the run (the first sample has no increment).
    let expected = 0.05 * t;
    assert!(
        (heading_drift(last1) - expected).abs() < 0.02 * expected,
        "{} vs {expected}",
        heading_drift(last1)
    );
    for name in ["odo_x", "odo_y", "odo_psi", "x", "y", "psi"] {
        assert_eq!(last0[col(name)], last1[col(name)], "{name}");
    }
}
