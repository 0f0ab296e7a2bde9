//! The paper's experiment end to end: both schemes reach the README's numbers, generated and
//! interpreted models give the same trajectory, ideal actuators do not slip, the support
//! triangle spans the paper's range, and the outputs are valid (SVG parses, CSV columns).

use crate::common::awr;
use awr_control::GenericController;
use awr_core::Family;
use awr_kin::NumericModel;
use awr_sim::{ActuatorModel, Geometry, Run, Scenario, simulate};
use std::path::Path;

/// `awr simulate ROBOT --scheme S --scenario FILE --out DIR`.
fn simulate_cli(robot: &str, scheme: &str, scenario: &Path, out: &Path) -> crate::common::Run {
    awr(&[
        "simulate",
        robot,
        "--scheme",
        scheme,
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn roamer() -> awr_model::Robot {
    awr_model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/roamer.yaml"),
        &Default::default(),
    )
    .unwrap()
}

fn run(sc: &Scenario, scheme: Family, generated: bool) -> Run {
    let robot = roamer();
    let g = Geometry::new(&robot);
    if generated {
        let r = awr_robots::roamer_yaml::Roamer::default();
        simulate(&r, &r, &g, sc, scheme).unwrap()
    } else {
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        simulate(&num, &c, &g, sc, scheme).unwrap()
    }
}

/// The paper's targets are path < 1 mm, heading < 1 mrad, hips < 0.01 rad; the bounds here
/// are 3–6× the README's figures (measured: path 0.0347 / 0.0338 mm, heading 0.0668 /
/// 0.0661 mrad, hips 1.73e-5 / 4.86e-3 rad, slip after the transient 1.10e-3 / 1.09e-3 m/s
/// for Scheme I / II), so a regression far inside the targets still fails.
#[test]
fn both_schemes_reach_the_targets_on_the_paper_scenario() {
    let sc = Scenario::paper();
    for (scheme, hip_max) in [(Family::Scheme1, 1e-4), (Family::Scheme2, 0.01)] {
        let m = run(&sc, scheme, true).summary(sc.transient);
        assert!(m.path_rms_m < 2e-4, "{scheme:?}: path RMS {}", m.path_rms_m);
        assert!(
            m.heading_rms_rad < 3e-4,
            "{scheme:?}: heading RMS {}",
            m.heading_rms_rad
        );
        assert!(
            m.hip_rms_rad < hip_max,
            "{scheme:?}: hip RMS {}",
            m.hip_rms_rad
        );
        // The paper's support triangle: ≈0.87 m with the legs stretched, ≈0.43 m folded
        // (exactly (l0 + l1)√3 = 0.866 and √3·√(l0² + l1² − l0 l1) = 0.458 here).
        assert!(
            (m.triangle_side_max_m - 0.866).abs() < 0.01,
            "{}",
            m.triangle_side_max_m
        );
        assert!(
            (m.triangle_side_min_m - 0.458).abs() < 0.01,
            "{}",
            m.triangle_side_min_m
        );
        assert!(
            m.slip_max_after_transient < 5e-3,
            "{}",
            m.slip_max_after_transient
        );
    }
}

#[test]
fn generated_and_interpreted_models_give_the_same_trajectory() {
    let mut sc = Scenario::paper();
    sc.duration = 3.0;
    for scheme in [Family::Scheme1, Family::Scheme2] {
        let (a, b) = (run(&sc, scheme, true), run(&sc, scheme, false));
        assert_eq!(a.samples.len(), b.samples.len());
        let worst = a
            .samples
            .iter()
            .zip(&b.samples)
            .map(|(x, y)| {
                awr_approx::max_abs_diff(&x.pose, &y.pose).max(awr_approx::max_abs_diff(&x.q, &y.q))
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-9, "{scheme:?}: {worst}");
    }
}

#[test]
fn ideal_actuators_do_not_slip() {
    let mut sc = Scenario::paper();
    sc.actuator.model = ActuatorModel::Ideal;
    for scheme in [Family::Scheme1, Family::Scheme2] {
        let m = run(&sc, scheme, true).summary(sc.transient);
        assert!(m.slip_max < 1e-10, "{scheme:?}: {}", m.slip_max);
        assert!(m.path_rms_m < 1e-3);
    }
}

#[test]
fn wheel_radius_error_and_noise_are_tolerated() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("awr-sim-robust");
    let scenario = out.with_extension("yaml");
    let text = awr_sim::PAPER_CIRCLE
        .replace("wheel_radius_error: 0.0", "wheel_radius_error: 0.02")
        .replace("pose_sigma: 0.0", "pose_sigma: 0.0005");
    std::fs::write(&scenario, text).unwrap();
    let r = awr(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--scheme",
        "1",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let path = s["scheme1"]["path_rms_m"].as_f64().unwrap();
    assert!(path < 0.01, "{path}");
    // The plant's larger wheels make the commanded rates inconsistent with the true motion.
    assert!(s["scheme1"]["slip_max_after_transient"].as_f64().unwrap() > 1e-6);
}

/// The JSON data of an animation page.
fn animation_data(html: &str) -> serde_json::Value {
    let start = html
        .find(r#"<script id="data" type="application/json">"#)
        .unwrap();
    let body = &html[start..];
    let data = &body[body.find('>').unwrap() + 1..body.find("</script>").unwrap()];
    serde_json::from_str(data).unwrap()
}

/// A parsed SVG file with at least `min` drawn elements, and its text.
fn svg(path: &Path, min: usize) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let drawn = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") || n.has_tag_name("path") || n.has_tag_name("line"))
        .count();
    assert!(drawn >= min, "{path:?}: {drawn} elements");
    text
}

/// The paper scenario cut to `duration` s (transient half of it), as a file in `dir`.
fn short_paper(dir: &Path, duration: &str, transient: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-circle.yaml"),
    )
    .unwrap()
    .replace("duration: 7.0", &format!("duration: {duration}"))
    .replace("transient: 2.0", &format!("transient: {transient}"));
    let p = dir.join("short.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn simulate_writes_valid_outputs() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("awr-sim-out");
    let r = awr(&["simulate", "--out", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("scheme1")
            && r.stdout.contains("scheme2")
            && r.stdout.contains("generated model"),
        "{}",
        r.stdout
    );
    for f in [
        "path_scheme1.svg",
        "path_scheme2.svg",
        "posture_errors.svg",
        "errors.svg",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(
            doc.descendants()
                .filter(|n| n.has_tag_name("polyline")
                    || n.has_tag_name("path")
                    || n.has_tag_name("line"))
                .count()
                > 10,
            "{f}"
        );
    }
    // The animation page: static (no network), its data one JSON document, 0–7 s every 20 ms.
    let html = std::fs::read_to_string(out.join("animation.html")).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "no network"
    );
    let v = animation_data(&html);
    let views = v["views"].as_array().unwrap();
    assert_eq!(views.len(), 2);
    assert_eq!(views[0]["layers"].as_array().unwrap().len(), 1);
    assert_eq!(views[0]["layers"][0]["plant"], "kinematic");
    let frames = |i: usize| &views[i]["layers"][0]["frames"];
    assert_eq!(frames(0).as_array().unwrap().len(), 351);
    assert_eq!(frames(1)[350]["t"].as_f64(), Some(7.0));
    let (header, rows) = crate::common::read_csv(&out.join("scheme1.csv"));
    let joints = [
        "hip_1", "steer_1", "wheel_1", "hip_2", "steer_2", "wheel_2", "hip_3", "steer_3", "wheel_3",
    ];
    let mut expect: Vec<String> = [
        "t",
        "x",
        "y",
        "psi",
        "x_ref",
        "y_ref",
        "psi_ref",
        "path_error",
        "heading_error",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for p in ["q_", "qdot_", "qdot_cmd_"] {
        expect.extend(joints.iter().map(|j| format!("{p}{j}")));
    }
    expect.extend(
        [
            "posture_error_hip_1",
            "posture_error_hip_2",
            "posture_error_hip_3",
            "slip",
            "residual",
            "odo_x",
            "odo_y",
            "odo_psi",
            "odo_drift",
            "odo_heading_drift",
            "odo_drift_after_transient",
            "odo_heading_drift_after_transient",
            "side_1",
            "side_2",
            "side_3",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    expect.extend(
        [
            "contact_side_1",
            "contact_side_2",
            "contact_side_3",
            "damped",
            "scaled",
            "robust_odo_x",
            "robust_odo_y",
            "robust_odo_psi",
            "robust_odo_drift",
            "robust_odo_heading_drift",
            "robust_odo_drift_after_transient",
            "robust_odo_heading_drift_after_transient",
            "slipped_wheels",
            "robust_odo_var_x",
            "robust_odo_var_y",
            "robust_odo_var_psi",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    assert_eq!(header, expect);
    assert_eq!(rows.len(), 7001);
    assert!(rows.iter().all(|r| r.len() == expect.len()));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for scheme in ["scheme1", "scheme2"] {
        for key in [
            "path_rms_m",
            "heading_rms_rad",
            "hip_rms_rad",
            "slip_max",
            "triangle_side_min_m",
            "triangle_side_max_m",
        ] {
            assert!(s[scheme][key].is_number(), "{scheme}.{key}");
        }
    }
}

#[test]
fn simulate_any_robot_file_and_refuse_what_cannot_work() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("awr-sim-any");
    // The URDF ROAMeR, interpreted (its overlay names the posture joints), on a short run.
    let scenario = out.with_extension("yaml");
    std::fs::write(
        &scenario,
        awr_sim::PAPER_CIRCLE
            .replace("duration: 7.0", "duration: 0.5")
            .replace("transient: 2.0", "transient: 0.2"),
    )
    .unwrap();
    let r = awr(&[
        "simulate",
        "robots/roamer.urdf",
        "--interpreted",
        "--scheme",
        "2",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("interpreted model"));
    // A diff drive cannot run Scheme II (a clear error, exit 1); a rover runs the
    // rough-ground scenario with both of its controllers.
    let d = awr(&[
        "simulate",
        "robots/diffdrive.urdf",
        "--scheme",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(d.code, 1);
    assert!(
        d.stderr.contains("Scheme II does not apply"),
        "{}",
        d.stderr
    );
    let s = awr(&[
        "simulate",
        "robots/rocker_bogie.urdf",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(s.code, 0, "{}", s.stderr);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["scenario"], "rover-terrain");
    assert!(
        summary["naive"]["slip_rms_mps"].is_number()
            && summary["spatial"]["slip_rms_mps"].is_number()
    );
    assert!(
        summary["slip_ratio_naive_over_spatial"].as_f64().unwrap() >= 10.0,
        "{summary}"
    );
    roxmltree::Document::parse(&std::fs::read_to_string(out.join("rover_side.svg")).unwrap())
        .unwrap();
    assert_eq!(summary["plant"], "kinematic");
    // The same outputs on rapier (a short run: 0.3 s after the 0.5 s settling).
    let short = out.with_extension("rover.yaml");
    std::fs::write(
        &short,
        awr_sim::rover::ROVER_TERRAIN
            .replace("duration: 16.0", "duration: 0.3")
            .replace("transient: 0.5", "transient: 0.1"),
    )
    .unwrap();
    let rapier_out = out.with_extension("rapier");
    let r = awr(&[
        "simulate",
        "robots/rocker_bogie.urdf",
        "--plant",
        "rapier",
        "--scenario",
        short.to_str().unwrap(),
        "--out",
        rapier_out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("rapier plant"), "{}", r.stdout);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(rapier_out.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["plant"], "rapier");
    assert!(
        summary["spatial"]["gap_max_m"].as_f64().unwrap() < 5e-3,
        "{summary}"
    );
    for f in [
        "naive.csv",
        "spatial.csv",
        "rover_side.svg",
        "rover_slip.svg",
    ] {
        assert!(rapier_out.join(f).exists(), "{f}");
    }
    // Without its overlay the URDF ROAMeR has no posture joints: Scheme II still runs (Z = 0)
    // and no (empty) posture plot is drawn; Scheme I needs a square Q_C and says so.
    let bare = out.with_extension("urdf");
    std::fs::copy("robots/roamer.urdf", &bare).unwrap();
    let bare_out = out.with_extension("bare");
    let b = simulate_cli(bare.to_str().unwrap(), "2", &scenario, &bare_out);
    assert_eq!(b.code, 0, "{}", b.stderr);
    assert!(!bare_out.join("posture_errors.svg").exists());
    assert!(bare_out.join("errors.svg").exists());
    let b1 = simulate_cli(bare.to_str().unwrap(), "1", &scenario, &out);
    assert_eq!(b1.code, 1);
    assert!(b1.stderr.contains("Q_C must be square"), "{}", b1.stderr);
    // A scenario whose transient outlasts the run is refused, naming the file.
    std::fs::write(
        &scenario,
        awr_sim::PAPER_CIRCLE.replace("duration: 7.0", "duration: 1.0"),
    )
    .unwrap();
    let t = awr(&[
        "simulate",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(t.code, 1);
    assert!(
        t.stderr.contains(scenario.to_str().unwrap()) && t.stderr.contains("transient"),
        "{}",
        t.stderr
    );
}

#[test]
fn simulate_on_the_rapier_plant() {
    // A short paper run on rapier, chosen by the scenario file and by --plant.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-sim-rapier");
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-circle.yaml"),
    )
    .unwrap()
    .replace("duration: 7.0", "duration: 0.4")
    .replace("transient: 2.0", "transient: 0.2");
    let sc = dir.join("short.yaml");
    std::fs::write(
        &sc,
        format!("{text}\nplant: rapier\nphysics: {{ mu: 0.9 }}\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let r = simulate_cli("robots/roamer.yaml", "1", &sc, &out);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("rapier plant"), "{}", r.stdout);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["plant"], "rapier");
    for key in [
        "slip_max_after_transient",
        "slip_rms_mps",
        "residual_max_after_transient",
        "torque_max_nm",
        "fight_rms_nm",
    ] {
        assert!(s["scheme1"][key].as_f64().unwrap() > 0.0, "{key}: {s}");
    }
    // --plant overrides the file; a bad physics key is refused, naming it.
    let r = awr(&[
        "simulate",
        "--scheme",
        "1",
        "--plant",
        "kinematic",
        "--scenario",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["plant"], "kinematic");
    std::fs::write(&sc, format!("{text}\nphysics: {{ mu: -1 }}\n")).unwrap();
    let r = simulate_cli("robots/roamer.yaml", "1", &sc, &out);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("physics.mu"), "{}", r.stderr);
}

/// Every robot awr can control simulates with its default controller on its default
/// scenario, after the transient, within bounds of about 5× what it measured (path RMS,
/// heading RMS, slip residual max; the figures in the comments, kinematic plant, interpreted
/// model; docs/simulation.md has the table). Slips at rounding level (1e-16) are bounded by
/// 1e-12. The skid-steer's slip is reported instead, and must be what its controller
/// expected. The interpreted model and the generic controllers, so this checks the
/// derivation-driven path end to end.
#[test]
fn every_robot_meets_the_targets_with_its_default_controller() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // (file, default family, path RMS m, heading RMS rad, slip max m/s after the transient)
    let cases: [(&str, &str, f64, f64, f64); 11] = [
        // measured 3.88e-6 m, 1.86e-5 rad, 5.07e-7 m/s
        ("robots/diffdrive.urdf", "inverse", 2e-5, 1e-4, 3e-6),
        // 2.27e-5, 2.59e-4, 1.52e-4
        ("robots/tricycle.urdf", "steered", 1e-4, 1.5e-3, 1e-3),
        // 8.22e-8, 7.90e-8, 1.75e-7
        ("robots/swerve.urdf", "steered", 5e-7, 5e-7, 1e-6),
        // 8.31e-8, 8.06e-8, 1.69e-7
        ("robots/swerve.yaml", "steered", 5e-7, 5e-7, 1e-6),
        // 3.49e-6, 5.2e-19, 3.3e-16
        ("robots/mecanum.yaml", "scheme1", 2e-5, 1e-12, 1e-12),
        // 3.47e-5, 6.68e-5, 1.096e-3 (the casters' reconfiguration through 5 ms drive
        // lags: the README's 1.1e-3 m/s, bounded as the README states it)
        ("robots/roamer.yaml", "scheme1", 2e-4, 3e-4, 1.2e-3),
        // 4.16e-6, 1.16e-5, 2.0e-16
        (
            "tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf",
            "inverse",
            2e-5,
            1e-4,
            1e-12,
        ),
        // 1.88e-2, 2.43e-3, slip reported (0.30 m/s)
        (
            "tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf",
            "inverse",
            0.06,
            0.015,
            f64::INFINITY,
        ),
        // 5.33e-6, 1.32e-5, 1.75e-5
        (
            "tests/fixtures/real-urdf/racecar_ackermann_pybullet.urdf",
            "steered",
            3e-5,
            1e-4,
            1e-4,
        ),
        // 7.40e-8, 7.95e-8, 1.67e-7
        (
            "tests/fixtures/real-urdf/neobotix_mpo700_steered_modules.urdf",
            "steered",
            5e-7,
            5e-7,
            1e-6,
        ),
        // 8.20e-8, 7.78e-8, 2.18e-7
        (
            "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
            "steered",
            5e-7,
            5e-7,
            1.5e-6,
        ),
    ];
    for (source, family, path_max, heading_max, slip_max) in cases {
        let path = root.join(source);
        let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
        let robot = awr_model::load(&path, &o).unwrap();
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        let families = awr_sim::default_families(&num);
        assert_eq!(families[0].name(), family, "{source}: default family");
        let sc = awr_sim::default_scenario(&robot, &num, families[0]).unwrap();
        let g = Geometry::new(&robot);
        let run = simulate(&num, &c, &g, &sc, families[0]).unwrap();
        let m = run.summary(sc.transient);
        let skid = source.contains("husky");
        assert!(
            m.path_rms_m < path_max,
            "{source}: path RMS {}",
            m.path_rms_m
        );
        assert!(
            m.heading_rms_rad < heading_max,
            "{source}: heading RMS {}",
            m.heading_rms_rad
        );
        if skid {
            assert!(
                m.slip_rms_mps > 1e-3,
                "{source}: a turning skid-steer slips"
            );
            assert!(
                m.expected_slip_max_after_transient > 1e-3,
                "{source}: and says so"
            );
        } else {
            assert!(
                m.slip_max_after_transient < slip_max,
                "{source}: slip {}",
                m.slip_max_after_transient
            );
        }
        // A nonholonomic robot is tracked at a point; a steered or omnidirectional one not.
        let tracked = source.contains("diffdrive")
            || source.contains("tricycle")
            || skid
            || source.contains("racecar");
        assert_eq!(run.tracking.is_some(), tracked, "{source}: tracking point");
    }
}

/// A robot whose fixed wheels forbid sideways motion cannot hold a constant heading on a
/// circle: the simulator says so instead of tracking an infeasible reference.
#[test]
fn infeasible_heading_is_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let robot = awr_model::load(&root.join("robots/diffdrive.urdf"), &Default::default()).unwrap();
    let num = NumericModel::new(&robot);
    let c = GenericController::new(&num);
    let sc = Scenario::circle(1.0, 0.3, false);
    let e = simulate(&num, &c, &Geometry::new(&robot), &sc, Family::Inverse).unwrap_err();
    assert!(e.to_string().contains("heading: {mode: tangent"), "{e}");
}

/// An omni base whose axles are all parallel allows sideways motion its wheels cannot
/// drive: `undrivable_twists` counts it (awr-analyze's actuation section names it) and
/// `awr simulate` warns; a mecanum base and a diff drive (whose castor is passive) have none.
#[test]
fn undrivable_chassis_motions_are_counted_and_warned_about() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (source, want) in [
        ("tests/fixtures/analyze/omni_parallel.yaml", 1),
        ("robots/mecanum.yaml", 0),
        ("robots/diffdrive.urdf", 0),
        ("robots/roamer.yaml", 0),
    ] {
        let robot = awr_model::load(&root.join(source), &Default::default()).unwrap();
        let num = NumericModel::new(&robot);
        let q = vec![0.0; awr_core::ConstraintSystem::dims(&num).joints];
        assert_eq!(
            awr_sim::undrivable_twists(&robot, &num, &q),
            want,
            "{source}"
        );
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("awr-undrivable");
    let r = awr(&[
        "simulate",
        "tests/fixtures/analyze/omni_parallel.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("cannot produce 1 of the chassis motions"),
        "{}",
        r.stderr
    );
}

#[test]
fn plant_both_overlays_the_kinematic_and_the_rapier_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-sim-both");
    std::fs::create_dir_all(&dir).unwrap();
    let sc = short_paper(&dir, "0.3", "0.1");
    let out = dir.join("out");
    let r = awr(&[
        "simulate",
        "--scheme",
        "1",
        "--plant",
        "both",
        "--scenario",
        sc.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("kinematic and rapier plants")
            && r.stdout.contains("kinematic plant:")
            && r.stdout.contains("rapier plant:"),
        "{}",
        r.stdout
    );
    // Each plant's own output, its summary saying which plant it is.
    let json = |p: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    for plant in ["kinematic", "rapier"] {
        let s = json(&out.join(plant).join("summary.json"));
        assert_eq!(s["plant"], plant);
        assert!(s["scheme1"]["path_rms_m"].is_number(), "{s}");
        assert!(out.join(plant).join("scheme1.csv").is_file());
    }
    // The comparison: both summaries, and the overlays name both plants.
    let s = json(&out.join("summary.json"));
    assert_eq!(s["plants"], serde_json::json!(["kinematic", "rapier"]));
    assert_eq!(s["feedback"], "truth");
    let (k, rp) = (&s["kinematic"]["scheme1"], &s["rapier"]["scheme1"]);
    assert!(
        k["path_rms_m"].is_number() && rp["path_rms_m"].is_number(),
        "{s}"
    );
    assert_eq!(k["torque_max_nm"].as_f64(), Some(0.0));
    assert!(rp["torque_max_nm"].as_f64().unwrap() > 0.0, "{s}");
    for (f, labels) in [
        ("errors.svg", ["Scheme I, kinematic", "Scheme I, rapier"]),
        (
            "path_scheme1.svg",
            ["chassis track (kinematic)", "chassis track (rapier)"],
        ),
        (
            "posture_errors.svg",
            [
                "hip_1 − reference (kinematic)",
                "hip_1 − reference (rapier)",
            ],
        ),
    ] {
        let text = svg(&out.join(f), 10);
        for l in labels {
            assert!(text.contains(l), "{f}: no `{l}`");
        }
    }
    // One view with both robots on one timeline; the rapier run is its own, not a copy.
    let v = animation_data(&std::fs::read_to_string(out.join("animation.html")).unwrap());
    let layers = v["views"][0]["layers"].as_array().unwrap();
    assert_eq!(layers.len(), 2);
    assert_eq!(
        (&layers[0]["plant"], &layers[1]["plant"]),
        (&"kinematic".into(), &"rapier".into())
    );
    let (fk, fr) = (
        layers[0]["frames"].as_array().unwrap(),
        layers[1]["frames"].as_array().unwrap(),
    );
    assert_eq!(fk.len(), 16);
    assert_eq!(fk.len(), fr.len());
    assert_ne!(fk[15]["pose"], fr[15]["pose"]);
}

#[test]
fn sweeps_write_a_figure_a_table_and_a_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-sim-sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let sc = short_paper(&dir, "0.25", "0.1");
    let out = dir.join("out");
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--scheme",
            "1",
            "--scenario",
            sc.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        awr(&args)
    };
    let r = sweep(&["--sweep", "mu=0.9,0.05"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("| μ = 0.05 | Scheme I |"), "{}", r.stdout);
    let (header, rows) = crate::common::read_csv(&out.join("sweep_mu.csv"));
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    assert_eq!(rows.len(), 3, "{rows:?}");
    assert_eq!(
        rows.iter()
            .map(|r| (r[1].as_str(), r[2].as_str()))
            .collect::<Vec<_>>(),
        [("0.9", "rapier"), ("0.05", "rapier"), ("", "kinematic")]
    );
    // At μ = 0.05 the wheels cannot carry the start's accelerations: they slide more.
    let slip = |r: &Vec<String>| r[col("slip_max_after_transient")].parse::<f64>().unwrap();
    assert!(slip(&rows[1]) > slip(&rows[0]), "{rows:?}");
    assert!(
        std::fs::read_to_string(out.join("sweep_mu.md"))
            .unwrap()
            .starts_with("| setting | family | path RMS |")
    );
    let text = svg(&out.join("sweep_mu.svg"), 10);
    for l in [
        "Scheme I, rapier",
        "Scheme I, kinematic plant",
        "target of the paper run",
    ] {
        assert!(text.contains(l), "sweep_mu.svg: no `{l}`");
    }
    // Deterministic: the same sweep again gives the same bytes.
    let first: Vec<Vec<u8>> = ["sweep_mu.csv", "sweep_mu.md", "sweep_mu.svg"]
        .iter()
        .map(|f| std::fs::read(out.join(f)).unwrap())
        .collect();
    assert_eq!(sweep(&["--sweep", "mu=0.9,0.05"]).code, 0);
    for (f, bytes) in ["sweep_mu.csv", "sweep_mu.md", "sweep_mu.svg"]
        .iter()
        .zip(&first)
    {
        assert!(std::fs::read(out.join(f)).unwrap() == *bytes, "{f} differs");
    }
    // Bad sweeps are refused before anything runs, saying why.
    for (args, says) in [
        (&["--sweep", "mu=-1"][..], "physics.mu must be in [0, 10]"),
        (&["--sweep", "grip=1"][..], "unknown key `grip`"),
        (
            &["--sweep", "mu=0.4", "--sweep", "mu=0.8"][..],
            "`mu` is swept twice",
        ),
        (
            &["--sweep", "mu=0.5", "--plant", "kinematic"][..],
            "--plant kinematic",
        ),
    ] {
        let r = sweep(args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(says), "{args:?}: {}", r.stderr);
    }
}

/// A built-in robot runs through its generated module wherever its file is (a copy outside
/// the repository here, which the path alone does not name); a copy that differs from it
/// (the ROAMeR URDF without the overlay that names its posture joints) runs on the
/// interpreted model.
#[test]
fn a_builtin_robot_is_recognised_by_what_it_is_not_how_its_path_is_spelled() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-builtin");
    std::fs::create_dir_all(&dir).unwrap();
    let sc = short_paper(&dir, "0.05", "0.02");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = dir.join("out");
    for (file, model) in [
        ("mecanum.yaml", "generated model"),
        ("roamer.urdf", "interpreted model"),
    ] {
        let copy = dir.join(file);
        std::fs::copy(root.join("robots").join(file), &copy).unwrap();
        let r = awr(&[
            "simulate",
            copy.to_str().unwrap(),
            "--scenario",
            sc.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{file}: {}", r.stderr);
        assert!(r.stdout.contains(model), "{file}: {}", r.stdout);
    }
}

/// The built-in module is chosen by content only: in another directory, a file spelled
/// `robots/mecanum.yaml` runs generated only when it is the built-in text; edited (another
/// wheel radius) it runs interpreted, and so does the built-in text with a loading option
/// (`--package-path` among them). `constraints --generated` refuses both.
#[test]
fn a_builtin_module_is_never_chosen_by_the_path_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-builtin-path");
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    let sc = short_paper(&dir, "0.05", "0.02");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let original = std::fs::read_to_string(root.join("robots/mecanum.yaml")).unwrap();
    let edited = original.replace("r: 0.05 ", "r: 0.06 ");
    assert_ne!(edited, original);
    let file = dir.join("robots/mecanum.yaml");
    let sim = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "robots/mecanum.yaml",
            "--scenario",
            sc.to_str().unwrap(),
            "--out",
            "out",
        ];
        args.extend(extra);
        crate::common::awr_in(&dir, &args)
    };
    let generated = |extra: &[&str]| {
        let mut args = vec!["constraints", "robots/mecanum.yaml", "--generated"];
        args.extend(extra);
        crate::common::awr_in(&dir, &args)
    };
    std::fs::write(&file, &original).unwrap();
    let r = sim(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("generated model"), "{}", r.stdout);
    assert_eq!(generated(&[]).code, 0);
    let r = sim(&["--package-path", "."]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("interpreted model"), "{}", r.stdout);
    let r = generated(&["--package-path", "."]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("--package-path"), "{}", r.stderr);
    std::fs::write(&file, &edited).unwrap();
    let r = sim(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("interpreted model"), "{}", r.stdout);
    let r = generated(&[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("robots/mecanum.yaml is not a built-in robot"),
        "{}",
        r.stderr
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A robot written in millimetres gets a default circle a thousand times too large: it is
/// refused as a scenario file of that size is (more than 5 million steps), with the
/// loader's warning, instead of running for minutes.
#[test]
fn the_default_scenario_is_capped_like_a_scenario_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("awr-mm");
    let r = awr(&[
        "simulate",
        "tests/fixtures/good/millimetres.urdf",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("is the file in millimetres?"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr
            .contains("error: tests/fixtures/good/millimetres.urdf: default scenario `circle-r")
            && r.stderr.contains("more than 5 million steps"),
        "{}",
        r.stderr
    );
    assert!(!out.exists(), "nothing was written");
}

/// A spatial robot runs the rover loop: `--interpreted` applies (the built-in rover runs on
/// its generated module unless given, with the same results), `--feedback truth` is what it
/// does; `--family`, `--scheme` and `--feedback odometry` mean nothing there and are bad
/// usage naming the flag, never dropped.
#[test]
fn spatial_simulate_applies_or_refuses_every_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-rover-flags");
    std::fs::create_dir_all(&dir).unwrap();
    let short = dir.join("rover.yaml");
    std::fs::write(
        &short,
        awr_sim::rover::ROVER_TERRAIN
            .replace("duration: 16.0", "duration: 0.3")
            .replace("transient: 0.5", "transient: 0.1"),
    )
    .unwrap();
    let run = |out: &str, extra: &[&str]| {
        let out = dir.join(out);
        let mut args = vec![
            "simulate",
            "robots/rocker_bogie.urdf",
            "--scenario",
            short.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        (awr(&args), out)
    };
    for (extra, flag) in [
        (&["--family", "steered"][..], "--family"),
        (&["--scheme", "1"][..], "--scheme"),
        (&["--feedback", "odometry"][..], "--feedback odometry"),
    ] {
        let (r, _) = run("refused", extra);
        assert_eq!(r.code, 2, "{extra:?}: {}", r.stderr);
        assert!(
            r.stderr.contains(&format!(
                "error: {flag}: robots/rocker_bogie.urdf is spatial"
            )),
            "{extra:?}: {}",
            r.stderr
        );
    }
    let (g, g_out) = run("generated", &["--feedback", "truth"]);
    assert_eq!(g.code, 0, "{}", g.stderr);
    assert!(g.stdout.contains("generated spatial model"), "{}", g.stdout);
    let (i, i_out) = run("interpreted", &["--interpreted"]);
    assert_eq!(i.code, 0, "{}", i.stderr);
    assert!(
        i.stdout.contains("interpreted spatial model"),
        "{}",
        i.stdout
    );
    let summary = |d: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap()
    };
    let (a, b) = (summary(&g_out), summary(&i_out));
    for c in ["naive", "spatial"] {
        for k in ["path_rms_m", "slip_rms_mps", "progress_m"] {
            let (x, y) = (a[c][k].as_f64().unwrap(), b[c][k].as_f64().unwrap());
            assert!(
                (x - y).abs() <= 1e-9 * (1.0 + x.abs()),
                "{c} {k}: {x} vs {y}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The rate-limit warning speaks of the path, so it looks after the start transient: the
/// paper run's casters saturate only while they swing round (t < 0.07 s), a diff drive on
/// a 30 rad/s circle saturates for good.
#[test]
fn the_rate_limit_warning_ignores_the_start_transient() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-ratewarn");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out");
    let paper = short_paper(&dir, "0.3", "0.1");
    let r = awr(&[
        "simulate",
        "--scenario",
        paper.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("joint-rate limits"), "{}", r.stderr);
    let fast = dir.join("fast.yaml");
    let text = std::fs::read_to_string(paper)
        .unwrap()
        .replace("mode: constant", "mode: tangent")
        .replace("angular_speed: 0.8975979010256552", "angular_speed: 30.0");
    std::fs::write(&fast, text).unwrap();
    let r = awr(&[
        "simulate",
        "robots/diffdrive.urdf",
        "--scenario",
        fast.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("after the 0.1 s transient the joint-rate limits"),
        "{}",
        r.stderr
    );
}

#[test]
fn an_unknown_family_is_a_usage_error_listing_the_families() {
    // `--family` takes clap values made from `Family::ALL`: refused before any work.
    let bad = awr(&["simulate", "robots/roamer.yaml", "--family", "scheme3"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    let list = Family::ALL.map(|f| f.name()).join(", ");
    assert!(
        bad.stderr.contains("--family")
            && bad.stderr.contains(&format!("[possible values: {list}]")),
        "{}",
        bad.stderr
    );
}

/// The rover loop of a built-in robot runs its generated module's spatial rover step (with
/// the generated model): awr-run's spatial run equals `simulate_rover_with` given that step
/// to the bit, and differs in the last bits from the interpreted step over the same model
/// (nalgebra's static and dynamic products round differently), so the step that ran is the
/// generated one.
#[test]
fn builtin_rover_runs_the_generated_spatial_step() {
    use awr_sim::rover::{KinematicRover, RoverController, simulate_rover_on, simulate_rover_with};
    let path = Path::new("robots/rocker_bogie.urdf");
    let (o, _) = awr_model::LoadOptions::for_file(path).unwrap();
    let robot = awr_model::load(path, &o).unwrap();
    let b = awr_run::builtin_for(path, &robot, false).expect("a built-in robot");
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("rover.yaml");
    std::fs::write(
        &file,
        awr_sim::rover::ROVER_TERRAIN.replace("duration: 16.0", "duration: 4.0"),
    )
    .unwrap();
    let mut req = awr_run::Request::new(&robot, Some(b));
    req.scenario = awr_run::ScenarioSource::File(&file);
    let out = awr_run::simulate(&req, &mut |_| {}).unwrap();
    assert_eq!(out.model_kind, "generated");
    let awr_run::OutcomeKind::Rover { scenario, plants } = out.kind else {
        panic!("the rover loop");
    };
    let ran = &plants[0].1[1];
    assert_eq!(ran.controller, RoverController::Spatial);
    let commands = |r: &awr_sim::rover::RoverRun| -> Vec<Vec<f64>> {
        r.samples.iter().map(|s| s.command.clone()).collect()
    };
    let sys = (b.make)();
    let step = (b.rover.expect("the spatial rover step"))();
    let mut plant = KinematicRover::new(&robot, sys.as_ref(), &scenario);
    let generated = simulate_rover_with(
        &robot,
        sys.as_ref(),
        &scenario,
        RoverController::Spatial,
        &mut plant,
        step.as_ref(),
    )
    .unwrap();
    assert_eq!(commands(ran), commands(&generated));
    let mut plant = KinematicRover::new(&robot, sys.as_ref(), &scenario);
    let interpreted = simulate_rover_on(
        &robot,
        sys.as_ref(),
        &scenario,
        RoverController::Spatial,
        &mut plant,
    )
    .unwrap();
    assert_ne!(commands(ran), commands(&interpreted));
    let (x, y) = (
        ran.summary(scenario.transient),
        interpreted.summary(scenario.transient),
    );
    assert!(
        (x.slip_rms_mps - y.slip_rms_mps).abs() < 1e-8
            && (x.progress_m - y.progress_m).abs() < 1e-9,
        "{x:?} vs {y:?}"
    );
}

#[test]
fn a_default_family_the_physical_plant_ends_is_left_out_with_a_warning() {
    // The ROAMeR's inverse family moves the hips by least squares: on rapier it tips the
    // robot over at t = 0.985 s. Run by default, it is left out with a warning naming the
    // cause and the schemes still run; asked for by name, it fails the command.
    let tmp = tempfile::tempdir().unwrap();
    let sc = short_paper(tmp.path(), "1.2", "0.2");
    let out = tmp.path().join("out");
    let (sc_s, out_s) = (sc.to_str().unwrap(), out.to_str().unwrap());
    let r = awr(&[
        "simulate",
        "robots/roamer.yaml",
        "--plant",
        "rapier",
        "--scenario",
        sc_s,
        "--out",
        out_s,
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("inverse (rapier plant) does not track and is left out: the plant failed: the robot tipped over"),
        "{}",
        r.stderr
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(s["scheme1"].is_object() && s["scheme2"].is_object(), "{s}");
    assert!(s.get("inverse").is_none(), "{s}");
    // Both plants: the comparison keeps the families both ran.
    let both = tmp.path().join("both");
    let r = awr(&[
        "simulate",
        "robots/roamer.yaml",
        "--plant",
        "both",
        "--scenario",
        sc_s,
        "--out",
        both.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("inverse is left out of the comparison"),
        "{}",
        r.stderr
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(both.join("summary.json")).unwrap()).unwrap();
    assert!(
        s["kinematic"].get("inverse").is_none() && s["rapier"]["scheme1"].is_object(),
        "{s}"
    );
    let r = awr(&[
        "simulate",
        "robots/roamer.yaml",
        "--plant",
        "rapier",
        "--family",
        "inverse",
        "--scenario",
        sc_s,
        "--out",
        out_s,
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("tipped over"), "{}", r.stderr);
}
