//! CAD part folders through the command: the bundled PUMA 560 and KR5 assemblies (generated
//! from their published tables by `crates/cad/examples/make_assemblies.rs`) give those tables.

use crate::harness::{fold_twist, root, run};
use dhx_formats::{read_axes, read_dh};

#[test]
fn bundled_assemblies_give_their_published_geometry() {
    let text = std::fs::read_to_string(root().join("assets/published-dh.json")).unwrap();
    let published: serde_json::Value = serde_json::from_str(&text).unwrap();
    // the flange face beyond the last published frame, as make_assemblies builds them
    for (name, flange) in [("puma560", 0.05625), ("kuka_kr5_arc", 0.0)] {
        let r = run(&[
            "extract",
            &format!("assets/assemblies/{name}"),
            "-f",
            "json",
        ]);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let doc = read_dh(&r.stdout).unwrap();
        assert!(doc.verification.as_ref().unwrap().passed);
        let want = published["robots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == name)
            .unwrap();
        let rows = want["joints"].as_array().unwrap();
        for (i, (w, g)) in rows.iter().zip(&doc.joints).enumerate() {
            let f = |k: &str| w[k].as_f64().unwrap();
            // up to the documented axis-sense rule (parent to child), lengths by magnitude
            assert!(
                (f("a").abs() - g.a.abs()).abs() < 1e-6,
                "{name} row {} a",
                i + 1
            );
            assert!(
                (fold_twist(f("alpha")) - fold_twist(g.alpha)).abs() < 1e-6,
                "{name} row {} alpha",
                i + 1
            );
            // the last row's d too: the tool point is the flange centre, on the last axis,
            // the flange's distance beyond the last frame
            let last = if i + 1 == rows.len() { flange } else { 0.0 };
            assert!(
                ((f("d") + last).abs() - g.d.abs()).abs() < 1e-6,
                "{name} row {} d: {} + {last} against {}",
                i + 1,
                f("d"),
                g.d
            );
        }
        assert!(
            doc.warnings
                .iter()
                .any(|w| w.contains("the flange centre is taken as the tool point"))
        );
    }
}

#[test]
fn dhx_axes_reports_the_evidence_of_each_joint() {
    let r = run(&["axes", "assets/assemblies/puma560"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(read_axes(&r.stdout, None).unwrap().axes.axes.len(), 6);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for a in v["axes"].as_array().unwrap() {
        assert!(a["evidence"].as_u64().unwrap() >= 1, "{a}");
        assert!(a["fit_rms"].as_f64().unwrap() < 1e-6);
    }
    let empty = tempfile::tempdir().unwrap();
    let r = run(&["extract", empty.path().to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(r.stderr.contains("0 part(s)"), "{}", r.stderr);
}

/// A change of world frame.
type Turn = dyn Fn(nalgebra::Vector3<f64>) -> nalgebra::Vector3<f64>;

/// Each CAD axis states its precision, and it is honest: on the bundled PUMA 560 (an f32
/// GLB whose nodes place the parts, and the STL part folder), every axis lies within 4 of its
/// stated σ of the published axes (checked by the table those axes were made from), and
/// the σ are those of f32 data (under 1e-6 rad and 1e-6 m), not a blanket.
#[test]
fn cad_axes_state_an_honest_sigma() {
    let truth = read_axes(
        &std::fs::read_to_string(root().join("assets/axes/puma560.axes.json")).unwrap(),
        None,
    )
    .unwrap();
    // the GLB is Y-up, as exporters write it: its (x, y, z) is the robot's (x, −z, y)
    let y_up = |v: nalgebra::Vector3<f64>| nalgebra::Vector3::new(v.x, -v.z, v.y);
    let same = |v: nalgebra::Vector3<f64>| v;
    let cases: [(&str, &Turn); 2] = [
        ("assets/assemblies/puma560.glb", &y_up),
        ("assets/assemblies/puma560", &same),
    ];
    for (input, to_robot) in cases {
        let r = run(&["axes", input]);
        assert_eq!(r.code, 0, "{input}: {}", r.stderr);
        let found = read_axes(&r.stdout, None).unwrap();
        for ((a, d), t) in found
            .axes
            .axes
            .iter()
            .zip(&found.diagnostics)
            .zip(&truth.axes.axes)
        {
            let (sd, sp) = (d.sigma_direction.unwrap(), d.sigma_position.unwrap());
            // one clean Insert a joint: no rival axis shares its support
            let c = d.confidence.unwrap();
            assert!(c > 0.5 && c <= 1.0, "{input} {}: confidence {c}", a.name);
            assert!(
                sd > 0.0 && sd < 1e-6 && sp > 0.0 && sp < 1e-6,
                "{input} {}: {d:?}",
                a.name
            );
            let (angle, across) = crate::harness::axis_error(
                to_robot(a.direction),
                to_robot(a.point.unwrap().coords),
                t.direction,
                t.point.unwrap().coords,
            );
            assert!(
                angle <= 4.0 * sd,
                "{input} {}: {angle:e} rad against σ {sd:e}",
                a.name
            );
            assert!(
                across <= 4.0 * sp,
                "{input} {}: {across:e} m against σ {sp:e}",
                a.name
            );
        }
    }
}

/// A joint whose fit is poor raises the tolerances of its own rows only, says so, and the
/// verification limits follow it: the bundled PUMA's axes as `dhx axes` writes them, with
/// J3's fit made a hundred times worse than the meshes' precision (a rim cut into arcs).
#[test]
fn a_poor_joint_loosens_its_own_rows_only() {
    let r = run(&["axes", "assets/assemblies/puma560.glb"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let mut doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let j3 = &mut doc["axes"][2];
    let radius = j3["radius"].as_f64().unwrap();
    let rms = 1e-4 * radius;
    j3["fit_rms"] = rms.into();
    let (_dir, path) = crate::harness::temp_file("poor.axes.json", &doc.to_string());
    let clean = run(&[
        "extract",
        "assets/assemblies/puma560.glb",
        "-f",
        "json",
        "-q",
    ]);
    let poor = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(
        (clean.code, poor.code),
        (0, 0),
        "{}{}",
        clean.stderr,
        poor.stderr
    );
    let (clean, poor): (serde_json::Value, serde_json::Value) = (
        serde_json::from_str(&clean.stdout).unwrap(),
        serde_json::from_str(&poor.stdout).unwrap(),
    );
    let own = |d: &serde_json::Value, i: usize| {
        let t = &d["joints"][i]["tolerance"];
        let model = d["tolerance"]["angular"].as_f64().unwrap();
        t["angular"].as_f64().unwrap_or(model)
    };
    // J3's bound is 3 times its residual over its radius; its two rows (J2-J3, J3-J4) hold
    // it and their other axis' bound, the rest are as in the clean model
    let bound = 3.0 * rms / radius;
    for i in 0..6 {
        let (c, p) = (own(&clean, i), own(&poor, i));
        if i == 1 || i == 2 {
            assert!(
                p >= bound && p <= bound + c,
                "row {i}: {p:e} against {bound:e}"
            );
        } else {
            assert_eq!(p, c, "row {i}");
        }
    }
    assert_eq!(
        poor["tolerance"], clean["tolerance"],
        "the model's own stays"
    );
    let limit = |d: &serde_json::Value| d["verification"]["rotation_tolerance"].as_f64().unwrap();
    let grown = limit(&poor) - limit(&clean);
    assert!(
        (grown - 2.0 * bound).abs() < 0.5 * bound,
        "the limit grows by the two rows' share: {grown:e} against {:e}",
        2.0 * bound
    );
    assert!(
        poor["warnings"].as_array().unwrap().iter().any(|w| w
            .as_str()
            .unwrap()
            .starts_with("joint J3's axis is known to")),
        "{}",
        poor["warnings"]
    );
    // the stated 1σ comes through to the table's document
    assert!(poor["joints"][2]["sigma_direction"].as_f64().unwrap() > 0.0);
    // a fit too poor to place a joint (or a hostile file's) is refused by name, never a
    // verification loosened until a wrong table passes; so is a confidence that is no share
    for (field, value, says) in [
        ("fit_rms", 0.05 * radius, "axis 3 (\"J3\") is known only to"),
        ("sigma_direction", 0.1, "axis 3 (\"J3\") is known only to"),
        ("confidence", 3.0, "axes[2].confidence"),
    ] {
        let mut hostile: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        hostile["axes"][2][field] = value.into();
        let (_dir, path) = crate::harness::temp_file("hostile.axes.json", &hostile.to_string());
        let bad = run(&["extract", path.to_str().unwrap()]);
        assert_eq!(bad.code, 3, "{field}: {}", bad.stderr);
        assert!(bad.stderr.contains(says), "{field}: {}", bad.stderr);
    }
}

/// Regressions from a review that tried to break the CAD path.
#[test]
fn manifest_joints_cycles_and_typos() {
    let dir = tempfile::tempdir().unwrap();
    let parts = dir.path().join("puma");
    std::fs::create_dir_all(&parts).unwrap();
    for e in std::fs::read_dir(root().join("assets/assemblies/puma560")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), parts.join(e.file_name())).unwrap();
    }
    // a manifest-given joint has no circles: it must not blow up the tolerances
    std::fs::write(
        parts.join("assembly.json"),
        r#"{"joints": [{"name": "J1", "type": "prismatic", "direction": [0, 0, 1]}]}"#,
    )
    .unwrap();
    let r = run(&["extract", parts.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    assert_eq!(doc.joints[0].kind, "prismatic");
    let v = doc.verification.unwrap();
    assert!(v.position_tolerance < 1e-3, "{}", v.position_tolerance);
    assert!(
        doc.joints
            .iter()
            .skip(1)
            .any(|j| j.relation != "parallel" && j.relation != "collinear")
    );
    // a typo in the manifest is an error, not a silently ignored key
    std::fs::write(parts.join("assembly.json"), r#"{"part": ["a.stl"]}"#).unwrap();
    let r = run(&["extract", parts.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(r.stderr.contains("unknown field"), "{}", r.stderr);
    // a glTF node tree with a cycle is an error, not a stack overflow
    let cycle = dir.path().join("cycle.gltf");
    std::fs::write(
        &cycle,
        r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"children": [1]}, {"children": [0]}]}"#,
    )
    .unwrap();
    let r = run(&["extract", cycle.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr.contains("cycle") || r.stderr.contains("not a valid glTF"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_joint_without_evidence_is_written_null_and_stops_extract() {
    use dhx_testkit::{MatedSpec, mated_parts, puma560, to_stl};
    let parts = mated_parts(
        &puma560(0.1),
        &MatedSpec {
            hidden_joint: Some(2),
            ..MatedSpec::default()
        },
    );
    let dir = tempfile::tempdir().unwrap();
    for p in &parts {
        std::fs::write(dir.path().join(format!("{}.stl", p.name)), to_stl(p, 1.0)).unwrap();
    }
    let folder = dir.path().to_str().unwrap();
    let r = run(&["axes", folder]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let axes = v["axes"].as_array().unwrap();
    assert_eq!(axes.len(), 6);
    for (k, a) in axes.iter().enumerate() {
        if k == 2 {
            assert!(a["point"].is_null() && a["direction"].is_null(), "{a}");
            assert_eq!(a["evidence"], 0);
        } else {
            assert!(a["direction"].is_array(), "joint {}: {a}", k + 1);
        }
    }
    assert!(
        r.stderr.contains("joint 3") && r.stderr.contains("\"body2\" and \"body3\""),
        "{}",
        r.stderr
    );
    // the written file stops dhx extract by name; so does the folder itself
    let (_tmp, axes_file) = crate::harness::temp_file("a.axes.json", &r.stdout);
    let e = run(&["extract", axes_file.to_str().unwrap()]);
    assert_eq!(e.code, 3);
    assert!(
        e.stderr.contains("J3") && e.stderr.contains("no evidence"),
        "{}",
        e.stderr
    );
    let e = run(&["extract", folder]);
    assert_eq!(e.code, 3);
    assert!(e.stderr.contains("joint 3"), "{}", e.stderr);
}
