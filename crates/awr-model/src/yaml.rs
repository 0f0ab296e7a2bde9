//! The awr YAML format (documented in `docs/yaml-format.md`): named parameters, branches
//! of joints with D-H rows or xyz/rpy origins, N symmetric copies of a branch about the
//! chassis z axis, shared joints through `from:`, actuated and posture flags, wheel radius.

use crate::error::Sink;
use crate::spans::{Entries, KeyLines, line_of};
use crate::structure::{Draft, assemble, norm};
use crate::value::is_identifier;
use crate::{
    Elementary, Geometry, Inertial, Joint, JointKind, Limits, Link, LoadErrors, LoadOptions,
    MAX_LENGTH, MAX_MASS, OriginForm, Param, Robot, Shape, SourceFormat, Value, Wheel, WheelKind,
    parse_value,
};
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};

#[derive(Debug, Deserialize, Clone)]
#[serde(untagged)]
enum Scalar {
    Num(f64),
    Text(String),
}

/// A parameter's value as written: anything but a number or a constant is reported.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum ParamValue {
    Num(f64),
    Text(String),
    Other(serde::de::IgnoredAny),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: String,
    #[serde(default)]
    parameters: Entries<ParamValue>,
    #[serde(default)]
    chassis: Option<LinkSpec>,
    branches: Vec<BranchSpec>,
    #[serde(default)]
    posture_joints: Vec<String>,
}

#[derive(Debug, Deserialize, Clone, Default)]
#[serde(deny_unknown_fields)]
struct LinkSpec {
    #[serde(default)]
    name: Option<String>,
    #[serde(default)]
    inertial: Option<InertialSpec>,
    #[serde(default)]
    shapes: Vec<ShapeSpec>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct InertialSpec {
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    /// `[ixx, ixy, ixz, iyy, iyz, izz]`
    #[serde(default)]
    inertia: [f64; 6],
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct ShapeSpec {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
    #[serde(default)]
    cylinder: Option<[f64; 2]>,
    #[serde(default)]
    sphere: Option<f64>,
    #[serde(default, rename = "box")]
    cuboid: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct BranchSpec {
    name: String,
    #[serde(default)]
    copies: Option<Copies>,
    #[serde(default)]
    from: Option<String>,
    joints: Vec<JointSpec>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Copies {
    count: usize,
    #[serde(default)]
    angle: Option<String>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct JointSpec {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    #[serde(default)]
    dh: Option<DhSpec>,
    #[serde(default)]
    origin: Option<OriginSpec>,
    #[serde(default)]
    axis: Option<[f64; 3]>,
    #[serde(default)]
    actuated: Option<bool>,
    #[serde(default)]
    posture: bool,
    #[serde(default)]
    limits: Option<LimitSpec>,
    #[serde(default)]
    link: Option<LinkSpec>,
    #[serde(default)]
    wheel: Option<WheelSpec>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct DhSpec {
    alpha: Scalar,
    a: Scalar,
    d: Scalar,
    theta: Scalar,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct OriginSpec {
    #[serde(default = "zeros")]
    xyz: [Scalar; 3],
    #[serde(default = "zeros")]
    rpy: [Scalar; 3],
}

fn zeros() -> [Scalar; 3] {
    [Scalar::Num(0.0), Scalar::Num(0.0), Scalar::Num(0.0)]
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct LimitSpec {
    #[serde(default)]
    lower: Option<f64>,
    #[serde(default)]
    upper: Option<f64>,
    #[serde(default)]
    velocity: Option<f64>,
    #[serde(default)]
    effort: Option<f64>,
}

#[derive(Debug, Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct WheelSpec {
    radius: Scalar,
    #[serde(default)]
    width: Option<f64>,
    /// Roller angle of a Swedish wheel (mecanum ±π/4, omni 0); absent: conventional.
    #[serde(default)]
    roller: Option<Scalar>,
}

struct Ctx {
    /// The line of every node of the file, by path.
    keys: KeyLines,
    /// Path of the joint being read (`branches.0.joints.1`), for the lines of its values.
    at: String,
    sink: Sink,
    params: Vec<Param>,
    /// Names in `params`, for lookups that stay fast with thousands of parameters.
    param_names: BTreeMap<String, f64>,
    /// Renaming of a copy's angle parameter (`theta0` → `theta0_2`).
    rename: Option<(String, String)>,
}

impl Ctx {
    fn add_param(&mut self, p: Param) {
        self.param_names.insert(p.name.clone(), p.value);
        self.params.push(p);
    }
    /// The value `what` (`dh.a`, `wheel.radius`) of the joint being read; problems are
    /// reported at the value's line (`line`, the joint's, when it has none).
    fn value(&mut self, s: &Scalar, line: Option<usize>, el: &str, what: &str) -> Value {
        let line = self.keys.line(&format!("{}.{what}", self.at)).or(line);
        let v = match s {
            Scalar::Num(n) if n.is_finite() => Value::Const(*n),
            Scalar::Num(n) => {
                self.sink
                    .error(line, el, format!("{what} is {n}: numbers must be finite"));
                return Value::ZERO;
            }
            Scalar::Text(t) => match parse_value(t) {
                Ok(v) => v,
                Err(m) => {
                    self.sink.error(line, el, format!("{what}: {m}"));
                    return Value::ZERO;
                }
            },
        };
        let v = match v {
            Value::Param { name, scale } => {
                let name = match &self.rename {
                    Some((from, to)) if *from == name => to.clone(),
                    _ => name,
                };
                if !self.param_names.contains_key(&name) {
                    let known: Vec<&str> = self.params.iter().map(|p| p.name.as_str()).collect();
                    self.sink.error_help(
                        line,
                        el,
                        format!("{what} names unknown parameter `{name}`"),
                        format!(
                            "declare it under `parameters:` (known: {})",
                            known.join(", ")
                        ),
                    );
                }
                Value::Param { name, scale }
            }
            c => c,
        };
        // No robot has a length or angle above MAX_LENGTH (a radius of 1e308 is a typo).
        let x = match &v {
            Value::Const(c) => *c,
            Value::Param { name, scale } => {
                scale * self.param_names.get(name).copied().unwrap_or(0.0)
            }
        };
        if x.abs() > MAX_LENGTH {
            self.sink.error(
                line,
                el,
                format!(
                    "{what} is {x:e}: no robot has a length or angle above {MAX_LENGTH:e} (m, rad)"
                ),
            );
            return Value::ZERO;
        }
        v
    }
}

pub(crate) fn load_yaml_str(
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
    let f: File = match crate::spans::from_str(text) {
        Ok(f) => f,
        Err(e) => {
            sink.error(
                e.line,
                "yaml",
                format!("malformed robot description: {}", e.message),
            );
            return Err(sink.finish().unwrap_err());
        }
    };
    let mut ctx = Ctx {
        keys: KeyLines::new(text),
        at: String::new(),
        sink,
        params: Vec::new(),
        param_names: BTreeMap::new(),
        rename: None,
    };
    read_parameters(&f, &mut ctx);
    let draft = build(file, &f, options, &mut ctx);
    let mut sink = ctx.sink;
    let robot = if sink.has_errors() {
        None
    } else {
        assemble(draft, &mut sink)
    };
    let warnings = sink.finish()?;
    let mut robot = robot.expect("no errors implies a robot");
    robot.warnings = warnings;
    Ok(robot)
}

fn read_parameters(f: &File, ctx: &mut Ctx) {
    for (k, v) in &f.parameters.0 {
        let name = k.value.as_str();
        let line = line_of(k);
        let el = format!("parameter `{name}`");
        if !is_identifier(name) || name.eq_ignore_ascii_case("pi") {
            ctx.sink.error(
                line,
                &el,
                "not a valid parameter name (a letter, then letters, digits or _; not `pi`)",
            );
            continue;
        }
        let value = match v {
            ParamValue::Num(n) => Some(*n),
            ParamValue::Text(s) => match parse_value(s) {
                Ok(Value::Const(c)) => Some(c),
                _ => None,
            },
            ParamValue::Other(_) => None,
        };
        match value {
            Some(x) if x.is_finite() && x.abs() > MAX_LENGTH => ctx.sink.error(
                line,
                &el,
                format!("the value {x:e} is above {MAX_LENGTH:e}: no robot has such a length or angle (m, rad)"),
            ),
            Some(x) if x.is_finite() => ctx.add_param(Param {
                name: name.to_string(),
                value: x,
            }),
            _ => ctx.sink.error(
                line,
                &el,
                "a parameter value must be a finite number (or `2*pi/3` style constant)",
            ),
        }
    }
}

/// Shapes and inertials within what a robot can have (finite, lengths ≤ `MAX_LENGTH`,
/// masses and inertias ≤ `MAX_MASS`).
fn check_magnitudes(link: &Link, line: Option<usize>, el: &str, sink: &mut Sink) {
    let mut lengths = Vec::new();
    for s in &link.collision {
        lengths.extend(s.xyz);
        lengths.extend(s.rpy);
        match &s.geometry {
            Geometry::Box { size } => lengths.extend(size),
            Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
                lengths.extend([*radius, *length])
            }
            Geometry::Sphere { radius } => lengths.push(*radius),
            Geometry::Mesh { .. } => {}
        }
    }
    let mut masses = Vec::new();
    if let Some(i) = &link.inertial {
        lengths.extend(i.com);
        masses.push(i.mass);
        masses.extend(i.inertia);
    }
    if let Some(x) = lengths.iter().find(|x| x.is_nan() || x.abs() > MAX_LENGTH) {
        sink.error(
            line,
            el,
            format!("a shape or centre of mass of the link holds {x:e}: lengths and angles must be finite and at most {MAX_LENGTH:e} (m, rad)"),
        );
    }
    if let Some(x) = masses.iter().find(|x| x.is_nan() || x.abs() > MAX_MASS) {
        sink.error(
            line,
            el,
            format!("the link's mass or inertia is {x:e}: at most {MAX_MASS:e} (kg, kg m²)"),
        );
    }
}

fn link_from(spec: &LinkSpec, default_name: String) -> Link {
    let inertial = spec.inertial.as_ref().map(|i| Inertial {
        mass: i.mass,
        com: i.com,
        rpy: [0.0; 3],
        inertia: i.inertia,
    });
    let shapes = spec
        .shapes
        .iter()
        .filter_map(|s| {
            let geometry = if let Some([radius, length]) = s.cylinder {
                Geometry::Cylinder { radius, length }
            } else if let Some(radius) = s.sphere {
                Geometry::Sphere { radius }
            } else {
                Geometry::Box { size: s.cuboid? }
            };
            Some(Shape {
                xyz: s.xyz,
                rpy: s.rpy,
                geometry,
            })
        })
        .collect();
    Link {
        name: spec.name.clone().unwrap_or(default_name),
        inertial,
        collision: shapes,
        visual: Vec::new(),
    }
}

fn build(file: &str, f: &File, options: &LoadOptions, ctx: &mut Ctx) -> Draft {
    let chassis_spec = f.chassis.clone().unwrap_or_default();
    let mut links = vec![link_from(&chassis_spec, "chassis".into())];
    let chassis_line = ctx.keys.line("chassis");
    check_magnitudes(&links[0], chassis_line, "chassis", &mut ctx.sink);
    let mut joints: Vec<Joint> = Vec::new();
    let mut wheels = Vec::new();
    let mut posture = Vec::new();
    let mut branch_names = Vec::new();
    // Joint name → index and link names, for duplicate checks and `from:`.
    let mut joint_index: BTreeMap<String, usize> = BTreeMap::new();
    let mut link_names: BTreeSet<String> = BTreeSet::from([links[0].name.clone()]);
    for (bi, b) in f.branches.iter().enumerate() {
        let bline = ctx.keys.line(&format!("branches.{bi}.name"));
        let bel = format!("branch `{}`", b.name);
        let Some(count) = branch_copies(b, bline, &bel, ctx) else {
            continue;
        };
        for k in 1..=count {
            let suffix = if b.copies.is_some() {
                format!("_{k}")
            } else {
                String::new()
            };
            let prefix_rot = copy_placement(b, k, count, &suffix, bline, &bel, ctx);
            let mut parent = 0usize;
            if let Some(from) = &b.from {
                match joint_index.get(from) {
                    Some(&j) => parent = joints[j].child,
                    None => ctx.sink.error(
                        bline,
                        &bel,
                        format!("`from: {from}` names no joint of an earlier branch"),
                    ),
                }
            }
            for (ji, js) in b.joints.iter().enumerate() {
                let name = format!("{}{suffix}", js.name);
                ctx.at = format!("branches.{bi}.joints.{ji}");
                let line = ctx.keys.line(&format!("{}.name", ctx.at));
                let el = format!("joint `{name}`");
                let duplicate = joint_index.contains_key(&name);
                if duplicate {
                    ctx.sink.error(line, &el, "duplicate joint name");
                }
                let kind = joint_kind(&js.kind, line, &el, ctx);
                let (mut origin, post, form) = placement(js, line, &el, ctx);
                if let (0, Some(r)) = (ji, &prefix_rot) {
                    origin.insert(0, r.clone());
                }
                let axis = unit_axis(js.axis, line, &el, ctx);
                let limits = joint_limits(js.limits.as_ref(), line, &el, ctx);
                let link_spec = js.link.clone().unwrap_or_default();
                let mut link = link_from(&link_spec, format!("{}_link", js.name));
                link.name = format!("{}{suffix}", link.name);
                if !link_names.insert(link.name.clone()) && !duplicate {
                    ctx.sink
                        .error(line, &el, format!("duplicate link name `{}`", link.name));
                }
                check_link(&link, line, &el, ctx);
                links.push(link);
                let child = links.len() - 1;
                let idx = joints.len();
                if let Some(w) = &js.wheel {
                    wheels.push(wheel_of(w, idx, line, &el, ctx));
                    branch_names.push((idx, format!("{}{suffix}", b.name)));
                }
                if js.posture {
                    posture.push(idx);
                }
                joint_index.entry(name.clone()).or_insert(idx);
                joints.push(Joint {
                    name,
                    kind,
                    parent,
                    child,
                    origin,
                    axis,
                    post,
                    form,
                    limits,
                    actuated: js.actuated.unwrap_or(kind.is_movable()) && kind.is_movable(),
                    mimic: None,
                    line,
                });
                parent = child;
            }
        }
    }
    ctx.rename = None;
    posture_joints(f, options, &joints, &mut posture, ctx);
    refuse_urdf_overrides(options, ctx);
    let link_lines = vec![None; links.len()];
    Draft {
        name: f.name.clone(),
        file: file.to_string(),
        format: SourceFormat::Yaml,
        params: ctx.params.clone(),
        links,
        joints,
        wheels,
        posture_joints: posture,
        link_lines,
        branch_names,
    }
}

/// How many copies of a branch to build, after checking its shape (a count in 1..=64,
/// exactly one wheel joint, the last); `None` when the branch is refused.
fn branch_copies(b: &BranchSpec, bline: Option<usize>, bel: &str, ctx: &mut Ctx) -> Option<usize> {
    let count = b.copies.as_ref().map_or(1, |c| c.count);
    if count == 0 || count > 64 {
        ctx.sink
            .error(bline, bel, "copies.count must be between 1 and 64");
        return None;
    }
    if b.joints.is_empty() {
        ctx.sink
            .error(bline, bel, "a branch needs at least its wheel joint");
        return None;
    }
    let wheel_at: Vec<usize> = b
        .joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.wheel.is_some())
        .map(|(i, _)| i)
        .collect();
    if wheel_at != [b.joints.len() - 1] {
        ctx.sink.error_help(bline, bel, "a branch must end with exactly one wheel joint (a joint with `wheel:`), and only the last joint may have one", "add `wheel: { radius: … }` to the last joint");
        return None;
    }
    Some(count)
}

/// Copy `k` of `count` of a branch with `copies:`: its angle as a parameter `{angle}_k`
/// (renamed in its values through `ctx.rename`), or a rotation about z placed before its
/// first joint when the copies name no angle.
fn copy_placement(
    b: &BranchSpec,
    k: usize,
    count: usize,
    suffix: &str,
    bline: Option<usize>,
    bel: &str,
    ctx: &mut Ctx,
) -> Option<Elementary> {
    let copy_angle = 2.0 * std::f64::consts::PI * (k - 1) as f64 / count as f64;
    ctx.rename = None;
    let mut prefix_rot = None;
    if let Some(c) = &b.copies {
        match &c.angle {
            Some(a) => {
                let pname = format!("{a}{suffix}");
                if ctx.param_names.contains_key(a) {
                    ctx.sink.error(bline, bel, format!("copies.angle `{a}` is also declared under parameters: the copies define `{a}_1`, `{a}_2`, … themselves"));
                }
                if !ctx.param_names.contains_key(&pname) {
                    ctx.add_param(Param {
                        name: pname.clone(),
                        value: copy_angle,
                    });
                }
                ctx.rename = Some((a.clone(), pname));
            }
            None if k > 1 => prefix_rot = Some(Elementary::RotZ(Value::Const(copy_angle))),
            None => {}
        }
    }
    prefix_rot
}

/// A link's inertial must be finite with a non-negative mass; its magnitudes plausible.
fn check_link(link: &Link, line: Option<usize>, el: &str, ctx: &mut Ctx) {
    let bad_inertial = link.inertial.as_ref().is_some_and(|i| {
        !(i.mass.is_finite()
            && i.mass >= 0.0
            && i.inertia.iter().chain(&i.com).all(|x| x.is_finite()))
    });
    if bad_inertial {
        ctx.sink
            .error(line, el, "link inertial must be finite with mass ≥ 0");
    } else {
        check_magnitudes(link, line, el, &mut ctx.sink);
    }
}

/// The wheel of a joint with `wheel:` (conventional, or Swedish with its roller angle).
fn wheel_of(w: &WheelSpec, joint: usize, line: Option<usize>, el: &str, ctx: &mut Ctx) -> Wheel {
    let radius = ctx.value(&w.radius, line, el, "wheel.radius");
    let _ = w.width;
    let kind = match &w.roller {
        Some(a) => WheelKind::Swedish {
            roller: ctx.value(a, line, el, "wheel.roller"),
        },
        None => WheelKind::Conventional,
    };
    Wheel {
        kind,
        joint,
        radius,
        axle_offset: 0.0,
        radius_source: "yaml".into(),
        mesh: None,
    }
}

/// The joint type of a YAML `type:` entry (an unknown one is an error, read as fixed).
fn joint_kind(kind: &str, line: Option<usize>, el: &str, ctx: &mut Ctx) -> JointKind {
    match kind {
        "revolute" => JointKind::Revolute,
        "continuous" => JointKind::Continuous,
        "prismatic" => JointKind::Prismatic,
        "fixed" => JointKind::Fixed,
        "floating" => JointKind::Floating,
        "planar" => JointKind::Planar,
        other => {
            ctx.sink.error(
                line,
                el,
                format!("unknown joint type `{other}` (revolute, continuous, prismatic, fixed)"),
            );
            JointKind::Fixed
        }
    }
}

/// A joint's placement: its origin and post transforms from a D-H row or an xyz/rpy origin.
fn placement(
    js: &JointSpec,
    line: Option<usize>,
    el: &str,
    ctx: &mut Ctx,
) -> (Vec<Elementary>, Vec<Elementary>, OriginForm) {
    match (&js.dh, &js.origin) {
        (Some(_), Some(_)) => {
            ctx.sink.error_help(
                line,
                el,
                "both `dh` and `origin` given",
                "a joint's placement is either a D-H row or an xyz/rpy origin",
            );
            (Vec::new(), Vec::new(), OriginForm::XyzRpy)
        }
        (Some(dh), None) => {
            let alpha = ctx.value(&dh.alpha, line, el, "dh.alpha");
            let a = ctx.value(&dh.a, line, el, "dh.a");
            let d = ctx.value(&dh.d, line, el, "dh.d");
            let theta = ctx.value(&dh.theta, line, el, "dh.theta");
            let mut post = Vec::new();
            if !theta.is_zero() {
                post.push(Elementary::RotZ(theta.clone()));
            }
            if !d.is_zero() || !a.is_zero() {
                post.push(Elementary::Translate([a.clone(), Value::ZERO, d.clone()]));
            }
            if !alpha.is_zero() {
                post.push(Elementary::RotX(alpha.clone()));
            }
            (
                Vec::new(),
                post,
                OriginForm::DenavitHartenberg { alpha, a, d, theta },
            )
        }
        (None, Some(o)) => {
            let xyz = [0, 1, 2].map(|i| ctx.value(&o.xyz[i], line, el, "origin.xyz"));
            let rpy = [0, 1, 2].map(|i| ctx.value(&o.rpy[i], line, el, "origin.rpy"));
            let mut e = Vec::new();
            if xyz.iter().any(|v| !v.is_zero()) {
                e.push(Elementary::Translate(xyz));
            }
            let [r, p, y] = rpy;
            for (v, mk) in [
                (y, Elementary::RotZ as fn(Value) -> Elementary),
                (p, Elementary::RotY),
                (r, Elementary::RotX),
            ] {
                if !v.is_zero() {
                    e.push(mk(v));
                }
            }
            (e, Vec::new(), OriginForm::XyzRpy)
        }
        (None, None) => (Vec::new(), Vec::new(), OriginForm::XyzRpy),
    }
}

/// The joint axis made a unit vector (z when not given); a NaN or zero axis is an error.
fn unit_axis(axis: Option<[f64; 3]>, line: Option<usize>, el: &str, ctx: &mut Ctx) -> [f64; 3] {
    let mut axis = axis.unwrap_or([0.0, 0.0, 1.0]);
    let n = norm(axis);
    if !axis.iter().all(|x| x.is_finite()) {
        ctx.sink
            .error(line, el, "axis holds a NaN or infinite number");
    } else if n < 1e-12 {
        ctx.sink.error(line, el, "zero-length axis");
    } else {
        axis = axis.map(|x| x / n);
    }
    axis
}

/// A joint's limits (a key left out is no limit); non-finite or inconsistent ones are an error.
fn joint_limits(l: Option<&LimitSpec>, line: Option<usize>, el: &str, ctx: &mut Ctx) -> Limits {
    let mut limits = Limits::default();
    if let Some(l) = l {
        limits.lower = l.lower.unwrap_or(f64::NEG_INFINITY);
        limits.upper = l.upper.unwrap_or(f64::INFINITY);
        limits.velocity = l.velocity.unwrap_or(f64::INFINITY);
        limits.effort = l.effort.unwrap_or(f64::INFINITY);
        // `.inf`/`.nan` would silently read as "no limit": leave the key out.
        let given = [l.lower, l.upper, l.velocity, l.effort];
        if given.iter().flatten().any(|x| !x.is_finite())
            || limits.lower > limits.upper
            || limits.velocity <= 0.0
            || limits.effort <= 0.0
        {
            ctx.sink.error(
            line,
            el,
            "limits must be finite (leave a key out for no limit) and satisfy lower ≤ upper, velocity > 0 and effort > 0",
        );
        }
    }
    limits
}

/// The posture joints named under `posture_joints:` and in the load options, after the
/// joints' own `posture: true`.
fn posture_joints(
    f: &File,
    options: &LoadOptions,
    joints: &[Joint],
    posture: &mut Vec<usize>,
    ctx: &mut Ctx,
) {
    let in_file = f
        .posture_joints
        .iter()
        .enumerate()
        .map(|(i, p)| (Some(i), p));
    let given = options.posture_joints.iter().map(|p| (None, p));
    for (i, p) in in_file.chain(given) {
        match joints.iter().position(|j| &j.name == p) {
            Some(i) if !posture.contains(&i) => posture.push(i),
            Some(_) => {}
            None => {
                let line = i.and_then(|i| ctx.keys.line(&format!("posture_joints.{i}")));
                ctx.sink
                    .error(line, &format!("joint `{p}`"), "posture joint not found");
            }
        }
    }
}

/// `--wheel` and `--roller` are for URDF files: a YAML file gives them in its `wheel:` entries.
fn refuse_urdf_overrides(options: &LoadOptions, ctx: &mut Ctx) {
    for o in &options.wheels {
        ctx.sink.error(
            None,
            &format!("joint `{}`", o.joint),
            "--wheel overrides are for URDF files; give the radius in the YAML `wheel:` entry",
        );
    }
    for o in &options.rollers {
        ctx.sink.error(
            None,
            &format!("joint `{}`", o.joint),
            "--roller is for URDF files; give the roller angle in the YAML `wheel: { radius, roller }` entry",
        );
    }
}
