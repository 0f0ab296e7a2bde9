//! The generated spatial rover step (`rover_step`, the `awr_core::rover::SpatialRover`
//! impl) equals awr-control's interpreted `GenericRover` over the interpreted model, on
//! random configurations, contact angles, tasks and steering rates, for the rocker-bogie
//! (scalar and `--sincos simd` modules) and the Curio; its columns by role are awr-model's
//! `rover_columns` of the description, the differential included.

use crate::Rng;
use awr_control::GenericRover;
use awr_core::ConstraintSystem;
use awr_core::rover::{RoverInput, SpatialRover, Suspension};
use awr_kin::NumericModel;
use std::path::Path;

fn load(source: &str) -> awr_model::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(source);
    let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
    awr_model::load(&path, &o).unwrap()
}

/// `generated`'s spatial rover step against the interpreted one of the description
/// `source`, on 300 random inputs; returns the largest difference of the joint rates.
fn compare(source: &str, generated: &dyn SpatialRover) -> f64 {
    let robot = load(source);
    let num = NumericModel::new(&robot);
    let cols = awr_model::suspension::rover_columns(&robot);
    let view = Suspension {
        wheels: &cols.wheels,
        steering: &cols.steering,
        passive: &cols.passive,
        differential: cols.differential,
    };
    assert_eq!(
        generated.suspension(),
        view,
        "{source}: the columns by role"
    );
    let interpreted = GenericRover::new(&num, &view);
    let d = num.dims();
    let mut rng = Rng::new(23);
    let (mut a, mut b) = (vec![0.0; d.joints], vec![0.0; d.joints]);
    let mut worst: f64 = 0.0;
    let mut moved = 0;
    let mut misses = 0;
    for k in 0..300 {
        // Suspension and steering angles within ±0.6 rad (a rover's range: folded far
        // beyond it, the Curio's system gets near-singular, a singular value near the
        // pseudo-inverse's cut, and the two solves part in the 4th digit at ±3 rad), wheel
        // angles anywhere, contact angles round the rim up to ±1.2 rad (a wheel climbing a
        // step's edge).
        let mut q = rng.vec(d.joints, 0.6);
        for &c in view.wheels {
            q[c] = rng.range(-3.0, 3.0);
        }
        let gamma = rng.vec(d.wheels, 1.2);
        let task = [
            rng.range(-1.0, 1.0),
            rng.range(-0.3, 0.3),
            rng.range(-1.0, 1.0),
        ];
        let rates = rng.vec(d.joints, 1.0);
        let input = RoverInput {
            q: &q,
            gamma: &gamma,
            task,
            steering_rates: &rates,
        };
        let ra = generated.spatial_step_into(&input, &mut a).unwrap();
        let rb = interpreted.spatial_step_into(&input, &mut b).unwrap();
        let scale = 1.0 + b.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        let diff = awr_approx::max_abs_diff(&a, &b) / scale;
        // The least-squares solution's sensitivity to rounding: κ² of the kept singular
        // values and the residual (the task's residual is not zero for random steering
        // rates); 1e-12 where the system is well conditioned.
        let (kappa, reference) = condition(&num, &view, &input);
        let tol = 1e-12 + 1e-15 * kappa * kappa * (1.0 + rb.residual);
        if diff >= tol {
            // nalgebra's SVD (static or dynamic sizes) misses now and then (dimforge/nalgebra
            // issue 1172): the two differ only where one of them, or both, is off the
            // normal equations' solution of the same system (full column rank here).
            let off = |x: &[f64]| {
                let w: Vec<f64> = view.wheels.iter().map(|&c| x[c]).collect();
                awr_approx::max_abs_diff(&w, &reference) / scale
            };
            let (oa, ob) = (off(&a), off(&b));
            assert!(
                oa.max(ob) > 10.0 * tol,
                "{source}, case {k} (κ {kappa:.3e}): {a:?} vs {b:?}"
            );
            eprintln!(
                "{source}, case {k}: nalgebra's SVD missed in the {} step ({:.3e} off the normal equations)",
                if oa > ob { "generated" } else { "interpreted" },
                oa.max(ob)
            );
            misses += 1;
            continue;
        }
        worst = worst.max(diff);
        assert!(
            (ra.residual - rb.residual).abs() < tol * (1.0 + rb.residual),
            "{source}, case {k}: {ra:?} vs {rb:?}"
        );
        // The steering rates pass through, the passive joints are not commanded.
        for &c in view.steering {
            assert_eq!(a[c], rates[c]);
        }
        for &c in view.passive {
            assert_eq!(a[c], 0.0);
        }
        if view.wheels.iter().any(|&c| a[c].abs() > 1e-3) {
            moved += 1;
        }
    }
    assert!(moved > 240, "{source}: the wheels turn ({moved} of 300)");
    assert!(
        misses <= 6,
        "{source}: the SVD missed in {misses} of 300 cases"
    );
    worst
}

#[test]
fn generated_rover_step_equals_the_interpreted_one() {
    use awr_fixtures::simd;
    use awr_robots::rocker_bogie_urdf as m;
    let worst = compare("robots/rocker_bogie.urdf", &m::RockerBogie::default());
    eprintln!("rocker-bogie: generated vs interpreted spatial rover step, worst {worst:.3e}");
    compare(
        "robots/rocker_bogie.urdf",
        &simd::rocker_bogie_urdf::RockerBogie::default(),
    );
    // The system's sizes: 18 contact rows and the differential's; 6 wheels, the free
    // (v_z, ω_x, ω_y), 4 passive joints (rockers and bogies).
    assert_eq!((m::ROVER_ROWS, m::ROVER_UNKNOWNS), (19, 13));
    let s = m::SUSPENSION;
    assert_eq!(s.passive, &[0, 3, 7, 10]);
    assert_eq!(s.differential, Some((0, 7, 1.0)));
}

#[test]
fn the_curios_generated_rover_step_equals_the_interpreted_one() {
    use awr_fixtures::rovers::curio_sawppy_rocker_bogie_urdf as m;
    let worst = compare(
        "tests/fixtures/real-urdf/curio_sawppy_rocker_bogie.urdf",
        &m::Curio::default(),
    );
    eprintln!("Curio: generated vs interpreted spatial rover step, worst {worst:.3e}");
    assert_eq!((m::ROVER_ROWS, m::ROVER_UNKNOWNS), (19, 13));
    assert_eq!(m::SUSPENSION.differential, Some((0, 3, 1.0)));
}

#[test]
fn the_rover_step_solves_the_task_exactly_on_flat_ground() {
    // At the reference configuration on flat ground a straight run is feasible: every
    // wheel turns at v / r, nothing slips (residual 0), steering and suspension at rest.
    use awr_robots::rocker_bogie_urdf as m;
    let robot = load("robots/rocker_bogie.urdf");
    let rover = m::RockerBogie::default();
    let (out, report) = rover.rover_step(
        &[0.0; m::NUM_JOINTS],
        &[0.0; m::NUM_WHEELS],
        &[0.3, 0.0, 0.0],
        &[0.0; m::NUM_JOINTS],
    );
    for (i, &c) in m::ROVER_WHEELS.iter().enumerate() {
        let r = robot.value(&robot.wheels[i].radius);
        assert!(
            (out[c] - 0.3 / r).abs() < 1e-9,
            "wheel {i}: {} vs {}",
            out[c],
            0.3 / r
        );
    }
    assert!(report.residual < 1e-12, "{report:?}");
}

#[test]
fn every_spatial_builtin_has_the_rover_step() {
    for b in awr_robots::BUILTIN {
        let planar = (b.make)().planar();
        assert_eq!(b.rover.is_some(), !planar, "{}", b.module);
    }
}

#[test]
fn the_rover_step_checks_its_slices() {
    use awr_robots::rocker_bogie_urdf as m;
    let rover = m::RockerBogie::default();
    let q = [0.0; m::NUM_JOINTS];
    let mut out = [0.0; m::NUM_JOINTS];
    let short = [0.0; 3];
    let input = RoverInput {
        q: &q,
        gamma: &short,
        task: [0.1, 0.0, 0.0],
        steering_rates: &q,
    };
    let e = rover.spatial_step_into(&input, &mut out).unwrap_err();
    assert!(e.to_string().contains("gamma"), "{e}");
}

/// The condition number of the spatial rover system at `input` (its largest singular value
/// over its smallest kept one, above `RANK_TOL` times the Frobenius norm) and the wheel
/// rates of its least-squares solution by the normal equations (Cholesky).
fn condition(
    sys: &dyn ConstraintSystem,
    s: &Suspension<'_>,
    input: &RoverInput<'_>,
) -> (f64, Vec<f64>) {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    sys.eval_into(input.q, input.gamma, &mut p, &mut qm)
        .unwrap();
    let p = nalgebra::DMatrix::from_vec(d.rows, d.body, p);
    let qm = nalgebra::DMatrix::from_vec(d.rows, d.joints, qm);
    let mut m = nalgebra::DMatrix::zeros(s.rows(d.rows), s.unknowns());
    let mut b = nalgebra::DVector::zeros(s.rows(d.rows));
    awr_core::rover::spatial_rover_system(&p, &qm, s, input, &mut m, &mut b);
    let cut = awr_core::rover::RANK_TOL * m.norm();
    let sv = m.singular_values();
    let kept = sv
        .iter()
        .copied()
        .filter(|&x| x > cut)
        .fold(f64::INFINITY, f64::min);
    let x = (m.transpose() * &m)
        .cholesky()
        .map(|c| c.solve(&(m.transpose() * &b)))
        .unwrap_or_else(|| nalgebra::DVector::zeros(s.unknowns()));
    (sv.max() / kept, (0..s.wheels.len()).map(|j| x[j]).collect())
}
