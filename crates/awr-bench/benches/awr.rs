//! `cargo bench -p awr-bench`: every row of BENCHMARKS.md side by side (divan medians).
//! Inputs cycle through 1024 random configurations so nothing is constant-folded; the
//! implementations are checked against each other before anything is timed.

use awr_bench::{baked, floor, generic, inputs};
use divan::{Bencher, black_box};
use std::sync::LazyLock;

static XS: LazyLock<Vec<[f64; 9]>> = LazyLock::new(|| {
    let xs = inputs(1024, 9, 0xbe9c);
    awr_bench::check_roamer(&xs[..64]);
    xs.iter().map(|x| std::array::from_fn(|i| x[i])).collect()
});

fn main() {
    divan::main();
}

fn cycle<T>(b: Bencher, mut f: impl FnMut(&[f64; 9]) -> T) {
    let xs = &*XS;
    let mut i = 0usize;
    b.bench_local(|| {
        i = (i + 1) & 1023;
        black_box(f(black_box(&xs[i])))
    });
}

mod roamer_pq {
    use super::*;

    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn floor_hand_written(b: Bencher) {
        cycle(b, floor::pq);
    }
    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn generated_baked(b: Bencher) {
        let m = baked::Roamer::default();
        cycle(b, |q| m.constraints(q));
    }
    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn generated_params(b: Bencher) {
        let m = awr_robots::roamer_yaml::Roamer::default();
        cycle(b, |q| m.constraints(q));
    }
    #[divan::bench]
    fn interpreted(b: Bencher) {
        let robot = awr_bench::roamer_robot();
        let num = awr_kin::NumericModel::new(&robot);
        cycle(b, |q| num.matrices(q, &[0.0; 3]));
    }
    #[divan::bench]
    fn generic_nalgebra(b: Bencher) {
        let robot = awr_bench::roamer_robot();
        cycle(b, |q| generic::pq(&robot, q));
    }
}

mod roamer_scheme2 {
    use super::*;
    const XD: [f64; 3] = [0.3, -0.2, 0.1];
    const Z: [f64; 9] = [0.01; 9];

    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn floor_closed_form(b: Bencher) {
        cycle(b, |q| floor::scheme2(q, &XD, &Z));
    }
    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn generated_baked(b: Bencher) {
        let m = baked::Roamer::default();
        cycle(b, |q| m.scheme2_step(q, &XD, &Z));
    }
    #[divan::bench]
    fn generic_cholesky(b: Bencher) {
        let robot = awr_bench::roamer_robot();
        cycle(b, |q| generic::scheme2(&robot, q, &XD, &Z));
    }
    #[divan::bench]
    fn interpreted_generic_controller(b: Bencher) {
        use awr_control::Schemes;
        let robot = awr_bench::roamer_robot();
        let num = awr_kin::NumericModel::new(&robot);
        let c = awr_control::GenericController::new(&num);
        let mut out = [0.0; 9];
        cycle(b, |q| {
            let _ = c.scheme2_into(q, &[], &XD, &Z, &mut out);
            out[0]
        });
    }
}

mod roamer_scheme1 {
    use super::*;
    const XD: [f64; 3] = [0.3, -0.2, 0.1];
    const ETA: [f64; 3] = [0.05; 3];

    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn floor_division(b: Bencher) {
        cycle(b, |q| floor::scheme1(q, &XD, &ETA));
    }
    #[divan::bench(sample_count = 300, sample_size = 2000)]
    fn generated_baked(b: Bencher) {
        let m = baked::Roamer::default();
        cycle(b, |q| m.scheme1_step(q, &XD, &ETA));
    }
}

mod derive_codegen {
    use super::*;
    use std::path::Path;

    #[divan::bench(args = ["roamer.yaml", "roamer.urdf", "swerve.urdf", "rocker_bogie.urdf"])]
    fn file_to_module_text(b: Bencher, file: &str) {
        let path = Path::new(awr_bench::ROBOTS_DIR).join(file);
        b.bench(|| awr_bench::module_text(black_box(&path)));
    }

    #[divan::bench(args = ["roamer.yaml", "rocker_bogie.urdf"])]
    fn stage_load(b: Bencher, file: &str) {
        let path = Path::new(awr_bench::ROBOTS_DIR).join(file);
        b.bench(|| awr_model::load(black_box(&path), &Default::default()).unwrap());
    }

    #[divan::bench(args = ["roamer.yaml", "rocker_bogie.urdf"])]
    fn stage_derive(b: Bencher, file: &str) {
        let robot = awr_model::load(
            &Path::new(awr_bench::ROBOTS_DIR).join(file),
            &Default::default(),
        )
        .unwrap();
        b.bench_local(|| awr_kin::ConstraintModel::derive(black_box(&robot)).unwrap());
    }

    #[divan::bench(args = ["roamer.yaml", "rocker_bogie.urdf"])]
    fn stage_generate(b: Bencher, file: &str) {
        let robot = awr_model::load(
            &Path::new(awr_bench::ROBOTS_DIR).join(file),
            &Default::default(),
        )
        .unwrap();
        let model = awr_kin::ConstraintModel::derive(&robot).unwrap();
        let opts = awr_codegen::Options::new("robots/bench");
        // One thread: the symbolic model is not shared.
        b.bench_local(|| awr_codegen::generate(black_box(&model), &opts).unwrap());
    }
}

mod sweep {
    use super::*;

    /// Derivation + code generation of `n` identical ROAMeR legs.
    #[divan::bench(args = [1, 2, 4, 8, 16, 32])]
    fn branches(b: Bencher, n: usize) {
        let text = awr_bench::sweep_branches(n);
        b.bench(|| awr_bench::module_text_str(black_box(&text)));
    }

    /// Derivation + code generation of three legs of `k` revolute joints each.
    #[divan::bench(args = [1, 2, 3, 4, 5, 6, 7, 8])]
    fn chain_length(b: Bencher, k: usize) {
        let text = awr_bench::sweep_chain(k);
        b.bench(|| awr_bench::module_text_str(black_box(&text)));
    }
}
