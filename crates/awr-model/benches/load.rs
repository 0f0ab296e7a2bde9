//! Loader speed (issue 12 §5): generated URDFs with n extra links and YAML files with n
//! joint entries, n = 10³ … 1.6·10⁴. Loading is linear: the time per element stays flat.

#[path = "../tests/it/big.rs"]
mod big;

use awr_model::{LoadOptions, load_urdf_str, load_yaml_str};

fn main() {
    divan::main();
}

#[divan::bench(args = [1_000, 4_000, 16_000], sample_count = 5)]
fn urdf_extra_links(bencher: divan::Bencher, n: usize) {
    let text = big::big_urdf(n);
    bencher.bench_local(|| {
        load_urdf_str("big.urdf", divan::black_box(&text), &LoadOptions::default()).unwrap()
    });
}

#[divan::bench(args = [1_000, 4_000, 16_000], sample_count = 5)]
fn yaml_joint_entries(bencher: divan::Bencher, n: usize) {
    let text = big::big_yaml(n);
    bencher.bench_local(|| load_yaml_str("big.yaml", divan::black_box(&text)).unwrap());
}
