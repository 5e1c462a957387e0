//! Writes a PUMA 560 fixture tessellated to about 1,000,000 triangles into a folder, for
//! whole-process timing (docs/PERFORMANCE.md).
//!
//! ```text
//! cargo run --release -p dhx-cad --example big_assembly -- /tmp/puma-1m
//! ```

use dhx_cad::fixture::{FixtureSpec, robot_parts, to_stl};
use dhx_extract::{Convention, DhRow, DhTable, JointKind, Pose};
use std::f64::consts::FRAC_PI_2;

fn main() -> std::io::Result<()> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/puma-1m".into());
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
    let parts = robot_parts(
        &table,
        &FixtureSpec {
            segments: 19_000,
            ..FixtureSpec::default()
        },
    );
    std::fs::create_dir_all(&dir)?;
    let mut total = 0;
    for p in &parts {
        total += p.meshes.iter().map(|m| m.triangles.len()).sum::<usize>();
        std::fs::write(format!("{dir}/{}.stl", p.name), to_stl(p, 1.0))?;
    }
    println!("wrote {total} triangles to {dir}");
    Ok(())
}
