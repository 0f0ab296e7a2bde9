//! Numeric geometry of a description at any configuration, in the chassis frame — the one
//! place where contact points, leg ends, support polygons and the centre of mass are
//! computed (awr-kin takes its reference contact directions from here, awr-analyze its
//! support polygon, awr-sim its drawings and metrics). From [`Robot::frames`] only: no
//! symbols, no twists.
//!
//! A wheel's contact point at contact angle 0 is the point of the disk lowest at the
//! reference configuration (all joints 0), carried along by the branch's joints
//! (docs/conventions.md, "Contact").

use crate::{Frame, Robot};

/// Joint values by joint index from values in the layout's (assembled) order; 0 elsewhere.
pub fn by_joint(assembled: &[usize], q: &[f64]) -> impl Fn(usize) -> f64 {
    let pairs: Vec<(usize, f64)> = assembled.iter().copied().zip(q.iter().copied()).collect();
    move |j| pairs.iter().find(|(x, _)| *x == j).map_or(0.0, |p| p.1)
}

/// Unit vector, in the wheel joint's frame (before the spin), of the direction from the
/// wheel centre to the lowest point of the disk at the reference configuration (γ = 0).
pub fn reference_down(robot: &Robot, wheel: usize) -> [f64; 3] {
    let (motion_frames, _) = robot.frames(&|_| 0.0);
    down_in(robot, wheel, &motion_frames)
}

/// [`reference_down`] of every wheel, from one evaluation of the robot's frames.
pub fn reference_downs(robot: &Robot) -> Vec<[f64; 3]> {
    let (motion_frames, _) = robot.frames(&|_| 0.0);
    (0..robot.wheels.len())
        .map(|w| down_in(robot, w, &motion_frames))
        .collect()
}

fn down_in(robot: &Robot, wheel: usize, motion_frames: &[Frame]) -> [f64; 3] {
    let j = robot.wheels[wheel].joint;
    let f = &motion_frames[j];
    // world −z (chassis level at the reference pose) in the joint frame: Rᵀ·(0,0,−1)
    let down = [-f.r[2][0], -f.r[2][1], -f.r[2][2]];
    let a = robot.joints[j].axis;
    let along = down[0] * a[0] + down[1] * a[1] + down[2] * a[2];
    let d = [
        down[0] - along * a[0],
        down[1] - along * a[1],
        down[2] - along * a[2],
    ];
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    d.map(|x| x / n)
}

/// Wheel contact points in the chassis frame (x, y, z) at joint values `q` (assembled
/// order), contact angle 0: the point of the disk lowest at the reference configuration.
pub fn contact_points(robot: &Robot, q: &[f64]) -> Vec<[f64; 3]> {
    let assembled = robot.assembled_joints();
    let (motion, _) = robot.frames(&by_joint(&assembled, q));
    robot
        .wheels
        .iter()
        .zip(reference_downs(robot))
        .map(|(w, d)| {
            let a = robot.joints[w.joint].axis;
            let r = robot.value(&w.radius);
            let local: [f64; 3] = std::array::from_fn(|i| a[i] * w.axle_offset + r * d[i]);
            motion[w.joint].point(local)
        })
        .collect()
}

/// Wheel centres (x, y, z in the chassis frame) at joint values `q` (assembled order).
pub fn wheel_centres(robot: &Robot, q: &[f64]) -> Vec<[f64; 3]> {
    let assembled = robot.assembled_joints();
    let (motion, _) = robot.frames(&by_joint(&assembled, q));
    robot
        .wheels
        .iter()
        .map(|w| {
            let a = robot.joints[w.joint].axis;
            motion[w.joint].point(a.map(|x| x * w.axle_offset))
        })
        .collect()
}

/// Passive contact points (castors on fixed joints, `Robot::passive_contacts`) in the
/// chassis frame at joint values `q` (assembled order): the shape's centre carried by its
/// link, lowered by its extent below the centre at the reference pose.
pub fn passive_points(robot: &Robot, q: &[f64]) -> Vec<[f64; 3]> {
    if robot.passive_contacts.is_empty() {
        return Vec::new();
    }
    let assembled = robot.assembled_joints();
    let (_, links) = robot.frames(&by_joint(&assembled, q));
    robot
        .passive_contacts
        .iter()
        .map(|c| {
            let p = links[c.link].point(c.center);
            [p[0], p[1], p[2] - c.radius]
        })
        .collect()
}

/// Per branch, the last movable joint before the wheel (a caster's steering axis, a ROAMeR
/// leg's end), or the wheel centre where there is none: x, y in the chassis frame.
pub fn leg_ends(robot: &Robot, q: &[f64]) -> Vec<[f64; 2]> {
    let assembled = robot.assembled_joints();
    let (motion, _) = robot.frames(&by_joint(&assembled, q));
    robot
        .branches
        .iter()
        .map(|b| {
            let wheel = robot.wheels[b.wheel].joint;
            let j = b
                .joints
                .iter()
                .rev()
                .copied()
                .find(|&j| j != wheel && robot.joints[j].kind.is_movable())
                .unwrap_or(wheel);
            [motion[j].p[0], motion[j].p[1]]
        })
        .collect()
}

/// The whole robot's mass and centre of mass in the chassis frame at `q` (assembled order;
/// joints off the wheel branches at 0). `None` if no link has an inertial.
pub fn center_of_mass(robot: &Robot, q: &[f64]) -> Option<(f64, [f64; 3])> {
    let assembled = robot.assembled_joints();
    let (_, links) = robot.frames(&by_joint(&assembled, q));
    let mut m = 0.0;
    let mut c = [0.0; 3];
    for (l, f) in robot.links.iter().zip(&links) {
        if let Some(i) = &l.inertial {
            let p = f.point(i.com);
            m += i.mass;
            for k in 0..3 {
                c[k] += i.mass * p[k];
            }
        }
    }
    (m > 0.0).then(|| (m, c.map(|x| x / m)))
}

/// Convex hull (counter-clockwise, Andrew's monotone chain); fewer than three distinct
/// points are returned as they are.
pub fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &pt in &p {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], pt) <= 0.0 {
            lower.pop();
        }
        lower.push(pt);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &pt in p.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], pt) <= 0.0 {
            upper.pop();
        }
        upper.push(pt);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// Side lengths of the convex polygon through `points` (hull order; empty below 3 points).
pub fn polygon_sides(points: &[[f64; 2]]) -> Vec<f64> {
    let h = convex_hull(points);
    if h.len() < 3 {
        return Vec::new();
    }
    (0..h.len())
        .map(|i| {
            let (a, b) = (h[i], h[(i + 1) % h.len()]);
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
        })
        .collect()
}

/// Signed distance from `p` to the boundary of the convex polygon `hull` (counter-clockwise):
/// positive inside, negative outside. `None` below three vertices.
pub fn stability_margin(hull: &[[f64; 2]], p: [f64; 2]) -> Option<f64> {
    if hull.len() < 3 {
        return None;
    }
    let seg_dist = |a: [f64; 2], b: [f64; 2]| {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        ((p[0] - a[0] - t * dx).powi(2) + (p[1] - a[1] - t * dy).powi(2)).sqrt()
    };
    let mut inside = true;
    let mut d = f64::INFINITY;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < 0.0 {
            inside = false;
        }
        d = d.min(seg_dist(a, b));
    }
    Some(if inside { d } else { -d })
}
