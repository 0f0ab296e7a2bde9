//! Generated controller steps, specialised to the model: for each controller family the
//! robot admits (decided with the derivation, [`awr_kin::StructureBuf::families`]), one
//! allocation-free `…_step` method with static sizes, and one `awr_core::Controller` impl
//! that dispatches on [`Family`]. The algorithms are awr-core's kernels
//! (`awr_core::kernels::scheme1_group…`, `scheme2_group`); the generator only supplies each
//! group's blocks — straight from the branch function where a group is one branch, gathered
//! from `constraints` where branches share joints — and picks the kernel from the structure
//! it knows (`Q_C` a permuted diagonal: division per row, or one multiplication when the
//! entries are baked-in constants). In `--sincos simd` modules the same emitters also run in
//! lane form ([`Ctx`]): `…_step_lanes` / `…_step_lanes_with`, four configurations per call
//! on `F64x4`, every block gathered from one `constraints_lanes_with`.

use awr_core::Family;
use awr_kin::{ConstraintModel, StructureBuf};
use awr_sym::Expr;
use proc_macro2::{Literal, TokenStream};
use quote::{ToTokens, format_ident, quote};

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn lits(v: &[usize]) -> Vec<Literal> {
    v.iter().map(|&x| lit(x)).collect()
}

/// The scalar form of the steps (`f64`, one configuration) or their lane form (`F64x4`,
/// four configurations, `--sincos simd` modules): the tokens that differ between them. The
/// algorithm — blocks, kernels, order of operations — is the same, so lane `l` of a lane
/// step computes the scalar step of configuration `l`.
#[derive(Clone, Copy)]
struct Ctx<'a> {
    lanes: bool,
    robot: &'a proc_macro2::Ident,
}

/// A step's parameter: name, type, and whether it is passed by reference.
type Param = (&'static str, TokenStream, bool);

impl Ctx<'_> {
    /// The number type.
    fn real(self) -> TokenStream {
        if self.lanes {
            quote!(::awr_core::simd::F64x4)
        } else {
            quote!(f64)
        }
    }
    fn zero(self) -> TokenStream {
        if self.lanes {
            quote!(::awr_core::simd::F64x4::ZERO)
        } else {
            quote!(0.0)
        }
    }
    /// A module's array type (`Joints`, `Body`, `Posture`, `Gammas`) in this form.
    fn ty(self, base: &str) -> proc_macro2::Ident {
        format_ident!("{}{}", base, if self.lanes { "Lanes" } else { "" })
    }
    fn report_ty(self) -> TokenStream {
        if self.lanes {
            quote!([::awr_core::StepReport; 4])
        } else {
            quote!(::awr_core::StepReport)
        }
    }
    fn report_default(self) -> TokenStream {
        if self.lanes {
            quote!([::awr_core::StepReport::default(); 4])
        } else {
            quote!(::awr_core::StepReport::default())
        }
    }
    fn note_damped(self) -> TokenStream {
        if self.lanes {
            quote!(::awr_core::kernels::note_damped_lanes(&mut report, damped);)
        } else {
            quote!(report.damped |= damped;)
        }
    }
    fn note_residual(self) -> TokenStream {
        if self.lanes {
            quote!(::awr_core::kernels::note_residual_lanes(&mut report, res2);)
        } else {
            quote!(report.residual = ::awr_core::sqrt(res2);)
        }
    }
    fn steering_error(self) -> TokenStream {
        if self.lanes {
            quote!(::awr_core::kernels::steering_error_lanes)
        } else {
            quote!(::awr_core::kernels::steering_error)
        }
    }
    /// A vector expression times a scalar of this form.
    fn scaled(self, v: TokenStream, s: TokenStream) -> TokenStream {
        if self.lanes {
            quote!(#v.map(|e| e * #s))
        } else {
            quote!(#v * #s)
        }
    }
    /// `P`, `Q` of the configuration(s), for the blocks gathered from them.
    fn gather(self, g_pass: &TokenStream) -> TokenStream {
        if self.lanes {
            quote!(let (p, qm) = self.constraints_lanes_with(simd, q #g_pass);)
        } else {
            quote!(let (p, qm) = self.constraints(q #g_pass);)
        }
    }
    /// The step method: `pub fn name(&self, params) -> (Joints, StepReport) { body }`; in
    /// lane form `name_lanes_with<S: Simd>(&self, simd: S, …)` (inlined into the caller's
    /// instance) and `name_lanes(…)`, which dispatches to the best instruction set.
    fn method(self, doc: &str, name: &str, params: &[Param], body: TokenStream) -> TokenStream {
        let (joints, report) = (self.ty("Joints"), self.report_ty());
        let names: Vec<proc_macro2::Ident> = params
            .iter()
            .map(|(n, _, _)| format_ident!("{n}"))
            .collect();
        let tys: Vec<TokenStream> = params
            .iter()
            .map(|(_, t, r)| if *r { quote!(&#t) } else { quote!(#t) })
            .collect();
        let doc: Vec<&str> = doc.split('\n').collect();
        if !self.lanes {
            let f = format_ident!("{name}");
            return quote! {
                #(#[doc = #doc])*
                #[must_use]
                pub fn #f(&self, #(#names: #tys),*) -> (#joints, #report) {
                    #body
                }
            };
        }
        let (with, plain) = (
            format_ident!("{name}_lanes_with"),
            format_ident!("{name}_lanes"),
        );
        let mut with_doc = vec![
            format!(" [`Self::{name}`] of four configurations, one per lane (argument `j` of"),
            " configuration `l` in lane `l`), with the instruction set `simd`: lane `l` of the"
                .to_string(),
            format!(" result is [`Self::{name}`] of configuration `l` (tested to 1e-12), and each"),
            " configuration has its own report. `P`, `Q` come from one".to_string(),
            " [`Self::constraints_lanes_with`]. No allocation.".to_string(),
        ];
        for (n, _, by_ref) in params {
            if !by_ref {
                with_doc.push(format!(" `{n}` is one value for all four."));
            }
        }
        let plain_doc = format!(" [`Self::{name}_lanes_with`] with the best instruction set.");
        let fields: Vec<TokenStream> = params
            .iter()
            .map(|(_, t, r)| if *r { quote!(&'a #t) } else { quote!(#t) })
            .collect();
        let idx: Vec<syn::Index> = (1..=params.len()).map(syn::Index::from).collect();
        let robot = self.robot;
        quote! {
            #(#[doc = #with_doc])*
            #[inline(always)]
            #[must_use]
            pub fn #with<S: ::awr_core::simd::Simd>(&self, simd: S, #(#names: #tys),*) -> (#joints, #report) {
                #body
            }
            #[doc = #plain_doc]
            #[must_use]
            pub fn #plain(&self, #(#names: #tys),*) -> (#joints, #report) {
                struct Kernel<'a>(&'a self::#robot, #(#fields),*);
                impl ::awr_core::simd::Kernel for Kernel<'_> {
                    type Output = (#joints, #report);
                    #[inline(always)]
                    fn run<S: ::awr_core::simd::Simd>(self, simd: S) -> Self::Output {
                        self.0.#with(simd, #(self.#idx),*)
                    }
                }
                ::awr_core::simd::dispatch(Kernel(self, #(#names),*))
            }
        }
    }
}

/// If `rows × cols` of `q` has exactly one structural non-zero per row, in distinct columns,
/// the column of each row.
fn permuted_diagonal(q: &[Vec<Expr>], rows: &[usize], cols: &[usize]) -> Option<Vec<usize>> {
    let mut out = Vec::new();
    for &r in rows {
        let nz: Vec<usize> = cols
            .iter()
            .copied()
            .filter(|&c| !q[r][c].is_zero())
            .collect();
        match nz.as_slice() {
            [c] if !out.contains(c) => out.push(*c),
            _ => return None,
        }
    }
    Some(out)
}

/// The entries of `q[rows × cols]` as numbers, when they are all free of joint angles
/// (parameters count as numbers only when baked in).
fn constant_block(
    model: &ConstraintModel,
    q: &[Vec<Expr>],
    rows: &[usize],
    cols: &[usize],
    bake: bool,
) -> Option<nalgebra::DMatrix<f64>> {
    let params: std::collections::BTreeMap<awr_sym::Symbol, f64> =
        model.params.iter().cloned().collect();
    let mut m = nalgebra::DMatrix::zeros(rows.len(), cols.len());
    for (i, &r) in rows.iter().enumerate() {
        for (j, &c) in cols.iter().enumerate() {
            let e = &q[r][c];
            let v = if bake {
                e.subs(&|s: &awr_sym::Symbol| params.get(s).copied())
                    .as_constant()
            } else {
                e.as_constant()
            }?;
            m[(i, j)] = v;
        }
    }
    Some(m)
}

/// Least squares with a constant, well-conditioned block, unrolled: `x = Q⁺ t` with the
/// pseudo-inverse computed here, only its nonzero entries multiplied, and the squared
/// residual `‖t − Q x‖²` added to `res2`. `t` and `x` are the names of the right-hand side
/// (an `SVector`) and of the result (an array of `C` numbers starting at `zero`: `0.0`, or
/// the lane zero in lane form). `None` when the block is ill-conditioned (then the run-time
/// damped solve is used).
fn constant_least_squares(qc: &nalgebra::DMatrix<f64>, zero: &TokenStream) -> Option<TokenStream> {
    let sv = qc.clone().svd(false, false).singular_values;
    let max = sv.iter().fold(0.0f64, |a, &x| a.max(x));
    let min = sv.iter().fold(f64::INFINITY, |a, &x| a.min(x));
    // Damping would stay off (normalised determinant far above its threshold).
    if !(max > 0.0 && min > 0.1 * max) {
        return None;
    }
    let mut k = qc.clone().pseudo_inverse(1e-12 * max).ok()?;
    let (r, c) = (qc.nrows(), qc.ncols());
    // The residual map `I − Q Q⁺`; entries at rounding level are exact zeros.
    let mut m = nalgebra::DMatrix::<f64>::identity(r, r) - qc * &k;
    let kmax = k.amax();
    k.iter_mut().for_each(|v| {
        if v.abs() <= 1e-12 * kmax {
            *v = 0.0
        }
    });
    m.iter_mut().for_each(|v| {
        if v.abs() <= 1e-12 {
            *v = 0.0
        }
    });
    let sum = |coef: &dyn Fn(usize) -> f64, n: usize| -> Option<TokenStream> {
        let mut it = (0..n).filter(|&i| coef(i) != 0.0);
        let first = it.next()?;
        // `c · t[i]`, a unit coefficient written as the sign alone.
        let term = |v: f64, il: Literal| {
            if v == 1.0 {
                quote!(t[#il])
            } else {
                quote!(#v * t[#il])
            }
        };
        let (v, il) = (coef(first), lit(first));
        let mut e = if v == -1.0 {
            quote!(-t[#il])
        } else {
            term(v, il)
        };
        for i in it {
            let (v, t_i) = (coef(i), term(coef(i).abs(), lit(i)));
            e = if v > 0.0 {
                quote!(#e + #t_i)
            } else {
                quote!(#e - #t_i)
            };
        }
        Some(e)
    };
    let mut body = TokenStream::new();
    for j in 0..c {
        let jl = lit(j);
        let e = sum(&|i| k[(j, i)], r).unwrap_or(zero.clone());
        body.extend(quote!(x[#jl] = #e;));
    }
    for i in 0..r {
        if let Some(e) = sum(&|kk| m[(i, kk)], r) {
            body.extend(quote! {
                let e = #e;
                res2 += e * e;
            });
        }
    }
    let cl = lit(c);
    Some(quote! {
        let mut x = [#zero; #cl];
        #body
    })
}

/// One group's blocks: where `pg` (rows × body) and `qg` (rows × `cols.len()`) come from.
struct Block {
    rows: Vec<usize>,
    /// Global joint columns in `qg`'s column order.
    cols: Vec<usize>,
    /// Tokens binding `pg` and `qg`.
    bind: TokenStream,
    /// Needs `let (p, qm) = self.constraints(…)` before the groups.
    gathers: bool,
}

/// In lane form every block is gathered from one `constraints_lanes_with` (its lanes are
/// computed together; the branch functions are scalar).
fn blocks(
    model: &ConstraintModel,
    st: &StructureBuf,
    g_pass: &TokenStream,
    ctx: Ctx,
) -> Vec<Block> {
    let l = &model.layout;
    let real = ctx.real();
    st.groups
        .iter()
        .map(|(rows, cols)| {
            let single = l
                .branch_rows
                .iter()
                .position(|r| r == rows)
                .filter(|&b| {
                    let mut c = l.branch_cols[b].clone();
                    c.sort_unstable();
                    c == *cols
                });
            match single {
                Some(b) if !ctx.lanes => {
                    let f = format_ident!("branch_{}", b + 1);
                    Block {
                        rows: rows.clone(),
                        cols: l.branch_cols[b].clone(),
                        bind: quote!(let (pg, qg) = self.#f(q #g_pass);),
                        gathers: false,
                    }
                }
                _ => {
                    // A single branch keeps its own column order (that of `branch_k`, so
                    // both forms sum in the same order).
                    let cols = single.map_or(cols, |b| &l.branch_cols[b]);
                    let (r, c) = (lit(rows.len()), lit(cols.len()));
                    let (rl, cl) = (lits(rows), lits(cols));
                    Block {
                        rows: rows.clone(),
                        cols: cols.clone(),
                        bind: quote! {
                            const ROWS: [usize; #r] = [#(#rl),*];
                            const COLS: [usize; #c] = [#(#cl),*];
                            let pg = ::nalgebra::SMatrix::<#real, #r, NUM_BODY>::from_fn(|i, j| p[(ROWS[i], j)]);
                            let qg = ::nalgebra::SMatrix::<#real, #r, #c>::from_fn(|i, j| qm[(ROWS[i], COLS[j])]);
                        },
                        gathers: true,
                    }
                }
            }
        })
        .collect()
}

pub(crate) struct Steps {
    /// Methods of the robot struct.
    pub items: TokenStream,
    /// `impl ::awr_core::Controller`.
    pub controller_impl: TokenStream,
}

/// The steps of every family in `st.families`. `bake`: parameters are baked in, so a `Q_C`
/// entry free of joint angles is a known number. `simd_module`: the module has the lane
/// form of `constraints` (`--sincos simd`), so the steps get their lane forms too.
pub(crate) fn steps(
    model: &ConstraintModel,
    st: &StructureBuf,
    robot_ty: &proc_macro2::Ident,
    bake: bool,
    simd_module: bool,
) -> Steps {
    let planar = model.layout.planar;
    let g_pass = if planar { quote!() } else { quote!(, gamma) };
    let g_pass_arg = if planar { quote!() } else { quote!(&ga,) };
    let mut items = TokenStream::new();
    let mut arms = TokenStream::new();
    let q = model.q();
    let forms: &[bool] = if simd_module {
        &[false, true]
    } else {
        &[false]
    };
    for &lanes in forms {
        let ctx = Ctx {
            lanes,
            robot: robot_ty,
        };
        let blocks = blocks(model, st, &g_pass, ctx);
        let gather = if blocks.iter().any(|b| b.gathers) {
            ctx.gather(&g_pass)
        } else {
            quote!()
        };
        let f = Gen {
            model,
            st,
            blocks: &blocks,
            q: &q,
            bake,
            gather: &gather,
            ctx,
        };
        for &family in &st.families {
            items.extend(match family {
                Family::Scheme1 => f.scheme1(),
                Family::Scheme2 => f.scheme2(),
                Family::Inverse => f.inverse(),
                Family::Steered => f.steered(),
                _ => TokenStream::new(),
            });
        }
    }
    for &family in &st.families {
        match family {
            Family::Scheme1 => {
                arms.extend(quote! {
                    ::awr_core::Family::Scheme1 => {
                        ::awr_core::check_len("eta_dot", input.eta_dot.len(), NUM_POSTURE)?;
                        let mut ea = [0.0; NUM_POSTURE];
                        ea.copy_from_slice(input.eta_dot);
                        self.scheme1_step(&qa, #g_pass_arg &xa, &ea)
                    }
                });
            }
            Family::Scheme2 => {
                arms.extend(quote! {
                    ::awr_core::Family::Scheme2 => {
                        ::awr_core::check_len("z", input.z.len(), NUM_JOINTS)?;
                        let mut za = [0.0; NUM_JOINTS];
                        za.copy_from_slice(input.z);
                        self.scheme2_step(&qa, #g_pass_arg &xa, &za)
                    }
                });
            }
            Family::Inverse => {
                arms.extend(quote! {
                    ::awr_core::Family::Inverse => self.inverse_step(&qa, #g_pass_arg &xa),
                });
            }
            Family::Steered => {
                arms.extend(quote! {
                    ::awr_core::Family::Steered => {
                        let mut xdda = [0.0; NUM_BODY];
                        if !input.xddot.is_empty() {
                            ::awr_core::check_len("xddot", input.xddot.len(), NUM_BODY)?;
                            xdda.copy_from_slice(input.xddot);
                        }
                        self.steered_step_ff(&qa, #g_pass_arg &xa, &xdda, input.k_steer)
                    }
                });
            }
            _ => {}
        }
    }
    let controller_impl = if st.families.is_empty() {
        quote! {
            /// No controller family of this version applies to this robot (see
            /// `awr analyze`); every step says so.
            impl ::awr_core::Controller for #robot_ty {
                fn step_into(&self, family: ::awr_core::Family, _input: &::awr_core::StepInput<'_>, _out: &mut [f64]) -> Result<::awr_core::StepReport, ::awr_core::ControlError> {
                    Err(::awr_core::ControlError::NotApplicable(family))
                }
            }
        }
    } else {
        let (g_check, g_local) = if planar {
            (quote!(), quote!())
        } else {
            (
                quote!(::awr_core::check_len("gamma", input.gamma.len(), NUM_WHEELS)?;),
                quote!(let mut ga = [0.0; NUM_WHEELS]; ga.copy_from_slice(input.gamma);),
            )
        };
        quote! {
            impl ::awr_core::Controller for #robot_ty {
                fn step_into(&self, family: ::awr_core::Family, input: &::awr_core::StepInput<'_>, out: &mut [f64]) -> Result<::awr_core::StepReport, ::awr_core::ControlError> {
                    ::awr_core::check_len("q", input.q.len(), NUM_JOINTS)?;
                    #g_check
                    ::awr_core::check_len("xdot", input.xdot.len(), NUM_BODY)?;
                    ::awr_core::check_len("out", out.len(), NUM_JOINTS)?;
                    let mut qa = [0.0; NUM_JOINTS];
                    qa.copy_from_slice(input.q);
                    let mut xa = [0.0; NUM_BODY];
                    xa.copy_from_slice(input.xdot);
                    #g_local
                    let (qd, report) = match family {
                        #arms
                        _ => return Err(::awr_core::ControlError::NotApplicable(family)),
                    };
                    out.copy_from_slice(&qd);
                    Ok(report)
                }
            }
        }
    };
    Steps {
        items,
        controller_impl,
    }
}

/// What the step emitters share: the model, its structure and blocks, and the form.
struct Gen<'a> {
    model: &'a ConstraintModel,
    st: &'a StructureBuf,
    blocks: &'a [Block],
    q: &'a [Vec<Expr>],
    bake: bool,
    gather: &'a TokenStream,
    ctx: Ctx<'a>,
}

impl Gen<'_> {
    /// The end of every step: the position limits kept where the description has any
    /// (`awr_core::kernels::crosses_limits`, then `keep_within_limits` on the whole `Q` of
    /// the configuration, evaluated only then), passive joints not commanded where there
    /// are any, the rate limits.
    fn finish(&self) -> TokenStream {
        let (ctx, st) = (self.ctx, self.st);
        let g_pass = if self.model.layout.planar {
            quote!()
        } else {
            quote!(, gamma)
        };
        let limits = if !self.bounded() {
            quote!()
        } else if ctx.lanes {
            quote! {
                let crosses = ::awr_core::kernels::crosses_limits(&qdot, q, &LOWER_LIMITS, &UPPER_LIMITS);
                if <::awr_core::simd::F64x4 as ::awr_core::kernels::Real>::any(crosses) {
                    let (_, qm_all) = self.constraints_lanes_with(simd, q #g_pass);
                    let held = ::awr_core::kernels::keep_within_limits(&mut qdot, q, &qm_all, &LOWER_LIMITS, &UPPER_LIMITS);
                    ::awr_core::kernels::note_limited_lanes(&mut report, held);
                }
            }
        } else {
            quote! {
                if ::awr_core::kernels::crosses_limits(&qdot, q, &LOWER_LIMITS, &UPPER_LIMITS) {
                    let (_, qm_all) = self.constraints(q #g_pass);
                    report.limited = ::awr_core::kernels::keep_within_limits(&mut qdot, q, &qm_all, &LOWER_LIMITS, &UPPER_LIMITS);
                }
            }
        };
        let passive = st.actuated.iter().any(|a| !a);
        let end = match (ctx.lanes, passive) {
            (true, true) => {
                quote!(let report = ::awr_core::kernels::finish_step_actuated_lanes(&mut qdot, &RATE_LIMITS, &ACTUATED, report);)
            }
            (true, false) => {
                quote!(let report = ::awr_core::kernels::finish_step_lanes(&mut qdot, &RATE_LIMITS, report);)
            }
            (false, true) => {
                quote!(let report = ::awr_core::kernels::finish_step_actuated(&mut qdot, &RATE_LIMITS, &ACTUATED, report);)
            }
            (false, false) => {
                quote!(let report = ::awr_core::kernels::finish_step(&mut qdot, &RATE_LIMITS, report);)
            }
        };
        quote!(#limits #end)
    }

    /// Whether some joint has a finite position limit.
    fn bounded(&self) -> bool {
        self.st
            .lower_limits
            .iter()
            .chain(&self.st.upper_limits)
            .any(|v| v.is_finite())
    }

    /// The leading parameters of every step: `q`, `gamma` for spatial robots, `xdot`.
    fn params(&self, more: &[Param]) -> Vec<Param> {
        let c = self.ctx;
        let mut v: Vec<Param> = vec![("q", c.ty("Joints").into_token_stream(), true)];
        if !self.model.layout.planar {
            v.push(("gamma", c.ty("Gammas").into_token_stream(), true));
        }
        v.push(("xdot", c.ty("Body").into_token_stream(), true));
        v.extend(more.iter().cloned());
        v
    }

    /// A step that solves by least squares and reports its residual (inverse, steered):
    /// zero rates, the groups' `body`, `√res2` into the report, the step's end.
    fn residual_step(
        &self,
        doc: &str,
        name: &str,
        params: &[Param],
        body: TokenStream,
    ) -> TokenStream {
        let (ctx, gather) = (self.ctx, self.gather);
        let (real, zero, report_default, note_residual, finish) = (
            ctx.real(),
            ctx.zero(),
            ctx.report_default(),
            ctx.note_residual(),
            self.finish(),
        );
        ctx.method(
            doc,
            name,
            params,
            quote! {
                #gather
                let xd = ::nalgebra::SVector::<#real, NUM_BODY>::from_column_slice(xdot);
                let mut qdot = [#zero; NUM_JOINTS];
                let mut report = #report_default;
                let mut res2 = #zero;
                #body
                #note_residual
                #finish
                (qdot, report)
            },
        )
    }

    /// Scheme II (Eq. 23–24), group by group through `awr_core::kernels::scheme2_group`.
    fn scheme2(&self) -> TokenStream {
        let (ctx, gather) = (self.ctx, self.gather);
        let (real, note_damped, report_default, finish) = (
            ctx.real(),
            ctx.note_damped(),
            ctx.report_default(),
            self.finish(),
        );
        let mut body = TokenStream::new();
        for b in self.blocks {
            let c = lit(b.cols.len());
            let cols = lits(&b.cols);
            let bind = &b.bind;
            body.extend(quote! {
                {
                    #bind
                    const BCOLS: [usize; #c] = [#(#cols),*];
                    let zg = ::nalgebra::SVector::<#real, #c>::from_fn(|j, _| z[BCOLS[j]]);
                    let (dq, damped) = ::awr_core::kernels::scheme2_group(&pg, &qg, &xd, &zg);
                    for (j, &col) in BCOLS.iter().enumerate() {
                        qdot[col] += dq[j];
                    }
                    #note_damped
                }
            });
        }
        let params = self.params(&[("z", ctx.ty("Joints").into_token_stream(), true)]);
        ctx.method(
            " Scheme II (Eq. 23–24): `q̇ = Q# P Ẋ_db + (I − Q# Q) Z`, computed group by group\n \
         as `q̇ = Z + Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ (P_g Ẋ_db − Q_g Z)`; `λ² = 0` away from\n \
         singularities (damping schedule in docs/control.md). Rates are scaled to\n \
         [`RATE_LIMITS`]. No allocation.",
            "scheme2_step",
            &params,
            quote! {
                #gather
                let xd = ::nalgebra::SVector::<#real, NUM_BODY>::from_column_slice(xdot);
                let mut qdot = *z;
                let mut report = #report_default;
                #body
                #finish
                (qdot, report)
            },
        )
    }

    /// Inverse kinematics, group by group through `awr_core::kernels::least_squares_group`, or
    /// unrolled with a pseudo-inverse computed at generation time where the block is constant.
    fn inverse(&self) -> TokenStream {
        let ctx = self.ctx;
        let (zero, note_damped) = (ctx.zero(), ctx.note_damped());
        let mut body = TokenStream::new();
        for b in self.blocks {
            let c = lit(b.cols.len());
            let cols = lits(&b.cols);
            let bind = &b.bind;
            if let Some(solve) = constant_block(self.model, self.q, &b.rows, &b.cols, self.bake)
                .as_ref()
                .and_then(|m| constant_least_squares(m, &zero))
            {
                body.extend(quote! {
                    {
                        #bind
                        let _ = &qg;
                        const BCOLS: [usize; #c] = [#(#cols),*];
                        // Q_g is constant here: its pseudo-inverse is computed by the generator.
                        let t = pg * xd;
                        #solve
                        for (j, &col) in BCOLS.iter().enumerate() {
                            qdot[col] = x[j];
                        }
                    }
                });
                continue;
            }
            let res = quote!(::awr_core::kernels::norm_squared(&(t - qg * x)));
            body.extend(quote! {
                {
                    #bind
                    const BCOLS: [usize; #c] = [#(#cols),*];
                    let t = pg * xd;
                    let (x, damped) = ::awr_core::kernels::least_squares_group(&qg, &t);
                    res2 += #res;
                    for (j, &col) in BCOLS.iter().enumerate() {
                        qdot[col] = x[j];
                    }
                    #note_damped
                }
            });
        }
        self.residual_step(
            " Inverse kinematics: every joint rate from the twist by least squares, group by\n \
         group (`q̇_g = Q_g⁺ P_g Ẋ_db`, damped near singularities); the residual\n \
         `‖P Ẋ − Q q̇‖` (the slip the constraints cannot avoid, e.g. a skid-steer turning)\n \
         is reported. Rates are scaled to [`RATE_LIMITS`]. No allocation.",
            "inverse_step",
            &self.params(&[]),
            body,
        )
    }

    /// Steered wheels: each steering joint aimed by `awr_core::kernels::steering_error`, the
    /// other joints of its group by least squares at the current steering.
    fn steered(&self) -> TokenStream {
        let (ctx, st, q) = (self.ctx, self.st, self.q);
        let (real, zero, note_damped, steering_error) = (
            ctx.real(),
            ctx.zero(),
            ctx.note_damped(),
            ctx.steering_error(),
        );
        let mut body = TokenStream::new();
        for b in self.blocks {
            let local_row = |r: usize| b.rows.iter().position(|x| *x == r).unwrap_or(0);
            let local_col = |c: usize| b.cols.iter().position(|x| *x == c).unwrap_or(0);
            let mut joints: Vec<usize> = st
                .steering
                .iter()
                .map(|e| e.joint)
                .filter(|j| b.cols.contains(j))
                .collect();
            joints.dedup();
            let drive: Vec<usize> = b
                .cols
                .iter()
                .copied()
                .filter(|c| !joints.contains(c))
                .collect();
            let mut steer = TokenStream::new();
            let mut moves_rows = false;
            for &j in &joints {
                let entries: Vec<_> = st.steering.iter().filter(|e| e.joint == j).collect();
                let sign = entries[0].sign;
                let xs: Vec<Literal> = entries.iter().map(|e| lit(local_row(e.rows[0]))).collect();
                let ys: Vec<Literal> = entries.iter().map(|e| lit(local_row(e.rows[1]))).collect();
                let col = lit(j);
                let gain = if sign > 0.0 {
                    quote!(k_steer)
                } else {
                    quote!(-k_steer)
                };
                steer.extend(quote! {
                    qdot[#col] = #gain * #steering_error(#(t[#xs])+*, #(t[#ys])+*);
                });
                if !ctx.lanes {
                    // The steering-rate feed-forward (docs/control.md), from the rows of
                    // `P V̇` and `Ṗ V` computed once for the step.
                    let gx = lits(&entries.iter().map(|e| e.rows[0]).collect::<Vec<_>>());
                    let gy = lits(&entries.iter().map(|e| e.rows[1]).collect::<Vec<_>>());
                    steer.extend(quote! {
                        if let Some((pa, pdv)) = &ff {
                            qdot[#col] += ::awr_core::kernels::steering_feedforward(
                                [#(t[#xs])+*, #(t[#ys])+*],
                                [#(pa[#gx])+*, #(pa[#gy])+*],
                                [#(pdv[#gx])+*, #(pdv[#gy])+*],
                                k_steer * ::core::f64::consts::FRAC_PI_2,
                            );
                        }
                    });
                }
                // What this steering rate already does to the rows (zero for a wheel centred
                // on its steering axis; a caster module's wheels move along their x rows).
                if b.rows.iter().any(|&r| !q[r][j].is_zero()) {
                    moves_rows = true;
                    let lc = lit(local_col(j));
                    let moved = ctx.scaled(quote!(qg.column(#lc)), quote!(qdot[#col]));
                    steer.extend(quote! {
                        t -= #moved;
                    });
                }
            }
            let (r, d) = (lit(b.rows.len()), lit(drive.len()));
            let dl: Vec<Literal> = drive.iter().map(|&c| lit(local_col(c))).collect();
            let dg = lits(&drive);
            let bind = &b.bind;
            let t_decl = if moves_rows {
                quote!(let mut t = pg * xd;)
            } else {
                quote!(let t = pg * xd;)
            };
            if let Some(solve) = constant_block(self.model, q, &b.rows, &drive, self.bake)
                .as_ref()
                .and_then(|m| constant_least_squares(m, &zero))
            {
                body.extend(quote! {
                    {
                        #bind
                        #t_decl
                        #steer
                        const DCOLS: [usize; #d] = [#(#dg),*];
                        // The drive block is constant here: its pseudo-inverse is computed by
                        // the generator.
                        #solve
                        for (j, &col) in DCOLS.iter().enumerate() {
                            qdot[col] = x[j];
                        }
                    }
                });
                continue;
            }
            let res = quote!(::awr_core::kernels::norm_squared(&(t - qd * x)));
            body.extend(quote! {
            {
                #bind
                #t_decl
                #steer
                const DLOCAL: [usize; #d] = [#(#dl),*];
                const DCOLS: [usize; #d] = [#(#dg),*];
                let qd = ::nalgebra::SMatrix::<#real, #r, #d>::from_fn(|i, j| qg[(i, DLOCAL[j])]);
                let (x, damped) = ::awr_core::kernels::least_squares_group(&qd, &t);
                res2 += #res;
                for (j, &col) in DCOLS.iter().enumerate() {
                    qdot[col] = x[j];
                }
                #note_damped
            }
        });
        }
        if ctx.lanes {
            return self.residual_step(
                " Steered wheels: each steering joint turns its wheels towards the direction their\n \
         contacts must move in (read off the rows `P Ẋ_db`), the shorter way, at\n \
         `k_steer` times the angle error; the other joints by least squares at the\n \
         current steering (a wheel not yet aligned is driven at the cosine of its error);\n \
         the residual (misalignment slip) is reported. Rates are scaled to\n \
         [`RATE_LIMITS`]. No allocation. (No steering-rate feed-forward in the lane\n \
         form.)",
                "steered_step",
                &self.params(&[("k_steer", quote!(f64), false)]),
                body,
            );
        }
        let (g_pass, g_rates) = if self.model.layout.planar {
            (quote!(), quote!())
        } else {
            (quote!(, gamma), quote!(, &[0.0; NUM_WHEELS]))
        };
        let unit: Vec<TokenStream> = (0..self.model.layout.joints.len())
            .map(|c| {
                if st.steering.iter().any(|e| e.joint == c) {
                    quote!(1.0)
                } else {
                    quote!(0.0)
                }
            })
            .collect();
        let prelude = quote! {
            // The feed-forward's rows: `P V̇` and `Ṗ V` with every steering joint at unit
            // rate (none without a chassis acceleration).
            let ff = if xddot.iter().any(|a| *a != 0.0) {
                const UNIT: Joints = [#(#unit),*];
                let xdd = ::nalgebra::SVector::<f64, NUM_BODY>::from_column_slice(xddot);
                let (p_all, _) = self.constraints(q #g_pass);
                let (pd, _) = self.constraints_dot(q #g_pass, &UNIT #g_rates);
                Some((p_all * xdd, pd * xd))
            } else {
                None
            };
        };
        let (g_param, g_arg) = if self.model.layout.planar {
            (quote!(), quote!())
        } else {
            (quote!(gamma: &Gammas,), quote!(gamma,))
        };
        let plain = quote! {
            /// [`Self::steered_step_ff`] without a chassis acceleration (no feed-forward):
            /// the steering joints turn at `k_steer` times their angle error.
            #[must_use]
            pub fn steered_step(&self, q: &Joints, #g_param xdot: &Body, k_steer: f64) -> (Joints, ::awr_core::StepReport) {
                self.steered_step_ff(q, #g_arg xdot, &[0.0; NUM_BODY], k_steer)
            }
        };
        let ff_step = self.residual_step(
            " Steered wheels: each steering joint turns its wheels towards the direction their\n \
         contacts must move in (read off the rows `P Ẋ_db`), the shorter way, at\n \
         `k_steer` times the angle error, plus the steering-rate feed-forward for the\n \
         chassis acceleration `xddot` (zero: none; `awr_core::kernels::steering_feedforward`,\n \
         from [`Self::constraints_dot`]); the other joints by least squares at the\n \
         current steering (a wheel not yet aligned is driven at the cosine of its error);\n \
         the residual (misalignment slip) is reported. Rates are scaled to\n \
         [`RATE_LIMITS`]. No allocation.",
            "steered_step_ff",
            &self.params(&[
                ("xddot", ctx.ty("Body").into_token_stream(), true),
                ("k_steer", quote!(f64), false),
            ]),
            quote!(#prelude #body),
        );
        quote!(#plain #ff_step)
    }

    /// Scheme I (Eq. 17–21), group by group: the posture joints move at `eta_dot`, the others
    /// solve `Q_C q̇_C = P_g Ẋ − Q_H η̇` with the kernel the block's structure allows.
    fn scheme1(&self) -> TokenStream {
        let (ctx, gather, st, q, model, bake) = (
            self.ctx,
            self.gather,
            self.st,
            self.q,
            self.model,
            self.bake,
        );
        let (real, zero, note_damped, report_default, finish) = (
            ctx.real(),
            ctx.zero(),
            ctx.note_damped(),
            ctx.report_default(),
            self.finish(),
        );
        let mut body = TokenStream::new();
        let mut damps = false;
        for b in self.blocks {
            let local = |c: &usize| b.cols.iter().position(|x| x == c).unwrap_or(0);
            let solved: Vec<usize> = b
                .cols
                .iter()
                .copied()
                .filter(|c| !st.posture.contains(c))
                .collect();
            let posture: Vec<usize> = b
                .cols
                .iter()
                .copied()
                .filter(|c| st.posture.contains(c))
                .collect();
            let pidx: Vec<usize> = posture
                .iter()
                .map(|c| st.posture.iter().position(|x| x == c).unwrap_or(0))
                .collect();
            let (r, h) = (lit(b.rows.len()), lit(posture.len()));
            let hl: Vec<Literal> = posture.iter().map(|c| lit(local(c))).collect();
            let pidx = lits(&pidx);
            let bind = &b.bind;
            let posture_part = quote! {
                const HCOLS: [usize; #h] = [#(#hl),*];
                const PIDX: [usize; #h] = [#(#pidx),*];
                let qh = ::nalgebra::SMatrix::<#real, #r, #h>::from_fn(|i, j| qg[(i, HCOLS[j])]);
                let eh = ::nalgebra::SVector::<#real, #h>::from_fn(|j, _| eta_dot[PIDX[j]]);
            };
            let solve = match permuted_diagonal(q, &b.rows, &solved) {
                Some(perm) => {
                    // With baked parameters, a diagonal entry free of joint angles is a known
                    // nonzero number: multiply by its reciprocal, no damping needed.
                    let known: Option<Vec<f64>> = bake
                        .then(|| {
                            b.rows
                                .iter()
                                .zip(&perm)
                                .map(|(&r, &c)| {
                                    constant_block(model, q, &[r], &[c], true)
                                        .map(|m| m[(0, 0)])
                                        .filter(|v| v.abs() > 1e-9)
                                })
                                .collect()
                        })
                        .flatten();
                    let dl: Vec<Literal> = perm.iter().map(|c| lit(local(c))).collect();
                    let perm = lits(&perm);
                    match known {
                        Some(vals) => {
                            let inv: Vec<f64> = vals.iter().map(|v| 1.0 / v).collect();
                            quote! {
                                // Q_C is a permuted diagonal of constants here.
                                const SOLVED: [usize; #r] = [#(#perm),*];
                                const INV: [f64; #r] = [#(#inv),*];
                                let x = ::awr_core::kernels::scheme1_group_constant(&pg, &INV, &qh, &xd, &eh);
                                for (i, &col) in SOLVED.iter().enumerate() {
                                    qdot[col] = x[i];
                                }
                            }
                        }
                        None => {
                            damps = true;
                            quote! {
                                // Q_C is a permuted diagonal here: one division per row.
                                const SOLVED: [usize; #r] = [#(#perm),*];
                                const DIAG: [usize; #r] = [#(#dl),*];
                                let d = ::nalgebra::SVector::<#real, #r>::from_fn(|i, _| qg[(i, DIAG[i])]);
                                let (x, damped) = ::awr_core::kernels::scheme1_group_diagonal(&pg, &d, &qh, &xd, &eh);
                                for (i, &col) in SOLVED.iter().enumerate() {
                                    qdot[col] = x[i];
                                }
                                #note_damped
                            }
                        }
                    }
                }
                None => {
                    damps = true;
                    let sl: Vec<Literal> = solved.iter().map(|c| lit(local(c))).collect();
                    let sc = lits(&solved);
                    quote! {
                        const SOLVED: [usize; #r] = [#(#sc),*];
                        const SCOLS: [usize; #r] = [#(#sl),*];
                        let qc = ::nalgebra::SMatrix::<#real, #r, #r>::from_fn(|i, j| qg[(i, SCOLS[j])]);
                        let (x, damped) = ::awr_core::kernels::scheme1_group(&pg, &qc, &qh, &xd, &eh);
                        for (j, &col) in SOLVED.iter().enumerate() {
                            qdot[col] = x[j];
                        }
                        #note_damped
                    }
                }
            };
            body.extend(quote! {
                {
                    #bind
                    #posture_part
                    #solve
                }
            });
        }
        let report_decl = if damps || self.bounded() {
            quote!(let mut report = #report_default;)
        } else {
            quote!(let report = #report_default;)
        };
        ctx.method(
            " Scheme I (Eq. 17–21): the posture joints move at `eta_dot` (in [`POSTURE`]\n \
         order); the other joints solve `P_C Ẋ = Q_C q̇_C` group by group, by division\n \
         where `Q_C` is a permuted diagonal. Damped near singularities; rates scaled to\n \
         [`RATE_LIMITS`]. No allocation.",
            "scheme1_step",
            &self.params(&[("eta_dot", ctx.ty("Posture").into_token_stream(), true)]),
            quote! {
                #gather
                let xd = ::nalgebra::SVector::<#real, NUM_BODY>::from_column_slice(xdot);
                let mut qdot = [#zero; NUM_JOINTS];
                for (k, &col) in POSTURE.iter().enumerate() {
                    qdot[col] = eta_dot[k];
                }
                #report_decl
                #body
                #finish
                (qdot, report)
            },
        )
    }
}
