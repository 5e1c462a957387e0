//! Merging points closer than a tolerance: the one weld of dhx (mesh vertices that
//! exporters split at seams, tracker rows logged while a joint holds still).

use nalgebra::Point3;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// Cell size in tolerances.
const CELL_TOLERANCES: f64 = 32.0;

/// Merges points closer than `tol`: returns the kept points (each the first of its group, in
/// input order) and, per input point, the index of the kept point it merged into.
///
/// Grid hashing with cells of 32 `tol`: a point is compared with the kept points of its own
/// cell and of the neighbours it lies within `tol` of (1.2 cells on average, not 27), so the
/// work is linear in the number of points. Welded points are sparse at the scale of the
/// tolerance (vertices, tracker rows), so cells rarely hold more than one point, and each
/// probe of the map is a cache miss: fewer probes are what makes a weld fast.
///
/// ```
/// use nalgebra::Point3;
/// let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(1e-12, 0.0, 0.0)];
/// let (kept, remap) = dhx_geom::weld_points(&pts, 1e-9);
/// assert_eq!(kept.len(), 2);
/// assert_eq!(remap, vec![0, 1, 0]);
/// ```
pub fn weld_points(points: &[Point3<f64>], tol: f64) -> (Vec<Point3<f64>>, Vec<u32>) {
    let n = points.len();
    // a mesh's vertices repeat within a few hundred (seams, STL corners): weld them all;
    // points that do not (tracker rows) are first sorted into cells, and only those with a
    // neighbour close enough to matter go through the map
    if n < SPARSE_FROM || weld_greedy(&points[..PROBE], tol).0.len() < PROBE {
        return weld_greedy(points, tol);
    }
    let Some(candidate) = close_candidates(points, tol) else {
        return (points.to_vec(), (0..n as u32).collect());
    };
    let subset: Vec<Point3<f64>> = points
        .iter()
        .zip(&candidate)
        .filter(|c| *c.1)
        .map(|c| *c.0)
        .collect();
    let (_, sub_remap) = weld_greedy(&subset, tol);
    // the subset's kept points keep their input order among the others
    let mut final_of = vec![u32::MAX; subset.len()];
    let mut kept = Vec::with_capacity(n);
    let mut remap = Vec::with_capacity(n);
    let mut j = 0;
    for (p, &c) in points.iter().zip(&candidate) {
        if c {
            let r = sub_remap[j] as usize;
            j += 1;
            if final_of[r] == u32::MAX {
                final_of[r] = kept.len() as u32;
                kept.push(*p);
            }
            remap.push(final_of[r]);
        } else {
            remap.push(kept.len() as u32);
            kept.push(*p);
        }
    }
    (kept, remap)
}

/// Sets at least this large are checked for sparseness before the map is built.
const SPARSE_FROM: usize = 4096;

/// Points whose own weld tells whether a set repeats its points.
const PROBE: usize = 1024;

/// Cell size in tolerances of the sparseness check: large, so that few points lie within
/// `tol` of a face (2.3%) and need a look at the neighbouring cells.
const SORT_CELL_TOLERANCES: f64 = 256.0;

/// Per axis, −1 when a point lies within the tolerance of its cell's lower face and +1
/// when of the upper one (0 otherwise).
type FaceSides = [(i64, i64); 3];

/// Which points may lie within `tol` of another: those sharing a cell of the sorted grid,
/// or lying within `tol` of a face whose neighbouring cell holds a point. Every close pair
/// is among them; `None` when there are none.
fn close_candidates(points: &[Point3<f64>], tol: f64) -> Option<Vec<bool>> {
    let cell = (SORT_CELL_TOLERANCES * tol).max(f64::MIN_POSITIVE);
    let inv = 1.0 / cell;
    // floor without a library call, exact for the cell indices of finite points (indices
    // beyond i64 saturate: such points share a cell, and their distances decide)
    let floor = |v: f64| {
        let t = v as i64;
        if (t as f64) > v { t - 1 } else { t }
    };
    // a point's cell and, per axis, whether it lies within `tol` of the lower or upper face
    let locate = |p: &Point3<f64>| {
        let mut k = [0i64; 3];
        let mut near: FaceSides = [(0, 0); 3];
        for a in 0..3 {
            let u = p[a] * inv;
            k[a] = floor(u);
            let f = (u - k[a] as f64) * cell;
            near[a] = (
                if f < tol { -1 } else { 0 },
                if cell - f < tol { 1 } else { 0 },
            );
        }
        (k, near)
    };
    let mut sorted: Vec<(u64, u32)> = Vec::with_capacity(points.len());
    let mut at_faces: Vec<(u32, [i64; 3], FaceSides)> = Vec::new();
    for (i, p) in points.iter().enumerate() {
        let (k, near) = locate(p);
        sorted.push((mix(&k), i as u32));
        if near != [(0, 0); 3] {
            at_faces.push((i as u32, k, near));
        }
    }
    radix_sort(&mut sorted);
    let mut candidate = vec![false; points.len()];
    let mut any = false;
    // the run of equal keys around position `at`
    let run = |at: usize| {
        let k = sorted[at].0;
        let start = sorted[..at]
            .iter()
            .rposition(|e| e.0 != k)
            .map_or(0, |s| s + 1);
        let end = sorted[at..]
            .iter()
            .position(|e| e.0 != k)
            .map_or(sorted.len(), |e| at + e);
        start..end
    };
    for w in sorted.windows(2) {
        if w[0].0 == w[1].0 {
            any = true;
            candidate[w[0].1 as usize] = true;
            candidate[w[1].1 as usize] = true;
        }
    }
    for (i, k, [(x0, x1), (y0, y1), (z0, z1)]) in at_faces {
        for dx in x0..=x1 {
            for dy in y0..=y1 {
                for dz in z0..=z1 {
                    if (dx, dy, dz) == (0, 0, 0) {
                        continue;
                    }
                    let m = mix(&[
                        k[0].saturating_add(dx),
                        k[1].saturating_add(dy),
                        k[2].saturating_add(dz),
                    ]);
                    if let Ok(at) = sorted.binary_search_by_key(&m, |e| e.0) {
                        any = true;
                        candidate[i as usize] = true;
                        for e in &sorted[run(at)] {
                            candidate[e.1 as usize] = true;
                        }
                    }
                }
            }
        }
    }
    any.then_some(candidate)
}

/// The weld by the hash map, point by point in input order.
fn weld_greedy(points: &[Point3<f64>], tol: f64) -> (Vec<Point3<f64>>, Vec<u32>) {
    let cell = (CELL_TOLERANCES * tol).max(f64::MIN_POSITIVE);
    let key = |p: &Point3<f64>| {
        [
            (p.x / cell).floor() as i64,
            (p.y / cell).floor() as i64,
            (p.z / cell).floor() as i64,
        ]
    };
    // cells by a 64-bit mix of their indices; cells whose mixes collide share a chain, which
    // costs a comparison, never a wrong merge (every candidate's distance is checked)
    let mut heads: HashMap<u64, u32, BuildHasherDefault<PreMixed>> =
        HashMap::with_capacity_and_hasher(points.len(), BuildHasherDefault::default());
    let mut next: Vec<u32> = Vec::with_capacity(points.len());
    let mut kept: Vec<Point3<f64>> = Vec::with_capacity(points.len());
    let mut remap = Vec::with_capacity(points.len());
    for p in points {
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
                    let mut at = heads
                        .get(&mix(&[
                            k[0].saturating_add(dx),
                            k[1].saturating_add(dy),
                            k[2].saturating_add(dz),
                        ]))
                        .copied();
                    while let Some(i) = at {
                        if (kept[i as usize] - p).norm() <= tol {
                            found = Some(i);
                            break 'search;
                        }
                        at = (next[i as usize] != u32::MAX).then_some(next[i as usize]);
                    }
                }
            }
        }
        let idx = found.unwrap_or_else(|| {
            let i = kept.len() as u32;
            kept.push(*p);
            let head = heads.entry(mix(&k)).or_insert(u32::MAX);
            next.push(*head);
            *head = i;
            i
        });
        remap.push(idx);
    }
    (kept, remap)
}

/// Sorts by key, ties in their given order: the order `sort_unstable` gives pairs whose
/// second halves ascend (as the weld's indices do). Least significant digit first, 11 bits a
/// pass: six passes over a million tracker rows cost a quarter of a comparison sort of them,
/// a sixth of the whole weld.
fn radix_sort(v: &mut Vec<(u64, u32)>) {
    const BITS: u32 = 11;
    const BUCKETS: usize = 1 << BITS;
    if v.len() < 256 {
        v.sort_unstable();
        return;
    }
    let mut from = std::mem::take(v);
    let mut to = vec![(0u64, 0u32); from.len()];
    for shift in (0..64).step_by(BITS as usize) {
        let digit = |e: &(u64, u32)| ((e.0 >> shift) as usize) & (BUCKETS - 1);
        let mut count = [0usize; BUCKETS];
        for e in &from {
            count[digit(e)] += 1;
        }
        // a digit every key shares moves nothing
        if count.contains(&from.len()) {
            continue;
        }
        let mut at = 0;
        for c in &mut count {
            (*c, at) = (at, at + *c);
        }
        for e in &from {
            let d = digit(e);
            to[count[d]] = *e;
            count[d] += 1;
        }
        std::mem::swap(&mut from, &mut to);
    }
    *v = from;
}

/// Three words mixed into 64 bits, keyed by a random seed drawn once per process: a weld
/// cell's indices, an STL corner's bits. With [`PreMixed`] a hash map takes them as they
/// are, with none of SipHash's cost (keys that collide cost a comparison, never a wrong
/// match: maps compare keys whole). Each word goes through the splitmix64 finaliser in
/// turn, after the seed: a fixed or linear mix lets a hostile file choose coordinates
/// whose keys all collide, and every lookup then walks all of them (quadratic time). No
/// result depends on the seed: maps are only looked up, never listed.
///
/// ```
/// assert_ne!(dhx_geom::mix(&[1, 2, 3]), dhx_geom::mix(&[3, 2, 1]));
/// assert_eq!(dhx_geom::mix(&[1, 2, 3]), dhx_geom::mix(&[1, 2, 3]));
/// ```
pub fn mix(k: &[i64; 3]) -> u64 {
    static SEED: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    let seed = *SEED.get_or_init(|| {
        use std::hash::BuildHasher;
        std::collections::hash_map::RandomState::new().hash_one(0x5eed_u64)
    });
    let finalise = |mut h: u64| {
        h = h.wrapping_add(0x9e37_79b9_7f4a_7c15);
        h = (h ^ (h >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h = (h ^ (h >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^ (h >> 31)
    };
    let h = finalise(seed ^ k[0] as u64);
    let h = finalise(h ^ k[1] as u64);
    finalise(h ^ k[2] as u64)
}

/// The hasher of keys that are already mixed ([`mix`]): it passes the `u64` through.
#[derive(Default)]
pub struct PreMixed(u64);

impl Hasher for PreMixed {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        // only `write_u64` is used; anything else is folded in rather than dropped
        for &b in bytes {
            self.0 = (self.0.rotate_left(8) ^ u64::from(b)).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The radix sort is `sort_unstable` of pairs whose indices ascend: keys from a few
        /// values (long runs of ties) to any, lengths on both sides of the small-input cut.
        #[test]
        fn the_radix_sort_is_the_pairs_sort(
            keys in prop::collection::vec(any::<u64>(), 0..3000),
            few in 1u64..20,
            spread in any::<bool>(),
        ) {
            let mut v: Vec<(u64, u32)> = keys.iter().enumerate()
                .map(|(i, k)| (if spread { *k } else { ((k % few) << 40) | (k % 3) }, i as u32))
                .collect();
            let mut want = v.clone();
            want.sort_unstable();
            radix_sort(&mut v);
            prop_assert_eq!(v, want);
        }
    }

    #[test]
    fn keys_a_hostile_file_makes_collide_in_a_linear_mix_spread() {
        // (i·B, −i·A, 0) all have the weighted sum A·B − B·A = 0 of the mix this replaced:
        // one bucket for all of them, a walk over all at every lookup
        let (a, b) = (
            0x9e37_79b9_7f4a_7c15_u64 as i64,
            0xc2b2_ae3d_27d4_eb4f_u64 as i64,
        );
        let keys: Vec<u64> = (1..=10_000i64)
            .map(|i| mix(&[i.wrapping_mul(b), i.wrapping_mul(a).wrapping_neg(), 0]))
            .collect();
        let mut distinct = keys.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), keys.len());
        // the low bits, which pick a hash map's bucket, spread too (a uniform hash fills
        // about 3,530 of 4,096 buckets with 10,000 keys)
        let mut buckets: Vec<u64> = keys.iter().map(|k| k & 4095).collect();
        buckets.sort_unstable();
        buckets.dedup();
        assert!(buckets.len() > 3_300, "{} buckets", buckets.len());
    }

    proptest! {
        /// Against the quadratic definition: every point lies within tol of what it merged
        /// into, and no two kept points are within tol of each other.
        #[test]
        fn welding_matches_the_pairwise_rule(
            pts in proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 1..200),
            tol in 1e-3..0.2f64,
        ) {
            let pts: Vec<Point3<f64>> = pts.into_iter().map(|(x, y, z)| Point3::new(x, y, z)).collect();
            let (kept, remap) = weld_points(&pts, tol);
            for (p, &r) in pts.iter().zip(&remap) {
                prop_assert!((kept[r as usize] - p).norm() <= tol);
            }
            for i in 0..kept.len() {
                for j in i + 1..kept.len() {
                    prop_assert!((kept[i] - kept[j]).norm() > tol);
                }
            }
        }

        /// Large sparse sets take the sorted path: against the map's weld of every point,
        /// the same kept points and the same remap, with close pairs placed anywhere (after
        /// the probe, at cell faces, in runs).
        #[test]
        fn sparse_sets_weld_as_the_map_does(
            seed in 0u64..1000,
            copies in proptest::collection::vec((1024usize..6000, 0usize..6000, 0.0..1.0f64), 0..20),
        ) {
            let tol = 1e-6;
            let mut pts: Vec<Point3<f64>> = (0..6000u64)
                .map(|k| {
                    let h = |s: u64| ((k.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ (seed + s).wrapping_mul(0xbf58_476d_1ce4_e5b9)) >> 11) as f64 / (1u64 << 53) as f64;
                    Point3::new(h(1), h(2), h(3))
                })
                .collect();
            for (to, from, f) in copies {
                // a copy within tol (f < 0.5) or just beyond it, along a diagonal
                let d = if f < 0.5 { f * tol } else { (1.0 + f) * tol };
                pts[to] = pts[from] + nalgebra::Vector3::new(1.0, 1.0, 1.0) * (d / 3f64.sqrt());
            }
            // and points straddling a face of the sorted grid's cells
            let cell = SORT_CELL_TOLERANCES * tol;
            pts[5000] = Point3::new(7.0 * cell - 0.3 * tol, 0.5, 0.5);
            pts[5001] = Point3::new(7.0 * cell + 0.3 * tol, 0.5, 0.5);
            let (kept, remap) = weld_points(&pts, tol);
            let (kept_map, remap_map) = weld_greedy(&pts, tol);
            prop_assert_eq!(kept, kept_map);
            prop_assert_eq!(remap, remap_map);
        }
    }
}
