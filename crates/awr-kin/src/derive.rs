//! The twist-based derivation of one branch (paper Eq. 1–12), generic over the scalar:
//! transforms along the chain, the contact frame with contact angle γ (Eq. 1), joint unit
//! twists in their own frames (Eq. 4–6), adjoints into the contact frame (Eq. 8–10), and
//! the rolling condition `Sᵀ ᶜ[ᶠV_C] = 0` (Eq. 11) split into `P_i V_B = Q_i q̇_i` (Eq. 12,
//! the sign of docs/conventions.md: `P = Sᵀ·ᶜAd_B`, `Q = −Sᵀ B`).

use crate::scalar::Scalar;
use crate::transform::{Transform, V3, cross};
use awr_model::geometry::reference_down;
use awr_model::{Branch, Elementary, JointKind, Robot, Value};

/// Where the derivation takes its variables from.
pub struct Inputs<'a, S> {
    /// Joint coordinate by joint index.
    pub q: &'a dyn Fn(usize) -> S,
    /// Contact angle by wheel index.
    pub gamma: &'a dyn Fn(usize) -> S,
    /// A description value (number or named parameter).
    pub value: &'a dyn Fn(&Value) -> S,
    /// Per wheel, the reference "down" direction ([`awr_model::geometry::reference_downs`]): computed once per
    /// model, not per branch and evaluation (it needs the whole robot's frames).
    pub down: &'a [[f64; 3]],
}

/// One branch's matrices in the full spatial form: 3 rows (`c_x, c_y, c_z`).
#[derive(Debug, Clone)]
pub struct BranchMatrices<S> {
    /// `P_i` (3×6), columns `[vx, vy, vz, wx, wy, wz]`.
    pub p: [[S; 6]; 3],
    /// `Q_i` (3×m), columns the branch's movable joints in chain order.
    pub q: Vec<[S; 3]>,
    /// Contact point in the chassis frame.
    pub contact: V3<S>,
}

fn elementary<S: Scalar>(e: &Elementary, value: &dyn Fn(&Value) -> S) -> Transform<S> {
    match e {
        Elementary::Translate(v) => {
            Transform::translation([value(&v[0]), value(&v[1]), value(&v[2])])
        }
        Elementary::RotX(a) => Transform::rotation([1.0, 0.0, 0.0], &value(a)),
        Elementary::RotY(a) => Transform::rotation([0.0, 1.0, 0.0], &value(a)),
        Elementary::RotZ(a) => Transform::rotation([0.0, 0.0, 1.0], &value(a)),
    }
}

fn product<S: Scalar>(
    start: Transform<S>,
    es: &[Elementary],
    value: &dyn Fn(&Value) -> S,
) -> Transform<S> {
    es.iter().fold(start, |t, e| t.then(&elementary(e, value)))
}

/// The joint's motion `Rot(axis, q)` or `Trans(axis·q)`.
pub(crate) fn motion<S: Scalar>(kind: JointKind, axis: [f64; 3], q: &S) -> Transform<S> {
    match kind {
        JointKind::Prismatic => Transform::translation(axis.map(|a| q.mul(&S::constant(a)))),
        k if k.is_rotational() => Transform::rotation(axis, q),
        _ => Transform::identity(),
    }
}

/// Derive one branch.
pub fn derive_branch<S: Scalar>(
    robot: &Robot,
    branch: &Branch,
    inp: &Inputs<S>,
) -> BranchMatrices<S> {
    let wheel = &robot.wheels[branch.wheel];
    let mut t = Transform::<S>::identity();
    // Frames of each movable joint's motion (origin applied, motion not yet): the joint's
    // unit twist is [0; a] (revolute) or [a; 0] (prismatic) there (Eq. 4–6, Eq. 9).
    let mut joint_frames: Vec<(usize, Transform<S>)> = Vec::new();
    let mut wheel_frame = None;
    for &j in &branch.joints {
        let joint = &robot.joints[j];
        let f = product(t, &joint.origin, inp.value);
        if joint.kind.is_movable() {
            joint_frames.push((j, f.clone()));
        }
        if j == wheel.joint {
            wheel_frame = Some(f.clone());
        }
        t = product(
            f.then(&motion(joint.kind, joint.axis, &(inp.q)(j))),
            &joint.post,
            inp.value,
        );
    }
    let fw = wheel_frame.expect("a branch ends with its wheel joint");
    let a = robot.joints[wheel.joint].axis;
    // Contact point and frame in the wheel joint's frame (Eq. 1): the contact direction is the
    // reference "down" d0 rotated by γ about the axle: d = cos γ d0 + sin γ (a × d0).
    let d0 = inp
        .down
        .get(branch.wheel)
        .copied()
        .unwrap_or_else(|| reference_down(robot, branch.wheel));
    let a_x_d0 = [
        a[1] * d0[2] - a[2] * d0[1],
        a[2] * d0[0] - a[0] * d0[2],
        a[0] * d0[1] - a[1] * d0[0],
    ];
    let g = (inp.gamma)(branch.wheel);
    let (cg, sg) = (g.cos(), g.sin());
    let k = |x: f64| S::constant(x);
    let d: V3<S> = std::array::from_fn(|i| cg.mul(&k(d0[i])).add(&sg.mul(&k(a_x_d0[i]))));
    let r = (inp.value)(&wheel.radius);
    let centre: V3<S> = a.map(|x| k(x * wheel.axle_offset));
    let contact_local: V3<S> = std::array::from_fn(|i| centre[i].add(&r.mul(&d[i])));
    // c_z: contact → centre; c_x = c_z × w_z; c_y = c_z × c_x (paper's definition).
    let cz: V3<S> = d.map(|x| x.neg());
    let wz: V3<S> = a.map(k);
    let cx = cross(&cz, &wz);
    let cy = cross(&cz, &cx);
    let rc = std::array::from_fn(|i| [cx[i].clone(), cy[i].clone(), cz[i].clone()]);
    let w_a_c = Transform {
        r: rc,
        p: contact_local,
    };
    let b_a_c = fw.then(&w_a_c);
    let c_a_b = b_a_c.inverse();
    // P = Sᵀ·ᶜAd_B (Eq. 12)
    let p = c_a_b.adjoint_top();
    // Q column of joint j = −Sᵀ·ᶜAd_{J}·ξ_j
    let q = joint_frames
        .iter()
        .map(|(j, f)| {
            let joint = &robot.joints[*j];
            if *j == wheel.joint && joint.kind.is_rotational() {
                // The wheel's own column in closed form: spinning about the axle a moves
                // the contact point p = a·offset + r d (d ⊥ a, unit) at a × p = r (a × d),
                // which is r c_x, so the column is [−r, 0, 0]. Composing the chain's
                // transforms and their inverse would give the same up to rounding, and turn
                // the file's `0.09` into `0.08999999999999998`.
                return [r.neg(), k(0.0), k(0.0)];
            }
            let ax: V3<S> = joint.axis.map(k);
            let zero = || [k(0.0), k(0.0), k(0.0)];
            let (v, w) = if joint.kind == JointKind::Prismatic {
                (ax, zero())
            } else {
                (zero(), ax)
            };
            let c_a_j = c_a_b.then(f);
            let (cv, _) = c_a_j.adjoint_apply(&v, &w);
            cv.map(|x| x.neg())
        })
        .collect();
    BranchMatrices {
        p,
        q,
        contact: b_a_c.p,
    }
}
