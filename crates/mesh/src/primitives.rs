//! Tessellated solids: URDF's primitive geometry (box, cylinder, sphere, capsule) and the
//! markers of the annotated glTF. Each is a closed, outward-wound triangle mesh centred as
//! URDF defines it (cylinders and capsules along Z).

use crate::mesh::Mesh;
use nalgebra::Point3;
use std::f64::consts::{PI, TAU};

/// Segments around a round primitive: enough that a 1 m cylinder's facets stray < 2 mm.
pub const ROUND_SEGMENTS: usize = 32;

/// A box of edge lengths `size`, centred at the origin.
pub fn box_mesh(size: [f64; 3]) -> Mesh {
    let h = size.map(|s| s / 2.0);
    let positions = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 0 { -h[0] } else { h[0] },
                if i & 2 == 0 { -h[1] } else { h[1] },
                if i & 4 == 0 { -h[2] } else { h[2] },
            )
        })
        .collect();
    // two triangles per face, counter-clockwise seen from outside
    let quads = [
        [0, 2, 3, 1], // -z
        [4, 5, 7, 6], // +z
        [0, 1, 5, 4], // -y
        [2, 6, 7, 3], // +y
        [0, 4, 6, 2], // -x
        [1, 3, 7, 5], // +x
    ];
    Mesh {
        positions,
        triangles: quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect(),
    }
}

/// A surface of revolution about Z through the profile `(radius, z)` from bottom to top;
/// ends at radius 0 close it with a single apex vertex.
fn revolve(profile: &[(f64, f64)], segments: usize) -> Mesh {
    let segments = segments.max(3);
    let mut positions = Vec::new();
    // per profile point: the index of its first vertex, and whether it is an apex
    let mut rings = Vec::with_capacity(profile.len());
    for &(r, z) in profile {
        rings.push((positions.len() as u32, r == 0.0));
        if r == 0.0 {
            positions.push(Point3::new(0.0, 0.0, z));
        } else {
            positions.extend((0..segments).map(|k| {
                let t = TAU * k as f64 / segments as f64;
                Point3::new(r * t.cos(), r * t.sin(), z)
            }));
        }
    }
    let s = segments as u32;
    let mut triangles = Vec::new();
    for w in rings.windows(2) {
        let ((a, a_apex), (b, b_apex)) = (w[0], w[1]);
        for k in 0..s {
            let k1 = (k + 1) % s;
            match (a_apex, b_apex) {
                (true, true) => {}
                (true, false) => triangles.push([a, b + k1, b + k]),
                (false, true) => triangles.push([a + k, a + k1, b]),
                (false, false) => {
                    triangles.push([a + k, a + k1, b + k1]);
                    triangles.push([a + k, b + k1, b + k]);
                }
            }
        }
    }
    Mesh {
        positions,
        triangles,
    }
}

/// A closed cylinder of `radius` from `z0` to `z1` along Z.
pub fn cylinder_mesh(radius: f64, z0: f64, z1: f64, segments: usize) -> Mesh {
    revolve(
        &[(0.0, z0), (radius, z0), (radius, z1), (0.0, z1)],
        segments,
    )
}

/// A closed cone of base `radius` at `z0` and apex at `z1`.
pub fn cone_mesh(radius: f64, z0: f64, z1: f64, segments: usize) -> Mesh {
    revolve(&[(0.0, z0), (radius, z0), (0.0, z1)], segments)
}

/// A UV sphere of `radius` centred at `(0, 0, z)`, as a profile of `rings` latitudes.
fn sphere_profile(radius: f64, z: f64, rings: usize, upper: bool, lower: bool) -> Vec<(f64, f64)> {
    let half = rings.max(2);
    let mut out = Vec::new();
    if lower {
        out.extend((0..half).map(|k| {
            let phi = -PI / 2.0 + PI / 2.0 * k as f64 / half as f64;
            (
                radius * phi.cos().max(0.0) * f64::from(u8::from(k > 0)),
                z + radius * phi.sin(),
            )
        }));
    }
    out.push((radius, z));
    if upper {
        out.extend((1..=half).map(|k| {
            let phi = PI / 2.0 * k as f64 / half as f64;
            (
                radius * phi.cos() * f64::from(u8::from(k < half)),
                z + radius * phi.sin(),
            )
        }));
    }
    out
}

/// A sphere of `radius` at the origin.
pub fn sphere_mesh(radius: f64, segments: usize) -> Mesh {
    revolve(
        &sphere_profile(radius, 0.0, segments / 4, true, true),
        segments,
    )
}

/// A capsule: a cylinder of `radius` and `length` along Z, centred, with hemispherical ends.
pub fn capsule_mesh(radius: f64, length: f64, segments: usize) -> Mesh {
    let mut profile = sphere_profile(radius, -length / 2.0, segments / 4, false, true);
    profile.extend(sphere_profile(
        radius,
        length / 2.0,
        segments / 4,
        true,
        false,
    ));
    revolve(&profile, segments)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume by the divergence theorem: positive and right only for a closed,
    /// outward-wound mesh.
    fn volume(m: &Mesh) -> f64 {
        m.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| m.positions[i as usize].coords);
                a.dot(&b.cross(&c)) / 6.0
            })
            .sum()
    }

    /// Each undirected edge is used by exactly two triangles, once each way.
    fn closed(m: &Mesh) -> bool {
        let mut edges = std::collections::HashMap::new();
        for t in &m.triangles {
            for k in 0..3 {
                *edges.entry((t[k], t[(k + 1) % 3])).or_insert(0) += 1;
            }
        }
        edges
            .iter()
            .all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
    }

    #[test]
    fn solids_are_closed_and_have_their_volume() {
        let b = box_mesh([1.0, 2.0, 3.0]);
        assert!(closed(&b));
        assert!((volume(&b) - 6.0).abs() < 1e-12);
        let n = 256;
        let c = cylinder_mesh(0.5, -1.0, 1.0, n);
        assert!(closed(&c));
        let polygon = 0.5 * n as f64 * 0.25 * (TAU / n as f64).sin();
        assert!((volume(&c) - polygon * 2.0).abs() < 1e-12);
        let k = cone_mesh(1.0, 0.0, 3.0, n);
        assert!(closed(&k));
        assert!((volume(&k) - PI).abs() < 1e-3);
        let s = sphere_mesh(1.0, n);
        assert!(closed(&s));
        // inscribed polyhedra fall short by O(1/n²)
        assert!((volume(&s) / (4.0 / 3.0 * PI) - 1.0).abs() < 1e-3);
        let p = capsule_mesh(1.0, 2.0, n);
        assert!(closed(&p));
        assert!((volume(&p) / (4.0 / 3.0 * PI + 2.0 * PI) - 1.0).abs() < 1e-3);
        let top = p
            .positions
            .iter()
            .map(|q| q.z)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((top - 2.0).abs() < 1e-12);
        assert!(
            s.positions
                .iter()
                .all(|q| (q.coords.norm() - 1.0).abs() < 1e-12)
        );
    }
}
