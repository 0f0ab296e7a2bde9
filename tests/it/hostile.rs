//! Names from description and scenario files that look like markup or CSV syntax
//! (`x</title><script>…`, `a,"b"`, `</script><!--`) stay text: through `awr simulate`, the
//! animation pages have only their own two scripts, every SVG parses with no `<script>`
//! and shows the names, and the CSV reads back with the `csv` crate to the same columns
//! and values as the same robot with plain names.

use crate::common::{awr, read_csv};
use std::path::{Path, PathBuf};

const ROBOT: &str = "x</title><script>alert(1)</script><!--";
/// Joint names replacing the ROAMeR's `hip_1`, `hip_2` and `wheel_3`.
const HIP_1: &str = "a,\"b\"";
const HIP_2: &str = "h<2>&\"x</script><!--";
const WHEEL_3: &str = "w&'3\n";
const SCENARIO: &str = "s</title><script>alert(2)</script>";

/// `text` with XML's five special characters as entities (for an attribute value).
fn xml_attr(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
        .replace('\n', "&#10;")
}

/// The ROAMeR URDF with the hostile names, and a 0.3 s paper scenario named [`SCENARIO`],
/// written into `dir`.
fn hostile_files(dir: &Path) -> (PathBuf, PathBuf) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let urdf = std::fs::read_to_string(root.join("robots/roamer.urdf"))
        .unwrap()
        .replace("name=\"roamer\"", &format!("name=\"{}\"", xml_attr(ROBOT)))
        .replace("\"hip_1\"", &format!("\"{}\"", xml_attr(HIP_1)))
        .replace("\"hip_2\"", &format!("\"{}\"", xml_attr(HIP_2)))
        .replace("\"wheel_3\"", &format!("\"{}\"", xml_attr(WHEEL_3)));
    assert!(!urdf.contains("\"hip_1\"") && !urdf.contains("\"wheel_3\""));
    let robot = dir.join("hostile.urdf");
    std::fs::write(&robot, urdf).unwrap();
    let scenario = dir.join("short.yaml");
    std::fs::write(&scenario, short_scenario(&format!("'{SCENARIO}'"))).unwrap();
    (robot, scenario)
}

/// The paper scenario shortened to 0.3 s (transient 0.1 s), named `name` (YAML).
fn short_scenario(name: &str) -> String {
    awr_sim::PAPER_CIRCLE
        .replace("name: paper-circle", &format!("name: {name}"))
        .replace("duration: 7.0", "duration: 0.3")
        .replace("transient: 2.0", "transient: 0.1")
}

/// `awr simulate ROBOT --scheme 1 --interpreted --scenario SC --out OUT [EXTRA…]` with
/// `hips` as posture joints; panics unless it succeeds; its stdout.
fn simulate(robot: &Path, hips: &[&str], scenario: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "simulate",
        robot.to_str().unwrap(),
        "--scheme",
        "1",
        "--interpreted",
        "--scenario",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    for h in hips {
        args.extend(["--posture", h]);
    }
    args.extend(extra);
    let r = awr(&args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    r.stdout
}

/// Every file under `dir` ending in `ending`.
fn files(dir: &Path, ending: &str) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(files(&p, ending));
        } else if p.to_string_lossy().ends_with(ending) {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// The text of every text node of an SVG document, which must parse and hold no script.
fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    assert!(
        !doc.descendants().any(|n| n.has_tag_name("script")),
        "{path:?} has a script element"
    );
    doc.descendants()
        .filter_map(|n| n.text())
        .map(str::to_string)
        .collect()
}

/// An animation page has only its own two `<script>` elements, no comment, the escaped
/// title, and its data (parsed as JSON) gives the robot's name back.
fn check_page(path: &Path) {
    let html = std::fs::read_to_string(path).unwrap();
    assert_eq!(html.matches("<script").count(), 2, "{path:?}");
    assert_eq!(html.matches("</script>").count(), 2, "{path:?}");
    assert!(!html.contains("<!--"), "{path:?}: a comment opens");
    assert!(!html.contains(ROBOT), "{path:?}: the name is raw");
    let title = "x&lt;/title&gt;&lt;script&gt;alert(1)&lt;/script&gt;&lt;!--: awr simulate";
    assert!(
        html.contains(&format!("<title>{title}</title>")),
        "{path:?}"
    );
    let start = html
        .find(r#"<script id="data" type="application/json">"#)
        .unwrap();
    let body = &html[start..];
    let data = &body[body.find('>').unwrap() + 1..body.find("</script>").unwrap()];
    let v: serde_json::Value = serde_json::from_str(data).unwrap();
    assert_eq!(v["robot"], ROBOT, "{path:?}");
}

#[test]
fn hostile_names_stay_text_in_pages_figures_and_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let (robot, scenario) = hostile_files(tmp.path());
    let out = tmp.path().join("out");
    simulate(
        &robot,
        &[HIP_1, HIP_2, "hip_3"],
        &scenario,
        &out,
        &["--plant", "both"],
    );
    // The comparison page and each plant's own.
    let pages = files(&out, ".html");
    assert_eq!(pages.len(), 3, "{pages:?}");
    pages.iter().for_each(|p| check_page(p));
    // Every figure parses; the posture legends show the joint names as text.
    let svgs = files(&out, ".svg");
    assert!(svgs.len() >= 9, "{svgs:?}");
    for p in &svgs {
        let texts = svg_texts(p);
        if p.ends_with("posture_errors.svg") {
            for name in [HIP_1, HIP_2] {
                assert!(
                    texts.iter().any(|t| t.contains(name)),
                    "{p:?}: no `{name}` in {texts:?}"
                );
            }
        }
    }
    // The CSV reads back to the columns and values of the plain ROAMeR's.
    let plain = tmp.path().join("plain");
    let plain_sc = tmp.path().join("plain.yaml");
    std::fs::write(&plain_sc, short_scenario("plain")).unwrap();
    let roamer = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/roamer.urdf");
    // (Its overlay, robots/roamer.overlay.yaml, names the hips.)
    let table = simulate(&roamer, &[], &plain_sc, &plain, &[]);
    // The summary table's headers fit any robot with posture joints, each value its unit.
    let lines: Vec<&str> = table.lines().collect();
    let header = lines.iter().find(|l| l.starts_with("scheme ")).unwrap();
    for col in [
        "path RMS",
        "heading RMS",
        "posture RMS",
        "slip max",
        "support side",
    ] {
        assert!(header.contains(col), "no `{col}`: {header}");
    }
    assert!(
        !header.contains("hip") && !header.contains("triangle"),
        "{header}"
    );
    let row = lines.iter().find(|l| l.starts_with("scheme1 ")).unwrap();
    for unit in [" mm ", " mrad ", " rad ", " m/s ", " m"] {
        assert!(row.contains(unit), "no `{unit}`: {row}");
    }
    assert_eq!(row.matches(" m/s ").count(), 1, "{row}");
    let (hostile_header, hostile_rows) = read_csv(&out.join("kinematic/scheme1.csv"));
    let (plain_header, plain_rows) = read_csv(&plain.join("scheme1.csv"));
    let renamed: Vec<String> = plain_header
        .iter()
        .map(|h| {
            [("hip_1", HIP_1), ("hip_2", HIP_2), ("wheel_3", WHEEL_3)]
                .iter()
                .fold(h.clone(), |h, (from, to)| match h.strip_suffix(from) {
                    Some(prefix) if prefix.ends_with('_') => format!("{prefix}{to}"),
                    _ => h,
                })
        })
        .collect();
    assert_eq!(hostile_header, renamed);
    for name in ["q_a,\"b\"", "qdot_cmd_h<2>&\"x</script><!--", "q_w&'3\n"] {
        assert!(
            hostile_header.iter().any(|h| h == name),
            "no column `{name}`"
        );
    }
    assert_eq!(hostile_rows.len(), 301);
    assert_eq!(hostile_rows, plain_rows);
}

#[test]
fn a_sweep_figure_shows_a_hostile_scenario_name_as_text() {
    let tmp = tempfile::tempdir().unwrap();
    let (robot, scenario) = hostile_files(tmp.path());
    let out = tmp.path().join("out");
    simulate(
        &robot,
        &[HIP_1, HIP_2, "hip_3"],
        &scenario,
        &out,
        &["--sweep", "mu=0.5,1"],
    );
    let texts = svg_texts(&out.join("sweep_mu.svg"));
    assert!(
        texts
            .iter()
            .any(|t| t.contains(ROBOT) && t.contains(SCENARIO)),
        "{texts:?}"
    );
    let (header, rows) = read_csv(&out.join("sweep_mu.csv"));
    assert_eq!(header.len(), 14);
    assert_eq!(rows.len(), 3);
}
