//! The generated module, part by part: the functions' inputs ([`Ctx`]), `constraints` and
//! its batch (scalar, or four configurations per SIMD lane vector), `p` and `q`, the second
//! order (`constraints_dot`), one function per branch, the constants and types, `Params`
//! and the `ConstraintSystem` impl. [`module`] puts them together in that order.

use crate::emit::{
    Emitted, Inputs, SimdTail, body, doc_lines, entries_text, fill, fill_lanes, float_with, ident,
    lit, lits_of, matrix_text, scatter_lanes, second_order, store_lanes,
};
use crate::names::{CONST_RESERVED, FN_RESERVED, Namer, camel, snake};
use crate::{CodegenError, Options};
use awr_kin::ConstraintModel;
use awr_sym::{Expr, OpCounts, Style, Symbol};
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeMap;

/// The module's tokens, operation counts and whether it has the lane functions.
pub(crate) fn module(model: &ConstraintModel, options: &Options) -> Result<Emitted, CodegenError> {
    let (ctx, param_fields) = Ctx::new(model, options);
    let p_all: Vec<Expr> = model.p().iter().flatten().map(|e| ctx.bake(e)).collect();
    let q_all: Vec<Expr> = model.q().iter().flatten().map(|e| ctx.bake(e)).collect();
    let mut counts = Vec::new();
    let constraints = constraints_fns(&ctx, &p_all, &q_all, &mut counts)?;
    let simd_mode = constraints.simd_mode;
    let mut fns = constraints.fns;
    fns.extend(matrix_fns(&ctx, &p_all, &q_all, &mut counts)?);
    fns.extend(second_order(
        model,
        &ctx.dot_inputs,
        &|e| ctx.bake(e),
        &mut counts,
    )?);
    fns.extend(branch_fns(&ctx, &mut counts)?);

    let planar = ctx.planar;
    let robot_ty = &ctx.robot_ty;
    let st = model.structure();
    let steps = if options.controllers {
        crate::control::steps(model, &st, robot_ty, options.bake_params, simd_mode)
    } else {
        crate::control::Steps {
            items: TokenStream::new(),
            controller_impl: TokenStream::new(),
        }
    };
    let step_items = steps.items;
    let controller_impl = steps.controller_impl;
    let rover = options
        .controllers
        .then(|| crate::rover::rover_step(model, robot_ty))
        .flatten();
    let (rover_consts, rover_method, rover_impl) = match rover {
        Some(r) => (r.consts, r.method, r.trait_impl),
        None => (TokenStream::new(), TokenStream::new(), TokenStream::new()),
    };
    let header = header_consts(&ctx);
    let structure = structure_consts(&st);
    let lane_types = constraints.lane_types;
    let (param_struct, param_consts) = params_items(&ctx, &param_fields);
    let gammas_ty = if planar {
        quote!()
    } else {
        quote! {
            /// Contact angles, one per wheel (see [`WHEEL_NAMES`]).
            pub type Gammas = [f64; NUM_WHEELS];
        }
    };
    let (name, source) = (&model.robot, &options.source);
    let robot_doc = format!(" The rolling constraints of `{name}`, generated from `{source}`.");
    let system = system_impl(&ctx, simd_mode);
    let tokens = quote! {
        #header
        #structure
        #rover_consts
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
            #rover_method
        }
        #controller_impl
        #rover_impl
        #system
    };
    Ok(Emitted {
        tokens,
        counts,
        lanes: simd_mode,
    })
}

/// A parameter of the description kept as a field of `Params`: the field, the value and
/// the name in the description.
type ParamField = (Ident, f64, String);

/// What every part of a module reads: the model, the options, the functions' inputs.
struct Ctx<'a> {
    model: &'a ConstraintModel,
    options: &'a Options,
    planar: bool,
    nr: usize,
    nb: usize,
    nj: usize,
    /// Inputs of the first-order functions: joints, contact angles, parameters.
    inputs: Inputs,
    /// Inputs of `constraints_dot`: the same, and a rate per joint and contact angle.
    dot_inputs: Inputs,
    /// The parameters' values (what `bake_params` substitutes).
    values: BTreeMap<Symbol, f64>,
    robot_ty: Ident,
}

impl<'a> Ctx<'a> {
    /// The inputs, in one namespace with the generator's own locals reserved, so no
    /// description name can shadow or collide with them; and the `Params` fields.
    fn new(model: &'a ConstraintModel, options: &'a Options) -> (Self, Vec<ParamField>) {
        let l = &model.layout;
        let nj = l.joints.len();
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
        let ctx = Self {
            model,
            options,
            planar: l.planar,
            nr: l.rows.len(),
            nb: l.body.len(),
            nj,
            inputs,
            dot_inputs,
            values,
            robot_ty: format_ident!("{}", camel(&model.robot)),
        };
        (ctx, param_fields)
    }

    /// `e` with the parameters' values substituted when they are baked in.
    fn bake(&self, e: &Expr) -> Expr {
        if self.options.bake_params {
            e.subs(&|s| self.values.get(s).copied())
        } else {
            e.clone()
        }
    }

    /// The `q` argument; `_q` when the body does not read it.
    fn q_arg(used: bool) -> TokenStream {
        if used {
            quote!(q: &Joints)
        } else {
            quote!(_q: &Joints)
        }
    }

    /// A spatial robot's `gamma` argument, `_gamma` when the body does not read it; none
    /// for a planar robot.
    fn g_arg(&self, used: bool) -> TokenStream {
        match (self.planar, used) {
            (true, _) => quote!(),
            (false, true) => quote!(, gamma: &Gammas),
            (false, false) => quote!(, _gamma: &Gammas),
        }
    }

    /// `gamma` passed on to another function (spatial robots).
    fn g_pass(&self) -> TokenStream {
        if self.planar {
            quote!()
        } else {
            quote!(, gamma)
        }
    }
}

/// `constraints` and its batch, with the lane types when the module has the SIMD form.
struct ConstraintsFns {
    fns: TokenStream,
    lane_types: TokenStream,
    simd_mode: bool,
}

/// `constraints()`: `P` and `Q` from one program, shared subexpressions; and
/// `constraints_batch` (scalar, or with the lane functions of [`simd_constraints`]).
fn constraints_fns(
    ctx: &Ctx<'_>,
    p_all: &[Expr],
    q_all: &[Expr],
    counts: &mut Vec<(String, OpCounts)>,
) -> Result<ConstraintsFns, CodegenError> {
    let (planar, nr, nb, nj) = (ctx.planar, ctx.nr, ctx.nb, ctx.nj);
    let q_arg = Ctx::q_arg;
    let g_arg = |used| ctx.g_arg(used);
    let (p_id, q_id) = (ident("p"), ident("q_mat"));
    let mut fns = TokenStream::new();
    let mut both = p_all.to_vec();
    both.extend(q_all.iter().cloned());
    let b = body(&ctx.inputs, &both)?;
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
        Some(t) => simd_constraints(ctx, &t, &pf, &qf, &ga),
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
    Ok(ConstraintsFns {
        fns,
        lane_types,
        simd_mode,
    })
}

/// The SIMD `constraints` and its lane functions (`code`, `batch_code`, `tail` and
/// `batch_doc` of [`constraints_fns`]): the angles' sines and cosines in one `sin_cos_n`
/// call, four configurations per lane vector in the batches.
fn simd_constraints(
    ctx: &Ctx<'_>,
    t: &SimdTail,
    pf: &TokenStream,
    qf: &TokenStream,
    ga: &TokenStream,
) -> (TokenStream, TokenStream, TokenStream, &'static str) {
    let (single, lanes, batches) = (
        simd_single(ctx, t, pf, qf, ga),
        simd_lanes(ctx, t),
        simd_batches(ctx, t),
    );
    let (code, batch_code) = simd_dispatch(ctx);
    (
        code,
        batch_code,
        quote!(#single #lanes #batches),
        " Four configurations per lane vector ([`Self::constraints_lanes_with`]: their \
         angles in one vector `sin`/`cos` call, the arithmetic on four lanes), the \
         instruction set chosen once for the whole batch; the last `len % 4` one by \
         one, with the same results bit for bit.",
    )
}

/// The dispatched bodies of `constraints` and `constraints_batch`: each runs its
/// `_with` function with the best instruction set.
fn simd_dispatch(ctx: &Ctx<'_>) -> (TokenStream, TokenStream) {
    let planar = ctx.planar;
    let robot = &ctx.robot_ty;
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
    )
}

/// The SIMD `constraints` itself: `constraints_with` (the angles' sines and cosines in
/// one `sin_cos_n` call) and `constraints_tail` (the rest of the program).
fn simd_single(
    ctx: &Ctx<'_>,
    t: &SimdTail,
    pf: &TokenStream,
    qf: &TokenStream,
    ga: &TokenStream,
) -> TokenStream {
    let q_arg = Ctx::q_arg;
    let g_arg = |used| ctx.g_arg(used);
    let g_pass = ctx.g_pass();
    let (p_id, q_id) = (ident("p"), ident("q_mat"));
    let na = t.sources.len();
    let nal = lit(na);
    let srcs = &t.sources;
    let (head, unpack, rest) = (&t.head, &t.unpack, &t.rest);
    let (tqa, tga) = (q_arg(t.uses_q), g_arg(t.uses_gamma));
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
    }
}

/// The lane functions: `P` and `Q` of four configurations at once, one per lane, with
/// the far path for angles beyond the vector kernel's range.
fn simd_lanes(ctx: &Ctx<'_>, t: &SimdTail) -> TokenStream {
    let (planar, nr, nb, nj) = (ctx.planar, ctx.nr, ctx.nb, ctx.nj);
    let (p_id, q_id) = (ident("p"), ident("q_mat"));
    let head = &t.head;
    let (rest_lanes, lane_trig, lane_angles) = (&t.rest_lanes, &t.lane_trig, &t.lane_angles);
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
    let robot = &ctx.robot_ty;
    let (g_field, g_self) = if planar {
        (quote!(), quote!())
    } else {
        (quote!(gamma,), quote!(, self.2))
    };
    let (g_lanes_ty, g_lanes_arg) = if planar {
        (quote!(), quote!())
    } else {
        (quote!(&'a GammasLanes,), quote!(, gamma: &GammasLanes))
    };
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
    quote! {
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
    }
}

/// The batches over lanes: `constraints_batch_lanes` (structure of arrays) and
/// `constraints_batch_with` (the nalgebra-pair batch, four configurations per lane vector).
fn simd_batches(ctx: &Ctx<'_>, t: &SimdTail) -> TokenStream {
    let (planar, nr, nb, nj) = (ctx.planar, ctx.nr, ctx.nb, ctx.nj);
    let g_batch = if planar {
        quote!()
    } else {
        quote!(gamma: &[Gammas],)
    };
    let robot = &ctx.robot_ty;
    let scatter = scatter_lanes(&t.outs_lanes, nr, nb, nj);
    let out_field = if planar {
        quote!(self.2)
    } else {
        quote!(self.3)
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
    quote! {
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
    }
}

/// `p` (the first half of `constraints`) and `q` (its own, smaller program), each with its
/// matrix in its docs.
fn matrix_fns(
    ctx: &Ctx<'_>,
    p_all: &[Expr],
    q_all: &[Expr],
    counts: &mut Vec<(String, OpCounts)>,
) -> Result<TokenStream, CodegenError> {
    let (planar, nb, nj) = (ctx.planar, ctx.nb, ctx.nj);
    let l = &ctx.model.layout;
    let q_arg = Ctx::q_arg;
    let g_arg = |used| ctx.g_arg(used);
    let g_pass = ctx.g_pass();
    let inputs = &ctx.inputs;
    // The assembled docs use full names.
    let full = Style::text().names(ctx.model.display_names());
    let mut fns = TokenStream::new();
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
            let b = body(inputs, exprs)?;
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
    Ok(fns)
}

/// One function per branch: its `P_i` and `Q_i` from one program, the matrices in its
/// docs with the branch's compact labels.
fn branch_fns(
    ctx: &Ctx<'_>,
    counts: &mut Vec<(String, OpCounts)>,
) -> Result<TokenStream, CodegenError> {
    let (model, planar, nb) = (ctx.model, ctx.planar, ctx.nb);
    let l = &model.layout;
    let q_arg = Ctx::q_arg;
    let g_arg = |used| ctx.g_arg(used);
    let inputs = &ctx.inputs;
    let bake = |e: &Expr| ctx.bake(e);
    // Compact labels are per branch.
    let names = model.display_names();
    let mut fns = TokenStream::new();
    // Per-branch functions.
    for (bi, br) in model.branches.iter().enumerate() {
        let mb = br.joints.len();
        let kn = br.p.len();
        let k = lit(kn);
        let pe: Vec<Expr> = br.p.iter().flatten().map(bake).collect();
        let qe: Vec<Expr> = br.q.iter().flatten().map(bake).collect();
        let mut all = pe.clone();
        all.extend(qe.iter().cloned());
        let b = body(inputs, &all)?;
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
    Ok(fns)
}

/// `Params` (fields with the description's values as `Default`, or empty) and the baked
/// parameters' constants.
fn params_items(ctx: &Ctx<'_>, param_fields: &[ParamField]) -> (TokenStream, TokenStream) {
    let (model, options) = (ctx.model, ctx.options);
    if !options.bake_params && param_fields.is_empty() {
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
    }
}

/// The robot's names and dimensions: `NAME` to `Body`.
fn header_consts(ctx: &Ctx<'_>) -> TokenStream {
    let (model, options, planar) = (ctx.model, ctx.options, ctx.planar);
    let l = &model.layout;
    let (nr, nb, nj) = (ctx.nr, ctx.nb, ctx.nj);
    let name = &model.robot;
    let source = &options.source;
    let body_names = &l.body;
    let row_names = &l.rows;
    let joint_names = &l.joint_names;
    let wheel_names: Vec<&String> = model.branches.iter().map(|b| &b.wheel).collect();
    let nwh = lit(wheel_names.len());
    let (nr, nb, nj) = (lit(nr), lit(nb), lit(nj));
    quote! {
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
    }
}

/// What the controllers read from the structure: posture joints, limits, actuation, wheel
/// kinds and rows, coupled groups, families, steering.
fn structure_consts(st: &awr_kin::StructureBuf) -> TokenStream {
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
    quote! {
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
    }
}

/// `impl ConstraintSystem`: the trait's slice entry points over the module's functions.
fn system_impl(ctx: &Ctx<'_>, simd_mode: bool) -> TokenStream {
    let (planar, robot_ty) = (ctx.planar, &ctx.robot_ty);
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
    quote! {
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
    }
}
