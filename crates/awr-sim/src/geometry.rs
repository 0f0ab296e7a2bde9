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
    /// The chassis outline as drawn (x, y in the chassis frame, closed): its collision (else
    /// visual) box as a rectangle turned by its yaw, its cylinder or sphere as a circle; with
    /// neither (a mesh), the rectangle around the wheel contacts at `q`, 5 cm wider.
    pub fn chassis_outline(&self, q: &[f64]) -> Vec<[f64; 2]> {
        let l = &self.robot.links[self.robot.chassis];
        let shape = l.collision.iter().chain(&l.visual).find(|s| {
            matches!(
                s.geometry,
                awr_model::Geometry::Box { .. }
                    | awr_model::Geometry::Cylinder { .. }
                    | awr_model::Geometry::Sphere { .. }
            )
        });
        let circle = |c: [f64; 2], r: f64| -> Vec<[f64; 2]> {
            (0..=40)
                .map(|i| {
                    let a = i as f64 / 40.0 * std::f64::consts::TAU;
                    [c[0] + r * a.cos(), c[1] + r * a.sin()]
                })
                .collect()
        };
        let rect = |c: [f64; 2], hx: f64, hy: f64, yaw: f64| -> Vec<[f64; 2]> {
            let (s, co) = yaw.sin_cos();
            [
                (-1.0, -1.0),
                (1.0, -1.0),
                (1.0, 1.0),
                (-1.0, 1.0),
                (-1.0, -1.0),
            ]
            .iter()
            .map(|&(a, b)| {
                let (x, y) = (a * hx, b * hy);
                [c[0] + co * x - s * y, c[1] + s * x + co * y]
            })
            .collect()
        };
        match shape {
            Some(sh) => {
                let c = [sh.xyz[0], sh.xyz[1]];
                match sh.geometry {
                    awr_model::Geometry::Box { size } => {
                        rect(c, 0.5 * size[0], 0.5 * size[1], sh.rpy[2])
                    }
                    awr_model::Geometry::Cylinder { radius, .. }
                    | awr_model::Geometry::Sphere { radius } => circle(c, radius),
                    _ => circle(c, 0.1),
                }
            }
            None => {
                let pts = self.contacts(q);
                let (mut x0, mut x1, mut y0, mut y1) = (-0.05f64, 0.05f64, -0.05f64, 0.05f64);
                for p in &pts {
                    x0 = x0.min(p[0]);
                    x1 = x1.max(p[0]);
                    y0 = y0.min(p[1]);
                    y1 = y1.max(p[1]);
                }
                rect(
                    [0.5 * (x0 + x1), 0.5 * (y0 + y1)],
                    0.5 * (x1 - x0) + 0.05,
                    0.5 * (y1 - y0) + 0.05,
                    0.0,
                )
            }
        }
    }
    /// Each wheel's footprint as drawn (x, y in the chassis frame, closed): a rectangle
    /// `2r` long along its rolling direction and `0.4 r` wide, centred on its contact.
    pub fn wheel_footprints(&self, q: &[f64]) -> Vec<Vec<[f64; 2]>> {
        self.contacts(q)
            .iter()
            .zip(self.wheel_directions(q))
            .zip(&self.robot.wheels)
            .map(|((c, d), w)| {
                let r = self.robot.value(&w.radius).abs();
                let (hx, hy) = (r, 0.2 * r);
                let n = [-d[1], d[0]];
                [
                    (-1.0, -1.0),
                    (1.0, -1.0),
                    (1.0, 1.0),
                    (-1.0, 1.0),
                    (-1.0, -1.0),
                ]
                .iter()
                .map(|&(a, b)| {
                    [
                        c[0] + a * hx * d[0] + b * hy * n[0],
                        c[1] + a * hx * d[1] + b * hy * n[1],
                    ]
                })
                .collect()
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
