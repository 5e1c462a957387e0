//! The annotated glTF: the assembly written back with its DH frames inserted, so that a user
//! can open it in any viewer and see at a glance that the frames sit where they should.
//!
//! A glTF input is carried through untouched: its JSON is read into `gltf-json`'s document,
//! new objects are only appended (existing indices and byte offsets never move), and new
//! bytes go after the end of the binary chunk. Before anything is written, the carried
//! document is compared with the original JSON, and a property the writer would drop is an
//! error naming it, never a silently damaged copy. Parts (STL, OBJ, URDF visuals) become
//! one node each. The layout is in `docs/gltf.md`.

use crate::AnnotateError;
use base64::Engine;
use dhx_extract::Pose;
use dhx_mesh::primitives::{cone_mesh, cylinder_mesh};
use dhx_mesh::{FRAMES_NODE, decode_data_uri, is_frames_node};
use dhx_mesh::{Mesh, Part};
use gltf::json;
use json::validation::{Checked::Valid, USize64};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// One frame to insert: its world pose at the home position, and what to attach.
#[derive(Debug, Clone)]
pub struct FrameMark {
    /// The node's name (e.g. `frame 2`).
    pub name: String,
    /// The frame's pose in the model's world frame (metres).
    pub pose: Pose,
    /// Whether to draw the joint axis along the frame's Z (frames that carry a joint).
    pub joint_axis: bool,
    /// The node's `extras` (the joint's DH row, the convention).
    pub extras: Value,
}

/// What to insert into the scene.
#[derive(Debug, Clone)]
pub struct Annotation {
    /// The frames, in order.
    pub frames: Vec<FrameMark>,
    /// The model size (m), which the markers are drawn in proportion to.
    pub size: f64,
    /// Metres per unit of the scene's coordinates (1 but for glTF files in other units):
    /// the `DH frames` node scales metres back to them.
    pub scene_unit: f64,
    /// The `extras` of the `DH frames` node.
    pub extras: Value,
    /// The model's opacity, in (0, 1]: below 1 every material of the model (the input's own,
    /// or the grey one given to parts) is blended at that opacity, so the frames inside the
    /// links show through; the markers stay opaque. 1 leaves the model as it is.
    pub opacity: f32,
}

/// Where the scene's own geometry comes from.
#[derive(Debug, Clone, Copy)]
pub enum SceneSource<'a> {
    /// A glTF/GLB file, carried through as it is.
    Gltf(&'a Path),
    /// Parts in world coordinates (metres), one node each, named after the part.
    Parts(&'a [Part]),
    /// No geometry (axes files, traces): the frames alone.
    Empty,
}

/// The root node of a model dhx builds (from a URDF, parts or axes): it turns the source's
/// Z-up frame into glTF's Y-up one, so that the robot stands in any viewer; everything below
/// it is in the source's own frame.
pub const Z_UP_NODE: &str = "dhx: the source's Z-up frame, turned to glTF's Y-up";

/// Triad arrow length and axis length and thickness, as fractions of the model size.
const TRIAD: f64 = 0.12;
const AXIS_LENGTH: f64 = 0.45;
/// Half the triad shafts' radius (0.025 × TRIAD): the blue Z arrow stays in sight where it
/// runs along the joint axis.
const AXIS_RADIUS: f64 = 0.0015;

/// A rotation of marker geometry, as a map of points.
type Turn = fn(&Point3<f64>) -> Point3<f64>;

/// Extensions this writer adds.
const UNLIT: &str = "KHR_materials_unlit";

/// Builds the annotated file for `out` (`.glb` binary, `.gltf` JSON with embedded buffers).
///
/// # Errors
/// [`AnnotateError::Write`] for an output name that is neither, an input that cannot be read,
/// or an input property the writer cannot carry through (named).
pub fn annotated_gltf(
    source: SceneSource,
    annotation: &Annotation,
    out: &Path,
) -> Result<Vec<u8>, AnnotateError> {
    let fail = |file: &Path, why: String| AnnotateError::Write {
        file: file.display().to_string(),
        why,
    };
    let binary = match out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .as_deref()
    {
        Some("glb") => true,
        Some("gltf") => false,
        _ => {
            return Err(fail(
                out,
                format!("{}: the output must be named .glb or .gltf", out.display()),
            ));
        }
    };
    let (mut root, blob, original) = match source {
        SceneSource::Gltf(path) => {
            let (r, b, o) = carried(path, out).map_err(|why| fail(path, why))?;
            (r, b, Some(o))
        }
        SceneSource::Parts(_) | SceneSource::Empty => (new_root(), Some(Vec::new()), None),
    };
    // where the new bytes go: after the binary chunk, or in a buffer of their own
    let (buffer, mut bin) = match blob {
        Some(mut b) => {
            if root.buffers.is_empty() {
                root.buffers.push(chunk_buffer());
            }
            pad4(&mut b);
            (0, b)
        }
        None => {
            let ours = json::Buffer {
                byte_length: USize64(0),
                name: Some("dhx annotation".into()),
                uri: None,
                extensions: None,
                extras: None,
            };
            if binary {
                // a GLB's binary chunk is buffer 0: ours goes first, the others move up one
                let SceneSource::Gltf(path) = source else {
                    unreachable!("new documents have a binary chunk")
                };
                shift_buffers(&mut root).map_err(|why| fail(path, why))?;
                root.buffers.insert(0, ours);
                (0, Vec::new())
            } else {
                root.buffers.push(ours);
                (root.buffers.len() - 1, Vec::new())
            }
        }
    };
    let mut w = Writer {
        root: &mut root,
        bin: &mut bin,
        buffer: json::Index::new(buffer as u32),
    };
    // the model's materials first, so that the markers' own stay as they are
    let opacity = annotation.opacity;
    let model_material = if opacity < 1.0 {
        if matches!(source, SceneSource::Gltf(_)) {
            fade(w.root, opacity);
        }
        Some(w.root.push(json::Material {
            name: Some("dhx: the model, translucent".into()),
            alpha_mode: json::validation::Checked::Valid(json::material::AlphaMode::Blend),
            double_sided: true,
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([0.8, 0.8, 0.8, opacity]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.8),
                ..Default::default()
            },
            ..Default::default()
        }))
    } else {
        None
    };
    if let (Some(m), SceneSource::Gltf(_)) = (model_material, source) {
        for p in w
            .root
            .meshes
            .iter_mut()
            .flat_map(|m| m.primitives.iter_mut())
        {
            p.material.get_or_insert(m);
        }
    }
    let frames = w.frames(annotation);
    let scene = w.scene();
    if !matches!(source, SceneSource::Gltf(_)) {
        // a robot description or CAD parts are Z-up, glTF is Y-up: one root node turns the
        // whole model (parts and frames, in the source's own frame below it) upright in any
        // viewer; a glTF input keeps its own frame
        let mut nodes: Vec<_> = match source {
            SceneSource::Parts(parts) => parts.iter().map(|p| w.part(p, model_material)).collect(),
            _ => Vec::new(),
        };
        nodes.push(frames);
        let h = std::f32::consts::FRAC_1_SQRT_2;
        let up = w.root.push(json::Node {
            children: Some(nodes),
            name: Some(Z_UP_NODE.into()),
            // -90 degrees about X: the source's Z becomes glTF's Y
            rotation: Some(json::scene::UnitQuaternion([-h, 0.0, 0.0, h])),
            ..Default::default()
        });
        w.root.scenes[scene].nodes.push(up);
    }
    // annotating an annotated file replaces its frames (the old nodes stay, unused)
    let old: Vec<usize> = w.root.scenes[scene]
        .nodes
        .iter()
        .filter(|n| {
            w.root.nodes.get(n.value()).is_some_and(|node| {
                is_frames_node(
                    node.name.as_deref(),
                    node.extras.as_deref().map(|r| r.get()),
                )
            })
        })
        .map(|n| n.value())
        .collect();
    w.root.scenes[scene]
        .nodes
        .retain(|n| !old.contains(&n.value()));
    if matches!(source, SceneSource::Gltf(_)) {
        w.root.scenes[scene].nodes.push(frames);
    }
    if !root.extensions_used.iter().any(|e| e == UNLIT) {
        root.extensions_used.push(UNLIT.into());
    }
    if binary && let SceneSource::Gltf(path) = source {
        embed_data_uris(&mut root, &mut bin).map_err(|why| fail(path, why))?;
    }
    pad4(&mut bin);
    root.buffers[buffer].byte_length = USize64(bin.len() as u64);
    // a buffer without a URI is the binary chunk in a GLB, embedded as base64 in a .gltf
    let in_chunk = binary && buffer == 0 && root.buffers[0].uri.is_none();
    if !in_chunk {
        root.buffers[buffer].uri = Some(format!(
            "data:application/octet-stream;base64,{}",
            base64::engine::general_purpose::STANDARD.encode(&bin)
        ));
    }
    // gltf-json holds node transforms and factors as f32: the file's own digits are put back
    let mut value = serde_json::to_value(&root).map_err(|e| fail(out, e.to_string()))?;
    if let Some(original) = &original {
        restore_precision(original, &mut value);
    }
    let json = serde_json::to_vec(&value).map_err(|e| fail(out, e.to_string()))?;
    if !binary {
        return Ok(json);
    }
    glb(json, in_chunk.then_some(bin)).map_err(|e| fail(out, e))
}

/// A part of a new glTF assembly: its meshes in the node's own frame, and where the node sits
/// in its parent's.
#[derive(Debug, Clone)]
pub struct PlacedPart {
    /// The part; its name names the node and its mesh.
    pub part: Part,
    /// The node's transform (rigid).
    pub pose: Pose,
}

/// A GLB assembly of parts without frames: a node per part, in order, under one grouping
/// node named `group` at `group_pose` (as CAD exporters nest them). The vertices are written
/// as f32 in each node's own frame.
///
/// # Errors
/// [`AnnotateError::Write`] if the document cannot be serialised.
pub fn assembly_glb(
    parts: &[PlacedPart],
    group: &str,
    group_pose: &Pose,
) -> Result<Vec<u8>, AnnotateError> {
    let mut root = new_root();
    let mut bin = Vec::new();
    root.buffers.push(chunk_buffer());
    let mut w = Writer {
        root: &mut root,
        bin: &mut bin,
        buffer: json::Index::new(0),
    };
    let nodes: Vec<_> = parts
        .iter()
        .map(|p| {
            let node = w.part(&p.part, None);
            set_pose(&mut w.root.nodes[node.value()], &p.pose);
            node
        })
        .collect();
    let grouping = w.root.push(json::Node {
        children: Some(nodes),
        name: Some(group.into()),
        ..Default::default()
    });
    set_pose(&mut w.root.nodes[grouping.value()], group_pose);
    let scene = w.scene();
    w.root.scenes[scene].nodes.push(grouping);
    pad4(&mut bin);
    root.buffers[0].byte_length = USize64(bin.len() as u64);
    let fail = |why: String| AnnotateError::Write {
        file: group.into(),
        why,
    };
    let json = serde_json::to_vec(&root).map_err(|e| fail(e.to_string()))?;
    glb(json, Some(bin)).map_err(fail)
}

/// Every material of a carried-through file blended at `opacity` (its own alpha times it).
fn fade(root: &mut json::Root, opacity: f32) {
    for m in &mut root.materials {
        m.alpha_mode = json::validation::Checked::Valid(json::material::AlphaMode::Blend);
        m.pbr_metallic_roughness.base_color_factor.0[3] *= opacity;
    }
}

/// The buffer that is a GLB's binary chunk (no URI; its length is set when written).
fn chunk_buffer() -> json::Buffer {
    json::Buffer {
        byte_length: USize64(0),
        name: None,
        uri: None,
        extensions: None,
        extras: None,
    }
}

/// A GLB file of a JSON chunk and an optional binary chunk (the header's length is computed).
fn glb(json: Vec<u8>, bin: Option<Vec<u8>>) -> Result<Vec<u8>, String> {
    gltf::binary::Glb {
        header: gltf::binary::Header {
            magic: *b"glTF",
            version: 2,
            length: 0,
        },
        json: json.into(),
        bin: bin.map(Into::into),
    }
    .to_vec()
    .map_err(|e| e.to_string())
}

/// A node's translation and rotation from a rigid pose (identity parts left out).
fn set_pose(node: &mut json::Node, pose: &Pose) {
    let t = pose.translation.vector;
    let q = UnitQuaternion::from_rotation_matrix(&pose.rotation);
    if t != Vector3::zeros() {
        node.translation = Some([t.x as f32, t.y as f32, t.z as f32]);
    }
    if q.angle() != 0.0 {
        node.rotation = Some(json::scene::UnitQuaternion([
            q.i as f32, q.j as f32, q.k as f32, q.w as f32,
        ]));
    }
}

/// Extensions known to refer to no buffer by index, and the one (meshopt) whose references
/// are renumbered: with these, buffers can move.
const BUFFER_FREE: &[&str] = &[
    "KHR_materials_unlit",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_clearcoat",
    "KHR_materials_transmission",
    "KHR_materials_volume",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_sheen",
    "KHR_materials_emissive_strength",
    "KHR_materials_iridescence",
    "KHR_materials_anisotropy",
    "KHR_materials_dispersion",
    "KHR_materials_variants",
    "KHR_texture_transform",
    "KHR_texture_basisu",
    "KHR_lights_punctual",
    "KHR_mesh_quantization",
    "KHR_draco_mesh_compression",
    "KHR_xmp_json_ld",
    "EXT_texture_webp",
    "EXT_mesh_gpu_instancing",
    "EXT_meshopt_compression",
];

/// Moves every buffer reference up by one, to make room for a new buffer 0.
fn shift_buffers(root: &mut json::Root) -> Result<(), String> {
    shift_check(root)?;
    for v in &mut root.buffer_views {
        v.buffer = json::Index::new(v.buffer.value() as u32 + 1);
        if let Some(ext) = &mut v.extensions
            && let Some(meshopt) = ext.others.get_mut("EXT_meshopt_compression")
            && let Some(b) = meshopt.get("buffer").and_then(Value::as_u64)
        {
            meshopt["buffer"] = Value::from(b + 1);
        }
    }
    Ok(())
}

fn new_root() -> json::Root {
    json::Root {
        asset: json::Asset {
            generator: Some(format!("dhx {}", env!("CARGO_PKG_VERSION"))),
            version: "2.0".into(),
            ..Default::default()
        },
        ..Default::default()
    }
}

fn pad4(b: &mut Vec<u8>) {
    b.resize(b.len().div_ceil(4) * 4, 0);
}

/// The input's document and binary chunk, checked to carry through whole, with relative
/// URIs rebased onto the output's folder.
fn carried(path: &Path, out: &Path) -> Result<(json::Root, Option<Vec<u8>>, Value), String> {
    let bytes = dhx_read::read_bytes(path).map_err(|e| e.to_string())?;
    let gltf = dhx_mesh::parse_gltf(&bytes)?;
    let original: Value = if bytes.starts_with(b"glTF") {
        let glb = gltf::binary::Glb::from_slice(&bytes).map_err(|e| e.to_string())?;
        serde_json::from_slice(&glb.json)
    } else {
        serde_json::from_slice(&bytes)
    }
    .map_err(|e| format!("its JSON cannot be read: {e}"))?;
    let blob = gltf.blob.clone();
    let mut root = gltf.document.into_json();
    let kept = serde_json::to_value(&root).map_err(|e| e.to_string())?;
    let mut lost = Vec::new();
    lost_properties(&original, &kept, "", &mut lost);
    if !lost.is_empty() {
        return Err(format!(
            "the writer cannot carry through {} (an extension or property it does not know); no copy was written",
            lost.join(", ")
        ));
    }
    // the binary chunk belongs to buffer 0 only when that buffer has no URI
    let blob = blob.filter(|_| root.buffers.first().is_some_and(|b| b.uri.is_none()));
    let from = path.parent().unwrap_or(Path::new("."));
    let to = out.parent().unwrap_or(Path::new("."));
    for b in &mut root.buffers {
        if let Some(uri) = &mut b.uri {
            *uri = rebase(uri, from, to)?;
        }
    }
    for i in &mut root.images {
        if let Some(uri) = &mut i.uri {
            *uri = rebase(uri, from, to)?;
        }
    }
    Ok((root, blob, original))
}

/// Puts back the original's numbers wherever the carried document holds them rounded (to
/// f32): a number within 1e-6 of its original, relatively, is the original. Numbers dhx
/// changed on purpose (lengths, indices) differ by far more.
fn restore_precision(original: &Value, kept: &mut Value) {
    match (original, kept) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in a {
                if let Some(w) = b.get_mut(k) {
                    restore_precision(v, w);
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            for (v, w) in a.iter().zip(b.iter_mut()) {
                restore_precision(v, w);
            }
        }
        (Value::Number(a), w @ Value::Number(_)) => {
            if let (Some(x), Some(y)) = (a.as_f64(), w.as_f64())
                && x != y
                && (x - y).abs() <= 1e-6 * x.abs().max(y.abs())
            {
                *w = Value::Number(a.clone());
            }
        }
        _ => {}
    }
}

/// For a GLB: buffers and images held as data URIs move into the binary chunk (a GLB may not
/// carry data URIs), their bytes unchanged; the views that used them follow.
fn embed_data_uris(root: &mut json::Root, bin: &mut Vec<u8>) -> Result<(), String> {
    let decode = decode_data_uri;
    // buffers (never buffer 0: the chunk itself)
    let moving: Vec<usize> = (1..root.buffers.len())
        .filter(|&j| {
            root.buffers[j]
                .uri
                .as_deref()
                .is_some_and(|u| u.starts_with("data:"))
        })
        .collect();
    if !moving.is_empty() {
        shift_check(root)?;
    }
    let mut base_of = std::collections::HashMap::new();
    for &j in &moving {
        let uri = root.buffers[j].uri.clone().unwrap_or_default();
        let (_, bytes) =
            decode(&uri).ok_or_else(|| format!("buffers[{j}]: a data URI that is not base64"))?;
        // 16: every accessor's alignment holds at the new offset
        bin.resize(bin.len().div_ceil(16) * 16, 0);
        base_of.insert(j, bin.len() as u64);
        bin.extend_from_slice(&bytes);
    }
    let new_index = |old: usize| -> usize {
        if base_of.contains_key(&old) {
            0
        } else {
            old - moving.iter().filter(|&&m| m < old).count()
        }
    };
    for v in &mut root.buffer_views {
        let old = v.buffer.value();
        if let Some(base) = base_of.get(&old) {
            v.byte_offset = Some(USize64(v.byte_offset.map_or(0, |o| o.0) + base));
        }
        v.buffer = json::Index::new(new_index(old) as u32);
        if let Some(ext) = &mut v.extensions
            && let Some(meshopt) = ext.others.get_mut("EXT_meshopt_compression")
            && let Some(b) = meshopt.get("buffer").and_then(Value::as_u64)
        {
            let b = b as usize;
            if let Some(base) = base_of.get(&b) {
                let off = meshopt
                    .get("byteOffset")
                    .and_then(Value::as_u64)
                    .unwrap_or(0);
                meshopt["byteOffset"] = Value::from(off + base);
            }
            meshopt["buffer"] = Value::from(new_index(b) as u64);
        }
    }
    for &j in moving.iter().rev() {
        root.buffers.remove(j);
    }
    // images
    for i in 0..root.images.len() {
        let Some(uri) = root.images[i]
            .uri
            .clone()
            .filter(|u| u.starts_with("data:"))
        else {
            continue;
        };
        let (mime, bytes) =
            decode(&uri).ok_or_else(|| format!("images[{i}]: a data URI that is not base64"))?;
        pad4(bin);
        let offset = bin.len() as u64;
        bin.extend_from_slice(&bytes);
        let view = root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset)),
            byte_stride: None,
            name: None,
            target: None,
            extensions: None,
            extras: None,
        });
        root.images[i].uri = None;
        root.images[i].buffer_view = Some(view);
        root.images[i].mime_type = Some(json::image::MimeType(mime));
    }
    Ok(())
}

/// Whether buffers may be renumbered: only under extensions known to index none but meshopt.
fn shift_check(root: &json::Root) -> Result<(), String> {
    let unknown: Vec<&str> = root
        .extensions_used
        .iter()
        .map(String::as_str)
        .filter(|e| !BUFFER_FREE.contains(e))
        .collect();
    if unknown.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "a .glb holds one binary chunk, and buffers cannot be renumbered safely under the extensions {} (write a .gltf instead)",
            unknown.join(", ")
        ))
    }
}

/// Whether `value` is the glTF 2.0 default of property `key`, which a writer may leave out.
fn spec_default(key: &str, value: &Value) -> bool {
    let num = |v: &Value, d: f64| v.as_f64() == Some(d);
    let nums = |v: &Value, d: &[f64]| {
        v.as_array()
            .is_some_and(|a| a.len() == d.len() && a.iter().zip(d).all(|(x, &y)| num(x, y)))
    };
    match key {
        "mode" => num(value, 4.0),
        "normalized" | "doubleSided" => value == &Value::Bool(false),
        "byteOffset" | "texCoord" => num(value, 0.0),
        "alphaMode" => value == "OPAQUE",
        "alphaCutoff" => num(value, 0.5),
        "metallicFactor" | "roughnessFactor" | "strength" => num(value, 1.0),
        "scale" => num(value, 1.0) || nums(value, &[1.0; 3]),
        "emissiveFactor" | "translation" => nums(value, &[0.0; 3]),
        "baseColorFactor" => nums(value, &[1.0; 4]),
        "rotation" => nums(value, &[0.0, 0.0, 0.0, 1.0]),
        "wrapS" | "wrapT" => num(value, 10497.0),
        "matrix" => nums(
            value,
            &[
                1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1., 0., 0., 0., 0., 1.,
            ],
        ),
        _ => false,
    }
}

/// Lists, as JSON paths, the properties of `original` that `kept` lacks. Empty arrays and
/// objects carry nothing, and spec defaults mean the same left out.
fn lost_properties(original: &Value, kept: &Value, at: &str, out: &mut Vec<String>) {
    let empty = |v: &Value| match v {
        Value::Array(a) => a.is_empty(),
        Value::Object(o) => o.is_empty(),
        Value::Null => true,
        _ => false,
    };
    match (original, kept) {
        (Value::Object(a), Value::Object(b)) => {
            for (k, v) in a {
                let here = if at.is_empty() {
                    k.clone()
                } else {
                    format!("{at}.{k}")
                };
                match b.get(k) {
                    Some(w) => lost_properties(v, w, &here, out),
                    None if empty(v) || spec_default(k, v) => {}
                    None => out.push(here),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            for (i, v) in a.iter().enumerate() {
                match b.get(i) {
                    Some(w) => lost_properties(v, w, &format!("{at}[{i}]"), out),
                    None => out.push(format!("{at}[{i}]")),
                }
            }
        }
        _ => {}
    }
}

/// A relative URI of a file beside `from`, rewritten to reach the same file from `to`.
fn rebase(uri: &str, from: &Path, to: &Path) -> Result<String, String> {
    if uri.starts_with("data:") || uri.contains("://") {
        return Ok(uri.to_string());
    }
    let canon = |p: &Path| {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        std::fs::canonicalize(p).map_err(|e| format!("{}: {e}", p.display()))
    };
    let (from, to) = (canon(from)?, canon(to)?);
    if from == to {
        return Ok(uri.to_string());
    }
    let decoded = percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| format!("the URI {uri:?} is not UTF-8"))?;
    let target: PathBuf = from.join(decoded.as_ref());
    let rel = pathdiff::diff_paths(&target, &to).unwrap_or(target);
    let text = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/");
    const KEEP: &percent_encoding::AsciiSet = &percent_encoding::CONTROLS
        .add(b' ')
        .add(b'"')
        .add(b'#')
        .add(b'%')
        .add(b'?')
        .add(b'<')
        .add(b'>');
    Ok(percent_encoding::utf8_percent_encode(&text, KEEP).to_string())
}

/// Appends objects to a document, and their bytes to one buffer.
struct Writer<'a> {
    root: &'a mut json::Root,
    bin: &'a mut Vec<u8>,
    buffer: json::Index<json::Buffer>,
}

impl Writer<'_> {
    /// The scene the frames go into: the default one, else the first, else a new one.
    fn scene(&mut self) -> usize {
        if let Some(s) = self.root.scene {
            return s.value();
        }
        if self.root.scenes.is_empty() {
            self.root.scenes.push(json::Scene {
                extensions: None,
                extras: None,
                name: None,
                nodes: Vec::new(),
            });
        }
        self.root.scene = Some(json::Index::new(0));
        0
    }

    fn view(
        &mut self,
        bytes: &[u8],
        target: json::buffer::Target,
    ) -> json::Index<json::buffer::View> {
        pad4(self.bin);
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: self.buffer,
            byte_length: USize64(bytes.len() as u64),
            byte_offset: Some(USize64(offset as u64)),
            byte_stride: None,
            name: None,
            target: Some(Valid(target)),
            extensions: None,
            extras: None,
        })
    }

    /// A primitive of `mesh`'s triangles (positions as f32, u32 indices when needed).
    fn primitive(
        &mut self,
        mesh: &Mesh,
        material: Option<json::Index<json::Material>>,
    ) -> json::mesh::Primitive {
        let pos: Vec<[f32; 3]> = mesh
            .positions
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        let mut lo = [f32::INFINITY; 3];
        let mut hi = [f32::NEG_INFINITY; 3];
        for p in &pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let bytes: Vec<u8> = pos.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, json::buffer::Target::ArrayBuffer);
        let positions = self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(pos.len() as u64),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: None,
            extras: None,
            type_: Valid(json::accessor::Type::Vec3),
            min: Some(serde_json::json!(lo)),
            max: Some(serde_json::json!(hi)),
            name: None,
            normalized: false,
            sparse: None,
        });
        let small = pos.len() <= usize::from(u16::MAX);
        let (bytes, kind): (Vec<u8>, _) = if small {
            let b = mesh
                .triangles
                .iter()
                .flatten()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect();
            (b, json::accessor::ComponentType::U16)
        } else {
            let b = mesh
                .triangles
                .iter()
                .flatten()
                .flat_map(|&i| i.to_le_bytes())
                .collect();
            (b, json::accessor::ComponentType::U32)
        };
        let view = self.view(&bytes, json::buffer::Target::ElementArrayBuffer);
        let indices = self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64(mesh.triangles.len() as u64 * 3),
            component_type: Valid(json::accessor::GenericComponentType(kind)),
            extensions: None,
            extras: None,
            type_: Valid(json::accessor::Type::Scalar),
            min: None,
            max: None,
            name: None,
            normalized: false,
            sparse: None,
        });
        json::mesh::Primitive {
            attributes: [(Valid(json::mesh::Semantic::Positions), positions)].into(),
            extensions: None,
            extras: None,
            indices: Some(indices),
            material,
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    fn mesh(
        &mut self,
        name: &str,
        primitives: Vec<json::mesh::Primitive>,
    ) -> json::Index<json::Mesh> {
        self.root.push(json::Mesh {
            extensions: None,
            extras: None,
            name: Some(name.into()),
            primitives,
            weights: None,
        })
    }

    /// A part as a node of its own, its meshes (already in world coordinates) untransformed,
    /// drawn in `material` (or the viewer's default).
    fn part(
        &mut self,
        part: &Part,
        material: Option<json::Index<json::Material>>,
    ) -> json::Index<json::Node> {
        let prims: Vec<_> = part
            .meshes
            .iter()
            .filter(|m| !m.triangles.is_empty())
            .map(|m| self.primitive(m, material))
            .collect();
        let mesh = (!prims.is_empty()).then(|| self.mesh(&part.name, prims));
        self.root.push(json::Node {
            mesh,
            name: Some(part.name.clone()),
            ..Default::default()
        })
    }

    fn unlit(&mut self, name: &str, rgb: [f32; 3]) -> json::Index<json::Material> {
        let mut ext = json::extensions::material::Material::default();
        ext.others
            .insert(UNLIT.into(), Value::Object(Default::default()));
        self.root.push(json::Material {
            name: Some(name.into()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([
                    rgb[0], rgb[1], rgb[2], 1.0,
                ]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(1.0),
                ..Default::default()
            },
            extensions: Some(ext),
            ..Default::default()
        })
    }

    /// The `DH frames` node: per frame a node at its pose, with a triad (X red, Y green,
    /// Z blue) and, for joint frames, the joint axis along Z.
    fn frames(&mut self, a: &Annotation) -> json::Index<json::Node> {
        // unit arrows along +Z, turned onto X and Y by cyclic permutations (rotations)
        let arrow = |m: Mesh, perm: Turn| Mesh {
            positions: m.positions.iter().map(perm).collect(),
            triangles: m.triangles,
        };
        let unit_arrow = || {
            let mut shaft = cylinder_mesh(0.025, 0.0, 0.8, 12);
            let head = cone_mesh(0.07, 0.8, 1.0, 12);
            let base = shaft.positions.len() as u32;
            shaft.positions.extend(head.positions);
            shaft
                .triangles
                .extend(head.triangles.iter().map(|t| t.map(|i| i + base)));
            shaft
        };
        let colours = [
            ("DH X (red)", [1.0, 0.0, 0.0]),
            ("DH Y (green)", [0.0, 0.8, 0.0]),
            ("DH Z (blue)", [0.0, 0.2, 1.0]),
        ];
        let perms: [Turn; 3] = [
            |p| Point3::new(p.z, p.x, p.y),
            |p| Point3::new(p.y, p.z, p.x),
            |p| *p,
        ];
        let mut prims = Vec::new();
        for ((name, rgb), perm) in colours.into_iter().zip(perms) {
            let material = self.unlit(name, rgb);
            prims.push(self.primitive(&arrow(unit_arrow(), perm), Some(material)));
        }
        let triad = self.mesh("DH triad", prims);
        let axis_material = self.unlit("DH joint axis (yellow)", [1.0, 0.8, 0.0]);
        let axis_prim = self.primitive(&cylinder_mesh(1.0, -0.5, 0.5, 16), Some(axis_material));
        let axis = self.mesh("DH joint axis", vec![axis_prim]);
        let s = (TRIAD * a.size) as f32;
        let (r, l) = ((AXIS_RADIUS * a.size) as f32, (AXIS_LENGTH * a.size) as f32);
        let mut children = Vec::new();
        for f in &a.frames {
            let mut kids = vec![self.root.push(json::Node {
                mesh: Some(triad),
                name: Some(format!("{} triad", f.name)),
                scale: Some([s, s, s]),
                ..Default::default()
            })];
            if f.joint_axis {
                kids.push(self.root.push(json::Node {
                    mesh: Some(axis),
                    name: Some(format!("{} joint axis", f.name)),
                    scale: Some([r, r, l]),
                    ..Default::default()
                }));
            }
            let t = f.pose.translation.vector;
            let q = UnitQuaternion::from_rotation_matrix(&f.pose.rotation);
            children.push(self.root.push(json::Node {
                children: Some(kids),
                name: Some(f.name.clone()),
                translation: Some([t.x as f32, t.y as f32, t.z as f32]),
                rotation: Some(json::scene::UnitQuaternion([
                    q.i as f32, q.j as f32, q.k as f32, q.w as f32,
                ])),
                extras: raw(&f.extras),
                ..Default::default()
            }));
        }
        let back = (1.0 / a.scene_unit) as f32;
        self.root.push(json::Node {
            children: Some(children),
            name: Some(FRAMES_NODE.into()),
            scale: (a.scene_unit != 1.0).then_some([back, back, back]),
            extras: raw(&a.extras),
            ..Default::default()
        })
    }
}

fn raw(v: &Value) -> json::Extras {
    serde_json::value::to_raw_value(v).ok()
}
