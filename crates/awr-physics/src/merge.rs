//! Fixed links merged into their parents' rigid bodies, as URDF importers do: a link on a
//! fixed joint (or on a movable joint no branch uses, which the plant holds at its
//! reference value) moves with its parent, so it becomes part of the parent's body — its
//! mass, centre of mass and inertia added to the body's by the parallel-axis theorem
//! (rapier's `MassProperties` sum), its colliders attached to the body at the link's pose.
//! A multibody link costs rapier per step whatever its mass; massless D-H frames, sensor
//! mounts and `base_footprint` links made the plant slow to a crawl (docs/simulation.md).

use awr_model::{Frame, JointKind, Robot};
use rapier3d_f64::prelude::*;

/// Which rigid body carries each link of the robot.
#[derive(Debug, Clone)]
pub(crate) struct LinkBodies {
    /// Per link, the link whose body carries it (itself for a body of its own).
    pub body_link: Vec<usize>,
    /// Per link, its frame in its body's frame (identity for a body of its own).
    pub offset: Vec<Pose>,
}

impl LinkBodies {
    /// Whether link `l` has a body of its own.
    pub fn owns_body(&self, l: usize) -> bool {
        self.body_link[l] == l
    }
}

/// Whether the plant holds joint `ji` fixed: a fixed joint, or a movable joint on no branch
/// (an arm, a torso lift, a sensor mount: no column in the model, no command).
pub(crate) fn held_fixed(robot: &Robot, ji: usize, assembled: &[usize]) -> bool {
    let j = &robot.joints[ji];
    j.kind == JointKind::Fixed || (j.kind.is_movable() && !assembled.contains(&ji))
}

/// Merge every link held fixed to its parent into the parent's body (transitively: a chain
/// of fixed links joins the first link with a moving joint, or the chassis). `keep[ji]`
/// keeps joint `ji` a joint whatever its kind (a Swedish wheel's spherical joint).
/// `frames` are the links' frames at the reference configuration (the one the plant's
/// fixed joints hold). A link that is the child of several joints (a loop) keeps its
/// joints, so the multibody insertion reports the loop.
pub(crate) fn link_bodies(
    robot: &Robot,
    assembled: &[usize],
    keep: &[bool],
    frames: &[Frame],
) -> LinkBodies {
    let n = robot.links.len();
    let mut parent_joint = vec![None; n];
    let mut parents = vec![0usize; n];
    for (ji, j) in robot.joints.iter().enumerate() {
        parents[j.child] += 1;
        parent_joint[j.child] = Some(ji);
    }
    let merges = |l: usize| -> Option<usize> {
        let ji = parent_joint[l]?;
        (l != robot.chassis && parents[l] == 1 && !keep[ji] && held_fixed(robot, ji, assembled))
            .then_some(robot.joints[ji].parent)
    };
    let mut body_link: Vec<usize> = (0..n).collect();
    for (l, b) in body_link.iter_mut().enumerate() {
        // Up the tree while the joint is held fixed; at most `n` steps (a tree).
        let mut at = l;
        for _ in 0..n {
            match merges(at) {
                Some(p) if p != l => at = p,
                _ => break,
            }
        }
        *b = at;
    }
    let pose = |f: &Frame| crate::pose_of(f);
    let offset = (0..n)
        .map(|l| pose(&frames[body_link[l]]).inverse() * pose(&frames[l]))
        .collect();
    LinkBodies { body_link, offset }
}

/// The mass properties of each body: the sum over the links it carries of each link's
/// (`None`: massless) moved into the body's frame; a body that carries no mass at all gets
/// `fallback` (the plant's [`crate::MIN_MASS`] sphere), so no body of the multibody is
/// massless.
pub(crate) fn body_masses(
    bodies: &LinkBodies,
    link_mass: &[Option<MassProperties>],
    fallback: MassProperties,
) -> Vec<Option<MassProperties>> {
    let n = bodies.body_link.len();
    let mut sum: Vec<Option<MassProperties>> = vec![None; n];
    for (l, mp) in link_mass.iter().enumerate() {
        if let Some(mp) = mp {
            let b = bodies.body_link[l];
            let moved = mp.transform_by(&bodies.offset[l]);
            sum[b] = Some(sum[b].map_or(moved, |s| s + moved));
        }
    }
    (0..n)
        .map(|l| bodies.owns_body(l).then(|| sum[l].unwrap_or(fallback)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merged_mass_is_the_parallel_axis_sum() {
        // Two 1 kg points at x = ±1 in one body: mass 2, COM at 0, inertia 2 about y and z.
        let bodies = LinkBodies {
            body_link: vec![0, 0],
            offset: vec![
                Pose::from_translation(Vector::new(1.0, 0.0, 0.0)),
                Pose::from_translation(Vector::new(-1.0, 0.0, 0.0)),
            ],
        };
        let point = MassProperties::new(Vector::ZERO, 1.0, Vector::ZERO);
        let fallback = MassProperties::new(Vector::ZERO, 1e-3, Vector::splat(1e-8));
        let m = body_masses(&bodies, &[Some(point), Some(point)], fallback);
        let m0 = m[0].expect("link 0 owns the body");
        assert!(m[1].is_none());
        assert!((m0.mass() - 2.0).abs() < 1e-12);
        assert!(m0.local_com.length() < 1e-12);
        let i = m0.reconstruct_inertia_matrix();
        assert!((i.y_axis.y - 2.0).abs() < 1e-12 && (i.z_axis.z - 2.0).abs() < 1e-12);
        assert!(i.x_axis.x.abs() < 1e-12);
        // Massless links only: the fallback.
        let m = body_masses(&bodies, &[None, None], fallback);
        assert!((m[0].expect("a body").mass() - 1e-3).abs() < 1e-15);
    }
}
