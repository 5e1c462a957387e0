//! The same input gives the same bytes: run twice, and on one worker thread or two. The CAD
//! and mesh-check paths group features in parallel; no order of a hash map or of threads may
//! reach what they print.

use crate::harness::{dhx, root};

/// stdout of `dhx args` with `threads` rayon workers.
fn output(args: &[&str], threads: &str) -> (i32, Vec<u8>) {
    let out = dhx()
        .env("RAYON_NUM_THREADS", threads)
        .args(args)
        .output()
        .expect("dhx runs");
    (out.status.code().unwrap_or(-1), out.stdout)
}

#[test]
fn cad_and_check_outputs_are_the_same_bytes_on_one_thread_or_two() {
    let cases: [&[&str]; 5] = [
        &["extract", "assets/assemblies/puma560", "-f", "json"],
        &[
            "extract",
            "assets/assemblies/kuka_kr5_arc.glb",
            "-f",
            "json",
        ],
        &["axes", "assets/assemblies/puma560"],
        &[
            "check",
            "assets/check/mated_arm/mated_arm.urdf",
            "-f",
            "json",
        ],
        &[
            "check",
            "assets/check/mated_arm/mated_arm_j2_moved_2mm.urdf",
            "-f",
            "json",
        ],
    ];
    for args in cases {
        let (code, first) = output(args, "1");
        assert!(code == 0 || code == 4, "{args:?}: exit {code}");
        assert!(!first.is_empty(), "{args:?}: no output");
        for threads in ["2", "2", "1"] {
            let (again_code, again) = output(args, threads);
            assert_eq!(again_code, code, "{args:?} on {threads} threads");
            assert!(again == first, "{args:?}: other bytes on {threads} threads");
        }
    }
}

/// `dhx batch` reports with `-j 1` and `-j 2` are the same but for their timings.
#[test]
fn batch_reports_are_the_same_with_one_job_or_two() {
    let dir = tempfile::tempdir().unwrap();
    let robots = dir.path().join("robots");
    std::fs::create_dir(&robots).unwrap();
    for name in [
        "puma560",
        "ur5",
        "kuka_kr5_arc",
        "scara",
        "iiwa14",
        "tilted",
    ] {
        std::fs::copy(
            root().join(format!("assets/robots/{name}.urdf")),
            robots.join(format!("{name}.urdf")),
        )
        .unwrap();
    }
    let report = |jobs: &str| {
        let path = dir.path().join(format!("report-{jobs}.json"));
        let out = dhx()
            .args(["batch", robots.to_str().unwrap(), "-j", jobs, "--report"])
            .arg(&path)
            .output()
            .expect("dhx runs");
        assert!(out.status.code().is_some(), "{out:?}");
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        strip_times(&mut v);
        v
    };
    let one = report("1");
    assert_eq!(one, report("2"));
    assert_eq!(one, report("2"));
}

/// Removes the wall-clock fields, which differ between any two runs.
fn strip_times(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(map) => {
            map.retain(|k, _| k != "seconds" && k != "milliseconds");
            map.values_mut().for_each(strip_times);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(strip_times),
        _ => {}
    }
}
