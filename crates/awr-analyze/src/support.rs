//! Support polygon and static stability: wheel contact points (forward kinematics of the
//! description, contact angle 0), their convex hull, the whole robot's centre of mass from
//! the inertials, and the stability margin.

use awr_model::Robot;
pub use awr_model::geometry::{
    by_joint, center_of_mass, contact_points, convex_hull, passive_points, polygon_sides,
    stability_margin,
};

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
