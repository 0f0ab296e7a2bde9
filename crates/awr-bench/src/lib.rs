//! awr-bench: awr measured side by side with what a user would otherwise write.
//!
//! - [`floor`]: the hand-written ROAMeR (closed form, six `sincos`), and closed-form control
//!   steps — the physical floor;
//! - [`generic`]: a straightforward nalgebra implementation for any robot (4×4 transforms,
//!   6×6 adjoints, Cholesky);
//! - [`baked`]: the ROAMeR generated with its parameters baked in (awr-build's
//!   `bake_params`), beside awr-robots' `Params` version;
//! - [`drive`]: a generated step bare and inside the drive layer with every limit on;
//! - [`own`]: `awr bench ROBOT`, a user's own robot: interpreted, generated (when it is a
//!   built-in robot) and floor (where one exists);
//! - [`run`]: the short measurement `awr bench` prints (medians of batches; inputs vary per
//!   call), with every implementation checked against the others before it is timed;
//!   [`report`] its text. The `awr` CLI links this crate, so `awr bench` always measures
//!   the code it was built with.
//!
//! The divan benches (`cargo bench -p awr-bench`) cover the same rows and the sweeps.
#![warn(missing_docs)]

pub mod drive;
pub mod floor;
pub mod generic;
pub mod own;
pub mod steps;

/// The ROAMeR generated from `robots/roamer.yaml` with baked parameters.
#[allow(missing_docs)]
pub mod baked {
    include!(concat!(env!("OUT_DIR"), "/roamer_yaml.rs"));
}

use awr_core::{Family, StepInput};
/// The same with vectorized sines and cosines (`--sincos simd`).
#[allow(missing_docs)]
pub mod baked_simd {
    include!(concat!(env!("OUT_DIR"), "/simd/roamer_yaml.rs"));
}

use std::hint::black_box;
use std::time::{Duration, Instant};

/// The workspace's `robots/` directory (the benches read the description files).
pub const ROBOTS_DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots");

/// Deterministic inputs: `n` configurations of `dim` values in [−1.1, 1.1) rad — inside
/// every built-in robot's position limits (the four-legged base's hips ±1.2 rad), so the
/// steps timed and checked are the plain laws, not the limit handling
/// (`awr_core::kernels::keep_within_limits`).
pub fn inputs(n: usize, dim: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed.max(1);
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        ((s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * 1.1
    };
    (0..n).map(|_| (0..dim).map(|_| next()).collect()).collect()
}

/// Median time per call (ns) of `f(i)`, `i` counting calls: batches of about `batch`
/// wall time each, `batches` of them.
pub fn median_ns(batches: usize, batch: Duration, f: &mut dyn FnMut(usize)) -> f64 {
    let mut n = 1usize;
    loop {
        let t = Instant::now();
        for i in 0..n {
            f(i);
        }
        if t.elapsed() >= batch || n >= 1 << 26 {
            break;
        }
        n *= 2;
    }
    let mut per: Vec<f64> = (0..batches)
        .map(|b| {
            let t = Instant::now();
            for i in 0..n {
                f(b * n + i);
            }
            t.elapsed().as_nanos() as f64 / n as f64
        })
        .collect();
    per.sort_by(f64::total_cmp);
    per[per.len() / 2]
}

/// Measurements of one built-in robot (ns per call unless named `_ms`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct RobotBench {
    /// Description file.
    pub robot: String,
    /// Generated `P`, `Q` through the runtime trait (`eval_into`); for the ROAMeR the
    /// direct, baked-parameter call.
    pub generated_pq_ns: f64,
    /// ROAMeR: the generated module with a `Params` struct (mounting angles at run time).
    pub generated_params_pq_ns: Option<f64>,
    /// ROAMeR: the hand-written floor.
    pub floor_pq_ns: Option<f64>,
    /// The interpreted path (`awr_kin::NumericModel`).
    pub interpreted_pq_ns: f64,
    /// The generic nalgebra implementation.
    pub generic_pq_ns: f64,
    /// Generated Scheme II step (constraints + control law), where it applies.
    pub generated_scheme2_ns: Option<f64>,
    /// ROAMeR: hand-written closed-form Scheme II step.
    pub floor_scheme2_ns: Option<f64>,
    /// Generic nalgebra Scheme II step (Cholesky of `QQᵀ`), where it applies.
    pub generic_scheme2_ns: Option<f64>,
    /// Generated Scheme I step, where it applies.
    pub generated_scheme1_ns: Option<f64>,
    /// ROAMeR: hand-written Scheme I step.
    pub floor_scheme1_ns: Option<f64>,
    /// File → formatted module text (load, derive, generate, format).
    pub derive_codegen_ms: f64,
    /// The same `P`, `Q` as `generated_pq_ns` (same call path) from the module generated
    /// with `--sincos simd`: every angle in one `awr_core::sin_cos_n` call.
    pub generated_simd_pq_ns: Option<f64>,
    /// `constraints_batch_lanes` of the `--sincos simd` module over 1024 configurations
    /// (structure of arrays: four configurations per lane vector in and out; one
    /// instruction-set dispatch per batch), per configuration.
    pub batch_pq_ns_per_config: Option<f64>,
    /// `constraints_batch` of the `--sincos simd` module over the same configurations
    /// (nalgebra's `(PMatrix, QMatrix)` pairs out: the lane results scattered), per
    /// configuration.
    pub batch_aos_pq_ns_per_config: Option<f64>,
    /// The same batch from the scalar module (one `constraints` per configuration), per
    /// configuration.
    pub batch_scalar_pq_ns_per_config: Option<f64>,
    /// Largest |difference| of the `P`, `Q` entries of the `--sincos simd` module against
    /// the scalar (libm) module over the benchmark's 1024 configurations.
    pub simd_max_abs_err: Option<f64>,
    /// ROAMeR: `scheme2_step_lanes` of the `--sincos simd` module (four configurations per
    /// call, one dispatch each) over the 1024 configurations, per configuration.
    pub lanes_scheme2_ns_per_config: Option<f64>,
    /// ROAMeR: `scheme1_step_lanes`, as `lanes_scheme2_ns_per_config`.
    pub lanes_scheme1_ns_per_config: Option<f64>,
}

impl RobotBench {
    /// Ratios the targets are stated in: (name, value, target, met).
    pub fn ratios(&self) -> Vec<(String, f64, f64, bool)> {
        let mut out = Vec::new();
        let mut push = |name: &str, v: Option<f64>, target: f64, at_most: bool| {
            if let Some(v) = v {
                out.push((
                    name.to_string(),
                    v,
                    target,
                    if at_most { v <= target } else { v >= target },
                ));
            }
        };
        push(
            "generated / floor P,Q",
            self.floor_pq_ns.map(|f| self.generated_pq_ns / f),
            1.15,
            true,
        );
        push(
            "generated / floor Scheme II",
            self.floor_scheme2_ns
                .zip(self.generated_scheme2_ns)
                .map(|(f, g)| g / f),
            1.2,
            true,
        );
        push(
            "generated / floor Scheme I",
            self.floor_scheme1_ns
                .zip(self.generated_scheme1_ns)
                .map(|(f, g)| g / f),
            1.2,
            true,
        );
        push(
            "generated SIMD / floor P,Q",
            self.floor_pq_ns
                .zip(self.generated_simd_pq_ns)
                .map(|(f, g)| g / f),
            0.5,
            true,
        );
        push(
            "generated batch / floor P,Q",
            self.floor_pq_ns
                .zip(self.batch_pq_ns_per_config)
                .map(|(f, g)| g / f),
            0.25,
            true,
        );
        push(
            "interpreted / generated P,Q",
            Some(self.interpreted_pq_ns / self.generated_pq_ns),
            20.0,
            false,
        );
        push(
            "generic / generated P,Q",
            Some(self.generic_pq_ns / self.generated_pq_ns),
            5.0,
            false,
        );
        out
    }
}

use awr_approx::max_abs_diff as max_diff;

/// Check the implementations agree on `inputs` (panics with the worst difference if not):
/// the benchmark only times code that computes the same numbers.
pub fn check_roamer(inputs: &[Vec<f64>]) {
    let params = awr_robots::roamer_yaml::Roamer::default();
    let baked = baked::Roamer::default();
    let robot = roamer_robot();
    let num = awr_kin::NumericModel::new(&robot);
    for x in inputs {
        let q: [f64; 9] = std::array::from_fn(|i| x[i]);
        let (pf, qf) = floor::pq(&q);
        for (name, (p, qm)) in [
            ("params", params.constraints(&q)),
            ("baked", baked.constraints(&q)),
        ] {
            assert!(
                max_diff(p.as_slice(), pf.as_slice()) < 1e-12
                    && max_diff(qm.as_slice(), qf.as_slice()) < 1e-12,
                "{name} vs floor"
            );
        }
        let (pn, qn) = num.matrices(&q, &[0.0; 3]).expect("a ROAMeR configuration");
        let (pg, qg) = generic::pq(&robot, &q);
        assert!(
            max_diff(pn.as_slice(), pf.as_slice()) < 1e-12
                && max_diff(qn.as_slice(), qf.as_slice()) < 1e-12,
            "interpreted vs floor"
        );
        assert!(
            max_diff(pg.as_slice(), pf.as_slice()) < 1e-12
                && max_diff(qg.as_slice(), qf.as_slice()) < 1e-12,
            "generic vs floor"
        );
        let xd = [x[0] * 0.3, x[1] * 0.2, x[2] * 0.1];
        let z: [f64; 9] = std::array::from_fn(|i| 0.01 * x[(i + 3) % 9]);
        let (g2, _) = baked.scheme2_step(&q, &xd, &z);
        let (f2, _) = floor::scheme2(&q, &xd, &z);
        assert!(
            max_diff(&g2, &f2) < 1e-9,
            "Scheme II generated vs floor: {}",
            max_diff(&g2, &f2)
        );
        let eta = [x[3] * 0.1, x[4] * 0.1, x[5] * 0.1];
        let (g1, _) = baked.scheme1_step(&q, &xd, &eta);
        let (f1, _) = floor::scheme1(&q, &xd, &eta);
        assert!(
            max_diff(&g1, &f1) < 1e-9,
            "Scheme I generated vs floor: {}",
            max_diff(&g1, &f1)
        );
    }
}

/// The ROAMeR's description (from `robots/roamer.yaml`).
pub fn roamer_robot() -> awr_model::Robot {
    let b = awr_robots::builtin("robots/roamer.yaml").expect("built in");
    awr_model::load_yaml_str(b.source, b.text).expect("the built-in ROAMeR loads")
}

/// Load a built-in robot's description as awr-build does (with a URDF's overlay).
pub fn load(source: &str) -> Option<awr_model::Robot> {
    let path = std::path::Path::new(ROBOTS_DIR).join(source.trim_start_matches("robots/"));
    let (options, _) = awr_model::LoadOptions::for_file(&path).ok()?;
    awr_model::load(&path, &options).ok()
}

/// File → formatted module text, in ms (median of `batches`).
pub fn derive_codegen_ms(path: &std::path::Path, batches: usize) -> f64 {
    let mut f = |_| {
        black_box(module_text(path));
    };
    median_ns(batches, Duration::from_millis(1), &mut f) / 1e6
}

/// File → formatted module text: awr-build's own pipeline (a URDF's overlay included).
pub fn module_text(path: &std::path::Path) -> String {
    awr_build::generate_text(path, "robots/bench", false).expect("a built-in robot generates")
}

fn generate(robot: &awr_model::Robot) -> String {
    let model = awr_kin::ConstraintModel::derive(robot).expect("derives");
    let opts = awr_codegen::Options::new("robots/bench");
    awr_codegen::generate(&model, &opts)
        .expect("generates")
        .text
}

/// YAML text → formatted module text.
pub fn module_text_str(yaml: &str) -> String {
    generate(&awr_model::load_yaml_str("robots/bench.yaml", yaml).expect("the sweep robot loads"))
}

const SWEEP_HEAD: &str = "name: sweep
parameters: { l0: 0.2, l1: 0.3, l2: 0.05, h: 0.1, r: 0.05 }
chassis:
  inertial: { mass: 7.0, com: [0, 0, 0], inertia: [0.11, 0, 0, 0.11, 0, 0.22] }
branches:
";

/// `n` identical ROAMeR legs (symmetric copies about the chassis z axis).
pub fn sweep_branches(n: usize) -> String {
    format!(
        "{SWEEP_HEAD}  - name: leg
    copies: {{ count: {n}, angle: theta0 }}
    joints:
      - {{ name: mount, type: fixed, dh: {{ alpha: 0, a: l0, d: 0, theta: theta0 }} }}
      - {{ name: hip, type: revolute, dh: {{ alpha: 0, a: l1, d: 0, theta: 0 }}, posture: true }}
      - {{ name: steer, type: continuous, dh: {{ alpha: pi/2, a: l2, d: -h, theta: 0 }} }}
      - {{ name: wheel, type: continuous, wheel: {{ radius: r }} }}
"
    )
}

/// Three legs of `k` revolute joints each (vertical axes), then the wheel.
pub fn sweep_chain(k: usize) -> String {
    let mut joints = String::from(
        "      - { name: mount, type: fixed, dh: { alpha: 0, a: l0, d: 0, theta: theta0 } }\n",
    );
    for j in 1..=k {
        let dh = if j == k {
            "{ alpha: pi/2, a: l2, d: -h, theta: 0 }"
        } else {
            "{ alpha: 0, a: 0.1, d: 0, theta: 0 }"
        };
        joints.push_str(&format!(
            "      - {{ name: j{j}, type: continuous, dh: {dh} }}\n"
        ));
    }
    joints.push_str("      - { name: wheel, type: continuous, wheel: { radius: r } }\n");
    format!(
        "{SWEEP_HEAD}  - name: leg\n    copies: {{ count: 3, angle: theta0 }}\n    joints:\n{joints}"
    )
}

/// Time `constraints_batch` of a generated module over `n` configurations (ns per
/// configuration), and the largest difference of its `P`, `Q` against `reference`'s.
macro_rules! batch_of {
    ($m:path, $robot:expr, $xs:expr, $time:expr, planar) => {{
        use $m as m;
        let r = $robot;
        let q: Vec<m::Joints> = $xs.iter().map(|x| std::array::from_fn(|k| x[k])).collect();
        let mut out = vec![(m::PMatrix::zeros(), m::QMatrix::zeros()); q.len()];
        let n = q.len() as f64;
        $time(&mut |_| {
            r.constraints_batch(black_box(&q), &mut out).unwrap();
            black_box(&out);
        }) / n
    }};
    ($m:path, $robot:expr, $xs:expr, $time:expr, spatial) => {{
        use $m as m;
        let r = $robot;
        let q: Vec<m::Joints> = $xs.iter().map(|x| std::array::from_fn(|k| x[k])).collect();
        let g = vec![[0.0; m::NUM_WHEELS]; q.len()];
        let mut out = vec![(m::PMatrix::zeros(), m::QMatrix::zeros()); q.len()];
        let n = q.len() as f64;
        $time(&mut |_| {
            r.constraints_batch(black_box(&q), &g, &mut out).unwrap();
            black_box(&out);
        }) / n
    }};
}

/// Time `constraints_batch_lanes` (structure of arrays, four configurations per lane
/// vector) of a `--sincos simd` module over `xs` (ns per configuration).
macro_rules! lanes_of {
    ($m:path, $robot:expr, $xs:expr, $time:expr, planar) => {{
        use $m as m;
        let r = $robot;
        let q: Vec<m::JointsLanes> = lanes_in($xs);
        let zero = awr_core::simd::F64x4::ZERO;
        let mut out = vec![(m::PLanes::from_element(zero), m::QLanes::from_element(zero)); q.len()];
        let n = (4 * q.len()) as f64;
        $time(&mut |_| {
            r.constraints_batch_lanes(black_box(&q), &mut out).unwrap();
            black_box(&out);
        }) / n
    }};
    ($m:path, $robot:expr, $xs:expr, $time:expr, spatial) => {{
        use $m as m;
        let r = $robot;
        let q: Vec<m::JointsLanes> = lanes_in($xs);
        let zero = awr_core::simd::F64x4::ZERO;
        let g = vec![[zero; m::NUM_WHEELS]; q.len()];
        let mut out = vec![(m::PLanes::from_element(zero), m::QLanes::from_element(zero)); q.len()];
        let n = (4 * q.len()) as f64;
        $time(&mut |_| {
            r.constraints_batch_lanes(black_box(&q), &g, &mut out)
                .unwrap();
            black_box(&out);
        }) / n
    }};
}

/// `xs` (whole groups of four) as lane vectors of `J` joints each.
fn lanes_in<const J: usize>(xs: &[Vec<f64>]) -> Vec<[awr_core::simd::F64x4; J]> {
    xs.chunks_exact(4)
        .map(|c| {
            std::array::from_fn(|j| awr_core::simd::F64x4([c[0][j], c[1][j], c[2][j], c[3][j]]))
        })
        .collect()
}

/// A timing harness: median ns per call of the closure it is given.
type Timer<'a> = dyn FnMut(&mut dyn FnMut(usize)) -> f64 + 'a;

/// Per configuration: `constraints_batch_lanes` and `constraints_batch` of the `--sincos
/// simd` module, and `constraints_batch` of the scalar module of a built-in robot (by
/// module name), over `xs`.
fn batch_ns(module: &str, xs: &[Vec<f64>], time: &mut Timer<'_>) -> Option<(f64, f64, f64)> {
    use awr_fixtures::simd as s;
    use awr_robots as r;
    Some(match module {
        "roamer_yaml" => (
            lanes_of!(
                crate::baked_simd,
                crate::baked_simd::Roamer::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                crate::baked_simd,
                crate::baked_simd::Roamer::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                crate::baked,
                crate::baked::Roamer::default(),
                xs,
                time,
                planar
            ),
        ),
        "roamer_urdf" => (
            lanes_of!(
                s::roamer_urdf,
                s::roamer_urdf::Roamer::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                s::roamer_urdf,
                s::roamer_urdf::Roamer::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                r::roamer_urdf,
                r::roamer_urdf::Roamer::default(),
                xs,
                time,
                planar
            ),
        ),
        "swerve_urdf" => (
            lanes_of!(
                s::swerve_urdf,
                s::swerve_urdf::Swerve::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                s::swerve_urdf,
                s::swerve_urdf::Swerve::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                r::swerve_urdf,
                r::swerve_urdf::Swerve::default(),
                xs,
                time,
                planar
            ),
        ),
        "swerve_yaml" => (
            lanes_of!(
                s::swerve_yaml,
                s::swerve_yaml::SwerveYaml::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                s::swerve_yaml,
                s::swerve_yaml::SwerveYaml::default(),
                xs,
                time,
                planar
            ),
            batch_of!(
                r::swerve_yaml,
                r::swerve_yaml::SwerveYaml::default(),
                xs,
                time,
                planar
            ),
        ),
        "rocker_bogie_urdf" => (
            lanes_of!(
                s::rocker_bogie_urdf,
                s::rocker_bogie_urdf::RockerBogie::default(),
                xs,
                time,
                spatial
            ),
            batch_of!(
                s::rocker_bogie_urdf,
                s::rocker_bogie_urdf::RockerBogie::default(),
                xs,
                time,
                spatial
            ),
            batch_of!(
                r::rocker_bogie_urdf,
                r::rocker_bogie_urdf::RockerBogie::default(),
                xs,
                time,
                spatial
            ),
        ),
        _ => return None,
    })
}

/// Largest |difference| of `P`, `Q` between two systems over `xs`.
fn max_err(
    a: &dyn awr_core::ConstraintSystem,
    b: &dyn awr_core::ConstraintSystem,
    xs: &[Vec<f64>],
) -> f64 {
    let d = a.dims();
    let gamma = vec![0.0; if a.planar() { 0 } else { d.wheels }];
    let (mut p1, mut q1) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
    let (mut p2, mut q2) = (p1.clone(), q1.clone());
    let mut worst: f64 = 0.0;
    for x in xs {
        a.eval_into(&x[..d.joints], &gamma, &mut p1, &mut q1)
            .expect("dims");
        b.eval_into(&x[..d.joints], &gamma, &mut p2, &mut q2)
            .expect("dims");
        worst = worst.max(max_diff(&p1, &p2)).max(max_diff(&q1, &q2));
    }
    worst
}

/// Measure every built-in robot. `quick`: fewer, shorter batches (the whole run stays under
/// about 30 s on a 2-core machine).
///
/// # Errors
/// When the workspace's `robots/` directory (where the benchmarks read the descriptions,
/// [`ROBOTS_DIR`]) is missing, or a built-in robot's description no longer loads there.
pub fn run(quick: bool) -> Result<Vec<RobotBench>, awr_model::Diagnostic> {
    let dir = std::path::Path::new(ROBOTS_DIR);
    if !dir.is_dir() {
        return Err(awr_model::Diagnostic::error(
            ROBOTS_DIR,
            None,
            "robots directory",
            "not found: the benchmarks read the workspace's robots/ from where awr was built",
        )
        .with_help("run `awr bench` from the awr checkout it was built in"));
    }
    let (batches, batch) = if quick {
        (9, Duration::from_millis(3))
    } else {
        (31, Duration::from_millis(10))
    };
    let mut out = Vec::new();
    for b in awr_robots::BUILTIN {
        let Some(robot) = load(b.source) else {
            return Err(awr_model::Diagnostic::error(
                b.source,
                None,
                "robot",
                "the built-in robot's description does not load from robots/",
            )
            .with_help("rebuild awr after changing robots/"));
        };
        let sys = (b.make)();
        let ctl = (b.controller)();
        let d = sys.dims();
        let xs = inputs(1024, d.joints.max(9), 0xbe9c);
        let gamma = vec![0.0; if sys.planar() { 0 } else { d.wheels }];
        let (mut p, mut qm) = (vec![0.0; d.rows * d.body], vec![0.0; d.rows * d.joints]);
        let roamer = b.source == "robots/roamer.yaml";
        let time = |f: &mut dyn FnMut(usize)| median_ns(batches, batch, f);
        let generated_pq_ns = if roamer {
            check_roamer(&xs[..64]);
            let m = baked::Roamer::default();
            time(&mut |i| {
                let q: &[f64; 9] = xs[i % 1024][..9].try_into().expect("9 joints");
                let r = m.constraints(black_box(q));
                black_box(&r);
            })
        } else {
            time(&mut |i| {
                sys.eval_into(
                    black_box(&xs[i % 1024][..d.joints]),
                    &gamma,
                    &mut p,
                    &mut qm,
                )
                .expect("dims");
                black_box(&p);
            })
        };
        let num = awr_kin::NumericModel::new(&robot);
        let g0 = vec![0.0; d.wheels];
        let interpreted_pq_ns = time(&mut |i| {
            let _ = black_box(num.matrices(black_box(&xs[i % 1024][..d.joints]), &g0));
        });
        let generic_pq_ns = time(&mut |i| {
            black_box(generic::pq(&robot, black_box(&xs[i % 1024][..d.joints])));
        });
        let xd = [0.3, -0.2, 0.1, 0.0, 0.0, 0.0];
        let zs = vec![0.01; d.joints];
        let mut rates = vec![0.0; d.joints];
        let np = sys.structure().posture.len();
        let eta = vec![0.05; np];
        let base = StepInput {
            q: &xs[0][..d.joints],
            gamma: &gamma,
            xdot: &xd[..d.body],
            eta_dot: &eta,
            z: &zs,
            k_steer: StepInput::K_STEER,
            xddot: &[],
        };
        let scheme2_applies = sys.structure().supports(Family::Scheme2);
        let scheme1_applies = sys.structure().supports(Family::Scheme1);
        let (generated_scheme2_ns, generated_scheme1_ns) = if roamer {
            let m = baked::Roamer::default();
            let xd3 = [0.3, -0.2, 0.1];
            let z9 = [0.01; 9];
            let e3 = [0.05; 3];
            (
                Some(time(&mut |i| {
                    let q: &[f64; 9] = xs[i % 1024][..9].try_into().expect("9 joints");
                    black_box(m.scheme2_step(black_box(q), &xd3, &z9));
                })),
                Some(time(&mut |i| {
                    let q: &[f64; 9] = xs[i % 1024][..9].try_into().expect("9 joints");
                    black_box(m.scheme1_step(black_box(q), &xd3, &e3));
                })),
            )
        } else {
            (
                scheme2_applies.then(|| {
                    time(&mut |i| {
                        let _ = black_box(ctl.step_into(
                            Family::Scheme2,
                            &StepInput {
                                q: &xs[i % 1024][..d.joints],
                                ..base
                            },
                            &mut rates,
                        ));
                    })
                }),
                scheme1_applies.then(|| {
                    time(&mut |i| {
                        let _ = black_box(ctl.step_into(
                            Family::Scheme1,
                            &StepInput {
                                q: &xs[i % 1024][..d.joints],
                                ..base
                            },
                            &mut rates,
                        ));
                    })
                }),
            )
        };
        let generic_scheme2_ns = scheme2_applies.then(|| {
            time(&mut |i| {
                black_box(generic::scheme2(
                    &robot,
                    &xs[i % 1024][..d.joints],
                    &xd[..d.body],
                    &zs,
                ));
            })
        });
        let (generated_params_pq_ns, floor_pq_ns, floor_scheme2_ns, floor_scheme1_ns) = if roamer {
            let m = awr_robots::roamer_yaml::Roamer::default();
            let q9 = |i: usize| -> [f64; 9] { std::array::from_fn(|k| xs[i % 1024][k]) };
            (
                Some(time(&mut |i| {
                    let r = m.constraints(black_box(&q9(i)));
                    black_box(&r);
                })),
                Some(time(&mut |i| {
                    let r = floor::pq(black_box(&q9(i)));
                    black_box(&r);
                })),
                Some(time(&mut |i| {
                    black_box(floor::scheme2(
                        black_box(&q9(i)),
                        &[0.3, -0.2, 0.1],
                        &[0.01; 9],
                    ));
                })),
                Some(time(&mut |i| {
                    black_box(floor::scheme1(
                        black_box(&q9(i)),
                        &[0.3, -0.2, 0.1],
                        &[0.05; 3],
                    ));
                })),
            )
        } else {
            (None, None, None, None)
        };
        let simd_sys = awr_fixtures::simd::ROBOTS
            .iter()
            .find(|(m, _)| *m == b.module)
            .map(|(_, make)| make());
        let (generated_simd_pq_ns, simd_max_abs_err) = if roamer {
            let m = baked_simd::Roamer::default();
            let scalar = baked::Roamer::default();
            (
                Some(time(&mut |i| {
                    let q: &[f64; 9] = xs[i % 1024][..9].try_into().expect("9 joints");
                    let r = m.constraints(black_box(q));
                    black_box(&r);
                })),
                Some(max_err(&m, &scalar, &xs)),
            )
        } else if let Some(s) = &simd_sys {
            (
                Some(time(&mut |i| {
                    s.eval_into(
                        black_box(&xs[i % 1024][..d.joints]),
                        &gamma,
                        &mut p,
                        &mut qm,
                    )
                    .expect("dims");
                    black_box(&p);
                })),
                Some(max_err(s.as_ref(), sys.as_ref(), &xs)),
            )
        } else {
            (None, None)
        };
        let batch = batch_ns(b.module, &xs, &mut |f| time(f));
        let (lanes_scheme2_ns_per_config, lanes_scheme1_ns_per_config) = if roamer {
            let m = baked_simd::Roamer::default();
            let ql: Vec<baked_simd::JointsLanes> = lanes_in(&xs);
            let xd4 = [0.3, -0.2, 0.1].map(awr_core::simd::F64x4::splat);
            let z4 = [awr_core::simd::F64x4::splat(0.01); 9];
            let e4 = [awr_core::simd::F64x4::splat(0.05); 3];
            (
                Some(
                    time(&mut |i| {
                        black_box(m.scheme2_step_lanes(black_box(&ql[i % ql.len()]), &xd4, &z4));
                    }) / 4.0,
                ),
                Some(
                    time(&mut |i| {
                        black_box(m.scheme1_step_lanes(black_box(&ql[i % ql.len()]), &xd4, &e4));
                    }) / 4.0,
                ),
            )
        } else {
            (None, None)
        };
        let path = std::path::Path::new(ROBOTS_DIR).join(b.source.trim_start_matches("robots/"));
        out.push(RobotBench {
            generated_simd_pq_ns,
            batch_pq_ns_per_config: batch.map(|b| b.0),
            batch_aos_pq_ns_per_config: batch.map(|b| b.1),
            batch_scalar_pq_ns_per_config: batch.map(|b| b.2),
            simd_max_abs_err,
            lanes_scheme2_ns_per_config,
            lanes_scheme1_ns_per_config,
            robot: b.source.to_string(),
            generated_pq_ns,
            generated_params_pq_ns,
            floor_pq_ns,
            interpreted_pq_ns,
            generic_pq_ns,
            generated_scheme2_ns,
            floor_scheme2_ns,
            generic_scheme2_ns,
            generated_scheme1_ns,
            floor_scheme1_ns,
            derive_codegen_ms: derive_codegen_ms(&path, if quick { 5 } else { 15 }),
        });
    }
    Ok(out)
}

/// What `awr bench` (and the `awr-bench` binary) prints: [`run`]'s rows as JSON (one
/// object per built-in robot), or its table followed by the control-step table.
///
/// # Errors
/// As [`run`]'s; a row that cannot be written as JSON.
pub fn report(quick: bool, json: bool) -> Result<String, awr_model::Diagnostic> {
    let rows = run(quick)?;
    if json {
        serde_json::to_string_pretty(&rows)
            .map(|j| j + "\n")
            .map_err(|e| awr_model::Diagnostic::error("awr bench", None, "JSON", &e.to_string()))
    } else {
        let steps = steps::run_steps(quick, &load);
        let drive = drive::run_drive(quick);
        Ok(table(&rows) + "\n" + &steps::steps_table(&steps) + "\n" + &drive::drive_table(&drive))
    }
}

/// The `awr bench` table.
pub fn table(rows: &[RobotBench]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let f = |v: Option<f64>| {
        v.map_or("—".to_string(), |x| {
            if x >= 100.0 {
                format!("{x:.0}")
            } else {
                format!("{x:.1}")
            }
        })
    };
    let _ = writeln!(
        s,
        "{:<26} {:>9} {:>9} {:>11} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "ns per call",
        "gen P,Q",
        "floor",
        "interpreted",
        "generic",
        "gen S-II",
        "floor",
        "gen S-I",
        "floor"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:<26} {:>9} {:>9} {:>11} {:>9} {:>9} {:>9} {:>9} {:>9}",
            r.robot,
            f(Some(r.generated_pq_ns)),
            f(r.floor_pq_ns),
            f(Some(r.interpreted_pq_ns)),
            f(Some(r.generic_pq_ns)),
            f(r.generated_scheme2_ns),
            f(r.floor_scheme2_ns),
            f(r.generated_scheme1_ns),
            f(r.floor_scheme1_ns)
        );
    }
    let _ = writeln!(
        s,
        "\n{:<26} {:>9} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
        "ns (batch/lanes: per conf.)",
        "SIMD P,Q",
        "batch lanes",
        "batch pairs",
        "batch scalar",
        "SIMD max err",
        "S-II lanes",
        "S-I lanes"
    );
    for r in rows {
        let _ = writeln!(
            s,
            "{:<26} {:>9} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}",
            r.robot,
            f(r.generated_simd_pq_ns),
            f(r.batch_pq_ns_per_config),
            f(r.batch_aos_pq_ns_per_config),
            f(r.batch_scalar_pq_ns_per_config),
            r.simd_max_abs_err
                .map_or("—".to_string(), |e| format!("{e:.1e}")),
            f(r.lanes_scheme2_ns_per_config),
            f(r.lanes_scheme1_ns_per_config),
        );
    }
    let _ = writeln!(s, "\nfile → module text (load, derive, generate, format):");
    for r in rows {
        let _ = writeln!(s, "  {:<26} {:.2} ms", r.robot, r.derive_codegen_ms);
    }
    let _ = writeln!(s, "\nratios (target):");
    for r in rows {
        for (name, v, t, ok) in r.ratios() {
            let _ = writeln!(
                s,
                "  {:<26} {name:<30} {v:>7.2}  ({}{t})  {}",
                r.robot,
                if name.starts_with("generated") {
                    "≤ "
                } else {
                    "≥ "
                },
                if ok { "met" } else { "MISSED" }
            );
        }
    }
    s
}

#[cfg(test)]
mod tests {
    /// Every implementation computes the same `P`, `Q` and steps (what the benches time).
    #[test]
    fn implementations_agree() {
        super::check_roamer(&super::inputs(200, 9, 7));
    }

    /// The generic nalgebra implementation matches the interpreted model on every built-in
    /// robot (planar and spatial), so its timings are of the same computation.
    #[test]
    fn generic_matches_interpreted_on_every_robot() {
        for b in awr_robots::BUILTIN {
            let robot = super::load(b.source).expect("loads");
            let num = awr_kin::NumericModel::new(&robot);
            let n = awr_kin::Layout::new(&robot).joints.len();
            for x in super::inputs(20, n, 11) {
                let (pn, qn) = num
                    .matrices(&x, &vec![0.0; robot.wheels.len()])
                    .expect("inputs of the layout's length");
                let (pg, qg) = super::generic::pq(&robot, &x);
                let d = super::max_diff(pn.as_slice(), pg.as_slice())
                    .max(super::max_diff(qn.as_slice(), qg.as_slice()));
                assert!(d < 1e-12, "{}: {d}", b.source);
            }
        }
    }

    #[test]
    fn sweep_robots_generate() {
        for n in [1, 5] {
            assert!(super::module_text_str(&super::sweep_branches(n)).contains("pub struct"));
        }
        for k in [1, 4] {
            assert!(super::module_text_str(&super::sweep_chain(k)).contains("pub struct"));
        }
    }
}
