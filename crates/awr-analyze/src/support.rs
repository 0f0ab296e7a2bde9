//! Support polygon and static stability: wheel contact points (forward kinematics of the
//! description, contact angle 0), their convex hull, the whole robot's centre of mass from
//! the inertials, and the stability margin.

use awr_model::Robot;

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

/// Joint values by joint index from values in the layout's (assembled) order; 0 elsewhere.
pub fn by_joint(assembled: &[usize], q: &[f64]) -> impl Fn(usize) -> f64 {
    let pairs: Vec<(usize, f64)> = assembled.iter().copied().zip(q.iter().copied()).collect();
    move |j| pairs.iter().find(|(x, _)| *x == j).map_or(0.0, |p| p.1)
}

/// Wheel contact points in the chassis frame (x, y, z) at joint values `q` (assembled
/// order), contact angle 0: the point of the disk lowest at the reference configuration.
pub fn contact_points(robot: &Robot, q: &[f64]) -> Vec<[f64; 3]> {
    let assembled = robot.assembled_joints();
    let (motion, _) = robot.frames(&by_joint(&assembled, q));
    let (motion0, _) = robot.frames(&|_| 0.0);
    robot
        .wheels
        .iter()
        .map(|w| {
            let a = robot.joints[w.joint].axis;
            let f0 = &motion0[w.joint];
            let down = [-f0.r[2][0], -f0.r[2][1], -f0.r[2][2]];
            let along = down[0] * a[0] + down[1] * a[1] + down[2] * a[2];
            let d: [f64; 3] = std::array::from_fn(|i| down[i] - along * a[i]);
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt().max(1e-12);
            let r = robot.value(&w.radius);
            let local: [f64; 3] = std::array::from_fn(|i| a[i] * w.axle_offset + r * d[i] / n);
            motion[w.joint].point(local)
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

/// Support polygon and stability at one configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Support {
    /// Contact points per wheel (chassis frame, m).
    pub contacts: Vec<[f64; 3]>,
    /// Passive contact points (castors), also corners of the polygon (chassis frame, m).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub passive: Vec<[f64; 3]>,
    /// The support polygon (convex hull of the contacts' x, y; counter-clockwise).
    pub polygon: Vec<[f64; 2]>,
    /// Its side lengths (m).
    pub sides: Vec<f64>,
    /// Total mass (kg), if the description has inertials.
    pub mass_kg: Option<f64>,
    /// Centre of mass (chassis frame, m).
    pub com: Option<[f64; 3]>,
    /// Distance from the COM's projection to the polygon's nearest edge (m), positive inside.
    pub margin_m: Option<f64>,
}

/// The support polygon at `q`.
pub fn support(robot: &Robot, q: &[f64]) -> Support {
    let contacts = contact_points(robot, q);
    let passive = passive_points(robot, q);
    let xy: Vec<[f64; 2]> = contacts
        .iter()
        .chain(&passive)
        .map(|c| [c[0], c[1]])
        .collect();
    let polygon = convex_hull(&xy);
    let com = center_of_mass(robot, q);
    Support {
        sides: polygon_sides(&xy),
        margin_m: com.and_then(|(_, c)| stability_margin(&polygon, [c[0], c[1]])),
        mass_kg: com.map(|c| c.0),
        com: com.map(|c| c.1),
        contacts,
        passive,
        polygon,
    }
}
