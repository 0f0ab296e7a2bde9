//! One variant of `P`, `Q` evaluation in a loop, for measurements that survive a shared,
//! noisy machine: the minimum over many short batches (ns per configuration), or a fixed
//! number of calls to run under `valgrind --tool=callgrind` (instructions per call =
//! difference of two runs' totals over the difference of their call counts).
//!
//!     cargo run --release -p awr-bench --example simd_probe -- time
//!     valgrind --tool=callgrind target/release/examples/simd_probe count roamer_simd 10240
//!
//! Variants: `floor`, `sincos6_{libm,portable,dispatched}` (the kernels alone, six
//! angles), `{roamer,rocker,swerve}_{scalar,simd}` (one evaluation),
//! `{roamer,rocker,swerve}_batch_{scalar,simd}` (`constraints_batch` of 1024
//! configurations; counted per configuration), `{roamer,rocker,swerve}_lanes_simd`
//! (`constraints_batch_lanes`, 256 blocks of four), `roamer_scheme{1,2}_{scalar,simd}`
//! (one step), `roamer_scheme{1,2}_lanes` (`scheme…_step_lanes`, four configurations per
//! call; counted per configuration), `swerve_steered_{scalar,lanes}`,
//! `rocker_inverse_{scalar,lanes}` (the same for those robots' families),
//! `swerve_{scalar,simd}_trait` (through `ConstraintSystem::eval_into`).

use awr_bench::{baked, baked_simd, floor, inputs};
use awr_core::simd::F64x4;
use awr_fixtures::simd;
use awr_robots::{rocker_bogie_urdf as rb, swerve_urdf as sw};
use std::hint::black_box;
use std::time::Instant;

const N: usize = 1024;

struct Data {
    roamer: Vec<[f64; 9]>,
    rocker: Vec<rb::Joints>,
    gammas: Vec<rb::Gammas>,
    swerve: Vec<sw::Joints>,
}

fn data() -> Data {
    let xs = inputs(N, 16, 0xbe9c);
    Data {
        roamer: xs.iter().map(|x| std::array::from_fn(|k| x[k])).collect(),
        rocker: xs.iter().map(|x| std::array::from_fn(|k| x[k])).collect(),
        gammas: vec![[0.0; rb::NUM_WHEELS]; N],
        swerve: xs.iter().map(|x| std::array::from_fn(|k| x[k])).collect(),
    }
}

/// Configurations in groups of four lanes.
fn lanes<const J: usize>(q: &[[f64; J]]) -> Vec<[F64x4; J]> {
    q.chunks_exact(4)
        .map(|c| std::array::from_fn(|j| F64x4([c[0][j], c[1][j], c[2][j], c[3][j]])))
        .collect()
}

/// The first lane of a batch entry, or the entry (so one macro reads both kinds).
trait First {
    fn first(&self) -> f64;
}
impl First for f64 {
    fn first(&self) -> f64 {
        *self
    }
}
impl First for F64x4 {
    fn first(&self) -> f64 {
        self.0[0]
    }
}

/// Zeroed lane matrices.
trait ZerosLanes {
    fn zeros_lanes() -> Self;
}
impl<const R: usize, const C: usize> ZerosLanes for nalgebra::SMatrix<F64x4, R, C> {
    fn zeros_lanes() -> Self {
        Self::from_element(F64x4::ZERO)
    }
}

/// Run `calls` configurations of `variant` (a batch variant runs `calls / 1024` batches).
fn run(variant: &str, d: &Data, calls: usize) -> f64 {
    let mut sink = 0.0;
    macro_rules! one {
        ($f:expr, $xs:expr) => {{
            for i in 0..calls {
                // The whole result through black_box (by reference: where it was written,
                // so every store happens; moving the 576-byte value into black_box costs
                // a memcpy when the evaluation is out of line, which a caller reading
                // the matrices does not pay).
                let r = $f(black_box(&$xs[i % N]), i);
                black_box(&r);
                sink += r.0[(0, 0)] + r.1[(1, 0)];
            }
        }};
    }
    macro_rules! batch {
        ($call:expr, $out:expr) => {{
            let mut out = $out;
            for _ in 0..calls / N {
                $call(&mut out);
                sink += out[7].0[(0, 0)].first();
                black_box(&mut out);
            }
        }};
    }
    let (rs, rv) = (baked::Roamer::default(), baked_simd::Roamer::default());
    let (bs, bv) = (
        rb::RockerBogie::default(),
        simd::rocker_bogie_urdf::RockerBogie::default(),
    );
    let (ss, sv) = (sw::Swerve::default(), simd::swerve_urdf::Swerve::default());
    let rout = || vec![(baked::PMatrix::zeros(), baked::QMatrix::zeros()); N];
    let bout = || vec![(rb::PMatrix::zeros(), rb::QMatrix::zeros()); N];
    let sout = || vec![(sw::PMatrix::zeros(), sw::QMatrix::zeros()); N];
    match variant {
        "floor" => one!(|q, _| floor::pq(q), d.roamer),
        "sincos6_libm" | "sincos6_portable" | "sincos6_dispatched" => {
            for i in 0..calls {
                let x: [f64; 6] = std::array::from_fn(|k| black_box(&d.roamer[i % N])[k]);
                let (s, c) = match variant {
                    "sincos6_libm" => {
                        let mut s = [0.0; 6];
                        let mut c = [0.0; 6];
                        for k in 0..6 {
                            (s[k], c[k]) = libm::sincos(x[k]);
                        }
                        (s, c)
                    }
                    "sincos6_portable" => awr_core::sin_cos_n_portable(x),
                    _ => awr_core::sin_cos_n(x),
                };
                black_box((s, c));
                sink += s[0];
            }
        }
        "roamer_scalar" => one!(|q, _| rs.constraints(q), d.roamer),
        "roamer_simd" => one!(|q, _| rv.constraints(q), d.roamer),
        "rocker_scalar" => one!(|q, i| bs.constraints(q, &d.gammas[i % N]), d.rocker),
        "rocker_simd" => one!(|q, i| bv.constraints(q, &d.gammas[i % N]), d.rocker),
        "swerve_scalar" => one!(|q, _| ss.constraints(q), d.swerve),
        "swerve_simd" => one!(|q, _| sv.constraints(q), d.swerve),
        "roamer_batch_scalar" => {
            batch!(
                |o: &mut Vec<_>| rs.constraints_batch(&d.roamer, o).unwrap(),
                rout()
            )
        }
        "roamer_batch_simd" => batch!(
            |o: &mut Vec<_>| rv.constraints_batch(&d.roamer, o).unwrap(),
            rout()
        ),
        "rocker_batch_scalar" => {
            batch!(
                |o: &mut Vec<_>| bs.constraints_batch(&d.rocker, &d.gammas, o).unwrap(),
                bout()
            )
        }
        "rocker_batch_simd" => {
            batch!(
                |o: &mut Vec<_>| bv.constraints_batch(&d.rocker, &d.gammas, o).unwrap(),
                bout()
            )
        }
        "swerve_batch_scalar" => {
            batch!(
                |o: &mut Vec<_>| ss.constraints_batch(&d.swerve, o).unwrap(),
                sout()
            )
        }
        "swerve_batch_simd" => batch!(
            |o: &mut Vec<_>| sv.constraints_batch(&d.swerve, o).unwrap(),
            sout()
        ),
        "roamer_scheme2_scalar" | "roamer_scheme2_simd" => {
            let (xd, z) = ([0.3, -0.2, 0.1], [0.01; 9]);
            for i in 0..calls {
                let q = black_box(&d.roamer[i % N]);
                let r = if variant == "roamer_scheme2_simd" {
                    rv.scheme2_step(q, &xd, &z)
                } else {
                    rs.scheme2_step(q, &xd, &z)
                };
                black_box(&r);
                sink += r.0[0];
            }
        }
        "roamer_scheme2_lanes" | "roamer_scheme1_lanes" => {
            // Four configurations per call; counted per configuration.
            let q = lanes(&d.roamer);
            let xd = [0.3, -0.2, 0.1].map(F64x4::splat);
            let (z, e) = ([F64x4::splat(0.01); 9], [F64x4::splat(0.05); 3]);
            for i in 0..calls / 4 {
                let ql = black_box(&q[i % (N / 4)]);
                let r = if variant == "roamer_scheme2_lanes" {
                    rv.scheme2_step_lanes(ql, &xd, &z)
                } else {
                    rv.scheme1_step_lanes(ql, &xd, &e)
                };
                black_box(&r);
                sink += r.0[0].0[0];
            }
        }
        "roamer_scheme1_scalar" | "roamer_scheme1_simd" => {
            let (xd, e) = ([0.3, -0.2, 0.1], [0.05; 3]);
            for i in 0..calls {
                let q = black_box(&d.roamer[i % N]);
                let r = if variant == "roamer_scheme1_simd" {
                    rv.scheme1_step(q, &xd, &e)
                } else {
                    rs.scheme1_step(q, &xd, &e)
                };
                black_box(&r);
                sink += r.0[0];
            }
        }
        "swerve_steered_scalar" | "swerve_steered_lanes" => {
            let xd = [0.3, -0.2, 0.1];
            if variant == "swerve_steered_scalar" {
                for i in 0..calls {
                    let r = ss.steered_step(black_box(&d.swerve[i % N]), &xd, 20.0);
                    black_box(&r);
                    sink += r.0[0];
                }
            } else {
                let q = lanes(&d.swerve);
                let xl = xd.map(F64x4::splat);
                for i in 0..calls / 4 {
                    let r = sv.steered_step_lanes(black_box(&q[i % (N / 4)]), &xl, 20.0);
                    black_box(&r);
                    sink += r.0[0].0[0];
                }
            }
        }
        "rocker_inverse_scalar" | "rocker_inverse_lanes" => {
            let xd = [0.3, 0.0, 0.0, 0.0, 0.0, 0.1];
            if variant == "rocker_inverse_scalar" {
                for i in 0..calls {
                    let r = bs.inverse_step(black_box(&d.rocker[i % N]), &d.gammas[i % N], &xd);
                    black_box(&r);
                    sink += r.0[0];
                }
            } else {
                let q = lanes(&d.rocker);
                let g = [F64x4::ZERO; rb::NUM_WHEELS];
                let xl = xd.map(F64x4::splat);
                for i in 0..calls / 4 {
                    let r = bv.inverse_step_lanes(black_box(&q[i % (N / 4)]), &g, &xl);
                    black_box(&r);
                    sink += r.0[0].0[0];
                }
            }
        }
        "roamer_lanes_simd" => {
            let q = lanes(&d.roamer);
            batch!(
                |o: &mut Vec<_>| rv.constraints_batch_lanes(&q, o).unwrap(),
                vec![
                    (
                        baked_simd::PLanes::zeros_lanes(),
                        baked_simd::QLanes::zeros_lanes()
                    );
                    N / 4
                ]
            )
        }
        "rocker_lanes_simd" => {
            let q = lanes(&d.rocker);
            let g = vec![[awr_core::simd::F64x4::ZERO; rb::NUM_WHEELS]; N / 4];
            batch!(
                |o: &mut Vec<_>| bv.constraints_batch_lanes(&q, &g, o).unwrap(),
                vec![
                    (
                        simd::rocker_bogie_urdf::PLanes::zeros_lanes(),
                        simd::rocker_bogie_urdf::QLanes::zeros_lanes()
                    );
                    N / 4
                ]
            )
        }
        "swerve_lanes_simd" => {
            let q = lanes(&d.swerve);
            batch!(
                |o: &mut Vec<_>| sv.constraints_batch_lanes(&q, o).unwrap(),
                vec![
                    (
                        simd::swerve_urdf::PLanes::zeros_lanes(),
                        simd::swerve_urdf::QLanes::zeros_lanes()
                    );
                    N / 4
                ]
            )
        }
        "swerve_scalar_trait" | "swerve_simd_trait" => {
            let sys: Box<dyn awr_core::ConstraintSystem> = if variant == "swerve_simd_trait" {
                Box::new(sv)
            } else {
                Box::new(ss)
            };
            let (mut p, mut qm) = (
                [0.0; sw::NUM_ROWS * 3],
                [0.0; sw::NUM_ROWS * sw::NUM_JOINTS],
            );
            for i in 0..calls {
                sys.eval_into(black_box(&d.swerve[i % N]), &[], &mut p, &mut qm)
                    .expect("dims");
                sink += p[0] + qm[1];
            }
        }
        _ => panic!("unknown variant {variant}"),
    }
    sink
}

const VARIANTS: [&str; 31] = [
    "floor",
    "sincos6_libm",
    "sincos6_portable",
    "sincos6_dispatched",
    "roamer_scalar",
    "roamer_simd",
    "roamer_batch_scalar",
    "roamer_batch_simd",
    "roamer_lanes_simd",
    "roamer_scheme2_scalar",
    "roamer_scheme2_simd",
    "roamer_scheme2_lanes",
    "roamer_scheme1_scalar",
    "roamer_scheme1_simd",
    "roamer_scheme1_lanes",
    "swerve_steered_scalar",
    "swerve_steered_lanes",
    "rocker_inverse_scalar",
    "rocker_inverse_lanes",
    "rocker_scalar",
    "rocker_simd",
    "rocker_batch_scalar",
    "rocker_batch_simd",
    "rocker_lanes_simd",
    "swerve_scalar",
    "swerve_simd",
    "swerve_batch_scalar",
    "swerve_batch_simd",
    "swerve_lanes_simd",
    "swerve_scalar_trait",
    "swerve_simd_trait",
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let d = data();
    match args.first().map(String::as_str) {
        Some("count") => {
            let calls: usize = args[2].parse().expect("a call count");
            black_box(run(&args[1], &d, calls));
        }
        _ => {
            // Minimum over 200 batches of 16 384 configurations, variants interleaved so
            // that a busy spell hits them alike.
            let mut best = [f64::INFINITY; VARIANTS.len()];
            for _ in 0..200 {
                for (v, b) in VARIANTS.iter().zip(&mut best) {
                    let t = Instant::now();
                    black_box(run(v, &d, 16 * N));
                    *b = b.min(t.elapsed().as_nanos() as f64 / (16 * N) as f64);
                }
            }
            for (v, b) in VARIANTS.iter().zip(best) {
                println!("{v:<22} {b:8.1} ns");
            }
        }
    }
}
