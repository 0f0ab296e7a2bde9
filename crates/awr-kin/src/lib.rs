//! awr-kin: the twist-based wheel–ground rolling constraints of any articulated wheeled robot
//! (Fu and Krovi, §2), symbolically and numerically.
//!
//! [`ConstraintModel::derive`] runs the derivation on symbolic scalars: `P_i`, `Q_i` per
//! branch as canonical trig polynomials in the joint angles, the named parameters and the
//! contact angles. [`NumericModel`] runs the *same* derivation on `f64` at run time — the
//! interpreted path, for any robot file, no compile step. Planar robots (docs/conventions.md) keep the
//! `c_x, c_y` rows and the `[vx, vy, wz]` body twist (Eq. 15 → 16).
//!
//! ```
//! let robot = awr_model::load(std::path::Path::new("../../robots/roamer.yaml"), &Default::default()).unwrap();
//! let model = awr_kin::ConstraintModel::derive(&robot).unwrap();
//! assert_eq!(model.layout.rows.len(), 6);
//! assert_eq!(model.layout.joint_names.len(), 9);
//! ```
#![warn(missing_docs)]

mod derive;
pub mod print;
mod scalar;
mod second;
mod structure;
mod transform;

pub use awr_model::geometry::{reference_down, reference_downs};
pub use derive::{BranchMatrices, Inputs, derive_branch};
pub use scalar::Scalar;
pub use second::{gamma_rate_symbol, rate_symbol};
pub use structure::{NotApplicable, StructureBuf, check, generic_config};
pub use transform::Transform;

use awr_model::{Robot, Value};
use awr_sym::{Expr, Symbol};
use nalgebra::DMatrix;
use std::collections::BTreeMap;

/// Rate limit of a revolute or continuous joint whose description gives none (rad/s):
/// every controller step scales its rates to the limits, so a missing `<limit velocity>`
/// must not mean "unbounded". 20 rad/s is 190 rpm, 1 m/s on a 5 cm wheel.
pub const DEFAULT_RATE_LIMIT: f64 = 20.0;
/// The same for a prismatic joint (m/s).
pub const DEFAULT_RATE_LIMIT_PRISMATIC: f64 = 0.5;

/// Body-twist names of spatial robots.
pub const BODY_SPATIAL: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];
/// Body-twist names of planar robots.
pub const BODY_PLANAR: [&str; 3] = ["vx", "vy", "wz"];

/// Errors of the derivation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinError {
    /// A branch's symbolic expansion grew past the engine's limit.
    #[error("branch `{0}`: the symbolic expansion grew past {max} terms; the chain is too long for symbolic derivation (the numeric path still works)", max = awr_sym::MAX_TERMS)]
    Overflow(String),
}

impl KinError {
    /// The diagnostic of this error for the description file `file`.
    pub fn diagnostic(&self, file: &str) -> awr_model::Diagnostic {
        match self {
            KinError::Overflow(b) => awr_model::Diagnostic::error(
                file,
                None,
                &format!("branch `{b}`"),
                &format!(
                    "the symbolic expansion grew past {} terms",
                    awr_sym::MAX_TERMS
                ),
            )
            .with_help(
                "the chain is too long for symbolic derivation; the numeric path still works",
            ),
        }
    }
}

/// One constraint row of a wheel, from the contact-frame components `[x, y, z]` of the
/// contact point's velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RowSpec {
    /// Component `0 = c_x`, `1 = c_y`, `2 = c_z`.
    Axis(usize),
    /// A Swedish wheel's roller axis `a = cos α · c_x + sin α · c_y`.
    Roller {
        /// `cos α`.
        cos: f64,
        /// `sin α`.
        sin: f64,
    },
}

impl RowSpec {
    /// The row from the contact-frame rows `x, y, z` of a matrix column.
    pub fn combine<S: Scalar>(&self, xyz: [&S; 3]) -> S {
        match *self {
            RowSpec::Axis(r) => xyz[r].clone(),
            RowSpec::Roller { cos, sin } => xyz[0]
                .mul(&S::constant(cos))
                .add(&xyz[1].mul(&S::constant(sin))),
        }
    }
    /// Row-name suffix (`x`, `y`, `z`, `a`).
    pub fn suffix(&self) -> &'static str {
        match *self {
            RowSpec::Axis(r) => ["x", "y", "z"][r],
            RowSpec::Roller { .. } => "a",
        }
    }
}

/// Names and shapes of the assembled system `P V_B = Q q̇` (docs/conventions.md).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Planar robot: body `[vx, vy, wz]`, no `c_z` rows.
    pub planar: bool,
    /// Body-twist component names.
    pub body: Vec<String>,
    /// Row names, `wheel.x`, `wheel.y` (, `wheel.z`) — `wheel.a` (, `wheel.z`) for Swedish
    /// wheels — wheel by wheel.
    pub rows: Vec<String>,
    /// Assembled joints (columns of `Q`) as joint indices.
    pub joints: Vec<usize>,
    /// Their names.
    pub joint_names: Vec<String>,
    /// Per branch: column positions (into `joints`) of its movable joints, chain order.
    pub branch_cols: Vec<Vec<usize>>,
    /// Per branch (= per wheel): its wheel's kind.
    pub wheel_kinds: Vec<awr_core::WheelKind>,
    /// Per branch: the rows its wheel keeps, as combinations of `[c_x, c_y, c_z]`.
    pub row_specs: Vec<Vec<RowSpec>>,
    /// Per branch: its row positions in the assembled system.
    pub branch_rows: Vec<Vec<usize>>,
    /// Body columns kept from the spatial six.
    pub col_sel: Vec<usize>,
    /// Posture joints as column positions (those on a branch), description order.
    pub posture: Vec<usize>,
    /// Joint-rate limit per column ([`DEFAULT_RATE_LIMIT`] where the description gives
    /// none).
    pub rate_limits: Vec<f64>,
    /// Lower position limit per column (`-∞` for a continuous joint or none given).
    pub lower_limits: Vec<f64>,
    /// Upper position limit per column (`+∞` for a continuous joint or none given).
    pub upper_limits: Vec<f64>,
    /// Whether each column is driven by an actuator (a URDF transmission or YAML
    /// `actuated:`).
    pub actuated: Vec<bool>,
    /// A spatial robot's columns by role for the spatial rover step (wheels, steering,
    /// passive suspension, the differential); `None` for a planar robot.
    pub suspension: Option<awr_model::suspension::RoverColumns>,
}

impl Layout {
    /// The controllers' view without families: groups of coupled branches, posture joints,
    /// rate limits (see [`StructureBuf::with_families`]).
    pub fn structure(&self) -> StructureBuf {
        StructureBuf::new(
            self.planar,
            self.wheel_kinds.clone(),
            &self.branch_rows,
            &self.branch_cols,
            self.posture.clone(),
            self.rate_limits.clone(),
        )
        .with_joints(
            self.lower_limits.clone(),
            self.upper_limits.clone(),
            self.actuated.clone(),
        )
        .with_names(self.joint_names.clone())
    }

    /// The layout of a robot.
    pub fn new(robot: &Robot) -> Layout {
        let planar = robot.is_planar();
        let (col_sel, body): (Vec<usize>, Vec<&str>) = if planar {
            (vec![0, 1, 5], BODY_PLANAR.to_vec())
        } else {
            ((0..6).collect(), BODY_SPATIAL.to_vec())
        };
        let joints = robot.assembled_joints();
        let mut rows = Vec::new();
        let (mut wheel_kinds, mut row_specs, mut branch_rows) =
            (Vec::new(), Vec::new(), Vec::new());
        for b in &robot.branches {
            let wheel = &robot.wheels[b.wheel];
            let w = &robot.joints[wheel.joint].name;
            let (kind, mut specs) = match &wheel.kind {
                awr_model::WheelKind::Swedish { roller } => {
                    let (sin, cos) = robot.value(roller).sin_cos();
                    (
                        awr_core::WheelKind::Swedish,
                        vec![RowSpec::Roller { cos, sin }],
                    )
                }
                _ => (
                    awr_core::WheelKind::Conventional,
                    vec![RowSpec::Axis(0), RowSpec::Axis(1)],
                ),
            };
            if !planar {
                specs.push(RowSpec::Axis(2));
            }
            branch_rows.push((rows.len()..rows.len() + specs.len()).collect());
            rows.extend(specs.iter().map(|r| format!("{w}.{}", r.suffix())));
            wheel_kinds.push(kind);
            row_specs.push(specs);
        }
        let branch_cols = robot
            .branches
            .iter()
            .map(|b| {
                robot
                    .movable_joints(b)
                    .iter()
                    .map(|j| joints.iter().position(|x| x == j).expect("assembled"))
                    .collect()
            })
            .collect();
        let posture = robot
            .posture_joints
            .iter()
            .filter_map(|j| joints.iter().position(|x| x == j))
            .collect();
        let rate_limits = joints
            .iter()
            .map(|&j| {
                let v = robot.joints[j].limits.velocity;
                if v.is_finite() && v > 0.0 {
                    v
                } else if robot.joints[j].kind == awr_model::JointKind::Prismatic {
                    DEFAULT_RATE_LIMIT_PRISMATIC
                } else {
                    DEFAULT_RATE_LIMIT
                }
            })
            .collect();
        // Position limits of revolute and prismatic joints (a continuous joint turns freely
        // whatever its description says).
        let limit = |j: usize, upper: bool| {
            let jt = &robot.joints[j];
            let v = if upper {
                jt.limits.upper
            } else {
                jt.limits.lower
            };
            let bounded = matches!(
                jt.kind,
                awr_model::JointKind::Revolute | awr_model::JointKind::Prismatic
            );
            match (bounded && !v.is_nan(), upper) {
                (true, _) => v,
                (false, true) => f64::INFINITY,
                (false, false) => f64::NEG_INFINITY,
            }
        };
        Layout {
            suspension: (!planar).then(|| awr_model::suspension::rover_columns(robot)),
            lower_limits: joints.iter().map(|&j| limit(j, false)).collect(),
            upper_limits: joints.iter().map(|&j| limit(j, true)).collect(),
            actuated: joints.iter().map(|&j| robot.joints[j].actuated).collect(),
            posture,
            rate_limits,
            planar,
            body: body.iter().map(|s| s.to_string()).collect(),
            rows,
            joint_names: joints
                .iter()
                .map(|&j| robot.joints[j].name.clone())
                .collect(),
            joints,
            branch_cols,
            wheel_kinds,
            row_specs,
            branch_rows,
            col_sel,
        }
    }
}

/// The symbol of a wheel's contact angle (kind [`awr_sym::Kind::Contact`], named
/// `gamma_<wheel joint>`; a parameter or joint of the same name is a different symbol).
pub fn gamma_symbol(robot: &Robot, wheel: usize) -> Symbol {
    Symbol::contact(&format!(
        "gamma_{}",
        robot.joints[robot.wheels[wheel].joint].name
    ))
}

/// One branch, symbolic, reduced to the layout's rows and columns.
#[derive(Debug, Clone)]
pub struct BranchModel {
    /// Branch name.
    pub name: String,
    /// Wheel joint name.
    pub wheel: String,
    /// `P_i` rows × body columns.
    pub p: Vec<Vec<Expr>>,
    /// `Q_i` rows × branch movable joints.
    pub q: Vec<Vec<Expr>>,
    /// The branch's movable joint names (columns of `q`).
    pub joints: Vec<String>,
    /// Compact labels of the branch's angle symbols, in chain order (`0`, `1`, `2`, …).
    pub labels: BTreeMap<Symbol, String>,
}

/// The symbolic constraint model of a robot.
#[derive(Debug, Clone)]
pub struct ConstraintModel {
    /// Robot name.
    pub robot: String,
    /// Rows, columns, names.
    pub layout: Layout,
    /// Per-branch symbolic matrices.
    pub branches: Vec<BranchModel>,
    /// Named parameters and their default values.
    pub params: Vec<(Symbol, f64)>,
    /// Symbols of the assembled joints.
    pub joint_symbols: Vec<Symbol>,
    /// Contact-angle symbols per wheel (spatial robots; empty for planar ones, γ ≡ 0).
    pub gamma_symbols: Vec<Symbol>,
}

fn value_expr(v: &Value) -> Expr {
    match v {
        Value::Const(c) => Expr::constant(*c),
        Value::Param { name, scale } => Expr::symbol(&Symbol::param(name)).scale(*scale),
    }
}

fn angle_labels(
    robot: &Robot,
    branch: &awr_model::Branch,
    exprs: &[&Expr],
) -> BTreeMap<Symbol, String> {
    // Candidate angle symbols in chain order: parameters in each joint's origin and post
    // rotations, then the joint's own coordinate.
    let mut order: Vec<Symbol> = Vec::new();
    for &j in &branch.joints {
        let joint = &robot.joints[j];
        for e in joint.origin.iter().chain(&joint.post) {
            let angle = match e {
                awr_model::Elementary::RotX(v)
                | awr_model::Elementary::RotY(v)
                | awr_model::Elementary::RotZ(v) => v.param(),
                awr_model::Elementary::Translate(_) => None,
            };
            order.extend(angle.map(Symbol::param));
        }
        if joint.kind.is_rotational() {
            order.push(Symbol::joint(&joint.name));
        }
    }
    let mut used: Vec<Symbol> = Vec::new();
    for e in exprs {
        if let Some(p) = e.as_poly() {
            for (_, t, _) in p.terms() {
                if let awr_sym::Trig::Cos(a) | awr_sym::Trig::Sin(a) = t {
                    used.extend(a.iter().map(|(s, _)| s.clone()));
                }
            }
        }
    }
    let mut labels = BTreeMap::new();
    for s in order {
        if used.contains(&s) && !labels.contains_key(&s) && labels.len() < 10 {
            let n = labels.len().to_string();
            labels.insert(s, n);
        }
    }
    // The contact angle (spatial robots) prints as `sγ`, `cγ`.
    let gamma = gamma_symbol(robot, branch.wheel);
    if used.contains(&gamma) {
        labels.insert(gamma, "γ".to_string());
    }
    labels
}

impl ConstraintModel {
    /// Display names that tell apart symbols of different kinds sharing a name (a
    /// parameter `hip_1` beside the joint `hip_1`): the joint keeps its name, a parameter
    /// gets a prime (`hip_1'`), a contact angle two (`gamma_w''`). Empty when all names are
    /// distinct, which is every ordinary description.
    pub fn display_names(&self) -> BTreeMap<Symbol, String> {
        let all: Vec<&Symbol> = self
            .joint_symbols
            .iter()
            .chain(self.params.iter().map(|(s, _)| s))
            .chain(&self.gamma_symbols)
            .collect();
        let mut out = BTreeMap::new();
        for s in &all {
            let shared = all
                .iter()
                .any(|o| o.name() == s.name() && o.kind() != s.kind());
            let primes = match s.kind() {
                awr_sym::Kind::Param => "'",
                awr_sym::Kind::Contact => "''",
                _ => "",
            };
            if shared && !primes.is_empty() {
                out.insert((*s).clone(), format!("{}{primes}", s.name()));
            }
        }
        out
    }

    /// Derive the symbolic model.
    pub fn derive(robot: &Robot) -> Result<ConstraintModel, KinError> {
        let layout = Layout::new(robot);
        let q = |j: usize| Expr::symbol(&Symbol::joint(&robot.joints[j].name));
        let gamma = |w: usize| {
            if layout.planar {
                Expr::zero()
            } else {
                Expr::symbol(&gamma_symbol(robot, w))
            }
        };
        let down = reference_downs(robot);
        let inputs = Inputs {
            q: &q,
            gamma: &gamma,
            value: &value_expr,
            down: &down,
        };
        let mut branches = Vec::new();
        for (bi, b) in robot.branches.iter().enumerate() {
            let m = derive_branch(robot, b, &inputs);
            let specs = &layout.row_specs[bi];
            let p: Vec<Vec<Expr>> = specs
                .iter()
                .map(|r| {
                    layout
                        .col_sel
                        .iter()
                        .map(|&c| r.combine([&m.p[0][c], &m.p[1][c], &m.p[2][c]]))
                        .collect()
                })
                .collect();
            let qm: Vec<Vec<Expr>> = specs
                .iter()
                .map(|r| {
                    m.q.iter()
                        .map(|col| r.combine([&col[0], &col[1], &col[2]]))
                        .collect()
                })
                .collect();
            if p.iter().chain(&qm).flatten().any(Expr::is_overflow) {
                return Err(KinError::Overflow(b.name.clone()));
            }
            let all: Vec<&Expr> = p.iter().chain(&qm).flatten().collect();
            branches.push(BranchModel {
                name: b.name.clone(),
                wheel: robot.joints[robot.wheels[b.wheel].joint].name.clone(),
                labels: angle_labels(robot, b, &all),
                joints: robot
                    .movable_joints(b)
                    .iter()
                    .map(|&j| robot.joints[j].name.clone())
                    .collect(),
                p,
                q: qm,
            });
        }
        Ok(ConstraintModel {
            robot: robot.name.clone(),
            params: robot
                .params
                .iter()
                .map(|p| (Symbol::param(&p.name), p.value))
                .collect(),
            joint_symbols: layout
                .joints
                .iter()
                .map(|&j| Symbol::joint(&robot.joints[j].name))
                .collect(),
            gamma_symbols: if layout.planar {
                Vec::new()
            } else {
                (0..robot.wheels.len())
                    .map(|w| gamma_symbol(robot, w))
                    .collect()
            },
            layout,
            branches,
        })
    }

    /// The controllers' view: groups, posture joints, rate limits, and the families that
    /// apply (decided at the generic configuration, as for [`NumericModel`]).
    pub fn structure(&self) -> StructureBuf {
        let gamma = vec![0.1; self.gamma_symbols.len()];
        self.layout
            .structure()
            .with_families(&|q: &[f64]| self.eval_unchecked(q, &gamma))
    }

    /// Why a controller family does not apply, if it does not.
    pub fn applicability(&self, family: awr_core::Family) -> Result<(), NotApplicable> {
        let s = self.structure();
        check(
            &s,
            family,
            self.layout.rows.len(),
            self.generic_q().as_slice(),
        )
    }

    fn generic_q(&self) -> DMatrix<f64> {
        let q0 = generic_config(self.layout.joints.len());
        self.eval_unchecked(&q0, &vec![0.1; self.gamma_symbols.len()])
            .1
    }

    /// The assembled `P` (rows × body).
    pub fn p(&self) -> Vec<Vec<Expr>> {
        self.branches
            .iter()
            .flat_map(|b| b.p.iter().cloned())
            .collect()
    }

    /// The assembled `Q` (rows × joints), block structure with shared joints once.
    pub fn q(&self) -> Vec<Vec<Expr>> {
        let n = self.layout.joints.len();
        let mut out = Vec::new();
        for (b, cols) in self.branches.iter().zip(&self.layout.branch_cols) {
            for row in &b.q {
                let mut full = vec![Expr::zero(); n];
                for (e, &c) in row.iter().zip(cols) {
                    full[c] = e.clone();
                }
                out.push(full);
            }
        }
        out
    }

    /// Evaluate at joint values `q` (assembled order) and contact angles `gamma` (per wheel;
    /// ignored for planar robots), with the parameters' default values.
    ///
    /// # Errors
    ///
    /// [`awr_core::DimError`] if `q` does not have one value per assembled joint, or (for a
    /// spatial robot) `gamma` one per wheel: the lengths rule of
    /// [`awr_core::ConstraintSystem::eval_into`].
    pub fn eval(
        &self,
        q: &[f64],
        gamma: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), awr_core::DimError> {
        check_inputs(
            q,
            gamma,
            self.layout.joints.len(),
            self.gamma_symbols.len(),
            self.layout.planar,
        )?;
        Ok(self.eval_unchecked(q, gamma))
    }

    /// [`Self::eval`] with lengths the caller made right.
    fn eval_unchecked(&self, q: &[f64], gamma: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let mut env: BTreeMap<Symbol, f64> = self.params.iter().cloned().collect();
        env.extend(self.joint_symbols.iter().cloned().zip(q.iter().copied()));
        env.extend(
            self.gamma_symbols
                .iter()
                .cloned()
                .zip(gamma.iter().copied()),
        );
        let look = |s: &Symbol| env.get(s).copied().unwrap_or(f64::NAN);
        let to = |m: Vec<Vec<Expr>>, cols: usize| {
            DMatrix::from_fn(m.len(), cols, |i, j| m[i][j].eval(&look))
        };
        (
            to(self.p(), self.layout.body.len()),
            to(self.q(), self.layout.joints.len()),
        )
    }
}

/// The interpreted numeric path: the same derivation on `f64`, at run time.
#[derive(Debug, Clone)]
pub struct NumericModel<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Rows, columns, names.
    pub layout: Layout,
    /// Groups, posture joints, rate limits and the controller families that apply.
    pub structure: StructureBuf,
    /// Per wheel, the reference contact direction (cached: it needs the robot's frames).
    down: Vec<[f64; 3]>,
}

impl<'a> NumericModel<'a> {
    /// Prepare the numeric model of a robot (and decide which controller families apply,
    /// at a generic configuration).
    pub fn new(robot: &'a Robot) -> Self {
        let layout = Layout::new(robot);
        let mut m = NumericModel {
            robot,
            structure: layout.structure(),
            layout,
            down: reference_downs(robot),
        };
        let gamma = vec![0.1; robot.wheels.len()];
        m.structure = m
            .structure
            .clone()
            .with_families(&|q: &[f64]| m.matrices_unchecked(q, &gamma));
        m
    }

    /// Why a controller family does not apply to this robot, if it does not.
    pub fn applicability(&self, family: awr_core::Family) -> Result<(), NotApplicable> {
        let (_, q) = self.matrices_unchecked(
            &generic_config(self.layout.joints.len()),
            &vec![0.1; self.robot.wheels.len()],
        );
        check(
            &self.structure,
            family,
            self.layout.rows.len(),
            q.as_slice(),
        )
    }

    /// `P` and `Q` at joint values `q` (assembled order) and contact angles `gamma` (per
    /// wheel; ignored for planar robots).
    ///
    /// # Errors
    ///
    /// [`awr_core::DimError`] if `q` does not have one value per assembled joint, or (for a
    /// spatial robot) `gamma` one per wheel, as [`awr_core::ConstraintSystem::eval_into`].
    pub fn matrices(
        &self,
        q: &[f64],
        gamma: &[f64],
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), awr_core::DimError> {
        check_inputs(
            q,
            gamma,
            self.layout.joints.len(),
            self.robot.wheels.len(),
            self.layout.planar,
        )?;
        Ok(self.matrices_unchecked(q, gamma))
    }

    /// [`Self::matrices`] with lengths the caller made right.
    fn matrices_unchecked(&self, q: &[f64], gamma: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
        let robot = self.robot;
        let pos: BTreeMap<usize, usize> = self
            .layout
            .joints
            .iter()
            .enumerate()
            .map(|(i, &j)| (j, i))
            .collect();
        // Joints outside the assembled set (none move a wheel) stay at 0.
        let qf = |j: usize| pos.get(&j).map_or(0.0, |&i| q[i]);
        let planar = self.layout.planar;
        let gf = |w: usize| if planar { 0.0 } else { gamma[w] };
        let vf = |v: &Value| robot.value(v);
        let inputs = Inputs {
            q: &qf,
            gamma: &gf,
            value: &vf,
            down: &self.down,
        };
        self.assemble(&inputs, |x| x)
    }

    /// `P` and `Q` assembled from every branch's derivation over the scalar `S` (rows by
    /// the layout's row specs, columns by its selection), each entry read by `read`: the
    /// value itself (`f64`), or a dual number's derivative (`second.rs`).
    pub(crate) fn assemble<S: Scalar>(
        &self,
        inputs: &Inputs<'_, S>,
        read: impl Fn(S) -> f64,
    ) -> (DMatrix<f64>, DMatrix<f64>) {
        let robot = self.robot;
        let nr = self.layout.rows.len();
        let mut p = DMatrix::zeros(nr, self.layout.body.len());
        let mut qm = DMatrix::zeros(nr, self.layout.joints.len());
        for (bi, b) in robot.branches.iter().enumerate() {
            let m = derive_branch(robot, b, inputs);
            let rows = self.layout.row_specs[bi]
                .iter()
                .zip(&self.layout.branch_rows[bi]);
            for (spec, &row) in rows {
                for (ci, &c) in self.layout.col_sel.iter().enumerate() {
                    p[(row, ci)] = read(spec.combine([&m.p[0][c], &m.p[1][c], &m.p[2][c]]));
                }
                for (col, &c) in m.q.iter().zip(&self.layout.branch_cols[bi]) {
                    qm[(row, c)] = read(spec.combine([&col[0], &col[1], &col[2]]));
                }
            }
        }
        (p, qm)
    }
}

impl awr_core::ConstraintSystem for NumericModel<'_> {
    fn name(&self) -> &str {
        &self.robot.name
    }
    fn planar(&self) -> bool {
        self.layout.planar
    }
    fn dims(&self) -> awr_core::Dims {
        awr_core::Dims {
            rows: self.layout.rows.len(),
            body: self.layout.body.len(),
            joints: self.layout.joints.len(),
            wheels: self.robot.wheels.len(),
        }
    }
    fn body_name(&self, i: usize) -> &str {
        self.layout.body.get(i).map_or("", String::as_str)
    }
    fn row_name(&self, i: usize) -> &str {
        self.layout.rows.get(i).map_or("", String::as_str)
    }
    fn joint_name(&self, i: usize) -> &str {
        self.layout.joint_names.get(i).map_or("", String::as_str)
    }
    fn wheel_name(&self, i: usize) -> &str {
        self.robot
            .wheels
            .get(i)
            .map_or("", |w| self.robot.joints[w.joint].name.as_str())
    }
    fn structure(&self) -> awr_core::Structure<'_> {
        self.structure.view()
    }
    fn eval_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        p: &mut [f64],
        qm: &mut [f64],
    ) -> Result<(), awr_core::DimError> {
        let d = self.dims();
        check_inputs(q, gamma, d.joints, d.wheels, self.layout.planar)?;
        awr_core::check_len("p", p.len(), d.rows * d.body)?;
        awr_core::check_len("qm", qm.len(), d.rows * d.joints)?;
        let (pm, qmm) = self.matrices_unchecked(q, gamma);
        p.copy_from_slice(pm.as_slice());
        qm.copy_from_slice(qmm.as_slice());
        Ok(())
    }
    fn eval_dot_into(
        &self,
        q: &[f64],
        gamma: &[f64],
        qdot: &[f64],
        gamma_dot: &[f64],
        pdot: &mut [f64],
        qmdot: &mut [f64],
    ) -> Result<(), awr_core::DimError> {
        let d = self.dims();
        let (pd, qd) = self.matrices_dot(q, gamma, qdot, gamma_dot)?;
        awr_core::check_len("pdot", pdot.len(), d.rows * d.body)?;
        awr_core::check_len("qmdot", qmdot.len(), d.rows * d.joints)?;
        pdot.copy_from_slice(pd.as_slice());
        qmdot.copy_from_slice(qd.as_slice());
        Ok(())
    }
}

/// The lengths rule of every evaluation: one joint value per assembled joint, and for a
/// spatial robot one contact angle per wheel (a planar robot ignores `gamma`).
fn check_inputs(
    q: &[f64],
    gamma: &[f64],
    joints: usize,
    wheels: usize,
    planar: bool,
) -> Result<(), awr_core::DimError> {
    awr_core::check_len("q", q.len(), joints)?;
    if !planar {
        awr_core::check_len("gamma", gamma.len(), wheels)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use awr_core::{ConstraintSystem, DimError};

    fn robot(file: &str) -> Robot {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../robots");
        awr_model::load(&path.join(file), &Default::default()).unwrap()
    }

    #[test]
    fn every_evaluation_refuses_wrong_lengths_alike() {
        // A planar robot (gamma ignored) and a spatial one (gamma checked).
        for (file, planar) in [("roamer.yaml", true), ("rocker_bogie.urdf", false)] {
            let r = robot(file);
            let num = NumericModel::new(&r);
            let sym = ConstraintModel::derive(&r).unwrap();
            let d = num.dims();
            assert_eq!(num.layout.planar, planar);
            let (q, g) = (vec![0.2; d.joints], vec![0.1; d.wheels]);
            let short_q = DimError {
                argument: "q",
                expected: d.joints,
                got: d.joints - 1,
            };
            assert_eq!(num.matrices(&q[1..], &g).unwrap_err(), short_q, "{file}");
            assert_eq!(sym.eval(&q[1..], &g).unwrap_err(), short_q, "{file}");
            let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
            assert_eq!(num.eval_into(&q[1..], &g, &mut p, &mut qm), Err(short_q));
            let no_gamma = (num.matrices(&q, &[]), sym.eval(&q, &[]));
            if planar {
                // Planar robots ignore gamma, whatever its length.
                assert!(no_gamma.0.is_ok() && no_gamma.1.is_ok(), "{file}");
            } else {
                let e = DimError {
                    argument: "gamma",
                    expected: d.wheels,
                    got: 0,
                };
                assert_eq!(no_gamma.0.unwrap_err(), e, "{file}");
                assert_eq!(no_gamma.1.unwrap_err(), e, "{file}");
                assert_eq!(num.eval_into(&q, &[], &mut p, &mut qm), Err(e));
            }
            // Right lengths: the three agree.
            let (pn, qn) = num.matrices(&q, &g).unwrap();
            let (ps, qs) = sym.eval(&q, &g).unwrap();
            num.eval_into(&q, &g, &mut p, &mut qm).unwrap();
            assert!(
                (&pn - &ps).amax() < 1e-12 && (&qn - &qs).amax() < 1e-12,
                "{file}"
            );
            assert_eq!((pn.as_slice(), qn.as_slice()), (&p[..], &qm[..]));
        }
    }
}
