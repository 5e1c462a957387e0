//! Reads part files and prints each one's meshes, triangles and bounding box, or the error:
//! `cargo run -p dhx-mesh --example load_parts -- FILE...`.

fn main() {
    let (mut ok, mut failed) = (0, 0);
    for arg in std::env::args().skip(1) {
        match dhx_mesh::load_part(std::path::Path::new(&arg), 1.0) {
            Ok(part) => {
                ok += 1;
                let tris: usize = part.meshes.iter().map(|m| m.triangles.len()).sum();
                println!(
                    "ok {arg}: {} meshes, {tris} triangles, size {:.6} m",
                    part.meshes.len(),
                    part.size()
                );
            }
            Err(e) => {
                failed += 1;
                println!("ERR {arg}: {e}");
            }
        }
    }
    eprintln!("{ok} read, {failed} failed");
}
