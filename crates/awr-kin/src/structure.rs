//! The controllers' view of a derived model, decided once with the derivation: which wheel
//! rows there are, how branches couple into groups (`Q` block-diagonal over them), and which
//! controller families apply — checked numerically on `Q` at one generic configuration.
//! [`StructureBuf`] owns the data; [`StructureBuf::view`] lends it as
//! [`awr_core::Structure`], the form generated modules hand out as `static` data.

use awr_core::{Family, Structure, WheelKind};

/// A group's rows and columns.
type RowsCols = (Vec<usize>, Vec<usize>);

/// Owned block structure of a robot (see [`awr_core::Structure`] for the fields).
#[derive(Debug, Clone, PartialEq)]
pub struct StructureBuf {
    /// Kind of each wheel.
    pub wheel_kinds: Vec<WheelKind>,
    /// Rows of each wheel.
    pub wheel_rows: Vec<usize>,
    /// Groups of coupled branches: (rows, cols), both ascending.
    pub groups: Vec<RowsCols>,
    /// Posture joints (columns), description order.
    pub posture: Vec<usize>,
    /// Joint-rate limit per column.
    pub rate_limits: Vec<f64>,
    /// Controller families that apply.
    pub families: Vec<Family>,
    group_rows: Vec<usize>,
    group_row_ends: Vec<usize>,
    group_cols: Vec<usize>,
    group_col_ends: Vec<usize>,
}

impl StructureBuf {
    /// Group branches that share a column (a rocker) — `branch_rows[b]` are branch `b`'s
    /// rows, `branch_cols[b]` its columns; families are decided later
    /// ([`StructureBuf::with_families`]).
    pub fn new(
        wheel_kinds: Vec<WheelKind>,
        branch_rows: &[Vec<usize>],
        branch_cols: &[Vec<usize>],
        posture: Vec<usize>,
        rate_limits: Vec<f64>,
    ) -> StructureBuf {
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
        let mut groups: Vec<(usize, RowsCols)> = Vec::new();
        for b in 0..n {
            let root = find(&mut group_of, b);
            let idx = match groups.iter().position(|(r, _)| *r == root) {
                Some(i) => i,
                None => {
                    groups.push((root, (Vec::new(), Vec::new())));
                    groups.len() - 1
                }
            };
            let g = &mut groups[idx].1;
            g.0.extend(branch_rows[b].iter().copied());
            g.1.extend(branch_cols[b].iter().copied());
        }
        let groups: Vec<RowsCols> = groups
            .into_iter()
            .map(|(_, (mut r, mut c))| {
                r.sort_unstable();
                c.sort_unstable();
                c.dedup();
                (r, c)
            })
            .collect();
        let mut s = StructureBuf {
            wheel_rows: branch_rows.iter().map(Vec::len).collect(),
            wheel_kinds,
            groups,
            posture,
            rate_limits,
            families: Vec::new(),
            group_rows: Vec::new(),
            group_row_ends: Vec::new(),
            group_cols: Vec::new(),
            group_col_ends: Vec::new(),
        };
        for (r, c) in &s.groups {
            s.group_rows.extend(r);
            s.group_row_ends.push(s.group_rows.len());
            s.group_cols.extend(c);
            s.group_col_ends.push(s.group_cols.len());
        }
        s
    }

    /// The same structure with the families that apply given `Q` (rows × joints,
    /// column-major) at a generic configuration ([`generic_config`]).
    pub fn with_families(mut self, q: &[f64]) -> StructureBuf {
        let rows = self.wheel_rows.iter().sum();
        self.families = Family::ALL
            .into_iter()
            .filter(|&f| check(&self, f, rows, q).is_ok())
            .collect();
        self
    }

    /// The borrowed view the runtime uses.
    pub fn view(&self) -> Structure<'_> {
        Structure {
            wheel_kinds: &self.wheel_kinds,
            wheel_rows: &self.wheel_rows,
            group_rows: &self.group_rows,
            group_row_ends: &self.group_row_ends,
            group_cols: &self.group_cols,
            group_col_ends: &self.group_col_ends,
            posture: &self.posture,
            rate_limits: &self.rate_limits,
            families: &self.families,
        }
    }
}

/// A fixed, generic test configuration for applicability checks (irrational-ish values so
/// no accidental symmetry makes a generic matrix singular). Contact angles are 0.1.
pub fn generic_config(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.3 + 0.7 * ((i as f64 + 1.0) * 0.618_033_988_75).fract())
        .collect()
}

/// Why `family` does not apply, if it does not, given `Q` (rows × joints, column-major) at a
/// generic configuration.
pub fn check(s: &StructureBuf, family: Family, rows: usize, q: &[f64]) -> Result<(), String> {
    match family {
        Family::Scheme1 => check_scheme1(s, rows, q),
        Family::Scheme2 => check_scheme2(s, rows, q),
        _ => Err(format!("{family} is not derived by this version")),
    }
}

/// Scheme I: each group needs as many solved (non-posture) joints as constraint rows, and a
/// non-singular `Q_C` block.
fn check_scheme1(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), String> {
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let solved: Vec<usize> = gcols
            .iter()
            .copied()
            .filter(|c| !s.posture.contains(c))
            .collect();
        if gcols.len() < grows.len() {
            // No choice of posture joints can help: the group has too few joints at all.
            return Err(format!(
                "Scheme I does not apply: group {} (rows {:?}) has {} but only {}, so Q_C is never square whatever joints are posture joints: its wheels cannot absorb every contact velocity (a nonholonomic constraint, as on a fixed or centred steerable wheel)",
                gi + 1,
                grows,
                plural(grows.len(), "constraint row", "constraint rows"),
                plural(gcols.len(), "joint", "joints"),
            ));
        }
        if solved.len() != grows.len() {
            return Err(format!(
                "Scheme I does not apply: group {} (rows {:?}) has {} but {}; Q_C must be square: exactly {} of its joints must be {}",
                gi + 1,
                grows,
                plural(grows.len(), "constraint row", "constraint rows"),
                plural(solved.len(), "non-posture joint", "non-posture joints"),
                gcols.len() - grows.len(),
                if gcols.len() - grows.len() == 1 {
                    "a posture joint"
                } else {
                    "posture joints"
                },
            ));
        }
        let b = nalgebra::DMatrix::from_fn(grows.len(), solved.len(), |i, j| {
            q[solved[j] * rows + grows[i]]
        });
        if !full_row_rank(&b) {
            return Err(format!(
                "Scheme I does not apply: Q_C of group {} is singular at a generic configuration",
                gi + 1
            ));
        }
    }
    Ok(())
}

/// Scheme II: every group's `Q_g` needs full row rank (`Q Qᵀ` invertible), i.e. the joints
/// can absorb any body motion.
fn check_scheme2(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), String> {
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let b = nalgebra::DMatrix::from_fn(grows.len(), gcols.len(), |i, j| {
            q[gcols[j] * rows + grows[i]]
        });
        if !full_row_rank(&b) {
            return Err(format!(
                "Scheme II does not apply: Q of group {} ({}, {}) loses rank at a generic configuration, so QQᵀ is singular: those wheels cannot absorb every body motion (a nonholonomic constraint)",
                gi + 1,
                plural(grows.len(), "row", "rows"),
                plural(gcols.len(), "joint", "joints"),
            ));
        }
    }
    Ok(())
}

/// `n` and the noun, pluralised (`1 joint`, `2 joints`).
fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

fn full_row_rank(b: &nalgebra::DMatrix<f64>) -> bool {
    if b.nrows() > b.ncols() {
        return false;
    }
    let sv = b.clone().svd(false, false).singular_values;
    let max = sv.iter().fold(0.0f64, |a, &x| a.max(x));
    let min = sv.iter().fold(f64::INFINITY, |a, &x| a.min(x));
    max > 0.0 && min > 1e-9 * max
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branches_sharing_a_joint_form_one_group() {
        // Rocker: branches 0 and 2 share column 0; branch 1 is alone.
        let rows = [vec![0, 1], vec![2, 3], vec![4, 5]];
        let cols = [vec![0, 1], vec![2], vec![0, 3]];
        let s = StructureBuf::new(
            vec![WheelKind::Conventional; 3],
            &rows,
            &cols,
            vec![],
            vec![1.0; 4],
        );
        let v = s.view();
        let g: Vec<_> = v
            .groups()
            .map(|g| (g.rows.to_vec(), g.cols.to_vec()))
            .collect();
        assert_eq!(
            g,
            vec![(vec![0, 1, 4, 5], vec![0, 1, 3]), (vec![2, 3], vec![2])]
        );
        assert_eq!(v.wheel_rows, &[2, 2, 2]);
    }
}
