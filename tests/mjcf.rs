//! MuJoCo models: the bundled URDF robots written as MJCF in every way MJCF allows (each
//! orientation form, degrees and radians, joint anchors off the body origin, `ref`,
//! `<frame>`s, default classes from an included file) give the kinematics of the URDF, read
//! by the URDF reader; bad models are named errors. (`tests/conformance/mujoco_fk.py`
//! checks real models against MuJoCo itself.)

use crate::harness::{joint_samples, root, run, temp_file};
use dhx_extract::Pose;
use dhx_formats::read_dh;
use nalgebra::{Rotation3, Translation3, UnitQuaternion, Vector3};
use std::fmt::Write as _;

/// `v` written so that it reads back exactly.
fn num(v: f64) -> String {
    format!("{v:?}")
}

fn nums(v: &[f64]) -> String {
    v.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ")
}

/// `pos` and an orientation attribute for `pose`, in the form `form` picks.
fn placed(pose: &Pose, form: usize, degrees: bool) -> String {
    let t = pose.translation.vector;
    let r = pose.rotation;
    let angle = |a: f64| if degrees { a.to_degrees() } else { a };
    let orient = match form % 4 {
        0 => {
            let q = UnitQuaternion::from_rotation_matrix(&r);
            format!("quat=\"{}\"", nums(&[q.w, q.i, q.j, q.k]))
        }
        1 => match r.axis_angle() {
            Some((axis, a)) => format!("axisangle=\"{} {}\"", nums(axis.as_slice()), num(angle(a))),
            None => String::new(),
        },
        // URDF's rpy: roll about X, pitch about Y, yaw about Z, all about the fixed axes
        2 => {
            let (a, b, c) = r.euler_angles();
            format!("euler=\"{}\"", nums(&[angle(a), angle(b), angle(c)]))
        }
        _ => {
            let m = r.matrix();
            let (x, y) = (m.column(0), m.column(1));
            format!("xyaxes=\"{} {}\"", nums(x.as_slice()), nums(y.as_slice()))
        }
    };
    format!("pos=\"{}\" {orient}", nums(t.as_slice()))
}

/// The chain of `urdf` written as an MJCF model and its included defaults file.
fn as_mjcf(chain: &dhx_urdf::Chain, name: &str, degrees: bool) -> (String, String) {
    let angle = |a: f64| if degrees { a.to_degrees() } else { a };
    let mut defaults = String::from("<mujoco>\n<default>\n");
    let mut bodies = String::new();
    let mut closes = 0;
    // the URDF link frame of the body last opened, in that body's frame
    let mut link_in_body = Pose::identity();
    let start = chain.base_pose().inverse();
    let mut pending = start;
    for (k, j) in chain.joints.iter().enumerate() {
        let origin = link_in_body * pending * j.origin();
        if !j.kind.is_movable() {
            pending = origin;
            link_in_body = Pose::identity();
            continue;
        }
        // the body's frame is off the joint frame by `c` (the anchor is at -c in it), and
        // written at q = ref (turned by ref about the axis)
        let c = Vector3::new(0.01 * (k as f64 + 1.0), -0.02, 0.03 * (k % 2) as f64);
        let axis = j.unit_axis();
        let reference = if k % 3 == 1 { 0.25 } else { 0.0 };
        let prismatic = j.kind == dhx_urdf::UrdfJointKind::Prismatic;
        let turn = if prismatic {
            Pose::translation(axis.x * reference, axis.y * reference, axis.z * reference)
        } else {
            Pose::rotation(axis * reference)
        };
        let written = origin * turn * Translation3::from(c);
        // every other body inside a <frame> with a pose of its own
        let frame = Pose::from_parts(
            Translation3::new(0.1, -0.2, 0.05 * k as f64),
            Rotation3::from_euler_angles(0.3, -0.7, 1.1 * k as f64),
        );
        let in_frame = k % 2 == 1;
        if in_frame {
            let _ = writeln!(bodies, "<frame {}>", placed(&frame, k + 1, degrees));
        }
        let body_pose = if in_frame {
            frame.inverse() * written
        } else {
            written
        };
        let class = format!("c{k}");
        let _ = writeln!(
            bodies,
            "<body name=\"{}\" childclass=\"{class}\" {}>",
            j.child,
            placed(&body_pose, k, degrees)
        );
        let range = j
            .limits
            .map(|(lo, hi)| {
                let (lo, hi) = if prismatic {
                    (lo, hi)
                } else {
                    (angle(lo), angle(hi))
                };
                format!(" range=\"{} {}\"", num(lo), num(hi))
            })
            .unwrap_or_default();
        let kind = if prismatic { "slide" } else { "hinge" };
        let reference = if prismatic {
            reference
        } else {
            angle(reference)
        };
        let _ = writeln!(
            defaults,
            "<default class=\"{class}\"><joint type=\"{kind}\" axis=\"{}\"{range}/></default>",
            nums(axis.as_slice())
        );
        let _ = writeln!(
            bodies,
            "<joint name=\"{}\" pos=\"{}\" ref=\"{}\"/>",
            j.name,
            nums((-c).as_slice()),
            num(reference)
        );
        if in_frame {
            closes += 1;
        }
        closes += 1;
        // what follows is placed in the URDF link frame, T(-c) from this body's frame
        link_in_body = Pose::from(Translation3::from(-c));
        pending = Pose::identity();
    }
    // the tip: a body without joints at the tip link frame
    let tip = link_in_body * pending;
    let _ = writeln!(
        bodies,
        "<body name=\"{}\" {}/>",
        chain.tip,
        placed(&tip, 0, degrees)
    );
    // close the bodies and frames in order: each body closes before the frame around it
    let mut text = format!(
        "<?xml version=\"1.0\"?>\n<mujoco model=\"{name}\">\n<compiler angle=\"{}\" eulerseq=\"XYZ\"/>\n<include file=\"defaults.xml\"/>\n<worldbody>\n",
        if degrees { "degree" } else { "radian" }
    );
    // rebuild with closing tags: bodies were written open; frames close after their body's
    // subtree, so close from the innermost out by the recorded structure
    let mut lines: Vec<&str> = bodies.lines().collect();
    let tip_line = lines.pop().unwrap_or_default();
    let mut stack = Vec::new();
    for line in &lines {
        text.push_str(line);
        text.push('\n');
        if line.starts_with("<frame") {
            stack.push("</frame>");
        } else if line.starts_with("<body") {
            stack.push("</body>");
        }
    }
    text.push_str(tip_line);
    text.push('\n');
    debug_assert_eq!(stack.len(), closes);
    while let Some(close) = stack.pop() {
        text.push_str(close);
        text.push('\n');
    }
    text.push_str("</worldbody>\n</mujoco>\n");
    defaults.push_str("</default>\n</mujoco>\n");
    (text, defaults)
}

#[test]
fn urdf_robots_written_as_mjcf_every_way_give_the_urdf_kinematics() {
    for name in [
        "puma560",
        "kuka_kr5_arc",
        "ur5",
        "iiwa14",
        "scara",
        "tilted",
    ] {
        let path = root().join(format!("assets/robots/{name}.urdf"));
        let text = std::fs::read_to_string(&path).unwrap();
        let model = dhx_urdf::read_urdf(&text, name).unwrap();
        let chain = dhx_urdf::select_chain(&model, None, None).unwrap();
        for degrees in [false, true] {
            let (mjcf, defaults) = as_mjcf(&chain, name, degrees);
            let (dir, file) = temp_file(&format!("{name}.xml"), &mjcf);
            std::fs::write(dir.path().join("defaults.xml"), &defaults).unwrap();
            for convention in ["standard", "modified"] {
                let r = run(&[
                    "extract",
                    file.to_str().unwrap(),
                    "-f",
                    "json",
                    "--convention",
                    convention,
                    "--tip",
                    &chain.tip,
                ]);
                assert_eq!(r.code, 0, "{name} degrees={degrees}: {}\n{mjcf}", r.stderr);
                let doc = read_dh(&r.stdout).unwrap();
                let table = doc.table().unwrap();
                let n = table.rows.len();
                assert_eq!(n, chain.movable().count(), "{name}");
                for q in joint_samples(n, 20, 7) {
                    let (a, b) = (table.fk(&q), chain.fk(&q));
                    let d = (a.to_homogeneous() - b.to_homogeneous()).norm();
                    assert!(
                        d < 1e-12,
                        "{name} {convention} degrees={degrees} at {q:?}: {d:e}"
                    );
                }
                // the ranges read back in radians (metres) whatever the file's unit
                for (row, j) in table.rows.iter().zip(chain.movable()) {
                    match (row.limits, j.limits) {
                        (Some((a, b)), Some((c, d))) => {
                            assert!((a - c).abs() < 1e-12 && (b - d).abs() < 1e-12, "{name}")
                        }
                        (x, y) => assert_eq!(x.is_some(), y.is_some(), "{name}"),
                    }
                }
            }
        }
    }
}

fn check_bad(files: &[(&str, &str)], args: &[&str], expect: &[&str]) {
    let (dir, main) = temp_file(files[0].0, files[0].1);
    for (name, text) in &files[1..] {
        let p = dir.path().join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    let mut all = vec!["extract", main.to_str().unwrap()];
    all.extend_from_slice(args);
    let r = run(&all);
    assert_eq!(r.code, 3, "{:?}\n{}", files[0], r.stderr);
    for e in expect {
        assert!(r.stderr.contains(e), "expected {e:?} in {}", r.stderr);
    }
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
}

const ARM: &str = r#"<body name="l1" pos="0 0 0.3"><joint name="j1" axis="0 0 1"/><body name="tip" pos="0.5 0 0"/></body>"#;

fn model(world: &str) -> String {
    format!("<mujoco model=\"m\">\n<worldbody>\n{world}\n</worldbody>\n</mujoco>\n")
}

#[test]
fn bad_mjcf_models_are_named_errors() {
    check_bad(
        &[(
            "m.xml",
            "<mujoco model=\"m\">\n<worldbody>\n<body name=\"a\">",
        )],
        &[],
        &["m.xml", "not a valid MJCF", "cut short"],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace("pos=\"0 0 0.3\"", "pos=\"0 0.3\"")),
        )],
        &[],
        &[
            "m.xml: line 3: <body name=\"l1\">",
            "`pos` is \"0 0.3\": 2 numbers where MJCF has 3",
        ],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace(
                "pos=\"0 0 0.3\"",
                "pos=\"0 0 0.3\" quat=\"1 0 0 0\" euler=\"0 0 0\"",
            )),
        )],
        &[],
        &["line 3", "2 orientations (quat, euler)"],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace("axis=\"0 0 1\"", "axis=\"0 0 1\" class=\"nope\"")),
        )],
        &[],
        &["line 3: <joint name=\"j1\">", "default class \"nope\""],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace("axis=\"0 0 1\"", "type=\"hinj\"")),
        )],
        &[],
        &["<joint name=\"j1\">", "type \"hinj\""],
    );
    check_bad(
        &[("m.xml", &model(&format!("<joint name=\"w\"/>\n{ARM}")))],
        &[],
        &["line 3: <joint name=\"w\">", "in <worldbody>"],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&format!("<replicate count=\"3\">{ARM}</replicate>")),
        )],
        &[],
        &["line 3: <replicate>", "makes bodies at compile time"],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace(
                "axis=\"0 0 1\"",
                "axis=\"0 0 1\" limited=\"true\" range=\"1 -1\"",
            )),
        )],
        &[],
        &["<joint name=\"j1\">", "no range"],
    );
    check_bad(
        &[("m.xml", "<mujoco model=\"arm\"><worldbody/></mujoco>")],
        &[],
        &["m.xml: line 1: <mujoco>", "has no <body>"],
    );
    check_bad(
        &[("m.xml", &model(&ARM.replace("<joint", "<Joint")))],
        &[],
        &[
            "line 3: <Joint name=\"j1\">",
            "not an element MJCF's <body> holds",
        ],
    );
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace("axis=\"0 0 1\"", "limited=\"true\"")),
        )],
        &[],
        &["<joint name=\"j1\">", "limited=\"true\" with no `range`"],
    );
    check_bad(
        &[(
            "m.xml",
            &format!("<mujoco>\n<default class=\"arm\"/>\n<worldbody>{ARM}</worldbody></mujoco>"),
        )],
        &[],
        &["line 2: <default>", "the top default class is \"main\""],
    );
    check_bad(
        &[(
            "m.xml",
            &format!("<mujoco>\n<worldbody childclass=\"main\">{ARM}</worldbody></mujoco>"),
        )],
        &[],
        &["line 2: <worldbody>", "takes none"],
    );
    // a file included twice is refused (as MuJoCo does), which bounds include fan-out
    check_bad(
        &[
            (
                "m.xml",
                &format!(
                    "<mujoco>\n<include file=\"a.xml\"/>\n<include file=\"a.xml\"/>\n<worldbody>{ARM}</worldbody></mujoco>"
                ),
            ),
            ("a.xml", "<mujoco/>"),
        ],
        &[],
        &[
            "m.xml: line 3: <include file=\"a.xml\">",
            "included a second time",
        ],
    );
    // frames count toward the nesting bound (the walk recurses per level)
    let deep = format!("{}{ARM}{}", "<frame>".repeat(300), "</frame>".repeat(300));
    check_bad(&[("m.xml", &model(&deep))], &[], &["256", "deep"]);
    // includes: outside the folder, a cycle, a missing file, an absolute path
    let include = |target: &str| {
        format!(
            "<mujoco model=\"m\">\n<include file=\"{target}\"/>\n<worldbody>{ARM}</worldbody>\n</mujoco>\n"
        )
    };
    check_bad(
        &[("m.xml", &include("../outside.xml"))],
        &[],
        &["m.xml: line 2: <include file=\"../outside.xml\">"],
    );
    check_bad(
        &[
            ("m.xml", &include("a.xml")),
            ("a.xml", "<mujoco>\n<include file=\"b.xml\"/>\n</mujoco>"),
            ("b.xml", "<mujoco><include file=\"a.xml\"/></mujoco>"),
        ],
        &[],
        &["b.xml: line 1: <include file=\"a.xml\">", "a cycle"],
    );
    check_bad(
        &[("m.xml", &include("gone.xml"))],
        &[],
        &["<include file=\"gone.xml\">", "cannot be read"],
    );
    check_bad(
        &[("m.xml", &include("/etc/hostname"))],
        &[],
        &["absolute path"],
    );
    // an error in an included file names that file and its line
    check_bad(
        &[
            ("m.xml", &include("d.xml")),
            (
                "d.xml",
                "<mujoco>\n<default>\n<default/>\n</default>\n</mujoco>",
            ),
        ],
        &[],
        &["d.xml: line 3: <default>", "has no class"],
    );
    // a chain through a ball joint is refused by name, as a URDF's spherical joint
    check_bad(
        &[(
            "m.xml",
            &model(&ARM.replace("axis=\"0 0 1\"", "type=\"ball\"")),
        )],
        &["--tip", "tip"],
        &["joint \"j1\"", "spherical"],
    );
}

/// What MuJoCo reads and dhx must read the same way: an empty range under autolimits is no
/// limit, a typo'd attribute is named (not silently defaulted), the names dhx makes for
/// anchored joints keep clear of bodies already named so.
#[test]
fn mjcf_quirks_read_as_mujoco_reads_them() {
    let text = model(
        r#"<body name="a" pos="0 0 1"><joint name="j" pos="0.1 0 0" axis="1 0 0" range="0 0" axsi="0 1 0"/>
<body name="a#j" pos="1 0 0"><joint name="j2"/><body name="tip" pos="0.3 0.2 0.1"/></body></body>"#,
    );
    let (_d, path) = temp_file("m.xml", &text);
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    assert_eq!(doc.joints.len(), 2);
    assert_eq!(
        doc.joints[0].limits, None,
        "autolimits: an empty range is no limit"
    );
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("line 3: <joint> has attribute `axsi`")),
        "{:?}",
        doc.warnings
    );
    let r = run(&["chains", path.to_str().unwrap()]);
    assert!(r.stdout.contains("a#j#2"), "{}", r.stdout);
}

#[test]
fn mjcf_chains_list_bodies_and_joints() {
    let (_d, path) = temp_file("m.xml", &model(ARM));
    let r = run(&["chains", path.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("world") && r.stdout.contains("--[j1 continuous]--> l1"),
        "{}",
        r.stdout
    );
}

/// MJCF masses: `fullinertia` in MuJoCo's order (`ixx iyy izz ixy ixz iyz`) and
/// `diaginertia` turned by the inertial's `quat`, joint damping and armature from a default
/// class, all in the JSON; a body whose mass MuJoCo would take from its geoms leaves the
/// document without masses, and `--format python` says which body.
#[test]
fn mjcf_masses_are_read_or_refused_by_name() {
    let model = |second: &str| {
        format!(
            r#"<mujoco model="m"><default><joint damping="0.25" armature="0.01"/></default>
  <worldbody><body name="a"><joint name="j1" axis="0 0 1"/>
    <inertial pos="0.1 0 0" mass="2" fullinertia="0.4 0.5 0.6 0.01 0.02 0.03"/>
    <body name="b" pos="0.3 0 0"><joint name="j2" axis="0 1 0"/>{second}
    </body></body></worldbody></mujoco>"#
        )
    };
    let (_d, path) = temp_file(
        "m.xml",
        &model(
            r#"<inertial pos="0 0 0.1" quat="0.7071067811865476 0.7071067811865476 0 0" mass="1" diaginertia="0.1 0.2 0.3"/>"#,
        ),
    );
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = dhx_formats::read_dh(&r.stdout).unwrap();
    let first = &doc.joints[0];
    let i = first.inertial.as_ref().unwrap();
    assert_eq!((first.damping, first.armature), (Some(0.25), Some(0.01)));
    assert_eq!(i.mass, 2.0);
    // the link frame of joint 1 (standard DH) is where its tensor is given: the
    // off-diagonals ixy 0.01, ixz 0.02, iyz 0.03 keep their places up to the frame's turn
    let t = nalgebra::Matrix3::from_fn(|r, c| i.inertia[r][c]);
    assert!((t.trace() - 1.5).abs() < 1e-12, "{t}");
    let e = t.symmetric_eigenvalues();
    let want = nalgebra::Matrix3::new(0.4, 0.01, 0.02, 0.01, 0.5, 0.03, 0.02, 0.03, 0.6)
        .symmetric_eigenvalues();
    let (mut e, mut want) = (e.as_slice().to_vec(), want.as_slice().to_vec());
    e.sort_by(f64::total_cmp);
    want.sort_by(f64::total_cmp);
    for (a, b) in e.iter().zip(&want) {
        assert!((a - b).abs() < 1e-12, "{e:?} against {want:?}");
    }
    // the second body's tensor: diag(0.1, 0.2, 0.3) a quarter turn about X: its Y and Z swap
    let i2 = doc.joints[1].inertial.as_ref().unwrap();
    let diag: Vec<f64> = (0..3).map(|k| i2.inertia[k][k]).collect();
    let mut sorted = diag.clone();
    sorted.sort_by(f64::total_cmp);
    assert!(
        (sorted[0] - 0.1).abs() < 1e-12 && (sorted[2] - 0.3).abs() < 1e-12,
        "{diag:?}"
    );
    // masses from geoms: none carried, and the body named
    let (_d, path) = temp_file("g.xml", &model(r#"<geom type="sphere" size="0.05"/>"#));
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = dhx_formats::read_dh(&r.stdout).unwrap();
    assert!(doc.joints.iter().all(|j| j.inertial.is_none()));
    let r = run(&["extract", path.to_str().unwrap(), "-f", "python"]);
    assert!(
        r.stderr
            .contains("body \"b\" (line 4) takes its mass from its geoms"),
        "{}",
        r.stderr
    );
}
