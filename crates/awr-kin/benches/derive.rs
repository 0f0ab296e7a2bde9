//! Benchmarks of the derivation: the symbolic model of the reference robots (file already
//! parsed), and one evaluation of the interpreted numeric path.

use awr_kin::{ConstraintModel, NumericModel};
use std::path::Path;

fn main() {
    divan::main();
}

fn robot(name: &str) -> awr_model::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../robots")
        .join(name);
    awr_model::load(&path, &Default::default()).expect("robot loads")
}

#[divan::bench(args = ["roamer.yaml", "roamer.urdf", "swerve.urdf", "rocker_bogie.urdf"])]
fn symbolic_derivation(bencher: divan::Bencher, file: &str) {
    let r = robot(file);
    bencher.bench_local(|| ConstraintModel::derive(divan::black_box(&r)).unwrap());
}

#[divan::bench(args = ["roamer.yaml", "rocker_bogie.urdf"])]
fn interpreted_pq(bencher: divan::Bencher, file: &str) {
    let r = robot(file);
    let m = NumericModel::new(&r);
    let n = m.layout.joints.len();
    let mut k = 0.0;
    bencher.bench_local(|| {
        k += 1e-3;
        let q: Vec<f64> = (0..n).map(|i| k + i as f64 * 0.1).collect();
        m.matrices(divan::black_box(&q), &[0.1; 6])
    });
}
