//! What `awr simulate ROBOT` runs when it is told nothing but the robot: which controller
//! families ([`default_families`]) and which scenario ([`default_scenario`]), both chosen
//! from the structure the derivation found — so every robot awr can control simulates out
//! of the box. Documented in docs/simulation.md ("Default scenarios").

use crate::Scenario;
use awr_control::TrackingFrame;
use awr_core::{ConstraintSystem, Family};
use awr_model::{LoadErrors, Robot};

/// The families run by default: every family the robot's structure admits, in the order
/// Scheme I, Scheme II (the paper's, where they apply: the ROAMeR, a mecanum base), steered
/// wheels (swerve, caster modules, cars, tricycles, legged bases with steered wheels),
/// inverse kinematics (differential drives, skid-steers, omni bases). `awr simulate` runs
/// them all and marks as its default the first that tracks within the joints' limits
/// ([`crate::verdict::judge_all`]). Empty when none applies.
pub fn default_families(sys: &dyn ConstraintSystem) -> Vec<Family> {
    let st = sys.structure();
    [
        Family::Scheme1,
        Family::Scheme2,
        Family::Steered,
        Family::Inverse,
    ]
    .into_iter()
    .filter(|&f| st.supports(f))
    .collect()
}

/// The default scenario of a robot: the paper's for a robot with posture joints that
/// Scheme I or II controls (the ROAMeR); otherwise [`Scenario::circle`] — radius the larger
/// of 1 m and three times the farthest wheel contact from the chassis origin, speed 0.5 m/s
/// or half of what the slowest wheel's rate limit allows, facing along the path when the
/// robot is tracked at a point (fixed wheels) or steers its wheels (so the steering is
/// constant once on the circle), else translating at a constant heading.
///
/// # Errors
/// The scenario is checked as a scenario file is ([`Scenario::checked`]): a robot so large
/// that its circle needs more than 5 million steps (a URDF written in millimetres) is
/// refused, naming the robot's file, instead of running for minutes.
pub fn default_scenario(
    robot: &Robot,
    sys: &dyn ConstraintSystem,
    family: Family,
) -> Result<Scenario, LoadErrors> {
    let st = sys.structure();
    if !st.posture.is_empty() && matches!(family, Family::Scheme1 | Family::Scheme2) {
        return Ok(Scenario::paper());
    }
    let n = sys.dims().joints;
    let q0 = vec![0.0; n];
    let reach = awr_model::geometry::contact_points(robot, &q0)
        .iter()
        .map(|p| (p[0] * p[0] + p[1] * p[1]).sqrt())
        .fold(0.0, f64::max);
    let radius = (3.0 * reach).max(1.0);
    let cols = robot.assembled_joints();
    let mut speed: f64 = 0.5;
    for w in &robot.wheels {
        if let Some(c) = cols.iter().position(|&j| j == w.joint) {
            let limit = st.rate_limits.get(c).copied().unwrap_or(f64::INFINITY);
            let r = robot.value(&w.radius).abs();
            if limit.is_finite() && r > 0.0 {
                speed = speed.min(0.5 * limit * r);
            }
        }
    }
    let tracked = family != Family::Scheme1
        && family != Family::Scheme2
        && TrackingFrame::of(sys, &q0).ok().flatten().is_some();
    let tangent = tracked || family == Family::Steered;
    let speed = (speed * 1000.0).round() / 1000.0;
    Scenario::circle(((radius * 100.0).round() / 100.0).max(1.0), speed, tangent)
        .checked(&robot.file, "default scenario")
}

/// How many chassis twist directions the actuators cannot produce at `q`: the twists the
/// constraints allow with every actuated joint at rest (`P V = Q_p q̇_p` for some passive
/// rates). An omni base whose axles are all parallel has one (sideways); such a robot is
/// "(3,0)" yet cannot be driven along it, and a path that needs it fails. awr-analyze's
/// "Actuation" section says which directions; this is the count, cheap enough to check
/// before every run.
pub fn undrivable_twists(robot: &Robot, sys: &dyn ConstraintSystem, q: &[f64]) -> usize {
    let d = sys.dims();
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    if sys
        .eval_into(
            q,
            &vec![0.0; if sys.planar() { 0 } else { d.wheels }],
            &mut p,
            &mut qm,
        )
        .is_err()
    {
        return 0;
    }
    let assembled = robot.assembled_joints();
    let passive: Vec<usize> = (0..d.joints)
        .filter(|&c| assembled.get(c).is_some_and(|&j| !robot.joints[j].actuated))
        .collect();
    let a = nalgebra::DMatrix::from_fn(d.rows, d.body + passive.len(), |i, j| {
        if j < d.body {
            p[j * d.rows + i]
        } else {
            qm[passive[j - d.body] * d.rows + i]
        }
    });
    // Null space of [P | Q_p], from the (square) normal matrix so that it is whole even
    // when there are more columns than rows.
    let svd = (a.transpose() * &a).svd(false, true);
    let Some(vt) = svd.v_t else { return 0 };
    let smax = svd
        .singular_values
        .iter()
        .fold(0.0f64, |m, x| m.max(*x))
        .max(1e-300);
    let null: Vec<Vec<f64>> = (0..vt.nrows())
        .filter(|&k| svd.singular_values[k] <= 1e-12 * smax)
        .map(|k| (0..d.body).map(|j| vt[(k, j)]).collect())
        .collect();
    if null.is_empty() {
        return 0;
    }
    let m = nalgebra::DMatrix::from_fn(null.len(), d.body, |i, j| null[i][j]);
    m.rank(1e-9)
}
