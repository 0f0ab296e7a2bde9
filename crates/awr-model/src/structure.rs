//! Structure of a robot: numeric frames at the reference configuration, the joint tree,
//! branches (root → wheel paths), and the checks both loaders share.

use crate::error::Sink;
use crate::{
    ANGLE_TOL, Branch, CONTACT_TOL, Elementary, Geometry, Joint, JointKind, Link, MAX_CHAIN_DEPTH,
    Param, PassiveContact, Robot, SourceFormat, Wheel,
};

/// A rigid frame: rotation (rows) and position, numeric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Rotation matrix, `r[i][j]` row i column j.
    pub r: [[f64; 3]; 3],
    /// Position.
    pub p: [f64; 3],
}

impl Frame {
    /// The identity frame.
    pub const IDENTITY: Frame = Frame {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0; 3],
    };
    /// Composition `self · other`.
    pub fn then(&self, o: &Frame) -> Frame {
        let r = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| self.r[i][k] * o.r[k][j]).sum())
        });
        let p = self.point(o.p);
        Frame { r, p }
    }
    /// Rotate a vector by this frame's rotation.
    pub fn rotate(&self, v: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| (0..3).map(|k| self.r[i][k] * v[k]).sum())
    }
    /// Map a point of this frame into the parent frame.
    pub fn point(&self, v: [f64; 3]) -> [f64; 3] {
        let r = self.rotate(v);
        std::array::from_fn(|i| r[i] + self.p[i])
    }
    /// Rotation about a unit axis (Rodrigues).
    pub fn rotation(axis: [f64; 3], angle: f64) -> Frame {
        let (s, c) = angle.sin_cos();
        let [x, y, z] = axis;
        let t = 1.0 - c;
        Frame {
            r: [
                [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
                [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
                [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
            ],
            p: [0.0; 3],
        }
    }
    /// Translation.
    pub fn translation(p: [f64; 3]) -> Frame {
        Frame {
            p,
            ..Frame::IDENTITY
        }
    }
    /// URDF `xyz` + `rpy`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Frame {
        Frame::translation(xyz)
            .then(&Frame::rotation([0.0, 0.0, 1.0], rpy[2]))
            .then(&Frame::rotation([0.0, 1.0, 0.0], rpy[1]))
            .then(&Frame::rotation([1.0, 0.0, 0.0], rpy[0]))
    }
}

/// Angle between two directions in degrees (for messages).
pub fn axis_angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d: f64 = (0..3).map(|i| a[i] * b[i]).sum();
    let na = norm(a);
    let nb = norm(b);
    (d / (na * nb)).clamp(-1.0, 1.0).acos().to_degrees()
}

pub(crate) fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Numeric frame of a product of elementary transforms (a joint's `origin` or `post`), with
/// `value` giving each scalar (e.g. [`Robot::value`]).
pub fn elementary_frame_of(elems: &[Elementary], value: &dyn Fn(&crate::Value) -> f64) -> Frame {
    elementary_frame(elems, value)
}

/// Numeric frame of a product of elementary transforms with parameter defaults.
pub(crate) fn elementary_frame(
    elems: &[Elementary],
    value: &dyn Fn(&crate::Value) -> f64,
) -> Frame {
    let mut f = Frame::IDENTITY;
    for e in elems {
        let g = match e {
            Elementary::Translate(v) => {
                Frame::translation([value(&v[0]), value(&v[1]), value(&v[2])])
            }
            Elementary::RotX(a) => Frame::rotation([1.0, 0.0, 0.0], value(a)),
            Elementary::RotY(a) => Frame::rotation([0.0, 1.0, 0.0], value(a)),
            Elementary::RotZ(a) => Frame::rotation([0.0, 0.0, 1.0], value(a)),
        };
        f = f.then(&g);
    }
    f
}

impl Robot {
    /// Frames of the chassis → joint "motion frame" (after `origin`, before the motion) for
    /// every joint at joint values `q` (by joint index; missing = 0), and the child-link frames.
    /// Returns `(motion_frames, link_frames)`, both in the chassis frame.
    pub fn frames(&self, q: &dyn Fn(usize) -> f64) -> (Vec<Frame>, Vec<Frame>) {
        let value = |v: &crate::Value| self.value(v);
        let mut link_frames = vec![Frame::IDENTITY; self.links.len()];
        let mut motion = vec![Frame::IDENTITY; self.joints.len()];
        let mut done = vec![false; self.links.len()];
        done[self.chassis] = true;
        // Joints are a tree rooted at the chassis; relax until all children are placed.
        let mut progress = true;
        while progress {
            progress = false;
            for (i, j) in self.joints.iter().enumerate() {
                if done[j.parent] && !done[j.child] {
                    let m = link_frames[j.parent].then(&elementary_frame(&j.origin, &value));
                    let moved = match j.kind {
                        JointKind::Prismatic => {
                            let a = j.axis;
                            let d = q(i);
                            m.then(&Frame::translation([a[0] * d, a[1] * d, a[2] * d]))
                        }
                        k if k.is_rotational() => m.then(&Frame::rotation(j.axis, q(i))),
                        _ => m,
                    };
                    motion[i] = m;
                    link_frames[j.child] = moved.then(&elementary_frame(&j.post, &value));
                    done[j.child] = true;
                    progress = true;
                }
            }
        }
        (motion, link_frames)
    }

    /// The joint axis in the chassis frame at the reference configuration.
    pub fn reference_axis(&self, joint: usize) -> [f64; 3] {
        let (motion, _) = self.frames(&|_| 0.0);
        motion[joint].rotate(self.joints[joint].axis)
    }
}

pub(crate) fn is_planar(robot: &Robot) -> bool {
    let (motion, _) = robot.frames(&|_| 0.0);
    let tol = ANGLE_TOL.sin();
    let z = [0.0, 0.0, 1.0];
    for b in &robot.branches {
        let wheel_joint = robot.wheels[b.wheel].joint;
        for &j in &b.joints {
            let joint = &robot.joints[j];
            let a = motion[j].rotate(joint.axis);
            let vertical = 1.0 - dot(a, z).abs() < 1.0 - ANGLE_TOL.cos() + 1e-15;
            let horizontal = dot(a, z).abs() < tol;
            if j == wheel_joint {
                if !horizontal {
                    return false;
                }
            } else if joint.kind.is_rotational() {
                if !vertical {
                    return false;
                }
            } else if joint.kind == JointKind::Prismatic && !(vertical || horizontal) {
                return false;
            }
        }
    }
    true
}

/// What a loader hands over before branches are computed.
pub(crate) struct Draft {
    pub name: String,
    pub file: String,
    pub format: SourceFormat,
    pub params: Vec<Param>,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
    pub wheels: Vec<Wheel>,
    pub posture_joints: Vec<usize>,
    /// Line of each link element, when known.
    pub link_lines: Vec<Option<usize>>,
    /// Branch names by wheel joint (YAML); others are named after their wheel joint.
    pub branch_names: Vec<(usize, String)>,
}

/// Find the root, check the tree, compute branches, check wheels; collect all errors.
pub(crate) fn assemble(draft: Draft, sink: &mut Sink) -> Option<Robot> {
    let nl = draft.links.len();
    let mut parent_of: Vec<Option<usize>> = vec![None; nl];
    for (i, j) in draft.joints.iter().enumerate() {
        if let Some(prev) = parent_of[j.child] {
            sink.error(
                j.line,
                &format!("link `{}`", draft.links[j.child].name),
                format!(
                    "link has two parents: joint `{}` and joint `{}`",
                    draft.joints[prev].name, j.name
                ),
            );
        } else {
            parent_of[j.child] = Some(i);
        }
    }
    let roots: Vec<usize> = (0..nl).filter(|&l| parent_of[l].is_none()).collect();
    let chassis = match roots.as_slice() {
        [r] => *r,
        [] => {
            sink.error(None, "robot", "no root link: the joints form a cycle");
            return None;
        }
        many => {
            let names: Vec<String> = many
                .iter()
                .map(|&l| format!("`{}`", draft.links[l].name))
                .collect();
            sink.error_help(
                many.get(1).and_then(|&l| draft.link_lines[l]),
                "robot",
                format!("more than one root link: {}", names.join(", ")),
                "every link but the chassis must be the child of exactly one joint",
            );
            return None;
        }
    };
    // Path from each link up to the root, with cycle and depth guard.
    let mut branches = Vec::new();
    let mut wheels = draft.wheels;
    wheels.sort_by_key(|w| w.joint);
    for (wi, w) in wheels.iter().enumerate() {
        let mut chain = Vec::new();
        let mut link = draft.joints[w.joint].child;
        let mut ok = true;
        while let Some(j) = parent_of[link] {
            chain.push(j);
            if chain.len() > MAX_CHAIN_DEPTH {
                sink.error(
                    draft.joints[w.joint].line,
                    &format!("joint `{}`", draft.joints[w.joint].name),
                    format!(
                        "the chain from the chassis to this wheel is deeper than {MAX_CHAIN_DEPTH} joints (or loops)"
                    ),
                );
                ok = false;
                break;
            }
            link = draft.joints[j].parent;
        }
        if !ok {
            continue;
        }
        if link != chassis {
            // Unreachable with a single root, kept as a guard.
            sink.error(None, "robot", "wheel not connected to the chassis");
            continue;
        }
        chain.reverse();
        for &j in &chain {
            let jt = &draft.joints[j];
            if matches!(jt.kind, JointKind::Floating | JointKind::Planar) {
                sink.error_help(
                    jt.line,
                    &format!("joint `{}`", jt.name),
                    format!(
                        "{} joint inside the branch of wheel joint `{}`",
                        jt.kind.as_str(),
                        draft.joints[w.joint].name
                    ),
                    "a branch may hold revolute, continuous, prismatic and fixed joints only",
                );
            }
        }
        let name = draft
            .branch_names
            .iter()
            .find(|(j, _)| *j == w.joint)
            .map_or_else(|| draft.joints[w.joint].name.clone(), |(_, n)| n.clone());
        branches.push(Branch {
            name,
            joints: chain,
            wheel: wi,
        });
    }
    // Only when nothing more specific (a mesh wheel, an off-axle disk) was said already.
    if wheels.is_empty() && !sink.has_errors() {
        sink.error_help(
            None,
            "robot",
            "no wheel found",
            "a wheel is the child link of a continuous or revolute joint with a cylinder (or sphere) \
             collision or visual along the joint axis; give mesh wheels a radius with --wheel JOINT=RADIUS \
             or an overlay file (see docs/yaml-format.md)",
        );
    }
    let robot = Robot {
        name: draft.name,
        file: draft.file,
        format: draft.format,
        params: draft.params,
        links: draft.links,
        chassis,
        joints: draft.joints,
        wheels,
        branches,
        posture_joints: draft.posture_joints,
        passive_contacts: Vec::new(),
        warnings: Vec::new(),
    };
    check_wheels(&robot, sink);
    crate::physical::check_inertials(&robot.links, &draft.link_lines, sink);
    let mut robot = robot;
    robot.passive_contacts = passive_contacts(&robot, &parent_of);
    Some(robot)
}

/// Lowest point (chassis z) of the wheels at the reference pose.
fn ground_z(robot: &Robot, motion: &[Frame]) -> Option<f64> {
    robot
        .wheels
        .iter()
        .map(|w| {
            let f = &motion[w.joint];
            let a = f.rotate(robot.joints[w.joint].axis);
            let c = f.point(robot.joints[w.joint].axis.map(|x| x * w.axle_offset));
            c[2] - robot.value(&w.radius) * (1.0 - a[2] * a[2]).max(0.0).sqrt()
        })
        .reduce(f64::min)
}

/// Sphere and cylinder shapes on links attached by fixed joints whose lowest point is on
/// the wheels' ground plane at the reference pose.
fn passive_contacts(robot: &Robot, parent_of: &[Option<usize>]) -> Vec<PassiveContact> {
    let (motion, links) = robot.frames(&|_| 0.0);
    let Some(ground) = ground_z(robot, &motion) else {
        return Vec::new();
    };
    if !ground.is_finite() {
        return Vec::new();
    }
    let wheel_links: Vec<usize> = robot
        .wheels
        .iter()
        .map(|w| robot.joints[w.joint].child)
        .collect();
    let mut out = Vec::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        if j.kind != JointKind::Fixed || wheel_links.contains(&j.child) {
            continue;
        }
        let link = &robot.links[j.child];
        let shapes = if link.collision.is_empty() {
            &link.visual
        } else {
            &link.collision
        };
        let frame = &links[j.child];
        let best = shapes
            .iter()
            .filter_map(|s| {
                let c = frame.point(s.xyz);
                let below = match s.geometry {
                    Geometry::Sphere { radius } => radius,
                    Geometry::Cylinder { radius, length } => {
                        let u = frame
                            .then(&Frame::from_xyz_rpy([0.0; 3], s.rpy))
                            .rotate([0.0, 0.0, 1.0]);
                        radius * (1.0 - u[2] * u[2]).max(0.0).sqrt() + 0.5 * length * u[2].abs()
                    }
                    _ => return None,
                };
                let low = c[2] - below;
                ((low - ground).abs() <= CONTACT_TOL && below > 0.0).then_some((
                    s.xyz,
                    [c[0], c[1], low],
                    below,
                ))
            })
            .min_by(|a, b| a.1[2].total_cmp(&b.1[2]));
        let Some((center, point, radius)) = best else {
            continue;
        };
        // The chain from the chassis down to this joint.
        let mut joints = vec![ji];
        let mut l = j.parent;
        while let Some(p) = parent_of[l] {
            if joints.len() > robot.joints.len() {
                break;
            }
            joints.push(p);
            l = robot.joints[p].parent;
        }
        joints.reverse();
        out.push(PassiveContact {
            link: j.child,
            joints,
            center,
            point,
            radius,
            line: j.line,
        });
    }
    out
}

fn check_wheels(robot: &Robot, sink: &mut Sink) {
    let (motion, _) = robot.frames(&|_| 0.0);
    // A rotating joint on the wheel's own axle line moves the wheel exactly as the spin
    // does: its column of Q equals the wheel's (up to sign), and it adds no mobility.
    for b in &robot.branches {
        let w = robot.wheels[b.wheel].joint;
        let aw = motion[w].rotate(robot.joints[w].axis);
        let pw = motion[w].p;
        for &j in &b.joints {
            let jt = &robot.joints[j];
            if j == w || !jt.kind.is_rotational() {
                continue;
            }
            let a = motion[j].rotate(jt.axis);
            let d: [f64; 3] = std::array::from_fn(|i| motion[j].p[i] - pw[i]);
            let along = dot(d, aw);
            let off = crate::structure::norm(std::array::from_fn(|i| d[i] - along * aw[i]));
            if dot(a, aw).abs() > ANGLE_TOL.cos() && off <= crate::LENGTH_TOL {
                sink.warn(
                    jt.line,
                    &format!("joint `{}`", jt.name),
                    format!(
                        "turns about the axle of wheel joint `{}` (same line at the reference pose): the two have identical columns of Q, so this joint adds nothing the wheel spin does not",
                        robot.joints[w].name
                    ),
                );
            }
        }
    }
    for w in &robot.wheels {
        let j = &robot.joints[w.joint];
        let el = format!("joint `{}`", j.name);
        let r = robot.value(&w.radius);
        if !(r.is_finite() && r > 0.0) {
            sink.error(
                j.line,
                &el,
                format!("wheel radius must be a positive finite number, got {r}"),
            );
        } else if r > crate::LARGE_WHEEL_RADIUS {
            sink.warn(
                j.line,
                &el,
                format!(
                    "wheel radius {r} m ({}): is the file in millimetres? Lengths are metres, and no wheel is larger than {} m",
                    w.radius_source,
                    crate::LARGE_WHEEL_RADIUS
                ),
            );
        }
        if let crate::WheelKind::Swedish { roller } = &w.kind
            && let Some(why) = crate::roller_problem(robot.value(roller))
        {
            sink.error(j.line, &el, why);
        }
        if !j.kind.is_rotational() {
            sink.error(
                j.line,
                &el,
                format!(
                    "a wheel joint must be continuous or revolute, not {}",
                    j.kind.as_str()
                ),
            );
        }
        let a = motion[w.joint].rotate(j.axis);
        if dot(a, [0.0, 0.0, 1.0]).abs() > ANGLE_TOL.cos() {
            sink.error_help(
                j.line,
                &el,
                "the wheel axle is parallel to the ground normal (a disk lying flat cannot roll)",
                "check the joint's axis and origin rpy",
            );
        }
    }
}
