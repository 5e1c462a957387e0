//! Assemblies read from files: a folder of part files (natural order or a manifest) or one
//! glTF file with a node per part, in metres. What the parts show is `dhx-cad`'s.

use crate::MeshError;
use crate::gltf_read::load_gltf;
use crate::mesh::Part;
use crate::part_file::{load_part, validate};
use rayon::prelude::*;
use serde::Deserialize;
use std::path::Path;

/// What the manifest (`assembly.toml` or `assembly.json` in the folder) may say; any other
/// key is an error, so a typo is not silently ignored.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// `"m"`, `"mm"`, `"cm"` or `"in"` (STL and OBJ carry no unit).
    #[serde(default)]
    pub units: Option<String>,
    /// Part files, base to tip (default: the folder's part files in natural order).
    #[serde(default)]
    pub parts: Option<Vec<String>>,
    /// The tool point in the parts' unit.
    #[serde(default)]
    pub tool_point: Option<[f64; 3]>,
    /// Joints, base to tip: a name, or a table with `name`, `type` (`revolute` or
    /// `prismatic`), and `point` / `direction` (in the parts' unit): required for a prismatic
    /// joint (a slide shows no circles), a hint that pins an ambiguous revolute one.
    #[serde(default)]
    pub joints: Option<Vec<ManifestJoint>>,
}

/// One joint of the manifest.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum ManifestJoint {
    /// Just its name.
    Name(String),
    /// Its name, type and (for prismatic joints, or as a hint) its axis.
    Spec(JointSpec),
}

/// A joint's entry in the manifest; any other key is an error.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// The name.
    #[serde(default)]
    pub name: Option<String>,
    /// `revolute` (default) or `prismatic`.
    #[serde(default, rename = "type")]
    pub kind: Option<String>,
    /// A point of the axis.
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    /// The axis direction.
    #[serde(default)]
    pub direction: Option<[f64; 3]>,
}

/// An assembly, read.
#[derive(Debug, Clone)]
pub struct Assembly {
    /// Parts, base to tip.
    pub parts: Vec<Part>,
    /// The manifest, if the folder has one.
    pub manifest: Manifest,
    /// Metres per file unit.
    pub scale: f64,
}

/// Splits a name into text and number runs, so `link10` sorts after `link9`.
fn natural_key(s: &str) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut num: Option<u64> = None;
    for c in s.chars() {
        match (c.to_digit(10), num) {
            (Some(d), Some(n)) => num = Some(n.saturating_mul(10).saturating_add(u64::from(d))),
            (Some(d), None) => {
                out.push((std::mem::take(&mut text), 0));
                num = Some(u64::from(d));
            }
            (None, Some(n)) => {
                out.push((String::new(), n));
                num = None;
                text.push(c);
            }
            (None, None) => text.push(c),
        }
    }
    if let Some(n) = num {
        out.push((String::new(), n));
    }
    out.push((text, 0));
    out
}

fn is_part_file(p: &Path) -> bool {
    // AppleDouble `._x.stl` and other dot-files are not parts
    let hidden = p
        .file_name()
        .is_some_and(|n| n.to_string_lossy().starts_with('.'));
    !hidden
        && p.is_file()
        && matches!(
            p.extension()
                .map(|e| e.to_string_lossy().to_ascii_lowercase())
                .as_deref(),
            Some("stl" | "obj" | "glb" | "gltf" | "dae")
        )
}

/// Reads a folder of part files, ordered by the manifest or by natural sort of file names.
/// `units` (metres per unit) overrides the manifest; default metres.
///
/// # Errors
/// An unreadable folder or manifest, a bad part file, fewer than two parts.
pub fn load_folder(dir: &Path, units: Option<f64>) -> Result<Assembly, MeshError> {
    let toml_path = dir.join("assembly.toml");
    let manifest_path = if toml_path.exists() {
        toml_path
    } else {
        dir.join("assembly.json")
    };
    let manifest: Manifest = if manifest_path.exists() {
        let bad = |why: String| MeshError::Manifest {
            file: manifest_path.display().to_string(),
            why,
        };
        let text = dhx_read::read_text(&manifest_path).map_err(|e| bad(e.to_string()))?;
        if manifest_path.extension().is_some_and(|e| e == "toml") {
            toml::from_str(&text).map_err(|e| bad(e.to_string()))?
        } else {
            serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?
        }
    } else {
        Manifest::default()
    };
    let scale = match (units, manifest.units.as_deref()) {
        (Some(s), _) => s,
        (None, None | Some("m")) => 1.0,
        (None, Some("mm")) => 1e-3,
        (None, Some("cm")) => 1e-2,
        (None, Some("in")) => 0.0254,
        (None, Some(u)) => {
            return Err(MeshError::Manifest {
                file: manifest_path.display().to_string(),
                why: format!("unknown units {u:?} (m, mm, cm or in)"),
            });
        }
    };
    let files: Vec<std::path::PathBuf> = match &manifest.parts {
        // the manifest names files of the folder: not absolute paths, not `..` out of it,
        // not devices (the same rule as glTF's URIs)
        Some(list) => list
            .iter()
            .map(|f| {
                let bad = |why: String| MeshError::Manifest {
                    file: manifest_path.display().to_string(),
                    why,
                };
                let path = crate::gltf_buffers::relative_inside(Path::new(f), dir)
                    .ok_or_else(|| {
                        bad(format!(
                            "part {f:?} is outside the assembly's folder: only its own files are read"
                        ))
                    })?;
                if !path.is_file() {
                    return Err(bad(format!(
                        "part {f:?} is not a regular file of the folder ({})",
                        path.display()
                    )));
                }
                Ok(path)
            })
            .collect::<Result<_, _>>()?,
        None => {
            let mut files: Vec<std::path::PathBuf> = std::fs::read_dir(dir)
                .map_err(|e| MeshError::Read {
                    part: dir.display().to_string(),
                    why: e.to_string(),
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| is_part_file(p))
                .collect();
            files.sort_by(|a, b| {
                let name = |p: &std::path::PathBuf| {
                    p.file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default()
                };
                // natural order, ties (link1 and link01) broken by the name itself
                natural_key(&name(a))
                    .cmp(&natural_key(&name(b)))
                    .then_with(|| name(a).cmp(&name(b)))
            });
            files
        }
    };
    // every part read (on every core), then the first bad one in file order reported: a
    // collect into `Result` stops at whichever error a thread meets first, so the part named
    // changed from run to run
    let parts = files
        .par_iter()
        .map(|f| load_part(f, scale))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    if parts.len() < 2 {
        return Err(MeshError::TooFewParts { found: parts.len() });
    }
    Ok(Assembly {
        parts,
        manifest,
        scale,
    })
}

/// Reads a single-file glTF/GLB assembly: one part per root node (or per child of a single
/// grouping root), in node order. glTF lengths are metres; `units` overrides.
///
/// # Errors
/// A bad file, or fewer than two parts.
pub fn load_gltf_assembly(path: &Path, units: Option<f64>) -> Result<Assembly, MeshError> {
    let scale = units.unwrap_or(1.0);
    let mut parts = load_gltf(path, true)?;
    for p in &parts {
        validate(p)?;
    }
    for p in &mut parts {
        for m in &mut p.meshes {
            for v in &mut m.positions {
                *v *= scale;
            }
        }
    }
    if parts.len() < 2 {
        return Err(MeshError::TooFewParts { found: parts.len() });
    }
    Ok(Assembly {
        parts,
        manifest: Manifest::default(),
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn of_several_bad_parts_the_first_in_file_order_is_named() {
        let dir = tempfile::tempdir().unwrap();
        for k in 0..8 {
            // each cut short in its own way, so the messages differ too
            std::fs::write(dir.path().join(format!("{k:02}_p.stl")), vec![7u8; 90 + k]).unwrap();
        }
        let first = load_folder(dir.path(), None).unwrap_err().to_string();
        assert!(first.contains("\"00_p\""), "{first}");
        for _ in 0..30 {
            assert_eq!(
                load_folder(dir.path(), None).unwrap_err().to_string(),
                first
            );
        }
    }
}
