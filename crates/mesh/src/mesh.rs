//! Triangle meshes of parts, in metres, world coordinates (f64; files' f32 promoted at load).

use nalgebra::{Point3, Vector3};

/// One triangle mesh (a shell, a primitive, a whole file).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions (m).
    pub positions: Vec<Point3<f64>>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

/// A part of an assembly: a name and its meshes.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The part's name (its file stem, or its node's name).
    pub name: String,
    /// Its meshes (several shells or primitives are common).
    pub meshes: Vec<Mesh>,
}

impl Part {
    /// All vertex positions of the part.
    pub fn points(&self) -> impl Iterator<Item = &Point3<f64>> {
        self.meshes.iter().flat_map(|m| m.positions.iter())
    }

    /// The diagonal of the part's bounding box (m).
    pub fn size(&self) -> f64 {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in self.points() {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        if lo.x.is_finite() {
            (hi - lo).norm()
        } else {
            0.0
        }
    }

    /// The centroid of the part's vertices.
    pub fn centroid(&self) -> Point3<f64> {
        let (sum, n) = self.points().fold((Vector3::zeros(), 0usize), |(s, n), p| {
            (s + p.coords, n + 1)
        });
        Point3::from(sum / n.max(1) as f64)
    }
}

impl Mesh {
    /// Merges vertices closer than `tol` (exporters split vertices at sharp edges and seams,
    /// and STL stores every triangle's corners apart; [`dhx_geom::weld_points`]), and drops
    /// triangles that collapse.
    pub fn welded(&self, tol: f64) -> Mesh {
        let (positions, remap) = dhx_geom::weld_points(&self.positions, tol);
        let triangles = self
            .triangles
            .iter()
            .map(|t| t.map(|i| remap[i as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            // zero-area slivers carry no normal: they would make both their edges look sharp
            .filter(|t| {
                let [a, b, c] = t.map(|i| positions[i as usize]);
                (b - a).cross(&(c - a)).norm() > 0.0
            })
            .collect();
        Mesh {
            positions,
            triangles,
        }
    }
}

/// A mesh welded once, with its edge–face incidence found once: what every feature pass
/// reads (sharp edges, smooth regions, housings), so that none welds or sorts it again.
#[derive(Debug, Clone)]
pub struct WeldedMesh {
    /// The welded mesh.
    pub mesh: Mesh,
    /// The weld tolerance (m).
    pub tol: f64,
    /// Per edge (vertex pair, lower index first, in ascending order), where its faces start
    /// in `faces`.
    edges: Vec<([u32; 2], u32)>,
    /// The faces of every edge, edge after edge.
    faces: Vec<u32>,
}

impl Mesh {
    /// The mesh welded at `tol` ([`Mesh::welded`]) with its edge–face incidence.
    ///
    /// ```
    /// // two triangles sharing an edge, their corners stored apart as STL stores them
    /// let p = |x: f64, y: f64| nalgebra::Point3::new(x, y, 0.0);
    /// let m = dhx_mesh::Mesh {
    ///     positions: vec![p(0., 0.), p(1., 0.), p(0., 1.), p(1., 0.), p(1., 1.), p(0., 1.)],
    ///     triangles: vec![[0, 1, 2], [3, 4, 5]],
    /// };
    /// let w = m.weld(1e-9);
    /// assert_eq!(w.mesh.positions.len(), 4);
    /// let shared: Vec<_> = w.edges().filter(|(_, faces)| faces.len() == 2).collect();
    /// assert_eq!(shared.len(), 1);
    /// ```
    pub fn weld(&self, tol: f64) -> WeldedMesh {
        WeldedMesh::new(self.welded(tol), tol)
    }
}

impl WeldedMesh {
    /// Indexes the edges of an already welded mesh.
    pub fn new(mesh: Mesh, tol: f64) -> Self {
        // every (edge, face) incidence, sorted by edge: the faces of one edge become
        // neighbours. Counted into buckets by the edge's lower vertex first, then each small
        // bucket sorted by (upper vertex, face): the order of one sort of all of them, at a
        // third of its cost on a million triangles
        let n = mesh.positions.len();
        let mut start = vec![0u32; n + 1];
        for t in &mesh.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                start[a.min(b) as usize + 1] += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut inc: Vec<(u32, u32)> = vec![(0, 0); start[n] as usize];
        let mut fill = start.clone();
        for (f, t) in mesh.triangles.iter().enumerate() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let slot = &mut fill[a.min(b) as usize];
                inc[*slot as usize] = (a.max(b), f as u32);
                *slot += 1;
            }
        }
        let mut edges = Vec::new();
        let mut faces = Vec::with_capacity(inc.len());
        for a in 0..n {
            let bucket = &mut inc[start[a] as usize..start[a + 1] as usize];
            bucket.sort_unstable();
            for run in bucket.chunk_by(|x, y| x.0 == y.0) {
                edges.push(([a as u32, run[0].0], faces.len() as u32));
                faces.extend(run.iter().map(|r| r.1));
            }
        }
        Self {
            mesh,
            tol,
            edges,
            faces,
        }
    }

    /// Every edge with the faces that hold it (one on a boundary, two on a manifold
    /// surface, more where surfaces meet), in ascending edge order.
    pub fn edges(&self) -> impl Iterator<Item = ([u32; 2], &[u32])> {
        self.edges.iter().enumerate().map(|(i, &(e, start))| {
            let end = self
                .edges
                .get(i + 1)
                .map_or(self.faces.len(), |n| n.1 as usize);
            (e, &self.faces[start as usize..end])
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        // the bucketed index against one sort of every (edge, face) incidence, as it was
        // built before: same edges in the same order, same faces per edge
        #[test]
        fn the_edge_index_is_one_sort_of_the_incidences(
            n in 3u32..30,
            tris in proptest::collection::vec((0u32..30, 0u32..30, 0u32..30), 0..80),
        ) {
            let mesh = Mesh {
                positions: (0..n).map(|i| Point3::new(f64::from(i), 0.0, 0.0)).collect(),
                triangles: tris.iter().map(|&(a, b, c)| [a % n, b % n, c % n]).collect(),
            };
            let mut inc: Vec<(u64, u32)> = Vec::new();
            for (f, t) in mesh.triangles.iter().enumerate() {
                for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                    inc.push(((u64::from(a.min(b)) << 32) | u64::from(a.max(b)), f as u32));
                }
            }
            inc.sort_unstable();
            let expected: Vec<([u32; 2], Vec<u32>)> = inc
                .chunk_by(|x, y| x.0 == y.0)
                .map(|run| {
                    let e = run[0].0;
                    ([(e >> 32) as u32, e as u32], run.iter().map(|r| r.1).collect())
                })
                .collect();
            let w = WeldedMesh::new(mesh, 1e-9);
            let got: Vec<([u32; 2], Vec<u32>)> = w.edges().map(|(e, f)| (e, f.to_vec())).collect();
            prop_assert_eq!(got, expected);
        }
    }
}
