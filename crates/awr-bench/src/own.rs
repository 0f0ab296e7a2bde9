//! `awr bench ROBOT`: a user's own robot timed. For the description as loaded (with the
//! command line's loading options) it times
//!
//! - the interpreted path: `P`, `Q` from awr-kin's `NumericModel` and a controller step of
//!   every family the robot admits from awr-control's `GenericController` over it — what
//!   `awr simulate --interpreted` and every robot without generated code run;
//! - the generated path, when the file is a built-in robot (decided by content, as
//!   `awr constraints --generated` decides: the same text, structure and `P`, `Q`; a loading
//!   option makes it another robot): the built-in module's `eval_into` and `step_into`,
//!   through the same traits. A file that is not built in has no generated code in this
//!   binary: the report says so and how to time it (awr-build in the user's crate);
//! - the hand-written floor where awr-bench has one: the ROAMeR (`P`, `Q`, Schemes I and
//!   II, [`crate::floor`]), the differential drive's inverse step and the swerve base's
//!   steered step ([`crate::steps`]); the tests hold each equal to the generated code.
//!
//! Same inputs for every column (1024 configurations cycled, [`crate::inputs`]), medians of
//! batches ([`crate::median_ns`]).

use awr_core::{ConstraintSystem, Controller, Family, StepInput};
use std::hint::black_box;
use std::time::Duration;

/// A timer: median ns per call of the closure it is handed ([`crate::median_ns`]).
type Timer<'a> = dyn FnMut(&mut dyn FnMut(usize)) -> f64 + 'a;

/// One row: `P`, `Q` or one family's step, ns per call.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OwnRow {
    /// `"P,Q"` or the family's name (`scheme1`, `scheme2`, `inverse`, `steered`).
    pub what: String,
    /// The interpreted path.
    pub interpreted_ns: f64,
    /// The built-in module's, when the file is a built-in robot.
    pub generated_ns: Option<f64>,
    /// The hand-written floor, where one exists.
    pub floor_ns: Option<f64>,
}

/// What `awr bench ROBOT` measured.
#[derive(Debug, Clone, serde::Serialize)]
pub struct OwnBench {
    /// The description file, as given.
    pub robot: String,
    /// The built-in robot the file is (its description file in awr's `robots/`), if any.
    pub builtin: Option<String>,
    /// `P`, `Q` first, then one row per family the robot admits.
    pub rows: Vec<OwnRow>,
}

/// The floor of `source`'s `what` row (a built-in robot's description file, a row name),
/// timed on the inputs `xs` and `twist`; `None` where awr-bench has no floor.
fn floor_ns(
    source: &str,
    what: &str,
    xs: &[Vec<f64>],
    twist: &[f64; 3],
    time: &mut Timer<'_>,
) -> Option<f64> {
    let q = |i: usize, n: usize| -> &[f64] { &xs[i % xs.len()][..n] };
    match (source, what) {
        ("robots/roamer.yaml", "P,Q") => Some(time(&mut |i| {
            let q9: &[f64; 9] = q(i, 9).try_into().expect("9 joints");
            black_box(crate::floor::pq(black_box(q9)));
        })),
        ("robots/roamer.yaml", "scheme2") => Some(time(&mut |i| {
            let q9: &[f64; 9] = q(i, 9).try_into().expect("9 joints");
            black_box(crate::floor::scheme2(black_box(q9), twist, &[0.01; 9]));
        })),
        ("robots/roamer.yaml", "scheme1") => Some(time(&mut |i| {
            let q9: &[f64; 9] = q(i, 9).try_into().expect("9 joints");
            black_box(crate::floor::scheme1(black_box(q9), twist, &[0.0; 3]));
        })),
        ("robots/diffdrive.urdf", "inverse") => Some(time(&mut |i| {
            let q4: &[f64; 4] = q(i, 4).try_into().expect("4 joints");
            black_box(crate::steps::diffdrive_step(black_box(q4), twist));
        })),
        ("robots/swerve.urdf", "steered") => Some(time(&mut |i| {
            let q8: &[f64; 8] = q(i, 8).try_into().expect("8 joints");
            black_box(crate::steps::swerve_step(
                black_box(q8),
                twist,
                StepInput::K_STEER,
            ));
        })),
        _ => None,
    }
}

/// Time `robot` (loaded from `file`; `builtin` the built-in robot it is, if any).
/// `quick`: fewer, shorter batches.
#[must_use]
pub fn run_own(
    file: &str,
    robot: &awr_model::Robot,
    builtin: Option<&'static awr_robots::Builtin>,
    quick: bool,
) -> OwnBench {
    let (batches, batch) = if quick {
        (9, Duration::from_millis(3))
    } else {
        (31, Duration::from_millis(10))
    };
    let mut time = |f: &mut dyn FnMut(usize)| crate::median_ns(batches, batch, f);
    let num = awr_kin::NumericModel::new(robot);
    let generic = awr_control::GenericController::new(&num);
    let generated: Option<(Box<dyn ConstraintSystem>, Box<dyn Controller>)> =
        builtin.map(|b| ((b.make)(), (b.controller)()));
    let d = num.dims();
    let xs = crate::inputs(1024, d.joints.max(9), 0xbe9c);
    let gamma = vec![0.0; if num.planar() { 0 } else { d.wheels }];
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    let mut pq = |sys: &dyn ConstraintSystem, time: &mut Timer<'_>| {
        time(&mut |i| {
            let _ = sys.eval_into(
                black_box(&xs[i % 1024][..d.joints]),
                &gamma,
                &mut p,
                &mut qm,
            );
            black_box(&p);
        })
    };
    let source = builtin.map_or("", |b| b.source);
    let twist3 = [0.3, -0.2, 0.1];
    let mut rows = vec![OwnRow {
        what: "P,Q".to_string(),
        interpreted_ns: pq(&num, &mut time),
        generated_ns: generated.as_ref().map(|(s, _)| pq(s.as_ref(), &mut time)),
        floor_ns: floor_ns(source, "P,Q", &xs, &twist3, &mut time),
    }];
    let xd = [0.3, -0.2, 0.1, 0.0, 0.0, 0.0];
    let st = num.structure();
    let eta = vec![0.0; st.posture.len()];
    let z = vec![0.01; d.joints];
    let mut rates = vec![0.0; d.joints];
    for family in Family::ALL.into_iter().filter(|f| st.supports(*f)) {
        let mut step = |c: &dyn Controller, time: &mut Timer<'_>| {
            time(&mut |i| {
                let input = StepInput::new(&xs[i % 1024][..d.joints], &gamma, &xd[..d.body])
                    .with_eta_dot(&eta)
                    .with_z(&z);
                let _ = black_box(c.step_into(family, black_box(&input), &mut rates));
            })
        };
        rows.push(OwnRow {
            what: family.name().to_string(),
            interpreted_ns: step(&generic, &mut time),
            generated_ns: generated.as_ref().map(|(_, c)| step(c.as_ref(), &mut time)),
            floor_ns: floor_ns(source, family.name(), &xs, &twist3, &mut time),
        });
    }
    OwnBench {
        robot: file.to_string(),
        builtin: builtin.map(|b| b.source.to_string()),
        rows,
    }
}

/// The text `awr bench ROBOT` prints.
#[must_use]
pub fn own_table(b: &OwnBench) -> String {
    use std::fmt::Write as _;
    let f = |v: Option<f64>| {
        v.map_or("—".to_string(), |x| {
            if x >= 100.0 {
                format!("{x:.0} ns")
            } else {
                format!("{x:.1} ns")
            }
        })
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {}",
        b.robot,
        b.builtin.as_ref().map_or_else(
            || "not a built-in robot: interpreted only".to_string(),
            |m| format!("the built-in robot {m} (generated code in this binary)")
        )
    );
    let _ = writeln!(
        s,
        "{:<10} {:>14} {:>14} {:>14} {:>13} {:>11}",
        "per call", "interpreted", "generated", "floor", "interp./gen.", "gen./floor"
    );
    for r in &b.rows {
        let ratio = |a: Option<f64>, b: Option<f64>| {
            a.zip(b)
                .map_or("—".to_string(), |(a, b)| format!("{:.2}×", a / b))
        };
        let _ = writeln!(
            s,
            "{:<10} {:>14} {:>14} {:>14} {:>13} {:>11}",
            r.what,
            f(Some(r.interpreted_ns)),
            f(r.generated_ns),
            f(r.floor_ns),
            ratio(Some(r.interpreted_ns), r.generated_ns),
            ratio(r.generated_ns, r.floor_ns),
        );
    }
    if b.builtin.is_none() {
        let _ = writeln!(
            s,
            "\nGenerated code for this robot: generate it in your own crate (awr-build in\n\
             build.rs, or `awr generate ROBOT -o src/robot.rs`) and time it there in release\n\
             (docs/generated-code.md, \"Timing your robot\")."
        );
    }
    s
}
