//! Identifiers for generated code: from description names, valid, unique, readable, and
//! never equal to a name the generator itself uses (hygiene).
//!
//! Mangling of a description name into a value identifier ([`snake`], from awr-sym, whose
//! straight-line programs label their temporaries by the same rules):
//!
//! 1. ASCII letters are lowercased; ASCII digits and `_` are kept; a Greek letter becomes its
//!    English name (`θ0` → `theta0`); any other character (`-`, `.`, spaces, other Unicode)
//!    becomes `_`.
//!    Runs of `_` after the first letter or digit become one (`a--b` → `a_b`).
//! 2. A result without an ASCII letter or digit, or starting with a digit, gets the prefix
//!    `v` (`1st` → `v1st`, `-` → `v_`).
//! 3. A Rust keyword (strict, reserved or weak, any edition) gets the prefix `v_`
//!    (`type` → `v_type`, `self` → `v_self`).
//!
//! Uniqueness ([`Namer`]): a namer starts with the generator's own identifiers of that scope
//! reserved (arguments, outputs, matrices: [`FN_RESERVED`]; module constants:
//! [`CONST_RESERVED`]; types: [`TYPE_RESERVED`]) and hands out each mangled name once; a
//! name already taken gets the first free suffix `_2`, `_3`, … in the order names are
//! requested, which is the description's order, so output is deterministic. Two
//! description names that mangle alike (`a-b`, `a.b`) or a name equal to a generator local
//! (`p_i`, `q_mat`, `m`, `t0`, `s_hip`) therefore always get distinct identifiers.

pub use awr_sym::ident::{is_keyword, snake};
use std::collections::BTreeSet;

/// Identifiers the generator uses inside the functions whose bodies hold description-derived
/// locals (`constraints`, its SIMD lane and batch forms, `p`, `q`, `branch_k`): arguments,
/// outputs, `self`, the instruction-set token `simd` and the kernels' `s`, `c`.
pub const FN_RESERVED: &[&str] = &[
    "self",
    "q",
    "_q",
    "gamma",
    "_gamma",
    "p",
    "q_mat",
    "m",
    "p_i",
    "q_i",
    "ga",
    "qa",
    "pm",
    "qmm",
    "lane_angles",
    "out",
    "simd",
    "s",
    "c",
    "qdot",
    "_qdot",
    "gamma_dot",
    "_gamma_dot",
    "pd",
    "qmd",
];

/// Module-level constants the generator emits (baked parameters must not collide with them).
pub const CONST_RESERVED: &[&str] = &[
    "NAME",
    "SOURCE",
    "PLANAR",
    "NUM_ROWS",
    "NUM_BODY",
    "NUM_JOINTS",
    "NUM_WHEELS",
    "NUM_POSTURE",
    "BODY_NAMES",
    "ROW_NAMES",
    "JOINT_NAMES",
    "WHEEL_NAMES",
    "POSTURE",
    "RATE_LIMITS",
    "ROVER_WHEELS",
    "ROVER_STEERING",
    "ROVER_PASSIVE",
    "SUSPENSION",
    "ROVER_ROWS",
    "ROVER_UNKNOWNS",
];

/// Type names the generated module defines or refers to unqualified (the robot struct must
/// not shadow them).
pub const TYPE_RESERVED: &[&str] = &[
    "Self",
    "Params",
    "PMatrix",
    "QMatrix",
    "Joints",
    "Body",
    "Posture",
    "Gammas",
    "Kernel",
    "PLanes",
    "QLanes",
    "JointsLanes",
    "GammasLanes",
    "BodyLanes",
    "PostureLanes",
    "Result",
    "Default",
    "Option",
    "Some",
    "None",
    "Ok",
    "Err",
    "Debug",
    "Clone",
    "Copy",
    "PartialEq",
    "String",
    "Vec",
    "Box",
    "Send",
    "Sync",
    "Sized",
    "Fn",
    "FnMut",
    "FnOnce",
    "Drop",
    "Iterator",
];

/// A CamelCase type name, never one of [`TYPE_RESERVED`] (those get the suffix `Robot`).
pub fn camel(name: &str) -> String {
    let mut out = String::new();
    let mut up = true;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(if up { c.to_ascii_uppercase() } else { c });
            up = false;
        } else {
            up = true;
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, 'R');
    }
    if TYPE_RESERVED.contains(&out.as_str()) || is_keyword(&out) {
        out.push_str("Robot");
    }
    out
}

/// Hands out unique identifiers.
#[derive(Default)]
pub struct Namer {
    used: BTreeSet<String>,
}

impl Namer {
    /// A namer with `reserved` already taken.
    pub fn reserving(reserved: &[&str]) -> Namer {
        Namer {
            used: reserved.iter().map(|s| s.to_string()).collect(),
        }
    }
    /// A unique identifier derived from `name` ([`snake`], then a suffix if taken).
    pub fn fresh(&mut self, name: &str) -> String {
        self.unique(snake(name))
    }
    /// `base` itself if free, else the first free `base_k`, `k ≥ 2` (`basek` when `base`
    /// ends with `_`, so no `__` appears).
    pub fn unique(&mut self, base: String) -> String {
        let mut n = base.clone();
        let mut k = 2;
        let sep = if base.ends_with('_') { "" } else { "_" };
        while !self.used.insert(n.clone()) {
            n = format!("{base}{sep}{k}");
            k += 1;
        }
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_type_a_module_defines_is_reserved() {
        // The robot struct must not be named like any type the module defines: the SIMD
        // ROAMeR (lane types, steps) and the spatial rocker-bogie (contact angles) define
        // them all; each one besides the robot struct is in TYPE_RESERVED.
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
        for file in ["robots/roamer.yaml", "robots/rocker_bogie.urdf"] {
            let path = std::path::Path::new(root).join(file);
            let (o, _) = awr_model::LoadOptions::for_file(&path).unwrap();
            let robot = awr_model::load(&path, &o).unwrap();
            let model = awr_kin::ConstraintModel::derive(&robot).unwrap();
            let opts = crate::Options {
                sincos: crate::SinCos::Simd,
                ..crate::Options::new(file)
            };
            let text = crate::generate(&model, &opts).unwrap().text;
            let robot_ty = camel(&model.robot);
            let f = syn::parse_file(&text).unwrap();
            // The items are in the module that carries the lint allow.
            let Some(syn::Item::Mod(m)) = f.items.first() else {
                panic!("{file}: no module first")
            };
            let mut seen = 0;
            for item in &m.content.as_ref().unwrap().1 {
                let name = match item {
                    syn::Item::Type(t) => t.ident.to_string(),
                    syn::Item::Struct(s) => s.ident.to_string(),
                    _ => continue,
                };
                seen += 1;
                assert!(
                    name == robot_ty || TYPE_RESERVED.contains(&name.as_str()),
                    "{file}: `{name}` is not reserved"
                );
            }
            assert!(seen >= 8, "{file}: {seen}");
        }
    }

    #[test]
    fn camel_names() {
        assert_eq!(camel("self"), "SelfRobot");
        assert_eq!(camel("params"), "ParamsRobot");
        assert_eq!(camel("diff-drive"), "DiffDrive");
        assert_eq!(camel("3x"), "R3x");
    }

    #[test]
    fn namer_reserves_and_suffixes() {
        let mut n = Namer::reserving(FN_RESERVED);
        assert_eq!(n.fresh("p_i"), "p_i_2");
        assert_eq!(n.fresh("p_i_2"), "p_i_2_2");
        assert_eq!(n.fresh("a-b"), "a_b");
        assert_eq!(n.fresh("a.b"), "a_b_2");
        assert_eq!(n.fresh("a_b_2"), "a_b_2_2");
        assert_eq!(n.fresh("é"), "v_");
        assert_eq!(n.fresh("ü"), "v_2");
    }
}
