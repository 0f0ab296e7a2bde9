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

/// A binary STL wheel of 100 000 triangles (5 000 084 bytes, a 25 000-gon prism in
/// millimetres) on both drive wheels of a diff drive, measured at every load: the issue-15
/// goal is well under a second per 5 MB mesh.
#[divan::bench(sample_count = 5)]
fn urdf_with_5mb_stl_wheels(bencher: divan::Bencher) {
    let dir = std::env::temp_dir().join(format!("awr-bench-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let n = 25_000usize;
    let mut stl = vec![0u8; 80];
    stl.extend(((4 * n) as u32).to_le_bytes());
    let p = |k: usize, z: f32| {
        let t = (k % n) as f64 / n as f64 * std::f64::consts::TAU;
        [(80.0 * t.cos()) as f32, (80.0 * t.sin()) as f32, z]
    };
    for k in 0..n {
        for tri in [
            [p(k, -15.0), p(k + 1, -15.0), p(k + 1, 15.0)],
            [p(k, -15.0), p(k + 1, 15.0), p(k, 15.0)],
            [[0.0, 0.0, 15.0], p(k, 15.0), p(k + 1, 15.0)],
            [[0.0, 0.0, -15.0], p(k + 1, -15.0), p(k, -15.0)],
        ] {
            stl.extend([0u8; 12]);
            for v in tri {
                for x in v {
                    stl.extend(x.to_le_bytes());
                }
            }
            stl.extend([0u8; 2]);
        }
    }
    assert_eq!(stl.len(), 5_000_084);
    std::fs::write(dir.join("wheel.stl"), &stl).unwrap();
    let urdf = include_str!("../../../robots/diffdrive.urdf").replace(
        r#"<geometry><cylinder radius="0.08" length="0.03"/></geometry>"#,
        r#"<geometry><mesh filename="wheel.stl" scale="0.001 0.001 0.001"/></geometry>"#,
    );
    // Collision and visual name the same file: it is read once per wheel.
    let path = dir.join("robot.urdf");
    std::fs::write(&path, urdf).unwrap();
    bencher.bench_local(|| {
        let r = awr_model::load(divan::black_box(&path), &LoadOptions::default()).unwrap();
        assert_eq!(r.wheels.len(), 3);
        r
    });
    let _ = std::fs::remove_dir_all(&dir);
}
