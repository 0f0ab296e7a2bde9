//! The distance from the singular configurations a posture will have while the robot
//! drives: the singularity index ([`crate::singular`]) at the posture with every centred
//! steering joint turned the way Scheme II turns it.
//!
//! The index does not depend on the posture joints directly (for the ROAMeR and the
//! four-legged base `Q` changes with the steering angles, not the hips), but the steering
//! does: Scheme II aligns a centred steered wheel with the velocity its contact must have
//! (the steered family's alignment law, and its posture steering: docs/control.md), so the
//! angle between a wheel and its leg is set by the leg's direction and the chassis twist.
//! The four-legged base driving along its x axis with a side hip at 0 rolls its side
//! wheels across their legs (steering at ±π/2), exactly where Scheme II is singular. This
//! module predicts that steering for a posture held still (`η̇ = 0`: the contact moves
//! with the chassis twist `Ẋ`): each centred steering joint is turned by `sign · Δ`, `Δ`
//! the alignment error `atan2(t_y, t_x)` of `t = P_w Ẋ` folded into `(−π/2, π/2]`, until
//! every wheel is aligned; the index there is what the planner bounds (`plan.singularity`).

use awr_core::ConstraintSystem;

use crate::singular::singularity_value;

/// Alignment passes (one suffices where a wheel's rows do not depend on the other legs'
/// steering; the rest make sure).
const PASSES: usize = 3;

/// The singularity index at `q` (assembled order) with every centred steering joint
/// aligned with the chassis twist `xdot` (chassis frame: `[v_x, v_y, ω]`); `q`'s steering
/// entries are turned in place.
///
/// # Errors
///
/// The model's [`awr_core::DimError`] when `q` has the wrong length.
pub fn aligned_singularity(
    sys: &dyn ConstraintSystem,
    q: &mut [f64],
    xdot: [f64; 3],
) -> Result<f64, awr_core::DimError> {
    let d = sys.dims();
    let st = sys.structure();
    let mut p = vec![0.0; d.rows * d.body];
    let mut qm = vec![0.0; d.rows * d.joints];
    let gamma = vec![0.0; d.wheels];
    for _ in 0..PASSES {
        sys.eval_into(q, &gamma, &mut p, &mut qm)?;
        for s in st.steering {
            let t = s.rows.map(|r| {
                (0..d.body)
                    .map(|b| p[b * d.rows + r] * xdot[b])
                    .sum::<f64>()
            });
            q[s.joint] += s.sign * awr_core::kernels::steering_error(t[0], t[1]);
        }
    }
    singularity_value(sys, q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::tests::quad;
    use crate::{Context, Kinematics, PlanScenario, plan};

    fn column(sys: &dyn ConstraintSystem, name: &str) -> usize {
        (0..sys.dims().joints)
            .find(|&c| sys.joint_name(c) == name)
            .unwrap()
    }

    #[test]
    fn a_side_leg_straight_out_rolls_across_itself_driving_forwards() {
        let robot = quad();
        let sys = awr_kin::NumericModel::new(&robot);
        let n = sys.dims().joints;
        let mut q = vec![0.0; n];
        let mu0 = aligned_singularity(&sys, &mut q, [1.0, 0.0, 0.0]).unwrap();
        // the side wheels turned across their legs: `awr analyze`'s singularity
        let half = std::f64::consts::FRAC_PI_2;
        for leg in ["l", "r"] {
            let s = q[column(&sys, &format!("steer_{leg}"))];
            assert!((s.abs() - half).abs() < 1e-9, "steer_{leg} {s}");
        }
        assert!(mu0 < 1e-12, "{mu0}");
        // the side hips turned 0.4 rad: the wheels meet their legs at π/2 − 0.4, and the
        // index is that of the legs along the motion times sin² 0.4
        let mut q = vec![0.0; n];
        for hip in ["hip_f", "hip_l", "hip_b", "hip_r"] {
            q[column(&sys, hip)] = 0.4;
        }
        let mu = aligned_singularity(&sys, &mut q, [1.0, 0.0, 0.0]).unwrap();
        let mut along = vec![0.0; n];
        along[column(&sys, "steer_l")] = 0.0;
        let best = singularity_value(&sys, &along).unwrap();
        assert!(
            (mu - best * 0.4f64.sin().powi(2)).abs() < 1e-9,
            "{mu} against {best} sin² 0.4"
        );
        // every wheel aligned: no steering error left
        let d = sys.dims();
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        sys.eval_into(&q, &vec![0.0; d.wheels], &mut p, &mut qm)
            .unwrap();
        for s in sys.structure().steering {
            let t = s.rows.map(|r| p[r]);
            assert!(awr_core::kernels::steering_error(t[0], t[1]).abs() < 1e-9);
        }
    }

    const CORRIDOR: &str = "
name: short-corridor
path: { waypoints: [[0.0, 0.0], [1.2, 0.0]], speed: 0.35, ramp: 0.5 }
corridor: { width: [[0.0, 1.5], [1.2, 1.5]] }
clearance: 0.02
settle: 0.5
plan: { grid: 3 }
";

    /// The least aligned singularity index of `plan`'s postures every 20 ms while the
    /// reference moves, measured with `ctx` (which has the bound's model).
    fn least_planned(ctx: &Context, sc: &PlanScenario, plan: &crate::Plan) -> f64 {
        (0..)
            .map(|k| f64::from(k) * 0.02)
            .take_while(|&t| t < sc.travel_time())
            .map(|t| ctx.aligned_singularity(&plan.posture(t).0).unwrap())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_bound_keeps_the_planned_side_legs_off_their_singularity() {
        let robot = quad();
        let sys = awr_kin::NumericModel::new(&robot);
        let kin = Kinematics::new(&robot).unwrap();
        let geometry = awr_sim::Geometry::new(&robot);
        let bound = 0.005;
        let with = PlanScenario::parse(
            "c.yaml",
            &CORRIDOR.replace("grid: 3", &format!("grid: 3, singularity: {bound}")),
        )
        .unwrap();
        let without = PlanScenario::parse("c.yaml", CORRIDOR).unwrap();
        let judge = Context::new(&kin, &geometry, &with).with_model(&sys);
        // without the bound the widest posture (side legs straight out) wins: singular
        let ctx = Context::new(&kin, &geometry, &without).with_model(&sys);
        let (free, _) = plan(&ctx).unwrap();
        assert!(least_planned(&judge, &without, &free) < 1e-9);
        // with it, the side hips stay turned while the robot drives, and the posture is
        // held once it stands
        let (bounded, _) = plan(&judge).unwrap();
        let least = least_planned(&judge, &with, &bounded);
        assert!(least >= bound, "least {least}");
        let (end, _) = bounded.posture(with.travel_time());
        let (last, rate) = bounded.posture(with.duration());
        assert!(
            awr_approx::max_abs_diff(&end, &last) < 1e-12,
            "{end:?} {last:?}"
        );
        assert!(rate.iter().all(|r| r.abs() < 1e-12), "{rate:?}");
    }
}
