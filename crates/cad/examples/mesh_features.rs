//! Lists the circle features (edge loops and cylindrical patches) found on each body of a
//! URDF's chain: `cargo run -p dhx-cad --release --example mesh_features -- robot.urdf [tip]`.

use dhx_cad::{EdgeConfig, FeatureKind, circle_edges, cylinder_patches};
use dhx_urdf::chain_bodies;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: mesh_features robot.urdf [tip]");
        std::process::exit(2);
    };
    let path = std::path::Path::new(path);
    let text = std::fs::read_to_string(path).expect("the URDF is readable");
    let model = dhx_urdf::read_urdf(&text, &path.display().to_string()).expect("a valid URDF");
    let chain =
        dhx_urdf::select_chain(&model, None, args.get(1).map(String::as_str)).expect("a chain");
    let scene = dhx_urdf::visual_parts(&model, &chain.base, path, &[]);
    let cfg = EdgeConfig::default();
    for body in chain_bodies(&model, &chain, &scene) {
        let size = body.size();
        let tris: usize = body.meshes.iter().map(|m| m.triangles.len()).sum();
        println!(
            "{} ({} meshes, {tris} triangles, {size:.3} m)",
            body.name,
            body.meshes.len()
        );
        for m in &body.meshes {
            let w = m.weld(1e-5 * size);
            let mut found = circle_edges(&w, &cfg);
            found.extend(cylinder_patches(&w, &cfg));
            for c in found {
                println!(
                    "  {:<7} r {:8.3} mm  at {:8.2} {:8.2} {:8.2} mm  n {:6.3} {:6.3} {:6.3}  rms {:6.1} µm  cover {:3.0}°",
                    if c.kind == FeatureKind::Edge {
                        "edge"
                    } else {
                        "surface"
                    },
                    c.radius * 1e3,
                    c.center.x * 1e3,
                    c.center.y * 1e3,
                    c.center.z * 1e3,
                    c.normal.x,
                    c.normal.y,
                    c.normal.z,
                    c.rms * 1e6,
                    c.coverage.to_degrees()
                );
            }
        }
    }
}
