//! Benchmarks of the canonical form: the product of k spatial rotation matrices
//! (alternating z and x axes, k = 1..8), and a straight-line program of the result.

use awr_sym::{Expr, Program, Symbol};

fn main() {
    divan::main();
}

type M3 = [[Expr; 3]; 3];

fn rot(axis: usize, t: &Expr) -> M3 {
    let (c, s) = (t.cos(), t.sin());
    let (z, o) = (Expr::zero(), Expr::one());
    if axis == 0 {
        [
            [c.clone(), s.neg(), z.clone()],
            [s, c, z.clone()],
            [z.clone(), z, o],
        ]
    } else {
        [
            [o, z.clone(), z.clone()],
            [z.clone(), c.clone(), s.neg()],
            [z, s, c],
        ]
    }
}

fn mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| (0..3).fold(Expr::zero(), |acc, k| &acc + &(&a[i][k] * &b[k][j])))
    })
}

fn chain(k: usize, tag: usize) -> M3 {
    // Fresh symbol names per call so interning caches do not short-cut the work.
    let mut r = rot(0, &Expr::sym(&format!("q{tag}_0")));
    for i in 1..k {
        r = mul(&r, &rot(i % 2, &Expr::sym(&format!("q{tag}_{i}"))));
    }
    r
}

#[divan::bench(args = [1, 2, 3, 4, 5, 6, 7, 8])]
fn rotation_product(bencher: divan::Bencher, k: usize) {
    let mut tag = 0;
    bencher.bench_local(|| {
        tag += 1;
        chain(k, tag)
    });
}

#[divan::bench(args = [2, 4, 6])]
fn straight_line_program(bencher: divan::Bencher, k: usize) {
    let r = chain(k, 0);
    let outs: Vec<Expr> = r.iter().flatten().cloned().collect();
    let inputs: Vec<Symbol> = (0..k).map(|i| Symbol::new(&format!("q0_{i}"))).collect();
    bencher.bench_local(|| Program::build(&inputs, &outs).unwrap());
}

/// The fuzz input whose expansion took over 10 s before the parser looked further (now it
/// fails at once; the test `parse_errors_are_reported` checks the error).
#[divan::bench]
fn fuzz_parse_error() -> bool {
    Expr::parse(divan::black_box("sin((i-b-c-a)^56*0/3 c1")).is_err()
}

/// `Poly::subs` of a 19 999-term polynomial: linear in the terms (quadratic, it took
/// minutes; the test `substitution_of_many_terms` checks the result).
#[divan::bench(sample_count = 10)]
fn substitution(bencher: divan::Bencher) {
    use awr_sym::Poly;
    let (a, b) = (Symbol::new("a"), Symbol::new("b"));
    let mut p = Poly::zero();
    for i in 1..20_000 {
        p.add_assign(
            &Poly::sin_of(&[(a.clone(), i)])
                .mul(&Poly::symbol(&b))
                .unwrap(),
        );
    }
    bencher.bench_local(|| p.subs(&|s| (s.name() == "b").then_some(2.0)));
}

/// The fuzz-found nested `^64` powers around an opaque `sin`: `diff` and the derivative's
/// evaluation share every sub-derivative (without that, 20 s and 1.6 s; the test
/// `nested_powers_differentiate_and_evaluate` checks the derivative).
#[divan::bench(sample_count = 10)]
fn nested_powers_diff_eval(bencher: divan::Bencher) {
    let text = "l5*sin(lbc1*nis*x*c*x*cl5*sin(lbc1*nis*x*c*xc*x*cl5*sin(lbc1*nis*x*c*x*clos + C)^64 +sioo*clos + C)^64 +sioos + C)^64 +sioYl";
    let e = Expr::parse(text).unwrap();
    let x = Symbol::new("x");
    bencher.bench_local(|| e.diff(&x).eval(&|_| 0.5));
}
