//! The damped solve of awr-core's kernels for dynamic matrices (the interpreted path): the
//! closed forms for k ≤ 3 (awr-core's), Cholesky above with the same damping schedule —
//! nalgebra's factorisation here, awr-core's own (`kernels::cholesky`) in the generated
//! steps: two implementations that agree to rounding (tested below).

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

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector, SMatrix, SVector};

    /// awr-core's static solve (its own Cholesky for k > 3) against this one (nalgebra's):
    /// regular, nearly singular (damped), singular and indefinite systems of sizes 4 to 6.
    fn agree<const K: usize>(seed: f64) -> usize {
        let mut damped = 0;
        for case in 0..4 {
            let m = SMatrix::<f64, K, K>::from_fn(|i, j| {
                let v =
                    ((i * 3 + j * 5) as f64 * 0.7 + seed).sin() + if i == j { 1.2 } else { 0.0 };
                match (case, i) {
                    (1, 0) => 1e-5 * v,
                    (2, 0) => 0.0,
                    _ => v,
                }
            });
            let mut a = m * m.transpose();
            if case == 3 {
                a -= SMatrix::<f64, K, K>::identity() * 100.0;
            }
            let r = SVector::<f64, K>::from_fn(|i, _| 0.5 - 0.2 * i as f64);
            let (y, d) = awr_core::kernels::solve_damped(&a, &r);
            let (yd, dd) = super::solve_damped_dyn(
                &DMatrix::from_column_slice(K, K, a.as_slice()),
                &DVector::from_column_slice(r.as_slice()),
            );
            assert_eq!(d, dd, "K {K} case {case}");
            for i in 0..K {
                assert!(
                    (y[i] - yd[i]).abs() <= 1e-9 * yd.amax().max(1.0),
                    "K {K} case {case}: {y} vs {yd}"
                );
            }
            damped += usize::from(d);
        }
        damped
    }

    #[test]
    fn static_and_dynamic_cholesky_solves_agree() {
        let mut damped = 0;
        for seed in [0.3, 1.1] {
            damped += agree::<4>(seed) + agree::<5>(seed) + agree::<6>(seed);
        }
        // At least the nearly singular, singular and indefinite cases damp (3 × 6 systems;
        // one of the random "regular" ones is ill-conditioned enough to damp too).
        assert!(damped >= 18, "{damped}");
    }
}
