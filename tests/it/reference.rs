//! Scenario references besides the circle (awr-sim's `reference`): the shipped waypoint,
//! lines, figure-eight and trajectory scenarios give rates and second derivatives that are
//! the time derivatives of the pose (central differences), the speed profiles keep their
//! limits at every sample, the kinematic plant tracks each of them with a holonomic robot
//! (ROAMeR, swerve) and a differential drive (Kanayama at its tracking point), trajectory
//! posture columns drive the posture joints, and bad references are errors naming the file,
//! the key and the line (snapshots of the messages).

use crate::common::awr;
use awr_control::GenericController;
use awr_kin::NumericModel;
use awr_sim::{Geometry, HeadingMode, Scenario, simulate};
use std::path::Path;

const SHIPPED: [&str; 4] = [
    "scenarios/waypoints.yaml",
    "scenarios/lines.yaml",
    "scenarios/figure-eight.yaml",
    "scenarios/trajectory.yaml",
];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped scenario, parsed as `awr simulate --scenario` does (relative to the root).
fn shipped(file: &str) -> Scenario {
    let text = std::fs::read_to_string(root().join(file)).unwrap();
    Scenario::parse(root().join(file).to_str().unwrap(), &text).unwrap()
}

fn wrapped(d: f64) -> f64 {
    (d + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
}

/// ξ̇_r and ξ̈_r against central differences of ξ_r and ξ̇_r, for every shipped reference in
/// both heading modes (and the file's heading), at 997 instants across the run (a prime
/// step, off the pieces' ends, which are where the second derivative may jump).
#[test]
fn reference_derivatives_match_finite_differences() {
    for file in SHIPPED {
        let mut sc = shipped(file);
        let mut modes = vec![HeadingMode::Tangent, HeadingMode::Constant];
        if file.contains("trajectory") {
            modes.push(HeadingMode::Given);
        }
        for mode in modes {
            sc.heading.mode = mode;
            sc.heading.value = 0.3;
            let h = 1e-5;
            let (mut worst_rate, mut worst_accel) = (0.0f64, 0.0f64);
            for k in 1..997 {
                let t = sc.duration * k as f64 / 997.0;
                let (a, b, c) = (
                    sc.reference_state(t - h),
                    sc.reference_state(t + h),
                    sc.reference_state(t),
                );
                for i in 0..3 {
                    let mut d = b.pose[i] - a.pose[i];
                    if i == 2 {
                        d = wrapped(d);
                    }
                    worst_rate = worst_rate.max((d / (2.0 * h) - c.rate[i]).abs());
                    let dd = (b.rate[i] - a.rate[i]) / (2.0 * h);
                    worst_accel = worst_accel.max((dd - c.accel[i]).abs());
                }
            }
            assert!(
                worst_rate < 1e-6,
                "{file} {mode:?}: rate error {worst_rate}"
            );
            assert!(
                worst_accel < 1e-5,
                "{file} {mode:?}: acceleration error {worst_accel}"
            );
        }
    }
}

/// The speed profile of the waypoint and lines references, sampled every millisecond:
/// speed ≤ max_speed, the acceleration along the path ≤ max_accel and across it
/// (v²κ on the arcs) ≤ max_lateral_accel; it starts and ends at rest on the first and last
/// waypoint, and reaches the speed limit on the long sides.
#[test]
fn speed_profiles_keep_their_limits_at_every_sample() {
    for (file, v_max, a_max, lat_max, end) in [
        ("scenarios/waypoints.yaml", 0.5, 0.5, 0.3, [-0.5, 1.0]),
        ("scenarios/lines.yaml", 0.4, 0.4, 0.2, [3.3, 1.8]),
    ] {
        let sc = shipped(file);
        let tol = 1e-9;
        let mut fastest = 0.0f64;
        let mut samples = 0;
        for k in 0..=(sc.duration * 1000.0) as usize {
            let r = sc.reference_state(k as f64 * 1e-3);
            let v = [r.rate[0], r.rate[1]];
            let speed = v[0].hypot(v[1]);
            fastest = fastest.max(speed);
            assert!(
                speed <= v_max * (1.0 + tol),
                "{file}: speed {speed} at {k} ms"
            );
            if speed > 1e-9 {
                let along = (r.accel[0] * v[0] + r.accel[1] * v[1]) / speed;
                let across = (v[0] * r.accel[1] - v[1] * r.accel[0]).abs() / speed;
                assert!(
                    along.abs() <= a_max * (1.0 + tol),
                    "{file}: {along} at {k} ms"
                );
                assert!(
                    across <= lat_max * (1.0 + tol),
                    "{file}: {across} at {k} ms"
                );
                samples += 1;
            }
        }
        assert!(samples > 5000, "{file}: {samples} moving samples");
        assert!(
            fastest > v_max * (1.0 - 1e-9),
            "{file}: top speed {fastest}"
        );
        let first = sc.reference_state(0.0);
        assert_eq!(first.rate, [0.0; 3], "{file}: starts at rest");
        let last = sc.reference_state(sc.duration);
        assert_eq!(last.rate, [0.0; 3], "{file}: ends at rest");
        assert!(
            (last.pose[0] - end[0]).hypot(last.pose[1] - end[1]) < 1e-9,
            "{file}: ends at {:?}",
            last.pose
        );
    }
}

/// The lines reference ends where its pieces put it: 1.5 m ahead, a 90° left turn on 0.5 m
/// radius, 1 m, a 90° right turn on 0.3 m, 1 m: (1.5 + 0.5 + 0.3 + 1, 0.5 + 1 + 0.3) facing
/// +x.
#[test]
fn lines_end_where_their_pieces_put_them() {
    let sc = shipped("scenarios/lines.yaml");
    let end = sc.reference_state(sc.duration).pose;
    assert!(
        (end[0] - 3.3).abs() < 1e-12 && (end[1] - 1.8).abs() < 1e-12,
        "{end:?}"
    );
    assert!(wrapped(end[2]).abs() < 1e-12, "{end:?}");
}

fn load(file: &str) -> awr_model::Robot {
    let path = root().join(file);
    let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
    awr_model::load(&path, &o).unwrap()
}

/// Every shipped reference on the kinematic plant (interpreted model, default controller)
/// with the ROAMeR (Scheme I), the swerve base (steered) and the differential drive
/// (Kanayama at its tracking point): the path RMS after the transient is within about 3×
/// what was measured (step 2 ms) (figures in the comments: waypoints, lines, figure-eight, trajectory).
#[test]
fn the_kinematic_plant_tracks_every_reference_kind() {
    let cases: [(&str, [f64; 4]); 3] = [
        // measured 1.86e-4, 1.20e-4, 3.21e-6, 1.20e-4 m
        ("robots/roamer.yaml", [6e-4, 4e-4, 2e-5, 4e-4]),
        // measured 1.19e-3, 1.05e-3, 4.70e-4, 1.68e-4 m: the steered wheels lag where the
        // curvature changes (the steering loop's β̇/k_steer; on a circle it is 8e-8 m)
        ("robots/swerve.urdf", [3e-3, 3e-3, 1.5e-3, 5e-4]),
        // measured 5.24e-5, 5.27e-5, 1.99e-5, 8.54e-5 m
        ("robots/diffdrive.urdf", [2e-4, 2e-4, 1e-4, 3e-4]),
    ];
    let mut bad = Vec::new();
    for (robot_file, bounds) in cases {
        let robot = load(robot_file);
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        let family = awr_sim::default_families(&num)[0];
        let g = Geometry::new(&robot);
        for (file, bound) in SHIPPED.iter().zip(bounds) {
            let mut sc = shipped(file);
            sc.dt = 0.002;
            let run = simulate(&num, &c, &g, &sc, family).unwrap();
            let m = run.summary(sc.transient);
            eprintln!(
                "{robot_file} {file}: path RMS {:.2e} m, max {:.2e} m",
                m.path_rms_m, m.path_max_all_m
            );
            if !(m.path_rms_m < bound && m.path_max_all_m < 0.3) {
                bad.push(format!(
                    "{robot_file} on {file}: path RMS {} m, max {} m",
                    m.path_rms_m, m.path_max_all_m
                ));
            }
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// A trajectory file's posture columns are the ROAMeR's hip references: the hips follow
/// them (Scheme I), and a column that names no posture joint of the robot is refused by
/// `awr simulate` with the file and its header line.
#[test]
fn trajectory_posture_columns_drive_the_posture_joints() {
    let tmp = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,x,y,hip_1,hip_2,hip_3\n");
    for k in 0..=40 {
        let t = 0.1 * k as f64;
        let a = 0.5 * (t * 1.5).sin();
        csv.push_str(&format!("{t},{},{},{a},{},0.2\n", 0.1 * t, 0.05 * t, -a));
    }
    std::fs::write(tmp.path().join("hips.csv"), &csv).unwrap();
    let yaml = std::fs::read_to_string(root().join("scenarios/trajectory.yaml"))
        .unwrap()
        .replace("lane-change.csv", "hips.csv")
        .replace("duration: 14.0", "duration: 4.0")
        .replace("transient: 3.0", "transient: 1.0")
        .replace("mode: tangent", "mode: constant")
        .replace("pose: [-0.1, 0.1, 0.0]", "pose: [0.0, 0.0, 0.0]");
    let file = tmp.path().join("hips.yaml");
    std::fs::write(&file, &yaml).unwrap();
    let sc = Scenario::parse(file.to_str().unwrap(), &yaml).unwrap();
    let robot = load("robots/roamer.yaml");
    let num = NumericModel::new(&robot);
    let c = GenericController::new(&num);
    let run = simulate(
        &num,
        &c,
        &Geometry::new(&robot),
        &sc,
        awr_core::Family::Scheme1,
    )
    .unwrap();
    let hips: Vec<usize> = ["hip_1", "hip_2", "hip_3"]
        .iter()
        .map(|h| run.joint_names.iter().position(|n| n == h).unwrap())
        .collect();
    let last = run.samples.last().unwrap();
    let a = 0.5 * (4.0f64 * 1.5).sin();
    for (h, want) in hips.iter().zip([a, -a, 0.2]) {
        assert!(
            (last.q[*h] - want).abs() < 0.01,
            "{h}: {} vs {want}",
            last.q[*h]
        );
    }
    let m = run.summary(sc.transient);
    assert!(m.hip_rms_rad < 0.01, "hip RMS {}", m.hip_rms_rad);
    // A column that is not a posture joint of the robot.
    std::fs::write(tmp.path().join("hips.csv"), csv.replace("hip_3", "hip_9")).unwrap();
    let r = awr(&[
        "simulate",
        "robots/roamer.yaml",
        "--scheme",
        "1",
        "--scenario",
        file.to_str().unwrap(),
        "--out",
        tmp.path().join("out").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    let shown = tmp.path().join("hips.csv");
    assert!(
        r.stderr.contains(&format!(
            "{}:1: trajectory: column `hip_9` is not a posture joint (this robot's are hip_1, hip_2, hip_3)",
            shown.display()
        )),
        "{}",
        r.stderr
    );
}

/// Bad references: every problem at once, each naming the scenario file and the key's line,
/// or the trajectory file and its row (the messages are snapshots).
#[test]
fn bad_references_are_errors_with_their_lines() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let messages = |name: &str, yaml: &str| -> String {
        let file = dir.join(name);
        std::fs::write(&file, yaml).unwrap();
        let e = Scenario::parse(file.to_str().unwrap(), yaml).unwrap_err();
        e.diagnostics
            .iter()
            .map(ToString::to_string)
            .collect::<Vec<_>>()
            .join("\n")
            .replace(&dir.display().to_string(), "<dir>")
    };
    let waypoints = std::fs::read_to_string(root().join("scenarios/waypoints.yaml")).unwrap();
    // One waypoint, a bad limit and a heading mode that needs a trajectory file.
    let one = waypoints
        .replace(
            "    - [2.0, 0.0]\n    - [2.5, 1.5]\n    - [0.5, 2.0]\n    - [-0.5, 1.0]\n",
            "",
        )
        .replace("max_accel: 0.5 ", "max_accel: -1 ")
        .replace("mode: tangent", "mode: given");
    insta::assert_snapshot!("reference_one_waypoint", messages("one.yaml", &one));
    // A NaN waypoint, a repeated one and a corner that turns back (178°).
    let bad = waypoints
        .replace("- [2.5, 1.5]", "- [.nan, 1.5]")
        .replace("- [0.5, 2.0]", "- [-0.5, 1.0]")
        .replace(
            "- [-0.5, 1.0]\n  corner",
            "- [-0.5, 1.0]\n    - [3.0, 1.0]\n    - [-1.0, 1.1]\n  corner",
        );
    insta::assert_snapshot!("reference_bad_waypoints", messages("bad.yaml", &bad));
    // Both a circle and a reference; a lines segment that is neither kind.
    let lines = std::fs::read_to_string(root().join("scenarios/lines.yaml"))
        .unwrap()
        .replace("{forward: 1.0}", "{forward: 1.0, turn: 1.0}")
        .replace(
            "name: lines",
            "name: lines\npath: {center: [0, 0], radius: 1, angular_speed: 1, start_angle: 0}",
        );
    insta::assert_snapshot!("reference_bad_lines", messages("lines.yaml", &lines));
    // A missing trajectory file.
    let trajectory = std::fs::read_to_string(root().join("scenarios/trajectory.yaml")).unwrap();
    let missing = trajectory.replace("lane-change.csv", "nowhere.csv");
    insta::assert_snapshot!("reference_missing_file", messages("missing.yaml", &missing));
    // Rows out of order, a NaN, a cell that is no number, and no `y` column.
    std::fs::write(
        dir.join("bad.csv"),
        "t,x,why\n0,0,0\n0.5,0.1,NaN\n0.4,0.2,0\n1.0,zero,0\n",
    )
    .unwrap();
    let bad_csv = trajectory.replace("lane-change.csv", "bad.csv");
    insta::assert_snapshot!("reference_bad_csv", messages("csv.yaml", &bad_csv));
    std::fs::write(dir.join("rows.csv"), "t,x,y\n0,0,0\n0,1,0\n2,.,0\n").unwrap();
    let rows = trajectory
        .replace("lane-change.csv", "rows.csv")
        .replace("mode: tangent", "mode: given");
    insta::assert_snapshot!("reference_bad_rows", messages("rows.yaml", &rows));
}

/// `awr simulate ROBOT --scenario FILE` runs a reference on both plants and writes its
/// figures as for a circle (a short figure-eight on the swerve base).
#[test]
fn simulate_runs_a_reference_on_both_plants() {
    let tmp = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/figure-eight.yaml"))
        .unwrap()
        .replace("duration: 24.0", "duration: 0.6")
        .replace("transient: 3.0", "transient: 0.3");
    let sc = tmp.path().join("eight.yaml");
    std::fs::write(&sc, text).unwrap();
    let out = tmp.path().join("out");
    let r = awr(&[
        "simulate",
        "robots/swerve.urdf",
        "--plant",
        "both",
        "--scenario",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["scenario"], "figure-eight");
    assert_eq!(s["plants"], serde_json::json!(["kinematic", "rapier"]));
    assert!(
        out.join("path_steered.svg").exists(),
        "{:?}",
        std::fs::read_dir(&out).unwrap().collect::<Vec<_>>()
    );
}

/// A run shorter than its reference warns, with the time the reference ends; the shipped
/// scenarios are quiet.
#[test]
fn a_run_shorter_than_its_reference_warns() {
    for file in SHIPPED {
        assert_eq!(shipped(file).warnings(), Vec::<String>::new(), "{file}");
    }
    let mut sc = shipped("scenarios/waypoints.yaml");
    sc.duration = 10.0;
    let w = sc.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("the reference ends at t = 16.144 s, after the run's duration 10 s"),
        "{}",
        w[0]
    );
}
