//! Xacro files read as they are shipped: the bundled UR5 description package (macros, a
//! namespaced include, YAML kinematics and limits, `$(find)` of its own package) against the
//! plain URDF of the same robot, and every kind of bad xacro named by file, line and
//! construct. `tests/conformance/xacro_fk.py` checks the expansion against the reference
//! `xacro` on the registries' descriptions.

use crate::harness::{joint_samples, root, run, temp_file};
use dhx_formats::read_dh;

const UR5_XACRO: &str = "assets/robots/ur5_description/urdf/ur5.urdf.xacro";

fn extract(args: &[&str]) -> dhx_formats::DhDocument {
    let mut all = vec!["extract"];
    all.extend_from_slice(args);
    all.extend(["-f", "json"]);
    let r = run(&all);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    read_dh(&r.stdout).unwrap()
}

/// The xacro package's UR5 and the hand-written URDF's are one robot: the same joints,
/// limits (the YAML's `!degrees 180` is π, the URDF's 3.14159265359) and forward kinematics
/// at random joint positions, with or without a prefix argument.
#[test]
fn the_xacro_ur5_moves_as_the_urdf_ur5() {
    let urdf = extract(&["assets/robots/ur5.urdf"]);
    for (args, prefix) in [
        (vec![], ""),
        (vec!["--xacro-arg", "prefix:=left_"], "left_"),
    ] {
        let mut all = vec![UR5_XACRO];
        all.extend(args.iter().copied());
        let xacro = extract(&all);
        assert_eq!(xacro.joints.len(), urdf.joints.len());
        for (x, u) in xacro.joints.iter().zip(&urdf.joints) {
            assert_eq!(x.name, format!("{prefix}{}", u.name));
            let (xl, ul) = (x.limits.unwrap(), u.limits.unwrap());
            assert!(
                (xl[0] - ul[0]).abs() < 1e-9 && (xl[1] - ul[1]).abs() < 1e-9,
                "{xl:?} {ul:?}"
            );
        }
        let (tx, tu) = (xacro.table().unwrap(), urdf.table().unwrap());
        for q in joint_samples(6, 50, 7) {
            let (a, b) = (tx.fk(&q), tu.fk(&q));
            let d = (a.to_homogeneous() - b.to_homogeneous()).abs().max();
            assert!(d < 1e-12, "{q:?}: the poses differ by {d:e}");
        }
    }
}

/// `dhx xacro` writes the expansion; the other commands read the xacro file itself.
#[test]
fn every_command_reads_xacro() {
    let r = run(&["xacro", UR5_XACRO]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("<joint name=\"wrist_3_joint\" type=\"revolute\">")
    );
    assert!(!r.stdout.contains("xacro:"), "{}", r.stdout);
    let r = run(&["chains", UR5_XACRO]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("wrist_3_link"), "{}", r.stdout);
    let r = run(&["axes", UR5_XACRO]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ur5.urdf");
    let r = run(&["xacro", UR5_XACRO, "-o", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = run(&["extract", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "the written URDF reads: {}", r.stderr);
    let r = run(&["batch", "assets/robots/ur5_description"]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
}

/// Writes `files` into a model package (a `package.xml` at its root), runs `dhx extract` on
/// the first and checks the exit code and that every `expect` is in the message.
fn check_bad(files: &[(&str, &str)], expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let pkg = dir.path().join("pkg");
    std::fs::create_dir_all(pkg.join("urdf")).unwrap();
    std::fs::write(
        pkg.join("package.xml"),
        "<package><name>pkg</name></package>",
    )
    .unwrap();
    // beside the package: outside the model's folder
    std::fs::write(
        dir.path().join("secret.xacro"),
        "<robot><link name=\"SECRET\"/></robot>",
    )
    .unwrap();
    for (name, text) in files {
        std::fs::write(pkg.join("urdf").join(name), text).unwrap();
    }
    let main = pkg.join("urdf").join(files[0].0);
    let r = run(&["extract", main.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{files:?}\n{}", r.stderr);
    for e in expect {
        assert!(r.stderr.contains(e), "expected {e:?} in {}", r.stderr);
    }
    assert!(
        !r.stderr.contains("panicked") && !r.stderr.contains("SECRET"),
        "{}",
        r.stderr
    );
}

fn robot(body: &str) -> String {
    format!("<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n{body}\n</robot>\n")
}

#[test]
fn bad_xacro_is_named_by_file_line_and_construct() {
    // in a text, the line of the expression itself
    check_bad(
        &[("a.xacro", &robot("<t>\nfirst\n${nope}\n</t>"))],
        &["a.xacro:4:", "name 'nope' is not defined"],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot("<link name=\"l\"/>\n<link name=\"${width}\"/>"),
        )],
        &["a.xacro:3:", "`${width}`", "name 'width' is not defined"],
    );
    // a macro that calls itself without end
    check_bad(
        &[(
            "a.xacro",
            &robot("<xacro:macro name=\"m\" params=\"\">\n<xacro:m/>\n</xacro:macro>\n<xacro:m/>"),
        )],
        &[
            "a.xacro:3:",
            "nest deeper than 1000",
            "macro \"m\" called at",
        ],
    );
    // two files including each other
    check_bad(
        &[
            ("a.xacro", &robot("<xacro:include filename=\"b.xacro\"/>")),
            ("b.xacro", &robot("<xacro:include filename=\"a.xacro\"/>")),
        ],
        &["b.xacro:2:", "an include cycle", "a.xacro → "],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot("<xacro:include filename=\"$(find franka_description)/x.xacro\"/>"),
        )],
        &[
            "a.xacro:2:",
            "package \"franka_description\" not found",
            "--package-path",
        ],
    );
    // reads stay inside the model's package
    check_bad(
        &[(
            "a.xacro",
            &robot("<xacro:include filename=\"../../secret.xacro\"/>"),
        )],
        &["a.xacro:2:", "outside the model's folder"],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot(
                "<xacro:property name=\"y\" value=\"${xacro.load_yaml('/etc/passwd')}\"/>\n<link name=\"${y}\"/>",
            ),
        )],
        &["a.xacro:2:", "outside the model's folder"],
    );
    // an error in an included file, and one inside a macro, at their own lines
    check_bad(
        &[
            (
                "a.xacro",
                &robot("<xacro:include filename=\"inc.xacro\"/>\n<xacro:m/>"),
            ),
            (
                "inc.xacro",
                &robot("<xacro:macro name=\"m\">\n\n<link name=\"${1/0}\"/>\n</xacro:macro>"),
            ),
        ],
        &[
            "inc.xacro:4:",
            "division by zero",
            "macro \"m\" called at",
            "a.xacro:3",
        ],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot("<xacro:if value=\"maybe\"><link name=\"l\"/></xacro:if>"),
        )],
        &["a.xacro:2:", "xacro:if", "not a boolean expression"],
    );
    check_bad(
        &[("a.xacro", &robot("<xacro:arm prefix=\"\"/>"))],
        &["a.xacro:2:", "<xacro:arm>", "no macro of this name"],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot("<xacro:macro name=\"m\" params=\"a b\"/>\n<xacro:m a=\"1\"/>"),
        )],
        &["a.xacro:3:", "parameters without a value: b"],
    );
    check_bad(
        &[(
            "a.xacro",
            &robot(
                "<xacro:property name=\"a\" value=\"${b}\"/>\n<xacro:property name=\"b\" value=\"${a}\"/>\n<link name=\"${a}\"/>",
            ),
        )],
        &["circular property definition", "a -> b -> a"],
    );
    check_bad(
        &[("a.xacro", &robot("<link name=\"${(lambda x: x)(1)}\"/>"))],
        &["a.xacro:2:", "lambda"],
    );
    check_bad(
        &[("a.xacro", &robot("<link name=\"$(arg side)\"/>"))],
        &["a.xacro:2:", "$(arg side)", "--xacro-arg side:=VALUE"],
    );
    // the expansion is not a good URDF: the URDF error, traced to the xacro line
    check_bad(
        &[(
            "a.xacro",
            &robot(
                "<link name=\"a\"/>\n<xacro:macro name=\"j\" params=\"p\">\n<joint name=\"j\" type=\"revolute\"><parent link=\"${p}\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n</xacro:macro>\n<xacro:j p=\"nowhere\"/>",
            ),
        )],
        &["link \"nowhere\" does not exist", "comes from", "a.xacro:4"],
    );
    // a macro that doubles its output 25 times: bounded, named
    let mut body = String::from("<xacro:macro name=\"m0\"><link name=\"x\"/></xacro:macro>\n");
    for i in 1..=25 {
        body.push_str(&format!(
            "<xacro:macro name=\"m{i}\"><xacro:m{p}/><xacro:m{p}/></xacro:macro>\n",
            p = i - 1
        ));
    }
    body.push_str("<xacro:m25/>");
    check_bad(
        &[("a.xacro", &robot(&body))],
        &["more than 1000000 elements"],
    );
}

/// `--package-path NAME=DIR` names a package's folder outright (description packages whose
/// folder is not called after the package, as rtb-data ships them).
#[test]
fn packages_are_found_by_folder_name_or_given_outright() {
    let dir = tempfile::tempdir().unwrap();
    let shared = dir.path().join("shared_stuff");
    std::fs::create_dir_all(&shared).unwrap();
    std::fs::write(
        shared.join("link.xacro"),
        robot("<link name=\"from_shared\"/>"),
    )
    .unwrap();
    let model = dir.path().join("model");
    std::fs::create_dir_all(&model).unwrap();
    let main = model.join("r.urdf.xacro");
    std::fs::write(
        &main,
        robot("<xacro:include filename=\"$(find shared_pkg)/link.xacro\"/>"),
    )
    .unwrap();
    let r = run(&["xacro", main.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    let named = format!("shared_pkg={}", shared.display());
    let r = run(&["xacro", main.to_str().unwrap(), "--package-path", &named]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("from_shared"), "{}", r.stdout);
    // by folder name under a search folder
    std::fs::rename(&shared, dir.path().join("shared_pkg")).unwrap();
    let r = run(&[
        "xacro",
        main.to_str().unwrap(),
        "--package-path",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let _ = root();
}

/// A warning about an expanded URDF names the xacro file and the line its element came
/// from, not a line of the expansion.
#[test]
fn warnings_name_xacro_lines() {
    let (_d, path) = temp_file(
        "w.urdf.xacro",
        r#"<?xml version="1.0"?>
<robot name="w" xmlns:xacro="http://ros.org/wiki/xacro">
  <!-- a comment
       over lines
       the expansion drops -->
  <xacro:property name="m" value="-1"/>
  <link name="base"/>
  <link name="l1">
    <inertial>
      <mass value="${m}"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#,
    );
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let file = path.display().to_string();
    assert!(
        r.stderr
            .contains(&format!("{file}: line 10: link \"l1\": its inertial")),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr
            .contains(&format!("{file}: line 14: joint \"j1\": <limit")),
        "{}",
        r.stderr
    );
}
