//! Load options: what a URDF cannot say, given on the command line or in an overlay file.
//!
//! An overlay is a small YAML file (see `docs/yaml-format.md`, "Overlays"):
//!
//! ```yaml
//! wheels:            # radius of mesh wheels, by wheel joint
//!   left_wheel_joint: 0.09
//! rollers:           # Swedish wheels: roller angle (rad), by wheel joint
//!   front_left_wheel_joint: pi/4
//! posture_joints: [hip_1, hip_2, hip_3]
//! ```
//!
//! Mesh files are searched in the package paths (`--package-path`) and the ROS environment
//! ([`LoadOptions::with_ros_environment`]); see the `mesh` module.

use crate::LoadErrors;
use crate::error::Diagnostic;
use crate::spans::{Entries, line_of};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// A wheel radius given by the user for a joint whose link has no usable geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelOverride {
    /// The wheel joint's name.
    pub joint: String,
    /// The radius (m).
    pub radius: f64,
}

/// A Swedish (mecanum, omni) wheel declared by the user: a URDF cannot say it.
#[derive(Debug, Clone, PartialEq)]
pub struct RollerOverride {
    /// The wheel joint's name.
    pub joint: String,
    /// Roller angle α (rad): 0 omni, ±π/4 mecanum (docs/conventions.md).
    pub angle: f64,
}

/// Options of a load.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// Explicit wheels (`--wheel JOINT=RADIUS`, overlay `wheels:`).
    pub wheels: Vec<WheelOverride>,
    /// Swedish wheels (`--roller JOINT=ANGLE`, overlay `rollers:`).
    pub rollers: Vec<RollerOverride>,
    /// Posture joints by name (`--posture JOINT`, overlay `posture_joints:`).
    pub posture_joints: Vec<String>,
    /// Directories searched first for `package://` meshes (`--package-path DIR`), each
    /// like a `ROS_PACKAGE_PATH` entry.
    pub package_paths: Vec<std::path::PathBuf>,
    /// `ROS_PACKAGE_PATH` entries (ROS 1), searched after `package_paths`.
    pub ros_package_path: Vec<std::path::PathBuf>,
    /// `AMENT_PREFIX_PATH` prefixes (ROS 2): a package is `PREFIX/share/PKG`.
    pub ament_prefix_path: Vec<std::path::PathBuf>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Angle {
    Number(f64),
    Text(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OverlayFile {
    #[serde(default)]
    wheels: Entries<f64>,
    #[serde(default)]
    rollers: Entries<Angle>,
    #[serde(default)]
    posture_joints: Vec<String>,
}

/// A roller angle: a number of radians or a constant such as `pi/4`, `-pi/4`.
fn parse_angle(text: &str) -> Result<f64, String> {
    match crate::parse_value(text)? {
        crate::Value::Const(a) if a.abs() <= std::f64::consts::PI => match crate::roller_problem(a)
        {
            Some(why) => Err(why),
            None => Ok(a),
        },
        crate::Value::Const(a) => Err(format!("roller angle {a} rad is outside [-pi, pi]")),
        crate::Value::Param { .. } => Err(format!(
            "`{text}`: a roller angle is a number of radians (or pi/4-style), not a parameter"
        )),
    }
}

impl LoadOptions {
    /// Parse `JOINT=RADIUS`.
    pub fn parse_wheel_flag(s: &str) -> Result<WheelOverride, String> {
        let (j, r) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}`: expected JOINT=RADIUS"))?;
        let radius: f64 = r
            .trim()
            .parse()
            .map_err(|_| format!("`{s}`: radius `{r}` is not a number"))?;
        if !(radius > 0.0 && radius <= crate::MAX_LENGTH) {
            return Err(format!(
                "`{s}`: the radius must be positive and at most {:e} m",
                crate::MAX_LENGTH
            ));
        }
        Ok(WheelOverride {
            joint: j.trim().to_string(),
            radius,
        })
    }

    /// Parse `JOINT=ANGLE` (radians; `pi/4` and `-pi/4` are accepted).
    pub fn parse_roller_flag(s: &str) -> Result<RollerOverride, String> {
        let (j, a) = s
            .split_once('=')
            .ok_or_else(|| format!("`{s}`: expected JOINT=ANGLE"))?;
        let angle = parse_angle(a).map_err(|e| format!("`{s}`: {e}"))?;
        Ok(RollerOverride {
            joint: j.trim().to_string(),
            angle,
        })
    }

    /// These options with `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH` read from the
    /// environment (what the CLI and awr-build do; tests set the fields instead).
    pub fn with_ros_environment(mut self) -> LoadOptions {
        let split = |name: &str| -> Vec<std::path::PathBuf> {
            std::env::var_os(name)
                .map(|v| {
                    std::env::split_paths(&v)
                        .filter(|p| !p.as_os_str().is_empty())
                        .collect()
                })
                .unwrap_or_default()
        };
        self.ros_package_path = split("ROS_PACKAGE_PATH");
        self.ament_prefix_path = split("AMENT_PREFIX_PATH");
        self
    }

    /// The options awr-build and the CLI use for a description file: `<file>.overlay.yaml`
    /// merged in when the file is a URDF and the overlay exists (a YAML description says
    /// everything itself). Returns the overlay used, if any.
    pub fn for_file(path: &Path) -> Result<(LoadOptions, Option<std::path::PathBuf>), LoadErrors> {
        let mut options = LoadOptions::default();
        let overlay = path.with_extension("overlay.yaml");
        if path.extension().is_some_and(|e| e == "urdf") && overlay.is_file() {
            options.add_overlay(&overlay)?;
            return Ok((options, Some(overlay)));
        }
        Ok((options, None))
    }

    /// The options for loading `path`, merged in the one order the CLI and awr-build
    /// share (docs/yaml-format.md, "Overlays for URDF files"):
    ///
    /// 1. the overlay: `overlay` when given, else `<file>.overlay.yaml` beside a URDF
    ///    ([`Self::for_file`]);
    /// 2. `explicit`'s wheel radii and roller angles over the overlay's: a joint named in
    ///    both keeps `explicit`'s value (the command line wins over a file);
    /// 3. posture joints: the overlay's, then `explicit`'s that it does not list;
    /// 4. mesh search paths: `explicit`'s package paths, `ROS_PACKAGE_PATH` and
    ///    `AMENT_PREFIX_PATH` entries (an overlay has none).
    ///
    /// Returns the overlay used, if any.
    pub fn merged_for_file(
        path: &Path,
        overlay: Option<&Path>,
        explicit: &LoadOptions,
    ) -> Result<(LoadOptions, Option<std::path::PathBuf>), LoadErrors> {
        let (mut options, used) = match overlay {
            Some(o) => {
                let mut options = LoadOptions::default();
                options.add_overlay(o)?;
                (options, Some(o.to_path_buf()))
            }
            None => LoadOptions::for_file(path)?,
        };
        options
            .wheels
            .retain(|w| !explicit.wheels.iter().any(|e| e.joint == w.joint));
        options.wheels.extend(explicit.wheels.iter().cloned());
        options
            .rollers
            .retain(|r| !explicit.rollers.iter().any(|e| e.joint == r.joint));
        options.rollers.extend(explicit.rollers.iter().cloned());
        for j in &explicit.posture_joints {
            if !options.posture_joints.contains(j) {
                options.posture_joints.push(j.clone());
            }
        }
        options.package_paths = explicit.package_paths.clone();
        options.ros_package_path = explicit.ros_package_path.clone();
        options.ament_prefix_path = explicit.ament_prefix_path.clone();
        Ok((options, used))
    }

    /// Merge an overlay file into these options.
    pub fn add_overlay(&mut self, path: &Path) -> Result<(), LoadErrors> {
        let display = path.to_string_lossy().into_owned();
        let text = std::fs::read_to_string(path).map_err(|e| {
            LoadErrors::single(Diagnostic::error(
                &display,
                None,
                "overlay",
                &format!("cannot read: {e}"),
            ))
        })?;
        self.add_overlay_str(&display, &text)
    }

    /// Merge overlay text into these options; `file` names it in messages. Every radius
    /// must be a positive length of at most [`MAX_LENGTH`](crate::MAX_LENGTH) metres.
    pub fn add_overlay_str(&mut self, file: &str, text: &str) -> Result<(), LoadErrors> {
        let o: OverlayFile = crate::spans::from_str(text).map_err(|e| {
            LoadErrors::single(Diagnostic::error(file, e.line, "overlay", &e.message))
        })?;
        let mut bad = Vec::new();
        // By joint name, the order the options always had.
        let wheels: BTreeMap<&str, (f64, Option<usize>)> = o
            .wheels
            .0
            .iter()
            .map(|(k, r)| (k.value.as_str(), (*r, line_of(k))))
            .collect();
        let angles: BTreeMap<&str, (&Angle, Option<usize>)> = o
            .rollers
            .0
            .iter()
            .map(|(k, a)| (k.value.as_str(), (a, line_of(k))))
            .collect();
        for (joint, &(radius, line)) in &wheels {
            if !(radius > 0.0 && radius <= crate::MAX_LENGTH) {
                bad.push(Diagnostic::error(
                    file,
                    line,
                    &format!("joint `{joint}`"),
                    &format!(
                        "overlay wheel radius {radius} must be positive and at most {:e} m",
                        crate::MAX_LENGTH
                    ),
                ));
            }
        }
        let mut rollers = Vec::new();
        for (joint, &(angle, line)) in &angles {
            let a = match angle {
                Angle::Number(a) if a.is_finite() && a.abs() <= std::f64::consts::PI => Ok(*a),
                Angle::Number(a) => Err(format!("roller angle {a} rad is outside [-pi, pi]")),
                Angle::Text(t) => parse_angle(t),
            };
            match a {
                Ok(angle) => rollers.push(RollerOverride {
                    joint: joint.to_string(),
                    angle,
                }),
                Err(m) => bad.push(Diagnostic::error(
                    file,
                    line,
                    &format!("joint `{joint}`"),
                    &format!("overlay roller: {m}"),
                )),
            }
        }
        if !bad.is_empty() {
            return Err(LoadErrors { diagnostics: bad });
        }
        for (joint, (radius, _)) in wheels {
            self.wheels.push(WheelOverride {
                joint: joint.to_string(),
                radius,
            });
        }
        self.rollers.extend(rollers);
        self.posture_joints.extend(o.posture_joints);
        Ok(())
    }
}
