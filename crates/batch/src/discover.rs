//! Finding the robots under the paths a user gives.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// One robot found: its id (the path relative to the root it was found under, `/`-separated)
/// and its file.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Found {
    /// Stable id, used for expected files and reports.
    pub id: String,
    /// The file.
    pub path: PathBuf,
}

/// Folders never searched: build output, dependencies, version control.
const SKIP: &[&str] = &[
    "target",
    "node_modules",
    ".git",
    ".hg",
    ".svn",
    "__pycache__",
];

/// Whether a file is a robot dhx reads: a URDF, a xacro file whose `<robot>` has a name
/// (macro files have none), a MuJoCo model (an `.xml` whose root is
/// `<mujoco>` with a `<worldbody>`: the files models include have none), a traces CSV (its
/// first data line names `joint`), or an axes JSON file (a `dhx` document with `axes`). DH
/// tables and other JSON or XML files are not robots.
fn is_robot(path: &Path) -> bool {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "urdf" | "glb" | "gltf" => true,
        "xacro" => dhx_read::read_text(path).is_ok_and(|t| dhx_xacro::names_a_robot(&t)),
        "xml" => dhx_read::read_text(path)
            .is_ok_and(|t| dhx_mjcf::is_mjcf(&t) && t.contains("<worldbody")),
        "csv" => dhx_read::read_text(path).is_ok_and(|t| {
            t.lines()
                .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
                .is_some_and(|h| h.to_ascii_lowercase().contains("joint"))
        }),
        "json" => dhx_read::read_text(path).is_ok_and(|t| {
            serde_json::from_str::<serde_json::Value>(&t).is_ok_and(|v| {
                v.get("dhx").is_some() && v.get("axes").is_some_and(|a| a.is_array())
            })
        }),
        _ => false,
    }
}

/// Whether a folder is one CAD robot: it has an `assembly.json`, or STL/OBJ part files (which
/// cannot be robots on their own).
fn is_part_folder(dir: &Path) -> bool {
    if dir.join("assembly.json").is_file() {
        return true;
    }
    std::fs::read_dir(dir).is_ok_and(|entries| {
        entries
            .filter_map(|e| e.ok())
            .filter(|e| {
                let ext = e
                    .path()
                    .extension()
                    .map(|x| x.to_string_lossy().to_ascii_lowercase());
                matches!(ext.as_deref(), Some("stl" | "obj"))
            })
            .count()
            >= 2
    })
}

fn id_of(root: &Path, path: &Path) -> String {
    let rel = path.strip_prefix(root).unwrap_or(path);
    rel.components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/")
}

/// The robots under `dir`, each folder searched once (`seen`: the real folders searched): a
/// link back up (`ln -s . self`) made the walk go round, 3 URDFs found as 243 robots, and
/// two such links grew it without end.
fn walk(root: &Path, dir: &Path, out: &mut Vec<Found>, seen: &mut HashSet<PathBuf>) {
    let Ok(real) = dir.canonicalize() else {
        return;
    };
    if !seen.insert(real) {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    // whether an entry is a folder comes with the listing (the entry's type, where the file
    // system gives it); only a link is followed, with a `stat`, as `is_dir` would for all
    let mut entries: Vec<(PathBuf, bool)> = entries
        .filter_map(|e| {
            let e = e.ok()?;
            let path = e.path();
            let folder = match e.file_type() {
                Ok(t) if !t.is_symlink() => t.is_dir(),
                _ => path.is_dir(),
            };
            Some((path, folder))
        })
        .collect();
    entries.sort();
    for (path, folder) in entries {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if folder {
            if name.starts_with('.') || SKIP.contains(&name.as_str()) {
                continue;
            }
            if is_part_folder(&path) {
                out.push(Found {
                    id: id_of(root, &path),
                    path,
                });
            } else {
                walk(root, &path, out, seen);
            }
        } else if is_robot(&path) {
            out.push(Found {
                id: id_of(root, &path),
                path,
            });
        }
    }
}

/// Every robot under `paths` (folders searched recursively; files and part folders taken as
/// given), sorted by id, each once. A path given directly has its file name as id.
pub fn discover(paths: &[PathBuf]) -> Vec<Found> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    for p in paths {
        if p.is_dir() && !is_part_folder(p) {
            walk(p, p, &mut out, &mut seen);
        } else {
            let id = p
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            out.push(Found {
                id,
                path: p.clone(),
            });
        }
    }
    out.sort();
    out.dedup_by(|a, b| a.path == b.path);
    out
}
