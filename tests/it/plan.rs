//! `awr plan`: the doorway run's figures read from its summary.json (clearance kept,
//! margin above the best fixed posture's, path tracked), the trajectory CSV's columns, and
//! a robot with nothing to plan.

use crate::common::{awr, read_csv};

fn summary(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_doorway_plan_keeps_clear_and_beats_the_best_fixed_posture() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("doorway");
    let r = awr(&[
        "plan",
        "robots/roamer.yaml",
        "--scenario",
        "scenarios/doorway.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let s = summary(&out);
    let need = s["clearance_required_m"].as_f64().unwrap();
    assert_eq!(need, 0.03);
    let fixed = s["best_fixed_margin_m"].as_f64().unwrap();
    let run = &s["kinematic"];
    let clearance = run["min_clearance_m"].as_f64().unwrap();
    let margin = run["min_stability_margin_m"].as_f64().unwrap();
    let rms = run["path_rms_m"].as_f64().unwrap();
    assert!(clearance >= need, "clearance {clearance} < {need}");
    assert!(margin > 0.0, "margin {margin}");
    assert!(
        margin >= 1.2 * fixed,
        "margin {margin} vs best fixed {fixed}"
    );
    assert!(rms < 1e-3, "path RMS {rms}");
    // The best fixed posture fits (it is the comparison the target names) and the plan
    // bends the hips: a fixed posture would not have been enough.
    assert!(s["best_fixed_min_clearance_m"].as_f64().unwrap() >= need);
    let (header, rows) = read_csv(&out.join("posture.csv"));
    assert_eq!(
        header,
        ["t", "x", "y", "heading", "hip_1", "hip_2", "hip_3"]
    );
    let hip2: Vec<f64> = rows.iter().map(|r| r[5].parse().unwrap()).collect();
    let span = hip2.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - hip2.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(span > 0.3, "hip_2 moves {span} rad");
    for f in [
        "footprint.svg",
        "margin.svg",
        "posture.svg",
        "animation.html",
        "run_kinematic.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let html = std::fs::read_to_string(out.join("animation.html")).unwrap();
    assert!(html.contains("\"walls\""));
}

#[test]
fn a_robot_without_posture_joints_has_nothing_to_plan() {
    let dir = tempfile::tempdir().unwrap();
    let r = awr(&[
        "plan",
        "robots/swerve.yaml",
        "--scenario",
        "scenarios/doorway.yaml",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("no posture joints"), "{}", r.stderr);
    assert!(r.stderr.contains("nothing to plan"), "{}", r.stderr);
}

#[test]
fn a_bad_planning_scenario_names_its_keys_and_lines() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    let text = std::fs::read_to_string("scenarios/doorway.yaml")
        .unwrap()
        .replace("clearance: 0.03", "clearance: -1")
        .replace("speed: 0.3 ", "speed: .nan ")
        .replace("plan:\n", "plan:\n  singularity: 2.0\n");
    std::fs::write(&bad, text).unwrap();
    let r = awr(&[
        "plan",
        "robots/roamer.yaml",
        "--scenario",
        bad.to_str().unwrap(),
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("clearance must be in [0, 10] m"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("path.speed must be"), "{}", r.stderr);
    assert!(
        r.stderr.contains("plan.singularity must be in [0, 1)"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("bad.yaml:"), "{}", r.stderr);
}

/// The four-legged base's hips are not in Scheme II's null space (its wheels are centred
/// steered wheels): Scheme II moves them by steering, so the corridor plan's postures are
/// tracked — before, the hips trailed like castors to their limits (2 limit hits), the
/// executed margin was 198 mm against 327 mm planned and the path RMS 5.2 mm. What was left
/// of the path error (3.9 mm) was the side legs' singular configuration; the scenario's
/// `plan.singularity` bound keeps the plan off it while the robot drives and holds the
/// posture once it stands (0.013 mm; docs/planning.md).
#[test]
fn scheme2_tracks_the_corridor_plan_on_the_four_legged_base() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("quad");
    let mut args = vec!["plan", "robots/quad_roamer.urdf"];
    for hip in ["hip_f", "hip_l", "hip_b", "hip_r"] {
        args.extend(["--posture", hip]);
    }
    args.extend([
        "--scenario",
        "scenarios/quad-corridor.yaml",
        "--out",
        out.to_str().unwrap(),
    ]);
    let r = awr(&args);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    let s = summary(&out);
    let need = s["clearance_required_m"].as_f64().unwrap();
    let run = &s["kinematic"];
    let clearance = run["min_clearance_m"].as_f64().unwrap();
    let rms = run["path_rms_m"].as_f64().unwrap();
    let margin = run["min_stability_margin_m"].as_f64().unwrap();
    let planned = s["plan"]["min_stability_margin_m"].as_f64().unwrap();
    assert!(clearance >= need, "clearance {clearance} < {need}");
    assert!(
        margin >= 0.95 * planned,
        "margin {margin}, planned {planned}"
    );
    assert!(rms < 0.05e-3, "path RMS {rms}");
    assert_eq!(run["limit_hits"].as_u64(), Some(0), "{run}");
    // the side legs kept off their singular configuration: planned (the wheels aligned as
    // Scheme II aligns them) and executed, while the reference moves (without the bound
    // both were 0: the side hips at 0 roll the side wheels across their legs)
    let planned_mu = s["plan"]["min_singularity"].as_f64().unwrap();
    let executed_mu = run["min_singularity"].as_f64().unwrap();
    assert!(planned_mu >= 0.005, "planned {planned_mu}");
    assert!(executed_mu >= 0.003, "executed {executed_mu}");
    // standing at the end, the posture is held (moving a hip there would roll its wheel
    // across its leg)
    let (ph, prow) = read_csv(&out.join("posture.csv"));
    let k = ph.iter().position(|h| h == "hip_l").unwrap();
    let t_end = 4.0 / 0.35 + 1.0;
    let at_end = prow
        .iter()
        .find(|r| r[0].parse::<f64>().unwrap() >= t_end)
        .unwrap();
    assert_eq!(at_end[k], prow.last().unwrap()[k]);
    // the hips follow the plan: the side hips fold (the plan takes them to about ±1.15 rad)
    // and come back (to 0.77 rad), instead of running to a limit and staying there
    let (header, rows) = read_csv(&out.join("run_kinematic.csv"));
    let col = header.iter().position(|h| h == "q_hip_l").unwrap();
    let hip_l: Vec<f64> = rows.iter().map(|r| r[col].parse().unwrap()).collect();
    let peak = hip_l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!(peak > 0.5 && peak < 1.2 - 1e-3, "hip_l peak {peak}");
    let last = hip_l.last().unwrap().abs();
    assert!(last < peak - 0.3, "hip_l at the end {last}, peak {peak}");
    assert!(last > 0.3, "hip_l at the end {last} (held off 0)");
}

/// The largest |hip angle| of a run's CSV and its summary's path RMS.
fn hips_and_path(dir: &std::path::Path, family: &str) -> (f64, f64) {
    let (header, rows) = read_csv(&dir.join(format!("{family}.csv")));
    let hips: Vec<usize> = (0..header.len())
        .filter(|&k| header[k].starts_with("q_hip_"))
        .collect();
    assert_eq!(hips.len(), 3, "{header:?}");
    let hip_max = rows
        .iter()
        .flat_map(|r| hips.iter().map(|&k| r[k].parse::<f64>().unwrap().abs()))
        .fold(0.0, f64::max);
    let path = summary(dir)[family]["path_rms_m"].as_f64().unwrap();
    (hip_max, path)
}

#[test]
fn scheme2_following_the_joint_limit_index_keeps_the_hips_further_from_their_limits() {
    // `follow: {joint_limits: …}` through `awr simulate`, against the paper run it extends:
    // the hips (limits ±2.2 rad) swing less (measured 1.680 against 2.099 rad) while the
    // path is tracked as well (0.032 against 0.034 mm).
    let dir = tempfile::tempdir().unwrap();
    let (plain, follow) = (dir.path().join("paper"), dir.path().join("follow"));
    for (out, scenario) in [
        (&plain, "scenarios/paper-circle.yaml"),
        (&follow, "scenarios/follow-limits.yaml"),
    ] {
        let r = awr(&[
            "simulate",
            "robots/roamer.yaml",
            "--family",
            "scheme2",
            "--scenario",
            scenario,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
    }
    let (hip_plain, path_plain) = hips_and_path(&plain, "scheme2");
    let (hip_follow, path_follow) = hips_and_path(&follow, "scheme2");
    assert!(hip_plain > 2.05, "paper run's hips reach {hip_plain} rad");
    assert!(
        hip_follow < 1.75,
        "following the joint-limit index, the hips still reach {hip_follow} rad"
    );
    assert!(
        path_plain < 1e-4 && path_follow < 1e-4,
        "{path_plain} {path_follow}"
    );
}

/// The rapier plant carries the plan's payload phases: its own support margin (the centre
/// of pressure of the ground's normal forces against the hull of its contact points) while
/// the payload is on is smaller with 6 kg 0.25 m to the left than with none, the hips kept
/// within 1 mrad of 0 in both runs (before, the plant carried no payload: the two were the
/// same).
#[test]
fn the_rapier_plant_carries_the_payload_and_measures_its_support_margin() {
    let dir = tempfile::tempdir().unwrap();
    let mut loaded = Vec::new();
    for mass in [0.0, 6.0] {
        let sc = dir.path().join(format!("carry{mass}.yaml"));
        std::fs::write(
            &sc,
            format!(
                "name: carry
path: {{ waypoints: [[0.0, 0.0], [0.3, 0.0]], speed: 0.3, ramp: 0.5 }}
clearance: 0.03
payload:
  - {{ mass: {mass}, offset: [0.0, 0.25], height: 0.05, from: 0.5, to: 2.0 }}
settle: 0.3
plan: {{ grid: 2, range: [0.0, 0.001] }}
"
            ),
        )
        .unwrap();
        let out = dir.path().join(format!("carry{mass}"));
        let r = awr(&[
            "plan",
            "robots/roamer.yaml",
            "--scenario",
            sc.to_str().unwrap(),
            "--plant",
            "rapier",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
        let s = summary(&out);
        let run = &s["rapier"];
        assert!(run["path_rms_m"].as_f64().unwrap() < 2e-3, "{run}");
        let whole = run["measured_support_margin_m"].as_f64().unwrap();
        let during = run["measured_support_margin_loaded_m"].as_f64().unwrap();
        assert!(whole > 0.0 && during >= whole, "{run}");
        loaded.push(during);
    }
    // 6 kg at 0.25 m moves the centre of mass of the 8.3 kg robot by 0.10 m
    assert!(
        loaded[1] < loaded[0] - 0.03,
        "measured margin with the payload {} against {} without",
        loaded[1],
        loaded[0]
    );
}
