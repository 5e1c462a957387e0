//! COLLADA (`.dae`) parts: dae-parser reads the document; the scene graph is walked here, so
//! that every instance of a geometry is placed by the whole chain of node transforms above it
//! (`<matrix>`, `<translate>`, `<rotate>`, `<scale>`, through `<instance_node>` references
//! too), in f64, and the file's `<unit meter>` scales positions and translations alike. A
//! reader that drops a transform it deems "near identity" moves a link by millimetres: the
//! Franka Panda's `link4.dae` carries a 3 mm node offset.

use crate::mesh::Mesh;
use dae_parser::{
    Document, Geometry, GeometryElement, LocalMap, Node, Primitive, Semantic, Source, Transform,
};
use nalgebra::{Matrix4, Point3, Rotation3, Unit, Vector3};
use std::path::Path;

/// Every element of a kind by its id; of elements sharing an id (exporters repeat ids such as
/// `Camera_001`, which the schema forbids), the first, as other readers do. (dae-parser's own
/// maps refuse such files, and its traversal trait is sealed: one expansion per kind.)
macro_rules! first_by_id {
    ($doc:expr, $ty:ty) => {{
        let mut map: LocalMap<'_, $ty> = LocalMap::default();
        $doc.for_each(|e: &$ty| {
            if let Some(k) = e.id.as_deref() {
                map.0.entry(k).or_insert(e);
            }
        });
        map
    }};
}

/// Deepest node nesting followed (an `<instance_node>` cycle would never end).
const MAX_DEPTH: usize = 256;

/// The meshes of a COLLADA file's visual scene, in metres times `scale`, each placed by its
/// nodes; mirroring nodes keep their faces outward.
///
/// # Errors
/// A description of what is wrong (unreadable XML, a reference to a missing element, an index
/// out of range, a cycle of node references), for the caller to name the file.
pub fn load_collada(path: &Path, scale: f64) -> Result<Vec<Mesh>, String> {
    // dae-parser holds files to the schema; many real exports break it in their metadata
    // (MeshLab writes <up_axis> before <created>, old Blender exporters say version 1.4.0):
    // those are read by mesh-loader, which places nodes itself (see `lenient`)
    // the file is read once, for the depth guard, dae-parser and the fallback's check
    let bytes = dhx_read::read_bytes(path).map_err(|e| e.to_string())?;
    let text = String::from_utf8_lossy(&bytes);
    // dae-parser and mesh-loader recurse once per level: a file nested deeper than any mesh
    // would overflow the stack
    let depth = crate::xml_depth(&text);
    if depth > crate::MAX_XML_DEPTH {
        return Err(format!(
            "its elements nest {depth} deep, more than a mesh file has ({})",
            crate::MAX_XML_DEPTH
        ));
    }
    let doc = match Document::from_reader(&bytes[..]) {
        Ok(doc) => doc,
        Err(refused) => {
            if let Some(why) = unreadable_by_fallback(&text) {
                return Err(format!(
                    "dae-parser refuses it ({refused:?}), and its geometry is malformed: {why}"
                ));
            }
            if let Some(why) = misplaced_by_fallback(&text) {
                return Err(format!(
                    "dae-parser refuses it ({refused:?}), and the fallback reader (mesh-loader) would misplace it: {why}"
                ));
            }
            return lenient(path, scale);
        }
    };
    let unit = f64::from(doc.asset.unit.meter);
    if !(unit.is_finite() && unit > 0.0) {
        return Err(format!("<unit meter=\"{unit}\"> is not a positive length"));
    }
    let maps = Maps {
        geometries: first_by_id!(doc, Geometry),
        nodes: first_by_id!(doc, Node),
        sources: first_by_id!(doc, Source),
    };
    let scene = doc
        .get_visual_scene()
        .ok_or("no <scene> with an <instance_visual_scene> that exists")?;
    let mut meshes = Vec::new();
    let root = Matrix4::new_scaling(unit * scale);
    for node in &scene.nodes {
        walk(node, &root, 0, &maps, &mut meshes, &mut (0, 0))?;
    }
    Ok(meshes)
}

/// A COLLADA file the schema-bound reader refuses, read by mesh-loader: geometry and
/// `<unit>` alike, but its placement of nodes is its own (it leaves out node transforms
/// within 1 % of identity, and `<instance_node>`). MeshLab and old Blender exports, which it
/// is here for, carry identity nodes.
fn lenient(path: &Path, scale: f64) -> Result<Vec<Mesh>, String> {
    let scene = mesh_loader::Loader::default()
        .merge_meshes(false)
        .load_collada(path)
        .map_err(|e| format!("not a readable COLLADA file: {e}"))?;
    Ok(scene
        .meshes
        .iter()
        .map(|m| Mesh {
            positions: m
                .vertices
                .iter()
                .map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])) * scale)
                .collect(),
            triangles: m.faces.clone(),
        })
        .collect())
}

/// What in a COLLADA text mesh-loader would index out of bounds or assert on (it panics
/// there; found by fuzzing): a `<vertices>` position source that is not three floats a
/// point, an accessor claiming more numbers than its array holds, a primitive whose VERTEX
/// input is not its own mesh's `<vertices>`, an index past its source's count. Text that is
/// no well-formed XML: none (mesh-loader decides).
fn unreadable_by_fallback(text: &str) -> Option<String> {
    let doc = roxmltree::Document::parse(text).ok()?;
    let by_id = |id: &str| {
        let id = id.strip_prefix('#').unwrap_or(id);
        doc.descendants()
            .find(|n| n.is_element() && n.attribute("id") == Some(id))
    };
    // a source's accessor: how many items it holds (none when mesh-loader would not use it:
    // not `width` floats an item), or what would make mesh-loader panic
    let items = |source: &str, width: usize| -> Result<Option<usize>, String> {
        let src = by_id(source).ok_or_else(|| format!("source {source} does not exist"))?;
        let acc = src
            .descendants()
            .find(|n| n.has_tag_name("accessor"))
            .ok_or_else(|| format!("source {source} has no <accessor>"))?;
        let array = acc
            .attribute("source")
            .and_then(by_id)
            .filter(|a| a.has_tag_name("float_array"))
            .ok_or_else(|| format!("the accessor of {source} names no <float_array>"))?;
        let number = |a: &str, default: usize| -> Result<usize, String> {
            acc.attribute(a).map_or(Ok(default), |v| {
                v.trim()
                    .parse::<usize>()
                    .map_err(|_| format!("the accessor of {source} has {a}={v:?}"))
            })
        };
        let (count, stride) = (number("count", 0)?, number("stride", 1)?);
        let params: Vec<_> = acc.children().filter(|c| c.has_tag_name("param")).collect();
        if stride < width
            || params.len() < width
            || params.iter().any(|p| p.attribute("type") != Some("float"))
        {
            return Ok(None);
        }
        let numbers = array.text().unwrap_or("").split_whitespace().count();
        if count.checked_mul(stride).is_none_or(|n| n > numbers) {
            return Err(format!(
                "the accessor of {source} claims {count} items of {stride}, its array holds {numbers} numbers"
            ));
        }
        Ok(Some(count))
    };
    let primitives = [
        "triangles",
        "polylist",
        "polygons",
        "trifans",
        "tristrips",
        "lines",
        "linestrips",
    ];
    for mesh in doc.descendants().filter(|n| n.has_tag_name("mesh")) {
        let vertices = mesh.children().find(|c| c.has_tag_name("vertices"));
        let check = || -> Result<(), String> {
            let vid = vertices
                .and_then(|v| v.attribute("id"))
                .ok_or("a <mesh> without <vertices id>")?;
            let position = vertices
                .and_then(|v| {
                    v.children().find(|c| {
                        c.has_tag_name("input") && c.attribute("semantic") == Some("POSITION")
                    })
                })
                .and_then(|i| i.attribute("source"))
                .ok_or_else(|| format!("<vertices id={vid:?}> has no POSITION input"))?;
            let positions = items(position, 3)?.ok_or_else(|| {
                format!("the positions of {position} are not three floats a point")
            })?;
            for prim in mesh
                .children()
                .filter(|c| primitives.contains(&c.tag_name().name()))
            {
                let name = prim.tag_name().name();
                let mut inputs: Vec<(usize, usize, String)> = Vec::new();
                for input in prim.children().filter(|c| c.has_tag_name("input")) {
                    let semantic = input.attribute("semantic").unwrap_or("");
                    let source = input.attribute("source").unwrap_or("");
                    let offset: usize = input
                        .attribute("offset")
                        .and_then(|o| o.trim().parse().ok())
                        .ok_or_else(|| format!("a <{name}> input without a whole offset"))?;
                    let count = match semantic {
                        "VERTEX" if source.strip_prefix('#') == Some(vid) => positions,
                        "VERTEX" => {
                            return Err(format!(
                                "a <{name}> takes its VERTEX from {source}, not its mesh's <vertices id={vid:?}>"
                            ));
                        }
                        // mesh-loader indexes these only when their accessors are usable
                        "NORMAL" | "COLOR" => items(source, 3)?.unwrap_or(usize::MAX),
                        "TEXCOORD" => items(source, 2)?.unwrap_or(usize::MAX),
                        _ => usize::MAX,
                    };
                    inputs.push((offset, count, format!("{semantic} {source}")));
                }
                let stride = inputs.iter().map(|i| i.0 + 1).max().unwrap_or(1);
                for p in prim.children().filter(|c| c.has_tag_name("p")) {
                    let text = p.text().unwrap_or("");
                    for (k, v) in text.split_whitespace().enumerate() {
                        let Ok(index) = v.parse::<usize>() else {
                            continue; // mesh-loader reports what is not an index itself
                        };
                        for (offset, count, what) in &inputs {
                            if k % stride == *offset && index >= *count {
                                return Err(format!(
                                    "a <{name}> indexes item {index} of {what}, which has {count}"
                                ));
                            }
                        }
                    }
                }
            }
            Ok(())
        };
        if let Err(why) = check() {
            return Some(why);
        }
    }
    None
}

/// What mesh-loader would place wrongly in a COLLADA text, if anything: `<instance_node>`
/// (not followed), nested node transforms (composed in the wrong order), a transform within
/// 1 % of identity but not identity (dropped), a mirroring transform (faces turned inside
/// out), translations under a `<unit>` other than 1 (left unscaled), a geometry instanced
/// twice (placed once), a geometry in no node (taken anyway), `<tristrips>` (read as fans).
/// Text that is no well-formed XML: none (mesh-loader decides).
fn misplaced_by_fallback(text: &str) -> Option<String> {
    let doc = roxmltree::Document::parse(text).ok()?;
    let unit = doc
        .descendants()
        .find(|n| n.has_tag_name("unit") && n.parent().is_some_and(|p| p.has_tag_name("asset")))
        .and_then(|n| n.attribute("meter"))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .unwrap_or(1.0);
    if doc.descendants().any(|n| n.has_tag_name("tristrips")) {
        return Some("it has <tristrips>, which mesh-loader reads as fans".into());
    }
    let scenes = doc.descendants().filter(|n| n.has_tag_name("visual_scene"));
    let mut instanced = std::collections::HashMap::<&str, usize>::new();
    for scene in scenes {
        for node in scene.descendants().filter(|n| n.has_tag_name("node")) {
            let name = node
                .attribute("id")
                .or(node.attribute("name"))
                .unwrap_or("?");
            if node.children().any(|c| c.has_tag_name("instance_node")) {
                return Some(format!("node {name} has an <instance_node>"));
            }
            for g in node
                .children()
                .filter(|c| c.has_tag_name("instance_geometry"))
            {
                let url = g.attribute("url").unwrap_or("");
                let n = instanced.entry(url).or_default();
                *n += 1;
                if *n > 1 {
                    return Some(format!("geometry {url} is instanced more than once"));
                }
            }
            let Some(m) = node_transform(&node) else {
                return Some(format!("node {name} has a transform that is not numbers"));
            };
            let off = (m - Matrix4::identity()).abs().max();
            if off == 0.0 {
                continue;
            }
            if off <= 1e-2 {
                return Some(format!(
                    "node {name}'s transform is within 1 % of identity ({off:.1e}) and would be dropped"
                ));
            }
            if m.fixed_view::<3, 3>(0, 0).determinant() < 0.0 {
                return Some(format!("node {name} mirrors"));
            }
            if unit != 1.0 && m.fixed_view::<3, 1>(0, 3).norm() > 0.0 {
                return Some(format!(
                    "node {name} translates, and <unit meter=\"{unit}\"> would not scale it"
                ));
            }
            let nested = node
                .ancestors()
                .skip(1)
                .filter(|a| a.has_tag_name("node"))
                .any(|a| node_transform(&a).is_none_or(|t| t != Matrix4::identity()));
            if nested {
                return Some(format!(
                    "node {name} and a node above it both transform (composed in the wrong order)"
                ));
            }
        }
    }
    // mesh-loader takes every geometry of the library, instanced or not
    for g in doc.descendants().filter(|n| n.has_tag_name("geometry")) {
        let id = g.attribute("id").unwrap_or("");
        if !instanced.contains_key(format!("#{id}").as_str()) {
            return Some(format!("geometry {id} is in no node of the scene"));
        }
    }
    None
}

/// A node's own transform, its transform elements composed in document order; none when one
/// of them is not the numbers it should hold.
fn node_transform(node: &roxmltree::Node) -> Option<Matrix4<f64>> {
    let mut m = Matrix4::identity();
    for c in node.children().filter(roxmltree::Node::is_element) {
        let v: Vec<f64> = match c.tag_name().name() {
            "matrix" | "translate" | "rotate" | "scale" => c
                .text()
                .unwrap_or("")
                .split_whitespace()
                .map(str::parse)
                .collect::<Result<_, _>>()
                .ok()?,
            _ => continue,
        };
        let t = match (c.tag_name().name(), v.len()) {
            ("matrix", 16) => Matrix4::from_row_slice(&v),
            ("translate", 3) => Matrix4::new_translation(&nalgebra::Vector3::new(v[0], v[1], v[2])),
            ("scale", 3) => {
                Matrix4::new_nonuniform_scaling(&nalgebra::Vector3::new(v[0], v[1], v[2]))
            }
            ("rotate", 4) => {
                let axis = nalgebra::Vector3::new(v[0], v[1], v[2]).try_normalize(0.0)?;
                nalgebra::Rotation3::from_axis_angle(
                    &nalgebra::Unit::new_unchecked(axis),
                    v[3].to_radians(),
                )
                .to_homogeneous()
            }
            _ => return None,
        };
        m *= t;
    }
    Some(m)
}

struct Maps<'a> {
    geometries: LocalMap<'a, Geometry>,
    nodes: LocalMap<'a, Node>,
    sources: LocalMap<'a, Source>,
}

/// One COLLADA transform element as a matrix, in f64 (the file's f32 promoted first).
/// Written here rather than through dae-parser's `nalgebra` feature, which brings a second
/// nalgebra (0.33) into the build and panics on `<skew>`.
fn transform_matrix(t: &Transform) -> Result<Matrix4<f64>, String> {
    let v3 = |a: &[f32]| Vector3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]));
    Ok(match t {
        // <matrix> lists its 16 numbers row by row
        Transform::Matrix(m) => Matrix4::from_fn(|r, c| f64::from(m.0[4 * r + c])),
        Transform::Translate(tr) => Matrix4::new_translation(&v3(&tr.0[..])),
        Transform::Scale(sc) => Matrix4::new_nonuniform_scaling(&v3(&sc.0[..])),
        Transform::Rotate(rot) => {
            let axis = v3(rot.axis());
            if axis.norm().is_nan() || axis.norm() == 0.0 {
                return Err("a <rotate> with a zero axis".into());
            }
            Rotation3::from_axis_angle(
                &Unit::new_normalize(axis),
                f64::from(rot.angle()).to_radians(),
            )
            .to_homogeneous()
        }
        // the frame of a camera at `eye` looking at `target`: its -Z points at the target
        Transform::LookAt(l) => {
            let (eye, target, up) = (v3(l.eye()), v3(l.target()), v3(l.up()));
            let z = eye - target;
            let x = up.cross(&z);
            if [z.norm(), x.norm()].iter().any(|n| n.is_nan() || *n == 0.0) {
                return Err("a <lookat> whose eye, target and up give no frame".into());
            }
            let (z, x) = (z.normalize(), x.normalize());
            let y = z.cross(&x);
            let mut m = Matrix4::identity();
            m.fixed_view_mut::<3, 1>(0, 0).copy_from(&x);
            m.fixed_view_mut::<3, 1>(0, 1).copy_from(&y);
            m.fixed_view_mut::<3, 1>(0, 2).copy_from(&z);
            m.fixed_view_mut::<3, 1>(0, 3).copy_from(&eye);
            m
        }
        Transform::Skew(_) => return Err("<skew> transforms are not supported".into()),
    })
}

fn walk(
    node: &Node,
    parent: &Matrix4<f64>,
    depth: usize,
    maps: &Maps<'_>,
    out: &mut Vec<Mesh>,
    used: &mut (usize, usize),
) -> Result<(), String> {
    let name = || node.id.as_deref().or(node.name.as_deref()).unwrap_or("?");
    if depth > MAX_DEPTH {
        return Err(format!(
            "node {} is nested deeper than {MAX_DEPTH} (a cycle of <instance_node>?)",
            name()
        ));
    }
    // `<instance_node>` places a node once per path to it, and a 6 KB file of nodes each
    // instancing the next four times is 4^30 paths (found by a hostile-input review; it ran
    // until memory was gone)
    // node instances and vertices placed so far
    used.0 += 1;
    let most = crate::limits().node_instances;
    if used.0 > most {
        return Err(format!(
            "the scene places more than {most} node instances (<instance_node> places a node once per path to it; node {} is reached again); dhx's --limit instances=N raises the limit",
            name()
        ));
    }
    // COLLADA's transform elements post-multiply, in document order
    let mut m = *parent;
    for t in &node.transforms {
        m *= transform_matrix(t).map_err(|why| format!("node {}: {why}", name()))?;
    }
    if !m.iter().all(|v| v.is_finite()) {
        return Err(format!("node {}: its transform is not finite", name()));
    }
    for g in &node.instance_geometry {
        let geometry = maps.geometries.get(&g.url).ok_or_else(|| {
            format!(
                "node {}: <instance_geometry url=\"{}\"> names no geometry",
                name(),
                g.url
            )
        })?;
        let placed = geometry_meshes(geometry, &m, &maps.sources)?;
        used.1 += placed.iter().map(|p| p.positions.len()).sum::<usize>();
        let most = crate::limits().placed_vertices;
        if used.1 > most {
            return Err(format!(
                "node {}: the placed meshes reach more than {most} vertices (each <instance_geometry> places its mesh again); dhx's --limit vertices=N raises the limit",
                name()
            ));
        }
        out.extend(placed);
    }
    for n in &node.instance_node {
        let child = maps.nodes.get(&n.url).ok_or_else(|| {
            format!(
                "node {}: <instance_node url=\"{}\"> names no node",
                name(),
                n.url
            )
        })?;
        walk(child, &m, depth + 1, maps, out, used)?;
    }
    for child in &node.children {
        walk(child, &m, depth + 1, maps, out, used)?;
    }
    Ok(())
}

/// One mesh per triangle-bearing primitive of a geometry, placed by `m`. Lines carry no
/// surface and are left out.
fn geometry_meshes(
    g: &Geometry,
    m: &Matrix4<f64>,
    sources: &LocalMap<'_, Source>,
) -> Result<Vec<Mesh>, String> {
    let id = g.id.as_deref().unwrap_or("?");
    let GeometryElement::Mesh(mesh) = &g.element else {
        return Ok(Vec::new());
    };
    let bad = |why: String| format!("geometry {id}: {why}");
    let vertices = mesh
        .vertices
        .as_ref()
        .ok_or_else(|| bad("no <vertices>".into()))?;
    let input = vertices
        .inputs
        .iter()
        .find(|i| i.semantic == Semantic::Position)
        .ok_or_else(|| bad("<vertices> has no POSITION input".into()))?;
    // a geometry's own sources first: exporters repeat source ids across geometries
    let own = match &input.source {
        dae_parser::Url::Fragment(id) => mesh
            .sources
            .iter()
            .find(|s| s.id.as_deref() == Some(id.as_str())),
        dae_parser::Url::Other(_) => None,
    };
    let source = own
        .or_else(|| sources.get_raw(&input.source))
        .ok_or_else(|| {
            bad(format!(
                "POSITION names {}, which is no <source>",
                input.source
            ))
        })?;
    let Some(dae_parser::ArrayElement::Float(array)) = &source.array else {
        return Err(bad("its positions are not a <float_array>".into()));
    };
    let acc = &source.accessor;
    let stride = acc.stride.max(3);
    let values = &array.val;
    let count = acc.count;
    if acc.offset + count.saturating_sub(1) * stride + 3 > values.len() && count > 0 {
        return Err(bad(format!(
            "its accessor reads {count} positions of stride {stride} from {} numbers",
            values.len()
        )));
    }
    let positions: Vec<Point3<f64>> = (0..count)
        .map(|i| {
            let k = acc.offset + i * stride;
            let p = Point3::new(
                f64::from(values[k]),
                f64::from(values[k + 1]),
                f64::from(values[k + 2]),
            );
            m.transform_point(&p)
        })
        .collect();
    // a mirroring placement turns faces inside out unless their winding is reversed
    let mirrored = m.fixed_view::<3, 3>(0, 0).determinant() < 0.0;
    let mut out = Vec::new();
    for prim in &mesh.elements {
        let (inputs, polygons): (&dae_parser::InputList, Vec<Vec<&[u32]>>) = match prim {
            Primitive::Triangles(t) => (
                &t.inputs,
                t.data.prim.iter().map(|p| vec![&p[..]]).collect(),
            ),
            Primitive::PolyList(p) => (&p.inputs, vec![vec![&p.data.prim[..]]]),
            Primitive::Polygons(p) => (
                &p.inputs,
                vec![p.data.0.iter().map(|h| &h.verts[..]).collect()],
            ),
            Primitive::TriFans(t) => (
                &t.inputs,
                vec![t.data.prim.iter().map(|p| &p[..]).collect()],
            ),
            Primitive::TriStrips(t) => (
                &t.inputs,
                vec![t.data.prim.iter().map(|p| &p[..]).collect()],
            ),
            Primitive::Lines(_) | Primitive::LineStrips(_) => continue,
        };
        let step = inputs.stride.max(1);
        let offset = inputs
            .iter()
            .find(|i| i.input.semantic == Semantic::Vertex)
            .ok_or_else(|| bad("a primitive has no VERTEX input".into()))?
            .offset as usize;
        // the position index of each vertex of an index list
        let index = |list: &[u32]| -> Result<Vec<u32>, String> {
            if !list.len().is_multiple_of(step) {
                return Err(bad(format!(
                    "an index list of {} is no multiple of its {step} inputs",
                    list.len()
                )));
            }
            list.chunks_exact(step)
                .map(|c| {
                    let i = c[offset.min(step - 1)];
                    if (i as usize) < positions.len() {
                        Ok(i)
                    } else {
                        Err(bad(format!(
                            "a primitive refers to position {i} of {}",
                            positions.len()
                        )))
                    }
                })
                .collect()
        };
        let mut triangles: Vec<[u32; 3]> = Vec::new();
        match prim {
            Primitive::Triangles(_) => {
                for list in polygons.iter().flatten() {
                    let ids = index(list)?;
                    triangles.extend(ids.chunks_exact(3).map(|c| [c[0], c[1], c[2]]));
                }
            }
            Primitive::PolyList(p) => {
                let ids = index(&p.data.prim)?;
                let mut at = 0usize;
                for &n in p.data.vcount.iter() {
                    let n = n as usize;
                    let Some(poly) = ids.get(at..at + n) else {
                        return Err(bad("<vcount> counts more vertices than <p> has".into()));
                    };
                    fan(poly, &mut triangles);
                    at += n;
                }
            }
            Primitive::Polygons(_) | Primitive::TriFans(_) => {
                for list in polygons.iter().flatten() {
                    fan(&index(list)?, &mut triangles);
                }
            }
            Primitive::TriStrips(_) => {
                for list in polygons.iter().flatten() {
                    let ids = index(list)?;
                    for (k, w) in ids.windows(3).enumerate() {
                        triangles.push(if k % 2 == 0 {
                            [w[0], w[1], w[2]]
                        } else {
                            [w[1], w[0], w[2]]
                        });
                    }
                }
            }
            Primitive::Lines(_) | Primitive::LineStrips(_) => {}
        }
        if mirrored {
            for t in &mut triangles {
                t.swap(1, 2);
            }
        }
        if triangles.is_empty() {
            continue;
        }
        // only the positions this primitive uses: a source may hold others (of lines, of
        // another primitive), which are no surface of it
        let mut remap = vec![u32::MAX; positions.len()];
        let mut used = Vec::new();
        for t in &mut triangles {
            for i in t.iter_mut() {
                let r = &mut remap[*i as usize];
                if *r == u32::MAX {
                    *r = used.len() as u32;
                    used.push(positions[*i as usize]);
                }
                *i = *r;
            }
        }
        out.push(Mesh {
            positions: used,
            triangles,
        });
    }
    Ok(out)
}

/// A convex polygon's triangles, fanned from its first vertex.
fn fan(poly: &[u32], out: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        out.push([poly[0], poly[k], poly[k + 1]]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dae_parser::{LookAt, Matrix, Rotate, Scale, Skew, Translate};

    fn apply(t: Transform, p: [f64; 3]) -> Point3<f64> {
        let m = transform_matrix(&t).unwrap();
        Point3::from_homogeneous(m * Point3::new(p[0], p[1], p[2]).to_homogeneous()).unwrap()
    }

    #[test]
    fn transforms_map_points_as_the_spec_says() {
        let near = |a: Point3<f64>, b: [f64; 3]| (a - Point3::from(b)).norm() < 1e-12;
        // <rotate>: axis, then degrees, right-handed
        assert!(near(
            apply(Rotate::new([0.0, 0.0, 2.0], 90.0).into(), [1.0, 0.0, 0.0]),
            [0.0, 1.0, 0.0]
        ));
        assert!(near(
            apply(Translate::new([1.0, 2.0, 3.0]).into(), [1.0, 0.0, 0.0]),
            [2.0, 2.0, 3.0]
        ));
        assert!(near(
            apply(Scale::new([2.0, 3.0, 4.0]).into(), [1.0, 1.0, 1.0]),
            [2.0, 3.0, 4.0]
        ));
        // <matrix> is written row by row: the translation is the last column
        let m = Matrix::new([
            1., 0., 0., 5., 0., 1., 0., 6., 0., 0., 1., 7., 0., 0., 0., 1.,
        ]);
        assert!(near(apply(m.into(), [0.0, 0.0, 0.0]), [5.0, 6.0, 7.0]));
        // <lookat>: a camera at the eye whose -Z points at the target and Y is up
        let l = LookAt::new([0.0, 0.0, 5.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(near(
            apply(l.clone().into(), [0.0, 0.0, -5.0]),
            [0.0, 0.0, 0.0]
        ));
        assert!(near(apply(l.into(), [0.0, 1.0, 0.0]), [0.0, 1.0, 5.0]));
    }

    #[test]
    fn degenerate_transforms_are_errors_not_panics() {
        let skew = Skew::new(30.0, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(
            transform_matrix(&skew.into())
                .unwrap_err()
                .contains("<skew>")
        );
        assert!(transform_matrix(&Rotate::new([0.0; 3], 10.0).into()).is_err());
        let l = LookAt::new([0.0; 3], [0.0; 3], [0.0, 1.0, 0.0]);
        assert!(transform_matrix(&l.into()).is_err());
    }
    /// Files dae-parser refuses go to mesh-loader, which indexes and asserts unchecked:
    /// each way it would panic is named instead (the first found by fuzzing).
    #[test]
    fn what_the_fallback_would_panic_on_is_named() {
        let file = |accessor: &str, p: &str, vertex: &str| {
            format!(
                r##"<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
<asset><unit meter="1"/><up_axis>Z_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh>
<source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common>{accessor}</technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="{vertex}" offset="0"/><p>{p}</p></triangles>
</mesh></geometry></library_geometries>
<library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#s"/></scene></COLLADA>"##
            )
        };
        let xyz = r#"<param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>"#;
        let good = format!(r##"<accessor source="#pa" count="3" stride="3">{xyz}</accessor>"##);
        assert_eq!(unreadable_by_fallback(&file(&good, "0 1 2", "#v")), None);
        for (accessor, p, vertex, why) in [
            (
                good.clone(),
                "0 1 3",
                "#v",
                "indexes item 3 of VERTEX #v, which has 3",
            ),
            (
                good.replace("stride=\"3\"", "stride=\"1\""),
                "0 1 2",
                "#v",
                "not three floats",
            ),
            (
                good.replace("count=\"3\"", "count=\"4\""),
                "0 1 2",
                "#v",
                "claims 4 items of 3",
            ),
            (
                good.replace("#pa", "#nothing"),
                "0 1 2",
                "#v",
                "names no <float_array>",
            ),
            (good.clone(), "0 1 2", "#w", "not its mesh's <vertices"),
        ] {
            let text = file(&accessor, p, vertex);
            let got = unreadable_by_fallback(&text);
            assert!(
                got.as_deref().is_some_and(|g| g.contains(why)),
                "{why}: {got:?}"
            );
        }
    }
}
