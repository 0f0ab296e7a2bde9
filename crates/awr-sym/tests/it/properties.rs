//! Property tests: canonicalisation preserves values, random rewritings give identical
//! canonical text, derivatives match central differences, straight-line programs evaluate
//! equal to their source expressions.

use awr_sym::{Expr, Program, Symbol, print};
use proptest::prelude::*;

const SYMS: [&str; 4] = ["a", "b", "c", "l"];

/// An unsimplified expression tree, evaluated directly as the reference.
#[derive(Debug, Clone)]
enum T {
    Sym(usize),
    Const(i8),
    Add(Box<T>, Box<T>),
    Sub(Box<T>, Box<T>),
    Mul(Box<T>, Box<T>),
    Sin(Vec<(usize, i8)>, i8),
    Cos(Vec<(usize, i8)>, i8),
}

fn angle() -> impl Strategy<Value = (Vec<(usize, i8)>, i8)> {
    (prop::collection::vec((0usize..3, -2i8..=2), 1..3), -4i8..=4)
}

fn tree() -> impl Strategy<Value = T> {
    let leaf = prop_oneof![
        (0usize..4).prop_map(T::Sym),
        (-3i8..=3).prop_map(T::Const),
        angle().prop_map(|(a, k)| T::Sin(a, k)),
        angle().prop_map(|(a, k)| T::Cos(a, k)),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(x, y)| T::Add(Box::new(x), Box::new(y))),
            (inner.clone(), inner.clone()).prop_map(|(x, y)| T::Sub(Box::new(x), Box::new(y))),
            (inner.clone(), inner).prop_map(|(x, y)| T::Mul(Box::new(x), Box::new(y))),
        ]
    })
}

/// The angle's constant part is k·π/6, exercising exact constant angles.
fn phase(k: i8) -> f64 {
    k as f64 * std::f64::consts::PI / 6.0
}

fn eval(t: &T, x: &[f64]) -> f64 {
    let ang =
        |a: &[(usize, i8)], k: i8| a.iter().map(|(i, n)| *n as f64 * x[*i]).sum::<f64>() + phase(k);
    match t {
        T::Sym(i) => x[*i],
        T::Const(c) => *c as f64,
        T::Add(p, q) => eval(p, x) + eval(q, x),
        T::Sub(p, q) => eval(p, x) - eval(q, x),
        T::Mul(p, q) => eval(p, x) * eval(q, x),
        T::Sin(a, k) => ang(a, *k).sin(),
        T::Cos(a, k) => ang(a, *k).cos(),
    }
}

fn build(t: &T, swap: bool) -> Expr {
    let ang = |a: &[(usize, i8)], k: i8| {
        a.iter().fold(Expr::constant(phase(k)), |acc, (i, n)| {
            &acc + &Expr::sym(SYMS[*i]).scale(*n as f64)
        })
    };
    match t {
        T::Sym(i) => Expr::sym(SYMS[*i]),
        T::Const(c) => Expr::constant(*c as f64),
        T::Add(p, q) if swap => &build(q, swap) + &build(p, swap),
        T::Add(p, q) => &build(p, swap) + &build(q, swap),
        T::Sub(p, q) if swap => &build(q, swap).neg() + &build(p, swap),
        T::Sub(p, q) => &build(p, swap) - &build(q, swap),
        T::Mul(p, q) if swap => &build(q, swap) * &build(p, swap),
        T::Mul(p, q) => &build(p, swap) * &build(q, swap),
        // The rewritten form expands sin/cos of a sum by the angle-sum identity by hand.
        T::Sin(a, k) if swap && a.len() > 1 => {
            let (h, t) = (ang(&a[..1], 0), ang(&a[1..], *k));
            &(&h.sin() * &t.cos()) + &(&h.cos() * &t.sin())
        }
        T::Cos(a, k) if swap && a.len() > 1 => {
            let (h, t) = (ang(&a[..1], 0), ang(&a[1..], *k));
            &(&h.cos() * &t.cos()) - &(&h.sin() * &t.sin())
        }
        T::Sin(a, k) => ang(a, *k).sin(),
        T::Cos(a, k) => ang(a, *k).cos(),
    }
}

fn lookup(x: &[f64]) -> impl Fn(&Symbol) -> f64 + '_ {
    move |s| x[SYMS.iter().position(|n| *n == s.name()).unwrap()]
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + a.abs().max(b.abs()))
}

fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-3.0f64..3.0, 4)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_keeps_the_value(t in tree(), x in point()) {
        let e = build(&t, false);
        prop_assert!(close(e.eval(&lookup(&x)), eval(&t, &x), 1e-12), "{} vs {}", e.eval(&lookup(&x)), eval(&t, &x));
    }

    #[test]
    fn rewritings_give_identical_canonical_text(t in tree()) {
        let a = print::text(&build(&t, false));
        let b = print::text(&build(&t, true));
        prop_assert_eq!(a, b);
    }

    #[test]
    fn derivative_matches_central_difference(t in tree(), x in point(), var in 0usize..4) {
        let e = build(&t, false);
        let d = e.diff(&Symbol::new(SYMS[var]));
        let h = 1e-5;
        let mut xp = x.clone();
        xp[var] += h;
        let mut xm = x.clone();
        xm[var] -= h;
        let fd = (eval(&t, &xp) - eval(&t, &xm)) / (2.0 * h);
        let scale = 1.0 + e.eval(&lookup(&x)).abs();
        prop_assert!((d.eval(&lookup(&x)) - fd).abs() < 1e-6 * scale * (1.0 + fd.abs()), "{} vs {}", d.eval(&lookup(&x)), fd);
    }

    #[test]
    fn substitution_keeps_the_value(t in tree(), x in point(), which in 0usize..4) {
        let e = build(&t, false);
        let s = e.subs(&|sym| (sym.name() == SYMS[which]).then_some(x[which]));
        prop_assert!(!s.as_poly().is_some_and(|p| p.symbols().iter().any(|y| y.name() == SYMS[which])));
        prop_assert!(close(s.eval(&lookup(&x)), e.eval(&lookup(&x)), 1e-12));
    }

    #[test]
    fn straight_line_program_equals_its_expressions(ts in prop::collection::vec(tree(), 1..6), x in point()) {
        let es: Vec<Expr> = ts.iter().map(|t| build(t, false)).collect();
        let inputs: Vec<Symbol> = SYMS.iter().map(|s| Symbol::new(s)).collect();
        let p = Program::build(&inputs, &es).unwrap();
        let got = p.eval(&x);
        for (e, g) in es.iter().zip(got) {
            prop_assert!(close(e.eval(&lookup(&x)), g, 1e-12), "{} vs {}", e.eval(&lookup(&x)), g);
        }
    }

    #[test]
    fn product_form_program_equals_its_expressions(ts in prop::collection::vec(tree(), 1..6), x in point()) {
        let es: Vec<Expr> = ts.iter().map(|t| build(t, false)).collect();
        let inputs: Vec<Symbol> = SYMS.iter().map(|s| Symbol::new(s)).collect();
        let p = Program::build_factored(&inputs, &es).unwrap();
        let got = p.eval(&x);
        for (e, g) in es.iter().zip(got) {
            prop_assert!(close(e.eval(&lookup(&x)), g, 1e-10), "{} vs {}", e.eval(&lookup(&x)), g);
        }
    }
}

/// Product form of a spatial-looking entry: c(a+b+c) expands to four products, and a sum of
/// the four angle combinations a product of three factors.
#[test]
fn product_form_factors_angle_combinations() {
    let inputs: Vec<Symbol> = ["a", "b", "c"].iter().map(|s| Symbol::new(s)).collect();
    let e = awr_sym::Expr::parse("cos(a+b+c) + cos(a+b-c) + cos(a-b+c) + cos(a-b-c)").unwrap();
    let p = Program::build_factored(&inputs, std::slice::from_ref(&e)).unwrap();
    let c = p.counts();
    assert_eq!((c.add, c.sin_cos), (0, 3), "4 cos a cos b cos c: {c}");
    assert!(c.mul <= 3, "{c}");
    let x = [0.3, -1.1, 2.0];
    assert!((p.eval(&x)[0] - 4.0 * x[0].cos() * x[1].cos() * x[2].cos()).abs() < 1e-12);
}

#[test]
fn program_shares_sin_cos_and_angle_prefixes() {
    // The ROAMeR branch: c012, s012, s12, c12, s2, c2 from three sin_cos calls.
    let es: Vec<Expr> = [
        "cos(t0+t1+t2)",
        "sin(t0+t1+t2)",
        "l0*sin(t1+t2) + l1*sin(t2)",
        "l0*cos(t1+t2) + l1*cos(t2) + l2",
    ]
    .iter()
    .map(|s| Expr::parse(s).unwrap())
    .collect();
    let inputs: Vec<Symbol> = ["t0", "t1", "t2", "l0", "l1", "l2"]
        .iter()
        .map(|s| Symbol::new(s))
        .collect();
    let p = Program::build(&inputs, &es).unwrap();
    let c = p.counts();
    assert_eq!(c.sin_cos, 3, "{c}");
    assert!(c.mul <= 12 && c.add <= 8, "{c}");
    assert!(
        p.insts.iter().any(|i| i.name == "c_t0_t1_t2"),
        "{:?}",
        p.insts.iter().map(|i| &i.name).collect::<Vec<_>>()
    );
}

#[test]
fn structural_zeros_are_not_computed() {
    let es = vec![
        Expr::parse("sin(a)^2 + cos(a)^2 - 1").unwrap(),
        Expr::parse("0*b").unwrap(),
    ];
    let p = Program::build(&[Symbol::new("a"), Symbol::new("b")], &es).unwrap();
    assert!(p.insts.is_empty());
    assert_eq!(p.outputs, vec![awr_sym::Operand::Const(0.0); 2]);
}
