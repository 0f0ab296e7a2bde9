//! YAML features users rely on, through the robot reader: anchors, aliases and merge keys
//! give the model the written-out file gives; YAML 1.1 boolean spellings stay text (a
//! parameter may be called `y`); `.inf` and `.nan` reach awr's checks, which name the
//! element and its line; a repeated key is an error with its line.

use awr_model::{Robot, load_yaml_str};

const WRITTEN_OUT: &str = "\
name: anchors
parameters: { r: 0.05, y: 0.2 }
branches:
  - name: left
    joints:
      - name: left_wheel
        type: continuous
        origin: { xyz: [0, y, 0.05], rpy: [pi/2, 0, 0] }
        link: { inertial: { mass: 0.5, inertia: [0.001, 0, 0, 0.001, 0, 0.002] } }
        wheel: { radius: r }
  - name: right
    joints:
      - name: right_wheel
        type: continuous
        origin: { xyz: [0, -y, 0.05], rpy: [pi/2, 0, 0] }
        link: { inertial: { mass: 0.5, inertia: [0.001, 0, 0, 0.001, 0, 0.002] } }
        wheel: { radius: r }
";

const WITH_ANCHORS: &str = "\
name: anchors
parameters: { r: 0.05, y: 0.2 }
branches:
  - name: left
    joints:
      - &wheel
        name: left_wheel
        type: continuous
        origin: { xyz: [0, y, 0.05], rpy: &rpy [pi/2, 0, 0] }
        link: &link { inertial: { mass: 0.5, inertia: [0.001, 0, 0, 0.001, 0, 0.002] } }
        wheel: { radius: r }
  - name: right
    joints:
      - <<: *wheel
        name: right_wheel
        origin: { xyz: [0, -y, 0.05], rpy: *rpy }
        link: *link
";

fn model(r: &Robot) -> String {
    format!("{:?} {:?} {:?} {:?}", r.joints, r.links, r.wheels, r.params)
}

#[test]
fn anchors_aliases_and_merge_keys_give_the_written_out_model() {
    let a = load_yaml_str("written_out.yaml", WRITTEN_OUT).unwrap_or_else(|e| panic!("{e}"));
    let b = load_yaml_str("anchors.yaml", WITH_ANCHORS).unwrap_or_else(|e| panic!("{e}"));
    // Joint lines differ (the merged joint starts elsewhere); everything else is equal.
    let strip = |mut r: Robot| {
        for j in &mut r.joints {
            j.line = None;
        }
        model(&r)
    };
    assert_eq!(strip(a), strip(b));
}

#[test]
fn non_finite_numbers_are_refused_with_element_and_line() {
    let text = WRITTEN_OUT.replace(
        "radius: r }\n  - name: right",
        "radius: .inf }\n  - name: right",
    );
    let e = load_yaml_str("inf.yaml", &text).unwrap_err().to_string();
    assert!(
        e.contains("inf.yaml:10: joint `left_wheel`: wheel.radius is inf"),
        "{e}"
    );
    let text = WRITTEN_OUT.replace("mass: 0.5", "mass: .nan");
    let e = load_yaml_str("nan.yaml", &text).unwrap_err().to_string();
    assert!(e.contains("joint `left_wheel`"), "{e}");
}

#[test]
fn repeated_keys_are_errors_with_their_line() {
    let text = WRITTEN_OUT.replace(
        "parameters: { r: 0.05, y: 0.2 }",
        "parameters: { r: 0.05, y: 0.2 }\nname: again",
    );
    let e = load_yaml_str("twice.yaml", &text).unwrap_err();
    assert_eq!(e.diagnostics.len(), 1, "{e}");
    assert_eq!(e.diagnostics[0].line, Some(3), "{e}");
}
