//! The readable `awr analyze` report (the JSON form is the serialized [`Analysis`]).

use crate::{Analysis, Verdict, WheelKind, count_of};
use std::fmt::Write;

fn deg(x: f64) -> String {
    format!("{x:.4} rad ({:.1}°)", x.to_degrees())
}

fn range(r: Option<(f64, f64)>) -> String {
    r.map_or("—".into(), |(a, b)| format!("{a:.3}–{b:.3} m"))
}

fn signed(n: i64) -> String {
    if n > 0 {
        format!("+{n}")
    } else {
        n.to_string()
    }
}

/// Render the report.
pub fn text(a: &Analysis) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot: {} ({}), {}",
        a.robot,
        a.file,
        if a.planar { "planar" } else { "spatial" }
    );
    counts(&mut s, a);
    mobility(&mut s, a);
    singularities(&mut s, a);
    support(&mut s, a);
    sweep(&mut s, a);
    controllers(&mut s, a);
    notes(&mut s, a);
    s
}

/// The counts: coordinates, constraints, DOF, actuation, redundancy.
fn counts(s: &mut String, a: &Analysis) {
    let c = &a.counts;
    let _ = writeln!(s, "\ncounts (at generic configurations)");
    let _ = writeln!(
        s,
        "  coordinates            {:>3}  ({} body + {} on the wheel branches{})",
        c.coordinates,
        c.body,
        count_of(c.joints, "joint", "joints"),
        if c.locked > 0 {
            format!(
                "; {} (lower = upper), counted as fixed",
                count_of(c.locked, "locked joint", "locked joints")
            )
        } else {
            String::new()
        }
    );
    let _ = writeln!(
        s,
        "  independent constraints{:>3}  (rank of [P | −Q], {} rows)",
        c.constraints, c.constraint_rows
    );
    let _ = writeln!(
        s,
        "  degrees of freedom     {:>3}  ({} of the chassis + {} of the joints)",
        c.dof,
        c.body_mobility,
        count_of(c.self_motions, "self-motion", "self-motions")
    );
    let _ = writeln!(
        s,
        "  actuated joints        {:>3}  ({} passive{})",
        c.actuated,
        c.passive,
        if c.actuated_off_branches > 0 {
            format!(
                "; {} more actuated off the wheel branches",
                c.actuated_off_branches
            )
        } else {
            String::new()
        }
    );
    let act = match c.actuation_redundancy {
        0 => "actuators = DOF".to_string(),
        n if n > 0 => format!(
            "{n} more actuators than DOF: their rates must agree with the constraints, or wheels slip"
        ),
        n => format!("{} DOF not driven by an actuator", -n),
    };
    let _ = writeln!(
        s,
        "  actuation redundancy   {:>3}  ({act})",
        signed(c.actuation_redundancy)
    );
    if c.undetermined_by_actuators > 0 {
        let _ = writeln!(
            s,
            "  with every actuated rate fixed, {} free ({})",
            if c.undetermined_by_actuators == 1 {
                "1 motion stays".to_string()
            } else {
                format!("{} motions stay", c.undetermined_by_actuators)
            },
            match (a.actuation.undrivable.len(), c.passive) {
                (0, _) => "passive joints",
                (_, 0) => "undriven chassis directions, below",
                _ => "passive joints and undriven chassis directions, below",
            }
        );
    }
    let act = &a.actuation;
    let _ = writeln!(
        s,
        "  drivable motions       {:>3}  {}",
        act.drivable,
        if act.admissible == 0 {
            "(the constraints allow no chassis motion at a generic configuration)".to_string()
        } else if act.undrivable.is_empty() {
            format!(
                "(the actuators drive every chassis motion the constraints allow: {})",
                act.admissible
            )
        } else {
            format!(
                "(of {} allowed; the actuators cannot drive {}: it moves freely with every actuated joint at rest)",
                act.admissible,
                act.undrivable_words.join(", ")
            )
        }
    );
    let _ = writeln!(
        s,
        "  kinematic redundancy   {:>3}  w.r.t. the body twist ({}{}){}",
        signed(c.kinematic_redundancy_body),
        c.body,
        if c.kinematic_redundancy_body < 0 {
            ": fewer DOF than twist components, not every chassis twist is possible"
        } else {
            ""
        },
        if c.posture > 0 {
            format!(
                "; {} w.r.t. body twist + {} (task {})",
                signed(c.kinematic_redundancy),
                count_of(c.posture, "posture joint", "posture joints"),
                c.task
            )
        } else {
            String::new()
        }
    );
}

/// The mobility classification per wheel group (Campion, Bastin, d'Andrea-Novel).
fn mobility(s: &mut String, a: &Analysis) {
    if let Some(m) = &a.mobility {
        let _ = writeln!(s, "\nmobility (Campion, Bastin, d'Andrea-Novel 1996)");
        let _ = writeln!(
            s,
            "  type {}: δm = {}, δs = {}, δM = {}",
            m.type_name, m.delta_m, m.delta_s, m.delta_maneuver
        );
        let _ = writeln!(s, "  {}.", m.words);
        for g in &m.groups {
            let kind = match g.kind {
                WheelKind::Unrestricting => {
                    "unrestricting (its joints absorb any contact velocity)"
                }
                WheelKind::Fixed => "fixed (restricting rows independent of every joint angle)",
                WheelKind::Steerable => "steerable (restricting rows turn with a joint angle)",
            };
            let _ = writeln!(
                s,
                "  {:<28} {kind}, restricting rank {}",
                g.wheels.join(", "),
                g.restricting_rank
            );
        }
        let _ = writeln!(
            s,
            "  fixed-wheel rank {}; chassis motions at a generic configuration: {}",
            m.rank_fixed, m.generic_body_mobility
        );
        if let Some(co) = &m.coordinated {
            let _ = writeln!(
                s,
                "  a coordinated configuration (found numerically), allowing {}:",
                count_of(co.body_mobility, "chassis motion", "chassis motions")
            );
            for (j, v) in &co.joints {
                let _ = writeln!(s, "    {j} = {}", deg(*v));
            }
            let _ = writeln!(
                s,
                "    for the body twist [{}]",
                co.twist
                    .iter()
                    .map(|x| format!("{x:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
}

/// The singular configurations per group.
fn singularities(s: &mut String, a: &Analysis) {
    let _ = writeln!(s, "\nsingular configurations");
    for sg in &a.singularities {
        let who = if sg.wheels.is_empty() {
            String::new()
        } else {
            format!(" [{}]", sg.wheels.join(", "))
        };
        let verdict = match &sg.verdict {
            Verdict::Never { reason } => format!("never singular: {reason}"),
            Verdict::Always { reason } => format!("always singular: {reason}"),
            Verdict::NotApplicable { reason } => format!("not applicable: {reason}"),
            Verdict::NoneFound { searched } => format!("none found ({searched})"),
            Verdict::At { configs, searched } => {
                let mut t = format!(
                    "singular; {} found ({searched}){}:",
                    count_of(configs.len(), "configuration", "configurations"),
                    if configs.len() > 4 {
                        ", the first 4"
                    } else {
                        ""
                    }
                );
                for cfg in configs.iter().take(4) {
                    let _ = write!(
                        t,
                        "\n      {}",
                        cfg.iter()
                            .map(|(j, v)| format!("{j} = {}", deg(*v)))
                            .collect::<Vec<_>>()
                            .join(", ")
                    );
                }
                t
            }
        };
        let _ = writeln!(s, "  {}{who}: {verdict}", sg.what);
        if let Some(d) = &sg.determinant {
            let _ = writeln!(s, "      determinant = {d}");
        }
    }
}

/// The support polygon at the reference configuration, mass and margin.
fn support(s: &mut String, a: &Analysis) {
    let sp = &a.support;
    let _ = writeln!(
        s,
        "\nsupport polygon at the reference configuration (every joint 0)"
    );
    let _ = writeln!(
        s,
        "  contacts: {}",
        sp.contacts
            .iter()
            .map(|c| format!("({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]))
            .collect::<Vec<_>>()
            .join(" ")
    );
    if !sp.passive.is_empty() {
        let _ = writeln!(
            s,
            "  passive contacts (castors): {}",
            sp.passive
                .iter()
                .map(|c| format!("({:.3}, {:.3}, {:.3})", c[0], c[1], c[2]))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    if sp.sides.is_empty() {
        let _ = writeln!(
            s,
            "  fewer than three contacts: no support polygon from the wheels alone"
        );
    } else {
        let _ = writeln!(
            s,
            "  polygon sides: {} m",
            sp.sides
                .iter()
                .map(|x| format!("{x:.3}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    match (sp.mass_kg, sp.com) {
        (Some(m), Some(com)) => {
            let _ = writeln!(
                s,
                "  mass {m:.3} kg, centre of mass ({:.3}, {:.3}, {:.3}) m",
                com[0], com[1], com[2]
            );
            if let Some(mg) = sp.margin_m {
                let _ = writeln!(
                    s,
                    "  stability margin {mg:.3} m{}",
                    if mg < 0.0 {
                        " (the COM projects outside the polygon: it tips over)"
                    } else {
                        ""
                    }
                );
            }
        }
        _ => {
            let _ = writeln!(
                s,
                "  no inertials in the description: no centre of mass, no margin"
            );
        }
    }
}

/// The support over the posture range (when swept).
fn sweep(s: &mut String, a: &Analysis) {
    if let Some(sw) = &a.sweep {
        let _ = writeln!(
            s,
            "\nsupport over the posture range: {} together from {:.4} to {:.4} rad (other joints 0)",
            sw.joints.join(", "),
            sw.range.0,
            sw.range.1
        );
        let _ = writeln!(
            s,
            "  {:>9}  {:>14}  {:>14}  {:>9}",
            "posture", "leg-end sides", "contact sides", "margin"
        );
        for r in &sw.rows {
            let mm = |v: &[f64]| {
                let (a, b) = v
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                if v.is_empty() {
                    "—".to_string()
                } else if b - a < 5e-4 {
                    format!("{a:.3}")
                } else {
                    format!("{a:.3}–{b:.3}")
                }
            };
            let _ = writeln!(
                s,
                "  {:>9.4}  {:>14}  {:>14}  {:>9}",
                r.posture,
                mm(&r.leg_end_sides),
                mm(&r.contact_sides),
                r.margin_m.map_or("—".into(), |m| format!("{m:.3}"))
            );
        }
        let _ = writeln!(
            s,
            "  leg-end polygon side {} (the paper's support triangle); contact polygon side {}; margin {}",
            range(sw.leg_end_side_range),
            range(sw.contact_side_range),
            range(sw.margin_range)
        );
    }
}

/// Which controller families apply, and why not.
fn controllers(s: &mut String, a: &Analysis) {
    let _ = writeln!(
        s,
        "\ncontrollers (awr's families, checked at a generic configuration)"
    );
    for c in &a.controllers {
        match &c.not_applicable {
            None => {
                let _ = writeln!(s, "  {}: applies", c.title);
            }
            Some(why) => {
                // awr-kin's reasons start with "<title> does not apply: ".
                let why = why
                    .strip_prefix(&format!("{} does not apply: ", c.title))
                    .unwrap_or(why);
                let _ = writeln!(s, "  {}: does not apply: {why}", c.title);
            }
        }
    }
    if a.controllers.iter().all(|c| c.not_applicable.is_some()) {
        let kind = a
            .mobility
            .as_ref()
            .map_or("spatial robot".to_string(), |m| {
                format!("{} robot", m.type_name)
            });
        let _ = writeln!(
            s,
            "  none applies to this {kind}: no group of its wheels has joints whose rates the contact velocities determine (least squares) and no steering joint aims a wheel"
        );
    }
}

/// The notes.
fn notes(s: &mut String, a: &Analysis) {
    if !a.notes.is_empty() {
        let _ = writeln!(s, "\nnotes");
        for n in &a.notes {
            let _ = writeln!(s, "  - {n}");
        }
    }
}
