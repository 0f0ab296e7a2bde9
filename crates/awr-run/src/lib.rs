//! awr-run: runs a scenario on the chosen plants. It chooses the constraint model
//! (generated for a built-in robot, else interpreted), the controller families and the
//! scenario, builds the plants (awr-sim's kinematic integrator, awr-physics' rapier rigid
//! bodies), runs every family on every plant (or every value of a physics sweep) and judges
//! the runs, returning them typed ([`Outcome`]). The CLI's `awr simulate` and the Python
//! package call this one function, so both compute the same runs to the last bit; they
//! differ only in what they print or return. Messages that the CLI prints on standard error
//! (warnings, sweep progress) go to a sink the caller gives, in the order they arise.

use awr_core::{ConstraintSystem, Family};
use awr_model::{Diagnostic, LoadErrors, Robot};
use awr_sim::PlantChoice;
use awr_sim::rover::{RoverRun, RoverScenario};
use awr_sim::sweep::{Sweep, SweepPoint};

/// Why a run could not be made: bad input (the robot, the scenario, a controller that does
/// not apply: every diagnostic with file, element and line where known) or bad usage (a
/// request that contradicts itself).
#[derive(Debug)]
pub enum RunError {
    /// The robot, the scenario or a value in them is wrong.
    Input(LoadErrors),
    /// The request is wrong (an option the robot cannot use, a sweep twice…).
    Usage(String),
}

impl RunError {
    /// One input error about `element` of `file`.
    pub fn input(file: &str, element: &str, message: impl std::fmt::Display) -> RunError {
        RunError::Input(LoadErrors::single(Diagnostic::error(
            file,
            None,
            element,
            &message.to_string(),
        )))
    }
}

impl From<LoadErrors> for RunError {
    fn from(e: LoadErrors) -> RunError {
        RunError::Input(e)
    }
}

impl From<Diagnostic> for RunError {
    fn from(d: Diagnostic) -> RunError {
        RunError::Input(LoadErrors::single(d))
    }
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Input(e) => write!(f, "{e}"),
            RunError::Usage(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

/// The built-in robot the file at `path` is, decided by content only, never by how the
/// path is spelled (an edited `robots/roamer.yaml`, or another project's file of that name,
/// is no built-in robot): no loading option given (`options_given` false), the file's text
/// is exactly the text the module was generated from, and the module has the loaded robot's
/// names, sizes and structure (posture joints, rate limits, families, steering) and equals
/// its interpreted `P`, `Q` to 1e-12 at a few configurations (so a copy without the overlay
/// beside it, or with another one, or with other meshes, is not taken for the built-in
/// robot either).
pub fn builtin_for(
    path: &std::path::Path,
    robot: &Robot,
    options_given: bool,
) -> Option<&'static awr_robots::Builtin> {
    if options_given {
        return None;
    }
    let text = std::fs::read_to_string(path).ok()?;
    let numeric = awr_kin::NumericModel::new(robot);
    awr_robots::BUILTIN.iter().find(|b| {
        if b.text != text {
            return false;
        }
        let generated = (b.make)();
        let d = numeric.dims();
        if generated.dims() != d
            || generated.planar() != numeric.planar()
            || generated.structure() != numeric.structure()
            || (0..d.joints).any(|j| generated.joint_name(j) != numeric.joint_name(j))
        {
            return false;
        }
        let (mut p0, mut q0) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        let (mut p1, mut q1) = (p0.clone(), q0.clone());
        (0..3).all(|k| {
            let q: Vec<f64> = (0..d.joints)
                .map(|j| 0.37 * (j as f64 + 1.0) - 0.8 * k as f64)
                .collect();
            let g: Vec<f64> = (0..d.wheels).map(|w| 0.05 * (w + k) as f64).collect();
            generated.eval_into(&q, &g, &mut p0, &mut q0).is_ok()
                && numeric.eval_into(&q, &g, &mut p1, &mut q1).is_ok()
                && p0
                    .iter()
                    .chain(&q0)
                    .zip(p1.iter().chain(&q1))
                    .all(|(a, b)| (a - b).abs() <= 1e-12)
        })
    })
}

/// The paper run's robot: the built-in ROAMeR (`robots/roamer.yaml`), loaded from the text
/// compiled into the binary, with its generated module.
pub fn paper_robot() -> Result<(Robot, &'static awr_robots::Builtin), RunError> {
    let b = awr_robots::builtin("robots/roamer.yaml")
        .ok_or_else(|| RunError::input("robots/roamer.yaml", "built-in robot", "is missing"))?;
    let r = awr_model::load_yaml_str(b.source, b.text)?;
    Ok((r, b))
}

/// Where the scenario comes from.
#[derive(Debug, Clone)]
pub enum ScenarioSource<'a> {
    /// The robot's default scenario (planar: [`awr_sim::default_scenario`]; spatial:
    /// [`RoverScenario::shipped`]).
    Default,
    /// A scenario file.
    File(&'a std::path::Path),
}

/// What to simulate: the robot and every choice `awr simulate` takes.
pub struct Request<'a> {
    /// The robot.
    pub robot: &'a Robot,
    /// Its built-in module ([`builtin_for`], [`paper_robot`]): the generated model and
    /// controller run unless `interpreted`.
    pub builtin: Option<&'static awr_robots::Builtin>,
    /// Run the interpreted model even for a built-in robot.
    pub interpreted: bool,
    /// The paper run (no robot named): its default families are the paper's two schemes.
    pub paper_run: bool,
    /// Families asked for by name (`--family`), in order; repeats are dropped.
    pub families: Vec<Family>,
    /// Families asked for as schemes (`--scheme`): `None` when not asked.
    pub scheme: Option<Vec<Family>>,
    /// The scenario.
    pub scenario: ScenarioSource<'a>,
    /// The pose fed back, overriding the scenario's.
    pub feedback: Option<awr_sim::Feedback>,
    /// The steered family's steering-rate feed-forward, overriding the scenario's
    /// `gains.steering_feedforward` (`Some(false)`: off, as `--no-steering-feedforward`).
    pub steering_feedforward: Option<bool>,
    /// The plants, overriding the scenario's (`None`: the scenario's plant; for a spatial
    /// robot the kinematic one).
    pub plants: Option<Vec<PlantChoice>>,
    /// Sweeps as written (`mu=0.4,0.8`): each value of each runs on the rapier plant.
    pub sweeps: Vec<String>,
    /// Scenario settings applied before anything runs, in order (`mu`, `payload`, …, as a
    /// sweep's keys: the value checked as a scenario file's is).
    pub overrides: Vec<(awr_sim::sweep::SweepKey, f64)>,
    /// The targets the verdicts judge.
    pub targets: awr_sim::verdict::Targets,
}

impl<'a> Request<'a> {
    /// A request with every choice at its default: the robot's families, its default
    /// scenario, the scenario's plant and feedback, no sweep.
    pub fn new(robot: &'a Robot, builtin: Option<&'static awr_robots::Builtin>) -> Self {
        Request {
            robot,
            builtin,
            interpreted: false,
            paper_run: false,
            families: Vec::new(),
            scheme: None,
            scenario: ScenarioSource::Default,
            feedback: None,
            steering_feedforward: None,
            plants: None,
            sweeps: Vec::new(),
            overrides: Vec::new(),
            targets: awr_sim::verdict::Targets::default(),
        }
    }
}

/// What a run computed.
pub struct Outcome<'a> {
    /// `"generated"` or `"interpreted"`: the constraint model that ran.
    pub model_kind: &'static str,
    /// The runs.
    pub kind: OutcomeKind<'a>,
}

/// The runs of a planar robot, of a sweep, or of a spatial robot.
pub enum OutcomeKind<'a> {
    /// Every family on every plant under one scenario.
    Planar {
        /// The scenario as run (overrides and feedback applied).
        scenario: awr_sim::Scenario,
        /// The plants, in order.
        plants: Vec<PlantChoice>,
        /// The runs, plant by plant, family by family.
        runs: Vec<awr_sim::Run>,
        /// The robot's geometry (for the figures).
        geometry: awr_sim::Geometry<'a>,
    },
    /// Sweeps on the rapier plant, each with the kinematic reference.
    Sweeps {
        /// The scenario the sweeps vary.
        scenario: awr_sim::Scenario,
        /// Each sweep and its points (the rapier runs, then the kinematic reference).
        sweeps: Vec<(Sweep, Vec<SweepPoint>)>,
        /// Whether the figures draw the paper run's targets.
        draws_targets: bool,
    },
    /// The rover loop of a spatial robot.
    Rover {
        /// The rough-ground scenario.
        scenario: RoverScenario,
        /// Each plant and its runs (naive, spatial).
        plants: Vec<(PlantChoice, Vec<RoverRun>)>,
    },
}

/// Run `req`. Warnings and progress lines go to `note` as they arise (the CLI prints them
/// on standard error); the runs come back in the [`Outcome`].
pub fn simulate<'a>(
    req: &Request<'a>,
    note: &mut dyn FnMut(&str),
) -> Result<Outcome<'a>, RunError> {
    let robot = req.robot;
    let numeric = awr_kin::NumericModel::new(robot);
    let generic = awr_control::GenericController::new(&numeric);
    let generated = req.builtin.filter(|_| !req.interpreted);
    let (gen_sys, gen_ctl) = match generated {
        Some(b) => (Some((b.make)()), Some((b.controller)())),
        None => (None, None),
    };
    let model: &dyn ConstraintSystem = gen_sys.as_deref().unwrap_or(&numeric);
    let controller: &dyn awr_core::Controller = gen_ctl.as_deref().unwrap_or(&generic);
    let model_kind = if generated.is_some() {
        "generated"
    } else {
        "interpreted"
    };
    if !robot.is_planar() {
        // The rover loop: its own two controllers on the plant's true pose; every flag it
        // cannot apply is refused, never dropped.
        let refuse = |flag: &str, why: &str| -> Result<Outcome<'a>, RunError> {
            Err(RunError::Usage(format!(
                "{flag}: {} is spatial: {why}",
                robot.file
            )))
        };
        let controllers = "the rover loop compares its own two controllers, naive and spatial \
                           (docs/simulation.md), not the planar families";
        if !req.families.is_empty() {
            return refuse("--family", controllers);
        }
        if req.scheme.is_some() {
            return refuse("--scheme", controllers);
        }
        if let Some(f @ (awr_sim::Feedback::Odometry | awr_sim::Feedback::RobustOdometry)) =
            req.feedback
        {
            return refuse(
                if f == awr_sim::Feedback::Odometry {
                    "--feedback odometry"
                } else {
                    "--feedback robust-odometry"
                },
                "the rover loop feeds its controllers the plant's true pose (awr has no spatial odometry)",
            );
        }
        if !req.sweeps.is_empty() {
            return refuse("--sweep", "sweeps run the planar simulator's rapier plant");
        }
        if let Some((key, _)) = req.overrides.first() {
            return refuse(
                key.name(),
                "the rover loop's rapier plant runs the default physics settings",
            );
        }
        let plants = req
            .plants
            .clone()
            .unwrap_or_else(|| vec![PlantChoice::Kinematic]);
        // The generated module's spatial rover step with its generated model (held equal
        // to the interpreted one to 1e-12 by awr-robots' tests).
        let gen_rover = generated.and_then(|b| b.rover).map(|make| make());
        let kind = simulate_rover(robot, model, gen_rover.as_deref(), &req.scenario, &plants)?;
        return Ok(Outcome { model_kind, kind });
    }
    // The families: --family, else --scheme, else the robot's defaults.
    let mut families = Vec::new();
    for &f in &req.families {
        if !families.contains(&f) {
            families.push(f);
        }
    }
    if let Some(s) = &req.scheme {
        families.extend(s.iter().copied());
    }
    // A default family whose run the physical plant ends (the robot tips over) is left out
    // with a warning and the others still run; a family asked for by name fails the command.
    let defaulted = families.is_empty();
    let left_out: std::cell::RefCell<Vec<String>> = std::cell::RefCell::new(Vec::new());
    if families.is_empty() {
        families = awr_sim::default_families(&numeric);
        // The paper run (no robot named) is the paper's two schemes.
        if req.paper_run {
            families.retain(|f| matches!(f, Family::Scheme1 | Family::Scheme2));
        }
    }
    if families.is_empty() {
        let why: Vec<String> = Family::ALL
            .iter()
            .filter_map(|&f| numeric.applicability(f).err())
            .map(|why| why.to_string())
            .collect();
        return Err(RunError::input(
            &robot.file,
            "controller",
            format!(
                "no controller family applies to this robot:\n  {}",
                why.join("\n  ")
            ),
        ));
    }
    let mut sc = match req.scenario {
        ScenarioSource::File(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| RunError::input(&p.display().to_string(), "scenario", e))?;
            let sc = awr_sim::Scenario::parse(&p.to_string_lossy(), &text)?;
            for w in sc.warnings() {
                note(&format!("warning: {}: scenario: {w}", p.display()));
            }
            // A trajectory file's posture columns name posture joints of this robot.
            let st = numeric.structure();
            let posture: Vec<&str> = st.posture.iter().map(|&c| numeric.joint_name(c)).collect();
            sc.check_posture_joints(&posture)?;
            sc
        }
        ScenarioSource::Default => awr_sim::default_scenario(robot, &numeric, families[0])?,
    };
    for &(key, v) in &req.overrides {
        sc = key.apply(&sc, v).map_err(RunError::Usage)?;
    }
    let undrivable = awr_sim::undrivable_twists(robot, &numeric, &vec![0.0; numeric.dims().joints]);
    if undrivable > 0 {
        note(&format!(
            "warning: {}: the actuators cannot produce {undrivable} of the chassis motions the wheels allow (`awr analyze` names them under \"drivable motions\"): a path that needs them is not followed",
            robot.file
        ));
    }
    if let Some(f) = req.feedback {
        sc.feedback = f;
    }
    if let Some(ff) = req.steering_feedforward {
        sc.gains.steering_feedforward = ff;
    }
    let plant_robot = sc.plant_robot(robot);
    let plant_numeric = awr_kin::NumericModel::new(&plant_robot);
    let plant: &dyn ConstraintSystem = if sc.wheel_radius_error == 0.0 {
        model
    } else {
        &plant_numeric
    };
    let geometry = awr_sim::Geometry::new(robot);
    let sweeps = req
        .sweeps
        .iter()
        .map(|s| Sweep::parse(s).map_err(|e| RunError::Usage(format!("--sweep {e}"))))
        .collect::<Result<Vec<_>, _>>()?;
    // One set of files per key: a key given twice would overwrite its first sweep's.
    for (i, sw) in sweeps.iter().enumerate() {
        if sweeps[..i].iter().any(|o| o.key == sw.key) {
            return Err(RunError::Usage(format!(
                "--sweep: `{}` is swept twice; give all its values in one --sweep {}=V1,V2,…",
                sw.key.name(),
                sw.key.name()
            )));
        }
    }
    let plants = req.plants.clone().unwrap_or_else(|| vec![sc.plant]);
    let targets = &req.targets;
    // The indices Scheme II follows (`follow:`) are functions of the posture joints.
    let kinematics = awr_plan::Kinematics::new(robot);
    if sc.follow.any() && kinematics.is_none() {
        return Err(RunError::input(
            &robot.file,
            "follow",
            "the scenario's follow: weights indices of the posture joints, and the robot has none (name them with --posture JOINT, or posture_joints in an overlay)",
        ));
    }
    // Every family on one plant, under the scenario `sc`.
    let run_on = |sc: &awr_sim::Scenario,
                  choice: PlantChoice|
     -> Result<Vec<awr_sim::Run>, RunError> {
        let mut physical = match choice {
            PlantChoice::Kinematic => None,
            PlantChoice::Rapier => Some(awr_physics::RapierPlant::new(
                &plant_robot,
                &awr_physics::PhysicsOptions::from_scenario(sc),
            )?),
        };
        let mut runs = Vec::new();
        for &f in &families {
            // Scheme II follows the scenario's weighted indices (`follow:`) as well.
            let follow = (f == Family::Scheme2 && sc.follow.any())
                .then(|| {
                    kinematics.as_ref().map(|k| {
                        awr_plan::follow::ScenarioFollow::new(
                            sc,
                            awr_plan::Follower {
                                follow: sc.follow,
                                kinematics: k,
                                model,
                            },
                        )
                    })
                })
                .flatten();
            let custom = follow.as_ref().map(|r| r as &dyn awr_sim::Reference);
            let result = match physical.as_mut() {
                None => awr_sim::simulate_with(
                    &mut awr_sim::KinematicPlant::new(plant, sc),
                    plant,
                    model,
                    controller,
                    &geometry,
                    sc,
                    f,
                    custom,
                ),
                Some(p) => {
                    awr_sim::simulate_with(p, plant, model, controller, &geometry, sc, f, custom)
                }
            };
            if let (true, Some(_), Err(awr_sim::SimError::Plant(why))) =
                (defaulted && families.len() > 1, physical.as_ref(), &result)
            {
                left_out.borrow_mut().push(format!(
                    "warning: {}: {} ({} plant) does not track and is left out: the plant failed: {why}",
                    robot.file,
                    f.name(),
                    choice.key()
                ));
                // The next run's reset rebuilds the plant's world.
                continue;
            }
            let run = result.map_err(|e| {
                // A family that does not apply: the derivation's check says why.
                let why = match e {
                    awr_sim::SimError::Control(awr_core::ControlError::NotApplicable(f)) => numeric
                        .applicability(f)
                        .err()
                        .map_or_else(|| e.to_string(), |why| why.to_string()),
                    e => e.to_string(),
                };
                RunError::input(&robot.file, "controller", why)
            })?;
            runs.push(run);
        }
        let efforts = physical.as_ref().map_or(&[][..], |p| p.efforts());
        awr_sim::verdict::judge_all(&mut runs, sc.transient, targets, efforts);
        Ok(runs)
    };
    if !sweeps.is_empty() {
        if req.plants.as_deref() == Some(&[PlantChoice::Kinematic][..]) {
            return Err(RunError::Usage(
                "--sweep varies the rapier plant's physics settings: it cannot run with --plant kinematic".into(),
            ));
        }
        // Every value is checked before anything runs.
        let swedish = robot
            .wheels
            .iter()
            .any(|w| w.kind != awr_model::WheelKind::Conventional);
        let mut scenarios = Vec::new();
        for sw in &sweeps {
            use awr_sim::sweep::SweepKey;
            if swedish
                && matches!(
                    sw.key,
                    SweepKey::Substeps | SweepKey::SolverIterations | SweepKey::PgsIterations
                )
            {
                note(&format!(
                    "warning: --sweep {}: {} has Swedish wheels, for which the rapier plant runs at least {} substeps and {} solver iterations of one Gauss–Seidel sweep: values below those change nothing",
                    sw.key.name(),
                    robot.file,
                    awr_physics::SWEDISH_SUBSTEPS,
                    awr_physics::SWEDISH_SOLVER_ITERATIONS
                ));
            }
            let mut per = Vec::new();
            for &v in &sw.values {
                per.push(
                    sw.key
                        .apply(&sc, v)
                        .map_err(|e| RunError::Usage(format!("--sweep {e}")))?,
                );
            }
            scenarios.push(per);
        }
        let reference = run_on(&sc, PlantChoice::Kinematic)?;
        // The paper run's targets, drawn for the paper scenario on a robot with posture
        // joints (the ROAMeR's).
        let draws_targets = !numeric.structure().posture.is_empty() && sc.name == "paper-circle";
        let mut out = Vec::new();
        for (sw, per) in sweeps.into_iter().zip(&scenarios) {
            let mut points = Vec::new();
            for (&v, scv) in sw.values.iter().zip(per) {
                for run in run_on(scv, PlantChoice::Rapier)? {
                    let m = run.summary(sc.transient);
                    note(&format!(
                        "sweep {}: {}: path RMS {:.4} mm, slip max {:.3e} m/s",
                        sw.key.setting(v),
                        run.family.name(),
                        m.path_rms_m * 1e3,
                        m.slip_max_after_transient
                    ));
                    points.push(SweepPoint {
                        value: Some(v),
                        plant: run.plant,
                        family: run.family,
                        summary: m,
                    });
                }
            }
            for run in &reference {
                points.push(SweepPoint {
                    value: None,
                    plant: run.plant,
                    family: run.family,
                    summary: run.summary(sc.transient),
                });
            }
            out.push((sw, points));
        }
        return Ok(Outcome {
            model_kind,
            kind: OutcomeKind::Sweeps {
                scenario: sc,
                sweeps: out,
                draws_targets,
            },
        });
    }
    if plants.contains(&PlantChoice::Rapier) {
        for w in awr_physics::physical_warnings(&plant_robot) {
            note(&format!("warning: {}: {w}", robot.file));
        }
    }
    let mut runs = Vec::new();
    for &choice in &plants {
        runs.extend(run_on(&sc, choice)?);
        for w in left_out.borrow_mut().drain(..) {
            note(&w);
        }
    }
    // A comparison compares the families every plant ran.
    let on_every_plant = |f: Family| {
        plants
            .iter()
            .all(|&p| runs.iter().any(|r| r.family == f && r.plant == p))
    };
    let partial: Vec<Family> = families
        .iter()
        .copied()
        .filter(|&f| !on_every_plant(f))
        .collect();
    if plants.len() > 1 {
        for f in &partial {
            note(&format!(
                "warning: {}: {} is left out of the comparison: it did not run on every plant",
                robot.file,
                f.name()
            ));
        }
        runs.retain(|r| !partial.contains(&r.family));
    }
    if runs.is_empty() {
        return Err(RunError::input(
            &robot.file,
            "controller",
            "no family ran to the end on every plant (see the warnings above)",
        ));
    }
    Ok(Outcome {
        model_kind,
        kind: OutcomeKind::Planar {
            scenario: sc,
            plants,
            runs,
            geometry,
        },
    })
}

/// The rover loop of a spatial robot: the rough-ground scenario (default
/// `scenarios/rover-terrain.yaml`), the naive and the spatial controller, on each plant
/// (the kinematic rover plant, rapier with the terrain a heightfield).
fn simulate_rover<'a>(
    robot: &Robot,
    sys: &dyn ConstraintSystem,
    spatial: Option<&dyn awr_core::rover::SpatialRover>,
    scenario: &ScenarioSource<'_>,
    plants: &[PlantChoice],
) -> Result<OutcomeKind<'a>, RunError> {
    use awr_sim::rover::{
        KinematicRover, RoverController, RoverPlant, simulate_rover_on, simulate_rover_with,
    };
    let sc = match scenario {
        ScenarioSource::File(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| RunError::input(&p.display().to_string(), "scenario", e))?;
            RoverScenario::parse(&p.to_string_lossy(), &text)?
        }
        ScenarioSource::Default => RoverScenario::shipped(),
    };
    let mut out = Vec::new();
    for &kind in plants {
        let mut runs = Vec::new();
        for c in [RoverController::Naive, RoverController::Spatial] {
            let mut plant: Box<dyn RoverPlant> = if kind == PlantChoice::Rapier {
                Box::new(awr_physics::rover::RapierRover::new(
                    robot,
                    &awr_physics::PhysicsOptions::default(),
                    &sc,
                )?)
            } else {
                Box::new(KinematicRover::new(robot, sys, &sc))
            };
            let run = match spatial {
                Some(step) => simulate_rover_with(robot, sys, &sc, c, plant.as_mut(), step),
                None => simulate_rover_on(robot, sys, &sc, c, plant.as_mut()),
            }
            .map_err(|e| RunError::input(&robot.file, "simulate", e))?;
            runs.push(run);
        }
        out.push((kind, runs));
    }
    Ok(OutcomeKind::Rover {
        scenario: sc,
        plants: out,
    })
}
