//! The damped solve of awr-core's kernels for dynamic matrices (the interpreted path): the
//! closed forms for k ≤ 3, Cholesky above, with the same damping schedule.

use awr_core::kernels::{damping, solve_small};
use nalgebra::{DMatrix, DVector};

/// `(A + λ²I) y = r` for a dynamic SPD `A`; returns `(y, damped)`.
pub fn solve_damped_dyn(a: &DMatrix<f64>, r: &DVector<f64>) -> (DVector<f64>, bool) {
    let k = a.nrows();
    let mut y = DVector::zeros(k);
    if let Some(d) = solve_small(k, a.as_slice(), r.as_slice(), y.as_mut_slice()) {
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
