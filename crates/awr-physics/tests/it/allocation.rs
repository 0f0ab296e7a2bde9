//! The effort allocation (`actuator.allocation: effort`) on the rapier plant: a PR2 whose
//! caster rotation drives are deliberately weak (1.5 N·m instead of the URDF's 6.5) has its
//! drives at their effort limits under the PI loops alone, and (nearly) none after the
//! transient when the casters are steered by their wheels' differential; the verdict names the drives
//! at their limit and the share of the time.

use super::run_on;
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::Allocation;
use awr_sim::verdict::{Targets, judge};

/// The PR2 with every caster rotation drive's effort cut to 1.5 N·m, loaded from a copy
/// in a scratch directory.
fn weak_pr2() -> awr_model::Robot {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let text = std::fs::read_to_string(
        std::path::Path::new(root).join("tests/fixtures/real-urdf/pr2_powered_casters.urdf"),
    )
    .unwrap();
    let urdf = r#"<limit effort="6.5" velocity="10"/>"#;
    assert_eq!(text.matches(urdf).count(), 4, "the four caster rotations");
    let weak = text.replace(urdf, r#"<limit effort="1.5" velocity="10"/>"#);
    let dir = std::env::temp_dir().join(format!("awr-weak-pr2-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("pr2_weak_casters.urdf");
    std::fs::write(&path, weak).unwrap();
    let r = awr_model::load(&path, &awr_model::LoadOptions::default()).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    r
}

#[test]
fn weak_caster_drives_are_relieved_by_the_wheels_differential() {
    let r = weak_pr2();
    let numeric = awr_kin::NumericModel::new(&r);
    let mut sc = awr_sim::default_scenario(&r, &numeric, awr_core::Family::Steered).unwrap();
    sc.duration = 6.0;
    sc.transient = 3.0;
    let efforts = {
        let p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
        p.efforts().to_vec()
    };
    let rotation: Vec<String> = ["fl", "fr", "bl", "br"]
        .iter()
        .map(|c| format!("{c}_caster_rotation_joint"))
        .collect();
    let mut verdicts = Vec::new();
    for allocation in [Allocation::None, Allocation::Effort] {
        sc.actuator.allocation = allocation;
        let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
        let run = run_on(&mut p, &r, &sc, awr_core::Family::Steered);
        let v = judge(&run, sc.transient, &Targets::default(), &efforts);
        eprintln!("{allocation:?}: {} ({:?})", v.describe(), run.summary(3.0));
        verdicts.push((v, run.summary(sc.transient)));
    }
    let (none, allocated) = (&verdicts[0], &verdicts[1]);
    // The PI loops alone: weak rotation drives (and wheels) sit at their limits.
    assert!(
        none.0
            .effort_limited
            .iter()
            .any(|e| rotation.contains(&e.joint) && e.share > 0.02 && e.effort == 1.5),
        "{:?}",
        none.0.effort_limited
    );
    assert!(
        none.0
            .describe()
            .contains("drives at their effort limit after the transient"),
        "{}",
        none.0.describe()
    );
    // Allocated: no wheel at its limit, and a caster rotation at most 0.5 % of the time
    // (measured: one, 0.1 %, against 6–23 % without), the path tracked.
    assert!(
        allocated
            .0
            .effort_limited
            .iter()
            .all(|e| rotation.contains(&e.joint) && e.share < 0.005),
        "{:?}",
        allocated.0.effort_limited
    );
    assert!(allocated.0.tracks, "{}", allocated.0.describe());
    assert!(
        allocated.1.torque_max_nm < 0.5 * none.1.torque_max_nm,
        "{} against {}",
        allocated.1.torque_max_nm,
        none.1.torque_max_nm
    );
}
