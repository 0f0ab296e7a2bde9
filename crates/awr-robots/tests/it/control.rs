//! The controllers (paper §4): the commanded rates satisfy the constraints, Scheme I keeps
//! the prescribed posture rates, Scheme II's null-space term moves no body and lowers V,
//! generated steps equal the generic ones, odometry inverts the constraints, and robots
//! where a scheme cannot apply get a clear error.

use crate::Rng;
use awr_control::{Controller, GenericController, Schemes, posture_gradient};
use awr_core::ConstraintSystem;
use awr_kin::NumericModel;
use awr_robots::{BUILTIN, roamer_yaml};
use nalgebra::{DMatrix, DVector};
use std::path::Path;

fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(source: &str) -> awr_model::Robot {
    let path = root().join(source);
    let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
    awr_model::load(&path, &o).unwrap()
}

/// Two step reports agree: the same flags, and scale and residual to 1e-12 (the two paths
/// sum in different orders, so the last bits may differ).
fn same_report(x: &awr_core::StepReport, y: &awr_core::StepReport, what: &str) {
    assert_eq!(
        (x.damped, x.scaled, x.degraded, x.limited),
        (y.damped, y.scaled, y.degraded, y.limited),
        "{what}: {x:?} vs {y:?}"
    );
    assert!(
        (x.scale - y.scale).abs() < 1e-12 && (x.residual - y.residual).abs() < 1e-12,
        "{what}: {x:?} vs {y:?}"
    );
}

fn residual(sys: &dyn ConstraintSystem, q: &[f64], g: &[f64], xdot: &[f64], qdot: &[f64]) -> f64 {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, g, &mut p, &mut qm).unwrap();
    let p = DMatrix::from_vec(d.rows, d.body, p);
    let qm = DMatrix::from_vec(d.rows, d.joints, qm);
    (p * DVector::from_column_slice(xdot) - qm * DVector::from_column_slice(qdot)).norm()
}

#[test]
fn roamer_schemes_satisfy_the_constraints() {
    for source in ["robots/roamer.yaml", "robots/roamer.urdf"] {
        let robot = load(source);
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        assert_eq!(c.structure().posture, vec![0, 3, 6], "{source}");
        let mut rng = Rng::new(42);
        let mut out = vec![0.0; 9];
        for _ in 0..500 {
            // Hips well inside their ±2.2 rad limits (the limits: the tests below).
            let mut q = rng.vec(9, 3.0);
            for c in [0, 3, 6] {
                q[c] *= 0.5;
            }
            let xdot = rng.vec(3, 0.3);
            let eta = rng.vec(3, 0.5);
            let rep = c.scheme1_into(&q, &[], &xdot, &eta, &mut out).unwrap();
            let xs: Vec<f64> = xdot.iter().map(|x| x * rep.scale).collect();
            assert!(
                residual(&num, &q, &[], &xs, &out) < 1e-10,
                "{source} scheme I"
            );
            for (k, &col) in [0usize, 3, 6].iter().enumerate() {
                assert!(
                    (out[col] - eta[k] * rep.scale).abs() < 1e-15,
                    "prescribed posture rate"
                );
            }
            let z = rng.vec(9, 1.0);
            let rep = c.scheme2_into(&q, &[], &xdot, &z, &mut out).unwrap();
            let xs: Vec<f64> = xdot.iter().map(|x| x * rep.scale).collect();
            assert!(
                residual(&num, &q, &[], &xs, &out) < 1e-10,
                "{source} scheme II"
            );
            assert!(!rep.damped && !rep.degraded);
        }
    }
}

#[test]
fn null_space_motion_moves_no_body_and_lowers_v() {
    let robot = load("robots/roamer.yaml");
    let num = NumericModel::new(&robot);
    let c = GenericController::new(&num);
    let st = c.structure();
    let mut rng = Rng::new(7);
    let k = 2.0;
    let v = |q: &[f64], t: &[f64]| {
        st.posture
            .iter()
            .zip(t)
            .map(|(&col, t)| k * (q[col] - t).powi(2))
            .sum::<f64>()
    };
    for _ in 0..200 {
        let q = rng.vec(9, 2.0);
        let target = rng.vec(3, 1.0);
        let mut z = vec![0.0; 9];
        posture_gradient(&st, &q, &target, k, &mut z);
        let mut out = vec![0.0; 9];
        c.scheme2_into(&q, &[], &[0.0; 3], &z, &mut out).unwrap();
        // No body motion: Q q̇ = 0 (P-consistency of (I − Q#Q) Z).
        assert!(residual(&num, &q, &[], &[0.0; 3], &out) < 1e-12);
        // dV/dt = ∇V·q̇ = −Zᵀ(I − Q#Q)Z ≤ 0, and a small step lowers V.
        let dv: f64 = z.iter().zip(&out).map(|(zi, qi)| -zi * qi).sum();
        assert!(dv <= 1e-12, "{dv}");
        let q2: Vec<f64> = q.iter().zip(&out).map(|(a, b)| a + 1e-4 * b).collect();
        if dv < -1e-9 {
            assert!(v(&q2, &target) < v(&q, &target));
        }
    }
}

#[test]
fn generated_steps_equal_generic_steps() {
    let mut compared = 0;
    for b in BUILTIN {
        let generated = (b.make)();
        let robot = load(b.source);
        let num = NumericModel::new(&robot);
        let generic = GenericController::new(&num);
        let boxed = (b.controller)();
        let gctl: &dyn Controller = boxed.as_ref();
        let d = generated.dims();
        let np = generic.structure().posture.len();
        let mut rng = Rng::new(99);
        for _ in 0..200 {
            let q = rng.vec(d.joints, 3.0);
            let g = rng.vec(d.wheels, 0.3);
            let xdot = rng.vec(d.body, 0.3);
            let eta = rng.vec(np, 0.5);
            let z = rng.vec(d.joints, 1.0);
            let (mut a, mut bb) = (vec![0.0; d.joints], vec![0.0; d.joints]);
            let r1 = generic.scheme1_into(&q, &g, &xdot, &eta, &mut a);
            let r2 = gctl.scheme1_into(&q, &g, &xdot, &eta, &mut bb);
            assert_eq!(
                r1.is_ok(),
                r2.is_ok(),
                "{}: scheme I applicability",
                b.source
            );
            match (&r1, &r2) {
                (Ok(x), Ok(y)) => {
                    same_report(x, y, b.source);
                    for (u, v) in a.iter().zip(&bb) {
                        assert!((u - v).abs() < 1e-12, "{} scheme I: {u} vs {v}", b.source);
                    }
                    compared += 1;
                }
                (Err(x), Err(y)) => assert_eq!(x, y),
                _ => unreachable!(),
            }
            let r1 = generic.scheme2_into(&q, &g, &xdot, &z, &mut a);
            let r2 = gctl.scheme2_into(&q, &g, &xdot, &z, &mut bb);
            match (&r1, &r2) {
                (Ok(x), Ok(y)) => {
                    same_report(x, y, b.source);
                    for (u, v) in a.iter().zip(&bb) {
                        assert!((u - v).abs() < 1e-12, "{} scheme II: {u} vs {v}", b.source);
                    }
                    compared += 1;
                }
                (Err(x), Err(y)) => assert_eq!(x, y, "{}", b.source),
                _ => panic!(
                    "{}: scheme II applicability differs: {r1:?} vs {r2:?}",
                    b.source
                ),
            }
        }
    }
    assert!(compared >= 800, "{compared}");
}

#[test]
fn schemes_that_do_not_apply_say_why() {
    let robot = load("robots/diffdrive.urdf");
    let num = NumericModel::new(&robot);
    let c = GenericController::new(&num);
    let why = num.applicability(awr_core::Family::Scheme1).unwrap_err();
    // A typed reason: the diff drive's one group has 2 rows and 1 joint.
    assert_eq!(
        why,
        awr_kin::NotApplicable::FewerJointsThanRows {
            group: 1,
            rows: vec![0, 1],
            joints: 1
        }
    );
    assert_eq!(
        (why.family(), why.code()),
        (awr_core::Family::Scheme1, "fewer-joints-than-rows")
    );
    let e = why.to_string();
    assert!(
        // No choice of posture joints helps a diff drive: the message says so.
        e.contains("Scheme I does not apply")
            && e.contains("only 1 joint,")
            && e.contains("whatever joints are posture joints"),
        "{e}"
    );
    let why = num.applicability(awr_core::Family::Scheme2).unwrap_err();
    assert!(matches!(
        why,
        awr_kin::NotApplicable::RowRankLoss { group: 1, .. }
    ));
    let e = why.to_string();
    assert!(
        e.contains("Scheme II does not apply") && e.contains("nonholonomic"),
        "{e}"
    );
    let mut out = vec![0.0; 4];
    let err = awr_robots::diffdrive_urdf::Diffdrive::default()
        .scheme2_into(&[0.0; 4], &[], &[0.1, 0.0, 0.0], &[0.0; 4], &mut out)
        .unwrap_err();
    assert_eq!(
        err,
        awr_core::ControlError::NotApplicable(awr_core::Family::Scheme2)
    );
    // The generic path refuses the same way, and the generated module lists only inverse
    // kinematics (its wheel rates follow from the twist).
    let generic = c.scheme2_into(&[0.0; 4], &[], &[0.1, 0.0, 0.0], &[0.0; 4], &mut out);
    assert_eq!(generic.unwrap_err(), err);
    assert_eq!(
        awr_robots::diffdrive_urdf::FAMILIES,
        [awr_core::Family::Inverse]
    );
}

#[test]
fn odometry_recovers_the_body_twist_and_reports_slip() {
    let robot = load("robots/roamer.yaml");
    let num = NumericModel::new(&robot);
    let c = GenericController::new(&num);
    let mut rng = Rng::new(5);
    for _ in 0..200 {
        let mut q = rng.vec(9, 3.0);
        for c in [0, 3, 6] {
            q[c] *= 0.5;
        }
        let xdot = rng.vec(3, 0.3);
        let mut qdot = vec![0.0; 9];
        let rep = c
            .scheme2_into(&q, &[], &xdot, &rng.vec(9, 0.5), &mut qdot)
            .unwrap();
        let (v, slip) = c.odometry(&q, &[], &qdot).unwrap();
        for i in 0..3 {
            assert!(
                (v[i] - xdot[i] * rep.scale).abs() < 1e-10,
                "{v:?} vs {xdot:?}"
            );
        }
        assert!(slip < 1e-10);
        // Inconsistent rates: a wheel spins without the body following.
        qdot[2] += 1.0;
        let (_, slip) = c.odometry(&q, &[], &qdot).unwrap();
        assert!(slip > 1e-3, "{slip}");
    }
}

#[test]
fn rate_limits_scale_without_changing_direction_and_bad_input_never_gives_nan() {
    let r = roamer_yaml::Roamer::default();
    let q = [0.2; 9];
    let fast = [5.0, 0.0, 0.0];
    let (qd, rep) = r.scheme2_step(&q, &fast, &[0.0; 9]);
    assert!(rep.scaled && rep.scale < 1.0);
    for (v, l) in qd.iter().zip(roamer_yaml::RATE_LIMITS) {
        assert!(v.abs() <= l * (1.0 + 1e-12));
    }
    let (slow, _) = r.scheme2_step(&q, &fast.map(|x| x * rep.scale), &[0.0; 9]);
    for (a, b) in qd.iter().zip(slow) {
        assert!((a - b).abs() < 1e-9, "direction kept");
    }
    let (qd, rep) = r.scheme1_step(&[f64::NAN; 9], &[0.1, 0.0, 0.0], &[0.0; 3]);
    assert!(rep.degraded && qd.iter().all(|x| *x == 0.0));
    // A singular system is damped, not inverted.
    let a = nalgebra::SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
    let (y, damped) =
        awr_core::kernels::solve_damped(&a, &nalgebra::SVector::<f64, 2>::new(1.0, -1.0));
    assert!(damped && y.iter().all(|x| x.is_finite()));
    let a4 = nalgebra::SMatrix::<f64, 4, 4>::from_diagonal_element(0.0);
    let (y, _) = awr_core::kernels::solve_damped(&a4, &nalgebra::SVector::<f64, 4>::repeat(1.0));
    assert!(y.iter().all(|x| x.is_finite()));
}

/// The new families, generated against generic, on every built-in robot that has them:
/// rates to 1e-12, the same flags, the same residual.
#[test]
fn generated_inverse_and_steered_steps_equal_generic_steps() {
    use awr_core::{Family, StepInput};
    let mut compared = [0usize; 2];
    for b in BUILTIN {
        let robot = load(b.source);
        let num = NumericModel::new(&robot);
        let generic = GenericController::new(&num);
        let boxed = (b.controller)();
        let gctl: &dyn Controller = boxed.as_ref();
        let d = num.dims();
        let mut rng = Rng::new(7);
        for (k, family) in [Family::Inverse, Family::Steered].into_iter().enumerate() {
            assert_eq!(
                generic.structure().supports(family),
                (b.make)().structure().supports(family),
                "{}: {family} applicability",
                b.source
            );
            for _ in 0..200 {
                let q = rng.vec(d.joints, 3.0);
                let g = rng.vec(d.wheels, 0.3);
                let xdot = rng.vec(d.body, 0.3);
                // Half the steps with a chassis acceleration (the steering feed-forward).
                let xddot = rng.vec(d.body, 1.0);
                let input = StepInput {
                    k_steer: 7.0,
                    xddot: if rng.range(0.0, 1.0) < 0.5 {
                        &xddot
                    } else {
                        &[]
                    },
                    ..StepInput::new(&q, &g, &xdot)
                };
                let (mut a, mut bb) = (vec![0.0; d.joints], vec![0.0; d.joints]);
                let r1 = generic.step_into(family, &input, &mut a);
                let r2 = gctl.step_into(family, &input, &mut bb);
                match (&r1, &r2) {
                    (Ok(x), Ok(y)) => {
                        assert_eq!(
                            (x.damped, x.scaled, x.degraded),
                            (y.damped, y.scaled, y.degraded)
                        );
                        assert!((x.residual - y.residual).abs() < 1e-12, "{}", b.source);
                        for (u, v) in a.iter().zip(&bb) {
                            assert!((u - v).abs() < 1e-12, "{} {family}: {u} vs {v}", b.source);
                        }
                        compared[k] += 1;
                    }
                    (Err(x), Err(y)) => assert_eq!(x, y),
                    _ => panic!("{}: {family}: {r1:?} vs {r2:?}", b.source),
                }
            }
        }
    }
    // diffdrive, rocker-bogie (inverse); tricycle, both swerves (steered).
    assert!(compared[0] >= 400 && compared[1] >= 600, "{compared:?}");
}

/// Inverse kinematics against an independent pseudo-inverse: the rates minimise
/// `‖P Ẋ − Q q̇‖` (their residual is that of `Q⁺ P Ẋ` by SVD), and are exact where the twist
/// is feasible (any twist for the mecanum base).
#[test]
fn inverse_kinematics_is_the_least_squares_solution() {
    use awr_core::{Family, StepInput};
    for source in ["robots/mecanum.yaml", "robots/diffdrive.urdf"] {
        let robot = load(source);
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        let d = num.dims();
        let mut rng = Rng::new(5);
        let mut out = vec![0.0; d.joints];
        for _ in 0..100 {
            let q = rng.vec(d.joints, 3.0);
            let xdot = rng.vec(3, 0.3);
            let rep = c
                .step_into(Family::Inverse, &StepInput::new(&q, &[], &xdot), &mut out)
                .unwrap();
            let (p, qm) = num.matrices(&q, &[]).unwrap();
            let t = &p * DVector::from_column_slice(&xdot);
            let best = qm.clone().pseudo_inverse(1e-12).unwrap() * &t;
            let floor = (&t - &qm * &best).norm();
            // Passive joints (the differential drive's castor) are not commanded; the
            // motion solved for them is the least-squares one.
            let st = c.structure();
            for j in 0..d.joints {
                if !st.is_actuated(j) {
                    assert_eq!(out[j], 0.0, "{source}: passive joint {j} commanded");
                    out[j] = best[j];
                }
            }
            let got = residual(&num, &q, &[], &xdot, &out);
            assert!((got - floor).abs() < 1e-9, "{source}: {got} vs {floor}");
            assert!(
                (rep.residual - got).abs() < 1e-9,
                "{source}: reported residual"
            );
            if source.contains("mecanum") {
                assert!(got < 1e-10, "mecanum: any twist is feasible");
            }
        }
    }
}

/// The steered family aims each steering joint at the direction its wheel must roll: one
/// step of the angle error (`k_steer = 1` for one second) aligns every wheel, after which
/// the steering holds, the drive rates satisfy every constraint exactly and the expected
/// slip is zero. Checked through the constraints, so a wrong sign or row cannot pass.
#[test]
fn steered_wheels_align_and_then_roll_without_slip() {
    use awr_core::{Family, StepInput};
    for source in [
        "robots/swerve.yaml",
        "robots/swerve.urdf",
        "robots/tricycle.urdf",
    ] {
        let robot = load(source);
        let num = NumericModel::new(&robot);
        let c = GenericController::new(&num);
        let st = c.structure();
        let d = num.dims();
        let mut rng = Rng::new(11);
        let mut out = vec![0.0; d.joints];
        let mut checked = 0;
        // Steering inside its position limits with a margin (the tricycle's ±1.2 rad: at a
        // limit the steering is held, the limits' own tests below).
        let inside = |q: &[f64]| {
            st.steering.iter().all(|s| {
                q[s.joint] > st.lower_limits[s.joint] + 0.1
                    && q[s.joint] < st.upper_limits[s.joint] - 0.1
            })
        };
        for _ in 0..300 {
            let q = rng.vec(d.joints, 3.0);
            let mut xdot = rng.vec(3, 0.3);
            if !inside(&q) {
                continue;
            }
            if source.contains("tricycle") {
                // A car-like robot: only twists its fixed wheels allow.
                let f = awr_control::TrackingFrame::of(&num, &q).unwrap().unwrap();
                xdot[1] = -xdot[2] * f.point[0];
            }
            let input = StepInput {
                k_steer: 1.0,
                ..StepInput::new(&q, &[], &xdot)
            };
            let first = c.step_into(Family::Steered, &input, &mut out).unwrap();
            let mut aligned = q.clone();
            for s in st.steering {
                aligned[s.joint] = q[s.joint] + out[s.joint] / first.scale;
            }
            if first.limited || !inside(&aligned) {
                continue;
            }
            checked += 1;
            let input = StepInput {
                k_steer: 1.0,
                ..StepInput::new(&aligned, &[], &xdot)
            };
            let rep = c.step_into(Family::Steered, &input, &mut out).unwrap();
            for s in st.steering {
                assert!(out[s.joint].abs() < 1e-9, "{source}: steering holds");
            }
            assert!(rep.residual < 1e-9, "{source}: {}", rep.residual);
            let xs: Vec<f64> = xdot.iter().map(|x| x * rep.scale).collect();
            // The tricycle's rear wheels are passive, never commanded: for it the expected
            // slip above (of the rates solved for every joint) is the check.
            if st.actuated.iter().all(|a| *a) {
                assert!(residual(&num, &aligned, &[], &xs, &out) < 1e-9, "{source}");
            } else {
                for (j, v) in out.iter().enumerate() {
                    assert!(st.is_actuated(j) || *v == 0.0, "{source}: passive {j}");
                }
            }
        }
        assert!(checked >= 20, "{source}: {checked}");
    }
}

/// Lane `l` of a lane step against the scalar step of configuration `l`: rates equal
/// (`exact`: bit for bit, else to 1e-12 relative), reports equal (flags exactly, scale and
/// residual as the rates).
fn same_step(
    lanes: (&[awr_core::simd::F64x4], &[awr_core::StepReport; 4]),
    l: usize,
    one: (&[f64], &awr_core::StepReport),
    exact: bool,
    what: &str,
) {
    let close = |a: f64, b: f64| {
        if exact {
            a.to_bits() == b.to_bits()
        } else {
            a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * b.abs().max(1.0)
        }
    };
    for (j, (a, b)) in lanes.0.iter().zip(one.0).enumerate() {
        assert!(
            close(a.0[l], *b),
            "{what} lane {l} joint {j}: {} vs {b}",
            a.0[l]
        );
    }
    let (a, b) = (lanes.1[l], one.1);
    assert_eq!(
        (a.damped, a.scaled, a.degraded),
        (b.damped, b.scaled, b.degraded),
        "{what} lane {l}"
    );
    assert!(
        close(a.scale, b.scale) && close(a.residual, b.residual),
        "{what} lane {l}: {a:?} vs {b:?}"
    );
}

#[test]
fn lane_steps_equal_the_scalar_steps() {
    // Every family's lane step of every `--sincos simd` module that has one (the two
    // ROAMeRs: Scheme I, II, inverse; the two swerves: steered; the rocker-bogie: inverse),
    // at random configurations (a lane far beyond the vector kernel's range every tenth
    // trial, a NaN lane every 37th, 50× the speed every fifth, so the rates are scaled),
    // against the same module's scalar step: the ROAMeRs bit for bit, the others to 1e-12
    // (their scalar steps take single-branch blocks from `branch_k`, whose programs round
    // a few entries differently from `constraints`).
    use awr_core::simd::F64x4;
    use awr_fixtures::simd;
    let mut rng = Rng::new(0x5eed_1a2e);
    fn lanes(n: usize, s: f64, rng: &mut Rng) -> Vec<F64x4> {
        (0..n)
            .map(|_| F64x4(std::array::from_fn(|_| s * rng.range(-1.0, 1.0))))
            .collect()
    }
    fn one<const N: usize>(v: &[F64x4], l: usize) -> [f64; N] {
        std::array::from_fn(|j| v[j].0[l])
    }
    let mut seen = [0usize; 4]; // scaled, far, degraded, damped (all modules, all families)
    let mut note = |r: &awr_core::StepReport, q: &[f64]| {
        seen[0] += usize::from(r.scaled);
        seen[1] += usize::from(q.iter().any(|x| x.abs() > awr_core::REDUCE_LIMIT));
        seen[2] += usize::from(r.degraded);
        seen[3] += usize::from(r.damped);
    };
    for trial in 0..300 {
        let speed = if trial % 5 == 0 { 50.0 } else { 1.0 };
        let joints = |n: usize, rng: &mut Rng| -> Vec<F64x4> {
            let mut v = lanes(n, 3.0, rng);
            if trial % 10 == 3 {
                v[0].0[1] += 3.0e6;
            }
            if trial % 37 == 5 {
                let k = 1 % v.len();
                v[k].0[2] = f64::NAN;
            }
            v
        };
        macro_rules! roamer {
            ($m:ident, $ty:ident) => {{
                use simd::$m as m;
                let r = m::$ty::default();
                let q: m::JointsLanes = joints(m::NUM_JOINTS, &mut rng).try_into().unwrap();
                let xd: m::BodyLanes = lanes(m::NUM_BODY, speed, &mut rng).try_into().unwrap();
                let z: m::JointsLanes = lanes(m::NUM_JOINTS, speed, &mut rng).try_into().unwrap();
                let e: m::PostureLanes = lanes(m::NUM_POSTURE, speed, &mut rng).try_into().unwrap();
                let (a2, r2) = r.scheme2_step_lanes(&q, &xd, &z);
                let (a1, r1) = r.scheme1_step_lanes(&q, &xd, &e);
                let (ai, ri) = r.inverse_step_lanes(&q, &xd);
                for l in 0..4 {
                    let (ql, xl) = (one(&q, l), one(&xd, l));
                    let (b2, s2) = r.scheme2_step(&ql, &xl, &one(&z, l));
                    same_step(
                        (&a2, &r2),
                        l,
                        (&b2, &s2),
                        true,
                        concat!(stringify!($m), " scheme2"),
                    );
                    let (b1, s1) = r.scheme1_step(&ql, &xl, &one(&e, l));
                    same_step(
                        (&a1, &r1),
                        l,
                        (&b1, &s1),
                        true,
                        concat!(stringify!($m), " scheme1"),
                    );
                    let (bi, si) = r.inverse_step(&ql, &xl);
                    same_step(
                        (&ai, &ri),
                        l,
                        (&bi, &si),
                        true,
                        concat!(stringify!($m), " inverse"),
                    );
                    for s in [&s2, &s1, &si] {
                        note(s, &ql);
                    }
                }
            }};
        }
        macro_rules! swerve {
            ($m:ident, $ty:ident) => {{
                use simd::$m as m;
                let r = m::$ty::default();
                let q: m::JointsLanes = joints(m::NUM_JOINTS, &mut rng).try_into().unwrap();
                let xd: m::BodyLanes = lanes(m::NUM_BODY, speed, &mut rng).try_into().unwrap();
                let (a, rep) = r.steered_step_lanes(&q, &xd, 20.0);
                for l in 0..4 {
                    let ql = one(&q, l);
                    let (b, s) = r.steered_step(&ql, &one(&xd, l), 20.0);
                    same_step(
                        (&a, &rep),
                        l,
                        (&b, &s),
                        false,
                        concat!(stringify!($m), " steered"),
                    );
                    note(&s, &ql);
                }
            }};
        }
        roamer!(roamer_yaml, Roamer);
        roamer!(roamer_urdf, Roamer);
        swerve!(swerve_urdf, Swerve);
        swerve!(swerve_yaml, SwerveYaml);
        {
            use simd::rocker_bogie_urdf as m;
            let r = m::RockerBogie::default();
            let q: m::JointsLanes = joints(m::NUM_JOINTS, &mut rng).try_into().unwrap();
            let g: m::GammasLanes = lanes(m::NUM_WHEELS, 0.5, &mut rng).try_into().unwrap();
            let xd: m::BodyLanes = lanes(m::NUM_BODY, speed, &mut rng).try_into().unwrap();
            let (a, rep) = r.inverse_step_lanes(&q, &g, &xd);
            for l in 0..4 {
                let ql = one(&q, l);
                let (b, s) = r.inverse_step(&ql, &one(&g, l), &one(&xd, l));
                same_step((&a, &rep), l, (&b, &s), false, "rocker-bogie inverse");
                note(&s, &ql);
            }
        }
    }
    // The cases above were all reached, damped lanes too.
    assert!(
        seen.iter().all(|&n| n > 0),
        "scaled, far, degraded, damped: {seen:?}"
    );
}

/// A passive joint (no transmission: the differential drive's castor swivel and castor
/// wheel) is never commanded, by the generated step nor the generic one; the actuated
/// wheels still get the rates the twist asks for.
#[test]
fn passive_joints_are_never_commanded() {
    use awr_core::{Family, StepInput};
    use awr_robots::diffdrive_urdf as m;
    let robot = load("robots/diffdrive.urdf");
    let num = NumericModel::new(&robot);
    let generic = GenericController::new(&num);
    let generated = m::Diffdrive::default();
    assert_eq!(m::ACTUATED, [true, true, false, false]);
    assert_eq!(generic.structure().actuated, &m::ACTUATED);
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let q = rng.vec(4, 3.0);
        let xdot = [0.3 * rng.range(-1.0, 1.0), 0.0, 0.5 * rng.range(-1.0, 1.0)];
        let input = StepInput::new(&q, &[], &xdot);
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        generic.step_into(Family::Inverse, &input, &mut a).unwrap();
        generated
            .step_into(Family::Inverse, &input, &mut b)
            .unwrap();
        for c in 0..4 {
            assert!((a[c] - b[c]).abs() < 1e-12, "{a:?} vs {b:?}");
            if !m::ACTUATED[c] {
                assert_eq!(a[c], 0.0, "passive column {c} commanded: {a:?}");
            }
        }
        assert!(a[0].abs() + a[1].abs() > 0.0);
    }
}

/// Position limits: a rate that would carry a joint across its limit is reduced to the
/// brake's bound (`LIMIT_GAIN` times the distance left) and the other joints of its leg take
/// over what it no longer does — on the ROAMeR (whose steering and wheel absorb any contact
/// velocity) exactly, so the constraints still hold; generated equal to generic.
#[test]
fn position_limits_are_kept_through_the_redundancy() {
    use awr_core::kernels::LIMIT_GAIN;
    let robot = load("robots/roamer.yaml");
    let num = NumericModel::new(&robot);
    let generic = GenericController::new(&num);
    let generated = roamer_yaml::Roamer::default();
    let upper = roamer_yaml::UPPER_LIMITS;
    assert_eq!(upper[0], 2.2);
    assert_eq!(generic.structure().upper_limits, &upper);
    // Hip 1 a thousandth below its upper limit; Z pushes it outwards at 5 rad/s.
    let mut q = [0.3; 9];
    q[0] = 2.199;
    let mut z = [0.0; 9];
    z[0] = 5.0;
    let xdot = [0.1, -0.05, 0.2];
    let (mut a, mut b) = ([0.0; 9], [0.0; 9]);
    let ra = generic.scheme2_into(&q, &[], &xdot, &z, &mut a).unwrap();
    let rb = generated.scheme2_into(&q, &[], &xdot, &z, &mut b).unwrap();
    assert!(ra.limited && rb.limited, "{ra:?} {rb:?}");
    for c in 0..9 {
        assert!((a[c] - b[c]).abs() < 1e-12, "{a:?} vs {b:?}");
    }
    let bound = LIMIT_GAIN * (2.2 - 2.199);
    assert!(a[0] <= bound * (1.0 + 1e-12), "hip 1 at {} > {bound}", a[0]);
    assert!(
        (a[0] - bound * ra.scale).abs() < 1e-9,
        "held at the bound: {}",
        a[0]
    );
    let xs: Vec<f64> = xdot.iter().map(|x| x * ra.scale).collect();
    let res = residual(&num, &q, &[], &xs, &a);
    assert!(
        res < 1e-6,
        "the steering and wheel took over: residual {res}"
    );
    // Without the limit close, nothing changes: the same step as the unlimited law.
    q[0] = 0.3;
    let rc = generic.scheme2_into(&q, &[], &xdot, &z, &mut a).unwrap();
    assert!(!rc.limited);
    // A joint already past its limit is driven back.
    q[0] = 2.3;
    generic.scheme2_into(&q, &[], &xdot, &z, &mut a).unwrap();
    assert!(a[0] < 0.0, "driven back: {}", a[0]);
}

/// The four-legged base (hips limited to ±1.2 rad): every family's step keeps every hip
/// within its bounds at configurations near and past the limits, generated equal to
/// generic (flags included).
#[test]
fn quad_base_steps_keep_the_hips_within_their_limits() {
    use awr_core::kernels::LIMIT_GAIN;
    use awr_core::{Family, StepInput};
    use awr_robots::quad_roamer_urdf as m;
    let robot = load("robots/quad_roamer.urdf");
    let num = NumericModel::new(&robot);
    let generic = GenericController::new(&num);
    let generated = m::QuadRoamer::default();
    assert_eq!(
        generic.structure().families,
        &[Family::Scheme2, Family::Inverse, Family::Steered]
    );
    let mut rng = Rng::new(23);
    let mut limited = 0;
    for _ in 0..300 {
        let mut q = rng.vec(12, 3.0);
        for c in [0, 3, 6, 9] {
            q[c] = 1.25 * rng.range(-1.0, 1.0);
        }
        let xdot = rng.vec(3, 0.5);
        let z = rng.vec(12, 2.0);
        for family in [Family::Scheme2, Family::Inverse, Family::Steered] {
            let input = awr_core::StepInput {
                z: &z,
                ..StepInput::new(&q, &[], &xdot)
            };
            let (mut a, mut b) = ([0.0; 12], [0.0; 12]);
            let ra = generic.step_into(family, &input, &mut a).unwrap();
            let rb = generated.step_into(family, &input, &mut b).unwrap();
            assert_eq!(ra.limited, rb.limited);
            limited += usize::from(ra.limited);
            for c in 0..12 {
                assert!((a[c] - b[c]).abs() < 1e-10, "{family:?}: {a:?} vs {b:?}");
            }
            for c in [0, 3, 6, 9] {
                let (lo, hi) = (
                    LIMIT_GAIN * (m::LOWER_LIMITS[c] - q[c]),
                    LIMIT_GAIN * (m::UPPER_LIMITS[c] - q[c]),
                );
                // Within the bounds (scaling to the rate limits only slows a joint driven
                // back from outside them).
                assert!(
                    a[c] <= hi.max(0.0) + 1e-12
                        && a[c] >= lo.min(0.0) - 1e-12
                        && (hi >= 0.0 || a[c] < 0.0)
                        && (lo <= 0.0 || a[c] > 0.0),
                    "{family:?}: hip {c} at {} rad moves at {}, bounds [{lo}, {hi}]",
                    q[c],
                    a[c]
                );
            }
        }
    }
    assert!(limited > 100, "{limited}");
}
