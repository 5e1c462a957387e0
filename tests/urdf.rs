//! URDF robots: every bundled robot verifies, the three published robots give their
//! published geometry, the URDF the tool writes moves as the original, and bad URDFs are
//! named errors.

use crate::harness::{fold_twist, joint_samples, root, run, temp_file};
use dhx_formats::read_dh;

/// Every bundled URDF, with the tip to use where the default is ambiguous.
const ROBOTS: &[(&str, Option<&str>)] = &[
    ("puma560", None),
    ("kuka_kr5_arc", None),
    ("ur5", None),
    ("ur5_gripper", Some("tool0")),
    ("scara", None),
    ("tilted", None),
    ("rounded", None),
    ("iiwa14", None),
    ("tilted_masses", Some("tool")),
];

fn extract_json(name: &str, tip: Option<&str>, extra: &[&str]) -> dhx_formats::DhDocument {
    let path = format!("assets/robots/{name}.urdf");
    let mut args = vec!["extract", path.as_str(), "-f", "json"];
    if let Some(t) = tip {
        args.extend(["--tip", t]);
    }
    args.extend_from_slice(extra);
    let r = run(&args);
    assert_eq!(r.code, 0, "{name}: {}", r.stderr);
    read_dh(&r.stdout).unwrap()
}

fn chain(name: &str, tip: Option<&str>) -> dhx_urdf::Chain {
    let text = std::fs::read_to_string(root().join(format!("assets/robots/{name}.urdf"))).unwrap();
    let model = dhx_urdf::read_urdf(&text, name).unwrap();
    dhx_urdf::select_chain(&model, None, tip).unwrap()
}

#[test]
fn every_bundled_robot_verifies_against_its_urdf_in_both_conventions() {
    for &(name, tip) in ROBOTS {
        for convention in ["standard", "modified"] {
            // as written (rounded.urdf's right angles too): exactness is what this tests
            let doc = extract_json(
                name,
                tip,
                &["--convention", convention, "--angular-tol", "1e-9"],
            );
            let v = doc.verification.clone().unwrap();
            assert!(v.passed, "{name} {convention}");
            assert_eq!(
                v.source_samples,
                Some(101),
                "{name}: compared with the URDF chain"
            );
            assert!(v.source_position.unwrap() < 1e-12, "{name}");
            // and independently here: the DH FK against the URDF chain's own FK
            let table = doc.table().unwrap();
            let c = chain(name, tip);
            for q in joint_samples(table.rows.len(), 20, 5) {
                let (a, b) = (table.fk(&q), c.fk(&q));
                assert!(
                    (a.to_homogeneous() - b.to_homogeneous()).norm() < 1e-12,
                    "{name} {q:?}"
                );
            }
        }
    }
}

/// The published DH tables and dhx's table of a real-style URDF of the same robot share the
/// link geometry: |a|, the twists up to axis sense, and |d| of every row but the tool row
/// (whose d depends on where the tool frame is).
#[test]
fn published_robots_have_their_published_geometry() {
    let text = std::fs::read_to_string(root().join("assets/published-dh.json")).unwrap();
    let published: serde_json::Value = serde_json::from_str(&text).unwrap();
    for robot in published["robots"].as_array().unwrap() {
        let name = robot["name"].as_str().unwrap();
        let doc = extract_json(name, None, &[]);
        let want = robot["joints"].as_array().unwrap();
        assert_eq!(doc.joints.len(), want.len());
        for (i, (w, g)) in want.iter().zip(&doc.joints).enumerate() {
            let f = |k: &str| w[k].as_f64().unwrap();
            assert!(
                (f("a").abs() - g.a.abs()).abs() < 1e-9,
                "{name} row {} a",
                i + 1
            );
            if i + 1 < want.len() {
                assert!(
                    (f("d").abs() - g.d.abs()).abs() < 1e-9,
                    "{name} row {} d",
                    i + 1
                );
                let (x, y) = (fold_twist(f("alpha")), fold_twist(g.alpha));
                assert!((x - y).abs() < 1e-9, "{name} row {} alpha", i + 1);
            }
        }
    }
}

#[test]
fn names_and_limits_are_carried() {
    let doc = extract_json("puma560", None, &[]);
    assert_eq!(doc.joints[1].name, "joint_2");
    assert_eq!(doc.joints[0].limits, Some([-2.792527, 2.792527]));
    let chain = doc.chain.unwrap();
    assert_eq!(
        (chain.base.as_str(), chain.tip.as_str()),
        ("base_link", "tool0")
    );
    let tilted = extract_json("tilted", None, &[]);
    assert_eq!(tilted.joints[0].limits, None, "continuous joints have none");
    assert_eq!(tilted.joints[2].kind, "prismatic");
}

/// `--format urdf` writes a URDF that dhx's own parser reads back to the same kinematics.
#[test]
fn the_written_urdf_moves_as_the_original() {
    for &(name, tip) in ROBOTS {
        for convention in ["standard", "modified"] {
            let path = format!("assets/robots/{name}.urdf");
            let mut args = vec![
                "extract",
                path.as_str(),
                "-f",
                "urdf",
                "--convention",
                convention,
                "--angular-tol",
                "1e-9",
            ];
            if let Some(t) = tip {
                args.extend(["--tip", t]);
            }
            let r = run(&args);
            assert_eq!(r.code, 0, "{name}: {}", r.stderr);
            let model = dhx_urdf::read_urdf(&r.stdout, "written.urdf").unwrap();
            let original = chain(name, tip);
            let written = dhx_urdf::select_chain(&model, None, None).unwrap();
            assert_eq!(written.base, original.base);
            assert_eq!(written.tip, original.tip);
            let n = original.movable().count();
            assert_eq!(written.movable().count(), n);
            for q in joint_samples(n, 20, 9) {
                let (a, b) = (original.fk(&q), written.fk(&q));
                let err = (a.to_homogeneous() - b.to_homogeneous()).norm();
                assert!(err < 1e-9, "{name} {convention}: {err:e} at {q:?}");
            }
        }
    }
}

#[test]
fn a_gripper_is_left_out_of_the_default_chain_and_chains_shows_the_tree() {
    // the fingers branch off the arm's last body: the arm ends at its tool frame
    let doc = extract_json("ur5_gripper", None, &[]);
    assert_eq!(doc.chain.as_ref().unwrap().tip, "tool0");
    assert!(
        doc.choices
            .iter()
            .any(|c| c.contains("finger_left, finger_right")),
        "{:?}",
        doc.choices
    );
    let t = run(&["chains", "assets/robots/ur5_gripper.urdf"]);
    assert_eq!(t.code, 0);
    assert!(
        t.stdout
            .contains("tool0   (tip candidate: 6 movable joints)"),
        "{}",
        t.stdout
    );
    // the mimic joint is reported, not hidden
    let doc = extract_json("ur5_gripper", Some("finger_right"), &[]);
    assert!(doc.warnings.iter().any(|w| w.contains("mimics")));
}

/// `rounded.urdf` writes π/2 as 1.5708: its axes 2 and 3 are 3.7e-6 rad apart only by that
/// rounding. By default they are parallel to the file's precision, and the table's kinematics
/// equal the file's to what the rounding moves (checked against the URDF chain's own FK);
/// an angular tolerance given takes the file as written (skew, the common normal 100 km
/// away, warned); `--snap` makes the angles exact and reports the change.
#[test]
fn rounded_right_angles_are_parallel_to_the_files_precision_and_snap_reports_the_change() {
    let plain = extract_json("rounded", None, &[]);
    assert!(
        plain
            .warnings
            .iter()
            .any(|w| w.contains("right angles are rounded")),
        "{:?}",
        plain.warnings
    );
    assert_eq!(plain.joints[1].relation, "parallel");
    assert!(
        plain.joints.iter().all(|j| j.d.abs() < 1.0),
        "no kilometre d"
    );
    let table = plain.table().unwrap();
    let source = chain("rounded", None);
    let mut worst = 0.0f64;
    for q in joint_samples(3, 50, 11) {
        let gap = (table.fk(&q).to_homogeneous() - source.fk(&q).to_homogeneous())
            .abs()
            .max();
        worst = worst.max(gap);
    }
    // 3.7e-6 rad over the arm's 0.75 m reach, and not hidden as exact
    assert!(worst > 1e-7 && worst < 1e-5, "FK differs by {worst:e}");
    assert!(plain.verification.as_ref().is_some_and(|v| v.passed));

    let exact = extract_json("rounded", None, &["--angular-tol", "1e-9"]);
    assert!(exact.warnings.iter().any(|w| w.contains("from parallel")));
    assert_eq!(exact.joints[1].relation, "skew");
    let snapped = extract_json("rounded", None, &["--snap"]);
    assert_eq!(snapped.joints[1].relation, "parallel");
    assert_eq!(snapped.joints[1].alpha, 0.0);
    let s = snapped.snap.unwrap();
    assert_eq!(s.changed, 2);
    // 3.67e-6 rad of rounding over the 0.3 m to the tool, and the rotation itself
    assert!(
        s.rotation_change > 3e-6 && s.rotation_change < 1e-5,
        "{}",
        s.rotation_change
    );
    assert!(
        s.position_change > 1e-7 && s.position_change < 1e-5,
        "{}",
        s.position_change
    );
}

/// A minimal URDF around `joints` (links a, b, c declared).
fn urdf(joints: &str) -> String {
    format!(
        "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n<link name=\"c\"/>\n{joints}\n</robot>\n"
    )
}

const J1: &str = r#"<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;

fn check_bad(text: &str, args: &[&str], expect: &[&str]) {
    let (_dir, path) = temp_file("robot.urdf", text);
    let mut all = vec!["extract", path.to_str().unwrap()];
    all.extend_from_slice(args);
    let r = run(&all);
    assert_eq!(r.code, 3, "{text}\n{}", r.stderr);
    assert!(r.stderr.contains("robot.urdf"), "{}", r.stderr);
    for e in expect {
        assert!(r.stderr.contains(e), "expected {e:?} in {}", r.stderr);
    }
    assert!(!r.stderr.contains("panicked"));
}

#[test]
fn bad_urdfs_are_named_errors() {
    check_bad(
        "<robot name=\"r\">\n<link name=\"a\">",
        &[],
        &["not a valid URDF", "ends at line 2", "cut short"],
    );
    check_bad(
        &urdf(&J1.replace("xyz=\"0 0 0.1\"", "xyz=\"0 0.1\"")),
        &[],
        &[
            "line 5: <origin> of joint \"j1\"",
            "\"0 0.1\": 2 numbers where URDF has 3",
        ],
    );
    check_bad(
        &urdf(&J1.replace("xyz=\"0 0 1\"", "xyz=\"0 0 z\"")),
        &[],
        &["line 5: <axis> of joint \"j1\"", "\"z\" is not a number"],
    );
    check_bad(
        &urdf(&J1.replace("revolute", "revolut")),
        &[],
        &["line 5: <joint>", "type \"revolut\""],
    );
    check_bad(
        &urdf(&J1.replace("<child link=\"b\"/>", "")),
        &[],
        &["line 5: <joint>", "\"j1\" has no <child> element"],
    );
    check_bad(
        &urdf(&J1.replace("<parent link=\"a\"/>", "<parent name=\"a\"/>")),
        &[],
        &["line 5: <parent> of joint \"j1\"", "no `link` attribute"],
    );
    check_bad(
        "<robot name=\"r\">\n<link/>\n</robot>",
        &[],
        &["line 2: <link>", "no `name` attribute"],
    );
    check_bad(
        "<?xml version=\"1.0\"?>\n<robots name=\"r\"><link name=\"a\"/></robots>",
        &[],
        &["line 2: <robots>", "a URDF's is <robot>"],
    );
    check_bad(
        &urdf(&J1.replace("child link=\"b\"", "child link=\"zz\"")),
        &[],
        &["joint \"j1\" (line 5)", "child link \"zz\" does not exist"],
    );
    check_bad(
        &urdf(&J1.replace("0 0 1", "0 0 0")),
        &[],
        &["joint \"j1\"", "zero length"],
    );
    check_bad(
        &urdf(&J1.replace("0 0 0.1", "0 NaN 0.1")),
        &[],
        &["joint \"j1\"", "NaN"],
    );
    let cycle = format!(
        "{J1}\n{}",
        J1.replace("j1", "j2")
            .replace("parent link=\"a\"", "parent link=\"b\"")
            .replace("child link=\"b\"", "child link=\"a\"")
    );
    check_bad(&urdf(&cycle), &[], &["a URDF must be a tree"]);
    let two_parents = format!(
        "{J1}\n{}",
        J1.replace("j1", "j2")
            .replace("parent link=\"a\"", "parent link=\"c\"")
    );
    check_bad(
        &urdf(&two_parents),
        &[],
        &["link \"b\" is the child of joints \"j1\" and \"j2\""],
    );
    check_bad(
        &urdf(J1),
        &["--tip", "nope"],
        &["there is no link \"nope\""],
    );
    check_bad(
        &urdf(J1),
        &["--base", "b", "--tip", "a"],
        &["crosses the movable joints \"j1\""],
    );
    let floating = format!(
        "{J1}\n<joint name=\"f\" type=\"floating\"><parent link=\"b\"/><child link=\"c\"/></joint>"
    );
    check_bad(
        &urdf(&floating),
        &["--tip", "c"],
        &["joint \"f\"", "floating"],
    );
    // xacro is expanded: an undefined property is named with its file and line
    check_bad(
        "<robot name=\"r\" xmlns:xacro=\"x\"><xacro:macro name=\"m\"/><link name=\"${p}a\"/></robot>",
        &[],
        &["robot.urdf:1:", "`${p}`", "name 'p' is not defined"],
    );
    // a `.xacro` file with no macros in it is read as the URDF it is
    let (_d, xacro) = temp_file("arm.urdf.xacro", &urdf(J1));
    let r = run(&["extract", xacro.to_str().unwrap(), "--tip", "b"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    check_bad(
        &urdf(""),
        &["--base", "a", "--tip", "a"],
        &["no revolute or prismatic joint"],
    );
    // a root with 20 arms of one joint: the message names a dozen and counts the rest
    let wide: String = (0..20)
        .map(|i| {
            format!(
                "<link name=\"w{i}\"/><joint name=\"jw{i}\" type=\"continuous\"><parent link=\"a\"/><child link=\"w{i}\"/></joint>\n"
            )
        })
        .collect();
    check_bad(
        &urdf(&wide),
        &["--base", "a"],
        &[
            "20 arms branch apart",
            "a → w0 (1 movable joints)",
            ", and 8 more;",
        ],
    );
}

/// What real URDFs carry beyond the format: a macro file named `.urdf` is expanded as xacro,
/// and a package it needs that is not there is named with the line and how to give it; Drake's undeclared `drake:` prefix is declared and
/// named, the robot read; a colour of five numbers costs nothing (materials are not read); a
/// visual without its file costs that visual, named by line, and limits that are no range
/// are named too.
#[test]
fn real_world_urdf_quirks_are_read_or_refused_by_name() {
    let macro_file = r#"<robot name="fr3" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="$(find franka_description)/robots/common/franka_robot.xacro"/>
  <xacro:franka_robot arm_id="fr3"/>
</robot>"#;
    let (_d1, path) = temp_file("fr3.urdf", macro_file);
    let r = run(&["extract", path.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr.contains("fr3.urdf:2:")
            && r.stderr
                .contains("package \"franka_description\" not found")
            && r.stderr.contains("--package-path"),
        "{}",
        r.stderr
    );

    let drake = urdf(&format!(
        "{J1}\n<joint name=\"j2\" type=\"revolute\"><parent link=\"b\"/><child link=\"c\"/><origin xyz=\"0 0 0.2\"/><axis xyz=\"0 1 0\"/>\n<limit drake:acceleration=\"2\" lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>"
    ));
    let (_d2, path) = temp_file("drake.urdf", &drake);
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    assert_eq!(doc.joints.len(), 2);
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("\"drake:\"") && w.starts_with("line 7")),
        "{:?}",
        doc.warnings
    );

    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("box.stl"),
        dhx_testkit::to_stl(
            &dhx_mesh::Part {
                name: "box".into(),
                meshes: vec![dhx_testkit::cylinder(
                    nalgebra::Point3::new(0.0, 0.0, 0.0),
                    nalgebra::Point3::new(0.0, 0.0, 0.1),
                    0.04,
                    48,
                )],
            },
            1.0,
        ),
    )
    .unwrap();
    let colour = r#"<robot name="t"><material name="m"><color rgba="0.15 0.15 0.15 0 1"/><texture/></material>
<link name="l0"><visual><geometry><mesh filename="box.stl"/></geometry></visual></link>
<link name="l1"><visual><geometry><mesh filename="box.stl"/></geometry><material name="m"/></visual>
<visual><geometry><mesh scale="1 1 1"/></geometry></visual></link>
<joint name="j" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#;
    let path = dir.path().join("colour.urdf");
    std::fs::write(&path, colour).unwrap();
    let r = run(&["check", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("rgba"), "{}", r.stderr);
    assert!(
        r.stderr.contains(
            "line 4: link \"l1\": geometry left out: <mesh> of a visual of link \"l1\" has no `filename` attribute"
        ),
        "{}",
        r.stderr
    );
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["joints"][0]["verdict"], "agrees", "{v}");

    let inverted = urdf(&J1.replace("lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\""));
    let (_d3, path) = temp_file("inverted.urdf", &inverted);
    let r = run(&[
        "extract",
        path.to_str().unwrap(),
        "--tip",
        "b",
        "-f",
        "json",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    assert_eq!(doc.joints[0].limits, None);
    assert!(
        doc.warnings
            .iter()
            .any(|w| w
                .starts_with("line 5: joint \"j1\": <limit lower=\"1\" upper=\"-1\"> is no range")),
        "{:?}",
        doc.warnings
    );
}

/// The bundled UR5 with UR's own `base` frame (a fixed child of `base_link`, turned by π)
/// and `tool0`, as UR's descriptions have them.
fn ur5_with_base_and_tool0() -> String {
    let text = std::fs::read_to_string(root().join("assets/robots/ur5.urdf")).unwrap();
    text.replace(
        "</robot>",
        r#"<link name="base"/>
  <joint name="base_link-base_fixed_joint" type="fixed"><origin rpy="0 0 -3.14159265359" xyz="0 0 0"/>
    <parent link="base_link"/><child link="base"/></joint>
  <link name="tool0"/>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed"><origin rpy="-1.57079632679 0 0" xyz="0 0.0823 0"/>
    <parent link="wrist_3_link"/><child link="tool0"/></joint>
</robot>"#,
    )
}

/// `--base base --tip tool0` goes up the fixed joint from `base` to `base_link` first, and
/// gives Universal Robots' published table with the tool at frame 6; its FK is the
/// `base_link` chain's seen from `base` (an independent route through the fixed joint).
#[test]
fn a_base_beside_the_tip_is_reached_up_its_fixed_joints() {
    let (_dir, path) = temp_file("ur5_base.urdf", &ur5_with_base_and_tool0());
    let path = path.to_str().unwrap();
    let from = |base: &str| {
        let r = run(&[
            "extract", path, "--base", base, "--tip", "tool0", "-f", "json",
        ]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        read_dh(&r.stdout).unwrap()
    };
    let doc = from("base");
    assert_eq!(doc.chain.as_ref().unwrap().base, "base");
    // without --tip too: the arm is looked for from the link the base frame hangs from
    let r = run(&["extract", path, "--base", "base", "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(read_dh(&r.stdout).unwrap().chain.unwrap().tip, "tool0");
    let table = doc.table().unwrap();
    let text = std::fs::read_to_string(root().join("assets/published-dh.json")).unwrap();
    let published: serde_json::Value = serde_json::from_str(&text).unwrap();
    let ur5 = published["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == "ur5")
        .unwrap();
    // the file writes pi/2 as 1.570796325 and pi as 3.14159265359: 2e-9 rad off
    let tol = 1e-8;
    for (i, (row, want)) in table
        .rows
        .iter()
        .zip(ur5["joints"].as_array().unwrap())
        .enumerate()
    {
        let w = |k: &str| want[k].as_f64().unwrap();
        assert!((row.d - w("d")).abs() < tol, "row {}: d {}", i + 1, row.d);
        assert!((row.a - w("a")).abs() < tol, "row {}: a {}", i + 1, row.a);
        assert!(
            fold_twist(row.alpha - w("alpha")).abs() < tol,
            "row {}: alpha {}",
            i + 1,
            row.alpha
        );
        assert!(
            fold_twist(row.theta - w("theta")).abs() < tol,
            "row {}",
            i + 1
        );
    }
    let off = |p: &dhx_extract::Pose| (p.to_homogeneous() - nalgebra::Matrix4::identity()).norm();
    assert!(
        off(&table.base) < tol && off(&table.tool) < tol,
        "UR's tool0 is DH frame 6: base {:?}, tool {:?}",
        table.base,
        table.tool
    );
    // independently: base_link's chain, seen from base (the fixed joint's rotation by -pi)
    let below = from("base_link").table().unwrap();
    let turn = dhx_extract::Pose::from_parts(
        nalgebra::Translation3::identity(),
        // the angle as the URDF writes it, not pi
        nalgebra::Rotation3::from_axis_angle(
            &nalgebra::Vector3::z_axis(),
            "-3.14159265359".parse::<f64>().unwrap(),
        ),
    );
    for q in joint_samples(6, 20, 11) {
        let want = turn.inverse() * below.fk(&q);
        let got = table.fk(&q);
        let gap = (want.to_homogeneous() - got.to_homogeneous()).norm();
        assert!(gap < 1e-12, "{gap:e} at {q:?}");
    }
}

/// Where a base hangs off the tree by a movable joint, the chain cannot go up it: the
/// error names the joint and its line.
#[test]
fn a_base_above_a_movable_joint_is_refused_by_name() {
    let (_dir, path) = temp_file("ur5_base.urdf", &ur5_with_base_and_tool0());
    let r = run(&[
        "extract",
        path.to_str().unwrap(),
        "--base",
        "wrist_3_link",
        "--tip",
        "shoulder_link",
    ]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("crosses the movable joints \"wrist_3_joint\", \"wrist_2_joint\""),
        "{}",
        r.stderr
    );
}

/// An arm whose last body carries `ee_link`, `tool0` and a two-finger gripper: with no
/// `--tip`, the fingers are left out and `tool0` is the tip, said in `choices`. A robot with
/// two equal arms is still ambiguous, the error listing both chains.
#[test]
fn the_default_tip_is_the_arms_tool_frame_not_a_finger() {
    // one arm, its links and joints named with `p`, on the link `base`
    let arm = |p: &str| {
        let j = |name: &str, kind: &str, parent: &str, child: &str, xyz: &str| {
            format!(
                r#"<link name="{p}{child}"/><joint name="{p}{name}" type="{kind}"><parent link="{parent}"/><child link="{p}{child}"/><origin xyz="{xyz}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
            )
        };
        let l = |n: &str| format!("{p}{n}");
        [
            j("j1", "revolute", "base", "l1", "0 0 0.3"),
            j("j2", "revolute", &l("l1"), "l2", "0 0 0.4"),
            j("j3", "revolute", &l("l2"), "l3", "0 0 0.4"),
            j("ee", "fixed", &l("l3"), "ee_link", "0 0 0.1"),
            j("t0", "fixed", &l("l3"), "tool0", "0 0 0.12"),
            j("fl", "prismatic", &l("l3"), "finger_l", "0 0.02 0.15"),
            j("fr", "prismatic", &l("l3"), "finger_r", "0 -0.02 0.15"),
        ]
        .concat()
    };
    let text = format!(
        r#"<robot name="arm"><link name="base"/>{}</robot>"#,
        arm("")
    );
    let (_dir, path) = temp_file("arm.urdf", &text);
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    assert_eq!(doc.chain.as_ref().unwrap().tip, "tool0");
    assert_eq!(doc.table().unwrap().rows.len(), 3);
    let said = doc
        .choices
        .iter()
        .find(|c| c.starts_with("tip \"tool0\""))
        .expect("the tip choice");
    assert!(said.contains("finger_l, finger_r"), "{said}");
    // two equal arms on one base
    let dual = format!(
        r#"<robot name="dual"><link name="base"/>{}{}</robot>"#,
        arm("left_"),
        arm("right_")
    );
    let (_dir2, path) = temp_file("dual.urdf", &dual);
    let r = run(&["extract", path.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr.contains("base → left_tool0") && r.stderr.contains("base → right_tool0"),
        "{}",
        r.stderr
    );
}

/// What a new user meets first is named for what it is: a typo'd link gets the nearest
/// name, a comment that mentions a xacro include is only a comment (a real include of a
/// missing file is named with its line), MJCF and SDF files are named as such, and a folder holding a URDF says so.
#[test]
fn first_mistakes_get_messages_that_say_what_to_do() {
    let (_dir, path) = temp_file("ur5_base.urdf", &ur5_with_base_and_tool0());
    let r = run(&["extract", path.to_str().unwrap(), "--tip", "tool9"]);
    assert_eq!(r.code, 3);
    assert!(
        r.stderr
            .contains("there is no link \"tool9\"; did you mean \"tool0\"?")
            && r.stderr.contains("10 links"),
        "{}",
        r.stderr
    );
    // far from every name: no guess
    let r = run(&["extract", path.to_str().unwrap(), "--tip", "gripper"]);
    assert!(!r.stderr.contains("did you mean"), "{}", r.stderr);

    let plain = std::fs::read_to_string(root().join("assets/robots/ur5.urdf"))
        .unwrap()
        .replacen(
            "<link",
            "<!-- expanded from <xacro:include filename=\"ur5.urdf.xacro\"/> --><link",
            1,
        );
    let (_d1, p1) = temp_file("expanded.urdf", &plain);
    let r = run(&["extract", p1.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "a comment is no macro: {}", r.stderr);
    let macro_file = plain
        .replacen(
            "<robot name=\"ur5\"",
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\" name=\"ur5\"",
            1,
        )
        .replacen("<link", "<xacro:include filename=\"arm.xacro\"/><link", 1);
    let (_d2, p2) = temp_file("macro.urdf", &macro_file);
    let r = run(&["extract", p2.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(
        r.stderr.contains("macro.urdf:")
            && r.stderr.contains("arm.xacro")
            && r.stderr.contains("cannot read"),
        "{}",
        r.stderr
    );

    let (_d3, p3) = temp_file(
        "arm.sdf",
        "<sdf version=\"1.7\"><model name=\"arm\"/></sdf>",
    );
    let r = run(&["extract", p3.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(
        r.stderr.contains("an SDFormat (Gazebo) model") && r.stderr.contains("not a URDF"),
        "{}",
        r.stderr
    );

    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        root().join("assets/robots/ur5.urdf"),
        dir.path().join("ur5.urdf"),
    )
    .unwrap();
    let r = run(&["extract", dir.path().to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(
        r.stderr
            .contains("it holds ur5.urdf: give a robot description file instead"),
        "{}",
        r.stderr
    );
}

/// `--format urdf` carries each joint's effort and velocity limits (MoveIt and ros2_control
/// read them; zeros would stop the joint): the `<limit>` attributes of the written file,
/// read as plain XML, equal the source's, joint by joint.
#[test]
fn the_written_urdf_keeps_effort_and_velocity_limits() {
    fn limits(text: &str) -> std::collections::HashMap<String, (f64, f64)> {
        let doc = roxmltree::Document::parse(text).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("joint"))
            .filter_map(|j| {
                let l = j.children().find(|c| c.has_tag_name("limit"))?;
                let num = |a: &str| l.attribute(a).map(|v| v.trim().parse::<f64>().unwrap());
                Some((
                    j.attribute("name")?.to_string(),
                    (num("effort")?, num("velocity")?),
                ))
            })
            .collect()
    }
    for name in ["ur5", "puma560", "iiwa14", "kuka_kr5_arc"] {
        let path = root().join(format!("assets/robots/{name}.urdf"));
        let source = limits(&std::fs::read_to_string(&path).unwrap());
        let r = run(&["extract", path.to_str().unwrap(), "-f", "urdf", "-q"]);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let written = limits(&r.stdout);
        let movable: Vec<_> = source
            .iter()
            .filter(|(_, (e, v))| *e > 0.0 || *v > 0.0)
            .collect();
        assert!(
            !movable.is_empty(),
            "{name}: the source has no effort or velocity"
        );
        for (joint, want) in movable {
            assert_eq!(written.get(joint), Some(want), "{name}: joint {joint}");
        }
    }
}

/// `--format urdf` of a robot with masses whose base is turned against the root: the written
/// URDF keeps the root above the base at the base's home pose (so gravity, the root's -Z,
/// acts as in the source), its DH links hold every moved mass, and the JSON gives gravity in
/// the base frame. Pinocchio checks the dynamics themselves (tests/conformance/dynamics_rt.py).
#[test]
fn written_urdf_keeps_the_root_and_the_masses() {
    let r = run(&[
        "extract",
        "assets/robots/tilted_masses.urdf",
        "--base",
        "base",
        "--tip",
        "tool",
        "-f",
        "urdf",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let written = dhx_urdf::read_urdf(&r.stdout, "written.urdf").unwrap();
    let source_text =
        std::fs::read_to_string(root().join("assets/robots/tilted_masses.urdf")).unwrap();
    let source = dhx_urdf::read_urdf(&source_text, "tilted_masses.urdf").unwrap();
    assert_eq!(written.roots(), vec!["world"]);
    let gap = written.pose_in_root("base").to_homogeneous()
        - source.pose_in_root("base").to_homogeneous();
    assert!(gap.abs().max() < 1e-15, "{gap}");
    // every mass the chain moves (the finger's too, held), none of the base's
    let mass: f64 = written.inertials().iter().map(|i| i.mass).sum();
    assert!(
        (mass - (2.0 + 0.3 + 1.5 + 0.8 + 0.5 + 0.1)).abs() < 1e-12,
        "{mass}"
    );
    assert!(
        written
            .inertials()
            .iter()
            .all(|i| i.link.ends_with("_link"))
    );
    // gravity in the base frame: the root's -Z turned by the base's home pose
    let doc = extract_json("tilted_masses", Some("tool"), &["--base", "base"]);
    let g = nalgebra::Vector3::from(doc.chain.unwrap().gravity.unwrap());
    let want =
        source.pose_in_root("base").rotation.inverse() * nalgebra::Vector3::new(0.0, 0.0, -9.81);
    assert!(
        (g - want).norm() < 1e-14 && (g.norm() - 9.81).abs() < 1e-14,
        "{g}"
    );
    assert!(
        g.z > -9.5,
        "the base is turned: gravity is not its -Z ({g})"
    );
}

/// A massless URDF writes no `<inertial>` (not a mass of 0 spelt out), says so, and a
/// written link whose name the source's tip has is renamed, not a duplicate.
#[test]
fn written_urdf_names_and_massless_links() {
    let r = run(&["extract", "assets/robots/puma560.urdf", "-f", "urdf"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stdout.contains("<inertial"), "{}", r.stdout);
    assert!(r.stderr.contains("no masses in the source"), "{}", r.stderr);
    let (_dir, path) = temp_file(
        "clash.urdf",
        r#"<robot name="c"><link name="b"/><link name="j1_link"/>
  <joint name="j1" type="continuous"><parent link="b"/><child link="j1_link"/><axis xyz="0 0 1"/>
    <limit effort="3"/></joint></robot>"#,
    );
    let r = run(&["extract", path.to_str().unwrap(), "-f", "urdf"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let written = dhx_urdf::read_urdf(&r.stdout, "written.urdf").unwrap();
    assert!(
        written.links().iter().any(|l| l == "j1_link_dh"),
        "{:?}",
        written.links()
    );
    // a <limit> of effort without velocity: neither carried, said with the line
    assert!(
        r.stderr
            .contains("line 2: joint \"j1\": <limit effort=\"3\" velocity=\"(none)\">"),
        "{}",
        r.stderr
    );
}
