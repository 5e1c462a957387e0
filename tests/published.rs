//! The bundled robots give their published DH tables (`assets/published-dh.json`, with the
//! source of every table), up to dhx's documented choices, and move exactly as those tables.

use crate::harness::{joint_samples, root, run};
use dhx_extract::{Convention, DhRow, DhTable, JointKind, Pose};
use serde_json::Value;
use std::f64::consts::PI;

fn published(name: &str) -> DhTable {
    let text = std::fs::read_to_string(root().join("assets/published-dh.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let robot = doc["robots"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["name"] == name)
        .unwrap();
    let rows = robot["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| {
            let v = |k: &str| j[k].as_f64().unwrap();
            DhRow::new(
                "",
                JointKind::Revolute,
                v("theta"),
                v("d"),
                v("a"),
                v("alpha"),
            )
        })
        .collect();
    DhTable {
        convention: Convention::Standard,
        base: Pose::identity(),
        tool: Pose::identity(),
        rows,
    }
}

fn extracted(name: &str, extra: &[&str]) -> DhTable {
    let path = format!("assets/axes/{name}.axes.json");
    let mut args = vec!["extract", path.as_str(), "--format", "json"];
    args.extend_from_slice(extra);
    let r = run(&args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    dhx_formats::read_dh(&r.stdout).unwrap().table().unwrap()
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

/// Every parameter equal to the published one, except `alpha` of the tool row, where dhx's
/// rule keeps Z(n+1) parallel to Z(n) and moves any flip into `tool` (docs/conventions.md).
fn check_published(name: &str, tool_alpha: f64) {
    let want = published(name);
    let got = extracted(name, &[]);
    assert_eq!(got.rows.len(), want.rows.len());
    let n = want.rows.len();
    for (i, (w, g)) in want.rows.iter().zip(&got.rows).enumerate() {
        assert!(
            wrap(w.theta - g.theta).abs() < 1e-12,
            "{name} row {} theta",
            i + 1
        );
        assert!(
            (w.d - g.d).abs() < 1e-12,
            "{name} row {} d: {} vs {}",
            i + 1,
            w.d,
            g.d
        );
        assert!(
            (w.a - g.a).abs() < 1e-12,
            "{name} row {} a: {} vs {}",
            i + 1,
            w.a,
            g.a
        );
        let alpha = if i == n - 1 { tool_alpha } else { w.alpha };
        assert!(
            wrap(alpha - g.alpha).abs() < 1e-12,
            "{name} row {} alpha",
            i + 1
        );
    }
    // base is the world frame (axis 1 is world Z through the origin, as in the paper)
    assert!((got.base.to_homogeneous() - Pose::identity().to_homogeneous()).norm() < 1e-12);
    // and the kinematics are the published ones, in both conventions
    let modified = extracted(name, &["--convention", "modified"]);
    for q in joint_samples(n, 32, 7) {
        for table in [&got, &modified] {
            let (a, b) = (want.fk(&q), table.fk(&q));
            assert!(
                (a.to_homogeneous() - b.to_homogeneous()).norm() < 1e-12,
                "{name} at {q:?}"
            );
        }
    }
}

#[test]
fn puma560_gives_its_published_table() {
    check_published("puma560", 0.0);
}

#[test]
fn kr5_gives_its_published_table_with_the_tool_flip_in_tool() {
    check_published("kuka_kr5_arc", 0.0);
    let got = extracted("kuka_kr5_arc", &[]);
    // published alpha6 = pi: the tool frame is Rx(pi) of dhx's frame 7
    let rx_pi = Pose::rotation(nalgebra::Vector3::x() * PI);
    assert!((got.tool.to_homogeneous() - rx_pi.to_homogeneous()).norm() < 1e-12);
}

#[test]
fn ur5_gives_its_published_table_with_negative_a() {
    check_published("ur5", 0.0);
}

#[test]
fn a_positive_rule_gives_nonnegative_link_lengths() {
    let got = extracted("ur5", &["--x-rule", "a-positive"]);
    assert!(got.rows.iter().all(|r| r.a >= 0.0));
    let want = published("ur5");
    for q in joint_samples(6, 16, 3) {
        assert!((want.fk(&q).to_homogeneous() - got.fk(&q).to_homogeneous()).norm() < 1e-12);
    }
}
