//! `dhx batch` on a folder mixing good robots, a changed robot and a broken file.

use crate::harness::{is_symlink, mkfifo, root, run};
use serde_json::Value;

fn copy(name: &str, to: &std::path::Path) {
    std::fs::copy(
        root().join("assets").join(name),
        to.join(std::path::Path::new(name).file_name().unwrap()),
    )
    .unwrap();
}

#[test]
fn batch_finds_changes_explains_them_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(robots.join("arms")).unwrap();
    copy("robots/puma560.urdf", &robots);
    copy("robots/ur5.urdf", &robots.join("arms"));
    copy("axes/kuka_kr5_arc.axes.json", &robots);
    let expect = dir.path().join("expect");
    let (r, e) = (robots.to_str().unwrap(), expect.to_str().unwrap());

    // no expectations yet: every robot is missing one, and nothing is written silently
    let first = run(&["batch", r, "--expect", e]);
    assert_eq!(first.code, 5, "{}", first.stderr);
    assert!(
        first.stdout.contains("3 missing an expectation"),
        "{}",
        first.stdout
    );
    assert!(!expect.exists());
    let update = run(&["batch", r, "--expect", e, "--update-expect"]);
    assert_eq!(update.code, 0, "{}", update.stderr);
    assert!(expect.join("arms/ur5.urdf.dh.json").exists());
    assert_eq!(run(&["batch", r, "--expect", e]).code, 0);

    // a changed robot (the upper arm 0.5 mm longer) and a broken file
    let ur5 = robots.join("arms/ur5.urdf");
    let text = std::fs::read_to_string(&ur5)
        .unwrap()
        .replace("0.0 -0.1197 0.425", "0.0 -0.1197 0.4255");
    std::fs::write(&ur5, text).unwrap();
    std::fs::write(
        robots.join("broken.urdf"),
        "<robot name=\"b\"><link name=\"a\">",
    )
    .unwrap();
    let report = dir.path().join("report.json");
    let junit = dir.path().join("junit.xml");
    let res = run(&[
        "batch",
        r,
        "--expect",
        e,
        "--report",
        report.to_str().unwrap(),
        "--junit",
        junit.to_str().unwrap(),
        "-j",
        "2",
    ]);
    assert_eq!(res.code, 5, "{}", res.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(v["summary"]["total"], 4);
    assert_eq!(v["summary"]["pass"], 2);
    let by_id = |id: &str| {
        v["robots"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["id"] == id)
            .unwrap()
            .clone()
    };
    let changed = by_id("arms/ur5.urdf");
    assert_eq!(changed["status"], "differs");
    assert_eq!(changed["comparison"]["verdict"], "kinematics");
    let diffs = changed["comparison"]["differences"].as_array().unwrap();
    let a2 = diffs
        .iter()
        .find(|d| d["joint"] == "shoulder_lift_joint" && d["parameter"] == "a")
        .unwrap();
    assert!(
        (a2["actual"].as_f64().unwrap() - a2["expected"].as_f64().unwrap() - 0.0005).abs() < 1e-9
    );
    let broken = by_id("broken.urdf");
    assert_eq!(broken["status"], "error");
    assert!(broken["message"].as_str().unwrap().contains("broken.urdf"));
    let xml = std::fs::read_to_string(&junit).unwrap();
    assert!(
        xml.contains("tests=\"4\" failures=\"1\" errors=\"1\""),
        "{xml}"
    );
    assert!(xml.contains("<failure type=\"differs\""));
    assert!(res.stderr.contains("DIFFERS") && res.stderr.contains("arms/ur5.urdf"));

    // another valid choice of X axes: the parameters change, the kinematics do not
    std::fs::remove_file(robots.join("broken.urdf")).unwrap();
    copy("robots/ur5.urdf", &robots.join("arms"));
    let rep = run(&[
        "batch",
        r,
        "--expect",
        e,
        "--x-rule",
        "a-positive",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(rep.code, 5);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let ur = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["id"] == "arms/ur5.urdf")
        .unwrap();
    assert_eq!(ur["status"], "representation", "{ur}");
    assert!(ur["comparison"]["fk_position"].as_f64().unwrap() < 1e-9);

    // shards split the robots between jobs
    let s1 = run(&[
        "batch",
        r,
        "--shard",
        "1/2",
        "--report",
        report.to_str().unwrap(),
    ]);
    let n1 = serde_json::from_str::<Value>(&std::fs::read_to_string(&report).unwrap()).unwrap()["summary"]["total"].as_u64().unwrap();
    let s2 = run(&[
        "batch",
        r,
        "--shard",
        "2/2",
        "--report",
        report.to_str().unwrap(),
    ]);
    let n2 = serde_json::from_str::<Value>(&std::fs::read_to_string(&report).unwrap()).unwrap()["summary"]["total"].as_u64().unwrap();
    assert_eq!((s1.code, s2.code, n1 + n2), (0, 0, 3));
    assert_eq!(run(&["batch", r, "--shard", "3/2"]).code, 2);
    // more shards than robots: the empty shards pass
    assert_eq!(run(&["batch", r, "--shard", "5/5"]).code, 0);

    // a joint that turns the other way is a kinematic difference, even if every number is equal
    let exp = expect.join("puma560.urdf.dh.json");
    let mut doc: Value = serde_json::from_str(&std::fs::read_to_string(&exp).unwrap()).unwrap();
    doc["joints"][2]["sign"] = (-1).into();
    std::fs::write(&exp, serde_json::to_string(&doc).unwrap()).unwrap();
    run(&[
        "batch",
        r,
        "--expect",
        e,
        "--report",
        report.to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let puma = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["id"] == "puma560.urdf")
        .unwrap();
    assert_eq!(puma["status"], "differs", "{puma}");
}

/// The report's entry of robot `id`.
fn entry(report: &Value, id: &str) -> Value {
    report["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == id)
        .unwrap_or_else(|| panic!("{id} in {report}"))
        .clone()
}

/// A dual-arm URDF: two equal 3-axis arms on `base`, their tool frames `left_tool0` and
/// `right_tool0` (the default tip is ambiguous between them).
fn dual_arm() -> String {
    let arm = |p: &str| {
        let j = |name: &str, kind: &str, parent: &str, child: &str, xyz: &str| {
            format!(
                r#"<link name="{p}{child}"/><joint name="{p}{name}" type="{kind}"><parent link="{parent}"/><child link="{p}{child}"/><origin xyz="{xyz}"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
            )
        };
        [
            j("j1", "revolute", "base", "l1", "0 0.2 0.3"),
            j("j2", "revolute", &format!("{p}l1"), "l2", "0 0 0.4"),
            j("j3", "revolute", &format!("{p}l2"), "l3", "0.1 0 0.4"),
            j("t0", "fixed", &format!("{p}l3"), "tool0", "0 0 0.12"),
        ]
        .concat()
    };
    format!(
        r#"<robot name="dual"><link name="base"/>{}{}</robot>"#,
        arm("left_"),
        arm("right_")
    )
}

/// A batch of mixed robots (URDFs, a dual-arm URDF, an axes file, a CAD part folder) runs
/// green with a dhx-batch.toml that pins the one ambiguous chain, and no expectation written
/// by hand; the report says which chain each URDF used and what chose it. `--tip` applies to
/// every URDF, and a typo in the file is an error naming it.
#[test]
fn a_batch_config_pins_chains_without_expectations() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(robots.join("duals")).unwrap();
    copy("robots/ur5_gripper.urdf", &robots);
    copy("robots/puma560.urdf", &robots);
    copy("axes/kuka_kr5_arc.axes.json", &robots);
    let parts = robots.join("puma_parts");
    std::fs::create_dir(&parts).unwrap();
    for e in std::fs::read_dir(root().join("assets/assemblies/puma560")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), parts.join(e.file_name())).unwrap();
    }
    std::fs::write(robots.join("duals/dual.urdf"), dual_arm()).unwrap();
    let report = dir.path().join("r.json");
    let batch = |extra: &[&str]| {
        let mut args = vec![
            "batch",
            robots.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ];
        args.extend(extra);
        let r = run(&args);
        let v: Option<Value> = std::fs::read_to_string(&report)
            .ok()
            .map(|t| serde_json::from_str(&t).unwrap());
        (r, v)
    };
    // without the file the dual arm is ambiguous, and the message says how to pin it
    let (r, _) = batch(&[]);
    assert_eq!(r.code, 5, "{}", r.stderr);
    assert!(r.stderr.contains("dhx-batch.toml"), "{}", r.stderr);

    std::fs::write(
        robots.join("dhx-batch.toml"),
        "[[robots]]\nmatch = \"duals/*.urdf\"\ntip = \"right_tool0\"\n",
    )
    .unwrap();
    let (r, v) = batch(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v = v.unwrap();
    let robot = |id: &str| entry(&v, id);
    assert_eq!(v["summary"]["total"], 5, "{v}");
    let dual = robot("duals/dual.urdf");
    assert_eq!(dual["status"], "pass");
    assert_eq!(dual["chain"]["tip"], "right_tool0");
    // end by end: the file gave the tip, dhx's rule the base
    assert_eq!(
        dual["chain"]["from"],
        "base: default, tip: dhx-batch.toml robots[0]"
    );
    let gripper = robot("ur5_gripper.urdf");
    assert_eq!(gripper["chain"]["tip"], "tool0");
    assert_eq!(gripper["chain"]["from"], "default");
    // not URDFs: no chain to choose
    assert!(robot("kuka_kr5_arc.axes.json")["chain"].is_null());
    assert_eq!(robot("puma_parts")["status"], "pass");

    // --base for every URDF keeps the file's tip (the URDFs without a link `base` fail)
    let (_, v) = batch(&["--base", "base"]);
    let v = v.unwrap();
    let dual = entry(&v, "duals/dual.urdf");
    assert_eq!(dual["status"], "pass", "{dual}");
    assert_eq!(
        dual["chain"]["from"], "base: option, tip: dhx-batch.toml robots[0]",
        "{dual}"
    );
    // --tip for every URDF, before the file
    let (r, v) = batch(&["--tip", "base"]);
    assert_ne!(r.code, 0);
    let v = v.unwrap();
    let dual = entry(&v, "duals/dual.urdf");
    assert!(
        dual["message"]
            .as_str()
            .unwrap()
            .contains("no revolute or prismatic joint"),
        "{dual}"
    );

    // an entry that matches nothing, and a file in a subfolder, are warnings
    std::fs::write(
        robots.join("dhx-batch.toml"),
        "[[robots]]\nmatch = \"duals/*.urdf\"\ntip = \"right_tool0\"\n[[robots]]\nmatch = \"dulas/*.urdf\"\ntip = \"x\"\n",
    )
    .unwrap();
    std::fs::write(
        robots.join("duals/dhx-batch.toml"),
        "tip = \"left_tool0\"\n",
    )
    .unwrap();
    let (r, _) = batch(&[]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("robots[1] (match = \"dulas/*.urdf\") matches no robot"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains("duals/dhx-batch.toml is not read"),
        "{}",
        r.stderr
    );
    std::fs::remove_file(robots.join("duals/dhx-batch.toml")).unwrap();

    std::fs::write(robots.join("dhx-batch.toml"), "tipp = \"tool0\"\n").unwrap();
    let (r, _) = batch(&[]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr.contains("dhx-batch.toml") && r.stderr.contains("tipp"),
        "{}",
        r.stderr
    );
}

/// Off a terminal (a CI log) a batch prints one line per robot that did not pass, in the
/// robots' order whatever order the workers finished in, and ends with the count of each
/// verdict; `--verbose` lists the passes too.
#[test]
fn a_batch_log_is_one_line_per_failure_in_a_stable_order() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["puma560", "ur5", "scara", "iiwa14", "tilted"] {
        std::fs::copy(
            crate::harness::root().join(format!("assets/robots/{name}.urdf")),
            dir.path().join(format!("{name}.urdf")),
        )
        .unwrap();
    }
    std::fs::write(dir.path().join("broken.urdf"), "<robot name=\"b\"><link").unwrap();
    let expect = dir.path().join("expect");
    let d = dir.path().to_str().unwrap();
    let e = expect.to_str().unwrap();
    // expectations for two robots only; the other three are only missing theirs
    let some = tempfile::tempdir().unwrap();
    for name in ["puma560", "ur5"] {
        std::fs::copy(
            dir.path().join(format!("{name}.urdf")),
            some.path().join(format!("{name}.urdf")),
        )
        .unwrap();
    }
    let r = run(&[
        "batch",
        some.path().to_str().unwrap(),
        "--expect",
        e,
        "--update-expect",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let strip_times = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| {
                l.split(" (").next().unwrap_or(l).to_string() + l.split(" ms)").nth(1).unwrap_or("")
            })
            .collect()
    };
    let first = run(&["batch", d, "--expect", e, "-j", "2"]);
    assert_eq!(first.code, 5, "{}", first.stderr);
    let lines: Vec<&str> = first
        .stderr
        .lines()
        .filter(|l| !l.starts_with("dhx: error"))
        .collect();
    assert_eq!(
        lines
            .iter()
            .map(|l| l.split_whitespace().take(2).collect::<Vec<_>>().join(" "))
            .collect::<Vec<_>>(),
        [
            "ERROR broken.urdf",
            "MISSING iiwa14.urdf",
            "MISSING scara.urdf",
            "MISSING tilted.urdf"
        ],
        "{}",
        first.stderr
    );
    assert!(
        first.stderr.contains(
            "dhx: error: 4 of 6 robots did not pass: 1 errors, 3 only missing an expectation"
        ),
        "{}",
        first.stderr
    );
    assert!(
        first.stdout.contains("6 robots") && first.stdout.contains("2 pass"),
        "{}",
        first.stdout
    );
    for _ in 0..3 {
        let again = run(&["batch", d, "--expect", e, "-j", "2"]);
        assert_eq!(strip_times(&again.stderr), strip_times(&first.stderr));
    }
    let verbose = run(&["batch", d, "--expect", e, "--verbose"]);
    let words: Vec<&str> = verbose
        .stderr
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert_eq!(
        words.iter().filter(|w| **w == "pass").count(),
        2,
        "{}",
        verbose.stderr
    );
    assert_eq!(verbose.stderr.lines().count(), 7, "{}", verbose.stderr);
}

/// An expectation that is not a usable table (wrong units, a base that is not a rigid
/// motion, an unknown relation, a damaged key the comparison does not read) is an error
/// naming the file and the key, never a pass; a different, valid axis relation with the same
/// numbers is a difference of representation.
#[test]
fn damaged_expectations_are_errors_and_relations_are_compared() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(&robots).unwrap();
    copy("robots/puma560.urdf", &robots);
    let expect = dir.path().join("expect");
    let (r, e) = (robots.to_str().unwrap(), expect.to_str().unwrap());
    assert_eq!(run(&["batch", r, "--expect", e, "--update-expect"]).code, 0);
    let exp = expect.join("puma560.urdf.dh.json");
    let written = std::fs::read_to_string(&exp).unwrap();
    let report = dir.path().join("report.json");
    // the robot's entry in the report of a batch that did not pass
    let judged = || -> Value {
        let res = run(&[
            "batch",
            r,
            "--expect",
            e,
            "--report",
            report.to_str().unwrap(),
        ]);
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        let one = entry(&v, "puma560.urdf");
        assert_eq!(res.code, 5, "{one}");
        one
    };
    let outcome = |doc: &Value| -> Value {
        std::fs::write(&exp, serde_json::to_string(doc).unwrap()).unwrap();
        judged()
    };
    let original: Value = serde_json::from_str(&written).unwrap();
    type Damage = fn(&mut Value);
    let damages: [(&str, Damage); 5] = [
        ("units", |d| d["units"]["length"] = "mm".into()),
        ("base", |d| d["base"][0][0] = 2.0.into()),
        ("tool", |d| d["tool"][3][3] = 7.0.into()),
        ("relation", |d| d["joints"][1]["relation"] = "bogus".into()),
        ("verification", |d| d["verification"] = "bogus".into()),
    ];
    for (key, damage) in damages {
        let mut doc = original.clone();
        damage(&mut doc);
        let one = outcome(&doc);
        let message = one["message"].as_str().unwrap();
        assert_eq!(one["status"], "error", "{key}: {one}");
        assert!(
            message.contains("puma560.urdf.dh.json") && message.to_lowercase().contains(key),
            "{key}: {message}"
        );
    }
    // a valid relation other than the extraction's: the same robot, another description
    let mut doc = original.clone();
    let was = doc["joints"][1]["relation"].as_str().unwrap().to_string();
    let other = if was == "skew" { "parallel" } else { "skew" };
    doc["joints"][1]["relation"] = other.into();
    let one = outcome(&doc);
    assert_eq!(one["status"], "representation", "{one}");
    let diffs = one["comparison"]["differences"].as_array().unwrap();
    assert!(
        diffs
            .iter()
            .any(|d| d["parameter"] == "relation" && d["expected"] == other && d["actual"] == was),
        "{one}"
    );
    // a FIFO where the table should be: refused unread (a blocking open waited for ever)
    std::fs::remove_file(&exp).unwrap();
    mkfifo(&exp);
    let one = judged();
    assert_eq!(one["status"], "error", "{one}");
    let message = one["message"].as_str().unwrap();
    assert!(
        message.contains("puma560.urdf.dh.json") && message.contains("not a regular file"),
        "{message}"
    );
    // and the file as written passes again
    std::fs::remove_file(&exp).unwrap();
    std::fs::write(&exp, &written).unwrap();
    assert_eq!(run(&["batch", r, "--expect", e]).code, 0);
}

/// A robots folder with a link back to itself, FIFOs named as robots and a link to
/// `/dev/zero`: discovery reads only regular files (a FIFO blocked it, `/dev/zero` was read
/// until memory ran out) and searches each real folder once (the link multiplied the robots
/// without end); a FIFO named as a glTF assembly is that robot's error, unopened.
#[test]
fn hostile_entries_in_a_robots_folder_neither_hang_nor_multiply() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(&robots).unwrap();
    copy("robots/puma560.urdf", &robots);
    std::os::unix::fs::symlink(".", robots.join("self")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", robots.join("zero.csv")).unwrap();
    for fifo in [
        "traces.csv",
        "model.xml",
        "arm.xacro",
        "axes.json",
        "parts.glb",
    ] {
        mkfifo(&robots.join(fifo));
    }
    let report = dir.path().join("report.json");
    let res = run(&[
        "batch",
        robots.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let ids: Vec<&str> = v["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["parts.glb", "puma560.urdf"], "{}", res.stderr);
    let glb = entry(&v, "parts.glb");
    assert_eq!(glb["status"], "error");
    let message = glb["message"].as_str().unwrap();
    assert!(
        message.contains("parts.glb") && message.contains("not a regular file"),
        "{message}"
    );
    assert_eq!(res.code, 5, "{}", res.stderr);
}

/// `--update-expect` replaces only a plain expected file: a FIFO or a symbolic link in its
/// place is that robot's error and stays as it was (the renamed temporary replaced the link
/// itself and removed the FIFO, reported as "written (it was missing)").
#[test]
fn update_expect_replaces_only_plain_files() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(&robots).unwrap();
    copy("robots/puma560.urdf", &robots);
    copy("robots/ur5.urdf", &robots);
    let expect = dir.path().join("expect");
    std::fs::create_dir_all(&expect).unwrap();
    let elsewhere = dir.path().join("elsewhere.json");
    std::fs::write(&elsewhere, "not a table").unwrap();
    let link = expect.join("puma560.urdf.dh.json");
    std::os::unix::fs::symlink(&elsewhere, &link).unwrap();
    let fifo = expect.join("ur5.urdf.dh.json");
    mkfifo(&fifo);
    let report = dir.path().join("report.json");
    let (r, e) = (robots.to_str().unwrap(), expect.to_str().unwrap());
    let res = run(&[
        "batch",
        r,
        "--expect",
        e,
        "--update-expect",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(res.code, 5, "{}", res.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    for (id, what) in [
        ("puma560.urdf", "a symbolic link"),
        ("ur5.urdf", "not a regular file"),
    ] {
        let one = entry(&v, id);
        let message = one["message"].as_str().unwrap();
        assert_eq!(one["status"], "error", "{one}");
        assert!(message.contains(what) && message.contains(id), "{message}");
    }
    assert!(is_symlink(&link));
    assert_eq!(std::fs::read_to_string(&elsewhere).unwrap(), "not a table");
    use std::os::unix::fs::FileTypeExt;
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
}

/// A robot file named with a line break and a terminal escape: its log line shows the name
/// quoted and escaped, on one line, and sends the terminal nothing.
#[test]
fn a_file_name_cannot_break_or_drive_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir_all(&robots).unwrap();
    let name = "arm\nPASS fake\u{1b}[2J.urdf";
    std::fs::copy(root().join("assets/robots/puma560.urdf"), robots.join(name)).unwrap();
    // no expectation: the robot is listed as missing one
    let expect = dir.path().join("expect");
    let (r, e) = (robots.to_str().unwrap(), expect.to_str().unwrap());
    let res = run(&["batch", r, "--expect", e]);
    assert_eq!(res.code, 5, "{}", res.stderr);
    let all = format!("{}{}", res.stdout, res.stderr);
    assert!(!all.contains('\u{1b}'), "{all:?}");
    assert!(!all.lines().any(|l| l.starts_with("PASS fake")), "{all}");
    assert!(all.contains(&format!("{name:?}")), "{all}");
}
