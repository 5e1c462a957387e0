//! 1,000 URDFs of 6 and 7 axes extracted, verified against their URDF chains, compared with
//! their expectations and reported, with 1 and 2 worker threads (docs/PERFORMANCE.md).
//!
//! ```text
//! cargo bench -p dhx-batch --bench batch
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use dhx_batch::{BatchOptions, BatchReport, Tolerances, discover, run_batch};
use dhx_extract::Config;
use std::path::PathBuf;

fn bench(c: &mut Criterion) {
    let assets = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/robots");
    let sources: Vec<String> = ["puma560", "kuka_kr5_arc", "ur5", "iiwa14"]
        .iter()
        .map(|n| std::fs::read_to_string(assets.join(format!("{n}.urdf"))).expect("asset"))
        .collect();
    let dir = tempfile::tempdir().expect("a temporary folder");
    for i in 0..1000 {
        let sub = dir.path().join(format!("line{}", i % 10));
        std::fs::create_dir_all(&sub).expect("folder");
        std::fs::write(
            sub.join(format!("robot{i:04}.urdf")),
            &sources[i % sources.len()],
        )
        .expect("write");
    }
    let expect = dir.path().join("expect");
    let robots = discover(&[dir.path().to_path_buf()]);
    assert_eq!(robots.len(), 1000);
    let opts = |jobs| BatchOptions {
        config: Config::default(),
        expect: Some(expect.clone()),
        update_expect: false,
        tolerances: Tolerances {
            length: 1e-9,
            angle: 1e-9,
        },
        jobs,
        written_angles: false,
        base: None,
        tip: None,
        configs: Vec::new(),
        xacro_args: Vec::new(),
        package_path: Vec::new(),
    };
    // write the expectations once
    let first = BatchOptions {
        update_expect: true,
        ..opts(2)
    };
    run_batch(&robots, &first, &|_| {}).expect("threads");
    let mut g = c.benchmark_group("batch of 1000 URDFs (6-7 axes)");
    g.sample_size(10);
    for jobs in [1, 2] {
        let o = opts(jobs);
        g.bench_function(format!("-j {jobs}"), |b| {
            b.iter(|| {
                let results = run_batch(&robots, &o, &|_| {}).expect("threads");
                let report = BatchReport::new(results, 0.0);
                assert!(!report.failed());
                (report.to_json().len(), report.to_junit().len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
