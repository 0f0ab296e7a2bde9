//! Loading is linear in the file size: a generated URDF with 10⁴ extra links and a YAML
//! with 10⁴ joint entries load in well under a few seconds even in a debug build (the
//! measured figures are in `benches/load.rs` and BENCHMARKS.md).

use crate::big::{big_urdf, big_yaml};
use awr_model::{LoadOptions, load_urdf_str, load_yaml_str};
use std::time::{Duration, Instant};

/// Generous bound for a debug build on a shared machine; linear loading takes a fraction
/// of it, the quadratic loaders took minutes.
const BOUND: Duration = Duration::from_secs(10);

#[test]
fn ten_thousand_link_urdf_loads_fast() {
    let text = big_urdf(10_000);
    let t = Instant::now();
    let r = load_urdf_str("big.urdf", &text, &LoadOptions::default()).unwrap();
    let took = t.elapsed();
    eprintln!("load took {took:?}");
    assert_eq!(r.links.len(), 10_003);
    assert_eq!(r.wheels.len(), 2);
    assert!(took < BOUND, "10⁴-link URDF took {took:?}");
}

#[test]
fn ten_thousand_entry_yaml_loads_fast() {
    let text = big_yaml(10_000);
    let t = Instant::now();
    let r = load_yaml_str("big.yaml", &text).unwrap();
    let took = t.elapsed();
    eprintln!("load took {took:?}");
    assert_eq!(r.joints.len(), 10_000);
    assert_eq!(r.wheels.len(), 2_500);
    assert!(took < BOUND, "10⁴-entry YAML took {took:?}");
}
