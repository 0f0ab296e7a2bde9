//! Hand-written floors for the generated controller steps of the other families, timed side
//! by side (BENCHMARKS.md, "Controller steps"): the differential drive's inverse kinematics
//! (`φ̇ = (v ∓ ω b)/r` and the castor's two rates in closed form) and the 4-module swerve
//! as WPILib writes it (`SwerveDriveKinematics.toSwerveModuleStates`, then
//! `SwerveModuleState.optimize` and the cosine compensation), both ending in the same
//! rate-limit scaling. Tests hold them equal to the generated steps to 1e-12.

use awr_core::StepReport;
use awr_core::kernels::finish_step;

/// `robots/diffdrive.urdf`: wheel radius, half track, castor position, trail and radius.
pub mod diffdrive {
    /// Drive wheel radius (m).
    pub const R: f64 = 0.08;
    /// Half the track (m).
    pub const B: f64 = 0.2;
    /// Castor swivel axis behind the axle (m).
    pub const CX: f64 = 0.25;
    /// Castor trail (m).
    pub const TRAIL: f64 = 0.03;
    /// Castor wheel radius (m).
    pub const RC: f64 = 0.03;
    /// Rate limits (rad/s).
    pub const LIMITS: [f64; 4] = [20.0; 4];
}

/// Inverse kinematics of the differential drive with its castor, by hand: joints
/// `[left, right, castor swivel, castor wheel]`, twist `[vx, vy, ω]`.
#[inline]
#[must_use]
pub fn diffdrive_step(q: &[f64; 4], xd: &[f64; 3]) -> ([f64; 4], StepReport) {
    use diffdrive::*;
    let [vx, vy, w] = *xd;
    let (sb, cb) = libm::sincos(q[2]);
    let mut out = [
        (vx - B * w) / R,
        (vx + B * w) / R,
        -(sb * vx - cb * vy + (TRAIL + CX * cb) * w) / TRAIL,
        (cb * vx + sb * vy - CX * sb * w) / RC,
    ];
    // The drive wheels cannot move sideways: that is the slip this twist asks for.
    let report = StepReport {
        residual: libm::sqrt(2.0 * vy * vy),
        ..StepReport::default()
    };
    // The castor is passive: solved for (its rates are the motion the constraints make),
    // never commanded, as the generated step (`finish_step_actuated`).
    let report = awr_core::kernels::finish_step_actuated(
        &mut out,
        &LIMITS,
        &[true, true, false, false],
        report,
    );
    (out, report)
}

/// `robots/swerve.urdf`: module positions (fl, fr, bl, br), wheel radius, rate limits.
pub mod swerve {
    /// Module positions (m).
    pub const MODULES: [(f64, f64); 4] =
        [(0.25, 0.25), (0.25, -0.25), (-0.25, 0.25), (-0.25, -0.25)];
    /// Wheel radius (m).
    pub const R: f64 = 0.05;
    /// Rate limits (rad/s).
    pub const LIMITS: [f64; 8] = [20.0; 8];
}

/// WPILib's swerve kinematics, ported: joints `[steer, wheel]` per module, twist
/// `[vx, vy, ω]`, steering rate `k · Δ` towards the optimised module angle.
#[inline]
#[must_use]
pub fn swerve_step(q: &[f64; 8], xd: &[f64; 3], k: f64) -> ([f64; 8], StepReport) {
    use swerve::*;
    let [vx, vy, w] = *xd;
    let mut out = [0.0; 8];
    let mut res2 = 0.0;
    let half = core::f64::consts::FRAC_PI_2;
    for (i, &(x, y)) in MODULES.iter().enumerate() {
        // toSwerveModuleStates: the module's velocity, speed and angle.
        let (mx, my) = (vx - w * y, vy + w * x);
        let speed = libm::sqrt(mx * mx + my * my);
        if speed * speed <= awr_core::kernels::STEER_DEADBAND2 {
            continue;
        }
        let angle = libm::atan2(my, mx);
        // optimize: turn the shorter way, reversing the wheel past 90°.
        let mut delta = angle - q[2 * i];
        delta -= core::f64::consts::TAU
            * libm::floor((delta + core::f64::consts::PI) / core::f64::consts::TAU);
        let mut s = speed;
        if delta > half {
            delta -= core::f64::consts::PI;
            s = -s;
        } else if delta <= -half {
            delta += core::f64::consts::PI;
            s = -s;
        }
        let (sd, cd) = libm::sincos(delta);
        out[2 * i] = k * delta;
        // Cosine compensation: drive at the projection on the current wheel direction.
        out[2 * i + 1] = s * cd / R;
        res2 += (s * sd) * (s * sd);
    }
    let report = StepReport {
        residual: libm::sqrt(res2),
        ..StepReport::default()
    };
    let report = finish_step(&mut out, &LIMITS, report);
    (out, report)
}

/// One timed controller step (ns per call, medians; `awr-bench` prints them).
#[derive(Debug, Clone, serde::Serialize)]
pub struct StepBench {
    /// Robot source.
    pub robot: &'static str,
    /// Family name.
    pub family: &'static str,
    /// Generated step (`inverse_step` / `steered_step`).
    pub generated_ns: f64,
    /// The hand-written floor above.
    pub floor_ns: f64,
    /// The generic controller (`GenericController`, dynamic matrices, interpreted model).
    pub generic_ns: f64,
}

impl StepBench {
    /// Generated / floor.
    #[must_use]
    pub fn ratio(&self) -> f64 {
        self.generated_ns / self.floor_ns
    }
}

/// Time the differential drive's and the swerve's steps: generated, floor, generic.
pub fn run_steps(quick: bool, robot: &dyn Fn(&str) -> Option<awr_model::Robot>) -> Vec<StepBench> {
    use awr_core::{Controller, Family, StepInput};
    use std::hint::black_box;
    let (batches, batch) = if quick {
        (9, std::time::Duration::from_millis(3))
    } else {
        (31, std::time::Duration::from_millis(10))
    };
    let time = |f: &mut dyn FnMut(usize)| crate::median_ns(batches, batch, f);
    let xs = crate::inputs(1024, 8, 0x5eed);
    let twists: Vec<[f64; 3]> = crate::inputs(1024, 3, 0x7a15)
        .iter()
        .map(|v| [0.2 * v[0], 0.2 * v[1], 0.3 * v[2]])
        .collect();
    let mut out = Vec::new();
    let k = StepInput::K_STEER;
    // Differential drive.
    let dd = awr_robots::diffdrive_urdf::Diffdrive::default();
    let generated_ns = time(&mut |i| {
        let q: &[f64; 4] = xs[i % 1024][..4].try_into().expect("4 joints");
        black_box(dd.inverse_step(black_box(q), black_box(&twists[i % 1024])));
    });
    let floor_ns = time(&mut |i| {
        let q: &[f64; 4] = xs[i % 1024][..4].try_into().expect("4 joints");
        black_box(diffdrive_step(black_box(q), black_box(&twists[i % 1024])));
    });
    let generic_ns = robot("robots/diffdrive.urdf").map_or(f64::NAN, |r| {
        let num = awr_kin::NumericModel::new(&r);
        let c = awr_control::GenericController::new(&num);
        let mut o = vec![0.0; 4];
        time(&mut |i| {
            let input = StepInput::new(&xs[i % 1024][..4], &[], &twists[i % 1024]);
            let _ = black_box(c.step_into(Family::Inverse, &input, &mut o));
        })
    });
    out.push(StepBench {
        robot: "robots/diffdrive.urdf",
        family: "inverse",
        generated_ns,
        floor_ns,
        generic_ns,
    });
    // Swerve.
    let sw = awr_robots::swerve_urdf::Swerve::default();
    let generated_ns = time(&mut |i| {
        let q: &[f64; 8] = xs[i % 1024][..8].try_into().expect("8 joints");
        black_box(sw.steered_step(black_box(q), black_box(&twists[i % 1024]), k));
    });
    let floor_ns = time(&mut |i| {
        let q: &[f64; 8] = xs[i % 1024][..8].try_into().expect("8 joints");
        black_box(swerve_step(black_box(q), black_box(&twists[i % 1024]), k));
    });
    let generic_ns = robot("robots/swerve.urdf").map_or(f64::NAN, |r| {
        let num = awr_kin::NumericModel::new(&r);
        let c = awr_control::GenericController::new(&num);
        let mut o = vec![0.0; 8];
        time(&mut |i| {
            let input = StepInput::new(&xs[i % 1024][..8], &[], &twists[i % 1024]);
            let _ = black_box(c.step_into(Family::Steered, &input, &mut o));
        })
    });
    out.push(StepBench {
        robot: "robots/swerve.urdf",
        family: "steered",
        generated_ns,
        floor_ns,
        generic_ns,
    });
    out
}

/// The steps as a text table.
#[must_use]
pub fn steps_table(rows: &[StepBench]) -> String {
    use std::fmt::Write as _;
    let mut s = String::from(
        "controller steps          family     generated        floor  gen/floor      generic\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:<25} {:<8} {:>9.1} ns {:>9.1} ns {:>9.2}× {:>9.0} ns{}",
            r.robot,
            r.family,
            r.generated_ns,
            r.floor_ns,
            r.ratio(),
            r.generic_ns,
            if r.ratio() <= 1.2 {
                ""
            } else {
                "  (target ≤ 1.2×: MISSED)"
            }
        );
    }
    s
}
