//! Cylindrical surface patches: where a housing is smooth-shaded, its only sharp edges are
//! elsewhere, but its surface still shows the axis. Smooth regions of a mesh (faces joined
//! across edges that turn less than the sharp angle) whose normals all lie perpendicular to
//! one direction are fitted as cylinders by least squares on their vertices; each vertex
//! ring of a patch then stands as a circle feature (supporting evidence, marked as such).

use crate::circle_edges::{CircleEdge, EdgeConfig, FeatureKind};
use dhx_geom::{DisjointSets, fit_circle};
use dhx_mesh::{Mesh, WeldedMesh};
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};

/// Fewest faces a patch needs.
const MIN_FACES: usize = 8;

/// The cylindrical patches of a welded mesh, as one circle feature per ring of vertices.
pub fn cylinder_patches(w: &WeldedMesh, cfg: &EdgeConfig) -> Vec<CircleEdge> {
    cylinder_patches_of(w, &crate::circle_edges::face_normals(&w.mesh), cfg)
}

/// [`cylinder_patches`] with the mesh's face normals (unnormalised, as
/// `circle_edges::face_normals` gives them).
pub(crate) fn cylinder_patches_of(
    w: &WeldedMesh,
    normals: &[Vector3<f64>],
    cfg: &EdgeConfig,
) -> Vec<CircleEdge> {
    let m = &w.mesh;
    // faces joined across smooth manifold edges
    let mut regions = DisjointSets::new(m.triangles.len());
    let cos_sharp = cfg.sharp.cos();
    for (_, faces) in w.edges() {
        if let [f, g] = faces {
            let (n1, n2) = (normals[*f as usize], normals[*g as usize]);
            let l = n1.norm() * n2.norm();
            if l > 0.0 && n1.dot(&n2) / l >= cos_sharp {
                regions.join(*f as usize, *g as usize);
            }
        }
    }
    let mut out = Vec::new();
    let mut seen = vec![false; m.positions.len()];
    for faces in regions
        .groups()
        .into_iter()
        .filter(|f| f.len() >= MIN_FACES)
    {
        let faces: Vec<u32> = faces.into_iter().map(|f| f as u32).collect();
        out.extend(patch(m, normals, &faces, &mut seen, cfg));
    }
    out
}

/// One smooth region fitted as a cylinder, or nothing when it is not one.
fn patch(
    m: &Mesh,
    normals: &[Vector3<f64>],
    faces: &[u32],
    seen: &mut [bool],
    cfg: &EdgeConfig,
) -> Vec<CircleEdge> {
    // the axis is the direction all face normals are perpendicular to: the least eigenvector
    // of their area-weighted scatter; a cylinder's normals span one plane, a plane's one line
    let mut scatter = Matrix3::zeros();
    for &f in faces {
        let n = normals[f as usize];
        let a = n.norm();
        if a > 0.0 {
            scatter += n * n.transpose() / a;
        }
    }
    // normals off the plane: not a cylinder (a sphere, a free-form); too narrow a fan of
    // normals: a plane or a sliver of surface that fixes no axis
    let Some(axis) = perpendicular_of(scatter, 1e-3) else {
        return Vec::new();
    };
    // its vertices, each once, in the order its faces first reach them (the marks are
    // cleared again: regions share the vertices of the sharp edges between them)
    let ids: Vec<u32> = faces
        .iter()
        .flat_map(|&f| m.triangles[f as usize])
        .filter(|&v| !std::mem::replace(&mut seen[v as usize], true))
        .collect();
    for &v in &ids {
        seen[v as usize] = false;
    }
    let pts: Vec<Point3<f64>> = ids.iter().map(|&i| m.positions[i as usize]).collect();
    let o = pts[0];
    let Some((section, coverage)) = section(&pts, &axis, cfg) else {
        return Vec::new();
    };
    // rings: vertices grouped by their height along the axis
    let tol = 1e-3 * section.radius;
    let mut by_height: Vec<(f64, Point3<f64>)> =
        pts.iter().map(|p| ((p - o).dot(&axis), *p)).collect();
    by_height.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    for ring in by_height.chunk_by(|a, b| b.0 - a.0 <= tol) {
        // a ring of a few stray vertices fixes no circle: as many as a circle edge needs
        if ring.len() < cfg.min_points {
            continue;
        }
        let h = ring.iter().map(|r| r.0).sum::<f64>() / ring.len() as f64;
        out.push(CircleEdge {
            center: section.center + axis * (h - (section.center - o).dot(&axis)),
            normal: axis,
            radius: section.radius,
            rms: section.rms,
            points: ring.len(),
            coverage,
            edge_points: ring.iter().map(|r| r.1).collect(),
            kind: FeatureKind::Surface,
        });
    }
    out
}

/// The direction unit normals are all perpendicular to (the least eigenvector of their
/// scatter), when they are: normals off every plane (a sphere, a free form) or too narrow a
/// fan of them (a plane, a sliver) fix no axis. Looser than a whole smooth region's test
/// (1 % of the scatter off the plane): faces picked around an expected axis may be coarse.
pub(crate) fn common_perpendicular(normals: &[Vector3<f64>]) -> Option<Vector3<f64>> {
    let scatter = normals
        .iter()
        .fold(Matrix3::zeros(), |s, n| s + n * n.transpose());
    perpendicular_of(scatter, 1e-2)
}

/// The least eigenvector of a scatter of normals, when the normals span a plane: their
/// scatter off it at most `off_plane` of the largest, and across it a fan (the middle
/// eigenvalue at least 0.05 of the largest).
fn perpendicular_of(scatter: Matrix3<f64>, off_plane: f64) -> Option<Vector3<f64>> {
    let eig = SymmetricEigen::new(scatter);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let [l0, l1, l2] = order.map(|i| eig.eigenvalues[i]);
    if l2.is_nan() || l2 <= 0.0 || l0 > off_plane * l2 || l1 < 0.05 * l2 {
        return None;
    }
    eig.eigenvectors
        .column(order[0])
        .into_owned()
        .try_normalize(0.0)
}

/// The most points a section's circle is fitted to (see [`section`]).
const SECTION_SAMPLE: usize = 2048;

/// The section of points about an axis: their projections onto one plane across it, fitted
/// as a circle, and the arc they cover (2π less the widest gap between their angles, or 2π
/// when that gap is no wider than the others); none when it is no circle.
pub(crate) fn section(
    pts: &[Point3<f64>],
    axis: &Vector3<f64>,
    cfg: &EdgeConfig,
) -> Option<(dhx_geom::Circle, f64)> {
    let o = *pts.first()?;
    let flat: Vec<Point3<f64>> = pts.iter().map(|p| p - axis * (p - o).dot(axis)).collect();
    let section = if flat.len() > SECTION_SAMPLE {
        // a fine export's cylinder has tens of thousands of vertices: the circle through an
        // even spread of them is the same circle, its residual then measured over all
        let step = flat.len().div_ceil(SECTION_SAMPLE);
        let sample: Vec<Point3<f64>> = flat.iter().step_by(step).copied().collect();
        let mut c = fit_circle(&sample).ok()?;
        let sum: f64 = flat
            .iter()
            .map(|p| {
                let v = p - c.center;
                let h = v.dot(&c.normal);
                let rho = (v - c.normal * h).norm();
                h * h + (rho - c.radius).powi(2)
            })
            .sum();
        c.rms = (sum / flat.len() as f64).sqrt();
        c
    } else {
        fit_circle(&flat).ok()?
    };
    if section.rms.is_nan()
        || section.rms > cfg.max_rms * section.radius
        || section.normal.dot(axis).abs() < 0.999
    {
        return None;
    }
    let (e1, e2) = dhx_geom::orthonormal_basis(axis);
    let mut angles: Vec<f64> = flat
        .iter()
        .map(|p| {
            let v = p - section.center;
            v.dot(&e2).atan2(v.dot(&e1))
        })
        .collect();
    angles.sort_unstable_by(f64::total_cmp);
    // the rings of a patch repeat their angles: gaps between distinct angles only
    angles.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    if angles.len() < 3 {
        return None;
    }
    let mut gaps: Vec<f64> = angles.windows(2).map(|w| w[1] - w[0]).collect();
    gaps.push(angles[0] + std::f64::consts::TAU - angles[angles.len() - 1]);
    let widest = gaps.iter().copied().fold(0.0, f64::max);
    gaps.sort_by(f64::total_cmp);
    // a closed surface's widest gap is one facet, like its others
    let typical = gaps[gaps.len() / 2];
    let coverage = if widest <= 2.5 * typical {
        std::f64::consts::TAU
    } else {
        std::f64::consts::TAU - widest
    };
    (coverage >= cfg.min_arc).then_some((section, coverage))
}

/// A band of cylindrical surface (its vertices, axis and section) as two circle features at
/// its ends: each end's ring is the vertices in the band's last tenth along the axis, put in
/// the end's plane along the fitted axis (a decimated surface has no vertex rings of its own).
pub(crate) fn end_rings(
    pts: &[Point3<f64>],
    axis: &Vector3<f64>,
    circle: &dhx_geom::Circle,
    coverage: f64,
    cfg: &EdgeConfig,
) -> Vec<CircleEdge> {
    let o = circle.center;
    let heights: Vec<f64> = pts.iter().map(|p| (p - o).dot(axis)).collect();
    let (lo, hi) = heights
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &h| {
            (a.min(h), b.max(h))
        });
    let band = 0.1 * (hi - lo);
    let mut out = Vec::new();
    for end in [lo, hi] {
        let ring: Vec<Point3<f64>> = pts
            .iter()
            .zip(&heights)
            .filter(|(_, h)| (**h - end).abs() <= band)
            .map(|(p, h)| p - axis * (h - end))
            .collect();
        if ring.len() < cfg.min_points {
            continue;
        }
        out.push(CircleEdge {
            center: o + axis * end,
            normal: *axis,
            radius: circle.radius,
            rms: circle.rms,
            points: ring.len(),
            coverage,
            edge_points: ring,
            kind: FeatureKind::Surface,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use dhx_testkit::cylinder;

    #[test]
    fn a_smooth_cylinder_gives_its_axis_and_a_box_gives_nothing() {
        let a = Point3::new(0.1, -0.2, 0.3);
        let d = Vector3::new(1.0, 2.0, 2.0).normalize();
        // 64 segments: facet edges turn 5.6°, so the side is one smooth region
        let m = cylinder(a, a + d * 0.4, 0.05, 64).weld(1e-9);
        let rings = cylinder_patches(&m, &EdgeConfig::default());
        assert_eq!(rings.len(), 2, "the side's two vertex rings");
        for r in &rings {
            assert!(r.normal.cross(&d).norm() < 1e-9);
            assert!((r.center - a).cross(&d).norm() < 1e-9);
            assert!((r.radius - 0.05).abs() < 1e-9);
            assert_eq!(r.kind, FeatureKind::Surface);
            assert_eq!(r.coverage, std::f64::consts::TAU, "a closed side");
        }
        let cube = dhx_mesh::primitives::box_mesh([0.1, 0.2, 0.3]).weld(1e-9);
        assert!(cylinder_patches(&cube, &EdgeConfig::default()).is_empty());
        let ball = dhx_mesh::primitives::sphere_mesh(0.1, 64).weld(1e-9);
        assert!(cylinder_patches(&ball, &EdgeConfig::default()).is_empty());
    }
}
