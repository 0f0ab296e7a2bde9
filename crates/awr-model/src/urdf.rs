//! URDF input, read with roxmltree: every element and attribute keeps its line, so every
//! problem of a file is reported at once with file, element and line, and nothing of a
//! parser's internals reaches the user.
//!
//! The reader follows urdfdom (ROS's parser) where URDF is loose: of repeated single
//! children (`<limit>`, `<origin>`, `<axis>`, …) the first is read and the others draw a
//! warning; a joint without `<axis>` turns about x.
//!
//! Real-world files carry things awr does not model (gazebo blocks, transmissions,
//! unexpanded xacro in sensor joints). Attribute values holding `$(…)` or `${…}` read as
//! zeros; if such an element ends up on a branch the load fails, otherwise it is a warning.
//! A file that is still xacro (xacro elements, a `.xacro` name) gets one message: expand it.

use crate::error::Sink;
use crate::locate::Lines;
use crate::structure::{Draft, Frame, assemble, dot, norm};
use crate::{
    ANGLE_TOL, Elementary, Geometry, Inertial, Joint, JointKind, LENGTH_TOL, Limits, Link,
    LoadErrors, LoadOptions, MAX_LENGTH, MAX_MASS, MeshSource, OriginForm, Robot, Shape,
    SourceFormat, Value, Wheel, WheelKind,
};
use roxmltree::Node;
use std::collections::{BTreeMap, BTreeSet};

#[cfg(feature = "urdf-rs")]
pub(crate) mod interop;

/// The xacro namespace URIs in use (ros.org and the older wiki address).
const XACRO_NS: [&str; 3] = [
    "http://www.ros.org/wiki/xacro",
    "http://ros.org/wiki/xacro",
    "http://wiki.ros.org/xacro",
];

/// The message for a file that still needs xacro.
pub(crate) const XACRO_HELP: &str =
    "expand it first (`xacro robot.urdf.xacro > robot.urdf`) and load the result";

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
    /// Gazebo plugins whose name says mecanum or omni: (text, line).
    swedish_plugins: Vec<(String, usize)>,
    taints: Vec<Taint>,
    name: String,
    links: Vec<ULink>,
    joints: Vec<UJoint>,
}

impl Prepass {
    /// Nothing read yet of robot `name`.
    fn named(name: &str) -> Self {
        Prepass {
            link_lines: BTreeMap::new(),
            joint_lines: BTreeMap::new(),
            no_axis: BTreeSet::new(),
            transmission_joints: BTreeSet::new(),
            swedish_plugins: Vec::new(),
            taints: Vec::new(),
            name: name.to_string(),
            links: Vec::new(),
            joints: Vec::new(),
        }
    }
}

/// A link as read from the file.
struct ULink {
    name: String,
    /// `(mass, xyz, rpy, [ixx, ixy, ixz, iyy, iyz, izz])`, zeros when absent.
    inertial: (f64, [f64; 3], [f64; 3], [f64; 6]),
    visual: Vec<Shape>,
    collision: Vec<Shape>,
}

/// A joint as read from the file (`kind` None: spherical, refused later).
struct UJoint {
    name: String,
    kind: Option<JointKind>,
    xyz: [f64; 3],
    rpy: [f64; 3],
    parent: String,
    child: String,
    axis: [f64; 3],
    /// `<limit>`: lower and upper (as given; absent ones are None), velocity.
    limit: Option<(Option<f64>, Option<f64>, f64, f64)>,
    mimic: Option<String>,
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
    finish(file, &pre, options, sink)
}

/// Check references, convert, assemble and report what the file read into `pre` holds:
/// the one validation path of URDF content, whichever parser read it (roxmltree here, or
/// urdf-rs through `from_urdf_rs`).
fn finish(
    file: &str,
    pre: &Prepass,
    options: &LoadOptions,
    mut sink: Sink,
) -> Result<Robot, LoadErrors> {
    check_references(pre, &mut sink);
    if sink.has_errors() {
        return Err(sink.finish().unwrap_err());
    }
    let draft = convert(file, pre, options, &mut sink);
    let robot = draft.and_then(|d| assemble(d, &mut sink));
    if let Some(r) = &robot {
        report_taints(r, pre, &mut sink);
        report_unused_cylinders(r, pre, &mut sink);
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
    // Unexpanded xacro: one message, not one per macro call.
    if let Some(x) = root.descendants().find(|n| {
        n.is_element()
            && n.tag_name()
                .namespace()
                .is_some_and(|ns| XACRO_NS.contains(&ns))
    }) {
        sink.error_help(
            Some(lines.line_of(x.range().start)),
            "robot",
            format!(
                "this is a xacro file, not a URDF (<xacro:{}>)",
                x.tag_name().name()
            ),
            XACRO_HELP,
        );
        return None;
    }
    let mut pre = Prepass::named(root.attribute("name").unwrap_or(""));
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
                let el = format!("{tag} `{name}`");
                for d in node.descendants() {
                    for a in d.attributes() {
                        let v = a.value();
                        if v.contains("$(") || v.contains("${") {
                            pre.taints.push(Taint {
                                element: el.clone(),
                                attr: format!("<{} {}>", d.tag_name().name(), a.name()),
                                value: v.to_string(),
                                line: lines.line_of(a.range().start),
                            });
                        }
                    }
                }
                let mut r = Reader {
                    lines: &lines,
                    sink: &mut *sink,
                    el,
                };
                if tag == "link" {
                    let link = r.link(node, name);
                    pre.links.push(link);
                } else {
                    // A bad type was reported (and read as fixed, to check the rest).
                    let joint = r.joint(node, name, line);
                    if joint.kind.is_some_and(|k| k.is_movable())
                        && !node.children().any(|c| c.has_tag_name("axis"))
                    {
                        pre.no_axis.insert(name.to_string());
                    }
                    pre.joints.push(joint);
                }
            }
            "gazebo" => {
                for p in node.descendants().filter(|d| d.has_tag_name("plugin")) {
                    let text = [p.attribute("filename"), p.attribute("name")]
                        .into_iter()
                        .flatten()
                        .find(|t| crate::mesh::says_swedish(t));
                    if let Some(t) = text {
                        pre.swedish_plugins
                            .push((t.to_string(), lines.line_of(p.range().start)));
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
    Some(pre)
}

/// Every joint's parent and child name a link (a missing `<parent>`/`<child>` element is
/// reported where it is read).
fn check_references(pre: &Prepass, sink: &mut Sink) {
    let links: BTreeSet<&str> = pre.links.iter().map(|l| l.name.as_str()).collect();
    for j in &pre.joints {
        for (rel, link) in [("parent", &j.parent), ("child", &j.child)] {
            if !link.is_empty() && !links.contains(link.as_str()) {
                sink.error(
                    pre.joint_lines.get(&j.name).copied(),
                    &format!("joint `{}`", j.name),
                    format!("{rel} link `{link}` does not exist"),
                );
            }
        }
    }
}

/// Reads one `<link>` or `<joint>` element, reporting into the sink with lines.
struct Reader<'a, 's> {
    lines: &'a Lines<'a>,
    sink: &'s mut Sink,
    /// The element being read, e.g. "joint `spin`".
    el: String,
}

/// Joint types of URDF, for the unknown-type message.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

impl Reader<'_, '_> {
    fn line(&self, n: Node) -> Option<usize> {
        Some(self.lines.line_of(n.range().start))
    }

    /// The first child named `tag`; later ones are reported and ignored (as urdfdom does).
    fn single<'a, 'i>(&mut self, node: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
        let mut found = node.children().filter(|c| c.has_tag_name(tag));
        let first = found.next()?;
        let first_line = self.lines.line_of(first.range().start);
        for extra in found {
            let line = self.line(extra);
            let parent = node.tag_name().name();
            self.sink.warn(
                line,
                &self.el,
                format!(
                    "second <{tag}> in this <{parent}>: the first (line {first_line}) is used, as ROS's parser does"
                ),
            );
        }
        Some(first)
    }

    /// Attribute `attr` of `node` as `N` numbers; `default` when absent. Bad text is
    /// reported (and read as the default); xacro leftovers read as zeros (reported later).
    fn numbers<const N: usize>(
        &mut self,
        node: Node,
        attr: &str,
        default: Option<[f64; N]>,
    ) -> [f64; N] {
        let Some(v) = node.attribute(attr) else {
            if default.is_none() {
                self.sink.error(
                    self.line(node),
                    &self.el,
                    format!("<{}> without its {attr} attribute", node.tag_name().name()),
                );
            }
            return default.unwrap_or([0.0; N]);
        };
        if v.contains("$(") || v.contains("${") {
            return [0.0; N];
        }
        let parsed: Result<Vec<f64>, _> = v.split_whitespace().map(str::parse::<f64>).collect();
        match parsed {
            Ok(xs) if xs.len() == N => std::array::from_fn(|i| xs[i]),
            _ => {
                let what = if N == 1 {
                    "a number".to_string()
                } else {
                    format!("{N} numbers separated by spaces")
                };
                self.sink.error(
                    self.line(node),
                    &self.el,
                    format!(
                        "<{} {attr}=\"{v}\">: expected {what}",
                        node.tag_name().name()
                    ),
                );
                default.unwrap_or([0.0; N])
            }
        }
    }

    fn number(&mut self, node: Node, attr: &str, default: Option<f64>) -> f64 {
        self.numbers::<1>(node, attr, default.map(|d| [d]))[0]
    }

    /// `<origin xyz rpy>` (zeros when absent).
    fn origin(&mut self, node: Node) -> ([f64; 3], [f64; 3]) {
        match self.single(node, "origin") {
            Some(o) => (
                self.numbers(o, "xyz", Some([0.0; 3])),
                self.numbers(o, "rpy", Some([0.0; 3])),
            ),
            None => ([0.0; 3], [0.0; 3]),
        }
    }

    fn link(&mut self, node: Node, name: &str) -> ULink {
        let mut inertial = (0.0, [0.0; 3], [0.0; 3], [0.0; 6]);
        let (mut visual, mut collision) = (Vec::new(), Vec::new());
        // In document order, so the messages come in line order.
        let first_inertial = self.single(node, "inertial");
        for c in node.children().filter(|c| c.is_element()) {
            match c.tag_name().name() {
                "inertial" if Some(c) == first_inertial => inertial = self.inertial(c),
                "visual" => visual.extend(self.shape(c)),
                "collision" => collision.extend(self.shape(c)),
                _ => {}
            }
        }
        ULink {
            name: name.to_string(),
            inertial,
            visual,
            collision,
        }
    }

    fn inertial(&mut self, i: Node) -> (f64, [f64; 3], [f64; 3], [f64; 6]) {
        let (xyz, rpy) = self.origin(i);
        let mass = match self.single(i, "mass") {
            Some(m) => self.number(m, "value", None),
            None => {
                self.sink
                    .error(self.line(i), &self.el, "<inertial> without <mass>");
                0.0
            }
        };
        let inertia = match self.single(i, "inertia") {
            Some(t) => {
                ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].map(|a| self.number(t, a, Some(0.0)))
            }
            None => {
                self.sink
                    .error(self.line(i), &self.el, "<inertial> without <inertia>");
                [0.0; 6]
            }
        };
        (mass, xyz, rpy, inertia)
    }

    fn shape(&mut self, node: Node) -> Option<Shape> {
        let (xyz, rpy) = self.origin(node);
        let Some(g) = self.single(node, "geometry") else {
            self.sink.error(
                self.line(node),
                &self.el,
                format!("<{}> without <geometry>", node.tag_name().name()),
            );
            return None;
        };
        let Some(k) = g.children().find(|c| c.is_element()) else {
            self.sink.error(
                self.line(g),
                &self.el,
                "<geometry> without a shape (box, cylinder, sphere, mesh)",
            );
            return None;
        };
        let geometry = match k.tag_name().name() {
            "box" => Geometry::Box {
                size: self.numbers(k, "size", None),
            },
            "cylinder" => Geometry::Cylinder {
                radius: self.number(k, "radius", None),
                length: self.number(k, "length", None),
            },
            "capsule" => Geometry::Capsule {
                radius: self.number(k, "radius", None),
                length: self.number(k, "length", None),
            },
            "sphere" => Geometry::Sphere {
                radius: self.number(k, "radius", None),
            },
            "mesh" => Geometry::Mesh {
                filename: k.attribute("filename").unwrap_or("").to_string(),
                scale: self.numbers(k, "scale", Some([1.0; 3])),
                line: self.line(k),
            },
            other => {
                self.sink.error(
                    self.line(k),
                    &self.el,
                    format!("unknown geometry <{other}> (box, cylinder, sphere, mesh)"),
                );
                return None;
            }
        };
        Some(Shape { xyz, rpy, geometry })
    }

    fn joint(&mut self, node: Node, name: &str, line: usize) -> UJoint {
        let kind = match node.attribute("type") {
            Some("revolute") => Some(JointKind::Revolute),
            Some("continuous") => Some(JointKind::Continuous),
            Some("prismatic") => Some(JointKind::Prismatic),
            Some("fixed") => Some(JointKind::Fixed),
            Some("floating") => Some(JointKind::Floating),
            Some("planar") => Some(JointKind::Planar),
            Some("spherical") => None,
            Some(other) => {
                let near = JOINT_TYPES
                    .iter()
                    .find(|t| edit_distance(t, other) <= 2)
                    .map(|t| format!("did you mean `{t}`? "))
                    .unwrap_or_default();
                self.sink.error_help(
                    Some(line),
                    &self.el,
                    format!("unknown joint type `{other}`"),
                    format!("{near}URDF joint types: {}", JOINT_TYPES[..6].join(", ")),
                );
                Some(JointKind::Fixed)
            }
            None => {
                self.sink.error_help(
                    Some(line),
                    &self.el,
                    "joint without a type attribute",
                    format!("URDF joint types: {}", JOINT_TYPES[..6].join(", ")),
                );
                Some(JointKind::Fixed)
            }
        };
        let rel = |r: &mut Self, tag: &'static str| -> String {
            match r.single(node, tag).and_then(|c| c.attribute("link")) {
                Some(l) => l.to_string(),
                None => {
                    r.sink
                        .error(Some(line), &r.el, format!("missing <{tag} link=\"…\"/>"));
                    String::new()
                }
            }
        };
        let parent = rel(self, "parent");
        let child = rel(self, "child");
        let (xyz, rpy) = self.origin(node);
        let axis = match self.single(node, "axis") {
            Some(a) => {
                if a.attribute("xyz").is_none() {
                    let attrs: Vec<&str> = a.attributes().map(|a| a.name()).collect();
                    self.sink.warn(
                        self.line(a),
                        &self.el,
                        format!(
                            "<axis> without an xyz attribute (has: {}): the URDF default (1 0 0) is used",
                            if attrs.is_empty() { "nothing".to_string() } else { attrs.join(", ") }
                        ),
                    );
                }
                self.numbers(a, "xyz", Some([1.0, 0.0, 0.0]))
            }
            None => [1.0, 0.0, 0.0],
        };
        let limit = self.single(node, "limit").map(|l| {
            let lower = l
                .attribute("lower")
                .map(|_| self.number(l, "lower", Some(0.0)));
            let upper = l
                .attribute("upper")
                .map(|_| self.number(l, "upper", Some(0.0)));
            let velocity = self.number(l, "velocity", Some(0.0));
            let effort = self.number(l, "effort", Some(0.0));
            // NaN or an infinity would silently read as "no limit", a negative rate or
            // effort as well: neither is a limit a joint can have.
            for (attr, v, rate) in [
                ("lower", lower, false),
                ("upper", upper, false),
                ("velocity", Some(velocity), true),
                ("effort", Some(effort), true),
            ] {
                let Some(why) = v.and_then(|v| limit_problem(v, rate)) else {
                    continue;
                };
                let written = l.attribute(attr).unwrap_or_default();
                self.sink.error(
                    self.line(l),
                    &self.el,
                    format!("<limit {attr}=\"{written}\"> {why}"),
                );
            }
            (lower, upper, velocity, effort)
        });
        let mimic = self.single(node, "mimic").and_then(|m| {
            let j = m.attribute("joint");
            if j.is_none() {
                self.sink.error(
                    self.line(m),
                    &self.el,
                    "<mimic> without its joint attribute",
                );
            }
            j.map(str::to_string)
        });
        for tag in ["calibration", "dynamics", "safety_controller"] {
            self.single(node, tag);
        }
        UJoint {
            name: name.to_string(),
            kind,
            xyz,
            rpy,
            parent,
            child,
            axis,
            limit,
            mimic,
        }
    }
}

/// Levenshtein distance (short words only: joint types).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    if b.len() > 32 {
        return usize::MAX;
    }
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

fn all_finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

/// The first number above `max` in magnitude, if any.
fn too_big(xs: &[f64], max: f64) -> Option<f64> {
    xs.iter().copied().find(|x| x.abs() > max)
}

fn convert(file: &str, pre: &Prepass, options: &LoadOptions, sink: &mut Sink) -> Option<Draft> {
    let mut links = Vec::new();
    let mut link_lines = Vec::new();
    let mut index = BTreeMap::new();
    for l in &pre.links {
        let line = pre.link_lines.get(&l.name).copied();
        let el = format!("link `{}`", l.name);
        let (mass, com, com_rpy, inertia) = l.inertial;
        let mut nums = vec![mass];
        nums.extend(inertia);
        let mass_like = nums.len();
        nums.extend(com);
        nums.extend(com_rpy);
        let collision = l.collision.clone();
        let visual = l.visual.clone();
        for s in collision.iter().chain(&visual) {
            nums.extend(s.xyz);
            nums.extend(s.rpy);
            match &s.geometry {
                Geometry::Box { size } => nums.extend(size),
                Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                    nums.extend([*radius, *length])
                }
                Geometry::Sphere { radius } => nums.push(*radius),
                Geometry::Mesh { scale, .. } => nums.extend(scale),
            }
        }
        if !all_finite(&nums) {
            sink.error(line, &el, "a number of this link is NaN or infinite");
        } else if let Some(m) = too_big(&nums[..mass_like], MAX_MASS) {
            sink.error(
                line,
                &el,
                format!("a mass or inertia of this link is {m:e}: no robot part has more than {MAX_MASS:e} (kg, kg m²)"),
            );
        } else if let Some(m) = too_big(&nums[mass_like..], MAX_LENGTH) {
            sink.error(
                line,
                &el,
                format!("a length or angle of this link is {m:e}: no robot has one above {MAX_LENGTH:e} (m, rad)"),
            );
        }
        let inertial = (mass != 0.0 || inertia.iter().any(|&x| x != 0.0)).then_some(Inertial {
            mass,
            com,
            rpy: com_rpy,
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
    for j in &pre.joints {
        let line = pre.joint_lines.get(&j.name).copied();
        let el = format!("joint `{}`", j.name);
        let (Some(&parent), Some(&child)) = (index.get(&j.parent), index.get(&j.child)) else {
            continue; // reported by the prepass
        };
        let Some(kind) = j.kind else {
            sink.error(line, &el, "spherical joints are not supported");
            continue;
        };
        // Bad numbers are reported and replaced so the rest of the file is still checked.
        let finite = |v: [f64; 3]| v.map(|x| if x.is_finite() { x } else { 0.0 });
        let (mut xyz, mut rpy, mut axis) = (j.xyz, j.rpy, j.axis);
        if !all_finite(&xyz) || !all_finite(&rpy) || !all_finite(&axis) {
            sink.error(line, &el, "origin or axis holds a NaN or infinite number");
            (xyz, rpy, axis) = (finite(xyz), finite(rpy), finite(axis));
        } else if let Some(m) = too_big(&[xyz, rpy, axis].concat(), MAX_LENGTH) {
            sink.error(
                line,
                &el,
                format!("origin or axis holds {m:e}: no robot has a length or angle above {MAX_LENGTH:e} (m, rad)"),
            );
            (xyz, rpy, axis) = ([0.0; 3], [0.0; 3], [0.0, 0.0, 1.0]);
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
        let (lower, upper, vel, eff) = match j.limit {
            Some((lo, up, v, e)) => (lo, up, v, e),
            None => (None, None, 0.0, 0.0),
        };
        let velocity = if vel > 0.0 { vel } else { f64::INFINITY };
        // `effort="0"` (or none) means no limit was given, as for the velocity.
        let effort = if eff > 0.0 { eff } else { f64::INFINITY };
        let limits = match kind {
            JointKind::Revolute | JointKind::Prismatic => {
                let (lo, up) = (lower.unwrap_or(0.0), upper.unwrap_or(0.0));
                // Both limits written and equal: a locked joint (`Joint::locked`).
                let locked = lower.is_some() && upper.is_some() && lo == up;
                let (lower, upper) = if (lo < up || locked) && lo.is_finite() && up.is_finite() {
                    (lo, up)
                } else {
                    (f64::NEG_INFINITY, f64::INFINITY)
                };
                Limits {
                    lower,
                    upper,
                    velocity,
                    effort,
                }
            }
            JointKind::Continuous => Limits {
                velocity,
                effort,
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
            mimic: j.mimic.clone(),
            line,
        });
    }
    let mut wheels = detect_wheels(&links, &joints, &pre.no_axis, options, sink);
    apply_rollers(&mut wheels, &links, &joints, pre, options, sink);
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
        name: pre.name.clone(),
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
/// What is wrong with a `<limit>` attribute's value, if anything: NaN or an infinity would
/// silently read as "no limit", and a negative rate (`rate`: velocity or effort) as well;
/// neither is a limit a joint can have. Both readers (XML and urdf-rs) ask this.
pub(crate) fn limit_problem(v: f64, rate: bool) -> Option<&'static str> {
    if !v.is_finite() {
        Some("is not a finite number; leave the attribute out for no limit")
    } else if rate && v < 0.0 {
        Some("is negative; 0 (or no attribute) means no limit")
    } else {
        None
    }
}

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

/// The axis (link frame) of the first wheel-like cylinder of `link` (a disk, not a rod:
/// length at most twice its diameter, centred on the joint axis) that does not run along
/// `axis`: what a user meant as a wheel but placed across its joint.
fn misaligned_cylinder(link: &Link, axis: [f64; 3]) -> Option<[f64; 3]> {
    let shapes = if link.collision.is_empty() {
        &link.visual
    } else {
        &link.collision
    };
    shapes.iter().find_map(|s| match s.geometry {
        Geometry::Cylinder { radius, length } if length <= 4.0 * radius => {
            let z = Frame::from_xyz_rpy([0.0; 3], s.rpy).rotate([0.0, 0.0, 1.0]);
            let along = dot(s.xyz, axis);
            let off = norm(std::array::from_fn(|i| s.xyz[i] - along * axis[i]));
            (dot(z, axis).abs() < ANGLE_TOL.cos() && off <= LENGTH_TOL).then_some(z)
        }
        _ => None,
    })
}

/// Why a cylinder with axis `z` (link frame) is no wheel of joint `j`.
fn across(z: [f64; 3], j: &Joint, no_axis: &BTreeSet<String>) -> String {
    let default = if no_axis.contains(&j.name) {
        " (no <axis>: the URDF default x)"
    } else {
        ""
    };
    format!(
        "cylinder axis {} in link frame, joint axis {}{default}: add rpy to the cylinder's <origin> or an <axis> to the joint",
        direction(z),
        vector(j.axis)
    )
}

/// `x`, `-y`, … for a coordinate axis, else the vector.
fn direction(v: [f64; 3]) -> String {
    for (i, name) in ["x", "y", "z"].iter().enumerate() {
        if (v[i].abs() - 1.0).abs() < 1e-9 {
            return if v[i] > 0.0 {
                name.to_string()
            } else {
                format!("-{name}")
            };
        }
    }
    vector(v)
}

/// `(1,0,0)` with short numbers.
fn vector(v: [f64; 3]) -> String {
    let f = |x: f64| {
        let x = if x.abs() < 1e-12 { 0.0 } else { x };
        let t = format!("{x:.3}");
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    };
    format!("({},{},{})", f(v[0]), f(v[1]), f(v[2]))
}

/// Whether joint `j` can turn a full revolution (continuous, or revolute over 2π).
fn full_turn(j: &Joint) -> bool {
    j.kind == JointKind::Continuous
        || (j.kind == JointKind::Revolute
            && j.limits.upper - j.limits.lower >= std::f64::consts::TAU)
}

/// Whether a joint or its link is named like a wheel (`wheel`, `tire`, `tyre`).
fn wheelish(j: &Joint, link: &Link) -> bool {
    [&j.name, &link.name].iter().any(|n| {
        let n = n.to_ascii_lowercase();
        n.contains("wheel") || n.contains("tire") || n.contains("tyre")
    })
}

/// The mesh shapes of a link: collision ones first, then visual ones.
fn meshes(link: &Link) -> impl Iterator<Item = (&Shape, bool)> {
    link.collision
        .iter()
        .map(|s| (s, true))
        .chain(link.visual.iter().map(|s| (s, false)))
        .filter(|(s, _)| matches!(s.geometry, Geometry::Mesh { .. }))
}

/// A wheel measured from a mesh of its link.
struct MeshWheel {
    radius: f64,
    along: f64,
    source: String,
    mesh: MeshSource,
}

/// Measure the first mesh of `link` (collision before visual) that is a disk about `axis`.
/// `Ok(Err(reasons))`: no mesh is a disk, one reason per mesh. `Err((line, message))`: a
/// mesh could not be found or read (the message names the URI and where it looked).
fn mesh_wheel(
    link: &Link,
    joint: &Joint,
    options: &LoadOptions,
    file: &str,
) -> Result<Result<MeshWheel, Vec<String>>, (Option<usize>, String)> {
    let mut reasons = Vec::new();
    let mut tried: Vec<&Shape> = Vec::new();
    for (s, collision) in meshes(link) {
        let Geometry::Mesh {
            filename,
            scale,
            line,
        } = &s.geometry
        else {
            continue;
        };
        // A visual mesh that repeats a collision one (same file, scale, origin) says nothing new.
        let same = |t: &&Shape| {
            t.xyz == s.xyz
                && t.rpy == s.rpy
                && matches!(&t.geometry, Geometry::Mesh { filename: f, scale: k, .. } if f == filename && k == scale)
        };
        if tried.iter().any(same) {
            continue;
        }
        tried.push(s);
        let what = if collision { "collision" } else { "visual" };
        let fail = |m: String| {
            (
                line.or(joint.line),
                format!("{what} mesh `{filename}`: {m}"),
            )
        };
        let path = crate::mesh::resolve(filename, file, options).map_err(|e| fail(e.message()))?;
        let vertices = crate::mesh::vertices(&path).map_err(|e| fail(e.message()))?;
        let origin = Frame::from_xyz_rpy(s.xyz, s.rpy);
        let m = crate::mesh::measure(&vertices, *scale, &origin, joint.axis);
        match m.not_disk {
            Some(why) => reasons.push(format!(
                "its {what} mesh `{filename}` is not a disk about this axle: {why}"
            )),
            None => {
                let scale_text = if scale.iter().all(|&x| x == scale[0]) {
                    format!("{}", scale[0])
                } else {
                    format!("{} {} {}", scale[0], scale[1], scale[2])
                };
                return Ok(Ok(MeshWheel {
                    radius: m.radius,
                    along: m.along,
                    source: format!(
                        "{what} mesh {filename}, scale {scale_text}, width {:.4} m",
                        m.width
                    ),
                    mesh: MeshSource {
                        uri: filename.clone(),
                        path,
                        scale: *scale,
                        collision,
                        width: m.width,
                    },
                }));
            }
        }
    }
    Ok(Err(reasons))
}

/// The radius rules, in order (docs/yaml-format.md, "Wheel radii"): an explicit radius
/// (`--wheel`, overlay); a cylinder or sphere of the link (collision shapes, or visual
/// ones when it has none); a mesh of the link that is a disk about the axle (collision
/// meshes, then visual ones); otherwise the joint is not a wheel, and a full-turn joint with
/// meshes is named in a warning.
fn detect_wheels(
    links: &[Link],
    joints: &[Joint],
    no_axis: &BTreeSet<String>,
    options: &LoadOptions,
    sink: &mut Sink,
) -> Vec<Wheel> {
    let mut wheels = Vec::new();
    // Rotating joints with a cylinder child not taken as wheels, and why.
    let mut rejected: Vec<(usize, String)> = Vec::new();
    // Full-turn joints with meshes none of which is a disk about the axle, and why.
    let mut skipped: Vec<(usize, String)> = Vec::new();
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
                if let (Ok(None), Some(z)) = (&d, misaligned_cylinder(link, j.axis)) {
                    sink.warn(
                        j.line,
                        &el,
                        format!(
                            "wheel given by override, but its cylinder runs across the joint axis: {}",
                            across(z, j, no_axis)
                        ),
                    );
                }
                wheels.push(Wheel {
                    kind: WheelKind::Conventional,
                    joint: ji,
                    radius: Value::Const(o.radius),
                    axle_offset: offset,
                    radius_source: "override".into(),
                    mesh: None,
                });
            }
            (None, Err(m)) => sink.error(j.line, &el, m),
            (None, Ok(Some((r, along, kind)))) => {
                // A cylinder spinning about a vertical axis (a lidar) is not a wheel.
                if !is_vertical_candidate(links, joints, &parent_joint, ji) {
                    wheels.push(Wheel {
                        kind: WheelKind::Conventional,
                        joint: ji,
                        radius: Value::Const(r),
                        axle_offset: along,
                        radius_source: kind.into(),
                        mesh: None,
                    });
                } else {
                    rejected.push((
                        ji,
                        format!("its {kind} spins about the vertical at the reference pose (a sensor, not a wheel)"),
                    ));
                }
            }
            (None, Ok(None)) => {
                if let Some(z) = misaligned_cylinder(link, j.axis) {
                    rejected.push((ji, across(z, j, no_axis)));
                } else if full_turn(j)
                    && meshes(link).next().is_some()
                    && !is_vertical_candidate(links, joints, &parent_joint, ji)
                {
                    match mesh_wheel(link, j, options, &sink.file) {
                        Ok(Ok(m)) => wheels.push(Wheel {
                            kind: WheelKind::Conventional,
                            joint: ji,
                            radius: Value::Const(m.radius),
                            axle_offset: m.along,
                            radius_source: m.source,
                            mesh: Some(m.mesh),
                        }),
                        Ok(Err(reasons)) => skipped.push((ji, reasons.join("; "))),
                        // A joint named as a wheel must have its mesh; another (an arm's
                        // roll joint) is named below, and fails the load only when the
                        // robot has no wheel at all.
                        Err((line, m)) if wheelish(j, link) => sink.error_help(
                            line,
                            &format!("link `{}`", link.name),
                            format!("{m}; it gives the radius of wheel joint `{}`", j.name),
                            format!(
                                "give the directory holding the package with --package-path DIR (or set ROS_PACKAGE_PATH / AMENT_PREFIX_PATH), or the radius with --wheel {}=RADIUS",
                                j.name
                            ),
                        ),
                        Err((line, m)) => {
                            let line = line.map(|l| format!(" (line {l})")).unwrap_or_default();
                            skipped.push((ji, format!("its {m}{line}")));
                        }
                    }
                }
            }
        }
    }
    // A mesh wheel must touch the ground with the others at the reference pose.
    let bottom = |w: &Wheel| -> Option<f64> {
        let j = &joints[w.joint];
        let f = reference_joint_frame(links, joints, &parent_joint, w.joint)?;
        let a = f.rotate(j.axis);
        let c = f.point(j.axis.map(|x| x * w.axle_offset));
        let r = w.radius.eval(&|_| None);
        Some(c[2] - r * (1.0 - a[2] * a[2]).max(0.0).sqrt())
    };
    let ground = wheels
        .iter()
        .filter_map(bottom)
        .fold(f64::INFINITY, f64::min);
    let mut kept = Vec::new();
    for w in std::mem::take(&mut wheels) {
        let r = w.radius.eval(&|_| None);
        match (&w.mesh, bottom(&w)) {
            (Some(m), Some(b)) if b - ground > mesh_ground_tolerance(r) => skipped.push((
                w.joint,
                format!(
                    "its mesh `{}` is a disk of radius {r:.4} m, but its lowest point is {:.3} m above the lowest wheel's at the reference pose (not on the ground)",
                    m.uri,
                    b - ground
                ),
            )),
            _ => kept.push(w),
        }
    }
    wheels = kept;
    skipped.sort_by_key(|s| s.0);
    for (ji, why) in rejected {
        let j = &joints[ji];
        let el = format!("joint `{}`", j.name);
        if wheels.is_empty() {
            sink.error(
                j.line,
                &el,
                format!("no wheel found, and this rotating joint is not one: {why}"),
            );
        } else if !why.contains("vertical") {
            sink.warn(j.line, &el, format!("not taken as a wheel: {why}"));
        }
    }
    // Never a silently lost wheel: every full-turn joint with meshes that is not a wheel is
    // named, with how to give its radius.
    if !skipped.is_empty() {
        let list: Vec<String> = skipped
            .iter()
            .map(|(ji, why)| {
                let j = &joints[*ji];
                match j.line {
                    Some(l) => format!("`{}` (line {l}): {why}", j.name),
                    None => format!("`{}`: {why}", j.name),
                }
            })
            .collect();
        let help = "if one is a wheel, give its radius with --wheel JOINT=RADIUS (or an overlay file with `wheels: {JOINT: RADIUS}`), or the directory of its mesh's package with --package-path DIR";
        if wheels.is_empty() {
            sink.error_help(
                None,
                "robot",
                format!(
                    "no wheel found; these rotating joints have meshes but no wheel radius: {}",
                    list.join("; ")
                ),
                help,
            );
        } else {
            let d = crate::Diagnostic::warning(
                &sink.file,
                None,
                "robot",
                &format!(
                    "{} wheel(s) found; these rotating joints with meshes are not taken as wheels: {}",
                    wheels.len(),
                    list.join("; ")
                ),
            )
            .with_help(help);
            sink.diags.push(d);
        }
    }
    wheels
}

/// Mark the wheels named by `--roller` / overlay `rollers:` as Swedish, and warn when the
/// file suggests Swedish wheels (a mesh named mecanum/omni, a mecanum/omni Gazebo plugin)
/// but none was declared.
fn apply_rollers(
    wheels: &mut [Wheel],
    links: &[Link],
    joints: &[Joint],
    pre: &Prepass,
    options: &LoadOptions,
    sink: &mut Sink,
) {
    for o in &options.rollers {
        let el = format!("joint `{}`", o.joint);
        match joints.iter().position(|j| j.name == o.joint) {
            None => sink.error_help(
                None,
                &el,
                "roller angle names a joint that is not in the URDF",
                "give --roller JOINT=ANGLE with the name of the wheel's continuous joint",
            ),
            Some(ji) => match wheels.iter_mut().find(|w| w.joint == ji) {
                Some(w) => {
                    w.kind = WheelKind::Swedish {
                        roller: Value::Const(o.angle),
                    }
                }
                None => sink.error_help(
                    joints[ji].line,
                    &el,
                    "roller angle on a joint that is not a wheel",
                    "a Swedish wheel needs a radius too: from its geometry, or --wheel JOINT=RADIUS",
                ),
            },
        }
    }
    let help = "awr takes every wheel as a conventional disk unless told otherwise: give each Swedish wheel's roller angle with --roller JOINT=ANGLE (rad; ±pi/4 mecanum, 0 omni) or an overlay `rollers: {JOINT: ANGLE}`";
    let mut named = Vec::new();
    for w in wheels.iter() {
        if w.kind != WheelKind::Conventional {
            continue;
        }
        let j = &joints[w.joint];
        let mesh = meshes(&links[j.child]).find_map(|(s, _)| match &s.geometry {
            Geometry::Mesh { filename, .. } if crate::mesh::says_swedish(filename) => {
                Some(filename.rsplit('/').next().unwrap_or(filename).to_string())
            }
            _ => None,
        });
        if let Some(f) = mesh {
            named.push((j.line, format!("`{}` ({f})", j.name)));
        }
    }
    if let Some((line, _)) = named.first() {
        let list: Vec<&str> = named.iter().map(|(_, t)| t.as_str()).collect();
        let d = crate::Diagnostic::warning(
            &sink.file,
            *line,
            "robot",
            &format!(
                "wheels with meshes named like mecanum or omni wheels are taken as conventional wheels: {}",
                list.join(", ")
            ),
        )
        .with_help(help);
        sink.diags.push(d);
    }
    if options.rollers.is_empty() && !wheels.is_empty() {
        for (text, line) in &pre.swedish_plugins {
            let d = crate::Diagnostic::warning(
                &sink.file,
                Some(*line),
                "gazebo plugin",
                &format!("`{text}` is a mecanum or omni drive, but every wheel is taken as a conventional wheel"),
            )
            .with_help(help);
            sink.diags.push(d);
        }
    }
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
    reference_joint_frame(links, joints, parent_joint, ji)
        .is_some_and(|f| f.rotate(joints[ji].axis)[2].abs() > ANGLE_TOL.cos())
}

/// The frame of joint `ji` (after its origin) in its root link's frame at the reference
/// configuration; None on a cycle.
fn reference_joint_frame(
    links: &[Link],
    joints: &[Joint],
    parent_joint: &[Option<usize>],
    ji: usize,
) -> Option<Frame> {
    let mut f = Frame::IDENTITY;
    let mut chain = Vec::new();
    let mut link = joints[ji].parent;
    while let Some(p) = parent_joint[link] {
        // A cycle makes the walk longer than the number of links.
        if chain.len() > links.len() {
            return None;
        }
        chain.push(p);
        link = joints[p].parent;
    }
    for &p in chain.iter().rev() {
        f = f.then(&joint_origin(&joints[p]));
    }
    Some(f.then(&joint_origin(&joints[ji])))
}

/// How far (m) above the lowest wheel a mesh wheel's lowest point may be at the reference
/// pose: 2 cm, or a quarter of its radius if more. Higher, a round link on a continuous
/// joint (an arm's wrist roll) is no wheel.
fn mesh_ground_tolerance(radius: f64) -> f64 {
    (0.25 * radius).max(0.02)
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
