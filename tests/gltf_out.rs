//! `dhx extract --gltf-out`: the annotated glTF, read back. Each frame node's world pose is
//! checked against the DH table's own forward kinematics (an independent route from the
//! engine's placement), and the input's meshes against the input, byte for byte. The files
//! are kept in `target/tmp/annotated/` for `.ci/run` to pass through the Khronos validator.

use crate::harness::{root, run};
use dhx_extract::Pose;
use nalgebra::{Matrix4, Point3};
use std::path::{Path, PathBuf};

/// Where the written files are kept for the validator.
fn out_dir() -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("annotated");
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `dhx extract input --gltf-out out extra…`.
fn gltf_out(input: &str, out: &str, extra: &[&str]) -> crate::harness::Run {
    let mut args = vec!["extract", input, "--gltf-out", out];
    args.extend(extra);
    run(&args)
}

/// The world matrix of every named node of the default scene (f32 promoted, composed in f64).
fn world_nodes(doc: &gltf::Document) -> Vec<(String, Matrix4<f64>, Option<usize>)> {
    fn walk(
        n: gltf::Node,
        parent: Matrix4<f64>,
        out: &mut Vec<(String, Matrix4<f64>, Option<usize>)>,
    ) {
        let m = n.transform().matrix();
        let w = parent * Matrix4::from_fn(|r, c| f64::from(m[c][r]));
        out.push((
            n.name().unwrap_or_default().to_string(),
            w,
            n.mesh().map(|m| m.index()),
        ));
        for c in n.children() {
            walk(c, w, out);
        }
    }
    let mut out = Vec::new();
    let scene = doc.default_scene().expect("a default scene");
    for n in scene.nodes() {
        if n.name() == Some(dhx_annotate::Z_UP_NODE) {
            // the model's own (Z-up) frame is below this node, which stands it up in glTF's
            // Y-up world: the source's Z is glTF's Y, its Y glTF's -Z
            let m = n.transform().matrix();
            let up = Matrix4::from_fn(|r, c| f64::from(m[c][r]));
            let z = up.transform_vector(&nalgebra::Vector3::z());
            let y = up.transform_vector(&nalgebra::Vector3::y());
            assert!((z - nalgebra::Vector3::y()).norm() < 1e-7, "{z}");
            assert!((y + nalgebra::Vector3::z()).norm() < 1e-7, "{y}");
            for c in n.children() {
                walk(c, Matrix4::identity(), &mut out);
            }
        } else {
            walk(n, Matrix4::identity(), &mut out);
        }
    }
    out
}

/// Largest entry of the difference of two poses (rotation entries and metres).
fn pose_gap(a: &Matrix4<f64>, b: &Pose) -> f64 {
    (a - b.to_homogeneous()).abs().max()
}

/// Runs `dhx extract input --gltf-out out` and checks every DH frame node against the table.
/// Returns the read-back document and buffers.
fn check_frames(input: &str, extra: &[&str], out: &Path) -> (gltf::Document, Vec<Vec<u8>>) {
    let mut args = vec![
        "extract",
        input,
        "-f",
        "json",
        "--gltf-out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let r = run(&args);
    assert_eq!(r.code, 0, "{input}: {}", r.stderr);
    let doc = dhx_formats::read_dh(&r.stdout).unwrap();
    let table = doc.table().unwrap();
    let n = table.rows.len();
    let zeros = vec![0.0; n];
    let joint_frames = table.joint_frames(&zeros);
    let (gdoc, buffers) = import(out);
    let nodes = world_nodes(&gdoc);
    let frames_node = nodes.iter().find(|(name, ..)| name == "DH frames");
    assert!(frames_node.is_some(), "{input}: no `DH frames` node");
    let mut seen = 0;
    for (i, row) in table.rows.iter().enumerate() {
        let (_, w, _) = nodes
            .iter()
            .find(|(name, ..)| name.ends_with(&format!("({})", row.name)))
            .unwrap_or_else(|| panic!("{input}: no frame node for joint {}", row.name));
        let gap = pose_gap(w, &joint_frames[i]);
        assert!(gap < 1e-6, "{input}: frame of {} is {gap:e} off", row.name);
        seen += 1;
    }
    let (_, tool, _) = nodes
        .iter()
        .find(|(name, ..)| name == "tool frame")
        .unwrap();
    assert!(
        pose_gap(tool, &table.fk(&zeros)) < 1e-6,
        "{input}: tool frame"
    );
    assert_eq!(seen, n);
    // the extras carry the row exactly as the table has it
    let node = gdoc
        .nodes()
        .find(|nd| {
            nd.name()
                .is_some_and(|s| s.ends_with(&format!("({})", table.rows[0].name)))
        })
        .unwrap();
    let extras: serde_json::Value =
        serde_json::from_str(node.extras().as_ref().unwrap().get()).unwrap();
    assert_eq!(extras["a"].as_f64().unwrap(), table.rows[0].a);
    assert_eq!(extras["alpha"].as_f64().unwrap(), table.rows[0].alpha);
    assert_eq!(extras["convention"], table.convention.as_str());
    (gdoc, buffers)
}

/// A glTF file's document and buffer bytes, read here without dhx's own loader (an
/// independent route): the GLB chunk, base64 data URIs, and files beside the document.
fn import(path: impl AsRef<Path>) -> (gltf::Document, Vec<Vec<u8>>) {
    use base64::Engine;
    let path = path.as_ref();
    let gltf = gltf::Gltf::open(path).unwrap();
    let buffers = gltf
        .document
        .buffers()
        .map(|b| match b.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().unwrap(),
            gltf::buffer::Source::Uri(uri) => match uri.split_once(";base64,") {
                Some((_, data)) => base64::engine::general_purpose::STANDARD
                    .decode(data)
                    .unwrap(),
                None => {
                    std::fs::read(path.parent().unwrap().join(uri.replace("%20", " "))).unwrap()
                }
            },
        })
        .collect();
    (gltf.document, buffers)
}

/// The positions of every primitive of mesh `m`, as the file stores them.
fn positions(doc: &gltf::Document, buffers: &[Vec<u8>], m: usize) -> Vec<[f32; 3]> {
    let mesh = doc.meshes().nth(m).unwrap();
    mesh.primitives()
        .flat_map(|p| {
            p.reader(|b| Some(&buffers[b.index()][..]))
                .read_positions()
                .unwrap()
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn gltf_assemblies_are_carried_through_unchanged() {
    let input = root().join("assets/assemblies/puma560.glb");
    let (orig, orig_buffers) = import(&input);
    for (conv, ext) in [("standard", "glb"), ("modified", "gltf")] {
        let out = out_dir().join(format!("puma560-{conv}.{ext}"));
        let (doc, buffers) = check_frames(
            "assets/assemblies/puma560.glb",
            &["--convention", conv],
            &out,
        );
        // every original node, mesh and vertex is where and what it was
        let before = world_nodes(&orig);
        let after = world_nodes(&doc);
        for (name, w, mesh) in &before {
            let found = after.iter().find(|(n, ..)| n == name).unwrap();
            assert_eq!(&found.1, w, "node {name} moved");
            assert_eq!(&found.2, mesh);
            if let Some(m) = mesh {
                assert_eq!(
                    positions(&orig, &orig_buffers, *m),
                    positions(&doc, &buffers, *m),
                    "mesh {m} of node {name} changed"
                );
            }
        }
        assert_eq!(doc.meshes().count(), orig.meshes().count() + 2);
        assert!(doc.extensions_used().any(|e| e == "KHR_materials_unlit"));
    }
}

#[test]
fn part_folders_urdfs_and_axes_files_get_their_geometry_and_frames() {
    // a folder of STL parts: one node per part, its vertices as the part file has them
    let out = out_dir().join("kuka_kr5_arc-parts.glb");
    let (doc, buffers) = check_frames("assets/assemblies/kuka_kr5_arc", &[], &out);
    let asm = dhx_mesh::load_folder(&root().join("assets/assemblies/kuka_kr5_arc"), None).unwrap();
    for part in &asm.parts {
        let node = doc
            .nodes()
            .find(|n| n.name() == Some(part.name.as_str()))
            .unwrap_or_else(|| panic!("no node for part {}", part.name));
        let written = positions(&doc, &buffers, node.mesh().unwrap().index());
        let expected: Vec<[f32; 3]> = part
            .points()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        assert_eq!(written, expected, "part {}", part.name);
    }
    // an axes file: the frames alone
    let out = out_dir().join("puma560-axes.glb");
    let (doc, _) = check_frames("assets/axes/puma560.axes.json", &[], &out);
    assert_eq!(doc.meshes().count(), 2, "the triad and the axis only");
    // a URDF without visuals, in the modified convention
    check_frames(
        "assets/robots/iiwa14.urdf",
        &["--convention", "modified"],
        &out_dir().join("iiwa14-modified.gltf"),
    );
}

/// A URDF whose links carry every kind of visual: primitives, a mesh found through
/// `package://` on the search path, a mesh beside the URDF, and one that is missing.
#[test]
fn urdf_visuals_are_posed_at_home() {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = tmp.path().join("share/demo_description");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    // the KR5's first part as a mesh file, used by two links with different scales
    let part = root().join("assets/assemblies/kuka_kr5_arc");
    let first = std::fs::read_dir(&part)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "stl"))
        .min()
        .unwrap();
    std::fs::copy(&first, pkg.join("meshes/link.stl")).unwrap();
    std::fs::copy(&first, tmp.path().join("beside.stl")).unwrap();
    let urdf = r#"<robot name="demo">
  <link name="base"><visual><origin xyz="0 0 0.05"/><geometry><box size="0.3 0.3 0.1"/></geometry></visual></link>
  <link name="l1">
    <visual><origin xyz="0 0 0.2" rpy="0 1.5707963 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></visual>
    <visual><geometry><mesh filename="package://demo_description/meshes/link.stl" scale="0.5 0.5 0.5"/></geometry></visual>
  </link>
  <link name="l2">
    <visual><geometry><sphere radius="0.08"/></geometry></visual>
    <visual><geometry><mesh filename="beside.stl"/></geometry></visual>
    <visual><geometry><mesh filename="package://demo_description/meshes/missing.dae"/></geometry></visual>
  </link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="0.3 0 0"/></joint>
</robot>"#;
    let path = tmp.path().join("demo.urdf");
    std::fs::write(&path, urdf).unwrap();
    let out = out_dir().join("demo-visuals.glb");
    let share = tmp.path().join("share");
    let r = gltf_out(
        path.to_str().unwrap(),
        out.to_str().unwrap(),
        &["--package-path", share.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("missing.dae") && r.stderr.contains("l2"),
        "the missing mesh is named: {}",
        r.stderr
    );
    let (doc, buffers) = import(&out);
    let text = std::fs::read_to_string(&path).unwrap();
    let model = dhx_urdf::read_urdf(&text, "demo.urdf").unwrap();
    let poses = model.home_poses("base");
    // the sphere of l2 sits at l2's origin: its vertices' centroid is the link's home origin
    let l2 = doc.nodes().find(|n| n.name() == Some("l2")).unwrap();
    let mesh = l2.mesh().unwrap();
    let prim = mesh.primitives().next().unwrap();
    let sphere: Vec<Point3<f64>> = prim
        .reader(|b| Some(&buffers[b.index()][..]))
        .read_positions()
        .unwrap()
        .map(|p| Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
        .collect();
    let c = sphere
        .iter()
        .fold(nalgebra::Vector3::zeros(), |s, p| s + p.coords)
        / sphere.len() as f64;
    let origin = poses["l2"].translation.vector;
    assert!(
        (c - origin).norm() < 1e-6,
        "sphere centre {c} vs l2 at {origin}"
    );
    assert!(
        sphere
            .iter()
            .all(|p| ((p.coords - origin).norm() - 0.08).abs() < 1e-6)
    );
    // the half-scale mesh of l1: its vertices are the file's, halved, placed at l1
    let l1 = doc.nodes().find(|n| n.name() == Some("l1")).unwrap();
    let prims: Vec<_> = l1.mesh().unwrap().primitives().collect();
    assert_eq!(prims.len(), 2, "the cylinder and the mesh");
    let file = dhx_mesh::load_part(&first, 1.0).unwrap();
    let placed: Vec<[f32; 3]> = prims[1]
        .reader(|b| Some(&buffers[b.index()][..]))
        .read_positions()
        .unwrap()
        .collect();
    for (p, q) in file.points().zip(&placed) {
        let want = poses["l1"] * (p * 0.5);
        let got = Point3::new(f64::from(q[0]), f64::from(q[1]), f64::from(q[2]));
        assert!((want - got).norm() < 1e-6);
    }
}

#[test]
fn bad_outputs_and_inputs_leave_no_file() {
    let tmp = tempfile::tempdir().unwrap();
    // an output folder that does not exist: an error, and nothing written
    let out = tmp.path().join("no/such/folder/x.glb");
    let r = gltf_out("assets/axes/puma560.axes.json", out.to_str().unwrap(), &[]);
    assert_ne!(r.code, 0);
    assert!(r.stderr.contains("x.glb"), "{}", r.stderr);
    assert!(!out.exists());
    // a name that is neither .glb nor .gltf: a bad argument (exit 2), not bad input
    let out = tmp.path().join("x.obj");
    let r = gltf_out("assets/axes/puma560.axes.json", out.to_str().unwrap(), &[]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains(".glb (binary) or .gltf (text)"),
        "{}",
        r.stderr
    );
    assert!(std::fs::read_dir(tmp.path()).unwrap().next().is_none());
    // a glTF whose node carries a property the writer would drop: refused, naming it;
    // extensions it does not know are kept (they live in `others`)
    let json_out = tmp.path().join("p.gltf");
    let r = run(&[
        "extract",
        "assets/assemblies/puma560.glb",
        "-f",
        "json",
        "--gltf-out",
        json_out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_out).unwrap()).unwrap();
    // strip our own frames so that the file is an input assembly again
    let frames = v["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .position(|n| n["name"] == "DH frames")
        .unwrap();
    let scene_nodes = v["scenes"][0]["nodes"].as_array_mut().unwrap();
    scene_nodes.retain(|n| n.as_u64() != Some(frames as u64));
    v["nodes"][1]["extensions"] = serde_json::json!({"EXT_vendor_thing": {"id": 7}});
    v["extensionsUsed"] = serde_json::json!(["EXT_vendor_thing"]);
    let kept = tmp.path().join("vendor.gltf");
    std::fs::write(&kept, serde_json::to_string(&v).unwrap()).unwrap();
    let carried = tmp.path().join("carried.gltf");
    let r = gltf_out(kept.to_str().unwrap(), carried.to_str().unwrap(), &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let back: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&carried).unwrap()).unwrap();
    assert_eq!(back["nodes"][1]["extensions"]["EXT_vendor_thing"]["id"], 7);
    v["nodes"][2]["vendorField"] = serde_json::json!("kept?");
    let dropped = tmp.path().join("dropped.gltf");
    std::fs::write(&dropped, serde_json::to_string(&v).unwrap()).unwrap();
    let out = tmp.path().join("never.glb");
    let r = gltf_out(dropped.to_str().unwrap(), out.to_str().unwrap(), &[]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(r.stderr.contains("nodes[2].vendorField"), "{}", r.stderr);
    assert!(!out.exists());
}

/// A `.gltf` whose buffer is an external file (in a folder with a space in its name),
/// annotated into another folder as `.glb` and as `.gltf`: the buffer stays external, its URI
/// rebased, and every mesh keeps its vertices.
#[test]
fn external_buffers_are_kept_and_rebased() {
    // kept beside the outputs: the validator in .ci/run follows their URIs to it
    let src_dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("annotated-input/in dir");
    std::fs::create_dir_all(&src_dir).unwrap();
    let glb_bytes = std::fs::read(root().join("assets/assemblies/puma560.glb")).unwrap();
    let glb = gltf::binary::Glb::from_slice(&glb_bytes).unwrap();
    let mut v: serde_json::Value = serde_json::from_slice(&glb.json).unwrap();
    v["buffers"][0]["uri"] = serde_json::json!("my%20data.bin");
    let len = v["buffers"][0]["byteLength"].as_u64().unwrap() as usize;
    std::fs::write(
        src_dir.join("my data.bin"),
        &glb.bin.as_ref().unwrap()[..len],
    )
    .unwrap();
    let input = src_dir.join("puma.gltf");
    std::fs::write(&input, serde_json::to_string(&v).unwrap()).unwrap();
    let (orig, orig_buffers) = import(&input);
    for name in ["external.glb", "external.gltf"] {
        let out = out_dir().join(name);
        let (doc, buffers) = check_frames(input.to_str().unwrap(), &[], &out);
        for m in 0..orig.meshes().count() {
            assert_eq!(
                positions(&orig, &orig_buffers, m),
                positions(&doc, &buffers, m)
            );
        }
        // the original buffer is referenced, not copied
        let uris: Vec<String> = doc
            .buffers()
            .filter_map(|b| match b.source() {
                gltf::buffer::Source::Uri(u) => Some(u.to_string()),
                gltf::buffer::Source::Bin => None,
            })
            .collect();
        assert!(
            uris.iter()
                .any(|u| u.ends_with("my%20data.bin") && u.contains("..")),
            "{uris:?}"
        );
    }
}

/// An annotated file read again is the same assembly (its `DH frames` are no part), and
/// annotating it again replaces its frames; a `.gltf` with a data-URI buffer becomes a GLB
/// whose binary chunk holds those bytes; `"extras": null` is carried.
#[test]
fn annotated_files_round_trip() {
    let first = out_dir().join("again-1.glb");
    let r = run(&[
        "extract",
        "assets/assemblies/puma560.glb",
        "-f",
        "json",
        "--gltf-out",
        first.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let again = run(&["extract", first.to_str().unwrap(), "-f", "json"]);
    assert_eq!(again.code, 0, "{}", again.stderr);
    let a = dhx_formats::read_dh(&r.stdout).unwrap().table().unwrap();
    let b = dhx_formats::read_dh(&again.stdout)
        .unwrap()
        .table()
        .unwrap();
    assert_eq!(a.rows.len(), b.rows.len());
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert!(
            (x.d - y.d).abs() < 1e-9 && (x.a - y.a).abs() < 1e-9,
            "{}",
            x.name
        );
    }
    let second = out_dir().join("again-2.glb");
    check_frames(first.to_str().unwrap(), &[], &second);
    let (doc, _) = import(&second);
    let scene = doc.default_scene().unwrap();
    let frames = scene
        .nodes()
        .filter(|n| n.name() == Some("DH frames"))
        .count();
    assert_eq!(frames, 1, "the frames are replaced, not added");
    // a data-URI buffer (our own .gltf output), written as GLB, with null extras on a node
    let text_out = out_dir().join("datauri-src.gltf");
    let r = gltf_out(
        "assets/assemblies/puma560.glb",
        text_out.to_str().unwrap(),
        &[],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&text_out).unwrap()).unwrap();
    v["nodes"][0]["extras"] = serde_json::Value::Null;
    std::fs::write(&text_out, serde_json::to_string(&v).unwrap()).unwrap();
    let (orig, orig_buffers) = import(&text_out);
    let glb = out_dir().join("from-datauri.glb");
    let (doc, buffers) = check_frames(text_out.to_str().unwrap(), &[], &glb);
    for m in 0..orig.meshes().count() {
        assert_eq!(
            positions(&orig, &orig_buffers, m),
            positions(&doc, &buffers, m)
        );
    }
    assert!(
        doc.buffers()
            .all(|b| matches!(b.source(), gltf::buffer::Source::Bin)),
        "every buffer is in the binary chunk"
    );
}

/// A visual with a non-finite origin is skipped with a warning (never NaN in the file), and a
/// mirroring scale keeps its faces outward (its winding turned with it).
#[test]
fn bad_and_mirrored_visuals() {
    let tmp = tempfile::tempdir().unwrap();
    let part = dhx_mesh::Part {
        name: "boss".into(),
        meshes: vec![dhx_testkit::cylinder(
            Point3::new(0.0, 0.05, 0.0),
            Point3::new(0.0, 0.05, 0.1),
            0.03,
            32,
        )],
    };
    std::fs::write(tmp.path().join("boss.stl"), dhx_testkit::to_stl(&part, 1.0)).unwrap();
    let urdf = r#"<robot name="m">
  <link name="a"><visual><origin xyz="nan 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="b"><visual><geometry><mesh filename="boss.stl" scale="1 -1 1"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#;
    let path = tmp.path().join("m.urdf");
    std::fs::write(&path, urdf).unwrap();
    let out = out_dir().join("mirrored.glb");
    let r = gltf_out(path.to_str().unwrap(), out.to_str().unwrap(), &[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr.contains("\"a\"") && r.stderr.contains("not finite"),
        "{}",
        r.stderr
    );
    let (doc, buffers) = import(&out);
    assert!(
        doc.nodes().all(|n| n.name() != Some("a")),
        "the bad visual is not shown"
    );
    let b = doc.nodes().find(|n| n.name() == Some("b")).unwrap();
    let prim = b.mesh().unwrap().primitives().next().unwrap();
    let reader = prim.reader(|x| Some(&buffers[x.index()][..]));
    let pos: Vec<nalgebra::Vector3<f64>> = reader
        .read_positions()
        .unwrap()
        .map(|p| nalgebra::Vector3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])))
        .collect();
    let idx: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
    let volume: f64 = idx
        .chunks_exact(3)
        .map(|t| pos[t[0] as usize].dot(&pos[t[1] as usize].cross(&pos[t[2] as usize])) / 6.0)
        .sum();
    let expected = std::f64::consts::PI * 0.03 * 0.03 * 0.1;
    assert!(
        (volume / expected - 1.0).abs() < 0.01,
        "signed volume {volume:e}"
    );
    assert!(pos.iter().all(|p| p.y < 0.0), "mirrored into -y");
}

/// `--gltf-opacity`: every material of the model blended at that opacity (a glTF input's
/// own alpha multiplied, primitives without one given a grey translucent one), the markers'
/// unlit materials opaque; an opacity outside (0, 1] is a bad argument.
#[test]
fn translucent_models_keep_opaque_markers() {
    for (input, name) in [
        ("assets/assemblies/puma560.glb", "puma560-translucent.glb"),
        ("assets/assemblies/puma560", "puma560-parts-translucent.glb"),
    ] {
        let out = out_dir().join(name);
        let (doc, _) = check_frames(input, &["--gltf-opacity", "0.3"], &out);
        let mut model_prims = 0;
        for mesh in doc.meshes() {
            let marker = mesh.name().is_some_and(|n| n.starts_with("DH "));
            for p in mesh.primitives() {
                let m = p.material();
                let alpha = m.pbr_metallic_roughness().base_color_factor()[3];
                if marker {
                    assert_eq!(m.alpha_mode(), gltf::material::AlphaMode::Opaque);
                    assert_eq!(alpha, 1.0);
                } else {
                    model_prims += 1;
                    assert_eq!(m.alpha_mode(), gltf::material::AlphaMode::Blend, "{name}");
                    assert!((alpha - 0.3).abs() < 1e-6, "{name}: alpha {alpha}");
                }
            }
        }
        assert!(model_prims > 0, "{name}: no model primitives");
    }
    for bad in ["0", "-1", "1.5", "NaN", "x"] {
        let out = out_dir().join("never.glb");
        let r = gltf_out(
            "assets/assemblies/puma560",
            out.to_str().unwrap(),
            &["--gltf-opacity", bad],
        );
        assert_eq!(r.code, 2, "--gltf-opacity {bad}: {}", r.stderr);
        assert!(!out.exists());
    }
}
