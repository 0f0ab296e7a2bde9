//! Mesh wheels: finding a URDF mesh file and measuring a wheel from its vertices.
//!
//! Where a mesh is found (docs/yaml-format.md, "Mesh wheels"):
//! - `package://PKG/PATH`: each `--package-path` directory, then each `ROS_PACKAGE_PATH`
//!   entry (ROS 1), is searched for the package: the directory itself, a folder `PKG` in it,
//!   or a folder one level down, when its name is `PKG` or its `package.xml` says
//!   `<name>PKG</name>`; then `PREFIX/share/PKG` for each `AMENT_PREFIX_PATH` prefix (ROS 2);
//! - `file://PATH`: that path;
//! - anything else: a path, relative to the URDF file's directory when relative.
//!
//! STL (binary and ASCII), COLLADA and Wavefront OBJ are read with `mesh-loader`. The
//! vertices are scaled by the mesh's `scale`, placed by the visual/collision `<origin>` and
//! measured in the wheel joint's frame: radius = the largest distance of a vertex from the
//! joint axis, centre = the middle of the extent along the axis, width = that extent. A mesh
//! is a disk about the axle when the largest distance in each of [`SECTORS`] sectors around
//! the axis is at least [`ROUNDNESS`] of the radius and the extent across the axis is
//! centred on it (within [`off_axle_tolerance`]).

use crate::structure::{Frame, dot, norm};
use crate::{LoadOptions, MAX_LENGTH};
use std::path::{Path, PathBuf};

/// Largest mesh file opened (256 MiB).
pub const MAX_MESH_BYTES: u64 = 256 * 1024 * 1024;
/// Sectors around the axis in the disk check.
pub const SECTORS: usize = 12;
/// The smallest sector radius, relative to the largest, of a disk.
pub const ROUNDNESS: f64 = 0.9;

/// How far (m) the centre of a mesh's extent across the axle may lie from the axle: 1 % of
/// the radius, at least [`LENGTH_TOL`](crate::LENGTH_TOL) (meshes are single precision and
/// exported by hand).
pub fn off_axle_tolerance(radius: f64) -> f64 {
    (0.01 * radius).max(crate::LENGTH_TOL)
}

/// Why a mesh could not be used.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum MeshError {
    /// Not found; the paths tried (as the user and the environment gave them).
    NotFound { looked: Vec<String>, why: String },
    /// Found but unreadable or not a mesh.
    Unreadable { path: String, why: String },
}

impl MeshError {
    /// The message (without the URI, which the caller names).
    pub fn message(&self) -> String {
        match self {
            MeshError::NotFound { looked, why } => {
                if looked.is_empty() {
                    why.clone()
                } else {
                    format!("{why}; looked in: {}", looked.join(", "))
                }
            }
            MeshError::Unreadable { path, why } => format!("cannot read {path}: {why}"),
        }
    }
}

/// The first directory of `dirs` that is (or holds) package `pkg`, and the paths tried.
fn find_package(pkg: &str, dirs: &[PathBuf], looked: &mut Vec<String>) -> Option<PathBuf> {
    for d in dirs {
        let candidates = std::iter::once(d.clone())
            .chain(std::iter::once(d.join(pkg)))
            .chain(
                // One level down: workspaces (`src/<repo>/<pkg>`) keep packages in subfolders.
                std::fs::read_dir(d)
                    .into_iter()
                    .flatten()
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.is_dir())
                    .flat_map(|p| [p.join(pkg), p])
                    .collect::<Vec<_>>(),
            );
        looked.push(d.display().to_string());
        for c in candidates {
            if !c.is_dir() {
                continue;
            }
            let named = c.file_name().is_some_and(|n| n == pkg);
            let xml = std::fs::read_to_string(c.join("package.xml")).ok();
            match xml.as_deref().and_then(package_name) {
                Some(name) if name == pkg => return Some(c),
                Some(_) => {}
                None if named => return Some(c),
                None => {}
            }
        }
    }
    None
}

/// `<name>` of a package.xml.
fn package_name(xml: &str) -> Option<String> {
    let doc = roxmltree::Document::parse(xml).ok()?;
    let name = doc
        .root_element()
        .children()
        .find(|c| c.has_tag_name("name"))?;
    Some(name.text()?.trim().to_string())
}

/// The file a URDF mesh `uri` names; `urdf` is the description's path as the user gave it.
pub(crate) fn resolve(uri: &str, urdf: &str, options: &LoadOptions) -> Result<PathBuf, MeshError> {
    if let Some(rest) = uri.strip_prefix("package://") {
        let Some((pkg, rel)) = rest.split_once('/') else {
            return Err(MeshError::NotFound {
                looked: Vec::new(),
                why: "a package:// URI needs a package and a path (package://PKG/PATH)".into(),
            });
        };
        let mut looked = Vec::new();
        let mut dirs = options.package_paths.clone();
        dirs.extend(options.ros_package_path.iter().cloned());
        if let Some(p) = find_package(pkg, &dirs, &mut looked) {
            return existing(p.join(rel), looked);
        }
        for prefix in &options.ament_prefix_path {
            let p = prefix.join("share").join(pkg);
            looked.push(p.display().to_string());
            if p.is_dir() {
                return existing(p.join(rel), looked);
            }
        }
        let why = if looked.is_empty() {
            format!(
                "package `{pkg}` not found: no --package-path given and ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are empty"
            )
        } else {
            format!("package `{pkg}` not found")
        };
        return Err(MeshError::NotFound { looked, why });
    }
    let path = if let Some(rest) = uri.strip_prefix("file://") {
        PathBuf::from(rest)
    } else if uri.contains("://") {
        return Err(MeshError::NotFound {
            looked: Vec::new(),
            why: "only package://, file:// and plain paths are supported".into(),
        });
    } else {
        let p = Path::new(uri);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            Path::new(urdf)
                .parent()
                .map_or_else(|| p.to_path_buf(), |d| d.join(p))
        }
    };
    existing(path, Vec::new())
}

fn existing(path: PathBuf, mut looked: Vec<String>) -> Result<PathBuf, MeshError> {
    if path.is_file() {
        Ok(path)
    } else {
        looked.push(path.display().to_string());
        Err(MeshError::NotFound {
            looked,
            why: "file not found".into(),
        })
    }
}

/// A mesh measured about a joint axis.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Measured {
    /// Largest distance of a vertex from the axis (m).
    pub radius: f64,
    /// Middle of the extent along the axis (m, from the link origin).
    pub along: f64,
    /// The extent along the axis (m).
    pub width: f64,
    /// Why it is not a disk about the axle (None: it is one).
    pub not_disk: Option<String>,
}

/// Read the vertices of a mesh file (STL, DAE, OBJ by extension, any case).
pub(crate) fn vertices(path: &Path) -> Result<Vec<[f32; 3]>, MeshError> {
    let shown = path.display().to_string();
    let bad = |why: String| MeshError::Unreadable {
        path: shown.clone(),
        why,
    };
    let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
    if meta.len() > MAX_MESH_BYTES {
        return Err(bad(format!(
            "{} bytes, over the {} MiB limit for a mesh",
            meta.len(),
            MAX_MESH_BYTES / (1024 * 1024)
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    vertices_from_slice(&bytes, path).map_err(bad)
}

/// Vertices of mesh bytes; `path` gives the format by its extension.
pub(crate) fn vertices_from_slice(bytes: &[u8], path: &Path) -> Result<Vec<[f32; 3]>, String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let loader = mesh_loader::Loader::default();
    // Messages of the parser name the path it was given: give it the file name only.
    let name = Path::new(path.file_name().unwrap_or_default());
    let scene = match ext.as_str() {
        "stl" => loader.load_stl_from_slice(bytes, name),
        "dae" => loader.load_collada_from_slice(bytes, name),
        // Materials (.mtl) are not needed for a radius: never opened.
        "obj" => loader.load_obj_from_slice_with_reader(bytes, name, |_| {
            Err(std::io::Error::other("materials are not read"))
        }),
        _ => {
            return Err(format!(
                "unknown mesh format `.{ext}`: awr reads .stl, .dae and .obj"
            ));
        }
    }
    .map_err(|e| format!("not a valid {} mesh: {e}", ext.to_ascii_uppercase()))?;
    let out: Vec<[f32; 3]> = scene.meshes.into_iter().flat_map(|m| m.vertices).collect();
    if out.is_empty() {
        return Err("the mesh has no vertices".into());
    }
    if out.iter().flatten().any(|x| !x.is_finite()) {
        return Err("a vertex is NaN or infinite".into());
    }
    Ok(out)
}

/// Measure vertices about `axis` (unit, link frame), the mesh placed by `origin` (link
/// frame) and scaled by `scale`.
pub(crate) fn measure(
    vertices: &[[f32; 3]],
    scale: [f64; 3],
    origin: &Frame,
    axis: [f64; 3],
) -> Measured {
    // An orthonormal pair across the axis.
    let helper = if axis[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = unit(cross(axis, helper));
    let v = cross(axis, u);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut ulo, mut uhi, mut vlo, mut vhi) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    let mut radius: f64 = 0.0;
    let mut sector = [0.0f64; SECTORS];
    for p in vertices {
        let p = origin.point(std::array::from_fn(|i| f64::from(p[i]) * scale[i]));
        let a = dot(p, axis);
        let (x, y) = (dot(p, u), dot(p, v));
        lo = lo.min(a);
        hi = hi.max(a);
        ulo = ulo.min(x);
        uhi = uhi.max(x);
        vlo = vlo.min(y);
        vhi = vhi.max(y);
        let r = x.hypot(y);
        radius = radius.max(r);
        let phi = y.atan2(x).rem_euclid(std::f64::consts::TAU);
        let k = ((phi / std::f64::consts::TAU * SECTORS as f64) as usize).min(SECTORS - 1);
        sector[k] = sector[k].max(r);
    }
    let along = 0.5 * (lo + hi);
    let width = hi - lo;
    let off = norm([0.5 * (ulo + uhi), 0.5 * (vlo + vhi), 0.0]);
    let smallest = sector.iter().copied().fold(f64::INFINITY, f64::min);
    let not_disk = if !(radius > 0.0 && radius <= MAX_LENGTH) {
        Some(format!(
            "its largest distance from the axle is {radius:e} m"
        ))
    } else if off > off_axle_tolerance(radius) {
        Some(format!(
            "it is centred {off:.4} m off the axle (radius {radius:.4} m)"
        ))
    } else if smallest < ROUNDNESS * radius {
        Some(format!(
            "its distance from the axle varies from {smallest:.4} to {radius:.4} m around the axle"
        ))
    } else {
        None
    };
    Measured {
        radius,
        along,
        width,
        not_disk,
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let n = norm(a);
    a.map(|x| x / n)
}

/// A Gazebo plugin or a mesh name that suggests Swedish wheels.
pub(crate) fn says_swedish(name: &str) -> bool {
    let n = name.to_ascii_lowercase();
    n.contains("mecanum") || n.contains("omni")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(n: usize, r: f32, half: f32) -> Vec<[f32; 3]> {
        (0..n)
            .flat_map(|k| {
                let t = k as f32 / n as f32 * std::f32::consts::TAU;
                [
                    [r * t.cos(), r * t.sin(), -half],
                    [r * t.cos(), r * t.sin(), half],
                ]
            })
            .collect()
    }

    #[test]
    fn a_64_gon_is_a_disk_and_a_square_is_not() {
        let m = measure(
            &ring(64, 0.1, 0.02),
            [1.0; 3],
            &Frame::IDENTITY,
            [0.0, 0.0, 1.0],
        );
        assert!(m.not_disk.is_none(), "{m:?}");
        assert!((m.radius - 0.1).abs() < 1e-7 && m.along.abs() < 1e-9);
        assert!((m.width - 0.04).abs() < 1e-7);
        let sq = measure(
            &ring(4, 0.1, 0.02),
            [1.0; 3],
            &Frame::IDENTITY,
            [0.0, 0.0, 1.0],
        );
        assert!(sq.not_disk.is_some(), "{sq:?}");
        // The same ring about an axis across it is no disk.
        let across = measure(
            &ring(64, 0.1, 0.02),
            [1.0; 3],
            &Frame::IDENTITY,
            [1.0, 0.0, 0.0],
        );
        assert!(across.not_disk.is_some(), "{across:?}");
    }

    #[test]
    fn scale_and_origin_are_applied() {
        let origin = Frame::from_xyz_rpy([0.0, 0.03, 0.0], [std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        // Millimetres, cylinder along its z, turned onto -y and moved along y.
        let m = measure(&ring(64, 100.0, 20.0), [1e-3; 3], &origin, [0.0, 1.0, 0.0]);
        assert!(m.not_disk.is_none(), "{m:?}");
        assert!((m.radius - 0.1).abs() < 1e-6, "{m:?}");
        assert!((m.along - 0.03).abs() < 1e-9, "{m:?}");
    }

    #[test]
    fn package_names() {
        assert_eq!(
            package_name("<package format=\"2\"><name> wheels </name></package>").as_deref(),
            Some("wheels")
        );
        assert_eq!(package_name("<package/>"), None);
        assert!(says_swedish("meshes/Mecanum_Left.STL") && !says_swedish("wheel.stl"));
    }
}
