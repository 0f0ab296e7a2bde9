//! Path tracking that respects the robot's type. A robot whose fixed wheels restrict the
//! chassis twist (a differential drive, a skid-steer, a car's rear axle) can only move its
//! *tracking point* along its heading: the point of the chassis on the fixed wheels' common
//! axle (the foot of the perpendicular from the chassis origin), where the restriction reads
//! "no lateral velocity". [`TrackingFrame::of`] derives that point and heading from the
//! constraints themselves — the restriction `(I − Q_g Q_g⁺) P_g Ẋ = 0` of every group without
//! steering joints — and [`TrackingFrame::twist`] is Kanayama's law (Kanayama et al. 1990,
//! "A stable tracking control method for an autonomous mobile robot") at that point, which
//! yields feasible twists only: `v = v_r cos e_θ + k_x e_x`, `ω = ω_r + v_r (k_y e_y +
//! k_θ sin e_θ)`, errors in the tracking frame. Robots without a restriction (Swedish,
//! castor and steered-only bases) take any twist ([`crate::laws::path_following`]).

use awr_core::{ConstraintSystem, ControlError};
use nalgebra::DMatrix;

use crate::laws::{body_from_world, world_from_body, wrap_angle};

/// Where and how a nonholonomic chassis is tracked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingFrame {
    /// The tracking point in the chassis frame (m).
    pub point: [f64; 2],
    /// Its heading (the direction it can move along) relative to the chassis x axis (rad).
    pub alpha: f64,
    /// Rank of the twist restriction: 1 for a differential drive or a car (the chassis
    /// turns about points of one line), 2 for a skid-steer (whose constraints cannot all
    /// hold while it turns: tracked at the least-squares centre of its axles).
    pub rank: usize,
}

/// Kanayama's gains `k_x` (1/s), `k_y` (1/m²), `k_θ` (1/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KanayamaGains {
    /// Along-track gain (1/s).
    pub kx: f64,
    /// Cross-track gain (1/m²).
    pub ky: f64,
    /// Heading gain (1/m).
    pub ktheta: f64,
}

impl KanayamaGains {
    /// Gains that make the linearised cross-track error a critically damped second-order
    /// system of natural frequency `omega` (rad/s) at reference speed `speed` (m/s):
    /// `k_y = (ω/v)²`, `k_θ = 2ω/v`, `k_x = ω`.
    #[must_use]
    pub fn critically_damped(omega: f64, speed: f64) -> KanayamaGains {
        let v = speed.abs().max(1e-3);
        KanayamaGains {
            kx: omega,
            ky: (omega / v) * (omega / v),
            ktheta: 2.0 * omega / v,
        }
    }
}

/// `p` (chassis frame) in world axes for a chassis at heading `psi`.
fn rotated(psi: f64, p: [f64; 2]) -> (f64, f64) {
    let [x, y, _] = world_from_body(psi, [p[0], p[1], 0.0]);
    (x, y)
}

/// Pose `[x, y, ψ]` of a frame at `p`, heading `alpha` in a chassis at `pose`.
fn compose(pose: [f64; 3], p: [f64; 2], alpha: f64) -> [f64; 3] {
    let (x, y) = rotated(pose[2], p);
    [pose[0] + x, pose[1] + y, pose[2] + alpha]
}

impl TrackingFrame {
    /// The tracking frame of a planar robot at joint values `q`, or `None` when nothing
    /// restricts its twist (it can take any twist) — or the robot is spatial.
    pub fn of(
        sys: &dyn ConstraintSystem,
        q: &[f64],
    ) -> Result<Option<TrackingFrame>, ControlError> {
        if !sys.planar() {
            return Ok(None);
        }
        let d = sys.dims();
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        sys.eval_into(q, &[], &mut p, &mut qm)?;
        let p = DMatrix::from_vec(d.rows, d.body, p);
        let qm = DMatrix::from_vec(d.rows, d.joints, qm);
        let st = sys.structure();
        let mut restriction: Vec<DMatrix<f64>> = Vec::new();
        for g in st.groups() {
            if g.cols.iter().any(|&c| st.is_steering(c)) {
                continue;
            }
            let qg = DMatrix::from_fn(g.rows.len(), g.cols.len(), |i, j| {
                qm[(g.rows[i], g.cols[j])]
            });
            let pg = DMatrix::from_fn(g.rows.len(), d.body, |i, j| p[(g.rows[i], j)]);
            let scale = qg.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
            let pinv = qg
                .clone()
                .pseudo_inverse(1e-9 * scale)
                .unwrap_or_else(|_| DMatrix::zeros(g.cols.len(), g.rows.len()));
            let proj = DMatrix::identity(g.rows.len(), g.rows.len()) - &qg * pinv;
            restriction.push(proj * pg);
        }
        let rows: usize = restriction.iter().map(|m| m.nrows()).sum();
        if rows == 0 {
            return Ok(None);
        }
        let mut c = DMatrix::zeros(rows, d.body);
        let mut r0 = 0;
        for m in &restriction {
            c.view_mut((r0, 0), (m.nrows(), d.body)).copy_from(m);
            r0 += m.nrows();
        }
        let svd = c.svd(false, true);
        let smax = svd.singular_values.iter().fold(0.0f64, |m, x| m.max(*x));
        if smax <= 1e-12 {
            return Ok(None);
        }
        let rank = svd
            .singular_values
            .iter()
            .filter(|&&s| s > 1e-9 * smax)
            .count();
        let Some(vt) = svd.v_t else { return Ok(None) };
        // The most restricted twist direction: `c1 vx + c2 vy + c3 ω = 0`.
        let imax = (0..svd.singular_values.len())
            .max_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
            .unwrap_or(0);
        let (mut c1, mut c2, mut c3) = (vt[(imax, 0)], vt[(imax, 1)], vt[(imax, 2)]);
        let n = (c1 * c1 + c2 * c2).sqrt();
        if n < 1e-9 {
            // The restriction forbids turning only: nothing to track with a point.
            return Ok(None);
        }
        (c1, c2, c3) = (c1 / n, c2 / n, c3 / n);
        // Heading f = (c2, −c1), chosen forward-ish (positive x, else positive y).
        let mut f = [c2, -c1];
        if f[0] < -1e-12 || (f[0].abs() <= 1e-12 && f[1] < 0.0) {
            f = [-f[0], -f[1]];
            c3 = -c3;
        }
        Ok(Some(TrackingFrame {
            point: [c3 * f[0], c3 * f[1]],
            alpha: f[1].atan2(f[0]),
            rank,
        }))
    }

    /// The tracking frame's pose for a chassis pose.
    #[must_use]
    pub fn pose_of(&self, chassis: [f64; 3]) -> [f64; 3] {
        compose(chassis, self.point, self.alpha)
    }

    /// The chassis pose and world velocity `[ẋ, ẏ, ψ̇]` whose tracking frame has pose
    /// `frame` and speed `speed` along its heading, turning at `omega` (a feasible
    /// reference from a path of the tracking point).
    #[must_use]
    pub fn chassis_reference(
        &self,
        frame: [f64; 3],
        speed: f64,
        omega: f64,
    ) -> ([f64; 3], [f64; 3]) {
        let psi = frame[2] - self.alpha;
        let (px, py) = rotated(psi, self.point);
        let pose = [frame[0] - px, frame[1] - py, psi];
        let (sf, cf) = frame[2].sin_cos();
        // ṗ_chassis = ṗ_frame − ω × (R p).
        let vel = [speed * cf + omega * py, speed * sf - omega * px, omega];
        (pose, vel)
    }

    /// Kanayama's law at the tracking point: the chassis body twist `[vx, vy, ω]` (feasible
    /// for this robot) that drives the chassis at `pose` onto the reference chassis pose
    /// `reference` moving at world velocity `reference_rate`.
    #[must_use]
    pub fn twist(
        &self,
        gains: KanayamaGains,
        pose: [f64; 3],
        reference: [f64; 3],
        reference_rate: [f64; 3],
    ) -> [f64; 3] {
        let t = self.pose_of(pose);
        let tr = self.pose_of(reference);
        // The reference frame's world velocity: ṗ_r + ψ̇_r × (R(ψ_r) p).
        let (px, py) = rotated(reference[2], self.point);
        let w_r = reference_rate[2];
        let vel = [reference_rate[0] - w_r * py, reference_rate[1] + w_r * px];
        let (sr, cr) = tr[2].sin_cos();
        let v_r = vel[0] * cr + vel[1] * sr;
        let e = body_from_world(t[2], [tr[0] - t[0], tr[1] - t[1], 0.0]);
        let e_theta = wrap_angle(tr[2] - t[2]);
        let v = v_r * e_theta.cos() + gains.kx * e[0];
        let w = w_r + v_r * (gains.ky * e[1] + gains.ktheta * e_theta.sin());
        // The chassis twist whose tracking point moves at v along its heading: v_o =
        // R(α)(v, 0) − ω × p.
        let (sa, ca) = self.alpha.sin_cos();
        [v * ca + w * self.point[1], v * sa - w * self.point[0], w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn feasible_reference_round_trips() {
        let f = TrackingFrame {
            point: [-0.2, 0.05],
            alpha: 0.0,
            rank: 1,
        };
        let (pose, vel) = f.chassis_reference([1.0, 2.0, 0.3], 0.5, 0.4);
        let back = f.pose_of(pose);
        assert!((back[0] - 1.0).abs() < 1e-12 && (back[1] - 2.0).abs() < 1e-12);
        assert!((back[2] - 0.3).abs() < 1e-12);
        // On the reference, the law returns the reference twist, and its tracking point
        // has no lateral velocity.
        let tw = f.twist(KanayamaGains::critically_damped(3.0, 0.5), pose, pose, vel);
        let lateral = tw[1] + tw[2] * f.point[0];
        assert!(lateral.abs() < 1e-12, "{tw:?}");
        let along = tw[0] - tw[2] * f.point[1];
        assert!(
            (along - 0.5).abs() < 1e-12 && (tw[2] - 0.4).abs() < 1e-12,
            "{tw:?}"
        );
    }
}
