//! The rover's ground as the analytic terrain itself: a query dispatcher that gives rapier
//! the contacts of every ball collider (the wheels, any castor ball) with the ground from
//! awr-sim's height field `h(x, y)` ([`Terrain::ball_contacts`]: the nearest surface
//! points, their normals and distances), so the engine's wheels touch exactly the surface
//! the kinematic plant and the contact angles use — no triangles, no facet edges.
//!
//! The ground collider stays a heightfield: it is what rapier's broad phase sees, and any
//! other collider (a skid box) meets its triangles through parry's default dispatcher,
//! which this one falls back on for every pair it does not handle.
//!
//! Why: on the sampled heightfield (1 cm × 2 cm cells) a ball rolling over flat ground
//! touches several triangles at once, each contact its own manifold, merged by rapier's
//! contact clustering with warm-start impulses matched by position; the friction never
//! settled and the rover crept (docs/simulation.md, "The rover on rapier").

use awr_sim::terrain::Terrain;
use rapier3d_f64::parry::query::details::ContactManifoldsWorkspace;
use rapier3d_f64::parry::query::{
    ClosestPoints, Contact, ContactManifold, NonlinearRigidMotion, PersistentQueryDispatcher,
    QueryDispatcher, ShapeCastHit, ShapeCastOptions, ShapeDistance, ShapeIntersection,
    TrackedContact, Unsupported,
};
use rapier3d_f64::parry::shape::{PackedFeatureId, Shape};
use rapier3d_f64::prelude::{Pose, Real, Vector};

/// Contact manifolds per ball–ground pair: the deepest two contacts (a ball in a
/// concave corner touches twice).
pub const MANIFOLDS: usize = 2;

/// Ball–terrain contacts from the analytic height field; everything else unsupported (so a
/// [`rapier3d_f64::parry::query::QueryDispatcherChain`] falls back on the default).
#[derive(Clone)]
pub struct TerrainDispatcher {
    /// The height field.
    pub terrain: Terrain,
    /// The ground collider's pose in the world (the heightfield's frame).
    pub ground: Pose,
}

impl QueryDispatcher for TerrainDispatcher {
    fn intersection_test(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeIntersection, Unsupported> {
        Err(Unsupported)
    }
    fn distance(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
    ) -> Result<ShapeDistance, Unsupported> {
        Err(Unsupported)
    }
    fn contact(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<Option<Contact>, Unsupported> {
        Err(Unsupported)
    }
    fn closest_points(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Real,
    ) -> Result<ClosestPoints, Unsupported> {
        Err(Unsupported)
    }
    fn cast_shapes(
        &self,
        _: &Pose,
        _: Vector,
        _: &dyn Shape,
        _: &dyn Shape,
        _: ShapeCastOptions,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }
    fn cast_shapes_nonlinear(
        &self,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: &NonlinearRigidMotion,
        _: &dyn Shape,
        _: Real,
        _: Real,
        _: bool,
    ) -> Result<Option<ShapeCastHit>, Unsupported> {
        Err(Unsupported)
    }
}

impl<M: Default, C: Default + Copy> PersistentQueryDispatcher<M, C> for TerrainDispatcher {
    fn contact_manifolds(
        &self,
        pos12: &Pose,
        g1: &dyn Shape,
        g2: &dyn Shape,
        prediction: Real,
        manifolds: &mut Vec<ContactManifold<M, C>>,
        _workspace: &mut Option<ContactManifoldsWorkspace>,
    ) -> Result<(), Unsupported> {
        // Which side is the ground; the ball's pose relative to the ground's frame.
        let (radius, ball_in_ground, flipped) = match (
            g1.as_heightfield(),
            g2.as_ball(),
            g1.as_ball(),
            g2.as_heightfield(),
        ) {
            (Some(_), Some(b), _, _) => (b.radius, *pos12, false),
            (_, _, Some(b), Some(_)) => (b.radius, pos12.inverse(), true),
            _ => return Err(Unsupported),
        };
        let centre = self.ground * ball_in_ground.translation;
        let found = self
            .terrain
            .ball_contacts([centre.x, centre.y, centre.z], radius, prediction);
        // The warm-start data of the last contacts, matched to the new ones by position.
        let old: Vec<(Vector, C)> = manifolds
            .iter()
            .flat_map(|m| m.points.iter())
            .map(|p| (if flipped { p.local_p2 } else { p.local_p1 }, p.data))
            .collect();
        // A fixed number of manifolds, the unused ones empty: rapier's solver graph keeps
        // referring to a pair's manifolds by index, and a list that shrinks under it
        // panics ("stale ContactRef manifold ordinal").
        let mut found = found;
        found.sort_by(|a, b| a.dist.total_cmp(&b.dist));
        found.truncate(MANIFOLDS);
        manifolds.truncate(MANIFOLDS);
        while manifolds.len() < MANIFOLDS {
            manifolds.push(ContactManifold::with_data(0, 0, M::default()));
        }
        for m in manifolds.iter_mut().skip(found.len()) {
            m.points.clear();
        }
        let ground_inv = self.ground.inverse();
        let ball_rot_inv = ball_in_ground.rotation.inverse();
        for (m, c) in manifolds.iter_mut().zip(&found) {
            // In the ground's frame: the surface point and its normal; in the ball's: the
            // point of the ball's surface facing it.
            let p1 = ground_inv * Vector::new(c.point[0], c.point[1], c.point[2]);
            let n1 = ground_inv.rotation * Vector::new(c.normal[0], c.normal[1], c.normal[2]);
            let n2 = ball_rot_inv * -n1;
            let p2 = n2 * radius;
            let data = old
                .iter()
                .filter(|(q, _)| q.distance_squared(p1) < 1e-4)
                .min_by(|a, b| {
                    a.0.distance_squared(p1)
                        .total_cmp(&b.0.distance_squared(p1))
                })
                .map_or_else(C::default, |(_, d)| *d);
            let (fid1, fid2) = (PackedFeatureId::UNKNOWN, PackedFeatureId::UNKNOWN);
            let mut point = if flipped {
                m.local_n1 = n2;
                m.local_n2 = n1;
                TrackedContact::new(p2, p1, fid2, fid1, c.dist)
            } else {
                m.local_n1 = n1;
                m.local_n2 = n2;
                TrackedContact::new(p1, p2, fid1, fid2, c.dist)
            };
            point.data = data;
            m.points.clear();
            m.points.push(point);
        }
        Ok(())
    }

    fn contact_manifold_convex_convex(
        &self,
        _: &Pose,
        _: &dyn Shape,
        _: &dyn Shape,
        _: Option<&dyn rapier3d_f64::parry::query::details::NormalConstraints>,
        _: Option<&dyn rapier3d_f64::parry::query::details::NormalConstraints>,
        _: Real,
        _: &mut ContactManifold<M, C>,
    ) -> Result<(), Unsupported> {
        Err(Unsupported)
    }
}
