//! Geometry for drawing and for the support polygon, from awr-model's numeric geometry
//! (`awr_model::geometry`, the one place contact points and leg ends are computed): joint
//! positions along each branch, wheel contact points and headings, in the chassis frame,
//! at any configuration.

use awr_model::Robot;

/// A robot's planar geometry.
pub struct Geometry<'a> {
    robot: &'a Robot,
    joints: Vec<usize>,
}

impl<'a> Geometry<'a> {
    /// Geometry of a robot (columns in the constraint model's assembled joint order).
    pub fn new(robot: &'a Robot) -> Self {
        Geometry {
            robot,
            joints: robot.assembled_joints(),
        }
    }
    fn qf(&self, q: &[f64]) -> impl Fn(usize) -> f64 {
        awr_model::geometry::by_joint(&self.joints, q)
    }
    /// Per branch: chassis origin, then the origin of each movable joint, then the wheel
    /// centre (x, y in the chassis frame).
    pub fn chains(&self, q: &[f64]) -> Vec<Vec<[f64; 2]>> {
        let (motion, _) = self.robot.frames(&self.qf(q));
        self.robot
            .branches
            .iter()
            .map(|b| {
                let mut pts = vec![[0.0, 0.0]];
                for &j in &b.joints {
                    if self.robot.joints[j].kind.is_movable() {
                        pts.push([motion[j].p[0], motion[j].p[1]]);
                    }
                }
                pts
            })
            .collect()
    }
    /// Wheel contact points (x, y in the chassis frame), as `awr_model::geometry` defines
    /// them (the disk point lowest at the reference configuration).
    pub fn contacts(&self, q: &[f64]) -> Vec<[f64; 2]> {
        awr_model::geometry::contact_points(self.robot, q)
            .into_iter()
            .map(|p| [p[0], p[1]])
            .collect()
    }
    /// Per branch, the last movable joint before the wheel (a caster's steering axis, the
    /// end of a ROAMeR leg), or the wheel centre where there is none (x, y, chassis frame).
    pub fn leg_ends(&self, q: &[f64]) -> Vec<[f64; 2]> {
        awr_model::geometry::leg_ends(self.robot, q)
    }
    /// Wheel rolling directions (unit x, y in the chassis frame): perpendicular to the axle.
    pub fn wheel_directions(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let (motion, _) = self.robot.frames(&self.qf(q));
        self.robot
            .wheels
            .iter()
            .map(|w| {
                let a = motion[w.joint].rotate(self.robot.joints[w.joint].axis);
                let n = (a[0] * a[0] + a[1] * a[1]).sqrt().max(1e-12);
                [-a[1] / n, a[0] / n]
            })
            .collect()
    }
    /// Radius of the chassis drawing (from its collision cylinder or box, else 0.1 m).
    pub fn chassis_radius(&self) -> f64 {
        let l = &self.robot.links[self.robot.chassis];
        l.collision
            .iter()
            .chain(&l.visual)
            .find_map(|s| match &s.geometry {
                awr_model::Geometry::Cylinder { radius, .. } => Some(*radius),
                awr_model::Geometry::Box { size } => Some(0.5 * size[0].max(size[1])),
                _ => None,
            })
            .unwrap_or(0.1)
    }
}

pub use awr_model::geometry::{convex_hull, polygon_sides};
