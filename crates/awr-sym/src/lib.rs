//! awr-sym: a small symbolic engine made for kinematic expressions. It knows nothing about
//! robots.
//!
//! Everything a chain of revolute and prismatic joints produces is a *trigonometric
//! polynomial*: a sum of `coefficient · monomial · {1, cos(angle), sin(angle)}` where the
//! angle is an integer combination of symbols. [`Poly`] keeps these in a canonical form
//! (product-to-sum expansion), so mathematically equal expressions are equal values,
//! `sin²+cos²` is 1 and zeros are exactly zero. [`Expr`] holds polynomials directly and
//! adds ÷, √ and sin/cos of non-angles for controllers in hash-consed nodes owned by arenas
//! (no global state; design and canonical-form invariants in its module doc). [`print`]
//! prints text, Markdown-ready text and LaTeX, with the paper's compact `c012` notation;
//! [`Program`] turns outputs into straight-line code for generators.
//!
//! ```
//! use awr_sym::{Expr, Style, print};
//! let (a, b) = (Expr::sym("a"), Expr::sym("b"));
//! let lhs = (&a + &b).sin();
//! let rhs = &(&a.sin() * &b.cos()) + &(&a.cos() * &b.sin());
//! assert_eq!(lhs, rhs); // one canonical node
//! let one = &(&a.sin() * &a.sin()) + &(&a.cos() * &a.cos());
//! assert_eq!(one.as_constant(), Some(1.0));
//! assert_eq!(print::text(&lhs), "sin(a + b)");
//! ```
#![warn(missing_docs)]

mod expr;
pub mod ident;
mod parse;
mod poly;
pub mod print;
mod slp;
mod symbol;

pub use expr::{Expr, View};
pub use parse::ParseError;
pub use poly::{Angle, MAX_TERMS, Monomial, Poly, Trig, ZERO_TOL, exact_sin_cos};
pub use print::{Lang, Style};
pub use slp::{Inst, Op, OpCounts, Operand, Program, SlpError};
pub use symbol::{Kind, Symbol};
