//! A `urdf_rs::Robot` (what the `k` crate and openrr read URDF into) as an awr model:
//! its links and joints are mapped field by field onto what awr's own reader takes from
//! the XML, and go through the same checks, conversion and assembly, so the errors are
//! the same kind (without lines: urdf-rs keeps none).
//!
//! What urdf-rs does not keep cannot reach the model: `<transmission>` (every movable
//! joint counts as actuated), gazebo plugins (no mecanum hint), whether `<axis>` was
//! written (no warning about the x default), and whether a `<limit>` bound was written
//! (a revolute joint with both bounds 0 reads as unbounded, not locked). docs/urdf-rs.md
//! lists these.

use super::{Prepass, UJoint, ULink, finish};
use crate::error::Sink;
use crate::{Geometry, JointKind, LoadErrors, LoadOptions, Robot, Shape};
use std::collections::BTreeSet;

/// Convert a robot read by urdf-rs into awr's model; `file` names it in messages and is
/// where relative mesh paths start (the URDF's path, as for [`crate::load_urdf`]).
///
/// ```
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// use awr_model::{LoadOptions, from_urdf_rs, load_urdf, urdf_rs};
/// let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/diffdrive.urdf"));
/// let urdf = urdf_rs::read_file(path)?;
/// let robot = from_urdf_rs(&urdf, "robots/diffdrive.urdf", &LoadOptions::default())?;
/// let own = load_urdf(path, &LoadOptions::default())?;
/// assert_eq!(robot.wheels.len(), own.wheels.len());
/// assert_eq!(robot.joints.len(), own.joints.len());
/// # Ok(())
/// # }
/// ```
pub fn from_urdf_rs(
    robot: &urdf_rs::Robot,
    file: &str,
    options: &LoadOptions,
) -> Result<Robot, LoadErrors> {
    let mut sink = Sink::new(file);
    let mut seen = BTreeSet::new();
    for (tag, name) in robot
        .links
        .iter()
        .map(|l| ("link", &l.name))
        .chain(robot.joints.iter().map(|j| ("joint", &j.name)))
    {
        if !seen.insert((tag, name)) {
            sink.error(
                None,
                &format!("{tag} `{name}`"),
                format!("duplicate {tag} name"),
            );
        }
    }
    for j in &robot.joints {
        let l = &j.limit;
        for (attr, v, rate) in [
            ("lower", l.lower, false),
            ("upper", l.upper, false),
            ("velocity", l.velocity, true),
            ("effort", l.effort, true),
        ] {
            if let Some(why) = super::limit_problem(v, rate) {
                sink.error(
                    None,
                    &format!("joint `{}`", j.name),
                    format!("<limit {attr}=\"{v}\"> {why}"),
                );
            }
        }
    }
    let pre = Prepass {
        links: robot.links.iter().map(link).collect(),
        joints: robot.joints.iter().map(joint).collect(),
        ..Prepass::named(&robot.name)
    };
    finish(file, &pre, options, sink)
}

fn link(l: &urdf_rs::Link) -> ULink {
    let i = &l.inertial;
    let t = &i.inertia;
    let shapes = |v: &mut dyn Iterator<Item = (&urdf_rs::Pose, &urdf_rs::Geometry)>| {
        v.map(|(o, g)| Shape {
            xyz: *o.xyz,
            rpy: *o.rpy,
            geometry: geometry(g),
        })
        .collect()
    };
    ULink {
        name: l.name.clone(),
        inertial: (
            i.mass.value,
            *i.origin.xyz,
            *i.origin.rpy,
            [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz],
        ),
        visual: shapes(&mut l.visual.iter().map(|v| (&v.origin, &v.geometry))),
        collision: shapes(&mut l.collision.iter().map(|c| (&c.origin, &c.geometry))),
    }
}

fn geometry(g: &urdf_rs::Geometry) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box { size: **size },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            filename: filename.clone(),
            scale: scale.map_or([1.0; 3], |s| *s),
            line: None,
        },
    }
}

fn joint(j: &urdf_rs::Joint) -> UJoint {
    use urdf_rs::JointType as T;
    let kind = match j.joint_type {
        T::Revolute => Some(JointKind::Revolute),
        T::Continuous => Some(JointKind::Continuous),
        T::Prismatic => Some(JointKind::Prismatic),
        T::Fixed => Some(JointKind::Fixed),
        T::Floating => Some(JointKind::Floating),
        T::Planar => Some(JointKind::Planar),
        // Refused by the conversion, as awr's reader refuses it.
        T::Spherical => None,
    };
    let l = &j.limit;
    // urdf-rs fills absent bounds with 0: both 0 reads as "not given".
    let (lower, upper) = if l.lower == 0.0 && l.upper == 0.0 {
        (None, None)
    } else {
        (Some(l.lower), Some(l.upper))
    };
    UJoint {
        name: j.name.clone(),
        kind,
        xyz: *j.origin.xyz,
        rpy: *j.origin.rpy,
        parent: j.parent.link.clone(),
        child: j.child.link.clone(),
        axis: *j.axis.xyz,
        limit: Some((lower, upper, l.velocity, l.effort)),
        mimic: j.mimic.as_ref().map(|m| m.joint.clone()),
    }
}
