//! Hand-written floor implementations for the ROAMeR: the paper's closed form (docs/conventions.md) with
//! six `sincos` (hips and casters; the mounting angles are constants) and angle addition,
//! and the two control steps with closed-form per-leg solves. What a careful human writes.

use awr_core::StepReport;
use nalgebra::{SMatrix, SVector};

/// Table 2 dimensions.
pub const L0: f64 = 0.2;
/// Leg length.
pub const L1: f64 = 0.3;
/// Caster trail.
pub const L2: f64 = 0.05;
/// Wheel radius.
pub const R: f64 = 0.05;
/// Rate limits of `robots/roamer.yaml` (hip, steer, wheel per leg).
pub const LIMITS: [f64; 9] = [3.0, 30.0, 60.0, 3.0, 30.0, 60.0, 3.0, 30.0, 60.0];

/// `(sin, cos)` of the mounting angles 0, 2π/3, 4π/3.
const MOUNT: [(f64, f64); 3] = [
    (0.0, 1.0),
    (0.866_025_403_784_438_6, -0.5),
    (-0.866_025_403_784_438_6, -0.5),
];

/// `P` (6×3) and `Q` (6×9) of the ROAMeR at `q` (hip, steer, wheel per leg).
#[inline]
pub fn pq(q: &[f64; 9]) -> (SMatrix<f64, 6, 3>, SMatrix<f64, 6, 9>) {
    let mut p = SMatrix::<f64, 6, 3>::zeros();
    let mut qm = SMatrix::<f64, 6, 9>::zeros();
    for (i, &(s0, c0)) in MOUNT.iter().enumerate() {
        let (s1, c1) = libm::sincos(q[3 * i]);
        let (s2, c2) = libm::sincos(q[3 * i + 1]);
        let (s12, c12) = (s1 * c2 + c1 * s2, c1 * c2 - s1 * s2);
        let (s012, c012) = (s0 * c12 + c0 * s12, c0 * c12 - s0 * s12);
        let (r0, r1) = (2 * i, 2 * i + 1);
        p[(r0, 0)] = c012;
        p[(r0, 1)] = s012;
        p[(r0, 2)] = L0 * s12 + L1 * s2;
        p[(r1, 0)] = -s012;
        p[(r1, 1)] = c012;
        p[(r1, 2)] = L0 * c12 + L1 * c2 + L2;
        qm[(r0, 3 * i)] = -L1 * s2;
        qm[(r0, 3 * i + 2)] = -R;
        qm[(r1, 3 * i)] = -L1 * c2 - L2;
        qm[(r1, 3 * i + 1)] = -L2;
    }
    (p, qm)
}

/// Scheme II, `q̇ = Q#(P ẋ − Q z) + z` leg by leg with the 2×2 `QᵢQᵢᵀ` inverted in closed
/// form (with awr's damping schedule, so the result is the generated step's), then scaled
/// to the rate limits.
#[inline]
pub fn scheme2(q: &[f64; 9], xdot: &[f64; 3], z: &[f64; 9]) -> ([f64; 9], StepReport) {
    let (p, qm) = pq(q);
    let xd = SVector::<f64, 3>::from_column_slice(xdot);
    let px = p * xd;
    let mut out = *z;
    let mut report = StepReport::default();
    for i in 0..3 {
        let (r0, r1) = (2 * i, 2 * i + 1);
        let (a, b, c) = (qm[(r0, 3 * i)], qm[(r1, 3 * i)], qm[(r1, 3 * i + 1)]);
        // Qᵢ = [[a, 0, -R], [b, c, 0]]
        let (zh, zs, zw) = (z[3 * i], z[3 * i + 1], z[3 * i + 2]);
        let e0 = px[r0] - (a * zh - R * zw);
        let e1 = px[r1] - (b * zh + c * zs);
        let (g00, g01, g11) = (a * a + R * R, a * b, b * b + c * c);
        let l = awr_core::kernels::damping(g00 * g11 - g01 * g01, g00 + g11, 2);
        let (h00, h11) = (g00 + l, g11 + l);
        let det = h00 * h11 - g01 * g01;
        let (y0, y1) = ((h11 * e0 - g01 * e1) / det, (h00 * e1 - g01 * e0) / det);
        report.damped |= l > 0.0;
        out[3 * i] += a * y0 + b * y1;
        out[3 * i + 1] += c * y1;
        out[3 * i + 2] += -R * y0;
    }
    let report = awr_core::kernels::finish_step(&mut out, &LIMITS, report);
    (out, report)
}

/// Scheme I: hips at `eta_dot`, casters and wheels from `Q_C = [[0, −r], [−l2, 0]]` per leg by
/// division, then scaled to the rate limits.
#[inline]
pub fn scheme1(q: &[f64; 9], xdot: &[f64; 3], eta_dot: &[f64; 3]) -> ([f64; 9], StepReport) {
    let (p, qm) = pq(q);
    let xd = SVector::<f64, 3>::from_column_slice(xdot);
    let px = p * xd;
    let mut out = [0.0; 9];
    for i in 0..3 {
        let (r0, r1) = (2 * i, 2 * i + 1);
        let h = eta_dot[i];
        out[3 * i] = h;
        out[3 * i + 2] = (px[r0] - qm[(r0, 3 * i)] * h) / -R;
        out[3 * i + 1] = (px[r1] - qm[(r1, 3 * i)] * h) / -L2;
    }
    let report = awr_core::kernels::finish_step(&mut out, &LIMITS, StepReport::default());
    (out, report)
}
