//! `dhx check` and `dhx axes --from-meshes` on the committed fixture
//! (`assets/check/mated_arm`, from `cargo run -p dhx-testkit --example make_check_fixture`): a
//! 4-axis URDF whose STL visuals mate by bores and flanges of other radii, and a copy in
//! which joint 2's axis is moved 2 mm while every mesh stays where it was.

use crate::harness::{joint_samples, run};

const ARM: &str = "assets/check/mated_arm/mated_arm.urdf";
const MOVED: &str = "assets/check/mated_arm/mated_arm_j2_moved_2mm.urdf";

fn report(file: &str) -> (i32, serde_json::Value) {
    let r = run(&["check", file, "-f", "json"]);
    assert!(r.code == 0 || r.code == 4, "{file}: {}", r.stderr);
    (r.code, serde_json::from_str(&r.stdout).unwrap())
}

#[test]
fn the_fixture_agrees_with_its_meshes() {
    let (code, v) = report(ARM);
    assert_eq!(code, 0);
    assert_eq!(v["passed"], true);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 4);
    for j in joints {
        assert_eq!(j["verdict"], "agrees", "{j}");
        // f32 metres of a metre-sized arm: 1e-7 is what the files carry
        assert!(j["offset"].as_f64().unwrap() < 1e-6, "{j}");
        assert!(j["angle"].as_f64().unwrap() < 1e-6, "{j}");
        let sides: Vec<&str> = j["features"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["side"].as_str().unwrap())
            .collect();
        assert!(sides.contains(&"parent") && sides.contains(&"child"));
    }
}

#[test]
fn a_joint_moved_2_mm_off_its_meshes_is_flagged_alone() {
    let (code, v) = report(MOVED);
    assert_eq!(code, 4);
    assert_eq!(v["passed"], false);
    for j in v["joints"].as_array().unwrap() {
        if j["name"] == "j2" {
            assert_eq!(j["verdict"], "disagrees");
            let off = j["offset"].as_f64().unwrap();
            assert!((off - 2e-3).abs() < 1e-5, "offset {off}");
        } else {
            assert_eq!(j["verdict"], "agrees", "{j}");
        }
    }
    let table = run(&["check", MOVED]);
    assert_eq!(table.code, 4);
    assert!(table.stderr.contains("j2"), "{}", table.stderr);
}

#[test]
fn axes_from_the_meshes_give_the_urdfs_dh_table() {
    let tmp = tempfile::tempdir().unwrap();
    let axes = tmp.path().join("arm.axes.json");
    let r = run(&["axes", ARM, "--from-meshes", "-o", axes.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let from_meshes = run(&["extract", axes.to_str().unwrap(), "-f", "json"]);
    let from_urdf = run(&["extract", ARM, "-f", "json"]);
    assert_eq!(from_meshes.code, 0, "{}", from_meshes.stderr);
    let a = dhx_formats::read_dh(&from_meshes.stdout)
        .unwrap()
        .table()
        .unwrap();
    let b = dhx_formats::read_dh(&from_urdf.stdout)
        .unwrap()
        .table()
        .unwrap();
    // the axes' points differ (the mating point, the URDF's joint origin), so the DH
    // representation may (parallel axes); the kinematics may not
    for q in joint_samples(4, 50, 7) {
        let gap = (a.fk(&q).to_homogeneous() - b.fk(&q).to_homogeneous())
            .abs()
            .max();
        assert!(gap < 1e-6, "FK differs by {gap:e} at {q:?}");
    }
    // and the axes are the URDF's (the a's and alpha's of the skew and intersecting pairs)
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert!(
            (x.alpha - y.alpha).abs() < 1e-6 && (x.a - y.a).abs() < 1e-6,
            "{}",
            x.name
        );
    }
    // each written axis is within 4 of its stated σ of the URDF's, at the point written
    // (the mating point, not the fit's own point)
    let found = dhx_formats::read_axes(&std::fs::read_to_string(&axes).unwrap(), None).unwrap();
    let urdf = run(&["axes", ARM]);
    let urdf = dhx_formats::read_axes(&urdf.stdout, None).unwrap();
    for ((m, d), u) in found
        .axes
        .axes
        .iter()
        .zip(&found.diagnostics)
        .zip(&urdf.axes.axes)
    {
        let (angle, across) = crate::harness::axis_error(
            m.direction,
            m.point.unwrap().coords,
            u.direction,
            u.point.unwrap().coords,
        );
        let (sd, sp) = (d.sigma_direction.unwrap(), d.sigma_position.unwrap());
        assert!(angle <= 4.0 * sd, "{}: {angle:e} rad, σ {sd:e}", m.name);
        assert!(across <= 4.0 * sp, "{}: {across:e} m, σ {sp:e}", m.name);
    }
}

#[test]
fn a_urdf_without_visuals_cannot_be_checked() {
    let r = run(&["check", "assets/robots/puma560.urdf"]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(r.stderr.contains("no visual geometry"), "{}", r.stderr);
}

/// Links of cylinder primitives stacked in line, joined by pitch joints: their end circles
/// share the links' long axis as a bearing would share a joint's. The meshes cannot tell
/// that from a URDF axis 90° off, so the joint is reported as a conflict (failing the check,
/// with the reason), never as agreeing or as a measured disagreement; `--from-meshes`
/// writes it null rather than take the links' axis for the joint's.
#[test]
fn in_line_links_conflict_and_are_never_taken_for_the_joint() {
    let urdf = r#"<robot name="stack">
  <link name="l0"><visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual></link>
  <link name="l1"><visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual></link>
  <link name="l2"><visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.05" length="0.3"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
</robot>"#;
    let (_dir, path) = crate::harness::temp_file("stack.urdf", urdf);
    let r = run(&["check", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 4, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    for j in v["joints"].as_array().unwrap() {
        let verdict = j["verdict"].as_str().unwrap();
        assert!(verdict == "conflicts" || verdict == "no evidence", "{j}");
    }
    let axes = run(&["axes", path.to_str().unwrap(), "--from-meshes"]);
    assert_eq!(axes.code, 0, "{}", axes.stderr);
    assert!(!axes.stdout.contains("\"direction\": ["), "{}", axes.stdout);
    assert!(axes.stderr.contains("links in line"), "{}", axes.stderr);
}

/// A URDF axis turned 90° off its bearing (the fixture's j3 along X) fails the check.
#[test]
fn an_axis_turned_off_its_bearing_fails() {
    let text = std::fs::read_to_string(crate::harness::root().join(ARM)).unwrap();
    let j3 = text
        .lines()
        .find(|l| l.contains("joint name=\"j3\""))
        .unwrap();
    let turned = text.replace(
        j3,
        &j3.replace("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"1 0 0\"/>"),
    );
    assert_ne!(turned, text);
    let dir = crate::harness::root().join("assets/check/mated_arm");
    // beside the original, so that its relative mesh paths resolve
    let path = dir.join(format!(".turned-{}.urdf", std::process::id()));
    std::fs::write(&path, turned).unwrap();
    let r = run(&["check", path.to_str().unwrap(), "-f", "json"]);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(r.code, 4, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let j = &v["joints"][2];
    assert_eq!(j["verdict"], "conflicts", "{j}");
    assert!((j["angle"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
}

/// A URDF given by a relative path from its own folder still finds `package://` meshes in
/// the folders above it.
#[test]
fn package_paths_resolve_from_a_relative_urdf_path() {
    let tmp = tempfile::tempdir().unwrap();
    let pkg = tmp.path().join("arm_pkg");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    let src = crate::harness::root().join("assets/check/mated_arm");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    for e in std::fs::read_dir(src.join("meshes")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, pkg.join("meshes").join(p.file_name().unwrap())).unwrap();
    }
    let text = std::fs::read_to_string(src.join("mated_arm.urdf"))
        .unwrap()
        .replace("filename=\"meshes/", "filename=\"package://arm_pkg/meshes/");
    std::fs::write(pkg.join("urdf/arm.urdf"), text).unwrap();
    let out = crate::harness::dhx()
        .current_dir(pkg.join("urdf"))
        .args(["check", "arm.urdf"])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A turntable on a drum of its own radius, drawn 1 mm off the joint's axis: the visuals do
/// not mate where the URDF turns them. `dhx check` fails it as misaligned, with both circles'
/// distances from the URDF axis; `--from-meshes` writes the axis null, saying why. Drawn on
/// the axis, the same joint agrees.
#[test]
fn mating_circles_drawn_apart_fail_as_misaligned() {
    let urdf = |shift: f64| {
        format!(
            r#"<robot name="turntable">
  <link name="drum"><visual><origin xyz="0 0 0.05"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></visual></link>
  <link name="table"><visual><origin xyz="{shift} 0 0.05"/><geometry><cylinder radius="0.04" length="0.1"/></geometry></visual></link>
  <joint name="turn" type="revolute"><parent link="drum"/><child link="table"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"#
        )
    };
    let (_dir, path) = crate::harness::temp_file("apart.urdf", &urdf(1e-3));
    let r = run(&["check", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 4, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let j = &v["joints"][0];
    assert_eq!(j["verdict"], "misaligned", "{j}");
    assert!(j["mesh_axis"].is_null(), "{j}");
    let split = |k: &str| j["split"][k].as_f64().unwrap();
    assert!((split("offset") - 1e-3).abs() < 1e-7, "{j}");
    // the URDF axis is on the drum's circle, 1 mm off the table's
    assert!((j["offset"].as_f64().unwrap() - 1e-3).abs() < 1e-7, "{j}");
    let table = run(&["check", path.to_str().unwrap()]);
    assert!(
        table.stdout.contains("mating circles not coaxial") && table.stderr.contains("turn"),
        "{}{}",
        table.stdout,
        table.stderr
    );
    let axes = run(&["axes", path.to_str().unwrap(), "--from-meshes"]);
    assert_eq!(axes.code, 0, "{}", axes.stderr);
    assert!(
        axes.stdout.contains("\"direction\": null"),
        "{}",
        axes.stdout
    );
    assert!(axes.stderr.contains("do not mate"), "{}", axes.stderr);

    let (_dir, path) = crate::harness::temp_file("on.urdf", &urdf(0.0));
    let (code, v) = report(path.to_str().unwrap());
    assert_eq!(code, 0, "{v}");
    assert_eq!(v["joints"][0]["verdict"], "agrees", "{v}");
}

/// A base frame hung off the first body by a fixed joint (turned and moved, as UR's `base`
/// is): the chain goes up to the first body, the visuals are moved into the base's frame
/// with it, and every joint still agrees with its meshes, at the URDF axis seen from there.
#[test]
fn a_base_reached_up_a_fixed_joint_checks_in_its_own_frame() {
    let dir = tempfile::tempdir().unwrap();
    let src = crate::harness::root().join("assets/check/mated_arm");
    std::fs::create_dir(dir.path().join("meshes")).unwrap();
    for e in std::fs::read_dir(src.join("meshes")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.path().join("meshes").join(e.file_name())).unwrap();
    }
    let text = std::fs::read_to_string(src.join("mated_arm.urdf")).unwrap();
    let text = text.replace(
        "</robot>",
        r#"<link name="frame"/><joint name="to_frame" type="fixed"><origin xyz="0.1 -0.2 0.05" rpy="0.3 0 2.5"/><parent link="body0"/><child link="frame"/></joint></robot>"#,
    );
    let urdf = dir.path().join("framed.urdf");
    std::fs::write(&urdf, text).unwrap();
    let r = run(&[
        "check",
        urdf.to_str().unwrap(),
        "--base",
        "frame",
        "-f",
        "json",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["base"], "frame");
    let (_, plain) = report(ARM);
    for (j, p) in v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .zip(plain["joints"].as_array().unwrap())
    {
        assert_eq!(j["verdict"], "agrees", "{j}");
        assert!(j["offset"].as_f64().unwrap() < 1e-6, "{j}");
        // the URDF axis is another line in the new frame, the meshes' with it
        let d = |v: &serde_json::Value| v["urdf_axis"]["point"][0].as_f64().unwrap();
        assert!(
            (d(j) - d(p)).abs() > 1e-3,
            "the axes were not moved into the base's frame"
        );
    }
}
