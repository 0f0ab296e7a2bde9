//! awr-analyze: what an articulated wheeled robot can do, from its rolling constraints
//! `P V = Q q̇` (awr-kin) and its description (awr-model).
//!
//! - [`Counts`]: coordinates, independent constraints (generic rank of `[P | −Q]`), degrees
//!   of freedom, actuation and kinematic redundancy;
//! - [`Mobility`]: the Campion–Bastin–d'Andrea-Novel type (δm, δs) of a planar robot by the
//!   generic definition of docs/analysis.md, with coordinated steering found where it is needed;
//! - [`Singularity`]: where Scheme II's `QᵢQᵢᵀ`, Scheme I's `Q_C` or the constraints lose
//!   rank — symbolically where the determinant settles it, else by sampling + refinement;
//! - [`support`]: contact points, support polygon, centre of mass, stability margin, and a
//!   sweep over the posture joints (the ROAMeR's support triangle).
//!
//! Configuration-dependent quantities are evaluated at *generic* configurations: joint
//! values drawn (deterministically) inside the joint limits, ±π where there are none;
//! contact angles are 0 (flat ground).
#![warn(missing_docs)]

pub mod linalg;
pub mod report;
mod singular;
pub mod support;

use awr_kin::{Layout, NumericModel};
pub use awr_model::geometry::leg_ends;
use awr_model::{JointKind, Robot};
use linalg::{Rng, rank_abs};
use nalgebra::DMatrix;
pub use singular::{Singularity, Verdict};
pub use support::Support;

/// Analysis options.
#[derive(Debug, Clone)]
pub struct Options {
    /// Range swept by the posture joints (all together); `None`: the first posture joint's
    /// limits (±π if it has none).
    pub posture_range: Option<(f64, f64)>,
    /// Seed of the configuration sampler.
    pub seed: u64,
    /// Number of generic configurations for ranks.
    pub samples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            posture_range: None,
            seed: 0x5eed_a11a,
            samples: 12,
        }
    }
}

/// Counts (paper §3: DOF, redundancy).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Counts {
    /// Body-twist components (3 planar, 6 spatial).
    pub body: usize,
    /// Movable joints on the wheel branches (the columns of `Q`), locked joints excluded.
    pub joints: usize,
    /// Locked joints on the wheel branches (lower = upper): fixed for the counts.
    pub locked: usize,
    /// Coordinates: body + joints.
    pub coordinates: usize,
    /// Constraint rows (2 per wheel planar, 3 spatial).
    pub constraint_rows: usize,
    /// Independent constraints: generic rank of `[P | −Q]`, as `rank Q + rank (I − QQ⁺)P`
    /// at one generic configuration (so `dof == body_mobility + self_motions`).
    pub constraints: usize,
    /// Degrees of freedom (instantaneous): coordinates − constraints.
    pub dof: usize,
    /// Body twists the constraints allow at a generic configuration (dimension).
    pub body_mobility: usize,
    /// Joint motions that leave the chassis still (dim null `Q`): reconfiguration.
    pub self_motions: usize,
    /// Actuated joints on the wheel branches.
    pub actuated: usize,
    /// Passive joints on the wheel branches.
    pub passive: usize,
    /// Actuated joints off the wheel branches (arms, heads): no effect on mobility.
    pub actuated_off_branches: usize,
    /// Actuators − DOF (negative: under-actuated).
    pub actuation_redundancy: i64,
    /// Motions left free when every actuated rate is fixed (0: the actuators determine
    /// the whole motion).
    pub undetermined_by_actuators: usize,
    /// Posture joints named by the description.
    pub posture: usize,
    /// Task dimension: body twist + posture joints (the paper's 6 for the ROAMeR).
    pub task: usize,
    /// DOF − task (kinematic redundancy with respect to that task).
    pub kinematic_redundancy: i64,
    /// DOF − body (kinematic redundancy with respect to the body twist alone).
    pub kinematic_redundancy_body: i64,
}

/// Which chassis motions the actuators produce (docs/analysis.md, "Actuation").
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Actuation {
    /// Chassis twists the constraints allow (dimension; `counts.body_mobility`).
    pub admissible: usize,
    /// Of those, the dimension the actuated joint rates determine: admissible −
    /// undrivable. Equal to `admissible`: every allowed chassis motion can be driven.
    pub drivable: usize,
    /// A basis of the chassis twists the constraints allow with every actuated joint at
    /// rest (body components in the order of `body`, reduced row echelon form, leading
    /// entry 1): the actuators can neither produce nor stop them. Empty when none.
    pub undrivable: Vec<Vec<f64>>,
    /// Each undrivable direction in words, e.g. `vy (sideways)`.
    pub undrivable_words: Vec<String>,
    /// The body twist components (`vx, vy, wz` planar).
    pub body: Vec<String>,
}

/// How one group of coupled wheels restricts the chassis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelKind {
    /// Every contact velocity is absorbed by joint rates (castors, the ROAMeR's legs).
    Unrestricting,
    /// Restricting rows that never change with a joint angle (fixed wheels).
    Fixed,
    /// Restricting rows that turn with a joint angle (centred steerable wheels).
    Steerable,
}

/// One group of coupled branches (wheels sharing joints form one group).
#[derive(Debug, Clone, serde::Serialize)]
pub struct WheelGroup {
    /// Wheel joint names.
    pub wheels: Vec<String>,
    /// Classification.
    pub kind: WheelKind,
    /// Generic rank of the group's restricting rows `(I − QᵢQᵢ⁺)Pᵢ`.
    pub restricting_rank: usize,
}

/// Mobility type after Campion, Bastin and d'Andrea-Novel (1996), planar robots.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Mobility {
    /// Degree of mobility δm.
    pub delta_m: usize,
    /// Degree of steerability δs.
    pub delta_s: usize,
    /// Degree of maneuverability δM = δm + δs.
    pub delta_maneuver: usize,
    /// Type name, e.g. `(3,0) omnidirectional`.
    pub type_name: String,
    /// What the chassis can do, in words.
    pub words: String,
    /// Rank of the fixed wheels' restricting rows.
    pub rank_fixed: usize,
    /// The wheel groups.
    pub groups: Vec<WheelGroup>,
    /// Body mobility at a generic configuration (less than δm when steering must be
    /// coordinated).
    pub generic_body_mobility: usize,
    /// More steerable wheels than δs: the steering must be coordinated.
    pub coordination_required: bool,
    /// A coordinated configuration found (steering joints and values, rad), where the body
    /// mobility is δm, with the body twist it allows.
    pub coordinated: Option<Coordinated>,
}

/// A coordinated steering configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Coordinated {
    /// Joint values (name, rad) of the steering joints.
    pub joints: Vec<(String, f64)>,
    /// The body twist used to coordinate (unit norm).
    pub twist: Vec<f64>,
    /// Body mobility measured there.
    pub body_mobility: usize,
}

/// A row of the posture sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SweepRow {
    /// Posture-joint value (rad), every posture joint alike; other joints 0.
    pub posture: f64,
    /// Sides of the polygon through the leg ends (the joints before the last, a caster's
    /// steering axis: the paper's support triangle) (m).
    pub leg_end_sides: Vec<f64>,
    /// Sides of the contact polygon (m).
    pub contact_sides: Vec<f64>,
    /// Stability margin (m).
    pub margin_m: Option<f64>,
}

/// The posture sweep summary.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Sweep {
    /// Posture joint names.
    pub joints: Vec<String>,
    /// Range swept (rad).
    pub range: (f64, f64),
    /// Printed rows (9 values across the range).
    pub rows: Vec<SweepRow>,
    /// Leg-end polygon side, min and max over a fine sweep (201 values) (m).
    pub leg_end_side_range: Option<(f64, f64)>,
    /// Contact polygon side, min and max (m).
    pub contact_side_range: Option<(f64, f64)>,
    /// Stability margin, min and max (m).
    pub margin_range: Option<(f64, f64)>,
}

/// Whether one controller family applies (awr-kin's check at a generic configuration).
#[derive(Debug, Clone, serde::Serialize)]
pub struct ControllerFit {
    /// Family name (`scheme1`).
    pub family: String,
    /// Name for people (`Scheme I`).
    pub title: String,
    /// Why it does not apply (`None`: it applies).
    pub not_applicable: Option<String>,
}

/// The whole analysis.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Analysis {
    /// Robot name.
    pub robot: String,
    /// Description file.
    pub file: String,
    /// Planar (docs/conventions.md) or spatial.
    pub planar: bool,
    /// δm (planar robots; `awr analyze --json` key).
    pub delta_m: Option<usize>,
    /// δs (planar robots; `awr analyze --json` key).
    pub delta_s: Option<usize>,
    /// Counts.
    pub counts: Counts,
    /// Which chassis motions the actuators can produce.
    pub actuation: Actuation,
    /// Mobility type (planar robots).
    pub mobility: Option<Mobility>,
    /// Singularities.
    pub singularities: Vec<Singularity>,
    /// Support polygon at the reference configuration (every joint 0).
    pub support: Support,
    /// Support over the posture range (robots with posture joints).
    pub sweep: Option<Sweep>,
    /// Which controller families apply.
    pub controllers: Vec<ControllerFit>,
    /// Things the user should know about this analysis (assumptions, limits).
    pub notes: Vec<String>,
}

/// `n` and the noun, pluralised: `1 joint`, `2 joints`, `0 joints`.
pub(crate) fn count_of(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// Sampling range of a joint.
pub(crate) fn joint_range(robot: &Robot, j: usize) -> (f64, f64) {
    let jt = &robot.joints[j];
    let l = jt.limits;
    let rotational = jt.kind != JointKind::Prismatic;
    // A revolute joint whose limits span a full turn or more (URDFs write ±1e16) is sampled
    // over one turn.
    let full_turn = rotational && l.upper - l.lower >= std::f64::consts::TAU;
    // A locked joint (lower = upper) has the one value of its range.
    let bounded = l.lower.is_finite() && l.upper.is_finite() && l.upper > l.lower && !full_turn;
    if jt.locked() || bounded {
        (l.lower, l.upper)
    } else if jt.kind == JointKind::Prismatic {
        (-0.1, 0.1)
    } else {
        (-std::f64::consts::PI, std::f64::consts::PI)
    }
}

/// A value of joint `j` brought into its sampling range by whole turns (rotational joints).
pub(crate) fn into_range(robot: &Robot, j: usize, x: f64) -> f64 {
    if robot.joints[j].locked() {
        return robot.joints[j].limits.lower;
    }
    if robot.joints[j].kind == JointKind::Prismatic {
        return x;
    }
    let (lo, hi) = joint_range(robot, j);
    let tau = std::f64::consts::TAU;
    let y = lo + (x - lo).rem_euclid(tau);
    // A value a rounding error short of a full turn above `lo` is `lo`.
    if y > hi && y - tau >= lo - 1e-9 {
        y - tau
    } else {
        y
    }
}

/// A group of coupled branches: its constraint rows and joint columns (ascending).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Group {
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
}

/// What the analyses share: the robot, its layout and numeric model, generic samples.
pub(crate) struct Ctx<'a> {
    pub robot: &'a Robot,
    pub layout: Layout,
    pub model: NumericModel<'a>,
    pub groups: Vec<Group>,
    pub samples: Vec<Vec<f64>>,
    pub wheel_cols: Vec<usize>,
    pub body_scale: Vec<f64>,
}

impl<'a> Ctx<'a> {
    fn new(robot: &'a Robot, options: &Options) -> Ctx<'a> {
        let layout = Layout::new(robot);
        let mut rng = Rng(options.seed.max(1));
        let samples: Vec<Vec<f64>> = (0..options.samples.max(2))
            .map(|_| {
                layout
                    .joints
                    .iter()
                    .map(|&j| {
                        let (lo, hi) = joint_range(robot, j);
                        rng.range(lo, hi)
                    })
                    .collect()
            })
            .collect();
        let wheel_cols = robot
            .wheels
            .iter()
            .filter_map(|w| layout.joints.iter().position(|&j| j == w.joint))
            .collect();
        let model = NumericModel::new(robot);
        let (p0, _) = model
            .matrices(&samples[0], &vec![0.0; robot.wheels.len()])
            .expect("samples have one value per assembled joint");
        let body_scale = (0..p0.ncols())
            .map(|c| p0.column(c).norm().max(1e-12))
            .collect();
        Ctx {
            groups: layout
                .structure()
                .groups
                .into_iter()
                .map(|(rows, cols)| Group { rows, cols })
                .collect(),
            model,
            robot,
            layout,
            samples,
            wheel_cols,
            body_scale,
        }
    }
    /// `m` (columns = body twist) with each column divided by the norm of `P`'s column at
    /// the first generic configuration: entries then compare with 1.
    pub fn scaled(&self, mut m: DMatrix<f64>) -> DMatrix<f64> {
        for (c, &n) in self.body_scale.iter().enumerate() {
            m.column_mut(c).scale_mut(1.0 / n);
        }
        m
    }
    /// `P`, `Q` at `q`: every configuration the analysis makes (samples, scans, the
    /// minimizer's points) has one value per assembled joint, so the lengths check cannot
    /// fail here.
    pub fn matrices(&self, q: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        self.model
            .matrices(q, &vec![0.0; self.robot.wheels.len()])
            .expect("analysis configurations have one value per assembled joint")
    }
    /// Wheel joint names of a group (from its rows).
    pub fn group_wheels(&self, g: &Group) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for &r in &g.rows {
            let Some(b) = self
                .layout
                .branch_rows
                .iter()
                .position(|br| br.contains(&r))
            else {
                continue;
            };
            let name = self.robot.joints[self.robot.wheels[self.robot.branches[b].wheel].joint]
                .name
                .clone();
            if !out.contains(&name) {
                out.push(name);
            }
        }
        out
    }
}

/// `m[rows, cols]`.
pub(crate) fn sub(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// Restricting rows of a group at `q`: `(I − QᵢQᵢ⁺) Pᵢ`.
/// Its columns are divided by [`Ctx::body_scale`] (one scaling of the body twist for every
/// group and configuration, so ranks of stacked groups are those of the unscaled rows).
fn restricting(ctx: &Ctx, g: &Group, q: &[f64]) -> DMatrix<f64> {
    let (p, qm) = ctx.matrices(q);
    let body: Vec<usize> = (0..p.ncols()).collect();
    let pg = sub(&p, &g.rows, &body);
    let qg = sub(&qm, &g.rows, &g.cols);
    ctx.scaled(linalg::left_null_projector(&qg) * &pg)
}

fn stack(ms: &[DMatrix<f64>], cols: usize) -> DMatrix<f64> {
    let rows: usize = ms.iter().map(|m| m.nrows()).sum();
    let mut out = DMatrix::zeros(rows, cols);
    let mut r0 = 0;
    for m in ms {
        out.view_mut((r0, 0), (m.nrows(), cols)).copy_from(m);
        r0 += m.nrows();
    }
    out
}

/// Ranks of `[P | −Q]` split as `(rank Q, rank (I − QQ⁺)P)` at one configuration, both
/// from one SVD of `Q` with its columns normalised and the relative rule of
/// [`linalg::rank_rel`], so that `rank [P | −Q] = rank Q + rank (I − QQ⁺)P` holds exactly.
fn split_ranks(ctx: &Ctx, p: &DMatrix<f64>, q: &DMatrix<f64>) -> (usize, usize) {
    let rows = p.nrows();
    let (r_q, projector) = if q.ncols() == 0 || rows == 0 {
        (0, DMatrix::identity(rows, rows))
    } else {
        let svd = linalg::normalize_columns(q).svd(true, false);
        let top = svd.singular_values.max().max(1.0);
        let u = svd.u.expect("requested");
        let keep: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&i| svd.singular_values[i] > linalg::STRUCT_TOL * top)
            .collect();
        let basis = DMatrix::from_fn(rows, keep.len(), |r, c| u[(r, keep[c])]);
        (
            keep.len(),
            DMatrix::identity(rows, rows) - &basis * basis.transpose(),
        )
    };
    (r_q, linalg::rank_rel(&ctx.scaled(projector * p)))
}

/// The columns of `q` listed in `cols`.
fn columns(q: &DMatrix<f64>, cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(q.nrows(), cols.len(), |r, c| q[(r, cols[c])])
}

/// Ranks at one configuration: (rank Q, body restriction, rank Q_passive, body restriction
/// with the actuated joints fixed).
type SampleRanks = (usize, usize, usize, usize);

/// The ranks every count uses, from one configuration: the most frequent ranks over the
/// generic samples (a near-singular sample differs and is outvoted), ties to the larger
/// rank. Returns the ranks and how many samples agree.
fn generic_ranks(ctx: &Ctx, free: &[usize], passive: &[usize]) -> (SampleRanks, usize) {
    let per_sample: Vec<SampleRanks> = ctx
        .samples
        .iter()
        .map(|q| {
            let (p, qm) = ctx.matrices(q);
            let (r_q, r_b) = split_ranks(ctx, &p, &columns(&qm, free));
            let (r_qp, r_bp) = split_ranks(ctx, &p, &columns(&qm, passive));
            (r_q, r_b, r_qp, r_bp)
        })
        .collect();
    let mut best: Option<(SampleRanks, usize)> = None;
    for r in &per_sample {
        let n = per_sample.iter().filter(|x| *x == r).count();
        let better = match best {
            None => true,
            Some((b, bn)) => n > bn || (n == bn && r.0 + r.1 > b.0 + b.1),
        };
        if better {
            best = Some((*r, n));
        }
    }
    best.unwrap_or(((0, 0, 0, 0), 0))
}

fn counts(ctx: &Ctx, notes: &mut Vec<String>) -> Counts {
    let robot = ctx.robot;
    let body = ctx.layout.body.len();
    // A locked joint (lower = upper) is a fixed joint for the counts.
    let free: Vec<usize> = (0..ctx.layout.joints.len())
        .filter(|&c| !robot.joints[ctx.layout.joints[c]].locked())
        .collect();
    let locked = ctx.layout.joints.len() - free.len();
    let n = free.len();
    let passive_cols: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&c| !robot.joints[ctx.layout.joints[c]].actuated)
        .collect();
    let ((rank_q, body_restrict, rank_qp, body_restrict_p), agree) =
        generic_ranks(ctx, &free, &passive_cols);
    if agree < ctx.samples.len() {
        notes.push(format!(
            "the counts are the ranks at {agree} of the {} generic configurations sampled; the other {} {} near a singular configuration",
            ctx.samples.len(),
            ctx.samples.len() - agree,
            if ctx.samples.len() - agree == 1 { "is" } else { "are" },
        ));
    }
    let constraints = rank_q + body_restrict;
    let passive_rank = rank_qp + body_restrict_p;
    let coordinates = body + n;
    let dof = coordinates - constraints;
    let actuated = free
        .iter()
        .filter(|&&c| robot.joints[ctx.layout.joints[c]].actuated)
        .count();
    let actuated_off_branches = robot
        .joints
        .iter()
        .enumerate()
        .filter(|(j, jt)| jt.actuated && jt.kind.is_movable() && !ctx.layout.joints.contains(j))
        .count();
    let posture = ctx.layout.posture.len();
    Counts {
        body,
        joints: n,
        locked,
        coordinates,
        constraint_rows: ctx.layout.rows.len(),
        constraints,
        dof,
        body_mobility: body - body_restrict,
        self_motions: n - rank_q,
        actuated,
        passive: n - actuated,
        actuated_off_branches,
        actuation_redundancy: actuated as i64 - dof as i64,
        undetermined_by_actuators: body + passive_cols.len() - passive_rank,
        posture,
        task: body + posture,
        kinematic_redundancy: dof as i64 - (body + posture) as i64,
        kinematic_redundancy_body: dof as i64 - body as i64,
    }
}

/// The chassis twists allowed with every actuated joint at rest: the null space of
/// `(I − Q_p Q_p⁺) P` (`Q_p` the passive, unlocked columns), at the generic sample where its
/// dimension is the most frequent one.
fn actuation(ctx: &Ctx, admissible: usize) -> Actuation {
    let robot = ctx.robot;
    let passive: Vec<usize> = (0..ctx.layout.joints.len())
        .filter(|&c| {
            let j = &robot.joints[ctx.layout.joints[c]];
            !j.locked() && !j.actuated
        })
        .collect();
    let body = ctx.layout.body.len();
    let per_sample: Vec<Vec<Vec<f64>>> = ctx
        .samples
        .iter()
        .map(|q| {
            let (p, qm) = ctx.matrices(q);
            let qp = columns(&qm, &passive);
            let m = if qp.ncols() == 0 {
                p
            } else {
                linalg::left_null_projector(&qp) * p
            };
            let scaled = ctx.scaled(m);
            // Null space of the scaled matrix (a basis z), back to twists ξ = D⁻¹ z.
            let svd = scaled.clone().svd(false, true);
            let v_t = svd.v_t.expect("requested");
            let top = svd.singular_values.max().max(1.0);
            let mut basis = Vec::new();
            for i in 0..body {
                let sv = if i < svd.singular_values.len() {
                    svd.singular_values[i]
                } else {
                    0.0
                };
                if sv <= linalg::STRUCT_TOL * top {
                    let z: Vec<f64> = (0..body)
                        .map(|c| if i < v_t.nrows() { v_t[(i, c)] } else { 0.0 })
                        .collect();
                    basis.push(z);
                }
            }
            // Rows of V^T past the singular values: complete the basis when body > rows.
            if svd.singular_values.len() < body {
                let full = scaled.transpose() * &scaled;
                let e = nalgebra::SymmetricEigen::new(full);
                basis.clear();
                let top = e.eigenvalues.max().max(1.0);
                for i in 0..body {
                    if e.eigenvalues[i] <= (linalg::STRUCT_TOL * linalg::STRUCT_TOL) * top {
                        basis.push(e.eigenvectors.column(i).iter().copied().collect());
                    }
                }
            }
            basis
                .into_iter()
                .map(|z| {
                    (0..body)
                        .map(|c| z[c] / ctx.body_scale[c])
                        .collect::<Vec<f64>>()
                })
                .collect()
        })
        .collect();
    let dims: Vec<usize> = per_sample.iter().map(Vec::len).collect();
    let mode = dims
        .iter()
        .copied()
        .max_by_key(|d| (dims.iter().filter(|x| *x == d).count(), usize::MAX - d))
        .unwrap_or(0);
    let basis = per_sample
        .into_iter()
        .find(|b| b.len() == mode)
        .unwrap_or_default();
    let undrivable = rref(basis);
    let undrivable_words = undrivable
        .iter()
        .map(|v| twist_words(v, &ctx.layout.body))
        .collect();
    Actuation {
        admissible,
        drivable: admissible.saturating_sub(undrivable.len()),
        undrivable,
        undrivable_words,
        body: ctx.layout.body.clone(),
    }
}

/// Reduced row echelon form of a set of vectors (rows), leading entries 1, tiny entries 0.
fn rref(mut rows: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let n = rows.first().map_or(0, Vec::len);
    let mut r = 0;
    for c in 0..n {
        if r == rows.len() {
            break;
        }
        let Some(piv) =
            (r..rows.len()).max_by(|&a, &b| rows[a][c].abs().total_cmp(&rows[b][c].abs()))
        else {
            break;
        };
        if rows[piv][c].abs() < 1e-9 {
            continue;
        }
        rows.swap(r, piv);
        let lead = rows[r][c];
        for x in rows[r].iter_mut() {
            *x /= lead;
        }
        for i in 0..rows.len() {
            if i != r {
                let f = rows[i][c];
                let pivot_row = rows[r].clone();
                for (x, p) in rows[i].iter_mut().zip(&pivot_row) {
                    *x -= f * p;
                }
            }
        }
        r += 1;
    }
    for row in &mut rows {
        for x in row.iter_mut() {
            if x.abs() < 1e-9 {
                *x = 0.0;
            }
        }
    }
    rows
}

/// A chassis twist in words: `vy (sideways)` for a coordinate direction, else the
/// combination (`vy + 0.25 wz`).
fn twist_words(v: &[f64], body: &[String]) -> String {
    let name = |b: &str| match b {
        "vx" => "vx (forward)",
        "vy" => "vy (sideways)",
        "vz" => "vz (vertical)",
        "wx" => "wx (roll)",
        "wy" => "wy (pitch)",
        "wz" => "wz (turning)",
        _ => "",
    };
    let nz: Vec<usize> = (0..v.len()).filter(|&i| v[i] != 0.0).collect();
    if let [i] = nz[..] {
        let n = name(&body[i]);
        return if n.is_empty() {
            body[i].clone()
        } else {
            n.to_string()
        };
    }
    // A planar twist that turns is a rotation about one point: v = −ω × c.
    if body == ["vx", "vy", "wz"] && v[2] != 0.0 {
        let (cx, cy) = (-v[1] / v[2], v[0] / v[2]);
        let z = |x: f64| if x.abs() < 5e-4 { 0.0 } else { x };
        return format!(
            "turning about the chassis point ({:.3}, {:.3}) m",
            z(cx),
            z(cy)
        );
    }
    let mut s = String::new();
    for (k, &i) in nz.iter().enumerate() {
        let c = v[i];
        let sign = if c < 0.0 { "-" } else { "+" };
        if k == 0 {
            if c < 0.0 {
                s.push('-');
            }
        } else {
            s.push_str(&format!(" {sign} "));
        }
        if (c.abs() - 1.0).abs() > 1e-9 {
            s.push_str(&format!("{:.4} ", c.abs()));
        }
        s.push_str(&body[i]);
    }
    s
}

fn type_words(dm: usize, ds: usize) -> (String, String) {
    let (name, words) = match (dm, ds) {
        (3, 0) => (
            "omnidirectional",
            "the chassis can translate in any direction and rotate, independently and at any instant, without reorienting a wheel",
        ),
        (2, 0) => (
            "differential-drive (unicycle) type",
            "the chassis moves along its heading and turns about points on the fixed wheels' common axle; it cannot move sideways (nonholonomic), but can reach any pose by manoeuvring",
        ),
        (2, 1) => (
            "omni-steer type",
            "at any instant the chassis can move in a two-dimensional set of twists; steering the wheel turns that set, so every direction is reachable after steering",
        ),
        (1, 1) => (
            "car-like type",
            "at any instant the chassis can only rotate about one centre, on the fixed wheels' axle; steering moves that centre along the axle (parallel parking needs manoeuvres)",
        ),
        (1, 2) => (
            "two-steer type",
            "at any instant the chassis can only rotate about one centre; steering places that centre anywhere in the plane, so it can translate in any direction after steering",
        ),
        (1, 0) => (
            "line only (degenerate)",
            "the fixed wheels allow motion along a line only (straight ahead and back); turning needs the wheels to slip sideways: a skid-steer vehicle, whose motion these rolling constraints cannot describe",
        ),
        (0, _) => (
            "immobile",
            "the wheels' constraints leave no chassis motion without slip",
        ),
        _ => (
            "unclassified",
            "a combination outside Campion et al.'s five types",
        ),
    };
    (format!("({dm},{ds}) {name}"), words.to_string())
}

fn mobility(ctx: &Ctx, notes: &mut Vec<String>) -> Mobility {
    let body = ctx.layout.body.len();
    let mut groups = Vec::new();
    for g in &ctx.groups {
        let rs: Vec<DMatrix<f64>> = ctx.samples.iter().map(|q| restricting(ctx, g, q)).collect();
        let r = rs.iter().map(rank_abs).max().unwrap_or(0);
        let kind = if r == 0 {
            WheelKind::Unrestricting
        } else {
            let p0 = linalg::row_space_projector(&rs[0]);
            let same = rs.iter().all(|m| {
                rank_abs(m) == r
                    && (linalg::row_space_projector(m) - &p0).abs().max() < linalg::STRUCT_TOL
            });
            if same {
                WheelKind::Fixed
            } else {
                WheelKind::Steerable
            }
        };
        groups.push(WheelGroup {
            wheels: ctx.group_wheels(g),
            kind,
            restricting_rank: r,
        });
    }
    let fixed: Vec<&Group> = ctx
        .groups
        .iter()
        .zip(&groups)
        .filter(|(_, w)| w.kind == WheelKind::Fixed)
        .map(|(g, _)| g)
        .collect();
    let steer: Vec<&Group> = ctx
        .groups
        .iter()
        .zip(&groups)
        .filter(|(_, w)| w.kind == WheelKind::Steerable)
        .map(|(g, _)| g)
        .collect();
    let q0 = &ctx.samples[0];
    let rf_mat = stack(
        &fixed
            .iter()
            .map(|g| restricting(ctx, g, q0))
            .collect::<Vec<_>>(),
        body,
    );
    let rank_f = rank_abs(&rf_mat);
    let all = |q: &[f64]| {
        stack(
            &ctx.groups
                .iter()
                .map(|g| restricting(ctx, g, q))
                .collect::<Vec<_>>(),
            body,
        )
    };
    let total = ctx
        .samples
        .iter()
        .map(|q| rank_abs(&all(q)))
        .max()
        .unwrap_or(0);
    let extra = total - rank_f;
    let delta_s = if rank_f >= 2 {
        0
    } else {
        extra.min(2 - rank_f)
    };
    let delta_m = 3usize.saturating_sub(rank_f + delta_s);
    let coordination_required = total > rank_f + delta_s;
    let coordinated = if coordination_required && delta_m > 0 {
        let c = coordinate(ctx, &rf_mat, &steer, &all);
        match &c {
            Some(c) if c.body_mobility == delta_m => {}
            Some(c) => notes.push(format!(
                "the coordinated configuration found allows {}, not δm = {delta_m}",
                count_of(c.body_mobility, "body twist", "body twists")
            )),
            None => {
                notes.push("no coordinated steering configuration was found numerically".into())
            }
        }
        c
    } else {
        None
    };
    let (type_name, mut words) = type_words(delta_m, delta_s);
    if coordination_required {
        let n_steer: usize = steer.iter().map(|g| ctx.group_wheels(g).len()).sum();
        words.push_str(&format!(
            ". With {} and δs = {delta_s}, the steering must be coordinated (every wheel's axle through one instantaneous centre of rotation): at a generic, uncoordinated steering the chassis can make {}; the type is the one at a coordinated configuration",
            count_of(n_steer, "steerable wheel", "steerable wheels"),
            count_of(3 - total, "motion", "motions")
        ));
    }
    Mobility {
        delta_m,
        delta_s,
        delta_maneuver: delta_m + delta_s,
        type_name,
        words,
        rank_fixed: rank_f,
        groups,
        generic_body_mobility: body - total,
        coordination_required,
        coordinated,
    }
}

/// Find steering angles that make every steerable group's restricting rows annihilate one
/// body twist allowed by the fixed wheels.
fn coordinate(
    ctx: &Ctx,
    rf: &DMatrix<f64>,
    steer: &[&Group],
    all: &dyn Fn(&[f64]) -> DMatrix<f64>,
) -> Option<Coordinated> {
    let body = ctx.layout.body.len();
    let free = DMatrix::identity(body, body) - linalg::row_space_projector(rf);
    let mut rng = Rng(0xc00d);
    let mut twist = nalgebra::DVector::from_fn(body, |_, _| rng.range(-1.0, 1.0));
    twist = &free * twist;
    if twist.norm() < 1e-9 {
        return None;
    }
    twist /= twist.norm();
    let mut q = ctx.samples[0].clone();
    let mut joints = Vec::new();
    for g in steer {
        let vars: Vec<usize> = g
            .cols
            .iter()
            .copied()
            .filter(|c| !ctx.wheel_cols.contains(c))
            .filter(|&c| !ctx.robot.joints[ctx.layout.joints[c]].locked())
            .collect();
        let f = |x: &[f64]| {
            let mut qq = q.clone();
            for (k, &c) in vars.iter().enumerate() {
                qq[c] = x[k];
            }
            (restricting(ctx, g, &qq) * &twist).norm_squared()
        };
        // Coarse scan from random starts, then Nelder–Mead.
        let mut best = (vec![0.0; vars.len()], f64::INFINITY);
        for _ in 0..64 {
            let x: Vec<f64> = vars
                .iter()
                .map(|&c| {
                    let (lo, hi) = joint_range(ctx.robot, ctx.layout.joints[c]);
                    rng.range(lo, hi)
                })
                .collect();
            let v = f(&x);
            if v < best.1 {
                best = (x, v);
            }
        }
        let (mut x, _) = linalg::nelder_mead(&f, &best.0, 0.1, 400);
        for (k, &c) in vars.iter().enumerate() {
            x[k] = into_range(ctx.robot, ctx.layout.joints[c], x[k]);
        }
        for (k, &c) in vars.iter().enumerate() {
            q[c] = x[k];
            joints.push((ctx.layout.joint_names[c].clone(), x[k]));
        }
    }
    let body_mobility = body - rank_abs(&all(&q));
    // Back from the scaled twist to the physical one, unit norm.
    let mut v: Vec<f64> = twist
        .iter()
        .zip(&ctx.body_scale)
        .map(|(t, s)| t / s)
        .collect();
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter_mut().for_each(|x| *x /= n);
    Some(Coordinated {
        joints,
        twist: v,
        body_mobility,
    })
}

fn min_max(xs: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    xs.fold(None, |acc, x| match acc {
        None => Some((x, x)),
        Some((a, b)) => Some((a.min(x), b.max(x))),
    })
}

fn sweep(ctx: &Ctx, options: &Options) -> Option<Sweep> {
    let posture = &ctx.layout.posture;
    let first = *posture.first()?;
    let range = options
        .posture_range
        .unwrap_or_else(|| joint_range(ctx.robot, ctx.layout.joints[first]));
    let n = ctx.layout.joints.len();
    let at = |t: f64| {
        let mut q = vec![0.0; n];
        for &c in posture {
            q[c] = t;
        }
        let s = support::support(ctx.robot, &q);
        SweepRow {
            posture: t,
            leg_end_sides: support::polygon_sides(&leg_ends(ctx.robot, &q)),
            contact_sides: s.sides,
            margin_m: s.margin_m,
        }
    };
    let value = |k: usize, of: usize| range.0 + (range.1 - range.0) * k as f64 / of as f64;
    let fine: Vec<SweepRow> = (0..=200).map(|k| at(value(k, 200))).collect();
    Some(Sweep {
        joints: posture
            .iter()
            .map(|&c| ctx.layout.joint_names[c].clone())
            .collect(),
        range,
        rows: (0..=8).map(|k| at(value(k, 8))).collect(),
        leg_end_side_range: min_max(fine.iter().flat_map(|r| r.leg_end_sides.iter().copied())),
        contact_side_range: min_max(fine.iter().flat_map(|r| r.contact_sides.iter().copied())),
        margin_range: min_max(fine.iter().filter_map(|r| r.margin_m)),
    })
}

/// Analyse a robot.
pub fn analyze(robot: &Robot, options: &Options) -> Analysis {
    let ctx = Ctx::new(robot, options);
    let mut notes = Vec::new();
    let counts = counts(&ctx, &mut notes);
    let mobility = if ctx.layout.planar {
        Some(mobility(&ctx, &mut notes))
    } else {
        notes.push("spatial robot: the mobility type (δm, δs) is defined for planar robots; the counts use the spatial constraints with every contact angle 0 (flat ground)".into());
        None
    };
    if mobility.as_ref().is_some_and(|m| m.coordination_required) {
        notes.push("the counts are at generic, uncoordinated steering; at a coordinated configuration the chassis gains motion (δm), and that is where [P | −Q] loses rank: the rank-loss configurations listed are coordinated steerings".into());
    }
    if counts.actuated_off_branches > 0 {
        notes.push(format!("{} off the wheel branches (arms, head, sensors) {} not take part in the rolling constraints", count_of(counts.actuated_off_branches, "actuated joint", "actuated joints"), if counts.actuated_off_branches == 1 { "does" } else { "do" }));
    }
    if robot.wheels.len() + robot.passive_contacts.len() < 3 {
        notes.push(format!("{}: the support polygon needs other contacts (a ball caster, a skid) that are not wheels in this description", count_of(robot.wheels.len(), "wheel", "wheels")));
    }
    let singularities = singular::find(&ctx, counts.constraints);
    let actuation = actuation(&ctx, counts.body_mobility);
    if !actuation.undrivable.is_empty() {
        notes.push(format!(
            "the actuators cannot drive {}: the constraints allow {} with every actuated joint at rest",
            actuation.undrivable_words.join(", "),
            if actuation.undrivable.len() == 1 { "this motion" } else { "these motions" }
        ));
    }
    let n = ctx.layout.joints.len();
    Analysis {
        robot: robot.name.clone(),
        file: robot.file.clone(),
        planar: ctx.layout.planar,
        delta_m: mobility.as_ref().map(|m| m.delta_m),
        delta_s: mobility.as_ref().map(|m| m.delta_s),
        counts,
        actuation,
        mobility,
        singularities,
        support: support::support(robot, &vec![0.0; n]),
        sweep: sweep(&ctx, options),
        controllers: awr_core::Family::ALL
            .iter()
            .map(|&f| ControllerFit {
                family: f.name().to_string(),
                title: f.title().to_string(),
                not_applicable: ctx.model.applicability(f).err().map(|why| why.to_string()),
            })
            .collect(),
        notes,
    }
}
