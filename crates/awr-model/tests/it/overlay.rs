//! The one precedence of load options (`LoadOptions::merged_for_file`, what the CLI and
//! awr-build both call): an explicit overlay replaces the one beside the file, and the
//! command line's wheel radii and roller angles win over an overlay's for the same joint.

use awr_model::{LoadOptions, RollerOverride, WheelOverride};

fn radius(robot: &awr_model::Robot, joint: &str) -> f64 {
    let w = robot
        .wheels
        .iter()
        .find(|w| robot.joints[w.joint].name == joint)
        .unwrap();
    robot.value(&w.radius)
}

#[test]
fn explicit_options_win_over_overlays() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-overlay-precedence");
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = dir.join("r.urdf");
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/diffdrive.urdf");
    std::fs::copy(root, &urdf).unwrap();
    std::fs::write(
        dir.join("r.overlay.yaml"),
        "wheels:\n  left_wheel_joint: 0.2\n  right_wheel_joint: 0.25\nrollers:\n  left_wheel_joint: pi/4\n",
    )
    .unwrap();
    let other = dir.join("other.yaml");
    std::fs::write(&other, "wheels:\n  right_wheel_joint: 0.4\n").unwrap();
    let explicit = LoadOptions {
        wheels: vec![WheelOverride {
            joint: "left_wheel_joint".into(),
            radius: 0.3,
        }],
        rollers: vec![RollerOverride {
            joint: "left_wheel_joint".into(),
            angle: 0.0,
        }],
        ..Default::default()
    };
    // The sibling overlay, the explicit options over it.
    let (o, used) = LoadOptions::merged_for_file(&urdf, None, &explicit).unwrap();
    assert_eq!(used.as_deref(), Some(dir.join("r.overlay.yaml").as_path()));
    let r = awr_model::load(&urdf, &o).unwrap();
    assert_eq!(
        (
            radius(&r, "left_wheel_joint"),
            radius(&r, "right_wheel_joint")
        ),
        (0.3, 0.25)
    );
    let left = r
        .wheels
        .iter()
        .find(|w| r.joints[w.joint].name == "left_wheel_joint")
        .unwrap();
    assert_eq!(
        left.kind,
        awr_model::WheelKind::Swedish {
            roller: awr_model::Value::Const(0.0)
        }
    );
    assert_eq!(o.rollers.len(), 1);
    // An explicit overlay replaces the sibling one.
    let (o, used) = LoadOptions::merged_for_file(&urdf, Some(&other), &explicit).unwrap();
    assert_eq!(used.as_deref(), Some(other.as_path()));
    let r = awr_model::load(&urdf, &o).unwrap();
    assert_eq!(
        (
            radius(&r, "left_wheel_joint"),
            radius(&r, "right_wheel_joint")
        ),
        (0.3, 0.4)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
