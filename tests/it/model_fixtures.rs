//! Fixture files: every bad fixture exits 1 with its snapshotted message and no panic;
//! every good fixture loads and its `awr check` report is snapshotted; the ROAMeR's URDF
//! and YAML describe the same branches.

use crate::common::awr;

macro_rules! bad {
    ($($name:ident => $file:literal,)*) => {
        $(
            #[test]
            fn $name() {
                let path = concat!("tests/fixtures/bad/", $file);
                let run = awr(&["check", path]);
                assert_eq!(run.code, 1, "{path}: expected exit 1\n{}", run.stderr);
                assert!(!run.stderr.contains("panicked"), "{path} panicked: {}", run.stderr);
                assert!(run.stderr.contains(path), "the message names the file: {}", run.stderr);
                insta::assert_snapshot!(concat!("bad_", stringify!($name)), run.stderr);
            }
        )*
        const BAD_FILES: &[&str] = &[$($file),*];
    };
}

bad! {
    bad_radius => "bad_radius.urdf",
    cycle => "cycle.urdf",
    deep_chain => "deep_chain.yaml",
    dh_and_origin => "dh_and_origin.yaml",
    duplicate_names => "duplicate_names.urdf",
    fixed_drive_wheel => "fixed_drive_wheel.urdf",
    flat_axle => "flat_axle.yaml",
    huge_numbers => "huge_numbers.urdf",
    huge_numbers_yaml => "huge_numbers.yaml",
    inf_limit => "inf_limit.yaml",
    floating_in_branch => "floating_in_branch.urdf",
    malformed_xml => "malformed_xml.urdf",
    malformed_yaml => "malformed_yaml.yaml",
    many_errors => "many_errors.yaml",
    mesh_wheel => "mesh_wheel.urdf",
    missing_joint_type => "missing_joint_type.urdf",
    missing_name => "missing_name.urdf",
    missing_radius => "missing_radius.urdf",
    nan_limit => "nan_limit.urdf",
    nan_origin => "nan_origin.urdf",
    nan_radius => "nan_radius.urdf",
    no_axis_wheel => "no_axis_wheel.urdf",
    negative_mass => "negative_mass.urdf",
    no_wheel => "no_wheel.urdf",
    roller_along_axle => "roller_along_axle.yaml",
    two_parents => "two_parents.urdf",
    typo_joint_type => "typo_joint_type.urdf",
    two_roots => "two_roots.urdf",
    unknown_field => "unknown_field.yaml",
    unknown_link => "unknown_link.urdf",
    unknown_parameter => "unknown_parameter.yaml",
    vector_count => "vector_count.urdf",
    wheel_off_axle => "wheel_off_axle.urdf",
    xacro_file => "xacro_file.urdf.xacro",
    xacro_in_branch => "xacro_in_branch.urdf",
    xacro_macros => "xacro_macros.urdf",
    zero_axis => "zero_axis.urdf",
    zero_radius => "zero_radius.yaml",
}

#[test]
fn every_bad_fixture_has_a_test() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/bad");
    let mut files: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    let mut listed: Vec<String> = BAD_FILES.iter().map(|s| s.to_string()).collect();
    listed.sort();
    assert_eq!(files, listed, "add a bad!{{}} line for each fixture file");
}

/// No message of any bad fixture shows a parser's internals (serde's "custom:", token
/// dumps): every error names file, element and, for URDF, the line.
#[test]
fn no_message_shows_parser_internals() {
    for file in BAD_FILES {
        let path = format!("tests/fixtures/bad/{file}");
        let run = awr(&["check", &path]);
        for bad in [
            "custom:",
            "XmlEvent",
            "Expected token",
            "invalid float literal",
        ] {
            assert!(!run.stderr.contains(bad), "{path}: {}", run.stderr);
        }
        if file.ends_with(".urdf") {
            for line in run.stderr.lines().filter(|l| l.starts_with("error:")) {
                let rest = &line["error: ".len() + path.len()..];
                let has_line =
                    rest.starts_with(':') && rest[1..].starts_with(|c: char| c.is_ascii_digit());
                let whole_robot = rest.starts_with(": robot:") || rest.starts_with(": file:");
                assert!(has_line || whole_robot, "{path}: no line in `{line}`");
            }
        }
    }
}

#[test]
fn duplicate_limit_reads_the_first_and_warns() {
    let run = awr(&["check", "tests/fixtures/good/duplicate_limit.urdf"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("duplicate_limit.urdf:9: joint `steer`: second <limit>"),
        "{}",
        run.stderr
    );
    let path = std::path::Path::new("tests/fixtures/good/duplicate_limit.urdf");
    let r = awr_model::load(path, &Default::default()).unwrap();
    let steer = &r.joints[r.joint("steer").unwrap()];
    assert_eq!(
        (
            steer.limits.lower,
            steer.limits.upper,
            steer.limits.velocity
        ),
        (-1.0, 1.0, 2.0)
    );
}

#[test]
fn a_cylinder_across_its_joint_is_explained() {
    let run = awr(&["check", "tests/fixtures/good/one_wheel_across.urdf"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains(
            "joint `rear_spin`: not taken as a wheel: cylinder axis -y in link frame, joint axis (1,0,0) (no <axis>: the URDF default x)"
        ),
        "{}",
        run.stderr
    );
    // Accepted through --wheel, the same geometry draws a warning.
    let run = awr(&[
        "check",
        "tests/fixtures/good/one_wheel_across.urdf",
        "--wheel",
        "rear_spin=0.1",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains("joint `rear_spin`: wheel given by override, but its cylinder runs across the joint axis"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_steering_joint_on_the_axle_is_named_with_its_wheel() {
    let run = awr(&["check", "tests/fixtures/good/coaxial_steer.yaml"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains(
            "coaxial_steer.yaml:14: joint `steer`: turns about the axle of wheel joint `front_wheel`"
        ),
        "{}",
        run.stderr
    );
}

#[test]
fn many_errors_are_all_reported() {
    let run = awr(&["check", "tests/fixtures/bad/many_errors.yaml"]);
    assert!(run.stderr.matches("error:").count() >= 5, "{}", run.stderr);
}

#[test]
fn oversized_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-big");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.urdf");
    let mut text = String::from("<robot name=\"big\">\n");
    while text.len() <= (awr_model::MAX_FILE_BYTES as usize) {
        text.push_str("<!-- padding padding padding padding padding padding padding padding -->\n");
    }
    text.push_str("</robot>\n");
    std::fs::write(&path, text).unwrap();
    let run = awr(&["check", path.to_str().unwrap()]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.contains("16 MiB limit"), "{}", run.stderr);
}

#[test]
fn bad_usage_exits_2() {
    assert_eq!(awr(&["check"]).code, 2);
    assert_eq!(awr(&["frobnicate"]).code, 2);
    assert_eq!(
        awr(&["check", "robots/roamer.urdf", "--wheel", "nonsense"]).code,
        2
    );
}

#[test]
fn unknown_extension_is_bad_input() {
    let run = awr(&["check", "README.md"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
}

macro_rules! good {
    ($($name:ident => [$($arg:literal),*],)*) => {
        $(
            #[test]
            fn $name() {
                let run = awr(&["check", $($arg),*]);
                assert_eq!(run.code, 0, "{}", run.stderr);
                insta::assert_snapshot!(concat!("good_", stringify!($name)), run.stdout);
            }
        )*
    };
}

good! {
    mesh_wheels_with_overlay => ["tests/fixtures/good/mesh_wheels.urdf", "--overlay", "tests/fixtures/good/mesh_wheels.overlay.yaml"],
    rocker => ["tests/fixtures/good/rocker.yaml"],
    tricopy => ["tests/fixtures/good/tricopy.yaml"],
    roamer_urdf => ["robots/roamer.urdf"],
    roamer_yaml => ["robots/roamer.yaml"],
}

/// Good fixtures that load with a warning: exit 0, the warnings (standard error) snapshotted.
macro_rules! warned {
    ($($name:ident => $file:literal,)*) => {
        $(
            #[test]
            fn $name() {
                let path = concat!("tests/fixtures/good/", $file);
                let run = awr(&["check", path]);
                assert_eq!(run.code, 0, "{path}: {}", run.stderr);
                assert!(run.stderr.contains("warning:"), "{path}: {}", run.stderr);
                insta::assert_snapshot!(concat!("warned_", stringify!($name)), run.stderr);
            }
        )*
    };
}

warned! {
    millimetres => "millimetres.urdf",
    impossible_inertia => "impossible_inertia.urdf",
}

/// A roller angle along the axle is refused wherever it is given: an overlay (bad input,
/// naming the overlay) and `--roller` (bad usage); the YAML `roller:` is a bad fixture.
#[test]
fn a_roller_along_the_axle_is_refused_in_overlays_and_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-roller-axle");
    std::fs::create_dir_all(&dir).unwrap();
    let overlay = dir.join("rollers.overlay.yaml");
    std::fs::write(&overlay, "rollers:\n  left_wheel_joint: pi/2\n").unwrap();
    let run = awr(&[
        "check",
        "robots/diffdrive.urdf",
        "--overlay",
        overlay.to_str().unwrap(),
    ]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("rollers.overlay.yaml") && run.stderr.contains("along the axle"),
        "{}",
        run.stderr
    );
    for angle in ["pi/2", "-1.5708"] {
        let flag = format!("left_wheel_joint={angle}");
        let run = awr(&["check", "robots/diffdrive.urdf", "--roller", &flag]);
        assert_eq!(run.code, 2, "{}", run.stderr);
        assert!(run.stderr.contains("along the axle"), "{}", run.stderr);
    }
    let run = awr(&[
        "check",
        "robots/diffdrive.urdf",
        "--roller",
        "left_wheel_joint=pi/4",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn mesh_wheels_with_flag() {
    let run = awr(&[
        "check",
        "tests/fixtures/good/mesh_wheels.urdf",
        "--wheel",
        "left_wheel_joint=0.1",
        "--wheel",
        "right_wheel_joint=0.1",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("left_wheel_joint: radius 0.1 m, from override")
    );
}

/// The branch lines of a check report (joint name, type, axis, tags), without the file line.
fn branch_lines(report: &str) -> Vec<String> {
    report
        .lines()
        .filter(|l| l.starts_with("    "))
        .map(|l| {
            l.split_whitespace()
                .filter(|w| *w != "posture")
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect()
}

#[test]
fn roamer_urdf_and_yaml_have_the_same_branches() {
    let u = awr(&["check", "robots/roamer.urdf"]);
    let y = awr(&["check", "robots/roamer.yaml"]);
    assert_eq!(u.code, 0);
    assert_eq!(y.code, 0);
    let bu = branch_lines(&u.stdout);
    assert_eq!(bu, branch_lines(&y.stdout));
    assert_eq!(bu.len(), 12, "3 branches of mount, hip, steer, wheel");
    for i in 1..=3 {
        assert!(u.stdout.contains(&format!("wheel_{i}: radius 0.05 m")));
        assert!(y.stdout.contains(&format!("wheel_{i}: radius 0.05 m (r)")));
    }
    assert!(y.stdout.contains(
        "hip_1                    revolute   axis (0, 0, 1)               actuated posture"
    ));
}
