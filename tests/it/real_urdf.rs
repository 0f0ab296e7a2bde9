//! The real-world URDF corpus (`tests/fixtures/real-urdf`, copied byte-identical from
//! `shared/real-urdf`, sources and licences in its SOURCES.md): each file either loads
//! with the right wheels and branches or fails with a message that says what to do.

use awr_model::{LoadOptions, load};
use std::path::Path;

fn corpus(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/real-urdf")
        .join(name)
}

/// (file, wheel joints in file order, branches' movable joints joined, planar)
fn expect_loads(file: &str, wheels: &[&str], planar: bool) -> awr_model::Robot {
    let robot =
        load(&corpus(file), &LoadOptions::default()).unwrap_or_else(|e| panic!("{file}: {e}"));
    let names: Vec<&str> = robot
        .wheels
        .iter()
        .map(|w| robot.joints[w.joint].name.as_str())
        .collect();
    assert_eq!(names, wheels, "{file}: wheels");
    assert_eq!(robot.branches.len(), wheels.len());
    assert_eq!(robot.is_planar(), planar, "{file}: planar");
    robot
}

fn chain(robot: &awr_model::Robot, branch: usize) -> Vec<&str> {
    robot
        .movable_joints(&robot.branches[branch])
        .iter()
        .map(|&j| robot.joints[j].name.as_str())
        .collect()
}

#[test]
fn turtlebot3_diff_drive() {
    let r = expect_loads(
        "turtlebot3_burger_diffdrive.urdf",
        &["wheel_left_joint", "wheel_right_joint"],
        true,
    );
    assert_eq!(r.links[r.chassis].name, "base_footprint");
    assert_eq!(r.value(&r.wheels[0].radius), 0.033);
    assert_eq!(chain(&r, 0), ["wheel_left_joint"]);
}

#[test]
fn husky_skid_steer_with_unexpanded_imu_xacro() {
    let r = expect_loads(
        "husky_skidsteer_pybullet.urdf",
        &[
            "front_left_wheel",
            "front_right_wheel",
            "rear_left_wheel",
            "rear_right_wheel",
        ],
        true,
    );
    assert_eq!(r.value(&r.wheels[0].radius), 0.17775);
    assert!(
        r.warnings
            .iter()
            .any(|w| w.element == "joint `imu_joint`" && w.message.contains("xacro"))
    );
    // Transmissions name the four wheel joints: they are the actuated ones.
    let actuated: Vec<&str> = r
        .joints
        .iter()
        .filter(|j| j.actuated)
        .map(|j| j.name.as_str())
        .collect();
    assert_eq!(actuated.len(), 4);
}

#[test]
fn racecar_ackermann() {
    let r = expect_loads(
        "racecar_ackermann_pybullet.urdf",
        &[
            "left_rear_wheel_joint",
            "right_rear_wheel_joint",
            "left_front_wheel_joint",
            "right_front_wheel_joint",
        ],
        true,
    );
    assert_eq!(
        chain(&r, 2),
        ["left_steering_hinge_joint", "left_front_wheel_joint"]
    );
    // The collision cylinder sits 0.0225 m along the axle from the link origin.
    assert!(
        (r.wheels[0].axle_offset.abs() - 0.0225).abs() < 1e-12,
        "{}",
        r.wheels[0].axle_offset
    );
}

#[test]
fn curio_rocker_bogie_shares_rockers_and_bogies() {
    let r = expect_loads(
        "curio_sawppy_rocker_bogie.urdf",
        &[
            "front_left_wheel_joint",
            "front_right_wheel_joint",
            "mid_left_wheel_joint",
            "mid_right_wheel_joint",
            "back_left_wheel_joint",
            "back_right_wheel_joint",
        ],
        false,
    );
    assert_eq!(
        chain(&r, 4),
        [
            "left_rocker_joint",
            "left_bogie_joint",
            "back_left_corner_joint",
            "back_left_wheel_joint"
        ]
    );
    assert!(r.is_shared(r.joint("left_rocker_joint").unwrap()));
    assert!(r.is_shared(r.joint("left_bogie_joint").unwrap()));
    assert!(!r.is_shared(r.joint("front_left_corner_joint").unwrap()));
    // The differential bar is on no branch.
    let diff = r.joint("diff_brace_joint").unwrap();
    assert!(!r.assembled_joints().contains(&diff));
}

#[test]
fn pr2_two_wheels_per_powered_caster() {
    let r = expect_loads(
        "pr2_powered_casters.urdf",
        &[
            "fl_caster_l_wheel_joint",
            "fl_caster_r_wheel_joint",
            "fr_caster_l_wheel_joint",
            "fr_caster_r_wheel_joint",
            "bl_caster_l_wheel_joint",
            "bl_caster_r_wheel_joint",
            "br_caster_l_wheel_joint",
            "br_caster_r_wheel_joint",
        ],
        true,
    );
    assert_eq!(
        chain(&r, 1),
        ["fl_caster_rotation_joint", "fl_caster_r_wheel_joint"]
    );
    assert!(r.is_shared(r.joint("fl_caster_rotation_joint").unwrap()));
    assert_eq!(r.assembled_joints().len(), 12);
    assert_eq!(r.joints.len(), 90);
}

#[test]
fn mpo700_sphere_wheels_on_revolute_joints() {
    let r = expect_loads(
        "neobotix_mpo700_steered_modules.urdf",
        &[
            "mpo_700_wheel_front_left_joint",
            "mpo_700_wheel_front_right_joint",
            "mpo_700_wheel_back_left_joint",
            "mpo_700_wheel_back_right_joint",
        ],
        true,
    );
    assert_eq!(r.value(&r.wheels[0].radius), 0.09);
    assert_eq!(r.wheels[0].radius_source, "collision sphere");
    assert_eq!(r.links[r.chassis].name, "base_link");
}

#[test]
fn pioneer_with_fixed_drive_wheels_is_refused_with_advice() {
    let e = load(
        &corpus("pioneer3dx_diffdrive_swivel_caster.urdf"),
        &LoadOptions::default(),
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("joint `left_hub_joint`") && text.contains("joint `right_hub_joint`"),
        "{text}"
    );
    assert!(text.contains("make this joint"), "{text}");
    assert!(e.diagnostics.iter().all(|d| d.line.is_some()), "{text}");
}
