//! awr-codegen: from a derived [`ConstraintModel`] to the text of a specialized Rust module.
//! Pure: no IO. Tokens are built with `quote`, formatted with `syn::parse_file` and
//! `prettyplease::unparse`, and prefixed with a `// @generated` header naming the source
//! file and the operation counts of each function.
//!
//! The module holds the names and sizes as constants, a `Params` struct (or the parameters
//! baked in as constants), the robot struct with `constraints`, `p`, `q` and one function
//! per branch — each a straight-line program from awr-sym with every `sin_cos` computed
//! once and structural zeros never computed — and an implementation of
//! `awr_core::ConstraintSystem`. The text is meant to be `include!`d inside a `mod`.
//!
//! Hygiene: parameters, joint coordinates and contact angles are distinct symbols
//! ([`awr_sym::Kind`]), so equal names never share a variable; every identifier made from a
//! description name is mangled and made unique against the generator's own names as
//! described in the `names` module: ASCII lowercased, Greek letters spelled out, other
//! characters `_`, a `v` prefix before a digit or where no letter remains, `v_` before a
//! keyword, then `_2`, `_3`, … where taken (generator locals such as `p`, `q_mat`, `m`,
//! `p_i`, `q_i` are reserved first). Robot type names that would shadow a type the module
//! uses (`Params`, `Result`, `Self`, …) get the suffix `Robot`.
#![warn(missing_docs)]

mod control;
mod emit;
mod module;
mod names;
mod rover;

use awr_kin::ConstraintModel;
use awr_sym::OpCounts;

/// How generated functions evaluate their sines and cosines.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum SinCos {
    /// One `awr_core::sin_cos` (libm's `sincos`) per angle, where the program needs it.
    #[default]
    Scalar,
    /// Every angle of a function that is an input (joint, contact angle, parameter) in one
    /// vector sin/cos call at the top of the function (SIMD lanes); the angle sums built
    /// from them by angle addition follow as before. Angles computed inside the program
    /// (none in today's models) keep the scalar call. `constraints`, `constraints_batch`
    /// and `eval_into` run through `awr_core::simd::dispatch` (the body compiled for AVX2
    /// and FMA where the CPU has them), and the module gains the lane functions
    /// `constraints_lanes`, `constraints_lanes_with`, `constraints_batch_lanes` and the
    /// types `PLanes`, `QLanes`, `JointsLanes` (docs/simd.md).
    Simd,
}

impl SinCos {
    /// The name used on the command line (`scalar`, `simd`).
    pub fn name(self) -> &'static str {
        match self {
            SinCos::Scalar => "scalar",
            SinCos::Simd => "simd",
        }
    }
}

impl std::str::FromStr for SinCos {
    type Err = String;
    fn from_str(s: &str) -> Result<SinCos, String> {
        match s {
            "scalar" => Ok(SinCos::Scalar),
            "simd" => Ok(SinCos::Simd),
            _ => Err(format!("unknown sin/cos mode `{s}` (scalar, simd)")),
        }
    }
}

/// Generator options.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The description file as it should appear in the header (a relative path).
    pub source: String,
    /// Bake the parameters in as constants instead of a runtime `Params` struct.
    pub bake_params: bool,
    /// Emit the controller steps of every family the robot admits and the
    /// `awr_core::Controller` impl (default); `false` emits the constraints only.
    pub controllers: bool,
    /// Scalar or vectorized sines and cosines (default: [`SinCos::default`], the faster
    /// on the project's machine, BENCHMARKS.md).
    pub sincos: SinCos,
    /// Mesh files the wheel radii were measured from, by file name only (no directories:
    /// the header must not depend on the machine); listed in the header.
    pub meshes: Vec<String>,
}

impl Options {
    /// Options for a source path, with a runtime `Params` struct.
    pub fn new(source: impl Into<String>) -> Options {
        Options {
            source: source.into(),
            bake_params: false,
            controllers: true,
            sincos: SinCos::default(),
            meshes: Vec::new(),
        }
    }

    /// These options with [`meshes`](Options::meshes) set to the file names of the meshes
    /// `robot`'s wheels were measured from.
    pub fn measured_meshes(mut self, robot: &awr_model::Robot) -> Options {
        self.meshes.clear();
        for m in robot.wheels.iter().filter_map(|w| w.mesh.as_ref()) {
            let name = m.file_name();
            if !self.meshes.contains(&name) {
                self.meshes.push(name);
            }
        }
        self
    }
}

/// Why generation failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CodegenError {
    /// The straight-line program could not be built.
    #[error("{0}")]
    Program(#[from] awr_sym::SlpError),
    /// The emitted tokens did not parse (a generator bug; the message says where).
    #[error("generated code does not parse: {0}")]
    Syntax(String),
    /// The source path is absolute; generated files must not depend on the machine.
    #[error("source path `{0}` is absolute: give it relative to the project root")]
    AbsolutePath(String),
}

impl CodegenError {
    /// The diagnostic of this error for the description file `file`.
    pub fn diagnostic(&self, file: &str) -> awr_model::Diagnostic {
        let d = awr_model::Diagnostic::error(file, None, "code generation", &self.to_string());
        match self {
            CodegenError::Syntax(_) => {
                d.with_help("a generator bug: please report it with the file")
            }
            _ => d,
        }
    }
}

/// A generated module.
#[derive(Debug, Clone, PartialEq)]
pub struct Module {
    /// The formatted module text.
    pub text: String,
    /// Operation counts per generated function.
    pub counts: Vec<(String, OpCounts)>,
    /// The module has the lane functions (`constraints_lanes`, `…_step_lanes`): asked for
    /// with [`SinCos::Simd`] and the robot has two or more input angles.
    pub lanes: bool,
}

/// The private module of a generated file that holds its items (re-exported with
/// `pub use self::awr_generated::*`), so one lint allow covers them all.
pub const INNER_MODULE: &str = "awr_generated";

/// The generator's name and version, as written in headers.
pub const GENERATOR: &str = concat!("awr-codegen ", env!("CARGO_PKG_VERSION"));

/// Derive `robot`'s constraint model and generate its module with `options`, the meshes
/// its wheels were measured from listed ([`Options::measured_meshes`]): what `awr
/// generate`, awr-build and the Python binding run. An error is one diagnostic naming
/// `file` (the description as the user should read it).
pub fn generate_robot(
    robot: &awr_model::Robot,
    options: &Options,
    file: &str,
) -> Result<Module, awr_model::Diagnostic> {
    let model = ConstraintModel::derive(robot).map_err(|e| e.diagnostic(file))?;
    let options = options.clone().measured_meshes(robot);
    generate(&model, &options).map_err(|e| e.diagnostic(file))
}

/// Generate the module of a model.
pub fn generate(model: &ConstraintModel, options: &Options) -> Result<Module, CodegenError> {
    let src = &options.source;
    if src.starts_with('/') || src.contains(":\\") || src.starts_with('\\') {
        return Err(CodegenError::AbsolutePath(src.clone()));
    }
    let emit::Emitted {
        tokens,
        counts,
        lanes,
    } = module::module(model, options)?;
    // Names reach the `//` header verbatim; a control character (a newline) must not end
    // the comment.
    let safe = |s: &str| -> String {
        s.chars()
            .map(|c| {
                if c.is_control() {
                    c.escape_unicode().to_string()
                } else {
                    c.to_string()
                }
            })
            .collect()
    };
    let src = &safe(src);
    let mut file: syn::File =
        syn::parse2(tokens).map_err(|e| CodegenError::Syntax(e.to_string()))?;
    // One blanket lint allow for the whole module, so a crate that `include!`s it can lint
    // itself pedantically. An `include!`d file cannot carry an inner `#![allow]`, so the
    // items live in one private module with the allow on it, re-exported: the including
    // module sees exactly the items it would see without the wrapper.
    let items = std::mem::take(&mut file.items);
    let inner = syn::Ident::new(INNER_MODULE, proc_macro2::Span::call_site());
    file.items = vec![
        syn::parse_quote! {
            #[allow(
                clippy::all,
                clippy::pedantic,
                clippy::nursery,
                clippy::restriction,
                missing_docs,
                unused,
                unreachable_pub
            )]
            mod #inner {
                #(#items)*
            }
        },
        syn::parse_quote! {
            #[allow(unused_imports)]
            pub use self::#inner::*;
        },
    ];
    let body = prettyplease::unparse(&file);
    let mut text = String::new();
    text.push_str(&format!(
        "// @generated by {GENERATOR} from {src}; do not edit.\n"
    ));
    text.push_str(
        "// awr-build regenerates it on every build where the description changed; `awr generate` prints it.\n",
    );
    text.push_str(&format!(
        "// Robot `{}`, {}.\n",
        safe(&model.robot),
        if model.layout.planar {
            "planar"
        } else {
            "spatial"
        }
    ));
    if !options.meshes.is_empty() {
        let names: Vec<String> = options.meshes.iter().map(|m| safe(m)).collect();
        text.push_str(&format!(
            "// Wheel radii measured from the meshes: {}.\n",
            names.join(", ")
        ));
    }
    if options.sincos != SinCos::default() {
        text.push_str(&format!(
            "// Sines and cosines: {} (`--sincos {}`).\n",
            match (options.sincos, lanes) {
                (SinCos::Scalar, _) => "one `awr_core::sin_cos` per angle",
                (SinCos::Simd, true) => "one `awr_core::sin_cos_n` per function, lane functions",
                (SinCos::Simd, false) =>
                    "no function has two or more input angles, so each keeps the scalar \
                     `awr_core::sin_cos` and there are no lane functions",
            },
            options.sincos.name()
        ));
    }
    text.push_str("// Operation counts:\n");
    for (name, c) in &counts {
        text.push_str(&format!("//   {name}: {c}\n"));
    }
    text.push('\n');
    text.push_str(&body);
    Ok(Module {
        text,
        counts,
        lanes,
    })
}
