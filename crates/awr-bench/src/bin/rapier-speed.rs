//! `rapier-speed [--repeat N] [--scenario FILE] [--json]`: time the paper's run on the
//! rapier plant (the built-in ROAMeR with its generated model and controllers, both schemes,
//! `scenarios/paper-circle.yaml` or FILE with its `physics:` settings) and print the
//! real-time factor, wall and CPU, beside the tracking figures the speed must not cost
//! (BENCHMARKS.md, "The rapier plant"). Each of the N repetitions (default 3) builds the
//! plant and runs both schemes; the minimum over the repetitions is reported, since the
//! machine is shared and other load only ever adds time. Writes no files.

use std::process::ExitCode;
use std::time::Instant;

/// The targets of the paper run on rapier (after the transient).
use awr_sim::sweep::{
    PAPER_HEADING_RMS_MAX_RAD as HEADING_RMS_MAX, PAPER_PATH_RMS_MAX_M as PATH_RMS_MAX,
    PAPER_SLIP_MAX_MPS as SLIP_MAX,
};
const SPEED_MIN: f64 = 5.0;

/// CPU time of this process so far (user + system of every thread, s): the
/// `CLOCK_PROCESS_CPUTIME_ID` clock, through rustix (no `unsafe` here).
fn cpu_seconds() -> f64 {
    let t = rustix::time::clock_gettime(rustix::time::ClockId::ProcessCPUTime);
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

struct Timing {
    wall: f64,
    cpu: f64,
}

/// Time the paper's run on the rapier plant and print the real-time factor, wall and CPU,
/// beside the tracking figures the speed must not cost.
#[derive(clap::Parser)]
#[command(name = "rapier-speed")]
struct Args {
    /// Repetitions; the minimum is reported.
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u64).range(1..))]
    repeat: u64,
    /// A scenario instead of the paper's (its physics: settings apply).
    #[arg(long, value_name = "FILE")]
    scenario: Option<String>,
    /// One JSON object.
    #[arg(long)]
    json: bool,
}

fn main() -> ExitCode {
    let Args {
        repeat,
        scenario,
        json,
    } = clap::Parser::parse();
    let repeat = repeat as usize;
    if cfg!(debug_assertions) {
        eprintln!(
            "note: this is a debug build; run `cargo run --release -p awr-bench --bin rapier-speed` for meaningful numbers"
        );
    }
    match run(repeat, scenario.as_deref(), json) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("{e}");
            ExitCode::from(1)
        }
    }
}

/// Runs the benchmark and prints it; `Ok(false)` when a target is missed.
fn run(repeat: usize, scenario: Option<&str>, json: bool) -> Result<bool, String> {
    let sc = match scenario {
        None => awr_sim::Scenario::paper(),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("error: {p}: {e}"))?;
            awr_sim::Scenario::parse(p, &text).map_err(|e| e.to_string())?
        }
    };
    let b = awr_robots::builtin("robots/roamer.yaml")
        .ok_or("error: robots/roamer.yaml: the built-in robot is missing")?;
    let robot = awr_model::load_yaml_str(b.source, b.text).map_err(|e| e.to_string())?;
    let model = (b.make)();
    let controller = (b.controller)();
    let geometry = awr_sim::Geometry::new(&robot);
    let options = awr_physics::PhysicsOptions::from_scenario(&sc);
    let families = [awr_core::Family::Scheme1, awr_core::Family::Scheme2];
    let mut timings = Vec::new();
    let mut summaries = Vec::new();
    for _ in 0..repeat {
        let (w0, c0) = (Instant::now(), cpu_seconds());
        let mut plant =
            awr_physics::RapierPlant::new(&robot, &options).map_err(|d| d.to_string())?;
        let mut runs = Vec::new();
        for f in families {
            let run = awr_sim::simulate_on(
                &mut plant,
                model.as_ref(),
                model.as_ref(),
                controller.as_ref(),
                &geometry,
                &sc,
                f,
            )
            .map_err(|e| format!("error: {}: {e}", f.name()))?;
            runs.push(run.summary(sc.transient));
        }
        timings.push(Timing {
            wall: w0.elapsed().as_secs_f64(),
            cpu: cpu_seconds() - c0,
        });
        summaries = runs;
    }
    let simulated = sc.duration * families.len() as f64;
    let wall = timings.iter().map(|t| t.wall).fold(f64::INFINITY, f64::min);
    let cpu = timings.iter().map(|t| t.cpu).fold(f64::INFINITY, f64::min);
    let met = |s: &awr_sim::Summary| {
        s.path_rms_m < PATH_RMS_MAX
            && s.heading_rms_rad < HEADING_RMS_MAX
            && s.slip_max_after_transient < SLIP_MAX
    };
    let all_met = summaries.iter().all(met) && simulated / cpu >= SPEED_MIN;
    if json {
        let runs: Vec<serde_json::Value> = families
            .iter()
            .zip(&summaries)
            .map(|(f, s)| {
                serde_json::json!({
                    "family": f.name(),
                    "path_rms_m": s.path_rms_m,
                    "heading_rms_rad": s.heading_rms_rad,
                    "slip_max_after_transient": s.slip_max_after_transient,
                })
            })
            .collect();
        let v = serde_json::json!({
            "scenario": sc.name,
            "options": format!("{options:?}"),
            "simulated_s": simulated,
            "repeat": repeat,
            "wall_s": timings.iter().map(|t| t.wall).collect::<Vec<_>>(),
            "cpu_s": timings.iter().map(|t| t.cpu).collect::<Vec<_>>(),
            "wall_min_s": wall,
            "cpu_min_s": cpu,
            "realtime_factor_wall": simulated / wall,
            "realtime_factor_cpu": simulated / cpu,
            "runs": runs,
            "targets_met": all_met,
        });
        println!(
            "{}",
            serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?
        );
        return Ok(all_met);
    }
    println!(
        "paper run on rapier: ROAMeR (generated), scenario `{}`, Scheme I and II, {} s simulated",
        sc.name, simulated
    );
    println!("{options:?}");
    let list = |f: &dyn Fn(&Timing) -> f64| {
        timings
            .iter()
            .map(|t| format!("{:.3}", f(t)))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!(
        "wall s: {}   cpu s: {}",
        list(&|t| t.wall),
        list(&|t| t.cpu)
    );
    println!(
        "minimum of {repeat}: wall {wall:.3} s ({:.2}x real time), cpu {cpu:.3} s ({:.2}x real time; target >= {SPEED_MIN}x) {}",
        simulated / wall,
        simulated / cpu,
        if simulated / cpu >= SPEED_MIN {
            "ok"
        } else {
            "MISSED"
        }
    );
    for (f, s) in families.iter().zip(&summaries) {
        println!(
            "{}: path RMS {:.3} mm (< 2), heading RMS {:.3} mrad (< 5), physical slip max {:.4} m/s (< 0.01), after {} s: {}",
            f.name(),
            s.path_rms_m * 1e3,
            s.heading_rms_rad * 1e3,
            s.slip_max_after_transient,
            sc.transient,
            if met(s) { "ok" } else { "MISSED" }
        );
    }
    Ok(all_met)
}
