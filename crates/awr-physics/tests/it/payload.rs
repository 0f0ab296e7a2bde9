//! Payload phases on the rapier plant: the mass is carried at its offset while its phase
//! lasts, and the plant's own measured centre of mass and centre of pressure move toward it.

use awr_physics::payload::{PayloadPhase, Supported};
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::{Plant, PlantState, SimError};

use crate::robot;

#[test]
fn an_offset_payload_loads_its_side_during_its_phase() {
    let r = robot("robots/roamer.yaml");
    let (mass, y) = (6.0, 0.25);
    let o = PhysicsOptions {
        payload_phases: vec![PayloadPhase {
            mass,
            at: [0.0, y, 0.0],
            from: 0.3,
            to: 0.6,
        }],
        ..PhysicsOptions::default()
    };
    let mut p = Supported::new(RapierPlant::new(&r, &o).unwrap());
    let n = p.state().q.len();
    p.reset([0.0; 3], &vec![0.0; n]).unwrap();
    let mut law = |_: &PlantState, _: f64| -> Result<Vec<f64>, SimError> { Ok(vec![0.0; n]) };
    for k in 0..900 {
        p.advance(k as f64 * 1e-3, 1e-3, &vec![0.0; n], &mut law)
            .unwrap();
    }
    let at = |t: f64| {
        let s = p.log.iter().find(|s| s.t >= t - 1e-9).unwrap();
        s.support.clone()
    };
    let (before, during, after) = (at(0.28), at(0.58), at(0.88));
    // (the phase's body weighs a massless link's 1 g outside its phase)
    let robot_mass = before.mass - awr_physics::MIN_MASS;
    // The plant's centre of mass moves by m·y/(M + m) toward the payload, and back.
    let shift = mass * y / (robot_mass + mass);
    assert!(
        (during.mass - robot_mass - mass).abs() < 1e-9,
        "{}",
        during.mass
    );
    assert!(
        (during.com[1] - before.com[1] - shift).abs() < 1e-3,
        "COM y {} -> {} (expected a shift of {shift})",
        before.com[1],
        during.com[1]
    );
    assert!((after.com[1] - before.com[1]).abs() < 1e-3);
    // The wheels carry it: the normal forces add up to the weight, and their centre of
    // pressure follows the centre of mass (the robot at rest).
    let load = |s: &awr_physics::payload::Support| s.contacts.iter().map(|(_, f)| f).sum::<f64>();
    let g = 9.81;
    assert!(
        (load(&during) - (robot_mass + mass) * g).abs() < 0.02 * (robot_mass + mass) * g,
        "load {} N",
        load(&during)
    );
    let (c0, c1, c2) = (before.cop.unwrap(), during.cop.unwrap(), after.cop.unwrap());
    assert!(
        (c1[1] - c0[1] - shift).abs() < 5e-3,
        "centre of pressure y {} -> {} (expected a shift of {shift})",
        c0[1],
        c1[1]
    );
    assert!((c2[1] - c0[1]).abs() < 5e-3, "{c0:?} {c2:?}");
    // ... and the margin to the support polygon's edges shrinks on the payload's side.
    let (m0, m1) = (before.margin.unwrap(), during.margin.unwrap());
    assert!(m1 < m0 - 0.5 * shift, "margin {m0} -> {m1}");
}
