//! The support-polygon geometry against closed forms: hulls, sides, the signed margin, the
//! ROAMeR's centre of mass and its support triangle.

use awr_analyze::support::{
    center_of_mass, contact_points, convex_hull, polygon_sides, stability_margin, support,
};
use std::path::Path;

fn roamer() -> awr_model::Robot {
    awr_model::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/roamer.yaml"),
        &Default::default(),
    )
    .unwrap()
}

#[test]
fn hull_sides_and_margin_of_simple_polygons() {
    let h = convex_hull(&[
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [0.0, 1.0],
        [0.5, 0.5],
        [0.5, 0.0],
    ]);
    assert_eq!(h.len(), 4, "{h:?}");
    let s = polygon_sides(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
    assert!((s.iter().sum::<f64>() - (2.0 + 2f64.sqrt())).abs() < 1e-12);
    assert!(polygon_sides(&[[0.0, 0.0], [1.0, 0.0]]).is_empty());
    // Unit square: 0.25 from the nearest edge at (0.25, 0.5); 0.5 outside at (1.5, 0.5).
    assert!((stability_margin(&h, [0.25, 0.5]).unwrap() - 0.25).abs() < 1e-12);
    assert!((stability_margin(&h, [1.5, 0.5]).unwrap() + 0.5).abs() < 1e-12);
    assert!((stability_margin(&h, [2.0, 2.0]).unwrap() + 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(stability_margin(&h[..2], [0.0, 0.0]), None);
}

/// Equilateral triangle of side a with the COM at its centre: margin = inradius a/(2√3).
#[test]
fn roamer_margin_is_the_inradius_of_its_symmetric_contact_triangle() {
    let robot = roamer();
    for th in [-2.0, -1.0, 0.0, 0.5, 2.0] {
        let mut q = vec![0.0; 9];
        for hip in [0, 3, 6] {
            q[hip] = th;
        }
        let s = support(&robot, &q);
        assert_eq!(s.sides.len(), 3);
        let a = s.sides[0];
        assert!(
            s.sides.iter().all(|x| (x - a).abs() < 1e-12),
            "{:?}",
            s.sides
        );
        let com = s.com.unwrap();
        assert!(com[0].abs() < 1e-12 && com[1].abs() < 1e-12, "{com:?}");
        assert!((s.margin_m.unwrap() - a / (2.0 * 3f64.sqrt())).abs() < 1e-12);
        // Contacts lie r = 0.05 below the wheel centres, h + r = 0.15 below the hip plane.
        assert!(
            s.contacts.iter().all(|c| (c[2] + 0.15).abs() < 1e-12),
            "{:?}",
            s.contacts
        );
    }
}

/// The COM as the mass-weighted mean of the link COMs (Table 2 masses), by hand for the
/// reference configuration: chassis at 0, each leg rod's COM at 0.15 m beyond the hip axis
/// (0.2 + 0.15 from the centre), wheels 0.05 further than the leg ends.
#[test]
fn center_of_mass_matches_the_hand_computation() {
    let robot = roamer();
    let mut q = vec![0.0; 9];
    q[0] = 0.0;
    q[3] = 1.0; // move one leg only: the COM shifts
    let (m, c) = center_of_mass(&robot, &q).unwrap();
    assert!((m - (7.0 + 3.0 * (0.237 + 0.206))).abs() < 1e-12, "{m}");
    // Leg 2: mounting angle 2π/3, hip 1 rad: rod COM at 0.2 u(2π/3) + 0.15 u(2π/3 + 1);
    // wheel (steer 0) at 0.2 u(2π/3) + 0.3 u(2π/3 + 1) + 0.05 u(2π/3 + 1).
    let u = |a: f64| [a.cos(), a.sin()];
    let t0: [f64; 3] = [
        0.0,
        2.0 * std::f64::consts::PI / 3.0,
        4.0 * std::f64::consts::PI / 3.0,
    ];
    let hips = [0.0, 1.0, 0.0];
    let mut sum = [0.0; 2];
    for i in 0..3 {
        let (a, b) = (u(t0[i]), u(t0[i] + hips[i]));
        for k in 0..2 {
            sum[k] += 0.237 * (0.2 * a[k] + 0.15 * b[k]) + 0.206 * (0.2 * a[k] + 0.35 * b[k]);
        }
    }
    for k in 0..2 {
        assert!(
            (c[k] - sum[k] / m).abs() < 1e-12,
            "{k}: {} vs {}",
            c[k],
            sum[k] / m
        );
    }
    assert_eq!(contact_points(&robot, &q).len(), 3);
}
