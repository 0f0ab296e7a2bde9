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
fn bad_arguments_are_usage_errors() {
    let r = awr(&["bench", "--fast"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("unknown argument `--fast`"),
        "{}",
        r.stderr
    );
}
