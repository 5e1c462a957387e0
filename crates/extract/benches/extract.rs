//! Extraction speed for 6- and 7-axis robots (figures in docs/PERFORMANCE.md).
//!
//! ```text
//! cargo bench -p dhx-extract --bench extract
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use dhx_extract::{Config, Convention, DhTable, JointKind, Pose, RobotAxes, extract};
use std::f64::consts::FRAC_PI_2;
use std::hint::black_box;

fn table(rows: &[(f64, f64, f64)]) -> RobotAxes {
    let rows: Vec<_> = rows
        .iter()
        .map(|&(d, a, al)| (JointKind::Revolute, 0.0, d, a, al))
        .collect();
    DhTable {
        tool: Pose::translation(0.0, 0.0, 0.1),
        ..DhTable::standard(&rows)
    }
    .axes()
}

fn bench(c: &mut Criterion) {
    // PUMA 560 (published, Corke) and a 7-axis arm shaped like the KUKA LBR iiwa 14.
    let puma = table(&[
        (0.67183, 0.0, FRAC_PI_2),
        (0.0, 0.4318, 0.0),
        (0.15005, 0.0203, -FRAC_PI_2),
        (0.4318, 0.0, FRAC_PI_2),
        (0.0, 0.0, -FRAC_PI_2),
        (0.0, 0.0, 0.0),
    ]);
    let iiwa = table(&[
        (0.36, 0.0, -FRAC_PI_2),
        (0.0, 0.0, FRAC_PI_2),
        (0.42, 0.0, FRAC_PI_2),
        (0.0, 0.0, -FRAC_PI_2),
        (0.4, 0.0, -FRAC_PI_2),
        (0.0, 0.0, FRAC_PI_2),
        (0.126, 0.0, 0.0),
    ]);
    let cfg = Config::default();
    let modified = Config {
        convention: Convention::Modified,
        ..cfg
    };
    let one_sample = Config {
        verify_samples: 1,
        ..cfg
    };
    let mut g = c.benchmark_group("extract");
    g.bench_function("6-axis standard, verified (8 poses)", |b| {
        b.iter(|| extract(black_box(&puma), black_box(&cfg)).unwrap())
    });
    g.bench_function("6-axis modified, verified (8 poses)", |b| {
        b.iter(|| extract(black_box(&puma), black_box(&modified)).unwrap())
    });
    g.bench_function("6-axis standard, verified (1 pose)", |b| {
        b.iter(|| extract(black_box(&puma), black_box(&one_sample)).unwrap())
    });
    g.bench_function("7-axis standard, verified (8 poses)", |b| {
        b.iter(|| extract(black_box(&iiwa), black_box(&cfg)).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
