//! The rover's rough ground on rapier: awr-sim's terrain ([`awr_sim::terrain::Terrain`]) as
//! the ground the engine's wheels touch, the rover as the rapier plant's multibody on it with
//! its suspension (rockers, bogies) passive — gravity keeps every wheel on the ground — and
//! an [`awr_sim::rover::RoverPlant`] over it, so the rover loop (`awr_sim::rover`) drives it
//! with the same controllers as the kinematic rover plant.
//!
//! - Ground: every ball's (wheel's) contacts come from the analytic height field
//!   ([`TerrainDispatcher`]); the collider is a heightfield sampled every [`CELL_X`] along x
//!   and [`CELL_Y`] across, over the run's reach plus [`MARGIN`], for the broad phase and any
//!   other collider. Contacts are recomputed every step (rapier's contact recycling off: it
//!   kept a rolling wheel's contact point on the wheel as it rose with the rim, and the
//!   rover crept).
//! - A rocker-bogie whose two rockers hang on the chassis with parallel axes and nothing
//!   else holds the chassis (a description without its differential: the URDF tree cannot
//!   close the loop) would let the chassis swing about the rocker axis under gravity; the
//!   differential is modelled as a stiff torsion spring–damper on `q_l + s q_r` (`s` the sign
//!   of the axes' dot product: the chassis pitch is the rockers' mean), applied by the two
//!   rockers' joint motors, updated every physics step ([`DIFF_STIFFNESS`],
//!   [`DIFF_DAMPING`]).
//! - Start: resting on the ground at the scenario's `start_x`, after [`SETTLE_S`] of
//!   settling under gravity with the drives holding zero rates.
//! - Slip: per wheel touching the ground (gap below [`CONTACT_TOL`]), the velocity of the
//!   wheel's material point where it meets the terrain (awr-sim's contact point, the one the
//!   contact angle γ is taken at, moved up to the surface by the wheel's sinkage), by central
//!   differences of the engine's poses over the control step; the sample's slip is the norm
//!   of them all stacked, as the kinematic plant's residual `‖P Ẋ − Q q̇‖` is.
//! - Sensed contacts ([`RoverPlant::sensed_contacts`]): the direction of the normal
//!   impulses of each wheel's contacts with the ground in the last physics step.

use crate::{PhysicsOptions, RapierPlant};
use awr_model::{Diagnostic, Robot};
use awr_sim::SimError;
use awr_sim::rover::{RoverPlant, RoverScenario, rover_columns};
use awr_sim::terrain::Terrain;
use rapier3d_f64::parry::query::{DefaultQueryDispatcher, QueryDispatcher};
use rapier3d_f64::prelude::*;

mod ground;
pub use ground::TerrainDispatcher;

/// Heightfield cell along x (m).
pub const CELL_X: f64 = 0.01;
/// Heightfield cell across (y, m).
pub const CELL_Y: f64 = 0.02;
/// Ground beyond the rover's reach on every side (m).
pub const MARGIN: f64 = 1.0;
/// Settling time before t = 0 (s).
pub const SETTLE_S: f64 = 0.5;
/// Physics step (s); a control step is split into steps of at most this.
pub const PHYSICS_DT: f64 = 1e-3;
/// The differential's torsional stiffness on `q_l + s q_r` (N·m/rad).
pub const DIFF_STIFFNESS: f64 = 1e4;
/// The differential's damping (N·m·s/rad).
pub const DIFF_DAMPING: f64 = 100.0;
/// A wheel whose rim is within this of the ground counts as touching it (m).
pub const CONTACT_TOL: f64 = 5e-3;

/// The terrain as a rapier heightfield over `x` × `y` (world, m), cells [`CELL_X`] ×
/// [`CELL_Y`]. parry's heightfield is y-up over its local x–z grid; it is turned so its y
/// is world z (local z is then world −y).
pub fn heightfield(terrain: &Terrain, x: [f64; 2], y: [f64; 2]) -> ColliderBuilder {
    let (lx, ly) = (x[1] - x[0], y[1] - y[0]);
    let ncols = (lx / CELL_X).ceil() as usize + 1;
    let nrows = (ly / CELL_Y).ceil() as usize + 1;
    let (cx, cy) = (0.5 * (x[0] + x[1]), 0.5 * (y[0] + y[1]));
    let mut data = vec![0.0; nrows * ncols];
    for j in 0..ncols {
        let wx = cx + (-0.5 + j as f64 / (ncols - 1) as f64) * lx;
        for i in 0..nrows {
            let wy = cy - (-0.5 + i as f64 / (nrows - 1) as f64) * ly;
            // Column-major (parry's Array2).
            data[i + j * nrows] = terrain.height(wx, wy);
        }
    }
    ColliderBuilder::heightfield_with_flags(
        Array2::new(nrows, ncols, data),
        Vector::new(lx, 1.0, ly),
        HeightFieldFlags::empty(),
    )
    .position(heightfield_pose(x, y))
}

/// The pose of [`heightfield`]'s collider over `x` × `y`.
fn heightfield_pose(x: [f64; 2], y: [f64; 2]) -> Pose {
    Pose::from_parts(
        Vector::new(0.5 * (x[0] + x[1]), 0.5 * (y[0] + y[1]), 0.0),
        Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2),
    )
}

/// The rover on rapier over the scenario's terrain.
pub struct RapierRover {
    plant: RapierPlant,
    terrain: Terrain,
    /// The rockers' columns and the sign `s` of the differential's `q_l + s q_r`.
    differential: Option<(usize, usize, f64)>,
    t: f64,
    /// Per wheel, the velocity of the material point that was at its terrain contact when
    /// the last control step began: its displacement over the step / the step (finite
    /// differences of the engine's poses, as the planar plant measures slip — rapier's
    /// body velocities lag the poses).
    contact_velocity: Vec<[f64; 3]>,
}

impl RapierRover {
    /// Build the rover of `robot` on the terrain of `sc`, settled at `start_x`. Fails
    /// (naming the element) where [`RapierPlant::new`] does.
    pub fn new(
        robot: &Robot,
        options: &PhysicsOptions,
        sc: &RoverScenario,
    ) -> Result<Self, Diagnostic> {
        let file = robot.file.as_str();
        let assembled = robot.assembled_joints();
        let q0 = vec![0.0; assembled.len()];
        let contacts = awr_model::geometry::contact_points(robot, &q0);
        let half = contacts
            .iter()
            .map(|p| p[0].hypot(p[1]))
            .fold(0.0, f64::max);
        let reach = sc.speed.abs() * sc.duration;
        let x = [
            sc.start_x - reach - half - MARGIN,
            sc.start_x + reach + half + MARGIN,
        ];
        // The run is straight along x: across, the rover's width and the margin.
        let y = [-half - MARGIN, half + MARGIN];
        let options = PhysicsOptions {
            substeps: 1,
            ..options.clone()
        };

        let ground = heightfield(&sc.terrain, x, y);
        let mut plant = RapierPlant::build(robot, &options, Some(ground))?;
        // Every step a full contact update: rapier's contact recycling (a pair that moved
        // less than 5 cm keeps its points) keeps a rolling wheel's contact point fixed on
        // the wheel, so it rises off the ground with the rim, and the rover crept 6 %
        // behind its wheels on flat ground.
        plant.world.integration_parameters.contact_recycling = false;
        // Each ball–ground pair keeps its (at most two) manifolds apart: rapier's contact
        // clustering rebuilds merged lists whose length changes under its solver graph.
        plant.world.integration_parameters.contact_clustering = false;
        // Before the first step (no contact pair exists yet): the balls' contacts with the
        // ground from the analytic terrain.
        plant.world.narrow_phase = NarrowPhase::with_query_dispatcher(
            TerrainDispatcher {
                terrain: sc.terrain.clone(),
                ground: heightfield_pose(x, y),
            }
            .chain(DefaultQueryDispatcher),
        );
        let cols = rover_columns(robot);
        for &c in &cols.passive {
            plant.actuated[c] = false;
        }
        // The differential: two passive joints on the chassis with parallel axes.
        let differential = cols.differential;
        let ground_z = contacts
            .iter()
            .map(|p| sc.terrain.height(sc.start_x + p[0], p[1]))
            .fold(f64::NEG_INFINITY, f64::max);
        let mut rover = RapierRover {
            plant,
            terrain: sc.terrain.clone(),
            differential,
            t: -SETTLE_S,
            contact_velocity: Vec::new(),
        };
        let fail = |e: SimError| Diagnostic::error(file, None, "rapier rover", &e.to_string());
        rover
            .plant
            .reset_on(
                [sc.start_x, 0.0, 0.0],
                &q0,
                if ground_z.is_finite() { ground_z } else { 0.0 },
            )
            .map_err(fail)?;
        rover.advance(SETTLE_S, &q0).map_err(fail)?;
        rover.t = 0.0;
        Ok(rover)
    }

    /// The differential's torque law on the two rockers' motors at the current state.
    fn update_differential(&mut self) -> Result<(), SimError> {
        let Some((l, r, s)) = self.differential else {
            return Ok(());
        };
        let st = &self.plant.state;
        let (c, cd) = (st.q[l] + s * st.q[r], st.v[l] + s * st.v[r]);
        // τ_l = −(k c + d ċ)/2, τ_r = s τ_l: each rocker's motor aims at its own value and
        // rate less its share of the error.
        let targets = [
            (l, st.q[l] - 0.5 * c, st.v[l] - 0.5 * cd),
            (r, st.q[r] - 0.5 * s * c, st.v[r] - 0.5 * s * cd),
        ];
        for (col, pos, vel) in targets {
            self.plant
                .joint_data_mut(col)?
                .set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
                .set_motor(
                    JointAxis::AngX,
                    pos,
                    vel,
                    0.5 * DIFF_STIFFNESS,
                    0.5 * DIFF_DAMPING,
                )
                .set_motor_max_force(JointAxis::AngX, f64::MAX);
        }
        Ok(())
    }

    /// Per wheel: (gap, its terrain contact point in the world, the same point in the
    /// wheel body's frame).
    fn wheel_contacts(&self) -> Vec<(f64, Vector, Vector)> {
        self.plant
            .wheels
            .iter()
            .map(|w| {
                let pose = self.plant.world.bodies[w.body].position();
                let c = pose.transform_point(w.centre);
                let a = (pose.rotation * w.axle).normalize();
                let (gap, p, d) = self
                    .terrain
                    .contact([c.x, c.y, c.z], [a.x, a.y, a.z], w.radius);
                // A wheel pressed into the ground (the contact's compliance) touches it at
                // the surface, above its rim: the material point there is the one that
                // must not move.
                let sink = (-gap).max(0.0);
                let p = Vector::new(p[0], p[1], p[2]) - Vector::new(d[0], d[1], d[2]) * sink;
                (gap, p, pose.inverse_transform_point(p))
            })
            .collect()
    }

    /// Time since the settled start (s).
    #[must_use]
    pub fn time(&self) -> f64 {
        self.t
    }
}

impl RoverPlant for RapierRover {
    fn kind(&self) -> awr_sim::PlantChoice {
        awr_sim::PlantChoice::Rapier
    }

    fn pose(&self) -> [f64; 6] {
        let p = self.plant.world.bodies[self.plant.chassis].position();
        let m = Matrix::from_quat(p.rotation);
        // R = Rz(yaw) Ry(pitch) Rx(roll); columns x_axis, y_axis, z_axis.
        let pitch = (-m.x_axis.z).clamp(-1.0, 1.0).asin();
        let roll = m.y_axis.z.atan2(m.z_axis.z);
        // The heading, continuous over the run (the planar plant's unwrapped ψ).
        let yaw = self.plant.state.pose[2];
        [
            p.translation.x,
            p.translation.y,
            p.translation.z,
            roll,
            pitch,
            yaw,
        ]
    }

    fn q(&self) -> Vec<f64> {
        self.plant.state.q.clone()
    }

    fn measure(&mut self, _u: &[f64]) -> Result<(f64, f64), SimError> {
        let mut sq = 0.0;
        let mut gap = 0.0f64;
        for (k, (g, _, _)) in self.wheel_contacts().into_iter().enumerate() {
            gap = gap.max(g.abs());
            if g < CONTACT_TOL {
                let v = self.contact_velocity.get(k).copied().unwrap_or([0.0; 3]);
                sq += v.iter().map(|x| x * x).sum::<f64>();
            }
        }
        Ok((sq.sqrt(), gap))
    }

    fn sensed_contacts(&self) -> Vec<Option<[f64; 3]>> {
        // The normal impulses of the last physics step summed over each wheel's contacts
        // with the ground: the direction the ground pushes the wheel, reversed.
        let world = &self.plant.world;
        let Some((ground, _)) = world.colliders.iter().find(|(_, c)| c.parent().is_none()) else {
            return vec![None; self.plant.wheels.len()];
        };
        self.plant
            .wheels
            .iter()
            .map(|w| {
                let collider = *world.bodies[w.body].colliders().first()?;
                let pair = world.narrow_phase.contact_pair(collider, ground)?;
                // The manifolds' normals point from collider1 to collider2.
                let f = pair.total_impulse()
                    * if pair.collider1 == collider {
                        1.0
                    } else {
                        -1.0
                    };
                let n = f.length();
                (n > 1e-9).then(|| [f.x / n, f.y / n, f.z / n])
            })
            .collect()
    }

    fn advance(&mut self, dt: f64, u: &[f64]) -> Result<(), SimError> {
        let n = ((dt / PHYSICS_DT).ceil() as usize).max(1);
        let h = dt / n as f64;
        let start = self.wheel_contacts();
        let poses: Vec<Pose> = self
            .plant
            .wheels
            .iter()
            .map(|w| *self.plant.world.bodies[w.body].position())
            .collect();
        for _ in 0..n {
            self.update_differential()?;
            self.plant.advance_drives(self.t, h, u)?;
            self.t += h;
        }
        // Central differences: the material point at the contact when the step began,
        // moved forward, and the one at the contact when it ended, moved back. Either
        // alone carries the rim's centripetal acceleration `ω² r dt / 2` (a rolling wheel's
        // contact point leaves the ground on a cycloid: 2·10⁻³ m/s per wheel at 0.2 m/s and
        // 10 ms); the mean cancels it.
        let end = self.wheel_contacts();
        self.contact_velocity = start
            .iter()
            .zip(&end)
            .zip(self.plant.wheels.iter().zip(&poses))
            .map(|(((_, p0, local0), (_, p1, local1)), (w, pose0))| {
                let pose1 = self.plant.world.bodies[w.body].position();
                let forward = pose1.transform_point(*local0) - *p0;
                let back = *p1 - pose0.transform_point(*local1);
                let v = (forward + back) / (2.0 * dt);
                [v.x, v.y, v.z]
            })
            .collect();
        Ok(())
    }
}
