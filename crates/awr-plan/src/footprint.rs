//! The robot's whole footprint at a posture — chassis outline, legs, wheels — as shapes in
//! the chassis frame, and its clearance from walls given as 2-D polygons in the world.
//!
//! Shapes are polylines grown by a radius (a polygon with radius 0, a leg a capsule, a
//! wheel a disc): the chassis outline as awr-sim draws it; each leg from its first movable
//! joint to its leg end; each wheel a disc about its leg end that covers the wheel's
//! drawn footprint at every steering angle (steering turns the wheel about the leg end).

use awr_model::Robot;
use awr_sim::Geometry;

/// Radius of a leg drawn as a capsule (m).
pub const LEG_RADIUS: f64 = 0.015;

/// One shape: `points` (closed when `closed`) grown by `radius`.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// Vertices (x, y; m).
    pub points: Vec<[f64; 2]>,
    /// A closed polygon (its inside is part of the shape).
    pub closed: bool,
    /// Growth (m).
    pub radius: f64,
}

/// The footprint at joint values `q` (assembled order), in the chassis frame.
pub fn footprint(robot: &Robot, geometry: &Geometry, q: &[f64]) -> Vec<Shape> {
    let mut shapes = vec![Shape {
        points: geometry.chassis_outline(q),
        closed: true,
        radius: 0.0,
    }];
    let chains = geometry.chains(q);
    let ends = geometry.leg_ends(q);
    let wheels = geometry.wheel_footprints(q);
    for ((b, chain), end) in robot.branches.iter().zip(&chains).zip(&ends) {
        // chain: chassis origin, each movable joint's origin; the leg is from the first
        // movable joint to the leg end.
        let mut leg: Vec<[f64; 2]> = Vec::new();
        for p in chain.iter().skip(1) {
            leg.push(*p);
            if (p[0] - end[0]).abs() < 1e-12 && (p[1] - end[1]).abs() < 1e-12 {
                break;
            }
        }
        if leg.len() >= 2 {
            shapes.push(Shape {
                points: leg,
                closed: false,
                radius: LEG_RADIUS,
            });
        }
        let reach = wheels[b.wheel]
            .iter()
            .map(|c| (c[0] - end[0]).hypot(c[1] - end[1]))
            .fold(0.0, f64::max);
        shapes.push(Shape {
            points: vec![*end],
            closed: false,
            radius: reach,
        });
    }
    shapes
}

/// `shapes` placed at the world pose `[x, y, ψ]`.
pub fn placed(shapes: &[Shape], pose: [f64; 3]) -> Vec<Shape> {
    let (s, c) = pose[2].sin_cos();
    shapes
        .iter()
        .map(|sh| Shape {
            points: sh
                .points
                .iter()
                .map(|p| [pose[0] + c * p[0] - s * p[1], pose[1] + s * p[0] + c * p[1]])
                .collect(),
            closed: sh.closed,
            radius: sh.radius,
        })
        .collect()
}

/// Squared distance from `p` to the segment `a b` (no square root: the hot loop of the
/// planner).
fn seg_point2(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
    ex * ex + ey * ey
}

fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    o1 * o2 <= 0.0 && o3 * o4 <= 0.0 && (o1 != 0.0 || o2 != 0.0 || o3 != 0.0 || o4 != 0.0)
}

/// Squared distance between two segments.
fn seg_seg2(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    if segments_cross(a, b, c, d) {
        return 0.0;
    }
    seg_point2(a, b, c)
        .min(seg_point2(a, b, d))
        .min(seg_point2(c, d, a))
        .min(seg_point2(c, d, b))
}

/// Whether `p` lies inside the polygon `poly` (even–odd rule).
pub fn inside(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

fn edges(points: &[[f64; 2]], closed: bool) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    let n = points.len();
    let m = if closed && n > 2 {
        n
    } else {
        n.saturating_sub(1)
    };
    (0..m.max(usize::from(n == 1)))
        .map(move |i| (points[i], points[if n == 1 { 0 } else { (i + 1) % n }]))
}

/// Distance (m) from a shape to a wall polygon: 0 when they overlap, less the shape's
/// radius (negative when the grown shape reaches into the wall).
pub fn shape_to_wall(shape: &Shape, wall: &[[f64; 2]]) -> f64 {
    let overlap = shape.points.iter().any(|&p| inside(wall, p))
        || (shape.closed && wall.iter().any(|&w| inside(&shape.points, w)));
    let d = if overlap {
        0.0
    } else {
        let mut d2 = f64::INFINITY;
        for (a, b) in edges(&shape.points, shape.closed) {
            for (c, e) in edges(wall, true) {
                d2 = d2.min(seg_seg2(a, b, c, e));
            }
        }
        d2.sqrt()
    };
    d - shape.radius
}

/// Each shape's bounding circle (centre, radius including the shape's growth), in the
/// shapes' frame: a shape whose circle is farther from a wall than some distance is
/// farther from it than that.
pub fn circles(shapes: &[Shape]) -> Vec<([f64; 2], f64)> {
    shapes
        .iter()
        .map(|s| {
            let n = s.points.len().max(1) as f64;
            let c = s
                .points
                .iter()
                .fold([0.0, 0.0], |a, p| [a[0] + p[0] / n, a[1] + p[1] / n]);
            let r = s
                .points
                .iter()
                .map(|p| ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt())
                .fold(0.0, f64::max);
            (c, r + s.radius)
        })
        .collect()
}

/// The least distance (m) from the placed footprint to any wall (`+∞` without walls).
pub fn clearance<'w>(shapes: &[Shape], walls: impl IntoIterator<Item = &'w Vec<[f64; 2]>>) -> f64 {
    clearance_within(shapes, &circles(shapes), walls)
}

/// [`clearance`] with the shapes' [`circles`] given: a shape whose circle is farther from a
/// wall than the least distance found so far cannot lower it.
pub fn clearance_within<'w>(
    shapes: &[Shape],
    circles: &[([f64; 2], f64)],
    walls: impl IntoIterator<Item = &'w Vec<[f64; 2]>>,
) -> f64 {
    let mut d = f64::INFINITY;
    for w in walls {
        for (s, (c, r)) in shapes.iter().zip(circles) {
            if point_to_wall(*c, w) - r < d {
                d = d.min(shape_to_wall(s, w));
            }
        }
    }
    d
}

/// Whether the footprint keeps at least `need` (m) from every wall: `clearance ≥ need`,
/// decided without the least distance itself — a shape whose circle keeps `need` is not
/// measured, and the first shape that comes closer ends the test (the planner's hot loop).
pub fn keeps_clear<'w>(
    shapes: &[Shape],
    circles: &[([f64; 2], f64)],
    walls: impl IntoIterator<Item = &'w Vec<[f64; 2]>>,
    need: f64,
) -> bool {
    for w in walls {
        for (s, (c, r)) in shapes.iter().zip(circles) {
            if point_to_wall(*c, w) - r < need && shape_to_wall(s, w) < need {
                return false;
            }
        }
    }
    true
}

/// `wall` (world frame) in the frame of a chassis at the world pose `[x, y, ψ]`: distances
/// from it to shapes in the chassis frame are those from the placed shapes to the wall.
pub fn to_chassis(wall: &[[f64; 2]], pose: [f64; 3]) -> Vec<[f64; 2]> {
    let (s, c) = pose[2].sin_cos();
    wall.iter()
        .map(|w| {
            let (dx, dy) = (w[0] - pose[0], w[1] - pose[1]);
            [c * dx + s * dy, -s * dx + c * dy]
        })
        .collect()
}

/// A circle (centre, radius) holding every point of the shapes (chassis frame).
pub fn bounding_radius(shapes: &[Shape]) -> f64 {
    shapes
        .iter()
        .flat_map(|s| {
            s.points
                .iter()
                .map(move |p| (p[0] * p[0] + p[1] * p[1]).sqrt() + s.radius)
        })
        .fold(0.0, f64::max)
}

/// Distance from `p` to the polygon `wall` (0 inside).
pub fn point_to_wall(p: [f64; 2], wall: &[[f64; 2]]) -> f64 {
    if inside(wall, p) {
        return 0.0;
    }
    edges(wall, true)
        .map(|(a, b)| seg_point2(a, b, p))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
    }

    #[test]
    fn distances_to_a_wall() {
        let wall = square(1.0, -1.0, 2.0, 1.0);
        let disc = Shape {
            points: vec![[0.0, 0.0]],
            closed: false,
            radius: 0.25,
        };
        assert!((shape_to_wall(&disc, &wall) - 0.75).abs() < 1e-12);
        let leg = Shape {
            points: vec![[0.0, 0.0], [1.5, 0.0]],
            closed: false,
            radius: 0.1,
        };
        assert!((shape_to_wall(&leg, &wall) + 0.1).abs() < 1e-12);
        // a polygon around the wall overlaps it
        let around = Shape {
            points: square(0.0, -2.0, 3.0, 2.0),
            closed: true,
            radius: 0.0,
        };
        assert_eq!(shape_to_wall(&around, &wall), 0.0);
        let beside = Shape {
            points: square(-1.0, -0.5, 0.5, 0.5),
            closed: true,
            radius: 0.0,
        };
        assert!((clearance(&[beside], &[wall]) - 0.5).abs() < 1e-12);
        assert_eq!(clearance(&[], &Vec::<Vec<[f64; 2]>>::new()), f64::INFINITY);
    }

    #[test]
    fn the_planners_test_agrees_with_the_clearance_in_either_frame() {
        // A leg, a disc and a box against a wall, the chassis at several poses: the wall
        // taken into the chassis frame gives the placed footprint's clearance, and
        // keeps_clear is `clearance >= need` for needs on either side of it.
        let shapes = vec![
            Shape {
                points: vec![[0.1, 0.0], [0.6, 0.2]],
                closed: false,
                radius: 0.015,
            },
            Shape {
                points: vec![[0.6, 0.2]],
                closed: false,
                radius: 0.1,
            },
            Shape {
                points: square(-0.2, -0.2, 0.2, 0.2),
                closed: true,
                radius: 0.0,
            },
        ];
        let wall = square(0.5, 0.45, 0.7, 1.5);
        let circles = circles(&shapes);
        for pose in [
            [0.0, 0.0, 0.0],
            [0.1, 0.3, 0.4],
            [-0.2, 0.2, -1.1],
            [0.3, 0.5, 2.0],
        ] {
            let placed_d = clearance(&placed(&shapes, pose), [&wall]);
            let local = to_chassis(&wall, pose);
            let d = clearance_within(&shapes, &circles, [&local]);
            assert!((d - placed_d).abs() < 1e-12, "{pose:?}: {d} vs {placed_d}");
            for need in [d - 0.01, d + 0.01, 0.0, 0.03] {
                assert_eq!(
                    keeps_clear(&shapes, &circles, [&local], need),
                    d >= need,
                    "{pose:?} {need} {d}"
                );
            }
        }
    }

    #[test]
    fn placing_turns_and_moves() {
        let s = vec![Shape {
            points: vec![[1.0, 0.0]],
            closed: false,
            radius: 0.0,
        }];
        let p = placed(&s, [1.0, 2.0, std::f64::consts::FRAC_PI_2]);
        assert!((p[0].points[0][0] - 1.0).abs() < 1e-12);
        assert!((p[0].points[0][1] - 3.0).abs() < 1e-12);
    }
}
