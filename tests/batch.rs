//! `dhx batch` on a folder mixing good robots, a changed robot and a broken file.

use crate::harness::{root, run};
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
