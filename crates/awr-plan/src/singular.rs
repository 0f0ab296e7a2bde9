//! Distance from the singular configurations `awr analyze` finds, as an index to raise,
//! with its analytic gradient.
//!
//! Scheme II solves every group `g` of coupled wheels through `A_g = Q_g Q_gᵀ` (`k × k`,
//! `k` the group's rows); `awr analyze` reports the configurations where `det A_g = 0`.
//! The index is the least over the groups of the normalised determinant
//!
//! ```text
//! μ_g = det A_g / (tr A_g / k)^k  ∈ [0, 1],
//! ```
//!
//! the quantity the controllers' damping reads (docs/control.md, "Near singularities"):
//! 0 exactly at those configurations, 1 when the group's rows of `Q` are orthogonal and of
//! equal length, independent of the robot's scale and units. Its gradient over the joints
//! comes from the same derivation: `∂Q/∂q_j` is [`ConstraintSystem::eval_dot_into`] with
//! the joint rates `e_j` (symbolic for generated models, dual numbers for the interpreted
//! one), and by Jacobi's formula
//!
//! ```text
//! ∂μ/∂q_j = (k / tr A)^k · (tr(adj A · ∂A) − det A · k · tr ∂A / tr A),
//! ∂A = D Qᵀ + Q Dᵀ,  D = ∂Q_g/∂q_j,
//! ```
//!
//! with the adjugate rather than the inverse, so the gradient exists at the singular
//! configurations themselves. Where two groups tie for the least, the gradient is the first's.

use awr_core::ConstraintSystem;

use crate::index::Indexed;

/// Determinant of the `k × k` row-major matrix `a` (Gaussian elimination, partial pivoting).
fn det(k: usize, a: &[f64]) -> f64 {
    let mut m = a.to_vec();
    let mut d = 1.0;
    for c in 0..k {
        let p = (c..k)
            .max_by(|&x, &y| m[x * k + c].abs().total_cmp(&m[y * k + c].abs()))
            .unwrap_or(c);
        if m[p * k + c] == 0.0 {
            return 0.0;
        }
        if p != c {
            for j in 0..k {
                m.swap(p * k + j, c * k + j);
            }
            d = -d;
        }
        d *= m[c * k + c];
        for r in c + 1..k {
            let f = m[r * k + c] / m[c * k + c];
            for j in c..k {
                m[r * k + j] -= f * m[c * k + j];
            }
        }
    }
    d
}

/// Adjugate of the `k × k` row-major matrix `a` (transposed cofactors), row-major.
fn adjugate(k: usize, a: &[f64]) -> Vec<f64> {
    if k == 1 {
        return vec![1.0];
    }
    let mut adj = vec![0.0; k * k];
    let mut minor = Vec::with_capacity((k - 1) * (k - 1));
    for i in 0..k {
        for j in 0..k {
            minor.clear();
            for r in (0..k).filter(|&r| r != i) {
                for c in (0..k).filter(|&c| c != j) {
                    minor.push(a[r * k + c]);
                }
            }
            let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
            adj[j * k + i] = sign * det(k - 1, &minor);
        }
    }
    adj
}

/// One group's `Q_g` (row-major, its rows × all joints) out of the column-major `qm`.
fn group_rows(qm: &[f64], rows_total: usize, n: usize, rows: &[usize]) -> Vec<f64> {
    let mut out = Vec::with_capacity(rows.len() * n);
    for &r in rows {
        for c in 0..n {
            out.push(qm[c * rows_total + r]);
        }
    }
    out
}

/// `A = M Nᵀ` for row-major `M`, `N` of `k` rows and `n` columns.
fn times_transpose(k: usize, n: usize, m: &[f64], nn: &[f64]) -> Vec<f64> {
    let mut a = vec![0.0; k * k];
    for i in 0..k {
        for j in 0..k {
            a[i * k + j] = (0..n).map(|c| m[i * n + c] * nn[j * n + c]).sum();
        }
    }
    a
}

/// `μ_g` of every group at joint values `q` (assembled order); planar ground (`γ = 0`).
///
/// # Errors
///
/// The model's [`awr_core::DimError`] when `q` has the wrong length.
pub fn group_measures(
    sys: &dyn ConstraintSystem,
    q: &[f64],
) -> Result<Vec<f64>, awr_core::DimError> {
    Ok(evaluate(sys, q, false)?.0)
}

/// The index (least `μ_g`, see the module) and its gradient over every joint (assembled
/// order) at `q`.
///
/// # Errors
///
/// The model's [`awr_core::DimError`] when `q` has the wrong length.
pub fn singularity(sys: &dyn ConstraintSystem, q: &[f64]) -> Result<Indexed, awr_core::DimError> {
    let (mu, gradient) = evaluate(sys, q, true)?;
    let value = mu.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(Indexed {
        value: if value.is_finite() { value } else { 0.0 },
        gradient,
    })
}

/// [`singularity`]'s value alone (no gradient).
///
/// # Errors
///
/// The model's [`awr_core::DimError`] when `q` has the wrong length.
pub fn singularity_value(sys: &dyn ConstraintSystem, q: &[f64]) -> Result<f64, awr_core::DimError> {
    let (mu, _) = evaluate(sys, q, false)?;
    let value = mu.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(if value.is_finite() { value } else { 0.0 })
}

/// Every group's `μ_g` and, when `with_gradient`, the least one's gradient.
fn evaluate(
    sys: &dyn ConstraintSystem,
    q: &[f64],
    with_gradient: bool,
) -> Result<(Vec<f64>, Vec<f64>), awr_core::DimError> {
    let dims = sys.dims();
    let (rows, n, body) = (dims.rows, dims.joints, dims.body);
    let gamma = vec![0.0; dims.wheels];
    let mut p = vec![0.0; rows * body];
    let mut qm = vec![0.0; rows * n];
    sys.eval_into(q, &gamma, &mut p, &mut qm)?;
    let st = sys.structure();
    let mut mus = Vec::new();
    let mut worst: Option<(f64, Vec<usize>)> = None;
    for g in st.groups() {
        let k = g.rows.len();
        let qg = group_rows(&qm, rows, n, g.rows);
        let a = times_transpose(k, n, &qg, &qg);
        let tr: f64 = (0..k).map(|i| a[i * k + i]).sum();
        let mu = if tr > 0.0 {
            (det(k, &a) * (k as f64 / tr).powi(k as i32)).max(0.0)
        } else {
            0.0
        };
        mus.push(mu);
        if worst.as_ref().is_none_or(|(m, _)| mu < *m) {
            worst = Some((mu, g.rows.to_vec()));
        }
    }
    let mut gradient = vec![0.0; n];
    if let (true, Some((_, grows))) = (with_gradient, worst) {
        let k = grows.len();
        let qg = group_rows(&qm, rows, n, &grows);
        let a = times_transpose(k, n, &qg, &qg);
        let tr: f64 = (0..k).map(|i| a[i * k + i]).sum();
        if tr > 0.0 {
            let (d, adj) = (det(k, &a), adjugate(k, &a));
            let scale = (k as f64 / tr).powi(k as i32);
            let (mut pdot, mut qdot) = (vec![0.0; rows * body], vec![0.0; rows * n]);
            let zero = vec![0.0; dims.wheels];
            let mut e = vec![0.0; n];
            for (j, out) in gradient.iter_mut().enumerate() {
                e.fill(0.0);
                e[j] = 1.0;
                sys.eval_dot_into(q, &gamma, &e, &zero, &mut pdot, &mut qdot)?;
                let dg = group_rows(&qdot, rows, n, &grows);
                // ∂A = D Qᵀ + Q Dᵀ
                let dq = times_transpose(k, n, &dg, &qg);
                let da: Vec<f64> = (0..k * k)
                    .map(|x| dq[x] + dq[(x % k) * k + x / k])
                    .collect();
                let tr_adj: f64 = (0..k)
                    .flat_map(|i| (0..k).map(move |l| (i, l)))
                    .map(|(i, l)| adj[i * k + l] * da[l * k + i])
                    .sum();
                let tr_da: f64 = (0..k).map(|i| da[i * k + i]).sum();
                *out = scale * (tr_adj - d * k as f64 * tr_da / tr);
            }
        }
    }
    Ok((mus, gradient))
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::index::tests::{quad, roamer};

    /// Joint values spread over the joints (assembled order), one set per `seed`.
    fn config(n: usize, seed: usize) -> Vec<f64> {
        let base = [
            0.3, -0.5, 0.9, -0.2, 1.0, 0.2, -0.4, 0.6, -0.9, 0.7, 0.1, 0.45, -1.1,
        ];
        (0..n).map(|i| base[(seed * 5 + i) % base.len()]).collect()
    }

    #[test]
    fn the_gradient_equals_central_differences() {
        for robot in [roamer(), quad()] {
            let sys = awr_kin::NumericModel::new(&robot);
            let n = sys.dims().joints;
            for seed in 0..4 {
                let q = config(n, seed);
                let got = singularity(&sys, &q).unwrap();
                assert!(got.value > 0.0 && got.value <= 1.0, "{}", got.value);
                let h = 1e-6;
                let want: Vec<f64> = (0..n)
                    .map(|j| {
                        let (mut a, mut b) = (q.clone(), q.clone());
                        a[j] += h;
                        b[j] -= h;
                        (singularity(&sys, &a).unwrap().value
                            - singularity(&sys, &b).unwrap().value)
                            / (2.0 * h)
                    })
                    .collect();
                assert!(
                    awr_approx::max_abs_diff(&got.gradient, &want) < 1e-6,
                    "{}: {:?} {want:?}",
                    robot.name,
                    got.gradient
                );
                assert!(got.gradient.iter().any(|g| g.abs() > 1e-3), "{got:?}");
            }
        }
    }

    #[test]
    fn it_vanishes_where_awr_analyze_finds_the_quads_singularities() {
        // `awr analyze robots/quad_roamer.urdf`: det(QᵢQᵢᵀ) = 0.0001125 (1 + cos 2 steer_i),
        // zero at steer_i = ±π/2 (the wheel rolls across its leg: the hip cannot move the
        // contact sideways).
        let robot = quad();
        let sys = awr_kin::NumericModel::new(&robot);
        let n = sys.dims().joints;
        let steer_l = (0..n).find(|&c| sys.joint_name(c) == "steer_l").unwrap();
        let mut q = config(n, 1);
        for (c, v) in q.iter_mut().enumerate() {
            if sys.joint_name(c).starts_with("steer") {
                *v = 0.0;
            }
        }
        // every leg's wheel along its leg: the rows of Q are as far from singular as they get
        let best = singularity(&sys, &q).unwrap().value;
        for turn in [0.5, 1.0, 1.4, std::f64::consts::FRAC_PI_2] {
            q[steer_l] = turn;
            let s = singularity(&sys, &q).unwrap();
            assert!(s.value < best, "{turn}: {} vs {best}", s.value);
            // turning the wheel further towards the singularity lowers the index
            if turn < 1.5 {
                assert!(s.gradient[steer_l] < 0.0, "{turn}: {:?}", s.gradient);
            }
        }
        let at = group_measures(&sys, &q).unwrap();
        assert_eq!(at.iter().filter(|&&m| m < 1e-12).count(), 1, "{at:?}");
        assert!(singularity(&sys, &q).unwrap().value < 1e-12);
        // the gradient at the singular configuration itself is finite
        assert!(
            singularity(&sys, &q)
                .unwrap()
                .gradient
                .iter()
                .all(|g| g.is_finite())
        );
    }
}
