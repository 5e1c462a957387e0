//! Circular edges of a mesh: sharp and boundary edges chained into loops and arcs, each
//! fitted as a circle.

use dhx_geom::fit_circle;
use dhx_mesh::{Mesh, WeldedMesh};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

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
    sharp_edges_of(w, &face_normals(&w.mesh), cfg)
}

/// Every face's normal, unnormalised (its length twice the face's area): computed once for
/// the sharp-edge and the surface-patch passes of one mesh.
pub(crate) fn face_normals(m: &Mesh) -> Vec<Vector3<f64>> {
    m.triangles.iter().map(|t| face_normal(m, t)).collect()
}

/// [`sharp_edges`] with the mesh's [`face_normals`].
pub(crate) fn sharp_edges_of(
    w: &WeldedMesh,
    normals: &[Vector3<f64>],
    cfg: &EdgeConfig,
) -> Vec<[u32; 2]> {
    let cos_sharp = cfg.sharp.cos();
    w.edges()
        .filter(|(_, faces)| match faces {
            [f, g] => {
                let (n1, n2) = (normals[*f as usize], normals[*g as usize]);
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
///
/// The walk reads a compressed adjacency (each vertex's neighbours in the order the edges
/// come) and marks edges used in a flag per distinct edge: a fine mesh has a million sharp
/// facet edges, and hashing every step of every walk was a third of `dhx axes`.
pub fn chain_edges(m: &Mesh, edges: &[[u32; 2]], max_turn: f64) -> Vec<Vec<u32>> {
    let key = |a: u32, b: u32| [a.min(b), a.max(b)];
    // distinct edges, lower vertex first: an edge's id is its place here. Sharp edges come
    // from the mesh's edge index so, sorted and distinct, and are their own ids
    let own_ids = edges.windows(2).all(|w| w[0] < w[1]) && edges.iter().all(|e| e[0] < e[1]);
    let ids: Vec<[u32; 2]> = if own_ids {
        Vec::new()
    } else {
        let mut ids: Vec<[u32; 2]> = edges.iter().map(|&[a, b]| key(a, b)).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    };
    let id_of = |i: usize, a: u32, b: u32| {
        if own_ids {
            i
        } else {
            ids.binary_search(&key(a, b)).unwrap_or(usize::MAX)
        }
    };
    let edge_count = if own_ids { edges.len() } else { ids.len() };
    // the edges' vertices numbered densely as they come, so that the adjacency's size is
    // the edges', not the mesh's
    let mut local_of = vec![u32::MAX; m.positions.len()];
    let mut count = 0u32;
    for &v in edges.iter().flatten() {
        if local_of[v as usize] == u32::MAX {
            local_of[v as usize] = count;
            count += 1;
        }
    }
    let local = |v: u32| local_of[v as usize] as usize;
    let count = count as usize;
    let mut start = vec![0u32; count + 1];
    for &[a, b] in edges {
        start[local(a) + 1] += 1;
        start[local(b) + 1] += 1;
    }
    for i in 0..count {
        start[i + 1] += start[i];
    }
    // (neighbour, edge id), per vertex in the order of `edges`, as the walk reads them
    let mut adj = vec![(0u32, 0u32); start[count] as usize];
    let mut fill = start.clone();
    for (i, &[a, b]) in edges.iter().enumerate() {
        let id = id_of(i, a, b) as u32;
        let (la, lb) = (local(a), local(b));
        adj[fill[la] as usize] = (b, id);
        fill[la] += 1;
        adj[fill[lb] as usize] = (a, id);
        fill[lb] += 1;
    }
    let neighbours = |v: u32| {
        let l = local(v);
        &adj[start[l] as usize..start[l + 1] as usize]
    };
    let mut used = vec![false; edge_count];
    let pos = |i: u32| m.positions[i as usize];
    let cos_max = max_turn.cos();
    // one direction of a walk: from (prev, at) on, as long as a smooth unused edge follows
    let extend = |mut prev: u32, mut at: u32, stop: u32, used: &mut [bool]| {
        let mut out = Vec::new();
        loop {
            let d = (pos(at) - pos(prev)).normalize();
            let next = neighbours(at)
                .iter()
                .copied()
                .filter(|&(n, e)| n != prev && (!used[e as usize] || n == stop))
                .map(|(n, e)| (n, e, (pos(n) - pos(at)).normalize().dot(&d)))
                .filter(|&(_, _, c)| c >= cos_max)
                .max_by(|x, y| x.2.total_cmp(&y.2));
            let Some((n, e, _)) = next else { break };
            if std::mem::replace(&mut used[e as usize], true) {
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
    // walks start from the edges in ascending order, as given (with their ids) or sorted
    let mut order: Vec<(usize, [u32; 2])> = edges.iter().copied().enumerate().collect();
    if !own_ids {
        order.sort_unstable_by_key(|&(_, e)| e);
    }
    let mut chains = Vec::new();
    let mut seen = vec![u32::MAX; count];
    for (i, [a, b]) in order {
        if std::mem::replace(&mut used[id_of(i, a, b)], true) {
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
        split_at_repeats(chain, &mut chains, &mut seen, &local);
    }
    chains
}

/// A chain that comes back to a vertex other than its start (a spur that ran onto a loop, a
/// "lollipop") is split there: the loop closed on its own, the tails apart. `seen` holds
/// per local vertex its place in the chain, `u32::MAX` where unseen, and is left so.
fn split_at_repeats(
    chain: Vec<u32>,
    out: &mut Vec<Vec<u32>>,
    seen: &mut [u32],
    local: &dyn Fn(u32) -> usize,
) {
    let mut repeat = None;
    let mut scanned = chain.len();
    for (j, &v) in chain.iter().enumerate() {
        let l = local(v);
        if seen[l] != u32::MAX {
            let i = seen[l] as usize;
            if !(i == 0 && j == chain.len() - 1) {
                repeat = Some((i, j)); // a proper closed loop goes out whole
            }
            scanned = j;
            break;
        }
        seen[l] = j as u32;
    }
    for &v in &chain[..scanned] {
        seen[local(v)] = u32::MAX;
    }
    let Some((i, j)) = repeat else {
        out.push(chain);
        return;
    };
    out.push(chain[i..=j].to_vec());
    if i > 0 {
        out.push(chain[..=i].to_vec());
    }
    if j + 1 < chain.len() {
        split_at_repeats(chain[j..].to_vec(), out, seen, local);
    }
}

/// The circular edges of a welded mesh.
pub fn circle_edges(w: &WeldedMesh, cfg: &EdgeConfig) -> Vec<CircleEdge> {
    circle_edges_of(w, &face_normals(&w.mesh), cfg)
}

/// [`circle_edges`] with the mesh's [`face_normals`].
pub(crate) fn circle_edges_of(
    w: &WeldedMesh,
    normals: &[Vector3<f64>],
    cfg: &EdgeConfig,
) -> Vec<CircleEdge> {
    let m = &w.mesh;
    // each chain is fitted on its own, on every core (in chain order: the same list on any
    // number of threads); a part's fits are a tenth of `dhx axes` on a fine mesh, and a
    // part of several on two cores was their tail
    let chains = chain_edges(m, &sharp_edges_of(w, normals, cfg), cfg.max_turn);
    chains
        .into_par_iter()
        .filter_map(|chain| {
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
                return None;
            }
            let pts: Vec<Point3<f64>> = ids.iter().map(|&i| m.positions[i as usize]).collect();
            let Ok(c) = fit_circle(&pts) else {
                return None;
            };
            if c.rms.is_nan() || c.rms > cfg.max_rms * c.radius {
                return None;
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
                return None;
            }
            Some(CircleEdge {
                center: c.center,
                normal: c.normal,
                radius: c.radius,
                rms: c.rms,
                points: ids.len(),
                coverage,
                edge_points: pts,
                kind: FeatureKind::Edge,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    // the walk as it was, by hash maps: the adjacency's order and the ties it breaks are
    // what the compressed one must reproduce
    fn chain_edges_by_maps(m: &Mesh, edges: &[[u32; 2]], max_turn: f64) -> Vec<Vec<u32>> {
        let mut adj: std::collections::HashMap<u32, Vec<u32>> = std::collections::HashMap::new();
        for &[a, b] in edges {
            adj.entry(a).or_default().push(b);
            adj.entry(b).or_default().push(a);
        }
        let key = |a: u32, b: u32| [a.min(b), a.max(b)];
        let mut used: std::collections::HashSet<[u32; 2]> = std::collections::HashSet::new();
        let pos = |i: u32| m.positions[i as usize];
        let cos_max = max_turn.cos();
        // one direction of a walk: from (prev, at) on, as long as a smooth unused edge follows
        let extend = |mut prev: u32,
                      mut at: u32,
                      stop: u32,
                      used: &mut std::collections::HashSet<[u32; 2]>| {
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
            split_by_map(chain, &mut chains);
        }
        chains
    }

    fn split_by_map(chain: Vec<u32>, out: &mut Vec<Vec<u32>>) {
        let mut seen: std::collections::HashMap<u32, usize> = std::collections::HashMap::new();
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
                    split_by_map(chain[j..].to_vec(), out);
                }
                return;
            }
            seen.insert(v, j);
        }
        out.push(chain);
    }

    proptest! {
        // vertices on a coarse grid (many equal turns, so ties are broken as before), any
        // edges among them, repeated and reversed ones among them
        #[test]
        fn the_walk_is_the_one_by_maps(
            grid in proptest::collection::vec((0i32..4, 0i32..4, 0i32..2), 6..40),
            picks in proptest::collection::vec((0usize..40, 0usize..40), 1..120),
            turn in 0.3f64..2.0,
        ) {
            let m = Mesh {
                positions: grid
                    .iter()
                    .map(|&(x, y, z)| Point3::new(f64::from(x), f64::from(y), f64::from(z)))
                    .collect(),
                triangles: vec![],
            };
            let n = grid.len();
            let edges: Vec<[u32; 2]> = picks
                .iter()
                .map(|&(a, b)| [(a % n) as u32, (b % n) as u32])
                .filter(|e| e[0] != e[1] && m.positions[e[0] as usize] != m.positions[e[1] as usize])
                .collect();
            prop_assert_eq!(chain_edges(&m, &edges, turn), chain_edges_by_maps(&m, &edges, turn));
            // as the edge index gives them: lower vertex first, sorted, distinct
            let mut indexed: Vec<[u32; 2]> =
                edges.iter().map(|&[a, b]| [a.min(b), a.max(b)]).collect();
            indexed.sort_unstable();
            indexed.dedup();
            prop_assert_eq!(
                chain_edges(&m, &indexed, turn),
                chain_edges_by_maps(&m, &indexed, turn)
            );
        }
    }
}
