//! The sweeps of BENCHMARKS.md: derivation + code generation (file text → formatted module)
//! against the number of identical branches (1…32) and the joints per branch (1…8), timed
//! with awr-bench's harness, printed as a table and drawn to an SVG:
//!
//!     cargo run --release -p awr-bench --example sweep -- docs/figures/bench_sweep.svg

use awr_bench::{median_ns, module_text_str, sweep_branches, sweep_chain};
use plotters::prelude::*;
use std::time::Duration;

fn time_ms(text: &str) -> f64 {
    median_ns(9, Duration::from_millis(20), &mut |_| {
        std::hint::black_box(module_text_str(text));
    }) / 1e6
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "bench_sweep.svg".into());
    let branches: Vec<(f64, f64)> = [1, 2, 4, 8, 16, 32]
        .iter()
        .map(|&n| (n as f64, time_ms(&sweep_branches(n))))
        .collect();
    let chain: Vec<(f64, f64)> = (1..=8)
        .map(|k| (k as f64, time_ms(&sweep_chain(k))))
        .collect();
    println!("branches  ms      ms/branch");
    for (n, t) in &branches {
        println!("{n:>8}  {t:>6.2}  {:.3}", t / n);
    }
    println!("joints/branch (3 branches)  ms");
    for (k, t) in &chain {
        println!("{k:>8}  {t:>6.2}");
    }
    let root = SVGBackend::new(&out, (900, 380)).into_drawing_area();
    root.fill(&WHITE)?;
    let (a, b) = root.split_horizontally(450);
    for (area, data, title, x_desc) in [
        (
            &a,
            &branches,
            "derive + generate vs branches",
            "identical ROAMeR legs",
        ),
        (
            &b,
            &chain,
            "derive + generate vs chain length (3 legs)",
            "revolute joints per leg",
        ),
    ] {
        let xmax = data.iter().map(|p| p.0).fold(0.0, f64::max);
        let ymax = data.iter().map(|p| p.1).fold(0.0, f64::max) * 1.1;
        let mut c = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..xmax * 1.05, 0.0..ymax)?;
        c.configure_mesh().x_desc(x_desc).y_desc("ms").draw()?;
        c.draw_series(LineSeries::new(data.iter().copied(), BLUE.stroke_width(2)))?;
        c.draw_series(data.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))?;
    }
    root.present()?;
    println!("wrote {out}");
    Ok(())
}
