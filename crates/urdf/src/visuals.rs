//! A URDF's visual geometry at the home pose, as parts in the chain base's frame: what the
//! annotated glTF shows of a URDF, and the meshes the joint axes can be checked against.
//!
//! Mesh files are found the way ROS tools find them: `package://NAME/REST` in a folder
//! `NAME` on the search path or above the URDF (packages often ship as `NAME/urdf/x.urdf`
//! beside `NAME/meshes/`), `file://` as an absolute path, anything else relative to the URDF.

use crate::chain::Chain;
use crate::model::{UrdfModel, VisualGeometry};
use crate::note::UrdfNote;
use dhx_mesh::load_part;
use dhx_mesh::primitives::{ROUND_SEGMENTS, box_mesh, capsule_mesh, cylinder_mesh, sphere_mesh};
use dhx_mesh::{Mesh, Part};
use nalgebra::Point3;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The posed visuals of a URDF, and what could not be shown.
#[derive(Debug, Clone, Default)]
pub struct VisualScene {
    /// One part per link that has visual geometry, named after the link, in metres in the
    /// frame of the chain's base link.
    pub parts: Vec<Part>,
    /// Visuals skipped, each naming the link and the file (missing, unreadable).
    pub notes: Vec<UrdfNote>,
}

/// Poses every visual of the links in `base`'s tree at the home position.
pub fn visual_parts(
    model: &UrdfModel,
    base: &str,
    urdf: &Path,
    package_path: &[PathBuf],
) -> VisualScene {
    visual_parts_of(model, base, urdf, package_path, |_| true)
}

/// [`visual_parts`] for the links `wanted` accepts only (meshes of other links are not read).
pub fn visual_parts_of(
    model: &UrdfModel,
    base: &str,
    urdf: &Path,
    package_path: &[PathBuf],
    wanted: impl Fn(&str) -> bool,
) -> VisualScene {
    // absolute, so that the folders above a URDF given by a relative path are searched too
    let dir = urdf.parent().unwrap_or(Path::new("."));
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let dir = dir.as_path();
    let mut poses = model.home_poses(base);
    poses.retain(|link, _| wanted(link));
    let mut out = VisualScene::default();
    for n in model.reading_notes().iter().chain(model.visual_notes()) {
        // a note already naming its file (an expanded xacro's) is not named twice
        out.notes.push(match n {
            UrdfNote::InFile { .. } => n.clone(),
            _ => UrdfNote::InFile {
                file: urdf.display().to_string(),
                note: Box::new(n.clone()),
            },
        });
    }
    // a mesh file is often used by several links: read each once
    let mut cache: HashMap<PathBuf, Result<Vec<Mesh>, String>> = HashMap::new();
    let mut by_link: Vec<(String, Vec<Mesh>)> = Vec::new();
    for v in model.visuals() {
        let Some(link_pose) = poses.get(&v.link) else {
            continue;
        };
        let (meshes, scale): (Vec<Mesh>, [f64; 3]) = match &v.geometry {
            VisualGeometry::Box { size } => (vec![box_mesh(*size)], [1.0; 3]),
            VisualGeometry::Cylinder { radius, length } => (
                vec![cylinder_mesh(
                    *radius,
                    -length / 2.0,
                    length / 2.0,
                    ROUND_SEGMENTS,
                )],
                [1.0; 3],
            ),
            VisualGeometry::Capsule { radius, length } => (
                vec![capsule_mesh(*radius, *length, ROUND_SEGMENTS)],
                [1.0; 3],
            ),
            VisualGeometry::Sphere { radius } => {
                (vec![sphere_mesh(*radius, ROUND_SEGMENTS)], [1.0; 3])
            }
            VisualGeometry::Mesh { filename, scale } => {
                let found = resolve_mesh(filename, dir, package_path).and_then(|path| {
                    cache
                        .entry(path.clone())
                        .or_insert_with(|| {
                            load_part(&path, 1.0)
                                .map(|p| p.meshes)
                                .map_err(|e| e.to_string())
                        })
                        .clone()
                });
                match found {
                    Ok(m) => (m, *scale),
                    Err(why) => {
                        out.notes.push(UrdfNote::MeshSkipped {
                            link: v.link.clone(),
                            filename: filename.clone(),
                            why,
                        });
                        continue;
                    }
                }
            }
        };
        let pose = link_pose * v.origin;
        let finite_pose = pose.to_homogeneous().iter().all(|x| x.is_finite());
        if !finite_pose || scale.iter().any(|s| !s.is_finite() || *s == 0.0) {
            out.notes.push(UrdfNote::VisualNotFinite {
                link: v.link.clone(),
                origin: !finite_pose,
            });
            continue;
        }
        // a mirroring scale turns the faces inside out unless their winding turns too
        let mirrored = scale[0] * scale[1] * scale[2] < 0.0;
        let placed = meshes.into_iter().map(|m| Mesh {
            positions: m
                .positions
                .iter()
                .map(|p| pose * Point3::new(p.x * scale[0], p.y * scale[1], p.z * scale[2]))
                .collect(),
            triangles: if mirrored {
                m.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect()
            } else {
                m.triangles
            },
        });
        match by_link.iter_mut().find(|(l, _)| *l == v.link) {
            Some((_, list)) => list.extend(placed),
            None => by_link.push((v.link.clone(), placed.collect())),
        }
    }
    out.parts = by_link
        .into_iter()
        .map(|(name, meshes)| Part { name, meshes })
        .collect();
    out
}

/// [`visual_parts_of`] for a chain, in its base link's frame: the visuals of the tree below
/// the chain's root (the base, or the link above it that the chain goes up to first), moved
/// into the frame the chain's axes and DH frames are in.
pub fn chain_visual_parts(
    model: &UrdfModel,
    chain: &Chain,
    urdf: &Path,
    package_path: &[PathBuf],
    wanted: impl Fn(&str) -> bool,
) -> VisualScene {
    let mut scene = visual_parts_of(model, chain.root(), urdf, package_path, wanted);
    if !chain.up.is_empty() {
        let to_base = chain.base_pose().inverse();
        for v in scene
            .parts
            .iter_mut()
            .flat_map(|p| p.meshes.iter_mut())
            .flat_map(|m| m.positions.iter_mut())
        {
            *v = to_base * *v;
        }
    }
    scene
}

/// The body (0 = base, k = moved by movable joint k) of every link that belongs to one, as
/// [`chain_bodies`] groups them.
pub fn chain_body_of(model: &UrdfModel, chain: &Chain) -> HashMap<String, usize> {
    let movable: Vec<&str> = chain.movable().map(|j| j.child.as_str()).collect();
    // the body of each chain link: the number of movable chain joints above it
    let mut body_of: HashMap<String, usize> = HashMap::new();
    body_of.insert(chain.root().to_string(), 0);
    let mut k = 0;
    for j in &chain.joints {
        if movable.contains(&j.child.as_str()) {
            k += 1;
        }
        body_of.insert(j.child.clone(), k);
    }
    // links joined to a chain link by fixed joints only, in either direction
    let mut changed = true;
    while changed {
        changed = false;
        for j in model.joints() {
            if j.kind != crate::UrdfJointKind::Fixed {
                continue;
            }
            let (p, c) = (
                body_of.get(&j.parent).copied(),
                body_of.get(&j.child).copied(),
            );
            match (p, c) {
                (Some(b), None) => {
                    body_of.insert(j.child.clone(), b);
                    changed = true;
                }
                (None, Some(b)) => {
                    body_of.insert(j.parent.clone(), b);
                    changed = true;
                }
                _ => {}
            }
        }
    }
    body_of
}

/// The chain's rigid bodies as parts, base to tip: body k holds the visuals of every link
/// that joint k's child link (or, for k = 0, the base) reaches through fixed joints, up or
/// down the tree; links behind a movable joint outside the chain (grippers' fingers) belong
/// to no body. Each part is named after its links, joined by `+`.
pub fn chain_bodies(model: &UrdfModel, chain: &Chain, scene: &VisualScene) -> Vec<Part> {
    let body_of = chain_body_of(model, chain);
    let k = chain.movable().count();
    let mut bodies: Vec<(Vec<String>, Vec<Mesh>)> = vec![(Vec::new(), Vec::new()); k + 1];
    for part in &scene.parts {
        if let Some(&b) = body_of.get(&part.name) {
            bodies[b].0.push(part.name.clone());
            bodies[b].1.extend(part.meshes.iter().cloned());
        }
    }
    bodies
        .into_iter()
        .enumerate()
        .map(|(b, (links, meshes))| Part {
            name: if links.is_empty() {
                format!("body {b} (no visual geometry shown)")
            } else {
                links.join("+")
            },
            meshes,
        })
        .collect()
}

/// The folder a robot description's files may come from: the nearest folder at or above
/// `dir` holding a `package.xml` (the ROS package, whose `urdf/` files name `../meshes/`),
/// else `dir` itself.
fn model_root(dir: &Path) -> &Path {
    dir.ancestors()
        .find(|a| a.join("package.xml").is_file())
        .unwrap_or(dir)
}

/// `path` if it lies inside one of `roots` once links are followed; the refusal says why.
fn confined(path: PathBuf, roots: &[&Path], filename: &str) -> Result<PathBuf, String> {
    let Ok(real) = path.canonicalize() else {
        return Err(format!("{} does not exist", path.display()));
    };
    let inside = roots
        .iter()
        .filter_map(|r| r.canonicalize().ok())
        .any(|r| real.starts_with(&r));
    if inside {
        Ok(path)
    } else {
        Err(format!(
            "{filename:?} is {}, outside the robot's folder ({}): a model file must not make dhx read files elsewhere; to read it, name its folder with --package-path",
            real.display(),
            roots.first().map_or(Path::new("?"), |r| r).display()
        ))
    }
}

/// The file a URDF mesh `filename` names: a `package://` URI in the packages found above
/// the URDF or on `package_path`, or a path (`file://` or relative) inside the robot's
/// folder ([`model_root`]) or a `package_path` folder. Nothing else is read: an absolute
/// path or a `..` that climbs out (links followed) is refused.
///
/// # Errors
/// A message naming where it was looked for, or why it is not read.
pub(crate) fn resolve_mesh(
    filename: &str,
    urdf_dir: &Path,
    package_path: &[PathBuf],
) -> Result<PathBuf, String> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, rel) = rest.split_once('/').unwrap_or((rest, ""));
        let mut tried = Vec::new();
        let roots = package_path
            .iter()
            .map(PathBuf::as_path)
            .chain(urdf_dir.ancestors());
        for root in roots {
            let folders = [
                (root.file_name().is_some_and(|n| n == package)).then(|| root.to_path_buf()),
                Some(root.join(package)),
            ];
            for folder in folders.into_iter().flatten() {
                let c = folder.join(rel);
                if c.is_file() {
                    // `rel` must not climb out of the package it names
                    let mut allowed: Vec<&Path> = vec![&folder];
                    allowed.extend(package_path.iter().map(PathBuf::as_path));
                    return confined(c, &allowed, filename);
                }
                tried.push(c.display().to_string());
            }
        }
        return Err(format!(
            "package {package:?} not found (looked for {}; add its parent folder with --package-path)",
            tried.first().map_or("nothing", String::as_str)
        ));
    }
    let path = match filename.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => urdf_dir.join(filename),
    };
    if path.exists() && !path.is_file() {
        return Err(format!("{} is not a file", path.display()));
    }
    let mut allowed: Vec<&Path> = vec![model_root(urdf_dir)];
    allowed.extend(package_path.iter().map(PathBuf::as_path));
    confined(path, &allowed, filename)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packages_resolve_beside_and_on_the_search_path() {
        let tmp = tempfile::tempdir().unwrap();
        let pkg = tmp.path().join("share/my_robot");
        std::fs::create_dir_all(pkg.join("urdf")).unwrap();
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("meshes/a.stl"), b"x").unwrap();
        let found =
            resolve_mesh("package://my_robot/meshes/a.stl", &pkg.join("urdf"), &[]).unwrap();
        assert_eq!(found, pkg.join("meshes/a.stl"));
        let elsewhere = tmp.path().join("other");
        std::fs::create_dir_all(&elsewhere).unwrap();
        assert!(resolve_mesh("package://my_robot/meshes/a.stl", &elsewhere, &[]).is_err());
        let via_path = resolve_mesh(
            "package://my_robot/meshes/a.stl",
            &elsewhere,
            &[tmp.path().join("share")],
        )
        .unwrap();
        assert_eq!(via_path, pkg.join("meshes/a.stl"));
        // ../meshes from urdf/: inside a ROS package (package.xml), read; else refused
        let refused = resolve_mesh("../meshes/a.stl", &pkg.join("urdf"), &[]).unwrap_err();
        assert!(refused.contains("outside the robot's folder"), "{refused}");
        std::fs::write(pkg.join("package.xml"), b"<package/>").unwrap();
        assert_eq!(
            resolve_mesh("../meshes/a.stl", &pkg.join("urdf"), &[]).unwrap(),
            pkg.join("urdf/../meshes/a.stl")
        );
        // out of the package, by .., by file:// and by package:// alike
        std::fs::write(tmp.path().join("secret.stl"), b"x").unwrap();
        for name in [
            "../../../secret.stl".to_string(),
            format!("file://{}", tmp.path().join("secret.stl").display()),
            "package://my_robot/../../secret.stl".to_string(),
        ] {
            let e = resolve_mesh(&name, &pkg.join("urdf"), &[]).unwrap_err();
            assert!(e.contains("outside the robot's folder"), "{name}: {e}");
        }
        // unless its folder is named as a package path
        assert!(
            resolve_mesh(
                "../../../secret.stl",
                &pkg.join("urdf"),
                &[tmp.path().into()]
            )
            .is_ok()
        );
        // a link out of the package is followed, and refused
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(tmp.path().join("secret.stl"), pkg.join("meshes/link.stl"))
                .unwrap();
            let e = resolve_mesh("../meshes/link.stl", &pkg.join("urdf"), &[]).unwrap_err();
            assert!(e.contains("outside"), "{e}");
        }
        let missing = resolve_mesh("package://nope/x.stl", &elsewhere, &[]).unwrap_err();
        assert!(missing.contains("\"nope\""), "{missing}");
    }
}
