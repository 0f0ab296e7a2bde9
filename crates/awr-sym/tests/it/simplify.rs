//! Table-driven simplification tests: each left side canonicalises to the printed right
//! side (angle sums, exact zeros, π multiples, products of rotation factors).

use awr_sym::{Expr, print};

macro_rules! simplifies {
    ($($name:ident: $input:literal => $output:literal,)*) => {
        $(
            #[test]
            fn $name() {
                let e = Expr::parse($input).unwrap();
                assert_eq!(print::text(&e), $output, "{}", $input);
            }
        )*
    };
}

simplifies! {
    sum_of_angles: "sin(a)*cos(b) + cos(a)*sin(b)" => "sin(a + b)",
    cos_sum: "cos(a)*cos(b) - sin(a)*sin(b)" => "cos(a + b)",
    difference: "sin(a)*cos(b) - cos(a)*sin(b)" => "sin(a - b)",
    pythagoras: "sin(x)^2 + cos(x)^2" => "1",
    pythagoras_scaled: "l0*sin(x)^2 + l0*cos(x)^2 - l0" => "0",
    exact_zero: "sin(a + b) - sin(a)*cos(b) - cos(a)*sin(b)" => "0",
    double_angle: "2*sin(x)*cos(x)" => "sin(2*x)",
    cos_double: "cos(x)^2 - sin(x)^2" => "cos(2*x)",
    negative_angle_sin: "sin(b - a)" => "-sin(a - b)",
    negative_angle_cos: "cos(b - a)" => "cos(a - b)",
    pi_half_cos: "cos(x + pi/2)" => "-sin(x)",
    pi_half_sin: "sin(x + pi/2)" => "cos(x)",
    pi_shift: "sin(x + pi) + sin(x)" => "0",
    two_pi_thirds: "cos(2*pi/3)" => "-0.5",
    pi_sixth: "sin(pi/6)" => "0.5",
    two_pi: "cos(x + 2*pi) - cos(x)" => "0",
    three_rotations: "cos(a)*cos(b)*cos(c) - sin(a)*sin(b)*cos(c) - sin(a)*cos(b)*sin(c) - cos(a)*sin(b)*sin(c)" => "cos(a + b + c)",
    roamer_p13: "l0*(sin(t0+t1+t2)*cos(t0) - cos(t0+t1+t2)*sin(t0)) + l1*(sin(t0+t1+t2)*cos(t0+t1) - cos(t0+t1+t2)*sin(t0+t1))" => "l0*sin(t1 + t2) + l1*sin(t2)",
    polynomial: "(a + b)^2 - a^2 - b^2" => "2*a*b",
    mixed: "l1*cos(q)*(cos(q)^2 + sin(q)^2)" => "l1*cos(q)",
    quotient_folds_constant: "(2*x)/4" => "0.5*x",
    sqrt_const: "sqrt(4)" => "2",
}

/// Products of k planar rotation matrices collapse to the rotation of the angle sum.
#[test]
fn products_of_three_to_six_rotations() {
    for k in 3..=6 {
        let mut r = [[Expr::one(), Expr::zero()], [Expr::zero(), Expr::one()]];
        let mut angle = String::new();
        for i in 0..k {
            let t = Expr::sym(&format!("q{i}"));
            let (c, s) = (t.cos(), t.sin());
            let f = [[c.clone(), s.neg()], [s, c]];
            let mut n = r.clone();
            for (a, row) in n.iter_mut().enumerate() {
                for (b, cell) in row.iter_mut().enumerate() {
                    *cell = &(&r[a][0] * &f[0][b]) + &(&r[a][1] * &f[1][b]);
                }
            }
            r = n;
            angle += &format!("{}q{i}", if i == 0 { "" } else { " + " });
        }
        assert_eq!(print::text(&r[0][0]), format!("cos({angle})"));
        assert_eq!(print::text(&r[1][0]), format!("sin({angle})"));
        assert_eq!(print::text(&r[0][1]), format!("-sin({angle})"));
    }
}

/// 3-D rotations about different axes: R·Rᵀ is exactly the identity.
#[test]
fn spatial_rotation_is_orthogonal() {
    let rz = |t: &Expr| {
        [
            [t.cos(), t.sin().neg(), Expr::zero()],
            [t.sin(), t.cos(), Expr::zero()],
            [Expr::zero(), Expr::zero(), Expr::one()],
        ]
    };
    let rx = |t: &Expr| {
        [
            [Expr::one(), Expr::zero(), Expr::zero()],
            [Expr::zero(), t.cos(), t.sin().neg()],
            [Expr::zero(), t.sin(), t.cos()],
        ]
    };
    let mul = |a: &[[Expr; 3]; 3], b: &[[Expr; 3]; 3]| -> [[Expr; 3]; 3] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                (0..3).fold(Expr::zero(), |acc, k| &acc + &(&a[i][k] * &b[k][j]))
            })
        })
    };
    let mut r = rz(&Expr::sym("a"));
    for (i, n) in ["b", "c", "d", "e", "f"].iter().enumerate() {
        let t = Expr::sym(n);
        r = mul(&r, &if i % 2 == 0 { rx(&t) } else { rz(&t) });
    }
    let rt: [[Expr; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| r[j][i].clone()));
    let id = mul(&r, &rt);
    for (i, row) in id.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert_eq!(
                x.as_constant(),
                Some(if i == j { 1.0 } else { 0.0 }),
                "({i},{j}) = {x:?}"
            );
        }
    }
}

#[test]
fn compact_printing_reads_like_the_paper() {
    use awr_sym::{Style, Symbol};
    let labels = [("t0", "0"), ("t1", "1"), ("t2", "2")]
        .iter()
        .map(|(s, l)| (Symbol::new(s), l.to_string()))
        .collect();
    let style = Style::text().compact(labels);
    let e = Expr::parse("l0*sin(t1+t2) + l1*sin(t2)").unwrap();
    assert_eq!(print::print(&e, &style), "l0 s12 + l1 s2");
    let e = Expr::parse("-l1*cos(t2) - l2").unwrap();
    assert_eq!(print::print(&e, &style), "-l1 c2 - l2");
    let e = Expr::parse("cos(t0+t1+t2)").unwrap();
    assert_eq!(print::print(&e, &style), "c012");
    let latex = Style::latex().compact(style.labels.clone());
    assert_eq!(
        print::print(&Expr::parse("l0*sin(t1+t2)").unwrap(), &latex),
        "l_{0} s_{12}"
    );
    assert_eq!(
        print::print(&Expr::parse("theta0_1 * sin(a)").unwrap(), &Style::latex()),
        "\\theta_{0,1} \\sin(a)"
    );
}

#[test]
fn overflow_is_an_error_not_a_hang() {
    // (Σ cos(qi))^k grows combinatorially; the engine stops at MAX_TERMS.
    let mut s = Expr::zero();
    for i in 0..40 {
        s = &s + &Expr::sym(&format!("q{i}")).cos();
    }
    let mut p = Expr::one();
    for _ in 0..6 {
        p = &p * &s;
        if p.is_overflow() {
            break;
        }
    }
    assert!(p.is_overflow());
    let prog = awr_sym::Program::build(&[], &[p]);
    assert_eq!(prog, Err(awr_sym::SlpError::Overflow));
}

#[test]
fn parse_errors_are_reported() {
    assert!(Expr::parse("sin(").is_err());
    assert!(Expr::parse("a +* b").is_err());
    assert!(Expr::parse("a ^ x").is_err());
    assert!(Expr::parse("(a").is_err());
    // Found by fuzzing: the expansion took over 10 s before the parser looked further (its
    // time is benchmarked in benches/canonical.rs, `fuzz_parse_error`).
    assert!(Expr::parse("sin((i-b-c-a)^56*0/3 c1").is_err());
    assert!(Expr::parse("(a+b)^64").is_ok());
}

/// Commutative nodes are sorted: every order of the parts is one expression (equal,
/// same hash, same text), whatever arena the parts were built in.
#[test]
fn commutative_nodes_are_sorted() {
    use std::hash::{DefaultHasher, Hash, Hasher};
    let h = |e: &Expr| {
        let mut s = DefaultHasher::new();
        e.hash(&mut s);
        s.finish()
    };
    for (a, b) in [
        ("sqrt(x) + sqrt(y)", "sqrt(y) + sqrt(x)"),
        ("sqrt(x)*sqrt(y)", "sqrt(y)*sqrt(x)"),
        ("1/x + sqrt(y) + 2", "2 + sqrt(y) + 1/x"),
        ("sqrt(x)*2*sqrt(y)*sin(x*y)", "sin(y*x)*sqrt(y)*sqrt(x)*2"),
        (
            "sqrt(a) + sqrt(b) + sqrt(c)",
            "sqrt(c) + (sqrt(a) + sqrt(b))",
        ),
        ("(sqrt(x) + sqrt(y))/z", "(sqrt(y) + sqrt(x))/z"),
        ("sqrt(sqrt(x) + sqrt(y))", "sqrt(sqrt(y) + sqrt(x))"),
        ("cos(sqrt(x)*sqrt(y)) + 1/x", "1/x + cos(sqrt(y)*sqrt(x))"),
    ] {
        let (x, y) = (Expr::parse(a).unwrap(), Expr::parse(b).unwrap());
        assert_eq!(x, y, "{a} vs {b}");
        assert_eq!(h(&x), h(&y), "{a} vs {b}");
        assert_eq!(print::text(&x), print::text(&y), "{a} vs {b}");
    }
    // Built in one arena, or in two and combined: the same expression.
    let one = Expr::parse("sqrt(x) + sqrt(y)").unwrap();
    let two = &Expr::parse("sqrt(y)").unwrap() + &Expr::parse("sqrt(x)").unwrap();
    assert_eq!(one, two);
    assert_ne!(one, Expr::parse("sqrt(x) + sqrt(z)").unwrap());
}

/// A NaN never vanishes: not into an exact zero, not by multiplication with zero, not in a
/// sum, not by division by zero.
#[test]
fn nan_never_vanishes() {
    let nan = Expr::constant(f64::NAN);
    assert!(!nan.is_zero());
    assert!(nan.as_constant().is_some_and(f64::is_nan));
    let x = Expr::sym("x");
    for e in [
        nan.clone(),
        &nan * &Expr::zero(),
        &Expr::zero() * &nan,
        &(&x + &nan) - &x,
        &nan - &nan,
        &(&x * &nan) * &Expr::zero(),
        Expr::zero().div(&Expr::zero()),
        Expr::constant(f64::INFINITY).scale(0.0),
        &Expr::constant(f64::INFINITY) - &Expr::constant(f64::INFINITY),
    ] {
        assert!(!e.is_zero(), "{e:?}");
        assert!(e.eval(&|_| 1.0).is_nan(), "{e:?}");
    }
    assert!(Expr::one().div(&Expr::zero()).as_constant() == Some(f64::INFINITY));
    let p = awr_sym::Program::build_factored(&[awr_sym::Symbol::new("x")], &[&x * &nan]).unwrap();
    assert!(p.eval(&[1.0])[0].is_nan());
}

/// `Poly::subs` of a 19 999-term polynomial is right (it was quadratic: 20 000 terms took
/// minutes; its time, now milliseconds, is benchmarked in benches/canonical.rs,
/// `substitution`).
#[test]
fn substitution_of_many_terms() {
    use awr_sym::{Poly, Symbol};
    let (a, b) = (Symbol::new("a"), Symbol::new("b"));
    let mut p = Poly::zero();
    for i in 1..20_000 {
        p.add_assign(
            &Poly::sin_of(&[(a.clone(), i)])
                .mul(&Poly::symbol(&b))
                .unwrap(),
        );
    }
    assert_eq!(p.len(), 19_999);
    let s = p.subs(&|s| (s.name() == "b").then_some(2.0));
    assert_eq!(s.len(), 19_999);
    let (x, y) = (
        s.eval(&|_| 0.3),
        p.eval(&|v| if v.name() == "b" { 2.0 } else { 0.3 }),
    );
    assert!((x - y).abs() < 1e-9, "{x} vs {y}");
    assert!(!s.symbols().iter().any(|v| v.name() == "b"));
}

/// The product form no longer expands `sin`/`cos` of a `k`-symbol angle into `2^(k−1)`
/// products: a 20-joint chain's angle costs operations linear in `k`.
#[test]
fn product_form_is_linear_in_the_angle_length() {
    let names: Vec<String> = (0..20).map(|i| format!("q{i}")).collect();
    let text = names.join(" + ");
    let e = Expr::parse(&format!("l*sin({text}) + cos({text})")).unwrap();
    let inputs: Vec<awr_sym::Symbol> = names
        .iter()
        .chain(std::iter::once(&"l".to_string()))
        .map(|n| awr_sym::Symbol::new(n))
        .collect();
    let p = awr_sym::Program::build_factored(&inputs, std::slice::from_ref(&e)).unwrap();
    let c = p.counts();
    assert!(c.add + c.mul < 200, "{c}");
    assert_eq!(c.sin_cos, 20);
    let x: Vec<f64> = (0..21).map(|i| 0.1 * f64::from(i) - 0.7).collect();
    let want = e.eval(&|s| x[inputs.iter().position(|i| i == s).unwrap()]);
    assert!((p.eval(&x)[0] - want).abs() < 1e-12);
}

/// Spatial entries print in product form when that is shorter (single-angle factors, the
/// most shared one pulled out first); the angle-sum form stays where it is shorter.
#[test]
fn product_form_printing() {
    use awr_sym::{Style, Symbol};
    let labels = [("a", "0"), ("b", "1"), ("c", "2")]
        .iter()
        .map(|(s, l)| (Symbol::new(s), l.to_string()))
        .collect();
    let style = Style::text().compact(labels).product_form(true);
    for (input, want) in [
        (
            "cos(a)*(x*sin(b) + y*cos(b) + w*sin(c))",
            "c0 (w s2 + x s1 + y c1)",
        ),
        ("l*sin(a + b + c)", "l s012"),
        ("cos(a)*cos(b) - sin(a)*sin(b)*2", "-2 s0 s1 + c0 c1"),
        ("0.5*sin(a)*sin(b)*cos(c)", "0.5 s0 s1 c2"),
    ] {
        let e = Expr::parse(input).unwrap();
        assert_eq!(print::print(&e, &style), want, "{input}");
    }
    // Outside parentheses first; inside only a term longer than the width.
    let lines = print::break_lines("a + sin(b + c) - e + f", 12, "  ");
    assert_eq!(
        lines,
        ["a", "  + sin(b + c)", "  - e + f"].map(String::from)
    );
    let lines = print::break_lines("a + sin(b + c + d) - e + f", 12, "  ");
    assert_eq!(
        lines,
        ["a + sin(b", "  + c + d)", "  - e + f"].map(String::from)
    );
}

#[test]
fn nested_powers_differentiate_and_evaluate() {
    // Fuzzing found this: three nested `^64` of bases holding an opaque `sin` are 64-fold
    // product trees; without shared sub-derivatives `diff` took 20 s and evaluating the
    // derivative 1.6 s. Each shared node is now differentiated and evaluated once (the
    // time is benchmarked in benches/canonical.rs, `nested_powers_diff_eval`).
    let text = "l5*sin(lbc1*nis*x*c*x*cl5*sin(lbc1*nis*x*c*xc*x*cl5*sin(lbc1*nis*x*c*x*clos + C)^64 +sioo*clos + C)^64 +sioos + C)^64 +sioYl";
    let e = awr_sym::Expr::parse(text).unwrap();
    let x = awr_sym::Symbol::new("x");
    let d = e.diff(&x);
    let v = d.eval(&|_| 0.5);
    // The derivative is right: compare with a central difference in x.
    let at = |xv: f64| e.eval(&|s: &awr_sym::Symbol| if s.name() == "x" { xv } else { 0.5 });
    let h = 1e-6;
    let fd = (at(0.5 + h) - at(0.5 - h)) / (2.0 * h);
    assert!(
        (v - fd).abs() <= 1e-5 * (1.0 + fd.abs()),
        "d/dx = {v}, central difference {fd}"
    );
}
