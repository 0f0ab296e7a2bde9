//! `awr-bench --quick --json` (what `awr bench --quick --json` runs) reports every key
//! for every built-in robot (the numbers themselves are BENCHMARKS.md's business, not a
//! test's).

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn awr(args: &[&str]) -> Run {
    // `awr bench ARGS` runs `awr-bench ARGS`; test the binary directly.
    let args = args.strip_prefix(&["bench"]).unwrap_or(args);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_awr-bench"))
        .args(args)
        .output()
        .expect("awr-bench runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn bench_quick_json_has_every_key() {
    let r = awr(&["bench", "--quick", "--json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), awr_robots::BUILTIN.len());
    for row in rows {
        for key in [
            "generated_pq_ns",
            "interpreted_pq_ns",
            "generic_pq_ns",
            "derive_codegen_ms",
        ] {
            assert!(
                row[key].as_f64().is_some_and(|x| x > 0.0),
                "{}: {key}",
                row["robot"]
            );
        }
    }
    let roamer = rows
        .iter()
        .find(|r| r["robot"] == "robots/roamer.yaml")
        .unwrap();
    for key in [
        "generated_simd_pq_ns",
        "batch_pq_ns_per_config",
        "batch_aos_pq_ns_per_config",
        "batch_scalar_pq_ns_per_config",
        "floor_pq_ns",
        "generated_scheme2_ns",
        "floor_scheme2_ns",
        "generated_scheme1_ns",
        "floor_scheme1_ns",
    ] {
        assert!(
            roamer[key].as_f64().is_some_and(|x| x > 0.0),
            "roamer: {key}"
        );
    }
    // The SIMD path agrees with the scalar one to the 1e-15 on the ROAMeR.
    let err = roamer["simd_max_abs_err"].as_f64().unwrap();
    assert!(err <= 1e-15, "simd_max_abs_err {err}");
    let diff = rows
        .iter()
        .find(|r| r["robot"] == "robots/diffdrive.urdf")
        .unwrap();
    assert!(
        diff["generated_scheme2_ns"].is_null(),
        "Scheme II does not apply to a diff drive"
    );
}

#[test]
fn an_unknown_argument_is_a_usage_error() {
    let r = awr(&["bench", "--fast"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("unexpected argument '--fast'"),
        "{}",
        r.stderr
    );
}

/// The hand-written floors of the controller-step benchmarks compute what the generated
/// steps compute (rates, residual, scaling), so the timings compare equal work.
#[test]
fn step_floors_equal_the_generated_steps() {
    use awr_bench::steps::{diffdrive_step, swerve_step};
    let xs = awr_bench::inputs(500, 8, 3);
    let ts = awr_bench::inputs(500, 3, 4);
    let dd = awr_robots::diffdrive_urdf::Diffdrive::default();
    let sw = awr_robots::swerve_urdf::Swerve::default();
    for (x, t) in xs.iter().zip(&ts) {
        let t = [0.5 * t[0], 0.5 * t[1], t[2]];
        let q4: [f64; 4] = x[..4].try_into().unwrap();
        let (a, ra) = dd.inverse_step(&q4, &t);
        let (b, rb) = diffdrive_step(&q4, &t);
        for (u, v) in a.iter().zip(&b) {
            assert!((u - v).abs() < 1e-12, "diff drive {a:?} vs {b:?}");
        }
        assert!((ra.scale - rb.scale).abs() < 1e-12 && (ra.residual - rb.residual).abs() < 1e-12);
        let q8: [f64; 8] = x[..8].try_into().unwrap();
        let (a, ra) = sw.steered_step(&q8, &t, 7.0);
        let (b, rb) = swerve_step(&q8, &t, 7.0);
        for (u, v) in a.iter().zip(&b) {
            assert!((u - v).abs() < 1e-12, "swerve {a:?} vs {b:?}");
        }
        assert!((ra.scale - rb.scale).abs() < 1e-12 && (ra.residual - rb.residual).abs() < 1e-12);
    }
}

#[test]
fn bad_arguments_are_usage_errors() {
    // The binaries parse their arguments with clap: unknown flags and out-of-range values
    // exit 2 naming the flag, before any work; --help exits 0.
    for (bin, args, flag) in [
        (env!("CARGO_BIN_EXE_awr-bench"), &["--fast"][..], "--fast"),
        (
            env!("CARGO_BIN_EXE_rapier-speed"),
            &["--repeat", "0"][..],
            "--repeat",
        ),
        (
            env!("CARGO_BIN_EXE_rapier-speed"),
            &["--scenario"][..],
            "--scenario",
        ),
    ] {
        let out = std::process::Command::new(bin).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bin} {args:?}: {err}");
        assert!(err.contains(flag), "{err}");
    }
    let help = std::process::Command::new(env!("CARGO_BIN_EXE_awr-bench"))
        .arg("--help")
        .output()
        .unwrap();
    assert_eq!(help.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&help.stdout).contains("--quick"));
}
