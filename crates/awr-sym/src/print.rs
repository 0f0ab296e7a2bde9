//! Printing: plain text, Markdown and LaTeX, with an optional compact
//! notation that reproduces the paper's style (`c012` for cos(θ0+θ1+θ2), `l0 s12 + l1 s2`).
//! Term order is the canonical order, so output is deterministic.

use crate::expr::{Expr, View};
use crate::poly::{Angle, Monomial, Poly, Trig};
use crate::symbol::Symbol;
use std::collections::BTreeMap;

/// Output language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Lang {
    /// Plain text (`l0*sin(hip + steer)` or, compact, `l0 s12`).
    Text,
    /// LaTeX math (`l_{0} \sin(\ldots)` or `l_{0} s_{12}`).
    Latex,
}

/// How to print.
#[derive(Debug, Clone)]
pub struct Style {
    /// Language.
    pub lang: Lang,
    /// Compact angle labels: symbols with a label print as indices, `cos(θa+θb)` → `c` + labels
    /// (sorted), when all coefficients of the angle are +1.
    pub labels: BTreeMap<Symbol, String>,
}

impl Style {
    /// Plain text, no compact labels.
    pub fn text() -> Style {
        Style {
            lang: Lang::Text,
            labels: BTreeMap::new(),
        }
    }
    /// LaTeX, no compact labels.
    pub fn latex() -> Style {
        Style {
            lang: Lang::Latex,
            labels: BTreeMap::new(),
        }
    }
    /// With compact labels.
    pub fn compact(mut self, labels: BTreeMap<Symbol, String>) -> Style {
        self.labels = labels;
        self
    }
    fn is_compact(&self) -> bool {
        !self.labels.is_empty()
    }
}

/// Plain text of an expression.
pub fn text(e: &Expr) -> String {
    print(e, &Style::text())
}

/// Print an expression in a style.
pub fn print(e: &Expr, style: &Style) -> String {
    match &e.view() {
        View::Poly(p) => poly(p, style),
        View::Add(xs) => xs
            .iter()
            .map(|x| print(x, style))
            .collect::<Vec<_>>()
            .join(" + "),
        View::Mul(xs) => xs
            .iter()
            .map(|x| wrap(x, style))
            .collect::<Vec<_>>()
            .join(if style.lang == Lang::Latex { " " } else { "*" }),
        View::Div(a, b) => match style.lang {
            Lang::Latex => format!("\\frac{{{}}}{{{}}}", print(a, style), print(b, style)),
            Lang::Text => format!("{}/{}", wrap(a, style), wrap(b, style)),
        },
        View::Sqrt(a) => match style.lang {
            Lang::Latex => format!("\\sqrt{{{}}}", print(a, style)),
            Lang::Text => format!("sqrt({})", print(a, style)),
        },
        View::Sin(a) => format!(
            "{}({})",
            if style.lang == Lang::Latex {
                "\\sin"
            } else {
                "sin"
            },
            print(a, style)
        ),
        View::Cos(a) => format!(
            "{}({})",
            if style.lang == Lang::Latex {
                "\\cos"
            } else {
                "cos"
            },
            print(a, style)
        ),
        View::Overflow => "<overflow>".into(),
    }
}

fn wrap(e: &Expr, style: &Style) -> String {
    let s = print(e, style);
    let simple = match &e.view() {
        View::Poly(p) => p.len() <= 1 && !s.starts_with('-'),
        View::Add(_) => false,
        _ => true,
    };
    if simple { s } else { format!("({s})") }
}

/// A number: shortest form after rounding to 12 significant digits.
pub fn number(c: f64) -> String {
    if c == 0.0 {
        return "0".into();
    }
    let r: f64 = format!("{c:.11e}").parse().unwrap_or(c);
    let s = format!("{r}");
    if s.contains('e') || s.len() > 16 {
        format!("{r:e}")
    } else {
        s
    }
}

fn latex_symbol(s: &Symbol) -> String {
    let name = s.name();
    let split = name
        .find(|c: char| c.is_ascii_digit() || c == '_')
        .unwrap_or(name.len());
    let (base, sub) = name.split_at(split);
    const GREEK: &[&str] = &[
        "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa",
        "lambda", "mu", "nu", "xi", "pi", "rho", "sigma", "tau", "phi", "chi", "psi", "omega",
    ];
    let base = if GREEK.contains(&base) {
        format!("\\{base}")
    } else if base.chars().count() == 1 {
        base.to_string()
    } else {
        format!("\\mathrm{{{}}}", base.replace('_', "\\_"))
    };
    let sub: String = sub.trim_start_matches('_').replace('_', ",");
    if sub.is_empty() {
        base
    } else {
        format!("{base}_{{{sub}}}")
    }
}

fn symbol(s: &Symbol, style: &Style) -> String {
    match style.lang {
        Lang::Text => s.name().to_string(),
        Lang::Latex => latex_symbol(s),
    }
}

fn monomial(m: &Monomial, style: &Style) -> Vec<String> {
    m.iter()
        .map(|(s, n)| {
            let b = symbol(s, style);
            match (n, style.lang) {
                (1, _) => b,
                (n, Lang::Text) => format!("{b}^{n}"),
                (n, Lang::Latex) => format!("{b}^{{{n}}}"),
            }
        })
        .collect()
}

fn angle_text(a: &Angle, style: &Style) -> String {
    let mut s = String::new();
    for (i, (sym, n)) in a.iter().enumerate() {
        let name = symbol(sym, style);
        let mag = n.unsigned_abs();
        let body = if mag == 1 {
            name
        } else if style.lang == Lang::Latex {
            format!("{mag} {name}")
        } else {
            format!("{mag}*{name}")
        };
        match (i, *n < 0) {
            (0, false) => s.push_str(&body),
            (0, true) => s.push_str(&format!("-{body}")),
            (_, false) => s.push_str(&format!(" + {body}")),
            (_, true) => s.push_str(&format!(" - {body}")),
        }
    }
    s
}

fn trig(t: &Trig, style: &Style) -> Option<String> {
    let (f, a) = match t {
        Trig::One => return None,
        Trig::Cos(a) => ("c", a),
        Trig::Sin(a) => ("s", a),
    };
    if style.is_compact()
        && a.iter()
            .all(|(s, n)| *n == 1 && style.labels.contains_key(s))
    {
        let mut labels: Vec<&str> = a.iter().map(|(s, _)| style.labels[s].as_str()).collect();
        labels.sort();
        let idx = labels.concat();
        return Some(match style.lang {
            Lang::Text => format!("{f}{idx}"),
            Lang::Latex => format!("{f}_{{{idx}}}"),
        });
    }
    let name = match (f, style.lang) {
        ("c", Lang::Text) => "cos",
        ("s", Lang::Text) => "sin",
        ("c", Lang::Latex) => "\\cos",
        _ => "\\sin",
    };
    Some(format!("{name}({})", angle_text(a, style)))
}

/// Print a polynomial.
pub fn poly(p: &Poly, style: &Style) -> String {
    if p.is_zero() {
        return "0".into();
    }
    let sep = if style.is_compact() || style.lang == Lang::Latex {
        " "
    } else {
        "*"
    };
    let mut out = String::new();
    for (i, (m, t, c)) in p.terms().enumerate() {
        let mut factors = monomial(m, style);
        if let Some(tr) = trig(t, style) {
            factors.push(tr);
        }
        let mag = c.abs();
        let body = if factors.is_empty() {
            number(mag)
        } else if number(mag) == "1" {
            factors.join(sep)
        } else {
            format!("{}{sep}{}", number(mag), factors.join(sep))
        };
        match (i, c < 0.0) {
            (0, false) => out.push_str(&body),
            (0, true) => out.push_str(&format!("-{body}")),
            (_, false) => out.push_str(&format!(" + {body}")),
            (_, true) => out.push_str(&format!(" - {body}")),
        }
    }
    out
}
