//! Circular edges of a mesh: sharp and boundary edges chained into loops and arcs, each
//! fitted as a circle.

use dhx_geom::fit_circle;
use dhx_mesh::{Mesh, WeldedMesh};
use nalgebra::{Point3, Vector3};
use std::collections::HashMap;

/// Options of the circle-edge search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeConfig {
    /// Edges whose faces turn more than this (rad) are sharp. Default 40°: below the 45° of a
    /// chamfer (and the 90° of a cylinder meeting a plane), above the 30° between the facets
    /// of a 12-segment cylinder. Coarser cylinders' facet edges come out sharp too, but they
    /// are straight chains along the axis, never circles.
    pub sharp: f64,
    /// A chain goes on only along edges that turn less than this (rad) from its direction.
    /// Default 50°: an 8-segment circle turns 45° per edge; a hexagon's 60° and a square's 90°
    /// corners end chains.
    pub max_turn: f64,
    /// Loops need at least this many points (a square or hexagon is not a circle). Default 8.
    pub min_points: usize,
    /// Open arcs must span at least this angle (rad) to fix a centre. Default 90°.
    pub min_arc: f64,
    /// Largest RMS distance from the circle, relative to the radius. Default 1e-2: noisy and
    /// coarse meshes still give circles; polygons are told apart by their corners.
    pub max_rms: f64,
}

impl Default for EdgeConfig {
    fn default() -> Self {
        Self {
            sharp: 40f64.to_radians(),
            max_turn: 50f64.to_radians(),
            min_points: 8,
            min_arc: 90f64.to_radians(),
            max_rms: 1e-2,
        }
    }
}

/// A circular edge found on a part.
#[derive(Debug, Clone, PartialEq)]
pub struct CircleEdge {
    /// Centre (m).
    pub center: Point3<f64>,
    /// Unit normal (sense arbitrary).
    pub normal: Vector3<f64>,
    /// Radius (m).
    pub radius: f64,
    /// RMS distance of its points from the circle (m).
    pub rms: f64,
    /// How many edge points it was fitted to.
    pub points: usize,
    /// The angle it covers (2π for a closed loop).
    pub coverage: f64,
    /// The edge's points (m), for fits that combine several circles.
    pub edge_points: Vec<Point3<f64>>,
    /// Where the circle was seen.
    pub kind: FeatureKind,
}

/// Where a circle feature was seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeatureKind {
    /// A loop or arc of sharp or boundary edges (a rim, a bore's edge, an open cover's rim).
    Edge,
    /// A ring of vertices of a smooth cylindrical surface patch (supporting evidence).
    Surface,
}

fn face_normal(m: &Mesh, t: &[u32; 3]) -> Vector3<f64> {
    let [a, b, c] = t.map(|i| m.positions[i as usize]);
    (b - a).cross(&(c - a))
}

/// The sharp and boundary edges of a welded mesh: edges with one face, with more than two
/// (non-manifold), or whose two faces turn by more than the sharp angle.
pub fn sharp_edges(w: &WeldedMesh, cfg: &EdgeConfig) -> Vec<[u32; 2]> {
    let m = &w.mesh;
    let cos_sharp = cfg.sharp.cos();
    w.edges()
        .filter(|(_, faces)| match faces {
            [f, g] => {
                let n1 = face_normal(m, &m.triangles[*f as usize]);
                let n2 = face_normal(m, &m.triangles[*g as usize]);
                let (l1, l2) = (n1.norm(), n2.norm());
                l1 == 0.0 || l2 == 0.0 || n1.dot(&n2) / (l1 * l2) < cos_sharp
            }
            _ => true, // boundary or non-manifold
        })
        .map(|(e, _)| e)
        .collect()
}

/// Chains edges into smooth vertex sequences: from each vertex the chain goes on along the
/// edge that turns least from its direction, if it turns less than `max_turn` (rad). So a
/// circle's rim stays one chain where facet edges meet it (they turn 90°), and corners of
/// squares and hexagons end chains. Closed loops repeat their first vertex at the end.
pub fn chain_edges(m: &Mesh, edges: &[[u32; 2]], max_turn: f64) -> Vec<Vec<u32>> {
    let mut adj: HashMap<u32, Vec<u32>> = HashMap::new();
    for &[a, b] in edges {
        adj.entry(a).or_default().push(b);
        adj.entry(b).or_default().push(a);
    }
    let key = |a: u32, b: u32| [a.min(b), a.max(b)];
    let mut used: std::collections::HashSet<[u32; 2]> = std::collections::HashSet::new();
    let pos = |i: u32| m.positions[i as usize];
    let cos_max = max_turn.cos();
    // one direction of a walk: from (prev, at) on, as long as a smooth unused edge follows
    let extend =
        |mut prev: u32, mut at: u32, stop: u32, used: &mut std::collections::HashSet<[u32; 2]>| {
            let mut out = Vec::new();
            loop {
                let d = (pos(at) - pos(prev)).normalize();
                let next = adj[&at]
                    .iter()
                    .copied()
                    .filter(|&n| n != prev && (!used.contains(&key(at, n)) || n == stop))
                    .map(|n| (n, (pos(n) - pos(at)).normalize().dot(&d)))
                    .filter(|&(_, c)| c >= cos_max)
                    .max_by(|x, y| x.1.total_cmp(&y.1));
                let Some((n, _)) = next else { break };
                if !used.insert(key(at, n)) {
                    // only the closing edge back to the start may be taken twice
                    if n == stop {
                        out.push(n);
                    }
                    break;
                }
                out.push(n);
                if n == stop {
                    break;
                }
                (prev, at) = (at, n);
            }
            out
        };
    let mut sorted: Vec<[u32; 2]> = edges.to_vec();
    sorted.sort_unstable();
    let mut chains = Vec::new();
    for [a, b] in sorted {
        if !used.insert(key(a, b)) {
            continue;
        }
        let forward = extend(a, b, a, &mut used);
        let mut chain = vec![a, b];
        chain.extend(forward);
        if chain.last() != Some(&a) {
            // open so far: grow it backwards from a too
            let mut back = extend(b, a, u32::MAX, &mut used);
            back.reverse();
            back.extend(chain);
            chain = back;
        }
        split_at_repeats(chain, &mut chains);
    }
    chains
}

/// A chain that comes back to a vertex other than its start (a spur that ran onto a loop, a
/// "lollipop") is split there: the loop closed on its own, the tails apart.
fn split_at_repeats(chain: Vec<u32>, out: &mut Vec<Vec<u32>>) {
    let mut seen: HashMap<u32, usize> = HashMap::new();
    for (j, &v) in chain.iter().enumerate() {
        if let Some(&i) = seen.get(&v) {
            if i == 0 && j == chain.len() - 1 {
                break; // a proper closed loop
            }
            out.push(chain[i..=j].to_vec());
            if i > 0 {
                out.push(chain[..=i].to_vec());
            }
            if j + 1 < chain.len() {
                split_at_repeats(chain[j..].to_vec(), out);
            }
            return;
        }
        seen.insert(v, j);
    }
    out.push(chain);
}

/// The circular edges of a welded mesh.
pub fn circle_edges(w: &WeldedMesh, cfg: &EdgeConfig) -> Vec<CircleEdge> {
    let m = &w.mesh;
    let mut out = Vec::new();
    for chain in chain_edges(m, &sharp_edges(w, cfg), cfg.max_turn) {
        let closed = chain.len() > 2 && chain.first() == chain.last();
        let ids = if closed {
            &chain[..chain.len() - 1]
        } else {
            &chain[..]
        };
        let needed = if closed {
            cfg.min_points
        } else {
            (cfg.min_points / 2).max(3)
        };
        if ids.len() < needed {
            continue;
        }
        let pts: Vec<Point3<f64>> = ids.iter().map(|&i| m.positions[i as usize]).collect();
        let Ok(c) = fit_circle(&pts) else { continue };
        if c.rms.is_nan() || c.rms > cfg.max_rms * c.radius {
            continue;
        }
        let coverage = if closed {
            2.0 * std::f64::consts::PI
        } else {
            // angle swept from the first to the last point, around the fitted centre
            let mut sweep = 0.0;
            for w in pts.windows(2) {
                let (u, v) = (w[0] - c.center, w[1] - c.center);
                sweep += u.cross(&v).dot(&c.normal).atan2(u.dot(&v));
            }
            sweep.abs()
        };
        if !closed && coverage < cfg.min_arc {
            continue;
        }
        out.push(CircleEdge {
            center: c.center,
            normal: c.normal,
            radius: c.radius,
            rms: c.rms,
            points: ids.len(),
            coverage,
            edge_points: pts,
            kind: FeatureKind::Edge,
        });
    }
    out
}
