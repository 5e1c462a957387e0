//! Triangle meshes of parts, in metres, world coordinates (f64; files' f32 promoted at load).

use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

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
    /// and STL stores every triangle's corners apart), and drops triangles that collapse.
    /// Grid hashing with cells of 4 `tol`: a vertex is compared with the vertices of its own
    /// cell and of the neighbours it lies within `tol` of (3.4 cells on average, not 27).
    pub fn welded(&self, tol: f64) -> Mesh {
        let cell = (4.0 * tol).max(f64::MIN_POSITIVE);
        let key = |p: &Point3<f64>| {
            [
                (p.x / cell).floor() as i64,
                (p.y / cell).floor() as i64,
                (p.z / cell).floor() as i64,
            ]
        };
        let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        let mut positions: Vec<Point3<f64>> = Vec::new();
        let mut remap = Vec::with_capacity(self.positions.len());
        for p in &self.positions {
            let k = key(p);
            let near = |v: f64, k: i64| -> (i64, i64) {
                let f = v / cell - k as f64;
                (
                    if f * cell < tol { -1 } else { 0 },
                    if (1.0 - f) * cell < tol { 1 } else { 0 },
                )
            };
            let (x0, x1) = near(p.x, k[0]);
            let (y0, y1) = near(p.y, k[1]);
            let (z0, z1) = near(p.z, k[2]);
            let mut found = None;
            'search: for dx in x0..=x1 {
                for dy in y0..=y1 {
                    for dz in z0..=z1 {
                        if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                            for &i in list {
                                if (positions[i as usize] - p).norm() <= tol {
                                    found = Some(i);
                                    break 'search;
                                }
                            }
                        }
                    }
                }
            }
            let idx = found.unwrap_or_else(|| {
                let i = positions.len() as u32;
                positions.push(*p);
                grid.entry(k).or_default().push(i);
                i
            });
            remap.push(idx);
        }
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
        // every (edge, face) incidence, sorted by edge: the faces of one edge become neighbours
        let mut inc: Vec<(u64, u32)> = Vec::with_capacity(3 * mesh.triangles.len());
        for (f, t) in mesh.triangles.iter().enumerate() {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                inc.push(((u64::from(a.min(b)) << 32) | u64::from(a.max(b)), f as u32));
            }
        }
        inc.sort_unstable();
        let mut edges = Vec::new();
        let mut faces = Vec::with_capacity(inc.len());
        for run in inc.chunk_by(|x, y| x.0 == y.0) {
            let e = run[0].0;
            edges.push(([(e >> 32) as u32, e as u32], faces.len() as u32));
            faces.extend(run.iter().map(|r| r.1));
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
