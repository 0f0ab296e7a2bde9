//! Generated controller steps (Scheme I and II, paper §4), specialised to the model: static
//! sizes, one block per group of coupled branches, `Q_C` blocks that are permuted diagonals
//! (the ROAMeR's `diag(−r, −l2)`) solved by division, other blocks by the closed-form damped
//! solve of awr-control. The algorithm is the one of `awr_control::GenericController`.

use awr_core::Structure;
use awr_kin::ConstraintModel;
use awr_sym::Expr;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

fn lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

fn lits(v: &[usize]) -> Vec<Literal> {
    v.iter().map(|&x| lit(x)).collect()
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

/// Applicability of the schemes, checked numerically at the generic configuration (the same
/// check `GenericController` makes).
pub(crate) fn applicability(
    model: &ConstraintModel,
    st: &Structure,
) -> (Result<(), String>, Result<(), String>) {
    let l = &model.layout;
    let q0 = awr_control::generic_config(l.joints.len());
    let g0 = vec![0.1; model.gamma_symbols.len()];
    let (_, qm) = model.eval(&q0, &g0);
    (
        awr_control::check_scheme1(st, l.rows.len(), qm.as_slice()),
        awr_control::check_scheme2(st, l.rows.len(), qm.as_slice()),
    )
}

pub(crate) struct Steps {
    pub items: TokenStream,
    pub controller_impl: TokenStream,
}

/// `bake`: parameters are baked in, so a `Q_C` entry free of joint angles is a known number.
pub(crate) fn steps(model: &ConstraintModel, robot_ty: &proc_macro2::Ident, bake: bool) -> Steps {
    let l = &model.layout;
    let st = l.structure();
    let planar = l.planar;
    let q = model.q();
    let (s1, s2) = applicability(model, &st);
    let (g_param, g_pass, g_local, g_check) = if planar {
        (quote!(), quote!(), quote!(), quote!())
    } else {
        (
            quote!(gamma: &Gammas,),
            quote!(, gamma),
            quote!(let mut ga = [0.0; NUM_WHEELS]; ga.copy_from_slice(gamma);),
            quote!(::awr_core::check_len("gamma", gamma.len(), NUM_WHEELS)?;),
        )
    };
    let g_arg_tokens = if planar { quote!() } else { quote!(&ga,) };
    let g_name = if planar {
        quote!(_gamma)
    } else {
        quote!(gamma)
    };
    let locals = quote! {
        let mut qa = [0.0; NUM_JOINTS];
        qa.copy_from_slice(q);
        #g_local
    };
    let mut items = TokenStream::new();
    // Scheme II
    let s2_impl = match &s2 {
        Ok(()) => {
            let mut blocks = TokenStream::new();
            for g in &st.groups {
                let (r, c) = (lit(g.rows.len()), lit(g.cols.len()));
                let (rows, cols) = (lits(&g.rows), lits(&g.cols));
                blocks.extend(quote! {
                    {
                        const ROWS: [usize; #r] = [#(#rows),*];
                        const COLS: [usize; #c] = [#(#cols),*];
                        let pg = ::nalgebra::SMatrix::<f64, #r, NUM_BODY>::from_fn(|i, j| p[(ROWS[i], j)]);
                        let qg = ::nalgebra::SMatrix::<f64, #r, #c>::from_fn(|i, j| qm[(ROWS[i], COLS[j])]);
                        let zg = ::nalgebra::SVector::<f64, #c>::from_fn(|j, _| z[COLS[j]]);
                        let (y, damped) = ::awr_control::solve_damped(&(qg * qg.transpose()), &(pg * xd - qg * zg));
                        let dq = qg.transpose() * y;
                        for (j, &col) in COLS.iter().enumerate() {
                            qdot[col] += dq[j];
                        }
                        report.damped |= damped;
                    }
                });
            }
            items.extend(quote! {
                /// Scheme II (Eq. 23–24): `q̇ = Q# P Ẋ_db + (I − Q# Q) Z`, computed group by group
                /// as `q̇ = Z + Q_gᵀ (Q_g Q_gᵀ + λ²I)⁻¹ (P_g Ẋ_db − Q_g Z)`; `λ² = 0` away from
                /// singularities (damping schedule in docs/control.md). Rates are scaled to
                /// [`RATE_LIMITS`]. No allocation.
                #[must_use]
                pub fn scheme2_step(&self, q: &Joints, #g_param xdot: &Body, z: &Joints) -> (Joints, ::awr_control::StepReport) {
                    let (p, qm) = self.constraints(q #g_pass);
                    let xd = ::nalgebra::SVector::<f64, NUM_BODY>::from_column_slice(xdot);
                    let mut qdot = *z;
                    let mut report = ::awr_control::StepReport::default();
                    #blocks
                    let report = ::awr_control::finish_step(&mut qdot, &RATE_LIMITS, report);
                    (qdot, report)
                }
            });
            quote! {
                #locals
                ::awr_core::check_len("xdot", xdot.len(), NUM_BODY)?;
                ::awr_core::check_len("z", z.len(), NUM_JOINTS)?;
                let (mut xa, mut za) = ([0.0; NUM_BODY], [0.0; NUM_JOINTS]);
                xa.copy_from_slice(xdot);
                za.copy_from_slice(z);
                let (qd, report) = self.scheme2_step(&qa, #g_arg_tokens &xa, &za);
                out.copy_from_slice(&qd);
                Ok(report)
            }
        }
        Err(m) => {
            items.extend(quote! {
                /// Why Scheme II does not apply to this robot.
                pub const SCHEME2_NOT_APPLICABLE: &str = #m;
            });
            quote! {
                let _ = (q, #g_name, xdot, z);
                Err(::awr_control::ControlError::NotApplicable(Self::SCHEME2_NOT_APPLICABLE.to_string()))
            }
        }
    };
    // Scheme I
    let s1_impl = match &s1 {
        Ok(()) => {
            let mut blocks = TokenStream::new();
            // Whether any block may damp (and so writes to `report`).
            let mut damps = false;
            for g in &st.groups {
                let solved: Vec<usize> = g
                    .cols
                    .iter()
                    .copied()
                    .filter(|c| !st.posture.contains(c))
                    .collect();
                let posture: Vec<usize> = g
                    .cols
                    .iter()
                    .copied()
                    .filter(|c| st.posture.contains(c))
                    .collect();
                let pidx: Vec<usize> = posture
                    .iter()
                    .map(|c| st.posture.iter().position(|x| x == c).unwrap_or(0))
                    .collect();
                let (r, h) = (lit(g.rows.len()), lit(posture.len()));
                let rows = lits(&g.rows);
                let (pcols, pidx) = (lits(&posture), lits(&pidx));
                let rhs = if posture.is_empty() {
                    quote!(let rhs = pg * xd;)
                } else {
                    quote! {
                        const PCOLS: [usize; #h] = [#(#pcols),*];
                        const PIDX: [usize; #h] = [#(#pidx),*];
                        let qh = ::nalgebra::SMatrix::<f64, #r, #h>::from_fn(|i, j| qm[(ROWS[i], PCOLS[j])]);
                        let eh = ::nalgebra::SVector::<f64, #h>::from_fn(|j, _| eta_dot[PIDX[j]]);
                        let rhs = pg * xd - qh * eh;
                    }
                };
                let solve = match permuted_diagonal(&q, &g.rows, &solved) {
                    Some(perm) => {
                        // With baked parameters, a diagonal entry free of joint angles is a
                        // known nonzero number: divide by it (as multiplication by its
                        // reciprocal), no damping needed.
                        let params: std::collections::BTreeMap<awr_sym::Symbol, f64> =
                            model.params.iter().cloned().collect();
                        let known: Option<Vec<f64>> = bake
                            .then(|| {
                                g.rows
                                    .iter()
                                    .zip(&perm)
                                    .map(|(&r, &c)| {
                                        q[r][c]
                                            .subs(&|s: &awr_sym::Symbol| params.get(s).copied())
                                            .as_constant()
                                            .filter(|v| v.abs() > 1e-9)
                                    })
                                    .collect()
                            })
                            .flatten();
                        let perm = lits(&perm);
                        damps |= known.is_none();
                        if let Some(vals) = known {
                            let inv: Vec<f64> = vals.iter().map(|v| 1.0 / v).collect();
                            quote! {
                                // Q_C is a permuted diagonal of constants here: one
                                // multiplication per row.
                                const SOLVED: [usize; #r] = [#(#perm),*];
                                const INV: [f64; #r] = [#(#inv),*];
                                for (i, &col) in SOLVED.iter().enumerate() {
                                    qdot[col] = rhs[i] * INV[i];
                                }
                            }
                        } else {
                            quote! {
                                // Q_C is a permuted diagonal here: one division per row.
                                const SOLVED: [usize; #r] = [#(#perm),*];
                                let d = ::nalgebra::SVector::<f64, #r>::from_fn(|i, _| qm[(ROWS[i], SOLVED[i])]);
                                let a = d.component_mul(&d);
                                let lambda = ::awr_control::damping(a.product(), a.sum(), #r);
                                for (i, &col) in SOLVED.iter().enumerate() {
                                    qdot[col] = d[i] * rhs[i] / (a[i] + lambda);
                                }
                                report.damped |= lambda > 0.0;
                            }
                        }
                    }
                    None => {
                        damps = true;
                        let sc = lits(&solved);
                        quote! {
                            const SOLVED: [usize; #r] = [#(#sc),*];
                            let b = ::nalgebra::SMatrix::<f64, #r, #r>::from_fn(|i, j| qm[(ROWS[i], SOLVED[j])]);
                            let (y, damped) = ::awr_control::solve_damped(&(b * b.transpose()), &rhs);
                            let x = b.transpose() * y;
                            for (j, &col) in SOLVED.iter().enumerate() {
                                qdot[col] = x[j];
                            }
                            report.damped |= damped;
                        }
                    }
                };
                blocks.extend(quote! {
                    {
                        const ROWS: [usize; #r] = [#(#rows),*];
                        let pg = ::nalgebra::SMatrix::<f64, #r, NUM_BODY>::from_fn(|i, j| p[(ROWS[i], j)]);
                        #rhs
                        #solve
                    }
                });
            }
            let report_decl = if damps {
                quote!(let mut report = ::awr_control::StepReport::default();)
            } else {
                quote!(let report = ::awr_control::StepReport::default();)
            };
            items.extend(quote! {
                /// Scheme I (Eq. 17–21): the posture joints move at `eta_dot` (in [`POSTURE`]
                /// order); the other joints solve `P_C Ẋ = Q_C q̇_C` group by group, by division
                /// where `Q_C` is a permuted diagonal. Damped near singularities; rates scaled to
                /// [`RATE_LIMITS`]. No allocation.
                #[must_use]
                pub fn scheme1_step(&self, q: &Joints, #g_param xdot: &Body, eta_dot: &Posture) -> (Joints, ::awr_control::StepReport) {
                    let (p, qm) = self.constraints(q #g_pass);
                    let xd = ::nalgebra::SVector::<f64, NUM_BODY>::from_column_slice(xdot);
                    let mut qdot = [0.0; NUM_JOINTS];
                    for (k, &col) in POSTURE.iter().enumerate() {
                        qdot[col] = eta_dot[k];
                    }
                    #report_decl
                    #blocks
                    let report = ::awr_control::finish_step(&mut qdot, &RATE_LIMITS, report);
                    (qdot, report)
                }
            });
            quote! {
                #locals
                ::awr_core::check_len("xdot", xdot.len(), NUM_BODY)?;
                ::awr_core::check_len("eta_dot", eta_dot.len(), NUM_POSTURE)?;
                let (mut xa, mut ea) = ([0.0; NUM_BODY], [0.0; NUM_POSTURE]);
                xa.copy_from_slice(xdot);
                ea.copy_from_slice(eta_dot);
                let (qd, report) = self.scheme1_step(&qa, #g_arg_tokens &xa, &ea);
                out.copy_from_slice(&qd);
                Ok(report)
            }
        }
        Err(m) => {
            items.extend(quote! {
                /// Why Scheme I does not apply to this robot.
                pub const SCHEME1_NOT_APPLICABLE: &str = #m;
            });
            quote! {
                let _ = (q, #g_name, xdot, eta_dot);
                Err(::awr_control::ControlError::NotApplicable(Self::SCHEME1_NOT_APPLICABLE.to_string()))
            }
        }
    };
    let controller_impl = quote! {
        impl ::awr_control::Controller for #robot_ty {
            fn scheme1_into(&self, q: &[f64], #g_name: &[f64], xdot: &[f64], eta_dot: &[f64], out: &mut [f64]) -> Result<::awr_control::StepReport, ::awr_control::ControlError> {
                ::awr_core::check_len("q", q.len(), NUM_JOINTS)?;
                #g_check
                ::awr_core::check_len("out", out.len(), NUM_JOINTS)?;
                #s1_impl
            }
            fn scheme2_into(&self, q: &[f64], #g_name: &[f64], xdot: &[f64], z: &[f64], out: &mut [f64]) -> Result<::awr_control::StepReport, ::awr_control::ControlError> {
                ::awr_core::check_len("q", q.len(), NUM_JOINTS)?;
                #g_check
                ::awr_core::check_len("out", out.len(), NUM_JOINTS)?;
                #s2_impl
            }
        }
    };
    Steps {
        items,
        controller_impl,
    }
}
