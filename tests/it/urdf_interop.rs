//! urdf-rs interop (`awr_model::from_urdf_rs`, feature `urdf-rs`): every URDF of the
//! repository (robots/, tests/fixtures/ with the real-world corpus) that urdf-rs parses
//! gives the same model, P and Q as awr's own reader, or is refused by both, or differs
//! as documented ([`KNOWN`]); the files urdf-rs itself rejects are listed and counted.

use awr_kin::NumericModel;
use awr_model::{Geometry, LoadOptions, Robot, from_urdf_rs, load_urdf_str};
use std::path::{Path, PathBuf};

/// Files whose models differ for a reason docs/yaml-format.md states: (file, what differs).
const KNOWN: &[(&str, &str)] = &[(
    "tests/fixtures/analyze/locked_steer.urdf",
    // `<limit lower="0" upper="0">`: locked for awr's reader; urdf-rs fills absent bounds
    // with 0 too, so through it both 0 reads as "not given", unbounded.
    "lower: 0.0,",
)];

fn urdf_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            urdf_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "urdf") {
            out.push(p);
        }
    }
}

/// The model without what only the XML reader can know: lines, warnings (they cite lines
/// and `<axis>`/gazebo facts urdf-rs drops) and, for files with `<transmission>`
/// elements (which urdf-rs drops), which movable joints are actuated.
fn normalised(mut r: Robot, transmissions: bool) -> String {
    r.warnings.clear();
    for j in &mut r.joints {
        j.line = None;
        if transmissions {
            j.actuated = j.kind.is_movable();
        }
    }
    for c in &mut r.passive_contacts {
        c.line = None;
    }
    for l in &mut r.links {
        for s in l.collision.iter_mut().chain(&mut l.visual) {
            if let Geometry::Mesh { line, .. } = &mut s.geometry {
                *line = None;
            }
        }
    }
    format!("{r:#?}")
}

/// The largest |a − b| over equal-shaped matrices; NaN or a shape mismatch is infinite.
fn difference(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    if a.shape() != b.shape() {
        return f64::INFINITY;
    }
    a.iter().zip(b.iter()).fold(0.0, |m, (x, y)| {
        let d = (x - y).abs();
        if d.is_nan() { f64::INFINITY } else { m.max(d) }
    })
}

#[test]
fn urdf_rs_robots_equal_awrs_own_reading() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    urdf_files(&root.join("robots"), &mut files);
    urdf_files(&root.join("tests/fixtures"), &mut files);
    let (mut same, mut both_refuse, mut rejected, mut transmissions) = (0, 0, Vec::new(), 0);
    let mut known = 0;
    let mut failures = Vec::new();
    for path in &files {
        let rel = path
            .strip_prefix(root)
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let text = std::fs::read_to_string(path).unwrap();
        let (options, _) = LoadOptions::for_file(path).unwrap();
        let parsed = match awr_model::urdf_rs::read_from_string(&text) {
            Ok(p) => p,
            Err(e) => {
                rejected.push(format!("{rel}: {e}"));
                continue;
            }
        };
        let own = load_urdf_str(&rel, &text, &options);
        let interop = from_urdf_rs(&parsed, &rel, &options);
        let (own, interop) = match (own, interop) {
            (Ok(a), Ok(b)) => (a, b),
            (Err(_), Err(_)) => {
                both_refuse += 1;
                continue;
            }
            (a, b) => {
                failures.push(format!(
                    "{rel}: awr's reader {}, from_urdf_rs {}",
                    a.map_or_else(|e| format!("refuses ({e})"), |_| "loads".into()),
                    b.map_or_else(|e| format!("refuses ({e})"), |_| "loads".into()),
                ));
                continue;
            }
        };
        let has_transmissions = text.contains("<transmission");
        transmissions += usize::from(has_transmissions);
        // urdf-rs keeps no transmissions: where the file has some, actuation (which the
        // layout carries) is compared as "every movable joint", as for the models below.
        let actuation = |mut r: Robot| {
            if has_transmissions {
                for j in &mut r.joints {
                    j.actuated = j.kind.is_movable();
                }
            }
            r
        };
        let (own_a, interop_a) = (actuation(own.clone()), actuation(interop.clone()));
        let (na, nb) = (NumericModel::new(&own_a), NumericModel::new(&interop_a));
        let (a, b) = (
            normalised(own.clone(), has_transmissions),
            normalised(interop.clone(), has_transmissions),
        );
        if a != b {
            let at = a.lines().zip(b.lines()).position(|(x, y)| x != y);
            let show = |t: &str| {
                at.and_then(|i| t.lines().nth(i))
                    .unwrap_or("")
                    .trim()
                    .to_string()
            };
            if KNOWN.contains(&(rel.as_str(), show(&a).as_str())) {
                known += 1;
                continue;
            }
            failures.push(format!(
                "{rel}: the models differ: awr's reader `{}`, from_urdf_rs `{}`",
                show(&a),
                show(&b)
            ));
            continue;
        }
        if na.layout != nb.layout {
            failures.push(format!("{rel}: the layouts differ"));
            continue;
        }
        let (nq, nw) = (na.layout.joints.len(), own.wheels.len());
        let mut worst: f64 = 0.0;
        for k in 0..20 {
            // Spread deterministic configurations over (−3, 3) rad (and m, for sliders).
            let q: Vec<f64> = (0..nq)
                .map(|i| 3.0 * (1.7 * i as f64 + 0.9 * k as f64 + 0.3).sin())
                .collect();
            let g: Vec<f64> = (0..nw).map(|i| (0.7 * i as f64 + k as f64).cos()).collect();
            let (pa, qa) = na.matrices(&q, &g).unwrap();
            let (pb, qb) = nb.matrices(&q, &g).unwrap();
            worst = worst.max(difference(&pa, &pb)).max(difference(&qa, &qb));
        }
        if worst > 1e-12 {
            failures.push(format!("{rel}: P or Q differ by {worst:e}"));
            continue;
        }
        same += 1;
    }
    eprintln!(
        "{} URDF files: {same} same model, P and Q ({transmissions} with <transmission>, actuation not compared); {known} known difference; {both_refuse} refused by both readers; {} rejected by urdf-rs:\n  {}",
        files.len(),
        rejected.len(),
        rejected.join("\n  ")
    );
    assert!(failures.is_empty(), "{failures:#?}");
    // The counts as measured: a change in either reader shows here.
    assert_eq!(
        (files.len(), same, known, both_refuse, rejected.len()),
        (51, 18, 1, 20, 12),
        "rejected by urdf-rs: {rejected:#?}"
    );
}
