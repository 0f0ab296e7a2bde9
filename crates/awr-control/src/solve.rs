//! Damped least squares for the small symmetric positive (semi-)definite systems of the
//! controllers: `(A + λ²I) y = r`.
//!
//! Damping schedule (documented in docs/control.md): with `m = tr(A)/k` and the normalised
//! determinant `μ = det(A)/mᵏ ∈ [0, 1]` (1 for a perfectly conditioned `A`, 0 when singular),
//! `λ² = 0` for `μ ≥ μ₀`, else `λ² = λ²_max (1 − μ/μ₀)² m`. Scale-free: `λ²` is relative to
//! the size of `A`. `μ₀ = 10⁻³`, `λ²_max = 10⁻²`.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// Below this normalised determinant the damping starts.
pub const MU0: f64 = 1e-3;
/// Largest damping, relative to `tr(A)/k`.
pub const LAMBDA_MAX2: f64 = 1e-2;

/// `λ²` for a `k×k` SPD matrix with the given determinant and trace.
pub fn damping(det: f64, trace: f64, k: usize) -> f64 {
    let m = trace / k as f64;
    if m.is_nan() || m <= 0.0 || !m.is_finite() {
        return 0.0;
    }
    let mu = (det / m.powi(k as i32)).clamp(0.0, 1.0);
    if mu >= MU0 {
        0.0
    } else {
        LAMBDA_MAX2 * (1.0 - mu / MU0).powi(2) * m
    }
}

/// Closed forms for k ≤ 3 on column-major slices; `None` for larger k. Returns whether
/// damping was applied.
fn small(k: usize, a: &[f64], r: &[f64], y: &mut [f64]) -> Option<bool> {
    let at = |i: usize, j: usize| a[j * k + i];
    match k {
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
            let m = |i, j| at(i, j);
            let det3 = |b: &dyn Fn(usize, usize) -> f64| {
                b(0, 0) * (b(1, 1) * b(2, 2) - b(1, 2) * b(2, 1))
                    - b(0, 1) * (b(1, 0) * b(2, 2) - b(1, 2) * b(2, 0))
                    + b(0, 2) * (b(1, 0) * b(2, 1) - b(1, 1) * b(2, 0))
            };
            let l = damping(det3(&m), m(0, 0) + m(1, 1) + m(2, 2), 3);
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
pub fn solve_damped<const K: usize>(
    a: &SMatrix<f64, K, K>,
    r: &SVector<f64, K>,
) -> (SVector<f64, K>, bool) {
    let mut y = SVector::<f64, K>::zeros();
    if let Some(d) = small(K, a.as_slice(), r.as_slice(), y.as_mut_slice()) {
        return (y, d);
    }
    // det of an SPD matrix from its Cholesky factor (0 when it is not positive definite).
    let det = a
        .cholesky()
        .map_or(0.0, |c| c.l_dirty().diagonal().product().powi(2));
    let l = damping(det, a.trace(), K);
    let b = a + SMatrix::<f64, K, K>::identity() * l;
    match b.cholesky() {
        Some(c) => (c.solve(r), l > 0.0),
        None => (SVector::zeros(), true),
    }
}

/// The same solve for dynamic matrices (the interpreted path).
pub fn solve_damped_dyn(a: &DMatrix<f64>, r: &DVector<f64>) -> (DVector<f64>, bool) {
    let k = a.nrows();
    let mut y = DVector::zeros(k);
    if let Some(d) = small(k, a.as_slice(), r.as_slice(), y.as_mut_slice()) {
        return (y, d);
    }
    let det = a
        .clone()
        .cholesky()
        .map_or(0.0, |c| c.l_dirty().diagonal().product().powi(2));
    let l = damping(det, a.trace(), k);
    let b = a + DMatrix::<f64>::identity(k, k) * l;
    match b.cholesky() {
        Some(c) => (c.solve(r), l > 0.0),
        None => (DVector::zeros(k), true),
    }
}

/// Scale all rates by one factor so none exceeds its limit (the direction of motion is
/// kept). Returns `(scaled, factor)`.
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
