//! The robot's joints, respected everywhere: on the four-legged base (`robots/quad_roamer.urdf`,
//! hips limited to ±1.2 rad, tighter than a circle needs when the hips are left to act as
//! castors) `awr simulate` runs every family, judges each (a verdict in the table and in
//! summary.json), marks as default one that tracks within the limits, and no joint of any
//! run leaves its limits on either plant (read from the CSVs); `--require` turns a missed
//! target into exit status 3; the kinematic plant holds a joint at its limit as an engine
//! does.

use crate::common::awr;
use std::path::Path;

const QUAD: &str = "robots/quad_roamer.urdf";
const HIPS: [&str; 4] = ["hip_f", "hip_l", "hip_b", "hip_r"];

fn out_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("awr-limits-{tag}-"))
        .tempdir()
        .unwrap()
}

/// Every `q_<hip>` value of every CSV in `dir`, per file.
fn hip_ranges(dir: &Path) -> Vec<(String, String, f64, f64)> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "csv") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        for hip in HIPS {
            let c = header
                .iter()
                .position(|h| *h == format!("q_{hip}"))
                .unwrap_or_else(|| panic!("{}: no q_{hip} column", p.display()));
            let v: Vec<f64> = rows.iter().map(|r| r[c]).collect();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            out.push((
                p.file_name().unwrap().to_string_lossy().into_owned(),
                hip.to_string(),
                lo,
                hi,
            ));
        }
    }
    assert!(!out.is_empty(), "no CSV in {}", dir.display());
    out
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn quad_base_runs_every_family_and_keeps_its_hips_within_their_limits() {
    let tmp = out_dir("quad");
    let dir = tmp.path().to_path_buf();
    let r = awr(&[
        "simulate",
        QUAD,
        "--plant",
        "both",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}\n{}", r.stdout, r.stderr);
    for plant in ["kinematic", "rapier"] {
        let d = dir.join(plant);
        for (file, hip, lo, hi) in hip_ranges(&d) {
            // rapier's joint limits are constraints solved with the rest: a little give.
            let tol = if plant == "kinematic" { 1e-9 } else { 0.02 };
            assert!(
                lo >= -1.2 - tol && hi <= 1.2 + tol,
                "{plant}/{file}: {hip} reached [{lo}, {hi}]"
            );
        }
        let s = summary(&d);
        for family in ["scheme2", "steered", "inverse"] {
            let v = &s[family]["verdict"];
            assert!(v["tracks"].is_boolean(), "{plant} {family}: {s}");
            assert!(s[family]["limit_hits"].is_array());
        }
    }
    // On the kinematic plant the default is a family that tracks: the steered family
    // (Scheme II and inverse kinematics use the hips as castors). Its hips creep while the
    // steering lags the turning contact velocities and are held at their limits, one leg
    // after the other, while it goes on tracking.
    let s = summary(&dir.join("kinematic"));
    let default: Vec<&str> = ["scheme2", "steered", "inverse"]
        .into_iter()
        .filter(|f| s[*f]["verdict"]["default"] == true)
        .collect();
    assert_eq!(default, ["steered"], "{s}");
    assert_eq!(s["steered"]["verdict"]["tracks"], true);
    assert!(
        r.stdout.contains("verdict (after the transient"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("[default"), "{}", r.stdout);
    // A family that does not track says why, naming the joint and the time.
    if s["scheme2"]["verdict"]["tracks"] == false {
        let causes = &s["scheme2"]["verdict"]["causes"];
        assert_eq!(causes[0]["cause"], "position_limit", "{causes}");
        assert!(causes[0]["joint"].as_str().unwrap().starts_with("hip_"));
        assert!(r.stderr.contains("reached its"), "{}", r.stderr);
        assert!(!r.stderr.contains("faster than this robot"), "{}", r.stderr);
    }
}

#[test]
fn require_turns_a_missed_target_into_exit_status_3() {
    let tmp = out_dir("require");
    let dir = tmp.path().to_path_buf();
    let d = dir.to_str().unwrap();
    let ok = awr(&[
        "simulate",
        QUAD,
        "--family",
        "steered",
        "--require",
        "path_rms=2mm,heading_rms=5mrad",
        "--out",
        d,
    ]);
    assert_eq!(ok.code, 0, "{}\n{}", ok.stdout, ok.stderr);
    // A target no run can meet.
    let missed = awr(&[
        "simulate",
        QUAD,
        "--family",
        "steered",
        "--require",
        "path_rms=1e-9mm",
        "--out",
        d,
    ]);
    assert_eq!(missed.code, 3, "{}\n{}", missed.stdout, missed.stderr);
    assert!(
        missed.stderr.contains("steered (kinematic plant)"),
        "{}",
        missed.stderr
    );
    assert!(
        missed.stdout.contains("does not track"),
        "{}",
        missed.stdout
    );
    let bad = awr(&["simulate", QUAD, "--require", "path=2mm", "--out", d]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(bad.stderr.contains("--require"), "{}", bad.stderr);
}

/// The kinematic plant's hard stops: a drive pushing a hip past its limit leaves it at the
/// limit, the chassis moving as the other joints allow.
#[test]
fn the_kinematic_plant_holds_a_joint_at_its_limit() {
    use awr_sim::{ActuatorModel, KinematicPlant, Plant, Scenario};
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(QUAD);
    let robot = awr_model::load(&path, &Default::default()).unwrap();
    let num = awr_kin::NumericModel::new(&robot);
    let mut sc = Scenario::paper();
    sc.actuator.model = ActuatorModel::FirstOrder;
    let mut plant = KinematicPlant::new(&num, &sc);
    let mut q = vec![0.0; 12];
    q[0] = 1.19;
    plant.reset([0.0; 3], &q).unwrap();
    let mut u = vec![0.0; 12];
    u[0] = 2.0;
    let mut law = |_: &awr_sim::PlantState, _: f64| Ok(vec![0.0; 12]);
    for k in 0..200 {
        plant.advance(k as f64 * 1e-3, 1e-3, &u, &mut law).unwrap();
        assert!(plant.state().q[0] <= 1.2, "{}", plant.state().q[0]);
    }
    assert_eq!(plant.state().q[0], 1.2);
    let m = plant.measure(&u).unwrap();
    assert_eq!(m.rates[0], 0.0, "held at the stop");
}

/// `awr analyze`'s posture-joint suggestion never names a singular choice: on the
/// four-legged base (centred steered wheels) it names the steering joints, not the hips,
/// and with the joints it names Scheme I applies.
#[test]
fn the_posture_suggestion_is_never_singular() {
    let r = awr(&["analyze", QUAD]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let key = "posture joints that give a non-singular Q_C: ";
    let at = r.stdout.find(key).unwrap_or_else(|| panic!("{}", r.stdout)) + key.len();
    let named: Vec<&str> = r.stdout[at..]
        .split(" (")
        .next()
        .unwrap()
        .split(", ")
        .collect();
    assert_eq!(
        named,
        ["steer_f", "steer_l", "steer_b", "steer_r"],
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("as posture joints hip_f"),
        "the singular choices named: {}",
        r.stdout
    );
    let mut args = vec!["analyze", QUAD];
    for n in &named {
        args.extend(["--posture", n]);
    }
    let r = awr(&args);
    assert!(r.stdout.contains("Scheme I: applies"), "{}", r.stdout);
}
