//! awr-approx: how awr's tests compare numbers. The largest absolute difference of two
//! sequences ([`max_abs_diff`]) or matrices ([`max_abs_diff_matrix`]) — the one helper
//! every crate's tests use, so no comparison can pass by accident:
//!
//! - a NaN on either side panics (folding with `f64::max`, or nalgebra's `max()`, skips
//!   NaN, so `worst < 1e-12` held for a result that was all NaN);
//! - sequences of different lengths, or matrices of different shapes, panic (`zip` stops at
//!   the shorter one, so a missing tail compared as equal);
//! - equal values are 0 apart, infinities included (`inf − inf` is NaN).
//!
//! ```
//! assert_eq!(awr_approx::max_abs_diff(&[1.0, 2.0], &[1.0, 2.5]), 0.5);
//! ```
#![warn(missing_docs)]

use nalgebra::{Dim, Matrix, RawStorage};

/// The largest `|a[i] − b[i]|`; 0 for two empty sequences.
///
/// # Panics
/// When the lengths differ, or an entry of either is NaN (the panic names the index).
#[track_caller]
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(
        a.len(),
        b.len(),
        "max_abs_diff: lengths differ ({} and {})",
        a.len(),
        b.len()
    );
    max_of(a.iter().copied().zip(b.iter().copied()))
}

/// [`max_abs_diff`] of two matrices (any nalgebra storage, entries in column order).
///
/// # Panics
/// When the shapes differ, or as [`max_abs_diff`] does.
#[track_caller]
pub fn max_abs_diff_matrix<R1, C1, S1, R2, C2, S2>(
    a: &Matrix<f64, R1, C1, S1>,
    b: &Matrix<f64, R2, C2, S2>,
) -> f64
where
    R1: Dim,
    C1: Dim,
    S1: RawStorage<f64, R1, C1>,
    R2: Dim,
    C2: Dim,
    S2: RawStorage<f64, R2, C2>,
{
    assert_eq!(
        a.shape(),
        b.shape(),
        "max_abs_diff_matrix: shapes differ (rows, columns)"
    );
    max_of(a.iter().copied().zip(b.iter().copied()))
}

#[track_caller]
fn max_of(pairs: impl Iterator<Item = (f64, f64)>) -> f64 {
    let mut worst = 0.0f64;
    for (i, (x, y)) in pairs.enumerate() {
        assert!(
            !x.is_nan() && !y.is_nan(),
            "max_abs_diff: NaN at index {i} ({x} vs {y})"
        );
        if x == y {
            continue;
        }
        worst = worst.max((x - y).abs());
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_difference() {
        assert_eq!(max_abs_diff(&[], &[]), 0.0);
        assert_eq!(max_abs_diff(&[1.0, -2.0, 3.0], &[1.5, -2.0, 1.0]), 2.0);
        assert_eq!(max_abs_diff(&[f64::INFINITY], &[f64::INFINITY]), 0.0);
        assert_eq!(max_abs_diff(&[0.0], &[f64::INFINITY]), f64::INFINITY);
        assert_eq!(
            max_abs_diff(&[f64::INFINITY], &[f64::NEG_INFINITY]),
            f64::INFINITY
        );
        let a = nalgebra::DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 3.0, 4.0]);
        let b = nalgebra::Matrix2::new(1.0, 2.0, 3.0, 4.25);
        assert_eq!(max_abs_diff_matrix(&a, &b), 0.25);
    }

    #[test]
    #[should_panic(expected = "NaN at index 1")]
    fn nan_fails() {
        max_abs_diff(&[1.0, f64::NAN], &[1.0, 2.0]);
    }

    #[test]
    #[should_panic(expected = "NaN at index 0")]
    fn nan_on_both_sides_fails() {
        max_abs_diff(&[f64::NAN], &[f64::NAN]);
    }

    #[test]
    #[should_panic(expected = "lengths differ (2 and 3)")]
    fn a_missing_tail_fails() {
        max_abs_diff(&[1.0, 2.0], &[1.0, 2.0, 3.0]);
    }

    #[test]
    #[should_panic(expected = "shapes differ")]
    fn a_transposed_matrix_fails() {
        let a = nalgebra::DMatrix::<f64>::zeros(2, 3);
        max_abs_diff_matrix(&a, &a.transpose());
    }
}
