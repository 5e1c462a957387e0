//! Expanding xacro descriptions: the bundled UR5 package, and, where the conformance venv is
//! installed (`.ci/run` makes `target/ci-venv`), the largest descriptions of its set (the
//! dual Panda of rtb-data's qut_frankie_description, 784 lines expanded, and the WidowX 250 s
//! of its trossen_descriptions). `cargo bench -p dhx-xacro`; figures in docs/PERFORMANCE.md.

use criterion::{Criterion, criterion_group, criterion_main};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn rtb_data() -> Option<PathBuf> {
    let lib = root().join("target/ci-venv/lib");
    std::fs::read_dir(lib).ok()?.flatten().find_map(|e| {
        let d = e.path().join("site-packages/rtbdata/xacro");
        d.is_dir().then_some(d)
    })
}

fn bench(c: &mut Criterion) {
    let mut cases: Vec<(String, PathBuf, Vec<PathBuf>)> = vec![(
        "ur5 (bundled package)".into(),
        root().join("assets/robots/ur5_description/urdf/ur5.urdf.xacro"),
        Vec::new(),
    )];
    if let Some(x) = rtb_data() {
        cases.push((
            "dual_panda_example (rtb-data)".into(),
            x.join("qut_frankie_description/robots/dual_panda_example.urdf.xacro"),
            vec![x.clone()],
        ));
        cases.push((
            "wx250s (rtb-data)".into(),
            x.join("trossen_descriptions/urdf/wx250s.urdf.xacro"),
            vec![x.clone()],
        ));
    }
    let mut g = c.benchmark_group("xacro expansion");
    for (name, path, packages) in cases {
        let text = std::fs::read_to_string(&path).expect("the xacro file");
        // as the command does it: files read from disk, confined, each time
        assert!(
            dhx_xacro::expand(&text, &path, &[], &packages).is_ok(),
            "{name}"
        );
        g.bench_function(name, |b| {
            b.iter(|| dhx_xacro::expand(&text, &path, &[], &packages).expect("expands"));
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
