//! Reading part files: STL (stl_io), OBJ (tobj), glTF (gltf) and COLLADA (dae-parser, its
//! scene graph and `<unit meter>` applied in `load_collada`). Lengths are scaled to metres
//! here.

use crate::MeshError;
use crate::mesh::{Mesh, Part};
use nalgebra::Point3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hash, Hasher};
use std::path::Path;

/// Reads one part file (`.stl`, `.obj`, `.glb`/`.gltf`, `.dae`), scaling lengths by `scale` (metres per unit).
///
/// # Errors
/// [`MeshError::Read`] for unreadable, corrupt or truncated files, [`MeshError::Mesh`] for NaN
/// vertices or a file without triangles, each naming the part.
pub fn load_part(path: &Path, scale: f64) -> Result<Part, MeshError> {
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let read_err = |why: String| MeshError::Read {
        part: name.clone(),
        why,
    };
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let meshes = match ext.as_str() {
        "stl" => {
            let mut bytes = dhx_read::read_bytes(path).map_err(|e| read_err(e.to_string()))?;
            // exporters (SolidWorks among them) begin binary files' free-form header with
            // "solid", which readers take for ASCII: a file exactly the size its triangle
            // count gives is binary, whatever its header says
            if bytes.starts_with(b"solid") && binary_stl_sized(&bytes) {
                bytes[..5].fill(0);
            }
            let ascii = bytes.starts_with(b"solid");
            if !ascii {
                binary_stl_complete(&bytes).map_err(read_err)?;
            }
            // a binary file's count is checked against its length: room for its triangles
            // and their corners (a closed mesh has about half as many corners as triangles)
            let count = if ascii {
                0
            } else {
                header_count(&bytes).map_or(0, |c| c as usize)
            };
            let mut cursor = std::io::Cursor::new(bytes);
            let invalid = |e: std::io::Error| {
                read_err(format!(
                    "not a valid {} STL file: {e}",
                    if ascii { "ASCII" } else { "binary" }
                ))
            };
            let triangles = stl_io::create_stl_reader(&mut cursor).map_err(invalid)?;
            vec![index_stl(triangles, count, scale).map_err(invalid)?]
        }
        "obj" => {
            let opts = tobj::LoadOptions {
                triangulate: true,
                single_index: false,
                ignore_points: true,
                ignore_lines: true,
            };
            let (models, _) = tobj::load_obj(path, &opts)
                .map_err(|e| read_err(format!("not a valid OBJ file: {e}")))?;
            models
                .iter()
                .map(|m| Mesh {
                    positions: m
                        .mesh
                        .positions
                        .chunks_exact(3)
                        .map(|c| {
                            Point3::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])) * scale
                        })
                        .collect(),
                    triangles: m
                        .mesh
                        .indices
                        .chunks_exact(3)
                        .map(|c| [c[0], c[1], c[2]])
                        .collect(),
                })
                .collect()
        }
        "glb" | "gltf" => crate::gltf_read::load_gltf(path, false)?
            .into_iter()
            .flat_map(|p| p.meshes)
            .map(|m| Mesh {
                positions: m.positions.iter().map(|p| p * scale).collect(),
                triangles: m.triangles,
            })
            .collect(),
        "dae" => crate::collada::load_collada(path, scale).map_err(read_err)?,
        other => {
            return Err(read_err(format!(
                "cannot read .{other} parts (STL, OBJ, glTF, GLB and COLLADA are read)"
            )));
        }
    };
    let part = Part { name, meshes };
    validate(&part)?;
    Ok(part)
}

/// An STL file's triangles as an indexed mesh in metres: corners with the same bits are one
/// vertex, numbered as they first come (what `stl_io::read_stl` gives). Its map hashes
/// with SipHash, a fifth of `dhx axes` on a million triangles; the bits of three `f32`s
/// need no protection from chosen collisions (a colliding file costs time, never a wrong
/// vertex: keys are compared whole), so they are mixed once by [`dhx_geom::mix`].
fn index_stl(
    triangles: impl Iterator<Item = std::io::Result<stl_io::Triangle>>,
    count: usize,
    scale: f64,
) -> std::io::Result<Mesh> {
    let mut index: HashMap<Corner, u32, BuildHasherDefault<dhx_geom::PreMixed>> =
        HashMap::with_capacity_and_hasher(count / 2 + 1, BuildHasherDefault::default());
    let mut mesh = Mesh {
        positions: Vec::with_capacity(count / 2 + 1),
        triangles: Vec::with_capacity(count),
    };
    for t in triangles {
        let t = t?;
        let corner = |v: &stl_io::Vector<f32>| Corner(v.0.map(f32::to_bits));
        let mut face = [0u32; 3];
        for (slot, v) in face.iter_mut().zip(&t.vertices) {
            let next = mesh.positions.len() as u32;
            *slot = *index.entry(corner(v)).or_insert(next);
            if *slot == next {
                mesh.positions.push(
                    Point3::new(f64::from(v.0[0]), f64::from(v.0[1]), f64::from(v.0[2])) * scale,
                );
            }
        }
        mesh.triangles.push(face);
    }
    Ok(mesh)
}

/// An STL corner by its coordinates' bits, hashed by [`dhx_geom::mix`] once.
#[derive(PartialEq, Eq)]
struct Corner([u32; 3]);

impl Hash for Corner {
    fn hash<H: Hasher>(&self, h: &mut H) {
        h.write_u64(dhx_geom::mix(&self.0.map(i64::from)));
    }
}

/// The triangle count at bytes 80..84 of a binary STL (after its 80-byte header), `None`
/// for a file shorter than that.
fn header_count(bytes: &[u8]) -> Option<u64> {
    let c = bytes.get(80..84)?;
    Some(u64::from(u32::from_le_bytes([c[0], c[1], c[2], c[3]])))
}

/// Whether `bytes` are exactly as long as a binary STL of the triangle count at bytes
/// 80..84 (an 80-byte header, the count, 50 bytes a triangle). An ASCII file's bytes there
/// read as a count near 5e8 at least, so no ASCII file of a sane size passes.
fn binary_stl_sized(bytes: &[u8]) -> bool {
    header_count(bytes).is_some_and(|count| bytes.len() as u64 == 84 + 50 * count)
}

/// A binary STL's size against its header: the reader would say only "failed to fill
/// whole buffer" of a file cut short.
fn binary_stl_complete(bytes: &[u8]) -> Result<(), String> {
    let Some(count) = header_count(bytes) else {
        return Err(format!(
            "not a valid binary STL file: it has {} bytes, under the 84 of a binary STL's header (and it does not begin with \"solid\", as an ASCII one does)",
            bytes.len()
        ));
    };
    let needed = 84 + 50 * count;
    if (bytes.len() as u64) < needed {
        return Err(format!(
            "not a valid binary STL file: its header gives {count} triangles ({needed} bytes), the file has {} bytes: it is cut short",
            bytes.len()
        ));
    }
    Ok(())
}

/// Checks a part's numbers: finite vertices, triangle indices in range, some triangle.
///
/// # Errors
/// [`MeshError::Mesh`] naming the part.
pub fn validate(part: &Part) -> Result<(), MeshError> {
    let bad = |why: &str| MeshError::Mesh {
        part: part.name.clone(),
        why: why.into(),
    };
    for m in &part.meshes {
        if m.positions
            .iter()
            .any(|p| !p.coords.iter().all(|v| v.is_finite()))
        {
            return Err(bad("a vertex is NaN or infinite"));
        }
        if m.triangles
            .iter()
            .flatten()
            .any(|&i| i as usize >= m.positions.len())
        {
            return Err(bad("a triangle refers to a vertex that does not exist"));
        }
    }
    if part.meshes.iter().all(|m| m.triangles.is_empty()) {
        return Err(bad("the part has no triangles"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        // corners drawn from a small pool (so they repeat, -0.0 and 0.0 among them), written
        // as binary and as ASCII STL: the index is the one `stl_io::read_stl` builds
        #[test]
        fn stl_corners_are_indexed_as_stl_io_indexes_them(
            pool in proptest::collection::vec((-2i8..3, -2i8..3, -1i8..2), 1..12),
            faces in proptest::collection::vec((0usize..12, 0usize..12, 0usize..12), 1..40),
            ascii in proptest::bool::ANY,
        ) {
            let v = |i: usize| {
                let (x, y, z) = pool[i % pool.len()];
                let c = |a: i8| if a == -2 { -0.0 } else { f32::from(a) * 0.25 };
                stl_io::Vector::new([c(x), c(y), c(z)])
            };
            let tris: Vec<stl_io::Triangle> = faces
                .iter()
                .map(|&(a, b, c)| stl_io::Triangle {
                    normal: stl_io::Vector::new([0.0, 0.0, 1.0]),
                    vertices: [v(a), v(b), v(c)],
                })
                .collect();
            let mut bytes = Vec::new();
            if ascii {
                bytes.extend_from_slice(b"solid t\n");
                for t in &tris {
                    bytes.extend_from_slice(b"facet normal 0 0 1\nouter loop\n");
                    for p in &t.vertices {
                        bytes.extend_from_slice(
                            format!("vertex {:?} {:?} {:?}\n", p.0[0], p.0[1], p.0[2]).as_bytes(),
                        );
                    }
                    bytes.extend_from_slice(b"endloop\nendfacet\n");
                }
                bytes.extend_from_slice(b"endsolid t\n");
            } else {
                stl_io::write_stl(&mut bytes, tris.iter()).unwrap();
            }
            let theirs = stl_io::read_stl(&mut std::io::Cursor::new(bytes.clone())).unwrap();
            let mut cursor = std::io::Cursor::new(bytes);
            let ours = index_stl(stl_io::create_stl_reader(&mut cursor).unwrap(), faces.len(), 1.0)
                .unwrap();
            let their_points: Vec<[u64; 3]> = theirs
                .vertices
                .iter()
                .map(|p| p.0.map(|c| f64::from(c).to_bits()))
                .collect();
            let our_points: Vec<[u64; 3]> = ours
                .positions
                .iter()
                .map(|p| [p.x.to_bits(), p.y.to_bits(), p.z.to_bits()])
                .collect();
            proptest::prop_assert_eq!(our_points, their_points);
            let their_faces: Vec<[u32; 3]> =
                theirs.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
            proptest::prop_assert_eq!(ours.triangles, their_faces);
        }
    }

    #[test]
    fn binary_stl_whose_header_says_solid_is_read_as_binary() {
        let mut bytes = b"solid exported by a CAD kernel".to_vec();
        bytes.resize(80, b' ');
        bytes.extend(1u32.to_le_bytes());
        for v in [
            0.0f32, 0.0, 1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0, 0.0,
        ] {
            bytes.extend(v.to_le_bytes());
        }
        bytes.extend([0, 0]);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("part.stl");
        std::fs::write(&path, &bytes).unwrap();
        let part = load_part(&path, 1.0).unwrap();
        assert_eq!(part.meshes[0].triangles.len(), 1);
        let xs: Vec<f64> = part.meshes[0].positions.iter().map(|p| p.x).collect();
        assert!(xs.contains(&2.0), "{xs:?}");
        assert!(binary_stl_sized(&bytes) && !binary_stl_sized(b"solid p\nendsolid p\n"));
    }

    /// One triangle in a COLLADA file whose unit is the inch.
    const INCH_DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="inch" meter="0.0254"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="pos">
        <float_array id="pos-array" count="9">0 0 0 1 0 0 0 2 0</float_array>
        <technique_common><accessor source="#pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene"><node id="n"><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##;

    /// A Blender-like file in inches: a node 3 mm-scale offset (0.1 in, which a reader that
    /// drops "near identity" transforms loses), a mirroring node, and an `<instance_node>`
    /// of a library node turned 90° about Z.
    const NODES_DAE: &str = r##"<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><created>2026-01-01T00:00:00Z</created><modified>2026-01-01T00:00:00Z</modified>
    <unit name="inch" meter="0.0254"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="pos">
        <float_array id="pos-array" count="9">0 0 0 1 0 0 0 2 0</float_array>
        <technique_common><accessor source="#pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common>
      </source>
      <vertices id="verts"><input semantic="POSITION" source="#pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#verts" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_nodes>
    <node id="turned"><rotate>0 0 1 90</rotate><instance_geometry url="#tri"/></node>
  </library_nodes>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="shifted"><matrix>1 0 0 0.1 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#tri"/></node>
      <node id="mirror"><scale>1 1 -1</scale><translate>0 0 1</translate><instance_geometry url="#tri"/></node>
      <node id="ref"><translate>0 0 5</translate><instance_node url="#turned"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##;

    #[test]
    fn collada_nodes_place_every_instance_in_metres() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("nodes.dae");
        std::fs::write(&path, NODES_DAE).unwrap();
        let part = load_part(&path, 1.0).unwrap();
        assert_eq!(part.meshes.len(), 3);
        let inch = 0.0254;
        // dae-parser reads f32: the unit 0.0254 and cos 90° carry 1e-9 of a 0.1 m part
        let near = |p: &Point3<f64>, q: [f64; 3]| (p - Point3::from(q)).norm() < 1e-8;
        // the 0.1 in offset is kept, in metres
        let a = &part.meshes[0].positions;
        assert!(
            near(&a[0], [0.1 * inch, 0.0, 0.0]) && near(&a[1], [1.1 * inch, 0.0, 0.0]),
            "{a:?}"
        );
        // scale (1, 1, -1) after translate (0, 0, 1): z = -1 in; faces keep their outward side
        let b = &part.meshes[1];
        assert!(
            near(&b.positions[0], [0.0, 0.0, -inch]),
            "{:?}",
            b.positions
        );
        let normal = |m: &crate::mesh::Mesh| {
            let [i, j, k] = m.triangles[0].map(|v| m.positions[v as usize]);
            (j - i).cross(&(k - i)).normalize()
        };
        assert!((normal(&part.meshes[0]).z - 1.0).abs() < 1e-9);
        assert!(
            (normal(b).z + 1.0).abs() < 1e-9,
            "a mirrored face flips its normal with it"
        );
        // the library node, turned 90° about Z and lifted 5 in
        let c = &part.meshes[2].positions;
        assert!(near(&c[1], [0.0, inch, 5.0 * inch]), "{c:?}");
        assert!(near(&c[2], [-2.0 * inch, 0.0, 5.0 * inch]), "{c:?}");
    }

    /// A file dae-parser refuses (no `<created>`) whose node mesh-loader would misplace (a
    /// 3 mm offset, within its 1 % "identity") is refused by name, never misplaced; two
    /// geometries that repeat a source id each take their own positions.
    #[test]
    fn collada_files_are_placed_right_or_refused() {
        let dir = tempfile::tempdir().unwrap();
        let shifted = INCH_DAE
            .replace(r#"<unit name="inch" meter="0.0254"/>"#, "")
            .replace(
                r#"<node id="n">"#,
                r#"<node id="n"><translate>0.003 0 0</translate>"#,
            );
        let path = dir.path().join("shifted.dae");
        std::fs::write(&path, shifted).unwrap();
        let e = load_part(&path, 1.0).unwrap_err().to_string();
        assert!(
            e.contains("shifted") && e.contains("within 1 % of identity"),
            "{e}"
        );

        // a second geometry like the first, 10 times larger, repeating its source ids
        let tri = &NODES_DAE
            [NODES_DAE.find("<geometry").unwrap()..NODES_DAE.find("</geometry>").unwrap() + 11];
        let big = tri
            .replace(r#"id="tri" name="tri""#, r#"id="big" name="big""#)
            .replace("0 0 0 1 0 0 0 2 0", "0 0 0 10 0 0 0 20 0")
            .replace(r#"id="verts""#, r#"id="verts2""#)
            .replace(r##"source="#verts""##, r##"source="#verts2""##);
        let second = NODES_DAE
            .replace(
                "</library_geometries>",
                &format!("{big}</library_geometries>"),
            )
            .replace(
                r#"<node id="ref">"#,
                r##"<node id="b"><instance_geometry url="#big"/></node><node id="ref">"##,
            );
        let path = dir.path().join("repeated.dae");
        std::fs::write(&path, second).unwrap();
        let part = load_part(&path, 1.0).unwrap();
        let far = |m: &crate::mesh::Mesh| {
            m.positions
                .iter()
                .map(|p| p.coords.norm())
                .fold(0.0, f64::max)
        };
        let big = part.meshes.iter().map(far).fold(0.0, f64::max);
        assert!((big - 20.0 * 0.0254).abs() < 1e-8, "{big}");
    }

    #[test]
    fn collada_units_are_honoured() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("inch.dae");
        std::fs::write(&path, INCH_DAE).unwrap();
        let part = load_part(&path, 1.0).unwrap();
        let pts: Vec<&Point3<f64>> = part.points().collect();
        assert_eq!(pts.len(), 3);
        let far = pts.iter().map(|p| p.coords.norm()).fold(0.0, f64::max);
        assert!((far - 2.0 * 0.0254).abs() < 1e-9, "{far}");
        let bad = dir.path().join("bad.dae");
        std::fs::write(&bad, "<COLLADA><oops").unwrap();
        let e = load_part(&bad, 1.0).unwrap_err().to_string();
        assert!(e.contains("bad") && e.contains("COLLADA"), "{e}");
    }
}
