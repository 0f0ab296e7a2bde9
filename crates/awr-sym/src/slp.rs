//! Straight-line programs for code generation: from a set of output expressions, a list
//! of single-assignment instructions with common subexpressions shared (value numbering),
//! each symbol's `sin_cos` computed once, angle sums built by the angle-addition identity
//! from shared prefixes (cheaper than a `sin_cos` call: 4 mul + 2 add), constants folded,
//! structural zeros never computed, dead instructions removed, and the operation counts.

use crate::expr::{Expr, View};
use crate::poly::{Angle, Monomial, Poly, Trig, ZERO_TOL};
use crate::symbol::Symbol;
use std::collections::HashMap;

/// An operand: a previous instruction's value, an input, or a constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Operand {
    /// Value of instruction `i`.
    Var(usize),
    /// Input `i` (index into [`Program::inputs`]).
    Input(usize),
    /// A constant.
    Const(f64),
}

/// One instruction.
#[derive(Debug, Clone, PartialEq)]
pub enum Op {
    /// `a + b`
    Add(Operand, Operand),
    /// `a - b`
    Sub(Operand, Operand),
    /// `a * b`
    Mul(Operand, Operand),
    /// `a / b`
    Div(Operand, Operand),
    /// `-a`
    Neg(Operand),
    /// `sqrt(a)`
    Sqrt(Operand),
    /// `sin(a)`; paired with a `Cos` of the same operand it is one `sin_cos`.
    Sin(Operand),
    /// `cos(a)`
    Cos(Operand),
}

/// An instruction with a readable name (`s_hip_1`, `c_hip_1_steer_1`, `l0_l1`, `t7`).
#[derive(Debug, Clone, PartialEq)]
pub struct Inst {
    /// Variable name (a valid Rust identifier, unique in the program).
    pub name: String,
    /// The operation.
    pub op: Op,
}

/// Operation counts of a program.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions (negations included).
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// Sine/cosine evaluations (a `sin_cos` pair counts once).
    pub sin_cos: usize,
}

impl std::fmt::Display for OpCounts {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} sqrt, {} sin_cos",
            self.add, self.mul, self.div, self.sqrt, self.sin_cos
        )
    }
}

/// A straight-line program.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    /// Input symbols, in the order given to [`Program::build`].
    pub inputs: Vec<Symbol>,
    /// Instructions in order.
    pub insts: Vec<Inst>,
    /// One operand per output expression (`Const(0.0)` for structural zeros).
    pub outputs: Vec<Operand>,
}

#[derive(PartialEq, Eq, Hash, Clone)]
enum OKey {
    V(usize),
    I(usize),
    C(u64),
}

fn okey(o: Operand) -> OKey {
    match o {
        Operand::Var(i) => OKey::V(i),
        Operand::Input(i) => OKey::I(i),
        Operand::Const(c) => OKey::C(c.to_bits()),
    }
}

#[derive(PartialEq, Eq, Hash)]
struct InstKey(u8, OKey, OKey);

/// Why a program could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SlpError {
    /// An output uses a symbol that is not an input.
    #[error("expression uses symbol `{0}`, which is not an input of the program")]
    UnknownSymbol(String),
    /// An output overflowed during expansion.
    #[error("an expression grew past the engine's expansion limit")]
    Overflow,
}

struct Builder {
    inputs: Vec<Symbol>,
    index: HashMap<Symbol, usize>,
    insts: Vec<Inst>,
    memo: HashMap<InstKey, usize>,
    trig_memo: HashMap<Angle, (Operand, Operand)>,
    mono_memo: HashMap<Monomial, Operand>,
    expr_memo: HashMap<Expr, Operand>,
    names: HashMap<String, usize>,
    /// Angles the outputs use: a split that lands on one of them is shared.
    needed: std::collections::HashSet<Angle>,
    /// Evaluate polynomials in product form (see [`Program::build_factored`]).
    factored: bool,
}

/// A factor of a product-form term: a parameter, sin/cos of one multiple of one symbol, or
/// sin/cos of a whole angle combination longer than [`MAX_EXPANDED`] symbols.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Debug)]
pub(crate) enum Atom {
    P(Symbol),
    S(Symbol, i32),
    C(Symbol, i32),
    /// `sin` (`true`) or `cos` of an angle combination, computed by angle addition.
    T(Angle, bool),
}

/// Longest angle combination the product form expands into single-angle products: the
/// expansion of `sin`/`cos` of `k` symbols has `2^(k−1)` terms, so longer combinations stay
/// one factor, computed by the angle-addition chain (6 operations per symbol, shared
/// prefixes), and the product form stays linear in the chain length. Four symbols (eight
/// products) is where expansion still pays on the reference robots (the rocker-bogie's
/// `γ ± rocker ± bogie ± steer`: 415 add instead of 519 with three).
const MAX_EXPANDED: usize = 4;

/// `sin` (or `cos`) of an angle combination as a sum of products of single-angle factors
/// (`2^(k−1)` terms for `k` symbols: callers expand only up to [`MAX_EXPANDED`]).
fn expand_trig(a: &[(Symbol, i32)], sin: bool) -> Vec<(f64, Vec<Atom>)> {
    match a {
        [] => {
            if sin {
                Vec::new()
            } else {
                vec![(1.0, Vec::new())]
            }
        }
        [(s, n)] => {
            let (k, m) = (n.abs(), if *n < 0 { -1.0 } else { 1.0 });
            if sin {
                vec![(m, vec![Atom::S(s.clone(), k)])]
            } else {
                vec![(1.0, vec![Atom::C(s.clone(), k)])]
            }
        }
        [first, rest @ ..] => {
            let u = expand_trig(std::slice::from_ref(first), true);
            let cu = expand_trig(std::slice::from_ref(first), false);
            let (sr, cr) = (expand_trig(rest, true), expand_trig(rest, false));
            let mul = |x: &[(f64, Vec<Atom>)],
                       y: &[(f64, Vec<Atom>)],
                       sign: f64,
                       out: &mut Vec<(f64, Vec<Atom>)>| {
                for (a, xa) in x {
                    for (b, yb) in y {
                        let mut t = xa.clone();
                        t.extend(yb.iter().cloned());
                        out.push((sign * a * b, t));
                    }
                }
            };
            let mut out = Vec::new();
            if sin {
                // sin(u + R) = sin u cos R + cos u sin R
                mul(&u, &cr, 1.0, &mut out);
                mul(&cu, &sr, 1.0, &mut out);
            } else {
                // cos(u + R) = cos u cos R − sin u sin R
                mul(&cu, &cr, 1.0, &mut out);
                mul(&u, &sr, -1.0, &mut out);
            }
            out
        }
    }
}

fn collect_angles(e: &Expr, out: &mut std::collections::HashSet<Angle>) {
    match &e.view() {
        View::Poly(p) => {
            for (_, t, _) in p.terms() {
                if let Trig::Cos(a) | Trig::Sin(a) = t {
                    out.insert(a.clone());
                }
            }
        }
        View::Add(xs) | View::Mul(xs) => xs.iter().for_each(|x| collect_angles(x, out)),
        View::Div(a, b) => {
            collect_angles(a, out);
            collect_angles(b, out);
        }
        View::Sqrt(a) | View::Sin(a) | View::Cos(a) => collect_angles(a, out),
        View::Overflow => {}
    }
}

/// A label fragment for a symbol: its identifier by the project's one rule.
fn ident(s: &str) -> String {
    crate::ident::snake(s)
}

impl Builder {
    fn name(&mut self, base: String) -> String {
        let n = self.names.entry(base.clone()).or_insert(0);
        *n += 1;
        if *n == 1 { base } else { format!("{base}_{n}") }
    }
    fn emit(&mut self, op: Op, name: Option<String>) -> Operand {
        use Operand::Const as C;
        // Constant folding and identities.
        match op {
            Op::Add(C(a), C(b)) => return C(a + b),
            Op::Sub(C(a), C(b)) => return C(a - b),
            Op::Mul(C(a), C(b)) => return C(a * b),
            Op::Div(C(a), C(b)) => return C(a / b),
            Op::Neg(C(a)) => return C(-a),
            Op::Sqrt(C(a)) => return C(a.sqrt()),
            Op::Sin(C(a)) => return C(a.sin()),
            Op::Cos(C(a)) => return C(a.cos()),
            Op::Add(C(z), x) | Op::Add(x, C(z)) | Op::Sub(x, C(z)) if z == 0.0 => return x,
            Op::Mul(C(o), x) | Op::Mul(x, C(o)) | Op::Div(x, C(o)) if o == 1.0 => return x,
            Op::Mul(C(z), _) | Op::Mul(_, C(z)) if z == 0.0 => return C(0.0),
            Op::Sub(C(0.0), x) => return self.emit(Op::Neg(x), None),
            _ => {}
        }
        let (tag, a, b) = match op {
            Op::Add(a, b) => (0, a, b),
            Op::Sub(a, b) => (1, a, b),
            Op::Mul(a, b) => (2, a, b),
            Op::Div(a, b) => (3, a, b),
            Op::Neg(a) => (4, a, C(0.0)),
            Op::Sqrt(a) => (5, a, C(0.0)),
            Op::Sin(a) => (6, a, C(0.0)),
            Op::Cos(a) => (7, a, C(0.0)),
        };
        // Commutative ops share regardless of operand order.
        let (ka, kb) = (okey(a), okey(b));
        let key = if matches!(tag, 0 | 2) && format!("{:?}", a) > format!("{:?}", b) {
            InstKey(tag, kb, ka)
        } else {
            InstKey(tag, ka, kb)
        };
        if let Some(&i) = self.memo.get(&key) {
            return Operand::Var(i);
        }
        let base = name.unwrap_or_else(|| "t".to_string());
        let name = if base == "t" {
            format!("t{}", self.insts.len())
        } else {
            self.name(base)
        };
        self.insts.push(Inst { name, op });
        let i = self.insts.len() - 1;
        self.memo.insert(key, i);
        Operand::Var(i)
    }
    fn input(&self, s: &Symbol) -> Result<Operand, SlpError> {
        self.index
            .get(s)
            .map(|&i| Operand::Input(i))
            .ok_or_else(|| SlpError::UnknownSymbol(s.name().to_string()))
    }
    /// (sin, cos) of an integer angle combination (not necessarily normalised).
    fn trig(&mut self, a: &Angle) -> Result<(Operand, Operand), SlpError> {
        if let Some(&v) = self.trig_memo.get(a) {
            return Ok(v);
        }
        let label = a
            .iter()
            .map(|(s, n)| match n {
                1 => ident(s.name()),
                -1 => format!("m{}", ident(s.name())),
                n if *n < 0 => format!("m{}{}", -n, ident(s.name())),
                n => format!("{n}{}", ident(s.name())),
            })
            .collect::<Vec<_>>()
            .join("_");
        let v = match a.as_slice() {
            [] => (Operand::Const(0.0), Operand::Const(1.0)),
            [(s, 1)] => {
                let x = self.input(s)?;
                let sn = self.emit(Op::Sin(x), Some(format!("s_{label}")));
                let cs = self.emit(Op::Cos(x), Some(format!("c_{label}")));
                (sn, cs)
            }
            [(s, -1)] => {
                let (sn, cs) = self.trig(&vec![(s.clone(), 1)])?;
                (self.emit(Op::Neg(sn), Some(format!("s_{label}"))), cs)
            }
            _ => {
                // Split off one unit `±s`; prefer a split whose rest is computed anyway.
                let split = |i: usize| {
                    let (sym, k) = a[i].clone();
                    let unit = k.signum();
                    let mut head = a.clone();
                    if k == unit {
                        head.remove(i);
                    } else {
                        head[i].1 = k - unit;
                    }
                    (head, sym, unit)
                };
                let choice = (0..a.len())
                    .map(split)
                    .find(|(h, _, _)| self.trig_memo.contains_key(h) || self.needed.contains(h))
                    .unwrap_or_else(|| split(a.len() - 1));
                let (head, last, unit) = choice;
                let (sa, ca) = self.trig(&head)?;
                let (sb, cb) = self.trig(&vec![(last, unit)])?;
                // sin(A+B) = sA cB + cA sB; cos(A+B) = cA cB - sA sB
                let p1 = self.emit(Op::Mul(sa, cb), None);
                let p2 = self.emit(Op::Mul(ca, sb), None);
                let p3 = self.emit(Op::Mul(ca, cb), None);
                let p4 = self.emit(Op::Mul(sa, sb), None);
                let sn = self.emit(Op::Add(p1, p2), Some(format!("s_{label}")));
                let cs = self.emit(Op::Sub(p3, p4), Some(format!("c_{label}")));
                (sn, cs)
            }
        };
        self.trig_memo.insert(a.clone(), v);
        Ok(v)
    }
    fn mono(&mut self, m: &Monomial) -> Result<Operand, SlpError> {
        if m.is_empty() {
            return Ok(Operand::Const(1.0));
        }
        if let Some(&v) = self.mono_memo.get(m) {
            return Ok(v);
        }
        let mut head = m.clone();
        let (s, n) = head.pop().expect("non-empty");
        let x = self.input(&s)?;
        let v = if head.is_empty() && n == 1 {
            x
        } else {
            let rest = if n > 1 {
                let mut h = head.clone();
                h.push((s.clone(), n - 1));
                h
            } else {
                head
            };
            let r = self.mono(&rest)?;
            let label = m
                .iter()
                .map(|(s, n)| {
                    if *n == 1 {
                        ident(s.name())
                    } else {
                        format!("{}{n}", ident(s.name()))
                    }
                })
                .collect::<Vec<_>>()
                .join("_");
            self.emit(Op::Mul(r, x), Some(label))
        };
        self.mono_memo.insert(m.clone(), v);
        Ok(v)
    }
    fn atom(&mut self, a: &Atom) -> Result<Operand, SlpError> {
        Ok(match a {
            Atom::P(s) => self.input(s)?,
            Atom::S(s, n) => self.trig(&vec![(s.clone(), *n)])?.0,
            Atom::C(s, n) => self.trig(&vec![(s.clone(), *n)])?.1,
            Atom::T(a, true) => self.trig(a)?.0,
            Atom::T(a, false) => self.trig(a)?.1,
        })
    }
    /// Σ cᵢ·(product of atoms), signs folded into adds and subtracts.
    fn sum_of_products(&mut self, terms: &[(Vec<Atom>, f64)]) -> Result<Operand, SlpError> {
        let mut vals: Vec<(Operand, f64)> = Vec::new();
        for (atoms, c) in terms {
            let mut x = Operand::Const(1.0);
            for a in atoms {
                let v = self.atom(a)?;
                x = self.emit(Op::Mul(x, v), None);
            }
            vals.push((x, *c));
        }
        Ok(self.linear_combination(vals))
    }
    /// Greedy multivariate Horner: factor out the atom shared by most terms, recursively.
    fn horner(&mut self, terms: Vec<(Vec<Atom>, f64)>) -> Result<Operand, SlpError> {
        match best_factor(&terms) {
            Some(atom) => {
                let (mut with, mut without) = (Vec::new(), Vec::new());
                for (mut atoms, c) in terms {
                    if let Some(i) = atoms.iter().position(|a| *a == atom) {
                        atoms.remove(i);
                        with.push((atoms, c));
                    } else {
                        without.push((atoms, c));
                    }
                }
                let inner = self.horner(with)?;
                let a = self.atom(&atom)?;
                let prod = self.emit(Op::Mul(a, inner), None);
                if without.is_empty() {
                    Ok(prod)
                } else {
                    let rest = self.horner(without)?;
                    Ok(self.emit(Op::Add(prod, rest), None))
                }
            }
            None => self.sum_of_products(&terms),
        }
    }
    /// A polynomial in product form: every angle combination expanded into products of
    /// single-angle sines and cosines, like terms collected, then Horner-factored.
    fn poly_factored(&mut self, p: &Poly) -> Result<Operand, SlpError> {
        self.horner(product_terms(p))
    }
    fn poly(&mut self, p: &Poly) -> Result<Operand, SlpError> {
        if self.factored {
            return self.poly_factored(p);
        }
        let mut terms: Vec<(Operand, f64)> = Vec::new();
        for (m, t, c) in p.terms() {
            let mv = self.mono(m)?;
            let tv = match t {
                Trig::One => Operand::Const(1.0),
                Trig::Cos(a) => self.trig(a)?.1,
                Trig::Sin(a) => self.trig(a)?.0,
            };
            let x = self.emit(Op::Mul(mv, tv), None);
            terms.push((x, c));
        }
        Ok(self.linear_combination(terms))
    }
    /// `Σ cᵢ xᵢ`: positive terms first so the sum starts without a negation where possible,
    /// signs folded into adds and subtracts, unit coefficients not multiplied.
    fn linear_combination(&mut self, mut terms: Vec<(Operand, f64)>) -> Operand {
        terms.sort_by_key(|t| t.1 < 0.0);
        let mut acc: Option<Operand> = None;
        for (x, c) in terms {
            let mag = c.abs();
            let v = if mag == 1.0 {
                x
            } else {
                self.emit(Op::Mul(Operand::Const(mag), x), None)
            };
            acc = Some(match (acc, c < 0.0) {
                (None, false) => v,
                (None, true) => self.emit(Op::Neg(v), None),
                (Some(a), false) => self.emit(Op::Add(a, v), None),
                (Some(a), true) => self.emit(Op::Sub(a, v), None),
            });
        }
        acc.unwrap_or(Operand::Const(0.0))
    }
    fn expr(&mut self, e: &Expr) -> Result<Operand, SlpError> {
        if let Some(&v) = self.expr_memo.get(e) {
            return Ok(v);
        }
        let v = match &e.view() {
            View::Poly(p) => self.poly(p)?,
            View::Add(xs) => {
                let mut acc = Operand::Const(0.0);
                for x in xs {
                    let v = self.expr(x)?;
                    acc = self.emit(Op::Add(acc, v), None);
                }
                acc
            }
            View::Mul(xs) => {
                let mut acc = Operand::Const(1.0);
                for x in xs {
                    let v = self.expr(x)?;
                    acc = self.emit(Op::Mul(acc, v), None);
                }
                acc
            }
            View::Div(a, b) => {
                let (a, b) = (self.expr(a)?, self.expr(b)?);
                self.emit(Op::Div(a, b), None)
            }
            View::Sqrt(a) => {
                let a = self.expr(a)?;
                self.emit(Op::Sqrt(a), None)
            }
            View::Sin(a) => {
                let a = self.expr(a)?;
                self.emit(Op::Sin(a), None)
            }
            View::Cos(a) => {
                let a = self.expr(a)?;
                self.emit(Op::Cos(a), None)
            }
            View::Overflow => return Err(SlpError::Overflow),
        };
        self.expr_memo.insert(e.clone(), v);
        Ok(v)
    }
}

/// The terms of a polynomial in product form: every angle combination of at most
/// [`MAX_EXPANDED`] symbols expanded into products of single-angle sines and cosines, like
/// terms collected, cancellation residue dropped (a NaN kept). Sorted by atoms.
pub(crate) fn product_terms(p: &Poly) -> Vec<(Vec<Atom>, f64)> {
    let mut acc: std::collections::BTreeMap<Vec<Atom>, f64> = std::collections::BTreeMap::new();
    for (m, t, c) in p.terms() {
        let mut base: Vec<Atom> = Vec::new();
        for (s, n) in m {
            for _ in 0..*n {
                base.push(Atom::P(s.clone()));
            }
        }
        let parts = match t {
            Trig::One => vec![(1.0, Vec::new())],
            Trig::Cos(a) | Trig::Sin(a) if a.len() > MAX_EXPANDED => {
                vec![(1.0, vec![Atom::T(a.clone(), matches!(t, Trig::Sin(_)))])]
            }
            Trig::Cos(a) => expand_trig(a, false),
            Trig::Sin(a) => expand_trig(a, true),
        };
        for (k, atoms) in parts {
            let mut key = base.clone();
            key.extend(atoms);
            key.sort();
            *acc.entry(key).or_insert(0.0) += c * k;
        }
    }
    let top = acc.values().fold(0.0f64, |m, c| m.max(c.abs()));
    acc.into_iter()
        // Cancellation residue goes; a NaN coefficient stays (it must never vanish).
        .filter(|(_, c)| c.is_nan() || c.abs() > ZERO_TOL * top.max(1.0))
        .collect()
}

/// The atom shared by most terms (at least two), ties to the smallest: the greedy
/// multivariate Horner step of the product form.
pub(crate) fn best_factor(terms: &[(Vec<Atom>, f64)]) -> Option<Atom> {
    let mut count: std::collections::BTreeMap<&Atom, usize> = std::collections::BTreeMap::new();
    for (atoms, _) in terms {
        let mut seen: Vec<&Atom> = atoms.iter().collect();
        seen.dedup();
        for a in seen {
            *count.entry(a).or_insert(0) += 1;
        }
    }
    count
        .iter()
        .max_by(|x, y| x.1.cmp(y.1).then(y.0.cmp(x.0)))
        .filter(|(_, n)| **n >= 2)
        .map(|(a, _)| (*a).clone())
}

impl Program {
    /// Build the program computing `outputs` from `inputs`.
    pub fn build(inputs: &[Symbol], outputs: &[Expr]) -> Result<Program, SlpError> {
        Self::build_with(inputs, outputs, false)
    }

    /// Build the program with every polynomial in *product form*: each `cos`/`sin` of an
    /// angle combination expanded by angle addition into products of single-angle sines and
    /// cosines, like terms collected, and the sum factored greedily (multivariate Horner:
    /// the factor shared by most terms first). Cheaper than the default for chains whose
    /// angles do not simply add (spatial robots); the default is cheaper when they do.
    pub fn build_factored(inputs: &[Symbol], outputs: &[Expr]) -> Result<Program, SlpError> {
        Self::build_with(inputs, outputs, true)
    }

    fn build_with(
        inputs: &[Symbol],
        outputs: &[Expr],
        factored: bool,
    ) -> Result<Program, SlpError> {
        let mut b = Builder {
            factored,
            inputs: inputs.to_vec(),
            index: inputs
                .iter()
                .enumerate()
                .map(|(i, s)| (s.clone(), i))
                .collect(),
            insts: Vec::new(),
            memo: HashMap::new(),
            trig_memo: HashMap::new(),
            mono_memo: HashMap::new(),
            expr_memo: HashMap::new(),
            names: inputs.iter().map(|s| (ident(s.name()), 1)).collect(),
            needed: std::collections::HashSet::new(),
        };
        for e in outputs {
            collect_angles(e, &mut b.needed);
        }
        let outs = outputs
            .iter()
            .map(|e| b.expr(e))
            .collect::<Result<Vec<_>, _>>()?;
        let mut p = Program {
            inputs: b.inputs,
            insts: b.insts,
            outputs: outs,
        };
        p.eliminate_dead();
        Ok(p)
    }

    fn eliminate_dead(&mut self) {
        let n = self.insts.len();
        let mut live = vec![false; n];
        let mark = |o: &Operand, live: &mut Vec<bool>| {
            if let Operand::Var(i) = o {
                live[*i] = true;
            }
        };
        for o in &self.outputs {
            mark(o, &mut live);
        }
        for i in (0..n).rev() {
            if !live[i] {
                continue;
            }
            match &self.insts[i].op {
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                    mark(a, &mut live);
                    mark(b, &mut live);
                }
                Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => mark(a, &mut live),
            }
        }
        let mut remap = vec![usize::MAX; n];
        let mut kept = Vec::new();
        for (i, inst) in std::mem::take(&mut self.insts).into_iter().enumerate() {
            if live[i] {
                remap[i] = kept.len();
                kept.push(inst);
            }
        }
        let fix = |o: &mut Operand| {
            if let Operand::Var(i) = o {
                *i = remap[*i];
            }
        };
        for inst in &mut kept {
            match &mut inst.op {
                Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                    fix(a);
                    fix(b);
                }
                Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => fix(a),
            }
        }
        for o in &mut self.outputs {
            fix(o);
        }
        // Temporaries are renumbered in order so names stay stable and readable.
        let mut k = 0;
        for inst in &mut kept {
            if inst.name.starts_with('t') && inst.name[1..].chars().all(|c| c.is_ascii_digit()) {
                inst.name = format!("t{k}");
                k += 1;
            }
        }
        self.insts = kept;
    }

    /// Operation counts.
    pub fn counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        let mut trig_args: Vec<Operand> = Vec::new();
        for inst in &self.insts {
            match inst.op {
                Op::Add(..) | Op::Sub(..) | Op::Neg(..) => c.add += 1,
                Op::Mul(..) => c.mul += 1,
                Op::Div(..) => c.div += 1,
                Op::Sqrt(..) => c.sqrt += 1,
                Op::Sin(a) | Op::Cos(a) => {
                    if !trig_args.contains(&a) {
                        trig_args.push(a);
                        c.sin_cos += 1;
                    }
                }
            }
        }
        c
    }

    /// Run the program (the reference for generated code in tests).
    pub fn eval(&self, inputs: &[f64]) -> Vec<f64> {
        let mut vals = Vec::with_capacity(self.insts.len());
        let get = |o: &Operand, vals: &Vec<f64>| match o {
            Operand::Var(i) => vals[*i],
            Operand::Input(i) => inputs[*i],
            Operand::Const(c) => *c,
        };
        for inst in &self.insts {
            let v = match &inst.op {
                Op::Add(a, b) => get(a, &vals) + get(b, &vals),
                Op::Sub(a, b) => get(a, &vals) - get(b, &vals),
                Op::Mul(a, b) => get(a, &vals) * get(b, &vals),
                Op::Div(a, b) => get(a, &vals) / get(b, &vals),
                Op::Neg(a) => -get(a, &vals),
                Op::Sqrt(a) => get(a, &vals).sqrt(),
                Op::Sin(a) => get(a, &vals).sin(),
                Op::Cos(a) => get(a, &vals).cos(),
            };
            vals.push(v);
        }
        self.outputs.iter().map(|o| get(o, &vals)).collect()
    }
}
