//! `cargo run --release -p awr-bench --example step_probe -- WHICH N`, `WHICH` one of
//! `diffdrive`, `diffdrive-floor`, `swerve`, `swerve-floor`, and the drive-layer pairs
//! `swerve-bare`, `swerve-drive`, `tricycle-bare`, `tricycle-drive` (the steered step
//! through `Controller::step_into`, bare and inside a `DriveLayer` with every limit on, as
//! `awr bench` times them): calls one controller step `N` times on fixed inputs, for
//! instruction counts under `valgrind --tool=callgrind` (BENCHMARKS.md, "Controller steps",
//! "Drive layer"): counts do not depend on what else the machine is doing.

use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map_or("swerve", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let xs = awr_bench::inputs(1024, 8, 0x5eed);
    let ts: Vec<[f64; 3]> = awr_bench::inputs(1024, 3, 0x7a15)
        .iter()
        .map(|v| [0.2 * v[0], 0.2 * v[1], 0.3 * v[2]])
        .collect();
    let dd = awr_robots::diffdrive_urdf::Diffdrive::default();
    let sw = awr_robots::swerve_urdf::Swerve::default();
    let tri = awr_robots::tricycle_urdf::Tricycle::default();
    if let Some((robot, drive)) = which
        .split_once('-')
        .filter(|(_, m)| *m == "bare" || *m == "drive")
    {
        let drive = drive == "drive";
        let acc = match robot {
            "swerve" => awr_bench::drive::probe(&sw, drive, &xs, &ts, n),
            _ => awr_bench::drive::probe(&tri, drive, &xs, &ts, n),
        };
        println!("{acc}");
        return;
    }
    let mut acc = 0.0;
    for i in 0..n {
        let x = &xs[i % 1024];
        let t = black_box(&ts[i % 1024]);
        let q4: &[f64; 4] = x[..4].try_into().expect("4");
        let q8: &[f64; 8] = x[..8].try_into().expect("8");
        acc += match which {
            "diffdrive" => black_box(dd.inverse_step(black_box(q4), t)).0[0],
            "diffdrive-floor" => black_box(awr_bench::steps::diffdrive_step(black_box(q4), t)).0[0],
            "swerve" => black_box(sw.steered_step(black_box(q8), t, 20.0)).0[0],
            "swerve-floor" => black_box(awr_bench::steps::swerve_step(black_box(q8), t, 20.0)).0[0],
            _ => 0.0,
        };
    }
    println!("{acc}");
}
