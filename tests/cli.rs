//! The command line: formats, options, exit codes, bad input.

use crate::harness::{dhx, joint_samples, run, temp_file};
use dhx_formats::read_dh;

const PUMA: &str = "assets/axes/puma560.axes.json";

#[test]
fn default_table_is_verified() {
    let r = run(&["extract", PUMA]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("verification: passed"), "{}", r.stdout);
    assert!(r.stdout.contains("intersecting") && r.stdout.contains("parallel"));
    let mm = run(&["extract", PUMA, "--length-unit", "mm"]);
    assert!(mm.stdout.contains("671.830"), "{}", mm.stdout);
}

#[test]
fn every_machine_format_says_the_same() {
    let json = run(&["extract", PUMA, "-f", "json"]);
    assert_eq!(json.code, 0);
    let doc = read_dh(&json.stdout).unwrap();
    assert_eq!(doc.units.length, "m");
    assert!(doc.verification.as_ref().unwrap().passed);
    let yaml = run(&["extract", PUMA, "-f", "yaml"]);
    if cfg!(feature = "yaml") {
        let from_yaml: dhx_formats::DhDocument = serde_saphyr::from_str(&yaml.stdout).unwrap();
        assert_eq!(from_yaml, doc);
    } else {
        // built without YAML: a bad argument, said so
        assert_eq!(yaml.code, 2, "{}", yaml.stderr);
        assert!(yaml.stderr.contains("without YAML"), "{}", yaml.stderr);
    }
    let csv = run(&["extract", PUMA, "-f", "csv"]);
    let mut reader = csv::Reader::from_reader(csv.stdout.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    // a base row, a row per joint, a tool row
    assert_eq!(rows.len(), doc.joints.len() + 2);
    for (rec, j) in rows[1..].iter().zip(&doc.joints) {
        assert_eq!(&rec[0], j.name);
        assert_eq!(rec[3].parse::<f64>().unwrap(), j.d);
        assert_eq!(rec[5].parse::<f64>().unwrap(), j.alpha);
    }
    let md = run(&["extract", PUMA, "-f", "markdown"]);
    assert_eq!(
        md.stdout.lines().filter(|l| l.starts_with("| ")).count(),
        7 + 1
    );
}

#[test]
fn standard_and_modified_tables_move_alike() {
    let s = read_dh(&run(&["extract", PUMA, "-f", "json"]).stdout)
        .unwrap()
        .table()
        .unwrap();
    let m = run(&["extract", PUMA, "-f", "json", "--convention", "modified"]);
    let doc = read_dh(&m.stdout).unwrap();
    assert_eq!(doc.convention, "modified");
    let m = doc.table().unwrap();
    for q in joint_samples(6, 16, 11) {
        assert!((s.fk(&q).to_homogeneous() - m.fk(&q).to_homogeneous()).norm() < 1e-12);
    }
}

#[test]
fn output_file_is_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("puma.json");
    let r = run(&["extract", PUMA, "-f", "json", "-o", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.is_empty());
    read_dh(&std::fs::read_to_string(&out).unwrap()).unwrap();
    // an unwritable destination is an error that leaves nothing behind
    let bad = dir.path().join("missing-folder").join("x.json");
    let r = run(&["extract", PUMA, "-o", bad.to_str().unwrap()]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("cannot write"), "{}", r.stderr);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

/// Each bad input: exit code 3, and the message names the file and the element.
fn check_bad(text: &str, expect: &[&str]) {
    let (_dir, path) = temp_file("robot.json", text);
    let r = run(&["extract", path.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{text}: {}", r.stderr);
    assert!(r.stderr.contains("robot.json"), "{}", r.stderr);
    for e in expect {
        assert!(
            r.stderr.contains(e),
            "{text}: expected {e:?} in {}",
            r.stderr
        );
    }
    assert!(!r.stderr.contains("panicked"));
}

#[test]
fn bad_input_names_the_file_and_the_element() {
    check_bad("{\"dhx\": \"1\", \"axes\": [", &["line 1"]);
    check_bad("not json", &["line 1, column"]);
    check_bad(r#"{"dhx": "7", "axes": []}"#, &["version \"7\""]);
    check_bad(r#"{"dhx": "1", "axes": []}"#, &["axes", "no axis"]);
    check_bad(
        r#"{"dhx": "1", "axes": [{"point": [0,0,0], "direction": [0,0,0]}]}"#,
        &["axes[0].direction", "zero length"],
    );
    check_bad(
        r#"{"dhx": "1", "axes": [{"point": [0,0,0], "direction": [NaN,0,1]}]}"#,
        &["line 1"],
    );
    check_bad(
        r#"{"dhx": "1", "axes": [{"name": "J1", "point": [0,0,0], "direction": [0,0,1]},
        {"name": "J2", "point": null, "direction": null, "evidence": 0}]}"#,
        &["axes[1].direction", "J2", "no evidence"],
    );
    check_bad(
        r#"{"dhx": "1", "axes": [{"point": [5e7,0,0], "direction": [0,0,1]}]}"#,
        &["from the origin"],
    );
    let missing = run(&["extract", "no/such/file.json"]);
    assert_eq!(missing.code, 3);
    assert!(missing.stderr.contains("no/such/file.json"));
    let (_d, urdf) = temp_file("robot.xyz", "x");
    let r = run(&["extract", urdf.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(r.stderr.contains("robot.xyz"));
    assert_eq!(run(&["extract", PUMA, "--angular-tol=-1"]).code, 2);
    assert_eq!(run(&["extract", PUMA, "--convention", "sideways"]).code, 2);
}

#[test]
fn ill_conditioned_axes_warn_and_hayati_rows_stay_small() {
    // 2.2e-9 rad from parallel: plain DH puts the common normal ~1.6e8 m away. The table
    // still reproduces the axes to f64 rounding at that reach (the verification limit grows
    // with the reach), with a warning; Hayati's row keeps every number small.
    let text = r#"{"dhx": "1", "axes": [
        {"name": "J1", "point": [0, 0, 0], "direction": [0, 0, 1]},
        {"name": "J2", "point": [0.4, 0, 0], "direction": [2e-9, 1e-9, 1]}],
        "tool_point": [0.7, 0, 0]}"#;
    let (_dir, path) = temp_file("near.json", text);
    let p = path.to_str().unwrap();
    let r = run(&["extract", p, "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let plain = read_dh(&r.stdout).unwrap();
    assert!(plain.warnings.iter().any(|w| w.contains("from parallel")));
    assert!(plain.joints[0].d.abs() > 1e7);
    let h = run(&[
        "extract",
        p,
        "--hayati",
        "--angular-tol",
        "0",
        "--linear-tol",
        "0",
        "-f",
        "json",
    ]);
    assert_eq!(h.code, 0, "{}", h.stderr);
    let doc = read_dh(&h.stdout).unwrap();
    assert!(doc.joints[0].beta.is_some());
    assert!(
        doc.joints
            .iter()
            .all(|j| j.d.abs() < 1.0 && j.a.abs() < 1.0)
    );
    // a generous angular tolerance treats the pair as parallel
    let par = run(&["extract", p, "--angular-tol", "1e-8", "-f", "json"]);
    assert_eq!(read_dh(&par.stdout).unwrap().joints[0].relation, "parallel");
    // and Hayati rows cannot be written as toolbox links: a usage error
    assert_eq!(run(&["extract", p, "--hayati", "-f", "python"]).code, 2);
    assert_eq!(run(&["extract", p, "--near-parallel", "90"]).code, 2);
}

#[test]
fn units_are_converted_to_metres() {
    let text = r#"{"dhx": "1", "units": {"length": "mm"}, "axes": [
        {"point": [0, 0, 0], "direction": [0, 0, 1]},
        {"point": [500, 0, 0], "direction": [0, 0, 1]}],
        "tool_point": [800, 0, 0]}"#;
    let (_dir, path) = temp_file("planar.json", text);
    let r = run(&["extract", path.to_str().unwrap(), "-f", "json"]);
    let t = read_dh(&r.stdout).unwrap();
    assert_eq!(t.joints[0].a, 0.5);
    assert!((t.joints[1].a - 0.3).abs() < 1e-15);
}

/// `-o -` is standard output; `-o` replaces only a regular file of its own: a symbolic link,
/// a FIFO, a folder, a read-only file or one with other hard links is refused by name and
/// left as it was.
#[test]
fn outputs_go_to_stdout_on_dash_and_never_over_what_is_not_a_plain_file() {
    let dir = tempfile::tempdir().unwrap();
    let r = crate::harness::dhx()
        .current_dir(dir.path())
        .args(["extract"])
        .arg(crate::harness::root().join(PUMA))
        .args(["-f", "json", "-o", "-"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(0));
    assert!(read_dh(&String::from_utf8_lossy(&r.stdout)).is_ok());
    assert!(!dir.path().join("-").exists(), "no file named -");

    let target = dir.path().join("target.json");
    std::fs::write(&target, "keep").unwrap();
    let link = dir.path().join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let hard = dir.path().join("hard.json");
    std::fs::write(&hard, "keep").unwrap();
    std::fs::hard_link(&hard, dir.path().join("hard2.json")).unwrap();
    let readonly = dir.path().join("readonly.json");
    std::fs::write(&readonly, "keep").unwrap();
    let mut perm = std::fs::metadata(&readonly).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(&readonly, perm).unwrap();
    let fifo = dir.path().join("fifo");
    crate::harness::mkfifo(&fifo);
    for (path, what) in [
        (&link, "a symbolic link"),
        (&hard, "other hard links"),
        (&readonly, "read-only"),
        (&fifo, "not a regular file"),
        (&dir.path().to_path_buf(), "a folder"),
    ] {
        let r = run(&["extract", PUMA, "-f", "json", "-o", path.to_str().unwrap()]);
        assert_eq!(r.code, 1, "{}: {}", path.display(), r.stderr);
        assert!(r.stderr.contains(what), "{}: {}", path.display(), r.stderr);
    }
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    assert!(crate::harness::is_symlink(&link));
    assert_eq!(std::fs::read_to_string(&hard).unwrap(), "keep");
    assert_eq!(std::fs::read_to_string(&readonly).unwrap(), "keep");
    // a plain file of its own is replaced
    let plain = dir.path().join("plain.json");
    std::fs::write(&plain, "old").unwrap();
    let r = run(&["extract", PUMA, "-f", "json", "-o", plain.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(read_dh(&std::fs::read_to_string(&plain).unwrap()).is_ok());
}

/// A panic is an internal error with its own exit code (70) and a message that says so,
/// not an abort (134) and not an exit code of bad input; no output file is left behind.
#[test]
fn a_panic_is_an_internal_error_not_an_abort() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("table.json");
    let r = dhx()
        .env("DHX_TEST_INTERNAL_PANIC", "1")
        .args(["extract", PUMA, "-f", "json", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(70));
    let stderr = String::from_utf8_lossy(&r.stderr);
    assert!(stderr.starts_with("dhx: internal error"), "{stderr}");
    assert!(stderr.contains("please report it"), "{stderr}");
    assert!(std::fs::read_dir(dir.path()).unwrap().next().is_none());
}

/// Shell completions parse in their shell and know every command; the manual page is roff
/// with every command and the exit codes; `--help` names every input kind with an example
/// and lists the exit codes.
#[test]
fn completions_man_page_and_help_cover_every_command() {
    let commands = [
        "extract",
        "chains",
        "axes",
        "batch",
        "check",
        "xacro",
        "completions",
        "man",
    ];
    let bash = run(&["completions", "bash"]);
    assert_eq!(bash.code, 0, "{}", bash.stderr);
    let (_d, script) = temp_file("dhx.bash", &bash.stdout);
    let syntax = std::process::Command::new("bash")
        .arg("-n")
        .arg(&script)
        .output()
        .expect("bash runs");
    assert!(
        syntax.status.success(),
        "{}",
        String::from_utf8_lossy(&syntax.stderr)
    );
    for c in commands {
        assert!(bash.stdout.contains(c), "bash completion without {c}");
    }
    for shell in ["zsh", "fish", "elvish", "powershell"] {
        let r = run(&["completions", shell]);
        assert_eq!(r.code, 0, "{shell}: {}", r.stderr);
        assert!(r.stdout.contains("xacro-arg"), "{shell}: no --xacro-arg");
    }
    assert_eq!(run(&["completions", "tcsh"]).code, 2);
    let man = run(&["man"]);
    assert_eq!(man.code, 0, "{}", man.stderr);
    assert!(man.stdout.contains(".TH dhx 1"), "{}", &man.stdout[..200]);
    for c in commands {
        assert!(man.stdout.contains(c), "the man page without {c}");
    }
    assert!(man.stdout.contains("Exit codes"));
    let help = run(&["--help"]);
    for kind in [
        "URDF",
        "xacro",
        "MJCF",
        "axes JSON",
        "traces CSV",
        "CAD folder",
        "glTF/GLB",
    ] {
        assert!(help.stdout.contains(kind), "--help does not name {kind}");
    }
    for code in [
        "2  bad arguments",
        "3  bad input",
        "4  the table failed",
        "5  dhx batch",
    ] {
        assert!(help.stdout.contains(code), "--help does not list {code:?}");
    }
}

/// Input `-` is standard input, of the kind its start shows (or `--input-kind` says): the
/// same table as from the file, shown as `<stdin>`; an input whose kind cannot be told is a
/// bad argument, and bad input on standard input is named `<stdin>` with its line.
#[test]
fn standard_input_is_read_as_the_file_would_be() {
    let root = crate::harness::root();
    for (file, args) in [
        ("assets/robots/ur5.urdf", vec![]),
        ("assets/axes/puma560.axes.json", vec![]),
        ("assets/traces/puma560_tracker.csv", vec![]),
        ("assets/assemblies/puma560.glb", vec![]),
        ("assets/robots/puma560.urdf", vec!["--input-kind", "urdf"]),
    ] {
        let bytes = std::fs::read(root.join(file)).unwrap();
        let mut all = vec!["extract", "-", "-f", "json"];
        all.extend(args.iter().copied());
        let piped = dhx().args(&all).write_stdin(bytes).output().unwrap();
        assert_eq!(
            piped.status.code(),
            Some(0),
            "{file}: {}",
            String::from_utf8_lossy(&piped.stderr)
        );
        let from_stdin = read_dh(&String::from_utf8_lossy(&piped.stdout)).unwrap();
        assert_eq!(from_stdin.source, "<stdin>");
        let direct = read_dh(&run(&["extract", file, "-f", "json"]).stdout).unwrap();
        assert_eq!(from_stdin.joints.len(), direct.joints.len(), "{file}");
        for (a, b) in from_stdin.joints.iter().zip(&direct.joints) {
            assert_eq!(
                (a.d, a.a, a.theta, a.alpha),
                (b.d, b.a, b.theta, b.alpha),
                "{file}"
            );
        }
    }
    let unknown = dhx()
        .args(["extract", "-"])
        .write_stdin("hello")
        .output()
        .unwrap();
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("--input-kind"));
    let bad = dhx()
        .args(["chains", "-"])
        .write_stdin("<robot name=\"r\" xmlns:xacro=\"x\">\n<link name=\"${q}\"/></robot>")
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(3));
    let said = String::from_utf8_lossy(&bad.stderr);
    assert!(
        said.contains("<stdin>:2:") && said.contains("name 'q' is not defined"),
        "{said}"
    );
    assert!(!said.contains("/tmp"), "{said}");
}

/// `--quiet` keeps warnings off standard error (the document keeps them) and errors on it.
#[test]
fn quiet_silences_warnings_not_errors() {
    let loud = run(&["extract", "assets/robots/ur5.urdf", "-f", "json"]);
    assert!(loud.stderr.contains("dhx: warning:"), "{}", loud.stderr);
    let quiet = run(&["extract", "assets/robots/ur5.urdf", "-f", "json", "--quiet"]);
    assert_eq!(quiet.code, 0);
    assert_eq!(quiet.stderr, "");
    assert_eq!(quiet.stdout, loud.stdout);
    assert!(!read_dh(&quiet.stdout).unwrap().warnings.is_empty());
    let failed = run(&["-q", "extract", "assets/robots/no_such.urdf"]);
    assert_eq!(failed.code, 3);
    assert!(failed.stderr.contains("dhx: error:"), "{}", failed.stderr);
}

/// The forward kinematics of a `--format csv` table, read from the CSV alone: its base and
/// tool rows (position and unit quaternion), its rows by their convention.
fn csv_fk(text: &str, q: &[f64]) -> nalgebra::Matrix4<f64> {
    use nalgebra::{Matrix4, Quaternion, UnitQuaternion, Vector3};
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let num = |r: &csv::StringRecord, name: &str| r[col(name)].parse::<f64>().unwrap();
    let frame = |r: &csv::StringRecord| {
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(
            num(r, "qw"),
            num(r, "qx"),
            num(r, "qy"),
            num(r, "qz"),
        ));
        let mut m = rot.to_homogeneous();
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&Vector3::new(
            num(r, "x"),
            num(r, "y"),
            num(r, "z"),
        ));
        m
    };
    let rx = |t: f64| Matrix4::from_axis_angle(&Vector3::x_axis(), t);
    let ry = |t: f64| Matrix4::from_axis_angle(&Vector3::y_axis(), t);
    let rz = |t: f64| Matrix4::from_axis_angle(&Vector3::z_axis(), t);
    let tr = |x: f64, z: f64| Matrix4::new_translation(&Vector3::new(x, 0.0, z));
    let mut t = Matrix4::identity();
    let mut k = 0;
    for r in reader.records().map(Result::unwrap) {
        match &r[col("type")] {
            "base" | "tool" => t *= frame(&r),
            kind => {
                let (mut theta, mut d) = (num(&r, "theta"), num(&r, "d"));
                let s = num(&r, "sign");
                if kind == "revolute" {
                    theta += s * q[k];
                } else {
                    d += s * q[k];
                }
                k += 1;
                let mut twist = rx(num(&r, "alpha"));
                if !r[col("beta")].is_empty() {
                    twist *= ry(num(&r, "beta"));
                }
                let a = num(&r, "a");
                t *= match &r[col("convention")] {
                    "standard" => rz(theta) * tr(0.0, d) * tr(a, 0.0) * twist,
                    _ => twist * tr(a, 0.0) * rz(theta) * tr(0.0, d),
                };
            }
        }
    }
    t
}

/// `--format csv` alone reproduces the robot: its FK equals the JSON document's at random
/// joint positions, in both conventions and with Hayati rows (arithmetic noise below 1e-12
/// is printed as zero, so "equal" is within 1e-11); limits are carried.
#[test]
fn the_csv_alone_reproduces_the_forward_kinematics() {
    for (input, extra) in [
        ("assets/robots/ur5.urdf", vec!["--convention", "standard"]),
        ("assets/robots/ur5.urdf", vec!["--convention", "modified"]),
        ("assets/robots/iiwa14.urdf", vec![]),
        (
            "assets/robots/tilted.urdf",
            vec!["--convention", "modified"],
        ),
        (PUMA, vec!["--hayati"]),
        (
            "assets/robots/ur5_gripper.urdf",
            vec!["--tip", "finger_left"],
        ),
    ] {
        let mut args = vec!["extract", input, "-f", "csv"];
        args.extend(extra.iter().copied());
        let csv = run(&args);
        assert_eq!(csv.code, 0, "{input}: {}", csv.stderr);
        args[3] = "json";
        let doc = read_dh(&run(&args).stdout).unwrap();
        let table = doc.table().unwrap();
        assert_eq!(
            csv.stdout.lines().next().unwrap(),
            dhx_formats::CSV_COLUMNS.join(",")
        );
        for q in joint_samples(doc.joints.len(), 30, 11) {
            let want = table.fk(&q).to_homogeneous();
            let got = csv_fk(&csv.stdout, &q);
            let d = (want - got).abs().max();
            assert!(
                d < 1e-11,
                "{input} {extra:?}: the CSV's FK differs by {d:e}"
            );
        }
        let mut reader = csv::Reader::from_reader(csv.stdout.as_bytes());
        for (r, j) in reader
            .records()
            .map(Result::unwrap)
            .skip(1)
            .zip(&doc.joints)
        {
            if let Some([lo, hi]) = j.limits {
                assert_eq!(
                    (r[9].parse::<f64>().unwrap(), r[10].parse::<f64>().unwrap()),
                    (lo, hi)
                );
            }
        }
    }
}

/// Rounding noise: the JSON keeps every number and says which tolerances the extraction
/// took as zero; the table prints what is zero within them as zero (a rounded π/2's θ of
/// -1.8e-9 rad); CSV and Python print only arithmetic noise (below 1e-12) as zero and keep
/// the θ, so their FK stays the source's within 1e-9.
#[test]
fn rounding_noise_is_zero_for_people_and_kept_for_programs() {
    let json =
        read_dh(&run(&["extract", "assets/robots/ur5.urdf", "-f", "json", "-q"]).stdout).unwrap();
    let tol = json.tolerance.expect("the document says its tolerances");
    assert!(tol.linear > 0.0 && tol.angular >= 1e-9);
    let lift = &json.joints[1];
    assert!(
        lift.theta != 0.0 && lift.theta.abs() <= tol.angular,
        "{}",
        lift.theta
    );
    let noisy: Vec<f64> = json
        .joints
        .iter()
        .flat_map(|j| [j.theta, j.d, j.a, j.alpha])
        .filter(|v| *v != 0.0 && v.abs() < 1e-12)
        .collect();
    let csv = run(&["extract", "assets/robots/ur5.urdf", "-f", "csv", "-q"]).stdout;
    let python = run(&["extract", "assets/robots/ur5.urdf", "-f", "python", "-q"]).stdout;
    for v in &noisy {
        assert!(
            !csv.contains(&format!("{v:?}")) && !python.contains(&format!("{v:?}")),
            "{v:e} printed"
        );
    }
    assert!(
        csv.contains(&format!("{:?}", lift.theta)),
        "the CSV keeps θ: {csv}"
    );
    assert!(
        !csv.contains("-0.0,") && !csv.contains("e-17") && !csv.contains("e-33"),
        "{csv}"
    );
    let table = run(&["extract", "assets/robots/ur5.urdf", "-q"]).stdout;
    assert!(
        !table.contains("-0.0000 ") && !table.contains("-0.000000 "),
        "{table}"
    );
    let cleaned = json.cleaned();
    assert_eq!(cleaned.joints[1].theta, 0.0);
    assert_eq!(json.denoised().joints[1].theta, lift.theta);
}

/// `--color`: escape codes only when asked (`always`), or on a terminal without NO_COLOR
/// (`auto`, the default: the tests' standard error is no terminal); the words are the same.
#[test]
fn colour_is_used_only_where_it_is_wanted() {
    let plain = run(&["extract", "assets/robots/no_such.urdf"]);
    assert!(!plain.stderr.contains('\u{1b}'), "{:?}", plain.stderr);
    let never = run(&["--color", "never", "extract", "assets/robots/no_such.urdf"]);
    assert_eq!(never.stderr, plain.stderr);
    let always = run(&["extract", "assets/robots/no_such.urdf", "--color", "always"]);
    assert!(always.stderr.contains("\u{1b}["), "{:?}", always.stderr);
    let stripped: String = {
        let mut out = String::new();
        let mut chars = always.stderr.chars();
        while let Some(c) = chars.next() {
            if c == '\u{1b}' {
                for d in chars.by_ref() {
                    if d == 'm' {
                        break;
                    }
                }
            } else {
                out.push(c);
            }
        }
        out
    };
    assert_eq!(stripped, plain.stderr);
    let no_color = dhx()
        .args(["extract", "assets/robots/no_such.urdf", "--color", "auto"])
        .env("NO_COLOR", "1")
        .output()
        .unwrap();
    assert!(!String::from_utf8_lossy(&no_color.stderr).contains('\u{1b}'));
    assert_eq!(run(&["--color", "sometimes", "chains", "x"]).code, 2);
}

/// Ctrl-C between writing an output's temporary and renaming it into place: dhx removes the
/// temporary and exits 130, and the file it was replacing keeps its old text.
#[cfg(unix)]
#[test]
fn an_interrupted_write_leaves_the_old_file_and_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("table.json");
    std::fs::write(&out, "old\n").unwrap();
    let bin = assert_cmd::cargo::cargo_bin("dhx");
    let mut child = std::process::Command::new(bin)
        .current_dir(crate::harness::root())
        .args([
            "extract",
            "assets/robots/puma560.urdf",
            "-f",
            "json",
            "-q",
            "-o",
        ])
        .arg(&out)
        .env("DHX_TEST_PAUSE_BEFORE_RENAME", "20000")
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // wait for the temporary to be written, then interrupt
    let temporary = || {
        std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(Result::ok)
            .any(|e| e.file_name().to_string_lossy().contains("dhx-tmp"))
    };
    let start = std::time::Instant::now();
    while !temporary() {
        assert!(start.elapsed().as_secs() < 60, "no temporary appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(
        err.contains("interrupted (1 temporary files removed)"),
        "{err}"
    );
    assert!(!temporary(), "the temporary was left behind");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old\n");
}

/// Every command's help names the input kinds it takes (a CAD assembly for extract and
/// axes; xacro and MJCF for the description commands).
#[test]
fn each_commands_help_names_its_input_kinds() {
    let every = &[
        "URDF",
        "xacro",
        "MJCF",
        "traces",
        "axes JSON",
        "CAD",
        "glTF",
    ][..];
    let descriptions = &["URDF", "xacro", "MJCF"][..];
    for (cmd, kinds) in [
        ("extract", every),
        ("axes", every),
        ("chains", descriptions),
        ("check", descriptions),
    ] {
        let r = run(&[cmd, "--help"]);
        assert_eq!(r.code, 0, "{cmd}: {}", r.stderr);
        for k in kinds {
            assert!(
                r.stdout.contains(k),
                "dhx {cmd} --help does not name {k}:\n{}",
                r.stdout
            );
        }
    }
}
