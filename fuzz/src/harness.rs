//! One function per fuzz target: feed bytes to an awr entry point and check what every
//! input must satisfy (no panic, errors never empty, errors name the file). Shared by the
//! libFuzzer targets (`fuzz/fuzz_targets/*.rs`) and the replay test
//! (`tests/it/fuzz_corpus.rs`).

use awr_model::{LoadErrors, LoadOptions};

/// A target's body.
pub type Target = fn(&[u8]);

/// Targets by name, as in `fuzz/fuzz_targets/` and `fuzz/corpus/`.
pub const TARGETS: [(&str, Target); 6] = [
    ("urdf", urdf),
    ("yaml", yaml),
    ("overlay", overlay),
    ("scenario", scenario),
    ("sym_parse", sym_parse),
    ("pipeline", pipeline),
];

fn check_errors(e: &LoadErrors, file: &str) {
    assert!(
        !e.diagnostics.is_empty(),
        "an Err holds at least one diagnostic"
    );
    for d in &e.diagnostics {
        assert_eq!(d.file, file, "{d}");
        assert!(!d.message.contains("custom:"), "parser internals: {d}");
    }
}

/// The URDF loader.
pub fn urdf(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = awr_model::load_urdf_str("fuzz.urdf", text, &LoadOptions::default()) {
        check_errors(&e, "fuzz.urdf");
    }
}

/// The YAML loader.
pub fn yaml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = awr_model::load_yaml_str("fuzz.yaml", text) {
        check_errors(&e, "fuzz.yaml");
    }
}

/// Overlays: parsed, then applied to the mesh-wheel fixture.
pub fn overlay(data: &[u8]) {
    const MESH: &str = include_str!("../../tests/fixtures/good/mesh_wheels.urdf");
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut options = LoadOptions::default();
    match options.add_overlay_str("fuzz.overlay.yaml", text) {
        Err(e) => check_errors(&e, "fuzz.overlay.yaml"),
        Ok(()) => {
            if let Err(e) = awr_model::load_urdf_str("mesh.urdf", MESH, &options) {
                check_errors(&e, "mesh.urdf");
            }
        }
    }
}

/// Scenario files: parsed and checked; a valid one is asked for its references.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(s) = awr_sim::Scenario::parse("fuzz.yaml", text) {
        for t in [0.0, s.dt, s.duration] {
            let (p, v) = s.reference(t);
            assert!(
                p.iter().chain(&v).all(|x| x.is_finite()),
                "{p:?} {v:?} at {t}"
            );
            let (a, b) = s.posture_reference(t);
            assert!(a.is_finite() && b.is_finite());
        }
    }
}

/// The awr-sym expression parser, then differentiation and evaluation of what it accepts.
pub fn sym_parse(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if text.len() > 4096 {
        return;
    }
    if let Ok(e) = awr_sym::Expr::parse(text) {
        let _ = e.diff(&awr_sym::Symbol::new("x")).eval(&|_| 0.5);
        let _ = e.eval(&|_| 0.25);
    }
}

/// The whole pipeline: load (first byte even: YAML, odd: URDF) → derive → generate.
pub fn pipeline(data: &[u8]) {
    let Some((&first, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    let loaded = if first % 2 == 0 {
        awr_model::load_yaml_str("fuzz.yaml", text)
    } else {
        awr_model::load_urdf_str("fuzz.urdf", text, &LoadOptions::default())
    };
    let Ok(robot) = loaded else {
        return;
    };
    // Big robots are slow to derive symbolically, not wrong: keep executions fast.
    if robot.joints.len() > 40 {
        return;
    }
    let Ok(model) = awr_kin::ConstraintModel::derive(&robot) else {
        return;
    };
    let _ = awr_codegen::generate(&model, &awr_codegen::Options::new("fuzz.yaml"));
}
