//! Merging points closer than a tolerance: the one weld of dhx (mesh vertices that
//! exporters split at seams, tracker rows logged while a joint holds still).

use nalgebra::Point3;
use std::collections::HashMap;

/// Merges points closer than `tol`: returns the kept points (each the first of its group, in
/// input order) and, per input point, the index of the kept point it merged into.
///
/// Grid hashing with cells of 4 `tol`: a point is compared with the kept points of its own
/// cell and of the neighbours it lies within `tol` of (3.4 cells on average, not 27), so the
/// work is linear in the number of points.
///
/// ```
/// use nalgebra::Point3;
/// let pts = [Point3::new(0.0, 0.0, 0.0), Point3::new(1.0, 0.0, 0.0), Point3::new(1e-12, 0.0, 0.0)];
/// let (kept, remap) = dhx_geom::weld_points(&pts, 1e-9);
/// assert_eq!(kept.len(), 2);
/// assert_eq!(remap, vec![0, 1, 0]);
/// ```
pub fn weld_points(points: &[Point3<f64>], tol: f64) -> (Vec<Point3<f64>>, Vec<u32>) {
    let cell = (4.0 * tol).max(f64::MIN_POSITIVE);
    let key = |p: &Point3<f64>| {
        [
            (p.x / cell).floor() as i64,
            (p.y / cell).floor() as i64,
            (p.z / cell).floor() as i64,
        ]
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut kept: Vec<Point3<f64>> = Vec::new();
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
                    if let Some(list) = grid.get(&[k[0] + dx, k[1] + dy, k[2] + dz]) {
                        for &i in list {
                            if (kept[i as usize] - p).norm() <= tol {
                                found = Some(i);
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        let idx = found.unwrap_or_else(|| {
            let i = kept.len() as u32;
            kept.push(*p);
            grid.entry(k).or_default().push(i);
            i
        });
        remap.push(idx);
    }
    (kept, remap)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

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
    }
}
