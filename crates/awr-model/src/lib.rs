//! The robot description model of articulated wheeled robots (AWRs).
//!
//! A [`Robot`] is what every later stage of awr consumes: the chassis (root link), links
//! with inertials, joints with their origins (URDF `xyz`/`rpy` or D-H rows), the wheels
//! (rigid disks with one contact point), the branches (root → wheel joint paths, with shared
//! joints such as rockers recognised) and the named parameters (`l0`, `r`, `theta0`, …) that
//! survive into the symbolic stage.
//!
//! Two readers build it: [`load_urdf`] (roxmltree, every element with its line) and
//! [`load_yaml`] (the project's own format, `docs/yaml-format.md`). [`load`] picks one from
//! the file extension. Both collect every problem of a file into [`LoadErrors`].
//!
//! ```
//! let robot = awr_model::load_yaml_str(
//!     "unicycle.yaml",
//!     r#"
//! name: unicycle
//! parameters: { r: 0.1 }
//! branches:
//!   - name: main
//!     joints:
//!       - { name: wheel, type: continuous, origin: { xyz: [0, 0, 0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: r } }
//! "#,
//! )
//! .unwrap();
//! assert_eq!(robot.wheels.len(), 1);
//! assert_eq!(robot.branches[0].joints.len(), 1);
//! ```
#![warn(missing_docs)]

mod error;
pub mod geometry;
mod locate;
pub mod mesh;
mod overlay;
mod physical;
pub mod spans;
mod structure;
pub mod suspension;
mod urdf;
mod value;
mod yaml;

pub use error::{Diagnostic, LoadErrors, Severity};
pub use overlay::{LoadOptions, RollerOverride, WheelOverride};
pub use physical::{LARGE_WHEEL_RADIUS, principal_moments, roller_problem};
pub use structure::{Frame, axis_angle_deg, elementary_frame_of};
#[cfg(feature = "urdf-rs")]
pub use urdf::interop::from_urdf_rs;
/// The urdf-rs crate [`from_urdf_rs`] takes robots from (feature `urdf-rs`).
#[cfg(feature = "urdf-rs")]
pub use urdf_rs;
pub use value::{Value, parse_value};

use std::path::Path;

/// Largest description file accepted (16 MiB): anything bigger is not a robot description.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;
/// Deepest root → wheel chain accepted.
pub const MAX_CHAIN_DEPTH: usize = 64;
/// Angular tolerance (rad) of structural decisions: planar test, axis alignment.
pub const ANGLE_TOL: f64 = 0.01;
/// Length tolerance (m) of structural decisions: a 10 µm offset is no offset.
pub const LENGTH_TOL: f64 = 1e-5;
/// How far (m) a castor's lowest point may sit from the wheels' ground plane at the
/// reference pose and still count as a passive contact.
pub const CONTACT_TOL: f64 = 0.005;
/// Largest magnitude of a length (m) or angle (rad) a description may hold: no robot is
/// 10 km long, and a number above this is a typo or an attack, not a robot.
pub const MAX_LENGTH: f64 = 1e4;
/// Largest magnitude of a mass (kg) or an inertia component (kg m²) of one link.
pub const MAX_MASS: f64 = 1e6;

/// Which reader produced a [`Robot`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SourceFormat {
    /// A URDF file.
    Urdf,
    /// An awr YAML file.
    Yaml,
}

/// A complete, validated robot description.
#[derive(Debug, Clone)]
pub struct Robot {
    /// Robot name (`<robot name>` or YAML `name`).
    pub name: String,
    /// The file it came from, as the user gave it (never made absolute).
    pub file: String,
    /// Which reader produced it.
    pub format: SourceFormat,
    /// Named parameters in declaration order (symbols with default values).
    pub params: Vec<Param>,
    /// Links; `links[chassis]` is the root.
    pub links: Vec<Link>,
    /// Index of the chassis (root link) in `links`.
    pub chassis: usize,
    /// Joints in description-file order.
    pub joints: Vec<Joint>,
    /// Wheels, in the order their wheel joints appear in the file.
    pub wheels: Vec<Wheel>,
    /// One branch per wheel, same order as `wheels`.
    pub branches: Vec<Branch>,
    /// Joints named as posture joints (YAML `posture: true`, overlay or CLI), by index.
    pub posture_joints: Vec<usize>,
    /// Passive contacts: sphere or cylinder castors on fixed joints touching the ground
    /// at the reference pose. They bear no rolling constraint and are not wheels, but they
    /// hold the robot up (support polygon).
    pub passive_contacts: Vec<PassiveContact>,
    /// Warnings that did not stop the load (unused xacro expressions, defaulted axes, …).
    pub warnings: Vec<Diagnostic>,
}

/// A ball or cylinder castor (or skid) rigidly attached by a fixed joint, whose lowest
/// point lies on the ground plane of the wheels at the reference pose (within
/// [`CONTACT_TOL`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PassiveContact {
    /// The castor's link.
    pub link: usize,
    /// Joints from the chassis to the link, in chain order (its fixed joint last).
    pub joints: Vec<usize>,
    /// Centre of the shape in the link frame.
    pub center: [f64; 3],
    /// Contact point in the chassis frame at the reference pose.
    pub point: [f64; 3],
    /// Distance from the centre down to the contact point (the sphere's radius, or the
    /// cylinder's extent below its centre).
    pub radius: f64,
    /// Line of the fixed joint, when known.
    pub line: Option<usize>,
}

/// A named parameter: a symbol with a default value.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Symbol name as written in the description (`l0`, `theta0_2`).
    pub name: String,
    /// Default value (SI units, radians).
    pub value: f64,
}

/// A rigid link.
#[derive(Debug, Clone)]
pub struct Link {
    /// Link name.
    pub name: String,
    /// Mass properties, if the description has them.
    pub inertial: Option<Inertial>,
    /// Collision shapes (URDF `<collision>`).
    pub collision: Vec<Shape>,
    /// Visual shapes (URDF `<visual>`).
    pub visual: Vec<Shape>,
}

/// Mass properties of a link, in the link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: [f64; 3],
    /// Orientation of the inertia frame (roll, pitch, yaw).
    pub rpy: [f64; 3],
    /// Inertia `[ixx, ixy, ixz, iyy, iyz, izz]` (kg m²) about the COM.
    pub inertia: [f64; 6],
}

/// A geometric shape placed in a link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Position of the shape's centre in the link frame.
    pub xyz: [f64; 3],
    /// Orientation of the shape (roll, pitch, yaw).
    pub rpy: [f64; 3],
    /// The shape itself.
    pub geometry: Geometry,
}

/// Shape geometry.
#[derive(Debug, Clone, PartialEq)]
pub enum Geometry {
    /// Cylinder along its local z axis.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// Sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// Box with side lengths.
    Box {
        /// Side lengths (m).
        size: [f64; 3],
    },
    /// Capsule along its local z axis.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A mesh file, opened only to measure a wheel (`mesh` module).
    Mesh {
        /// File name as written (`package://…`, `file://…` or a path).
        filename: String,
        /// The `scale` attribute (1 1 1 when absent).
        scale: [f64; 3],
        /// 1-based line of the `<mesh>` element, when known.
        line: Option<usize>,
    },
}

/// Joint types of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Revolute with limits.
    Revolute,
    /// Revolute without limits.
    Continuous,
    /// Prismatic (sliding).
    Prismatic,
    /// Rigid connection.
    Fixed,
    /// Six-DOF floating joint (never allowed inside a branch).
    Floating,
    /// Planar joint (never allowed inside a branch).
    Planar,
}

impl JointKind {
    /// Whether the joint has a coordinate (revolute, continuous, prismatic).
    pub fn is_movable(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous | Self::Prismatic)
    }
    /// Whether the joint rotates (revolute or continuous).
    pub fn is_rotational(self) -> bool {
        matches!(self, Self::Revolute | Self::Continuous)
    }
    /// Lower-case name as in URDF.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Revolute => "revolute",
            Self::Continuous => "continuous",
            Self::Prismatic => "prismatic",
            Self::Fixed => "fixed",
            Self::Floating => "floating",
            Self::Planar => "planar",
        }
    }
}

/// One elementary rigid transform; a joint's origin is a product of these, left to right.
#[derive(Debug, Clone, PartialEq)]
pub enum Elementary {
    /// Translation by `[x, y, z]`.
    Translate([Value; 3]),
    /// Rotation about the local x axis.
    RotX(Value),
    /// Rotation about the local y axis.
    RotY(Value),
    /// Rotation about the local z axis.
    RotZ(Value),
}

/// How the origin of a joint was written (kept for printing; the transforms are in `Joint`).
#[derive(Debug, Clone, PartialEq)]
pub enum OriginForm {
    /// URDF-style `xyz` + `rpy` (fixed-axis roll, pitch, yaw): `Trans(xyz)·Rz(y)·Ry(p)·Rx(r)`.
    XyzRpy,
    /// Distal Denavit–Hartenberg row: the joint moves about the parent z axis first, then
    /// `Rot_z(θ)·Trans_z(d)·Trans_x(a)·Rot_x(α)` (docs/conventions.md, erratum 1).
    DenavitHartenberg {
        /// Link twist α.
        alpha: Value,
        /// Link length a.
        a: Value,
        /// Link offset d.
        d: Value,
        /// Joint angle offset θ.
        theta: Value,
    },
}

/// A joint: `child = parent · origin · motion(axis, q) · post`.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Joint name.
    pub name: String,
    /// Joint type.
    pub kind: JointKind,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// Fixed transform before the motion (URDF `<origin>`).
    pub origin: Vec<Elementary>,
    /// Unit axis of the motion, in the frame after `origin`.
    pub axis: [f64; 3],
    /// Fixed transform after the motion (D-H rows); empty for URDF joints.
    pub post: Vec<Elementary>,
    /// How the origin was written.
    pub form: OriginForm,
    /// Position limits and rate limit, if any.
    pub limits: Limits,
    /// Driven by an actuator.
    pub actuated: bool,
    /// Mimic relation (kept, not used by the rolling constraints).
    pub mimic: Option<String>,
    /// 1-based line of the joint element in the file, when known.
    pub line: Option<usize>,
}

impl Joint {
    /// Whether the joint is locked: a revolute or prismatic joint whose lower and upper
    /// limits are equal (URDF `lower = upper`, YAML `limits: { lower: 0, upper: 0 }`). It
    /// keeps its column in the model and sits at that value; analyses never sample it.
    pub fn locked(&self) -> bool {
        matches!(self.kind, JointKind::Revolute | JointKind::Prismatic)
            && self.limits.lower.is_finite()
            && self.limits.lower == self.limits.upper
    }
}

/// Joint limits; absent ones are infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lower position limit.
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Rate limit (rad/s or m/s).
    pub velocity: f64,
    /// Effort limit of the drive (N·m or N; URDF `<limit effort>`, YAML `limits.effort`);
    /// infinite when the description gives none.
    pub effort: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: f64::INFINITY,
            effort: f64::INFINITY,
        }
    }
}

/// A wheel: a rigid disk spun by its wheel joint, touching the ground at one point.
#[derive(Debug, Clone)]
pub struct Wheel {
    /// Index of the wheel joint (its axis is the axle `w_z`).
    pub joint: usize,
    /// Radius (a number or a named parameter).
    pub radius: Value,
    /// Offset of the disk centre along the axle from the wheel-link origin (m).
    pub axle_offset: f64,
    /// Where the radius came from (`collision cylinder`, `override`, `yaml`, …).
    pub radius_source: String,
    /// Conventional disk or Swedish wheel.
    pub kind: WheelKind,
    /// The mesh the radius was measured from, if it was.
    pub mesh: Option<MeshSource>,
}

/// A mesh file a wheel was measured from.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSource {
    /// The URI as written in the URDF.
    pub uri: String,
    /// The file it resolved to (a relative path stays relative; never made absolute).
    pub path: std::path::PathBuf,
    /// The mesh's `scale`.
    pub scale: [f64; 3],
    /// Whether it is a collision (else a visual) mesh.
    pub collision: bool,
    /// The wheel's width: the mesh's extent along the axle (m).
    pub width: f64,
}

impl MeshSource {
    /// The file name of the mesh (no directories), as generated headers list it.
    pub fn file_name(&self) -> String {
        self.uri.rsplit('/').next().unwrap_or(&self.uri).to_string()
    }
}

/// How a wheel touches the ground.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WheelKind {
    /// A conventional disk: no slip in any direction at the contact.
    Conventional,
    /// A Swedish wheel (mecanum, omni): the roller in contact turns freely about
    /// `a = cos α · c_x + sin α · c_y`, so only the velocity along `a` is constrained
    /// (α = 0: omni wheel, ±π/4: mecanum).
    Swedish {
        /// Roller angle α (rad).
        roller: Value,
    },
}

/// The joints on the path root → wheel, in chain order, wheel joint last.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Branch name (the wheel joint's name for URDF, `leg_1` style for YAML copies).
    pub name: String,
    /// Joint indices in chain order (fixed joints included), wheel joint last.
    pub joints: Vec<usize>,
    /// Index into `Robot::wheels`.
    pub wheel: usize,
}

impl Robot {
    /// Joint by name.
    pub fn joint(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
    /// Link by name.
    pub fn link(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }
    /// Parameter value by name.
    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|p| p.name == name).map(|p| p.value)
    }
    /// Numeric value of a [`Value`] with the parameters' defaults.
    pub fn value(&self, v: &Value) -> f64 {
        v.eval(&|n| self.param(n))
    }
    /// The movable joints of a branch, in chain order.
    pub fn movable_joints(&self, branch: &Branch) -> Vec<usize> {
        branch
            .joints
            .iter()
            .copied()
            .filter(|&j| self.joints[j].kind.is_movable())
            .collect()
    }
    /// Whether a joint lies on more than one branch (a rocker, a bogie).
    pub fn is_shared(&self, joint: usize) -> bool {
        self.branches
            .iter()
            .filter(|b| b.joints.contains(&joint))
            .count()
            > 1
    }
    /// The movable joints of all branches, branch by branch, chain order, each once
    /// (the columns of `Q`, docs/conventions.md).
    pub fn assembled_joints(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for b in &self.branches {
            for j in self.movable_joints(b) {
                if !out.contains(&j) {
                    out.push(j);
                }
            }
        }
        out
    }
    /// Whether the robot is planar (docs/conventions.md): at the reference configuration every
    /// non-wheel branch joint that rotates has its axis along the chassis z axis (prismatic
    /// ones horizontal or vertical) and every axle is horizontal, within [`ANGLE_TOL`].
    pub fn is_planar(&self) -> bool {
        structure::is_planar(self)
    }
}

/// Load a `.urdf` or `.yaml`/`.yml` file, choosing the reader from the extension.
pub fn load(path: &Path, options: &LoadOptions) -> Result<Robot, LoadErrors> {
    let display = path.to_string_lossy().into_owned();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let text = read_limited(path, &display)?;
    match ext.as_str() {
        "urdf" | "xml" => urdf::load_urdf_str(&display, &text, options),
        "yaml" | "yml" => yaml::load_yaml_str(&display, &text, options),
        "xacro" => Err(LoadErrors::single(
            Diagnostic::error(&display, None, "file", "this is a xacro file, not a URDF")
                .with_help(urdf::XACRO_HELP),
        )),
        _ => Err(LoadErrors::single(Diagnostic::error(
            &display,
            None,
            "file",
            "unknown file type: expected a .urdf or .yaml robot description",
        ))),
    }
}

fn read_limited(path: &Path, display: &str) -> Result<String, LoadErrors> {
    let err = |m: String| LoadErrors::single(Diagnostic::error(display, None, "file", &m));
    let meta = std::fs::metadata(path).map_err(|e| err(format!("cannot read: {e}")))?;
    if meta.len() > MAX_FILE_BYTES {
        return Err(err(format!(
            "file is {} bytes, over the {} MiB limit for a robot description",
            meta.len(),
            MAX_FILE_BYTES / (1024 * 1024)
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read: {e}")))?;
    String::from_utf8(bytes).map_err(|e| err(format!("not UTF-8 text: {e}")))
}

/// Load a URDF file.
pub fn load_urdf(path: &Path, options: &LoadOptions) -> Result<Robot, LoadErrors> {
    let display = path.to_string_lossy().into_owned();
    let text = read_limited(path, &display)?;
    urdf::load_urdf_str(&display, &text, options)
}

/// Load an awr YAML file.
pub fn load_yaml(path: &Path, options: &LoadOptions) -> Result<Robot, LoadErrors> {
    let display = path.to_string_lossy().into_owned();
    let text = read_limited(path, &display)?;
    yaml::load_yaml_str(&display, &text, options)
}

/// Load URDF text; `file` names it in messages.
pub fn load_urdf_str(file: &str, text: &str, options: &LoadOptions) -> Result<Robot, LoadErrors> {
    urdf::load_urdf_str(file, text, options)
}

/// Load awr YAML text with default options; `file` names it in messages.
pub fn load_yaml_str(file: &str, text: &str) -> Result<Robot, LoadErrors> {
    yaml::load_yaml_str(file, text, &LoadOptions::default())
}

/// Load awr YAML text with options; `file` names it in messages.
pub fn load_yaml_str_with(
    file: &str,
    text: &str,
    options: &LoadOptions,
) -> Result<Robot, LoadErrors> {
    yaml::load_yaml_str(file, text, options)
}
