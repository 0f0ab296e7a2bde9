//! Skid-steer: the ICR calibration recovers the parameters of a plant that has them (a
//! test plant whose chassis moves exactly as Mandow's ICR model says, and the kinematic
//! plant, whose least-squares turning is such a model in closed form), and the inverse
//! family with the ICR model tracks that plant where the minimum-slip rates do not.

use awr_control::{IcrModel, SkidSteer};
use awr_core::{ConstraintSystem, Family};
use awr_kin::NumericModel;
use awr_sim::skid::{RESIDUAL_LIMIT, SkidModel, SkidSteerSection, calibrate};
use awr_sim::{
    ActuatorModel, Geometry, Measurement, Plant, PlantChoice, PlantState, Scenario, SimError,
    StageLaw, simulate_on,
};
use std::path::Path;

fn husky() -> awr_model::Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf");
    let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
    awr_model::load(&path, &o).unwrap()
}

fn skid4() -> awr_model::Robot {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/analyze/skid4.yaml");
    awr_model::load(&path, &Default::default()).unwrap()
}

/// A plant whose chassis moves exactly as an ICR model says for the treads' speeds (ideal
/// drives: the joint rates are the drive input); with `bend` > 0 its yaw rate is the
/// model's `ω` times `1 + bend |ω|`, which no ICR model describes.
struct IcrPlant<'a> {
    treads: SkidSteer,
    truth: IcrModel,
    bend: f64,
    s: PlantState,
    _sys: &'a dyn ConstraintSystem,
}

impl<'a> IcrPlant<'a> {
    fn new(sys: &'a dyn ConstraintSystem, truth: IcrModel) -> Self {
        let n = sys.dims().joints;
        IcrPlant {
            treads: SkidSteer::of(sys, &vec![0.0; n]).unwrap().unwrap(),
            truth,
            bend: 0.0,
            s: PlantState {
                pose: [0.0; 3],
                q: vec![0.0; n],
                v: vec![0.0; n],
            },
            _sys: sys,
        }
    }
}

impl Plant for IcrPlant<'_> {
    fn kind(&self) -> PlantChoice {
        PlantChoice::Kinematic
    }
    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError> {
        self.s.pose = pose;
        self.s.q.copy_from_slice(q);
        self.s.v.fill(0.0);
        Ok(())
    }
    fn state(&self) -> &PlantState {
        &self.s
    }
    fn measure(&mut self, _cmd: &[f64]) -> Result<Measurement, SimError> {
        Ok(Measurement {
            rates: self.s.v.clone(),
            ..Measurement::default()
        })
    }
    fn advance(
        &mut self,
        _t: f64,
        dt: f64,
        u: &[f64],
        _law: &mut StageLaw<'_>,
    ) -> Result<(), SimError> {
        self.s.v.copy_from_slice(u);
        let [vl, vr] = self.treads.treads(u);
        let [vx, vy, w] = self.truth.twist(vl, vr);
        let w = w * (1.0 + self.bend * w.abs());
        // The exact motion of a constant body twist over dt.
        let psi = self.s.pose[2];
        let th = w * dt;
        let (a, b) = if th.abs() < 1e-9 {
            (dt, 0.5 * w * dt * dt)
        } else {
            (th.sin() / w, (1.0 - th.cos()) / w)
        };
        let (bx, by) = (a * vx - b * vy, b * vx + a * vy);
        let (s, c) = psi.sin_cos();
        self.s.pose[0] += c * bx - s * by;
        self.s.pose[1] += s * bx + c * by;
        self.s.pose[2] += th;
        for (q, v) in self.s.q.iter_mut().zip(u) {
            *q += v * dt;
        }
        Ok(())
    }
}

const TRUTH: IcrModel = IcrModel {
    y_l: 0.55,
    y_r: -0.43,
    x_v: -0.09,
};

fn scenario(robot: &awr_model::Robot, sys: &NumericModel) -> Scenario {
    let mut sc = awr_sim::default_scenario(robot, sys, Family::Inverse).unwrap();
    sc.actuator.model = ActuatorModel::Ideal;
    sc
}

#[test]
fn calibration_recovers_the_icr_of_a_plant_that_has_one() {
    let robot = husky();
    let sys = NumericModel::new(&robot);
    let sc = scenario(&robot, &sys);
    let mut plant = IcrPlant::new(&sys, TRUTH);
    let treads = SkidSteer::of(&sys, &[0.0; 4]).unwrap().unwrap();
    let c = calibrate(&mut plant, &sys, &treads, &sc).unwrap();
    for (got, want) in [
        (c.model.y_l, TRUTH.y_l),
        (c.model.y_r, TRUTH.y_r),
        (c.model.x_v, TRUTH.x_v),
    ] {
        assert!((got - want).abs() < 1e-6, "{:?} vs {TRUTH:?}", c.model);
    }
    assert!(c.residual_rms < 1e-6, "{}", c.residual_rms);
    assert_eq!(c.observations.len(), 8);
}

/// The kinematic plant moves the chassis by least squares on the rolling constraints:
/// for four wheels at `(±a, ±b)` and equal speeds per side, `v_y = 0` and
/// `ω = (V_r − V_l) b / (2 (a² + b²))`, an ICR model with `y_l = −y_r = (a² + b²)/b`,
/// `x_v = 0`.
#[test]
fn calibration_on_the_kinematic_plant_gives_its_least_squares_turning() {
    let robot = skid4();
    let sys = NumericModel::new(&robot);
    let sc = awr_sim::default_scenario(&robot, &sys, Family::Inverse).unwrap();
    let mut plant = awr_sim::KinematicPlant::new(&sys, &sc);
    let treads = SkidSteer::of(&sys, &[0.0; 4]).unwrap().unwrap();
    let geometric = treads.geometric();
    assert!((geometric.y_l - 0.2).abs() < 1e-12 && (geometric.y_r + 0.2).abs() < 1e-12);
    let c = calibrate(&mut plant, &sys, &treads, &sc).unwrap();
    let y0 = (0.25f64.powi(2) + 0.2f64.powi(2)) / 0.2;
    assert!(
        (c.model.y_l - y0).abs() < 1e-4 && (c.model.y_r + y0).abs() < 1e-4,
        "{:?}, want ±{y0}",
        c.model
    );
    assert!(c.model.x_v.abs() < 1e-6, "{:?}", c.model);
}

/// Heading error sign changes after the transient: a tracking run that settles has none
/// or a few; one that limit-cycles many.
fn heading_sign_changes(run: &awr_sim::Run, transient: f64) -> usize {
    let e: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.t >= transient)
        .map(|s| s.heading_error)
        .filter(|e| e.abs() > 1e-4)
        .collect();
    e.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

#[test]
fn the_icr_controller_tracks_a_plant_with_that_icr_and_minimum_slip_does_not() {
    let robot = husky();
    let sys = NumericModel::new(&robot);
    let c = awr_control::GenericController::new(&sys);
    let g = Geometry::new(&robot);
    let run = |section: SkidSteerSection| {
        let mut sc = scenario(&robot, &sys);
        sc.skid_steer = section;
        let mut plant = IcrPlant::new(&sys, TRUTH);
        let r = simulate_on(&mut plant, &sys, &sys, &c, &g, &sc, Family::Inverse).unwrap();
        let m = r.summary(sc.transient);
        (r, m, sc.transient)
    };
    // Calibrated (no parameters given): the run identifies them first.
    let (r, m, transient) = run(SkidSteerSection::default());
    let used = r.skid_steer.as_ref().expect("the ICR model ran");
    assert!(used.calibration.is_some());
    assert!(
        (used.model.x_v - TRUTH.x_v).abs() < 1e-6,
        "{:?}",
        used.model
    );
    // Tracked at the chassis' ICR line.
    let f = r.tracking.unwrap();
    assert!((f.point[0] - TRUTH.x_v).abs() < 1e-6, "{f:?}");
    assert!(m.path_rms_m < 1e-4, "ICR: path RMS {}", m.path_rms_m);
    assert!(
        m.heading_rms_rad < 1e-3,
        "ICR: heading RMS {}",
        m.heading_rms_rad
    );
    assert!(heading_sign_changes(&r, transient) <= 2);
    // The parameters given: the same run without the calibration.
    let (r2, m2, _) = run(SkidSteerSection {
        y_l: Some(TRUTH.y_l),
        y_r: Some(TRUTH.y_r),
        x_v: Some(TRUTH.x_v),
        ..Default::default()
    });
    assert!(r2.skid_steer.as_ref().unwrap().calibration.is_none());
    assert!((m2.path_rms_m - m.path_rms_m).abs() < 1e-6);
    // The inverse family's minimum-slip rates, tracked at the axles' centre, on the same
    // plant.
    let (r3, m3, _) = run(SkidSteerSection {
        model: SkidModel::MinimumSlip,
        ..Default::default()
    });
    assert!(r3.skid_steer.is_none());
    assert!(
        m3.path_rms_m > 20.0 * m.path_rms_m.max(1e-5),
        "minimum slip: path RMS {} (ICR {})",
        m3.path_rms_m,
        m.path_rms_m
    );
}

#[test]
fn a_calibration_that_does_not_fit_falls_back_to_minimum_slip_with_a_warning() {
    let robot = husky();
    let sys = NumericModel::new(&robot);
    let c = awr_control::GenericController::new(&sys);
    let g = Geometry::new(&robot);
    let run = |bend: f64, model: SkidModel| {
        let mut sc = scenario(&robot, &sys);
        sc.skid_steer.model = model;
        let mut plant = IcrPlant::new(&sys, TRUTH);
        plant.bend = bend;
        let r = simulate_on(&mut plant, &sys, &sys, &c, &g, &sc, Family::Inverse).unwrap();
        let m = r.summary(sc.transient);
        (r, m)
    };
    let (r, m) = run(3.0, SkidModel::Icr);
    let used = r.skid_steer.as_ref().expect("calibrated");
    let residual = used.calibration.as_ref().unwrap().residual_rms;
    assert!(residual > RESIDUAL_LIMIT, "residual {residual}");
    assert!(used.fell_back);
    // Tracked at the axles' centre with the minimum-slip rates: the run `model:
    // minimum_slip` asks for, on the same plant.
    assert!(r.tracking.unwrap().point[0].abs() < 1e-12);
    let (r2, m2) = run(3.0, SkidModel::MinimumSlip);
    assert!(r2.skid_steer.is_none());
    assert_eq!(m.path_rms_m, m2.path_rms_m);
    let w = used.warning("husky_robot", "rapier").expect("a warning");
    assert!(
        w.contains("husky_robot (rapier plant)")
            && w.contains(&format!("{residual:.2e}"))
            && w.contains("minimum-slip rates instead"),
        "{w}"
    );
    assert_eq!(used.summary_json()["model"], "minimum_slip");
    // A plant that turns as an ICR model: the model is used, no warning.
    let (r, _) = run(0.0, SkidModel::Icr);
    let used = r.skid_steer.as_ref().unwrap();
    assert!(!used.fell_back && used.warning("husky_robot", "rapier").is_none());
    assert_eq!(used.summary_json()["model"], "icr");
}

#[test]
fn a_robot_that_is_not_a_skid_steer_has_no_treads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for f in [
        "robots/diffdrive.urdf",
        "robots/tricycle.urdf",
        "robots/roamer.yaml",
    ] {
        let robot = awr_model::load(&root.join(f), &Default::default()).unwrap();
        let sys = NumericModel::new(&robot);
        let q = vec![0.0; sys.dims().joints];
        assert!(SkidSteer::of(&sys, &q).unwrap().is_none(), "{f}");
    }
}
