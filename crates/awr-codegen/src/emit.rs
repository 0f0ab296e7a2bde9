//! Token emission: constants, `Params`, the robot struct and its functions, each body a
//! straight-line program.

use crate::names::{CONST_RESERVED, FN_RESERVED, Namer, camel, snake};
use crate::{CodegenError, Options};
use awr_kin::ConstraintModel;
use awr_sym::{Expr, Op, OpCounts, Operand, Program, Style, Symbol, print};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn lits_of(v: &[usize]) -> Vec<Literal> {
    v.iter().map(|&x| lit(x)).collect()
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

fn float(c: f64) -> TokenStream {
    float_with(c, true)
}

/// A float literal; negative ones in parentheses when they are an operand.
fn float_with(c: f64, paren: bool) -> TokenStream {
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
fn fill(name: &Ident, ty: &TokenStream, outs: &[TokenStream], cols: usize) -> TokenStream {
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
fn fill_lanes(name: &Ident, ty: &TokenStream, outs: &[TokenStream], cols: usize) -> TokenStream {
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
fn store_lanes(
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
fn scatter_lanes(outs: &[TokenStream], nr: usize, nb: usize, nj: usize) -> TokenStream {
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

fn doc_lines(text: &str) -> TokenStream {
    let lines = text.lines().map(|l| format!(" {l}"));
    quote!(#(#[doc = #lines])*)
}

fn matrix_text(m: &[Vec<Expr>], style: &Style) -> String {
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
fn entries_text(m: &[Vec<Expr>], rows: &[String], cols: &[String], style: &Style) -> String {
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

/// The module's tokens, operation counts and whether it has the lane functions.
pub(crate) fn module(model: &ConstraintModel, options: &Options) -> Result<Emitted, CodegenError> {
    let l = &model.layout;
    let (nr, nb, nj, nw) = (
        l.rows.len(),
        l.body.len(),
        l.joints.len(),
        model.branches.len(),
    );
    let planar = l.planar;
    // Inputs: joints, contact angles, parameters; one namespace with the generator's own
    // locals reserved, so no description name can shadow or collide with them.
    let mut namer = Namer::reserving(FN_RESERVED);
    let mut inputs = Inputs {
        try_product_form: !l.planar,
        sincos: options.sincos,
        syms: Vec::new(),
        idents: Vec::new(),
        sources: Vec::new(),
        arg: Vec::new(),
    };
    for (i, s) in model.joint_symbols.iter().enumerate() {
        inputs.syms.push(s.clone());
        inputs.idents.push(namer.fresh(s.name()));
        let i = lit(i);
        inputs.sources.push(quote!(q[#i]));
        inputs.arg.push(Some("q"));
    }
    for (w, s) in model.gamma_symbols.iter().enumerate() {
        inputs.syms.push(s.clone());
        inputs.idents.push(namer.fresh(s.name()));
        let w = lit(w);
        inputs.sources.push(quote!(gamma[#w]));
        inputs.arg.push(Some("gamma"));
    }
    let mut param_fields = Vec::new();
    let values: BTreeMap<Symbol, f64> = model.params.iter().cloned().collect();
    if !options.bake_params {
        for (s, v) in &model.params {
            let id = namer.fresh(s.name());
            let field = ident(&id);
            inputs.syms.push(s.clone());
            inputs.idents.push(id);
            inputs.sources.push(quote!(self.params.#field));
            inputs.arg.push(None);
            param_fields.push((field, *v, s.name().to_string()));
        }
    }
    // The second-order function's inputs: the same, and a rate per joint and contact angle.
    let mut dot_inputs = Inputs {
        syms: inputs.syms.clone(),
        idents: inputs.idents.clone(),
        sources: inputs.sources.clone(),
        arg: inputs.arg.clone(),
        ..inputs
    };
    for (i, (_, r)) in model.rate_symbols().iter().enumerate() {
        dot_inputs.syms.push(r.clone());
        dot_inputs.idents.push(namer.fresh(r.name()));
        if i < nj {
            let i = lit(i);
            dot_inputs.sources.push(quote!(qdot[#i]));
            dot_inputs.arg.push(Some("qdot"));
        } else {
            let w = lit(i - nj);
            dot_inputs.sources.push(quote!(gamma_dot[#w]));
            dot_inputs.arg.push(Some("gamma_dot"));
        }
    }
    let bake = |e: &Expr| {
        if options.bake_params {
            e.subs(&|s| values.get(s).copied())
        } else {
            e.clone()
        }
    };
    let p_all: Vec<Expr> = model.p().iter().flatten().map(bake).collect();
    let q_all: Vec<Expr> = model.q().iter().flatten().map(bake).collect();

    let robot_ty = format_ident!("{}", camel(&model.robot));
    let q_arg = |used: bool| {
        if used {
            quote!(q: &Joints)
        } else {
            quote!(_q: &Joints)
        }
    };
    let g_arg = |used: bool| match (planar, used) {
        (true, _) => quote!(),
        (false, true) => quote!(, gamma: &Gammas),
        (false, false) => quote!(, _gamma: &Gammas),
    };
    let g_pass = if planar { quote!() } else { quote!(, gamma) };
    let mut counts = Vec::new();
    let mut fns = TokenStream::new();

    // Legend for the docs: compact labels are per branch; the assembled docs use full names.
    let names = model.display_names();
    let full = Style::text().names(names.clone());
    let (p_id, q_id) = (ident("p"), ident("q_mat"));

    // constraints(): P and Q from one program, shared subexpressions.
    let mut both = p_all.clone();
    both.extend(q_all.iter().cloned());
    let b = body(&inputs, &both)?;
    counts.push(("constraints".to_string(), b.counts));
    let (qa, ga) = if b.simd.is_some() {
        // The SIMD form passes both on to `constraints_tail`.
        (q_arg(true), g_arg(true))
    } else {
        (q_arg(b.uses_q), g_arg(b.uses_gamma))
    };
    let pf = fill(&p_id, &quote!(PMatrix), &b.outs[..nr * nb], nb);
    let qf = fill(&q_id, &quote!(QMatrix), &b.outs[nr * nb..], nj);
    let cnt = format!(" Operation counts: {}.", b.counts);
    let g_batch = if planar {
        quote!()
    } else {
        quote!(gamma: &[Gammas],)
    };
    let batch_check = if planar {
        quote!()
    } else {
        quote!(::awr_core::check_len("gamma", gamma.len(), q.len())?;)
    };
    let batch_head = format!(
        " [`Self::constraints`] of many configurations: `out[i]` is `P`, `Q` at `q[i]`{}. No \
         allocation.",
        if planar {
            ""
        } else {
            " and contact angles `gamma[i]`"
        }
    );
    // The SIMD `constraints` (a `sin_cos_n` call and the inlined tail) is
    // `#[inline(always)]`: LLVM kept it out of line in `eval_into` even with `#[inline]`,
    // and the 704-byte result was then copied twice (40 → 78 ns for the swerve).
    let inline_hint = if b.simd.is_some() {
        quote!(#[inline(always)])
    } else {
        quote!()
    };
    let lane_types = match (&b.simd, planar) {
        (None, _) => quote!(),
        (Some(_), planar) => {
            let g = if planar {
                quote!()
            } else {
                quote! {
                    /// Contact angles of four configurations, one per lane.
                    pub type GammasLanes = [::awr_core::simd::F64x4; NUM_WHEELS];
                }
            };
            quote! {
                /// `P` of four configurations: entry `(i, j)` holds configuration `l`'s value
                /// in lane `l` (nalgebra's layout for SIMD scalars; `p.map(|e| e.0[l])` is
                /// configuration `l`'s [`PMatrix`]).
                pub type PLanes = ::nalgebra::SMatrix<::awr_core::simd::F64x4, NUM_ROWS, NUM_BODY>;
                /// `Q` of four configurations, as [`PLanes`].
                pub type QLanes = ::nalgebra::SMatrix<::awr_core::simd::F64x4, NUM_ROWS, NUM_JOINTS>;
                /// Joint values of four configurations: `q[j].0[l]` is joint `j` of
                /// configuration `l`.
                pub type JointsLanes = [::awr_core::simd::F64x4; NUM_JOINTS];
                #g
                /// Chassis twists of four configurations, one per lane (the lane steps).
                pub type BodyLanes = [::awr_core::simd::F64x4; NUM_BODY];
                /// Posture-joint rates of four configurations, one per lane, in
                /// [`POSTURE`] order.
                pub type PostureLanes = [::awr_core::simd::F64x4; NUM_POSTURE];
            }
        }
    };
    let simd_mode = b.simd.is_some();
    let (code, batch_code, tail, batch_doc) = match b.simd {
        None => {
            let lets = b.lets;
            let g_i = if planar {
                quote!()
            } else {
                quote!(, &gamma[i])
            };
            (
                quote!(#lets #pf #qf (#p_id, #q_id)),
                quote! {
                    for (i, o) in out.iter_mut().enumerate() {
                        *o = self.constraints(&q[i] #g_i);
                    }
                },
                quote!(),
                " One [`Self::constraints`] per configuration (the scalar `sin_cos` path: \
                 `--sincos simd` evaluates four configurations' angles in SIMD lanes, for \
                 robots with two or more input angles).",
            )
        }
        Some(t) => {
            let na = t.sources.len();
            let nal = lit(na);
            let srcs = &t.sources;
            let (head, unpack, rest) = (&t.head, &t.unpack, &t.rest);
            let (rest_lanes, lane_trig, lane_angles) =
                (&t.rest_lanes, &t.lane_trig, &t.lane_angles);
            let (tqa, tga) = (q_arg(t.uses_q), g_arg(t.uses_gamma));
            let pfl = fill_lanes(&p_id, &quote!(PLanes), &t.outs_lanes[..nr * nb], nb);
            let qfl = fill_lanes(&q_id, &quote!(QLanes), &t.outs_lanes[nr * nb..], nj);
            let spl = store_lanes(
                &quote!(out.0),
                &t.outs_lanes[..nr * nb],
                &t.outs_const[..nr * nb],
                nb,
            );
            let sql = store_lanes(
                &quote!(out.1),
                &t.outs_lanes[nr * nb..],
                &t.outs_const[nr * nb..],
                nj,
            );
            // The lane kernel reads `q` and `gamma` for its angles too.
            let (tqa_l, tga_l) = (
                quote!(q: &JointsLanes),
                if planar {
                    quote!()
                } else {
                    quote!(, gamma: &GammasLanes)
                },
            );
            let robot = &robot_ty;
            let scatter = scatter_lanes(&t.outs_lanes, nr, nb, nj);
            let (g_field_ty, g_field, g_self, g_batch_ty, g_batch_self) = if planar {
                (quote!(), quote!(), quote!(), quote!(), quote!())
            } else {
                (
                    quote!(&'a Gammas,),
                    quote!(gamma,),
                    quote!(, self.2),
                    quote!(&'a [Gammas],),
                    quote!(self.2,),
                )
            };
            let out_field = if planar {
                quote!(self.2)
            } else {
                quote!(self.3)
            };
            let (g_lanes_ty, g_lanes_arg) = if planar {
                (quote!(), quote!())
            } else {
                (quote!(&'a GammasLanes,), quote!(, gamma: &GammasLanes))
            };
            let g_lanes = if planar {
                quote!()
            } else {
                quote! {
                    let gl: GammasLanes = ::core::array::from_fn(|w| {
                        ::awr_core::simd::F64x4([gamma[i][w], gamma[i + 1][w], gamma[i + 2][w], gamma[i + 3][w]])
                    });
                }
            };
            let (gl_pass, g_one, g_one_l) = if planar {
                (quote!(), quote!(), quote!())
            } else {
                (quote!(, &gl), quote!(, &gamma[i]), quote!(, &gamma[i + l]))
            };
            let g_soa_arg = if planar {
                quote!()
            } else {
                quote!(gamma: &[GammasLanes],)
            };
            let g_soa_check = if planar {
                quote!()
            } else {
                quote!(::awr_core::check_len("gamma", gamma.len(), q.len())?;)
            };
            let (g_soa_field_ty, g_soa_field, g_soa_self, g_soa_i) = if planar {
                (quote!(), quote!(), quote!(), quote!())
            } else {
                (
                    quote!(&'a [GammasLanes],),
                    quote!(gamma,),
                    quote!(self.2,),
                    quote!(, &gamma[i]),
                )
            };
            let g_soa_param = if planar { quote!() } else { quote!(gamma,) };
            // The far path takes the lanes by value: a reference would make the caller keep
            // them in memory (a batch that gathers them would then reload what it just
            // stored, stalling store-to-load forwarding).
            let (g_far_val, g_far_arg, g_far_ref) = if planar {
                (quote!(), quote!(), quote!())
            } else {
                (
                    quote!(, *gamma),
                    quote!(, gamma: GammasLanes),
                    quote!(, &gamma),
                )
            };
            let (g_far_pass, g_far_lane, g_far_one, g_far_bind) = if planar {
                (quote!(), quote!(), quote!(), quote!())
            } else {
                (
                    quote!(, gamma),
                    quote!(let gl: Gammas = ::core::array::from_fn(|w| gamma[w].0[l]);),
                    quote!(, &gl),
                    quote!(let gamma = self.2;),
                )
            };
            (
                quote! {
                    struct Kernel<'a>(&'a self::#robot, &'a Joints, #g_field_ty);
                    impl ::awr_core::simd::Kernel for Kernel<'_> {
                        type Output = (PMatrix, QMatrix);
                        #[inline(always)]
                        fn run<S: ::awr_core::simd::Simd>(self, simd: S) -> Self::Output {
                            self.0.constraints_with(simd, self.1 #g_self)
                        }
                    }
                    ::awr_core::simd::dispatch(Kernel(self, q, #g_field))
                },
                quote! {
                    struct Kernel<'a>(&'a self::#robot, &'a [Joints], #g_batch_ty &'a mut [(PMatrix, QMatrix)]);
                    impl ::awr_core::simd::Kernel for Kernel<'_> {
                        type Output = ();
                        #[inline(always)]
                        fn run<S: ::awr_core::simd::Simd>(self, simd: S) {
                            self.0.constraints_batch_with(simd, self.1, #g_batch_self #out_field);
                        }
                    }
                    ::awr_core::simd::dispatch(Kernel(self, q, #g_field out));
                },
                quote! {
                    /// [`Self::constraints`] with the instruction set `simd` (what
                    /// [`awr_core::simd::dispatch`] runs; callers that dispatch themselves
                    /// call this inside their own kernel).
                    #[inline(always)]
                    #[must_use]
                    pub fn constraints_with<S: ::awr_core::simd::Simd>(&self, simd: S, q: &Joints #ga) -> (PMatrix, QMatrix) {
                        let (s, c) = simd.sin_cos_n([#(#srcs),*]);
                        self.constraints_tail(q #g_pass, s, c)
                    }
                    /// [`Self::constraints`] after its `sin_cos_n` call: `s` and `c` are the
                    /// sines and cosines of its angles.
                    #[inline(always)]
                    fn constraints_tail(&self, #tqa #tga, s: [f64; #nal], c: [f64; #nal]) -> (PMatrix, QMatrix) {
                        #head
                        #unpack
                        #rest
                        #pf
                        #qf
                        (#p_id, #q_id)
                    }
                    /// `P` and `Q` of four configurations at once, one per lane
                    /// ([`JointsLanes`]: joint `j` of configuration `l` is `q[j].0[l]`),
                    /// with the instruction set `simd`: the same arithmetic as
                    /// [`Self::constraints`] lane by lane, so lane `l` equals
                    /// `constraints` of configuration `l` bit for bit.
                    #[inline(always)]
                    #[must_use]
                    pub fn constraints_lanes_with<S: ::awr_core::simd::Simd>(&self, simd: S, #tqa_l #tga_l) -> (PLanes, QLanes) {
                        // By value from one array literal per matrix: zeroing a
                        // `from_element` matrix first and then writing it cost store-forwarding
                        // stalls per entry (the rocker-bogie's 8 KB `Q`: its lane step was
                        // twice as slow as four scalar steps).
                        if !self.lanes_reduced(simd, q #g_far_pass) {
                            return self.constraints_lanes_far(simd, *q #g_far_val);
                        }
                        self.constraints_lanes_reduced(simd, q #g_far_pass)
                    }
                    /// [`Self::constraints_lanes_with`] written into `out` (what the batch
                    /// runs: one test of all the angles, then the kernels without a branch
                    /// between them, the results stored straight into `out`).
                    #[inline(always)]
                    pub fn constraints_lanes_into<S: ::awr_core::simd::Simd>(&self, simd: S, #tqa_l #tga_l, out: &mut (PLanes, QLanes)) {
                        #head
                        #lane_angles
                        if !simd.reduced_x4(&lane_angles) {
                            *out = self.constraints_lanes_far(simd, *q #g_far_val);
                            return;
                        }
                        #lane_trig
                        #rest_lanes
                        #spl
                        #sql
                    }
                    /// Whether every angle of the four configurations is within the
                    /// vector kernel's exact range (what [`Self::constraints_lanes_reduced`]
                    /// needs).
                    #[inline(always)]
                    fn lanes_reduced<S: ::awr_core::simd::Simd>(&self, simd: S, #tqa_l #tga_l) -> bool {
                        #head
                        #lane_angles
                        simd.reduced_x4(&lane_angles)
                    }
                    /// The body of [`Self::constraints_lanes_into`] by value, for four
                    /// configurations whose angles [`Self::lanes_reduced`] accepted (the
                    /// nalgebra-pair batch: its values stay in registers to be scattered;
                    /// and [`Self::constraints_lanes_with`]).
                    #[inline(always)]
                    fn constraints_lanes_reduced<S: ::awr_core::simd::Simd>(&self, simd: S, #tqa_l #tga_l) -> (PLanes, QLanes) {
                        #head
                        #lane_angles
                        #lane_trig
                        #rest_lanes
                        #pfl
                        #qfl
                        (#p_id, #q_id)
                    }
                    /// [`Self::constraints_lanes_with`] when some angle is beyond the vector
                    /// kernel's exact range (|x| > `awr_core::REDUCE_LIMIT` or not finite):
                    /// configuration by configuration through [`Self::constraints_with`],
                    /// whose kernel computes those lanes with `libm` and the others as the
                    /// lanes would, bit for bit.
                    #[cold]
                    #[inline(never)]
                    fn constraints_lanes_far<S: ::awr_core::simd::Simd>(&self, simd: S, q: JointsLanes #g_far_arg) -> (PLanes, QLanes) {
                        struct Kernel<'a>(&'a self::#robot, &'a JointsLanes, #g_lanes_ty);
                        impl ::awr_core::simd::Kernel for Kernel<'_> {
                            type Output = (PLanes, QLanes);
                            #[inline(always)]
                            fn run<S: ::awr_core::simd::Simd>(self, simd: S) -> Self::Output {
                                let (robot, q) = (self.0, self.1);
                                #g_far_bind
                                let mut p = PLanes::from_element(::awr_core::simd::F64x4::ZERO);
                                let mut q_mat = QLanes::from_element(::awr_core::simd::F64x4::ZERO);
                                for l in 0..4 {
                                    let ql: Joints = ::core::array::from_fn(|j| q[j].0[l]);
                                    #g_far_lane
                                    let (pl, qml) = robot.constraints_with(simd, &ql #g_far_one);
                                    for (d, v) in p.iter_mut().zip(pl.iter()) {
                                        d.0[l] = *v;
                                    }
                                    for (d, v) in q_mat.iter_mut().zip(qml.iter()) {
                                        d.0[l] = *v;
                                    }
                                }
                                (p, q_mat)
                            }
                        }
                        // Back into the token's compiled instance (this function is out of
                        // line, without its target features).
                        simd.run_instance(Kernel(self, &q #g_far_ref))
                    }
                    /// [`Self::constraints_lanes_with`] with the best instruction set.
                    #[must_use]
                    pub fn constraints_lanes(&self, q: &JointsLanes #g_lanes_arg) -> (PLanes, QLanes) {
                        struct Kernel<'a>(&'a self::#robot, &'a JointsLanes, #g_lanes_ty);
                        impl ::awr_core::simd::Kernel for Kernel<'_> {
                            type Output = (PLanes, QLanes);
                            #[inline(always)]
                            fn run<S: ::awr_core::simd::Simd>(self, simd: S) -> Self::Output {
                                self.0.constraints_lanes_with(simd, self.1 #g_self)
                            }
                        }
                        ::awr_core::simd::dispatch(Kernel(self, q, #g_field))
                    }
                    /// Structure-of-arrays batch: `out[i]` is [`Self::constraints_lanes`] of
                    /// the four configurations in `q[i]`, the instruction set chosen once
                    /// for the whole batch. No allocation, no transposition: the fastest
                    /// batch (BENCHMARKS.md), for callers that keep their configurations in
                    /// lanes.
                    ///
                    /// # Errors
                    ///
                    /// [`::awr_core::DimError`] if `out` (or `gamma`) is not as long as `q`;
                    /// nothing is written then.
                    pub fn constraints_batch_lanes(&self, q: &[JointsLanes], #g_soa_arg out: &mut [(PLanes, QLanes)]) -> Result<(), ::awr_core::DimError> {
                        ::awr_core::check_len("out", out.len(), q.len())?;
                        #g_soa_check
                        struct Kernel<'a>(&'a self::#robot, &'a [JointsLanes], #g_soa_field_ty &'a mut [(PLanes, QLanes)]);
                        impl ::awr_core::simd::Kernel for Kernel<'_> {
                            type Output = ();
                            #[inline(always)]
                            fn run<S: ::awr_core::simd::Simd>(self, simd: S) {
                                let (robot, q, #g_soa_param out) = (self.0, self.1, #g_soa_self #out_field);
                                for (i, o) in out.iter_mut().enumerate() {
                                    robot.constraints_lanes_into(simd, &q[i] #g_soa_i, o);
                                }
                            }
                        }
                        ::awr_core::simd::dispatch(Kernel(self, q, #g_soa_field out));
                        Ok(())
                    }
                    /// [`Self::constraints_batch`] with the instruction set `simd`.
                    #[inline(always)]
                    fn constraints_batch_with<S: ::awr_core::simd::Simd>(&self, simd: S, q: &[Joints], #g_batch out: &mut [(PMatrix, QMatrix)]) {
                        let n = out.len();
                        let mut i = 0;
                        while i + 4 <= n {
                            let ql: JointsLanes = ::core::array::from_fn(|j| {
                                ::awr_core::simd::F64x4([q[i][j], q[i + 1][j], q[i + 2][j], q[i + 3][j]])
                            });
                            #g_lanes
                            if !self.lanes_reduced(simd, &ql #gl_pass) {
                                // An angle beyond the kernel's range: these four one by one.
                                for l in 0..4 {
                                    out[i + l] = self.constraints_with(simd, &q[i + l] #g_one_l);
                                }
                                i += 4;
                                continue;
                            }
                            let (pl, ql) = self.constraints_lanes_reduced(simd, &ql #gl_pass);
                            for l in 0..4 {
                                #scatter
                            }
                            i += 4;
                        }
                        while i < n {
                            out[i] = self.constraints_with(simd, &q[i] #g_one);
                            i += 1;
                        }
                    }
                },
                " Four configurations per lane vector ([`Self::constraints_lanes_with`]: their \
                 angles in one vector `sin`/`cos` call, the arithmetic on four lanes), the \
                 instruction set chosen once for the whole batch; the last `len % 4` one by \
                 one, with the same results bit for bit.",
            )
        }
    };
    fns.extend(quote! {
        /// `P` and `Q` at joint values `q` (see [`JOINT_NAMES`]), from one straight-line
        /// program: `P V_B = Q q̇` is the no-slip condition of every wheel.
        #[doc = ""]
        #[doc = #cnt]
        #[must_use]
        #inline_hint
        pub fn constraints(&self, #qa #ga) -> (PMatrix, QMatrix) {
            #code
        }
        #tail
        #[doc = #batch_head]
        ///
        /// The layout is nalgebra's: a slice of joint arrays in, a slice of the same
        /// `(PMatrix, QMatrix)` pairs [`Self::constraints`] returns out, so a planner or an
        /// MPC loop that holds configurations and matrices keeps them as they are (a
        /// structure-of-arrays layout would save the stores of the structural zeros, but
        /// every caller would have to transpose in and out).
        #[doc = ""]
        #[doc = #batch_doc]
        ///
        /// # Errors
        ///
        /// [`::awr_core::DimError`] if `out` (or `gamma`) is not as long as `q`; nothing is
        /// written then.
        pub fn constraints_batch(&self, q: &[Joints], #g_batch out: &mut [(PMatrix, QMatrix)]) -> Result<(), ::awr_core::DimError> {
            ::awr_core::check_len("out", out.len(), q.len())?;
            #batch_check
            #batch_code
            Ok(())
        }
    });
    for (name, exprs, ty, cols, doc) in [
        (
            "p",
            &p_all,
            quote!(PMatrix),
            nb,
            "`P`: rows [`ROW_NAMES`], columns [`BODY_NAMES`].",
        ),
        (
            "q",
            &q_all,
            quote!(QMatrix),
            nj,
            "`Q`: rows [`ROW_NAMES`], columns [`JOINT_NAMES`].",
        ),
    ] {
        let fname = ident(name);
        let mut formula = String::from("```text\n");
        let rows_e: Vec<Vec<Expr>> = exprs.chunks(cols).map(|c| c.to_vec()).collect();
        if planar {
            formula.push_str(&matrix_text(&rows_e, &full));
        } else {
            let col_names = if name == "p" { &l.body } else { &l.joint_names };
            formula.push_str(&entries_text(
                &rows_e,
                &l.rows,
                col_names,
                &full.clone().product_form(true),
            ));
        }
        formula.push_str("```");
        let fdoc = doc_lines(&formula);
        // `P` needs every sin_cos `constraints` computes, so it is `constraints`' first half
        // (a few flops of Q more, and one straight-line program less in the module); `Q`
        // alone needs far fewer, so it has its own program.
        let (args, code, cnt) = if name == "p" {
            let g = if planar {
                quote!()
            } else {
                quote!(, gamma: &Gammas)
            };
            let c = counts[0].1;
            counts.push((name.to_string(), c));
            (
                quote!(q: &Joints #g),
                quote!(self.constraints(q #g_pass).0),
                " Computed by [`Self::constraints`]; operation counts as there.".to_string(),
            )
        } else {
            let b = body(&inputs, exprs)?;
            counts.push((name.to_string(), b.counts));
            let (qa, ga) = (q_arg(b.uses_q), g_arg(b.uses_gamma));
            let lets = b.lets;
            let m = ident("m");
            let f = fill(&m, &ty, &b.outs, cols);
            (
                quote!(#qa #ga),
                quote!(#lets #f #m),
                format!(" Operation counts: {}.", b.counts),
            )
        };
        fns.extend(quote! {
            #[doc = #doc]
            #[doc = ""]
            #fdoc
            #[doc = ""]
            #[doc = #cnt]
            #[must_use]
            pub fn #fname(&self, #args) -> #ty {
                #code
            }
        });
    }
    fns.extend(second_order(model, &dot_inputs, &bake, &mut counts)?);
    // Per-branch functions.
    for (bi, br) in model.branches.iter().enumerate() {
        let mb = br.joints.len();
        let kn = br.p.len();
        let k = lit(kn);
        let pe: Vec<Expr> = br.p.iter().flatten().map(bake).collect();
        let qe: Vec<Expr> = br.q.iter().flatten().map(bake).collect();
        let mut all = pe.clone();
        all.extend(qe.iter().cloned());
        let b = body(&inputs, &all)?;
        let fname = format_ident!("branch_{}", bi + 1);
        counts.push((fname.to_string(), b.counts));
        let (qa, ga) = (q_arg(b.uses_q), g_arg(b.uses_gamma));
        let lets = b.lets;
        let (pi, qi) = (ident("p_i"), ident("q_i"));
        let (nbl, mbl) = (lit(nb), lit(mb));
        let pty = quote!(::nalgebra::SMatrix<f64, #k, #nbl>);
        let qty = quote!(::nalgebra::SMatrix<f64, #k, #mbl>);
        let pf = fill(&pi, &quote!(<#pty>), &b.outs[..kn * nb], nb);
        let qf = fill(&qi, &quote!(<#qty>), &b.outs[kn * nb..], mb);
        let style = Style::text()
            .compact(br.labels.clone())
            .product_form(!planar)
            .names(names.clone());
        let row_names: Vec<String> = l.row_specs[bi]
            .iter()
            .map(|r| r.suffix().to_string())
            .collect();
        let (p_text, q_text) = if planar {
            (matrix_text(&br.p, &style), matrix_text(&br.q, &style))
        } else {
            (
                entries_text(&br.p, &row_names, &l.body, &style),
                entries_text(&br.q, &row_names, &br.joints, &style),
            )
        };
        let legend: BTreeMap<&String, &str> = br
            .labels
            .iter()
            .map(|(s, lab)| (lab, names.get(s).map_or(s.name(), String::as_str)))
            .collect();
        let legend: Vec<String> = legend
            .iter()
            .map(|(lab, s)| format!("{lab} = {s}"))
            .collect();
        let text = format!(
            "Branch `{}` (wheel `{}`): `P_{n} V_B = Q_{n} q̇_{n}`, Q columns [{}].\n\n```text\nP_{n} =\n{}Q_{n} =\n{}```\n{}\nOperation counts: {}.",
            br.name,
            br.wheel,
            br.joints.join(", "),
            p_text,
            q_text,
            if legend.is_empty() {
                String::new()
            } else {
                format!("\nCompact angles: {}.\n", legend.join(", "))
            },
            b.counts,
            n = bi + 1
        );
        let d = doc_lines(&text);
        fns.extend(quote! {
            #d
            #[must_use]
            pub fn #fname(&self, #qa #ga) -> (#pty, #qty) {
                #lets
                #pf
                #qf
                (#pi, #qi)
            }
        });
    }
    let _ = nw;

    // Constants and types.
    let name = &model.robot;
    let source = &options.source;
    let body_names = &l.body;
    let row_names = &l.rows;
    let joint_names = &l.joint_names;
    let wheel_names: Vec<&String> = model.branches.iter().map(|b| &b.wheel).collect();
    let nwh = lit(wheel_names.len());
    let (nr, nb, nj) = (lit(nr), lit(nb), lit(nj));
    let (param_struct, param_consts) = if !options.bake_params && param_fields.is_empty() {
        (
            quote! {
                /// The description has no named parameters (URDF numbers are constants).
                #[derive(Debug, Clone, Copy, Default, PartialEq)]
                pub struct Params {}
            },
            quote!(),
        )
    } else if options.bake_params {
        let mut const_namer = Namer::reserving(CONST_RESERVED);
        let consts = model.params.iter().map(|(s, v)| {
            let c = format_ident!("{}", const_namer.unique(snake(s.name()).to_uppercase()));
            let doc = format!(" Parameter `{}` (baked in).", s.name());
            let v = float_with(*v, false);
            quote!(#[doc = #doc] pub const #c: f64 = #v;)
        });
        (
            quote! {
                /// Parameters are baked into the code as constants; this struct is empty.
                #[derive(Debug, Clone, Copy, Default, PartialEq)]
                pub struct Params {}
            },
            quote!(#(#consts)*),
        )
    } else {
        let fields = param_fields.iter().map(|(f, _, n)| {
            let doc = format!(" Parameter `{n}`.");
            quote!(#[doc = #doc] pub #f: f64,)
        });
        let inits = param_fields.iter().map(|(f, v, _)| {
            let v = float_with(*v, false);
            quote!(#f: #v,)
        });
        (
            quote! {
                /// Named parameters of the description; `Default` gives the description's values.
                #[derive(Debug, Clone, Copy, PartialEq)]
                pub struct Params { #(#fields)* }
                impl Default for Params {
                    fn default() -> Self { Self { #(#inits)* } }
                }
            },
            quote!(),
        )
    };
    let gammas_ty = if planar {
        quote!()
    } else {
        quote! {
            /// Contact angles, one per wheel (see [`WHEEL_NAMES`]).
            pub type Gammas = [f64; NUM_WHEELS];
        }
    };
    let gamma_local = if planar {
        quote!()
    } else {
        quote!(let mut ga = [0.0; NUM_WHEELS]; ga.copy_from_slice(gamma);)
    };
    let gamma_check = if planar {
        quote!()
    } else {
        quote!(::awr_core::check_len("gamma", gamma.len(), NUM_WHEELS)?;)
    };
    let g_name = if planar {
        quote!(_gamma)
    } else {
        quote!(gamma)
    };
    let g_call = if planar { quote!() } else { quote!(, &ga) };
    let (gd_name, gamma_dot_check, gamma_dot_local, gd_call) = if planar {
        (quote!(_gamma_dot), quote!(), quote!(), quote!())
    } else {
        (
            quote!(gamma_dot),
            quote!(::awr_core::check_len("gamma_dot", gamma_dot.len(), NUM_WHEELS)?;),
            quote!(let mut gda = [0.0; NUM_WHEELS]; gda.copy_from_slice(gamma_dot);),
            quote!(, &gda),
        )
    };
    // The SIMD form copies into the slices inside the dispatched instance: the matrices
    // stay in registers instead of crossing the out-of-line call (swerve through the
    // trait: 57 ns with `constraints` and two copies).
    let eval_body = if simd_mode {
        let (gt, gf, gs) = if planar {
            (quote!(), quote!(), quote!())
        } else {
            (quote!(&'a Gammas,), quote!(&ga,), quote!(, self.2))
        };
        let (pf, qf) = if planar {
            (quote!(self.2), quote!(self.3))
        } else {
            (quote!(self.3), quote!(self.4))
        };
        quote! {
            struct Kernel<'a>(&'a self::#robot_ty, &'a Joints, #gt &'a mut [f64], &'a mut [f64]);
            impl ::awr_core::simd::Kernel for Kernel<'_> {
                type Output = ();
                #[inline(always)]
                fn run<S: ::awr_core::simd::Simd>(self, simd: S) {
                    let (pm, qmm) = self.0.constraints_with(simd, self.1 #gs);
                    #pf.copy_from_slice(pm.as_slice());
                    #qf.copy_from_slice(qmm.as_slice());
                }
            }
            ::awr_core::simd::dispatch(Kernel(self, &qa, #gf p, qm));
        }
    } else {
        quote! {
            let (pm, qmm) = self.constraints(&qa #g_call);
            p.copy_from_slice(pm.as_slice());
            qm.copy_from_slice(qmm.as_slice());
        }
    };
    let _ = g_pass;
    let st = model.structure();
    let npost = lit(st.posture.len());
    let post: Vec<Literal> = st.posture.iter().map(|&c| lit(c)).collect();
    let limits: Vec<TokenStream> = st
        .rate_limits
        .iter()
        .map(|&v| {
            if v.is_finite() {
                float_with(v, false)
            } else {
                quote!(f64::INFINITY)
            }
        })
        .collect();
    let bound = |v: f64| {
        if v == f64::INFINITY {
            quote!(f64::INFINITY)
        } else if v == f64::NEG_INFINITY {
            quote!(f64::NEG_INFINITY)
        } else {
            float_with(v, false)
        }
    };
    let lower_limits: Vec<TokenStream> = st.lower_limits.iter().map(|&v| bound(v)).collect();
    let upper_limits: Vec<TokenStream> = st.upper_limits.iter().map(|&v| bound(v)).collect();
    let actuated = &st.actuated;
    let steps = if options.controllers {
        crate::control::steps(model, &st, &robot_ty, options.bake_params, simd_mode)
    } else {
        crate::control::Steps {
            items: TokenStream::new(),
            controller_impl: TokenStream::new(),
        }
    };
    let kinds: Vec<TokenStream> = st
        .wheel_kinds
        .iter()
        .map(|k| {
            let v = format_ident!("{}", camel(k.name()));
            quote!(::awr_core::WheelKind::#v)
        })
        .collect();
    let wheel_rows = lits_of(&st.wheel_rows);
    let (mut grows, mut grow_ends, mut gcols, mut gcol_ends) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (r, c) in &st.groups {
        grows.extend(r.iter().copied());
        grow_ends.push(grows.len());
        gcols.extend(c.iter().copied());
        gcol_ends.push(gcols.len());
    }
    let ngroups = lit(st.groups.len());
    let ngcols = lit(gcols.len());
    let (grows, grow_ends, gcols, gcol_ends) = (
        lits_of(&grows),
        lits_of(&grow_ends),
        lits_of(&gcols),
        lits_of(&gcol_ends),
    );
    let families: Vec<TokenStream> = st
        .families
        .iter()
        .map(|f| {
            let v = format_ident!("{}", camel(f.name()));
            quote!(::awr_core::Family::#v)
        })
        .collect();
    let nfam = lit(families.len());
    let steering: Vec<TokenStream> = st
        .steering
        .iter()
        .map(|e| {
            let (j, x, y, sign) = (lit(e.joint), lit(e.rows[0]), lit(e.rows[1]), e.sign);
            quote!(::awr_core::Steering { joint: #j, sign: #sign, rows: [#x, #y] })
        })
        .collect();
    let nsteer = lit(steering.len());
    let step_items = steps.items;
    let controller_impl = steps.controller_impl;
    let robot_doc = format!(" The rolling constraints of `{name}`, generated from `{source}`.");
    let tokens = quote! {
        /// Robot name.
        pub const NAME: &str = #name;
        /// Description file this module was generated from.
        pub const SOURCE: &str = #source;
        /// Planar robot: body `[vx, vy, wz]`, two rows per wheel.
        pub const PLANAR: bool = #planar;
        /// Constraint rows.
        pub const NUM_ROWS: usize = #nr;
        /// Body-twist components.
        pub const NUM_BODY: usize = #nb;
        /// Assembled joints (columns of `Q`).
        pub const NUM_JOINTS: usize = #nj;
        /// Wheels.
        pub const NUM_WHEELS: usize = #nwh;
        /// Body-twist component names.
        pub const BODY_NAMES: [&str; NUM_BODY] = [#(#body_names),*];
        /// Row names, wheel by wheel.
        pub const ROW_NAMES: [&str; NUM_ROWS] = [#(#row_names),*];
        /// Joint names, in the order of `q` and of the columns of `Q`.
        pub const JOINT_NAMES: [&str; NUM_JOINTS] = [#(#joint_names),*];
        /// Wheel joint names.
        pub const WHEEL_NAMES: [&str; NUM_WHEELS] = [#(#wheel_names),*];
        /// `P`: rows × body.
        pub type PMatrix = ::nalgebra::SMatrix<f64, NUM_ROWS, NUM_BODY>;
        /// `Q`: rows × joints.
        pub type QMatrix = ::nalgebra::SMatrix<f64, NUM_ROWS, NUM_JOINTS>;
        /// Joint values in [`JOINT_NAMES`] order.
        pub type Joints = [f64; NUM_JOINTS];
        /// A body twist in [`BODY_NAMES`] order.
        pub type Body = [f64; NUM_BODY];
        /// Posture joints (controllers regulate them).
        pub const NUM_POSTURE: usize = #npost;
        /// Columns of the posture joints, description order.
        pub const POSTURE: [usize; NUM_POSTURE] = [#(#post),*];
        /// Posture-joint rates in [`POSTURE`] order.
        pub type Posture = [f64; NUM_POSTURE];
        /// Joint-rate limits from the description (where it gives none: 20 rad/s, 0.5 m/s for a prismatic joint).
        pub const RATE_LIMITS: [f64; NUM_JOINTS] = [#(#limits),*];
        /// Lower position limits from the description (`-∞` where none, or continuous).
        pub const LOWER_LIMITS: [f64; NUM_JOINTS] = [#(#lower_limits),*];
        /// Upper position limits from the description (`+∞` where none, or continuous).
        pub const UPPER_LIMITS: [f64; NUM_JOINTS] = [#(#upper_limits),*];
        /// Whether each joint is driven by an actuator (the steps never command the others).
        pub const ACTUATED: [bool; NUM_JOINTS] = [#(#actuated),*];
        /// Kind of each wheel.
        pub const WHEEL_KINDS: [::awr_core::WheelKind; NUM_WHEELS] = [#(#kinds),*];
        /// Constraint rows of each wheel.
        pub const WHEEL_ROWS: [usize; NUM_WHEELS] = [#(#wheel_rows),*];
        /// Groups of coupled branches (`Q` is block-diagonal over them): their rows,
        /// concatenated, and where each group's rows end.
        pub const GROUP_ROWS: [usize; NUM_ROWS] = [#(#grows),*];
        /// End of each group's rows in [`GROUP_ROWS`].
        pub const GROUP_ROW_ENDS: [usize; #ngroups] = [#(#grow_ends),*];
        /// Each group's joint columns, concatenated.
        pub const GROUP_COLS: [usize; #ngcols] = [#(#gcols),*];
        /// End of each group's columns in [`GROUP_COLS`].
        pub const GROUP_COL_ENDS: [usize; #ngroups] = [#(#gcol_ends),*];
        /// The controller families that apply to this robot.
        pub const FAMILIES: [::awr_core::Family; #nfam] = [#(#families),*];
        /// Steering joints and the wheels they turn (`[x row, y row]`), ascending by joint.
        pub const STEERING: [::awr_core::Steering; #nsteer] = [#(#steering),*];
        #gammas_ty
        #lane_types
        #param_consts
        #param_struct
        #[doc = #robot_doc]
        #[derive(Debug, Clone, Copy, Default, PartialEq)]
        pub struct #robot_ty {
            /// The parameters used by every evaluation.
            pub params: Params,
        }
        impl #robot_ty {
            /// A robot with the given parameters.
            #[must_use]
            pub const fn new(params: Params) -> Self { Self { params } }
            #fns
            #step_items
        }
        #controller_impl
        impl ::awr_core::ConstraintSystem for #robot_ty {
            fn name(&self) -> &str { NAME }
            fn planar(&self) -> bool { PLANAR }
            fn dims(&self) -> ::awr_core::Dims {
                ::awr_core::Dims { rows: NUM_ROWS, body: NUM_BODY, joints: NUM_JOINTS, wheels: NUM_WHEELS }
            }
            fn body_name(&self, i: usize) -> &str { BODY_NAMES.get(i).copied().unwrap_or("") }
            fn row_name(&self, i: usize) -> &str { ROW_NAMES.get(i).copied().unwrap_or("") }
            fn joint_name(&self, i: usize) -> &str { JOINT_NAMES.get(i).copied().unwrap_or("") }
            fn wheel_name(&self, i: usize) -> &str { WHEEL_NAMES.get(i).copied().unwrap_or("") }
            fn structure(&self) -> ::awr_core::Structure<'_> {
                ::awr_core::Structure {
                    wheel_kinds: &WHEEL_KINDS,
                    wheel_rows: &WHEEL_ROWS,
                    group_rows: &GROUP_ROWS,
                    group_row_ends: &GROUP_ROW_ENDS,
                    group_cols: &GROUP_COLS,
                    group_col_ends: &GROUP_COL_ENDS,
                    posture: &POSTURE,
                    rate_limits: &RATE_LIMITS,
                    lower_limits: &LOWER_LIMITS,
                    upper_limits: &UPPER_LIMITS,
                    actuated: &ACTUATED,
                    families: &FAMILIES,
                    steering: &STEERING,
                }
            }
            fn eval_into(&self, q: &[f64], #g_name: &[f64], p: &mut [f64], qm: &mut [f64]) -> Result<(), ::awr_core::DimError> {
                ::awr_core::check_len("q", q.len(), NUM_JOINTS)?;
                #gamma_check
                ::awr_core::check_len("p", p.len(), NUM_ROWS * NUM_BODY)?;
                ::awr_core::check_len("qm", qm.len(), NUM_ROWS * NUM_JOINTS)?;
                let mut qa = [0.0; NUM_JOINTS];
                qa.copy_from_slice(q);
                #gamma_local
                #eval_body
                Ok(())
            }
            fn eval_dot_into(&self, q: &[f64], #g_name: &[f64], qdot: &[f64], #gd_name: &[f64], pdot: &mut [f64], qmdot: &mut [f64]) -> Result<(), ::awr_core::DimError> {
                ::awr_core::check_len("q", q.len(), NUM_JOINTS)?;
                #gamma_check
                ::awr_core::check_len("qdot", qdot.len(), NUM_JOINTS)?;
                #gamma_dot_check
                ::awr_core::check_len("pdot", pdot.len(), NUM_ROWS * NUM_BODY)?;
                ::awr_core::check_len("qmdot", qmdot.len(), NUM_ROWS * NUM_JOINTS)?;
                let mut qa = [0.0; NUM_JOINTS];
                qa.copy_from_slice(q);
                let mut qda = [0.0; NUM_JOINTS];
                qda.copy_from_slice(qdot);
                #gamma_local
                #gamma_dot_local
                let (pm, qmm) = self.constraints_dot(&qa #g_call, &qda #gd_call);
                pdot.copy_from_slice(pm.as_slice());
                qmdot.copy_from_slice(qmm.as_slice());
                Ok(())
            }
        }
    };
    Ok(Emitted {
        tokens,
        counts,
        lanes: simd_mode,
    })
}

/// `constraints_dot`: `Ṗ`, `Q̇` from one straight-line program of the symbolic time
/// derivatives (awr-kin's `ConstraintModel::p_dot`, `q_dot`).
fn second_order(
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
