//! Mesh wheels (issue 15) and URDF Swedish wheels: radii measured from STL (binary and
//! ASCII), OBJ and COLLADA files written here, the rolling constraints of mesh wheels equal
//! to those of the same robot with cylinders, a mesh that is no disk, missing files, and
//! every route to a `package://` mesh (`--package-path`, `ROS_PACKAGE_PATH`,
//! `AMENT_PREFIX_PATH`), `file://` and relative paths.

use crate::common::awr;
use awr_kin::NumericModel;
use awr_model::{LoadOptions, Robot, load_urdf_str};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A scratch directory, removed when dropped (also when the test fails).
struct Scratch(PathBuf, #[allow(dead_code)] tempfile::TempDir);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let d = tempfile::Builder::new()
            .prefix(&format!("awr-mesh-{name}-"))
            .tempdir()
            .unwrap();
        Scratch(d.path().to_path_buf(), d)
    }
    fn write(&self, rel: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(rel);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

type Tri = [[f32; 3]; 3];

/// `x` as f32, rounded toward zero, so a polygon's vertices never lie outside its circle
/// and the radius is exact at its axis-aligned vertices.
fn tz(x: f64) -> f32 {
    let f = x as f32;
    if f != 0.0 && f64::from(f).abs() > x.abs() {
        f32::from_bits(f.to_bits() - 1)
    } else {
        f
    }
}

/// An `n`-gon prism of radius `r` along z from `-h` to `h`, capped, as triangles.
fn prism(n: usize, r: f64, h: f64) -> Vec<Tri> {
    let p = |k: usize, z: f64| {
        let t = k as f64 / n as f64 * std::f64::consts::TAU;
        [tz(r * t.cos()), tz(r * t.sin()), z as f32]
    };
    let (top, bottom) = ([0.0, 0.0, h as f32], [0.0, 0.0, -h as f32]);
    let mut out = Vec::new();
    for k in 0..n {
        let k1 = (k + 1) % n;
        out.push([p(k, -h), p(k1, -h), p(k1, h)]);
        out.push([p(k, -h), p(k1, h), p(k, h)]);
        out.push([top, p(k, h), p(k1, h)]);
        out.push([bottom, p(k1, -h), p(k, -h)]);
    }
    out
}

fn stl_binary(tris: &[Tri]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend((tris.len() as u32).to_le_bytes());
    for t in tris {
        b.extend([0u8; 12]);
        for v in t {
            for x in v {
                b.extend(x.to_le_bytes());
            }
        }
        b.extend([0u8; 2]);
    }
    b
}

fn stl_ascii(tris: &[Tri]) -> String {
    let mut s = String::from("solid wheel\n");
    for t in tris {
        s.push_str("facet normal 0 0 0\nouter loop\n");
        for v in t {
            let _ = writeln!(s, "vertex {:e} {:e} {:e}", v[0], v[1], v[2]);
        }
        s.push_str("endloop\nendfacet\n");
    }
    s.push_str("endsolid wheel\n");
    s
}

fn obj(tris: &[Tri]) -> String {
    let mut s = String::from("# wheel\nmtllib wheel.mtl\no wheel\n");
    for t in tris {
        for v in t {
            let _ = writeln!(s, "v {:e} {:e} {:e}", v[0], v[1], v[2]);
        }
    }
    for i in 0..tris.len() {
        let _ = writeln!(s, "f {} {} {}", 3 * i + 1, 3 * i + 2, 3 * i + 3);
    }
    s
}

/// COLLADA with `<unit meter>` and the geometry placed by a node.
fn dae(tris: &[Tri], meter: f64) -> String {
    let n = tris.len();
    let floats: Vec<String> = tris
        .iter()
        .flatten()
        .flatten()
        .map(|x| format!("{x:e}"))
        .collect();
    let idx: Vec<String> = (0..3 * n).map(|i| i.to_string()).collect();
    format!(
        r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="unit" meter="{meter}"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="wheel-mesh" name="wheel">
      <mesh>
        <source id="wheel-pos">
          <float_array id="wheel-pos-array" count="{c}">{f}</float_array>
          <technique_common>
            <accessor source="#wheel-pos-array" count="{v}" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="wheel-vtx"><input semantic="POSITION" source="#wheel-pos"/></vertices>
        <triangles count="{n}"><input semantic="VERTEX" source="#wheel-vtx" offset="0"/><p>{p}</p></triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="wheel-node"><instance_geometry url="#wheel-mesh"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"##,
        c = floats.len(),
        f = floats.join(" "),
        v = 3 * n,
        p = idx.join(" "),
    )
}

const DIFFDRIVE: &str = include_str!("../../robots/diffdrive.urdf");
const DRIVE_CYLINDER: &str = r#"<geometry><cylinder radius="0.08" length="0.03"/></geometry>"#;

/// robots/diffdrive.urdf with both drive wheels' shapes replaced by `mesh` (the castor keeps
/// its cylinder).
fn diffdrive_with(mesh: &str) -> String {
    assert_eq!(DIFFDRIVE.matches(DRIVE_CYLINDER).count(), 4);
    DIFFDRIVE.replace(DRIVE_CYLINDER, &format!("<geometry>{mesh}</geometry>"))
}

fn mesh_el(uri: &str, scale: f64) -> String {
    format!(r#"<mesh filename="{uri}" scale="{scale} {scale} {scale}"/>"#)
}

/// Largest entry difference of P and Q over a few configurations.
fn pq_difference(a: &Robot, b: &Robot) -> f64 {
    let (na, nb) = (NumericModel::new(a), NumericModel::new(b));
    assert_eq!(na.layout.rows, nb.layout.rows);
    assert_eq!(na.layout.joints.len(), nb.layout.joints.len());
    let mut worst: f64 = 0.0;
    for k in 0..5 {
        let q: Vec<f64> = (0..na.layout.joints.len())
            .map(|i| ((k * 7 + i * 3) as f64 * 0.37).sin() * 2.0)
            .collect();
        let g = vec![0.0; a.wheels.len()];
        let (pa, qa) = na.matrices(&q, &g).unwrap();
        let (pb, qb) = nb.matrices(&q, &g).unwrap();
        worst = worst
            .max(awr_approx::max_abs_diff_matrix(&pa, &pb))
            .max(awr_approx::max_abs_diff_matrix(&qa, &qb));
    }
    worst
}

fn cylinders() -> Robot {
    load_urdf_str("diffdrive.urdf", DIFFDRIVE, &LoadOptions::default()).unwrap()
}

#[test]
fn mesh_wheels_equal_cylinders_in_every_format() {
    let s = Scratch::new("formats");
    let mm = prism(64, 80.0, 15.0);
    let m = prism(64, 0.08, 0.015);
    s.write("pkg/meshes/wheel_bin.stl", stl_binary(&mm));
    s.write("pkg/meshes/wheel_ascii.STL", stl_ascii(&mm));
    s.write("pkg/meshes/wheel.obj", obj(&m));
    s.write("pkg/meshes/wheel.dae", dae(&m, 1.0));
    s.write("pkg/meshes/wheel_mm.dae", dae(&mm, 0.001));
    // Vertices are single precision: 80 mm is exact, 0.08 m is not, so the OBJ wheel (in
    // metres) is compared with cylinders of its vertices' largest distance from the axis.
    let r_obj = m
        .iter()
        .flatten()
        .map(|v| f64::from(v[0]).hypot(f64::from(v[1])))
        .fold(0.0, f64::max);
    assert!((r_obj - 0.08).abs() < 1e-8);
    for (file, scale, r) in [
        ("wheel_bin.stl", 0.001, 0.08),
        ("wheel_ascii.STL", 0.001, 0.08),
        ("wheel.obj", 1.0, r_obj),
        ("wheel.dae", 1.0, r_obj),
    ] {
        let reference = load_urdf_str(
            "diffdrive.urdf",
            &DIFFDRIVE.replace(
                DRIVE_CYLINDER,
                &DRIVE_CYLINDER.replace("0.08", &r.to_string()),
            ),
            &LoadOptions::default(),
        )
        .unwrap();
        let uri = format!("package://pkg/meshes/{file}");
        let text = diffdrive_with(&mesh_el(&uri, scale));
        let options = LoadOptions {
            package_paths: vec![s.0.clone()],
            ..LoadOptions::default()
        };
        let robot = load_urdf_str("diffdrive_mesh.urdf", &text, &options)
            .unwrap_or_else(|e| panic!("{file}: {e}"));
        assert_eq!(robot.wheels.len(), 3, "{file}");
        assert!(robot.warnings.is_empty(), "{file}: {:?}", robot.warnings);
        let left = &robot.wheels[0];
        assert!(
            (robot.value(&left.radius) - r).abs() < 1e-12,
            "{file}: {} vs {r}",
            robot.value(&left.radius)
        );
        let src = left.mesh.as_ref().expect("measured from a mesh");
        assert_eq!(src.uri, uri);
        assert!(
            (src.width - 0.03).abs() < 1e-7,
            "{file}: width {}",
            src.width
        );
        assert!(
            left.radius_source
                .starts_with(&format!("collision mesh {uri}, scale {scale}")),
            "{}",
            left.radius_source
        );
        let d = pq_difference(&robot, &reference);
        assert!(d <= 1e-9, "{file}: P, Q differ by {d:e}");
    }
    // COLLADA's <unit meter="0.001"> is applied (in single precision by the parser).
    let text = diffdrive_with(&mesh_el("package://pkg/meshes/wheel_mm.dae", 1.0));
    let options = LoadOptions {
        package_paths: vec![s.0.clone()],
        ..LoadOptions::default()
    };
    let robot = load_urdf_str("dae_mm.urdf", &text, &options).unwrap();
    assert!((robot.value(&robot.wheels[0].radius) - 0.08).abs() < 1e-8);
}

#[test]
fn origin_offset_and_collision_before_visual() {
    let s = Scratch::new("origin");
    s.write("m/wheel.stl", stl_binary(&prism(64, 80.0, 15.0)));
    // A bigger, wrong visual mesh: the collision mesh wins.
    s.write("m/big.stl", stl_binary(&prism(64, 200.0, 15.0)));
    let text = DIFFDRIVE.replacen(
        r#"<visual><origin rpy="1.5707963267948966 0 0"/>"#.to_string().as_str(),
        r#"<visual><origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>"#,
        1,
    );
    let mut text = text.replacen(
        DRIVE_CYLINDER,
        &format!("<geometry>{}</geometry>", mesh_el("m/big.stl", 0.001)),
        1,
    );
    text = text.replacen(
        r#"<collision><origin rpy="1.5707963267948966 0 0"/>"#,
        r#"<collision><origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>"#,
        1,
    );
    text = text.replacen(
        DRIVE_CYLINDER,
        &format!("<geometry>{}</geometry>", mesh_el("m/wheel.stl", 0.001)),
        1,
    );
    // Relative to the URDF file.
    let urdf = s.write("robot.urdf", &text);
    let robot = awr_model::load(&urdf, &LoadOptions::default()).unwrap();
    let w = &robot.wheels[0];
    assert!(
        (robot.value(&w.radius) - 0.08).abs() < 1e-12,
        "{}",
        w.radius_source
    );
    assert!(
        (w.axle_offset - 0.01).abs() < 1e-9,
        "offset {}",
        w.axle_offset
    );
    assert!(w.mesh.as_ref().unwrap().collision);
}

#[test]
fn a_mesh_that_is_no_disk_is_named_and_an_explicit_radius_wins() {
    let s = Scratch::new("square");
    s.write("pkg/square.stl", stl_binary(&prism(4, 80.0, 15.0)));
    let text = diffdrive_with(&mesh_el("package://pkg/square.stl", 0.001));
    let options = LoadOptions {
        package_paths: vec![s.0.clone()],
        ..LoadOptions::default()
    };
    let robot = load_urdf_str("square.urdf", &text, &options).unwrap();
    assert_eq!(robot.wheels.len(), 1, "only the castor is left");
    let w = robot
        .warnings
        .iter()
        .find(|d| d.message.contains("not taken as wheels"))
        .expect("the skipped wheels are named");
    for needle in [
        "`left_wheel_joint` (line",
        "`right_wheel_joint` (line",
        "not a disk about this axle",
        "varies from",
    ] {
        assert!(w.message.contains(needle), "{needle}: {w}");
    }
    assert!(w.help.as_deref().unwrap().contains("--wheel JOINT=RADIUS"));
    let mut given = options.clone();
    for j in ["left_wheel_joint", "right_wheel_joint"] {
        given
            .wheels
            .push(LoadOptions::parse_wheel_flag(&format!("{j}=0.08")).unwrap());
    }
    let robot = load_urdf_str("square.urdf", &text, &given).unwrap();
    assert_eq!(robot.wheels.len(), 3);
    assert!(robot.wheels[0].mesh.is_none() && robot.wheels[0].radius_source == "override");
    assert!(pq_difference(&robot, &cylinders()) <= 1e-12);
}

#[test]
fn a_missing_mesh_names_the_uri_link_line_and_where_it_looked() {
    let s = Scratch::new("missing");
    std::fs::create_dir_all(s.0.join("pkg/meshes")).unwrap();
    let text = diffdrive_with(&mesh_el("package://pkg/meshes/gone.stl", 0.001));
    let options = LoadOptions {
        package_paths: vec![s.0.clone()],
        ..LoadOptions::default()
    };
    let e = load_urdf_str("missing.urdf", &text, &options).unwrap_err();
    let d = &e.diagnostics[0];
    assert_eq!(d.element, "link `left_wheel`");
    assert!(d.line.is_some());
    let looked = s.0.join("pkg/meshes/gone.stl").display().to_string();
    for needle in [
        "package://pkg/meshes/gone.stl",
        "file not found",
        &looked,
        "left_wheel_joint",
    ] {
        assert!(d.message.contains(needle), "{needle}: {d}");
    }
    assert!(d.help.as_deref().unwrap().contains("--package-path"));
    // No package anywhere.
    let e = load_urdf_str("missing.urdf", &text, &LoadOptions::default()).unwrap_err();
    assert!(
        e.diagnostics[0]
            .message
            .contains("package `pkg` not found: no --package-path given"),
        "{e}"
    );
    // A radius given anyway: the mesh is not needed.
    let mut given = options.clone();
    for j in ["left_wheel_joint", "right_wheel_joint"] {
        given
            .wheels
            .push(LoadOptions::parse_wheel_flag(&format!("{j}=0.08")).unwrap());
    }
    assert_eq!(
        load_urdf_str("missing.urdf", &text, &given)
            .unwrap()
            .wheels
            .len(),
        3
    );
    // A file that is no mesh.
    s.write("pkg/meshes/gone.stl", "solid x\nnot a facet\n");
    let e = load_urdf_str("missing.urdf", &text, &options).unwrap_err();
    assert!(e.diagnostics[0].message.contains("cannot read"), "{e}");
}

/// The three package routes, each through the CLI (the environment read as users set it).
#[test]
fn packages_are_found_through_each_route() {
    let s = Scratch::new("routes");
    let stl = stl_binary(&prism(64, 80.0, 15.0));
    // --package-path: a folder named like the package.
    s.write("pp/wheels/meshes/wheel.stl", &stl);
    // ROS_PACKAGE_PATH: a workspace whose package folder is named otherwise; its
    // package.xml names it.
    s.write(
        "ws/src/repo_checkout/package.xml",
        "<package format=\"2\"><name>wheels</name></package>",
    );
    s.write("ws/src/repo_checkout/meshes/wheel.stl", &stl);
    // AMENT_PREFIX_PATH: PREFIX/share/PKG.
    s.write("install/share/wheels/meshes/wheel.stl", &stl);
    let urdf = s.write(
        "robot.urdf",
        diffdrive_with(&mesh_el("package://wheels/meshes/wheel.stl", 0.001)),
    );
    let urdf = urdf.to_str().unwrap();
    let run = |args: &[&str], env: &[(&str, PathBuf)]| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_awr"));
        c.arg("check").arg(urdf).args(args);
        c.env_remove("ROS_PACKAGE_PATH")
            .env_remove("AMENT_PREFIX_PATH");
        for (k, v) in env {
            c.env(k, v);
        }
        let o = c.output().unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let pp = s.0.join("pp");
    for (args, env) in [
        (vec!["--package-path", pp.to_str().unwrap()], vec![]),
        (vec![], vec![("ROS_PACKAGE_PATH", s.0.join("ws/src"))]),
        (vec![], vec![("AMENT_PREFIX_PATH", s.0.join("install"))]),
    ] {
        let (code, out, err) = run(&args, &env);
        assert_eq!(code, Some(0), "{args:?} {env:?}: {err}");
        assert!(out.contains("wheels: 3"), "{out}");
        assert!(
            out.contains(
                "radius 0.08 m, from collision mesh package://wheels/meshes/wheel.stl, scale 0.001"
            ),
            "{out}"
        );
    }
    let (code, _, err) = run(&[], &[]);
    assert_eq!(code, Some(1));
    assert!(err.contains("package `wheels` not found"), "{err}");
    // file:// URIs.
    let abs = s.0.join("pp/wheels/meshes/wheel.stl");
    let text = diffdrive_with(&mesh_el(&format!("file://{}", abs.display()), 0.001));
    let robot = load_urdf_str("file.urdf", &text, &LoadOptions::default()).unwrap();
    assert_eq!(robot.wheels.len(), 3);
    assert_eq!(robot.wheels[0].mesh.as_ref().unwrap().path, abs);
}

#[test]
fn generated_header_lists_the_measured_meshes_by_name() {
    let s = Scratch::new("header");
    s.write("pkg/meshes/wheel.stl", stl_binary(&prism(64, 80.0, 15.0)));
    let urdf = s.write(
        "robot.urdf",
        diffdrive_with(&mesh_el("package://pkg/meshes/wheel.stl", 0.001)),
    );
    let load = LoadOptions {
        package_paths: vec![s.0.clone()],
        ..LoadOptions::default()
    };
    let (text, meshes) =
        awr_build::generate_with_options(&urdf, &awr_codegen::Options::new("robot.urdf"), &load)
            .unwrap();
    assert!(
        text.contains("// Wheel radii measured from the meshes: wheel.stl.\n"),
        "{}",
        &text[..600]
    );
    assert!(
        !text.contains(s.0.to_str().unwrap()),
        "a machine path in the output"
    );
    assert_eq!(meshes, vec![s.0.join("pkg/meshes/wheel.stl"); 2]);
    // The build-script path: Builder::package_path reaches the loader, and the module is
    // the same text.
    let out = s.0.join("out");
    let built = awr_build::Builder::new()
        .out_dir(&out)
        .source_root(&s.0)
        .package_path(&s.0)
        .quiet(true)
        .compile(&[&urdf])
        .unwrap();
    assert_eq!(built[0].text, text);
    let err = awr_build::Builder::new()
        .out_dir(&out)
        .source_root(&s.0)
        .quiet(true)
        .compile(&[&urdf])
        .unwrap_err();
    assert!(err.to_string().contains("package `pkg` not found"), "{err}");
}

/// A URDF mecanum base, declared Swedish by `--roller`, has robots/mecanum.yaml's P and Q;
/// without `--roller`, its mecanum-named meshes and Gazebo plugin are pointed out.
#[test]
fn urdf_mecanum_base_with_rollers_equals_the_yaml_one() {
    let path = "tests/fixtures/swedish/mecanum_base.urdf";
    let yaml = awr_model::load(Path::new("robots/mecanum.yaml"), &LoadOptions::default()).unwrap();
    let mut options = LoadOptions::default();
    for r in [
        "wheel_fl=-pi/4",
        "wheel_fr=pi/4",
        "wheel_rl=pi/4",
        "wheel_rr=-pi/4",
    ] {
        options
            .rollers
            .push(LoadOptions::parse_roller_flag(r).unwrap());
    }
    let urdf = awr_model::load(Path::new(path), &options).unwrap();
    assert!(urdf.warnings.is_empty(), "{:?}", urdf.warnings);
    let d = pq_difference(&urdf, &yaml);
    assert!(d <= 1e-12, "P, Q differ by {d:e}");
    // The same through the overlay.
    let mut overlay = LoadOptions::default();
    overlay
        .add_overlay_str(
            "rollers.overlay.yaml",
            "rollers: { wheel_fl: -pi/4, wheel_fr: 0.7853981633974483, wheel_rl: pi/4, wheel_rr: -pi/4 }\n",
        )
        .unwrap();
    let via_overlay = awr_model::load(Path::new(path), &overlay).unwrap();
    assert!(pq_difference(&via_overlay, &yaml) <= 1e-12);
    // Without rollers: conventional wheels, and the file's hints are named.
    let run = awr(&["check", path]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.contains("meshes named like mecanum or omni wheels are taken as conventional wheels: `wheel_fl` (mecanum_wheel_left.stl)"), "{}", run.stderr);
    assert!(
        run.stderr.contains("libgazebo_ros_mecanum_drive.so"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("--roller JOINT=ANGLE"),
        "{}",
        run.stderr
    );
    // With the CLI option: Swedish wheels, no warning.
    let run = awr(&[
        "check",
        path,
        "--roller",
        "wheel_fl=-pi/4",
        "--roller",
        "wheel_fr=pi/4",
        "--roller",
        "wheel_rl=pi/4",
        "--roller",
        "wheel_rr=-pi/4",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stderr.is_empty(), "{}", run.stderr);
    assert_eq!(
        run.stdout.matches("Swedish wheel, roller").count(),
        4,
        "{}",
        run.stdout
    );
    // Bad roller options.
    let run = awr(&["check", path, "--roller", "wheel_fl=quarter"]);
    assert_eq!(run.code, 2, "{}", run.stderr);
    let run = awr(&["check", path, "--roller", "base_joint=0"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("not in the URDF"), "{}", run.stderr);
    let run = awr(&["check", "robots/mecanum.yaml", "--roller", "wheel_fl=0"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(
        run.stderr.contains("--roller is for URDF files"),
        "{}",
        run.stderr
    );
}

/// A round link on a continuous joint high above the wheels (an arm's wrist roll) is a
/// disk, but not on the ground: named, not taken as a wheel.
#[test]
fn a_round_mesh_above_the_ground_is_no_wheel() {
    let s = Scratch::new("wrist");
    s.write("m/wheel.stl", stl_binary(&prism(64, 80.0, 15.0)));
    s.write("m/wrist.stl", stl_binary(&prism(32, 40.0, 30.0)));
    let wrist = r#"  <link name="wrist"><visual><geometry><mesh filename="m/wrist.stl" scale="0.001 0.001 0.001"/></geometry></visual></link>
  <joint name="wrist_roll" type="continuous">
    <origin xyz="0.1 0 0.5" rpy="0 1.5707963267948966 0"/><parent link="base_link"/><child link="wrist"/><axis xyz="0 0 1"/>
  </joint>
</robot>"#;
    let text = diffdrive_with(&mesh_el("m/wheel.stl", 0.001)).replace("</robot>", wrist);
    let urdf = s.write("robot.urdf", &text);
    let robot = awr_model::load(&urdf, &LoadOptions::default()).unwrap();
    assert_eq!(robot.wheels.len(), 3);
    assert!(
        robot
            .wheels
            .iter()
            .all(|w| robot.joints[w.joint].name != "wrist_roll")
    );
    let w = robot
        .warnings
        .iter()
        .find(|d| d.message.contains("`wrist_roll`"))
        .expect("the wrist is named");
    assert!(
        w.message
            .contains("above the lowest wheel's at the reference pose"),
        "{w}"
    );
}
