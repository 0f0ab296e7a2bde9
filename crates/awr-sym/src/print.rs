//! Printing: plain text, Markdown and LaTeX, with an optional compact
//! notation that reproduces the paper's style (`c012` for cos(θ0+θ1+θ2), `l0 s12 + l1 s2`).
//! Term order is the canonical order, so output is deterministic.

use crate::expr::{Expr, View};
use crate::poly::{Angle, Monomial, Poly, Trig};
use crate::slp::Atom;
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
    /// Print polynomials in *product form* where that is shorter: every angle combination
    /// expanded into single-angle factors (`c0 s1`, as [`crate::Program::build_factored`]
    /// computes them), like terms collected and the factor shared by most terms pulled out
    /// first (`c0 (l1 s1 + 0.5 c2) - s0 s2`). For spatial chains, whose angles do not
    /// simply add; the angle-sum form (`l0 s12`) stays where it is shorter.
    pub product_form: bool,
    /// Names to print instead of a symbol's own (to tell apart symbols of different kinds
    /// that share a name).
    pub names: BTreeMap<Symbol, String>,
}

impl Style {
    /// Plain text, no compact labels.
    pub fn text() -> Style {
        Style {
            lang: Lang::Text,
            labels: BTreeMap::new(),
            product_form: false,
            names: BTreeMap::new(),
        }
    }
    /// LaTeX, no compact labels.
    pub fn latex() -> Style {
        Style {
            lang: Lang::Latex,
            labels: BTreeMap::new(),
            product_form: false,
            names: BTreeMap::new(),
        }
    }
    /// With compact labels.
    pub fn compact(mut self, labels: BTreeMap<Symbol, String>) -> Style {
        self.labels = labels;
        self
    }
    /// With display names for some symbols.
    pub fn names(mut self, names: BTreeMap<Symbol, String>) -> Style {
        self.names = names;
        self
    }
    /// With or without the product form.
    pub fn product_form(mut self, yes: bool) -> Style {
        self.product_form = yes;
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

fn latex_symbol(name: &str) -> String {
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

/// A compact label in LaTeX: Greek letters as commands (`γ` → `\gamma`).
fn latex_label(l: &str) -> String {
    l.replace('γ', "\\gamma ").trim_end().to_string()
}

fn symbol(s: &Symbol, style: &Style) -> String {
    let name = style.names.get(s).map_or(s.name(), String::as_str);
    match style.lang {
        Lang::Text => name.to_string(),
        Lang::Latex => latex_symbol(name),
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
            Lang::Latex => format!("{f}_{{{}}}", latex_label(&idx)),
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

/// Print a polynomial (in product form when the style asks for it and that is shorter).
pub fn poly(p: &Poly, style: &Style) -> String {
    let sums = angle_sum_form(p, style);
    if style.product_form && !p.is_zero() {
        let products = product_form(crate::slp::product_terms(p), style);
        if products.chars().count() < sums.chars().count() {
            return products;
        }
    }
    sums
}

fn sep(style: &Style) -> &'static str {
    if style.is_compact() || style.lang == Lang::Latex {
        " "
    } else {
        "*"
    }
}

fn atom(a: &Atom, style: &Style) -> String {
    let single = |sin: bool, s: &Symbol, n: i32| -> String {
        match (style.labels.get(s), n) {
            (Some(l), 1) if style.lang == Lang::Latex => {
                format!("{}_{{{}}}", if sin { "s" } else { "c" }, latex_label(l))
            }
            (Some(l), 1) => format!("{}{l}", if sin { "s" } else { "c" }),
            _ => {
                let a = vec![(s.clone(), n)];
                trig(&if sin { Trig::Sin(a) } else { Trig::Cos(a) }, style).unwrap_or_default()
            }
        }
    };
    match a {
        Atom::P(s) => symbol(s, style),
        Atom::S(s, n) => single(true, s, *n),
        Atom::C(s, n) => single(false, s, *n),
        Atom::T(a, sin) => {
            let t = if *sin {
                Trig::Sin(a.clone())
            } else {
                Trig::Cos(a.clone())
            };
            trig(&t, style).unwrap_or_default()
        }
    }
}

/// One product: magnitude (unless 1), then the atoms, equal neighbours as powers.
fn product_body(atoms: &[Atom], mag: f64, style: &Style) -> String {
    let mut factors: Vec<String> = Vec::new();
    let mut i = 0;
    while i < atoms.len() {
        let mut j = i + 1;
        while j < atoms.len() && atoms[j] == atoms[i] {
            j += 1;
        }
        let a = atom(&atoms[i], style);
        factors.push(match (j - i, style.lang) {
            (1, _) => a,
            (n, Lang::Text) => format!("{a}^{n}"),
            (n, Lang::Latex) => format!("{a}^{{{n}}}"),
        });
        i = j;
    }
    if factors.is_empty() {
        number(mag)
    } else if number(mag) == "1" {
        factors.join(sep(style))
    } else {
        format!("{}{}{}", number(mag), sep(style), factors.join(sep(style)))
    }
}

/// Signed parts joined: `a + b - c`.
fn join_signed(parts: Vec<(bool, String)>) -> String {
    let mut out = String::new();
    for (i, (neg, body)) in parts.into_iter().enumerate() {
        match (i, neg) {
            (0, false) => out.push_str(&body),
            (0, true) => out.push_str(&format!("-{body}")),
            (_, false) => out.push_str(&format!(" + {body}")),
            (_, true) => out.push_str(&format!(" - {body}")),
        }
    }
    out
}

/// The product form: the greedy Horner factorisation of [`crate::Program::build_factored`],
/// printed.
fn product_form(terms: Vec<(Vec<Atom>, f64)>, style: &Style) -> String {
    join_signed(product_parts(terms, style))
}

/// The signed parts of the product form (one per factored group, one per leftover term).
fn product_parts(terms: Vec<(Vec<Atom>, f64)>, style: &Style) -> Vec<(bool, String)> {
    if terms.is_empty() {
        return vec![(false, "0".into())];
    }
    // Signed groups: `atom (inner)` for the factor shared by most terms, recursively.
    let mut parts: Vec<(bool, String)> = Vec::new();
    let mut rest = terms;
    while let Some(f) = crate::slp::best_factor(&rest) {
        let (mut with, mut without) = (Vec::new(), Vec::new());
        for (mut atoms, c) in rest {
            match atoms.iter().position(|a| *a == f) {
                Some(i) => {
                    atoms.remove(i);
                    with.push((atoms, c));
                }
                None => without.push((atoms, c)),
            }
        }
        let inner = product_parts(with, style);
        let (l, r) = match (style.lang, inner.as_slice()) {
            // A single positive part needs no parentheses: `c0 c1 (…)`, `c0 0.5 s1`.
            (_, [(false, t)]) if !t.starts_with(|c: char| c.is_ascii_digit()) => ("", ""),
            (Lang::Latex, _) => ("\\left(", "\\right)"),
            (Lang::Text, _) => ("(", ")"),
        };
        let inner = join_signed(inner);
        parts.push((
            false,
            format!("{}{}{l}{inner}{r}", atom(&f, style), sep(style)),
        ));
        rest = without;
    }
    for (atoms, c) in rest {
        parts.push((c < 0.0, product_body(&atoms, c.abs(), style)));
    }
    parts
}

fn angle_sum_form(p: &Poly, style: &Style) -> String {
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

/// Break printed text into lines of at most `width` characters where possible, at the
/// ` + ` / ` - ` between terms: outside parentheses first, inside them only for a term that
/// is longer than `width` alone. Continuation lines start with `indent`; a term that
/// cannot be split stays whole.
pub fn break_lines(text: &str, width: usize, indent: &str) -> Vec<String> {
    let pieces = split_terms(text, width, 0);
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for p in pieces {
        if !cur.is_empty() && cur.chars().count() + 1 + p.chars().count() > width {
            lines.push(std::mem::take(&mut cur));
            cur.push_str(indent);
            cur.push_str(&p);
        } else {
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(&p);
        }
    }
    lines.push(cur);
    lines
}

/// `text` cut before each ` + ` / ` - ` at parenthesis depth `depth`; pieces longer than
/// `width` are cut again one level deeper (up to four levels).
fn split_terms(text: &str, width: usize, depth: usize) -> Vec<String> {
    let b = text.as_bytes();
    let mut pieces = Vec::new();
    let (mut start, mut d, mut i) = (0, 0usize, 0);
    while i < b.len() {
        match b[i] {
            b'(' => d += 1,
            b')' => d = d.saturating_sub(1),
            b' ' if d == depth
                && i > start
                && i + 2 < b.len()
                && matches!(b[i + 1], b'+' | b'-')
                && b[i + 2] == b' ' =>
            {
                pieces.push(text[start..i].to_string());
                start = i + 1;
                i += 2;
            }
            _ => {}
        }
        i += 1;
    }
    pieces.push(text[start..].to_string());
    if depth >= 4 {
        return pieces;
    }
    pieces
        .into_iter()
        .flat_map(|p| {
            if p.chars().count() > width {
                split_terms(&p, width, depth + 1)
            } else {
                vec![p]
            }
        })
        .collect()
}
