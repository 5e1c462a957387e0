//! Traces speed: a laser tracker's CSV of 100,000 rows read and fitted, in process (the
//! whole-process figures for 10 million rows, beside numpy's reading of the same file, are
//! in docs/PERFORMANCE.md).
//!
//! ```text
//! cargo bench -p dhx-measure --bench traces
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use dhx_extract::{DhTable, Pose};
use dhx_measure::{MeasureConfig, Simulation, axes_from_traces, read_traces, simulate, to_csv};
use nalgebra::{Point3, Vector3};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // the PUMA 560's published table, seen from a tracker 2 m away
    let table = DhTable {
        base: Pose::translation(2.1, -0.4, -0.8) * Pose::rotation(Vector3::new(0.0, 0.0, 0.5)),
        ..dhx_testkit::puma560(0.05)
    };
    let sim = Simulation {
        span: 70f64.to_radians(),
        count: 16_666,
        noise: 20e-6,
        outliers: 0.03,
        outlier_size: 5e-3,
        target: Point3::new(0.05, -0.03, 0.1),
        seed: 7,
    };
    let csv = to_csv(&simulate(&table, &sim));
    let traces = read_traces(&csv, None).unwrap();
    let cfg = MeasureConfig::default();
    let mut g = c.benchmark_group("traces_100k");
    g.sample_size(20);
    g.bench_function("read", |b| b.iter(|| read_traces(black_box(&csv), None)));
    g.bench_function("fit", |b| {
        b.iter(|| axes_from_traces(black_box(&traces), &cfg))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
