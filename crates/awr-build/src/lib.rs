//! awr-build: generate awr robot modules from a build script, the way prost-build and
//! cxx-build do. A few lines in `build.rs`:
//!
//! ```no_run
//! // the body of `fn main` in build.rs
//! if let Err(e) = awr_build::Builder::new().compile(&["robots/my_robot.urdf"]) {
//!     eprintln!("{e}");
//!     std::process::exit(1);
//! }
//! ```
//!
//! and in the crate (the module is named after the file, `.` → `_`):
//!
//! ```ignore
//! pub mod my_robot {
//!     include!(concat!(env!("OUT_DIR"), "/my_robot_urdf.rs"));
//! }
//! ```
//!
//! The crate needs `nalgebra` and `awr-core` as dependencies (the generated code names them).
//! Files are written to `OUT_DIR` only, and only when their content changed; each input gets
//! a `cargo:rerun-if-changed` line. Errors name the file, the element and the line.
#![warn(missing_docs)]

use awr_model::Diagnostic;
use std::fmt;
use std::path::{Path, PathBuf};

/// A failed generation: the diagnostics of every failing file (file, element, line where
/// known), rendered once by `Display` (`error: file:line: element: message`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Error {
    /// Every problem, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

impl Error {
    fn one(d: Diagnostic) -> Error {
        Error {
            diagnostics: vec![d],
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(
            &awr_model::LoadErrors {
                diagnostics: self.diagnostics.clone(),
            },
            f,
        )
    }
}

impl std::error::Error for Error {}

/// One generated module.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    /// The description file.
    pub source: PathBuf,
    /// Module name (file name with `.` and `-` replaced by `_`).
    pub module: String,
    /// Where the module text was written (or would be).
    pub path: PathBuf,
    /// The module text.
    pub text: String,
}

impl Generated {
    /// The robot struct's name in the module (`Roamer`; what `::default()` builds), for
    /// build scripts that list the modules they generate.
    pub fn robot_type(&self) -> &str {
        self.text
            .lines()
            .find_map(|l| {
                l.trim_start()
                    .strip_prefix("pub struct ")
                    .and_then(|r| r.split_whitespace().next())
                    .filter(|t| *t != "Params")
            })
            .unwrap_or("Robot")
    }
    /// Whether the module has the spatial rover step (implements
    /// `awr_core::rover::SpatialRover`: a spatial robot with wheels, controllers on).
    pub fn has_spatial_rover(&self) -> bool {
        self.text.lines().any(|l| {
            l.trim_start()
                .starts_with("impl ::awr_core::rover::SpatialRover for ")
        })
    }
}

/// The module name of a description file: its file name made an identifier by
/// [`awr_sym::ident::snake`] (`roamer.yaml` → `roamer_yaml`, `my-robot.yaml` →
/// `my_robot_yaml`, `2wd.urdf` → `v2wd_urdf`), the rule of every generated identifier.
pub fn module_name(path: &Path) -> String {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    awr_sym::ident::snake(&name)
}

/// `path` shown relative to `root` with `/` separators (never absolute in output).
pub fn display_path(path: &Path, root: &Path) -> String {
    let rel = path.strip_prefix(root).unwrap_or(path);
    let parts: Vec<String> = rel
        .components()
        .filter_map(|c| match c {
            std::path::Component::Normal(s) => Some(s.to_string_lossy().into_owned()),
            std::path::Component::ParentDir => Some("..".into()),
            _ => None,
        })
        .collect();
    parts.join("/")
}

pub use awr_codegen::SinCos;

/// Load, derive and generate one file; `display` is the path written in the header.
pub fn generate_text(path: &Path, display: &str, bake_params: bool) -> Result<String, Error> {
    generate_text_with(
        path,
        &awr_codegen::Options {
            bake_params,
            ..awr_codegen::Options::new(display)
        },
    )
}

/// [`generate_text`] with every generator option (`options.source` is the path written in
/// the header): parameters baked or not, scalar or vectorized sines and cosines, controller
/// steps or the constraints only.
pub fn generate_text_with(path: &Path, codegen: &awr_codegen::Options) -> Result<String, Error> {
    generate_with_options(
        path,
        codegen,
        &awr_model::LoadOptions::default().with_ros_environment(),
    )
    .map(|(text, _)| text)
}

/// [`generate_text_with`] with load options (package paths, rollers, …) merged with the
/// overlay beside the file; returns the text and the mesh files the wheels were measured
/// from (their paths, for `cargo:rerun-if-changed`). The header lists the meshes' file names.
pub fn generate_with_options(
    path: &Path,
    codegen: &awr_codegen::Options,
    load: &awr_model::LoadOptions,
) -> Result<(String, Vec<PathBuf>), Error> {
    let display = codegen.source.as_str();
    // What a URDF cannot say comes from `<file>.overlay.yaml` beside it (posture joints,
    // mesh wheel radii); a YAML description says it itself. `load` merged over it in
    // awr-model's one order (the CLI's).
    let (options, _) =
        awr_model::LoadOptions::merged_for_file(path, None, load).map_err(|e| Error {
            diagnostics: e.diagnostics,
        })?;
    let robot = awr_model::load(path, &options).map_err(|e| Error {
        diagnostics: e
            .diagnostics
            .into_iter()
            .map(|mut d| {
                d.file = display.to_string();
                d
            })
            .collect(),
    })?;
    let module = awr_codegen::generate_robot(&robot, codegen, display).map_err(Error::one)?;
    let meshes = robot
        .wheels
        .iter()
        .filter_map(|w| w.mesh.as_ref().map(|m| m.path.clone()))
        .collect();
    Ok((module.text, meshes))
}

/// Write `text` to `path` unless it already holds exactly that; returns whether it wrote.
pub fn write_if_changed(path: &Path, text: &str) -> std::io::Result<bool> {
    if std::fs::read(path).is_ok_and(|old| old == text.as_bytes()) {
        return Ok(false);
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, text)?;
    Ok(true)
}

/// The build-script driver.
#[derive(Debug, Clone, Default)]
pub struct Builder {
    out_dir: Option<PathBuf>,
    root: Option<PathBuf>,
    bake_params: bool,
    no_controllers: bool,
    sincos: SinCos,
    quiet: bool,
    package_paths: Vec<PathBuf>,
}

impl Builder {
    /// Defaults: write to `OUT_DIR`, paths shown relative to `CARGO_MANIFEST_DIR`.
    pub fn new() -> Builder {
        Builder::default()
    }
    /// Write somewhere else than `OUT_DIR`.
    pub fn out_dir(mut self, dir: impl Into<PathBuf>) -> Builder {
        self.out_dir = Some(dir.into());
        self
    }
    /// Show source paths relative to this directory in the generated headers.
    pub fn source_root(mut self, dir: impl Into<PathBuf>) -> Builder {
        self.root = Some(dir.into());
        self
    }
    /// Bake parameters in as constants (default: a runtime `Params` struct).
    pub fn bake_params(mut self, yes: bool) -> Builder {
        self.bake_params = yes;
        self
    }
    /// Emit the controller steps and the `awr_core::Controller` impl (default `true`);
    /// `false` generates the constraints only.
    pub fn controllers(mut self, yes: bool) -> Builder {
        self.no_controllers = !yes;
        self
    }
    /// Scalar (`awr_core::sin_cos` per angle) or vectorized (`awr_core::sin_cos_n` per
    /// function) sines and cosines (default: [`SinCos::default`]).
    pub fn sincos(mut self, mode: SinCos) -> Builder {
        self.sincos = mode;
        self
    }
    /// A directory searched for the packages of `package://` meshes (repeatable; relative
    /// to the crate's manifest directory), before `ROS_PACKAGE_PATH` and
    /// `AMENT_PREFIX_PATH`, which are read from the environment.
    pub fn package_path(mut self, dir: impl Into<PathBuf>) -> Builder {
        self.package_paths.push(dir.into());
        self
    }
    /// Do not print `cargo:` lines (for use outside build scripts).
    pub fn quiet(mut self, yes: bool) -> Builder {
        self.quiet = yes;
        self
    }
    /// Generate a module per file; all files are tried and all errors reported together.
    pub fn compile<P: AsRef<Path>>(&self, files: &[P]) -> Result<Vec<Generated>, Error> {
        let manifest = std::env::var_os("CARGO_MANIFEST_DIR")
            .map(PathBuf::from)
            .unwrap_or_default();
        let out_dir = match (&self.out_dir, std::env::var_os("OUT_DIR")) {
            (Some(d), _) => d.clone(),
            (None, Some(d)) => PathBuf::from(d),
            (None, None) => {
                return Err(Error::one(
                    Diagnostic::error(
                        "awr-build",
                        None,
                        "environment variable `OUT_DIR`",
                        "is not set",
                    )
                    .with_help("call awr-build from a build script, or set out_dir"),
                ));
            }
        };
        let root = self.root.clone().unwrap_or(manifest.clone());
        let root_abs = if root.is_absolute() {
            root.clone()
        } else {
            manifest.join(&root)
        };
        let mut out = Vec::new();
        // Two files with one module name would write one `OUT_DIR` file: neither is
        // generated, and the diagnostic names both.
        let abs: Vec<PathBuf> = files
            .iter()
            .map(|f| normalize(&manifest.join(f.as_ref())))
            .collect();
        let (mut diagnostics, colliding) = module_collisions(&abs, &root_abs);
        if !self.quiet {
            // Mesh wheels are searched there.
            println!("cargo:rerun-if-env-changed=ROS_PACKAGE_PATH");
            println!("cargo:rerun-if-env-changed=AMENT_PREFIX_PATH");
        }
        for (i, f) in files.iter().enumerate() {
            let f = f.as_ref();
            if colliding.contains(&i) {
                continue;
            }
            let abs = if f.is_absolute() {
                f.to_path_buf()
            } else {
                manifest.join(f)
            };
            if !self.quiet {
                println!("cargo:rerun-if-changed={}", abs.display());
                let overlay = abs.with_extension("overlay.yaml");
                if overlay.is_file() {
                    println!("cargo:rerun-if-changed={}", overlay.display());
                }
            }
            let display = display_path(&normalize(&abs), &normalize(&root_abs));
            let options = awr_codegen::Options {
                bake_params: self.bake_params,
                controllers: !self.no_controllers,
                sincos: self.sincos,
                ..awr_codegen::Options::new(display.clone())
            };
            let mut load = awr_model::LoadOptions::default().with_ros_environment();
            load.package_paths = self
                .package_paths
                .iter()
                .map(|p| {
                    if p.is_absolute() {
                        p.clone()
                    } else {
                        manifest.join(p)
                    }
                })
                .collect();
            match generate_with_options(&abs, &options, &load) {
                Ok((text, meshes)) => {
                    if !self.quiet {
                        for m in &meshes {
                            println!("cargo:rerun-if-changed={}", m.display());
                        }
                    }
                    let module = module_name(f);
                    let path = out_dir.join(format!("{module}.rs"));
                    if let Err(e) = write_if_changed(&path, &text) {
                        diagnostics.push(Diagnostic::error(
                            &path.display().to_string(),
                            None,
                            "generated module",
                            &format!("cannot write: {e}"),
                        ));
                    }
                    out.push(Generated {
                        source: f.to_path_buf(),
                        module,
                        path,
                        text,
                    });
                }
                Err(e) => diagnostics.extend(e.diagnostics),
            }
        }
        if diagnostics.is_empty() {
            Ok(out)
        } else {
            Err(Error { diagnostics })
        }
    }
}

/// Files whose module names clash (`a/x.yaml` and `b/x.yaml`, `my-robot.yaml` and
/// `my_robot.yaml`: [`module_name`] maps both to one name, so one would overwrite the
/// other's generated file): an error per clash naming both files (shown relative to
/// `root`), and the indices of every file involved. The same file listed twice is no clash.
fn module_collisions(files: &[PathBuf], root: &Path) -> (Vec<Diagnostic>, Vec<usize>) {
    let mut groups: std::collections::BTreeMap<String, Vec<usize>> = Default::default();
    for (i, f) in files.iter().enumerate() {
        groups.entry(module_name(f)).or_default().push(i);
    }
    let (mut diagnostics, mut colliding) = (Vec::new(), Vec::new());
    for (module, members) in groups {
        let first = &files[members[0]];
        let mut others: Vec<&PathBuf> = Vec::new();
        for &i in &members[1..] {
            if files[i] != *first && !others.contains(&&files[i]) {
                others.push(&files[i]);
            }
        }
        if others.is_empty() {
            continue;
        }
        let a = display_path(first, root);
        for other in others {
            let b = display_path(other, root);
            diagnostics.push(
                Diagnostic::error(
                    &b,
                    None,
                    &format!("generated module `{module}`"),
                    &format!(
                        "`{a}` and `{b}` both generate `{module}.rs`: one would overwrite the other"
                    ),
                )
                .with_help(
                    "rename one of the files (the module name is the file name made an identifier: letters lowercased, every other character than a letter or digit `_`)",
                ),
            );
        }
        colliding.extend(members);
    }
    colliding.sort_unstable();
    (diagnostics, colliding)
}

/// Resolve `.` and `..` lexically (no filesystem access, so no symlink surprises).
fn normalize(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            c => out.push(c.as_os_str()),
        }
    }
    out
}

/// For build scripts: the value of `result`, or its error printed to standard error (after
/// `error: {what}: ` when `what` is not empty) and the build script ended with status 1,
/// which cargo reports with the message. [`Builder::compile`]'s error holds every
/// diagnostic, so `or_exit(builder.compile(&files), "")` prints them all.
pub fn or_exit<T, E: std::fmt::Display>(result: Result<T, E>, what: &str) -> T {
    match result {
        Ok(v) => v,
        Err(e) => {
            if what.is_empty() {
                eprintln!("{e}");
            } else {
                eprintln!("error: {what}: {e}");
            }
            std::process::exit(1)
        }
    }
}

/// For build scripts: the description files of `dir` ([`descriptions_in`]), with cargo told
/// to run the script again when the directory changes; an unreadable directory ends the
/// script with its error ([`or_exit`]).
pub fn watch_descriptions(dir: &Path) -> Vec<PathBuf> {
    println!("cargo:rerun-if-changed={}", dir.display());
    or_exit(descriptions_in(dir), &dir.display().to_string())
}

/// Description files (`.urdf`, `.yaml`, `.yml`, not overlays) in a directory, sorted.
pub fn descriptions_in(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.to_string_lossy();
            matches!(
                p.extension().and_then(|e| e.to_str()),
                Some("urdf" | "yaml" | "yml")
            ) && !name.ends_with(".overlay.yaml")
        })
        .collect();
    files.sort();
    Ok(files)
}

/// What [`sync`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SyncMode {
    /// Write the checked-in copies.
    Write,
    /// Only compare; report what is stale.
    Check,
}

/// What [`sync`] found: the checked-in copies that differ from what the generator writes
/// now, those that do not exist, and files no description produces. In
/// [`SyncMode::Write`] mode each has been fixed (written, or the extra one removed).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct SyncReport {
    /// Generated modules compared (one per description).
    pub modules: usize,
    /// Copies whose text differs from the generator's.
    pub stale: Vec<String>,
    /// Copies that do not exist.
    pub missing: Vec<String>,
    /// `.rs` files in the destination that no description produces.
    pub extra: Vec<String>,
}

impl SyncReport {
    /// Every copy exists and is current, and there is nothing extra.
    pub fn is_current(&self) -> bool {
        self.stale.is_empty() && self.missing.is_empty() && self.extra.is_empty()
    }

    /// One line per kind of difference, in the words of `mode`: `stale: a.rs` /
    /// `missing: b.rs` / `extra (no description produces it): c.rs` when checking;
    /// `rewrote` / `wrote` / `removed` when writing. Empty when current.
    pub fn lines(&self, mode: SyncMode) -> Vec<String> {
        let words = match mode {
            SyncMode::Check => ["stale", "missing", "extra (no description produces it)"],
            SyncMode::Write => [
                "rewrote (stale)",
                "wrote (missing)",
                "removed (no description produces it)",
            ],
        };
        [&self.stale, &self.missing, &self.extra]
            .iter()
            .zip(words)
            .filter(|(files, _)| !files.is_empty())
            .map(|(files, word)| format!("{word}: {}", files.join(", ")))
            .collect()
    }
}

/// Keep checked-in copies of the generated modules of every description in `robots` in
/// `dest` (`cargo xtask generate`): compare each with the generator's text and, in
/// [`SyncMode::Write`] mode, write the stale and missing ones and remove the extra ones.
pub fn sync(robots: &Path, root: &Path, dest: &Path, mode: SyncMode) -> Result<SyncReport, Error> {
    let io = |e: std::io::Error, p: &Path| {
        Error::one(Diagnostic::error(
            &p.display().to_string(),
            None,
            "file",
            &e.to_string(),
        ))
    };
    let files = descriptions_in(robots).map_err(|e| io(e, robots))?;
    let mut report = SyncReport::default();
    let normalized: Vec<PathBuf> = files.iter().map(|f| normalize(f)).collect();
    let (mut diagnostics, colliding) = module_collisions(&normalized, &normalize(root));
    let mut expected = Vec::new();
    for (_, f) in files
        .iter()
        .enumerate()
        .filter(|(i, _)| !colliding.contains(i))
    {
        let display = display_path(&normalize(f), &normalize(root));
        let text = match generate_text(f, &display, false) {
            Ok(t) => t,
            Err(e) => {
                diagnostics.extend(e.diagnostics);
                continue;
            }
        };
        let name = format!("{}.rs", module_name(f));
        let path = dest.join(&name);
        expected.push(name.clone());
        report.modules += 1;
        let differs = match std::fs::read(&path) {
            Ok(old) if old == text.as_bytes() => false,
            Ok(_) => {
                report.stale.push(name);
                true
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                report.missing.push(name);
                true
            }
            Err(e) => return Err(io(e, &path)),
        };
        if differs && mode == SyncMode::Write {
            write_if_changed(&path, &text).map_err(|e| io(e, &path))?;
        }
    }
    if let Ok(entries) = std::fs::read_dir(dest) {
        let mut extra: Vec<String> = entries
            .filter_map(|e| e.ok().map(|e| e.file_name().to_string_lossy().into_owned()))
            .filter(|n| n.ends_with(".rs") && !expected.contains(n))
            .collect();
        extra.sort();
        for n in extra {
            if mode == SyncMode::Write {
                let p = dest.join(&n);
                std::fs::remove_file(&p).map_err(|e| io(e, &p))?;
            }
            report.extra.push(n);
        }
    }
    if diagnostics.is_empty() {
        Ok(report)
    } else {
        Err(Error { diagnostics })
    }
}
