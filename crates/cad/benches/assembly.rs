//! CAD axes of a large assembly: a PUMA 560 fixture tessellated to about 1,000,000 triangles
//! (docs/PERFORMANCE.md).
//!
//! ```text
//! cargo bench -p dhx-cad --bench assembly
//! ```

use criterion::{Criterion, criterion_group, criterion_main};
use dhx_cad::{AssemblyConfig, axes_from_assembly};
use dhx_mesh::load_folder;
use dhx_testkit::{FixtureSpec, puma560, robot_parts, to_stl};

fn bench(c: &mut Criterion) {
    let table = puma560(0.05);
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
