//! The controllers' view of a derived model, decided once with the derivation: which wheel
//! rows there are, how branches couple into groups (`Q` block-diagonal over them), and which
//! controller families apply — checked numerically on `Q` at one generic configuration.
//! [`StructureBuf`] owns the data; [`StructureBuf::view`] lends it as
//! [`awr_core::Structure`], the form generated modules hand out as `static` data.

use awr_core::{Family, Steering, Structure, WheelKind};
use core::fmt;
use nalgebra::DMatrix;

/// A steering axis this close to the contact's vertical, relative to the wheel's scale
/// (its largest `Q` entry, about the radius), counts as centred: real descriptions round
/// their angles (the MPO-700's caster axes miss the wheel centre by 72 µm of a 90 mm
/// wheel, 8·10⁻⁴).
pub const CENTRED: f64 = 1e-3;

/// Smallest singular value, relative to the largest, of a block that has full rank: real
/// descriptions' rounding leaves singular blocks with ratios up to ~10⁻⁵ (a racecar's
/// steering knuckles tilted by 4 µrad).
pub const RANK_TOL: f64 = 1e-4;

/// `q ↦ (P, Q)` (rows × body and rows × joints) of a model at default parameters.
pub type Evaluator<'a> = dyn Fn(&[f64]) -> (DMatrix<f64>, DMatrix<f64>) + 'a;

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
    /// Lower position limit per column (`-∞` where none).
    pub lower_limits: Vec<f64>,
    /// Upper position limit per column (`+∞` where none).
    pub upper_limits: Vec<f64>,
    /// Whether each column is driven by an actuator.
    pub actuated: Vec<bool>,
    /// Controller families that apply.
    pub families: Vec<Family>,
    /// Steering joints and the wheels they turn (see [`awr_core::Steering`]).
    pub steering: Vec<Steering>,
    planar: bool,
    /// Column names, for messages (empty: columns are named by number).
    joint_names: Vec<String>,
    branch_rows: Vec<Vec<usize>>,
    branch_cols: Vec<Vec<usize>>,
    group_rows: Vec<usize>,
    group_row_ends: Vec<usize>,
    group_cols: Vec<usize>,
    group_col_ends: Vec<usize>,
}

impl StructureBuf {
    /// Group branches that share a column (a rocker) — `branch_rows[b]` are branch `b`'s
    /// rows, `branch_cols[b]` its columns in chain order (the wheel's own joint last);
    /// families are decided later ([`StructureBuf::with_families`]).
    pub fn new(
        planar: bool,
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
        let n_cols = rate_limits.len();
        let mut s = StructureBuf {
            wheel_rows: branch_rows.iter().map(Vec::len).collect(),
            wheel_kinds,
            groups,
            posture,
            rate_limits,
            lower_limits: vec![f64::NEG_INFINITY; n_cols],
            upper_limits: vec![f64::INFINITY; n_cols],
            actuated: vec![true; n_cols],
            families: Vec::new(),
            steering: Vec::new(),
            planar,
            joint_names: Vec::new(),
            branch_rows: branch_rows.to_vec(),
            branch_cols: branch_cols.to_vec(),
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

    /// The same structure with the joints' position limits and actuation (one entry per
    /// column; by default no limits and every joint actuated).
    pub fn with_joints(
        mut self,
        lower: Vec<f64>,
        upper: Vec<f64>,
        actuated: Vec<bool>,
    ) -> StructureBuf {
        self.lower_limits = lower;
        self.upper_limits = upper;
        self.actuated = actuated;
        self
    }

    /// The same structure with its columns' names (used in the applicability messages).
    pub fn with_names(mut self, names: Vec<String>) -> StructureBuf {
        self.joint_names = names;
        self
    }

    /// Column `c`'s name (`column c` when unnamed).
    fn name(&self, c: usize) -> String {
        self.joint_names
            .get(c)
            .cloned()
            .unwrap_or_else(|| format!("column {c}"))
    }

    /// For every group, the posture joints that make Scheme I apply: `k = cols − rows` of
    /// its joints, none a wheel's own joint, the rest forming a non-singular `Q_C` at the
    /// generic configuration — the first such choice in column order (`None` for a group
    /// with none), and the candidate joints that are in no such choice.
    fn posture_choices(&self, rows: usize, q: &[f64]) -> Vec<(Option<Vec<usize>>, Vec<usize>)> {
        let wheels: Vec<usize> = self
            .branch_cols
            .iter()
            .filter_map(|c| c.last().copied())
            .collect();
        self.groups
            .iter()
            .map(|(grows, gcols)| {
                let cand: Vec<usize> = gcols
                    .iter()
                    .copied()
                    .filter(|c| !wheels.contains(c))
                    .collect();
                let Some(k) = gcols.len().checked_sub(grows.len()) else {
                    return (None, Vec::new());
                };
                let mut first = None;
                let mut good: Vec<usize> = Vec::new();
                // k-subsets of the candidates in lexicographic order (at most 4096 tried).
                let mut idx: Vec<usize> = (0..k).collect();
                let mut tried = 0;
                while k <= cand.len() && tried < 4096 {
                    tried += 1;
                    let pick: Vec<usize> = idx.iter().map(|&i| cand[i]).collect();
                    let solved: Vec<usize> = gcols
                        .iter()
                        .copied()
                        .filter(|c| !pick.contains(c))
                        .collect();
                    let b = DMatrix::from_fn(grows.len(), solved.len(), |i, j| {
                        q[solved[j] * rows + grows[i]]
                    });
                    if full_row_rank(&b) {
                        good.extend(&pick);
                        first.get_or_insert(pick);
                    }
                    // Next subset.
                    let mut i = k;
                    while i > 0 && idx[i - 1] == cand.len() - k + i - 1 {
                        i -= 1;
                    }
                    if i == 0 {
                        break;
                    }
                    idx[i - 1] += 1;
                    for m in i..k {
                        idx[m] = idx[m - 1] + 1;
                    }
                }
                let singular = cand.iter().copied().filter(|c| !good.contains(c)).collect();
                (first, singular)
            })
            .collect()
    }

    /// A hint naming posture joints that make Scheme I apply (never a singular choice),
    /// and the joints that would leave `Q_C` singular.
    fn posture_hint(&self, rows: usize, q: &[f64]) -> String {
        let choices = self.posture_choices(rows, q);
        if choices.iter().any(|(c, _)| c.is_none()) {
            return " (no choice of posture joints gives a non-singular Q_C in every group)".into();
        }
        let pick: Vec<String> = choices
            .iter()
            .flat_map(|(c, _)| c.iter().flatten().map(|&j| self.name(j)))
            .collect();
        let singular: Vec<String> = choices
            .iter()
            .flat_map(|(_, s)| s.iter().map(|&j| self.name(j)))
            .collect();
        let mut s = format!(
            "; posture joints that give a non-singular Q_C: {} (`--posture NAME` each, or `posture_joints:` in an overlay)",
            pick.join(", ")
        );
        if !singular.is_empty() {
            s += &format!(
                "; as posture joints {} would leave Q_C singular",
                singular.join(", ")
            );
        }
        s
    }

    /// The same structure with its steering joints and the families that apply, decided
    /// on `eval(q) = (P, Q)` (rows × body and rows × joints) at a generic configuration
    /// ([`generic_config`]).
    pub fn with_families(mut self, eval: &Evaluator<'_>) -> StructureBuf {
        let q0 = generic_config(self.rate_limits.len());
        let (p, q) = eval(&q0);
        self.steering = self.detect_steering(&q0, &p, &q, eval);
        let rows = self.wheel_rows.iter().sum();
        self.families = Family::ALL
            .into_iter()
            .filter(|&f| check(&self, f, rows, q.as_slice()).is_ok())
            .collect();
        self
    }

    /// The steering joints: on a planar robot, a joint of a conventional wheel's branch,
    /// not the wheel's own joint nor a posture joint, whose `Q` entries in the lateral rows
    /// (`wheel.y`) of every wheel it carries vanish (it turns the wheel about the vertical
    /// through its contact) and which turns the wheel's rolling direction at unit rate.
    fn detect_steering(
        &self,
        q0: &[f64],
        p: &DMatrix<f64>,
        q: &DMatrix<f64>,
        eval: &Evaluator<'_>,
    ) -> Vec<Steering> {
        if !self.planar {
            return Vec::new();
        }
        let n = self.rate_limits.len();
        // A branch's scale: its largest `Q` entry (about the wheel radius).
        let scale = |b: usize| {
            let mut m = 1e-300f64;
            for &r in &self.branch_rows[b] {
                for &c in &self.branch_cols[b] {
                    m = m.max(q[(r, c)].abs());
                }
            }
            m
        };
        let mut out = Vec::new();
        for c in 0..n {
            if self.posture.contains(&c) {
                continue;
            }
            let carried: Vec<usize> = (0..self.branch_cols.len())
                .filter(|&b| self.branch_cols[b].contains(&c))
                .collect();
            let steers = |b: usize| {
                self.wheel_kinds[b] == WheelKind::Conventional
                    && self.branch_rows[b].len() == 2
                    && self.branch_cols[b].last() != Some(&c)
                    && q[(self.branch_rows[b][1], c)].abs() <= CENTRED * scale(b)
            };
            if carried.is_empty() || !carried.iter().all(|&b| steers(b)) {
                continue;
            }
            let eps = 1e-6;
            let mut q1 = q0.to_vec();
            q1[c] += eps;
            let (p1, _) = eval(&q1);
            let mut entries = Vec::new();
            for &b in &carried {
                let (x, y) = (self.branch_rows[b][0], self.branch_rows[b][1]);
                let phi = |m: &DMatrix<f64>| m[(x, 1)].atan2(m[(x, 0)]);
                let d = awr_core::wrap_angle(phi(&p1) - phi(p)) / eps;
                let h = p[(x, 0)] * p[(y, 1)] - p[(x, 1)] * p[(y, 0)];
                if !(0.5..1.5).contains(&d.abs()) || h.abs() < 0.5 {
                    break;
                }
                entries.push(Steering {
                    joint: c,
                    sign: d.signum() * h.signum(),
                    rows: [x, y],
                });
            }
            if entries.len() == carried.len() {
                out.extend(entries);
            }
        }
        out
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
            lower_limits: &self.lower_limits,
            upper_limits: &self.upper_limits,
            actuated: &self.actuated,
            families: &self.families,
            steering: &self.steering,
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

/// Why a controller family does not apply to a robot: the typed result of [`check`], which
/// the CLI, the analysis report and bindings can match on; [`fmt::Display`] gives the
/// sentence `awr analyze` and `awr simulate` print, and [`NotApplicable::code`] a stable
/// kebab-case name (docs/control.md lists them). Groups are numbered from 1.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum NotApplicable {
    /// Scheme I: a group has fewer joints than constraint rows, so no choice of posture
    /// joints makes `Q_C` square (a nonholonomic constraint).
    FewerJointsThanRows {
        /// The group (from 1).
        group: usize,
        /// Its constraint rows.
        rows: Vec<usize>,
        /// How many joints it has.
        joints: usize,
    },
    /// Scheme I: a group's non-posture joints are not as many as its rows.
    PostureCount {
        /// The group (from 1).
        group: usize,
        /// Its constraint rows.
        rows: Vec<usize>,
        /// How many of its joints are not posture joints.
        solved: usize,
        /// How many joints it has.
        joints: usize,
        /// Which posture joints would make Q_C square and non-singular (never a singular
        /// choice), as the sentence the message ends with.
        hint: String,
    },
    /// Scheme I: `Q_C` of a group is singular at a generic configuration.
    SingularQc {
        /// The group (from 1).
        group: usize,
        /// Which posture joints would make Q_C non-singular, as for `PostureCount`.
        hint: String,
    },
    /// Scheme II: `Q` of a group loses row rank, so `QQᵀ` is singular.
    RowRankLoss {
        /// The group (from 1).
        group: usize,
        /// Its row count.
        rows: usize,
        /// Its joint count.
        joints: usize,
    },
    /// Inverse kinematics: `Q` of a group has neither full column nor full row rank.
    RankDeficient {
        /// The group (from 1).
        group: usize,
        /// Its row count.
        rows: usize,
        /// Its joint count.
        joints: usize,
        /// Whether the group has a steering joint (the steered family aims it).
        steering: bool,
    },
    /// Steered wheels: the robot is spatial.
    Spatial,
    /// Steered wheels: the robot has no steering joint.
    NoSteeringJoint,
    /// Steered wheels: the joints other than steering joints do not determine their rates
    /// (`Q_D` loses column rank).
    DriveRankLoss {
        /// The group (from 1).
        group: usize,
        /// How many joints are not steering joints.
        drive_joints: usize,
    },
    /// A family this version of awr-kin does not derive.
    NotDerived(Family),
}

impl NotApplicable {
    /// The family this reason is about.
    #[must_use]
    pub fn family(&self) -> Family {
        match self {
            Self::FewerJointsThanRows { .. }
            | Self::PostureCount { .. }
            | Self::SingularQc { .. } => Family::Scheme1,
            Self::RowRankLoss { .. } => Family::Scheme2,
            Self::RankDeficient { .. } => Family::Inverse,
            Self::Spatial | Self::NoSteeringJoint | Self::DriveRankLoss { .. } => Family::Steered,
            Self::NotDerived(f) => *f,
        }
    }

    /// A stable kebab-case name of the reason (`fewer-joints-than-rows`, …).
    #[must_use]
    pub fn code(&self) -> &'static str {
        match self {
            Self::FewerJointsThanRows { .. } => "fewer-joints-than-rows",
            Self::PostureCount { .. } => "posture-count",
            Self::SingularQc { .. } => "singular-q-c",
            Self::RowRankLoss { .. } => "row-rank-loss",
            Self::RankDeficient { .. } => "rank-deficient",
            Self::Spatial => "spatial",
            Self::NoSteeringJoint => "no-steering-joint",
            Self::DriveRankLoss { .. } => "drive-rank-loss",
            Self::NotDerived(_) => "not-derived",
        }
    }
}

impl fmt::Display for NotApplicable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::FewerJointsThanRows {
                group,
                rows,
                joints,
            } => write!(
                f,
                "Scheme I does not apply: group {group} (rows {rows:?}) has {} but only {}, so Q_C is never square whatever joints are posture joints: its wheels cannot absorb every contact velocity (a nonholonomic constraint, as on a fixed or centred steerable wheel)",
                plural(rows.len(), "constraint row", "constraint rows"),
                plural(*joints, "joint", "joints"),
            ),
            Self::PostureCount {
                group,
                rows,
                solved,
                joints,
                hint,
            } => write!(
                f,
                "Scheme I does not apply: group {group} (rows {rows:?}) has {} but {}; Q_C must be square: exactly {} of its joints must be {}{hint}",
                plural(rows.len(), "constraint row", "constraint rows"),
                plural(*solved, "non-posture joint", "non-posture joints"),
                joints - rows.len(),
                if joints - rows.len() == 1 {
                    "a posture joint"
                } else {
                    "posture joints"
                },
            ),
            Self::SingularQc { group, hint } => write!(
                f,
                "Scheme I does not apply: Q_C of group {group} is singular at a generic configuration{hint}"
            ),
            Self::RowRankLoss {
                group,
                rows,
                joints,
            } => write!(
                f,
                "Scheme II does not apply: Q of group {group} ({}, {}) loses rank at a generic configuration, so QQᵀ is singular: those wheels cannot absorb every body motion (a nonholonomic constraint)",
                plural(*rows, "row", "rows"),
                plural(*joints, "joint", "joints"),
            ),
            Self::RankDeficient {
                group,
                rows,
                joints,
                steering,
            } => write!(
                f,
                "inverse kinematics does not apply: Q of group {group} ({}, {}) has neither full column nor full row rank at a generic configuration, so the wheel rates are not determined by the twist{}",
                plural(*rows, "row", "rows"),
                plural(*joints, "joint", "joints"),
                if *steering {
                    " (a steering joint: the steered family aims it)"
                } else {
                    ""
                },
            ),
            Self::Spatial => f.write_str(
                "steered-wheel coordination does not apply: it is planar (a spatial robot's steering is not detected)",
            ),
            Self::NoSteeringJoint => f.write_str(
                "steered-wheel coordination does not apply: the robot has no steering joint (a joint that turns a conventional wheel about the vertical through its contact)",
            ),
            Self::DriveRankLoss {
                group,
                drive_joints,
            } => write!(
                f,
                "steered-wheel coordination does not apply: in group {group} the joints other than steering joints ({}) do not determine their rates from the contact velocities (Q_D loses column rank)",
                plural(*drive_joints, "joint", "joints"),
            ),
            Self::NotDerived(family) => write!(f, "{family} is not derived by this version"),
        }
    }
}

impl std::error::Error for NotApplicable {}

/// Why `family` does not apply, if it does not, given `Q` (rows × joints, column-major) at a
/// generic configuration.
pub fn check(
    s: &StructureBuf,
    family: Family,
    rows: usize,
    q: &[f64],
) -> Result<(), NotApplicable> {
    match family {
        Family::Scheme1 => check_scheme1(s, rows, q),
        Family::Scheme2 => check_scheme2(s, rows, q),
        Family::Inverse => check_inverse(s, rows, q),
        Family::Steered => check_steered(s, rows, q),
        _ => Err(NotApplicable::NotDerived(family)),
    }
}

/// Scheme I: each group needs as many solved (non-posture) joints as constraint rows, and a
/// non-singular `Q_C` block.
fn check_scheme1(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), NotApplicable> {
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let solved: Vec<usize> = gcols
            .iter()
            .copied()
            .filter(|c| !s.posture.contains(c))
            .collect();
        if gcols.len() < grows.len() {
            // No choice of posture joints can help: the group has too few joints at all.
            return Err(NotApplicable::FewerJointsThanRows {
                group: gi + 1,
                rows: grows.clone(),
                joints: gcols.len(),
            });
        }
        if solved.len() != grows.len() {
            return Err(NotApplicable::PostureCount {
                group: gi + 1,
                rows: grows.clone(),
                solved: solved.len(),
                joints: gcols.len(),
                hint: s.posture_hint(rows, q),
            });
        }
        let b = nalgebra::DMatrix::from_fn(grows.len(), solved.len(), |i, j| {
            q[solved[j] * rows + grows[i]]
        });
        if !full_row_rank(&b) {
            return Err(NotApplicable::SingularQc {
                group: gi + 1,
                hint: s.posture_hint(rows, q),
            });
        }
    }
    Ok(())
}

/// Scheme II: every group's `Q_g` needs full row rank (`Q Qᵀ` invertible), i.e. the joints
/// can absorb any body motion.
fn check_scheme2(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), NotApplicable> {
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let b = nalgebra::DMatrix::from_fn(grows.len(), gcols.len(), |i, j| {
            q[gcols[j] * rows + grows[i]]
        });
        if !full_row_rank(&b) {
            return Err(NotApplicable::RowRankLoss {
                group: gi + 1,
                rows: grows.len(),
                joints: gcols.len(),
            });
        }
    }
    Ok(())
}

/// Inverse kinematics: every group's `Q_g` has full column rank (least squares has one
/// solution) or full row rank (every contact velocity is absorbed; least norm).
fn check_inverse(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), NotApplicable> {
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let b = DMatrix::from_fn(grows.len(), gcols.len(), |i, j| {
            q[gcols[j] * rows + grows[i]]
        });
        if !full_row_rank(&b) && !full_row_rank(&b.transpose()) {
            return Err(NotApplicable::RankDeficient {
                group: gi + 1,
                rows: grows.len(),
                joints: gcols.len(),
                steering: s.steering.iter().any(|st| gcols.contains(&st.joint)),
            });
        }
    }
    Ok(())
}

/// Steered wheels: a planar robot with steering joints, and in every group the other
/// joints' `Q_D` of full column rank (the drive rates follow by least squares).
fn check_steered(s: &StructureBuf, rows: usize, q: &[f64]) -> Result<(), NotApplicable> {
    if !s.planar {
        return Err(NotApplicable::Spatial);
    }
    if s.steering.is_empty() {
        return Err(NotApplicable::NoSteeringJoint);
    }
    for (gi, (grows, gcols)) in s.groups.iter().enumerate() {
        let drive: Vec<usize> = gcols
            .iter()
            .copied()
            .filter(|c| !s.steering.iter().any(|st| st.joint == *c))
            .collect();
        let b = DMatrix::from_fn(grows.len(), drive.len(), |i, j| {
            q[drive[j] * rows + grows[i]]
        });
        if drive.is_empty() || !full_row_rank(&b.transpose()) {
            return Err(NotApplicable::DriveRankLoss {
                group: gi + 1,
                drive_joints: drive.len(),
            });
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
    max > 0.0 && min > RANK_TOL * max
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
            true,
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
