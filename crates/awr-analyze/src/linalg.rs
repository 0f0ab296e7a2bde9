//! Small dense linear-algebra helpers on nalgebra's dynamic matrices: numerical rank,
//! projectors onto row spaces and left null spaces, and the configuration sampler.

use nalgebra::DMatrix;

/// Tolerance of structural decisions (ranks, classifications), as an angle: columns whose
/// directions are within it count as dependent. It is awr-model's `ANGLE_TOL`, so a URDF's
/// `rpy="0 0 3.14"` reads the same here as in the planar test.
pub const STRUCT_TOL: f64 = awr_model::ANGLE_TOL;

/// Singular values, largest first (empty for an empty matrix).
pub fn singular_values(m: &DMatrix<f64>) -> Vec<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Vec::new();
    }
    let mut s: Vec<f64> = m
        .clone()
        .svd(false, false)
        .singular_values
        .iter()
        .copied()
        .collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// Columns scaled to unit norm (columns that vanish stay zero), so that singular values
/// measure angles between column directions whatever their units (m/s, m/rad).
pub fn normalize_columns(m: &DMatrix<f64>) -> DMatrix<f64> {
    let mut out = m.clone();
    let top = (0..m.ncols())
        .map(|c| m.column(c).norm())
        .fold(0.0, f64::max);
    for c in 0..m.ncols() {
        let n = m.column(c).norm();
        if n > 1e-12 * top.max(1e-300) {
            out.column_mut(c).scale_mut(1.0 / n);
        } else {
            out.column_mut(c).fill(0.0);
        }
    }
    out
}

/// Structural rank: singular values of the column-normalised matrix above [`STRUCT_TOL`].
pub fn rank(m: &DMatrix<f64>) -> usize {
    rank_abs(&normalize_columns(m))
}

/// Singular values above [`STRUCT_TOL`], for a matrix already scaled to unit-size columns.
pub fn rank_abs(m: &DMatrix<f64>) -> usize {
    singular_values(m)
        .iter()
        .filter(|&&x| x > STRUCT_TOL)
        .count()
}

/// Relative rank: singular values above [`STRUCT_TOL`] times the largest one (or 1 when
/// the largest is below 1, so a matrix of rounding noise has rank 0). For a matrix already
/// scaled to unit-size columns; one rule for every count.
pub fn rank_rel(m: &DMatrix<f64>) -> usize {
    let s = singular_values(m);
    let top = s.first().copied().unwrap_or(0.0).max(1.0);
    s.iter().filter(|&&x| x > STRUCT_TOL * top).count()
}

/// Orthonormal basis of the column space (as columns), singular values above `STRUCT_TOL`.
fn column_basis(m: &DMatrix<f64>) -> DMatrix<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return DMatrix::zeros(m.nrows(), 0);
    }
    let svd = m.clone().svd(true, false);
    let u = svd.u.expect("requested");
    let keep: Vec<usize> = (0..svd.singular_values.len())
        .filter(|&i| svd.singular_values[i] > STRUCT_TOL)
        .collect();
    DMatrix::from_fn(m.nrows(), keep.len(), |r, c| u[(r, keep[c])])
}

/// `I − Q Q⁺`: the projector onto the left null space of `q` (rows no joint rate reaches),
/// with `q`'s columns normalised first.
pub fn left_null_projector(q: &DMatrix<f64>) -> DMatrix<f64> {
    let u = column_basis(&normalize_columns(q));
    DMatrix::identity(q.nrows(), q.nrows()) - &u * u.transpose()
}

/// Projector onto the row space of `m` (already scaled), in the space of its columns.
pub fn row_space_projector(m: &DMatrix<f64>) -> DMatrix<f64> {
    let v = column_basis(&m.transpose());
    &v * v.transpose()
}

/// Deterministic pseudo-random numbers (xorshift64*), so every report is reproducible.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// Nelder–Mead minimisation of `f` from `x0` with initial step `step`; returns the best point
/// and value after `iters` iterations.
pub fn nelder_mead(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    iters: usize,
) -> (Vec<f64>, f64) {
    let n = x0.len();
    if n == 0 {
        return (Vec::new(), f(x0));
    }
    let mut pts: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut p = x0.to_vec();
        p[i] += step;
        pts.push(p);
    }
    let mut vals: Vec<f64> = pts.iter().map(|p| f(p)).collect();
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        pts = idx.iter().map(|&i| pts[i].clone()).collect();
        vals = idx.iter().map(|&i| vals[i]).collect();
        let centroid: Vec<f64> = (0..n)
            .map(|k| pts[..n].iter().map(|p| p[k]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n)
                .map(|k| centroid[k] + t * (pts[n][k] - centroid[k]))
                .collect()
        };
        let xr = along(-1.0);
        let fr = f(&xr);
        if fr < vals[0] {
            let xe = along(-2.0);
            let fe = f(&xe);
            if fe < fr {
                (pts[n], vals[n]) = (xe, fe);
            } else {
                (pts[n], vals[n]) = (xr, fr);
            }
        } else if fr < vals[n - 1] {
            (pts[n], vals[n]) = (xr, fr);
        } else {
            let xc = along(if fr < vals[n] { -0.5 } else { 0.5 });
            let fc = f(&xc);
            if fc < vals[n].min(fr) {
                (pts[n], vals[n]) = (xc, fc);
            } else {
                for i in 1..=n {
                    pts[i] = (0..n)
                        .map(|k| pts[0][k] + 0.5 * (pts[i][k] - pts[0][k]))
                        .collect();
                    vals[i] = f(&pts[i]);
                }
            }
        }
    }
    let best = (0..=n)
        .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
        .expect("non-empty simplex");
    (pts[best].clone(), vals[best])
}
