//! Load options: what a URDF cannot say, given on the command line or in an overlay file.
//!
//! An overlay is a small YAML file (see `docs/yaml-format.md`, "Overlays"):
//!
//! ```yaml
//! wheels:            # radius of mesh wheels, by wheel joint
//!   left_wheel_joint: 0.09
//! posture_joints: [hip_1, hip_2, hip_3]
//! ```

use crate::LoadErrors;
use crate::error::Diagnostic;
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

/// Options of a load.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// Explicit wheels (`--wheel JOINT=RADIUS`, overlay `wheels:`).
    pub wheels: Vec<WheelOverride>,
    /// Posture joints by name (`--posture JOINT`, overlay `posture_joints:`).
    pub posture_joints: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OverlayFile {
    #[serde(default)]
    wheels: BTreeMap<String, f64>,
    #[serde(default)]
    posture_joints: Vec<String>,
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
        let o: OverlayFile = serde_yaml::from_str(text).map_err(|e| {
            LoadErrors::single(Diagnostic::error(
                file,
                e.location().map(|l| l.line()),
                "overlay",
                &e.to_string(),
            ))
        })?;
        let lines = crate::locate::Lines::new(text);
        let mut bad = Vec::new();
        for (joint, &radius) in &o.wheels {
            if !(radius > 0.0 && radius <= crate::MAX_LENGTH) {
                bad.push(Diagnostic::error(
                    file,
                    lines.word_line(joint, 1),
                    &format!("joint `{joint}`"),
                    &format!(
                        "overlay wheel radius {radius} must be positive and at most {:e} m",
                        crate::MAX_LENGTH
                    ),
                ));
            }
        }
        if !bad.is_empty() {
            return Err(LoadErrors { diagnostics: bad });
        }
        for (joint, radius) in o.wheels {
            self.wheels.push(WheelOverride { joint, radius });
        }
        self.posture_joints.extend(o.posture_joints);
        Ok(())
    }
}
