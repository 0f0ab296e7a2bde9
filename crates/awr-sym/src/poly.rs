//! The canonical form: trigonometric polynomials
//! `Σ coeff · monomial · {1 | cos(angle) | sin(angle)}`, where a monomial is a product of
//! symbol powers and an angle an integer combination of symbols, `Σ nⱼ θⱼ`.
//!
//! Products are expanded with product-to-sum identities, so every trig polynomial has
//! exactly one representation (the Fourier basis is linearly independent): `sin(a+b)` and
//! `sin a cos b + cos a sin b` are the same map, `s² + c²` is the constant 1, and a zero is
//! an empty map. Angles are normalised so their first coefficient (by symbol name) is
//! positive (`cos(−x) = cos x`, `sin(−x) = −sin x`).
//!
//! Coefficients are `f64`. Every operation on dyadic rationals (integers, halves — what
//! product-to-sum produces) is exact, so symbolic models (named parameters) are canonical
//! exactly. Numbers from files (URDF offsets, `cos` of a constant angle) are rounded as
//! `f64`; a coefficient whose magnitude falls to [`ZERO_TOL`] or below is dropped, so
//! rounding residue (`cos²c + sin²c − 1 ≈ 1e-16`) does not survive as noise. Constant
//! angles that are multiples of π/12 use exact tabled values for sin and cos.

use crate::symbol::Symbol;
use std::collections::BTreeMap;

/// Coefficients at or below this magnitude are zero.
pub const ZERO_TOL: f64 = 1e-13;

/// Largest number of terms a product may produce before the engine refuses.
pub const MAX_TERMS: usize = 200_000;

/// Product of symbol powers, sorted by symbol.
pub type Monomial = Vec<(Symbol, u32)>;
/// Integer combination of symbols, sorted by symbol, no zero coefficients.
pub type Angle = Vec<(Symbol, i32)>;

/// The trigonometric factor of a term.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Trig {
    /// No trigonometric factor.
    One,
    /// `cos(angle)`.
    Cos(Angle),
    /// `sin(angle)`.
    Sin(Angle),
}

/// A term's key: monomial and trigonometric factor.
pub type Key = (Monomial, Trig);

/// A trigonometric polynomial in canonical form.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Poly {
    pub(crate) terms: BTreeMap<Key, f64>,
}

impl Eq for Poly {}

impl std::hash::Hash for Poly {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        for (k, c) in &self.terms {
            k.hash(h);
            c.to_bits().hash(h);
        }
    }
}

fn add_angles(a: &Angle, b: &Angle, sign: i32) -> Angle {
    let mut out: BTreeMap<Symbol, i32> = a.iter().cloned().collect();
    for (s, n) in b {
        *out.entry(s.clone()).or_insert(0) += sign * n;
    }
    out.into_iter().filter(|(_, n)| *n != 0).collect()
}

/// Normalise `cos|sin(angle)` with coefficient `c`: returns the canonical trig and factor.
fn normal(cos: bool, angle: Angle, c: f64) -> Option<(Trig, f64)> {
    if angle.is_empty() {
        return if cos { Some((Trig::One, c)) } else { None };
    }
    if angle[0].1 < 0 {
        let flipped: Angle = angle.into_iter().map(|(s, n)| (s, -n)).collect();
        return Some(if cos {
            (Trig::Cos(flipped), c)
        } else {
            (Trig::Sin(flipped), -c)
        });
    }
    Some(if cos {
        (Trig::Cos(angle), c)
    } else {
        (Trig::Sin(angle), c)
    })
}

fn mul_mono(a: &Monomial, b: &Monomial) -> Monomial {
    if a.is_empty() {
        return b.clone();
    }
    if b.is_empty() {
        return a.clone();
    }
    let mut out: BTreeMap<Symbol, u32> = a.iter().cloned().collect();
    for (s, n) in b {
        *out.entry(s.clone()).or_insert(0) += n;
    }
    out.into_iter().collect()
}

/// Product of two trig factors as a sum of (trig, factor) pairs.
fn mul_trig(a: &Trig, b: &Trig) -> Vec<(Trig, f64)> {
    use Trig::*;
    let half = |x: Vec<(bool, Angle, f64)>| -> Vec<(Trig, f64)> {
        x.into_iter()
            .filter_map(|(cos, ang, c)| normal(cos, ang, c))
            .collect()
    };
    match (a, b) {
        (One, t) | (t, One) => vec![(t.clone(), 1.0)],
        (Cos(x), Cos(y)) => half(vec![
            (true, add_angles(x, y, -1), 0.5),
            (true, add_angles(x, y, 1), 0.5),
        ]),
        (Sin(x), Sin(y)) => half(vec![
            (true, add_angles(x, y, -1), 0.5),
            (true, add_angles(x, y, 1), -0.5),
        ]),
        (Sin(x), Cos(y)) => half(vec![
            (false, add_angles(x, y, 1), 0.5),
            (false, add_angles(x, y, -1), 0.5),
        ]),
        (Cos(x), Sin(y)) => half(vec![
            (false, add_angles(x, y, 1), 0.5),
            (false, add_angles(x, y, -1), -0.5),
        ]),
    }
}

/// `(sin c, cos c)` of a constant, exact for multiples of π/12.
pub fn exact_sin_cos(c: f64) -> (f64, f64) {
    let n = c / (std::f64::consts::PI / 12.0);
    let k = n.round();
    if (n - k).abs() < 1e-12 && k.abs() < 1e9 {
        let k = (k as i64).rem_euclid(24) as usize;
        // sin(kπ/12) for k = 0..6 (0°..90°); others by symmetry.
        let r3 = 3f64.sqrt();
        let r2 = 2f64.sqrt();
        let table = [
            0.0,
            (r3 - 1.0) * r2 / 4.0,
            0.5,
            r2 / 2.0,
            r3 / 2.0,
            (r3 + 1.0) * r2 / 4.0,
            1.0,
        ];
        let sin_k = |k: usize| -> f64 {
            match k {
                0..=6 => table[k],
                7..=12 => table[12 - k],
                13..=18 => -table[k - 12],
                _ => -table[24 - k],
            }
        };
        return (sin_k(k), sin_k((k + 6) % 24));
    }
    c.sin_cos()
}

impl Poly {
    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly::default()
    }
    /// A constant.
    pub fn constant(c: f64) -> Poly {
        let mut p = Poly::zero();
        p.add_term((Vec::new(), Trig::One), c);
        p
    }
    /// A symbol.
    pub fn symbol(s: &Symbol) -> Poly {
        let mut p = Poly::zero();
        p.add_term((vec![(s.clone(), 1)], Trig::One), 1.0);
        p
    }
    /// `cos(angle)` of an integer combination of symbols.
    pub fn cos_of(angle: &[(Symbol, i32)]) -> Poly {
        Self::trig_of(true, angle)
    }
    /// `sin(angle)` of an integer combination of symbols.
    pub fn sin_of(angle: &[(Symbol, i32)]) -> Poly {
        Self::trig_of(false, angle)
    }
    fn trig_of(cos: bool, angle: &[(Symbol, i32)]) -> Poly {
        let ang = add_angles(&Vec::new(), &angle.to_vec(), 1);
        let mut p = Poly::zero();
        if let Some((t, c)) = normal(cos, ang, 1.0) {
            p.add_term((Vec::new(), t), c);
        }
        p
    }
    /// Add `c` to the coefficient of `k`. A coefficient at or below [`ZERO_TOL`] is dropped;
    /// a NaN never is, so a NaN never vanishes into a zero.
    fn add_term(&mut self, k: Key, c: f64) {
        use std::collections::btree_map::Entry;
        match self.terms.entry(k) {
            Entry::Vacant(v) => {
                if c.is_nan() || c.abs() > ZERO_TOL {
                    v.insert(c);
                }
            }
            Entry::Occupied(mut o) => {
                let sum = *o.get() + c;
                if sum.abs() <= ZERO_TOL {
                    o.remove();
                } else {
                    *o.get_mut() = sum;
                }
            }
        }
    }
    /// Whether this is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Whether a coefficient is NaN or infinite.
    pub fn has_non_finite(&self) -> bool {
        self.terms.values().any(|c| !c.is_finite())
    }
    /// Add `o` into `self` in place (linear in `o`'s terms).
    pub fn add_assign(&mut self, o: &Poly) {
        for (k, c) in &o.terms {
            self.add_term(k.clone(), *c);
        }
    }
    /// The constant value, if the polynomial is a constant.
    pub fn as_constant(&self) -> Option<f64> {
        match self.terms.len() {
            0 => Some(0.0),
            1 => self
                .terms
                .iter()
                .next()
                .and_then(|((m, t), c)| (m.is_empty() && *t == Trig::One).then_some(*c)),
            _ => None,
        }
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    /// Whether there are no terms (zero).
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// The terms, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &Trig, f64)> {
        self.terms.iter().map(|((m, t), c)| (m, t, *c))
    }
    /// Sum.
    pub fn add(&self, o: &Poly) -> Poly {
        let (mut big, small) = if self.len() >= o.len() {
            (self.clone(), o)
        } else {
            (o.clone(), self)
        };
        for (k, c) in &small.terms {
            big.add_term(k.clone(), *c);
        }
        big
    }
    /// Scale by a constant.
    pub fn scale(&self, s: f64) -> Poly {
        let mut p = Poly::zero();
        for (k, c) in &self.terms {
            p.add_term(k.clone(), c * s);
        }
        p
    }
    /// Difference.
    pub fn sub(&self, o: &Poly) -> Poly {
        self.add(&o.scale(-1.0))
    }
    /// Product, or `None` past [`MAX_TERMS`] terms.
    pub fn mul(&self, o: &Poly) -> Option<Poly> {
        // 0 · NaN (or ∞) is NaN, not an exact zero.
        if (self.is_zero() && o.has_non_finite()) || (o.is_zero() && self.has_non_finite()) {
            return Some(Poly::constant(f64::NAN));
        }
        if self.len().saturating_mul(o.len()).saturating_mul(2) > MAX_TERMS * 4 {
            return None;
        }
        let mut p = Poly::zero();
        for ((ma, ta), ca) in &self.terms {
            for ((mb, tb), cb) in &o.terms {
                let m = mul_mono(ma, mb);
                for (t, f) in mul_trig(ta, tb) {
                    p.add_term((m.clone(), t), ca * cb * f);
                }
            }
            if p.len() > MAX_TERMS {
                return None;
            }
        }
        Some(p)
    }
    /// Whether the polynomial is `c + Σ nⱼ θⱼ` with integer `nⱼ` (an angle).
    pub fn as_angle(&self) -> Option<(Angle, f64)> {
        let mut angle = Vec::new();
        let mut constant = 0.0;
        for ((m, t), c) in &self.terms {
            if *t != Trig::One {
                return None;
            }
            match m.as_slice() {
                [] => constant = *c,
                [(s, 1)] if c.fract() == 0.0 && c.abs() < 1e6 => angle.push((s.clone(), *c as i32)),
                _ => return None,
            }
        }
        Some((angle, constant))
    }
    /// `cos` of `angle + constant` expanded by the angle-sum identity.
    pub fn cos_shifted(angle: &Angle, constant: f64) -> Poly {
        let (s, c) = exact_sin_cos(constant);
        Poly::cos_of(angle)
            .scale(c)
            .sub(&Poly::sin_of(angle).scale(s))
    }
    /// `sin` of `angle + constant` expanded by the angle-sum identity.
    pub fn sin_shifted(angle: &Angle, constant: f64) -> Poly {
        let (s, c) = exact_sin_cos(constant);
        Poly::sin_of(angle)
            .scale(c)
            .add(&Poly::cos_of(angle).scale(s))
    }
    /// Derivative with respect to a symbol.
    pub fn diff(&self, x: &Symbol) -> Poly {
        let mut p = Poly::zero();
        for ((m, t), c) in &self.terms {
            // d(monomial) · trig
            if let Some(i) = m.iter().position(|(s, _)| s == x) {
                let n = m[i].1;
                let mut dm = m.clone();
                if n == 1 {
                    dm.remove(i);
                } else {
                    dm[i].1 = n - 1;
                }
                p.add_term((dm, t.clone()), c * n as f64);
            }
            // monomial · d(trig)
            let k = |a: &Angle| a.iter().find(|(s, _)| s == x).map_or(0, |(_, n)| *n);
            match t {
                Trig::One => {}
                Trig::Cos(a) if k(a) != 0 => {
                    p.add_term((m.clone(), Trig::Sin(a.clone())), -c * k(a) as f64)
                }
                Trig::Sin(a) if k(a) != 0 => {
                    p.add_term((m.clone(), Trig::Cos(a.clone())), c * k(a) as f64)
                }
                _ => {}
            }
        }
        p
    }
    /// Evaluate with a lookup for symbol values.
    pub fn eval(&self, value: &dyn Fn(&Symbol) -> f64) -> f64 {
        let mut sum = 0.0;
        for ((m, t), c) in &self.terms {
            let mut x = *c;
            for (s, n) in m {
                x *= value(s).powi(*n as i32);
            }
            let ang = |a: &Angle| a.iter().map(|(s, n)| *n as f64 * value(s)).sum::<f64>();
            match t {
                Trig::One => {}
                Trig::Cos(a) => x *= ang(a).cos(),
                Trig::Sin(a) => x *= ang(a).sin(),
            }
            sum += x;
        }
        sum
    }
    /// Replace symbols that `value` knows by numbers. Linear in the number of terms: each
    /// term's image (at most two terms) is added into one accumulator in place.
    pub fn subs(&self, value: &dyn Fn(&Symbol) -> Option<f64>) -> Poly {
        let mut out = Poly::zero();
        for ((m, t), c) in &self.terms {
            let mut coeff = *c;
            let mut mono = Vec::new();
            for (s, n) in m {
                match value(s) {
                    Some(v) => coeff *= v.powi(*n as i32),
                    None => mono.push((s.clone(), *n)),
                }
            }
            let mut base = Poly::zero();
            base.add_term((mono, Trig::One), coeff);
            let factor = match t {
                Trig::One => Poly::constant(1.0),
                Trig::Cos(a) | Trig::Sin(a) => {
                    let mut rest = Vec::new();
                    let mut shift = 0.0;
                    for (s, n) in a {
                        match value(s) {
                            Some(v) => shift += *n as f64 * v,
                            None => rest.push((s.clone(), *n)),
                        }
                    }
                    if matches!(t, Trig::Cos(_)) {
                        Poly::cos_shifted(&rest, shift)
                    } else {
                        Poly::sin_shifted(&rest, shift)
                    }
                }
            };
            if let Some(p) = base.mul(&factor) {
                out.add_assign(&p);
            }
        }
        out
    }
    /// Symbols occurring anywhere.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut out: Vec<Symbol> = Vec::new();
        for (m, t) in self.terms.keys() {
            out.extend(m.iter().map(|(s, _)| s.clone()));
            if let Trig::Cos(a) | Trig::Sin(a) = t {
                out.extend(a.iter().map(|(s, _)| s.clone()));
            }
        }
        out.sort();
        out.dedup();
        out
    }
}
