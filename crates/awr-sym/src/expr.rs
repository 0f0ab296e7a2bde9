//! Expressions: hash-consed nodes over canonical trig polynomials, with the operations
//! controllers need beyond them (÷, √, sin/cos of non-angles). Equal expressions are one
//! node, so equality and hashing are pointer operations and clones are reference counts.

use crate::poly::{MAX_TERMS, Poly};
use crate::symbol::Symbol;
use std::collections::HashSet;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

/// An expression node.
#[derive(Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A canonical trigonometric polynomial.
    Poly(Poly),
    /// A sum with at least one non-polynomial part (at most one polynomial part, first).
    Add(Vec<Expr>),
    /// A product with at least one non-polynomial factor (at most one polynomial factor, first).
    Mul(Vec<Expr>),
    /// Quotient.
    Div(Expr, Expr),
    /// Square root.
    Sqrt(Expr),
    /// Sine of a non-angle.
    Sin(Expr),
    /// Cosine of a non-angle.
    Cos(Expr),
    /// The result of an expansion past the engine's limit ([`MAX_TERMS`]); poisons everything
    /// it touches, so a caller checks [`Expr::is_overflow`] once at the end.
    Overflow,
}

/// A hash-consed expression. Cheap to clone; `==` is pointer equality (sound because equal
/// nodes are interned once).
#[derive(Clone)]
pub struct Expr(Arc<Node>);

impl PartialEq for Expr {
    fn eq(&self, o: &Self) -> bool {
        Arc::ptr_eq(&self.0, &o.0)
    }
}
impl Eq for Expr {}
impl Hash for Expr {
    fn hash<H: Hasher>(&self, h: &mut H) {
        (Arc::as_ptr(&self.0) as usize).hash(h);
    }
}
impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", crate::print::text(self))
    }
}

fn interner() -> &'static Mutex<HashSet<Arc<Node>>> {
    static T: OnceLock<Mutex<HashSet<Arc<Node>>>> = OnceLock::new();
    T.get_or_init(|| Mutex::new(HashSet::new()))
}

impl Expr {
    /// Intern a node.
    pub fn node(n: Node) -> Expr {
        let mut t = interner().lock().unwrap_or_else(|e| e.into_inner());
        if let Some(a) = t.get(&n) {
            return Expr(a.clone());
        }
        let a = Arc::new(n);
        t.insert(a.clone());
        Expr(a)
    }
    /// A polynomial.
    pub fn poly(p: Poly) -> Expr {
        Expr::node(Node::Poly(p))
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
    /// A symbol by name.
    pub fn sym(name: &str) -> Expr {
        Expr::poly(Poly::symbol(&Symbol::new(name)))
    }
    /// A symbol.
    pub fn symbol(s: &Symbol) -> Expr {
        Expr::poly(Poly::symbol(s))
    }
    /// The node.
    pub fn get(&self) -> &Node {
        &self.0
    }
    /// The polynomial, if this is one.
    pub fn as_poly(&self) -> Option<&Poly> {
        match &*self.0 {
            Node::Poly(p) => Some(p),
            _ => None,
        }
    }
    /// The constant value, if constant.
    pub fn as_constant(&self) -> Option<f64> {
        self.as_poly().and_then(Poly::as_constant)
    }
    /// Exactly zero.
    pub fn is_zero(&self) -> bool {
        self.as_poly().is_some_and(Poly::is_zero)
    }
    /// Whether an expansion overflowed somewhere in this expression.
    pub fn is_overflow(&self) -> bool {
        matches!(&*self.0, Node::Overflow)
    }
    fn overflow() -> Expr {
        Expr::node(Node::Overflow)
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
            match &*e.0 {
                Node::Poly(p) => poly = poly.add(p),
                Node::Add(xs) => {
                    for x in xs {
                        match x.as_poly() {
                            Some(p) => poly = poly.add(p),
                            None => rest.push(x.clone()),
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
        let mut parts = Vec::with_capacity(rest.len() + 1);
        if !poly.is_zero() {
            parts.push(Expr::poly(poly));
        }
        parts.extend(rest);
        Expr::node(Node::Add(parts))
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
        match &*self.0 {
            Node::Poly(p) => Expr::poly(p.scale(s)),
            Node::Overflow => Expr::overflow(),
            _ => Expr::constant(s).mul(self),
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
        if self.is_zero() || o.is_zero() {
            return Expr::zero();
        }
        let mut poly = Poly::constant(1.0);
        let mut rest = Vec::new();
        for e in [self, o] {
            match &*e.0 {
                Node::Poly(p) => match poly.mul(p) {
                    Some(q) => poly = q,
                    None => return Expr::overflow(),
                },
                Node::Mul(xs) => {
                    for x in xs {
                        match x.as_poly() {
                            Some(p) => match poly.mul(p) {
                                Some(q) => poly = q,
                                None => return Expr::overflow(),
                            },
                            None => rest.push(x.clone()),
                        }
                    }
                }
                _ => rest.push(e.clone()),
            }
        }
        if poly.as_constant() == Some(1.0) && rest.len() == 1 {
            return rest.pop().unwrap_or_else(Expr::one);
        }
        let mut parts = Vec::with_capacity(rest.len() + 1);
        if poly.as_constant() != Some(1.0) {
            parts.push(Expr::poly(poly));
        }
        parts.extend(rest);
        Expr::node(Node::Mul(parts))
    }
    /// Quotient (a constant divisor scales; a zero numerator is zero).
    pub fn div(&self, o: &Expr) -> Expr {
        if self.is_overflow() || o.is_overflow() {
            return Expr::overflow();
        }
        match o.as_constant() {
            Some(c) if c != 0.0 => return self.scale(1.0 / c),
            _ => {}
        }
        if self.is_zero() {
            return Expr::zero();
        }
        Expr::node(Node::Div(self.clone(), o.clone()))
    }
    /// Square root.
    pub fn sqrt(&self) -> Expr {
        match self.as_constant() {
            Some(c) if c >= 0.0 => Expr::constant(c.sqrt()),
            _ if self.is_overflow() => Expr::overflow(),
            _ => Expr::node(Node::Sqrt(self.clone())),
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
            None => Expr::node(Node::Sin(self.clone())),
        }
    }
    /// Cosine: an angle `c + Σ nⱼ θⱼ` stays a polynomial.
    pub fn cos(&self) -> Expr {
        match self.as_poly().and_then(Poly::as_angle) {
            Some((a, c)) => Expr::poly(Poly::cos_shifted(&a, c)),
            None if self.is_overflow() => Expr::overflow(),
            None => Expr::node(Node::Cos(self.clone())),
        }
    }
    /// Derivative with respect to a symbol.
    pub fn diff(&self, x: &Symbol) -> Expr {
        match &*self.0 {
            Node::Poly(p) => Expr::poly(p.diff(x)),
            Node::Add(xs) => xs.iter().fold(Expr::zero(), |acc, e| acc.add(&e.diff(x))),
            Node::Mul(xs) => {
                let mut sum = Expr::zero();
                for i in 0..xs.len() {
                    let mut term = xs[i].diff(x);
                    for (j, e) in xs.iter().enumerate() {
                        if j != i {
                            term = term.mul(e);
                        }
                    }
                    sum = sum.add(&term);
                }
                sum
            }
            Node::Div(a, b) => a.diff(x).mul(b).sub(&a.mul(&b.diff(x))).div(&b.mul(b)),
            Node::Sqrt(a) => a.diff(x).div(&self.scale(2.0)),
            Node::Sin(a) => a.cos().mul(&a.diff(x)),
            Node::Cos(a) => a.sin().neg().mul(&a.diff(x)),
            Node::Overflow => Expr::overflow(),
        }
    }
    /// Evaluate with a lookup for symbol values (NaN for overflow).
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> f64) -> f64 {
        match &*self.0 {
            Node::Poly(p) => p.eval(value),
            Node::Add(xs) => xs.iter().map(|e| e.eval(value)).sum(),
            Node::Mul(xs) => xs.iter().map(|e| e.eval(value)).product(),
            Node::Div(a, b) => a.eval(value) / b.eval(value),
            Node::Sqrt(a) => a.eval(value).sqrt(),
            Node::Sin(a) => a.eval(value).sin(),
            Node::Cos(a) => a.eval(value).cos(),
            Node::Overflow => f64::NAN,
        }
    }
    /// Number of polynomial terms (a size measure).
    pub fn size(&self) -> usize {
        match &*self.0 {
            Node::Poly(p) => p.len(),
            Node::Add(xs) | Node::Mul(xs) => xs.iter().map(Expr::size).sum(),
            Node::Div(a, b) => a.size() + b.size(),
            Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) => a.size(),
            Node::Overflow => MAX_TERMS,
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

impl Expr {
    /// Replace symbols that `value` knows by numbers (constant angles fold exactly through
    /// the angle-sum identity; multiples of π/12 use tabled values).
    pub fn subs(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Expr {
        match &*self.0 {
            Node::Poly(p) => Expr::poly(p.subs(value)),
            Node::Add(xs) => xs
                .iter()
                .fold(Expr::zero(), |acc, e| acc.add(&e.subs(value))),
            Node::Mul(xs) => xs
                .iter()
                .fold(Expr::one(), |acc, e| acc.mul(&e.subs(value))),
            Node::Div(a, b) => a.subs(value).div(&b.subs(value)),
            Node::Sqrt(a) => a.subs(value).sqrt(),
            Node::Sin(a) => a.subs(value).sin(),
            Node::Cos(a) => a.subs(value).cos(),
            Node::Overflow => Expr::overflow(),
        }
    }
}
