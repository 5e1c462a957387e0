//! Writes a PUMA 560 fixture tessellated to about 1,000,000 triangles into a folder, for
//! whole-process timing (docs/PERFORMANCE.md).
//!
//! ```text
//! cargo run --release -p dhx-testkit --example big_assembly -- /tmp/puma-1m
//! ```

use dhx_testkit::{FixtureSpec, puma560, robot_parts, to_stl};

fn main() -> std::io::Result<()> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/puma-1m".into());
    let table = puma560(0.05);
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
