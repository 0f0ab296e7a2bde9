//! Loading large files: a generated URDF with 10⁴ extra links and a YAML with 10⁴ joint
//! entries load whole (every link, joint and wheel). Their speed — linear in the file
//! size; the quadratic loaders took minutes — is measured by `benches/load.rs`
//! (`cargo bench -p awr-model`) and recorded in BENCHMARKS.md, not asserted here.

use crate::big::{big_urdf, big_yaml};
use awr_model::{LoadOptions, load_urdf_str, load_yaml_str};

#[test]
fn ten_thousand_link_urdf_loads() {
    let text = big_urdf(10_000);
    let r = load_urdf_str("big.urdf", &text, &LoadOptions::default()).unwrap();
    assert_eq!(r.links.len(), 10_003);
    assert_eq!(r.wheels.len(), 2);
}

#[test]
fn ten_thousand_entry_yaml_loads() {
    let text = big_yaml(10_000);
    let r = load_yaml_str("big.yaml", &text).unwrap();
    assert_eq!(r.joints.len(), 10_000);
    assert_eq!(r.wheels.len(), 2_500);
}
