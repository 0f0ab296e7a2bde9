//! Second-order kinematics, compiled and run: the generated `constraints_dot` (through
//! `ConstraintSystem::eval_dot_into`) equals central differences of the generated
//! `constraints` along a trajectory and the interpreted path (dual numbers) to 1e-12, for
//! every robot in robots/; the joint accelerations satisfy the acceleration constraints; the
//! steering feed-forward changes the steered step as documented.

use crate::Rng;
use awr_approx::max_abs_diff;
use awr_core::{ConstraintSystem, Family, StepInput};
use awr_kin::NumericModel;
use awr_robots::BUILTIN;
use std::path::Path;

fn load(source: &str) -> awr_model::Robot {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    awr_model::load(&root.join(source), &Default::default()).unwrap()
}

/// `P`, `Q` of `sys` at `q`, `gamma`.
fn pq(sys: &dyn ConstraintSystem, q: &[f64], g: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, g, &mut p, &mut qm).unwrap();
    (p, qm)
}

/// `Ṗ`, `Q̇` of `sys`.
fn pq_dot(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    g: &[f64],
    qd: &[f64],
    gd: &[f64],
) -> (Vec<f64>, Vec<f64>) {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_dot_into(q, g, qd, gd, &mut p, &mut qm).unwrap();
    (p, qm)
}

#[test]
fn constraints_dot_equals_differences_of_constraints_and_the_interpreted_path() {
    let mut moving = 0;
    for b in BUILTIN {
        let generated = (b.make)();
        let robot = load(b.source);
        let num = NumericModel::new(&robot);
        let d = generated.dims();
        let mut rng = Rng::new(0x2545_f491_4f6c_dd1d);
        let (mut fd_worst, mut num_worst, mut scale) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..50 {
            // A trajectory q(t) = q0 + q̇0 t + a t²/2 (likewise γ), at t = 0.3.
            let (q0, qd0, qa) = (
                rng.vec(d.joints, 3.0),
                rng.vec(d.joints, 2.0),
                rng.vec(d.joints, 1.0),
            );
            let (g0, gd0, ga) = (
                rng.vec(d.wheels, 0.3),
                rng.vec(d.wheels, 1.0),
                rng.vec(d.wheels, 1.0),
            );
            let at = |x0: &[f64], v: &[f64], a: &[f64], t: f64| -> Vec<f64> {
                (0..x0.len())
                    .map(|i| x0[i] + v[i] * t + 0.5 * a[i] * t * t)
                    .collect()
            };
            let rate = |v: &[f64], a: &[f64], t: f64| -> Vec<f64> {
                (0..v.len()).map(|i| v[i] + a[i] * t).collect()
            };
            let (t, h) = (0.3, 1e-5);
            let (q, g) = (at(&q0, &qd0, &qa, t), at(&g0, &gd0, &ga, t));
            let (qd, gd) = (rate(&qd0, &qa, t), rate(&gd0, &ga, t));
            let (pp, qp) = pq(
                generated.as_ref(),
                &at(&q0, &qd0, &qa, t + h),
                &at(&g0, &gd0, &ga, t + h),
            );
            let (pm, qmm) = pq(
                generated.as_ref(),
                &at(&q0, &qd0, &qa, t - h),
                &at(&g0, &gd0, &ga, t - h),
            );
            let fd = |a: &[f64], b: &[f64]| -> Vec<f64> {
                a.iter().zip(b).map(|(x, y)| (x - y) / (2.0 * h)).collect()
            };
            let (pd, qmd) = pq_dot(generated.as_ref(), &q, &g, &qd, &gd);
            fd_worst = fd_worst
                .max(max_abs_diff(&pd, &fd(&pp, &pm)))
                .max(max_abs_diff(&qmd, &fd(&qp, &qmm)));
            scale = scale.max(pd.iter().chain(&qmd).fold(0.0, |m, x| m.max(x.abs())));
            let (pn, qn) = pq_dot(&num, &q, &g, &qd, &gd);
            num_worst = num_worst
                .max(max_abs_diff(&pd, &pn))
                .max(max_abs_diff(&qmd, &qn));
        }
        // Constant matrices (a mecanum base) have zero derivatives; every other robot not.
        moving += usize::from(scale > 0.1);
        assert!(
            fd_worst < 1e-7,
            "{}: against differences {fd_worst}",
            b.source
        );
        assert!(
            num_worst < 1e-12,
            "{}: generated vs interpreted {num_worst}",
            b.source
        );
    }
    assert_eq!(moving, BUILTIN.len() - 1);
}

#[test]
fn eval_dot_into_refuses_wrong_lengths_alike() {
    for b in BUILTIN {
        let generated = (b.make)();
        let robot = load(b.source);
        let num = NumericModel::new(&robot);
        let d = generated.dims();
        let (q, g) = (vec![0.1; d.joints], vec![0.1; d.wheels]);
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        for sys in [generated.as_ref(), &num as &dyn ConstraintSystem] {
            let e = sys
                .eval_dot_into(&q, &g, &q[1..], &g, &mut p, &mut qm)
                .unwrap_err();
            assert_eq!(
                (e.argument, e.expected, e.got),
                ("qdot", d.joints, d.joints - 1)
            );
            let e = sys
                .eval_dot_into(&q, &g, &q, &g, &mut p[1..], &mut qm)
                .unwrap_err();
            assert_eq!(e.argument, "pdot", "{}", b.source);
            if !generated.planar() {
                let e = sys
                    .eval_dot_into(&q, &g, &q, &[], &mut p, &mut qm)
                    .unwrap_err();
                assert_eq!(e.argument, "gamma_dot", "{}", b.source);
            }
            assert!(
                p.iter().chain(&qm).all(|x| *x == 0.0),
                "{}: wrote on error",
                b.source
            );
        }
    }
}

#[test]
fn joint_accelerations_are_the_rate_of_the_inverse_rates() {
    // A chassis moving at V(t) = V0 + V̇ t with its joints at the inverse family's rates
    // q̇(t) = Q⁺ P V: for robots whose constraints hold exactly (no skid-steer), the joint
    // accelerations for V̇ equal the rate of those rates (central differences along the
    // motion), and the acceleration constraints hold (zero residual).
    for key in [
        "robots/swerve.urdf",
        "robots/mecanum.yaml",
        "robots/tricycle.urdf",
        "robots/diffdrive.urdf",
    ] {
        let b = awr_robots::builtin(key).unwrap();
        let sys = (b.make)();
        let ctl = (b.controller)();
        let d = sys.dims();
        let g = vec![0.0; if sys.planar() { 0 } else { d.wheels }];
        let mut rng = Rng::new(11);
        let q0 = rng.vec(d.joints, 0.5);
        // A twist the robot can follow (a differential drive: no lateral speed).
        let v0 = [
            0.4,
            if key.contains("diffdrive") || key.contains("tricycle") {
                0.0
            } else {
                0.2
            },
            0.3,
        ];
        let vdot = [0.2, 0.0, -0.1];
        // The steering-free twist: rates from the inverse family, posture at rest; joints
        // integrated by the rates (RK2 with a small step) so the motion is consistent.
        let rates = |q: &[f64], v: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; d.joints];
            let input = StepInput::new(q, &g, v);
            let family = if sys.structure().supports(Family::Inverse) {
                Family::Inverse
            } else {
                Family::Steered
            };
            ctl.step_into(family, &input, &mut out).unwrap();
            out
        };
        if !sys.structure().supports(Family::Inverse) {
            continue;
        }
        let h = 1e-5;
        let v_at = |t: f64| -> Vec<f64> { (0..3).map(|i| v0[i] + vdot[i] * t).collect() };
        let qd0 = rates(&q0, &v_at(0.0));
        let step = |s: f64| -> Vec<f64> {
            let mid: Vec<f64> = (0..d.joints).map(|j| q0[j] + 0.5 * s * qd0[j]).collect();
            let r = rates(&mid, &v_at(0.5 * s));
            (0..d.joints).map(|j| q0[j] + s * r[j]).collect()
        };
        let (qp, qm) = (step(h), step(-h));
        let (rp, rm) = (rates(&qp, &v_at(h)), rates(&qm, &v_at(-h)));
        let want: Vec<f64> = (0..d.joints).map(|j| (rp[j] - rm[j]) / (2.0 * h)).collect();
        let (qdd, residual) = awr_control::joint_accelerations(
            sys.as_ref(),
            &q0,
            &g,
            &qd0,
            &vec![0.0; g.len()],
            &v0,
            &vdot,
        )
        .unwrap();
        assert!(residual < 1e-9, "{key}: residual {residual}");
        // The steps command no passive joint (a castor's rate is 0 in them): compare the
        // actuated joints.
        let act = sys.structure().actuated;
        let pick =
            |x: &[f64]| -> Vec<f64> { (0..d.joints).filter(|&j| act[j]).map(|j| x[j]).collect() };
        let (qdd, want) = (pick(&qdd), pick(&want));
        let worst = max_abs_diff(&qdd, &want);
        assert!(worst < 1e-4, "{key}: {qdd:?} vs {want:?}");
        assert!(qdd.iter().any(|x| x.abs() > 0.01), "{key}: {qdd:?}");
    }
}

#[test]
fn steering_feedforward_keeps_a_turning_swerve_aligned() {
    // The swerve translating along a direction that turns at ω: at alignment the
    // feed-forward turns every steering joint at ω (the lag `β̇/k_steer` gone), and without
    // an acceleration the steering joints hold (no error, no rate).
    let b = awr_robots::builtin("robots/swerve.urdf").unwrap();
    let (sys, ctl) = ((b.make)(), (b.controller)());
    let d = sys.dims();
    let st = sys.structure();
    let (speed, omega, dir) = (0.5, 0.8, 0.3f64);
    let xdot = [speed * dir.cos(), speed * dir.sin(), 0.0];
    // d/dt of the body twist [v cos θ, v sin θ, 0] with θ̇ = ω.
    let xddot = [-speed * omega * dir.sin(), speed * omega * dir.cos(), 0.0];
    // Aligned: steering joints at the direction (the steered step's own rest point).
    let mut q = vec![0.0; d.joints];
    for _ in 0..200 {
        let mut out = vec![0.0; d.joints];
        ctl.step_into(Family::Steered, &StepInput::new(&q, &[], &xdot), &mut out)
            .unwrap();
        for s in st.steering {
            q[s.joint] += out[s.joint] * 0.05;
        }
    }
    let mut plain = vec![0.0; d.joints];
    ctl.step_into(Family::Steered, &StepInput::new(&q, &[], &xdot), &mut plain)
        .unwrap();
    let mut ff = vec![0.0; d.joints];
    let input = StepInput {
        xddot: &xddot,
        ..StepInput::new(&q, &[], &xdot)
    };
    ctl.step_into(Family::Steered, &input, &mut ff).unwrap();
    // A small time step later: the direction has turned by ω dt; steered at the
    // feed-forward, the joints still point along it (the plain step asks for no rate),
    // steered without, they lag by ω dt (the plain step asks for k_steer ω dt).
    let dt = 1e-3;
    let later = [
        speed * (dir + omega * dt).cos(),
        speed * (dir + omega * dt).sin(),
        0.0,
    ];
    let after = |rates: &[f64]| -> Vec<f64> {
        let mut q2 = q.clone();
        for s in st.steering {
            q2[s.joint] += rates[s.joint] * dt;
        }
        let mut out = vec![0.0; d.joints];
        ctl.step_into(Family::Steered, &StepInput::new(&q2, &[], &later), &mut out)
            .unwrap();
        out
    };
    let (with, without) = (after(&ff), after(&plain));
    let lag = StepInput::K_STEER * omega * dt;
    for s in st.steering {
        assert!(plain[s.joint].abs() < 1e-6, "{}", plain[s.joint]);
        assert!(
            (ff[s.joint].abs() - omega).abs() < 1e-6,
            "{} vs {omega}",
            ff[s.joint]
        );
        assert!(
            with[s.joint].abs() < 1e-3 * lag,
            "{} vs {lag}",
            with[s.joint]
        );
        assert!(
            (without[s.joint].abs() - lag).abs() < 1e-3 * lag,
            "{} vs {lag}",
            without[s.joint]
        );
    }
}
