//! Joint axes from "Insert" evidence: circles on two consecutive parts that share an axis.

use crate::circle_edges::CircleEdge;
use dhx_geom::fit_coaxial_circles;
use nalgebra::{Point3, Vector3};

/// Tolerances of the coaxial matching (scaled to the assembly by the caller).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoaxialConfig {
    /// Largest angle (rad) between the normals of coaxial circles.
    pub angle: f64,
    /// Largest distance (m) of a circle's centre from the other's axis, and the largest gap
    /// along the axis that still counts as flush.
    pub distance: f64,
    /// Largest relative radius difference of an "equal radius" pair (a shaft/bore clearance).
    pub radius: f64,
    /// Largest gap (m) along the axis between the nearest parent and child circles of an
    /// axis' pairs. An Insert is where the two parts meet: equal rims of both parts far
    /// apart on one line are their shapes carrying on (TIAGo's upper arm and forearm tubes,
    /// whose far ends share the shoulder's line at home), not a mate. The mesh evidence's
    /// families obey the same limit ([`crate::EvidenceConfig::max_gap`]).
    pub max_gap: f64,
}

/// The axis of one joint and its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAxisFit {
    /// A point of the axis (m).
    pub point: Point3<f64>,
    /// Unit direction.
    pub direction: Vector3<f64>,
    /// Coaxial equal-radius circle pairs supporting it.
    pub pairs: usize,
    /// Of which flush (touching along the axis).
    pub flush: usize,
    /// The radius of its largest supporting circle (m).
    pub radius: f64,
    /// RMS fit residual of its circles (m).
    pub rms: f64,
    /// 1σ of the axis direction (rad): its fit's covariance with the vertices' own
    /// precision added; infinite when nothing was fitted.
    pub direction_sigma: f64,
    /// 1σ of the axis position across it, at `point` (m), likewise.
    pub position_sigma: f64,
    /// Support (pairs weighted by radius, flush pairs double) of the runner-up axis, as a
    /// fraction of this one's (0 when there is none).
    pub runner_up: f64,
    /// The runner-up axis (a centre and normal of one of its circles), if there is one.
    pub runner_up_axis: Option<(Point3<f64>, Vector3<f64>)>,
    /// Indices of the parent's and the child's circles used.
    pub circles: (Vec<usize>, Vec<usize>),
    /// The cluster's circles left out of the fit (they disagree with its cleanest): on the
    /// parent (`true`) or the child, and their index there.
    pub rejected: Vec<(bool, usize)>,
    /// The residual over radius of the cleanest circle kept.
    pub cleanest: f64,
}

impl JointAxisFit {
    /// The share of the joint's candidate support this axis has: 1 without a runner-up,
    /// 0.5 for a tie.
    pub fn confidence(&self) -> f64 {
        1.0 / (1.0 + self.runner_up)
    }
}

/// The precision of a mesh vertex relative to its coordinates: file formats store f32
/// (binary STL, glTF; text formats rarely write more digits), half an f32 ulp.
const VERTEX_PRECISION: f64 = f32::EPSILON as f64 / 2.0;

/// A fitted axis' 1σ (direction rad, position m at `point`) with the data's own precision
/// added: a fit's covariance sees the vertices' scatter about their circles, not what all of
/// a part's vertices share (its node transform rounded to f32 tilts and moves them
/// together, by about [`VERTEX_PRECISION`] in angle and that times the size of the
/// coordinates, here the axis point's distance from the origin plus the circles' radius).
/// On the bundled PUMA 560 GLB the fit alone stated 1.7–2.6e-9 m against offsets of
/// 5–9e-8 m (30–40 of its σ).
pub(crate) fn with_vertex_precision(
    (direction, position): (f64, f64),
    point: &Point3<f64>,
    radius: f64,
) -> (f64, f64) {
    let floor = VERTEX_PRECISION * (point.coords.norm() + radius.abs());
    (direction.hypot(VERTEX_PRECISION), position.hypot(floor))
}

/// The tolerances for one pair: the configured ones, or what the two fits' own residuals
/// allow if larger (a noisy or coarse circle's normal and centre are that uncertain).
fn pair_tolerance(a: &CircleEdge, b: &CircleEdge, cfg: &CoaxialConfig) -> (f64, f64) {
    (
        cfg.angle.max(3.0 * (a.rms / a.radius + b.rms / b.radius)),
        cfg.distance.max(3.0 * (a.rms + b.rms)),
    )
}

fn coaxial(a: &CircleEdge, b: &CircleEdge, cfg: &CoaxialConfig) -> bool {
    let (max_angle, max_distance) = pair_tolerance(a, b, cfg);
    let angle = a
        .normal
        .cross(&b.normal)
        .norm()
        .atan2(a.normal.dot(&b.normal).abs());
    if angle > max_angle {
        return false;
    }
    let off = |p: &CircleEdge, q: &CircleEdge| (q.center - p.center).cross(&p.normal).norm();
    off(a, b) <= max_distance && off(b, a) <= max_distance
}

struct Cluster {
    pairs: Vec<(usize, usize, bool)>,
    support: f64,
    /// The smallest axial gap of its pairs (m).
    gap: f64,
}

/// A circle agrees with its cluster when its relative residual is within this factor of the
/// cleanest circle's, or below [`CLEAN_FLOOR`].
pub(crate) const CLEAN_FACTOR: f64 = 10.0;

/// Relative residuals below this always agree: ten times an f32 export's own precision.
const CLEAN_FLOOR: f64 = 1e-6;

/// A joint's fit whose residual over its largest radius exceeds this is far worse than its
/// data's precision (f32 vertices: 6e-8), and is warned of.
pub const POOR_FIT: f64 = 1e-5;

/// Finds the joint axis between a parent's and a child's circles: every coaxial pair of equal
/// radius, one circle on each part, grouped by axis; the axis with the most support wins
/// (pairs weighted by radius, flush pairs double, so a bearing beats the bolts around it).
/// The axis is fitted to the circles that agree at the data's precision (see
/// `CLEAN_FACTOR`). Returns `None` when no pair is coaxial.
pub fn joint_axis(
    parent: &[CircleEdge],
    child: &[CircleEdge],
    cfg: &CoaxialConfig,
    hint: Option<(Point3<f64>, Vector3<f64>)>,
) -> Option<JointAxisFit> {
    let mut clusters: Vec<Cluster> = Vec::new();
    for (i, a) in parent.iter().enumerate() {
        for (j, b) in child.iter().enumerate() {
            let r = a.radius.max(b.radius);
            if (a.radius - b.radius).abs() > cfg.radius * r + cfg.distance || !coaxial(a, b, cfg) {
                continue;
            }
            let gap = (b.center - a.center).dot(&a.normal).abs();
            let flush = gap <= cfg.distance;
            let weight = r * if flush { 2.0 } else { 1.0 };
            let home = clusters.iter_mut().find(|c| {
                let (pi, _, _) = c.pairs[0];
                coaxial(&parent[pi], a, cfg)
            });
            match home {
                Some(c) => {
                    c.pairs.push((i, j, flush));
                    c.support += weight;
                    c.gap = c.gap.min(gap);
                }
                None => clusters.push(Cluster {
                    pairs: vec![(i, j, flush)],
                    support: weight,
                    gap,
                }),
            }
        }
    }
    clusters.retain(|c| c.gap <= cfg.max_gap);
    clusters.sort_by(|a, b| b.support.total_cmp(&a.support));
    let runner_up = clusters
        .get(1)
        .map_or(0.0, |c| c.support / clusters[0].support);
    let runner_up_axis = clusters
        .get(1)
        .map(|c| (parent[c.pairs[0].0].center, parent[c.pairs[0].0].normal));
    // a hint (the manifest's axis) picks the cluster nearest it instead of the best supported
    if let Some((hp, hd)) = hint {
        let hd = hd.normalize();
        let far = |c: &Cluster| {
            let e = &parent[c.pairs[0].0];
            let angle = e.normal.cross(&hd).norm();
            angle + (e.center - hp).cross(&hd).norm() / (e.radius.max(cfg.distance))
        };
        clusters.sort_by(|a, b| far(a).total_cmp(&far(b)));
    }
    let best = clusters.first()?;
    // least-squares axis of every circle in the cluster: normals averaged (aligned to the
    // first), the point the centroid of the centres (they all lie on the axis)
    let mut used_parent: Vec<usize> = best.pairs.iter().map(|p| p.0).collect();
    let mut used_child: Vec<usize> = best.pairs.iter().map(|p| p.1).collect();
    used_parent.sort_unstable();
    used_parent.dedup();
    used_child.sort_unstable();
    used_child.dedup();
    // the circles that agree at the data's own precision: a rim cut into arcs by material
    // crossing the mating face, fitted as one circle, has a residual far above the clean
    // rims' and would pull the axis by it; it is left out of the fit (kept in the count)
    let all: Vec<(bool, usize, &CircleEdge)> = used_parent
        .iter()
        .map(|&i| (true, i, &parent[i]))
        .chain(used_child.iter().map(|&j| (false, j, &child[j])))
        .collect();
    let cleanest = all
        .iter()
        .map(|(_, _, c)| c.rms / c.radius)
        .fold(f64::INFINITY, f64::min);
    let agrees = |c: &CircleEdge| c.rms / c.radius <= (CLEAN_FACTOR * cleanest).max(CLEAN_FLOOR);
    let rejected: Vec<(bool, usize)> = all
        .iter()
        .filter(|(_, _, c)| !agrees(c))
        .map(|&(on_parent, k, _)| (on_parent, k))
        .collect();
    let (used_parent, used_child): (Vec<usize>, Vec<usize>) = {
        let kept: Vec<&(bool, usize, &CircleEdge)> =
            all.iter().filter(|(_, _, c)| agrees(c)).collect();
        (
            kept.iter().filter(|k| k.0).map(|k| k.1).collect(),
            kept.iter().filter(|k| !k.0).map(|k| k.1).collect(),
        )
    };
    let circles: Vec<&CircleEdge> = used_parent
        .iter()
        .map(|&i| &parent[i])
        .chain(used_child.iter().map(|&j| &child[j]))
        .collect();
    let n0 = circles[0].normal;
    let dir = circles
        .iter()
        .fold(Vector3::zeros(), |s, c| {
            s + c.normal * c.normal.dot(&n0).signum() * c.radius
        })
        .normalize();
    let center = circles
        .iter()
        .fold(Vector3::zeros(), |s, c| s + c.center.coords)
        / circles.len() as f64;
    // then one geometric least-squares fit of the axis to every edge point of those circles
    let points: Vec<Vec<Point3<f64>>> = circles.iter().map(|c| c.edge_points.clone()).collect();
    let (point, direction, rms, (direction_sigma, position_sigma)) =
        match fit_coaxial_circles(&points, Point3::from(center), dir) {
            Ok(f) if f.direction.dot(&dir) > 0.0 && f.rms.is_finite() => (
                f.point,
                f.direction,
                f.rms,
                with_vertex_precision(
                    (f.direction_sigma, f.position_sigma),
                    &f.point,
                    circles.iter().map(|c| c.radius).fold(0.0, f64::max),
                ),
            ),
            _ => {
                let rms = (circles.iter().map(|c| c.rms * c.rms).sum::<f64>()
                    / circles.len() as f64)
                    .sqrt();
                (
                    Point3::from(center),
                    dir,
                    rms,
                    (f64::INFINITY, f64::INFINITY),
                )
            }
        };
    Some(JointAxisFit {
        point,
        direction,
        pairs: best.pairs.len(),
        flush: best.pairs.iter().filter(|p| p.2).count(),
        radius: circles.iter().map(|c| c.radius).fold(0.0, f64::max),
        rms,
        direction_sigma,
        position_sigma,
        runner_up,
        runner_up_axis,
        circles: (used_parent, used_child),
        rejected,
        cleanest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circle_edges::FeatureKind;

    /// A circle of `radius` about the Z axis at height `z`, its edge points displaced
    /// radially by `bump(angle)` (a clean rim for zero).
    fn rim(radius: f64, z: f64, bump: impl Fn(f64) -> f64) -> CircleEdge {
        let points: Vec<Point3<f64>> = (0..64)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 64.0;
                let r = radius + bump(a);
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect();
        // the circle as a fit of those points would see it: centre pulled by the bump
        let shift = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / 64.0;
        let rms = (points
            .iter()
            .map(|p| ((p.coords - shift).xy().norm() - radius).powi(2))
            .sum::<f64>()
            / 64.0)
            .sqrt();
        CircleEdge {
            center: Point3::from(shift),
            normal: Vector3::z(),
            radius,
            rms,
            points: 64,
            coverage: std::f64::consts::TAU,
            edge_points: points,
            kind: FeatureKind::Edge,
        }
    }

    /// The rims of an Insert, clean on the child, on the parent one clean and one cut by a
    /// beam (its points pushed out over a quarter turn): the axis is the clean rims', not
    /// pulled towards the cut one.
    #[test]
    fn equal_rims_far_apart_on_one_line_are_no_insert() {
        // two tubes of one radius whose far ends share a line (an arm straight at home):
        // the parts do not meet there, so their rims are no mate; one rim of the child
        // near the parent's is
        let cfg = CoaxialConfig {
            angle: 1e-3,
            distance: 1e-6,
            radius: 0.02,
            max_gap: 0.1,
        };
        let parent = vec![rim(0.05, 0.0, |_| 0.0), rim(0.049, -0.001, |_| 0.0)];
        let far = vec![rim(0.05, 0.42, |_| 0.0), rim(0.05, 0.35, |_| 0.0)];
        assert!(joint_axis(&parent, &far, &cfg, None).is_none());
        let mut near = far.clone();
        near.push(rim(0.05, 0.099, |_| 0.0));
        let fit = joint_axis(&parent, &near, &cfg, None).expect("the near rim makes a mate");
        assert!(fit.direction.cross(&Vector3::z()).norm() < 1e-12);
        // the limit is the gap of the nearest pair: just past it, no mate again
        near.pop();
        near.push(rim(0.05, 0.101, |_| 0.0));
        assert!(joint_axis(&parent, &near, &cfg, None).is_none());
    }

    #[test]
    fn a_rim_cut_by_other_material_is_left_out_of_the_fit() {
        let cut = |a: f64| {
            if a < std::f64::consts::FRAC_PI_2 {
                2e-3
            } else {
                0.0
            }
        };
        let parent = vec![rim(0.05, 0.0, |_| 0.0), rim(0.05, -0.01, cut)];
        let child = vec![rim(0.05, 0.0, |_| 0.0)];
        let cfg = CoaxialConfig {
            angle: 1e-3,
            distance: 1e-3,
            radius: 0.02,
            max_gap: 0.1,
        };
        let fit = joint_axis(&parent, &child, &cfg, None).unwrap();
        let off = (fit.point.coords - Vector3::z() * fit.point.z).norm();
        assert!(off < 1e-12, "the axis is {off:e} off");
        assert!(fit.direction.cross(&Vector3::z()).norm() < 1e-12);
        assert_eq!(fit.circles.0, vec![0], "the cut rim is not in the fit");
        assert_eq!(fit.rejected, vec![(true, 1)], "and it is named as left out");
        assert!(fit.rms < 1e-12, "{}", fit.rms);
        assert!(
            fit.direction_sigma < 1e-6 && fit.position_sigma < 1e-6,
            "{fit:?}"
        );
        // with every rim clean nothing is left out
        let clean = vec![rim(0.05, 0.0, |_| 0.0), rim(0.05, -0.01, |_| 0.0)];
        assert!(
            joint_axis(&clean, &child, &cfg, None)
                .unwrap()
                .rejected
                .is_empty()
        );
    }
}
