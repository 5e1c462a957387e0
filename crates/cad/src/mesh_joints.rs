//! Joint axes from the evidence real meshes carry: coaxial families of circles shared by two
//! consecutive parts (radii may differ: a bore meets a flange or shaft; equal radii are a
//! bonus), ranked by contact (mating features touch along the axis), then assigned along the
//! chain globally so that a family that explains one joint is not taken again by its
//! neighbour. A joint without a family is reported as such, never guessed.

use crate::circle_edges::{CircleEdge, EdgeConfig, FeatureKind, circle_edges};
use crate::cylinder_patches::cylinder_patches;
use dhx_geom::{DisjointSets, fit_coaxial_circles_weighted};
use dhx_mesh::{Part, WeldedMesh};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

/// Tolerances of the family search, relative to the parts (scaled by the caller's sizes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvidenceConfig {
    /// Circle-edge search.
    pub edges: EdgeConfig,
    /// Largest angle (rad) between coaxial circles' normals. Default 2e-3.
    pub angle: f64,
    /// Largest distance of a circle's centre from another's axis, as a fraction of the
    /// median part size. Default 1e-3 (0.3 mm on a 0.3 m link): the mating features of two
    /// real exports sit a few tenths of a millimetre apart (a UR5's forearm and wrist 1 bodies
    /// 0.18 mm), well inside what a check of the joint tolerates.
    pub relative: f64,
    /// Radii within this fraction count as equal (a mating shaft and bore). Default 0.02.
    pub equal_radius: f64,
    /// The contact scale: a family whose parts' features are this fraction of the median
    /// part size apart along the axis counts half as much as one that touches. Default 0.05.
    pub contact: f64,
    /// Families whose two parts' features are farther apart along the axis than this
    /// fraction of the median part size do not touch: they are not a joint. Default 0.25.
    pub max_gap: f64,
    /// With an expected axis ([`mesh_joints_near`]): the largest angle (rad) of a family from
    /// it. Default 0.1 (a drawing error, not another feature).
    pub hint_angle: f64,
    /// With an expected axis: the largest distance of a family's centre from its line, as a
    /// fraction of the median part size. Default 0.1.
    pub hint_distance: f64,
    /// A family is a bearing only if each part's largest circle in it is at least this
    /// fraction of the smaller part's size across. Default 0.03: a joint's bearing, shaft or
    /// servo horn spans a good part of its link (a 5 mm horn on a 100 mm link is 0.05); the
    /// 1–3 mm screw holes around it, which share their axes by chance, do not.
    pub min_bearing: f64,
}

impl Default for EvidenceConfig {
    fn default() -> Self {
        Self {
            edges: EdgeConfig::default(),
            angle: 2e-3,
            relative: 1e-3,
            equal_radius: 0.02,
            contact: 0.05,
            max_gap: 0.25,
            hint_angle: 0.1,
            hint_distance: 0.1,
            min_bearing: 0.03,
        }
    }
}

/// An expected axis: a point of its line (none for a slide, whose line has no position) and
/// its direction.
pub type ExpectedAxis = (Option<Point3<f64>>, Vector3<f64>);

/// Which side of a joint a feature is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The part before the joint (towards the base).
    Parent,
    /// The part after it.
    Child,
}

/// One circular feature supporting a joint's axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Feature {
    /// The part it is on.
    pub part: String,
    /// Which side of the joint.
    pub side: Side,
    /// Its centre (m).
    pub center: Point3<f64>,
    /// Its radius (m).
    pub radius: f64,
    /// RMS distance of its edge points from the fitted circle (m).
    pub rms: f64,
    /// The angle its edge covers (2π for a closed loop).
    pub coverage: f64,
    /// An edge loop, or a ring of a cylindrical surface patch.
    pub kind: FeatureKind,
    /// The unit normal of its plane: the axis it shows.
    pub normal: Vector3<f64>,
}

impl Feature {
    fn of(c: &CircleEdge, side: Side, part: &str) -> Self {
        Feature {
            part: part.to_string(),
            side,
            center: c.center,
            radius: c.radius,
            rms: c.rms,
            coverage: c.coverage,
            kind: c.kind,
            normal: c.normal,
        }
    }
}

/// Two equal circular edges, one on each part, facing each other where the joint is (parallel,
/// touching along the axis, overlapping) but not coaxial: the parts' meshes do not mate. A
/// shaft and its bore drawn a millimetre apart are no evidence of where the joint is (which
/// of the two is right?), but they are a finding: reported, never hidden as "no evidence".
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// The parent's circle.
    pub parent: Feature,
    /// The child's circle.
    pub child: Feature,
    /// Distance between the two circles' axes, at the child's circle (m).
    pub offset: f64,
    /// Angle between their normals (rad).
    pub angle: f64,
    /// Their distance along the axis (m).
    pub gap: f64,
}

/// A joint's axis as the meshes show it, with its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshJoint {
    /// The axis (point, unit direction), or `None` when the meshes show no coaxial features.
    pub axis: Option<(Point3<f64>, Vector3<f64>)>,
    /// The mating point: on the axis, between the two parts' nearest features.
    pub contact: Option<Point3<f64>>,
    /// The axial gap between those features (m).
    pub gap: f64,
    /// RMS distance of every edge point of the family from the fitted axis's circles (m).
    pub rms: f64,
    /// 1σ of the axis direction (rad): its fit's covariance with the vertices' own
    /// precision added; infinite without a fit.
    pub direction_sigma: f64,
    /// 1σ of the axis position across it at `contact`, where the axis is written (m):
    /// the fit's at its own point, grown by the direction's σ over the distance to the
    /// contact.
    pub position_sigma: f64,
    /// Share of this joint's candidate support that the chosen family has (1: no rival;
    /// 0.5: a tie; 0: no evidence).
    pub confidence: f64,
    /// Pairs of equal radius (shaft and bore) in the family.
    pub equal_pairs: usize,
    /// The features used, both sides.
    pub features: Vec<Feature>,
    /// Other candidate families that were not taken.
    pub rivals: usize,
    /// Circles found on the parent and the child.
    pub circles: (usize, usize),
    /// Without a family: the parts' mating circles, when they face each other but are not
    /// coaxial (see [`Split`]).
    pub split: Option<Split>,
}

/// The best family of housing cylinders found around a proposed axis: the family, the
/// parent's and the child's cylinders, the runner-up's score and the number of rivals.
type Housing = (Family, Vec<CircleEdge>, Vec<CircleEdge>, f64, usize);

/// A candidate family of one joint.
#[derive(Debug, Clone)]
struct Family {
    parent: Vec<usize>,
    child: Vec<usize>,
    score: f64,
    gap: f64,
    equal_pairs: usize,
    /// A first estimate of its axis: the mean of its circles' centres and normals.
    axis: (Point3<f64>, Vector3<f64>),
}

fn coaxial(a: &CircleEdge, b: &CircleEdge, angle: f64, distance: f64) -> bool {
    let max_angle = angle.max(3.0 * (a.rms / a.radius + b.rms / b.radius));
    let max_distance = distance.max(3.0 * (a.rms + b.rms));
    let cross = a.normal.cross(&b.normal).norm();
    if cross.atan2(a.normal.dot(&b.normal).abs()) > max_angle {
        return false;
    }
    let off = |p: &CircleEdge, q: &CircleEdge| (q.center - p.center).cross(&p.normal).norm();
    off(a, b) <= max_distance && off(b, a) <= max_distance
}

/// The coaxial families between two parts' circles, each with circles on both sides.
fn families(
    parent: &[CircleEdge],
    child: &[CircleEdge],
    cfg: &EvidenceConfig,
    distance: f64,
    contact: f64,
) -> Vec<Family> {
    // union-find over all circles of both parts, joined when coaxial
    let all: Vec<&CircleEdge> = parent.iter().chain(child).collect();
    let mut sets = DisjointSets::new(all.len());
    for i in 0..all.len() {
        for j in i + 1..all.len() {
            if coaxial(all[i], all[j], cfg.angle, distance) {
                sets.join(i, j);
            }
        }
    }
    // each family as (parent circles, child circles), in a fixed order
    let groups = sets.groups().into_iter().map(|g| {
        let (p, c): (Vec<usize>, Vec<usize>) = g.into_iter().partition(|&i| i < parent.len());
        (
            p,
            c.into_iter().map(|i| i - parent.len()).collect::<Vec<_>>(),
        )
    });
    let mut out: Vec<Family> = groups
        .filter(|(p, c)| !p.is_empty() && !c.is_empty())
        .map(|(p, c)| {
            let n = parent[p[0]].normal;
            let mut gap = f64::INFINITY;
            let mut equal_pairs = 0;
            for &i in &p {
                for &j in &c {
                    let (a, b) = (&parent[i], &child[j]);
                    gap = gap.min((b.center - a.center).dot(&n).abs());
                    let r = a.radius.max(b.radius);
                    if (a.radius - b.radius).abs() <= cfg.equal_radius * r + distance {
                        equal_pairs += 1;
                    }
                }
            }
            // support: each side's circles by radius and coverage, the weaker side counting
            // (a joint needs features on both parts)
            let side = |ids: &[usize], cs: &[CircleEdge]| {
                ids.iter()
                    .map(|&k| {
                        // a surface ring only supports: half the weight of an edge
                        let w = if cs[k].kind == FeatureKind::Surface {
                            0.5
                        } else {
                            1.0
                        };
                        w * cs[k].radius * (cs[k].coverage / std::f64::consts::TAU).min(1.0)
                    })
                    .sum::<f64>()
            };
            let support = side(&p, parent).min(side(&c, child));
            let bonus = if equal_pairs > 0 { 2.0 } else { 1.0 };
            let members = p
                .iter()
                .map(|&i| &parent[i])
                .chain(c.iter().map(|&j| &child[j]));
            let (sum_c, sum_n, count) = members.fold(
                (Vector3::zeros(), Vector3::zeros(), 0.0),
                |(sc, sn, k), e| {
                    (
                        sc + e.center.coords,
                        sn + e.normal * e.normal.dot(&n).signum(),
                        k + 1.0,
                    )
                },
            );
            Family {
                axis: (Point3::from(sum_c / count), sum_n.normalize()),
                score: support * bonus / (1.0 + gap / contact),
                parent: p,
                child: c,
                gap,
                equal_pairs,
            }
        })
        .collect();
    out.sort_by(|a, b| b.score.total_cmp(&a.score));
    out
}

/// The median of the parts' sizes (m): the scale of the tolerances.
fn median_size(parts: &[Part]) -> f64 {
    let mut s: Vec<f64> = parts.iter().map(Part::size).filter(|s| *s > 0.0).collect();
    s.sort_by(f64::total_cmp);
    s.get(s.len() / 2).copied().unwrap_or(1.0)
}

/// The axis of each joint between consecutive `parts` (base to tip), from their meshes.
pub fn mesh_joints(parts: &[Part], cfg: &EvidenceConfig) -> Vec<MeshJoint> {
    mesh_joints_near(parts, cfg, &[])
}

/// [`mesh_joints`] where each joint may come with an expected axis (a URDF's): only feature
/// families within [`EvidenceConfig::hint_angle`] of its direction and
/// [`EvidenceConfig::hint_distance`] of its line (when it has a point; a slide's line has
/// none) are its evidence. Two in-line links' end circles share the links' long axis as
/// convincingly as a bearing shares a joint's; the expected axis tells them apart, and the
/// axis itself still comes from the meshes alone.
pub fn mesh_joints_near(
    parts: &[Part],
    cfg: &EvidenceConfig,
    hints: &[Option<ExpectedAxis>],
) -> Vec<MeshJoint> {
    joints_from_features(&body_features(parts, cfg), parts, cfg, hints)
}

/// The circle features of each part (edge loops and surface rings), found once for any
/// number of joint searches.
#[derive(Debug, Clone)]
pub struct BodyFeatures {
    circles: Vec<Vec<CircleEdge>>,
    /// Each part's meshes, welded once for every pass that reads them.
    welded: Vec<Vec<WeldedMesh>>,
    size: f64,
}

/// Finds every part's features (welded by position first, 1e-5 of the median part size).
pub fn body_features(parts: &[Part], cfg: &EvidenceConfig) -> BodyFeatures {
    let size = median_size(parts);
    let weld = 1e-5 * size;
    let welded: Vec<Vec<WeldedMesh>> = parts
        .par_iter()
        .map(|p| p.meshes.par_iter().map(|m| m.weld(weld)).collect())
        .collect();
    let circles = welded
        .par_iter()
        .map(|meshes| {
            meshes
                .par_iter()
                .flat_map_iter(|w| {
                    let mut found = circle_edges(w, &cfg.edges);
                    found.extend(cylinder_patches(w, &cfg.edges));
                    found
                })
                .collect()
        })
        .collect();
    BodyFeatures {
        circles,
        welded,
        size,
    }
}

/// [`mesh_joints_near`] on features already found.
pub fn joints_from_features(
    features: &BodyFeatures,
    parts: &[Part],
    cfg: &EvidenceConfig,
    hints: &[Option<ExpectedAxis>],
) -> Vec<MeshJoint> {
    joints_from_features_avoiding(features, parts, cfg, hints, &[])
}

/// A line (a point, a direction).
type LineOf = (Point3<f64>, Vector3<f64>);

/// The most axes a joint without an expected one searches housings around: its parts'
/// largest features' (a perforated plate's thousand holes would make as many passes).
const PROPOSALS: usize = 8;

/// [`mesh_joints_near`] where a joint may also come with lines its axis must not be: its
/// revolute neighbours', which a revolute joint cannot share (within
/// [`EvidenceConfig::hint_angle`] and [`EvidenceConfig::hint_distance`] of the line); the
/// caller knows the joints' types.
pub fn mesh_joints_avoiding(
    parts: &[Part],
    cfg: &EvidenceConfig,
    hints: &[Option<ExpectedAxis>],
    avoid: &[Vec<LineOf>],
) -> Vec<MeshJoint> {
    joints_from_features_avoiding(&body_features(parts, cfg), parts, cfg, hints, avoid)
}

/// Two lines within 1e-2 rad and 1e-2 of `size` of each other (unit directions).
fn same_line(a: &LineOf, b: &LineOf, size: f64) -> bool {
    let off = b.0 - a.0;
    a.1.cross(&b.1).norm() <= 1e-2 && (off - a.1 * off.dot(&a.1)).norm() <= 1e-2 * size
}

/// [`mesh_joints_avoiding`] on features already found.
fn joints_from_features_avoiding(
    features: &BodyFeatures,
    parts: &[Part],
    cfg: &EvidenceConfig,
    hints: &[Option<ExpectedAxis>],
    avoid: &[Vec<LineOf>],
) -> Vec<MeshJoint> {
    // near a line to avoid is on it: within the hint's angle and distance, a family a
    // sloppy fit tilts off the line is still that line
    let avoided = |k: usize, (p, n): LineOf| {
        avoid.get(k).is_some_and(|lines| {
            lines.iter().any(|&(q, d)| {
                let (d, n) = (d.normalize(), n.normalize());
                let off = p - q;
                d.cross(&n).norm() <= cfg.hint_angle.sin()
                    && (off - d * off.dot(&d)).norm() <= cfg.hint_distance * features.size
            })
        })
    };
    let (circles, size) = (&features.circles, features.size);
    let distance = cfg.relative * size;
    let contact = cfg.contact * size;
    let n = parts.len().saturating_sub(1);
    let mut candidates: Vec<Vec<Family>> = (0..n)
        .into_par_iter()
        .map(|k| {
            let mut f = families(&circles[k], &circles[k + 1], cfg, distance, contact);
            f.retain(|f| f.gap <= cfg.max_gap * size);
            let bearing = cfg.min_bearing * parts[k].size().min(parts[k + 1].size());
            let largest = |ids: &[usize], cs: &[CircleEdge]| {
                ids.iter().map(|&i| cs[i].radius).fold(0.0, f64::max)
            };
            f.retain(|f| {
                largest(&f.parent, &circles[k]) >= bearing
                    && largest(&f.child, &circles[k + 1]) >= bearing
            });
            f.retain(|f| !avoided(k, f.axis));
            if let Some(Some((point, direction))) = hints.get(k) {
                let d = direction.normalize();
                f.retain(|f| {
                    let (p, n) = f.axis;
                    let near_line =
                        point.is_none_or(|q| (p - q).cross(&d).norm() <= cfg.hint_distance * size);
                    n.cross(&d).norm().atan2(n.dot(&d).abs()) <= cfg.hint_angle && near_line
                });
            }
            f
        })
        .collect();
    // global assignment: the best-scoring (joint, family) first; its circles are then taken
    // from the neighbouring joints that share a part with it
    let mut chosen: Vec<Option<Family>> = vec![None; n];
    let mut rivals = vec![0usize; n];
    let mut runner_up = vec![0.0f64; n];
    loop {
        let best = (0..n)
            .filter(|&k| chosen[k].is_none())
            .filter_map(|k| candidates[k].first().map(|f| (k, f.score)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let Some((k, _)) = best else { break };
        let family = candidates[k].remove(0);
        rivals[k] = candidates[k].len();
        runner_up[k] = candidates[k].first().map_or(0.0, |f| f.score);
        // the child part's circles are the next joint's parent circles, and vice versa
        if k + 1 < n {
            candidates[k + 1].retain(|f| !f.parent.iter().any(|i| family.child.contains(i)));
        }
        if k > 0 {
            candidates[k - 1].retain(|f| !f.child.iter().any(|i| family.parent.contains(i)));
        }
        chosen[k] = Some(family);
    }
    (0..n)
        .map(|k| {
            let (pc, cc) = (&circles[k], &circles[k + 1]);
            let names = (parts[k].name.as_str(), parts[k + 1].name.as_str());
            if let Some(f) = &chosen[k] {
                return joint_of(f, (pc, cc), names, contact, runner_up[k], rivals[k]);
            }
            let hint = hints.get(k).copied().flatten();
            // sharp circles that miss each other say more than smooth surfaces can
            let split = split_mate((pc, cc), (&parts[k], &parts[k + 1]), cfg, size, hint);
            // smooth housings show no sharp circle: their cylindrical surfaces around the
            // expected axis, fitted freely, may still share one. Without an expected axis
            // the largest features of the two parts propose one each (not on a line the
            // joint must avoid), at most PROPOSALS: each is a pass over both parts' faces
            let bearing = cfg.min_bearing * parts[k].size().min(parts[k + 1].size());
            let proposals: Vec<(Point3<f64>, Vector3<f64>)> = match (&split, hint) {
                (None, Some((Some(q), d))) => vec![(q, d.normalize())],
                (None, None) => {
                    let mut by_size: Vec<&CircleEdge> = pc
                        .iter()
                        .chain(cc.iter())
                        .filter(|c| c.radius >= bearing)
                        .collect();
                    by_size.sort_by(|a, b| b.radius.total_cmp(&a.radius));
                    let mut out: Vec<LineOf> = Vec::new();
                    for c in by_size {
                        if out.len() == PROPOSALS {
                            break;
                        }
                        let line = (c.center, c.normal.normalize());
                        if !out.iter().any(|o| same_line(o, &line, size)) && !avoided(k, line) {
                            out.push(line);
                        }
                    }
                    out
                }
                _ => Vec::new(),
            };
            let mut found: Option<Housing> = None;
            for (q, d) in proposals {
                let hp = housing_cylinders(&features.welded[k], (q, d), cfg);
                let hc = housing_cylinders(&features.welded[k + 1], (q, d), cfg);
                let mut f = families(&hp, &hc, cfg, distance, contact);
                f.retain(|f| {
                    let (p, n) = f.axis;
                    !avoided(k, f.axis)
                        && f.gap <= cfg.max_gap * size
                        && n.cross(&d).norm().atan2(n.dot(&d).abs()) <= cfg.hint_angle
                        && (p - q).cross(&d).norm() <= cfg.hint_distance * size
                        && f.parent.iter().any(|&i| hp[i].radius >= bearing)
                        && f.child.iter().any(|&j| hc[j].radius >= bearing)
                });
                if let Some(best) = f.first()
                    && found.as_ref().is_none_or(|b| best.score > b.0.score)
                {
                    let runner = f.get(1).map_or(0.0, |r| r.score);
                    let rivals = f.len() - 1;
                    found = Some((best.clone(), hp, hc, runner, rivals));
                }
            }
            if let Some((best, hp, hc, runner, rivals)) = found {
                let mut j = joint_of(&best, (&hp, &hc), names, contact, runner, rivals);
                j.circles = (pc.len(), cc.len());
                return j;
            }
            MeshJoint {
                axis: None,
                contact: None,
                gap: f64::NAN,
                rms: f64::NAN,
                direction_sigma: f64::INFINITY,
                position_sigma: f64::INFINITY,
                confidence: 0.0,
                equal_pairs: 0,
                features: Vec::new(),
                rivals: 0,
                circles: (pc.len(), cc.len()),
                split,
            }
        })
        .collect()
}

/// A joint from its chosen family: the axis fitted near the mating point, with its evidence.
fn joint_of(
    f: &Family,
    (pc, cc): (&[CircleEdge], &[CircleEdge]),
    (parent, child): (&str, &str),
    contact: f64,
    runner_up: f64,
    rivals: usize,
) -> MeshJoint {
    let all: Vec<(&CircleEdge, Side, &str)> = f
        .parent
        .iter()
        .map(|&i| (&pc[i], Side::Parent, parent))
        .chain(f.child.iter().map(|&j| (&cc[j], Side::Child, child)))
        .collect();
    // the mating point: between the two sides' features nearest each other along the
    // family's axis
    let (p0, d0, ..) = fit_family(&all);
    let along = |c: &CircleEdge| (c.center - p0).dot(&d0);
    let mut best = (f64::INFINITY, 0.0);
    for &i in &f.parent {
        for &j in &f.child {
            let (a, b) = (along(&pc[i]), along(&cc[j]));
            if (a - b).abs() < best.0 {
                best = ((a - b).abs(), (a + b) / 2.0);
            }
        }
    }
    // the joint is where the parts mate: features far along the axis (a base's mounting
    // flange, the far end of a link) share the line only as well as the parts were
    // modelled, so the axis is fitted to the features near the contact
    let window = contact.max(best.0);
    let near: Vec<(&CircleEdge, Side, &str)> = all
        .iter()
        .copied()
        .filter(|(c, ..)| (along(c) - best.1).abs() <= window)
        .collect();
    let sides = |side| near.iter().filter(|u| u.1 == side).count();
    let used = if sides(Side::Parent) > 0 && sides(Side::Child) > 0 {
        near
    } else {
        all
    };
    let (point, direction, rms, (direction_sigma, position_sigma)) = fit_family(&used);
    let best = (best.0, (p0 + d0 * best.1 - point).dot(&direction));
    // the axis is written through the contact: its σ across the axis there is the fit
    // point's grown by the direction's over the distance between them
    let position_sigma = position_sigma.hypot(best.1 * direction_sigma);
    MeshJoint {
        axis: Some((point, direction)),
        contact: Some(point + direction * best.1),
        gap: f.gap,
        rms,
        direction_sigma,
        position_sigma,
        confidence: f.score / (f.score + runner_up),
        equal_pairs: f.equal_pairs,
        features: used
            .iter()
            .map(|(c, side, part)| Feature::of(c, *side, part))
            .collect(),
        rivals,
        circles: (pc.len(), cc.len()),
        split: None,
    }
}

/// A housing surface fitted: its axis direction, its section, the arc it covers, its vertices.
type HousingFit = (Vector3<f64>, dhx_geom::Circle, f64, Vec<Point3<f64>>);

/// How far (rad) a housing face's normal may lean off perpendicular to the expected axis,
/// and off radial: decimated and coarse surfaces do not follow their cylinder exactly.
const HOUSING_NORMAL: f64 = 0.05;

/// How far (rad) from radial about the expected axis a face may point to be considered at
/// all: the axis may be off by what the check is to find (2 mm on a 50 mm housing is 0.04).
const HOUSING_SEARCH: f64 = 0.15;

/// Fewest faces a housing surface needs.
const HOUSING_FACES: usize = 24;

/// The cylindrical surfaces of a part around an expected axis (point, direction): faces
/// whose normals are perpendicular to it and point about radially from it, grouped by their
/// distance from it (within 1 %), each group fitted freely as a cylinder (its axis the
/// direction its normals are perpendicular to, its section by least squares) and refitted
/// on the faces that fit agrees with; each such surface stands as two circle features at
/// its ends (supporting evidence, half weight). The expected axis only picks the faces.
fn housing_cylinders(
    meshes: &[WeldedMesh],
    (q, d): (Point3<f64>, Vector3<f64>),
    cfg: &EvidenceConfig,
) -> Vec<CircleEdge> {
    let d = d.normalize();
    let mut out = Vec::new();
    for w in meshes {
        let m = &w.mesh;
        // (unit normal, centroid, triangle) of every face with an area
        let faces: Vec<(Vector3<f64>, Point3<f64>, usize)> = m
            .triangles
            .iter()
            .enumerate()
            .filter_map(|(i, t)| {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                let n = (b - a).cross(&(c - a)).try_normalize(0.0)?;
                Some((n, Point3::from((a.coords + b.coords + c.coords) / 3.0), i))
            })
            .collect();
        let select = |(p, n): (Point3<f64>, Vector3<f64>), lean: f64, band: Option<(f64, f64)>| {
            let (sin_l, cos_l) = (HOUSING_NORMAL.sin(), lean.cos());
            (0..faces.len())
                .filter(|&k| {
                    let (fnorm, c, _) = faces[k];
                    if fnorm.dot(&n).abs() > sin_l {
                        return false;
                    }
                    let v = c - p;
                    let radial = v - n * v.dot(&n);
                    let rho = radial.norm();
                    rho > 0.0
                        && fnorm.dot(&radial).abs() >= cos_l * rho
                        && band.is_none_or(|(r, tol)| (rho - r).abs() <= tol)
                })
                .collect::<Vec<usize>>()
        };
        let rho = |k: usize, (p, n): (Point3<f64>, Vector3<f64>)| {
            let v = faces[k].1 - p;
            (v - n * v.dot(&n)).norm()
        };
        let mut picked = select((q, d), HOUSING_SEARCH, None);
        picked.sort_by(|&a, &b| rho(a, (q, d)).total_cmp(&rho(b, (q, d))));
        // groups of faces at one distance from the axis
        let groups: Vec<Vec<usize>> = picked
            .chunk_by(|&a, &b| rho(b, (q, d)) - rho(a, (q, d)) <= 0.01 * rho(b, (q, d)))
            .filter(|g| g.len() >= HOUSING_FACES)
            .map(<[usize]>::to_vec)
            .collect();
        for g in groups {
            let fit = |ids: &[usize]| -> Option<HousingFit> {
                let normals: Vec<Vector3<f64>> = ids.iter().map(|&k| faces[k].0).collect();
                let axis = crate::cylinder_patches::common_perpendicular(&normals)?;
                let axis = if axis.dot(&d) < 0.0 { -axis } else { axis };
                let mut vs: Vec<u32> = ids.iter().flat_map(|&k| m.triangles[faces[k].2]).collect();
                vs.sort_unstable();
                vs.dedup();
                let pts: Vec<Point3<f64>> = vs.iter().map(|&v| m.positions[v as usize]).collect();
                let (circle, coverage) = crate::cylinder_patches::section(&pts, &axis, &cfg.edges)?;
                Some((axis, circle, coverage, pts))
            };
            let Some((axis, first, ..)) = fit(&g) else {
                continue;
            };
            // faces' centroids lie inside the circle through their vertices (by the facets'
            // sagitta): the band is about the group's median centroid distance
            let mut rhos: Vec<f64> = g.iter().map(|&k| rho(k, (first.center, axis))).collect();
            rhos.sort_by(f64::total_cmp);
            let middle = rhos[rhos.len() / 2];
            let tol = (3.0 * first.rms).max(1e-3 * first.radius);
            let again = select((first.center, axis), HOUSING_NORMAL, Some((middle, tol)));
            if again.len() < HOUSING_FACES {
                continue;
            }
            let Some((axis, circle, coverage, pts)) = fit(&again) else {
                continue;
            };
            out.extend(crate::cylinder_patches::end_rings(
                &pts, &axis, &circle, coverage, &cfg.edges,
            ));
        }
    }
    out
}

/// The largest misalignment of a split mate, as a fraction of the circles' radius: beyond,
/// two equal circles do not overlap enough to be one shaft and its bore.
const SPLIT_OVERLAP: f64 = 0.1;

/// The smallest radius of a split mate's circles, as a fraction of the smaller part's size: a
/// joint's bearing spans its link's cross-section; screw holes and fillets do not.
const SPLIT_RADIUS: f64 = 0.1;

/// The parts' mating circles when no coaxial family joins them ([`Split`]): whole (at least
/// half) sharp-edged circles of equal radius on either side, parallel, touching along the
/// axis and overlapping across it, farther apart than a family tolerates, and near the
/// expected axis when there is one. A slide's axis has no line for them to be near: none.
fn split_mate(
    (pc, cc): (&[CircleEdge], &[CircleEdge]),
    (parent, child): (&Part, &Part),
    cfg: &EvidenceConfig,
    size: f64,
    hint: Option<ExpectedAxis>,
) -> Option<Split> {
    if matches!(hint, Some((None, _))) {
        return None;
    }
    let min_radius = SPLIT_RADIUS * parent.size().min(child.size());
    let near_hint = |c: &CircleEdge| match hint {
        Some((Some(q), d)) => {
            let d = d.normalize();
            c.normal.cross(&d).norm().atan2(c.normal.dot(&d).abs()) <= cfg.hint_angle
                && (c.center - q).cross(&d).norm() <= cfg.hint_distance * size
        }
        _ => true,
    };
    let usable = |c: &&CircleEdge| {
        c.kind == FeatureKind::Edge
            && c.coverage >= std::f64::consts::PI
            && c.radius >= min_radius
            && near_hint(c)
    };
    let mut best: Option<(f64, Split)> = None;
    for a in pc.iter().filter(usable) {
        for b in cc.iter().filter(usable) {
            let r = a.radius.max(b.radius);
            if (a.radius - b.radius).abs() > cfg.equal_radius * r {
                continue;
            }
            let angle = a
                .normal
                .cross(&b.normal)
                .norm()
                .atan2(a.normal.dot(&b.normal).abs());
            if angle > 5.0 * cfg.angle.max(3.0 * (a.rms / a.radius + b.rms / b.radius)) {
                continue;
            }
            let v = b.center - a.center;
            let gap = v.dot(&a.normal).abs();
            let offset = v.cross(&a.normal).norm();
            // coaxial pairs are a family's business (or were taken by a neighbour's)
            let coaxial = offset <= (cfg.relative * size).max(3.0 * (a.rms + b.rms));
            if coaxial || offset > SPLIT_OVERLAP * r || gap > cfg.contact * size {
                continue;
            }
            // the largest circles, then the nearest
            let rank = r / (1.0 + gap / (cfg.contact * size));
            if best.as_ref().is_none_or(|(s, _)| rank > *s) {
                best = Some((
                    rank,
                    Split {
                        parent: Feature::of(a, Side::Parent, &parent.name),
                        child: Feature::of(b, Side::Child, &child.name),
                        offset,
                        angle,
                        gap,
                    },
                ));
            }
        }
    }
    best.map(|(_, s)| s)
}

/// One geometric fit of the axis to the edge points of a family's circles, each weighted by
/// what it can tell (1/σ², σ its fit residual, at least 1e-6 of its radius; surface rings,
/// which only support, at half weight), started from their radius-weighted mean normal and
/// centroid.
/// The family's axis (point, direction), its residual and its 1σ (direction, position).
fn fit_family(used: &[(&CircleEdge, Side, &str)]) -> (Point3<f64>, Vector3<f64>, f64, (f64, f64)) {
    let feats: Vec<&CircleEdge> = used.iter().map(|u| u.0).collect();
    let n0 = feats[0].normal;
    let dir = feats
        .iter()
        .fold(Vector3::zeros(), |s, c| {
            s + c.normal * c.normal.dot(&n0).signum() * c.radius
        })
        .normalize();
    let center = Point3::from(
        feats
            .iter()
            .fold(Vector3::zeros(), |s, c| s + c.center.coords)
            / feats.len() as f64,
    );
    let points: Vec<Vec<Point3<f64>>> = feats.iter().map(|c| c.edge_points.clone()).collect();
    let weights: Vec<f64> = feats
        .iter()
        .map(|c| {
            let sigma = c.rms.max(1e-6 * c.radius);
            let support = if c.kind == FeatureKind::Surface {
                0.5
            } else {
                1.0
            };
            // a partial arc pins its plane and centre worse than a whole circle
            let arc = (c.coverage / std::f64::consts::TAU).min(1.0);
            support * arc * arc / (sigma * sigma)
        })
        .collect();
    match fit_coaxial_circles_weighted(&points, &weights, center, dir) {
        Ok(f) if f.rms.is_finite() => {
            let d = if f.direction.dot(&dir) < 0.0 {
                -f.direction
            } else {
                f.direction
            };
            let sigma = crate::pair_coaxial::with_vertex_precision(
                (f.direction_sigma, f.position_sigma),
                &f.point,
                feats.iter().map(|c| c.radius).fold(0.0, f64::max),
            );
            (f.point, d, f.rms, sigma)
        }
        _ => {
            let rms =
                (feats.iter().map(|c| c.rms * c.rms).sum::<f64>() / feats.len() as f64).sqrt();
            (center, dir, rms, (f64::INFINITY, f64::INFINITY))
        }
    }
}
