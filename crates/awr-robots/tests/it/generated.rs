//! The generated modules, compiled and run: equal to the interpreted path at 1000 random
//! configurations per robot, consistent across their functions, deterministic, free of
//! absolute paths, and identical to the checked-in copies in `generated/` (which are the
//! snapshots of the generated code: stored once, checked by `cargo xtask generate --check`).

use crate::Rng;
use awr_approx::{max_abs_diff, max_abs_diff_matrix};
use awr_core::ConstraintSystem;
use awr_kin::NumericModel;
use awr_robots::BUILTIN;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

#[test]
fn every_robot_in_robots_is_built_in() {
    let files = awr_build::descriptions_in(&root().join("robots")).unwrap();
    assert_eq!(files.len(), BUILTIN.len());
    assert!(awr_robots::builtin("robots/roamer.yaml").is_some());
    assert!(awr_robots::builtin("roamer_urdf").is_some());
    assert!(awr_robots::builtin("robots/nothing.urdf").is_none());
}

#[test]
fn generated_equals_interpreted_at_1000_configurations() {
    for b in BUILTIN {
        let generated = (b.make)();
        let robot = awr_model::load(&root().join(b.source), &Default::default()).unwrap();
        let num = NumericModel::new(&robot);
        let d = generated.dims();
        assert_eq!(d, num.dims(), "{}", b.source);
        for i in 0..d.joints {
            assert_eq!(generated.joint_name(i), num.joint_name(i));
        }
        for i in 0..d.rows {
            assert_eq!(generated.row_name(i), num.row_name(i));
        }
        let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
        let (mut p1, mut q1) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        let (mut p2, mut q2) = (p1.clone(), q1.clone());
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let q: Vec<f64> = (0..d.joints).map(|_| rng.range(-3.1, 3.1)).collect();
            let g: Vec<f64> = (0..d.wheels).map(|_| rng.range(-3.1, 3.1) * 0.2).collect();
            generated.eval_into(&q, &g, &mut p1, &mut q1).unwrap();
            num.eval_into(&q, &g, &mut p2, &mut q2).unwrap();
            worst = worst
                .max(max_abs_diff(&p1, &p2))
                .max(max_abs_diff(&q1, &q2));
        }
        assert!(worst < 1e-12, "{}: max difference {worst}", b.source);
    }
}

#[test]
fn simd_sin_cos_equals_interpreted_and_scalar_at_1000_configurations() {
    // The `--sincos simd` modules: the same 1e-12 to the interpreted path as the scalar
    // ones, and within a few ulps of the scalar generated code (same program, other sin/cos).
    assert_eq!(awr_fixtures::simd::ROBOTS.len(), BUILTIN.len());
    for (b, (module, make)) in BUILTIN.iter().zip(awr_fixtures::simd::ROBOTS) {
        assert_eq!(b.module, *module);
        let (simd, scalar) = (make(), (b.make)());
        let robot = awr_model::load(&root().join(b.source), &Default::default()).unwrap();
        let num = NumericModel::new(&robot);
        let d = simd.dims();
        assert_eq!(d, num.dims(), "{}", b.source);
        let mut rng = Rng::new(0x9e37_79b9_7f4a_7c15);
        let (mut p1, mut q1) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        let (mut p2, mut q2) = (p1.clone(), q1.clone());
        let (mut p3, mut q3) = (p1.clone(), q1.clone());
        let (mut worst, mut vs_scalar): (f64, f64) = (0.0, 0.0);
        for _ in 0..1000 {
            let q: Vec<f64> = (0..d.joints).map(|_| rng.range(-3.1, 3.1)).collect();
            let g: Vec<f64> = (0..d.wheels).map(|_| rng.range(-3.1, 3.1) * 0.2).collect();
            simd.eval_into(&q, &g, &mut p1, &mut q1).unwrap();
            num.eval_into(&q, &g, &mut p2, &mut q2).unwrap();
            scalar.eval_into(&q, &g, &mut p3, &mut q3).unwrap();
            worst = worst
                .max(max_abs_diff(&p1, &p2))
                .max(max_abs_diff(&q1, &q2));
            vs_scalar = vs_scalar
                .max(max_abs_diff(&p1, &p3))
                .max(max_abs_diff(&q1, &q3));
        }
        assert!(worst < 1e-12, "{}: max difference {worst}", b.source);
        assert!(
            vs_scalar < 1e-14,
            "{}: simd vs scalar {vs_scalar}",
            b.source
        );
    }
}

#[test]
fn constraints_batch_equals_one_by_one() {
    // Bit for bit: the same kernel per lane and the same arithmetic per configuration; 1027
    // configurations exercise the 4-at-a-time loop and the remainder.
    use awr_fixtures::simd;
    use awr_robots::{roamer_yaml, rocker_bogie_urdf, swerve_urdf};
    let mut rng = Rng::new(3);
    macro_rules! check {
        ($m:path, $ty:ident, planar) => {{
            use $m as m;
            let r = m::$ty::default();
            let mut q: Vec<m::Joints> = (0..1027)
                .map(|_| std::array::from_fn(|_| rng.range(-3.1, 3.1) * 3.0))
                .collect();
            // Beyond the vector kernel's range: those blocks go one by one.
            q[5] = [3.0e7; m::NUM_JOINTS];
            q[602] = [-2.0e6; m::NUM_JOINTS];
            let mut out = vec![(m::PMatrix::zeros(), m::QMatrix::zeros()); q.len()];
            r.constraints_batch(&q, &mut out).unwrap();
            for (q, o) in q.iter().zip(&out) {
                assert_eq!(*o, r.constraints(q), "{}", m::SOURCE);
            }
        }};
        ($m:path, $ty:ident, spatial) => {{
            use $m as m;
            let r = m::$ty::default();
            let mut q: Vec<m::Joints> = (0..1027)
                .map(|_| std::array::from_fn(|_| rng.range(-3.1, 3.1)))
                .collect();
            q[9] = [3.0e7; m::NUM_JOINTS];
            let g: Vec<m::Gammas> = (0..1027)
                .map(|_| std::array::from_fn(|_| rng.range(-3.1, 3.1) * 0.2))
                .collect();
            let mut out = vec![(m::PMatrix::zeros(), m::QMatrix::zeros()); q.len()];
            r.constraints_batch(&q, &g, &mut out).unwrap();
            for ((q, g), o) in q.iter().zip(&g).zip(&out) {
                assert_eq!(*o, r.constraints(q, g), "{}", m::SOURCE);
            }
        }};
    }
    check!(roamer_yaml, Roamer, planar);
    check!(simd::roamer_yaml, Roamer, planar);
    check!(swerve_urdf, Swerve, planar);
    check!(simd::swerve_urdf, Swerve, planar);
    check!(rocker_bogie_urdf, RockerBogie, spatial);
    check!(simd::rocker_bogie_urdf, RockerBogie, spatial);
}

#[test]
fn batches_refuse_mismatched_lengths_without_writing() {
    // The one lengths policy: a `DimError` naming the argument, nothing written, no panic;
    // for the scalar and the SIMD modules, planar and spatial, nalgebra pairs and lanes.
    use awr_core::DimError;
    use awr_core::simd::F64x4;
    use awr_fixtures::simd;
    use awr_robots::{roamer_yaml, rocker_bogie_urdf};
    let err = |argument, expected, got| {
        Err(DimError {
            argument,
            expected,
            got,
        })
    };
    macro_rules! planar {
        ($m:path, $ty:ident) => {{
            use $m as m;
            let r = m::$ty::default();
            let q = vec![[0.3; m::NUM_JOINTS]; 5];
            let sentinel = (m::PMatrix::repeat(7.0), m::QMatrix::repeat(7.0));
            let mut out = vec![sentinel; 4];
            assert_eq!(r.constraints_batch(&q, &mut out), err("out", 5, 4));
            assert!(out.iter().all(|o| *o == sentinel));
            assert_eq!(r.constraints_batch(&q[..4], &mut out), Ok(()));
        }};
    }
    planar!(roamer_yaml, Roamer);
    planar!(simd::roamer_yaml, Roamer);
    macro_rules! spatial {
        ($m:path, $ty:ident) => {{
            use $m as m;
            let r = m::$ty::default();
            let q = vec![[0.3; m::NUM_JOINTS]; 3];
            let g = vec![[0.1; m::NUM_WHEELS]; 2];
            let sentinel = (m::PMatrix::repeat(7.0), m::QMatrix::repeat(7.0));
            let mut out = vec![sentinel; 3];
            assert_eq!(r.constraints_batch(&q, &g, &mut out), err("gamma", 3, 2));
            assert_eq!(r.constraints_batch(&q, &g, &mut out[..2]), err("out", 3, 2));
            assert!(out.iter().all(|o| *o == sentinel));
            assert_eq!(r.constraints_batch(&q[..2], &g, &mut out[..2]), Ok(()));
        }};
    }
    spatial!(rocker_bogie_urdf, RockerBogie);
    spatial!(simd::rocker_bogie_urdf, RockerBogie);
    {
        use simd::roamer_yaml as m;
        let r = m::Roamer::default();
        let ql = vec![[F64x4::splat(0.3); m::NUM_JOINTS]; 2];
        let mut out = vec![(
            m::PLanes::from_element(F64x4::ZERO),
            m::QLanes::from_element(F64x4::ZERO),
        )];
        assert_eq!(r.constraints_batch_lanes(&ql, &mut out), err("out", 2, 1));
        assert_eq!(out[0].0[(0, 0)], F64x4::ZERO);
    }
    {
        use simd::rocker_bogie_urdf as m;
        let r = m::RockerBogie::default();
        let ql = vec![[F64x4::splat(0.3); m::NUM_JOINTS]; 2];
        let gl = vec![[F64x4::splat(0.1); m::NUM_WHEELS]; 1];
        let mut out = vec![
            (
                m::PLanes::from_element(F64x4::ZERO),
                m::QLanes::from_element(F64x4::ZERO)
            );
            2
        ];
        assert_eq!(
            r.constraints_batch_lanes(&ql, &gl, &mut out),
            err("gamma", 2, 1)
        );
        assert_eq!(out[1].1[(0, 0)], F64x4::ZERO);
    }
}

#[test]
fn lane_batches_equal_one_by_one_and_the_portable_instance_agrees() {
    // `constraints_batch_lanes` (four configurations per lane vector) equals
    // `constraints` of each configuration bit for bit (same kernel per lane, the lane
    // operators are the scalar ones); the baseline instance (`Portable`, what a CPU without
    // AVX2 and FMA runs) agrees with the dispatched one to 1e-15 and so to the interpreted
    // path as well as the scalar module does.
    use awr_core::simd::{F64x4, Portable};
    use awr_fixtures::simd;
    let mut rng = Rng::new(5);
    let mut worst: f64 = 0.0;
    macro_rules! check {
        ($m:path, $ty:ident, $j:expr, $g:expr) => {{
            use $m as m;
            let r = m::$ty::default();
            let q: Vec<[f64; $j]> = (0..64)
                .map(|_| std::array::from_fn(|_| (rng.range(-3.1, 3.1) - 0.5) * 20.0))
                .collect();
            let g: Vec<[f64; $g]> = (0..64)
                .map(|_| std::array::from_fn(|_| rng.range(-3.1, 3.1) * 0.2))
                .collect();
            let lanes = |x: &[[f64; $j]]| -> [F64x4; $j] {
                std::array::from_fn(|j| F64x4([x[0][j], x[1][j], x[2][j], x[3][j]]))
            };
            let glanes = |x: &[[f64; $g]]| -> [F64x4; $g] {
                std::array::from_fn(|j| F64x4([x[0][j], x[1][j], x[2][j], x[3][j]]))
            };
            let ql: Vec<[F64x4; $j]> = q.chunks(4).map(lanes).collect();
            let gl: Vec<[F64x4; $g]> = g.chunks(4).map(glanes).collect();
            (r, q, g, ql, gl)
        }};
    }
    {
        let (r, q, _, ql, _) = check!(simd::roamer_yaml, Roamer, 9, 1);
        let zero = F64x4::ZERO;
        let mut out = vec![
            (
                simd::roamer_yaml::PLanes::from_element(zero),
                simd::roamer_yaml::QLanes::from_element(zero)
            );
            ql.len()
        ];
        r.constraints_batch_lanes(&ql, &mut out).unwrap();
        for (k, q) in q.iter().enumerate() {
            let (p, qm) = r.constraints(q);
            let (pl, qml) = &out[k / 4];
            assert_eq!(p, pl.map(|e| e.0[k % 4]), "roamer lane {k}");
            assert_eq!(qm, qml.map(|e| e.0[k % 4]), "roamer lane {k}");
            assert_eq!(r.constraints_lanes(&ql[k / 4]), out[k / 4]);
            let (pp, qp) = r.constraints_with(Portable, q);
            worst = worst
                .max(max_abs_diff_matrix(&p, &pp))
                .max(max_abs_diff_matrix(&qm, &qp));
        }
    }
    {
        let (r, q, _, ql, _) = check!(simd::swerve_urdf, Swerve, 8, 1);
        let zero = F64x4::ZERO;
        let mut out = vec![
            (
                simd::swerve_urdf::PLanes::from_element(zero),
                simd::swerve_urdf::QLanes::from_element(zero)
            );
            ql.len()
        ];
        r.constraints_batch_lanes(&ql, &mut out).unwrap();
        for (k, q) in q.iter().enumerate() {
            let (p, qm) = r.constraints(q);
            let (pl, qml) = &out[k / 4];
            assert_eq!(p, pl.map(|e| e.0[k % 4]), "swerve lane {k}");
            assert_eq!(qm, qml.map(|e| e.0[k % 4]), "swerve lane {k}");
            let (pp, qp) = r.constraints_with(Portable, q);
            worst = worst
                .max(max_abs_diff_matrix(&p, &pp))
                .max(max_abs_diff_matrix(&qm, &qp));
        }
    }
    {
        use simd::rocker_bogie_urdf as m;
        let (r, q, g, ql, gl) = check!(m, RockerBogie, m::NUM_JOINTS, m::NUM_WHEELS);
        let zero = F64x4::ZERO;
        let mut out =
            vec![(m::PLanes::from_element(zero), m::QLanes::from_element(zero)); ql.len()];
        r.constraints_batch_lanes(&ql, &gl, &mut out).unwrap();
        for (k, (q, g)) in q.iter().zip(&g).enumerate() {
            let (p, qm) = r.constraints(q, g);
            let (pl, qml) = &out[k / 4];
            assert_eq!(p, pl.map(|e| e.0[k % 4]), "rocker-bogie lane {k}");
            assert_eq!(qm, qml.map(|e| e.0[k % 4]), "rocker-bogie lane {k}");
            let (pp, qp) = r.constraints_with(Portable, q, g);
            worst = worst
                .max(max_abs_diff_matrix(&p, &pp))
                .max(max_abs_diff_matrix(&qm, &qp));
        }
    }
    assert!(worst <= 1e-15, "portable vs dispatched: {worst:e}");
}

#[test]
fn lanes_with_far_angles_and_every_instance_equal_one_by_one() {
    // A lane beyond the vector kernel's range (|x| > 2^20 rad, or not finite) sends the
    // lane function down its out-of-line path; every lane still equals `constraints_with`
    // of its configuration with the same instruction set, bit for bit — for the baseline
    // instance, AVX2+FMA and AVX-512, whichever this machine has.
    use awr_core::simd::{F64x4, Kernel, Portable, Simd, dispatch_with};
    use awr_fixtures::simd::{roamer_yaml as ro, rocker_bogie_urdf as rb};
    // Equal bits, or both NaN (an infinite angle; NaN payloads are not specified).
    fn same(x: f64, y: f64) -> bool {
        x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan())
    }
    struct Check<'a>(&'a [[f64; ro::NUM_JOINTS]], &'a [[f64; rb::NUM_JOINTS]]);
    impl Kernel for Check<'_> {
        type Output = usize;
        fn run<S: Simd>(self, simd: S) -> usize {
            let (r, b) = (ro::Roamer::default(), rb::RockerBogie::default());
            let mut far_blocks = 0;
            for c in self.0.chunks_exact(4) {
                let ql: ro::JointsLanes =
                    std::array::from_fn(|j| F64x4([c[0][j], c[1][j], c[2][j], c[3][j]]));
                far_blocks +=
                    usize::from(c.iter().flatten().any(|x| x.is_nan() || x.abs() > 1.1e6));
                let (pl, qml) = r.constraints_lanes_with(simd, &ql);
                for (l, q) in c.iter().enumerate() {
                    let (p, qm) = r.constraints_with(simd, q);
                    let (a, b) = (pl.map(|e| e.0[l]), qml.map(|e| e.0[l]));
                    assert!(
                        p.iter()
                            .zip(a.iter())
                            .chain(qm.iter().zip(b.iter()))
                            .all(|(x, y)| same(*x, *y)),
                        "roamer lane {l} of {c:?}"
                    );
                }
            }
            let g: rb::GammasLanes = std::array::from_fn(|w| F64x4::splat(0.01 * w as f64));
            let gs: rb::Gammas = std::array::from_fn(|w| 0.01 * w as f64);
            for c in self.1.chunks_exact(4) {
                let ql: rb::JointsLanes =
                    std::array::from_fn(|j| F64x4([c[0][j], c[1][j], c[2][j], c[3][j]]));
                let (pl, qml) = b.constraints_lanes_with(simd, &ql, &g);
                for (l, q) in c.iter().enumerate() {
                    let (p, qm) = b.constraints_with(simd, q, &gs);
                    let (x, y) = (pl.map(|e| e.0[l]), qml.map(|e| e.0[l]));
                    assert!(
                        p.iter()
                            .zip(x.iter())
                            .chain(qm.iter().zip(y.iter()))
                            .all(|(u, v)| same(*u, *v)),
                        "rocker-bogie lane {l}"
                    );
                }
            }
            far_blocks
        }
    }
    let mut rng = Rng::new(17);
    let mut gen_q = |n: usize| -> Vec<f64> {
        (0..n)
            .map(|i| match i % 211 {
                5 => 3.0e7,
                100 => -f64::INFINITY,
                170 => 1.048_577e6,
                _ => (rng.range(-3.1, 3.1) - 0.5) * 40.0,
            })
            .collect()
    };
    let rq: Vec<[f64; ro::NUM_JOINTS]> = gen_q(64 * ro::NUM_JOINTS)
        .chunks_exact(ro::NUM_JOINTS)
        .map(|c| c.try_into().expect("chunk"))
        .collect();
    let bq: Vec<[f64; rb::NUM_JOINTS]> = gen_q(32 * rb::NUM_JOINTS)
        .chunks_exact(rb::NUM_JOINTS)
        .map(|c| c.try_into().expect("chunk"))
        .collect();
    let far = dispatch_with(Portable, Check(&rq, &bq));
    assert!(
        far > 2 && far < 12,
        "{far} blocks with a far value: both paths exercised"
    );
    #[cfg(target_arch = "x86_64")]
    {
        if let Some(t) = awr_core::simd::Avx2Fma::detect() {
            dispatch_with(t, Check(&rq, &bq));
        }
        if let Some(t) = awr_core::simd::Avx512::detect() {
            dispatch_with(t, Check(&rq, &bq));
        }
    }
}

#[test]
fn wrong_lengths_are_errors_not_panics() {
    let r = (BUILTIN[0].make)();
    let d = r.dims();
    let (mut p, mut q) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    let e = r
        .eval_into(&[0.0; 1], &[0.0; 8], &mut p, &mut q)
        .unwrap_err();
    assert_eq!(e.argument, "q");
    assert!(
        r.eval_into(
            &vec![0.0; d.joints],
            &vec![0.0; d.wheels],
            &mut p[1..],
            &mut q
        )
        .is_err()
    );
}

#[test]
fn roamer_functions_agree_and_match_the_paper() {
    use awr_robots::roamer_yaml::{Params, Roamer};
    let r = Roamer::default();
    assert_eq!(
        r.params,
        Params {
            l0: 0.2,
            l1: 0.3,
            l2: 0.05,
            h: 0.1,
            r: 0.05,
            theta0_1: 0.0,
            theta0_2: 2.0 * std::f64::consts::PI / 3.0,
            theta0_3: 4.0 * std::f64::consts::PI / 3.0
        }
    );
    let q = [0.3, -0.2, 1.0, 0.1, 0.4, -2.0, -0.7, 0.2, 0.5];
    let (p, qm) = r.constraints(&q);
    assert_eq!(p, r.p(&q));
    assert_eq!(qm, r.q(&q));
    let (p1, q1) = r.branch_1(&q);
    assert_eq!(p1, p.fixed_rows::<2>(0).into_owned());
    assert_eq!(q1, qm.fixed_view::<2, 3>(0, 0).into_owned());
    // Q_1 = [[-l1 s2, 0, -r], [-l1 c2 - l2, -l2, 0]]
    let s2 = (-0.2f64).sin();
    assert!((q1[(0, 0)] + 0.3 * s2).abs() < 1e-15);
    assert_eq!(q1[(0, 2)], -0.05);
    assert_eq!(q1[(1, 1)], -0.05);
    // Changing a parameter changes the model.
    let longer = Roamer::new(Params {
        l2: 0.1,
        ..Params::default()
    });
    assert_eq!(longer.branch_1(&q).1[(1, 1)], -0.1);
}

#[test]
fn generation_is_deterministic_and_has_no_absolute_paths() {
    let root = root();
    let root_text = root.to_string_lossy().into_owned();
    for b in BUILTIN {
        let path = root.join(b.source);
        let a = awr_build::generate_text(&path, b.source, false).unwrap();
        let again = awr_build::generate_text(&path, b.source, false).unwrap();
        assert_eq!(a, again, "{}", b.source);
        let simd = |_| {
            let options = awr_codegen::Options {
                sincos: awr_build::SinCos::Simd,
                ..awr_codegen::Options::new(b.source)
            };
            awr_build::generate_text_with(&path, &options).unwrap()
        };
        assert_eq!(simd(0), simd(1), "{} (--sincos simd)", b.source);
        assert!(
            !a.contains(&root_text),
            "{}: absolute path in output",
            b.source
        );
        assert!(a.starts_with(&format!(
            "// @generated by awr-codegen {} from {}; do not edit.",
            env!("CARGO_PKG_VERSION"),
            b.source
        )));
    }
}

#[test]
fn build_script_output_equals_checked_in_copies() {
    // The build script (one process) and `cargo xtask generate` (another) wrote these.
    let dir = root().join("crates/awr-robots/generated");
    for b in BUILTIN {
        let out =
            std::fs::read_to_string(Path::new(env!("OUT_DIR")).join(format!("{}.rs", b.module)));
        let checked_in =
            std::fs::read_to_string(dir.join(format!("{}.rs", b.module))).unwrap_or_default();
        assert_eq!(
            out.unwrap(),
            checked_in,
            "{}: run `cargo xtask generate`",
            b.module
        );
    }
}

#[test]
fn checked_in_generated_code_is_fresh() {
    let root = root();
    let report = awr_build::sync(
        &root.join("robots"),
        &root,
        &root.join("crates/awr-robots/generated"),
        awr_build::SyncMode::Check,
    )
    .unwrap();
    assert!(
        report.is_current(),
        "generated code: {}; run `cargo xtask generate` and commit the result",
        report.lines(awr_build::SyncMode::Check).join("; ")
    );
}

#[test]
fn baked_parameters_fold_constant_angles() {
    let root = root();
    let robot = awr_model::load(&root.join("robots/roamer.yaml"), &Default::default()).unwrap();
    let model = awr_kin::ConstraintModel::derive(&robot).unwrap();
    let baked = awr_codegen::generate(
        &model,
        &awr_codegen::Options {
            bake_params: true,
            ..awr_codegen::Options::new("robots/roamer.yaml")
        },
    )
    .unwrap();
    let runtime =
        awr_codegen::generate(&model, &awr_codegen::Options::new("robots/roamer.yaml")).unwrap();
    let count =
        |m: &awr_codegen::Module| m.counts.iter().find(|(n, _)| n == "constraints").unwrap().1;
    // Mounting angles become constants: six sin_cos (hip and steer of each leg), not nine.
    assert_eq!(count(&baked).sin_cos, 6, "{}", count(&baked));
    assert_eq!(count(&runtime).sin_cos, 9, "{}", count(&runtime));
    assert!(baked.text.contains("pub const L0: f64 = 0.2;"));
}

/// Generated doc comments stay readable: spatial matrices are listed entry by entry in
/// product form and wrapped, so no doc line is over 200 characters.
#[test]
fn no_generated_doc_line_is_over_200_characters() {
    for b in BUILTIN {
        let text = std::fs::read_to_string(
            root()
                .join("crates/awr-robots/generated")
                .join(format!("{}.rs", b.module)),
        )
        .unwrap();
        for line in text.lines().filter(|l| l.trim_start().starts_with("///")) {
            assert!(line.chars().count() <= 200, "{}: {line}", b.module);
        }
    }
}
