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
    // Found by fuzzing: the expansion took over 10 s before the parser looked further.
    let t = std::time::Instant::now();
    assert!(Expr::parse("sin((i-b-c-a)^56*0/3 c1").is_err());
    assert!(t.elapsed() < std::time::Duration::from_secs(1));
    assert!(Expr::parse("(a+b)^64").is_ok());
}

#[test]
fn rust_tokens_compute_the_expression() {
    use quote::quote;
    let e = Expr::parse("2*l0*sin(a + b) - l1").unwrap();
    let t = awr_sym::print::rust_tokens(&e, &|s| {
        let id = proc_macro2::Ident::new(s.name(), proc_macro2::Span::call_site());
        quote!(#id)
    });
    assert_eq!(
        t.to_string(),
        "(0.0 + 2f64 * l0 * (0.0 + 1f64 * a + 1f64 * b) . sin () + - 1f64 * l1)"
    );
}
