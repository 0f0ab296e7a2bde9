//! Payload phases on the rapier plant, and the support the plant measures.
//!
//! A payload phase is a mass carried at a point of the chassis frame over a time span
//! (`awr plan`'s `payload:` phases). Each phase is a body of its own, fixed to the chassis
//! body by a fixed multibody joint at that point — a child link, so rapier carries its
//! offset from the chassis' centre of mass the way it carries a leg's — whose mass is the
//! phase's while the phase lasts and [`MIN_MASS`](crate::MIN_MASS) outside it: its weight
//! loads the wheels on its side, its inertia tips the robot when the chassis accelerates.
//! The mass is set before each control step from the step's midpoint
//! ([`RapierPlant::apply_payload_phases`]); rapier recomputes the body's mass properties
//! and the multibody's mass matrix at the next step.
//!
//! [`RapierPlant::support`] measures what carries the robot: the centre of mass of every
//! body (payload included), the ground's normal forces on the robot's colliders over the
//! last physics step and their centre of pressure, and the signed distance from the centre
//! of pressure to the edges of the contact points' convex hull — the support margin the
//! plant has (the robot tips when it reaches 0). [`Supported`] records it after every step.

use crate::{MIN_MASS, RapierPlant};
use awr_sim::{Measurement, Plant, PlantState, SimError, StageLaw};
use rapier3d_f64::prelude::*;

/// A mass carried on the chassis over a time span.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadPhase {
    /// Mass (kg).
    pub mass: f64,
    /// Where it sits, in the chassis frame (m).
    pub at: [f64; 3],
    /// Carried from this time (s) ...
    pub from: f64,
    /// ... to this one (s).
    pub to: f64,
}

impl PayloadPhase {
    /// Whether the phase holds at `t` (`from ≤ t ≤ to`).
    pub fn holds(&self, t: f64) -> bool {
        self.from <= t && t <= self.to
    }
}

/// Radius of the solid sphere whose inertia a payload gets (m).
const PAYLOAD_RADIUS: f64 = 0.05;

/// The mass properties of a phase's body: the payload's (a 5 cm solid sphere) while it
/// is carried, a massless link's 1 g otherwise.
fn phase_mass(mass: f64) -> MassProperties {
    let (m, r) = if mass > 0.0 {
        (mass, PAYLOAD_RADIUS)
    } else {
        (MIN_MASS, 0.01)
    };
    MassProperties::new(Vector::ZERO, m, Vector::splat(0.4 * m * r * r))
}

/// One body per phase, fixed to `chassis` (the chassis link's body, the chassis frame at
/// `offset` in it) at the phase's point, without mass until its phase begins.
pub(crate) fn attach(
    world: &mut PhysicsWorld,
    chassis: RigidBodyHandle,
    offset: Pose,
    phases: &[PayloadPhase],
) -> Vec<RigidBodyHandle> {
    let base = *world.bodies[chassis].position() * offset;
    phases
        .iter()
        .map(|p| {
            let at = Pose::from_translation(Vector::new(p.at[0], p.at[1], p.at[2]));
            let rb = RigidBodyBuilder::dynamic()
                .pose(base * at)
                .additional_mass_properties(phase_mass(0.0))
                .can_sleep(false)
                .build();
            let h = world.insert_body(rb);
            let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_FIXED_AXES)
                .local_frame1(offset * at)
                .local_frame2(Pose::IDENTITY)
                .contacts_enabled(false)
                .build();
            world.insert_multibody_joint(chassis, h, joint);
            h
        })
        .collect()
}

/// What carries the robot at the end of a control step ([`RapierPlant::support`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Support {
    /// Centre of mass of every body, payload included (world, m).
    pub com: [f64; 3],
    /// Total mass (kg).
    pub mass: f64,
    /// Every contact point with the ground carrying a load (world x, y; m) and its normal
    /// force (N, the last physics step's impulse over its duration).
    pub contacts: Vec<([f64; 2], f64)>,
    /// Centre of pressure of the normal forces (world x, y; m); `None` without load.
    pub cop: Option<[f64; 2]>,
    /// Signed distance from the centre of pressure to the nearest edge of the contact
    /// points' convex hull (m, positive inside); `None` with fewer than three contact
    /// points apart or without load.
    pub margin: Option<f64>,
}

impl RapierPlant {
    /// Give every payload phase's body its mass at `t` (the phase's while it holds).
    pub(crate) fn apply_payload_phases(&mut self, t: f64) {
        for (h, p) in self.payloads.iter().zip(&self.options.payload_phases) {
            let m = phase_mass(if p.holds(t) { p.mass } else { 0.0 });
            let rb = &mut self.world.bodies[*h];
            if rb.mass() != m.mass() {
                rb.set_additional_mass_properties(m, true);
            }
        }
    }

    /// The support the plant measures now (see the module).
    pub fn support(&self) -> Support {
        let mut mass = 0.0;
        let mut first = [0.0; 3];
        for (_, rb) in self.world.bodies.iter() {
            let (m, c) = (rb.mass(), rb.center_of_mass());
            mass += m;
            first[0] += m * c.x;
            first[1] += m * c.y;
            first[2] += m * c.z;
        }
        let com = first.map(|x| x / mass.max(1e-12));
        let h = self.world.integration_parameters.dt;
        let mut contacts = Vec::new();
        let ground = self
            .world
            .colliders
            .iter()
            .find(|(_, c)| c.parent().is_none())
            .map(|(g, _)| g);
        if let Some(ground) = ground {
            for pair in self.world.narrow_phase.contact_pairs_with(ground) {
                let robot_first = pair.collider1 != ground;
                let robot = if robot_first {
                    pair.collider1
                } else {
                    pair.collider2
                };
                let Some(c) = self.world.colliders.get(robot) else {
                    continue;
                };
                for m in pair.solver_manifolds() {
                    for p in &m.points {
                        let f = (p.data.impulse * m.data.normal.z).abs() / h;
                        if f <= 0.0 {
                            continue;
                        }
                        let local = if robot_first { p.local_p1 } else { p.local_p2 };
                        let x = c.position().transform_point(local);
                        contacts.push(([x.x, x.y], f));
                    }
                }
            }
        }
        let load: f64 = contacts.iter().map(|(_, f)| f).sum();
        let cop = (load > 0.0).then(|| {
            let s = contacts
                .iter()
                .fold([0.0; 2], |a, (p, f)| [a[0] + f * p[0], a[1] + f * p[1]]);
            [s[0] / load, s[1] / load]
        });
        let points: Vec<[f64; 2]> = contacts.iter().map(|(p, _)| *p).collect();
        let margin = cop.and_then(|c| hull_margin(&points, c));
        Support {
            com,
            mass,
            contacts,
            cop,
            margin,
        }
    }
}

/// The convex hull of `points` (counter-clockwise, Andrew's monotone chain); points
/// closer than 1 mm count once.
fn hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup_by(|a, b| (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-3);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = out.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 {
            Box::new(p.iter())
        } else {
            Box::new(p.iter().rev())
        };
        for &x in iter {
            while out.len() >= start + 2 && cross(out[out.len() - 2], out[out.len() - 1], x) <= 0.0
            {
                out.pop();
            }
            out.push(x);
        }
        out.pop();
    }
    out
}

/// Signed distance from `c` to the nearest edge of the convex hull of `points` (positive
/// inside); `None` when the hull has no area.
pub fn hull_margin(points: &[[f64; 2]], c: [f64; 2]) -> Option<f64> {
    let h = hull(points);
    if h.len() < 3 {
        return None;
    }
    let mut d = f64::INFINITY;
    for i in 0..h.len() {
        let (a, b) = (h[i], h[(i + 1) % h.len()]);
        let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
        let len = ex.hypot(ey);
        if len < 1e-12 {
            continue;
        }
        // Inward normal of a counter-clockwise edge: its left.
        d = d.min((ex * (c[1] - a[1]) - ey * (c[0] - a[0])) / len);
    }
    Some(d)
}

/// One control step's support ([`Supported`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSample {
    /// End of the step (s).
    pub t: f64,
    /// The support then.
    pub support: Support,
}

/// The rapier plant recording its [`Support`] after every control step.
pub struct Supported {
    /// The plant.
    pub plant: RapierPlant,
    /// One sample per control step since the last reset.
    pub log: Vec<SupportSample>,
}

impl Supported {
    /// Record `plant`'s support.
    pub fn new(plant: RapierPlant) -> Self {
        Supported {
            plant,
            log: Vec::new(),
        }
    }

    /// The least support margin over the samples from `after` (s) on where the plant
    /// carries at least `fraction` of its weight (the robot settling onto its wheels at
    /// the start carries less); `None` without any.
    pub fn least_margin(&self, after: f64, fraction: f64) -> Option<f64> {
        self.least_margin_where(|t| t >= after, fraction)
    }

    /// [`Self::least_margin`] over the samples whose time `t` passes `keep`.
    pub fn least_margin_where(&self, keep: impl Fn(f64) -> bool, fraction: f64) -> Option<f64> {
        let g = self.plant.options.gravity;
        self.log
            .iter()
            .filter(|s| keep(s.t))
            .filter(|s| {
                let load: f64 = s.support.contacts.iter().map(|(_, f)| f).sum();
                load >= fraction * s.support.mass * g
            })
            .filter_map(|s| s.support.margin)
            .reduce(f64::min)
    }
}

impl Plant for Supported {
    fn kind(&self) -> awr_sim::PlantChoice {
        self.plant.kind()
    }
    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError> {
        self.log.clear();
        self.plant.reset(pose, q)
    }
    fn state(&self) -> &PlantState {
        self.plant.state()
    }
    fn measure(&mut self, cmd: &[f64]) -> Result<Measurement, SimError> {
        self.plant.measure(cmd)
    }
    fn efforts(&self) -> &[f64] {
        Plant::efforts(&self.plant)
    }
    fn advance(
        &mut self,
        t: f64,
        dt: f64,
        u: &[f64],
        law: &mut StageLaw<'_>,
    ) -> Result<(), SimError> {
        self.plant.advance(t, dt, u, law)?;
        self.log.push(SupportSample {
            t: t + dt,
            support: self.plant.support(),
        });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_margin_of_a_square() {
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        assert!((hull_margin(&sq, [0.5, 0.5]).unwrap() - 0.5).abs() < 1e-12);
        assert!((hull_margin(&sq, [0.9, 0.5]).unwrap() - 0.1).abs() < 1e-12);
        assert!((hull_margin(&sq, [1.2, 0.5]).unwrap() + 0.2).abs() < 1e-12);
        assert_eq!(hull_margin(&[[0.0, 0.0], [1.0, 0.0]], [0.5, 0.0]), None);
    }
}
