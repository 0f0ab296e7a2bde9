//! The verdict on a run: whether it tracks its path (its errors after the transient within
//! the [`Targets`]) and, when it does not, why — a joint at a position limit, a drive at its
//! effort limit, the rates saturated at their limits, the wheels slipping, the controller
//! damping a singular solve. Printed under `awr simulate`'s table, written into
//! summary.json (`"verdict"`), and with `--require` the exit status (docs/simulation.md,
//! "Verdicts").

use crate::sim::Run;
use std::fmt;

/// What a run must achieve after the transient to track.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Targets {
    /// Path RMS (m).
    pub path_rms_m: f64,
    /// Heading RMS (rad).
    pub heading_rms_rad: f64,
    /// Slip RMS (m/s), when required.
    pub slip_rms_mps: Option<f64>,
}

impl Default for Targets {
    /// 2 mm path RMS and 5 mrad heading RMS.
    fn default() -> Self {
        Targets {
            path_rms_m: 2e-3,
            heading_rms_rad: 5e-3,
            slip_rms_mps: None,
        }
    }
}

/// Above this fraction of the samples after the transient, damping or rate scaling counts
/// as a cause.
const STEADY_FRACTION: f64 = 0.1;
/// A commanded rate scaled below this after the transient: the rates saturate.
const SCALE_SATURATED: f64 = 0.5;
/// A drive torque at this fraction of its effort limit is at the limit.
const EFFORT_REACHED: f64 = 0.98;
/// Slip RMS after the transient above this is a cause (m/s).
const SLIP_CAUSE: f64 = 0.01;

impl Targets {
    /// Parse `KEY=VALUE[,KEY=VALUE]…`, KEY one of `path_rms` (a length: `2mm`, `0.002m`),
    /// `heading_rms` (an angle: `5mrad`, `0.005rad`), `slip_rms` (a speed: `0.01m/s`,
    /// `10mm/s`); a bare number is in SI units. Keys not given keep their defaults.
    pub fn parse(spec: &str) -> Result<Targets, String> {
        let mut t = Targets::default();
        for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| format!("`{item}`: expected KEY=VALUE"))?;
            let units: &[(&str, f64)] = match key.trim() {
                "path_rms" => &[("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)],
                "heading_rms" => &[
                    ("mrad", 1e-3),
                    ("rad", 1.0),
                    ("deg", 1.0 / 57.29577951308232),
                ],
                "slip_rms" => &[("mm/s", 1e-3), ("m/s", 1.0)],
                k => {
                    return Err(format!(
                        "`{k}`: unknown target; the targets are path_rms, heading_rms, slip_rms"
                    ));
                }
            };
            let value = value.trim();
            let (number, scale) = units
                .iter()
                .find_map(|(u, s)| value.strip_suffix(u).map(|n| (n.trim(), *s)))
                .unwrap_or((value, 1.0));
            let v: f64 = number
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    format!(
                        "`{item}`: the value must be a positive number with a unit ({})",
                        units.iter().map(|(u, _)| *u).collect::<Vec<_>>().join(", ")
                    )
                })?;
            match key.trim() {
                "path_rms" => t.path_rms_m = v * scale,
                "heading_rms" => t.heading_rms_rad = v * scale,
                _ => t.slip_rms_mps = Some(v * scale),
            }
        }
        Ok(t)
    }
}

/// Why a run does not track.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "cause", rename_all = "snake_case")]
pub enum Cause {
    /// A joint reached a position limit.
    PositionLimit {
        /// The joint.
        joint: String,
        /// `"upper"` or `"lower"`.
        side: &'static str,
        /// The limit (rad, or m).
        limit: f64,
        /// When it first got there (s).
        t: f64,
    },
    /// A drive's torque reached its effort limit after the transient.
    Effort {
        /// The joint.
        joint: String,
        /// Its largest torque magnitude after the transient (N·m, or N).
        torque: f64,
        /// Its effort limit.
        effort: f64,
    },
    /// The commanded rates were scaled down to the joint-rate limits after the transient.
    RateSaturation {
        /// The least scale factor after the transient.
        scale_min: f64,
        /// Fraction of the samples after the transient that were scaled.
        fraction: f64,
    },
    /// The wheels slipped.
    Slip {
        /// Slip RMS after the transient (m/s).
        slip_rms_mps: f64,
    },
    /// The controller damped a near-singular solve.
    Singularity {
        /// Fraction of the samples after the transient with damping active.
        fraction: f64,
    },
}

impl fmt::Display for Cause {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Cause::PositionLimit {
                joint,
                side,
                limit,
                t,
            } => write!(
                f,
                "position limit: {joint} reached its {side} limit {limit} at t = {t:.3} s"
            ),
            Cause::Effort {
                joint,
                torque,
                effort,
            } => write!(
                f,
                "effort: {joint} drives at {torque:.3} of its effort limit {effort}"
            ),
            Cause::RateSaturation {
                scale_min,
                fraction,
            } => write!(
                f,
                "rate saturation: the rates were scaled to the joint-rate limits in {:.0} % of the steps after the transient (down to {scale_min:.2})",
                fraction * 100.0
            ),
            Cause::Slip { slip_rms_mps } => {
                write!(f, "slip: {slip_rms_mps:.2e} m/s RMS after the transient")
            }
            Cause::Singularity { fraction } => write!(
                f,
                "singularity: the controller damped a near-singular solve in {:.0} % of the steps after the transient",
                fraction * 100.0
            ),
        }
    }
}

/// The verdict on one run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// Every target met.
    pub tracks: bool,
    /// The targets it missed, as text (`path RMS 6.2 m > 2 mm`).
    pub missed: Vec<String>,
    /// Why it does not track, most telling first (empty when it tracks, or when nothing
    /// explains it).
    pub causes: Vec<Cause>,
    /// The targets it was judged by.
    pub targets: Targets,
    /// The run `awr simulate` picks as its default: the first family, in the order run,
    /// that tracks with no joint at a position limit.
    pub default: bool,
    /// The drives whose torque sat at their effort limit (98 % of it or more) after the
    /// transient, whether the run tracks or not (physical plants; summary.json's
    /// `effort_limited`, left out when empty).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub effort_limited: Vec<EffortLimited>,
}

/// A drive whose torque sat at its effort limit after the transient.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EffortLimited {
    /// The joint.
    pub joint: String,
    /// The fraction of the samples after the transient with the torque at 98 % of the
    /// effort limit or more.
    pub share: f64,
    /// The effort limit (N·m, or N).
    pub effort: f64,
}

impl fmt::Display for EffortLimited {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {:.1} % of the time (limit {})",
            self.joint,
            self.share * 100.0,
            self.effort
        )
    }
}

impl Verdict {
    /// `tracks`, or `does not track: <causes>; <missed targets>`.
    pub fn describe(&self) -> String {
        let limited = if self.effort_limited.is_empty() {
            String::new()
        } else {
            let d: Vec<String> = self.effort_limited.iter().map(|e| e.to_string()).collect();
            format!(
                "; drives at their effort limit after the transient: {}",
                d.join(", ")
            )
        };
        format!("{}{limited}", self.describe_tracking())
    }

    /// [`Self::describe`] without the drives at their effort limit.
    fn describe_tracking(&self) -> String {
        if self.tracks {
            return "tracks".into();
        }
        let causes: Vec<String> = self.causes.iter().map(|c| c.to_string()).collect();
        let why = if causes.is_empty() {
            "no joint at a limit, no saturation, slip or singularity explains it".to_string()
        } else {
            causes.join("; ")
        };
        format!("does not track ({}): {why}", self.missed.join(", "))
    }
}

/// A length, angle or speed for people (`6.2 m`, `1.3 mm`).
fn show(v: f64, big: &str, small: &str) -> String {
    if v.abs() >= 1.0 {
        format!("{v:.3} {big}")
    } else {
        format!("{:.3} {small}", v * 1e3)
    }
}

/// Whether a metric misses its target (a NaN metric misses every target).
fn missed_target(value: f64, target: f64) -> bool {
    value.is_nan() || value > target
}

/// Judge `run` against `targets` after `transient` s; `efforts` are the joints' effort
/// limits (assembled order; infinite where none, empty when unknown).
pub fn judge(run: &Run, transient: f64, targets: &Targets, efforts: &[f64]) -> Verdict {
    let m = run.summary(transient);
    let mut missed = Vec::new();
    if missed_target(m.path_rms_m, targets.path_rms_m) {
        missed.push(format!(
            "path RMS {} > {}",
            show(m.path_rms_m, "m", "mm"),
            show(targets.path_rms_m, "m", "mm")
        ));
    }
    if missed_target(m.heading_rms_rad, targets.heading_rms_rad) {
        missed.push(format!(
            "heading RMS {} > {}",
            show(m.heading_rms_rad, "rad", "mrad"),
            show(targets.heading_rms_rad, "rad", "mrad")
        ));
    }
    if let Some(s) = targets.slip_rms_mps
        && missed_target(m.slip_rms_mps, s)
    {
        missed.push(format!("slip RMS {:.2e} m/s > {s:.2e} m/s", m.slip_rms_mps));
    }
    let tracks = missed.is_empty();
    let effort_limited = effort_limited(run, transient, efforts);
    let mut causes = Vec::new();
    if !tracks {
        let mut seen: Vec<&str> = Vec::new();
        for h in &run.limit_hits {
            if !seen.contains(&h.joint.as_str()) {
                seen.push(&h.joint);
                causes.push(Cause::PositionLimit {
                    joint: h.joint.clone(),
                    side: h.side,
                    limit: h.limit,
                    t: h.t,
                });
            }
        }
        let after = after_transient(run, transient);
        let n = after.len().max(1) as f64;
        for (j, &effort) in efforts.iter().enumerate() {
            let torque = after
                .iter()
                .filter_map(|s| s.torque.get(j))
                .fold(0.0f64, |a, t| a.max(t.abs()));
            if effort.is_finite() && effort > 0.0 && torque >= EFFORT_REACHED * effort {
                causes.push(Cause::Effort {
                    joint: run.joint_names.get(j).cloned().unwrap_or_default(),
                    torque,
                    effort,
                });
            }
        }
        let scaled = after.iter().filter(|s| s.scaled).count() as f64 / n;
        let scale_min = after.iter().map(|s| s.scale).fold(1.0, f64::min);
        if scaled > STEADY_FRACTION || scale_min < SCALE_SATURATED {
            causes.push(Cause::RateSaturation {
                scale_min,
                fraction: scaled,
            });
        }
        let damped = after.iter().filter(|s| s.damped).count() as f64 / n;
        if damped > STEADY_FRACTION {
            causes.push(Cause::Singularity { fraction: damped });
        }
        if m.slip_rms_mps > SLIP_CAUSE {
            causes.push(Cause::Slip {
                slip_rms_mps: m.slip_rms_mps,
            });
        }
    }
    Verdict {
        tracks,
        missed,
        causes,
        targets: *targets,
        default: false,
        effort_limited,
    }
}

/// The samples of `run` at or after `transient`.
fn after_transient(run: &Run, transient: f64) -> Vec<&crate::Sample> {
    run.samples
        .iter()
        .filter(|s| s.t >= transient - 1e-12)
        .collect()
}

/// The drives whose torque was at [`EFFORT_REACHED`] of their effort limit or more in some
/// sample after `transient`, with the share of those samples.
fn effort_limited(run: &Run, transient: f64, efforts: &[f64]) -> Vec<EffortLimited> {
    let after = after_transient(run, transient);
    let n = after.len().max(1) as f64;
    efforts
        .iter()
        .enumerate()
        .filter(|(_, e)| e.is_finite() && **e > 0.0)
        .filter_map(|(j, &effort)| {
            let at = after
                .iter()
                .filter(|s| {
                    s.torque
                        .get(j)
                        .is_some_and(|t| t.abs() >= EFFORT_REACHED * effort)
                })
                .count();
            (at > 0).then(|| EffortLimited {
                joint: run.joint_names.get(j).cloned().unwrap_or_default(),
                share: at as f64 / n,
                effort,
            })
        })
        .collect()
}

/// Judge every run (see [`judge`]) and mark the default: the first run that tracks with no
/// joint at a position limit, else the first that tracks, else none. Returns its index.
pub fn judge_all(
    runs: &mut [Run],
    transient: f64,
    targets: &Targets,
    efforts: &[f64],
) -> Option<usize> {
    for r in runs.iter_mut() {
        r.verdict = Some(judge(r, transient, targets, efforts));
    }
    let tracks = |r: &Run| r.verdict.as_ref().is_some_and(|v| v.tracks);
    let pick = runs
        .iter()
        .position(|r| tracks(r) && r.limit_hits.is_empty())
        .or_else(|| runs.iter().position(tracks));
    if let Some(v) = pick.and_then(|i| runs[i].verdict.as_mut()) {
        v.default = true;
    }
    pick
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_parse_with_units_and_reject_nonsense() {
        let t = Targets::parse("path_rms=2mm, heading_rms=5mrad,slip_rms=0.01m/s").unwrap();
        assert_eq!(t.path_rms_m, 2e-3);
        assert_eq!(t.heading_rms_rad, 5e-3);
        assert_eq!(t.slip_rms_mps, Some(0.01));
        let t = Targets::parse("path_rms=0.5").unwrap();
        assert_eq!(t.path_rms_m, 0.5);
        assert_eq!(t.heading_rms_rad, Targets::default().heading_rms_rad);
        assert!(
            Targets::parse("path=2mm")
                .unwrap_err()
                .contains("unknown target")
        );
        assert!(
            Targets::parse("path_rms=-2mm")
                .unwrap_err()
                .contains("positive")
        );
        assert!(
            Targets::parse("path_rms")
                .unwrap_err()
                .contains("KEY=VALUE")
        );
        assert!(Targets::parse("heading_rms=5mm").is_err());
    }
}
