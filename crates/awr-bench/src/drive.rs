//! The cost of the drive layer (`awr_core::drive`): a generated step through the
//! `Controller` trait, bare and inside a [`DriveLayer`] with every limit on (chassis
//! velocity, acceleration, deceleration and jerk on every axis, a timeout, joint
//! acceleration limits, a feed-forward slice), on the same inputs in the same run. The
//! swerve base's steering joints are continuous; the tricycle's have limits, so its layer
//! also evaluates `P` for the steering check.

use awr_core::{
    AxisLimits, ConstraintSystem, Controller, DriveConfig, DriveLayer, Family, StepInput,
};
use std::hint::black_box;

/// One drive-layer timing row.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DriveBench {
    /// Robot source.
    pub robot: &'static str,
    /// The family stepped.
    pub family: &'static str,
    /// The generated step through `Controller::step_into` (ns).
    pub bare_ns: f64,
    /// The same inside the drive layer with every limit on (ns).
    pub drive_ns: f64,
}

impl DriveBench {
    /// Drive / bare.
    #[must_use]
    pub fn ratio(&self) -> f64 {
        self.drive_ns / self.bare_ns
    }
}

/// A drive layer with every limit on for `sys` (`family`), planar.
///
/// # Panics
/// If the robot has more than 16 joints (the built-in ones have at most 8).
#[must_use]
pub fn full_layer(sys: &dyn ConstraintSystem, family: Family) -> DriveLayer<16> {
    let axis = AxisLimits {
        max_velocity: 1.0,
        max_acceleration: 2.0,
        max_deceleration: 3.0,
        max_jerk: 50.0,
    };
    let config = DriveConfig::new(family)
        .with_axis(0, axis)
        .with_axis(1, axis)
        .with_axis(2, axis)
        .with_timeout(0.1);
    let mut layer = DriveLayer::new(sys.dims(), config).expect("at most 16 joints");
    layer
        .set_joint_accelerations(&vec![100.0; sys.dims().joints])
        .expect("valid limits");
    layer
}

/// A timer: median ns per call of the closure (`crate::median_ns` with the run's batches).
type Timer<'a> = &'a dyn Fn(&mut dyn FnMut(usize)) -> f64;

/// Time one robot: `(bare, drive)` ns per step, the inputs `qs`, `twists` cycled.
fn time_pair<S: Controller + ConstraintSystem>(
    sys: &S,
    family: Family,
    qs: &[Vec<f64>],
    twists: &[[f64; 3]],
    time: Timer<'_>,
) -> (f64, f64) {
    let n = sys.dims().joints;
    let mut out = vec![0.0; n];
    let bare = time(&mut |i| {
        let input = StepInput::new(&qs[i % qs.len()][..n], &[], &twists[i % twists.len()]);
        let _ = black_box(sys.step_into(family, black_box(&input), &mut out));
    });
    let mut layer = full_layer(sys, family);
    let mut scratch = vec![0.0; layer.scratch_len(sys)];
    let ff = vec![0.01; n];
    let drive = time(&mut |i| {
        let t = i as f64 * 1e-3;
        let _ = layer.command(t, &twists[i % twists.len()]);
        let input = StepInput::new(&qs[i % qs.len()][..n], &[], &[]);
        let _ = black_box(layer.step(t, sys, sys, black_box(&input), &ff, &mut scratch, &mut out));
    });
    (bare, drive)
}

/// `n` steps of `sys`'s steered family, bare (`drive` false) or inside [`full_layer`], on
/// the inputs `qs`, `twists` cycled as [`run_drive`] times them; returns the sum of the
/// first joint rates (so nothing is optimised away). For instruction counts
/// (`examples/step_probe.rs` under callgrind).
pub fn probe<S: Controller + ConstraintSystem>(
    sys: &S,
    drive: bool,
    qs: &[Vec<f64>],
    twists: &[[f64; 3]],
    n: usize,
) -> f64 {
    let joints = sys.dims().joints;
    let mut out = vec![0.0; joints];
    let mut layer = full_layer(sys, Family::Steered);
    let mut scratch = vec![0.0; layer.scratch_len(sys)];
    let ff = vec![0.01; joints];
    let mut acc = 0.0;
    for i in 0..n {
        let q = &qs[i % qs.len()][..joints];
        let twist = &twists[i % twists.len()];
        if drive {
            let t = i as f64 * 1e-3;
            let _ = layer.command(t, twist);
            let input = StepInput::new(q, &[], &[]);
            let _ =
                black_box(layer.step(t, sys, sys, black_box(&input), &ff, &mut scratch, &mut out));
        } else {
            let input = StepInput::new(q, &[], twist);
            let _ = black_box(sys.step_into(Family::Steered, black_box(&input), &mut out));
        }
        acc += out[0];
    }
    acc
}

/// Time the swerve base's and the tricycle's steered steps, bare and in the drive layer.
pub fn run_drive(quick: bool) -> Vec<DriveBench> {
    let (batches, batch) = if quick {
        (9, std::time::Duration::from_millis(3))
    } else {
        (31, std::time::Duration::from_millis(10))
    };
    let time = |f: &mut dyn FnMut(usize)| crate::median_ns(batches, batch, f);
    let qs = crate::inputs(1024, 8, 0x5eed);
    let twists: Vec<[f64; 3]> = crate::inputs(1024, 3, 0x7a15)
        .iter()
        .map(|v| [0.2 * v[0], 0.2 * v[1], 0.3 * v[2]])
        .collect();
    let sw = awr_robots::swerve_urdf::Swerve::default();
    let (bare_ns, drive_ns) = time_pair(&sw, Family::Steered, &qs, &twists, &time);
    let mut rows = vec![DriveBench {
        robot: "robots/swerve.urdf",
        family: "steered",
        bare_ns,
        drive_ns,
    }];
    let tri = awr_robots::tricycle_urdf::Tricycle::default();
    let (bare_ns, drive_ns) = time_pair(&tri, Family::Steered, &qs, &twists, &time);
    rows.push(DriveBench {
        robot: "robots/tricycle.urdf",
        family: "steered",
        bare_ns,
        drive_ns,
    });
    rows
}

/// The drive-layer rows as a text table.
#[must_use]
pub fn drive_table(rows: &[DriveBench]) -> String {
    use std::fmt::Write as _;
    let mut s =
        String::from("drive layer (every limit on) family        bare        drive  drive/bare\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{:<28} {:<8} {:>9.1} ns {:>9.1} ns {:>9.2}×{}",
            r.robot,
            r.family,
            r.bare_ns,
            r.drive_ns,
            r.ratio(),
            if r.ratio() <= 1.3 {
                ""
            } else {
                "  (target ≤ 1.3×: MISSED)"
            }
        );
    }
    s
}
