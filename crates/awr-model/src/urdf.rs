//! URDF input: urdf-rs reads the elements, roxmltree supplies line numbers, transmissions
//! and a first structural pass, so that every problem of a file is reported at once.
//!
//! Real-world files carry things urdf-rs does not model (gazebo blocks, transmissions,
//! unexpanded xacro in sensor joints). Attribute values holding `$(…)` or `${…}` are
//! replaced by zeros before urdf-rs sees them; if such an element ends up on a branch the
//! load fails, otherwise it is a warning.

use crate::error::Sink;
use crate::locate::Lines;
use crate::structure::{Draft, Frame, assemble, dot, norm};
use crate::{
    ANGLE_TOL, Elementary, Geometry, Inertial, Joint, JointKind, LENGTH_TOL, Limits, Link,
    LoadErrors, LoadOptions, OriginForm, Robot, Shape, SourceFormat, Value, Wheel,
};
use std::collections::{BTreeMap, BTreeSet};

struct Taint {
    element: String,
    attr: String,
    value: String,
    line: usize,
}

struct Prepass {
    link_lines: BTreeMap<String, usize>,
    joint_lines: BTreeMap<String, usize>,
    /// Joints with no `<axis>` element (URDF default x).
    no_axis: BTreeSet<String>,
    transmission_joints: BTreeSet<String>,
    taints: Vec<Taint>,
    sanitized: String,
}

pub(crate) fn load_urdf_str(
    file: &str,
    text: &str,
    options: &LoadOptions,
) -> Result<Robot, LoadErrors> {
    let mut sink = Sink::new(file);
    if text.len() as u64 > crate::MAX_FILE_BYTES {
        sink.error(
            None,
            "file",
            "file is over the 16 MiB limit for a robot description",
        );
        return Err(sink.finish().unwrap_err());
    }
    let Some(pre) = prepass(text, &mut sink) else {
        return Err(sink.finish().unwrap_err());
    };
    let parsed = match urdf_rs::read_from_string(&pre.sanitized) {
        Ok(r) => r,
        Err(e) => {
            sink.error_help(
                None,
                "robot",
                format!("URDF could not be read: {e}"),
                "check the element named in the message against http://wiki.ros.org/urdf/XML",
            );
            return Err(sink.finish().unwrap_err());
        }
    };
    if sink.has_errors() {
        return Err(sink.finish().unwrap_err());
    }
    let draft = convert(file, &parsed, &pre, options, &mut sink);
    let robot = draft.and_then(|d| assemble(d, &mut sink));
    if let Some(r) = &robot {
        report_taints(r, &pre, &mut sink);
        report_unused_cylinders(r, &pre, &mut sink);
    }
    let warnings = sink.finish()?;
    let mut robot = robot.expect("no errors implies a robot");
    robot.warnings = warnings;
    Ok(robot)
}

fn prepass(text: &str, sink: &mut Sink) -> Option<Prepass> {
    let doc = match roxmltree::Document::parse(text) {
        Ok(d) => d,
        Err(e) => {
            let pos = e.pos();
            sink.error(Some(pos.row as usize), "xml", format!("malformed XML: {e}"));
            return None;
        }
    };
    let lines = Lines::new(text);
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        sink.error(
            Some(lines.line_of(root.range().start)),
            &format!("<{}>", root.tag_name().name()),
            "the root element of a URDF must be <robot>",
        );
        return None;
    }
    let mut pre = Prepass {
        link_lines: BTreeMap::new(),
        joint_lines: BTreeMap::new(),
        no_axis: BTreeSet::new(),
        transmission_joints: BTreeSet::new(),
        taints: Vec::new(),
        sanitized: String::new(),
    };
    // urdf-rs sees only the links and joints, without materials (which it cannot always
    // read and awr does not need), with xacro leftovers zeroed.
    let mut edits: Vec<(std::ops::Range<usize>, &'static str)> = Vec::new();
    let mut kept: Vec<std::ops::Range<usize>> = Vec::new();
    let mut joint_refs = Vec::new();
    for node in root.children().filter(|n| n.is_element()) {
        let line = lines.line_of(node.range().start);
        let tag = node.tag_name().name();
        match tag {
            "link" | "joint" => {
                let Some(name) = node.attribute("name") else {
                    sink.error(
                        Some(line),
                        &format!("<{tag}>"),
                        format!("<{tag}> without a name attribute"),
                    );
                    continue;
                };
                let map = if tag == "link" {
                    &mut pre.link_lines
                } else {
                    &mut pre.joint_lines
                };
                if let Some(first) = map.insert(name.to_string(), line) {
                    map.insert(name.to_string(), first);
                    sink.error(
                        Some(line),
                        &format!("{tag} `{name}`"),
                        format!("duplicate {tag} name (first defined on line {first})"),
                    );
                }
                if tag == "joint" {
                    let jt = node.attribute("type").unwrap_or("");
                    if matches!(jt, "revolute" | "continuous" | "prismatic")
                        && !node.children().any(|c| c.has_tag_name("axis"))
                    {
                        pre.no_axis.insert(name.to_string());
                    }
                    for rel in ["parent", "child"] {
                        match node
                            .children()
                            .find(|c| c.has_tag_name(rel))
                            .and_then(|c| c.attribute("link"))
                        {
                            Some(l) => {
                                joint_refs.push((name.to_string(), rel, l.to_string(), line))
                            }
                            None => sink.error(
                                Some(line),
                                &format!("joint `{name}`"),
                                format!("missing <{rel} link=\"…\"/>"),
                            ),
                        }
                    }
                }
                kept.push(node.range());
                for d in node.descendants() {
                    if d.has_tag_name("material") {
                        edits.push((d.range(), ""));
                    }
                    if d.has_tag_name("axis") && d.attribute("xyz").is_none() {
                        let at = d.range().start + "<axis".len();
                        edits.push((at..at, " xyz=\"1 0 0\""));
                        let attrs: Vec<&str> = d.attributes().map(|a| a.name()).collect();
                        sink.warn(
                            Some(lines.line_of(d.range().start)),
                            &format!("{tag} `{name}`"),
                            format!(
                                "<axis> without an xyz attribute (has: {}): the URDF default (1 0 0) is used",
                                if attrs.is_empty() { "nothing".to_string() } else { attrs.join(", ") }
                            ),
                        );
                    }
                    for a in d.attributes() {
                        let v = a.value();
                        if v.contains("$(") || v.contains("${") {
                            let n = a.name();
                            edits.push((
                                a.range_value(),
                                if matches!(n, "xyz" | "rpy") {
                                    "0 0 0"
                                } else {
                                    "0"
                                },
                            ));
                            pre.taints.push(Taint {
                                element: format!("{tag} `{name}`"),
                                attr: format!("<{} {}>", d.tag_name().name(), n),
                                value: v.to_string(),
                                line: lines.line_of(a.range().start),
                            });
                        }
                    }
                }
            }
            "transmission" => {
                for j in node.descendants().filter(|d| d.has_tag_name("joint")) {
                    if let Some(n) = j.attribute("name") {
                        pre.transmission_joints.insert(n.to_string());
                    }
                }
            }
            _ => {}
        }
    }
    for (joint, rel, link, line) in joint_refs {
        if !pre.link_lines.contains_key(&link) {
            sink.error(
                Some(line),
                &format!("joint `{joint}`"),
                format!("{rel} link `{link}` does not exist"),
            );
        }
    }
    pre.sanitized = rebuild(text, root.range().start, &kept, edits);
    Some(pre)
}

/// The root start tag, then each kept element with the edits applied (edits inside a
/// removed range are dropped), then `</robot>`.
fn rebuild(
    text: &str,
    root_start: usize,
    kept: &[std::ops::Range<usize>],
    mut edits: Vec<(std::ops::Range<usize>, &'static str)>,
) -> String {
    let mut out = String::with_capacity(text.len());
    let tag = &text[root_start..start_tag_end(text, root_start)];
    // A self-closing root (no links at all) is opened so the closing tag below fits.
    match tag.strip_suffix("/>") {
        Some(t) => {
            out.push_str(t);
            out.push('>');
        }
        None => out.push_str(tag),
    }
    out.push('\n');
    edits.sort_by_key(|e| (e.0.start, std::cmp::Reverse(e.0.end)));
    // Kept ranges are disjoint and in document order, so one cursor walks the edits.
    let mut next = 0;
    for k in kept {
        let mut at = k.start;
        while next < edits.len() && edits[next].0.start < k.start {
            next += 1;
        }
        let first = next;
        while next < edits.len() && edits[next].0.start < k.end {
            next += 1;
        }
        for (r, with) in edits[first..next].iter().filter(|e| e.0.end <= k.end) {
            if r.start < at {
                continue; // nested in an earlier removal
            }
            out.push_str(&text[at..r.start]);
            out.push_str(with);
            at = r.end;
        }
        out.push_str(&text[at..k.end]);
        out.push('\n');
    }
    out.push_str("</robot>\n");
    out
}

/// End (exclusive) of the start tag beginning at `start`, skipping quoted attribute values.
fn start_tag_end(text: &str, start: usize) -> usize {
    let mut quote = None;
    for (i, c) in text[start..].char_indices() {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '>') => {
                return start + i + 1;
            }
            _ => {}
        }
    }
    text.len()
}

fn arr(v: &urdf_rs::Vec3) -> [f64; 3] {
    v.0
}

fn shape(origin: &urdf_rs::Pose, g: &urdf_rs::Geometry) -> Shape {
    let geometry = match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: arr(size) },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, .. } => Geometry::Mesh {
            filename: filename.clone(),
        },
    };
    Shape {
        xyz: arr(&origin.xyz),
        rpy: arr(&origin.rpy),
        geometry,
    }
}

fn all_finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

fn convert(
    file: &str,
    u: &urdf_rs::Robot,
    pre: &Prepass,
    options: &LoadOptions,
    sink: &mut Sink,
) -> Option<Draft> {
    let mut links = Vec::new();
    let mut link_lines = Vec::new();
    let mut index = BTreeMap::new();
    for l in &u.links {
        let line = pre.link_lines.get(&l.name).copied();
        let el = format!("link `{}`", l.name);
        let i = &l.inertial;
        let inertia = [
            i.inertia.ixx,
            i.inertia.ixy,
            i.inertia.ixz,
            i.inertia.iyy,
            i.inertia.iyz,
            i.inertia.izz,
        ];
        let mut nums = vec![i.mass.value];
        nums.extend(inertia);
        nums.extend(arr(&i.origin.xyz));
        nums.extend(arr(&i.origin.rpy));
        let collision: Vec<Shape> = l
            .collision
            .iter()
            .map(|c| shape(&c.origin, &c.geometry))
            .collect();
        let visual: Vec<Shape> = l
            .visual
            .iter()
            .map(|c| shape(&c.origin, &c.geometry))
            .collect();
        for s in collision.iter().chain(&visual) {
            nums.extend(s.xyz);
            nums.extend(s.rpy);
            match &s.geometry {
                Geometry::Box { size } => nums.extend(size),
                Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                    nums.extend([*radius, *length])
                }
                Geometry::Sphere { radius } => nums.push(*radius),
                Geometry::Mesh { .. } => {}
            }
        }
        if !all_finite(&nums) {
            sink.error(line, &el, "a number of this link is NaN or infinite");
        }
        let inertial =
            (i.mass.value != 0.0 || inertia.iter().any(|&x| x != 0.0)).then(|| Inertial {
                mass: i.mass.value,
                com: arr(&i.origin.xyz),
                rpy: arr(&i.origin.rpy),
                inertia,
            });
        index.insert(l.name.clone(), links.len());
        links.push(Link {
            name: l.name.clone(),
            inertial,
            collision,
            visual,
        });
        link_lines.push(line);
    }
    let mut joints = Vec::new();
    for j in &u.joints {
        let line = pre.joint_lines.get(&j.name).copied();
        let el = format!("joint `{}`", j.name);
        let (Some(&parent), Some(&child)) = (index.get(&j.parent.link), index.get(&j.child.link))
        else {
            continue; // reported by the prepass
        };
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Floating => JointKind::Floating,
            urdf_rs::JointType::Planar => JointKind::Planar,
            urdf_rs::JointType::Spherical => {
                sink.error(line, &el, "spherical joints are not supported");
                continue;
            }
        };
        // Bad numbers are reported and replaced so the rest of the file is still checked.
        let finite = |v: [f64; 3]| v.map(|x| if x.is_finite() { x } else { 0.0 });
        let (mut xyz, mut rpy, mut axis) =
            (arr(&j.origin.xyz), arr(&j.origin.rpy), arr(&j.axis.xyz));
        if !all_finite(&xyz) || !all_finite(&rpy) || !all_finite(&axis) {
            sink.error(line, &el, "origin or axis holds a NaN or infinite number");
            (xyz, rpy, axis) = (finite(xyz), finite(rpy), finite(axis));
        }
        if kind.is_movable() {
            let n = norm(axis);
            if n < 1e-12 {
                sink.error(line, &el, "zero-length axis");
                axis = [0.0, 0.0, 1.0];
            } else {
                axis = axis.map(|x| x / n);
            }
            if pre.no_axis.contains(&j.name) {
                sink.warn(
                    line,
                    &el,
                    "no <axis> element: the URDF default (1 0 0) is used",
                );
            }
        } else {
            axis = [0.0, 0.0, 1.0];
        }
        let limits = match kind {
            JointKind::Revolute | JointKind::Prismatic => {
                let lim = &j.limit;
                let (lower, upper) =
                    if lim.lower < lim.upper && lim.lower.is_finite() && lim.upper.is_finite() {
                        (lim.lower, lim.upper)
                    } else {
                        (f64::NEG_INFINITY, f64::INFINITY)
                    };
                let velocity = if lim.velocity > 0.0 {
                    lim.velocity
                } else {
                    f64::INFINITY
                };
                Limits {
                    lower,
                    upper,
                    velocity,
                }
            }
            JointKind::Continuous if j.limit.velocity > 0.0 => Limits {
                velocity: j.limit.velocity,
                ..Limits::default()
            },
            _ => Limits::default(),
        };
        let actuated = kind.is_movable()
            && (pre.transmission_joints.is_empty() || pre.transmission_joints.contains(&j.name));
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin: xyz_rpy_elements(xyz, rpy),
            axis,
            post: Vec::new(),
            form: OriginForm::XyzRpy,
            limits,
            actuated,
            mimic: j.mimic.as_ref().map(|m| m.joint.clone()),
            line,
        });
    }
    let wheels = detect_wheels(&links, &joints, options, sink);
    let mut posture_joints = Vec::new();
    for p in &options.posture_joints {
        match joints.iter().position(|j| &j.name == p) {
            Some(i) => posture_joints.push(i),
            None => sink.error(
                None,
                &format!("joint `{p}`"),
                "posture joint not found in the URDF",
            ),
        }
    }
    Some(Draft {
        name: u.name.clone(),
        file: file.to_string(),
        format: SourceFormat::Urdf,
        params: Vec::new(),
        links,
        joints,
        wheels,
        posture_joints,
        link_lines,
        branch_names: Vec::new(),
    })
}

/// `Trans(xyz)·Rz(y)·Ry(p)·Rx(r)` with zero factors left out.
pub(crate) fn xyz_rpy_elements(xyz: [f64; 3], rpy: [f64; 3]) -> Vec<Elementary> {
    let mut out = Vec::new();
    if xyz.iter().any(|&x| x != 0.0) {
        out.push(Elementary::Translate(xyz.map(Value::Const)));
    }
    if rpy[2] != 0.0 {
        out.push(Elementary::RotZ(Value::Const(rpy[2])));
    }
    if rpy[1] != 0.0 {
        out.push(Elementary::RotY(Value::Const(rpy[1])));
    }
    if rpy[0] != 0.0 {
        out.push(Elementary::RotX(Value::Const(rpy[0])));
    }
    out
}

/// A disk found on a link: radius, centre offset along the axle, and how it was found.
fn disk_on_link(link: &Link, axis: [f64; 3]) -> Result<Option<(f64, f64, &'static str)>, String> {
    let (shapes, what) = if link.collision.is_empty() {
        (&link.visual, "visual")
    } else {
        (&link.collision, "collision")
    };
    let mut best: Option<(f64, [f64; 3], &'static str)> = None;
    for s in shapes {
        let (r, kind) = match s.geometry {
            Geometry::Cylinder { radius, .. } => {
                let z = Frame::from_xyz_rpy([0.0; 3], s.rpy).rotate([0.0, 0.0, 1.0]);
                if dot(z, axis).abs() < ANGLE_TOL.cos() {
                    continue;
                }
                (
                    radius,
                    if what == "collision" {
                        "collision cylinder"
                    } else {
                        "visual cylinder"
                    },
                )
            }
            Geometry::Sphere { radius } => (
                radius,
                if what == "collision" {
                    "collision sphere"
                } else {
                    "visual sphere"
                },
            ),
            _ => continue,
        };
        if best.is_none_or(|b| r > b.0) {
            best = Some((r, s.xyz, kind));
        }
    }
    let Some((r, c, kind)) = best else {
        return Ok(None);
    };
    let along = dot(c, axis);
    let off: f64 = norm(std::array::from_fn(|i| c[i] - along * axis[i]));
    if off > LENGTH_TOL {
        return Err(format!(
            "the wheel's {kind} is centred {off:.4} m off the axle: a wheel centre must lie on the joint axis"
        ));
    }
    Ok(Some((r, along, kind)))
}

fn detect_wheels(
    links: &[Link],
    joints: &[Joint],
    options: &LoadOptions,
    sink: &mut Sink,
) -> Vec<Wheel> {
    let mut wheels = Vec::new();
    // Parent joint of each link (the first, as the tree is not validated yet).
    let mut parent_joint = vec![None; links.len()];
    for (i, j) in joints.iter().enumerate() {
        parent_joint[j.child].get_or_insert(i);
    }
    for o in &options.wheels {
        if !joints.iter().any(|j| j.name == o.joint) {
            sink.error_help(
                None,
                &format!("joint `{}`", o.joint),
                "wheel override names a joint that is not in the URDF",
                "give --wheel JOINT=RADIUS with the name of the wheel's continuous joint",
            );
        }
    }
    for (ji, j) in joints.iter().enumerate() {
        let el = format!("joint `{}`", j.name);
        let over = options.wheels.iter().find(|o| o.joint == j.name);
        if !j.kind.is_rotational() {
            if over.is_some() {
                sink.error(j.line, &el, format!("wheel override on a {} joint: a wheel joint must be continuous or revolute", j.kind.as_str()));
            }
            continue;
        }
        let link = &links[j.child];
        let disk = disk_on_link(link, j.axis);
        match (over, disk) {
            (Some(o), d) => {
                let offset = match d {
                    Ok(Some((_, along, _))) => along,
                    _ => 0.0,
                };
                wheels.push(Wheel {
                    joint: ji,
                    radius: Value::Const(o.radius),
                    axle_offset: offset,
                    radius_source: "override".into(),
                });
            }
            (None, Err(m)) => sink.error(j.line, &el, m),
            (None, Ok(Some((r, along, kind)))) => {
                // A cylinder spinning about a vertical axis (a lidar) is not a wheel.
                if !is_vertical_candidate(links, joints, &parent_joint, ji) {
                    wheels.push(Wheel {
                        joint: ji,
                        radius: Value::Const(r),
                        axle_offset: along,
                        radius_source: kind.into(),
                    });
                }
            }
            (None, Ok(None)) => {}
        }
    }
    if wheels.is_empty() {
        let meshes: Vec<String> = joints
            .iter()
            .filter(|j| j.kind.is_rotational())
            .filter(|j| {
                let l = &links[j.child];
                l.collision
                    .iter()
                    .chain(&l.visual)
                    .any(|s| matches!(s.geometry, Geometry::Mesh { .. }))
            })
            .map(|j| format!("`{}`", j.name))
            .collect();
        if !meshes.is_empty() {
            sink.error_help(
                None,
                "robot",
                format!("no wheel found; these rotating joints have mesh geometry only: {}", meshes.join(", ")),
                "give each mesh wheel its radius with --wheel JOINT=RADIUS (or an overlay file with `wheels: {JOINT: RADIUS}`)",
            );
        }
    }
    wheels
}

/// Whether a candidate's axle is vertical at the reference configuration (all joints at
/// zero, so a joint contributes its origin only), computed on the partial joint list: the
/// tree is not validated yet, so parents are walked defensively.
fn is_vertical_candidate(
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
    ji: usize,
) -> bool {
    let mut f = Frame::IDENTITY;
    let mut chain = Vec::new();
    let mut link = joints[ji].parent;
    while let Some(p) = parent_joint[link] {
        // A cycle makes the walk longer than the number of links.
        if chain.len() > links.len() {
            return false;
        }
        chain.push(p);
        link = joints[p].parent;
    }
    for &p in chain.iter().rev() {
        f = f.then(&joint_origin(&joints[p]));
    }
    let a = f.then(&joint_origin(&joints[ji])).rotate(joints[ji].axis);
    a[2].abs() > ANGLE_TOL.cos()
}

fn joint_origin(j: &Joint) -> Frame {
    crate::structure::elementary_frame(&j.origin, &|v| v.eval(&|_| None))
}

fn report_taints(robot: &Robot, pre: &Prepass, sink: &mut Sink) {
    let mut on_branch = BTreeSet::new();
    for b in &robot.branches {
        for &j in &b.joints {
            on_branch.insert(format!("joint `{}`", robot.joints[j].name));
            on_branch.insert(format!(
                "link `{}`",
                robot.links[robot.joints[j].child].name
            ));
        }
    }
    for t in &pre.taints {
        let msg = format!(
            "{} holds the unexpanded xacro expression `{}`",
            t.attr, t.value
        );
        if on_branch.contains(&t.element) {
            sink.error_help(
                Some(t.line),
                &t.element,
                msg,
                "expand the file with `xacro` first (`xacro robot.urdf.xacro > robot.urdf`)",
            );
        } else {
            sink.warn(
                Some(t.line),
                &t.element,
                format!("{msg}; not on any wheel branch, read as zeros"),
            );
        }
    }
}

/// Links named like wheels, with a cylinder, attached by a fixed joint: a broken model
/// (a wheel that cannot roll), not something to load silently.
fn report_unused_cylinders(robot: &Robot, pre: &Prepass, sink: &mut Sink) {
    for j in &robot.joints {
        if j.kind != JointKind::Fixed {
            continue;
        }
        let link = &robot.links[j.child];
        let has_disk = link
            .collision
            .iter()
            .any(|s| matches!(s.geometry, Geometry::Cylinder { .. }));
        let wheelish =
            link.name.contains("wheel") || link.name.contains("hub") || j.name.contains("wheel");
        if has_disk && wheelish {
            sink.error_help(
                pre.joint_lines.get(&j.name).copied(),
                &format!("joint `{}`", j.name),
                format!(
                    "link `{}` has a wheel cylinder but is attached by a fixed joint, so it cannot roll",
                    link.name
                ),
                "if it is a wheel, make this joint (or the one that should spin the disk) continuous",
            );
        }
    }
}
