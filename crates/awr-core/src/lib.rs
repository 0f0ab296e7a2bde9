//! awr-core: the small runtime that generated robot modules implement and that the CLI,
//! the controllers and the simulator use, so one consumer serves every generated robot and
//! the interpreted (numeric) model alike. No allocation; one dependency, `libm`, for
//! [`sin_cos`]; [`sin_cos_n`] and [`sin_cos_slice`] (module [`sincos`]) evaluate many
//! angles at once in SIMD lanes.
//!
//! Matrices cross the trait as column-major slices (nalgebra's storage order).
#![warn(missing_docs)]

use std::fmt;

pub mod sincos;
pub use sincos::{REDUCE_LIMIT, sin_cos_n, sin_cos_slice};

/// Sizes of the assembled system `P V_B = Q q̇`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dims {
    /// Constraint rows (2 per wheel for planar robots, 3 for spatial ones).
    pub rows: usize,
    /// Body-twist components (3 planar, 6 spatial).
    pub body: usize,
    /// Assembled joints (columns of `Q`).
    pub joints: usize,
    /// Wheels (one contact angle each for spatial robots).
    pub wheels: usize,
}

/// A slice handed to [`ConstraintSystem::eval_into`] has the wrong length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DimError {
    /// Which argument (`"q"`, `"gamma"`, `"p"`, `"qm"`).
    pub argument: &'static str,
    /// Length expected.
    pub expected: usize,
    /// Length given.
    pub got: usize,
}

impl fmt::Display for DimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "argument `{}` has length {}, expected {}",
            self.argument, self.got, self.expected
        )
    }
}

impl std::error::Error for DimError {}

/// `(sin x, cos x)` with one argument reduction (the `libm` crate's port of musl's
/// `sincos`), what generated modules call: ≈8 ns here against ≈19 ns for `f64::sin_cos`,
/// which calls `sin` and `cos` separately (BENCHMARKS.md). Accurate to within 1 ulp.
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Check a slice length.
pub fn check_len(argument: &'static str, got: usize, expected: usize) -> Result<(), DimError> {
    if got == expected {
        Ok(())
    } else {
        Err(DimError {
            argument,
            expected,
            got,
        })
    }
}

/// A set of branches that share joints (a rocker side), or a single branch: its rows of
/// the constraints and the joint columns they touch. `Q` is block-diagonal over groups.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Group {
    /// Constraint rows (ascending).
    pub rows: Vec<usize>,
    /// Joint columns (ascending).
    pub cols: Vec<usize>,
}

/// What the controllers need beyond the matrices: block structure, posture joints, rate
/// limits.
#[derive(Debug, Clone, PartialEq)]
pub struct Structure {
    /// Groups of coupled branches; `Q` is zero outside `rows × cols` of each group.
    pub groups: Vec<Group>,
    /// Posture joints (columns), in description order.
    pub posture: Vec<usize>,
    /// Joint-rate limit per column (`f64::INFINITY` where none).
    pub rate_limits: Vec<f64>,
}

impl Structure {
    /// Build from per-branch rows (`rows_per_branch` consecutive rows each) and columns:
    /// branches that share a column are merged into one group.
    pub fn from_branches(
        rows_per_branch: usize,
        branch_cols: &[&[usize]],
        posture: &[usize],
        rate_limits: &[f64],
    ) -> Structure {
        let n = branch_cols.len();
        let mut group_of: Vec<usize> = (0..n).collect();
        fn find(g: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while g[r] != r {
                r = g[r];
            }
            g[i] = r;
            r
        }
        for a in 0..n {
            for b in a + 1..n {
                if branch_cols[a].iter().any(|c| branch_cols[b].contains(c)) {
                    let (ra, rb) = (find(&mut group_of, a), find(&mut group_of, b));
                    group_of[ra.max(rb)] = ra.min(rb);
                }
            }
        }
        let mut groups: Vec<(usize, Group)> = Vec::new();
        for (b, cols) in branch_cols.iter().enumerate() {
            let root = find(&mut group_of, b);
            let idx = match groups.iter().position(|(r, _)| *r == root) {
                Some(i) => i,
                None => {
                    groups.push((
                        root,
                        Group {
                            rows: Vec::new(),
                            cols: Vec::new(),
                        },
                    ));
                    groups.len() - 1
                }
            };
            let g = &mut groups[idx].1;
            g.rows
                .extend(b * rows_per_branch..(b + 1) * rows_per_branch);
            g.cols.extend(cols.iter().copied());
        }
        let groups = groups
            .into_iter()
            .map(|(_, mut g)| {
                g.rows.sort_unstable();
                g.cols.sort_unstable();
                g.cols.dedup();
                g
            })
            .collect();
        Structure {
            groups,
            posture: posture.to_vec(),
            rate_limits: rate_limits.to_vec(),
        }
    }
}

/// The rolling constraints of one robot: `P(q, γ) V_B = Q(q, γ) q̇`.
pub trait ConstraintSystem {
    /// Robot name.
    fn name(&self) -> &str;
    /// Planar robot (body `[vx, vy, wz]`, two rows per wheel).
    fn planar(&self) -> bool;
    /// Sizes.
    fn dims(&self) -> Dims;
    /// Name of body-twist component `i` (`vx`, …).
    fn body_name(&self, i: usize) -> &str;
    /// Name of row `i` (`wheel_1.x`, …).
    fn row_name(&self, i: usize) -> &str;
    /// Name of assembled joint `i`.
    fn joint_name(&self, i: usize) -> &str;
    /// Name of wheel `i` (its wheel joint).
    fn wheel_name(&self, i: usize) -> &str;
    /// Block structure, posture joints and rate limits.
    fn structure(&self) -> Structure;
    /// Evaluate `P` (rows × body) and `Q` (rows × joints), column-major, at joint values `q`
    /// (assembled order) and contact angles `gamma` (one per wheel; ignored by planar robots).
    fn eval_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        p: &mut [f64],
        qm: &mut [f64],
    ) -> Result<(), DimError>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches_sharing_a_joint_form_one_group() {
        // Rocker: branches 0 and 2 share column 0; branch 1 is alone.
        let s = Structure::from_branches(2, &[&[0, 1], &[2], &[0, 3]], &[], &[1.0; 4]);
        assert_eq!(
            s.groups,
            vec![
                Group {
                    rows: vec![0, 1, 4, 5],
                    cols: vec![0, 1, 3]
                },
                Group {
                    rows: vec![2, 3],
                    cols: vec![2]
                }
            ]
        );
    }
}
