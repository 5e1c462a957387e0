//! Writes `assets/assemblies/{puma560,kuka_kr5_arc}/NN_*.stl` (and `….glb`, the same robot as
//! one glTF assembly with nested node transforms): CAD-like part files of the two
//! robots the paper validates, generated from their published DH tables
//! (`assets/published-dh.json`) by `dhx_testkit` (32-segment circles, bolt pins, link
//! bars, a flange at the tool point; binary STL with f32 coordinates, metres).
//!
//! ```text
//! cargo run -p dhx-testkit --example make_assemblies
//! ```

use dhx_extract::{Convention, DhRow, DhTable, JointKind, Pose};
use dhx_testkit::{FixtureSpec, robot_parts, to_glb, to_stl};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let text = std::fs::read_to_string(format!("{root}/assets/published-dh.json"))?;
    let doc: serde_json::Value = serde_json::from_str(&text)?;
    for (name, tool) in [("puma560", 0.05625), ("kuka_kr5_arc", 0.0)] {
        let robot = doc["robots"]
            .as_array()
            .and_then(|r| r.iter().find(|x| x["name"] == name))
            .ok_or("robot missing")?;
        let rows = robot["joints"]
            .as_array()
            .ok_or("no joints")?
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let f = |k: &str| j[k].as_f64().unwrap_or(0.0);
                DhRow::new(
                    format!("joint_{}", i + 1),
                    JointKind::Revolute,
                    f("theta"),
                    f("d"),
                    f("a"),
                    f("alpha"),
                )
            })
            .collect();
        let table = DhTable {
            convention: Convention::Standard,
            base: Pose::identity(),
            tool: Pose::translation(0.0, 0.0, tool),
            rows,
        };
        let dir = format!("{root}/assets/assemblies/{name}");
        std::fs::create_dir_all(&dir)?;
        let parts = robot_parts(&table, &FixtureSpec::default());
        for part in &parts {
            std::fs::write(format!("{dir}/{}.stl", part.name), to_stl(part, 1.0))?;
        }
        // and the same robot as one GLB file, a node per part, with nested transforms
        std::fs::write(format!("{dir}.glb"), to_glb(&parts, true))?;
        println!("wrote {dir} and {dir}.glb");
    }
    Ok(())
}
