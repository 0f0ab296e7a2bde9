//! The module generated in a downstream build script matches the interpreted path.

use awr_core::ConstraintSystem;
use awr_example_downstream::tricopy::{NUM_JOINTS, SOURCE, Tricopy};

#[test]
fn generated_matches_interpreted() {
    assert_eq!(SOURCE, "tests/fixtures/good/tricopy.yaml");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(SOURCE);
    let robot = awr_model::load(&path, &Default::default()).unwrap();
    let num = awr_kin::NumericModel::new(&robot);
    let generated = Tricopy::default();
    let d = generated.dims();
    assert_eq!(d, num.dims());
    let (mut p1, mut q1, mut p2, mut q2) =
        (vec![0.0; 18], vec![0.0; 36], vec![0.0; 18], vec![0.0; 36]);
    let mut x = 0.37f64;
    for _ in 0..1000 {
        let q: Vec<f64> = (0..NUM_JOINTS)
            .map(|_| {
                x = (x * 997.0 + 0.123).fract();
                6.0 * x - 3.0
            })
            .collect();
        generated.eval_into(&q, &[], &mut p1, &mut q1).unwrap();
        num.eval_into(&q, &[], &mut p2, &mut q2).unwrap();
        for (a, b) in p1.iter().zip(&p2).chain(q1.iter().zip(&q2)) {
            assert!((a - b).abs() < 1e-12, "{a} vs {b}");
        }
    }
}
