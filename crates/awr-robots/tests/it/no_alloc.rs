//! A counting global allocator proves that evaluating generated `P`, `Q` allocates nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

// The workspace denies `unsafe_code`; a global allocator cannot be written without it (the
// trait is `unsafe`): this test-only wrapper forwards to `System` and counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<F: FnMut()>(mut f: F) -> usize {
    let before = ALLOCS.with(Cell::get);
    f();
    ALLOCS.with(Cell::get) - before
}

#[test]
fn generated_evaluation_allocates_nothing() {
    use awr_robots::{roamer_yaml, rocker_bogie_urdf};
    let roamer = roamer_yaml::Roamer::default();
    let rover = rocker_bogie_urdf::RockerBogie::default();
    let mut sink = 0.0;
    let n = allocations(|| {
        for k in 0..1000 {
            let x = k as f64 * 1e-3;
            let (p, q) = roamer.constraints(&[x; roamer_yaml::NUM_JOINTS]);
            sink += p[(0, 0)] + q[(1, 0)];
            let (p, q) = rover.constraints(
                &[x; rocker_bogie_urdf::NUM_JOINTS],
                &[x; rocker_bogie_urdf::NUM_WHEELS],
            );
            sink += p[(0, 0)] + q[(1, 0)];
            let (p1, _) = roamer.branch_2(&[x; roamer_yaml::NUM_JOINTS]);
            sink += p1[(0, 1)];
        }
    });
    assert_eq!(n, 0, "allocations during evaluation");
    // The trait path through slices allocates nothing either.
    use awr_core::ConstraintSystem;
    let (mut p, mut q) = ([0.0; 18], [0.0; 54]);
    let n = allocations(|| {
        for _ in 0..100 {
            roamer.eval_into(&[0.1; 9], &[], &mut p, &mut q).unwrap();
        }
    });
    assert_eq!(n, 0);
    // The counter works: a Vec allocates.
    assert!(allocations(|| sink += vec![1.0; 4][0]) > 0);
    assert!(sink.is_finite());
}

#[test]
fn simd_and_batched_evaluation_allocate_nothing() {
    use awr_fixtures::simd;
    use awr_robots::{roamer_yaml, rocker_bogie_urdf};
    let roamer = simd::roamer_yaml::Roamer::default();
    let rover = simd::rocker_bogie_urdf::RockerBogie::default();
    let scalar = roamer_yaml::Roamer::default();
    // Buffers first: the batch writes into what the caller holds.
    let qs: Vec<roamer_yaml::Joints> = (0..67).map(|k| [k as f64 * 0.1; 9]).collect();
    let mut out = vec![(roamer_yaml::PMatrix::zeros(), roamer_yaml::QMatrix::zeros()); 67];
    let mut out_s = out.clone();
    let qr = vec![[0.1; rocker_bogie_urdf::NUM_JOINTS]; 9];
    let gr = vec![[0.05; rocker_bogie_urdf::NUM_WHEELS]; 9];
    let mut out_r = vec![
        (
            rocker_bogie_urdf::PMatrix::zeros(),
            rocker_bogie_urdf::QMatrix::zeros()
        );
        9
    ];
    let ql = vec![[awr_core::simd::F64x4([0.1, 0.2, 0.3, 0.4]); 9]; 5];
    let zero = awr_core::simd::F64x4::ZERO;
    let mut out_l = vec![
        (
            simd::roamer_yaml::PLanes::from_element(zero),
            simd::roamer_yaml::QLanes::from_element(zero)
        );
        5
    ];
    let mut sink = 0.0;
    let n = allocations(|| {
        for k in 0..100 {
            let x = k as f64 * 1e-2;
            let (p, q) = roamer.constraints(&[x; 9]);
            sink += p[(0, 0)] + q[(1, 0)];
            let (p, _) = rover.constraints(
                &[x; rocker_bogie_urdf::NUM_JOINTS],
                &[x; rocker_bogie_urdf::NUM_WHEELS],
            );
            sink += p[(0, 0)];
            roamer.constraints_batch(&qs, &mut out).unwrap();
            scalar.constraints_batch(&qs, &mut out_s).unwrap();
            rover.constraints_batch(&qr, &gr, &mut out_r).unwrap();
            roamer.constraints_batch_lanes(&ql, &mut out_l).unwrap();
            sink += out_l[1].0[(0, 0)].0[2];
            sink += out[66].0[(0, 0)] + out_s[3].1[(1, 0)] + out_r[8].0[(0, 0)];
            // The lane controller steps.
            let v = |x: f64| awr_core::simd::F64x4([x, -x, 0.5 * x, 2.0]);
            let (r2, _) = roamer.scheme2_step_lanes(&ql[0], &[v(0.3), v(0.1), v(x)], &[v(0.01); 9]);
            let (r1, _) = roamer.scheme1_step_lanes(&ql[1], &[v(0.3), v(0.1), v(x)], &[v(0.05); 3]);
            let (ri, _) = rover.inverse_step_lanes(
                &[v(0.1); rocker_bogie_urdf::NUM_JOINTS],
                &[v(0.05); rocker_bogie_urdf::NUM_WHEELS],
                &[v(0.3), v(0.0), v(0.0), v(0.0), v(0.0), v(0.1)],
            );
            sink += r2[0].0[1] + r1[2].0[0] + ri[0].0[3];
        }
    });
    assert_eq!(n, 0, "allocations during SIMD or batched evaluation");
    assert!(sink.is_finite());
}

#[test]
fn generated_control_steps_allocate_nothing() {
    use awr_robots::roamer_yaml::Roamer;
    let r = Roamer::default();
    let mut sink = 0.0;
    let n = allocations(|| {
        for k in 0..1000 {
            let x = k as f64 * 1e-3;
            let (qd, rep) = r.scheme1_step(&[x; 9], &[0.1, x, 0.2], &[0.3, -0.1, x]);
            sink += qd[1] + rep.scale;
            let (qd, rep) = r.scheme2_step(&[x; 9], &[0.1, x, 0.2], &[x; 9]);
            sink += qd[2] + rep.scale;
        }
    });
    assert_eq!(n, 0, "allocations in control steps");
    assert!(sink.is_finite());
}

/// The drive layer with every limit on (chassis velocity, acceleration, deceleration and
/// jerk, timeout, joint acceleration limits, feed-forward) around generated steps allocates
/// nothing, including the tricycle's steering check (limited steering joints: `P` and `Q`
/// evaluated into the caller's scratch) and the stale ramp to rest.
#[test]
fn drive_layer_allocates_nothing() {
    use awr_robots::{swerve_urdf::Swerve, tricycle_urdf::Tricycle};
    assert_eq!(drive_allocations(&Swerve::default(), false), 0);
    assert_eq!(drive_allocations(&Tricycle::default(), true), 0);
}

/// Allocations of 2000 drive steps of `robot` (1 s of commands, then stale); checks that
/// the steering check's scratch is needed exactly when `limited_steering`.
fn drive_allocations<S: awr_core::Controller + awr_core::ConstraintSystem>(
    robot: &S,
    limited_steering: bool,
) -> usize {
    use awr_core::{AxisLimits, DriveConfig, DriveLayer, Family, StepInput};
    let axis = AxisLimits {
        max_velocity: 1.0,
        max_acceleration: 2.0,
        max_deceleration: 3.0,
        max_jerk: 50.0,
    };
    let config = DriveConfig::new(Family::Steered)
        .with_axis(0, axis)
        .with_axis(1, axis)
        .with_axis(2, axis)
        .with_timeout(0.1);
    let n = robot.dims().joints;
    let mut layer = DriveLayer::<16>::new(robot.dims(), config).unwrap();
    layer.set_joint_accelerations(&[100.0; 8][..n]).unwrap();
    let mut scratch = [0.0; 128];
    assert!(layer.scratch_len(robot) <= scratch.len());
    assert_eq!(layer.scratch_len(robot) > 0, limited_steering);
    let (mut out, ff, q) = ([0.0; 8], [0.01; 8], [0.3; 8]);
    let allocs = allocations(|| {
        for k in 0..2000 {
            let t = f64::from(k) * 1e-3;
            if k < 1000 {
                layer.command(t, &[-0.5, 0.3, 0.4]).unwrap();
            }
            let input = StepInput::new(&q[..n], &[], &[]);
            layer
                .step(
                    t,
                    robot,
                    robot,
                    &input,
                    &ff[..n],
                    &mut scratch,
                    &mut out[..n],
                )
                .unwrap();
        }
    });
    // The run reached the stale ramp and rest (only the feed-forward left).
    assert!(layer.rates().iter().all(|r| r.abs() <= 0.01 + 1e-12));
    allocs
}

#[test]
fn the_generated_rover_step_allocates_nothing() {
    use awr_core::rover::{RoverInput, SpatialRover};
    use awr_robots::rocker_bogie_urdf as m;
    let rover = m::RockerBogie::default();
    let mut sink = 0.0;
    let mut out = [0.0; m::NUM_JOINTS];
    let n = allocations(|| {
        for k in 0..200 {
            let x = k as f64 * 1e-2;
            let q = [0.3 * x.sin(); m::NUM_JOINTS];
            let gamma = [0.5 * x.cos(); m::NUM_WHEELS];
            let (qd, report) = rover.rover_step(&q, &gamma, &[0.2, 0.01, x], &q);
            sink += qd[2] + report.residual;
            // The trait path through slices.
            let input = RoverInput {
                q: &q,
                gamma: &gamma,
                task: [0.2, 0.0, 0.1],
                steering_rates: &q,
            };
            rover.spatial_step_into(&input, &mut out).unwrap();
            sink += out[2];
        }
    });
    assert_eq!(n, 0, "allocations in the spatial rover step");
    assert!(sink.is_finite() && sink != 0.0);
}
