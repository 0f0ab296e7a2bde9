//! The CLI's own rules: a closed standard output (`awr … | head -1`) ends a command quietly
//! with status 0, `generate` takes absolute paths and keeps machine paths out of the header,
//! and `--q`/`--gamma`/`--wheel` values that cannot mean what the user meant are said so.

use crate::common::awr;
use std::io::BufRead as _;
use std::process::{Command, Stdio};

/// Spawn `awr ARGS…` with piped stdout/stderr in the workspace root.
fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_awr"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("awr binary runs")
}

/// Wait for the child; its exit code and standard error.
fn finish(child: std::process::Child) -> (Option<i32>, String) {
    let out = child.wait_with_output().expect("awr exits");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn head_one_does_not_panic() {
    let mut child = spawn(&["derive", "robots/rocker_bogie.urdf"]);
    let stdout = child.stdout.take().expect("piped stdout");
    let mut line = String::new();
    std::io::BufReader::new(stdout)
        .read_line(&mut line)
        .expect("one line");
    assert!(!line.is_empty());
    // The reader is dropped here: the rest of the output meets a closed pipe.
    let (code, stderr) = finish(child);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(code, Some(0), "{stderr}");
}

#[test]
fn a_reader_gone_before_any_output_is_not_an_error() {
    // Deterministic form of `| head -1`: the pipe is closed before awr writes its first
    // byte, so every command's first write meets EPIPE.
    for args in [
        &["derive", "robots/rocker_bogie.urdf"][..],
        &["check", "robots/roamer.yaml"],
        &["constraints", "robots/swerve.urdf"],
        &["constraints", "robots/swerve.urdf", "--json"],
        &["generate", "robots/tricycle.urdf"],
        &["analyze", "robots/diffdrive.urdf"],
    ] {
        let mut child = spawn(args);
        drop(child.stdout.take());
        let (code, stderr) = finish(child);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(code, Some(0), "{args:?}: {stderr}");
    }
}

#[test]
fn generate_takes_absolute_paths_and_writes_no_machine_path() {
    let root = env!("CARGO_MANIFEST_DIR");
    let abs = format!("{root}/robots/tricycle.urdf");
    let run = awr(&["generate", &abs]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let first = run.stdout.lines().next().unwrap_or_default();
    assert!(
        first.contains(" from robots/tricycle.urdf; "),
        "inside the current directory: the relative path: {first}"
    );
    // The same header as the relative spelling, so the checked-in module is reproduced.
    assert_eq!(
        run.stdout,
        awr(&["generate", "robots/tricycle.urdf"]).stdout
    );
    // Outside the current directory: the file name only, never the machine's path.
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-cli-gen");
    std::fs::create_dir_all(&dir).unwrap();
    let outside = dir.join("tricycle.urdf");
    std::fs::copy(format!("{root}/robots/tricycle.urdf"), &outside).unwrap();
    let run = awr(&["generate", outside.to_str().unwrap()]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let first = run.stdout.lines().next().unwrap_or_default();
    assert!(first.contains(" from tricycle.urdf; "), "{first}");
    assert!(
        !run.stdout.contains(dir.to_str().unwrap()),
        "{}",
        run.stdout
    );
    assert!(!run.stdout.contains(root), "{}", run.stdout);
}

/// The four-mesh-wheel rover with an arm and a sensor mast, all its wheels given.
const ROVER: &[&str] = &[
    "tests/fixtures/good/mesh_rover_arm.urdf",
    "--wheel",
    "fl_wheel_joint=0.1",
    "--wheel",
    "fr_wheel_joint=0.1",
    "--wheel",
    "rl_wheel_joint=0.1",
    "--wheel",
    "rr_wheel_joint=0.1",
];

fn constraints(extra: &[&str]) -> crate::common::Run {
    let mut args = vec!["constraints"];
    args.extend_from_slice(ROVER);
    args.extend_from_slice(extra);
    awr(&args)
}

#[test]
fn q_on_a_joint_off_the_wheel_branches_warns_and_runs() {
    let plain = constraints(&[]);
    assert_eq!(plain.code, 0, "{}", plain.stderr);
    let run = constraints(&["--q", "arm_shoulder=0.3", "--q", "mast_lift=0.2"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert_eq!(run.stdout, plain.stdout, "they cannot change P or Q");
    for (name, line) in [("arm_shoulder", 23), ("mast_lift", 28)] {
        assert!(
            run.stderr.contains(&format!(
                "warning: tests/fixtures/good/mesh_rover_arm.urdf:{line}: joint `{name}`: --q {name}="
            )) && run.stderr.contains(&format!(
                "`{name}` is not on a wheel branch: it does not affect the rolling constraints"
            )),
            "{}",
            run.stderr
        );
    }
    assert!(!run.stderr.contains("no such joint"), "{}", run.stderr);
    // The same for --gamma (the rover is planar: the value is never used).
    let run = constraints(&["--gamma", "arm_shoulder=0.3"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr
            .contains("`arm_shoulder` is not on a wheel branch")
    );
}

#[test]
fn unknown_fixed_and_repeated_names_are_usage_errors() {
    let run = constraints(&["--q", "elbow=0.3"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains("--q elbow: no such joint"),
        "{}",
        run.stderr
    );
    let run = constraints(&["--q", "camera_mount=0.3"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("fixed joint"), "{}", run.stderr);
    let run = constraints(&["--q", "arm_shoulder=0.3", "--q", "arm_shoulder=0.2"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(
        run.stderr.contains(
            "--q arm_shoulder is given twice (`arm_shoulder=0.3` and `arm_shoulder=0.2`)"
        ),
        "{}",
        run.stderr
    );
    let run = awr(&[
        "constraints",
        "robots/rocker_bogie.urdf",
        "--q",
        "bogie_left=0.1",
        "--q",
        "bogie_left = 0.1",
    ]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    assert!(run.stderr.contains("given twice"), "{}", run.stderr);
    for gamma in [
        &["--gamma", "wheel_mr=0.1", "--gamma", "wheel_mr=0.2"][..],
        &["--gamma", "no_wheel=0.1"],
        &["--gamma", "bogie_left=0.1"],
    ] {
        let mut args = vec!["constraints", "robots/rocker_bogie.urdf"];
        args.extend_from_slice(gamma);
        let run = awr(&args);
        assert_eq!(run.code, 2, "{gamma:?}: {}", run.stderr);
    }
}

#[test]
fn q_outside_the_joint_limits_warns_with_the_limits() {
    // The mast of the rover: limits [0, 0.4], line 28.
    let run = constraints(&["--q", "mast_lift=0.6"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stderr.contains(
            "warning: tests/fixtures/good/mesh_rover_arm.urdf:28: joint `mast_lift`: --q mast_lift=0.6: outside the joint's limits [0, 0.4]"
        ),
        "{}",
        run.stderr
    );
    // A joint of the model: ROAMeR's hip limits come from the YAML file.
    let inside = awr(&["constraints", "robots/roamer.yaml", "--q", "hip_1=0.1"]);
    assert_eq!(inside.code, 0, "{}", inside.stderr);
    assert!(!inside.stderr.contains("limits"), "{}", inside.stderr);
    let outside = awr(&["constraints", "robots/roamer.yaml", "--q", "hip_1=100"]);
    assert_eq!(outside.code, 0, "{}", outside.stderr);
    assert!(
        outside
            .stderr
            .contains("joint `hip_1`: --q hip_1=100: outside the joint's limits [-2.2, 2.2]"),
        "{}",
        outside.stderr
    );
}

#[test]
fn wheel_radii_for_only_some_mesh_wheels_name_the_rest() {
    let run = awr(&[
        "check",
        "tests/fixtures/good/mesh_rover_arm.urdf",
        "--wheel",
        "fl_wheel_joint=0.1",
        "--wheel",
        "rr_wheel_joint=0.1",
    ]);
    // The other two wheels' meshes are not found (no package path): errors, each naming
    // the mesh, the link, the line and the joint to give a radius for.
    assert_eq!(run.code, 1, "{}", run.stderr);
    for (line, wheel) in [(7, "fr_wheel"), (8, "rl_wheel")] {
        assert!(
            run.stderr.contains(&format!(
                "error: tests/fixtures/good/mesh_rover_arm.urdf:{line}: link `{wheel}`: visual mesh `package://demo/meshes/wheel.dae`: package `demo` not found"
            )),
            "{}",
            run.stderr
        );
        assert!(
            run.stderr
                .contains(&format!("--wheel {wheel}_joint=RADIUS")),
            "{}",
            run.stderr
        );
    }
    // The arm (limited range) is not a wheel candidate, and all four given: no warning.
    assert!(!run.stderr.contains("arm_shoulder"), "{}", run.stderr);
    let all = constraints(&[]);
    assert_eq!(all.code, 0, "{}", all.stderr);
    assert!(!all.stderr.contains("warning"), "{}", all.stderr);
}

#[test]
fn generated_finds_a_built_in_robot_by_absolute_path() {
    let abs = format!("{}/robots/swerve.urdf", env!("CARGO_MANIFEST_DIR"));
    let by_abs = awr(&["constraints", &abs, "--generated", "--json"]);
    assert_eq!(by_abs.code, 0, "{}", by_abs.stderr);
    let by_rel = awr(&["constraints", "robots/swerve.urdf", "--generated", "--json"]);
    assert_eq!(by_abs.stdout, by_rel.stdout);
}

/// `awr bench` needs no second binary: a copy of `awr` alone in a directory, with an empty
/// `PATH` (where it used to fail, finding no `awr-bench`), runs the benchmarks linked into
/// it — one JSON object per built-in robot, every implementation checked against the
/// others before it is timed.
#[test]
fn bench_runs_the_benchmarks_linked_in() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("awr-bench-alone");
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("awr");
    std::fs::copy(env!("CARGO_BIN_EXE_awr"), &exe).unwrap();
    // A process another test forks while the copy is open for writing holds the file until
    // it execs (Linux ETXTBSY, "Text file busy"): retry briefly.
    let mut tries = 0;
    let out = loop {
        match std::process::Command::new(&exe)
            .args(["bench", "--quick", "--json"])
            .env("PATH", "")
            .output()
        {
            Err(e) if e.kind() == std::io::ErrorKind::ExecutableFileBusy && tries < 50 => {
                tries += 1;
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
            r => break r.unwrap(),
        }
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(
        rows.as_array().map(Vec::len),
        Some(awr_robots::BUILTIN.len()),
        "{rows}"
    );
}

/// `awr bench ROBOT` times one robot: a built-in robot's file (recognised by content) gets
/// the interpreted, generated and floor columns for `P`, `Q` and each family it admits; a
/// file that is not built in gets the interpreted ones and a note; loading options without
/// a robot are bad usage.
#[test]
fn bench_times_a_users_robot() {
    let rows = |r: &crate::common::Run| -> serde_json::Value {
        assert_eq!(r.code, 0, "{}", r.stderr);
        serde_json::from_str(&r.stdout).unwrap()
    };
    let b = rows(&awr(&[
        "bench",
        "robots/diffdrive.urdf",
        "--quick",
        "--json",
    ]));
    assert_eq!(b["builtin"], "robots/diffdrive.urdf", "{b}");
    let what: Vec<&str> = b["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["what"].as_str().unwrap())
        .collect();
    assert_eq!(what, ["P,Q", "inverse"], "{b}");
    let inverse = &b["rows"][1];
    for key in ["interpreted_ns", "generated_ns", "floor_ns"] {
        assert!(inverse[key].as_f64().is_some_and(|x| x > 0.0), "{key}: {b}");
    }
    // Not a built-in robot: the interpreted columns only.
    let b = rows(&awr(&[
        "bench",
        "tests/fixtures/wpilib/swerve.yaml",
        "--quick",
        "--json",
    ]));
    assert!(b["builtin"].is_null(), "{b}");
    let steered = b["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["what"] == "steered")
        .unwrap_or_else(|| panic!("no steered row: {b}"));
    assert!(steered["interpreted_ns"].as_f64().is_some_and(|x| x > 0.0));
    assert!(steered["generated_ns"].is_null() && steered["floor_ns"].is_null());
    let text = awr(&["bench", "tests/fixtures/wpilib/swerve.yaml", "--quick"]);
    assert_eq!(text.code, 0, "{}", text.stderr);
    assert!(
        text.stdout.contains("not a built-in robot") && text.stdout.contains("awr generate"),
        "{}",
        text.stdout
    );
    // A loading option makes the built-in file another robot (even one that changes
    // nothing: awr does not compare what the options would do).
    let b = rows(&awr(&[
        "bench",
        "robots/diffdrive.urdf",
        "--package-path",
        ".",
        "--quick",
        "--json",
    ]));
    assert!(b["builtin"].is_null(), "{b}");
    assert_eq!(awr(&["bench", "--overlay", "x.yaml"]).code, 2);
}
