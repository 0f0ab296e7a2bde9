//! awr-physics: a rigid-body plant for awr-sim on rapier3d (f64). The robot description
//! (awr-model) becomes one reduced-coordinate multibody — the chassis a free root, every
//! joint of the tree a multibody joint (revolute, prismatic or fixed; joints on no branch
//! held fixed; a Swedish wheel a free sphere on a spherical impulse joint, [`swedish`]) with the
//! description's inertias — on a ground plane with Coulomb friction, so the wheels *can*
//! slip. Each
//! actuated joint has a torque-limited velocity drive: the simulator's PI loop gives the
//! drive a rate `u`, the drive applies `τ = clamp(K_d (u − v), ±effort)`: by default as
//! rapier's multibody joint motor, solved implicitly with the contacts, so one physics step
//! per 1 ms control step is stable ([`DriveModel`]). Ground truth (pose, joint angles,
//! rates), the physical slip of every wheel (the velocity of its material point at the
//! contact) and the torques come back through awr-sim's
//! [`Plant`] trait; rates and slip are finite differences of the engine's poses over each
//! control step ([`RapierPlant::wheel_slip_vectors`] says why). docs/simulation.md ("The
//! rapier plant") gives every choice and value.
//!
//! The multibody is built from awr-model directly, not through rapier3d-urdf: the same path
//! serves YAML and URDF robots, and it uses what awr-model already resolved (D-H rows,
//! overlays, mesh-wheel radii, the wheel and passive-contact detection) that a URDF importer
//! would have to redo.
#![warn(missing_docs)]

mod merge;
pub mod payload;
pub mod rover;
mod swedish;

use awr_model::{Diagnostic, Frame, Geometry, JointKind, Robot};
use awr_sim::{Measurement, Plant, PlantState, SimError, StageLaw};
use rapier3d_f64::prelude::*;

/// Wheel collider shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelShape {
    /// A sphere of the wheel's radius at the wheel centre (one contact point, smooth rolling).
    Sphere,
    /// The wheel's disk as a cylinder of its radius and width (rapier's cylinder–plane
    /// contact).
    Cylinder,
}

/// How the joint drives apply their torque `τ = clamp(K_d (u − v), ±effort)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveModel {
    /// rapier's multibody joint velocity motor (force-based: damping `K_d`, target rate `u`,
    /// max force the effort limit), solved inside the constraint solver with the contacts,
    /// so `v` is the rate at the end of each solver substep (implicit in `v`).
    Implicit,
    /// Torques computed by awr from the engine's joint rate at the start of every physics
    /// substep and applied to the two bodies as external torques (explicit in `v`).
    Explicit,
}

/// The choices of the rapier plant (defaults: [`PhysicsOptions::default`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsOptions {
    /// Friction coefficient of wheel–ground contact (the ground's and the wheels'; combined
    /// by rapier's default average, so this is the pair's μ). Default 0.8.
    pub mu: f64,
    /// Physics steps (`PhysicsWorld::step` calls) per control step (default 1).
    pub substeps: usize,
    /// rapier's solver iterations per physics step (`num_solver_iterations`: each is a
    /// substep of the TGS solver, with the multibody's mass matrix recomputed; default 3).
    pub solver_iterations: usize,
    /// Projected Gauss–Seidel sweeps inside each solver iteration
    /// (`num_internal_pgs_iterations`; default 2).
    pub pgs_iterations: usize,
    /// How the drives apply their torque (default [`DriveModel::Implicit`]).
    pub drive: DriveModel,
    /// Solve friction in the biased (position-correcting) pass of each solver iteration too,
    /// not only in the relaxation pass (rapier's `friction_in_bias_pass`; default true: with
    /// one physics step per control step, friction solved once per iteration lets the drives
    /// push the wheels through it, and the wheels slide).
    pub friction_in_bias_pass: bool,
    /// Wheel collider (default [`WheelShape::Sphere`]).
    pub wheel_shape: WheelShape,
    /// Drive time constant τ (s): `K_d = I_j / τ` with `I_j` the joint's inertia (the links
    /// beyond it about its axis, [`joint_inertias`]), so an unloaded drive is the kinematic
    /// plant's first-order lag; a loaded one (a wheel pushing the robot) is slower. Default
    /// 5 ms, the paper scenario's `actuator.tau` (the CLI passes the scenario's).
    pub drive_tau: f64,
    /// Reflected rotor inertia of each actuated joint's drive (the motor behind its gearbox),
    /// added to the joint's dof as rapier's armature (kg·m², kg for prismatic joints; default
    /// 0.01, e.g. a 1e-6 kg·m² rotor behind a 100:1 gearbox). It makes the drives stiff
    /// against the load the other joints and the ground put on them, as geared drives are.
    /// A wheel fixed to the chassis gets more where the robot is heavy
    /// ([`default_wheel_armature`]).
    pub armature: f64,
    /// Effort limit for a wheel joint whose description gives none (N·m; default 5), raised
    /// to twice the torque that slips a wheel under its share of the weight where that is
    /// more ([`default_wheel_effort`]).
    pub wheel_effort: f64,
    /// Effort limit for any other actuated joint whose description gives none (N·m or N;
    /// default 20).
    pub joint_effort: f64,
    /// Extra mass on the chassis at its origin (kg; the payload sweep). Default 0.
    pub payload: f64,
    /// Masses carried on the chassis at points of its frame over time spans ([`payload`]:
    /// `awr plan`'s payload phases). Default none.
    pub payload_phases: Vec<payload::PayloadPhase>,
    /// Gravity (m/s², default 9.81).
    pub gravity: f64,
}

impl Default for PhysicsOptions {
    fn default() -> Self {
        PhysicsOptions {
            mu: 0.8,
            substeps: 1,
            solver_iterations: 3,
            pgs_iterations: 2,
            drive: DriveModel::Implicit,
            friction_in_bias_pass: true,
            wheel_shape: WheelShape::Sphere,
            drive_tau: 0.005,
            armature: 0.01,
            wheel_effort: 5.0,
            joint_effort: 20.0,
            payload: 0.0,
            payload_phases: Vec::new(),
            gravity: 9.81,
        }
    }
}

/// Solver iterations per physics step for a robot with Swedish wheels (the other robots'
/// default is 3; see [`swedish`]). Each is a short TGS substep. The spheres are free bodies
/// on impulse joints, out of the multibody, so an iteration no longer recomputes a
/// multibody mass matrix for them (with the spheres as multibody links that update was 64 %
/// of the mecanum's time). On `robots/mecanum.yaml`'s default lap (Scheme I, after the
/// transient, [`SWEDISH_CONTACT_HZ`]) 32 iterations gave path RMS 0.016 mm and physical slip
/// RMS 6.9·10⁻⁴ m/s; at 600 Hz contacts 16 iterations 0.17 mm and 2.0·10⁻³ m/s, 8
/// 0.71 mm and 8.3·10⁻³ m/s.
pub const SWEDISH_SOLVER_ITERATIONS: usize = 32;

/// Physics steps per control step at least, for a robot with Swedish wheels (as for the
/// other robots: 1; see [`swedish`]). Splitting the step into world steps buys less than
/// the same number of solver iterations inside one: 2 steps of 8 iterations gave the
/// mecanum lap a slip RMS of 3.1·10⁻³ m/s, 1 step of 16 1.2·10⁻³ m/s.
pub const SWEDISH_SUBSTEPS: usize = 1;

/// The natural frequency (Hz) of the contacts of a robot with Swedish wheels (rapier's
/// default: 30 Hz, 60 Hz against a fixed body; see [`swedish`]). The contact's softness acts
/// on the sphere's own mass, so the default let the spheres sink ~5 mm under the chassis and
/// roll on a smaller radius. On the mecanum lap (32 iterations): path RMS 0.42 mm at 300 Hz,
/// 0.098 at 600, 0.034 at 1000, 0.016 at 2000, 0.015 at 4000; slip RMS 2.0·10⁻³, 7.4·10⁻⁴,
/// 4.0·10⁻⁴, 6.9·10⁻⁴, 2.2·10⁻³ m/s; at the default 12 mm and 4.9·10⁻² m/s.
pub const SWEDISH_CONTACT_HZ: f64 = 2000.0;

/// Mass given to a link the description gives no inertial (a massless D-H frame): 1 g, a
/// 1 cm sphere's inertia, so no body of the multibody is massless.
pub const MIN_MASS: f64 = 1e-3;

/// The robot's colliders (wheels, castor balls, skids) touch the ground only, never each
/// other: the two wheels of a PR2 caster are spheres of radius 0.079 m whose centres are
/// 0.098 m apart, and overlapping they rubbed against each other with the wheels' friction,
/// which locked the wheels' differential and with it the caster's steering
/// (docs/simulation.md).
const ROBOT_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_1, Group::GROUP_2, InteractionTestMode::And);

/// The ground's collision groups: it touches the robot's colliders.
const GROUND_GROUPS: InteractionGroups =
    InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);

/// A column's joint in the engine: a link of the robot's multibody, or (a Swedish wheel's
/// sphere, [`swedish`]) an impulse joint between two free bodies, the carrier and the sphere.
#[derive(Clone, Copy)]
enum ColumnJoint {
    Multibody(MultibodyJointHandle),
    Impulse {
        joint: ImpulseJointHandle,
        parent: RigidBodyHandle,
    },
}

struct WheelInfo {
    body: RigidBodyHandle,
    /// Disk centre in the wheel link frame.
    centre: Vector,
    /// Axle in the wheel link frame.
    axle: Vector,
    radius: f64,
    /// A Swedish wheel's sphere: it tumbles with the rollers, so its contact is the point
    /// straight below its centre, not the lowest point of a disk about `axle`.
    sphere: bool,
}

/// The rapier plant of one robot.
pub struct RapierPlant {
    world: PhysicsWorld,
    robot: Robot,
    options: PhysicsOptions,
    /// The ground it was built on (`None`: the plane z = 0), for [`Plant::reset`]'s rebuild.
    ground: Option<ColliderBuilder>,
    /// Per link, the rigid body that carries it (its own, or its parent's when it is held
    /// fixed: [`merge`]).
    links: Vec<RigidBodyHandle>,
    /// Which links own their bodies, and every link's pose in its body.
    bodies: merge::LinkBodies,
    /// The multibody's root, whose pose is the chassis pose: the chassis link's body, or
    /// the anchor it is fixed to when its centre of mass is off its origin ([`root_anchor`]).
    chassis: RigidBodyHandle,
    /// Per model column: the child body of the joint (its multibody joint handle).
    columns: Vec<RigidBodyHandle>,
    /// Per column: the joint (its motor is the implicit drive): a multibody joint, or a
    /// Swedish wheel's impulse joint ([`swedish`]).
    joints: Vec<ColumnJoint>,
    /// Per column: prismatic (else revolute).
    prismatic: Vec<bool>,
    actuated: Vec<bool>,
    effort: Vec<f64>,
    kd: Vec<f64>,
    /// Per column: the drive's armature (a wheel fixed to the chassis:
    /// [`default_wheel_armature`]; else [`PhysicsOptions::armature`]).
    armature: Vec<f64>,
    wheels: Vec<WheelInfo>,
    /// Per column: the spherical joint of a Swedish wheel ([`swedish`]).
    swedish: Vec<Option<swedish::SwedishJoint>>,
    state: PlantState,
    /// Mean drive torque over the last control step, per column.
    torque: Vec<f64>,
    /// What the measurement needs from the start of the control step ([`StepStart`]).
    start: StepStart,
    /// Per wheel, the horizontal velocity of its material point at the contact over the last
    /// control step (m/s; zero after `reset`).
    slip: Vec<[f64; 2]>,
    /// Per payload phase, its body ([`payload`]).
    payloads: Vec<RigidBodyHandle>,
}

/// The engine's state at the start of a control step, for the finite differences that give
/// the measured rates and slip at its end.
#[derive(Default)]
struct StepStart {
    /// Per column, the joint value (a Swedish wheel's integrated angle).
    q: Vec<f64>,
    /// Per column, a Swedish wheel's sphere rotation relative to its carrier.
    rel: Vec<Rotation>,
    /// Per wheel, the material point at the contact: in the wheel body's frame and in the
    /// world.
    contact: Vec<(Vector, Vector)>,
}

fn vec3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

fn pose_of(f: &Frame) -> Pose {
    let m = Matrix::from_cols(
        Vector::new(f.r[0][0], f.r[1][0], f.r[2][0]),
        Vector::new(f.r[0][1], f.r[1][1], f.r[2][1]),
        Vector::new(f.r[0][2], f.r[1][2], f.r[2][2]),
    );
    Pose::from_parts(vec3(f.p), Rotation::from_mat3(&m).normalize())
}

/// A rotation taking the x axis to `a` (unit).
fn x_to(a: Vector) -> Rotation {
    Rotation::from_rotation_arc(Vector::X, a.normalize())
}

/// A wheel's width: its collision cylinder's length, else a fifth of its radius.
fn wheel_width(robot: &Robot, w: &awr_model::Wheel) -> f64 {
    robot.links[robot.joints[w.joint].child]
        .collision
        .iter()
        .find_map(|s| match s.geometry {
            Geometry::Cylinder { length, .. } => Some(length),
            _ => None,
        })
        .unwrap_or(0.2 * robot.value(&w.radius))
}

/// The effort limit of a wheel whose description gives none: [`PhysicsOptions::wheel_effort`],
/// or twice the torque that slips a wheel carrying an equal share of the robot's weight,
/// `2 μ m g r / n` (mean radius), whichever is larger — a drive sized for traction.
pub fn default_wheel_effort(robot: &Robot, options: &PhysicsOptions) -> f64 {
    let n = robot.wheels.len();
    if n == 0 {
        return options.wheel_effort;
    }
    let r = robot
        .wheels
        .iter()
        .map(|w| robot.value(&w.radius))
        .sum::<f64>()
        / n as f64;
    let slip = options.mu * robot_mass(robot, options) * options.gravity * r / n as f64;
    options.wheel_effort.max(2.0 * slip)
}

/// The robot's mass as the plant builds it (kg): every link's (a link without an inertial
/// [`MIN_MASS`]) and the payload.
fn robot_mass(robot: &Robot, options: &PhysicsOptions) -> f64 {
    robot
        .links
        .iter()
        .map(|l| match &l.inertial {
            Some(i) if i.mass > 0.0 => i.mass,
            _ => MIN_MASS,
        })
        .sum::<f64>()
        + options.payload
}

/// Whether wheel joint `joint` is a conventional wheel fixed to the chassis: its branch has
/// no movable joint but the wheel's own (a skid-steer's, a differential drive's, a car's
/// rear wheels), so it slides sideways whenever the robot turns about a point off its
/// axle line.
fn fixed_wheel(robot: &Robot, joint: usize) -> bool {
    robot.branches.iter().any(|b| {
        b.joints.last() == Some(&joint)
            && matches!(
                robot.wheels[b.wheel].kind,
                awr_model::WheelKind::Conventional
            )
            && b.joints
                .iter()
                .all(|&j| j == joint || robot.joints[j].kind == JointKind::Fixed)
    })
}

/// The drive armature of a wheel fixed to the chassis, of radius `radius` (kg·m²):
/// [`PhysicsOptions::armature`], or the robot's mass `m` reflected to the wheel's axle,
/// `m r²`, whichever is larger — so the wheel's contact is at least as heavy along its
/// rolling direction as sideways. rapier solves a contact's two friction directions each
/// with its own effective mass and then scales the pair into the friction disk, so its
/// friction force is `−diag(m_roll, m_side) · slip` capped, not `−μ N` along the slip: with
/// the rolling direction light (the wheel spinning on its own inertia, `(I_w + J_a) / r²`,
/// about 1 kg for the Husky's wheels at the 0.01 kg·m² default) and the sideways one heavy
/// (the chassis), a sliding wheel's friction pointed up to 55° off its slip and a
/// skid-steer's turning at constant tread speeds oscillated (docs/simulation.md, "Every
/// robot", the Husky). A geared wheel motor has this much reflected inertia (a 10⁻⁴ kg·m²
/// rotor behind an 80:1 gearbox: 0.64 kg·m²). Only wheels fixed to the chassis get it: a
/// steered or castor wheel does not scrub sideways, and the PR2's casters, steered by
/// their wheels' differential, could not spin that inertia with their 7 N·m drives (path
/// RMS 0.03 → 599 mm).
pub fn default_wheel_armature(robot: &Robot, options: &PhysicsOptions, radius: f64) -> f64 {
    options
        .armature
        .max(robot_mass(robot, options) * radius * radius)
}

/// Collision boxes of links on fixed joints whose lowest corner is within 5 mm of the
/// wheels' ground plane at the reference configuration (a TurtleBot's skid): `(link, centre
/// in the link frame, rotation in the link frame, half extents, the corners within 5 mm of
/// the ground in the chassis frame)`. awr-model counts spheres
/// and cylinders as passive contacts; a box only matters to the rigid-body plant, which
/// would otherwise let the robot tip over onto nothing.
type BoxSkid = (usize, Vector, Rotation, Vector, Vec<[f64; 3]>);

fn box_skids(robot: &Robot) -> Vec<BoxSkid> {
    let wheel_links: Vec<usize> = robot
        .wheels
        .iter()
        .map(|w| robot.joints[w.joint].child)
        .collect();
    let q0 = vec![0.0; robot.assembled_joints().len()];
    let ground = awr_model::geometry::contact_points(robot, &q0)
        .iter()
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    if !ground.is_finite() {
        return Vec::new();
    }
    let (_, frames) = robot.frames(&|_| 0.0);
    let mut out = Vec::new();
    for j in &robot.joints {
        if j.kind != JointKind::Fixed || wheel_links.contains(&j.child) {
            continue;
        }
        let link_pose = pose_of(&frames[j.child]);
        for s in &robot.links[j.child].collision {
            let Geometry::Box { size } = s.geometry else {
                continue;
            };
            let local = pose_of(&Frame::from_xyz_rpy(s.xyz, s.rpy));
            let half = vec3(size) * 0.5;
            let world = link_pose * local;
            let corners: Vec<Vector> = (0..8)
                .map(|k| {
                    let c = Vector::new(
                        if k & 1 == 0 { -half.x } else { half.x },
                        if k & 2 == 0 { -half.y } else { half.y },
                        if k & 4 == 0 { -half.z } else { half.z },
                    );
                    world.transform_point(c)
                })
                .collect();
            let low = corners.iter().map(|c| c.z).fold(f64::INFINITY, f64::min);
            if (low - ground).abs() <= 5e-3 {
                let down = corners
                    .iter()
                    .filter(|c| c.z - low <= 5e-3)
                    .map(|c| [c.x, c.y, c.z])
                    .collect();
                out.push((j.child, local.translation, local.rotation, half, down));
            }
        }
    }
    out
}

/// What keeps `robot` from tracking on the rapier plant, found before it runs: each a
/// sentence naming the joint or link and the reason (the CLI prints them as warnings).
///
/// - The centre of mass (at the reference configuration, from the inertials) on the edge
///   of the support polygon of the wheels, castors and box skids, or outside it, or a support that is
///   a line: the rigid body tips over (`tests/fixtures/analyze/twosteer.yaml`, two steered
///   wheels on the chassis axis and one castor at the side, rolled over on rapier and drove
///   on upside down; docs/simulation.md).
/// - A wheel whose contact is more than 5 mm above the lowest one at the reference
///   configuration: it does not reach the ground.
pub fn physical_warnings(robot: &Robot) -> Vec<String> {
    use awr_model::geometry as g;
    let mut out = Vec::new();
    let q0 = vec![0.0; robot.assembled_joints().len()];
    let contacts = g::contact_points(robot, &q0);
    let passive = g::passive_points(robot, &q0);
    let ground = contacts
        .iter()
        .chain(&passive)
        .map(|p| p[2])
        .fold(f64::INFINITY, f64::min);
    for (w, c) in robot.wheels.iter().zip(&contacts) {
        let gap = c[2] - ground;
        if gap > 5e-3 {
            out.push(format!(
                "wheel joint `{}`: its contact is {:.1} mm above the lowest contact at the reference configuration, so on the rapier plant it does not reach the ground and cannot drive or steer the robot",
                robot.joints[w.joint].name,
                gap * 1e3
            ));
        }
    }
    // The contacts on the ground, named: wheels by their joint, castors by their link.
    let named: Vec<([f64; 2], String)> = robot
        .wheels
        .iter()
        .zip(&contacts)
        .filter(|(_, c)| c[2] - ground <= 5e-3)
        .map(|(w, c)| {
            (
                [c[0], c[1]],
                format!("wheel joint `{}`", robot.joints[w.joint].name),
            )
        })
        .chain(robot.passive_contacts.iter().zip(&passive).map(|(pc, c)| {
            (
                [c[0], c[1]],
                format!("castor `{}`", robot.links[pc.link].name),
            )
        }))
        .chain(
            box_skids(robot)
                .into_iter()
                .flat_map(|(link, _, _, _, down)| {
                    let name = format!("skid `{}`", robot.links[link].name);
                    down.into_iter().map(move |c| ([c[0], c[1]], name.clone()))
                }),
        )
        .collect();
    let xy: Vec<[f64; 2]> = named.iter().map(|(p, _)| *p).collect();
    let hull = g::convex_hull(&xy);
    let Some((_, com)) = g::center_of_mass(robot, &q0) else {
        return out;
    };
    let name_of = |p: [f64; 2]| {
        named
            .iter()
            .find(|(c, _)| (c[0] - p[0]).abs() < 1e-9 && (c[1] - p[1]).abs() < 1e-9)
            .map_or_else(|| "a contact".to_string(), |(_, n)| n.clone())
    };
    match g::stability_margin(&hull, [com[0], com[1]]) {
        None if !xy.is_empty() => out.push(format!(
            "the robot touches the ground along one line only ({}): on the rapier plant it tips over; add a castor off that line",
            named.iter().map(|(_, n)| n.as_str()).collect::<Vec<_>>().join(", ")
        )),
        Some(m) if m <= 1e-3 => {
            // The edge nearest the centre of mass.
            let k = hull.len();
            let dist = |i: usize| {
                let (a, b) = (hull[i], hull[(i + 1) % k]);
                let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
                let len = (ex * ex + ey * ey).sqrt().max(1e-12);
                ((com[0] - a[0]) * ey - (com[1] - a[1]) * ex).abs() / len
            };
            let i = (0..k)
                .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
                .unwrap_or(0);
            out.push(format!(
                "the centre of mass ({:.3}, {:.3}) m is {} the support polygon of the wheels and castors (stability margin {:.3} m, at the edge from the {} to the {}): on the rapier plant the robot tips over; add a castor beyond that edge or move the mass",
                com[0],
                com[1],
                if m < -1e-3 { "outside" } else { "on the edge of" },
                m,
                name_of(hull[i]),
                name_of(hull[(i + 1) % k])
            ));
        }
        _ => {}
    }
    out
}

/// `robot` with a uniform disk (its radius and width at 500 kg/m³, the default Swedish
/// wheel's density) as the inertial of every conventional wheel link the description gives
/// none. With the 1 g of other massless links a wheel is 10⁴ times lighter than the chassis
/// it carries: rapier's solver then spins a passive wheel against the ground (a castor of
/// `tests/fixtures/analyze/twosteer.yaml` turned at 800 rad/s and pushed the robot off its
/// path; docs/simulation.md). A Swedish wheel's sphere has its own default ([`swedish`]).
fn with_default_wheel_inertials(robot: &Robot) -> Robot {
    let mut out = robot.clone();
    let value = |v: &awr_model::Value| robot.value(v);
    for w in &robot.wheels {
        if w.kind != awr_model::WheelKind::Conventional {
            continue;
        }
        let j = &robot.joints[w.joint];
        let link = &mut out.links[j.child];
        if link.inertial.as_ref().is_some_and(|i| i.mass > 0.0) {
            continue;
        }
        let post_inv = pose_of(&awr_model::elementary_frame_of(&j.post, &value)).inverse();
        let a = (post_inv.rotation * vec3(j.axis)).normalize();
        let centre = post_inv.transform_point(vec3(j.axis) * w.axle_offset);
        let (r, width) = (robot.value(&w.radius), wheel_width(robot, w));
        let m = swedish::DEFAULT_WHEEL_DENSITY * std::f64::consts::PI * r * r * width;
        let (along, across) = (0.5 * m * r * r, m * (0.25 * r * r + width * width / 12.0));
        let i = |p: usize, q: usize| {
            let d = if p == q { across } else { 0.0 };
            d + (along - across) * a[p] * a[q]
        };
        link.inertial = Some(awr_model::Inertial {
            mass: m,
            com: [centre.x, centre.y, centre.z],
            rpy: [0.0; 3],
            inertia: [i(0, 0), i(0, 1), i(0, 2), i(1, 1), i(1, 2), i(2, 2)],
        });
    }
    out
}

fn diag(file: &str, element: &str, msg: &str) -> Diagnostic {
    Diagnostic::error(file, None, element, msg)
}

impl RapierPlant {
    /// Build the multibody of `robot`. Fails (naming the element) on a joint kind the plant
    /// cannot build (floating or planar joints inside the tree) and on a Swedish wheel it
    /// cannot model ([`swedish`]: rollers along the axle, a vertical axle, links carried by
    /// the wheel).
    pub fn new(robot: &Robot, options: &PhysicsOptions) -> Result<Self, Diagnostic> {
        Self::build(robot, options, None)
    }

    /// [`Self::new`] on `ground` (a heightfield) instead of the plane z = 0.
    fn build(
        robot: &Robot,
        options: &PhysicsOptions,
        ground: Option<ColliderBuilder>,
    ) -> Result<Self, Diagnostic> {
        let robot = &with_default_wheel_inertials(robot);
        let file = robot.file.as_str();
        let mut swedish_of = swedish_joints(robot)?;
        let assembled = robot.assembled_joints();
        let any_swedish = swedish_of.iter().any(Option::is_some);
        let mut world = new_world(options, any_swedish);
        // Bodies at the reference configuration with the chassis at the origin; `reset`
        // places them.
        let (_, link_frames) = robot.frames(&|_| 0.0);
        let keep: Vec<bool> = swedish_of.iter().map(Option::is_some).collect();
        let bodies = merge::link_bodies(robot, &assembled, &keep, &link_frames);
        let link_mass = link_masses(robot, &swedish_of, options);
        let min_inertia = 0.4 * MIN_MASS * 0.01 * 0.01;
        let fallback = MassProperties::new(Vector::ZERO, MIN_MASS, Vector::splat(min_inertia));
        let body_mass = merge::body_masses(&bodies, &link_mass, fallback);
        let mut own = vec![None; robot.links.len()];
        for (i, mp) in body_mass.iter().enumerate() {
            let Some(mp) = mp else { continue };
            let rb = RigidBodyBuilder::dynamic()
                .pose(pose_of(&link_frames[i]))
                .additional_mass_properties(*mp)
                .can_sleep(false)
                .build();
            own[i] = Some(world.insert_body(rb));
        }
        let links: Vec<RigidBodyHandle> = bodies
            .body_link
            .iter()
            .map(|&b| own[b].expect("every body link owns a body"))
            .collect();
        let chassis = match body_mass[robot.chassis] {
            Some(mp) if mp.local_com.length() > ROOT_COM_OFFSET => root_anchor(
                &mut world,
                links[robot.chassis],
                &link_frames[robot.chassis],
            ),
            _ => links[robot.chassis],
        };
        let mut columns = Vec::new();
        let mut joints = Vec::new();
        let mut prismatic = Vec::new();
        let mut actuated = Vec::new();
        let mut effort = Vec::new();
        let mut armature = Vec::new();
        let handle_of = insert_joints(&mut world, robot, &bodies, &links, &swedish_of, &assembled)?;
        let mut swedish = Vec::new();
        let wheel_effort = default_wheel_effort(robot, options);
        for &ji in &assembled {
            let j = &robot.joints[ji];
            swedish.push(swedish_of[ji].take());
            columns.push(links[j.child]);
            joints.push(handle_of[ji].ok_or_else(|| {
                diag(
                    file,
                    &format!("joint `{}`", j.name),
                    "is not connected to the chassis",
                )
            })?);
            prismatic.push(j.kind == JointKind::Prismatic);
            actuated.push(j.actuated);
            let wheel = robot.wheels.iter().find(|w| w.joint == ji);
            let is_wheel = wheel.is_some();
            armature.push(match wheel {
                Some(w) if fixed_wheel(robot, ji) => {
                    default_wheel_armature(robot, options, robot.value(&w.radius))
                }
                _ => options.armature,
            });
            effort.push(if j.limits.effort.is_finite() {
                j.limits.effort
            } else if is_wheel {
                wheel_effort
            } else {
                options.joint_effort
            });
        }
        let wheels = insert_colliders(&mut world, robot, &bodies, &links, options, ground.clone());
        let payloads = payload::attach(
            &mut world,
            links[robot.chassis],
            bodies.offset[robot.chassis],
            &options.payload_phases,
        );
        let n = columns.len();
        let mut plant = RapierPlant {
            world,
            ground,
            robot: robot.clone(),
            options: if any_swedish {
                PhysicsOptions {
                    substeps: options.substeps.max(SWEDISH_SUBSTEPS),
                    solver_iterations: options.solver_iterations.max(SWEDISH_SOLVER_ITERATIONS),
                    pgs_iterations: 1,
                    friction_in_bias_pass: true,
                    ..options.clone()
                }
            } else {
                options.clone()
            },
            links,
            bodies,
            chassis,
            columns,
            joints,
            prismatic,
            actuated,
            effort,
            kd: vec![0.0; n],
            armature,
            wheels,
            swedish,
            state: PlantState {
                pose: [0.0; 3],
                q: vec![0.0; n],
                v: vec![0.0; n],
            },
            torque: vec![0.0; n],
            start: StepStart::default(),
            slip: Vec::new(),
            payloads,
        };
        plant
            .reset_on([0.0; 3], &vec![0.0; n], 0.0)
            .map_err(|e| diag(file, "rapier plant", &e.to_string()))?;
        Ok(plant)
    }

    /// The drive gains `K_d` (N·m·s per column; 0 for passive joints).
    pub fn drive_gains(&self) -> &[f64] {
        &self.kd
    }

    /// The degrees of freedom of the robot's reduced-coordinate multibody (0 when it has
    /// none: a robot whose joints are all Swedish wheels is free bodies on impulse joints,
    /// [`swedish`]).
    pub fn multibody_dofs(&self) -> usize {
        self.world
            .multibody_joints
            .multibodies()
            .map(|mb| mb.ndofs())
            .sum()
    }

    /// The effort limits used (per column).
    pub fn efforts(&self) -> &[f64] {
        &self.effort
    }

    /// The drives' armatures used (per column; kg·m², kg for prismatic joints).
    pub fn armatures(&self) -> &[f64] {
        &self.armature
    }

    /// The options the plant runs with: the ones it was built with, except where a robot
    /// with Swedish wheels raises the substeps and solver iterations and sets one
    /// Gauss–Seidel sweep with friction in the biased pass (see [`RapierPlant::new`]).
    pub fn options(&self) -> &PhysicsOptions {
        &self.options
    }

    /// Read the state after a control step of `dt` ending at `t_end` (the measured rates and
    /// slip: finite differences over the step, [`Self::wheel_slip_vectors`]); a state that
    /// is not finite ends the run.
    fn finish_step(&mut self, t_end: f64, dt: f64) -> Result<(), SimError> {
        for c in 0..self.columns.len() {
            let v = match self.swedish[c].as_ref() {
                Some(sw) => {
                    // The relative rotation's increment over the step, in the carrier's
                    // frame, then in the joint's `[a, n, c_z]`.
                    let d = self.swedish_rotation(c) * self.start.rel[c].inverse();
                    let w = sw.frame1.rotation.inverse() * d.to_scaled_axis() / dt;
                    sw.rate(&[w.x, w.y, w.z])
                }
                None => (self.joint_state(c).0 - self.start.q[c]) / dt,
            };
            if let Some(sw) = self.swedish[c].as_mut() {
                sw.angle = self.start.q[c] + v * dt;
            }
            self.state.v[c] = v;
        }
        for (i, s) in self.slip.iter_mut().enumerate() {
            let (local, x0) = self.start.contact[i];
            let x1 = self.world.bodies[self.wheels[i].body]
                .position()
                .transform_point(local);
            *s = [(x1.x - x0.x) / dt, (x1.y - x0.y) / dt];
        }
        self.read_pose_and_values();
        let s = &self.state;
        if !(s.pose.iter().chain(&s.q).chain(&s.v).all(|x| x.is_finite())) {
            return Err(SimError::Diverged(t_end));
        }
        // A chassis tilted past 60° has tipped over: its wheels no longer carry it as the
        // planar model assumes, and a run that went on would wander off silently.
        let up = self.world.bodies[self.chassis].position().rotation * Vector::Z;
        if up.z < 0.5 {
            return Err(SimError::Plant(format!(
                "the robot tipped over at t = {t_end:.3} s (its chassis is {:.0}° from upright): its centre of mass is not inside the support polygon of its wheels and castors, or the drives' torques lift it (`awr analyze` gives the stability margin)",
                up.z.clamp(-1.0, 1.0).acos().to_degrees()
            )));
        }
        Ok(())
    }

    /// Record the joint values, the Swedish wheels' relative rotations and the wheels'
    /// material points at their contacts at the start of a control step.
    fn start_step(&mut self) {
        let n = self.columns.len();
        self.start.q = (0..n).map(|c| self.joint_state(c).0).collect();
        self.start.rel = (0..n)
            .map(|c| {
                if self.swedish[c].is_some() {
                    self.swedish_rotation(c)
                } else {
                    Rotation::IDENTITY
                }
            })
            .collect();
        self.start.contact = (0..self.wheels.len())
            .map(|i| {
                let x = self.contact_point(i);
                let local = self.world.bodies[self.wheels[i].body]
                    .position()
                    .inverse_transform_point(x);
                (local, x)
            })
            .collect();
    }

    /// A Swedish wheel's sphere rotation relative to its carrier (the joint's parent).
    fn swedish_rotation(&self, col: usize) -> Rotation {
        let (child, parent) = self.swedish_bodies(col);
        let (c, p) = (&self.world.bodies[child], &self.world.bodies[parent]);
        p.position().rotation.inverse() * c.position().rotation
    }

    /// The multibody axis a column's drive acts on.
    fn drive_axis(&self, col: usize) -> JointAxis {
        if self.swedish[col].is_some() {
            swedish::DRIVE_AXIS
        } else if self.prismatic[col] {
            JointAxis::LinX
        } else {
            JointAxis::AngX
        }
    }

    /// The implicit drive of a column as rapier's motor sees it, for the drive rate `u`:
    /// `(target velocity, damping, max force)` on [`Self::drive_axis`]. A Swedish wheel's
    /// motor acts on its joint's `n` coordinate, `ω_n = θ̇ (w · n)`: the wheel law
    /// `τ = K_d (u − θ̇)` is there `τ_n = K_d s² (u / s − ω_n)` with `s = 1 / (w · n)`, its
    /// limit `|s|` times the wheel's.
    fn motor(&self, col: usize, u: f64) -> (f64, f64, f64) {
        let (kd, effort) = (self.kd[col], self.effort[col]);
        match &self.swedish[col] {
            Some(sw) => (
                u / sw.scale,
                kd * sw.scale * sw.scale,
                effort * sw.scale.abs(),
            ),
            None => (u, kd, effort),
        }
    }

    /// The joint description of a column (motor settings).
    fn joint_data_mut(&mut self, col: usize) -> Result<&mut GenericJoint, SimError> {
        let missing = || SimError::Plant("the robot's multibody is incomplete".into());
        let handle = match self.joints[col] {
            ColumnJoint::Multibody(h) => h,
            ColumnJoint::Impulse { joint, .. } => {
                let j = self.world.impulse_joints.get_mut(joint, false);
                return Ok(&mut j.ok_or_else(missing)?.data);
            }
        };
        let (mb, id) = self
            .world
            .multibody_joints
            .get_mut(handle)
            .ok_or_else(missing)?;
        Ok(&mut mb.link_mut(id).ok_or_else(missing)?.joint.data)
    }

    /// The control step the substeps divide (s).
    fn set_control_dt(&mut self, dt: f64) {
        self.world.integration_parameters.dt = dt / self.options.substeps.max(1) as f64;
    }

    /// Column `col`'s multibody link (its joint), and the rigid bodies the joint connects:
    /// the child (the column's link) and the parent (the body the joint hangs from, which
    /// may carry merged fixed links).
    fn column_bodies(
        &self,
        col: usize,
    ) -> (
        &rapier3d_f64::dynamics::MultibodyLink,
        RigidBodyHandle,
        RigidBodyHandle,
    ) {
        let child = self.columns[col];
        let (mb, id) = self.link_of(child);
        let link = mb.link(id).expect("link");
        let parent = mb
            .link(link.parent_id().expect("a joint link has a parent"))
            .expect("parent")
            .rigid_body_handle();
        (link, child, parent)
    }

    /// A Swedish wheel column's sphere and carrier bodies (its impulse joint's).
    fn swedish_bodies(&self, col: usize) -> (RigidBodyHandle, RigidBodyHandle) {
        match self.joints[col] {
            ColumnJoint::Impulse { parent, .. } => (self.columns[col], parent),
            ColumnJoint::Multibody(_) => unreachable!("a Swedish wheel has an impulse joint"),
        }
    }

    fn link_of(&self, body: RigidBodyHandle) -> (&Multibody, usize) {
        let id = self.world.multibody_joints.rigid_body_link(body).copied();
        let id = id.expect("every movable joint is a multibody link");
        let mb = self
            .world
            .multibody_joints
            .get_multibody(id.multibody)
            .expect("the robot's multibody");
        (mb, id.id)
    }

    /// The joint value (the multibody coordinate) and rate (from the bodies: the child's
    /// velocity relative to the parent along the joint axis).
    fn joint_state(&self, col: usize) -> (f64, f64) {
        if let Some(sw) = &self.swedish[col] {
            // The sphere's angular velocity relative to its carrier, in the joint's frame.
            let (child, parent) = self.swedish_bodies(col);
            let (c, p) = (&self.world.bodies[child], &self.world.bodies[parent]);
            let f1 = p.position().rotation * sw.frame1.rotation;
            let w = f1.inverse() * (c.angvel() - p.angvel());
            return (sw.angle, sw.rate(&[w.x, w.y, w.z]));
        }
        let (link, child, parent) = self.column_bodies(col);
        let (c, p) = (&self.world.bodies[child], &self.world.bodies[parent]);
        let frame2 = link.joint().data.local_frame2;
        let jf = c.position() * frame2;
        let axis = jf.rotation * Vector::X;
        let v = if self.prismatic[col] {
            (c.velocity_at_point(jf.translation) - p.velocity_at_point(jf.translation)).dot(axis)
        } else {
            (c.angvel() - p.angvel()).dot(axis)
        };
        let k = if self.prismatic[col] { 0 } else { 3 };
        (link.joint().coords()[k], v)
    }

    /// The chassis pose `[x, y, ψ]` and its height (m).
    pub fn chassis_pose(&self) -> ([f64; 3], f64) {
        let p = self.world.bodies[self.chassis].position();
        let x = p.rotation * Vector::X;
        (
            [p.translation.x, p.translation.y, x.y.atan2(x.x)],
            p.translation.z,
        )
    }

    /// The chassis pose and joint values from the engine (the rates are set by
    /// [`Self::finish_step`] and `reset`).
    fn read_pose_and_values(&mut self) {
        let (pose, _) = self.chassis_pose();
        // Keep ψ continuous with the previous sample (the kinematic plant integrates it).
        let prev = self.state.pose[2];
        let mut psi = pose[2];
        while psi - prev > std::f64::consts::PI {
            psi -= std::f64::consts::TAU;
        }
        while psi - prev < -std::f64::consts::PI {
            psi += std::f64::consts::TAU;
        }
        self.state.pose = [pose[0], pose[1], psi];
        for c in 0..self.columns.len() {
            self.state.q[c] = self.joint_state(c).0;
        }
    }

    /// Per wheel, the horizontal velocity of the wheel's material point at its contact over
    /// the last control step (m/s): the point at the contact at the step's start (the disk's
    /// lowest point; a Swedish wheel's sphere's point straight below its centre), its world
    /// position from the wheel body's pose at the start and the end of the step, differenced.
    /// Zero after `reset`.
    ///
    /// Finite differences of the engine's poses, not its velocities: rapier integrates each
    /// solver substep's positions with the velocities of the biased pass, then corrects the
    /// velocities in the relaxation pass, and writes a multibody link's body velocities only
    /// at the next substep's start (none after the last one), so neither the bodies'
    /// velocities nor the generalized ones are the motion the bodies made (docs/simulation.md,
    /// "What is measured", gives the measured disagreement). A rolling point's horizontal
    /// position is cubic in the turn, so the difference of a wheel turning at ω over `dt`
    /// reads `r ω³ dt² / 6` of slip that is not there (5·10⁻⁸ m/s for a 0.05 m wheel at
    /// 5 rad/s and 1 ms).
    pub fn wheel_slip_vectors(&self) -> Vec<[f64; 2]> {
        self.slip.clone()
    }

    /// Per wheel, the force the ground puts on it over the last physics step (N, world
    /// frame: friction `x`, `y`, normal `z`): the normal impulses of its collider's contacts
    /// over the step's length, and the friction of the step's last solver substep in
    /// proportion to its normal impulse (rapier keeps the friction impulses of the
    /// substeps only in each constraint's own tangent basis).
    pub fn wheel_contact_forces(&self) -> Vec<[f64; 3]> {
        let dt = self.world.integration_parameters.dt;
        self.wheels
            .iter()
            .map(|w| {
                let mut f = [0.0; 3];
                for &c in self.world.bodies[w.body].colliders() {
                    for pair in self.world.contact_pairs_with(c) {
                        // Impulses act on collider 1's body.
                        let sign = if pair.collider1 == c { 1.0 } else { -1.0 };
                        for m in pair.solver_manifolds() {
                            for pt in &m.points {
                                let d = &pt.data;
                                let n = (m.data.normal * d.impulse).z.abs();
                                f[2] += n / dt;
                                if d.warmstart_impulse > 0.0 {
                                    let t = d.warmstart_tangent_world * (n / d.warmstart_impulse);
                                    f[0] += sign * t.x / dt;
                                    f[1] += sign * t.y / dt;
                                }
                            }
                        }
                    }
                }
                f
            })
            .collect()
    }

    /// The world position of wheel `i`'s contact point now: the lowest point of its disk
    /// (of its sphere for a Swedish wheel).
    pub fn wheel_contact_point(&self, i: usize) -> [f64; 3] {
        let p = self.contact_point(i);
        [p.x, p.y, p.z]
    }

    /// The pose of wheel `i`'s body now: its origin and rotation matrix (rows) in the world.
    pub fn wheel_body_pose(&self, i: usize) -> ([f64; 3], [[f64; 3]; 3]) {
        let p = self.world.bodies[self.wheels[i].body].position();
        let m = Matrix::from_quat(p.rotation);
        let t = p.translation;
        (
            [t.x, t.y, t.z],
            std::array::from_fn(|r| std::array::from_fn(|c| m.col(c)[r])),
        )
    }

    fn contact_point(&self, i: usize) -> Vector {
        let w = &self.wheels[i];
        let pose = self.world.bodies[w.body].position();
        let c = pose.transform_point(w.centre);
        if w.sphere {
            return c - Vector::Z * w.radius;
        }
        let a = (pose.rotation * w.axle).normalize();
        let down = -Vector::Z;
        let d = down - a * down.dot(a);
        let d = if d.length() > 1e-9 {
            d.normalize()
        } else {
            down
        };
        c + d * w.radius
    }

    /// The world position of link `link`'s frame (its body's pose and, for a link merged
    /// into its parent's body, its pose in that body).
    pub fn body_position(&self, link: usize) -> [f64; 3] {
        let t = (*self.world.bodies[self.links[link]].position() * self.bodies.offset[link])
            .translation;
        [t.x, t.y, t.z]
    }

    /// How many rigid bodies the plant simulates for the robot: links held fixed share
    /// their parent's body, and a chassis whose centre of mass is off its origin hangs from
    /// one more, its root anchor ([`root_anchor`]).
    pub fn body_count(&self) -> usize {
        let links = (0..self.links.len())
            .filter(|&i| self.bodies.owns_body(i))
            .count();
        links + usize::from(!self.links.contains(&self.chassis))
    }
}

/// Per assembled column, the inertia of the links beyond the joint about its axis (kg·m²;
/// for a prismatic joint their mass, kg) at joint values `q`, the other joints held.
pub fn joint_inertias(robot: &Robot, assembled: &[usize], q: &[f64]) -> Vec<f64> {
    let (motion, link_frames) = robot.frames(&awr_model::geometry::by_joint(assembled, q));
    // The joint whose child each link is.
    let mut parent_joint = vec![None; robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        parent_joint[j.child] = Some(ji);
    }
    let beyond = |link: usize, joint: usize| {
        let mut l = link;
        let mut depth = 0;
        while let Some(ji) = parent_joint[l] {
            if ji == joint {
                return true;
            }
            l = robot.joints[ji].parent;
            depth += 1;
            if depth > robot.joints.len() {
                break;
            }
        }
        false
    };
    assembled
        .iter()
        .map(|&ji| {
            let j = &robot.joints[ji];
            let a = motion[ji].rotate(j.axis);
            let p = motion[ji].p;
            let mut total = 0.0;
            for (li, l) in robot.links.iter().enumerate() {
                if !beyond(li, ji) {
                    continue;
                }
                let (m, com, i_body) = match &l.inertial {
                    Some(inr) if inr.mass > 0.0 => (inr.mass, inr.com, Some(inr)),
                    _ => (MIN_MASS, [0.0; 3], None),
                };
                if j.kind == JointKind::Prismatic {
                    total += m;
                    continue;
                }
                let f = &link_frames[li];
                let c = f.point(com);
                let d: [f64; 3] = std::array::from_fn(|k| c[k] - p[k]);
                let along = d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
                let r2 = d.iter().map(|x| x * x).sum::<f64>() - along * along;
                total += m * r2.max(0.0);
                // aᵀ I a with I in the chassis frame: the axis in the inertia's frame.
                let axis_link = transpose_rotate(f, a);
                let iv = match i_body {
                    Some(inr) => {
                        let fr = Frame::from_xyz_rpy([0.0; 3], inr.rpy);
                        let b = transpose_rotate(&fr, axis_link);
                        let [ixx, ixy, ixz, iyy, iyz, izz] = inr.inertia;
                        b[0] * (ixx * b[0] + ixy * b[1] + ixz * b[2])
                            + b[1] * (ixy * b[0] + iyy * b[1] + iyz * b[2])
                            + b[2] * (ixz * b[0] + iyz * b[1] + izz * b[2])
                    }
                    None => 0.4 * MIN_MASS * 1e-4,
                };
                total += iv;
            }
            total
        })
        .collect()
}

fn transpose_rotate(f: &Frame, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| f.r[k][i] * v[k]).sum())
}

impl Plant for RapierPlant {
    fn kind(&self) -> awr_sim::PlantChoice {
        awr_sim::PlantChoice::Rapier
    }

    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError> {
        // A fresh world first: placing the bodies does not clear rapier's contact pairs,
        // their warm-start impulses or the islands, so a plant reused for a second run
        // started from the first run's contact state (the paper run's Scheme II differed
        // from line 3 of its CSV when run after Scheme I). Rebuilding costs milliseconds.
        *self = RapierPlant::build(&self.robot, &self.options, self.ground.clone())
            .map_err(|d| SimError::Plant(d.to_string()))?;
        self.reset_on(pose, q, 0.0)
    }

    fn state(&self) -> &PlantState {
        &self.state
    }

    fn measure(&mut self, _cmd: &[f64]) -> Result<Measurement, SimError> {
        let wheel_slip: Vec<f64> = self
            .wheel_slip_vectors()
            .iter()
            .map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt())
            .collect();
        Ok(Measurement {
            rates: self.state.v.clone(),
            slip: wheel_slip.iter().copied().fold(0.0, f64::max),
            wheel_slip,
            torque: self.torque.clone(),
        })
    }

    fn advance(
        &mut self,
        t: f64,
        dt: f64,
        u: &[f64],
        _law: &mut StageLaw<'_>,
    ) -> Result<(), SimError> {
        self.apply_payload_phases(t + 0.5 * dt);
        self.advance_drives(t, dt, u)
    }

    fn efforts(&self) -> &[f64] {
        &self.effort
    }

    fn drive_gains(&self) -> &[f64] {
        &self.kd
    }
}

impl RapierPlant {
    /// [`Plant::reset`] with the lowest wheel contact at height `ground_z`.
    fn reset_on(&mut self, pose: [f64; 3], q: &[f64], ground_z: f64) -> Result<(), SimError> {
        let robot = &self.robot;
        let assembled = robot.assembled_joints();
        // Height: the lowest wheel contact (or castor) on the ground.
        let contacts = awr_model::geometry::contact_points(robot, q);
        let passive = awr_model::geometry::passive_points(robot, q);
        let zmin = contacts
            .iter()
            .chain(&passive)
            .map(|p| p[2])
            .fold(f64::INFINITY, f64::min);
        let z0 = ground_z + if zmin.is_finite() { -zmin } else { 0.0 };
        let base = Pose::from_parts(
            Vector::new(pose[0], pose[1], z0),
            Rotation::from_rotation_z(pose[2]),
        );
        let (_, link_frames) = robot.frames(&awr_model::geometry::by_joint(&assembled, q));
        for (i, h) in self.links.iter().enumerate() {
            if !self.bodies.owns_body(i) {
                continue;
            }
            let rb = &mut self.world.bodies[*h];
            rb.set_position(base * pose_of(&link_frames[i]), true);
            rb.set_vels(RigidBodyVelocity::zero(), true);
            rb.reset_forces(true);
            rb.reset_torques(true);
        }
        if self.chassis != self.links[robot.chassis] {
            // The root anchor, at the chassis frame.
            let rb = &mut self.world.bodies[self.chassis];
            rb.set_position(base * pose_of(&link_frames[robot.chassis]), true);
            rb.set_vels(RigidBodyVelocity::zero(), true);
        }
        // Multibody coordinates: the root from the chassis body, the joints displaced from
        // their current coordinates to `q` (a robot whose joints are all Swedish wheels has
        // no multibody: its chassis is a free body).
        if let Some(id) = self
            .world
            .multibody_joints
            .rigid_body_link(self.chassis)
            .copied()
        {
            let mut disp = Vec::new();
            // The multibody's columns (a Swedish wheel's sphere is not a link).
            let cols: Vec<(usize, usize)> = self
                .columns
                .iter()
                .enumerate()
                .filter_map(|(c, b)| {
                    let l = self.world.multibody_joints.rigid_body_link(*b).copied();
                    l.filter(|_| self.swedish[c].is_none()).map(|l| (c, l.id))
                })
                .collect();
            let mb = self
                .world
                .multibody_joints
                .get_multibody_mut(id.multibody)
                .ok_or_else(|| SimError::Plant("the robot's multibody is incomplete".into()))?;
            let root = mb.root_mut();
            root.joint.data.set_local_frame1(Pose::IDENTITY);
            disp.resize(mb.ndofs(), 0.0);
            for &(c, lid) in &cols {
                let link = mb
                    .link(lid)
                    .ok_or_else(|| SimError::Plant("the robot's multibody is incomplete".into()))?;
                let k = if self.prismatic[c] { 0 } else { 3 };
                disp[link.assembly_id()] = q[c] - link.joint().coords()[k];
            }
            mb.apply_displacements(&disp);
            // rapier gives every angular multibody dof a viscous damping of 0.1 N·m·s by
            // default; the drives are the only joint torques here.
            mb.damping_mut().fill(0.0);
            for &(c, lid) in &cols {
                let link = mb
                    .link(lid)
                    .ok_or_else(|| SimError::Plant("the robot's multibody is incomplete".into()))?;
                let k = link.assembly_id();
                if self.actuated[c] {
                    mb.armature_mut()[k] = self.armature[c];
                }
            }
            mb.generalized_velocity_mut().fill(0.0);
            mb.forward_kinematics(&self.world.bodies, true);
            mb.update_rigid_bodies(&mut self.world.bodies, true);
        }
        // Each Swedish wheel's sphere at its wheel angle about the axle (no roller turn),
        // from its carrier's pose, at rest.
        for (c, &qc) in q.iter().enumerate().take(self.columns.len()) {
            let Some(sw) = self.swedish[c].as_ref() else {
                continue;
            };
            let (child, parent) = self.swedish_bodies(c);
            let turn = Pose::from_rotation(Rotation::from_axis_angle(sw.axle, qc));
            let pose =
                self.world.bodies[parent].position() * sw.frame1 * turn * sw.frame2.inverse();
            let rb = &mut self.world.bodies[child];
            rb.set_position(pose, true);
            rb.set_vels(RigidBodyVelocity::zero(), true);
            if let Some(sw) = self.swedish[c].as_mut() {
                sw.angle = qc;
            }
        }
        // Drive gains from each joint's inertia at this configuration: the subtree beyond
        // it, about its axis, the other joints held (the composite-rigid-body diagonal).
        let inertia = joint_inertias(robot, &assembled, q);
        for (c, (kd, &i)) in self.kd.iter_mut().zip(&inertia).enumerate() {
            // A Swedish wheel's drive moves its sphere only along `n` (the roller free).
            let i = match &self.swedish[c] {
                Some(sw) => sw.drive_inertia(i),
                None => i,
            };
            *kd = if self.actuated[c] && i > 0.0 {
                (i + self.armature[c]) / self.options.drive_tau
            } else {
                0.0
            };
        }
        if self.options.drive == DriveModel::Implicit {
            for c in 0..self.columns.len() {
                let axis = self.drive_axis(c);
                let (_, kd, effort) = self.motor(c, 0.0);
                if kd > 0.0 {
                    self.joint_data_mut(c)?
                        .set_motor_model(axis, MotorModel::ForceBased)
                        .set_motor_velocity(axis, 0.0, kd)
                        .set_motor_max_force(axis, effort);
                }
            }
        }
        self.state.pose = [pose[0], pose[1], pose[2]];
        self.read_pose_and_values();
        self.state.v.iter_mut().for_each(|v| *v = 0.0);
        self.slip = vec![[0.0; 2]; self.wheels.len()];
        self.torque.iter_mut().for_each(|t| *t = 0.0);
        Ok(())
    }

    /// One control step `dt` with the drive rates `u` held ([`Plant::advance`]).
    fn advance_drives(&mut self, t: f64, dt: f64, u: &[f64]) -> Result<(), SimError> {
        let ns = self.options.substeps.max(1);
        let h = dt / ns as f64;
        if (self.world.integration_parameters.dt - h).abs() > 1e-15 {
            self.set_control_dt(dt);
        }
        let n = self.columns.len();
        self.start_step();
        if self.options.drive == DriveModel::Implicit {
            for (c, &uc) in u.iter().enumerate().take(n) {
                let kd = self.kd[c];
                if kd == 0.0 {
                    continue;
                }
                let axis = self.drive_axis(c);
                let (target, damping, _) = self.motor(c, uc);
                self.joint_data_mut(c)?
                    .set_motor_velocity(axis, target, damping);
            }
            self.torque.iter_mut().for_each(|t| *t = 0.0);
            for _ in 0..ns {
                self.world.step();
                // The motor's impulse is not written back by rapier for multibody joints: its
                // torque is the drive law at the rate the step ended with.
                for (c, &uc) in u.iter().enumerate().take(n) {
                    if self.kd[c] == 0.0 {
                        continue;
                    }
                    let (_, v) = self.joint_state(c);
                    self.torque[c] +=
                        (self.kd[c] * (uc - v)).clamp(-self.effort[c], self.effort[c]) / ns as f64;
                }
            }
            return self.finish_step(t + dt, dt);
        }
        let mut sum = vec![0.0; n];
        for _ in 0..ns {
            for (i, b) in self.links.iter().enumerate() {
                if !self.bodies.owns_body(i) {
                    continue;
                }
                let rb = &mut self.world.bodies[*b];
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
            for c in 0..n {
                if self.kd[c] == 0.0 {
                    continue;
                }
                let (_, v) = self.joint_state(c);
                let tau = (self.kd[c] * (u[c] - v)).clamp(-self.effort[c], self.effort[c]);
                sum[c] += tau;
                if let Some(sw) = &self.swedish[c] {
                    let (child, parent) = self.swedish_bodies(c);
                    let t = sw.torque(self.world.bodies[parent].position(), tau);
                    self.world.bodies[child].add_torque(t, true);
                    self.world.bodies[parent].add_torque(-t, true);
                    continue;
                }
                let (link, child, parent) = self.column_bodies(c);
                let frame2 = link.joint().data.local_frame2;
                // The joint axis in the world: the child's joint frame x axis.
                let child_pose = *self.world.bodies[child].position();
                let axis = (child_pose * frame2).rotation * Vector::X;
                if self.prismatic[c] {
                    self.world.bodies[child].add_force(axis * tau, true);
                    self.world.bodies[parent].add_force(-axis * tau, true);
                } else {
                    self.world.bodies[child].add_torque(axis * tau, true);
                    self.world.bodies[parent].add_torque(-axis * tau, true);
                }
            }
            self.world.step();
        }
        for (t, s) in self.torque.iter_mut().zip(&sum) {
            *t = s / ns as f64;
        }
        self.finish_step(t + dt, dt)
    }
}

impl PhysicsOptions {
    /// The defaults with a scenario's `physics:` settings applied (the scenario checked
    /// their ranges when it was parsed); the drive time constant is the scenario's
    /// `actuator.tau` unless `physics.drive_tau` says otherwise.
    pub fn from_scenario(sc: &awr_sim::Scenario) -> Self {
        let p = &sc.physics;
        let d = PhysicsOptions::default();
        PhysicsOptions {
            mu: p.mu.unwrap_or(d.mu),
            substeps: p.substeps.unwrap_or(d.substeps),
            wheel_shape: if p.wheel_shape.as_deref() == Some("cylinder") {
                WheelShape::Cylinder
            } else {
                d.wheel_shape
            },
            payload: p.payload.unwrap_or(d.payload),
            drive_tau: p.drive_tau.unwrap_or(sc.actuator.tau),
            armature: p.armature.unwrap_or(d.armature),
            solver_iterations: p.solver_iterations.unwrap_or(d.solver_iterations),
            pgs_iterations: p.pgs_iterations.unwrap_or(d.pgs_iterations),
            drive: if p.drive.as_deref() == Some("explicit") {
                DriveModel::Explicit
            } else {
                d.drive
            },
            friction_in_bias_pass: p.friction_in_bias_pass.unwrap_or(d.friction_in_bias_pass),
            ..d
        }
    }
}

/// A Swedish wheel's sphere joint per wheel joint (see [`swedish`]); `None` for the others.
fn swedish_joints(robot: &Robot) -> Result<Vec<Option<swedish::SwedishJoint>>, Diagnostic> {
    let file = robot.file.as_str();
    let value = |v: &awr_model::Value| robot.value(v);
    let mut swedish_of = vec![None; robot.joints.len()];
    for w in &robot.wheels {
        let awr_model::WheelKind::Swedish { roller } = &w.kind else {
            continue;
        };
        let j = &robot.joints[w.joint];
        let element = format!("wheel joint `{}`", j.name);
        if let Some(c) = robot.joints.iter().find(|c| c.parent == j.child) {
            return Err(Diagnostic::error(
                file,
                c.line,
                &format!("joint `{}`", c.name),
                &format!(
                    "is carried by the Swedish wheel `{}`: the rapier plant models a Swedish wheel as one sphere that turns with its rollers, which cannot carry other links; use --plant kinematic",
                    j.name
                ),
            ));
        }
        let origin = pose_of(&awr_model::elementary_frame_of(&j.origin, &value));
        let post = pose_of(&awr_model::elementary_frame_of(&j.post, &value));
        let sw = swedish::SwedishJoint::new(
            robot,
            w.joint,
            robot.value(roller),
            w.axle_offset,
            origin,
            post,
        )
        .map_err(|m| {
            Diagnostic::error(
                file,
                j.line,
                &element,
                &format!("is a Swedish wheel that {m}"),
            )
        })?;
        swedish_of[w.joint] = Some(sw);
    }
    Ok(swedish_of)
}

/// The physics world with the options' steps and solver settings (Swedish wheels need
/// their own, below).
fn new_world(options: &PhysicsOptions, any_swedish: bool) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = Vector::new(0.0, 0.0, -options.gravity);
    world.integration_parameters.dt = 1e-3 / options.substeps.max(1) as f64;
    world.integration_parameters.num_solver_iterations = options.solver_iterations.max(1);
    world.integration_parameters.num_internal_pgs_iterations = options.pgs_iterations.max(1);
    world.integration_parameters.friction_in_bias_pass = options.friction_in_bias_pass;
    if any_swedish {
        // The rollers' free coordinates: with friction solved only in the unbiased pass,
        // positions are integrated with frictionless velocities and the sphere's roller
        // turns at a rate its contact does not allow (measured with 4 substeps: the
        // orientation's change disagreed with the final velocities by 5 rad/s and the
        // rollers slid at 0.1 m/s), so friction is solved in both passes whatever the
        // options say; the light roller coordinates need more solver iterations than
        // the other robots to settle (`SWEDISH_SOLVER_ITERATIONS`: each a short TGS
        // substep), one Gauss–Seidel sweep each (more sweeps do not lower the rollers'
        // slip: on the mecanum lap at 8 iterations, 2, 4 sweeps gave 2.5, 1.7·10⁻² m/s
        // RMS against 1.7·10⁻² with one).
        world.integration_parameters.friction_in_bias_pass = true;
        world.integration_parameters.num_solver_iterations =
            options.solver_iterations.max(SWEDISH_SOLVER_ITERATIONS);
        world.integration_parameters.num_internal_pgs_iterations = 1;
        // The spheres are free bodies on impulse joints ([`swedish`]): a contact's
        // softness acts on its own effective mass, the sphere's, not the share of the
        // chassis a multibody link carried, so at rapier's default (60 Hz against the
        // fixed ground) the spheres sank ~5 mm under the chassis and rolled on a smaller
        // radius (every wheel slipping 4.9e-2 m/s, path RMS 12 mm on the mecanum lap).
        world
            .integration_parameters
            .static_contact_softness
            .natural_frequency = SWEDISH_CONTACT_HZ;
        world
            .integration_parameters
            .contact_softness
            .natural_frequency = SWEDISH_CONTACT_HZ;
    }
    world
}

/// Each link's mass properties in its own frame (a Swedish wheel's sphere, the
/// description's inertial, the payload on the chassis); `None` for a massless link.
fn link_masses(
    robot: &Robot,
    swedish_of: &[Option<swedish::SwedishJoint>],
    options: &PhysicsOptions,
) -> Vec<Option<MassProperties>> {
    let value = |v: &awr_model::Value| robot.value(v);
    let mut link_mass = Vec::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        let sphere = robot
            .joints
            .iter()
            .position(|j| j.child == i)
            .filter(|&ji| swedish_of[ji].is_some())
            .and_then(|ji| robot.wheels.iter().find(|w| w.joint == ji));
        let mut mp = match &l.inertial {
            // A Swedish wheel's sphere: isotropic inertia about its centre.
            _ if sphere.is_some() => {
                let w = sphere.expect("a Swedish wheel");
                let j = &robot.joints[w.joint];
                let post_inv = pose_of(&awr_model::elementary_frame_of(&j.post, &value)).inverse();
                let axle = post_inv.rotation * vec3(j.axis);
                let centre = post_inv.transform_point(vec3(j.axis) * w.axle_offset);
                let mp = swedish::sphere_mass(l, centre, axle).unwrap_or_else(|| {
                    swedish::default_sphere_mass(
                        centre,
                        robot.value(&w.radius),
                        wheel_width(robot, w),
                    )
                });
                // The drive's rotor inertia, on the sphere about every axis ([`swedish`]:
                // its impulse joint has no coordinate to carry it).
                let sw = swedish_of[w.joint].as_ref().expect("a Swedish wheel");
                let rotor = if j.actuated {
                    sw.armature(options.armature)
                } else {
                    0.0
                };
                Some(MassProperties::new(
                    mp.local_com,
                    mp.mass(),
                    mp.principal_inertia() + Vector::splat(rotor),
                ))
            }
            Some(inr) if inr.mass > 0.0 => {
                let [ixx, ixy, ixz, iyy, iyz, izz] = inr.inertia;
                let i_local = Matrix::from_cols(
                    Vector::new(ixx, ixy, ixz),
                    Vector::new(ixy, iyy, iyz),
                    Vector::new(ixz, iyz, izz),
                );
                let rot = pose_of(&Frame::from_xyz_rpy([0.0; 3], inr.rpy)).rotation;
                let r = Matrix::from_quat(rot);
                let inertia = r * i_local * r.transpose();
                Some(MassProperties::with_inertia_matrix(
                    vec3(inr.com),
                    inr.mass,
                    inertia,
                ))
            }
            _ => None,
        };
        if i == robot.chassis && options.payload > 0.0 {
            let payload = MassProperties::new(Vector::ZERO, options.payload, Vector::ZERO);
            mp = Some(mp.map_or(payload, |m| m + payload));
        }
        link_mass.push(mp);
    }
    link_mass
}

/// A chassis body's centre of mass farther than this from its origin (m) gets a root anchor
/// ([`root_anchor`]).
const ROOT_COM_OFFSET: f64 = 1e-9;

/// A multibody root at the chassis frame, with the chassis body fixed to it, for a chassis
/// body whose centre of mass is off its origin; returns the anchor (the body whose pose is
/// the chassis pose). rapier 0.36 moves a free root's origin with the velocity of its
/// centre of mass (its generalized velocity) while turning it about the origin, so such a
/// root drifts by ω × (its centre of mass offset) at the position level, which no contact
/// force resists: the racecar, whose 4 kg `chassis_inertia` link (merged into the chassis
/// body) sits 0.14 m ahead of its origin, slid 7e-2 m/s sideways on a 1.04 m circle
/// (ω = 0.48 rad/s) and crabbed at 0.13 rad. A child link's offset is handled (rapier's
/// `shift23`), so the chassis body hangs from an anchor whose centre of mass is its origin
/// (the 1 g of a massless link).
fn root_anchor(
    world: &mut PhysicsWorld,
    chassis: RigidBodyHandle,
    frame: &Frame,
) -> RigidBodyHandle {
    let min_inertia = 0.4 * MIN_MASS * 0.01 * 0.01;
    let rb = RigidBodyBuilder::dynamic()
        .pose(pose_of(frame))
        .additional_mass_properties(MassProperties::new(
            Vector::ZERO,
            MIN_MASS,
            Vector::splat(min_inertia),
        ))
        .can_sleep(false)
        .build();
    let anchor = world.insert_body(rb);
    let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
        .contacts_enabled(false)
        .build();
    world
        .insert_multibody_joint(anchor, chassis, joint)
        .expect("a fresh anchor and the chassis form no loop");
    anchor
}

/// The multibody joints, inserted in tree order, and the Swedish wheels' impulse joints
/// ([`swedish`]); `None` for a joint merged into its parent's body (or not connected to the
/// chassis).
fn insert_joints(
    world: &mut PhysicsWorld,
    robot: &Robot,
    bodies: &merge::LinkBodies,
    links: &[RigidBodyHandle],
    swedish_of: &[Option<swedish::SwedishJoint>],
    assembled: &[usize],
) -> Result<Vec<Option<ColumnJoint>>, Diagnostic> {
    let file = robot.file.as_str();
    let value = |v: &awr_model::Value| robot.value(v);
    // Joints in tree order: a parent before its children (multibody insertion needs the
    // parent already attached to the root).
    let mut placed = vec![false; robot.links.len()];
    placed[robot.chassis] = true;
    let mut handle_of = vec![None; robot.joints.len()];
    let mut progress = true;
    while progress {
        progress = false;
        for (ji, j) in robot.joints.iter().enumerate() {
            if !placed[j.parent] || placed[j.child] {
                continue;
            }
            if !bodies.owns_body(j.child) {
                // Merged into its parent's body: no joint.
                placed[j.child] = true;
                progress = true;
                continue;
            }
            let origin = pose_of(&awr_model::elementary_frame_of(&j.origin, &value));
            let post = pose_of(&awr_model::elementary_frame_of(&j.post, &value));
            if let Some(sw) = &swedish_of[ji] {
                // Out of the multibody: an impulse joint, solved without the multibody's
                // mass matrix ([`swedish`]).
                let (parent, child) = (links[j.parent], links[j.child]);
                let joint = world.insert_impulse_joint(parent, child, sw.joint());
                handle_of[ji] = Some(ColumnJoint::Impulse { joint, parent });
                placed[j.child] = true;
                progress = true;
                continue;
            }
            let joint = {
                let align = Pose::from_rotation(x_to(vec3(j.axis)));
                // A movable joint on no branch (an arm, a torso lift, a sensor mount) has no
                // column in the model and no command: it is held at its reference value
                // (such a joint is merged away unless its child closes a loop).
                let kind = if merge::held_fixed(robot, ji, assembled) {
                    JointKind::Fixed
                } else {
                    j.kind
                };
                let mask = match kind {
                    JointKind::Revolute | JointKind::Continuous => {
                        JointAxesMask::LOCKED_REVOLUTE_AXES
                    }
                    JointKind::Prismatic => JointAxesMask::LOCKED_PRISMATIC_AXES,
                    JointKind::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
                    JointKind::Floating | JointKind::Planar => {
                        return Err(diag(
                            file,
                            &format!("joint `{}`", j.name),
                            &format!(
                                "the rapier plant cannot build a {} joint inside the robot",
                                j.kind.as_str()
                            ),
                        ));
                    }
                };
                let mut joint = GenericJointBuilder::new(mask)
                    .local_frame1(bodies.offset[j.parent] * origin * align)
                    .local_frame2(post.inverse() * align)
                    .contacts_enabled(false)
                    .build();
                if kind.is_movable() && j.limits.lower.is_finite() && j.limits.upper.is_finite() {
                    let axis = if j.kind == JointKind::Prismatic {
                        JointAxis::LinX
                    } else {
                        JointAxis::AngX
                    };
                    joint.set_limits(axis, [j.limits.lower, j.limits.upper]);
                }
                joint
            };
            let h = world
                .insert_multibody_joint(links[j.parent], links[j.child], joint)
                .ok_or_else(|| {
                    diag(
                        file,
                        &format!("joint `{}`", j.name),
                        "closes a loop: the rapier plant needs a tree of joints",
                    )
                })?;
            handle_of[ji] = Some(ColumnJoint::Multibody(h));
            placed[j.child] = true;
            progress = true;
        }
    }
    Ok(handle_of)
}

/// The colliders: the wheels (and passive castors and skids, frictionless) on the robot,
/// `ground` (or the plane z = 0) for the world.
fn insert_colliders(
    world: &mut PhysicsWorld,
    robot: &Robot,
    bodies: &merge::LinkBodies,
    links: &[RigidBodyHandle],
    options: &PhysicsOptions,
    ground: Option<ColliderBuilder>,
) -> Vec<WheelInfo> {
    let value = |v: &awr_model::Value| robot.value(v);
    // The wheels (and passive castors), nothing else, so legs and chassis never scrape the
    // ground or each other.
    let mut wheels = Vec::new();
    for w in &robot.wheels {
        let j = &robot.joints[w.joint];
        // The wheel link's frame in its body's (the identity: a wheel joint moves).
        let post_inv = bodies.offset[j.child]
            * pose_of(&awr_model::elementary_frame_of(&j.post, &value)).inverse();
        let axle = post_inv.rotation * vec3(j.axis);
        let centre = post_inv.transform_point(vec3(j.axis) * w.axle_offset);
        let radius = robot.value(&w.radius);
        let width = wheel_width(robot, w);
        let body = links[j.child];
        // A Swedish wheel is always its sphere.
        let sphere = !matches!(w.kind, awr_model::WheelKind::Conventional);
        let shape = if sphere {
            WheelShape::Sphere
        } else {
            options.wheel_shape
        };
        let c = match shape {
            WheelShape::Sphere => {
                ColliderBuilder::ball(radius).position(Pose::from_translation(centre))
            }
            // rapier's cylinder is along its local y axis.
            WheelShape::Cylinder => ColliderBuilder::cylinder(width / 2.0, radius).position(
                Pose::from_parts(centre, Rotation::from_rotation_arc(Vector::Y, axle)),
            ),
        }
        .density(0.0)
        .friction(options.mu)
        .restitution(0.0);
        world.insert_collider(c.collision_groups(ROBOT_GROUPS), Some(body));
        wheels.push(WheelInfo {
            body,
            centre,
            axle,
            radius,
            sphere,
        });
    }
    for pc in &robot.passive_contacts {
        let c = ColliderBuilder::ball(pc.radius)
            .position(bodies.offset[pc.link] * Pose::from_translation(vec3(pc.center)))
            .density(0.0)
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Min);
        world.insert_collider(c.collision_groups(ROBOT_GROUPS), Some(links[pc.link]));
    }
    for (link, centre, rot, half, _) in box_skids(robot) {
        let c = ColliderBuilder::cuboid(half.x, half.y, half.z)
            .position(bodies.offset[link] * Pose::from_parts(centre, rot))
            .density(0.0)
            .friction(0.0)
            .friction_combine_rule(CoefficientCombineRule::Min);
        world.insert_collider(c.collision_groups(ROBOT_GROUPS), Some(links[link]));
    }
    let ground = ground.unwrap_or_else(|| {
        ColliderBuilder::halfspace(rapier3d_f64::na::Unit::new_unchecked(Vector::Z))
    });
    world.insert_collider(
        ground
            .friction(options.mu)
            .restitution(0.0)
            .collision_groups(GROUND_GROUPS),
        None,
    );
    wheels
}
