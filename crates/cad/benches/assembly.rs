//! CAD axes of a large assembly: a PUMA 560 fixture tessellated to about 1,000,000 triangles
//! (docs/PERFORMANCE.md).
//!
//! ```text
//! cargo bench -p dhx-cad --bench assembly
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use dhx_cad::fixture::{FixtureSpec, robot_parts, to_stl};
use dhx_cad::{AssemblyConfig, axes_from_assembly, load_folder};
use dhx_extract::{Convention, DhRow, DhTable, JointKind, Pose};
use std::f64::consts::FRAC_PI_2;

fn bench(c: &mut Criterion) {
    let rows = [
        (0.67183, 0.0, FRAC_PI_2),
        (0.0, 0.4318, 0.0),
        (0.15005, 0.0203, -FRAC_PI_2),
        (0.4318, 0.0, FRAC_PI_2),
        (0.0, 0.0, -FRAC_PI_2),
        (0.0, 0.0, 0.0),
    ];
    let table = DhTable {
        convention: Convention::Standard,
        base: Pose::identity(),
        tool: Pose::translation(0.0, 0.0, 0.05),
        rows: rows
            .iter()
            .enumerate()
            .map(|(i, &(d, a, al))| {
                DhRow::new(format!("J{}", i + 1), JointKind::Revolute, 0.0, d, a, al)
            })
            .collect(),
    };
    let spec = FixtureSpec {
        segments: 16_000,
        ..FixtureSpec::default()
    };
    let parts = robot_parts(&table, &spec);
    let triangles: usize = parts
        .iter()
        .flat_map(|p| p.meshes.iter())
        .map(|m| m.triangles.len())
        .sum();
    let dir = tempfile::tempdir().expect("a temporary folder");
    for p in &parts {
        std::fs::write(dir.path().join(format!("{}.stl", p.name)), to_stl(p, 1.0)).expect("write");
    }
    eprintln!("{triangles} triangles");
    let mut g = c.benchmark_group(format!("PUMA 560 assembly, {triangles} triangles"));
    g.sample_size(10);
    g.bench_function("load STL folder", |b| {
        b.iter(|| load_folder(dir.path(), None).expect("loads"))
    });
    let asm = load_folder(dir.path(), None).expect("loads");
    g.bench_function("circles and axes", |b| {
        b.iter(|| axes_from_assembly(&asm, &AssemblyConfig::default()).expect("axes"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
