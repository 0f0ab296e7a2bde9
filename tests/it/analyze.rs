//! `awr analyze` end to end: the five textbook mobility types and the skid-steer verdict from
//! fixtures, the ROAMeR's counts and support triangle, a constructed robot's known singular
//! configurations, coordinated steering checked against forward kinematics, and an honest
//! report for every robot in `robots/` and the real-world corpus.

use crate::common::awr;
use serde_json::Value;

fn analyze(args: &[&str]) -> Value {
    let mut all = vec!["analyze", "--json"];
    all.extend_from_slice(args);
    let r = awr(&all);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    serde_json::from_str(&r.stdout).unwrap_or_else(|e| panic!("{args:?}: {e}"))
}

#[test]
fn the_five_textbook_types_and_skid_steer() {
    for (file, dm, ds, name) in [
        ("omni_castors", 3, 0, "omnidirectional"),
        ("unicycle", 2, 0, "differential-drive"),
        ("omnisteer", 2, 1, "omni-steer"),
        ("car", 1, 1, "car-like"),
        ("twosteer", 1, 2, "two-steer"),
        ("skid4", 1, 0, "line only"),
    ] {
        let a = analyze(&[&format!("tests/fixtures/analyze/{file}.yaml")]);
        assert_eq!(
            (a["delta_m"].as_u64(), a["delta_s"].as_u64()),
            (Some(dm), Some(ds)),
            "{file}"
        );
        let m = &a["mobility"];
        assert!(
            m["type_name"].as_str().unwrap().contains(name),
            "{file}: {}",
            m["type_name"]
        );
        assert_eq!(m["delta_maneuver"].as_u64(), Some(dm + ds));
        assert_eq!(m["coordination_required"], false, "{file}");
    }
    let text = awr(&["analyze", "tests/fixtures/analyze/skid4.yaml"]).stdout;
    assert!(
        text.contains("along a line only") && text.contains("skid-steer"),
        "{text}"
    );
}

#[test]
fn roamer_counts_and_support_triangle() {
    let a = analyze(&[
        "robots/roamer.yaml",
        "--posture-range",
        "-2.0943951,2.0943951",
    ]);
    let c = &a["counts"];
    for (key, want) in [
        ("coordinates", 12),
        ("constraints", 6),
        ("dof", 6),
        ("actuated", 9),
        ("task", 6),
        ("body_mobility", 3),
        ("self_motions", 3),
        ("kinematic_redundancy", 0),
        ("kinematic_redundancy_body", 3),
        ("actuation_redundancy", 3),
        ("undetermined_by_actuators", 0),
    ] {
        assert_eq!(c[key].as_i64(), Some(want), "{key}");
    }
    assert_eq!(
        (a["delta_m"].as_u64(), a["delta_s"].as_u64()),
        (Some(3), Some(0))
    );
    // The paper's support triangle over θ_i1 ∈ [−2π/3, 2π/3]: √3·√(l0² + l1² − l0 l1) to
    // (l0 + l1)√3; the margin grows with it (COM at the centre: the inradius).
    let s = &a["sweep"];
    let (lo, hi) = (
        s["leg_end_side_range"][0].as_f64().unwrap(),
        s["leg_end_side_range"][1].as_f64().unwrap(),
    );
    assert!(
        (lo - 3f64.sqrt() * 0.07f64.sqrt()).abs() < 1e-6 && (hi - 0.5 * 3f64.sqrt()).abs() < 1e-9,
        "{lo} {hi}"
    );
    let rows = s["rows"].as_array().unwrap();
    let margin = |r: &Value| r["margin_m"].as_f64().unwrap();
    let mid = &rows[rows.len() / 2];
    assert!(mid["posture"].as_f64().unwrap().abs() < 1e-12);
    assert!(margin(mid) > margin(&rows[0]) && margin(mid) > margin(rows.last().unwrap()));
    // Scheme I and II never singular: the (steer, wheel) minor is −l2 r.
    for sg in a["singularities"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|s| s["what"].as_str().unwrap().starts_with("Scheme"))
    {
        assert_eq!(sg["verdict"]["kind"], "never", "{sg}");
    }
    let text = awr(&["analyze", "robots/roamer.yaml"]).stdout;
    assert!(text.contains("determinant = -l2*r"), "{text}");
}

#[test]
fn a_constructed_singular_robot_is_found() {
    // ROAMeR with l2 = 0: det(QᵢQᵢᵀ) = r² l1² c2², zero at steer_i = ±π/2 only.
    let a = analyze(&["tests/fixtures/analyze/singular_legs.yaml"]);
    let sings = a["singularities"].as_array().unwrap();
    for leg in 1..=3 {
        let s2 = sings
            .iter()
            .find(|s| {
                s["what"].as_str().unwrap().starts_with("Scheme II")
                    && s["wheels"][0] == format!("wheel_{leg}")
            })
            .unwrap();
        assert_eq!(s2["verdict"]["kind"], "at", "{s2}");
        let mut found: Vec<f64> = s2["verdict"]["configs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|cfg| {
                assert_eq!(
                    cfg.as_array().unwrap().len(),
                    1,
                    "only the steering matters: {cfg}"
                );
                assert_eq!(cfg[0][0], format!("steer_{leg}"));
                cfg[0][1].as_f64().unwrap()
            })
            .collect();
        found.sort_by(f64::total_cmp);
        let half_pi = std::f64::consts::FRAC_PI_2;
        assert_eq!(found.len(), 2, "{found:?}");
        assert!(
            (found[0] + half_pi).abs() < 1e-6 && (found[1] - half_pi).abs() < 1e-6,
            "{found:?}"
        );
        let s1 = sings
            .iter()
            .find(|s| {
                s["what"].as_str().unwrap().starts_with("Scheme I:")
                    && s["wheels"][0] == format!("wheel_{leg}")
            })
            .unwrap();
        assert_eq!(s1["verdict"]["kind"], "always", "{s1}");
    }
}

/// The swerve base's coordinated steering, checked by forward kinematics: every wheel's
/// rolling direction is perpendicular to the line from the instantaneous centre of rotation
/// of the twist used (awr-sim's geometry, not the constraint matrices).
#[test]
fn swerve_steering_is_coordinated_about_one_centre() {
    let a = analyze(&["robots/swerve.urdf"]);
    let m = &a["mobility"];
    assert_eq!(
        (a["delta_m"].as_u64(), a["delta_s"].as_u64()),
        (Some(1), Some(2))
    );
    assert_eq!(m["coordination_required"], true);
    assert_eq!(m["generic_body_mobility"].as_u64(), Some(0));
    let co = &m["coordinated"];
    assert_eq!(co["body_mobility"].as_u64(), Some(1));
    let robot = awr_model::load(
        std::path::Path::new("robots/swerve.urdf"),
        &Default::default(),
    )
    .unwrap();
    let layout = awr_kin::Layout::new(&robot);
    let mut q = vec![0.0; layout.joints.len()];
    for j in co["joints"].as_array().unwrap() {
        let c = layout
            .joint_names
            .iter()
            .position(|n| n == j[0].as_str().unwrap())
            .unwrap();
        q[c] = j[1].as_f64().unwrap();
    }
    let t: Vec<f64> = co["twist"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let g = awr_sim::Geometry::new(&robot);
    for (p, d) in g.contacts(&q).iter().zip(g.wheel_directions(&q)) {
        // Velocity of the contact point under the body twist, sideways component.
        let v = [t[0] - t[2] * p[1], t[1] + t[2] * p[0]];
        let lateral = -v[0] * d[1] + v[1] * d[0];
        assert!(lateral.abs() < 1e-6, "wheel at {p:?}: lateral {lateral}");
    }
}

#[test]
fn every_robot_and_real_urdf_gets_a_report() {
    // (file, (δm, δs) for planar robots, steering must be coordinated)
    type Expected = (&'static str, Option<(u64, u64)>, bool);
    let expect: &[Expected] = &[
        ("robots/roamer.urdf", Some((3, 0)), false),
        ("robots/diffdrive.urdf", Some((2, 0)), false),
        ("robots/tricycle.urdf", Some((1, 1)), false),
        ("robots/swerve.yaml", Some((1, 2)), true),
        ("robots/rocker_bogie.urdf", None, false),
        (
            "tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf",
            Some((2, 0)),
            false,
        ),
        (
            "tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf",
            Some((1, 0)),
            false,
        ),
        (
            "tests/fixtures/real-urdf/racecar_ackermann_pybullet.urdf",
            Some((1, 1)),
            true,
        ),
        (
            "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
            Some((1, 2)),
            true,
        ),
        (
            "tests/fixtures/real-urdf/neobotix_mpo700_steered_modules.urdf",
            Some((1, 2)),
            true,
        ),
        (
            "tests/fixtures/real-urdf/curio_sawppy_rocker_bogie.urdf",
            None,
            false,
        ),
    ];
    for &(file, types, coordinated) in expect {
        let a = analyze(&[file]);
        let got = a["delta_m"].as_u64().zip(a["delta_s"].as_u64());
        assert_eq!(got, types, "{file}");
        if types.is_some() {
            assert_eq!(
                a["mobility"]["coordination_required"], coordinated,
                "{file}"
            );
            if coordinated {
                assert_eq!(
                    a["mobility"]["coordinated"]["body_mobility"], a["delta_m"],
                    "{file}"
                );
            }
        } else {
            assert!(
                a["notes"][0].as_str().unwrap().contains("spatial"),
                "{file}"
            );
        }
        let c = &a["counts"];
        assert_eq!(
            c["dof"].as_u64().unwrap() + c["constraints"].as_u64().unwrap(),
            c["coordinates"].as_u64().unwrap(),
            "{file}"
        );
        let text = awr(&["analyze", file]);
        assert_eq!(text.code, 0);
        for section in ["counts", "singular configurations", "support polygon"] {
            assert!(text.stdout.contains(section), "{file}: {section}");
        }
    }
    // The pioneer's drive wheels are fixed joints: refused with the reason (exit 1).
    let p = awr(&[
        "analyze",
        "tests/fixtures/real-urdf/pioneer3dx_diffdrive_swivel_caster.urdf",
    ]);
    assert_eq!(p.code, 1);
    assert!(p.stderr.contains("fixed joint"), "{}", p.stderr);
    let bad = awr(&["analyze", "robots/roamer.yaml", "--posture-range", "2,1"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    for r in ["-1e308,1e308", "0,inf", "nan,1"] {
        let bad = awr(&["analyze", "robots/roamer.yaml", "--posture-range", r]);
        assert_eq!(bad.code, 2, "{r}: {}", bad.stderr);
        assert!(
            bad.stderr.contains("at most 1e4 in magnitude"),
            "{}",
            bad.stderr
        );
    }
    let bad = awr(&["constraints", "robots/roamer.yaml", "--q", "hip_1=1e308"]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
}

/// A revolute joint with lower = upper is locked: the model says so and the analysis
/// never sweeps it (a locked steering joint used to be searched over ±π and reported
/// singular steering angles); its wheel is a fixed wheel.
#[test]
fn a_locked_steering_joint_is_not_swept() {
    let path = "tests/fixtures/analyze/locked_steer.urdf";
    let r = awr_model::load(std::path::Path::new(path), &Default::default()).unwrap();
    assert!(r.joints[r.joint("steer").unwrap()].locked());
    assert!(!r.joints[r.joint("front_spin").unwrap()].locked());
    let run = awr(&["analyze", path]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.contains("type (1,0)"), "{}", run.stdout);
    assert!(
        run.stdout.contains("front_spin                   fixed"),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains("steer = "), "{}", run.stdout);
}

/// A ball castor on a fixed joint is a passive contact: listed by `check`, a corner of
/// the support polygon in `analyze` (which used to say it "needs other contacts (a ball
/// caster…)"), and no wheel.
#[test]
fn a_ball_castor_is_a_passive_contact() {
    let path = "tests/fixtures/analyze/ball_caster.urdf";
    let r = awr_model::load(std::path::Path::new(path), &Default::default()).unwrap();
    assert_eq!(r.wheels.len(), 2);
    assert_eq!(
        r.passive_contacts.len(),
        1,
        "the lidar cylinder is no contact"
    );
    let c = &r.passive_contacts[0];
    assert_eq!(r.links[c.link].name, "caster");
    assert_eq!(c.joints, vec![r.joint("caster_joint").unwrap()]);
    assert!(
        (c.point[0] + 0.08).abs() < 1e-12 && c.point[2].abs() < 1e-12,
        "{:?}",
        c.point
    );
    assert_eq!((c.radius, c.line), (0.01, Some(18)));
    let check = awr(&["check", path]);
    assert!(
        check
            .stdout
            .contains("passive contacts: `caster` at (-0.080, 0.000, 0.000)"),
        "{}",
        check.stdout
    );
    let run = awr(&["analyze", path, "--json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let a: Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(a["support"]["sides"].as_array().unwrap().len(), 3);
    assert!((a["support"]["margin_m"].as_f64().unwrap() - 0.03).abs() < 1e-9);
    assert!(
        !run.stdout.contains("needs other contacts"),
        "{}",
        run.stdout
    );
}

/// Every description in the repository that loads (robots/, the good, analyze and
/// real-URDF fixtures, each with its overlay as the CLI would use it): its counts add up,
/// `dof == body_mobility + self_motions == coordinates − constraints`, with no more
/// independent constraints than rows. The counts used to mix ranks from different samples
/// (a wheel-legged robot: 10 DOF = "5 + 4").
#[test]
fn counts_add_up_on_every_robot_in_the_repo() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut analysed = Vec::new();
    for dir in [
        "robots",
        "tests/fixtures/good",
        "tests/fixtures/analyze",
        "tests/fixtures/real-urdf",
    ] {
        let mut files: Vec<_> = std::fs::read_dir(root.join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                let name = p.file_name().unwrap().to_string_lossy();
                (name.ends_with(".urdf") || name.ends_with(".yaml"))
                    && !name.ends_with(".overlay.yaml")
            })
            .collect();
        files.sort();
        for path in files {
            let Ok((options, _)) = awr_model::LoadOptions::for_file(&path) else {
                continue;
            };
            let Ok(robot) = awr_model::load(&path, &options) else {
                continue;
            };
            let a = awr_analyze::analyze(&robot, &awr_analyze::Options::default());
            let c = &a.counts;
            let name = path.strip_prefix(root).unwrap().display().to_string();
            assert_eq!(
                c.dof,
                c.body_mobility + c.self_motions,
                "{name}: dof = chassis + self-motions"
            );
            assert_eq!(c.dof + c.constraints, c.coordinates, "{name}");
            assert_eq!(c.coordinates, c.body + c.joints, "{name}");
            assert!(c.constraints <= c.constraint_rows, "{name}");
            assert!(c.body_mobility <= c.body, "{name}");
            analysed.push(name);
        }
    }
    for must in [
        "robots/roamer.yaml",
        "robots/rocker_bogie.urdf",
        "tests/fixtures/good/mesh_wheels.urdf",
        "tests/fixtures/analyze/wheel_legged.urdf",
        "tests/fixtures/analyze/rover_offset_steer.yaml",
        "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
    ] {
        assert!(
            analysed.iter().any(|n| n == must),
            "{must} not analysed: {analysed:?}"
        );
    }
}

/// A wheel-legged robot (four legs of three joints, cylinder wheels): each leg absorbs any
/// contact velocity, so every chassis twist is possible and each leg keeps one
/// self-motion. Used to print "10 (5 of the chassis + 4 self-motions)".
#[test]
fn a_wheel_legged_robot_adds_up() {
    let a = analyze(&["tests/fixtures/analyze/wheel_legged.urdf"]);
    let c = &a["counts"];
    for (key, want) in [
        ("coordinates", 22),
        ("constraints", 12),
        ("dof", 10),
        ("body_mobility", 6),
        ("self_motions", 4),
    ] {
        assert_eq!(c[key].as_u64(), Some(want), "{key}: {c}");
    }
    let text = awr(&["analyze", "tests/fixtures/analyze/wheel_legged.urdf"]).stdout;
    assert!(
        text.contains("10  (6 of the chassis + 4 self-motions of the joints)"),
        "{text}"
    );
    // The rank-loss search reports its smallest value in words, never "inf".
    assert!(!text.contains("inf of"), "{text}");
    assert!(
        text.contains("times the value at a generic configuration"),
        "{text}"
    );
}

/// A six-wheel rover whose steering axes are 3 mm off the wheel centres (along the axle):
/// 6 DOF = 0 chassis motions at generic steering + 6 steer/counter-spin self-motions, type
/// (1,2) once the steering is coordinated.
#[test]
fn a_rover_with_offset_steering_axes_adds_up() {
    let a = analyze(&["tests/fixtures/analyze/rover_offset_steer.yaml"]);
    let c = &a["counts"];
    for (key, want) in [
        ("coordinates", 15),
        ("constraints", 9),
        ("dof", 6),
        ("body_mobility", 0),
        ("self_motions", 6),
    ] {
        assert_eq!(c[key].as_u64(), Some(want), "{key}: {c}");
    }
    assert_eq!(
        (a["delta_m"].as_u64(), a["delta_s"].as_u64()),
        (Some(1), Some(2))
    );
    assert_eq!(a["mobility"]["coordination_required"], true);
}

/// A locked joint is fixed for the counts: the locked steering of `locked_steer` is no
/// self-motion (it used to report one).
#[test]
fn a_locked_joint_is_no_self_motion() {
    let a = analyze(&["tests/fixtures/analyze/locked_steer.urdf"]);
    let c = &a["counts"];
    for (key, want) in [
        ("joints", 3),
        ("locked", 1),
        ("coordinates", 6),
        ("constraints", 5),
        ("dof", 1),
        ("body_mobility", 1),
        ("self_motions", 0),
        ("actuated", 3),
    ] {
        assert_eq!(c[key].as_u64(), Some(want), "{key}: {c}");
    }
    let text = awr(&["analyze", "tests/fixtures/analyze/locked_steer.urdf"]).stdout;
    assert!(
        text.contains("1 locked joint (lower = upper), counted as fixed"),
        "{text}"
    );
}

/// A diff drive's report: counts in correct English, the Scheme I verdict says that no
/// choice of posture joints helps, and the controller section says which families apply:
/// inverse kinematics (wheel rates from the twist), not the schemes or steering.
#[test]
fn a_diff_drive_report_says_what_applies() {
    let text = awr(&["analyze", "robots/diffdrive.urdf"]).stdout;
    assert!(!text.contains("1 joints"), "{text}");
    assert!(!text.contains("(s)"), "{text}");
    assert!(
        text.contains("2 constraint rows but only 1 joint:"),
        "{text}"
    );
    assert!(
        text.contains("whatever joints are named posture joints"),
        "{text}"
    );
    assert!(!text.contains("choose posture joints"), "{text}");
    assert!(text.contains("Scheme I: does not apply"), "{text}");
    assert!(text.contains("Scheme II: does not apply"), "{text}");
    assert!(text.contains("inverse kinematics: applies"), "{text}");
    assert!(
        text.contains(
            "steered-wheel coordination: does not apply: the robot has no steering joint"
        ),
        "{text}"
    );
    let a = analyze(&["robots/diffdrive.urdf"]);
    let applies: Vec<&str> = a["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["not_applicable"].is_null())
        .map(|c| c["family"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(applies, ["inverse"], "{a}");
    let roamer = awr(&["analyze", "robots/roamer.yaml"]).stdout;
    assert!(
        roamer.contains("Scheme I: applies") && roamer.contains("Scheme II: applies"),
        "{roamer}"
    );
}

/// Which chassis motions the actuators produce (issue 14): a mecanum base drives all three;
/// an omni base whose axles are all parallel is (3,0) but cannot be pushed sideways; a
/// diff drive drives the two it has.
#[test]
fn actuation_rank_names_the_undrivable_direction() {
    for (file, admissible, drivable, undrivable) in [
        ("robots/mecanum.yaml", 3, 3, vec![]),
        (
            "tests/fixtures/analyze/omni_parallel.yaml",
            3,
            2,
            vec![vec![0.0, 1.0, 0.0]],
        ),
        ("robots/diffdrive.urdf", 2, 2, vec![]),
    ] {
        let a = analyze(&[file]);
        assert_eq!(
            (a["delta_m"].as_u64(), a["delta_s"].as_u64()),
            (Some(admissible), Some(0)),
            "{file}"
        );
        let act = &a["actuation"];
        assert_eq!(act["admissible"].as_u64(), Some(admissible), "{file}");
        assert_eq!(act["drivable"].as_u64(), Some(drivable), "{file}");
        let got: Vec<Vec<f64>> = serde_json::from_value(act["undrivable"].clone()).unwrap();
        assert_eq!(got.len(), undrivable.len(), "{file}: {got:?}");
        for (g, w) in got.iter().zip(&undrivable) {
            let d = awr_approx::max_abs_diff(g, w);
            assert!(d < 1e-9, "{file}: {got:?}");
        }
    }
    let text = awr(&["analyze", "tests/fixtures/analyze/omni_parallel.yaml"]).stdout;
    assert!(
        text.contains(
            "drivable motions         2  (of 3 allowed; the actuators cannot drive vy (sideways)"
        ),
        "{text}"
    );
    let text = awr(&["analyze", "robots/mecanum.yaml"]).stdout;
    assert!(
        text.contains("the actuators drive every chassis motion the constraints allow: 3"),
        "{text}"
    );
    // A steered wheel held still is a pivot: the chassis may turn about its contact point.
    let a = analyze(&["tests/fixtures/analyze/omnisteer.yaml"]);
    let words = a["actuation"]["undrivable_words"][0]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        words.starts_with("turning about the chassis point"),
        "{words}"
    );
}
