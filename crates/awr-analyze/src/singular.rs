//! Singular configurations: where Scheme II's `QᵢQᵢᵀ` or Scheme I's `Q_C` (per group of
//! coupled wheels) or the whole constraint system `[P | −Q]` lose rank.
//!
//! Per group the determinant is built symbolically (Cauchy–Binet: `det QᵢQᵢᵀ` is the sum of
//! the squares of `Qᵢ`'s maximal minors), which settles the constant cases exactly (never
//! or always singular). Otherwise its zeros are searched numerically: a dense scan for one
//! joint, random samples + Nelder–Mead for more, each zero refined and reported.

use crate::linalg::{self, Rng, nelder_mead};
use crate::{Ctx, count_of, into_range, joint_range, sub};
use awr_sym::{Expr, Symbol};
use std::collections::BTreeMap;

/// What was found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Verdict {
    /// Never singular (the reason, e.g. a minor that is a nonzero constant).
    Never {
        /// Why.
        reason: String,
    },
    /// Singular at every configuration.
    Always {
        /// Why.
        reason: String,
    },
    /// Singular at these configurations (joint name, value in rad), found numerically.
    At {
        /// Configurations, each the group's varying joints.
        configs: Vec<Vec<(String, f64)>>,
        /// How they were searched.
        searched: String,
    },
    /// No singular configuration found by the numerical search (not a proof).
    NoneFound {
        /// How the search was made, and the smallest value met.
        searched: String,
    },
    /// The scheme does not apply to this group.
    NotApplicable {
        /// Why.
        reason: String,
    },
}

/// One singularity question and its answer.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Singularity {
    /// What is examined, e.g. `Scheme II: det(Q Qᵀ)`.
    pub what: String,
    /// The wheels of the group (empty for the whole system).
    pub wheels: Vec<String>,
    /// The determinant, symbolically (text; parameters by name), when it is short enough.
    pub determinant: Option<String>,
    /// The answer.
    pub verdict: Verdict,
}

/// Determinant of a square matrix of expressions (k ≤ 3, Laplace).
fn det_expr(m: &[Vec<Expr>]) -> Expr {
    match m.len() {
        0 => Expr::one(),
        1 => m[0][0].clone(),
        2 => m[0][0].mul(&m[1][1]).sub(&m[0][1].mul(&m[1][0])),
        _ => {
            let minor =
                |c0: usize, c1: usize| m[1][c0].mul(&m[2][c1]).sub(&m[1][c1].mul(&m[2][c0]));
            m[0][0]
                .mul(&minor(1, 2))
                .sub(&m[0][1].mul(&minor(0, 2)))
                .add(&m[0][2].mul(&minor(0, 1)))
        }
    }
}

/// All k-subsets of 0..n in lexicographic order.
fn subsets(n: usize, k: usize) -> Vec<Vec<usize>> {
    if k == 0 {
        return vec![Vec::new()];
    }
    if n < k {
        return Vec::new();
    }
    let mut out = Vec::new();
    for mut s in subsets(n - 1, k - 1) {
        s.push(n - 1);
        out.push(s);
    }
    out.extend(subsets(n - 1, k));
    out.sort();
    out
}

const MAX_PRINT: usize = 400;

/// Text of an expression, or `None` when it is too long to be read.
fn short(e: &Expr) -> Option<String> {
    let s = awr_sym::print::text(e);
    (s.len() <= MAX_PRINT).then_some(s)
}

/// The zeros of `f ≥ 0` over the joints `vars` (columns), relative to `scale`.
fn zeros(
    ctx: &Ctx,
    vars: &[usize],
    f: &dyn Fn(&[f64]) -> f64,
    tol: f64,
) -> (Vec<Vec<f64>>, f64, String) {
    let ranges: Vec<(f64, f64)> = vars
        .iter()
        .map(|&c| joint_range(ctx.robot, ctx.layout.joints[c]))
        .collect();
    let mut found: Vec<Vec<f64>> = Vec::new();
    let mut smallest = f64::INFINITY;
    let mut sampled_min = f64::INFINITY;
    let wrap_eq = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).all(|(x, y)| {
            let d = (x - y).rem_euclid(std::f64::consts::TAU);
            d.min(std::f64::consts::TAU - d) < 1e-4
        })
    };
    let mut accept = |x: Vec<f64>, v: f64, found: &mut Vec<Vec<f64>>| {
        smallest = smallest.min(v);
        if v < tol && !found.iter().any(|y| wrap_eq(y, &x)) && found.len() < 16 {
            found.push(x);
        }
    };
    let how;
    if vars.len() == 1 {
        let (lo, hi) = ranges[0];
        let n = 3600;
        let xs: Vec<f64> = (0..=n)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect();
        let vs: Vec<f64> = xs.iter().map(|&x| f(&[x])).collect();
        for i in 0..=n {
            let left = if i > 0 { vs[i - 1] } else { f64::INFINITY };
            let right = if i < n { vs[i + 1] } else { f64::INFINITY };
            if vs[i] <= left && vs[i] <= right {
                // Golden-section refinement on the bracketing cells.
                let (mut a, mut b) = (xs[i.saturating_sub(1)], xs[(i + 1).min(n)]);
                let g = 0.5 * (5f64.sqrt() - 1.0);
                for _ in 0..80 {
                    let (c, d) = (b - g * (b - a), a + g * (b - a));
                    if f(&[c]) < f(&[d]) { b = d } else { a = c }
                }
                let x = 0.5 * (a + b);
                accept(vec![x], f(&[x]), &mut found);
            }
        }
        how = format!(
            "dense scan of {} over [{lo:.4}, {hi:.4}] (3601 points) with golden-section refinement",
            ctx.layout.joint_names[vars[0]]
        );
    } else {
        let mut rng = Rng(0x51_9e1a);
        let n = (200 * vars.len()).min(2000);
        let mut pts: Vec<(Vec<f64>, f64)> = (0..n)
            .map(|_| {
                let x: Vec<f64> = ranges.iter().map(|&(lo, hi)| rng.range(lo, hi)).collect();
                let v = f(&x);
                (x, v)
            })
            .collect();
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        // The sampled points are inside the limits: they count towards the smallest value.
        sampled_min = pts.first().map_or(f64::INFINITY, |p| p.1);
        for (x, _) in pts.iter().take(8) {
            let (y, _) = nelder_mead(f, x, 0.2, 80 * vars.len());
            // The refinement starts from `y`, a vertex of its simplex: never worse.

            let (y, v) = nelder_mead(f, &y, 1e-3, 80 * vars.len());
            // Whole turns back into range; a zero outside a joint's limits is not reachable.
            let y: Vec<f64> = y
                .iter()
                .zip(vars)
                .map(|(&x, &c)| into_range(ctx.robot, ctx.layout.joints[c], x))
                .collect();
            if y.iter()
                .zip(&ranges)
                .all(|(&x, &(lo, hi))| x >= lo - 1e-9 && x <= hi + 1e-9)
            {
                accept(y, v, &mut found);
            }
        }
        how = format!(
            "{n} random configurations of {} and Nelder–Mead from the 8 best",
            vars.iter()
                .map(|&c| ctx.layout.joint_names[c].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    (found, smallest.min(sampled_min), how)
}

/// Evaluate the square-sum determinant numerically from the numeric model's `Q`.
fn gram_det(q: &nalgebra::DMatrix<f64>) -> f64 {
    (q * q.transpose()).determinant().max(0.0)
}

/// `cols` are the joints the searched function may depend on; with the symbolic
/// determinant `det` (parameters bound), only those it really depends on are searched.
fn numeric_verdict(
    ctx: &Ctx,
    cols: &[usize],
    det: Option<&Expr>,
    f: &dyn Fn(&[f64]) -> f64,
) -> Verdict {
    let vars: Vec<usize> = cols
        .iter()
        .copied()
        .filter(|c| !ctx.wheel_cols.contains(c))
        // A locked joint sits at its limit: never searched over.
        .filter(|&c| !ctx.robot.joints[ctx.layout.joints[c]].locked())
        .filter(|&c| {
            det.is_none_or(|d| !d.diff(&Symbol::joint(&ctx.layout.joint_names[c])).is_zero())
        })
        .collect();
    // Normalise by the typical value at generic configurations.
    let mut typical: Vec<f64> = ctx.samples.iter().map(|q| f(q)).collect();
    typical.sort_by(f64::total_cmp);
    let scale = typical[typical.len() / 2];
    if scale.is_nan() || scale <= 0.0 {
        return Verdict::Always {
            reason: "zero at every generic configuration sampled".into(),
        };
    }
    if vars.is_empty() {
        return Verdict::Never {
            reason: "depends on no joint angle and is nonzero".into(),
        };
    }
    let base = ctx.samples[0].clone();
    let g = |x: &[f64]| {
        let mut q = base.clone();
        for (k, &c) in vars.iter().enumerate() {
            q[c] = x[k];
        }
        f(&q) / scale
    };
    let (found, smallest, how) = zeros(ctx, &vars, &g, 1e-12);
    if found.is_empty() {
        Verdict::NoneFound {
            searched: if smallest.is_finite() {
                format!(
                    "{how}; the smallest value met is {smallest:.3e} times the value at a generic configuration"
                )
            } else {
                format!("{how}; no refined configuration stayed inside the joint limits")
            },
        }
    } else {
        Verdict::At {
            configs: found
                .iter()
                .map(|x| {
                    vars.iter()
                        .zip(x)
                        .map(|(&c, &v)| (ctx.layout.joint_names[c].clone(), v))
                        .collect()
                })
                .collect(),
            searched: how,
        }
    }
}

/// Symbolic verdict where the determinant is a constant once the parameters are bound.
/// `scale` is the size a minor has when its columns are orthogonal (the product of the k
/// largest column norms): minors below `STRUCT_TOL · scale` count as zero.
fn symbolic_verdict(
    det: &Expr,
    params: &BTreeMap<Symbol, f64>,
    minors: &[Expr],
    scale: f64,
) -> Option<Verdict> {
    let bound = |e: &Expr| e.subs(&|s: &Symbol| params.get(s).copied());
    let tol = linalg::STRUCT_TOL * scale;
    if let Some(m) = minors
        .iter()
        .find(|m| bound(m).as_constant().is_some_and(|c| c.abs() > tol))
    {
        return Some(Verdict::Never {
            reason: format!(
                "the minor {} is a nonzero constant",
                awr_sym::print::text(m)
            ),
        });
    }
    if minors
        .iter()
        .all(|m| bound(m).as_constant().is_some_and(|c| c.abs() <= tol))
    {
        return Some(Verdict::Always {
            reason: "every maximal minor vanishes at every configuration (with the description's parameter values): the joints cannot absorb every contact velocity of these wheels, a nonholonomic constraint remains".into(),
        });
    }
    match bound(det).as_constant() {
        Some(c) if c.abs() <= tol * scale => Some(Verdict::Always {
            reason: "the determinant is identically zero".into(),
        }),
        Some(c) => Some(Verdict::Never {
            reason: format!("the determinant is the constant {c:.6}"),
        }),
        None => None,
    }
}

/// Every singularity question for the robot.
pub(crate) fn find(ctx: &Ctx, constraints: usize) -> Vec<Singularity> {
    let model = awr_kin::ConstraintModel::derive(ctx.robot).ok();
    let q_sym = model.as_ref().map(|m| m.q());
    let params: BTreeMap<Symbol, f64> = model
        .as_ref()
        .map(|m| m.params.iter().cloned().collect())
        .unwrap_or_default();
    let posture = &ctx.layout.posture;
    let mut out = Vec::new();
    for g in &ctx.groups {
        let wheels = ctx.group_wheels(g);
        let k = g.rows.len();
        // Size of a maximal minor with orthogonal columns, at a generic configuration.
        let qg0 = sub(&ctx.matrices(&ctx.samples[0]).1, &g.rows, &g.cols);
        let mut norms: Vec<f64> = (0..qg0.ncols()).map(|c| qg0.column(c).norm()).collect();
        norms.sort_by(|a, b| b.total_cmp(a));
        let scale: f64 = norms.iter().take(k).product::<f64>().max(1e-300);
        // Scheme II: Q_g Q_gᵀ.
        let what = "Scheme II: det(Qᵢ Qᵢᵀ)".to_string();
        if k > g.cols.len() {
            out.push(Singularity {
                what,
                wheels: wheels.clone(),
                determinant: None,
                verdict: Verdict::NotApplicable {
                    reason: format!(
                        "{} but only {}: Qᵢ Qᵢᵀ is always singular, Scheme II does not apply",
                        count_of(k, "constraint row", "constraint rows"),
                        count_of(g.cols.len(), "joint", "joints")
                    ),
                },
            });
        } else {
            let sym = q_sym
                .as_ref()
                .filter(|_| k <= 3 && subsets(g.cols.len(), k).len() <= 35)
                .map(|qs| {
                    let minors: Vec<Expr> = subsets(g.cols.len(), k)
                        .iter()
                        .map(|s| {
                            det_expr(
                                &g.rows
                                    .iter()
                                    .map(|&r| s.iter().map(|&i| qs[r][g.cols[i]].clone()).collect())
                                    .collect::<Vec<_>>(),
                            )
                        })
                        .collect();
                    let det = minors
                        .iter()
                        .fold(Expr::zero(), |acc, m| acc.add(&m.mul(m)));
                    (det, minors)
                });
            let bound = sym
                .as_ref()
                .map(|(d, _)| d.subs(&|s: &Symbol| params.get(s).copied()));
            let verdict = sym
                .as_ref()
                .and_then(|(d, m)| symbolic_verdict(d, &params, m, scale))
                .unwrap_or_else(|| {
                    numeric_verdict(ctx, &g.cols, bound.as_ref(), &|q: &[f64]| {
                        gram_det(&sub(&ctx.matrices(q).1, &g.rows, &g.cols))
                    })
                });
            out.push(Singularity {
                what,
                wheels: wheels.clone(),
                determinant: sym.as_ref().and_then(|(d, _)| short(d)),
                verdict,
            });
        }
        // Scheme I: Q_C, the group's non-posture columns.
        let solved: Vec<usize> = g
            .cols
            .iter()
            .copied()
            .filter(|c| !posture.contains(c))
            .collect();
        let what = "Scheme I: det(Q_C)".to_string();
        if solved.len() != k {
            out.push(Singularity {
                what,
                wheels,
                determinant: None,
                verdict: Verdict::NotApplicable {
                    reason: if g.cols.len() < k {
                        format!(
                            "{} but only {} in the group: Q_C is never square, whatever joints are named posture joints",
                            count_of(k, "row", "rows"),
                            count_of(g.cols.len(), "joint", "joints")
                        )
                    } else {
                        format!(
                            "{} and {}: Q_C is not square",
                            count_of(k, "row", "rows"),
                            count_of(solved.len(), "solved (non-posture) joint", "solved (non-posture) joints")
                        )
                    },
                },
            });
            continue;
        }
        let sym = q_sym.as_ref().filter(|_| k <= 3).map(|qs| {
            det_expr(
                &g.rows
                    .iter()
                    .map(|&r| solved.iter().map(|&c| qs[r][c].clone()).collect())
                    .collect::<Vec<_>>(),
            )
        });
        let bound = sym
            .as_ref()
            .map(|d| d.subs(&|s: &Symbol| params.get(s).copied()));
        let verdict = sym
            .as_ref()
            .and_then(|d| symbolic_verdict(&d.mul(d), &params, std::slice::from_ref(d), scale))
            .unwrap_or_else(|| {
                numeric_verdict(ctx, &g.cols, bound.as_ref(), &|q: &[f64]| {
                    sub(&ctx.matrices(q).1, &g.rows, &solved)
                        .determinant()
                        .powi(2)
                })
            });
        out.push(Singularity {
            what,
            wheels,
            determinant: sym.as_ref().and_then(short),
            verdict,
        });
    }
    out.push(constraint_rank(ctx, constraints));
    out
}

/// Where `[P | −Q]` (locked joints fixed) drops below its generic rank `r`, the count of
/// independent constraints.
fn constraint_rank(ctx: &Ctx, r: usize) -> Singularity {
    let body = ctx.layout.body.len();
    let free: Vec<usize> = (0..ctx.layout.joints.len())
        .filter(|&c| !ctx.robot.joints[ctx.layout.joints[c]].locked())
        .collect();
    let n = free.len();
    let pq = |q: &[f64]| {
        let (p, qm) = ctx.matrices(q);
        let mut m = nalgebra::DMatrix::zeros(p.nrows(), body + n);
        m.view_mut((0, 0), (p.nrows(), body)).copy_from(&p);
        for (k, &c) in free.iter().enumerate() {
            m.set_column(body + k, &(-qm.column(c)));
        }
        linalg::normalize_columns(&m)
    };
    let what = format!("constraints: rank [P | −Q] below its generic {r}");
    let cols = free.clone();
    let verdict = if r == 0 {
        Verdict::Always {
            reason: "no constraint".into(),
        }
    } else {
        let f = |q: &[f64]| {
            let s = linalg::singular_values(&pq(q));
            let top = s.first().copied().unwrap_or(0.0).max(1e-300);
            (s.get(r - 1).copied().unwrap_or(0.0) / top).powi(2)
        };
        numeric_verdict(ctx, &cols, None, &f)
    };
    Singularity {
        what,
        wheels: Vec::new(),
        determinant: None,
        verdict,
    }
}
