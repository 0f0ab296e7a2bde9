//! Performance indices in the redundant (posture) directions, each with its analytic
//! gradient with respect to the posture joints: the stability margin of the support polygon
//! for the centre of mass with a payload and the chassis acceleration's tipping shift, the
//! distance from the joint limits, and the footprint width across the direction of travel.
//!
//! Positions come from `awr_model` frames; their derivatives from the joints' unit twists:
//! a point `p` carried by a revolute joint with axis `ω` through `o` moves at `ω × (p − o)`
//! per radian, by a prismatic one at its axis per metre. Scheme II follows such an index
//! by taking `Z = k ∇index` on the posture joints (an index to raise) — see
//! [`IndexFollow`].

use awr_model::Robot;
use awr_model::geometry::{by_joint, contact_points, convex_hull, leg_ends};

/// Standard gravity (m/s²): the tipping shift of the centre of mass is `h · a / g`.
pub const G: f64 = 9.80665;

/// A robot's posture joints and what the indices need of its kinematics.
#[derive(Debug, Clone)]
pub struct Kinematics<'a> {
    robot: &'a Robot,
    /// Assembled joint order (the controller's columns).
    pub assembled: Vec<usize>,
    /// Posture joints as columns of the assembled order.
    pub posture: Vec<usize>,
    /// Per link, the joints from the chassis to it.
    link_ancestors: Vec<Vec<usize>>,
    /// Per branch, the joint whose origin is the leg end, and the joints before it.
    leg_end_joint: Vec<Option<usize>>,
    /// Per branch, the horizontal distance from the leg end to the wheel's contact point
    /// (the same at every steering angle).
    pub reach: Vec<f64>,
}

/// Positions the indices read at one configuration, with their posture Jacobians.
#[derive(Debug, Clone)]
pub struct PostureState {
    /// Leg ends (x, y, chassis frame; m), one per branch.
    pub leg_ends: Vec<[f64; 2]>,
    /// Their derivatives: `leg_end_jac[b][i]` = ∂(x, y)/∂η_i.
    pub leg_end_jac: Vec<Vec<[f64; 2]>>,
    /// Mass (kg) of the robot (0 without inertials).
    pub mass: f64,
    /// Centre of mass (x, y, chassis frame; m); the origin without inertials.
    pub com: [f64; 2],
    /// ∂com/∂η_i.
    pub com_jac: Vec<[f64; 2]>,
}

/// A load on the chassis and its motion, at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Payload mass (kg).
    pub mass: f64,
    /// Payload position (x, y, chassis frame; m).
    pub offset: [f64; 2],
    /// Chassis acceleration (x, y, chassis frame; m/s²).
    pub accel: [f64; 2],
    /// Height of the centre of mass above the ground (m): the tipping shift is `h · a / g`
    /// against the acceleration.
    pub height: f64,
}

impl Load {
    /// No payload, no acceleration.
    pub const NONE: Load = Load {
        mass: 0.0,
        offset: [0.0; 2],
        accel: [0.0; 2],
        height: 0.0,
    };
}

/// An index value and its gradient with respect to the posture joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Indexed {
    /// The value.
    pub value: f64,
    /// ∂value/∂η_i, one per posture joint.
    pub gradient: Vec<f64>,
}

fn cross_z(w: [f64; 3], r: [f64; 3]) -> [f64; 2] {
    // (w × r) in x, y
    [w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2]]
}

impl<'a> Kinematics<'a> {
    /// The kinematics of `robot`; `None` if it has no posture joints (nothing to plan).
    pub fn new(robot: &'a Robot) -> Option<Kinematics<'a>> {
        let assembled = robot.assembled_joints();
        let posture: Vec<usize> = robot
            .posture_joints
            .iter()
            .filter_map(|j| assembled.iter().position(|a| a == j))
            .collect();
        if posture.is_empty() {
            return None;
        }
        let link_ancestors = (0..robot.links.len())
            .map(|l| {
                let mut chain = Vec::new();
                let mut link = l;
                while let Some(j) = robot.joints.iter().position(|j| j.child == link) {
                    chain.push(j);
                    link = robot.joints[j].parent;
                    if chain.len() > robot.joints.len() {
                        break;
                    }
                }
                chain
            })
            .collect();
        let leg_end_joint = robot
            .branches
            .iter()
            .map(|b| {
                let wheel = robot.wheels[b.wheel].joint;
                b.joints
                    .iter()
                    .rev()
                    .copied()
                    .find(|&j| j != wheel && robot.joints[j].kind.is_movable())
            })
            .collect();
        let zero = vec![0.0; assembled.len()];
        let ends = leg_ends(robot, &zero);
        let contacts = contact_points(robot, &zero);
        let reach = robot
            .branches
            .iter()
            .zip(&ends)
            .map(|(b, e)| {
                let c = contacts[b.wheel];
                (c[0] - e[0]).hypot(c[1] - e[1])
            })
            .collect();
        Some(Kinematics {
            robot,
            assembled,
            posture,
            link_ancestors,
            leg_end_joint,
            reach,
        })
    }

    /// The robot.
    pub fn robot(&self) -> &'a Robot {
        self.robot
    }

    /// Joint values (assembled order) with the posture joints at `eta` and every other
    /// joint at 0.
    pub fn q_of(&self, eta: &[f64]) -> Vec<f64> {
        let mut q = vec![0.0; self.assembled.len()];
        for (&c, &e) in self.posture.iter().zip(eta) {
            q[c] = e;
        }
        q
    }

    /// Leg ends, centre of mass and their posture Jacobians at joint values `q`
    /// (assembled order).
    pub fn state(&self, q: &[f64]) -> PostureState {
        let r = self.robot;
        let (motion, links) = r.frames(&by_joint(&self.assembled, q));
        let np = self.posture.len();
        // The unit twist of posture joint i applied to a point p (chassis frame).
        let rate = |i: usize, p: [f64; 3]| -> [f64; 2] {
            let j = self.assembled[self.posture[i]];
            let f = &motion[j];
            let a = f.rotate(r.joints[j].axis);
            if r.joints[j].kind.is_rotational() {
                cross_z(a, [p[0] - f.p[0], p[1] - f.p[1], p[2] - f.p[2]])
            } else if r.joints[j].kind == awr_model::JointKind::Prismatic {
                [a[0], a[1]]
            } else {
                [0.0, 0.0]
            }
        };
        let mut ends = Vec::with_capacity(r.branches.len());
        let mut end_jac = Vec::with_capacity(r.branches.len());
        for (b, e) in r.branches.iter().zip(&self.leg_end_joint) {
            let p = match e {
                Some(j) => motion[*j].p,
                None => {
                    let w = &r.wheels[b.wheel];
                    let a = r.joints[w.joint].axis;
                    motion[w.joint].point(a.map(|x| x * w.axle_offset))
                }
            };
            let upto = e.unwrap_or(r.wheels[b.wheel].joint);
            let before: Vec<usize> = b
                .joints
                .iter()
                .copied()
                .take_while(|&j| j != upto)
                .collect();
            ends.push([p[0], p[1]]);
            end_jac.push(
                (0..np)
                    .map(|i| {
                        let j = self.assembled[self.posture[i]];
                        if before.contains(&j) {
                            rate(i, p)
                        } else {
                            [0.0, 0.0]
                        }
                    })
                    .collect(),
            );
        }
        let mut m = 0.0;
        let mut c = [0.0; 2];
        let mut cj = vec![[0.0; 2]; np];
        for (l, (link, f)) in r.links.iter().zip(&links).enumerate() {
            if let Some(inertial) = &link.inertial {
                let p = f.point(inertial.com);
                m += inertial.mass;
                c[0] += inertial.mass * p[0];
                c[1] += inertial.mass * p[1];
                for (i, d) in cj.iter_mut().enumerate() {
                    let j = self.assembled[self.posture[i]];
                    if self.link_ancestors[l].contains(&j) {
                        let v = rate(i, p);
                        d[0] += inertial.mass * v[0];
                        d[1] += inertial.mass * v[1];
                    }
                }
            }
        }
        if m > 0.0 {
            c = c.map(|x| x / m);
            for d in &mut cj {
                *d = d.map(|x| x / m);
            }
        }
        PostureState {
            leg_ends: ends,
            leg_end_jac: end_jac,
            mass: m,
            com: c,
            com_jac: cj,
        }
    }
}

/// The point whose distance to the support polygon's edges is the stability margin: the
/// centre of mass with the payload, shifted by `h · a / g` against the acceleration.
pub fn loaded_com(s: &PostureState, load: &Load) -> ([f64; 2], Vec<[f64; 2]>) {
    let w = com_weight(s, load);
    let jac = s.com_jac.iter().map(|d| [w * d[0], w * d[1]]).collect();
    (loaded_point(s, load), jac)
}

/// The robot's share of the loaded mass.
fn com_weight(s: &PostureState, load: &Load) -> f64 {
    let total = s.mass + load.mass;
    if total > 0.0 { s.mass / total } else { 1.0 }
}

/// [`loaded_com`]'s point alone (no Jacobian: the planner's hot loop).
pub fn loaded_point(s: &PostureState, load: &Load) -> [f64; 2] {
    let w = com_weight(s, load);
    [
        w * s.com[0] + (1.0 - w) * load.offset[0] - load.height * load.accel[0] / G,
        w * s.com[1] + (1.0 - w) * load.offset[1] - load.height * load.accel[1] / G,
    ]
}

/// A support polygon edge: a vertex on it and its inward unit normal.
pub type Edge = ([f64; 2], [f64; 2]);

/// The support polygon's edges as (a vertex, the inward unit normal), counter-clockwise,
/// and the largest castor reach: the margin of a point `c` is `min n·(c − a) − reach`.
pub fn support_edges(k: &Kinematics, s: &PostureState) -> (Vec<Edge>, f64) {
    let hull = convex_hull(&s.leg_ends);
    let reach = k.reach.iter().copied().fold(0.0, f64::max);
    if hull.len() < 3 {
        return (Vec::new(), reach);
    }
    let edges = (0..hull.len())
        .map(|i| {
            let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            (a, [-dy / len, dx / len])
        })
        .collect();
    (edges, reach)
}

/// The margin of `c` from [`support_edges`]' edges (`-∞` without a polygon).
pub fn margin_of(edges: &[Edge], reach: f64, c: [f64; 2]) -> f64 {
    if edges.is_empty() {
        return f64::NEG_INFINITY;
    }
    edges
        .iter()
        .map(|(a, n)| n[0] * (c[0] - a[0]) + n[1] * (c[1] - a[1]))
        .fold(f64::INFINITY, f64::min)
        - reach
}

/// Stability margin (m) and its gradient: the signed distance from the loaded centre of
/// mass ([`loaded_com`]) to the nearest edge of the polygon through the leg ends, less
/// the largest reach from a leg end to its wheel's contact point — the margin at the worst
/// steering angle of every castor, a lower bound of the margin of the contact polygon.
/// Inside a convex polygon the distance to the boundary is the least distance to an edge's
/// line; the gradient is that edge's (the polygon's combinatorics are fixed near `q`).
/// Fewer than three leg ends: `-∞`.
pub fn stability(k: &Kinematics, s: &PostureState, load: &Load) -> Indexed {
    let np = k.posture.len();
    let hull = convex_hull(&s.leg_ends);
    let reach = k.reach.iter().copied().fold(0.0, f64::max);
    if hull.len() < 3 {
        return Indexed {
            value: f64::NEG_INFINITY,
            gradient: vec![0.0; np],
        };
    }
    let index_of = |p: [f64; 2]| {
        s.leg_ends
            .iter()
            .position(|e| (e[0] - p[0]).abs() < 1e-12 && (e[1] - p[1]).abs() < 1e-12)
            .unwrap_or(0)
    };
    let (c, cj) = loaded_com(s, load);
    let mut best = (f64::INFINITY, 0usize);
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = dx.hypot(dy);
        // inward normal of a counter-clockwise edge: (−dy, dx)/len
        let d = (-(dy) * (c[0] - a[0]) + dx * (c[1] - a[1])) / len;
        if d < best.0 {
            best = (d, i);
        }
    }
    let i = best.1;
    let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
    let (ia, ib) = (index_of(a), index_of(b));
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let len = len2.sqrt();
    let cross = -dy * (c[0] - a[0]) + dx * (c[1] - a[1]);
    let gradient = (0..np)
        .map(|j| {
            let (da, db, dc) = (s.leg_end_jac[ia][j], s.leg_end_jac[ib][j], cj[j]);
            let (ddx, ddy) = (db[0] - da[0], db[1] - da[1]);
            let dcross = -ddy * (c[0] - a[0]) - dy * (dc[0] - da[0])
                + ddx * (c[1] - a[1])
                + dx * (dc[1] - da[1]);
            let dlen = (dx * ddx + dy * ddy) / len;
            (dcross * len - cross * dlen) / len2
        })
        .collect();
    Indexed {
        value: best.0 - reach,
        gradient,
    }
}

/// Distance from the joint limits as an index to raise: `−Σ ((η_i − m_i)/h_i)²` over the
/// posture joints with finite limits (`m` the middle, `h` the half range): 0 with every joint
/// in the middle of its range, −1 per joint at a limit. Joints without limits add nothing.
pub fn joint_limits(k: &Kinematics, eta: &[f64]) -> Indexed {
    let r = k.robot;
    let mut value = 0.0;
    let gradient = k
        .posture
        .iter()
        .zip(eta)
        .map(|(&c, &e)| {
            let l = &r.joints[k.assembled[c]].limits;
            if !(l.lower.is_finite() && l.upper.is_finite()) || l.upper <= l.lower {
                return 0.0;
            }
            let (mid, half) = (0.5 * (l.upper + l.lower), 0.5 * (l.upper - l.lower));
            let u = (e - mid) / half;
            value -= u * u;
            -2.0 * u / half
        })
        .collect();
    Indexed { value, gradient }
}

/// Footprint width (m) across the unit direction `across` (chassis frame): the extent of the
/// leg ends, each grown by its wheel's reach, along `across`. The gradient is the two
/// extreme leg ends'.
pub fn footprint_width(k: &Kinematics, s: &PostureState, across: [f64; 2]) -> Indexed {
    let np = k.posture.len();
    let along = |p: [f64; 2]| p[0] * across[0] + p[1] * across[1];
    let (mut hi, mut lo) = ((f64::NEG_INFINITY, 0usize), (f64::INFINITY, 0usize));
    for (b, p) in s.leg_ends.iter().enumerate() {
        let reach = k.reach.get(b).copied().unwrap_or(0.0);
        let x = along(*p);
        if x + reach > hi.0 {
            hi = (x + reach, b);
        }
        if x - reach < lo.0 {
            lo = (x - reach, b);
        }
    }
    if s.leg_ends.is_empty() {
        return Indexed {
            value: 0.0,
            gradient: vec![0.0; np],
        };
    }
    let gradient = (0..np)
        .map(|j| along(s.leg_end_jac[hi.1][j]) - along(s.leg_end_jac[lo.1][j]))
        .collect();
    Indexed {
        value: hi.0 - lo.0,
        gradient,
    }
}

/// Which indices Scheme II follows during a run, as well as its posture reference: each
/// adds `weight · ∇index` to `Z` ([`Follower`]). The weights are awr-sim's scenario key
/// `follow:` ([`awr_sim::Follow`]); a planning scenario has the same key.
pub use awr_sim::Follow as IndexFollow;

/// The indices a run follows, with what their gradients need: the posture kinematics and
/// the constraint model (for [`crate::singular::singularity`]).
pub struct Follower<'a> {
    /// The weights.
    pub follow: IndexFollow,
    /// The robot's posture kinematics.
    pub kinematics: &'a Kinematics<'a>,
    /// The robot's constraint model.
    pub model: &'a dyn awr_core::ConstraintSystem,
}

impl Follower<'_> {
    /// Add `weight · ∇index` of every weighted index to `z` (one entry per joint,
    /// assembled order) at joint values `q`: the joint-limit and stability indices on the
    /// posture joints, the singularity index on every joint.
    pub fn add_to(&self, q: &[f64], load: &Load, z: &mut [f64]) {
        let (f, k) = (&self.follow, self.kinematics);
        if f.joint_limits != 0.0 {
            let eta: Vec<f64> = k.posture.iter().map(|&c| q[c]).collect();
            let g = joint_limits(k, &eta).gradient;
            for (&c, d) in k.posture.iter().zip(g) {
                z[c] += f.joint_limits * d;
            }
        }
        if f.stability != 0.0 {
            let s = k.state(q);
            let g = stability(k, &s, load).gradient;
            for (&c, d) in k.posture.iter().zip(g) {
                z[c] += f.stability * d;
            }
        }
        if f.singularity != 0.0
            && let Ok(s) = crate::singular::singularity(self.model, q)
        {
            for (zc, d) in z.iter_mut().zip(s.gradient) {
                *zc += f.singularity * d;
            }
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn roamer() -> Robot {
        awr_model::load_yaml_str(
            "robots/roamer.yaml",
            include_str!("../../../robots/roamer.yaml"),
        )
        .unwrap()
    }

    pub(crate) fn quad() -> Robot {
        let o = awr_model::LoadOptions {
            posture_joints: ["hip_f", "hip_l", "hip_b", "hip_r"]
                .map(String::from)
                .to_vec(),
            ..Default::default()
        };
        awr_model::load_urdf_str(
            "robots/quad_roamer.urdf",
            include_str!("../../../robots/quad_roamer.urdf"),
            &o,
        )
        .unwrap()
    }

    /// Central differences of `f` over the posture joints at `eta`.
    fn numeric(k: &Kinematics, eta: &[f64], f: &dyn Fn(&[f64]) -> f64) -> Vec<f64> {
        let h = 1e-6;
        (0..k.posture.len())
            .map(|i| {
                let (mut a, mut b) = (eta.to_vec(), eta.to_vec());
                a[i] += h;
                b[i] -= h;
                (f(&a) - f(&b)) / (2.0 * h)
            })
            .collect()
    }

    const LOAD: Load = Load {
        mass: 4.0,
        offset: [0.05, 0.2],
        accel: [0.4, -0.3],
        height: 0.15,
    };

    fn postures(n: usize) -> Vec<Vec<f64>> {
        let base = [
            0.3, -0.5, 0.9, -0.2, 1.0, 0.2, -0.4, 0.6, -0.9, 0.7, 0.1, 0.45,
        ];
        (0..3)
            .map(|s| (0..n).map(|i| base[(s * n + i) % base.len()]).collect())
            .collect()
    }

    #[test]
    fn gradients_equal_finite_differences() {
        for robot in [roamer(), quad()] {
            let k = Kinematics::new(&robot).unwrap();
            for eta in postures(k.posture.len()) {
                let s = k.state(&k.q_of(&eta));
                let margin = |e: &[f64]| stability(&k, &k.state(&k.q_of(e)), &LOAD).value;
                let got = stability(&k, &s, &LOAD).gradient;
                let want = numeric(&k, &eta, &margin);
                assert!(
                    awr_approx::max_abs_diff(&got, &want) < 1e-6,
                    "{got:?} {want:?}"
                );
                let width = |e: &[f64]| footprint_width(&k, &k.state(&k.q_of(e)), [0.0, 1.0]).value;
                let got = footprint_width(&k, &s, [0.0, 1.0]).gradient;
                let want = numeric(&k, &eta, &width);
                assert!(
                    awr_approx::max_abs_diff(&got, &want) < 1e-6,
                    "{got:?} {want:?}"
                );
                let limits = |e: &[f64]| joint_limits(&k, e).value;
                let got = joint_limits(&k, &eta).gradient;
                let want = numeric(&k, &eta, &limits);
                assert!(
                    awr_approx::max_abs_diff(&got, &want) < 1e-6,
                    "{got:?} {want:?}"
                );
                for axis in 0..2 {
                    let com = |e: &[f64]| loaded_com(&k.state(&k.q_of(e)), &LOAD).0[axis];
                    let got: Vec<f64> = loaded_com(&s, &LOAD).1.iter().map(|d| d[axis]).collect();
                    let want = numeric(&k, &eta, &com);
                    assert!(
                        awr_approx::max_abs_diff(&got, &want) < 1e-6,
                        "{got:?} {want:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_roamers_nominal_margin_is_its_triangles_inradius_less_the_trail() {
        // Hips at 0: leg ends on a circle of 0.5 m, an equilateral triangle (inradius
        // 0.25 m); the COM at the centre; the castor trail 0.05 m.
        let robot = roamer();
        let k = Kinematics::new(&robot).unwrap();
        let s = k.state(&k.q_of(&[0.0; 3]));
        let m = stability(&k, &s, &Load::NONE).value;
        assert!((m - 0.2).abs() < 1e-9, "{m}");
        // a payload to one side lowers it; the acceleration's tipping shift too
        let side = Load {
            mass: 4.0,
            offset: [0.0, 0.2],
            ..Load::NONE
        };
        assert!(stability(&k, &s, &side).value < m - 0.01);
        let braking = Load {
            accel: [-3.0, 0.0],
            height: 0.3,
            ..Load::NONE
        };
        assert!(stability(&k, &s, &braking).value < m - 0.01);
        // legs swept back: narrower, less margin
        let compact = k.state(&k.q_of(&[0.0, 1.0, -1.0]));
        assert!(stability(&k, &compact, &Load::NONE).value < m);
        assert!(
            footprint_width(&k, &compact, [0.0, 1.0]).value
                < footprint_width(&k, &s, [0.0, 1.0]).value
        );
    }

    #[test]
    fn following_the_joint_limit_index_moves_towards_the_middle() {
        let robot = roamer();
        let k = Kinematics::new(&robot).unwrap();
        let model = awr_kin::NumericModel::new(&robot);
        let eta = [2.0, -1.5, 0.0];
        let q = k.q_of(&eta);
        let z_of = |follow: IndexFollow, q: &[f64]| {
            let mut z = vec![0.0; q.len()];
            Follower {
                follow,
                kinematics: &k,
                model: &model,
            }
            .add_to(q, &Load::NONE, &mut z);
            z
        };
        let limits = IndexFollow {
            joint_limits: 1.0,
            ..Default::default()
        };
        let z = z_of(limits, &q);
        let zc: Vec<f64> = k.posture.iter().map(|&c| z[c]).collect();
        assert!(zc[0] < 0.0 && zc[1] > 0.0 && zc[2] == 0.0, "{zc:?}");
        assert_eq!(joint_limits(&k, &[0.0; 3]).value, 0.0);
        // the singularity index acts on the joints whose Q it changes: the castors
        let mut q = q;
        for (c, v) in q.iter_mut().enumerate() {
            if !k.posture.contains(&c) {
                *v = 0.3 + 0.1 * c as f64;
            }
        }
        let singularity = IndexFollow {
            singularity: 1.0,
            ..Default::default()
        };
        let z = z_of(singularity, &q);
        let want = crate::singular::singularity(&model, &q).unwrap().gradient;
        assert_eq!(z, want);
        assert!(z.iter().any(|g| g.abs() > 1e-3), "{z:?}");
    }

    #[test]
    fn a_robot_without_posture_joints_has_nothing_to_plan() {
        let robot = awr_model::load_yaml_str(
            "robots/swerve.yaml",
            include_str!("../../../robots/swerve.yaml"),
        )
        .unwrap();
        assert!(Kinematics::new(&robot).is_none());
    }
}
