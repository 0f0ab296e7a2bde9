//! Scheme II on posture joints its null space cannot move: the hips of centred steered
//! wheels (the four-legged base, `robots/quad_roamer.urdf`).
//!
//! A centred steering joint's column of `Q` is zero (it turns the wheel about the vertical
//! through its contact), so it is all null space; a hip on the same leg is not in it at
//! all: the wheel's lateral row fixes the hip's rate from the chassis twist, and `Z` on the
//! hip is projected away — left alone, the hip trails like a castor to its limit whatever
//! its reference. What moves it is the steering: with the wheel rolling along
//!
//! ```text
//! t = P_w Ẋ_db − Q_{w,η} η̇_d,   η̇_d = K_η (η_r − η) + η̇_r   (Eq. 19)
//! ```
//!
//! (the wheel's rows `w`; `η̇_d` the posture regulation law of Scheme I, gain
//! `gains.k_eta`), the lateral row holds with the posture joints moving at `η̇_d`. So the
//! steering's entry of `Z` becomes `sign · k_steer · Δ`, `Δ = atan2(t_y, t_x)` folded into
//! `(−π/2, π/2]` — the steered family's alignment law (docs/control.md) on the contact
//! velocity that includes the posture motion — and Scheme II's solution moves the hips at
//! `η̇_d` once the wheel is aligned. The rate is Eq. 19's, not `Z_η`: `K_V` is sized for the
//! few per cent of `Z` a null-space projection passes (10⁴ for the ROAMeR), and as a rate
//! it would turn every wheel across its leg at the first millimetre of posture error — the
//! singular configuration, where the hip no longer moves the contact sideways. Legs whose
//! group has no posture joint, and robots without centred steered wheels (the ROAMeR's
//! castors), are not touched.

use awr_core::{ConstraintSystem, Structure};

use crate::sim::SimError;

/// One centred steering joint whose wheel's group holds posture joints.
struct Leg {
    steer: usize,
    sign: f64,
    rows: [usize; 2],
    posture: Vec<usize>,
}

/// The steering of the posture joints of a robot (see the module).
pub(crate) struct PostureSteering<'a> {
    model: &'a dyn ConstraintSystem,
    legs: Vec<Leg>,
}

impl<'a> PostureSteering<'a> {
    /// `None` when no centred steering joint shares a group with a posture joint.
    pub(crate) fn of(model: &'a dyn ConstraintSystem, st: &Structure) -> Option<Self> {
        let legs: Vec<Leg> = st
            .steering
            .iter()
            .filter_map(|s| {
                let g = st.groups().find(|g| g.rows.contains(&s.rows[0]))?;
                let posture: Vec<usize> = g
                    .cols
                    .iter()
                    .copied()
                    .filter(|&c| st.is_posture(c))
                    .collect();
                (!posture.is_empty()).then_some(Leg {
                    steer: s.joint,
                    sign: s.sign,
                    rows: s.rows,
                    posture,
                })
            })
            .collect();
        (!legs.is_empty()).then_some(PostureSteering { model, legs })
    }

    /// Add every leg's steering term to `z` at joint values `q` for the desired body twist
    /// `xdot` and the desired posture rates `eta_dot` (one per joint, assembled order; only
    /// the posture joints' entries are read).
    pub(crate) fn add(
        &self,
        q: &[f64],
        xdot: &[f64; 3],
        eta_dot: &[f64],
        k_steer: f64,
        z: &mut [f64],
    ) -> Result<(), SimError> {
        let d = self.model.dims();
        let mut p = vec![0.0; d.rows * d.body];
        let mut qm = vec![0.0; d.rows * d.joints];
        self.model.eval_into(q, &[], &mut p, &mut qm)?;
        for leg in &self.legs {
            let t = leg.rows.map(|r| {
                let pv: f64 = (0..d.body).map(|b| p[b * d.rows + r] * xdot[b]).sum();
                let qz: f64 = leg
                    .posture
                    .iter()
                    .map(|&c| qm[c * d.rows + r] * eta_dot[c])
                    .sum();
                pv - qz
            });
            z[leg.steer] += leg.sign * k_steer * awr_core::kernels::steering_error(t[0], t[1]);
        }
        Ok(())
    }
}
