//! A parser for expressions written as text (`l0*sin(a + b) - 2*cos(a)^2 / sqrt(x)`),
//! used by table-driven tests and tools. `pi` is π; `^` takes an integer exponent.

use crate::expr::Expr;

/// A parse error with the byte offset where it happened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("at {pos}: {message}")]
pub struct ParseError {
    /// Byte offset in the input.
    pub pos: usize,
    /// What went wrong.
    pub message: String,
}

/// Largest expansion of `base^n` the parser performs (terms, estimated).
const MAX_POWER_TERMS: f64 = 5_000.0;

struct P<'a> {
    s: &'a [u8],
    i: usize,
}

impl P<'_> {
    fn err<T>(&self, m: &str) -> Result<T, ParseError> {
        Err(ParseError {
            pos: self.i,
            message: m.to_string(),
        })
    }
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.ws();
        if self.s.get(self.i) == Some(&c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn sum(&mut self) -> Result<Expr, ParseError> {
        let mut e = self.product()?;
        loop {
            if self.eat(b'+') {
                e = e.add(&self.product()?);
            } else if self.eat(b'-') {
                e = e.sub(&self.product()?);
            } else {
                return Ok(e);
            }
        }
    }
    fn product(&mut self) -> Result<Expr, ParseError> {
        let mut e = self.unary()?;
        loop {
            if self.eat(b'*') {
                e = e.mul(&self.unary()?);
            } else if self.eat(b'/') {
                e = e.div(&self.unary()?);
            } else {
                return Ok(e);
            }
        }
    }
    fn unary(&mut self) -> Result<Expr, ParseError> {
        if self.eat(b'-') {
            return Ok(self.unary()?.neg());
        }
        let base = self.atom()?;
        if self.eat(b'^') {
            self.ws();
            let neg = self.eat(b'-');
            let start = self.i;
            while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                self.i += 1;
            }
            let n: i32 = std::str::from_utf8(&self.s[start..self.i])
                .ok()
                .and_then(|t| t.parse().ok())
                .ok_or(ParseError {
                    pos: start,
                    message: "expected an integer exponent".into(),
                })?;
            if n > 64 {
                return self.err("exponent too large");
            }
            // Expanding a k-term polynomial to the n-th power takes n products and yields up
            // to C(n+k-1, k-1) terms: refuse what would take seconds (fuzzing found
            // `(a-b-c-d)^56`, 32 509 terms after 56 ever larger products).
            let k = base.as_poly().map_or(1, |p| p.len().max(1)) as f64;
            let terms =
                (1..=n.max(0) as usize).fold(1.0f64, |c, j| c * (j as f64 + k - 1.0) / j as f64);
            if terms > MAX_POWER_TERMS {
                return self.err("power too large to expand");
            }
            return Ok(base.powi(if neg { -n } else { n }));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Expr, ParseError> {
        self.ws();
        let start = self.i;
        let Some(&c) = self.s.get(self.i) else {
            return self.err("unexpected end");
        };
        if c == b'(' {
            self.i += 1;
            let e = self.sum()?;
            if !self.eat(b')') {
                return self.err("expected `)`");
            }
            return Ok(e);
        }
        if c.is_ascii_digit() || c == b'.' {
            while self.i < self.s.len()
                && (self.s[self.i].is_ascii_digit() || matches!(self.s[self.i], b'.' | b'e'))
            {
                self.i += 1;
            }
            let t = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
            return match t.parse::<f64>() {
                Ok(v) => Ok(Expr::constant(v)),
                Err(_) => self.err("bad number"),
            };
        }
        if c.is_ascii_alphabetic() || c == b'_' {
            while self.i < self.s.len()
                && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
            {
                self.i += 1;
            }
            let name = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
            if matches!(name, "sin" | "cos" | "sqrt") {
                if !self.eat(b'(') {
                    return self.err("expected `(` after function name");
                }
                let a = self.sum()?;
                if !self.eat(b')') {
                    return self.err("expected `)`");
                }
                return Ok(match name {
                    "sin" => a.sin(),
                    "cos" => a.cos(),
                    _ => a.sqrt(),
                });
            }
            if name == "pi" {
                return Ok(Expr::constant(std::f64::consts::PI));
            }
            return Ok(Expr::sym(name));
        }
        self.err("unexpected character")
    }
}

impl Expr {
    /// Parse an expression.
    pub fn parse(text: &str) -> Result<Expr, ParseError> {
        let mut p = P {
            s: text.as_bytes(),
            i: 0,
        };
        let e = p.sum()?;
        p.ws();
        if p.i != p.s.len() {
            return p.err("unexpected trailing input");
        }
        Ok(e)
    }
}
