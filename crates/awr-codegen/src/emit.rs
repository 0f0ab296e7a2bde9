//! Token emission: a straight-line program as a function body (scalar, or split at one
//! `sin_cos_n` call with its lane form), the matrix fills and docs, and `constraints_dot`;
//! `module.rs` assembles the module from them.

use crate::CodegenError;
use crate::names::{FN_RESERVED, Namer};
use awr_kin::ConstraintModel;
use awr_sym::{Expr, Op, OpCounts, Operand, Program, Style, Symbol, print};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

pub(crate) fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

pub(crate) fn lits_of(v: &[usize]) -> Vec<Literal> {
    v.iter().map(|&x| lit(x)).collect()
}

pub(crate) fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

fn float(c: f64) -> TokenStream {
    float_with(c, true)
}

/// A float literal; negative ones in parentheses when they are an operand.
pub(crate) fn float_with(c: f64, paren: bool) -> TokenStream {
    use std::f64::consts as k;
    let named: [(f64, &str); 12] = [
        (k::PI, "PI"),
        (k::FRAC_PI_2, "FRAC_PI_2"),
        (k::FRAC_PI_3, "FRAC_PI_3"),
        (k::FRAC_PI_4, "FRAC_PI_4"),
        (k::FRAC_PI_6, "FRAC_PI_6"),
        (k::TAU, "TAU"),
        (k::SQRT_2, "SQRT_2"),
        (k::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
        (k::E, "E"),
        (k::LN_2, "LN_2"),
        (k::FRAC_2_PI, "FRAC_2_PI"),
        (k::FRAC_1_PI, "FRAC_1_PI"),
    ];
    let mag = c.abs();
    let body = match named.iter().find(|(v, _)| *v == mag) {
        Some((_, n)) => {
            let n = ident(n);
            quote!(::core::f64::consts::#n)
        }
        None => {
            let l = Literal::f64_unsuffixed(mag);
            quote!(#l)
        }
    };
    match (c < 0.0, paren) {
        (true, true) => quote!((-#body)),
        (true, false) => quote!(-#body),
        _ => body,
    }
}

/// What a generated function reads: each symbol's identifier and where its value comes from.
pub(crate) struct Inputs {
    pub syms: Vec<Symbol>,
    pub idents: Vec<String>,
    pub sources: Vec<TokenStream>,
    /// Which argument an input comes from (`q`, `gamma`, or none for params).
    pub arg: Vec<Option<&'static str>>,
    /// Also try the product form (spatial robots; a planar chain's angles add, and the
    /// angle-combination form is never worse there).
    pub try_product_form: bool,
    /// Scalar or vectorized sines and cosines.
    pub sincos: crate::SinCos,
}

/// The SIMD form of a body split at its `sin_cos_n` call: the angles (as expressions of
/// `q`, `gamma`, `self.params`), and the rest, which takes arrays `s` and `c` of their sines
/// and cosines.
pub(crate) struct SimdTail {
    /// Each angle's source expression (`q[0]`, `self.params.theta0_1`).
    pub sources: Vec<TokenStream>,
    /// Input `let`s the rest needs.
    pub head: TokenStream,
    /// `let [s_a, …] = s; let [c_a, …] = c;`
    pub unpack: TokenStream,
    /// The lane form's angles, `let lane_angles = [F64x4::from(q[0]), …];` (tested once
    /// for lanes beyond the vector kernel's range, `Simd::reduced_x4`).
    pub lane_angles: TokenStream,
    /// The lane form of the `sin_cos_n` call: one `simd.sin_cos_x4_reduced` per angle,
    /// `let (s_a, c_a) = simd.sin_cos_x4_reduced(lane_angles[0]);`.
    pub lane_trig: TokenStream,
    /// The remaining statements.
    pub rest: TokenStream,
    /// The same statements on [`awr_core::simd::F64x4`] lanes (one configuration per lane):
    /// the operators are the same, `sqrt`/`sin`/`cos` come from `awr_core::simd`.
    pub rest_lanes: TokenStream,
    /// The outputs as lane vectors (`F64x4::from`: constants and parameter-only values are
    /// splat).
    pub outs_lanes: Vec<TokenStream>,
    /// Whether each output is a constant (structural zeros included): what
    /// [`store_lanes`] orders its stores by.
    pub outs_const: Vec<bool>,
    pub uses_q: bool,
    pub uses_gamma: bool,
}

/// A compiled body: `let` statements, one token expression per output, counts, used args.
pub(crate) struct Body {
    /// The SIMD split, when the sines and cosines were hoisted into one call.
    pub simd: Option<SimdTail>,
    pub lets: TokenStream,
    pub outs: Vec<TokenStream>,
    pub counts: OpCounts,
    pub uses_q: bool,
    pub uses_gamma: bool,
    /// Every argument an input the program reads comes from.
    pub used_args: Vec<&'static str>,
}

pub(crate) fn body(inputs: &Inputs, exprs: &[Expr]) -> Result<Body, CodegenError> {
    // Two ways to evaluate the polynomials: angle-combination form (angles that add, the
    // planar case) and product form (Horner-factored products of single-angle sines and
    // cosines, better where angles do not simply add: spatial chains). Keep the cheaper.
    let sum_form = Program::build(&inputs.syms, exprs)?;
    let product_form = if inputs.try_product_form {
        Some(Program::build_factored(&inputs.syms, exprs)?)
    } else {
        None
    };
    let flops = |p: &Program| {
        let c = p.counts();
        c.add + c.mul + c.div + 20 * (c.sin_cos + c.sqrt)
    };
    let prog = match product_form {
        Some(p) if flops(&p) < flops(&sum_form) => p,
        _ => sum_form,
    };
    let mut used = vec![false; inputs.syms.len()];
    let mark = |o: &Operand, used: &mut Vec<bool>| {
        if let Operand::Input(i) = o {
            used[*i] = true;
        }
    };
    for inst in &prog.insts {
        match &inst.op {
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                mark(a, &mut used);
                mark(b, &mut used);
            }
            Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => mark(a, &mut used),
        }
    }
    for o in &prog.outputs {
        mark(o, &mut used);
    }
    let mut namer = Namer::reserving(FN_RESERVED);
    for id in &inputs.idents {
        namer.unique(id.clone());
    }
    let names: Vec<String> = prog.insts.iter().map(|i| namer.fresh(&i.name)).collect();
    let operand = |o: &Operand| -> TokenStream {
        match o {
            Operand::Var(i) => {
                let id = ident(&names[*i]);
                quote!(#id)
            }
            Operand::Input(i) => {
                let id = ident(&inputs.idents[*i]);
                quote!(#id)
            }
            Operand::Const(c) => float(*c),
        }
    };
    let mut paired = vec![false; prog.insts.len()];
    let hoisted = if inputs.sincos == crate::SinCos::Simd {
        hoist_sin_cos(&prog, &names, &mut paired)
    } else {
        None
    };
    // Inputs the program reads besides the hoisted angles (what the SIMD tail needs).
    let mut used_rest = vec![false; inputs.syms.len()];
    for (inst, done) in prog.insts.iter().zip(&paired) {
        match &inst.op {
            _ if *done => {}
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => {
                mark(a, &mut used_rest);
                mark(b, &mut used_rest);
            }
            Op::Neg(a) | Op::Sqrt(a) | Op::Sin(a) | Op::Cos(a) => mark(a, &mut used_rest),
        }
    }
    for o in &prog.outputs {
        mark(o, &mut used_rest);
    }
    let input_lets = |used: &[bool]| -> TokenStream {
        let mut t = TokenStream::new();
        for (i, u) in used.iter().enumerate() {
            if *u {
                let (id, src) = (ident(&inputs.idents[i]), &inputs.sources[i]);
                t.extend(quote!(let #id = #src;));
            }
        }
        t
    };
    let mut lets = input_lets(&used);
    let tail_head = input_lets(&used_rest);
    let mut rest = TokenStream::new();
    let mut rest_lanes = TokenStream::new();
    let trig = hoisted.as_ref().map(|h| {
        let xs: Vec<Ident> = h.angles.iter().map(|&a| ident(&inputs.idents[a])).collect();
        let (ss, cs) = (&h.sin_pats, &h.cos_pats);
        quote!(let ([#(#ss),*], [#(#cs),*]) = ::awr_core::sin_cos_n([#(#xs),*]);)
    });
    if let Some(t) = &trig {
        lets.extend(t.clone());
    }
    for (i, inst) in prog.insts.iter().enumerate() {
        if paired[i] {
            continue;
        }
        let id = ident(&names[i]);
        // The lane form of a statement, where it differs (function calls).
        let mut lane_fns: Vec<TokenStream> = Vec::new();
        let stmt = match &inst.op {
            Op::Add(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(let #id = #a + #b;)
            }
            Op::Sub(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(let #id = #a - #b;)
            }
            Op::Mul(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(let #id = #a * #b;)
            }
            Op::Div(a, b) => {
                let (a, b) = (operand(a), operand(b));
                quote!(let #id = #a / #b;)
            }
            Op::Neg(a) => {
                let a = operand(a);
                quote!(let #id = -#a;)
            }
            Op::Sqrt(a) => {
                let a = operand(a);
                lane_fns.push(quote!(let #id = ::awr_core::simd::sqrt(#a);));
                quote!(let #id = ::awr_core::sqrt(#a);)
            }
            Op::Sin(a) | Op::Cos(a) => {
                let is_sin = matches!(inst.op, Op::Sin(_));
                let partner = prog
                    .insts
                    .iter()
                    .enumerate()
                    .skip(i + 1)
                    .find(|(_, o)| match o.op {
                        Op::Cos(b) if is_sin => b == *a,
                        Op::Sin(b) if !is_sin => b == *a,
                        _ => false,
                    });
                let x = operand(a);
                let (stmt, lane) = match partner {
                    Some((j, _)) => {
                        paired[j] = true;
                        let other = ident(&names[j]);
                        let (s, c) = if is_sin { (id, other) } else { (other, id) };
                        (
                            quote!(let (#s, #c) = ::awr_core::sin_cos(#x);),
                            quote!(let (#s, #c) = ::awr_core::simd::sin_cos(#x);),
                        )
                    }
                    None if is_sin => (
                        quote!(let #id = ::awr_core::sin(#x);),
                        quote!(let #id = ::awr_core::simd::sin(#x);),
                    ),
                    None => (
                        quote!(let #id = ::awr_core::cos(#x);),
                        quote!(let #id = ::awr_core::simd::cos(#x);),
                    ),
                };
                lane_fns.push(lane);
                stmt
            }
        };
        lets.extend(stmt.clone());
        rest_lanes.extend(lane_fns.pop().unwrap_or_else(|| stmt.clone()));
        rest.extend(stmt);
    }
    let uses = |arg: &str| {
        used.iter()
            .zip(&inputs.arg)
            .any(|(u, a)| *u && *a == Some(arg))
    };
    let uses_rest = |arg: &str| {
        used_rest
            .iter()
            .zip(&inputs.arg)
            .any(|(u, a)| *u && *a == Some(arg))
    };
    let outs: Vec<TokenStream> = prog
        .outputs
        .iter()
        .map(|o| match o {
            Operand::Const(c) if *c == 0.0 => TokenStream::new(),
            Operand::Const(c) => float_with(*c, false),
            o => operand(o),
        })
        .collect();
    let simd = hoisted.map(|h| SimdTail {
        sources: h
            .angles
            .iter()
            .map(|&a| inputs.sources[a].clone())
            .collect(),
        head: tail_head,
        unpack: {
            let (ss, cs) = (&h.sin_pats, &h.cos_pats);
            quote!(let [#(#ss),*] = s; let [#(#cs),*] = c;)
        },
        lane_angles: {
            let srcs = h.angles.iter().map(|&a| &inputs.sources[a]);
            quote!(let lane_angles = [#(::awr_core::simd::F64x4::from(#srcs)),*];)
        },
        lane_trig: {
            let mut t = TokenStream::new();
            for (k, (sp, cp)) in h.sin_pats.iter().zip(&h.cos_pats).enumerate() {
                let k = lit(k);
                t.extend(quote!(let (#sp, #cp) = simd.sin_cos_x4_reduced(lane_angles[#k]);));
            }
            t
        },
        rest,
        rest_lanes,
        outs_lanes: outs
            .iter()
            .map(|t| {
                if t.is_empty() {
                    TokenStream::new()
                } else {
                    quote!(::awr_core::simd::F64x4::from(#t))
                }
            })
            .collect(),
        outs_const: prog
            .outputs
            .iter()
            .map(|o| matches!(o, Operand::Const(_)))
            .collect(),
        uses_q: uses_rest("q"),
        uses_gamma: uses_rest("gamma"),
    });
    Ok(Body {
        simd,
        lets,
        outs,
        counts: prog.counts(),
        uses_q: uses("q"),
        uses_gamma: uses("gamma"),
        used_args: used
            .iter()
            .zip(&inputs.arg)
            .filter_map(|(u, a)| a.filter(|_| *u))
            .collect(),
    })
}

/// Angles hoisted into one `sin_cos_n` call: input indices, and the sine and cosine
/// patterns (a variable name, or `_` where that half is not used).
struct Hoisted {
    angles: Vec<usize>,
    sin_pats: Vec<TokenStream>,
    cos_pats: Vec<TokenStream>,
}

/// The SIMD path: every `Sin`/`Cos` of an input, in one `sin_cos_n` call,
/// `let ([s_a, s_b, _], [c_a, _, c_c]) = ::awr_core::sin_cos_n([a, b, c]);`, angles in order
/// of first use; those instructions are marked done. Fewer than two angles: none (the
/// scalar call is as fast for one).
fn hoist_sin_cos(prog: &Program, names: &[String], done: &mut [bool]) -> Option<Hoisted> {
    // (input, sin instruction, cos instruction)
    let mut angles: Vec<(usize, Option<usize>, Option<usize>)> = Vec::new();
    for (i, inst) in prog.insts.iter().enumerate() {
        let (Op::Sin(Operand::Input(x)) | Op::Cos(Operand::Input(x))) = inst.op else {
            continue;
        };
        let k = match angles.iter().position(|a| a.0 == x) {
            Some(k) => k,
            None => {
                angles.push((x, None, None));
                angles.len() - 1
            }
        };
        let slot = if matches!(inst.op, Op::Sin(_)) {
            &mut angles[k].1
        } else {
            &mut angles[k].2
        };
        // A repeated instruction (never emitted by the builder) stays scalar.
        if slot.is_none() {
            *slot = Some(i);
        }
    }
    if angles.len() < 2 {
        return None;
    }
    let pat = |slot: Option<usize>| match slot {
        Some(i) => {
            let id = ident(&names[i]);
            quote!(#id)
        }
        None => quote!(_),
    };
    for a in &angles {
        for i in [a.1, a.2].into_iter().flatten() {
            done[i] = true;
        }
    }
    Some(Hoisted {
        sin_pats: angles.iter().map(|a| pat(a.1)).collect(),
        cos_pats: angles.iter().map(|a| pat(a.2)).collect(),
        angles: angles.into_iter().map(|a| a.0).collect(),
    })
}

/// `let mut m = T::zeros(); m[(i, j)] = …;` for the non-zero outputs `outs[k..]`, row-major.
pub(crate) fn fill(
    name: &Ident,
    ty: &TokenStream,
    outs: &[TokenStream],
    cols: usize,
) -> TokenStream {
    let sets: Vec<TokenStream> = outs
        .iter()
        .enumerate()
        .filter(|(_, t)| !t.is_empty())
        .map(|(k, t)| {
            let (i, j) = (lit(k / cols), lit(k % cols));
            quote!(#name[(#i, #j)] = #t;)
        })
        .collect();
    if sets.is_empty() {
        quote!(let #name = #ty::zeros();)
    } else {
        quote!(let mut #name = #ty::zeros(); #(#sets)*)
    }
}

/// [`fill`] for lane matrices (`SMatrix<F64x4, …>`): one array literal, column by column
/// (nalgebra's storage order), structural zeros `F64x4::ZERO`. (Zeros and then entry
/// writes, through `from_element`, compiled to overlapping stores that stalled store
/// forwarding: 240 ns instead of 34 per ROAMeR configuration.)
pub(crate) fn fill_lanes(
    name: &Ident,
    ty: &TokenStream,
    outs: &[TokenStream],
    cols: usize,
) -> TokenStream {
    let rows = outs.len() / cols.max(1);
    let columns: Vec<TokenStream> = (0..cols)
        .map(|j| {
            let col: Vec<TokenStream> = (0..rows)
                .map(|i| {
                    let t = &outs[i * cols + j];
                    if t.is_empty() {
                        quote!(::awr_core::simd::F64x4::ZERO)
                    } else {
                        t.clone()
                    }
                })
                .collect();
            quote!([#(#col),*])
        })
        .collect();
    quote!(let #name = #ty::from_array_storage(::nalgebra::ArrayStorage([#(#columns),*]));)
}

/// `dst[(i, j)] = …;` for every entry of a lane matrix (`outs` row-major; structural zeros
/// written as zeros): direct stores into the caller's matrix, no temporary to copy (a
/// whole-matrix assignment was copied with `memcpy` for the rocker-bogie's 11 KB).
///
/// The order of the stores is chosen by measurement (BENCHMARKS.md, "Fourth pass"): a
/// matrix with computed entries is written in storage order (nalgebra's column-major, each
/// cache line by consecutive stores: ROAMeR batch −5 %, rocker-bogie −20 % against row by
/// row), a matrix whose every entry is a constant (`consts`: the swerve's `Q`, all zeros
/// and wheel radii) row by row (the swerve batch was 9 % slower with it in storage order).
pub(crate) fn store_lanes(
    dst: &TokenStream,
    outs: &[TokenStream],
    consts: &[bool],
    cols: usize,
) -> TokenStream {
    let cols = cols.max(1);
    let rows = outs.len() / cols;
    let order: Vec<(usize, usize)> = if consts.iter().all(|&c| c) {
        (0..rows)
            .flat_map(|i| (0..cols).map(move |j| (i, j)))
            .collect()
    } else {
        (0..cols)
            .flat_map(|j| (0..rows).map(move |i| (i, j)))
            .collect()
    };
    let sets = order.into_iter().map(|(i, j)| {
        let t = &outs[i * cols + j];
        let (i, j) = (lit(i), lit(j));
        let v = if t.is_empty() {
            quote!(::awr_core::simd::F64x4::ZERO)
        } else {
            t.clone()
        };
        quote!(#dst[(#i, #j)] = #v;)
    });
    quote!(#(#sets)*)
}

/// Configuration `l` of a lane batch into `out[i + l]`: zeros, then the non-zero entries
/// (`outs` row-major, as [`fill`] takes them) from the lane matrices `pl`/`ql`.
pub(crate) fn scatter_lanes(outs: &[TokenStream], nr: usize, nb: usize, nj: usize) -> TokenStream {
    let mut sets = Vec::new();
    for (k, t) in outs.iter().enumerate() {
        if t.is_empty() {
            continue;
        }
        let (m, src, kk, cols) = if k < nr * nb {
            (quote!(o.0), quote!(pl), k, nb)
        } else {
            (quote!(o.1), quote!(ql), k - nr * nb, nj)
        };
        let (i, j) = (lit(kk / cols), lit(kk % cols));
        sets.push(quote!(#m[(#i, #j)] = #src[(#i, #j)].0[l];));
    }
    quote! {
        let o = &mut out[i + l];
        o.0 = PMatrix::zeros();
        o.1 = QMatrix::zeros();
        #(#sets)*
    }
}

pub(crate) fn doc_lines(text: &str) -> TokenStream {
    let lines = text.lines().map(|l| format!(" {l}"));
    quote!(#(#[doc = #lines])*)
}

pub(crate) fn matrix_text(m: &[Vec<Expr>], style: &Style) -> String {
    let cells: Vec<Vec<String>> = m
        .iter()
        .map(|r| r.iter().map(|e| print::print(e, style)).collect())
        .collect();
    let ncol = cells.first().map_or(0, Vec::len);
    let w: Vec<usize> = (0..ncol)
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].chars().count())
                .max()
                .unwrap_or(1)
        })
        .collect();
    cells
        .iter()
        .map(|r| {
            format!(
                "[ {} ]\n",
                r.iter()
                    .zip(&w)
                    .map(|(c, w)| format!("{c:<w$}"))
                    .collect::<Vec<_>>()
                    .join("   ")
            )
        })
        .collect()
}

/// Spatial matrices in the docs: one non-zero entry per line (`[row, col] = …`), in
/// product form, wrapped at term boundaries so no doc line is much over 120 characters.
pub(crate) fn entries_text(
    m: &[Vec<Expr>],
    rows: &[String],
    cols: &[String],
    style: &Style,
) -> String {
    let mut out = String::new();
    for (r, row) in rows.iter().zip(m) {
        for (c, e) in cols.iter().zip(row) {
            if e.is_zero() {
                continue;
            }
            let text = print::print(e, style);
            let lines = print::break_lines(&text, 110, "    ");
            out.push_str(&format!("[{r}, {c}] = {}\n", lines.join("\n")));
        }
    }
    if out.is_empty() {
        out.push_str("(all entries 0)\n");
    }
    out
}

/// What [`module`] emits.
pub(crate) struct Emitted {
    pub tokens: TokenStream,
    /// Operation counts per function.
    pub counts: Vec<(String, OpCounts)>,
    /// The module has the lane functions (`--sincos simd` with two or more input angles).
    pub lanes: bool,
}

/// `constraints_dot`: `Ṗ`, `Q̇` from one straight-line program of the symbolic time
/// derivatives (awr-kin's `ConstraintModel::p_dot`, `q_dot`).
pub(crate) fn second_order(
    model: &ConstraintModel,
    inputs: &Inputs,
    bake: &dyn Fn(&Expr) -> Expr,
    counts: &mut Vec<(String, OpCounts)>,
) -> Result<TokenStream, CodegenError> {
    let l = &model.layout;
    let (nr, nb, nj) = (l.rows.len(), l.body.len(), l.joints.len());
    let planar = l.planar;
    let mut all: Vec<Expr> = model.p_dot().iter().flatten().map(bake).collect();
    all.extend(model.q_dot().iter().flatten().map(bake));
    let b = body(inputs, &all)?;
    counts.push(("constraints_dot".to_string(), b.counts));
    let arg = |name: &str, ty: TokenStream| {
        let id = if b.used_args.contains(&name) {
            ident(name)
        } else {
            ident(&format!("_{name}"))
        };
        quote!(#id: &#ty)
    };
    let (qa, qda) = (arg("q", quote!(Joints)), arg("qdot", quote!(Joints)));
    let (ga, gda) = if planar {
        (quote!(), quote!())
    } else {
        let (g, gd) = (
            arg("gamma", quote!(Gammas)),
            arg("gamma_dot", quote!(Gammas)),
        );
        (quote!(, #g), quote!(, #gd))
    };
    let (pd, qmd) = (ident("pd"), ident("qmd"));
    let pf = fill(&pd, &quote!(PMatrix), &b.outs[..nr * nb], nb);
    let qf = fill(&qmd, &quote!(QMatrix), &b.outs[nr * nb..], nj);
    let lets = b.lets;
    let cnt = format!(" Operation counts: {}.", b.counts);
    let what = if planar {
        "joint values `q` moving at `qdot`"
    } else {
        "joint values `q` moving at `qdot` and contact angles `gamma` changing at `gamma_dot`"
    };
    let doc = format!(
        " `Ṗ` and `Q̇` at {what}: `Ṗ = Σ_j ∂P/∂q_j q̇_j{}`, likewise `Q̇`, the matrices of the\n \
         acceleration-level constraints `P V̇ + Ṗ V = Q q̈ + Q̇ q̇` (the time derivative of\n \
         [`Self::constraints`]' `P V = Q q̇`), from one straight-line program of the\n \
         symbolic derivatives. No allocation.",
        if planar {
            ""
        } else {
            " + Σ_w ∂P/∂γ_w γ̇_w"
        }
    );
    let doc: Vec<&str> = doc.split('\n').collect();
    Ok(quote! {
        #(#[doc = #doc])*
        #[doc = ""]
        #[doc = #cnt]
        #[must_use]
        pub fn constraints_dot(&self, #qa #ga, #qda #gda) -> (PMatrix, QMatrix) {
            #lets
            #pf
            #qf
            (#pd, #qmd)
        }
    })
}
