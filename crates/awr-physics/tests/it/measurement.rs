//! The measured rates and physical slip are the motion the engine's bodies made: over a short
//! closed-loop paper run (conventional wheels) and an open-loop mecanum drive (Swedish
//! wheels), each control step's reported joint rates equal the finite difference of the
//! joint values, and each wheel's slip the finite difference of the world position of the
//! wheel's material point that was at the contact at the step's start, computed here from
//! the wheel bodies' poses.
use awr_physics::{PhysicsOptions, RapierPlant};
use awr_sim::{Measurement, Plant, PlantState, SimError, StageLaw};

/// A plant that checks every step of the plant it wraps against finite differences.
struct Checked<'a> {
    p: &'a mut RapierPlant,
    /// Largest disagreement of the rates (rad/s) and the slip (m/s), and the largest slip.
    err: [f64; 3],
}

/// Wheel `i`'s material point at its contact, in its body's frame.
fn contact_local(p: &RapierPlant, i: usize) -> [f64; 3] {
    let (x, r) = p.wheel_body_pose(i);
    let c = p.wheel_contact_point(i);
    let d = [c[0] - x[0], c[1] - x[1], c[2] - x[2]];
    std::array::from_fn(|k| (0..3).map(|j| r[j][k] * d[j]).sum())
}

fn world(p: &RapierPlant, i: usize, l: [f64; 3]) -> [f64; 3] {
    let (x, r) = p.wheel_body_pose(i);
    std::array::from_fn(|j| x[j] + (0..3).map(|k| r[j][k] * l[k]).sum::<f64>())
}

impl Checked<'_> {
    fn step(&mut self, t: f64, dt: f64, u: &[f64], law: &mut StageLaw<'_>) -> Result<(), SimError> {
        let q0 = self.p.state().q.clone();
        let nw = self.p.wheel_slip_vectors().len();
        let local: Vec<[f64; 3]> = (0..nw).map(|i| contact_local(self.p, i)).collect();
        let x0: Vec<[f64; 3]> = (0..nw).map(|i| self.p.wheel_contact_point(i)).collect();
        self.p.advance(t, dt, u, law)?;
        let m = self.p.measure(&[])?;
        let rates: Vec<f64> = q0
            .iter()
            .zip(&self.p.state().q)
            .map(|(a, b)| (b - a) / dt)
            .collect();
        self.err[0] = self.err[0].max(awr_approx::max_abs_diff(&m.rates, &rates));
        let slip: Vec<f64> = (0..nw)
            .map(|i| {
                let x1 = world(self.p, i, local[i]);
                ((x1[0] - x0[i][0]) / dt).hypot((x1[1] - x0[i][1]) / dt)
            })
            .collect();
        self.err[1] = self.err[1].max(awr_approx::max_abs_diff(&m.wheel_slip, &slip));
        // The largest slip, failing on NaN as the differences do.
        self.err[2] = self.err[2].max(awr_approx::max_abs_diff(&m.wheel_slip, &vec![0.0; nw]));
        Ok(())
    }
}

impl Plant for Checked<'_> {
    fn kind(&self) -> awr_sim::PlantChoice {
        awr_sim::PlantChoice::Rapier
    }
    fn reset(&mut self, pose: [f64; 3], q: &[f64]) -> Result<(), SimError> {
        self.p.reset(pose, q)
    }
    fn state(&self) -> &PlantState {
        self.p.state()
    }
    fn measure(&mut self, cmd: &[f64]) -> Result<Measurement, SimError> {
        self.p.measure(cmd)
    }
    fn efforts(&self) -> &[f64] {
        self.p.efforts()
    }
    fn advance(
        &mut self,
        t: f64,
        dt: f64,
        u: &[f64],
        law: &mut StageLaw<'_>,
    ) -> Result<(), SimError> {
        self.step(t, dt, u, law)
    }
}

#[test]
fn measured_rates_and_slip_are_finite_differences_of_the_poses() {
    // Conventional wheels under the controller loop.
    let r = super::robot("robots/roamer.yaml");
    let sc = super::short_paper_scenario();
    let mut p = RapierPlant::new(&r, &PhysicsOptions::from_scenario(&sc)).unwrap();
    let mut c = Checked {
        p: &mut p,
        err: [0.0; 3],
    };
    let run = super::run_on(&mut c, &r, &sc, awr_core::Family::Scheme1);
    eprintln!(
        "ROAMeR: rate err {:.2e} rad/s, slip err {:.2e} m/s, slip max {:.3} m/s",
        c.err[0], c.err[1], c.err[2]
    );
    assert!(c.err[0] < 1e-9 && c.err[1] < 1e-9, "{:?}", c.err);
    // The run's reported slip is the per-wheel slip (the wheels slide while the casters swing
    // round at the start), so the comparison is not of zeros.
    assert!(c.err[2] > 0.1, "slip max {}", c.err[2]);
    assert!(run.samples.iter().any(|s| s.slip > 0.1));

    // Swedish wheels, driven sideways open loop: the sphere's rate from its rotation relative
    // to its carrier; the slip of the roller's point below the sphere's centre.
    let r = super::robot("robots/mecanum.yaml");
    let mut p = RapierPlant::new(&r, &PhysicsOptions::default()).unwrap();
    let n = p.state().q.len();
    let mut u = vec![0.0; n];
    for (w, s) in ["wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"]
        .iter()
        .zip([1.0, -1.0, -1.0, 1.0])
    {
        u[super::column(&r, w)] = 6.0 * s;
    }
    let mut c = Checked {
        p: &mut p,
        err: [0.0; 3],
    };
    let mut law = |_: &PlantState, _: f64| -> Result<Vec<f64>, SimError> { Ok(vec![0.0; n]) };
    for k in 0..60 {
        c.step(k as f64 * 1e-3, 1e-3, &u, &mut law).unwrap();
    }
    eprintln!(
        "mecanum: rate err {:.2e} rad/s, slip err {:.2e} m/s, slip max {:.3} m/s",
        c.err[0], c.err[1], c.err[2]
    );
    assert!(c.err[0] < 1e-9 && c.err[1] < 1e-9, "{:?}", c.err);
}
