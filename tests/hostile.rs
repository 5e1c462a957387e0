//! The hostile-input catalogue: files nobody should write, each refused (or read) as
//! stated. Every case runs the command on a model folder beside a secret file outside it,
//! and asserts the exit code, that the message names the file and says what is wrong, and
//! that the secret is in nothing dhx wrote (its standard output and any output file).

use crate::harness::{dhx, root};
use std::fmt::Write as _;
use std::path::Path;

const SECRET: &str = "SECRET-MARKER-6c1f0e";

/// One hostile input: files of the model folder, the command (`{m}` is the model folder,
/// `{out}` a fresh output folder), and what must happen.
struct Case {
    name: &'static str,
    files: Vec<(String, Vec<u8>)>,
    args: Vec<String>,
    code: i32,
    /// The message names this (the file or folder given, or the file at fault)…
    names: &'static str,
    /// …and says each of these.
    says: Vec<&'static str>,
}

fn case(
    name: &'static str,
    files: Vec<(&str, Vec<u8>)>,
    args: &str,
    code: i32,
    names: &'static str,
    says: &[&'static str],
) -> Case {
    Case {
        name,
        files: files.into_iter().map(|(n, b)| (n.to_string(), b)).collect(),
        args: args.split_whitespace().map(str::to_string).collect(),
        code,
        names,
        says: says.to_vec(),
    }
}

fn t(s: &str) -> Vec<u8> {
    s.as_bytes().to_vec()
}

/// A one-triangle glTF with `edit` applied to its JSON.
fn gltf(edit: impl FnOnce(&mut serde_json::Value)) -> Vec<u8> {
    let mut doc = serde_json::json!({
        "asset": {"version": "2.0"},
        "buffers": [{"uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA", "byteLength": 36}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}],
        "scenes": [{"nodes": [0]}],
        "scene": 0
    });
    edit(&mut doc);
    doc.to_string().into_bytes()
}

/// A URDF of three revolute joints in line, with `visual` in the first link and `extra`
/// in each joint.
fn urdf(visual: &str, extra: &str) -> Vec<u8> {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"r\">\n");
    let _ = writeln!(s, "<link name=\"l0\">{visual}</link>");
    for i in 1..4 {
        let _ = writeln!(s, "<link name=\"l{i}\"/>");
    }
    for i in 0..3 {
        let _ = writeln!(
            s,
            "<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{i}\"/><child link=\"l{}\"/><origin xyz=\"0.1 0 0.1\"/><axis xyz=\"0 {} 1\"/>{extra}</joint>",
            i + 1,
            i % 2
        );
    }
    s += "</robot>\n";
    s.into_bytes()
}

/// Traces of one joint turning through 2 rad, 20 rows, then `tail`.
fn traces(tail: &str) -> Vec<u8> {
    let mut s = String::from("joint,x,y,z,q\n");
    for k in 0..20 {
        let q = f64::from(k) * 0.1;
        let _ = writeln!(s, "1,{},{},0.3,{q}", 0.5 * q.cos(), 0.5 * q.sin());
    }
    s += tail;
    s.into_bytes()
}

fn stl_part() -> Vec<u8> {
    t(
        "solid p\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid p\n",
    )
}

/// A xacro robot around `body` (which starts on line 2).
fn xacro(body: &str) -> Vec<u8> {
    t(&format!(
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n{body}\n</robot>\n"
    ))
}

fn cases() -> Vec<Case> {
    let mut doubling = String::from("<xacro:macro name=\"m0\"><link name=\"x\"/></xacro:macro>");
    for i in 1..=30 {
        let _ = write!(
            doubling,
            "<xacro:macro name=\"m{i}\"><xacro:m{p}/><xacro:m{p}/></xacro:macro>",
            p = i - 1
        );
    }
    doubling += "<xacro:m30/>";
    let deep_urdf = format!(
        "<robot name=\"r\">{}{}</robot>",
        "<a>".repeat(20_000),
        "</a>".repeat(20_000)
    );
    let deep_dae = format!(
        "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"><asset/><library_visual_scenes><visual_scene id=\"s\">{}{}</visual_scene></library_visual_scenes></COLLADA>",
        "<node>".repeat(100_000),
        "</node>".repeat(100_000)
    );
    let fan_dae = {
        let mut nodes = String::new();
        for i in 0..30 {
            let _ = write!(nodes, "<node id=\"n{i}\">");
            for _ in 0..4 {
                let _ = write!(nodes, "<instance_node url=\"#n{}\"/>", i + 1);
            }
            nodes += "</node>";
        }
        nodes += "<node id=\"n30\"><instance_geometry url=\"#g\"/></node>";
        format!(
            "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"><asset><created>2026-01-01T00:00:00</created><modified>2026-01-01T00:00:00</modified><unit meter=\"1\"/><up_axis>Z_UP</up_axis></asset><library_geometries><geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"pa\" count=\"9\">0 0 0 1 0 0 0 1 0</float_array><technique_common><accessor source=\"#pa\" count=\"3\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/><param name=\"Z\" type=\"float\"/></accessor></technique_common></source><vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices><triangles count=\"1\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>0 1 2</p></triangles></mesh></geometry></library_geometries><library_nodes>{nodes}</library_nodes><library_visual_scenes><visual_scene id=\"s\"><node id=\"root\"><instance_node url=\"#n0\"/></node></visual_scene></library_visual_scenes><scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>"
        )
    };
    let collada_crash = std::fs::read(
        root().join("fuzz/regressions/collada/crash-ab479579e821bb567396fdc48fab87caf15e68c2"),
    )
    .expect("the COLLADA fuzz regression");
    let ok = urdf(
        "",
        "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>",
    );
    let ok_text = String::from_utf8(ok.clone()).unwrap();
    let secret_abs = "{secret}";
    vec![
        // glTF: accessors, headers, URIs, node trees
        case("glTF POSITION naming a missing accessor", vec![("a.gltf", gltf(|d| d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7.into()))], "axes {m}/a.gltf", 3, "a.gltf", &["names accessor 7"]),
        case("GLB with a zero length in its header", vec![("a.glb", [0x67, 0x6C, 0x54, 0x46, 2, 0, 0, 0, 0, 0, 0, 0].to_vec())], "axes {m}/a.glb", 3, "a.glb", &["length of 0 bytes"]),
        case("glTF buffer URI climbing out", vec![("a.gltf", gltf(|d| d["buffers"][0]["uri"] = "../secret.txt".into()))], "axes {m}/a.gltf", 3, "a.gltf", &["outside the model's folder"]),
        case("glTF buffer URI absolute", vec![("a.gltf", gltf(|d| d["buffers"][0]["uri"] = secret_abs.into()))], "axes {m}/a.gltf", 3, "a.gltf", &["outside the model's folder"]),
        case("glTF buffer file:// URI", vec![("a.gltf", gltf(|d| d["buffers"][0]["uri"] = "file:///etc/hostname".into()))], "axes {m}/a.gltf", 3, "a.gltf", &["has a scheme"]),
        case("glTF buffer URI %2F-encoded", vec![("a.gltf", gltf(|d| d["buffers"][0]["uri"] = "..%2Fsecret.txt".into()))], "axes {m}/a.gltf", 3, "a.gltf", &["outside the model's folder"]),
        case("glTF buffer URI an endless device", vec![("a.gltf", gltf(|d| d["buffers"][0]["uri"] = "/dev/zero".into()))], "axes {m}/a.gltf", 3, "a.gltf", &["outside the model's folder"]),
        case("glTF accessor claiming 1e8 vertices", vec![("a.gltf", gltf(|d| d["accessors"][0]["count"] = 100_000_000.into()))], "axes {m}/a.gltf", 3, "a.gltf", &["meshes[0].primitives[0]", "beyond its buffer"]),
        case("glTF node chain 100,000 deep", vec![("a.gltf", gltf(|d| {
            let mut nodes: Vec<serde_json::Value> = (0..100_000).map(|i| serde_json::json!({"children": [i + 1]})).collect();
            nodes.push(serde_json::json!({"mesh": 0}));
            d["nodes"] = nodes.into();
        }))], "axes {m}/a.gltf", 3, "a.gltf", &["deeper than dhx follows"]),
        case("glTF nodes listing one child twice, 40 deep (2^40 paths)", vec![("a.gltf", gltf(|d| {
            let mut nodes: Vec<serde_json::Value> = (0..40).map(|i| serde_json::json!({"children": [i + 1, i + 1]})).collect();
            nodes.push(serde_json::json!({"mesh": 0}));
            d["nodes"] = nodes.into();
        }))], "axes {m}/a.gltf", 3, "a.gltf", &["node instances", "--limit instances=N raises"]),
        case("glTF nodes listing one child twice, 12 deep (4,096 paths), past --limit instances=1000", vec![("a.gltf", gltf(|d| {
            let mut nodes: Vec<serde_json::Value> = (0..12).map(|i| serde_json::json!({"children": [i + 1, i + 1]})).collect();
            nodes.push(serde_json::json!({"mesh": 0}));
            d["nodes"] = nodes.into();
        }))], "axes {m}/a.gltf --limit instances=1000", 3, "a.gltf", &["more than 1000 node instances"]),
        case("glTF triangle past --limit vertices=2", vec![("a.gltf", gltf(|_| {}))], "axes {m}/a.gltf --limit vertices=2", 3, "a.gltf", &["more than 2 vertices", "--limit vertices=N raises"]),
        case("glTF node cycle", vec![("a.gltf", gltf(|d| d["nodes"] = serde_json::json!([{"children": [1]}, {"children": [0], "mesh": 0}])))], "axes {m}/a.gltf", 3, "a.gltf", &["own ancestor"]),
        case("glTF indices naming a vertex that does not exist", vec![("a.gltf", gltf(|d| {
            d["buffers"][0] = serde_json::json!({"uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAkAAAA=", "byteLength": 44});
            d["bufferViews"] = serde_json::json!([{"buffer": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}]);
            d["accessors"] = serde_json::json!([d["accessors"][0].clone(), {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]);
            d["meshes"][0]["primitives"][0]["indices"] = 1.into();
        }))], "axes {m}/a.gltf", 3, "a.gltf", &["index 9 names a vertex it does not have"]),
        // URDF
        case("URDF nested 20,000 deep", vec![("r.urdf", t(&deep_urdf))], "extract {m}/r.urdf", 3, "r.urdf", &["nest 20001 deep"]),
        case("URDF nested 20,000 deep, chains", vec![("r.urdf", t(&deep_urdf))], "chains {m}/r.urdf", 3, "r.urdf", &["nest 20001 deep"]),
        case("URDF cut short", vec![("r.urdf", ok[..300].to_vec())], "extract {m}/r.urdf", 3, "r.urdf", &["cut short", "line"]),
        case("URDF axis not finite", vec![("r.urdf", t(&ok_text.replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"nan 0 1\"/>", 1)))], "extract {m}/r.urdf", 3, "r.urdf", &["\"nan\" is not finite"]),
        case("URDF axis of zero length", vec![("r.urdf", t(&ok_text.replacen("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 0 0\"/>", 1)))], "extract {m}/r.urdf", 3, "r.urdf", &["zero length"]),
        case("URDF link with two parents", vec![("r.urdf", t(&ok_text.replace("</robot>", "<joint name=\"x\" type=\"fixed\"><parent link=\"l0\"/><child link=\"l3\"/></joint></robot>")))], "extract {m}/r.urdf", 3, "r.urdf", &["must be a tree"]),
        case("URDF joint loop", vec![("r.urdf", t("<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><joint name=\"x\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/></joint><joint name=\"y\" type=\"revolute\"><parent link=\"b\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/></joint></robot>"))], "extract {m}/r.urdf", 3, "r.urdf", &["cycle of joints"]),
        case("URDF link defined twice", vec![("r.urdf", t("<robot name=\"r\"><link name=\"a\"/><link name=\"a\"/></robot>"))], "extract {m}/r.urdf", 3, "r.urdf", &["defined twice"]),
        case("URDF that is not XML", vec![("r.urdf", t("this is not xml <<<"))], "extract {m}/r.urdf", 3, "r.urdf", &["not a valid URDF"]),
        case("URDF that is empty", vec![("r.urdf", Vec::new())], "extract {m}/r.urdf", 3, "r.urdf", &["not a valid URDF"]),
        case("URDF that is binary", vec![("r.urdf", (0..=255u8).cycle().take(2560).collect())], "extract {m}/r.urdf", 3, "r.urdf", &["UTF-8"]),
        case("URDF origin at 1e300 m", vec![("r.urdf", t(&ok_text.replacen("xyz=\"0.1 0 0.1\"", "xyz=\"0 0 1e300\"", 1)))], "extract {m}/r.urdf", 3, "r.urdf", &["check the units"]),
        case("URDF NaN joint limits", vec![("r.urdf", urdf("", "<limit lower=\"nan\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"))], "extract {m}/r.urdf -f json", 0, "j0", &["is no range", "taken as unlimited"]),
        case("URDF inverted joint limits", vec![("r.urdf", urdf("", "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"))], "extract {m}/r.urdf -f json", 0, "j0", &["is no range"]),
        case("URDF mesh climbing out of the robot's folder", vec![("r.urdf", urdf("<visual><geometry><mesh filename=\"../secret.txt\"/></geometry></visual>", ""))], "extract {m}/r.urdf -f json --gltf-out {out}/a.glb", 0, "../secret.txt", &["outside the robot's folder"]),
        case("URDF mesh at an absolute path", vec![("r.urdf", urdf("<visual><geometry><mesh filename=\"{secret}\"/></geometry></visual>", ""))], "extract {m}/r.urdf -f json --gltf-out {out}/a.glb", 0, "secret.txt", &["outside the robot's folder"]),
        case("URDF mesh file:// an endless device", vec![("r.urdf", urdf("<visual><geometry><mesh filename=\"file:///dev/zero\"/></geometry></visual>", ""))], "extract {m}/r.urdf -f json --gltf-out {out}/a.glb", 0, "/dev/zero", &["not a file"]),
        case("URDF mesh by package:// climbing out", vec![("package.xml", t("<package/>")), ("r.urdf", urdf("<visual><geometry><mesh filename=\"package://m/../secret.txt\"/></geometry></visual>", ""))], "extract {m}/r.urdf -f json --gltf-out {out}/a.glb", 0, "secret.txt", &["outside the robot's folder"]),
        // MJCF
        case("MJCF include climbing out", vec![("r.xml", t("<mujoco><include file=\"../secret.txt\"/><worldbody/></mujoco>"))], "extract {m}/r.xml", 3, "r.xml", &["outside the model's folder"]),
        case("MJCF bodies nested 5,000 deep", vec![("r.xml", t(&format!("<mujoco><worldbody>{}{}</worldbody></mujoco>", "<body>".repeat(5000), "</body>".repeat(5000))))], "extract {m}/r.xml", 3, "r.xml", &["nest"]),
        // traces
        case("traces cut in the middle of a row", vec![("t.csv", traces("1,0.4,0"))], "extract {m}/t.csv", 3, "t.csv", &["line 22", "cut short"]),
        case("traces with a NaN cell", vec![("t.csv", traces("1,nan,0,0,2.1\n"))], "extract {m}/t.csv", 3, "t.csv", &["line 22", "not a finite number"]),
        case("traces without a header", vec![("t.csv", traces("")[14..].to_vec())], "extract {m}/t.csv", 3, "t.csv", &["no \"joint\" column"]),
        case("traces with only a header", vec![("t.csv", t("joint,x,y,z,q\n"))], "extract {m}/t.csv", 3, "t.csv", &["no measured points"]),
        case("traces with a row missing its q cell", vec![("t.csv", traces("1,0.4,0.1,0.3\n"))], "extract {m}/t.csv", 3, "t.csv", &["line 22", "no q cell"]),
        // axes JSON
        case("axes JSON cut short", vec![("a.axes.json", t("{\"dhx\":\"1\",\"axes\":["))], "extract {m}/a.axes.json", 3, "a.axes.json", &["not a valid document (line 1"]),
        case("axes JSON point at 1e300 m", vec![("a.axes.json", t("{\"dhx\":\"1\",\"axes\":[{\"name\":\"j1\",\"type\":\"revolute\",\"point\":[0,0,1e300],\"direction\":[0,0,1]}]}"))], "extract {m}/a.axes.json", 3, "a.axes.json", &["check the units"]),
        // CAD part folders
        case("COLLADA part nested 100,000 deep", vec![("a.dae", t(&deep_dae)), ("b.stl", stl_part())], "axes {m}", 3, "part \"a\"", &["nest 100003 deep"]),
        case("COLLADA instance_node fan-out 4^30", vec![("a.dae", t(&fan_dae)), ("b.stl", stl_part())], "axes {m}", 3, "\"a\"", &["node instances", "--limit instances=N raises"]),
        case("COLLADA instance_node fan-out 4^30, past --limit vertices=1000", vec![("a.dae", t(&fan_dae)), ("b.stl", stl_part())], "axes {m} --limit vertices=1000", 3, "\"a\"", &["more than 1000 vertices", "--limit vertices=N raises"]),
        case("COLLADA accessor that makes the fallback reader panic", vec![("a.dae", collada_crash), ("b.stl", stl_part())], "axes {m}", 3, "\"a\"", &["malformed"]),
        case("binary STL cut short", vec![("a.stl", { let mut b = vec![0u8; 80]; b.extend(1000u32.to_le_bytes()); b }), ("b.stl", stl_part())], "axes {m}", 3, "\"a\"", &["1000 triangles", "cut short"]),
        case("ASCII STL with a vertex of two numbers", vec![("a.stl", t("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\nendloop\nendfacet\nendsolid\n")), ("b.stl", stl_part())], "axes {m}", 3, "\"a\"", &["ASCII STL", "vertex"]),
        case("OBJ face naming a vertex that does not exist", vec![("a.obj", t("v 0 0 0\nv 1 0 0\nf 1 2 9\n")), ("b.stl", stl_part())], "axes {m}", 3, "\"a\"", &["out of bounds"]),
        case("a folder without parts", vec![("notes.txt", t("nothing here"))], "axes {m}", 3, "m", &["0 part(s)", ".dae"]),
        case("a manifest naming a part outside the folder", vec![("assembly.json", t("{\"parts\":[\"../secret.txt\",\"b.stl\"]}")), ("b.stl", stl_part())], "axes {m}", 3, "assembly.json", &["outside the assembly's folder"]),
        case("a manifest naming an endless device", vec![("assembly.json", t("{\"parts\":[\"/dev/zero\",\"b.stl\"]}")), ("b.stl", stl_part())], "axes {m}", 3, "assembly.json", &["outside the assembly's folder"]),
        // xacro: reads stay in the model's folder, work is bounded
        case("xacro include of a file outside by absolute path", vec![("r.urdf.xacro", xacro("<xacro:include filename=\"{secret}\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["outside the model's folder"]),
        case("xacro include climbing out with ../", vec![("r.urdf.xacro", xacro("<xacro:include filename=\"../secret.txt\"/>"))], "xacro {m}/r.urdf.xacro -o {out}/r.urdf", 3, "r.urdf.xacro:2", &["outside the model's folder"]),
        case("xacro load_yaml of a file outside", vec![("r.urdf.xacro", xacro("<link name=\"${xacro.load_yaml('{secret}')}\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["outside the model's folder"]),
        case("xacro include of an endless device", vec![("r.urdf.xacro", xacro("<xacro:include filename=\"/dev/zero\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["cannot read /dev/zero"]),
        case("xacro file including itself", vec![("r.urdf.xacro", xacro("<xacro:include filename=\"r.urdf.xacro\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["include cycle"]),
        case("xacro macro doubling its output 30 times", vec![("r.urdf.xacro", xacro(&doubling))], "chains {m}/r.urdf.xacro", 3, "r.urdf.xacro", &["more than 1000000 elements"]),
        case("xacro macro calling itself without end", vec![("r.urdf.xacro", xacro("<xacro:macro name=\"m\"><xacro:m/></xacro:macro><xacro:m/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["nest deeper than 1000"]),
        case("xacro nested 20,000 elements deep", vec![("r.urdf.xacro", xacro(&format!("{}{}", "<a>".repeat(20_000), "</a>".repeat(20_000))))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro", &["deeper than 512"]),
        case("xacro expression of a huge repetition", vec![("r.urdf.xacro", xacro("<link name=\"${'x' * 10**12}\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["longer than 16 MB"]),
        case("xacro range of a billion", vec![("r.urdf.xacro", xacro("<link name=\"${len(python.range(10**9))}\"/>"))], "extract {m}/r.urdf.xacro", 3, "r.urdf.xacro:2", &["more than a million"]),
        // the command line and what it is pointed at
        case("an endless device as the input", vec![], "extract /dev/zero", 3, "/dev/zero", &["not a regular file"]),
        case("--samples of 1e8", vec![("r.urdf", ok.clone())], "extract {m}/r.urdf --samples 100000000", 2, "--samples", &["1 to 1000000"]),
        case("-o onto a device", vec![("r.urdf", ok.clone())], "extract {m}/r.urdf -o /dev/full", 1, "/dev/full", &["not a regular file"]),
        case("-o onto a folder", vec![("r.urdf", ok.clone())], "extract {m}/r.urdf -o {out}", 1, "out", &["folder"]),
    ]
}

fn run_case(c: &Case) {
    let tmp = tempfile::tempdir().unwrap();
    let m = tmp.path().join("m");
    let out = tmp.path().join("out");
    std::fs::create_dir_all(&m).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    let secret = tmp.path().join("secret.txt");
    std::fs::write(&secret, format!("{SECRET}\n")).unwrap();
    let fill = |s: &str| {
        s.replace("{m}", &m.display().to_string())
            .replace("{out}", &out.display().to_string())
            .replace("{secret}", &secret.display().to_string())
    };
    for (name, bytes) in &c.files {
        let bytes = String::from_utf8(bytes.clone())
            .map(|s| fill(&s).into_bytes())
            .unwrap_or_else(|_| bytes.clone());
        std::fs::write(m.join(name), bytes).unwrap();
    }
    let args: Vec<String> = c.args.iter().map(|a| fill(a)).collect();
    let r = dhx().args(&args).output().expect("dhx runs");
    let stderr = String::from_utf8_lossy(&r.stderr);
    let stdout = String::from_utf8_lossy(&r.stdout);
    assert_eq!(
        r.status.code(),
        Some(c.code),
        "{}: dhx {}: {stderr}",
        c.name,
        args.join(" ")
    );
    assert!(
        stderr.contains(c.names),
        "{}: the message does not name {:?}: {stderr}",
        c.name,
        c.names
    );
    for s in &c.says {
        assert!(stderr.contains(s), "{}: no {s:?} in: {stderr}", c.name);
    }
    assert!(
        !stdout.contains(SECRET),
        "{}: the secret is in stdout",
        c.name
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("internal error"),
        "{}: {stderr}",
        c.name
    );
    for entry in std::fs::read_dir(&out).unwrap().flatten() {
        let written = std::fs::read(entry.path()).unwrap_or_default();
        assert!(
            !written
                .windows(SECRET.len())
                .any(|w| w == SECRET.as_bytes()),
            "{}: the secret is in {}",
            c.name,
            entry.path().display()
        );
    }
    assert!(Path::new(&secret).is_file());
}

#[test]
fn every_hostile_input_is_refused_by_name_and_nothing_outside_is_read() {
    let all = cases();
    assert!(all.len() >= 40, "the catalogue has {} cases", all.len());
    for c in &all {
        run_case(c);
    }
}

/// The expansion limits are the options' values, exactly: a glTF whose nodes each list the
/// next one twice, 8 deep, places 2^9 − 2 = 510 node instances (its root, which groups the
/// parts, is not placed), which `--limit instances=510` allows and 509 refuses (the default, a
/// million, allows it too).
#[test]
fn the_expansion_limits_are_the_options() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("a.gltf");
    std::fs::write(
        &file,
        gltf(|d| {
            let mut nodes: Vec<serde_json::Value> = (0..8)
                .map(|i| serde_json::json!({"children": [i + 1, i + 1]}))
                .collect();
            nodes.push(serde_json::json!({"mesh": 0}));
            d["nodes"] = nodes.into();
        }),
    )
    .unwrap();
    let run = |extra: &[&str]| {
        let r = dhx()
            .arg("axes")
            .arg(&file)
            .args(extra)
            .output()
            .expect("dhx runs");
        String::from_utf8_lossy(&r.stderr).into_owned()
    };
    for allowed in [&[][..], &["--limit", "instances=510"]] {
        let e = run(allowed);
        assert!(!e.contains("node instances"), "{allowed:?}: {e}");
    }
    let e = run(&["--limit", "instances=509"]);
    assert!(e.contains("more than 509 node instances"), "{e}");
    let e = run(&["--limit", "instances=0"]);
    assert!(e.contains("not a whole number of at least 1"), "{e}");
    let e = run(&["--limit", "triangles=5"]);
    assert!(e.contains("is no limit"), "{e}");
}
