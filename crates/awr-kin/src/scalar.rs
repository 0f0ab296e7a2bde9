//! The scalar the derivation runs on: `f64` for the interpreted numeric path, [`Expr`] for
//! the symbolic one. One derivation, two evaluation paths.

use awr_sym::Expr;

/// Ring operations plus sin/cos, and how description values enter.
pub trait Scalar: Clone {
    /// A constant.
    fn constant(c: f64) -> Self;
    /// A named quantity (`scale · name`) whose numeric value is `value`.
    fn named(name: &str, scale: f64, value: f64) -> Self;
    /// Sum.
    fn add(&self, o: &Self) -> Self;
    /// Difference.
    fn sub(&self, o: &Self) -> Self;
    /// Product.
    fn mul(&self, o: &Self) -> Self;
    /// Sine.
    fn sin(&self) -> Self;
    /// Cosine.
    fn cos(&self) -> Self;
    /// Negation.
    fn neg(&self) -> Self {
        Self::constant(0.0).sub(self)
    }
}

impl Scalar for f64 {
    fn constant(c: f64) -> Self {
        c
    }
    fn named(_: &str, scale: f64, value: f64) -> Self {
        scale * value
    }
    fn add(&self, o: &Self) -> Self {
        self + o
    }
    fn sub(&self, o: &Self) -> Self {
        self - o
    }
    fn mul(&self, o: &Self) -> Self {
        self * o
    }
    fn sin(&self) -> Self {
        f64::sin(*self)
    }
    fn cos(&self) -> Self {
        f64::cos(*self)
    }
    fn neg(&self) -> Self {
        -self
    }
}

impl Scalar for Expr {
    fn constant(c: f64) -> Self {
        Expr::constant(c)
    }
    fn named(name: &str, scale: f64, _: f64) -> Self {
        Expr::symbol(&awr_sym::Symbol::param(name)).scale(scale)
    }
    fn add(&self, o: &Self) -> Self {
        Expr::add(self, o)
    }
    fn sub(&self, o: &Self) -> Self {
        Expr::sub(self, o)
    }
    fn mul(&self, o: &Self) -> Self {
        Expr::mul(self, o)
    }
    fn sin(&self) -> Self {
        Expr::sin(self)
    }
    fn cos(&self) -> Self {
        Expr::cos(self)
    }
    fn neg(&self) -> Self {
        Expr::neg(self)
    }
}
