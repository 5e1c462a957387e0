//! Reading glTF/GLB (the `gltf` crate): a part file, or a whole assembly with one node per
//! part. Node transforms (matrix or TRS, nested) place the meshes; glTF is metres.

use crate::MeshError;
use crate::mesh::{Mesh, Part};
use nalgebra::{Matrix4, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::Path;

/// The name of the node that holds the DH frames.
pub const FRAMES_NODE: &str = "DH frames";

/// Whether a node is the `DH frames` node dhx inserted: its name, and `extras` whose
/// `generator` is dhx (a user's own node of that name is left alone).
pub fn is_frames_node(name: Option<&str>, extras: Option<&str>) -> bool {
    name == Some(FRAMES_NODE)
        && extras
            .and_then(|e| serde_json::from_str::<Value>(e).ok())
            .and_then(|v| {
                v.get("generator")
                    .and_then(Value::as_str)
                    .map(|g| g.starts_with("dhx"))
            })
            .unwrap_or(false)
}

/// Parses and validates a glTF or GLB file's bytes. The `gltf` crate's validation indexes
/// a primitive's POSITION accessor without a bounds check (a file naming an accessor that
/// does not exist makes it panic): those indices are checked here first.
///
/// # Errors
/// The reason, naming the JSON element at fault.
pub fn parse_gltf(bytes: &[u8]) -> Result<gltf::Gltf, String> {
    // the gltf crate subtracts the header's size from the length the header claims
    // without a check (an overflow where overflow checks are on)
    if bytes.starts_with(b"glTF") {
        let length = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize);
        match length {
            Some(l) if l >= 12 && l <= bytes.len() => {}
            _ => {
                return Err(format!(
                    "not a valid GLB file: its header gives a length of {} bytes, the file has {}",
                    length.map_or("no".into(), |l| l.to_string()),
                    bytes.len()
                ));
            }
        }
    }
    let raw = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| format!("not a valid glTF file: {e}"))?;
    let json = raw.document.as_json();
    for (i, mesh) in json.meshes.iter().enumerate() {
        for (j, prim) in mesh.primitives.iter().enumerate() {
            for (semantic, accessor) in &prim.attributes {
                if accessor.value() >= json.accessors.len() {
                    let name = match semantic {
                        gltf::json::validation::Checked::Valid(s) => s.to_string(),
                        gltf::json::validation::Checked::Invalid => "?".into(),
                    };
                    return Err(format!(
                        "not a valid glTF file: meshes[{i}].primitives[{j}].attributes.{name} names accessor {}, but the file has {}",
                        accessor.value(),
                        json.accessors.len()
                    ));
                }
            }
        }
    }
    let document = gltf::Document::from_json(raw.document.into_json())
        .map_err(|e| format!("not a valid glTF file: {e}"))?;
    Ok(gltf::Gltf {
        document,
        blob: raw.blob,
    })
}

/// A node's local transform in f64 (the file's f32 promoted before composing).
fn local(node: &gltf::Node) -> Matrix4<f64> {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            Matrix4::from_fn(|r, c| f64::from(matrix[c][r]))
        }
        gltf::scene::Transform::Decomposed {
            translation: t,
            rotation: q,
            scale: s,
        } => {
            let rot = UnitQuaternion::from_quaternion(Quaternion::new(
                f64::from(q[3]),
                f64::from(q[0]),
                f64::from(q[1]),
                f64::from(q[2]),
            ));
            Translation3::new(f64::from(t[0]), f64::from(t[1]), f64::from(t[2])).to_homogeneous()
                * rot.to_homogeneous()
                * Matrix4::new_nonuniform_scaling(&Vector3::new(
                    f64::from(s[0]),
                    f64::from(s[1]),
                    f64::from(s[2]),
                ))
        }
    }
}

/// Appends the triangle meshes of `node` and its subtree, in world coordinates. `path` holds
/// the nodes above: a node that is its own ancestor (the format forbids it, files do it) is an
/// error, not an endless descent.
/// A node's local transform from the file's own JSON numbers (f64: gltf-json keeps f32,
/// which is millimetres off for a model placed kilometres from its origin), or `None` when
/// the JSON does not hold it plainly.
fn local_exact(json: &serde_json::Value, index: usize) -> Option<Matrix4<f64>> {
    let node = json.get("nodes")?.get(index)?;
    let nums = |key: &str, n: usize| -> Option<Option<Vec<f64>>> {
        match node.get(key) {
            None => Some(None),
            Some(v) => {
                let a: Vec<f64> = v
                    .as_array()?
                    .iter()
                    .map(serde_json::Value::as_f64)
                    .collect::<Option<_>>()?;
                (a.len() == n).then_some(Some(a))
            }
        }
    };
    if let Some(m) = nums("matrix", 16)? {
        return Some(Matrix4::from_column_slice(&m));
    }
    let t = nums("translation", 3)?.unwrap_or(vec![0.0; 3]);
    let q = nums("rotation", 4)?.unwrap_or(vec![0.0, 0.0, 0.0, 1.0]);
    let s = nums("scale", 3)?.unwrap_or(vec![1.0; 3]);
    let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[3], q[0], q[1], q[2]));
    Some(
        Translation3::new(t[0], t[1], t[2]).to_homogeneous()
            * rot.to_homogeneous()
            * Matrix4::new_nonuniform_scaling(&Vector3::new(s[0], s[1], s[2])),
    )
}

/// Deepest node nesting followed.
const MAX_NODE_DEPTH: usize = 256;

/// What a scene's expansion has used of its limits.
#[derive(Default)]
struct Expansion {
    instances: usize,
    vertices: usize,
}

fn collect(
    node: &gltf::Node,
    parent: &Matrix4<f64>,
    exact: &[Option<Matrix4<f64>>],
    buffers: &[Vec<u8>],
    out: &mut Vec<Mesh>,
    path: &mut Vec<usize>,
    used: &mut Expansion,
) -> Result<(), String> {
    if path.contains(&node.index()) {
        return Err(format!(
            "node {} is its own ancestor (the node tree has a cycle)",
            node.index()
        ));
    }
    if path.len() >= MAX_NODE_DEPTH {
        return Err(format!(
            "node {} is nested {} deep, deeper than dhx follows ({MAX_NODE_DEPTH})",
            node.index(),
            path.len() + 1
        ));
    }
    // a node listed as the child of several nodes is placed once per path to it, and 40
    // levels of a node listing one child twice are 2^40 paths (found by fuzzing; it ran
    // until memory was gone)
    used.instances += 1;
    let most = crate::limits().node_instances;
    if used.instances > most {
        return Err(format!(
            "the scene places more than {most} node instances (nodes shared by several parents are placed once per path; node {} is reached again); dhx's --limit instances=N raises the limit",
            node.index()
        ));
    }
    path.push(node.index());
    let world = parent
        * exact
            .get(node.index())
            .copied()
            .flatten()
            .unwrap_or_else(|| local(node));
    if let Some(mesh) = node.mesh() {
        for prim in mesh.primitives() {
            if prim.mode() != gltf::mesh::Mode::Triangles {
                continue;
            }
            let what = || format!("meshes[{}].primitives[{}]", mesh.index(), prim.index());
            // a primitive without positions is not drawn (the format says so); one whose
            // positions or indices cannot be read is an error, never a part left out
            let Some(position) = prim.get(&gltf::Semantic::Positions) else {
                continue;
            };
            let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let Some(pos) = reader.read_positions() else {
                return Err(format!(
                    "{}: its POSITION (accessor {}, {} vertices) lies beyond its buffer or is not 3 floats",
                    what(),
                    position.index(),
                    position.count()
                ));
            };
            used.vertices += position.count();
            let most = crate::limits().placed_vertices;
            if used.vertices > most {
                return Err(format!(
                    "{}: the placed meshes reach more than {most} vertices; dhx's --limit vertices=N raises the limit",
                    what()
                ));
            }
            let positions: Vec<Point3<f64>> = pos
                .map(|p| {
                    let v = world
                        * nalgebra::Vector4::new(
                            f64::from(p[0]),
                            f64::from(p[1]),
                            f64::from(p[2]),
                            1.0,
                        );
                    Point3::new(v.x, v.y, v.z)
                })
                .collect();
            let indices: Vec<u32> = match (prim.indices(), reader.read_indices()) {
                (_, Some(ix)) => ix.into_u32().collect(),
                (None, None) => (0..positions.len() as u32).collect(),
                (Some(a), None) => {
                    return Err(format!(
                        "{}: its indices (accessor {}) lie beyond their buffer or are not integers",
                        what(),
                        a.index()
                    ));
                }
            };
            if let Some(bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(format!(
                    "{}: index {bad} names a vertex it does not have ({} vertices)",
                    what(),
                    positions.len()
                ));
            }
            // a mirroring transform turns faces inside out unless their winding turns too
            let mirrored = world.fixed_view::<3, 3>(0, 0).determinant() < 0.0;
            out.push(Mesh {
                positions,
                triangles: indices
                    .chunks_exact(3)
                    .map(|c| {
                        if mirrored {
                            [c[0], c[2], c[1]]
                        } else {
                            [c[0], c[1], c[2]]
                        }
                    })
                    .collect(),
            });
        }
    }
    for child in node.children() {
        collect(&child, &world, exact, buffers, out, path, used)?;
    }
    path.pop();
    Ok(())
}

/// The meshes of `node`'s subtree placed under `parent`, counted against the scene's limits.
fn placed(
    node: &gltf::Node,
    parent: &Matrix4<f64>,
    exact: &[Option<Matrix4<f64>>],
    buffers: &[Vec<u8>],
    used: &mut Expansion,
) -> Result<Vec<Mesh>, String> {
    let mut meshes = Vec::new();
    collect(
        node,
        parent,
        exact,
        buffers,
        &mut meshes,
        &mut Vec::new(),
        used,
    )?;
    Ok(meshes)
}

/// Reads a glTF/GLB file. `as_parts`: one part per root node of the scene (or per child of
/// a single root that has no mesh of its own), named after the node; otherwise the whole
/// file is one part named after the file.
///
/// # Errors
/// [`MeshError::Read`] for corrupt files, missing buffers, or extensions the file requires
/// that dhx cannot honour; each names the file.
pub fn load_gltf(path: &Path, as_parts: bool) -> Result<Vec<Part>, MeshError> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let err = |why: String| MeshError::Read {
        part: name.clone(),
        why,
    };
    let bytes = dhx_read::read_bytes(path).map_err(|e| err(e.to_string()))?;
    let gltf = parse_gltf(&bytes).map_err(err)?;
    let json_bytes: Option<Vec<u8>> = if bytes.starts_with(b"glTF") {
        gltf::binary::Glb::from_slice(&bytes)
            .ok()
            .map(|g| g.json.into_owned())
    } else {
        Some(bytes.clone())
    };
    let raw: serde_json::Value = json_bytes
        .and_then(|b| serde_json::from_slice(&b).ok())
        .unwrap_or_default();
    let exact: Vec<Option<Matrix4<f64>>> = (0..gltf.document.nodes().len())
        .map(|i| local_exact(&raw, i))
        .collect();
    let required: Vec<&str> = gltf.document.extensions_required().collect();
    if !required.is_empty() {
        return Err(err(format!(
            "the file requires extensions dhx cannot read: {}",
            required.join(", ")
        )));
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    let buffers = crate::gltf_buffers::gltf_buffers(&gltf.document, dir, gltf.blob.as_deref())
        .map_err(|e| err(format!("its buffers cannot be read: {e}")))?;
    let scene = gltf
        .document
        .default_scene()
        .or_else(|| gltf.document.scenes().next())
        .ok_or_else(|| err("the file has no scene".into()))?;
    // the DH frames dhx itself inserted (docs/gltf.md) are no part of the assembly
    let roots: Vec<gltf::Node> = scene
        .nodes()
        .filter(|n| !is_frames_node(n.name(), n.extras().as_deref().map(|r| r.get())))
        .collect();
    let identity = Matrix4::identity();
    let mut used = Expansion::default();
    if !as_parts {
        let mut meshes = Vec::new();
        for n in &roots {
            meshes.extend(placed(n, &identity, &exact, &buffers, &mut used).map_err(err)?);
        }
        return Ok(vec![Part { name, meshes }]);
    }
    // a single root without a mesh of its own groups the parts: descend into it
    let (parts_nodes, base): (Vec<gltf::Node>, Matrix4<f64>) = match roots.as_slice() {
        [one] if one.mesh().is_none() && one.children().len() >= 2 => (
            one.children().collect(),
            exact[one.index()].unwrap_or_else(|| local(one)),
        ),
        _ => (roots.clone(), identity),
    };
    let mut parts = Vec::new();
    for n in &parts_nodes {
        let meshes = placed(n, &base, &exact, &buffers, &mut used).map_err(err)?;
        // cameras, lights and empty helper nodes are not parts
        if meshes.iter().any(|m| !m.triangles.is_empty()) {
            parts.push(Part {
                name: n
                    .name()
                    .map(str::to_string)
                    .unwrap_or_else(|| format!("node{}", n.index())),
                meshes,
            });
        }
    }
    Ok(parts)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Files that made the `gltf` crate panic are errors naming what is wrong.
    #[test]
    fn malformed_files_are_errors_not_panics() {
        let missing = br#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":7}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]}"#;
        let e = parse_gltf(missing).unwrap_err();
        assert!(
            e.contains("meshes[0].primitives[0].attributes.POSITION names accessor 7"),
            "{e}"
        );
        let json = br#"{"asset":{"version":"2.0"}}  "#;
        for claimed in [0u32, 11, 10_000] {
            let mut glb = b"glTF".to_vec();
            glb.extend(2u32.to_le_bytes());
            glb.extend(claimed.to_le_bytes());
            glb.extend((json.len() as u32).to_le_bytes());
            glb.extend(b"JSON");
            glb.extend(json);
            let e = parse_gltf(&glb).unwrap_err();
            assert!(e.contains(&format!("a length of {claimed} bytes")), "{e}");
        }
    }
}
