//! The subcommands: each loads its robot, runs one library stage and prints.

use crate::{LoadArgs, RobotArgs};
use awr_core::ConstraintSystem;
use awr_model::{LoadOptions, Robot};
use std::fmt::Write as _;

/// Why a command failed: bad input (exit 1) or bad usage (exit 2).
pub enum Failure {
    /// The robot file or a value in it is wrong: every diagnostic (file, element, line
    /// where known), rendered once by `main`.
    Input(awr_model::LoadErrors),
    /// The arguments are wrong.
    Usage(String),
    /// Standard output was closed by its reader (`awr … | head -1`): stop quietly, exit 0,
    /// as Unix tools do.
    Closed,
    /// Everything ran and was printed, but a run missed the targets `--require` gave
    /// (exit 3): the message names the runs.
    Missed(String),
}

impl Failure {
    /// One input error about `element` of `file`.
    fn input(file: &str, element: &str, message: impl std::fmt::Display) -> Failure {
        Failure::Input(awr_model::LoadErrors::single(awr_model::Diagnostic::error(
            file,
            None,
            element,
            &message.to_string(),
        )))
    }
}

impl From<awr_model::LoadErrors> for Failure {
    fn from(e: awr_model::LoadErrors) -> Failure {
        Failure::Input(e)
    }
}

impl From<awr_model::Diagnostic> for Failure {
    fn from(d: awr_model::Diagnostic) -> Failure {
        Failure::Input(awr_model::LoadErrors::single(d))
    }
}

/// Write `text` to standard output. Every command prints through this (never `print!`,
/// which panics on a closed pipe): a reader that went away is [`Failure::Closed`], any
/// other write error is bad output (exit 1).
pub fn out(text: &str) -> Result<(), Failure> {
    use std::io::Write as _;
    let mut o = std::io::stdout().lock();
    o.write_all(text.as_bytes())
        .and_then(|()| o.flush())
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::BrokenPipe => Failure::Closed,
            _ => Failure::input("standard output", "output", e),
        })
}

/// Output formats of `derive`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Format {
    /// Plain text.
    Text,
    /// Markdown.
    Markdown,
    /// LaTeX.
    Latex,
}

pub fn load_robot(args: &RobotArgs) -> Result<Robot, Failure> {
    load_robot_file(&args.robot, &args.load)
}

/// Load `path` with the command line's loading options.
pub fn load_robot_file(path: &std::path::Path, args: &LoadArgs) -> Result<Robot, Failure> {
    // The flags, merged with the overlay (an explicit --overlay, else `<file>.overlay.yaml`
    // beside a URDF) in awr-model's one order, as awr-build does, so the CLI and the
    // generated modules see the same robot: the flags win for a joint both name.
    let mut explicit = LoadOptions::default().with_ros_environment();
    for w in &args.wheels {
        explicit
            .wheels
            .push(LoadOptions::parse_wheel_flag(w).map_err(Failure::Usage)?);
    }
    for r in &args.rollers {
        explicit
            .rollers
            .push(LoadOptions::parse_roller_flag(r).map_err(Failure::Usage)?);
    }
    explicit.posture_joints.extend(args.posture.iter().cloned());
    explicit
        .package_paths
        .extend(args.package_paths.iter().cloned());
    let (options, used) = LoadOptions::merged_for_file(path, args.overlay.as_deref(), &explicit)
        .map_err(Failure::from)?;
    if let (Some(o), None) = (&used, &args.overlay) {
        eprintln!("note: using the overlay {}", o.display());
    }
    let robot = awr_model::load(path, &options).map_err(Failure::from)?;
    for w in &robot.warnings {
        eprintln!("{w}");
    }
    Ok(robot)
}

fn fmt_axis(a: [f64; 3]) -> String {
    let c = |x: f64| {
        let x = if x.abs() < 5e-7 { 0.0 } else { x };
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
        if s == "-0" { "0".to_string() } else { s }
    };
    format!("({}, {}, {})", c(a[0]), c(a[1]), c(a[2]))
}

/// The `awr check` report.
pub fn check_report(robot: &Robot) -> String {
    let mut s = String::new();
    let fmt = match robot.format {
        awr_model::SourceFormat::Urdf => "URDF",
        awr_model::SourceFormat::Yaml => "YAML",
    };
    let _ = writeln!(s, "robot: {} ({}, {fmt})", robot.name, robot.file);
    let _ = writeln!(s, "chassis: {}", robot.links[robot.chassis].name);
    let _ = writeln!(
        s,
        "structure: {}",
        if robot.is_planar() {
            "planar"
        } else {
            "spatial"
        }
    );
    if !robot.params.is_empty() {
        let ps: Vec<String> = robot
            .params
            .iter()
            .map(|p| format!("{} = {}", p.name, p.value))
            .collect();
        let _ = writeln!(s, "parameters: {}", ps.join(", "));
    }
    let _ = writeln!(s, "wheels: {}", robot.wheels.len());
    for w in &robot.wheels {
        let j = &robot.joints[w.joint];
        let r = robot.value(&w.radius);
        // A measured radius carries the mesh's single precision: shown to the micrometre.
        let r = if w.mesh.is_some() {
            (r * 1e6).round() / 1e6
        } else {
            r
        };
        let sym = match w.radius.param() {
            Some(_) => format!(" ({})", w.radius),
            None => String::new(),
        };
        let kind = match &w.kind {
            awr_model::WheelKind::Swedish { roller } => format!(
                ", Swedish wheel, roller {:.4} rad ({roller})",
                robot.value(roller)
            ),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "  {}: radius {r} m{sym}, from {}, link `{}`{kind}",
            j.name, w.radius_source, robot.links[j.child].name
        );
    }
    let _ = writeln!(s, "branches: {}", robot.branches.len());
    for b in &robot.branches {
        let _ = writeln!(
            s,
            "  {} (wheel {}):",
            b.name, robot.joints[robot.wheels[b.wheel].joint].name
        );
        for &j in &b.joints {
            let joint = &robot.joints[j];
            let mut tags = Vec::new();
            if joint.kind.is_movable() {
                tags.push(if joint.actuated {
                    "actuated"
                } else {
                    "passive"
                });
                if robot.posture_joints.contains(&j) {
                    tags.push("posture");
                }
                if robot.is_shared(j) {
                    tags.push("shared");
                }
                if j == robot.wheels[b.wheel].joint {
                    tags.push("wheel");
                }
            }
            let axis = if joint.kind.is_movable() {
                format!("axis {}", fmt_axis(robot.reference_axis(j)))
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                "    {:<24} {:<10} {:<28} {}",
                joint.name,
                joint.kind.as_str(),
                axis,
                tags.join(" ")
            )
            .map(|_| ());
        }
    }
    let actuated: Vec<&str> = robot
        .joints
        .iter()
        .filter(|j| j.actuated)
        .map(|j| j.name.as_str())
        .collect();
    let _ = writeln!(s, "actuated joints: {}", actuated.len());
    if !robot.passive_contacts.is_empty() {
        let list: Vec<String> = robot
            .passive_contacts
            .iter()
            .map(|c| {
                let p = c.point;
                format!(
                    "`{}` at ({:.3}, {:.3}, {:.3})",
                    robot.links[c.link].name, p[0], p[1], p[2]
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "passive contacts: {} (castors on fixed joints: support, no rolling constraint)",
            list.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "(axes in the chassis frame at the reference configuration)"
    );
    s.lines().map(|l| l.trim_end().to_string() + "\n").collect()
}

pub fn check(args: &RobotArgs) -> Result<(), Failure> {
    let robot = load_robot(args)?;
    out(&check_report(&robot))?;
    Ok(())
}

fn parse_assignments(items: &[String], what: &str) -> Result<Vec<(String, f64)>, Failure> {
    items
        .iter()
        .map(|s| {
            let (n, v) = s
                .split_once('=')
                .ok_or_else(|| Failure::Usage(format!("--{what} `{s}`: expected NAME=VALUE")))?;
            let v: f64 = v
                .trim()
                .parse()
                .map_err(|_| Failure::Usage(format!("--{what} `{s}`: `{v}` is not a number")))?;
            if !(v.is_finite() && v.abs() <= awr_model::MAX_LENGTH) {
                return Err(Failure::Usage(format!(
                    "--{what} `{s}`: the value must be finite and at most {:e} in magnitude",
                    awr_model::MAX_LENGTH
                )));
            }
            Ok((n.trim().to_string(), v))
        })
        .collect()
}

/// Resolve `--q NAME=VALUE` (`what` = "q", `names` the model's joints) or `--gamma
/// WHEEL=VALUE` (`what` = "gamma", `names` its wheels) to (index, value) pairs.
///
/// A name given twice is bad usage. A movable joint of the robot that is not in `names`
/// because it is on no wheel branch (an arm, a sensor mast) is a warning and is skipped: it
/// cannot change the rolling constraints. A value outside the joint's limits is a warning.
/// Any other name is bad usage.
fn resolve(
    robot: &Robot,
    items: &[String],
    what: &str,
    names: &[&str],
) -> Result<Vec<(usize, f64)>, Failure> {
    let parsed = parse_assignments(items, what)?;
    for (k, (n, _)) in parsed.iter().enumerate() {
        if let Some(first) = parsed[..k].iter().position(|(m, _)| m == n) {
            return Err(Failure::Usage(format!(
                "--{what} {n} is given twice (`{}` and `{}`): give each name once",
                items[first], items[k]
            )));
        }
    }
    let mut out = Vec::new();
    for ((n, v), raw) in parsed.into_iter().zip(items) {
        let ji = robot.joints.iter().position(|j| j.name == n);
        let joint = ji.map(|i| &robot.joints[i]);
        let on_branch = ji.is_some_and(|i| robot.branches.iter().any(|b| b.joints.contains(&i)));
        let warn = |message: String| {
            let line = joint.and_then(|j| j.line);
            let d = awr_model::Diagnostic::warning(
                &robot.file,
                line,
                &format!("joint `{n}`"),
                &format!("--{what} {raw}: {message}"),
            );
            eprintln!("{d}");
        };
        if let Some(j) = joint.filter(|_| what == "q") {
            let (lo, hi) = (j.limits.lower, j.limits.upper);
            if j.kind.is_movable() && (v < lo || v > hi) {
                warn(format!("outside the joint's limits [{lo}, {hi}]"));
            }
        }
        match (names.iter().position(|x| *x == n), joint) {
            (Some(i), _) => out.push((i, v)),
            (None, Some(j)) if !j.kind.is_movable() => {
                return Err(Failure::Usage(format!(
                    "--{what} {n}: `{n}` is a {} joint, it has no coordinate",
                    j.kind.as_str()
                )));
            }
            (None, Some(_)) if !on_branch => {
                warn(format!(
                    "`{n}` is not on a wheel branch: it does not affect the rolling constraints"
                ));
            }
            (None, Some(_)) => {
                // On a branch but not in `names`: `--gamma` on a non-wheel joint.
                return Err(Failure::Usage(if what == "gamma" {
                    format!(
                        "--gamma {n}: `{n}` is not a wheel joint, and a contact angle belongs to a wheel (wheel joints: {})",
                        names.join(", ")
                    )
                } else {
                    format!(
                        "--{what} {n}: `{n}` is not a coordinate of the constraint model (joints: {})",
                        names.join(", ")
                    )
                }));
            }
            (None, None) => {
                let kind = if what == "q" { "joint" } else { "wheel joint" };
                return Err(Failure::Usage(format!(
                    "--{what} {n}: no such {kind} in the constraint model of {} ({kind}s: {})",
                    robot.file,
                    names.join(", ")
                )));
            }
        }
    }
    Ok(out)
}

pub fn constraints(
    args: &RobotArgs,
    q: &[String],
    gamma: &[String],
    json: bool,
    generated: bool,
) -> Result<(), Failure> {
    let robot = load_robot(args)?;
    let numeric = awr_kin::NumericModel::new(&robot);
    let builtin;
    let system: &dyn ConstraintSystem = if generated {
        if load_options_given(&args.load) {
            return Err(Failure::Usage(
                "--generated evaluates a built-in module, generated from its file as it is: \
                 it takes no --wheel, --roller, --posture, --overlay or --package-path"
                    .into(),
            ));
        }
        let b = builtin_for(&args.robot, &robot, &args.load).ok_or_else(|| {
            let names: Vec<&str> = awr_robots::BUILTIN.iter().map(|b| b.source).collect();
            Failure::Usage(format!(
                "--generated: {} is not a built-in robot: its text (and the overlay beside \
                 it) differ from every built-in description as it was built ({})",
                robot.file,
                names.join(", ")
            ))
        })?;
        builtin = (b.make)();
        builtin.as_ref()
    } else {
        &numeric
    };
    let d = system.dims();
    let joint_names: Vec<&str> = (0..d.joints).map(|i| system.joint_name(i)).collect();
    let wheel_names: Vec<&str> = (0..d.wheels).map(|w| system.wheel_name(w)).collect();
    let mut qv = vec![0.0; d.joints];
    for (i, v) in resolve(&robot, q, "q", &joint_names)? {
        qv[i] = v;
    }
    let mut gv = vec![0.0; d.wheels];
    for (w, v) in resolve(&robot, gamma, "gamma", &wheel_names)? {
        if system.planar() {
            return Err(Failure::Usage(format!(
                "--gamma {}: `{}` is planar, contact angles are 0 by definition",
                wheel_names[w],
                system.name()
            )));
        }
        gv[w] = v;
    }
    let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    system
        .eval_into(&qv, &gv, &mut p, &mut qm)
        .map_err(|e| Failure::input(system.name(), "evaluation", e))?;
    // Column-major slices → rows.
    let rows = |m: &[f64], cols: usize| -> Vec<Vec<f64>> {
        (0..d.rows)
            .map(|i| (0..cols).map(|j| clean(m[j * d.rows + i])).collect())
            .collect()
    };
    let (prow, qrow) = (rows(&p, d.body), rows(&qm, d.joints));
    let body: Vec<&str> = (0..d.body).map(|i| system.body_name(i)).collect();
    let row_names: Vec<&str> = (0..d.rows).map(|i| system.row_name(i)).collect();
    if json {
        let v = serde_json::json!({
            "robot": system.name(),
            "planar": system.planar(),
            "body": body,
            "rows": row_names,
            "joints": joint_names,
            "P": prow,
            "Q": qrow,
        });
        out(&(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"))?;
    } else {
        let mut s = String::new();
        for (name, m, cols) in [("P", &prow, &body), ("Q", &qrow, &joint_names)] {
            let _ = writeln!(s, "{name} (rows × [{}]):", cols.join(", "));
            for (row, vals) in row_names.iter().zip(m) {
                let cells: Vec<String> = vals.iter().map(|x| format!("{x:>10.6}")).collect();
                let _ = writeln!(s, "  {row:<28} {}", cells.join(" "));
            }
        }
        out(&s)?;
    }
    Ok(())
}

/// Rounding residue below 1e-15 prints as 0 (and never as -0).
fn clean(x: f64) -> f64 {
    if x.abs() < 1e-15 { 0.0 } else { x }
}

pub fn derive(args: &RobotArgs, format: Format) -> Result<(), Failure> {
    let robot = load_robot(args)?;
    let model = awr_kin::ConstraintModel::derive(&robot)
        .map_err(|e| Failure::from(e.diagnostic(&robot.file)))?;
    let f = match format {
        Format::Text => awr_kin::print::Format::Text,
        Format::Markdown => awr_kin::print::Format::Markdown,
        Format::Latex => awr_kin::print::Format::Latex,
    };
    out(&awr_kin::print::render(&model, f))?;
    Ok(())
}

pub fn generate(
    args: &RobotArgs,
    output: Option<&std::path::Path>,
    bake_params: bool,
    SinCosArg(sincos): SinCosArg,
) -> Result<(), Failure> {
    let robot = load_robot(args)?;
    let options = awr_codegen::Options {
        bake_params,
        sincos,
        ..awr_codegen::Options::new(portable_path(&args.robot))
    };
    let module = awr_codegen::generate_robot(&robot, &options, &robot.file)?;
    if sincos == awr_codegen::SinCos::Simd && !module.lanes {
        eprintln!(
            "note: {}: no function has two or more input angles, so `--sincos simd` changes \
             nothing: the module keeps the scalar `sin_cos` and has no lane functions \
             (docs/simd.md)",
            robot.file
        );
    }
    match output {
        Some(path) => std::fs::write(path, &module.text).map_err(|e| {
            Failure::input(
                &path.display().to_string(),
                "output file",
                format!("cannot write: {e}"),
            )
        })?,
        None => out(&module.text)?,
    }
    Ok(())
}

/// Whether any loading option (`--wheel`, `--roller`, `--posture`, `--overlay`,
/// `--package-path`) was given: each can change the robot a file describes.
fn load_options_given(load: &LoadArgs) -> bool {
    !(load.wheels.is_empty()
        && load.overlay.is_none()
        && load.posture.is_empty()
        && load.rollers.is_empty()
        && load.package_paths.is_empty())
}

/// The built-in robot the file at `path` is ([`awr_run::builtin_for`]): none when a loading
/// option was given.
fn builtin_for(
    path: &std::path::Path,
    robot: &Robot,
    load: &LoadArgs,
) -> Option<&'static awr_robots::Builtin> {
    awr_run::builtin_for(path, robot, load_options_given(load))
}

/// A description's path free of machine paths: relative to the current directory when the
/// file is inside it, else the file name only. `generate` writes it in the header
/// (awr-codegen refuses an absolute source, so generated text never carries one).
fn portable_path(path: &std::path::Path) -> String {
    let name = || {
        path.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "robot".to_string())
    };
    let inside = std::env::current_dir().ok().and_then(|cwd| {
        // The directory is resolved (`..`, symlinks); the file keeps its own name.
        let abs = cwd.join(path);
        let dir = abs.parent()?.canonicalize().ok()?;
        let file = dir.join(abs.file_name()?);
        let cwd = cwd.canonicalize().ok()?;
        let rel = file.strip_prefix(&cwd).ok()?;
        let parts: Vec<String> = rel
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        (!parts.is_empty()).then(|| parts.join("/"))
    });
    inside.unwrap_or_else(name)
}

/// Which schemes `simulate` runs.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum SchemeArg {
    /// Scheme I.
    #[value(name = "1")]
    One,
    /// Scheme II.
    #[value(name = "2")]
    Two,
    /// Both.
    Both,
}

/// A controller family on the command line (`--family`): its values are
/// [`awr_core::Family::ALL`] under their [`awr_core::Family::name`]s, so a new family is a
/// new value here without a second list of names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FamilyArg(pub awr_core::Family);

/// Every family, in [`awr_core::Family::ALL`]'s order (a family added there and not here
/// fails to compile: the array lengths differ).
static FAMILY_ARGS: [FamilyArg; 4] = {
    let a = awr_core::Family::ALL;
    [
        FamilyArg(a[0]),
        FamilyArg(a[1]),
        FamilyArg(a[2]),
        FamilyArg(a[3]),
    ]
};

impl clap::ValueEnum for FamilyArg {
    fn value_variants<'a>() -> &'a [Self] {
        &FAMILY_ARGS
    }
    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()).help(self.0.title()))
    }
}

/// How generated code evaluates sines and cosines on the command line (`--sincos`): the
/// values are [`awr_codegen::SinCos`]'s names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct SinCosArg(pub awr_codegen::SinCos);

impl clap::ValueEnum for SinCosArg {
    fn value_variants<'a>() -> &'a [Self] {
        &[
            SinCosArg(awr_codegen::SinCos::Scalar),
            SinCosArg(awr_codegen::SinCos::Simd),
        ]
    }
    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()))
    }
}

/// Which plant `simulate` runs on.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum PlantArg {
    /// awr's kinematic integrator.
    Kinematic,
    /// Rigid bodies and friction contact on rapier3d.
    Rapier,
    /// Both, on the same scenario and controllers, their figures overlaid.
    Both,
}

/// Which pose `simulate` feeds back to the controller.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FeedbackArg {
    /// The plant's true pose.
    Truth,
    /// awr's odometry from the joint encoders.
    Odometry,
    /// awr's robust odometry (slip detection) from the joint encoders.
    RobustOdometry,
}

impl From<awr_run::RunError> for Failure {
    fn from(e: awr_run::RunError) -> Failure {
        match e {
            awr_run::RunError::Input(e) => Failure::Input(e),
            awr_run::RunError::Usage(m) => Failure::Usage(m),
        }
    }
}

// One argument per `awr simulate` option.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    robot_path: Option<&std::path::Path>,
    load: &LoadArgs,
    scheme: Option<SchemeArg>,
    family_args: &[FamilyArg],
    scenario: Option<&std::path::Path>,
    out_dir: &std::path::Path,
    interpreted: bool,
    plant_arg: Option<PlantArg>,
    sweep_specs: &[String],
    feedback_arg: Option<FeedbackArg>,
    require: Option<&str>,
    no_steering_feedforward: bool,
) -> Result<(), Failure> {
    let targets = match require {
        Some(spec) => awr_sim::verdict::Targets::parse(spec)
            .map_err(|e| Failure::Usage(format!("--require {e}")))?,
        None => awr_sim::verdict::Targets::default(),
    };
    // The robot: a file (interpreted unless built-in), or the built-in ROAMeR.
    let (robot, builtin) = match robot_path {
        Some(p) => {
            let r = load_robot_file(p, load)?;
            let b = builtin_for(p, &r, load);
            (r, b)
        }
        None => {
            let (r, b) = awr_run::paper_robot()?;
            (r, Some(b))
        }
    };
    use awr_sim::PlantChoice;
    let mut req = awr_run::Request::new(&robot, builtin);
    req.interpreted = interpreted;
    req.paper_run = robot_path.is_none();
    req.families = family_args.iter().map(|&FamilyArg(f)| f).collect();
    req.scheme = scheme.map(|s| {
        use awr_core::Family::{Scheme1, Scheme2};
        match s {
            SchemeArg::One => vec![Scheme1],
            SchemeArg::Two => vec![Scheme2],
            SchemeArg::Both => vec![Scheme1, Scheme2],
        }
    });
    if let Some(p) = scenario {
        req.scenario = awr_run::ScenarioSource::File(p);
    }
    req.feedback = feedback_arg.map(|f| match f {
        FeedbackArg::Truth => awr_sim::Feedback::Truth,
        FeedbackArg::Odometry => awr_sim::Feedback::Odometry,
        FeedbackArg::RobustOdometry => awr_sim::Feedback::RobustOdometry,
    });
    req.plants = plant_arg.map(|p| match p {
        PlantArg::Kinematic => vec![PlantChoice::Kinematic],
        PlantArg::Rapier => vec![PlantChoice::Rapier],
        PlantArg::Both => vec![PlantChoice::Kinematic, PlantChoice::Rapier],
    });
    if no_steering_feedforward {
        req.steering_feedforward = Some(false);
    }
    req.sweeps = sweep_specs.to_vec();
    req.targets = targets;
    let outcome = awr_run::simulate(&req, &mut |m| eprintln!("{m}"))?;
    let model_kind = outcome.model_kind;
    let targets = &req.targets;
    let (sc, plants, runs, geometry) = match outcome.kind {
        awr_run::OutcomeKind::Rover { scenario, plants } => {
            return print_rover(&robot, model_kind, &scenario, &plants, out_dir);
        }
        awr_run::OutcomeKind::Sweeps {
            scenario: sc,
            sweeps,
            draws_targets,
        } => {
            let mut s = String::new();
            let _ = writeln!(
                s,
                "{} ({}, {model_kind} model) on scenario `{}`, {} s, dt = {} s: sweeps on the rapier plant (metrics after t = {} s)",
                robot.name, robot.file, sc.name, sc.duration, sc.dt, sc.transient
            );
            let mut files = Vec::new();
            for (sw, points) in &sweeps {
                let title = format!(
                    "{} on `{}`: {} swept on the rapier plant (the kinematic plant dashed)",
                    robot.name,
                    sc.name,
                    sw.key.title()
                );
                files.extend(
                    awr_sim::sweep::write(out_dir, &title, sw.key, points, draws_targets)
                        .map_err(Failure::from)?,
                );
                let _ = writeln!(s, "\n{}", awr_sim::sweep::table(sw.key, points));
            }
            let _ = writeln!(s, "wrote {}:", out_dir.display());
            for f in files {
                let _ = writeln!(s, "  {}", f.display());
            }
            return out(&s);
        }
        awr_run::OutcomeKind::Planar {
            scenario,
            plants,
            runs,
            geometry,
        } => (scenario, plants, runs, geometry),
    };
    let files = if plants.len() > 1 {
        awr_sim::output::write_comparison(
            out_dir,
            &robot.name,
            &sc.name,
            sc.transient,
            &runs,
            &geometry,
        )
    } else {
        awr_sim::output::write_all(
            out_dir,
            &robot.name,
            &sc.name,
            sc.transient,
            &runs,
            &geometry,
        )
    }
    .map_err(Failure::from)?;
    let mut s = String::new();
    let plant_names: Vec<&str> = plants.iter().map(|p| p.key()).collect();
    let _ = writeln!(
        s,
        "{} ({}, {model_kind} model, {} plant{}, {} feedback) on scenario `{}`, {} s, dt = {} s",
        robot.name,
        robot.file,
        plant_names.join(" and "),
        if plants.len() > 1 { "s" } else { "" },
        sc.feedback.key(),
        sc.name,
        sc.duration,
        sc.dt
    );
    for r in &runs {
        // A joint at a position limit is named with the time it got there: it is the cause
        // of whatever follows (rates scaled, path lost), not the reference's speed.
        for h in &r.limit_hits {
            eprintln!(
                "warning: {} ({} plant): {} reached its {} limit {} at t = {:.3} s; the controller holds it there and the other joints take over what they can",
                r.family.name(),
                r.plant,
                h.joint,
                h.side,
                h.limit,
                h.t
            );
        }
        // The start transient (wheels and casters swinging round to the path) may saturate
        // the drives by design; saturation after it means the path is too fast.
        let steady = r
            .samples
            .iter()
            .filter(|s| s.t >= sc.transient - 1e-12)
            .map(|s| s.scale)
            .fold(1.0, f64::min);
        if steady < 0.5 && r.limit_hits.is_empty() {
            eprintln!(
                "warning: {} ({} plant): after the {} s transient the joint-rate limits scaled the commanded rates down to {:.2} of what the path asks for (slowest joint at its limit): the reference is faster than this robot can go; slow the scenario down",
                r.family.name(),
                r.plant,
                sc.transient,
                steady
            );
        }
    }
    if let Some(f) = runs
        .iter()
        .filter(|r| r.skid_steer.as_ref().is_none_or(|u| u.fell_back))
        .find_map(|r| r.tracking)
    {
        let _ = writeln!(
            s,
            "tracked at ({:.3}, {:.3}) m in the chassis frame, heading {:.3} rad: the point of the fixed wheels' axle nearest the chassis origin (Kanayama's law)",
            f.point[0], f.point[1], f.alpha
        );
    }
    for r in &runs {
        if let Some(u) = &r.skid_steer {
            if let Some(w) = u.warning(&robot.name, r.plant.key()) {
                eprintln!("{w}");
                continue;
            }
            let how = match &u.calibration {
                Some(c) => format!(
                    "calibrated on the {} plant (fit residual {:.2e})",
                    r.plant, c.residual_rms
                ),
                None => "from the scenario".to_string(),
            };
            let _ = writeln!(
                s,
                "{} ({} plant): skid-steer ICR model {how}: y_l = {:.4} m, y_r = {:.4} m, x_v = {:.4} m; tracked at ({:.4}, 0) m (Kanayama's law); a scenario reuses it with `{}`",
                r.family.name(),
                r.plant,
                u.model.y_l,
                u.model.y_r,
                u.model.x_v,
                u.model.x_v,
                u.scenario_yaml()
            );
        }
    }
    for &choice in &plants {
        let own: Vec<awr_sim::Run> = runs.iter().filter(|r| r.plant == choice).cloned().collect();
        if plants.len() > 1 {
            let _ = writeln!(s, "{} plant:", choice.key());
        }
        let _ = writeln!(s, "{}", awr_sim::output::summary_table(&own, sc.transient));
        let _ = writeln!(s, "{}", verdict_lines(&own, targets));
        let drift: Vec<String> = own
            .iter()
            .map(|r| {
                let m = r.summary(sc.transient);
                format!(
                    "{} {:.3} mm, {:.3} mrad ({:.3} mm, {:.3} mrad after the transient, restarted there)",
                    r.family.name(),
                    m.odometry_drift_max_m * 1e3,
                    m.odometry_heading_drift_max_rad * 1e3,
                    m.odometry_drift_after_transient_m * 1e3,
                    m.odometry_heading_drift_after_transient_rad * 1e3
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "odometry drift max over the run ({} fed back): {}",
            sc.feedback.key(),
            drift.join("; ")
        );
        let robust: Vec<String> = own
            .iter()
            .map(|r| {
                let m = r.summary(sc.transient);
                format!(
                    "{} {:.3} mm, {:.3} mrad ({:.3} mm, {:.3} mrad after the transient; {} steps with a wheel flagged)",
                    r.family.name(),
                    m.robust_odometry_drift_max_m * 1e3,
                    m.robust_odometry_heading_drift_max_rad * 1e3,
                    m.robust_odometry_drift_after_transient_m * 1e3,
                    m.robust_odometry_heading_drift_after_transient_rad * 1e3,
                    m.slip_flagged_steps
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "robust odometry (slip detection) drift: {}",
            robust.join("; ")
        );
    }
    let _ = writeln!(s, "wrote {}:", out_dir.display());
    for f in files {
        let _ = writeln!(s, "  {}", f.display());
    }
    out(&s)?;
    let missed: Vec<String> = runs
        .iter()
        .filter(|r| r.verdict.as_ref().is_some_and(|v| !v.tracks))
        .map(|r| format!("{} ({} plant)", r.family.name(), r.plant))
        .collect();
    if require.is_some() && !missed.is_empty() {
        return Err(Failure::Missed(format!(
            "--require {}: {} did not meet the targets",
            require.unwrap_or_default(),
            missed.join(", ")
        )));
    }
    Ok(())
}

/// The verdict of each run, one line each, the default marked.
fn verdict_lines(runs: &[awr_sim::Run], targets: &awr_sim::verdict::Targets) -> String {
    let mut s = format!(
        "verdict (after the transient: path RMS ≤ {} mm, heading RMS ≤ {} mrad{}):",
        targets.path_rms_m * 1e3,
        targets.heading_rms_rad * 1e3,
        targets
            .slip_rms_mps
            .map_or(String::new(), |v| format!(", slip RMS ≤ {v} m/s"))
    );
    for r in runs {
        if let Some(v) = &r.verdict {
            let _ = write!(
                s,
                "\n  {:<10} {}{}",
                r.family.name(),
                v.describe(),
                if v.default { "  [default]" } else { "" }
            );
        }
    }
    s
}

/// The report of `awr simulate` of a spatial robot (the rover loop [`awr_run::simulate`]
/// ran: the naive and the spatial controller on each plant): each plant's files written
/// into `out_dir` (`DIR/kinematic/`, `DIR/rapier/` for both) and its table printed.
fn print_rover(
    robot: &Robot,
    model_kind: &str,
    sc: &awr_sim::rover::RoverScenario,
    plants: &[(awr_sim::PlantChoice, Vec<awr_sim::rover::RoverRun>)],
    out_dir: &std::path::Path,
) -> Result<(), Failure> {
    use awr_sim::PlantChoice;
    let mut s = String::new();
    for (kind, runs) in plants {
        let kind = *kind;
        let dir = if plants.len() > 1 {
            out_dir.join(kind.key())
        } else {
            out_dir.to_path_buf()
        };
        let files = awr_sim::output::write_rover(&dir, &robot.name, sc, kind, runs)
            .map_err(Failure::from)?;
        let _ = writeln!(
            s,
            "{} ({}, {model_kind} spatial model) on scenario `{}` (rough ground), {} plant, {} s, dt = {} s",
            robot.name, robot.file, sc.name, kind, sc.duration, sc.dt
        );
        let _ = writeln!(
            s,
            "{:<10} {:>14} {:>14} {:>14} {:>12} {:>10} {:>10}",
            "controller",
            "cross-track",
            "heading RMS",
            "slip RMS",
            "slip max",
            "progress",
            "gap max"
        );
        for r in runs {
            let m = r.summary(sc.transient);
            let _ = writeln!(
                s,
                "{:<10} {:>11.3} mm {:>9.3} mrad {:>8.2e} m/s {:>8.2e} m/s {:>8.3} m {:>7.2} mm",
                r.controller.name(),
                m.path_rms_m * 1e3,
                m.heading_rms_rad * 1e3,
                m.slip_rms_mps,
                m.slip_max_after_transient,
                m.progress_m,
                m.gap_max_m * 1e3
            );
        }
        let _ = writeln!(
            s,
            "(after t = {} s; naive: equal wheel speeds, flat Ackermann steering; spatial: the spatial P, Q, contact angles: {}{})",
            sc.transient,
            sc.contact_angles.name(),
            if kind == PlantChoice::Rapier {
                "; slip: each wheel's material point at its contact, its velocity by central differences of the engine's bodies over the step"
            } else {
                "; slip: the least-squares residual"
            }
        );
        let _ = writeln!(s, "wrote {}:", dir.display());
        for f in files {
            let _ = writeln!(s, "  {}", f.display());
        }
    }
    out(&s)
}

/// `awr analyze`.
pub fn analyze(args: &RobotArgs, json: bool, posture_range: Option<&str>) -> Result<(), Failure> {
    let mut options = awr_analyze::Options::default();
    if let Some(r) = posture_range {
        let bad = || {
            Failure::Usage(format!(
                "--posture-range `{r}`: expected LO,HI in rad (m for a prismatic joint), LO < HI, each at most {:e} in magnitude",
                awr_model::MAX_LENGTH
            ))
        };
        let (lo, hi) = r.split_once(',').ok_or_else(bad)?;
        let (lo, hi): (f64, f64) = (
            lo.trim().parse().map_err(|_| bad())?,
            hi.trim().parse().map_err(|_| bad())?,
        );
        let m = awr_model::MAX_LENGTH;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && lo.abs() <= m && hi.abs() <= m) {
            return Err(bad());
        }
        options.posture_range = Some((lo, hi));
    }
    let robot = load_robot(args)?;
    let a = awr_analyze::analyze(&robot, &options);
    if json {
        let j =
            serde_json::to_string_pretty(&a).map_err(|e| Failure::input(&robot.file, "JSON", e))?;
        out(&(j + "\n"))
    } else {
        out(&awr_analyze::report::text(&a))
    }
}

/// `awr bench [ROBOT]`: the benchmarks (crate awr-bench) linked into the CLI, so they
/// measure the code this `awr` was built from: no second binary to build, find or keep
/// current. With `robot`, that robot alone (`awr_bench::own`), loaded with `load`.
pub fn bench(
    robot: Option<&std::path::Path>,
    load: &LoadArgs,
    quick: bool,
    json: bool,
) -> Result<(), Failure> {
    if cfg!(debug_assertions) {
        eprintln!(
            "note: this is a debug build; build with `cargo build --release` for meaningful numbers"
        );
    }
    let Some(path) = robot else {
        if load_options_given(load) {
            return Err(Failure::Usage(
                "awr bench: the loading options (--wheel, --overlay, --posture, --roller, \
                 --package-path) need a ROBOT"
                    .to_string(),
            ));
        }
        let text = awr_bench::report(quick, json).map_err(Failure::from)?;
        return out(&text);
    };
    let robot = load_robot_file(path, load)?;
    let builtin = builtin_for(path, &robot, load);
    let b = awr_bench::own::run_own(&portable_path(path), &robot, builtin, quick);
    if json {
        let j =
            serde_json::to_string_pretty(&b).map_err(|e| Failure::input(&robot.file, "JSON", e))?;
        out(&(j + "\n"))
    } else {
        out(&awr_bench::own::own_table(&b))
    }
}

/// `awr plan`: plan the posture trajectory of a scenario (awr-plan), execute it with Scheme
/// II on the chosen plants, write the outputs into `out_dir` (docs/planning.md).
pub fn plan(
    robot_args: &RobotArgs,
    scenario: &std::path::Path,
    out_dir: &std::path::Path,
    plant_arg: Option<PlantArg>,
) -> Result<(), Failure> {
    let robot = load_robot(robot_args)?;
    let Some(kin) = awr_plan::Kinematics::new(&robot) else {
        return Err(Failure::Usage(format!(
            "{}: the robot has no posture joints, so there is nothing to plan (name them with --posture JOINT, or posture_joints in an overlay)",
            robot.file
        )));
    };
    let file = scenario.display().to_string();
    let text =
        std::fs::read_to_string(scenario).map_err(|e| Failure::input(&file, "scenario", e))?;
    let sc = awr_plan::PlanScenario::parse(&file, &text)?;
    let sim = sc.sim_scenario(&file)?;
    let numeric = awr_kin::NumericModel::new(&robot);
    if let Err(why) = numeric.applicability(awr_core::Family::Scheme2) {
        return Err(Failure::input(&robot.file, "controller", why));
    }
    let builtin = builtin_for(&robot_args.robot, &robot, &robot_args.load);
    let (gen_sys, gen_ctl) = match builtin {
        Some(b) => (Some((b.make)()), Some((b.controller)())),
        None => (None, None),
    };
    let generic = awr_control::GenericController::new(&numeric);
    let model: &dyn ConstraintSystem = gen_sys.as_deref().unwrap_or(&numeric);
    let controller: &dyn awr_core::Controller = gen_ctl.as_deref().unwrap_or(&generic);
    let geometry = awr_sim::Geometry::new(&robot);
    let ctx = awr_plan::Context::new(&kin, &geometry, &sc).with_model(model);
    let started = std::time::Instant::now();
    let (plan, fixed) = awr_plan::plan(&ctx).map_err(|e| Failure::input(&file, "plan", e))?;
    let planning = started.elapsed().as_secs_f64();
    let evaluated = awr_plan::output::Evaluated::new(&ctx, &sc, &plan, &fixed);
    let plants = match plant_arg {
        Some(PlantArg::Rapier) => vec![awr_sim::PlantChoice::Rapier],
        Some(PlantArg::Both) => vec![
            awr_sim::PlantChoice::Kinematic,
            awr_sim::PlantChoice::Rapier,
        ],
        _ => vec![awr_sim::PlantChoice::Kinematic],
    };
    let execution = awr_plan::Execution {
        scenario: &sc,
        plan: &plan,
        follower: awr_plan::Follower {
            follow: sc.follow,
            kinematics: &kin,
            model,
        },
    };
    let walls = sc.wall_polygons();
    let mut runs = Vec::new();
    for choice in plants {
        let family = awr_core::Family::Scheme2;
        let (mut measured, mut loaded) = (None, None);
        let result = match choice {
            awr_sim::PlantChoice::Kinematic => awr_sim::simulate_with(
                &mut awr_sim::KinematicPlant::new(model, &sim),
                model,
                model,
                controller,
                &geometry,
                &sim,
                family,
                Some(&execution),
            ),
            awr_sim::PlantChoice::Rapier => {
                // The plan's payload phases on the plant, at their offsets and heights.
                let options = awr_physics::PhysicsOptions {
                    payload_phases: sc
                        .payload
                        .iter()
                        .map(|l| awr_physics::payload::PayloadPhase {
                            mass: l.mass,
                            at: [l.offset[0], l.offset[1], l.height],
                            from: l.from,
                            to: l.to,
                        })
                        .collect(),
                    ..awr_physics::PhysicsOptions::from_scenario(&sim)
                };
                let mut p = awr_physics::payload::Supported::new(
                    awr_physics::RapierPlant::new(&robot, &options).map_err(Failure::from)?,
                );
                let r = awr_sim::simulate_with(
                    &mut p,
                    model,
                    model,
                    controller,
                    &geometry,
                    &sim,
                    family,
                    Some(&execution),
                );
                // After the robot has settled onto its wheels (the first 0.2 s), where
                // the ground carries at least 90 % of its weight.
                measured = p.least_margin(0.2, 0.9);
                loaded = p.least_margin_where(
                    |t| t >= 0.2 && sc.payload.iter().any(|l| l.from <= t && t <= l.to),
                    0.9,
                );
                r
            }
        };
        let run = result.map_err(|e| Failure::input(&robot.file, "controller", e))?;
        let mut figures = awr_plan::run_figures(&kin, &geometry, &sc, &walls, &run);
        figures.measured_support_margin_m = measured;
        figures.measured_support_margin_loaded_m = loaded;
        figures.min_singularity = Some(awr_plan::execute::run_singularity(model, &sc, &run));
        runs.push((run, figures));
    }
    awr_plan::output::write_all(
        out_dir,
        &robot.name,
        &sc.name,
        &ctx,
        &sc,
        &plan,
        &fixed,
        &evaluated,
        &runs,
        &geometry,
    )?;
    let (pc, pm) = awr_plan::output::Evaluated::least(&evaluated.planned);
    let (_, fm) = awr_plan::output::Evaluated::least(&evaluated.fixed);
    let mut o = String::new();
    let mm = |x: f64| format!("{:.1} mm", 1e3 * x);
    let _ = writeln!(
        o,
        "planned {} samples of {:.3} s over {} postures ({} per joint) in {planning:.2} s",
        plan.times.len(),
        plan.sample,
        plan.states,
        plan.grid
    );
    let _ = writeln!(
        o,
        "clearance required {}; planned: least clearance {}, least stability margin {} (best fixed posture that fits: {})",
        mm(sc.clearance),
        mm(pc),
        mm(pm),
        mm(fm)
    );
    for (run, f) in &runs {
        let _ = writeln!(
            o,
            "{:<10} least clearance {}, least stability margin {}, path RMS {:.3} mm",
            run.plant.key(),
            mm(f.min_clearance_m),
            mm(f.min_stability_margin_m),
            1e3 * f.path_rms_m
        );
    }
    let _ = writeln!(o, "outputs in {}", out_dir.display());
    out(&o)
}

/// `awr odometry`: replay a log of joint positions through awr's robust odometry
/// (`awr_sim::odometry::replay_csv`) with the description's interpreted model.
pub fn odometry(
    args: &RobotArgs,
    encoders: &std::path::Path,
    options: &awr_sim::odometry::ReplayOptions,
    output: Option<&std::path::Path>,
) -> Result<(), Failure> {
    let robot = load_robot(args)?;
    let numeric = awr_kin::NumericModel::new(&robot);
    let file = encoders.display().to_string();
    let text = std::fs::read_to_string(encoders)
        .map_err(|e| Failure::input(&file, "file", format!("cannot read: {e}")))?;
    if let Some(sigma) = options.gyro_sigma
        && !(sigma > 0.0 && sigma.is_finite())
    {
        return Err(Failure::Usage(format!(
            "--gyro-sigma {sigma}: expected a positive number (rad/s)"
        )));
    }
    if let Some(m) = options.min_sigma
        && !(m > 0.0 && m.is_finite())
    {
        return Err(Failure::Usage(format!(
            "--min-sigma {m}: expected a positive number (m/s)"
        )));
    }
    if options.gyro.is_none() && (options.gyro_heading || options.gyro_sigma.is_some()) {
        return Err(Failure::Usage(
            "--gyro-heading and --gyro-sigma need --gyro COLUMN".into(),
        ));
    }
    let poses =
        awr_sim::odometry::replay_csv(&numeric, &file, &text, options).map_err(Failure::Input)?;
    match output {
        Some(p) => std::fs::write(p, poses)
            .map_err(|e| Failure::input(&p.display().to_string(), "file", e)),
        None => out(&poses),
    }
}
