//! The rolling constraints, proven: the ROAMeR against the closed form of docs/conventions.md, every robot
//! against finite differences of forward kinematics (no twists involved), the symbolic model
//! against the numeric path, URDF against YAML, and snapshots of `derive` and `constraints`.

use crate::common::awr;
use awr_kin::{ConstraintModel, NumericModel};
use awr_model::{Frame, JointKind, LoadOptions, Robot, load};
use nalgebra::DMatrix;
use std::path::Path;

/// Load a robot, with `<file>.overlay.yaml` beside it if there is one (as awr-build does).
fn robot(path: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    let (options, _) = LoadOptions::for_file(&path).unwrap();
    load(&path, &options).unwrap_or_else(|e| panic!("{e}"))
}

/// Small deterministic generator (no dependency on test order).
/// The tests' seeded generator (fastrand's wyrand: the same values on every run).
struct Rng(fastrand::Rng);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(fastrand::Rng::with_seed(seed))
    }
    /// Uniform in `[a, b)`.
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.0.f64()
    }
}

fn random_config(robot: &Robot, rng: &mut Rng) -> (Vec<f64>, Vec<f64>) {
    let q = robot
        .assembled_joints()
        .iter()
        .map(|&j| {
            if robot.joints[j].kind == JointKind::Prismatic {
                rng.range(-0.1, 0.1)
            } else {
                rng.range(-3.1, 3.1)
            }
        })
        .collect();
    let g = (0..robot.wheels.len())
        .map(|_| rng.range(-0.6, 0.6))
        .collect();
    (q, g)
}

fn max_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    awr_approx::max_abs_diff_matrix(a, b)
}

const ROBOTS: &[&str] = &[
    "robots/roamer.yaml",
    "robots/mecanum.yaml",
    "robots/roamer.urdf",
    "robots/diffdrive.urdf",
    "robots/tricycle.urdf",
    "robots/swerve.urdf",
    "robots/swerve.yaml",
    "robots/rocker_bogie.urdf",
    "tests/fixtures/good/rocker.yaml",
    "tests/fixtures/good/tricopy.yaml",
    "tests/fixtures/real-urdf/turtlebot3_burger_diffdrive.urdf",
    "tests/fixtures/real-urdf/husky_skidsteer_pybullet.urdf",
    "tests/fixtures/real-urdf/racecar_ackermann_pybullet.urdf",
    "tests/fixtures/real-urdf/curio_sawppy_rocker_bogie.urdf",
    "tests/fixtures/real-urdf/pr2_powered_casters.urdf",
    "tests/fixtures/real-urdf/neobotix_mpo700_steered_modules.urdf",
];

#[test]
fn roamer_matches_the_closed_form_of_spec() {
    let (l0, l1, l2, r) = (0.2, 0.3, 0.05, 0.05);
    for file in ["robots/roamer.yaml", "robots/roamer.urdf"] {
        let rb = robot(file);
        let num = NumericModel::new(&rb);
        let sym = ConstraintModel::derive(&rb).unwrap();
        assert_eq!(
            num.layout.joint_names,
            [
                "hip_1", "steer_1", "wheel_1", "hip_2", "steer_2", "wheel_2", "hip_3", "steer_3",
                "wheel_3"
            ]
        );
        let mut rng = Rng::new(0x5eed_1234);
        for _ in 0..200 {
            let (q, g) = random_config(&rb, &mut rng);
            let mut p = DMatrix::zeros(6, 3);
            let mut qm = DMatrix::zeros(6, 9);
            for i in 0..3 {
                let t0 = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
                let (t1, t2) = (q[3 * i], q[3 * i + 1]);
                let (c012, s012) = ((t0 + t1 + t2).cos(), (t0 + t1 + t2).sin());
                p[(2 * i, 0)] = c012;
                p[(2 * i, 1)] = s012;
                p[(2 * i, 2)] = l0 * (t1 + t2).sin() + l1 * t2.sin();
                p[(2 * i + 1, 0)] = -s012;
                p[(2 * i + 1, 1)] = c012;
                p[(2 * i + 1, 2)] = l0 * (t1 + t2).cos() + l1 * t2.cos() + l2;
                qm[(2 * i, 3 * i)] = -l1 * t2.sin();
                qm[(2 * i, 3 * i + 2)] = -r;
                qm[(2 * i + 1, 3 * i)] = -l1 * t2.cos() - l2;
                qm[(2 * i + 1, 3 * i + 1)] = -l2;
            }
            let (pn, qn) = num.matrices(&q, &g).unwrap();
            let (ps, qs) = sym.eval(&q, &g).unwrap();
            for (name, got, want) in [
                ("P numeric", &pn, &p),
                ("Q numeric", &qn, &qm),
                ("P symbolic", &ps, &p),
                ("Q symbolic", &qs, &qm),
            ] {
                assert!(
                    max_diff(got, want) < 1e-12,
                    "{file} {name} at q = {q:?}: {}",
                    max_diff(got, want)
                );
            }
        }
    }
}

/// `P`, `Q` from finite differences of forward kinematics (awr-model's frames, no twists):
/// the velocity of the wheel's material point at the contact, projected on the contact axes.
fn fd_matrices(rb: &Robot, q: &[f64], gamma: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let joints = rb.assembled_joints();
    let qfun = |q: &[f64]| {
        let q = q.to_vec();
        let joints = joints.clone();
        move |j: usize| joints.iter().position(|&x| x == j).map_or(0.0, |i| q[i])
    };
    let (motion, links) = rb.frames(&qfun(q));
    let (motion0, _) = rb.frames(&|_| 0.0);
    let planar = rb.is_planar();
    let cols: Vec<usize> = if planar {
        vec![0, 1, 5]
    } else {
        (0..6).collect()
    };
    let nrows = awr_kin::Layout::new(rb).rows.len();
    let mut p = DMatrix::zeros(nrows, cols.len());
    let mut qm = DMatrix::zeros(nrows, joints.len());
    let h = 1e-6;
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    for (bi, b) in rb.branches.iter().enumerate() {
        let w = &rb.wheels[b.wheel];
        let wj = w.joint;
        let a = rb.joints[wj].axis;
        // Reference down direction in the wheel joint frame, γ rotation about the axle.
        let f0 = &motion0[wj];
        let down = [-f0.r[2][0], -f0.r[2][1], -f0.r[2][2]];
        let along = dot(down, a);
        let d0 = std::array::from_fn::<f64, 3, _>(|i| down[i] - along * a[i]);
        let nd = dot(d0, d0).sqrt();
        let d0 = d0.map(|x| x / nd);
        let g = if planar { 0.0 } else { gamma[b.wheel] };
        let axd = cross(a, d0);
        let d: [f64; 3] = std::array::from_fn(|i| g.cos() * d0[i] + g.sin() * axd[i]);
        let r = rb.value(&w.radius);
        let local: [f64; 3] = std::array::from_fn(|i| a[i] * w.axle_offset + r * d[i]);
        let fw = &motion[wj];
        let pc = fw.point(local);
        let cz = fw.rotate(d).map(|x| -x);
        let wz = fw.rotate(a);
        let cx = cross(cz, wz);
        let cy = cross(cz, cx);
        // The rows this wheel keeps: every contact axis, or for a Swedish wheel only its
        // roller axis a = cos α c_x + sin α c_y (and c_z when spatial).
        let axes: Vec<[f64; 3]> = match &w.kind {
            awr_model::WheelKind::Swedish { roller } => {
                let al = rb.value(roller);
                let a: [f64; 3] = std::array::from_fn(|i| al.cos() * cx[i] + al.sin() * cy[i]);
                if planar { vec![a] } else { vec![a, cz] }
            }
            _ if planar => vec![cx, cy],
            _ => vec![cx, cy, cz],
        };
        let row0: usize = rb.branches[..bi]
            .iter()
            .map(|b| match (&rb.wheels[b.wheel].kind, planar) {
                (awr_model::WheelKind::Swedish { .. }, true) => 1,
                (awr_model::WheelKind::Swedish { .. }, false) => 2,
                (_, true) => 2,
                (_, false) => 3,
            })
            .sum();
        // Body columns: chassis moved by exp(h V) (central difference).
        for (ci, &c) in cols.iter().enumerate() {
            let mut v = [0.0; 6];
            v[c] = 1.0;
            let moved = |s: f64| {
                let wv = [v[3], v[4], v[5]];
                let nw = dot(wv, wv).sqrt();
                let rot = if nw > 0.0 {
                    Frame::rotation(wv.map(|x| x / nw), s * nw)
                } else {
                    Frame::IDENTITY
                };
                Frame::translation([s * v[0], s * v[1], s * v[2]])
                    .then(&rot)
                    .point(pc)
            };
            let (xp, xm) = (moved(h), moved(-h));
            let vel: [f64; 3] = std::array::from_fn(|i| (xp[i] - xm[i]) / (2.0 * h));
            for (ri, ax) in axes.iter().enumerate() {
                p[(row0 + ri, ci)] = dot(*ax, vel);
            }
        }
        // Joint columns: the wheel link's material point at the contact, joints perturbed.
        let wl = rb.joints[wj].child;
        let lf = &links[wl];
        let rel: [f64; 3] = std::array::from_fn(|i| pc[i] - lf.p[i]);
        let x: [f64; 3] = std::array::from_fn(|i| (0..3).map(|k| lf.r[k][i] * rel[k]).sum());
        for (col, _) in joints.iter().enumerate() {
            let shifted = |s: f64| {
                let mut q2 = q.to_vec();
                q2[col] += s;
                let (_, l2) = rb.frames(&qfun(&q2));
                l2[wl].point(x)
            };
            let (xp, xm) = (shifted(h), shifted(-h));
            let vel: [f64; 3] = std::array::from_fn(|i| (xp[i] - xm[i]) / (2.0 * h));
            for (ri, ax) in axes.iter().enumerate() {
                qm[(row0 + ri, col)] = -dot(*ax, vel);
            }
        }
    }
    (p, qm)
}

#[test]
fn every_robot_matches_finite_differences_of_forward_kinematics() {
    for file in ROBOTS {
        let rb = robot(file);
        let num = NumericModel::new(&rb);
        let mut rng = Rng::new(0xfeed_0001);
        for _ in 0..100 {
            let (q, g) = random_config(&rb, &mut rng);
            let (p, qm) = num.matrices(&q, &g).unwrap();
            let (pf, qf) = fd_matrices(&rb, &q, &g);
            assert!(
                max_diff(&p, &pf) < 1e-7,
                "{file} P vs FD: {} at q = {q:?}",
                max_diff(&p, &pf)
            );
            assert!(
                max_diff(&qm, &qf) < 1e-7,
                "{file} Q vs FD: {} at q = {q:?}",
                max_diff(&qm, &qf)
            );
        }
    }
}

#[test]
fn symbolic_model_equals_numeric_path() {
    for file in ROBOTS {
        let rb = robot(file);
        let num = NumericModel::new(&rb);
        let sym = ConstraintModel::derive(&rb).unwrap_or_else(|e| panic!("{file}: {e}"));
        let mut rng = Rng::new(0xabcd_0002);
        for _ in 0..100 {
            let (q, g) = random_config(&rb, &mut rng);
            let (p, qm) = num.matrices(&q, &g).unwrap();
            let (ps, qs) = sym.eval(&q, &g).unwrap();
            assert!(max_diff(&p, &ps) < 1e-12, "{file} P: {}", max_diff(&p, &ps));
            assert!(
                max_diff(&qm, &qs) < 1e-12,
                "{file} Q: {}",
                max_diff(&qm, &qs)
            );
        }
    }
}

#[test]
fn roamer_urdf_and_yaml_give_identical_matrices() {
    let (u, y) = (robot("robots/roamer.urdf"), robot("robots/roamer.yaml"));
    let (nu, ny) = (NumericModel::new(&u), NumericModel::new(&y));
    assert_eq!(nu.layout, ny.layout);
    let mut rng = Rng::new(0x1111_2222);
    for _ in 0..200 {
        let (q, g) = random_config(&u, &mut rng);
        let (pu, qu) = nu.matrices(&q, &g).unwrap();
        let (py, qy) = ny.matrices(&q, &g).unwrap();
        assert!(max_diff(&pu, &py) < 1e-12 && max_diff(&qu, &qy) < 1e-12);
    }
}

#[test]
fn derive_of_the_roamer_reads_like_the_paper() {
    let run = awr(&["derive", "robots/roamer.yaml"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout
            .contains("[ c012    s012   l0 s12 + l1 s2      ]"),
        "{}",
        run.stdout
    );
    assert!(
        run.stdout.contains("[ -l1 c2 - l2   -l2   0  ]"),
        "{}",
        run.stdout
    );
    insta::assert_snapshot!("derive_roamer_text", run.stdout);
    for f in ["markdown", "latex"] {
        let run = awr(&["derive", "robots/roamer.yaml", "--format", f]);
        assert_eq!(run.code, 0);
        insta::assert_snapshot!(format!("derive_roamer_{f}"), run.stdout);
    }
}

/// Spatial robots print in product form, one entry per line: the rocker-bogie's entries
/// were 40-term sums of `0.0125 sin(γ − rocker − steer)`-style terms.
#[test]
fn derive_of_the_rocker_bogie_is_readable() {
    let run = awr(&["derive", "robots/rocker_bogie.urdf"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.contains("P_1[x, vx] = sγ s0 - cγ c0 c1"),
        "{}",
        run.stdout
    );
    for line in run.stdout.lines().filter(|l| !l.starts_with("assembled:")) {
        assert!(line.chars().count() <= 160, "{line}");
    }
    insta::assert_snapshot!("derive_rocker_bogie_text", run.stdout);
    for f in ["markdown", "latex"] {
        let run = awr(&["derive", "robots/rocker_bogie.urdf", "--format", f]);
        assert_eq!(run.code, 0);
        assert!(!run.stdout.contains("0.0125"), "{}", run.stdout);
    }
}

#[test]
fn constraints_json_snapshots() {
    for (name, file, extra) in [
        (
            "roamer",
            "robots/roamer.yaml",
            vec!["--q", "hip_1=0.4", "--q", "steer_2=-0.3"],
        ),
        (
            "roamer_urdf",
            "robots/roamer.urdf",
            vec!["--q", "hip_1=0.4", "--q", "steer_2=-0.3"],
        ),
        (
            "diffdrive",
            "robots/diffdrive.urdf",
            vec!["--q", "caster_swivel=0.5"],
        ),
        (
            "tricycle",
            "robots/tricycle.urdf",
            vec!["--q", "front_steer=0.3"],
        ),
        ("swerve", "robots/swerve.urdf", vec!["--q", "steer_fl=0.2"]),
        (
            "swerve_yaml",
            "robots/swerve.yaml",
            vec!["--q", "steer_1=0.2"],
        ),
        (
            "rocker_bogie",
            "robots/rocker_bogie.urdf",
            vec!["--q", "rocker_left=0.1", "--gamma", "wheel_fl=0.2"],
        ),
    ] {
        let mut args = vec!["constraints", file, "--json"];
        args.extend(extra);
        let run = awr(&args);
        assert_eq!(run.code, 0, "{name}: {}", run.stderr);
        let v: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
        for key in ["robot", "planar", "body", "rows", "joints", "P", "Q"] {
            assert!(v.get(key).is_some(), "{name}: missing {key}");
        }
        insta::assert_snapshot!(format!("constraints_{name}"), run.stdout);
    }
}

#[test]
fn constraints_text_lists_rows_and_joints() {
    let run = awr(&[
        "constraints",
        "robots/tricycle.urdf",
        "--q",
        "front_steer=0.3",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(
        run.stdout.starts_with("P (rows × [vx, vy, wz]):"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("Q (rows × [rear_left_wheel_joint, rear_right_wheel_joint, front_steer, front_wheel_joint]):"), "{}", run.stdout);
    assert_eq!(run.stdout.lines().count(), 2 + 2 * 6);
}

#[test]
fn constraints_usage_errors() {
    assert_eq!(
        awr(&[
            "constraints",
            "robots/roamer.yaml",
            "--q",
            "nope=1",
            "--json"
        ])
        .code,
        2
    );
    assert_eq!(
        awr(&[
            "constraints",
            "robots/roamer.yaml",
            "--gamma",
            "wheel_1=0.1"
        ])
        .code,
        2
    );
    assert_eq!(
        awr(&["constraints", "robots/roamer.yaml", "--q", "hip_1=abc"]).code,
        2
    );
}
