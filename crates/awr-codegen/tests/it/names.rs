//! Property test of name hygiene: random valid names (Rust keywords, generator locals,
//! Unicode, dashes, dots, leading digits, names shared between a parameter, a joint and a
//! contact angle) in a spatial and a planar template robot. Each draw checks that the
//! renamed robot's interpreted model equals the original's exactly, that the symbolic model
//! evaluates to the same numbers, that the generated text (runtime and baked parameters)
//! parses with syn, and that no generated function binds one identifier twice or shadows an
//! argument, and no struct has two fields of one name. (Compiling such modules is what
//! awr-robots' `adversarial` tests do with the fixtures of tests/fixtures/names/.)

use awr_kin::{ConstraintModel, NumericModel};
use proptest::prelude::*;
use std::collections::BTreeSet;

/// Spatial: a rocker shared by two wheels, a steering joint on one. `P0..P2` are parameters
/// (P0 a radius, P1 a length, P2 an angle), `J0..J3` joints (J2, J3 wheels).
const SPATIAL: &str = r#"
name: "ROBOT"
parameters: { "P0": 0.06, "P1": 0.15, "P2": 0.1 }
chassis:
  inertial: { mass: 2.0, inertia: [0.01, 0, 0, 0.01, 0, 0.01] }
branches:
  - name: front
    joints:
      - { name: "J0", type: continuous, origin: { xyz: [0, 0.2, 0], rpy: [0, P2, 0] }, axis: [0, 1, 0], actuated: false }
      - { name: "J1", type: revolute, origin: { xyz: [P1, 0, -0.1] }, axis: [0, 0, 1], limits: { lower: -1, upper: 1 } }
      - { name: "J2", type: continuous, origin: { xyz: [0, 0, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: P0 } }
  - name: back
    from: "J0"
    joints:
      - { name: "J3", type: continuous, origin: { xyz: [-P1, 0, -0.1], rpy: [pi/2, 0, 0] }, wheel: { radius: P0 } }
"#;

/// Planar: a steered wheel and two fixed ones (the parameters as lengths, radius, angle).
const PLANAR: &str = r#"
name: "ROBOT"
parameters: { "P0": 0.05, "P1": 0.2, "P2": 0.3 }
chassis:
  inertial: { mass: 10.0, inertia: [0.2, 0, 0, 0.2, 0, 0.3] }
branches:
  - name: left
    joints:
      - { name: "J0", type: continuous, origin: { xyz: [0, P1, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: P0 } }
  - name: right
    joints:
      - { name: "J1", type: continuous, origin: { xyz: [0, -P1, 0], rpy: [pi/2, 0, 0] }, wheel: { radius: P0 } }
  - name: front
    joints:
      - { name: "J2", type: continuous, origin: { xyz: [P2, 0, 0], rpy: [0, 0, P2] } }
      - { name: "J3", type: continuous, origin: { xyz: [-0.04, P1, -0.05], rpy: [pi/2, 0, 0] }, wheel: { radius: P0 } }
"#;

const NASTY: &[&str] = &[
    "p_i",
    "q_i",
    "q_mat",
    "m",
    "t0",
    "t1",
    "p",
    "q",
    "gamma",
    "qa",
    "ga",
    "pm",
    "qmm",
    "self",
    "Self",
    "type",
    "fn",
    "match",
    "crate",
    "super",
    "_",
    "_q",
    "_gamma",
    "s_j",
    "c_j",
    "v_type",
    "θ",
    "Θ",
    "λ_1",
    "é",
    "ü",
    "v",
    "v_",
    "NAME",
    "PLANAR",
    "Params",
    "Result",
    "hip_1",
    "out",
    "simd",
    "s",
    "c",
    "lane_angles",
];

fn ident_name() -> impl Strategy<Value = String> {
    prop_oneof![
        proptest::sample::select(NASTY).prop_map(str::to_string),
        "[a-zA-Z_θλé][a-z0-9_θ]{0,4}",
    ]
    .prop_filter("pi is π", |s| !s.eq_ignore_ascii_case("pi"))
}

fn joint_name() -> impl Strategy<Value = String> {
    prop_oneof![
        ident_name(),
        "[a-z0-9_.θ-]{1,6}",
        proptest::sample::select(&["gamma_J2", "gamma_J3", "1st", "a-b", "a.b", "-"][..])
            .prop_map(str::to_string),
    ]
}

fn distinct(v: Vec<String>) -> Vec<String> {
    let mut seen = BTreeSet::new();
    v.into_iter()
        .enumerate()
        .map(|(i, s)| {
            if seen.insert(s.clone()) {
                s
            } else {
                format!("{s}{i}x")
            }
        })
        .collect()
}

fn fill(template: &str, robot: &str, params: &[String], joints: &[String]) -> String {
    // Every placeholder becomes a sentinel first, and only then every sentinel a name: a
    // name that contains or equals another placeholder (`P00` for `P0`, a parameter named
    // `J1`, a joint named `ROBOT`) is never substituted again.
    let mut t = template.replace("\"ROBOT\"", "\"\u{3}\"");
    for i in 0..params.len() {
        t = t.replace(&format!("P{i}"), &format!("\u{1}{i}\u{1}"));
    }
    for i in 0..joints.len() {
        t = t.replace(&format!("\"J{i}\""), &format!("\"\u{2}{i}\u{2}\""));
    }
    for (i, p) in params.iter().enumerate() {
        t = t.replace(&format!("\u{1}{i}\u{1}"), p);
    }
    for (i, j) in joints.iter().enumerate() {
        // "gamma_J2" must name the wheel J2's contact angle after renaming too.
        t = t.replace(&format!("\"\u{2}{i}\u{2}\""), &format!("\"{j}\""));
    }
    t.replace("\"\u{3}\"", &format!("\"{robot}\""))
}

/// Identifiers bound more than once (or shadowing an argument) in a function's top level.
fn rebound(f: &syn::ImplItemFn) -> Vec<String> {
    fn pat(p: &syn::Pat, out: &mut Vec<String>) {
        match p {
            syn::Pat::Ident(i) => out.push(i.ident.to_string()),
            syn::Pat::Tuple(t) => t.elems.iter().for_each(|e| pat(e, out)),
            syn::Pat::Type(t) => pat(&t.pat, out),
            _ => {}
        }
    }
    let mut names = Vec::new();
    for a in &f.sig.inputs {
        if let syn::FnArg::Typed(t) = a {
            pat(&t.pat, &mut names);
        }
    }
    for s in &f.block.stmts {
        if let syn::Stmt::Local(l) = s {
            pat(&l.pat, &mut names);
        }
    }
    let mut seen = BTreeSet::new();
    names
        .into_iter()
        .filter(|n| !seen.insert(n.clone()))
        .collect()
}

fn check_text(text: &str) -> Result<(), TestCaseError> {
    let file = syn::parse_file(text).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
    // The items sit in the one module that carries the lint allow.
    let items = match file.items.as_slice() {
        [syn::Item::Mod(m), syn::Item::Use(_)] if m.ident == awr_codegen::INNER_MODULE => {
            &m.content.as_ref().expect("an inline module").1
        }
        other => {
            return Err(TestCaseError::fail(format!(
                "{} items, not the module and its re-export\n{text}",
                other.len()
            )));
        }
    };
    // Module-level names are unique per namespace: constants (values), and types with the
    // robot struct (a braced struct is a type only, so `struct M0` beside `const M0` is fine).
    let (mut values, mut types) = (BTreeSet::new(), BTreeSet::new());
    for item in items {
        let (set, name) = match item {
            syn::Item::Const(c) => (&mut values, c.ident.to_string()),
            syn::Item::Struct(s) => (&mut types, s.ident.to_string()),
            syn::Item::Type(t) => (&mut types, t.ident.to_string()),
            _ => continue,
        };
        prop_assert!(set.insert(name.clone()), "item {name} twice\n{text}");
    }
    for item in items {
        match item {
            syn::Item::Impl(imp) => {
                for it in &imp.items {
                    if let syn::ImplItem::Fn(f) = it {
                        // The functions that paste description-derived locals
                        // (`constraints*` with the SIMD lane forms, `lanes_reduced`, `p`,
                        // `q`, `branch_*`) must not shadow an argument or bind a name twice.
                        let name = f.sig.ident.to_string();
                        if ["p", "q", "lanes_reduced"].contains(&name.as_str())
                            || name.starts_with("constraints")
                            || name.starts_with("branch_")
                        {
                            let dup = rebound(f);
                            prop_assert!(dup.is_empty(), "{name} rebinds {dup:?}\n{text}");
                        }
                    }
                }
            }
            syn::Item::Struct(s) => {
                let mut seen = BTreeSet::new();
                for f in &s.fields {
                    let id = f
                        .ident
                        .as_ref()
                        .map(ToString::to_string)
                        .unwrap_or_default();
                    prop_assert!(seen.insert(id.clone()), "field {id} twice\n{text}");
                }
            }
            _ => {}
        }
    }
    Ok(())
}

fn run(
    template: &str,
    robot: &str,
    params: Vec<String>,
    joints: Vec<String>,
) -> Result<(), TestCaseError> {
    let (params, joints) = (distinct(params), distinct(joints));
    let base = awr_model::load_yaml_str(
        "base.yaml",
        &fill(
            template,
            "base",
            &["P0", "P1", "P2"].map(String::from),
            &["J0", "J1", "J2", "J3"].map(String::from),
        ),
    )
    .map_err(|e| TestCaseError::fail(e.to_string()))?;
    let text = fill(template, robot, &params, &joints);
    let renamed = awr_model::load_yaml_str("renamed.yaml", &text)
        .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
    let (a, b) = (NumericModel::new(&base), NumericModel::new(&renamed));
    let model =
        ConstraintModel::derive(&renamed).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let nj = a.layout.joints.len();
    for k in 0..4 {
        let q: Vec<f64> = (0..nj)
            .map(|i| 0.3 * (i as f64 + 1.0) - 0.7 * k as f64)
            .collect();
        let g: Vec<f64> = (0..base.wheels.len())
            .map(|w| 0.05 * (w + k) as f64)
            .collect();
        let (pa, qa) = a.matrices(&q, &g).unwrap();
        let (pb, qb) = b.matrices(&q, &g).unwrap();
        prop_assert_eq!(&pa, &pb);
        prop_assert_eq!(&qa, &qb);
        let (ps, qs) = model.eval(&q, &g).unwrap();
        let worst = awr_approx::max_abs_diff_matrix(&ps, &pa)
            .max(awr_approx::max_abs_diff_matrix(&qs, &qa));
        prop_assert!(worst < 1e-12, "symbolic vs interpreted: {worst}\n{text}");
    }
    for (bake, sincos) in [
        (false, awr_codegen::SinCos::Scalar),
        (true, awr_codegen::SinCos::Scalar),
        (false, awr_codegen::SinCos::Simd),
        (true, awr_codegen::SinCos::Simd),
    ] {
        let opts = awr_codegen::Options {
            bake_params: bake,
            sincos,
            ..awr_codegen::Options::new("renamed.yaml")
        };
        let m = awr_codegen::generate(&model, &opts)
            .map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;
        check_text(&m.text)?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_names_change_no_number_and_generate_valid_code(
        robot in joint_name(),
        params in proptest::collection::vec(ident_name(), 3),
        joints in proptest::collection::vec(joint_name(), 4),
        spatial in any::<bool>(),
    ) {
        run(if spatial { SPATIAL } else { PLANAR }, &robot, params, joints)?;
    }
}

#[test]
fn a_parameter_a_joint_and_a_contact_angle_may_share_a_name() {
    // Wheel `w` has contact angle `gamma_w`, which is also the other wheel's joint and a
    // parameter; that wheel's contact angle `gamma_gamma_w` is also the rocker joint.
    let shared = ["gamma_w".to_string(), "w".to_string(), "p_i".to_string()];
    let joints = ["gamma_gamma_w", "p_i", "w", "gamma_w"].map(String::from);
    run(SPATIAL, "self", shared.to_vec(), joints.to_vec()).unwrap();
}
