//! The fuzz targets' bodies: each takes arbitrary bytes to one of dhx's readers (and the
//! URDF, MJCF and CAD paths on to a verified table), and returns what the reader said. A
//! target passes when it returns at all: errors are the expected answer to most bytes; a
//! panic, a hang or an allocation beyond libFuzzer's limit is the failure.
//!
//! `fuzz/fuzz_targets/*.rs` (cargo fuzz, nightly) call these; `tests/replay.rs` (stable
//! `cargo test`) runs every saved crash reproducer under `fuzz/regressions/TARGET/` and a
//! sample of `fuzz/corpus/TARGET/` through them, so a fixed crash stays fixed.
//!
//! ```
//! // a URDF of one joint goes all the way to a verified table
//! let urdf = br#"<robot name="r"><link name="a"/><link name="b"/>
//!   <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#;
//! assert_eq!(dhx_fuzzing::run("urdf", urdf), Some(true));
//! assert_eq!(dhx_fuzzing::run("urdf", b"<robot"), Some(false));
//! ```

use std::path::Path;

/// Every target, by name (the names of `fuzz/fuzz_targets/*.rs`).
pub const TARGETS: &[&str] = &[
    "urdf",
    "xacro",
    "mjcf",
    "axes_json",
    "dh_json",
    "traces_csv",
    "stl",
    "obj",
    "gltf",
    "glb",
    "collada",
    "manifest",
    "cad_glb",
];

/// Runs `target` on `data`: `Some(true)` when the input was read (and, on the end-to-end
/// targets, gave a verified table), `Some(false)` when it was refused with an error, `None`
/// for an unknown target.
pub fn run(target: &str, data: &[u8]) -> Option<bool> {
    Some(match target {
        "urdf" => urdf(data),
        "xacro" => xacro(data),
        "mjcf" => mjcf(data),
        "axes_json" => axes_json(data),
        "dh_json" => dh_json(data),
        "traces_csv" => traces_csv(data),
        "stl" => in_file(data, "part.stl", |p| dhx_mesh::load_part(p, 1.0).is_ok()),
        "obj" => in_file(data, "part.obj", |p| dhx_mesh::load_part(p, 1.0).is_ok()),
        "gltf" => in_file(data, "model.gltf", |p| dhx_mesh::load_gltf(p, true).is_ok()),
        "glb" => in_file(data, "model.glb", |p| dhx_mesh::load_gltf(p, true).is_ok()),
        "collada" => in_file(data, "part.dae", |p| dhx_mesh::load_part(p, 1.0).is_ok()),
        "manifest" => manifest(data),
        "cad_glb" => in_file(data, "robot.glb", |p| {
            dhx_mesh::load_gltf_assembly(p, None).is_ok_and(|asm| cad(&asm))
        }),
        _ => return None,
    })
}

/// The engine on axes from any source: a verified table, or an error.
fn extracted(axes: &dhx_extract::RobotAxes) -> bool {
    dhx_extract::extract(axes, &dhx_extract::Config::default()).is_ok()
}

fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A URDF read, its default chain chosen, extracted and checked against its own FK.
pub fn urdf(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    let Ok(model) = dhx_urdf::read_urdf(t, "fuzz.urdf") else {
        return false;
    };
    let _ = dhx_urdf::tree_text(&model);
    let Ok(chain) = dhx_urdf::select_chain(&model, None, None) else {
        return false;
    };
    let kinematics = chain.kinematics();
    match dhx_extract::extract(&chain.axes(), &dhx_extract::Config::default()) {
        Ok(x) => x.check_source(&kinematics, 10).is_ok(),
        Err(_) => false,
    }
}

/// A xacro file expanded (in a folder of its own: includes and `load_yaml` find nothing
/// else, and nothing outside it may be read), then read as a URDF to a verified table.
pub fn xacro(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    let Ok(dir) = tempfile::tempdir() else {
        return false;
    };
    let path = dir.path().join("robot.urdf.xacro");
    let args = [("side".to_string(), "left".to_string())];
    match dhx_xacro::expand(t, &path, &args, &[]) {
        Ok(expanded) => {
            // every output line traces back to a line of the input
            let lines = t.lines().count().max(1);
            let traced = (1..=expanded.text.lines().count()).all(|l| {
                expanded
                    .source_of(l)
                    .is_some_and(|(_, line)| line <= lines + 1)
            });
            assert!(traced, "an output line without its xacro origin");
            urdf(expanded.text.as_bytes())
        }
        Err(_) => false,
    }
}

/// An MJCF model read (in a folder of its own, so includes find nothing else) and extracted.
pub fn mjcf(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    let Ok(dir) = tempfile::tempdir() else {
        return false;
    };
    let Ok(model) = dhx_mjcf::read_mjcf(t, &dir.path().join("model.xml")) else {
        return false;
    };
    dhx_urdf::select_chain(&model, None, None).is_ok_and(|c| extracted(&c.axes()))
}

/// An axes file read and extracted.
pub fn axes_json(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    dhx_formats::read_axes(t, None).is_ok_and(|doc| extracted(&doc.axes))
}

/// A DH document read, its table built and moved.
pub fn dh_json(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    let Ok(doc) = dhx_formats::read_dh(t) else {
        return false;
    };
    doc.table().is_ok_and(|table| {
        // moved once: FK must not panic on whatever numbers the document holds
        let _ = table.fk(&vec![0.5; table.rows.len()]);
        true
    })
}

/// Traces read and fitted; and, for a text without quotes (which the line reader takes),
/// read both ways: a comment line with a quote after the rows sends the body through the
/// csv crate instead, which must not change what is read.
pub fn traces_csv(data: &[u8]) -> bool {
    let Some(t) = text(data) else { return false };
    let read = dhx_measure::read_traces(t, None);
    if t.ends_with('\n') && !t.contains('"') {
        let other = dhx_measure::read_traces(&format!("{t}# \"\n"), None);
        match (&read, &other) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "the two readers differ"),
            (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
            _ => panic!("one reader failed: {read:?} against {other:?}"),
        }
    }
    read.is_ok_and(|traces| {
        dhx_measure::axes_from_traces(&traces, &dhx_measure::MeasureConfig::default()).is_ok()
    })
}

/// A part folder: `data` as its `assembly.json` beside two small cylinders.
pub fn manifest(data: &[u8]) -> bool {
    let Ok(dir) = tempfile::tempdir() else {
        return false;
    };
    let part = "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid p\n";
    let written = std::fs::write(dir.path().join("assembly.json"), data).is_ok()
        && std::fs::write(dir.path().join("00_base.stl"), part).is_ok()
        && std::fs::write(dir.path().join("01_link.stl"), part).is_ok();
    written && dhx_mesh::load_folder(dir.path(), None).is_ok_and(|asm| cad(&asm))
}

/// Joint axes from an assembly's meshes, extracted.
fn cad(asm: &dhx_mesh::Assembly) -> bool {
    dhx_cad::axes_from_assembly(asm, &dhx_cad::AssemblyConfig::default())
        .is_ok_and(|a| extracted(&a.axes))
}

/// `data` written as `name` in a folder of its own, and `read` run on it.
fn in_file(data: &[u8], name: &str, read: impl FnOnce(&Path) -> bool) -> bool {
    let Ok(dir) = tempfile::tempdir() else {
        return false;
    };
    let path = dir.path().join(name);
    std::fs::write(&path, data).is_ok() && read(&path)
}
