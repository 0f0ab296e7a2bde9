//! Expressions: canonical trig polynomials, and — for what controllers need beyond them
//! (÷, √, sin/cos of non-angles) — nodes owned by an arena.
//!
//! # Design
//!
//! An [`Expr`] is one of three things:
//!
//! - a **polynomial**: an `Arc<Poly>` in canonical form ([`Poly`]), owned by the handle and
//!   its clones, in no arena. Everything a kinematic chain produces is one, so the derivation
//!   (awr-kin's generic `Scalar` code) never touches an arena, never hashes a polynomial and
//!   takes no lock.
//! - a **node** of an arena: an `Arc` to the arena and a `u32` id (egg-style). An arena holds
//!   its nodes in a `Vec` indexed by id and a hash-consing table; a node's children are ids
//!   in the same arena (polynomial children are stored there as `Poly` leaves), so there are
//!   no reference cycles and an arena is freed with the last handle that refers to it. A
//!   node built from parts in one arena goes into that arena; parts from several arenas are
//!   copied into the largest one; a node built from polynomials only starts a new arena.
//!   There is no global state and no global interner. An arena's tables sit behind its own
//!   mutex, taken briefly and never nested, so `Expr` is `Send + Sync`; one arena belongs to
//!   one derivation, so the lock is uncontended (no thread waits on another's expressions).
//! - **overflow**: the result of an expansion past [`MAX_TERMS`]; it poisons every
//!   operation it takes part in, so a caller checks [`Expr::is_overflow`] once at the end.
//!
//! Nodes are built only by the operations below (no public constructor), which keep the
//! canonical form.
//!
//! # Canonical-form invariants
//!
//! 1. An expression whose value is a trig polynomial is a polynomial at the top, never a
//!    node: `sin(a)·sin(a) + cos(a)·cos(a)` is the constant 1.
//! 2. `Add` and `Mul` are flattened (no `Add` part of an `Add`, no `Mul` factor of a `Mul`),
//!    have at least one non-polynomial part and at most one polynomial part, which comes
//!    first and is not the neutral element (0 for `Add`, 1 for `Mul`); a `Mul` has no zero
//!    factor. The non-polynomial parts are **sorted** by the structural order (node kind,
//!    then children, polynomials by their terms), so `sqrt(x) + sqrt(y)` and
//!    `sqrt(y) + sqrt(x)` are one expression, whatever order and arena they were built in.
//! 3. `Div` never has a non-zero constant denominator (that is a scale) and never a zero
//!    numerator over a denominator that is not exactly zero (that is 0). `Sqrt` never has a
//!    non-negative constant argument; `Sin` and `Cos` never have an angle argument
//!    (`c + Σ nⱼ θⱼ`, which is a polynomial).
//! 4. Within one arena a node exists once (hash-consing), so equality there is id equality;
//!    across arenas, nodes compare by a structural hash cached per node and then
//!    structurally. `Hash` is structural too, so it agrees with `==` everywhere.
//! 5. A NaN never vanishes: polynomials keep NaN coefficients ([`Poly`]), `0 · NaN` is NaN,
//!    and `c / 0` is the IEEE quotient, not 0.

use crate::poly::{MAX_TERMS, Poly};
use crate::symbol::Symbol;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::sync::{Arc, Mutex};

type Id = u32;

/// A node of an arena; children are ids in the same arena.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
enum Node {
    Poly(Arc<Poly>),
    Add(Vec<Id>),
    Mul(Vec<Id>),
    Div(Id, Id),
    Sqrt(Id),
    Sin(Id),
    Cos(Id),
}

/// Nodes by id, each with its structural hash, and the hash-consing table.
#[derive(Default)]
struct Tables {
    nodes: Vec<(Node, u64)>,
    index: HashMap<Node, Id>,
}

/// An arena: its tables behind a mutex (taken briefly, never nested), so expressions are
/// `Send + Sync`; one arena is one derivation's, so the lock is uncontended.
#[derive(Default)]
struct Arena {
    tables: Mutex<Tables>,
}

#[derive(Clone)]
enum Repr {
    Poly(Arc<Poly>),
    Node(Arc<Arena>, Id),
    Overflow,
}

/// An expression (design and invariants in the module doc). Cheap to clone.
#[derive(Clone)]
pub struct Expr(Repr);

/// A read-only view of an expression's top: the polynomial, or the node with its children
/// as expressions.
#[derive(Debug)]
pub enum View<'a> {
    /// A canonical trigonometric polynomial.
    Poly(&'a Poly),
    /// A sum with at least one non-polynomial part (at most one polynomial part, first;
    /// the others sorted).
    Add(Vec<Expr>),
    /// A product with at least one non-polynomial factor (at most one polynomial factor,
    /// first; the others sorted).
    Mul(Vec<Expr>),
    /// Quotient.
    Div(Expr, Expr),
    /// Square root.
    Sqrt(Expr),
    /// Sine of a non-angle.
    Sin(Expr),
    /// Cosine of a non-angle.
    Cos(Expr),
    /// The result of an expansion past the engine's limit ([`MAX_TERMS`]).
    Overflow,
}

fn poly_hash(p: &Poly) -> u64 {
    let mut h = DefaultHasher::new();
    p.hash(&mut h);
    h.finish()
}

fn poly_cmp(a: &Poly, b: &Poly) -> Ordering {
    let mut x = a.terms();
    let mut y = b.terms();
    loop {
        match (x.next(), y.next()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some((ma, ta, ca)), Some((mb, tb, cb))) => {
                let o = ma.cmp(mb).then_with(|| ta.cmp(tb)).then(ca.total_cmp(&cb));
                if o != Ordering::Equal {
                    return o;
                }
            }
        }
    }
}

impl Arena {
    fn lock(&self) -> std::sync::MutexGuard<'_, Tables> {
        self.tables
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
    fn len(&self) -> usize {
        self.lock().nodes.len()
    }
    fn node(&self, id: Id) -> Node {
        self.lock().nodes[id as usize].0.clone()
    }
    fn hash_of(&self, id: Id) -> u64 {
        self.lock().nodes[id as usize].1
    }
}

fn intern(arena: &Arc<Arena>, n: Node) -> Id {
    let mut t = arena.lock();
    if let Some(&id) = t.index.get(&n) {
        return id;
    }
    let hash = {
        let mut h = DefaultHasher::new();
        let nodes = &t.nodes;
        let kids = |h: &mut DefaultHasher, ids: &[Id]| {
            for &i in ids {
                h.write_u64(nodes[i as usize].1);
            }
        };
        match &n {
            Node::Poly(p) => poly_hash(p),
            Node::Add(xs) => {
                h.write_u8(1);
                kids(&mut h, xs);
                h.finish()
            }
            Node::Mul(xs) => {
                h.write_u8(2);
                kids(&mut h, xs);
                h.finish()
            }
            Node::Div(a, b) => {
                h.write_u8(3);
                kids(&mut h, &[*a, *b]);
                h.finish()
            }
            Node::Sqrt(a) => {
                h.write_u8(4);
                kids(&mut h, &[*a]);
                h.finish()
            }
            Node::Sin(a) => {
                h.write_u8(5);
                kids(&mut h, &[*a]);
                h.finish()
            }
            Node::Cos(a) => {
                h.write_u8(6);
                kids(&mut h, &[*a]);
                h.finish()
            }
        }
    };
    let id = Id::try_from(t.nodes.len()).unwrap_or(Id::MAX);
    t.nodes.push((n.clone(), hash));
    t.index.insert(n, id);
    id
}

impl Expr {
    fn child(arena: &Arc<Arena>, id: Id) -> Expr {
        match arena.node(id) {
            Node::Poly(p) => Expr(Repr::Poly(p)),
            _ => Expr(Repr::Node(arena.clone(), id)),
        }
    }

    /// The id of `self` in `arena`, copying its nodes there if it lives elsewhere.
    fn import(&self, arena: &Arc<Arena>) -> Id {
        match &self.0 {
            Repr::Poly(p) => intern(arena, Node::Poly(p.clone())),
            Repr::Node(a, id) if Arc::ptr_eq(a, arena) => *id,
            Repr::Node(a, id) => {
                let map = |i: &Id| Expr::child(a, *i).import(arena);
                let n = match a.node(*id) {
                    Node::Poly(p) => Node::Poly(p),
                    Node::Add(xs) => Node::Add(xs.iter().map(map).collect()),
                    Node::Mul(xs) => Node::Mul(xs.iter().map(map).collect()),
                    Node::Div(x, y) => Node::Div(map(&x), map(&y)),
                    Node::Sqrt(x) => Node::Sqrt(map(&x)),
                    Node::Sin(x) => Node::Sin(map(&x)),
                    Node::Cos(x) => Node::Cos(map(&x)),
                };
                intern(arena, n)
            }
            // Callers handle overflow before building nodes.
            Repr::Overflow => intern(arena, Node::Poly(Arc::new(Poly::constant(f64::NAN)))),
        }
    }

    /// A node over `parts`, in the largest arena among theirs (or a new one).
    fn build(parts: &[&Expr], make: impl FnOnce(Vec<Id>) -> Node) -> Expr {
        let arena = parts
            .iter()
            .filter_map(|e| match &e.0 {
                Repr::Node(a, _) => Some(a),
                _ => None,
            })
            .max_by_key(|a| a.len())
            .cloned()
            .unwrap_or_default();
        let ids = parts.iter().map(|e| e.import(&arena)).collect();
        let id = intern(&arena, make(ids));
        Expr(Repr::Node(arena, id))
    }

    fn rank(&self) -> u8 {
        match self.view() {
            View::Poly(_) => 0,
            View::Add(_) => 1,
            View::Mul(_) => 2,
            View::Div(..) => 3,
            View::Sqrt(_) => 4,
            View::Sin(_) => 5,
            View::Cos(_) => 6,
            View::Overflow => 7,
        }
    }

    /// The structural order (kind, then children; polynomials by their terms): the order of
    /// the parts of `Add` and `Mul`, the same in every arena and process.
    pub fn structural_cmp(&self, o: &Expr) -> Ordering {
        // (No let-chains: the workspace's rust-version is 1.85.)
        let same = match (&self.0, &o.0) {
            (Repr::Node(a, i), Repr::Node(b, j)) => Arc::ptr_eq(a, b) && i == j,
            _ => false,
        };
        if same {
            return Ordering::Equal;
        }
        if let (Some(a), Some(b)) = (self.as_poly(), o.as_poly()) {
            return poly_cmp(a, b);
        }
        let r = self.rank().cmp(&o.rank());
        if r != Ordering::Equal {
            return r;
        }
        let kids = |e: &Expr| -> Vec<Expr> {
            match e.view() {
                View::Add(xs) | View::Mul(xs) => xs,
                View::Div(a, b) => vec![a, b],
                View::Sqrt(a) | View::Sin(a) | View::Cos(a) => vec![a],
                View::Poly(_) | View::Overflow => Vec::new(),
            }
        };
        let (x, y) = (kids(self), kids(o));
        for (a, b) in x.iter().zip(&y) {
            let c = a.structural_cmp(b);
            if c != Ordering::Equal {
                return c;
            }
        }
        x.len().cmp(&y.len())
    }

    fn structural_hash(&self) -> u64 {
        match &self.0 {
            Repr::Poly(p) => poly_hash(p),
            Repr::Node(a, id) => a.hash_of(*id),
            Repr::Overflow => 0x6f76_6572_666c_6f77,
        }
    }

    /// The top of the expression, children as expressions.
    pub fn view(&self) -> View<'_> {
        match &self.0 {
            Repr::Poly(p) => View::Poly(p),
            Repr::Overflow => View::Overflow,
            Repr::Node(a, id) => {
                let c = |i: Id| Expr::child(a, i);
                match a.node(*id) {
                    // Polynomial leaves are only children; `child` unwraps them.
                    Node::Poly(_) => View::Overflow,
                    Node::Add(xs) => View::Add(xs.into_iter().map(c).collect()),
                    Node::Mul(xs) => View::Mul(xs.into_iter().map(c).collect()),
                    Node::Div(x, y) => View::Div(c(x), c(y)),
                    Node::Sqrt(x) => View::Sqrt(c(x)),
                    Node::Sin(x) => View::Sin(c(x)),
                    Node::Cos(x) => View::Cos(c(x)),
                }
            }
        }
    }
}

impl PartialEq for Expr {
    fn eq(&self, o: &Self) -> bool {
        match (&self.0, &o.0) {
            (Repr::Poly(a), Repr::Poly(b)) => Arc::ptr_eq(a, b) || a == b,
            (Repr::Overflow, Repr::Overflow) => true,
            (Repr::Node(a, i), Repr::Node(b, j)) => {
                if Arc::ptr_eq(a, b) {
                    i == j
                } else {
                    a.hash_of(*i) == b.hash_of(*j) && self.structural_cmp(o) == Ordering::Equal
                }
            }
            _ => false,
        }
    }
}
impl Eq for Expr {}
impl Hash for Expr {
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(self.structural_hash());
    }
}
impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

impl Expr {
    /// A polynomial.
    pub fn poly(p: Poly) -> Expr {
        Expr(Repr::Poly(Arc::new(p)))
    }
    /// A constant.
    pub fn constant(c: f64) -> Expr {
        Expr::poly(Poly::constant(c))
    }
    /// Zero.
    pub fn zero() -> Expr {
        Expr::constant(0.0)
    }
    /// One.
    pub fn one() -> Expr {
        Expr::constant(1.0)
    }
    /// A free symbol by name ([`Symbol::new`]).
    pub fn sym(name: &str) -> Expr {
        Expr::poly(Poly::symbol(&Symbol::new(name)))
    }
    /// A symbol.
    pub fn symbol(s: &Symbol) -> Expr {
        Expr::poly(Poly::symbol(s))
    }
    /// The polynomial, if this is one.
    pub fn as_poly(&self) -> Option<&Poly> {
        match &self.0 {
            Repr::Poly(p) => Some(p),
            _ => None,
        }
    }
    /// The constant value, if constant.
    pub fn as_constant(&self) -> Option<f64> {
        self.as_poly().and_then(Poly::as_constant)
    }
    /// Exactly zero (a NaN is not).
    pub fn is_zero(&self) -> bool {
        self.as_poly().is_some_and(Poly::is_zero)
    }
    /// Whether an expansion overflowed somewhere in this expression.
    pub fn is_overflow(&self) -> bool {
        matches!(self.0, Repr::Overflow)
    }
    fn overflow() -> Expr {
        Expr(Repr::Overflow)
    }

    /// Sum.
    pub fn add(&self, o: &Expr) -> Expr {
        if self.is_overflow() || o.is_overflow() {
            return Expr::overflow();
        }
        if let (Some(a), Some(b)) = (self.as_poly(), o.as_poly()) {
            return Expr::poly(a.add(b));
        }
        let mut poly = Poly::zero();
        let mut rest = Vec::new();
        for e in [self, o] {
            match e.view() {
                View::Poly(p) => poly.add_assign(p),
                View::Add(xs) => {
                    for x in xs {
                        match x.as_poly() {
                            Some(p) => poly.add_assign(p),
                            None => rest.push(x),
                        }
                    }
                }
                _ => rest.push(e.clone()),
            }
        }
        if rest.is_empty() {
            return Expr::poly(poly);
        }
        if poly.is_zero() && rest.len() == 1 {
            return rest.pop().unwrap_or_else(Expr::zero);
        }
        rest.sort_by(Expr::structural_cmp);
        let mut parts = Vec::with_capacity(rest.len() + 1);
        if !poly.is_zero() {
            parts.push(Expr::poly(poly));
        }
        parts.extend(rest);
        let refs: Vec<&Expr> = parts.iter().collect();
        Expr::build(&refs, Node::Add)
    }
    /// Negation.
    pub fn neg(&self) -> Expr {
        self.scale(-1.0)
    }
    /// Difference.
    pub fn sub(&self, o: &Expr) -> Expr {
        self.add(&o.neg())
    }
    /// Multiply by a constant.
    pub fn scale(&self, s: f64) -> Expr {
        match &self.0 {
            Repr::Poly(p) => Expr::poly(p.scale(s)),
            Repr::Overflow => Expr::overflow(),
            Repr::Node(..) => Expr::constant(s).mul(self),
        }
    }
    /// Product.
    pub fn mul(&self, o: &Expr) -> Expr {
        if self.is_overflow() || o.is_overflow() {
            return Expr::overflow();
        }
        if let (Some(a), Some(b)) = (self.as_poly(), o.as_poly()) {
            return a.mul(b).map_or_else(Expr::overflow, Expr::poly);
        }
        let mut poly = Poly::constant(1.0);
        let mut rest = Vec::new();
        for e in [self, o] {
            match e.view() {
                View::Poly(p) => match poly.mul(p) {
                    Some(q) => poly = q,
                    None => return Expr::overflow(),
                },
                View::Mul(xs) => {
                    for x in xs {
                        match x.as_poly() {
                            Some(p) => match poly.mul(p) {
                                Some(q) => poly = q,
                                None => return Expr::overflow(),
                            },
                            None => rest.push(x),
                        }
                    }
                }
                _ => rest.push(e.clone()),
            }
        }
        if poly.is_zero() {
            return Expr::zero();
        }
        if poly.as_constant() == Some(1.0) && rest.len() == 1 {
            return rest.pop().unwrap_or_else(Expr::one);
        }
        rest.sort_by(Expr::structural_cmp);
        let mut parts = Vec::with_capacity(rest.len() + 1);
        if poly.as_constant() != Some(1.0) {
            parts.push(Expr::poly(poly));
        }
        parts.extend(rest);
        let refs: Vec<&Expr> = parts.iter().collect();
        Expr::build(&refs, Node::Mul)
    }
    /// Quotient (a constant divisor scales; a zero numerator over a divisor that is not
    /// exactly zero is zero; a constant over an exact zero is the IEEE quotient).
    pub fn div(&self, o: &Expr) -> Expr {
        if self.is_overflow() || o.is_overflow() {
            return Expr::overflow();
        }
        match o.as_constant() {
            Some(c) if c != 0.0 => return self.scale(1.0 / c),
            Some(_) => {
                if let Some(c) = self.as_constant() {
                    return Expr::constant(c / 0.0);
                }
            }
            None if self.is_zero() => return Expr::zero(),
            None => {}
        }
        Expr::build(&[self, o], |ids| Node::Div(ids[0], ids[1]))
    }
    /// Square root.
    pub fn sqrt(&self) -> Expr {
        match self.as_constant() {
            Some(c) if c >= 0.0 => Expr::constant(c.sqrt()),
            _ if self.is_overflow() => Expr::overflow(),
            _ => Expr::build(&[self], |ids| Node::Sqrt(ids[0])),
        }
    }
    /// Integer power.
    pub fn powi(&self, n: i32) -> Expr {
        let mut r = Expr::one();
        for _ in 0..n.unsigned_abs() {
            r = r.mul(self);
        }
        if n < 0 { Expr::one().div(&r) } else { r }
    }
    /// Sine: an angle `c + Σ nⱼ θⱼ` stays a polynomial.
    pub fn sin(&self) -> Expr {
        match self.as_poly().and_then(Poly::as_angle) {
            Some((a, c)) => Expr::poly(Poly::sin_shifted(&a, c)),
            None if self.is_overflow() => Expr::overflow(),
            None => Expr::build(&[self], |ids| Node::Sin(ids[0])),
        }
    }
    /// Cosine: an angle `c + Σ nⱼ θⱼ` stays a polynomial.
    pub fn cos(&self) -> Expr {
        match self.as_poly().and_then(Poly::as_angle) {
            Some((a, c)) => Expr::poly(Poly::cos_shifted(&a, c)),
            None if self.is_overflow() => Expr::overflow(),
            None => Expr::build(&[self], |ids| Node::Cos(ids[0])),
        }
    }
    /// Derivative with respect to a symbol.
    pub fn diff(&self, x: &Symbol) -> Expr {
        self.diff_memo(x, &mut HashMap::new())
    }

    /// [`Expr::diff`] with every sub-derivative computed once (expressions are DAGs: a
    /// power `e^64` is a product of 64 equal factors, and nested powers would otherwise
    /// cost `64^depth`), and equal factors of a product differentiated together:
    /// `d(f^m · g) = m f^(m−1) f' g + f^m g'`.
    // An `Expr`'s hash and equality are structural and an arena only ever grows, so the
    // interior mutability clippy sees never changes a key.
    #[allow(clippy::mutable_key_type)]
    fn diff_memo(&self, x: &Symbol, memo: &mut HashMap<Expr, Expr>) -> Expr {
        if let View::Poly(p) = self.view() {
            return Expr::poly(p.diff(x));
        }
        if let Some(d) = memo.get(self) {
            return d.clone();
        }
        let d = match self.view() {
            View::Poly(p) => Expr::poly(p.diff(x)),
            View::Add(xs) => xs
                .iter()
                .fold(Expr::zero(), |acc, e| acc.add(&e.diff_memo(x, memo))),
            View::Mul(xs) => {
                // Distinct factors with their multiplicities, in order.
                let mut groups: Vec<(Expr, usize)> = Vec::new();
                for e in xs.iter() {
                    match groups.iter_mut().find(|(f, _)| f == e) {
                        Some((_, m)) => *m += 1,
                        None => groups.push((e.clone(), 1)),
                    }
                }
                let pow = |f: &Expr, m: usize| (0..m).fold(Expr::one(), |acc, _| acc.mul(f));
                let mut sum = Expr::zero();
                for (i, (f, m)) in groups.iter().enumerate() {
                    let df = f.diff_memo(x, memo);
                    if df.is_zero() {
                        continue;
                    }
                    let mut term = df.scale(*m as f64).mul(&pow(f, m - 1));
                    for (j, (g, n)) in groups.iter().enumerate() {
                        if j != i {
                            term = term.mul(&pow(g, *n));
                        }
                    }
                    sum = sum.add(&term);
                }
                sum
            }
            View::Div(a, b) => {
                let (da, db) = (a.diff_memo(x, memo), b.diff_memo(x, memo));
                da.mul(&b).sub(&a.mul(&db)).div(&b.mul(&b))
            }
            View::Sqrt(a) => a.diff_memo(x, memo).div(&self.scale(2.0)),
            View::Sin(a) => a.cos().mul(&a.diff_memo(x, memo)),
            View::Cos(a) => a.sin().neg().mul(&a.diff_memo(x, memo)),
            View::Overflow => Expr::overflow(),
        };
        memo.insert(self.clone(), d.clone());
        d
    }
    /// Evaluate with a lookup for symbol values (NaN for overflow).
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> f64) -> f64 {
        self.eval_memo(value, &mut HashMap::new())
    }

    /// [`Expr::eval`] with every shared node evaluated once (a DAG, see [`Expr::diff`]).
    // An `Expr`'s hash and equality are structural and an arena only ever grows, so the
    // interior mutability clippy sees never changes a key.
    #[allow(clippy::mutable_key_type)]
    fn eval_memo(&self, value: &dyn Fn(&Symbol) -> f64, memo: &mut HashMap<Expr, f64>) -> f64 {
        if let View::Poly(p) = self.view() {
            return p.eval(value);
        }
        if let Some(v) = memo.get(self) {
            return *v;
        }
        let v = match self.view() {
            View::Poly(p) => p.eval(value),
            View::Add(xs) => xs.iter().map(|e| e.eval_memo(value, memo)).sum(),
            View::Mul(xs) => xs.iter().map(|e| e.eval_memo(value, memo)).product(),
            View::Div(a, b) => a.eval_memo(value, memo) / b.eval_memo(value, memo),
            View::Sqrt(a) => a.eval_memo(value, memo).sqrt(),
            View::Sin(a) => a.eval_memo(value, memo).sin(),
            View::Cos(a) => a.eval_memo(value, memo).cos(),
            View::Overflow => f64::NAN,
        };
        memo.insert(self.clone(), v);
        v
    }
    /// Number of polynomial terms (a size measure).
    pub fn size(&self) -> usize {
        match self.view() {
            View::Poly(p) => p.len(),
            View::Add(xs) | View::Mul(xs) => xs.iter().map(Expr::size).sum(),
            View::Div(a, b) => a.size() + b.size(),
            View::Sqrt(a) | View::Sin(a) | View::Cos(a) => a.size(),
            View::Overflow => MAX_TERMS,
        }
    }
    /// Replace symbols that `value` knows by numbers (constant angles fold exactly through
    /// the angle-sum identity; multiples of π/12 use tabled values).
    pub fn subs(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Expr {
        match self.view() {
            View::Poly(p) => Expr::poly(p.subs(value)),
            View::Add(xs) => xs
                .iter()
                .fold(Expr::zero(), |acc, e| acc.add(&e.subs(value))),
            View::Mul(xs) => xs
                .iter()
                .fold(Expr::one(), |acc, e| acc.mul(&e.subs(value))),
            View::Div(a, b) => a.subs(value).div(&b.subs(value)),
            View::Sqrt(a) => a.subs(value).sqrt(),
            View::Sin(a) => a.subs(value).sin(),
            View::Cos(a) => a.subs(value).cos(),
            View::Overflow => Expr::overflow(),
        }
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $m:ident) => {
        impl std::ops::$tr<&Expr> for &Expr {
            type Output = Expr;
            fn $f(self, o: &Expr) -> Expr {
                self.$m(o)
            }
        }
        impl std::ops::$tr<Expr> for Expr {
            type Output = Expr;
            fn $f(self, o: Expr) -> Expr {
                (&self).$m(&o)
            }
        }
    };
}
binop!(Add, add, add);
binop!(Sub, sub, sub);
binop!(Mul, mul, mul);
binop!(Div, div, div);

impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(&self)
    }
}
impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::neg(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expressions_are_send_and_sync() {
        fn check<T: Send + Sync>() {}
        check::<Expr>();
    }

    #[test]
    fn an_arena_is_freed_with_its_last_expression() {
        let x = Expr::sym("x");
        let e = &x.sqrt() + &(&x.sin().sqrt() / &x);
        let weak = match &e.0 {
            Repr::Node(a, _) => Arc::downgrade(a),
            _ => unreachable!("a sum with square roots is a node"),
        };
        let part = match e.view() {
            View::Add(xs) => xs[0].clone(),
            _ => unreachable!(),
        };
        drop(e);
        assert!(weak.upgrade().is_some(), "a part still refers to the arena");
        drop(part);
        assert!(weak.upgrade().is_none());
    }

    #[test]
    fn nodes_are_hash_consed_within_an_arena() {
        let x = Expr::sym("x");
        let a = &x.sqrt() + &(&x * &x).sqrt();
        let b = &a + &a.sqrt();
        let n = match &b.0 {
            Repr::Node(ar, _) => ar.len(),
            _ => unreachable!(),
        };
        // Building the same node again in that arena adds nothing.
        let again = &b + &Expr::zero();
        assert_eq!(again, b);
        match (&again.0, &b.0) {
            (Repr::Node(p, i), Repr::Node(q, j)) => {
                assert!(Arc::ptr_eq(p, q) && i == j);
                assert_eq!(p.len(), n);
            }
            _ => unreachable!(),
        }
    }
}
