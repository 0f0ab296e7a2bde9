//! Swedish wheels on rapier: a mecanum base driven open loop with the wheel rates the
//! kinematic model gives for a chassis twist moves with that twist; robots the sphere model
//! cannot represent are refused naming the wheel.

use super::{drive, robot};
use awr_core::ConstraintSystem;
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::Plant;
use rapier3d_f64::na::{DMatrix, DVector};

/// The wheel rates `q̇` with `Q q̇ = P V` for the body twist `v` at `q` (least squares).
fn rates_for(sys: &dyn ConstraintSystem, q: &[f64], v: [f64; 3]) -> Vec<f64> {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(q, &[], &mut p, &mut qm).unwrap();
    let p = DMatrix::from_vec(d.rows, d.body, p);
    let qm = DMatrix::from_vec(d.rows, d.joints, qm);
    let rhs = &p * DVector::from_column_slice(&v);
    let x = qm.svd(true, true).solve(&rhs, 1e-12).unwrap();
    x.iter().copied().collect()
}

#[test]
fn a_mecanum_base_moves_with_the_kinematic_models_twist() {
    let r = robot("robots/mecanum.yaml");
    let numeric = awr_kin::NumericModel::new(&r);
    // Sideways (the motion only the rollers allow), forward, and sideways while turning.
    for v in [[0.0, 0.3, 0.0], [0.3, 0.0, 0.0], [0.0, 0.2, 0.5]] {
        let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
        let n = p.state().q.len();
        let u = rates_for(&numeric, &vec![0.0; n], v);
        drive(&mut p, &u, 300);
        let (s0, q0) = (p.state().pose, p.state().q.clone());
        drive(&mut p, &u, 500);
        let s = p.state();
        // The chassis twist over the last 0.5 s, in the chassis frame at its mean heading.
        let psi = 0.5 * (s.pose[2] + s0[2]);
        let (dx, dy) = (s.pose[0] - s0[0], s.pose[1] - s0[1]);
        let (sn, cs) = psi.sin_cos();
        let measured = [
            (cs * dx + sn * dy) / 0.5,
            (-sn * dx + cs * dy) / 0.5,
            (s.pose[2] - s0[2]) / 0.5,
        ];
        // The kinematic model's twist for the wheel rates the engine actually turned.
        let rates: Vec<f64> = s.q.iter().zip(&q0).map(|(a, b)| (a - b) / 0.5).collect();
        let (model, _) = awr_control::twist_from_rates(&numeric, &s.q, &[], &rates).unwrap();
        let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
        eprintln!("commanded {v:?}: measured {measured:?}, model of the wheel rates {model:?}");
        for k in 0..2 {
            assert!(
                (measured[k] - model[k]).abs() < 0.01 * speed,
                "{v:?}: component {k}: measured {} against the model's {}",
                measured[k],
                model[k]
            );
            assert!(
                (measured[k] - v[k]).abs() < 0.01 * speed,
                "{v:?}: component {k}: measured {} against the commanded {}",
                measured[k],
                v[k]
            );
        }
        assert!(
            (measured[2] - v[2]).abs() < 0.01 * v[2].abs().max(0.1),
            "{v:?}: yaw rate {} against {}",
            measured[2],
            v[2]
        );
        // The wheels turn at the commanded rates (the drives keep up). Turning while
        // translating, a drive also turns its sphere's rotor inertia, which the plant puts
        // on the sphere about every axis: the roller's spin about `a` turning with the
        // chassis at ω needs `J ρ̇ ω` about `n` from the drive (wheel 2 lagged 0.033 rad/s
        // at 0.5 rad/s, the others less; 3 % with the rotor on the drive coordinate only).
        for (c, (&w, &cmd)) in rates.iter().zip(&u).enumerate() {
            eprintln!("  wheel {c}: {w} against {cmd}");
            assert!(
                (w - cmd).abs() < 0.05 * cmd.abs().max(1.0),
                "wheel {c}: {w} against {cmd}"
            );
        }
        // The rollers' contacts do not slip.
        let slip: Vec<f64> = p
            .wheel_slip_vectors()
            .iter()
            .map(|s| (s[0] * s[0] + s[1] * s[1]).sqrt())
            .collect();
        eprintln!("  slip {slip:?}");
        for (k, m) in slip.iter().enumerate() {
            assert!(*m < 0.01 * speed, "{v:?}: wheel {k} slips at {m} m/s");
        }
    }
}

#[test]
fn swedish_wheels_with_rollers_along_the_axle_are_refused_naming_the_wheel() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/mecanum.yaml"
    ))
    .unwrap()
    .replacen("roller: -pi/4", "roller: pi/2", 1);
    // The loader refuses such a wheel (its spin moves no constrained direction) …
    let e = awr_model::load_yaml_str("mecanum_bad.yaml", &text).unwrap_err();
    assert!(
        e.to_string().contains("joint `wheel_fl`: roller angle"),
        "{e}"
    );
    // … and so does the rapier plant, for a robot built another way.
    let mut r = awr_model::load_yaml_str(
        "mecanum_bad.yaml",
        &text.replacen("roller: pi/2", "roller: -pi/4", 1),
    )
    .unwrap();
    r.wheels[0].kind = awr_model::WheelKind::Swedish {
        roller: awr_model::Value::Const(std::f64::consts::FRAC_PI_2),
    };
    let e = RapierPlant::new(&r, &PhysicsOptions::default())
        .err()
        .unwrap();
    let text = e.to_string();
    assert!(
        text.contains("mecanum_bad.yaml") && text.contains("wheel_fl") && text.contains("axle"),
        "{text}"
    );
}

#[test]
fn the_mecanum_base_tracks_its_default_scenario_on_rapier() {
    // `awr simulate robots/mecanum.yaml --plant rapier`, Scheme I, cut to 3.5 s (metrics
    // after the default 3 s transient; the whole lap is in docs/simulation.md).
    let r = robot("robots/mecanum.yaml");
    let numeric = awr_kin::NumericModel::new(&r);
    let mut sc = awr_sim::default_scenario(&r, &numeric, awr_core::Family::Scheme1).unwrap();
    sc.duration = 3.5;
    let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
    let run = super::run_on(&mut p, &r, &sc, awr_core::Family::Scheme1);
    let m = run.summary(sc.transient);
    eprintln!(
        "mecanum on rapier: path RMS {} m, heading RMS {} rad, slip RMS {} m/s",
        m.path_rms_m, m.heading_rms_rad, m.slip_rms_mps
    );
    assert!(m.path_rms_m < 1e-3, "path RMS {} m", m.path_rms_m);
    assert!(
        m.heading_rms_rad < 1e-3,
        "heading RMS {} rad",
        m.heading_rms_rad
    );
    // The rollers' contacts hold (with 16 solver iterations of one step they slid at
    // 1.2e-3 m/s RMS over the whole lap, with 8 at 1.7e-2).
    assert!(m.slip_rms_mps < 1e-3, "slip RMS {} m/s", m.slip_rms_mps);
}

#[test]
fn swedish_wheels_are_free_bodies_on_impulse_joints_out_of_the_multibody() {
    // The mecanum's four spheres on impulse joints and its chassis a free body: no
    // multibody whose mass matrix every solver iteration would recompute (with the spheres
    // as spherical multibody links it had 6 + 4 × 3 = 18 degrees of freedom).
    let mecanum =
        RapierPlant::new(&robot("robots/mecanum.yaml"), &PhysicsOptions::default()).unwrap();
    assert_eq!(mecanum.multibody_dofs(), 0);
    // Conventional wheels stay multibody joints: the diff drive's root and two wheels.
    let diff =
        RapierPlant::new(&robot("robots/diffdrive.urdf"), &PhysicsOptions::default()).unwrap();
    assert!(diff.multibody_dofs() >= 8, "{}", diff.multibody_dofs());
}

#[test]
fn swedish_wheels_run_one_physics_step_of_many_solver_iterations() {
    // The rollers' accuracy comes from short TGS substeps inside one physics step, not
    // from more world steps: 1 step of 32 iterations, one Gauss–Seidel sweep each, friction
    // in the biased pass; the other robots keep the defaults.
    let mecanum =
        RapierPlant::new(&robot("robots/mecanum.yaml"), &PhysicsOptions::default()).unwrap();
    let o = mecanum.options();
    assert_eq!(
        (o.substeps, o.solver_iterations, o.pgs_iterations),
        (1, 32, 1)
    );
    assert!(o.friction_in_bias_pass);
    // A scenario asking for more gets it.
    let more = PhysicsOptions {
        substeps: 2,
        solver_iterations: 40,
        ..PhysicsOptions::default()
    };
    let p = RapierPlant::new(&robot("robots/mecanum.yaml"), &more).unwrap();
    assert_eq!(
        (p.options().substeps, p.options().solver_iterations),
        (2, 40)
    );
    let diff =
        RapierPlant::new(&robot("robots/diffdrive.urdf"), &PhysicsOptions::default()).unwrap();
    let o = diff.options();
    assert_eq!(
        (o.substeps, o.solver_iterations, o.pgs_iterations),
        (1, 3, 2)
    );
}
