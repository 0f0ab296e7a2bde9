//! `awr derive` output: each branch's `P_i` and `Q_i` in the paper's compact notation
//! (`c012`, `l0 s12 + l1 s2`), then the assembled block structure. Text, Markdown, LaTeX.
//! Spatial robots print in product form (`c0 (0.25 s1 + …)`, contact angle `sγ`, `cγ`)
//! where that is shorter, and, as text, one non-zero entry per line, wrapped.

use crate::ConstraintModel;
use awr_sym::{Expr, Style, print};
use std::fmt::Write as _;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Aligned plain text.
    Text,
    /// Markdown tables.
    Markdown,
    /// LaTeX `bmatrix` environments.
    Latex,
}

fn cells(m: &[Vec<Expr>], style: &Style) -> Vec<Vec<String>> {
    m.iter()
        .map(|r| r.iter().map(|e| print::print(e, style)).collect())
        .collect()
}

fn text_matrix(out: &mut String, cells: &[Vec<String>]) {
    let ncol = cells.first().map_or(0, Vec::len);
    let width: Vec<usize> = (0..ncol)
        .map(|j| {
            cells
                .iter()
                .map(|r| r[j].chars().count())
                .max()
                .unwrap_or(1)
        })
        .collect();
    for r in cells {
        let parts: Vec<String> = r
            .iter()
            .zip(&width)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        let _ = writeln!(out, "    [ {} ]", parts.join("   "));
    }
}

/// Spatial entries one per line (`P_1[x, wy] = …`), wrapped at term boundaries; zeros
/// left out.
fn entry_list(
    out: &mut String,
    name: &str,
    rows: &[String],
    cols: &[String],
    cells: &[Vec<String>],
) {
    for (r, row) in rows.iter().zip(cells) {
        for (c, cell) in cols.iter().zip(row) {
            if cell == "0" {
                continue;
            }
            let head = format!("    {name}[{r}, {c}] = ");
            let lines = print::break_lines(cell, 110, "        ");
            let _ = writeln!(out, "{head}{}", lines.join("\n"));
        }
    }
}

fn md_matrix(out: &mut String, head: &[String], rows: &[String], cells: &[Vec<String>]) {
    let _ = writeln!(out, "| | {} |", head.join(" | "));
    let _ = writeln!(out, "|---|{}", "---|".repeat(head.len()));
    for (name, r) in rows.iter().zip(cells) {
        let c: Vec<String> = r.iter().map(|x| format!("`{x}`")).collect();
        let _ = writeln!(out, "| {name} | {} |", c.join(" | "));
    }
}

fn latex_matrix(cells: &[Vec<String>]) -> String {
    let rows: Vec<String> = cells.iter().map(|r| r.join(" & ")).collect();
    format!(
        "\\begin{{bmatrix}} {} \\end{{bmatrix}}",
        rows.join(" \\\\ ")
    )
}

fn kind_word(k: awr_sym::Kind) -> &'static str {
    match k {
        awr_sym::Kind::Param => "parameter",
        awr_sym::Kind::Joint => "joint",
        awr_sym::Kind::Contact => "contact angle",
        _ => "symbol",
    }
}

/// Render the derivation.
pub fn render(model: &ConstraintModel, format: Format) -> String {
    let mut out = String::new();
    let l = &model.layout;
    let kind = if l.planar { "planar" } else { "spatial" };
    let nrows = l.rows.len();
    match format {
        Format::Text => {
            let _ = writeln!(
                out,
                "robot {} ({kind}): P_i V_B = Q_i q̇_i per branch, V_B = [{}]",
                model.robot,
                l.body.join(", ")
            );
        }
        Format::Markdown => {
            let _ = writeln!(
                out,
                "# {} ({kind})\n\nPer branch `P_i V_B = Q_i q̇_i`, `V_B = [{}]`.\n",
                model.robot,
                l.body.join(", ")
            );
        }
        Format::Latex => {
            let _ = writeln!(
                out,
                "% {} ({kind}): P_i V_B = Q_i \\dot q_i, V_B = [{}]",
                model.robot,
                l.body.join(", ")
            );
        }
    }
    let names = model.display_names();
    if !names.is_empty() {
        let list: Vec<String> = names
            .iter()
            .map(|(s, n)| format!("`{n}` is the {} `{}`", kind_word(s.kind()), s.name()))
            .collect();
        let note = format!(
            "names shared by different kinds of symbol: {}",
            list.join(", ")
        );
        let _ = match format {
            Format::Text => writeln!(out, "{note}"),
            Format::Markdown => writeln!(out, "Note: {note}.\n"),
            Format::Latex => writeln!(out, "% {note}"),
        };
    }
    for (i, b) in model.branches.iter().enumerate() {
        let n = i + 1;
        let row_names: Vec<String> = l.row_specs[i]
            .iter()
            .map(|r| r.suffix().to_string())
            .collect();
        let legend: Vec<String> = b
            .labels
            .iter()
            .map(|(s, lab)| {
                let name = names.get(s).map_or(s.name(), String::as_str);
                (lab.clone(), name.to_string())
            })
            .collect::<std::collections::BTreeMap<_, _>>()
            .into_iter()
            .map(|(lab, s)| format!("{lab} = {s}"))
            .collect();
        // Spatial chains print in product form (`c0 s1 …`), planar ones in angle sums.
        let style = match format {
            Format::Latex => Style::latex().compact(b.labels.clone()),
            _ => Style::text().compact(b.labels.clone()),
        }
        .product_form(!l.planar)
        .names(names.clone());
        let (p, q) = (cells(&b.p, &style), cells(&b.q, &style));
        match format {
            Format::Text => {
                let _ = writeln!(
                    out,
                    "\nbranch {n}: {} (wheel {}){}",
                    b.name,
                    b.wheel,
                    if legend.is_empty() {
                        String::new()
                    } else {
                        format!("; angles {}", legend.join(", "))
                    }
                );
                let _ = writeln!(
                    out,
                    "  P_{n}  rows [{}], columns [{}]",
                    row_names.join(", "),
                    l.body.join(", ")
                );
                if l.planar {
                    text_matrix(&mut out, &p);
                } else {
                    entry_list(&mut out, &format!("P_{n}"), &row_names, &l.body, &p);
                }
                let _ = writeln!(out, "  Q_{n}  columns [{}]", b.joints.join(", "));
                if l.planar {
                    text_matrix(&mut out, &q);
                } else {
                    entry_list(&mut out, &format!("Q_{n}"), &row_names, &b.joints, &q);
                }
            }
            Format::Markdown => {
                let _ = writeln!(out, "## Branch {n}: {} (wheel `{}`)\n", b.name, b.wheel);
                if !legend.is_empty() {
                    let _ = writeln!(
                        out,
                        "Angles: {}.\n",
                        legend
                            .iter()
                            .map(|x| format!("`{x}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
                let _ = writeln!(out, "P_{n}:\n");
                md_matrix(&mut out, &l.body, &row_names, &p);
                let _ = writeln!(out, "\nQ_{n}:\n");
                md_matrix(&mut out, &b.joints, &row_names, &q);
                out.push('\n');
            }
            Format::Latex => {
                let _ = writeln!(
                    out,
                    "% branch {n}: {} (wheel {}); angles {}",
                    b.name,
                    b.wheel,
                    legend.join(", ")
                );
                let _ = writeln!(
                    out,
                    "{} \\dot X_b = {} \\dot q_{n}",
                    latex_matrix(&p),
                    latex_matrix(&q)
                );
            }
        }
    }
    let nb = model.branches.len();
    let ps: Vec<String> = (1..=nb).map(|i| format!("P_{i}")).collect();
    let qs: Vec<String> = (1..=nb).map(|i| format!("Q_{i}")).collect();
    let shared = {
        let mut seen = std::collections::BTreeMap::<&str, usize>::new();
        for b in &model.branches {
            for j in &b.joints {
                *seen.entry(j.as_str()).or_insert(0) += 1;
            }
        }
        seen.into_iter()
            .filter(|(_, c)| *c > 1)
            .map(|(j, _)| j.to_string())
            .collect::<Vec<_>>()
    };
    let structure = if shared.is_empty() {
        "blkdiag"
    } else {
        "blocks with shared columns"
    };
    let summary = format!(
        "assembled: P ({}×{}) = [{}], Q ({}×{}) = {structure}({}), q̇ = [{}]{}",
        nrows,
        l.body.len(),
        ps.join("; "),
        nrows,
        l.joints.len(),
        qs.join(", "),
        l.joint_names.join(", "),
        if shared.is_empty() {
            String::new()
        } else {
            format!("; shared joints (one column each): {}", shared.join(", "))
        }
    );
    match format {
        Format::Text => {
            let _ = writeln!(out, "\n{summary}");
        }
        Format::Markdown => {
            let _ = writeln!(out, "## Assembled (Eq. 13)\n\n{summary}");
        }
        Format::Latex => {
            let _ = writeln!(out, "% {summary}");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(file: &str) -> ConstraintModel {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(file);
        let robot = awr_model::load(&path, &Default::default()).expect("loads");
        ConstraintModel::derive(&robot).expect("derives")
    }

    #[test]
    fn symbols_sharing_a_name_print_apart() {
        let m = model("tests/fixtures/names/param_named_like_joint.yaml");
        let text = render(&m, Format::Text);
        assert!(text.contains("`hip_1'` is the parameter `hip_1`"), "{text}");
        assert!(text.contains("hip_1' + l0 c12 + l1 c2"), "{text}");
        assert!(text.contains("columns [hip_1, steer_1, wheel_1]"), "{text}");
        let plain = render(&model("robots/roamer.yaml"), Format::Text);
        assert!(!plain.contains("shared by different kinds"));
        assert!(!plain.contains('\''));
    }
}
