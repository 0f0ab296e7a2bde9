//! Swedish wheels (mecanum, omni) on rapier, which has no anisotropic friction.
//!
//! awr's kinematic model (docs/conventions.md) keeps one row per Swedish wheel: the velocity
//! of the hub's material point at the contact along the roller axis
//! `a = cos α · c_x + sin α · c_y` is zero (`c_z` up from the contact, `c_x = c_z × w`,
//! `c_y = c_z × c_x = −w` for the axle `w`); the roller in contact turns freely about `a`.
//! With the roller rate `ρ̇` the material point of the roller at the contact moves with the
//! angular velocity `ω = ω_carrier + θ̇ w + ρ̇ a` of the roller about the wheel centre.
//!
//! The model here: the wheel link is a rigid **sphere** of the wheel's radius at the wheel
//! centre (the envelope of the rollers at the contact), joined to the wheel joint's parent
//! (the non-spinning carrier) by a **spherical** joint. Its relative angular velocity
//! `ω_rel = ω − ω_carrier` is free in all three directions; it is read in the parent's
//! joint frame (`local_frame1`, where rapier's joint motor axes lie),
//! and that frame is chosen here as `[a, n, c_z]` with `n = c_z × a`, fixed on the carrier
//! (the roller in contact always has its axis at α in the carrier's ground plane, whichever
//! roller it is). The contact velocity of a point contact depends only on the horizontal
//! part of `ω_rel`, and `ω_rel = θ̇ w + ρ̇ a (+ a spin about c_z, which moves no contact
//! point)` has a unique solution for every horizontal `ω_rel` when `a ∦ w`. The wheel rate
//! is therefore
//!
//! `θ̇ = (ω_rel · n) / (w · n)`, and `w · n = −cos α` (from `n = −cos α w − sin α c_x`),
//!
//! and the wheel's drive is a torque along `n` of `τ / (w · n)`: its power
//! `τ (ω_rel · n) / (w · n) = τ θ̇` is the drive's, and it does no work on the roller's
//! (`a`) or the vertical spin (`n ⊥ a, c_z`). The sphere's contact with friction in every
//! direction then gives exactly the kinematic model's constraint: the roller's contact point
//! does not slip, and `θ̇ w + ρ̇ a` is the sphere's horizontal angular velocity.
//!
//! Dynamics: the sphere carries the wheel's mass at its centre with an *isotropic* inertia
//! equal to the wheel's inertia about its axle (the sphere tumbles with the rollers, so an
//! anisotropic tensor would rotate with it); the rollers' own spin inertia is thus
//! over-estimated (the whole wheel's), which matters only while the roller rates change.
//! The drive's reflected rotor inertia (the armature `J`, scaled to the wheel angle:
//! `J / (w · n)²`) is added to the sphere's isotropic inertia, so the rollers' and the
//! vertical spin's inertia are over-estimated by it too (turning at ω while the roller turns
//! at `ρ̇`, the drive supplies `J ρ̇ ω / (w · n)²` more about `n`). α = ±π/2 (rollers along
//! the axle) cannot be driven and is refused.
//!
//! The joint is an **impulse joint** between two free bodies, not a link of the robot's
//! reduced-coordinate multibody: rapier recomputes a multibody's mass matrix and its LU
//! factorisation at every solver iteration (a TGS substep), and with the spheres as four
//! 3-dof links of the mecanum base's multibody that was 64 % of its run time; as impulse
//! joints the four spheres cost the solver a few rows each (the mecanum's default run ran
//! 7× faster). A multibody joint carried the armature on its `n` coordinate alone; an
//! impulse joint has no coordinate for it, hence the isotropic rotor above (without any
//! rotor inertia the drive had no lag, and the PI loops designed for the drive's time
//! constant oscillated wheel rates between +18 and −10 rad/s from one step to the next;
//! an anisotropic inertia about `n` turned the run unstable). The contacts of a robot with
//! Swedish wheels are stiffer than rapier's default ([`crate::SWEDISH_CONTACT_HZ`]): their
//! softness acts on the light sphere, not on the share of the chassis a multibody link
//! carried, and at the default the spheres sank ~5 mm and rolled on a smaller radius.

use awr_model::{Frame, Robot};
use rapier3d_f64::prelude::*;

/// One Swedish wheel's spherical joint: frames, the drive direction and scale, and the wheel
/// angle integrated from its rate (the joint has no wheel-angle coordinate of its own).
#[derive(Debug, Clone)]
pub(crate) struct SwedishJoint {
    /// The joint's frame on the carrier, `[a, n, c_z]` at the wheel centre.
    pub frame1: Pose,
    /// The joint's frame on the sphere (equal to `frame1` at the reference wheel angle).
    pub frame2: Pose,
    /// `1 / (w · n)`: `θ̇ = scale · (ω_rel · n)`.
    pub scale: f64,
    /// The axle in `frame1` coordinates (for placing the sphere at a wheel angle).
    pub axle: Vector,
    /// The wheel angle (rad), integrated from the measured `θ̇` at every control step.
    pub angle: f64,
}

/// The index of the drive's coordinate among the joint's three (`[a, n, c_z]`).
pub(crate) const DRIVE_DOF: usize = 1;

/// The joint axis of the drive's coordinate (rapier's motor axis).
pub(crate) const DRIVE_AXIS: JointAxis = JointAxis::AngY;

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

fn transpose_rotate(f: &Frame, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| f.r[k][i] * v[k]).sum())
}

impl SwedishJoint {
    /// The joint of wheel joint `ji` (roller angle `alpha`, disk centre `offset` along the
    /// axle from the joint origin): `origin` and `post` are the joint's elementary frames.
    /// `Err` says why the wheel cannot be built.
    pub(crate) fn new(
        robot: &Robot,
        ji: usize,
        alpha: f64,
        offset: f64,
        origin: Pose,
        post: Pose,
    ) -> Result<Self, String> {
        let j = &robot.joints[ji];
        let (motion, _) = robot.frames(&|_| 0.0);
        // In the joint's motion frame (after `origin`): the axle and the ground normal at
        // the reference configuration (chassis level).
        let w = v3(j.axis).normalize();
        let up = v3(transpose_rotate(&motion[ji], [0.0, 0.0, 1.0]));
        let up = up - w * up.dot(w);
        if up.length() < 1e-6 {
            return Err("has a vertical axle: a Swedish wheel must roll on its rollers".into());
        }
        let cz = up.normalize();
        let cx = cz.cross(w);
        let cy = cz.cross(cx);
        let (s, c) = alpha.sin_cos();
        let a = cx * c + cy * s;
        let n = cz.cross(a);
        let wn = w.dot(n);
        if wn.abs() < 1e-3 {
            return Err(format!(
                "has its rollers along the axle (roller angle {alpha} rad): the drive cannot turn the wheel against the ground"
            ));
        }
        let rot = Rotation::from_mat3(&Matrix::from_cols(a, n, cz)).normalize();
        let centre = Pose::from_parts(w * offset, rot);
        Ok(SwedishJoint {
            frame1: origin * centre,
            frame2: post.inverse() * centre,
            scale: 1.0 / wn,
            axle: rot.inverse() * w,
            angle: 0.0,
        })
    }

    /// The impulse joint: a spherical joint between the frames.
    pub(crate) fn joint(&self) -> GenericJoint {
        GenericJointBuilder::new(JointAxesMask::LOCKED_SPHERICAL_AXES)
            .local_frame1(self.frame1)
            .local_frame2(self.frame2)
            .contacts_enabled(false)
            .build()
    }

    /// The drive direction `n` in the world, from the carrier's pose.
    pub(crate) fn drive_axis(&self, carrier: &Pose) -> Vector {
        (carrier.rotation * self.frame1.rotation) * Vector::Y
    }

    /// The wheel rate `θ̇` from the joint's three generalized velocities (`ω_rel` in
    /// `[a, n, c_z]`).
    pub(crate) fn rate(&self, dofs: &[f64]) -> f64 {
        self.scale * dofs[DRIVE_DOF]
    }

    /// The torque on the sphere of a wheel torque `tau` (the carrier takes its opposite).
    pub(crate) fn torque(&self, carrier: &Pose, tau: f64) -> Vector {
        self.drive_axis(carrier) * (tau * self.scale)
    }

    /// The armature on the drive coordinate for a rotor inertia `j` reflected to the wheel.
    pub(crate) fn armature(&self, j: f64) -> f64 {
        j * self.scale * self.scale
    }

    /// The wheel's inertia as its drive sees it, the sphere of inertia `i` about every axis
    /// (the roller free): `i (w · n)²`.
    pub(crate) fn drive_inertia(&self, i: f64) -> f64 {
        i / (self.scale * self.scale)
    }
}

/// The sphere's mass properties: the link's mass at the wheel centre (`centre`, link frame)
/// with an isotropic inertia equal to the link's inertia about the axle (`axle`, link frame);
/// `None` for a link without an inertial.
pub(crate) fn sphere_mass(
    link: &awr_model::Link,
    centre: Vector,
    axle: Vector,
) -> Option<MassProperties> {
    let inr = link.inertial.as_ref().filter(|i| i.mass > 0.0)?;
    let [ixx, ixy, ixz, iyy, iyz, izz] = inr.inertia;
    // The axle in the inertia's frame.
    let fr = Frame::from_xyz_rpy([0.0; 3], inr.rpy);
    let b = transpose_rotate(&fr, [axle.x, axle.y, axle.z]);
    let i_axle = b[0] * (ixx * b[0] + ixy * b[1] + ixz * b[2])
        + b[1] * (ixy * b[0] + iyy * b[1] + iyz * b[2])
        + b[2] * (ixz * b[0] + iyz * b[1] + izz * b[2]);
    Some(MassProperties::new(
        centre,
        inr.mass,
        Vector::splat(i_axle.max(1e-9)),
    ))
}

/// Density of the default Swedish wheel (kg/m³): a wheel link without an inertial is given
/// a uniform disk of its radius and width at this density (a 0.1 m × 0.05 m mecanum wheel:
/// 0.2 kg). Its free roller coordinate needs a real inertia: with the 1 g default of other
/// massless links, rapier's solver leaves the roller spinning against the ground.
pub(crate) const DEFAULT_WHEEL_DENSITY: f64 = 500.0;

/// The default sphere of a wheel without an inertial: a disk of radius `r`, width `width`
/// at [`DEFAULT_WHEEL_DENSITY`], its mass at the centre and its axle inertia `m r² / 2` about
/// every axis.
pub(crate) fn default_sphere_mass(centre: Vector, r: f64, width: f64) -> MassProperties {
    let m = DEFAULT_WHEEL_DENSITY * std::f64::consts::PI * r * r * width;
    MassProperties::new(centre, m, Vector::splat(0.5 * m * r * r))
}
