//! The controllers' numerical kernels, shared by generated steps (static sizes) and the
//! generic controllers of awr-control (which add dynamic-size wrappers):
//!
//! - damped least squares for the small symmetric positive (semi-)definite systems
//!   `(A + λ²I) y = r` ([`damping`], [`solve_small`], [`solve_damped`]);
//! - the per-group algorithms of Scheme I and II over static blocks
//!   ([`scheme1_group`], [`scheme1_group_diagonal`], [`scheme2_group`]);
//! - inverse kinematics and steering over static blocks ([`least_squares_group`],
//!   [`steering_error`]);
//! - the end of every step ([`finish_step`]: non-finite rates → zeros, then uniform scaling
//!   to the rate limits).
//!
//! Damping schedule (docs/control.md): with `m = tr(A)/k` and the normalised determinant
//! `μ = det(A)/mᵏ ∈ [0, 1]` (1 for a perfectly conditioned `A`, 0 when singular), `λ² = 0`
//! for `μ ≥ μ₀`, else `λ² = λ²_max (1 − μ/μ₀)² m`. Scale-free: `λ²` is relative to the size
//! of `A`. `μ₀ = 10⁻³`, `λ²_max = 10⁻²`.

use crate::StepReport;
use nalgebra::{SMatrix, SVector};

/// Below this normalised determinant the damping starts.
pub const MU0: f64 = 1e-3;
/// Largest damping, relative to `tr(A)/k`.
pub const LAMBDA_MAX2: f64 = 1e-2;

/// `λ²` for a `k×k` SPD matrix with the given determinant and trace.
#[must_use]
#[inline]
pub fn damping(det: f64, trace: f64, k: usize) -> f64 {
    let m = trace / k as f64;
    if m.is_nan() || m <= 0.0 || !m.is_finite() {
        return 0.0;
    }
    // mᵏ by multiplication (k is a block size, a handful): as exact as `powi` and far
    // cheaper than a general `pow`.
    let mk = (0..k).fold(1.0, |acc, _| acc * m);
    let mu = (det / mk).clamp(0.0, 1.0);
    if mu >= MU0 {
        0.0
    } else {
        let d = 1.0 - mu / MU0;
        LAMBDA_MAX2 * d * d * m
    }
}

/// The damped solve in closed form for `k ≤ 3` on column-major slices (`a` is `k×k`, `r` and
/// `y` have `k` entries); `None` for larger `k`. Returns whether damping was applied.
#[inline]
pub fn solve_small(k: usize, a: &[f64], r: &[f64], y: &mut [f64]) -> Option<bool> {
    if a.len() < k * k || r.len() < k || y.len() < k {
        return None;
    }
    let at = |i: usize, j: usize| a[j * k + i];
    match k {
        0 => Some(false),
        1 => {
            let d = at(0, 0);
            let l = damping(d, d, 1);
            let s = d + l;
            y[0] = if s > 0.0 { r[0] / s } else { 0.0 };
            Some(l > 0.0)
        }
        2 => {
            let (a00, a01, a10, a11) = (at(0, 0), at(0, 1), at(1, 0), at(1, 1));
            let l = damping(a00 * a11 - a01 * a10, a00 + a11, 2);
            let (b00, b11) = (a00 + l, a11 + l);
            let det = b00 * b11 - a01 * a10;
            if det > 0.0 {
                y[0] = (b11 * r[0] - a01 * r[1]) / det;
                y[1] = (b00 * r[1] - a10 * r[0]) / det;
            } else {
                y[0] = 0.0;
                y[1] = 0.0;
            }
            Some(l > 0.0)
        }
        3 => {
            let det3 = |b: &dyn Fn(usize, usize) -> f64| {
                b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
                    - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
                    + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0))
            };
            let l = damping(det3(&at), at(0, 0) + at(1, 1) + at(2, 2), 3);
            let b = |i: usize, j: usize| if i == j { at(i, j) + l } else { at(i, j) };
            let det = det3(&b);
            if det > 0.0 {
                // Cramer's rule with the adjugate.
                let c = |i: usize, j: usize| {
                    let (r0, r1) = ([1, 0, 0][i], [2, 2, 1][i]);
                    let (c0, c1) = ([1, 0, 0][j], [2, 2, 1][j]);
                    let minor = b(r0, c0) * b(r1, c1) - b(r0, c1) * b(r1, c0);
                    if (i + j).is_multiple_of(2) {
                        minor
                    } else {
                        -minor
                    }
                };
                for (i, yi) in y.iter_mut().enumerate().take(3) {
                    *yi = (0..3).map(|j| c(j, i) * r[j]).sum::<f64>() / det;
                }
            } else {
                y.iter_mut().take(3).for_each(|v| *v = 0.0);
            }
            Some(l > 0.0)
        }
        _ => None,
    }
}

/// Damped solve for a static `K×K` SPD matrix; no allocation. Returns `(y, damped)`.
#[must_use]
pub fn solve_damped<const K: usize>(
    a: &SMatrix<f64, K, K>,
    r: &SVector<f64, K>,
) -> (SVector<f64, K>, bool) {
    let mut y = SVector::<f64, K>::zeros();
    if let Some(d) = solve_small(K, a.as_slice(), r.as_slice(), y.as_mut_slice()) {
        return (y, d);
    }
    // det of an SPD matrix from its Cholesky factor (0 when it is not positive definite).
    let det = a.cholesky().map_or(0.0, |c| {
        let p = c.l_dirty().diagonal().product();
        p * p
    });
    let l = damping(det, a.trace(), K);
    let b = a + SMatrix::<f64, K, K>::identity() * l;
    match b.cholesky() {
        Some(c) => (c.solve(r), l > 0.0),
        None => (SVector::zeros(), true),
    }
}

/// Scale all rates by one factor so none exceeds its limit (the direction of motion is
/// kept). Returns `(scaled, factor)`.
#[inline]
pub fn scale_to_limits(rates: &mut [f64], limits: &[f64]) -> (bool, f64) {
    let mut f: f64 = 1.0;
    for (r, l) in rates.iter().zip(limits) {
        if r.abs() > *l {
            f = f.min(l / r.abs());
        }
    }
    if f < 1.0 {
        rates.iter_mut().for_each(|r| *r *= f);
        (true, f)
    } else {
        (false, 1.0)
    }
}

/// The end of every control step: non-finite rates become zeros (`degraded`), then all
/// rates are scaled by one factor to respect the limits.
#[inline]
pub fn finish_step(rates: &mut [f64], limits: &[f64], mut report: StepReport) -> StepReport {
    if !rates.iter().all(|x| x.is_finite()) {
        rates.iter_mut().for_each(|x| *x = 0.0);
        report.degraded = true;
        return report;
    }
    let (scaled, f) = scale_to_limits(rates, limits);
    report.scaled = scaled;
    report.scale = f;
    report
}

/// Scheme II in one group (Eq. 23 rearranged): with `P_g` (R×B), `Q_g` (R×C), the desired
/// twist and `Z_g`, the correction `Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ (P_g Ẋ − Q_g Z_g)` to add to
/// `Z_g`, and whether damping was active.
#[must_use]
pub fn scheme2_group<const R: usize, const C: usize, const B: usize>(
    pg: &SMatrix<f64, R, B>,
    qg: &SMatrix<f64, R, C>,
    xd: &SVector<f64, B>,
    zg: &SVector<f64, C>,
) -> (SVector<f64, C>, bool) {
    let (y, damped) = solve_damped(&(qg * qg.transpose()), &(pg * xd - qg * zg));
    (qg.transpose() * y, damped)
}

/// Scheme I in one group (Eq. 17–21): the solved joints' rates from
/// `Q_C q̇_C = P_g Ẋ − Q_H η̇` (`Q_C` R×R square, `Q_H` the group's posture columns), by the
/// damped normal equations; and whether damping was active.
#[must_use]
pub fn scheme1_group<const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<f64, R, B>,
    qc: &SMatrix<f64, R, R>,
    qh: &SMatrix<f64, R, H>,
    xd: &SVector<f64, B>,
    eh: &SVector<f64, H>,
) -> (SVector<f64, R>, bool) {
    let rhs = pg * xd - qh * eh;
    let (y, damped) = solve_damped(&(qc * qc.transpose()), &rhs);
    (qc.transpose() * y, damped)
}

/// Scheme I in one group whose `Q_C` is a permuted diagonal (the ROAMeR's `diag(−r, −l2)`):
/// `d` holds the diagonal entry of each row, solved row by row with the damping of
/// `diag(d²)`; and whether damping was active.
#[must_use]
pub fn scheme1_group_diagonal<const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<f64, R, B>,
    d: &SVector<f64, R>,
    qh: &SMatrix<f64, R, H>,
    xd: &SVector<f64, B>,
    eh: &SVector<f64, H>,
) -> (SVector<f64, R>, bool) {
    let rhs = pg * xd - qh * eh;
    let a = d.component_mul(d);
    let lambda = damping(a.product(), a.sum(), R);
    let x = SVector::<f64, R>::from_fn(|i, _| d[i] * rhs[i] / (a[i] + lambda));
    (x, lambda > 0.0)
}

/// Scheme I in one group whose `Q_C` is a permuted diagonal of known constants: `inv` holds
/// the reciprocal of each row's entry, so each rate is one multiplication.
#[must_use]
pub fn scheme1_group_constant<const R: usize, const H: usize, const B: usize>(
    pg: &SMatrix<f64, R, B>,
    inv: &[f64; R],
    qh: &SMatrix<f64, R, H>,
    xd: &SVector<f64, B>,
    eh: &SVector<f64, H>,
) -> SVector<f64, R> {
    let rhs = pg * xd - qh * eh;
    SVector::<f64, R>::from_fn(|i, _| rhs[i] * inv[i])
}

/// Least squares in one group: the rates `x` with `Q_g x` closest to `t` (`t = P_g Ẋ`, less
/// what other joints already do), of least norm among those — by the damped normal
/// equations `(Q_gᵀQ_g + λ²I) x = Q_gᵀ t` when the group has at most as many joints as rows
/// (a fixed wheel, a skid-steer's, a castor), else `x = Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ t`. Returns
/// `(x, damped)`; the residual `t − Q_g x` is the slip the constraints cannot avoid.
#[must_use]
pub fn least_squares_group<const R: usize, const C: usize>(
    qg: &SMatrix<f64, R, C>,
    t: &SVector<f64, R>,
) -> (SVector<f64, C>, bool) {
    if C <= R {
        solve_damped(&(qg.transpose() * qg), &(qg.transpose() * t))
    } else {
        let (y, damped) = solve_damped(&(qg * qg.transpose()), t);
        (qg.transpose() * y, damped)
    }
}

/// Below this squared speed (of the unit of `Ẋ`, so 10⁻⁹ m/s) a wheel is asked not to move
/// and its steering holds.
pub const STEER_DEADBAND2: f64 = 1e-18;

/// A steered wheel's angle error: `t_x`, `t_y` are the velocity its contact point must have,
/// along its rolling and lateral directions (the rows `P Ẋ`, summed over the wheels of one
/// module); the error is `atan2(t_y, t_x)` folded into `(−π/2, π/2]` — the shorter way,
/// driving the wheel backwards rather than steering it more than 90° (the WPILib module
/// optimisation). Zero when the wheel is asked not to move.
#[must_use]
#[inline]
pub fn steering_error(tx: f64, ty: f64) -> f64 {
    if tx * tx + ty * ty <= STEER_DEADBAND2 {
        return 0.0;
    }
    let d = libm::atan2(ty, tx);
    let half = core::f64::consts::FRAC_PI_2;
    if d > half {
        d - core::f64::consts::PI
    } else if d <= -half {
        d + core::f64::consts::PI
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_equal_cholesky() {
        // A well-conditioned SPD 3×3 and 2×2: the closed forms equal nalgebra's solve.
        let a3 = SMatrix::<f64, 3, 3>::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0);
        let r3 = SVector::<f64, 3>::new(1.0, -2.0, 0.5);
        let (y, damped) = solve_damped(&a3, &r3);
        let want = a3.cholesky().unwrap().solve(&r3);
        assert!(!damped);
        assert!((y - want).norm() < 1e-14, "{y} vs {want}");
        // 4×4 goes through Cholesky with the same damping schedule.
        let a4 = SMatrix::<f64, 4, 4>::identity() * 2.0;
        let (y4, _) = solve_damped(&a4, &SVector::<f64, 4>::repeat(1.0));
        assert!((y4 - SVector::<f64, 4>::repeat(0.5)).norm() < 1e-15);
    }

    #[test]
    fn singular_systems_are_damped_not_nan() {
        let a = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
        let (y, damped) = solve_damped(&a, &SVector::<f64, 2>::new(1.0, 1.0));
        assert!(damped);
        assert!(y.iter().all(|v| v.is_finite()));
        assert_eq!(damping(1.0, 2.0, 2), 0.0);
        assert!(damping(0.0, 2.0, 2) > 0.0);
    }

    #[test]
    fn finish_step_scales_and_degrades() {
        let mut r = [2.0, -1.0];
        let rep = finish_step(&mut r, &[1.0, 10.0], StepReport::default());
        assert!(rep.scaled && (rep.scale - 0.5).abs() < 1e-15);
        assert_eq!(r, [1.0, -0.5]);
        let mut r = [f64::NAN, 1.0];
        assert!(finish_step(&mut r, &[1.0; 2], StepReport::default()).degraded);
        assert_eq!(r, [0.0, 0.0]);
    }

    #[test]
    fn least_squares_is_exact_when_feasible_and_minimal_otherwise() {
        // A diff-drive wheel: Q = [−r; 0], rows (x, y). Feasible t: exact; infeasible
        // (lateral) part left as residual.
        let q = SMatrix::<f64, 2, 1>::new(-0.1, 0.0);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 2>::new(0.5, 0.0));
        assert!((x[0] + 5.0).abs() < 1e-12);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 2>::new(0.5, 0.3));
        assert!((x[0] + 5.0).abs() < 1e-12);
        // Wide: minimum norm (Scheme II with Z = 0).
        let q = SMatrix::<f64, 1, 2>::new(1.0, 1.0);
        let (x, _) = least_squares_group(&q, &SVector::<f64, 1>::new(2.0));
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn steering_takes_the_shorter_way() {
        let pi = core::f64::consts::PI;
        assert!((steering_error(1.0, 1.0) - pi / 4.0).abs() < 1e-15);
        // Asked to go backwards-left: turn −45° and drive backwards, not +135°.
        assert!((steering_error(-1.0, 1.0) + pi / 4.0).abs() < 1e-15);
        assert!((steering_error(-1.0, 0.0)).abs() < 1e-15);
        assert_eq!(steering_error(0.0, 0.0), 0.0);
        assert!((steering_error(0.0, 1.0) - pi / 2.0).abs() < 1e-15);
    }

    #[test]
    fn diagonal_scheme1_equals_dense() {
        let pg = SMatrix::<f64, 2, 3>::new(1.0, 0.2, 0.3, -0.4, 1.0, 0.1);
        let qh = SMatrix::<f64, 2, 1>::new(0.3, -0.2);
        let (xd, eh) = (
            SVector::<f64, 3>::new(0.1, 0.2, 0.3),
            SVector::<f64, 1>::new(0.5),
        );
        let d = SVector::<f64, 2>::new(-0.05, -0.3);
        let qc = SMatrix::<f64, 2, 2>::from_diagonal(&d);
        let (a, _) = scheme1_group_diagonal(&pg, &d, &qh, &xd, &eh);
        let (b, _) = scheme1_group(&pg, &qc, &qh, &xd, &eh);
        let c = scheme1_group_constant(&pg, &[1.0 / d[0], 1.0 / d[1]], &qh, &xd, &eh);
        assert!((a - b).norm() < 1e-12 && (a - c).norm() < 1e-12);
    }
}
