//! Whether two parts touch where a joint is: an Insert is where parts meet, so a joint's
//! mating point should have both parts' surfaces at it. Measured with parry3d: one part's
//! triangles near the point in a bounding-volume hierarchy, the other's vertices there asked
//! for their distance to it (and the other way round). parry's types stay in this module.

use dhx_mesh::Part;
use nalgebra::Point3;
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;

/// The most vertices of one part asked for their distance to the other: a fine bore has
/// tens of thousands, and an even spread of them finds where the surfaces meet as well.
const PROBES: usize = 2048;

/// The triangles of a part that reach into a ball (their bounding boxes meet it), as one
/// vertex and index list.
struct Crop {
    vertices: Vec<Vector>,
    triangles: Vec<[u32; 3]>,
}

fn crop(part: &Part, centre: &Point3<f64>, radius: f64) -> Option<Crop> {
    let r2 = radius * radius;
    let mut out = Crop {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for m in &part.meshes {
        // each kept vertex's place in the crop, once
        let mut slot = vec![u32::MAX; m.positions.len()];
        for t in &m.triangles {
            // a triangle whose bounding box meets the ball: a CAD face of two triangles
            // crosses it with every corner outside
            let [a, b, c] = t.map(|v| m.positions[v as usize]);
            let (lo, hi) = (
                a.coords.inf(&b.coords).inf(&c.coords),
                a.coords.sup(&b.coords).sup(&c.coords),
            );
            let nearest = centre.coords.sup(&lo).inf(&hi);
            if (nearest - centre.coords).norm_squared() > r2 {
                continue;
            }
            let mut tri = [0u32; 3];
            for (k, &v) in t.iter().enumerate() {
                if slot[v as usize] == u32::MAX {
                    let p = m.positions[v as usize];
                    slot[v as usize] = u32::try_from(out.vertices.len()).ok()?;
                    out.vertices.push(Vector::new(p.x, p.y, p.z));
                }
                tri[k] = slot[v as usize];
            }
            out.triangles.push(tri);
        }
    }
    (!out.triangles.is_empty()).then_some(out)
}

/// Whether two vertices of the crops are within `touching` of each other: their surfaces
/// then are too, and no hierarchy need be built (a joint's parts mostly touch). Vertices in
/// cells of that size, each looked up in its cell and the neighbours'.
fn vertices_touch(a: &Crop, b: &Crop, touching: f64) -> bool {
    if touching.is_nan() || touching <= 0.0 {
        return false;
    }
    let cell = |v: &Vector| {
        let c = |x: f64| (x / touching).floor() as i64;
        (c(v.x), c(v.y), c(v.z))
    };
    let mut cells: std::collections::HashMap<(i64, i64, i64), Vec<Vector>> =
        std::collections::HashMap::new();
    for v in &b.vertices {
        cells.entry(cell(v)).or_default().push(*v);
    }
    let t2 = touching * touching;
    a.vertices.iter().any(|v| {
        let (x, y, z) = cell(v);
        (-1..=1).any(|i| {
            (-1..=1).any(|j| {
                (-1..=1).any(|k| {
                    cells
                        .get(&(x + i, y + j, z + k))
                        .is_some_and(|vs| vs.iter().any(|w| (*w - *v).length_squared() <= t2))
                })
            })
        })
    })
}

/// How far apart (m) two parts' surfaces are within `radius` of `centre`, where that is more
/// than `touching`: from an even spread of each part's vertices there to the other's
/// triangles there. Where two vertices are within `touching`, a figure no larger (the
/// surfaces touch, and by how little is not measured). `None` when either part has no
/// triangle within the ball (no surface at the mating point at all).
pub(crate) fn gap_near(
    parent: &Part,
    child: &Part,
    centre: &Point3<f64>,
    radius: f64,
    touching: f64,
) -> Option<f64> {
    let a = crop(parent, centre, radius)?;
    let b = crop(child, centre, radius)?;
    if vertices_touch(&a, &b, touching) {
        return Some(touching);
    }
    let from = |probes: &Crop, to: &Crop| -> Option<f64> {
        let surface = TriMesh::new(to.vertices.clone(), to.triangles.clone()).ok()?;
        let step = probes.vertices.len().div_ceil(PROBES).max(1);
        probes
            .vertices
            .iter()
            .step_by(step)
            .map(|&v| surface.distance_to_point(&Pose::IDENTITY, v, false))
            .min_by(f64::total_cmp)
    };
    Some(from(&a, &b)?.min(from(&b, &a)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dhx_mesh::Mesh;

    fn square(z: f64, shift: f64) -> Part {
        Part {
            name: format!("at {z}"),
            meshes: vec![Mesh {
                positions: vec![
                    Point3::new(-1.0 + shift, -1.0, z),
                    Point3::new(1.0 + shift, -1.0, z),
                    Point3::new(1.0 + shift, 1.0, z),
                    Point3::new(-1.0 + shift, 1.0, z),
                ],
                triangles: vec![[0, 1, 2], [0, 2, 3]],
            }],
        }
    }

    /// Two parallel plates 0.25 apart are that far apart near the origin; a plate entirely
    /// outside the ball has no surface there; a plate whose corners are all outside the
    /// ball but whose face crosses it is there (a review's case: a CAD face of two triangles
    /// resting on a hub was taken for no surface and warned of).
    #[test]
    fn the_gap_is_the_distance_between_the_surfaces_near_the_point() {
        let o = Point3::origin();
        let resting = gap_near(&square(0.0, 0.0), &square(0.0, 0.0), &o, 0.5, 0.01).unwrap();
        assert!(resting <= 0.01, "{resting}");
        let gap = gap_near(&square(0.0, 0.0), &square(0.25, 0.0), &o, 2.0, 0.1).unwrap();
        assert!((gap - 0.25).abs() < 1e-12, "{gap}");
        // coplanar, shifted by more than the touching distance: vertices apart, surfaces not
        let touching = gap_near(&square(0.0, 0.0), &square(0.0, 0.5), &o, 2.0, 0.1).unwrap();
        assert!(touching < 1e-12, "{touching}");
        // shifted by less: the vertices say so at once
        let near = gap_near(&square(0.0, 0.0), &square(0.0, 0.05), &o, 2.0, 0.1).unwrap();
        assert!(near <= 0.1, "{near}");
        assert!(gap_near(&square(0.0, 0.0), &square(0.0, 10.0), &o, 2.0, 0.1).is_none());
    }
}
