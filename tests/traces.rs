//! Measured traces through the command: the bundled tracker export of a PUMA 560 whose
//! geometry departs from its published table by known amounts
//! (`crates/measure/examples/make_traces.rs`).

use crate::harness::{run, temp_file};
use dhx_formats::{read_axes, read_dh};

const TRACES: &str = "assets/traces/puma560_tracker.csv";
const NOMINAL: &str = "assets/traces/puma560_nominal.json";

#[test]
fn the_tracker_export_gives_a_verified_table_with_its_fits() {
    let r = run(&["extract", TRACES, "-f", "json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    let m = doc.measurement.unwrap();
    assert_eq!(m.len(), 6);
    assert!(m.iter().all(|j| j.sigma_direction < 1e-3 && j.rms < 5e-5));
    let rejected: usize = m.iter().map(|j| j.rejected_lines.len()).sum();
    assert!(rejected >= 3, "the export has bad shots");
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("rejected as outliers (file lines"))
    );
    // joints 2 and 3 of a real PUMA are not quite parallel: the warning says so
    assert!(
        doc.warnings
            .iter()
            .any(|w| w.contains("J2 and J3") && w.contains("from parallel"))
    );
}

/// With Hayati's row for the nearly parallel pair, the deviations from the nominal table are
/// the "as built" errors the export was made with (a2 +0.3 mm, d3 -0.2 mm, a4 +0.1 mm,
/// alpha3 +0.0009 rad), to within the measurement's noise.
#[test]
fn deviations_from_nominal_are_the_built_in_errors() {
    let r = run(&[
        "extract",
        TRACES,
        "--hayati",
        "--nominal",
        NOMINAL,
        "-f",
        "json",
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_dh(&r.stdout).unwrap();
    let n = doc.nominal.unwrap();
    let dev = |i: usize| &n.deviations[i];
    assert!((dev(1).a - 0.0003).abs() < 0.1e-3, "a2 {}", dev(1).a);
    assert!((dev(2).d + 0.0002).abs() < 0.1e-3, "d3 {}", dev(2).d);
    assert!((dev(3).a - 0.0001).abs() < 0.1e-3, "a4 {}", dev(3).a);
    assert!(
        (dev(2).alpha - 0.0009).abs() < 0.0003,
        "alpha3 {}",
        dev(2).alpha
    );
    assert!(
        n.position_max > 1e-4 && n.position_max < 5e-3,
        "{}",
        n.position_max
    );
    let table = run(&[
        "extract",
        TRACES,
        "--hayati",
        "--nominal",
        NOMINAL,
        "--length-unit",
        "mm",
    ]);
    assert!(
        table.stdout.contains("against the nominal table"),
        "{}",
        table.stdout
    );
}

#[test]
fn dhx_axes_writes_the_fitted_axes() {
    let r = run(&["axes", TRACES]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc = read_axes(&r.stdout, None).unwrap();
    assert_eq!(doc.axes.axes.len(), 6);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert!(v["axes"][0]["radius"].as_f64().unwrap() > 0.5);
    assert!(v["axes"][0]["fit_rms"].as_f64().unwrap() < 5e-5);
    // the axes file gives the same table as the traces
    let (_d, path) = temp_file("axes.json", &r.stdout);
    let a = read_dh(&run(&["extract", path.to_str().unwrap(), "-f", "json"]).stdout).unwrap();
    let b = read_dh(&run(&["extract", TRACES, "-f", "json"]).stdout).unwrap();
    for (x, y) in a.joints.iter().zip(&b.joints) {
        assert!((x.a - y.a).abs() < 1e-12 && (x.alpha - y.alpha).abs() < 1e-12);
    }
    let urdf = run(&["axes", "assets/robots/puma560.urdf"]);
    assert_eq!(read_axes(&urdf.stdout, None).unwrap().axes.axes.len(), 6);
}

#[test]
fn bad_traces_name_the_joint_or_the_line() {
    let (_d, p) = temp_file(
        "t.csv",
        "joint,x,y,z\n1,0.5,0,0\n1,0,0.5,0\n1,-0.5,0,0\n2,1,0,0\n",
    );
    let r = run(&["extract", p.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(
        r.stderr.contains("t.csv") && r.stderr.contains("\"J2\"") && r.stderr.contains("too few"),
        "{}",
        r.stderr
    );
    let (_d, p) = temp_file("t.csv", "joint,x,y,z\n1,0.5,0,0\n1,0,zz,0\n");
    let r = run(&["extract", p.to_str().unwrap()]);
    assert_eq!(r.code, 3);
    assert!(r.stderr.contains("line 3"), "{}", r.stderr);
    let (_d, p) = temp_file("t.csv", "joint,x,y,z\n1,0.5,0,0\n1,0,0.5,0\n1,-0.5,0,0\n");
    let r = run(&["extract", p.to_str().unwrap(), "--prismatic", "J7"]);
    assert_eq!(r.code, 3);
    assert!(r.stderr.contains("J7"));
    // a nominal that is not a DH table
    let r = run(&[
        "extract",
        TRACES,
        "--nominal",
        "assets/traces/../axes/ur5.axes.json",
    ]);
    assert_eq!(r.code, 3, "{}", r.stderr);
}

/// A nominal table with a length no robot has (1e308 m, which overflowed the comparison's
/// poses to NaN and printed "RMS NaN m" with exit 0) is bad input naming the file, joint
/// and parameter.
#[test]
fn a_nominal_table_beyond_any_robot_is_refused_by_name() {
    let text = std::fs::read_to_string(crate::harness::root().join(NOMINAL)).unwrap();
    let mut doc: serde_json::Value = serde_json::from_str(&text).unwrap();
    doc["joints"][1]["d"] = serde_json::json!(1e308);
    let (_dir, path) = temp_file("nominal.json", &doc.to_string());
    let r = run(&["extract", TRACES, "--nominal", path.to_str().unwrap()]);
    assert_eq!(r.code, 3, "{}", r.stderr);
    assert!(
        r.stderr.contains("nominal.json")
            && r.stderr.contains("d of joint")
            && r.stderr.contains("check the units"),
        "{}",
        r.stderr
    );
    assert!(!r.stdout.contains("NaN"));
}

/// `--samples` is bounded (a typo of 1e8 ran for 100 s): beyond a million it is a bad
/// argument, as is 0.
#[test]
fn samples_are_bounded() {
    for n in ["100000000", "0", "1e3"] {
        let r = run(&["extract", TRACES, "--samples", n]);
        assert_eq!(r.code, 2, "{n}: {}", r.stderr);
        assert!(r.stderr.contains("1 to 1000000"), "{}", r.stderr);
    }
    assert_eq!(run(&["extract", TRACES, "--samples", "50"]).code, 0);
}
