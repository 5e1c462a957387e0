//! Joint axes from the evidence real meshes carry: coaxial families of circles shared by two
//! consecutive parts (radii may differ: a bore meets a flange or shaft; equal radii are a
//! bonus), ranked by contact (mating features touch along the axis), then assigned along the
//! chain globally so that a family that explains one joint is not taken again by its
//! neighbour. A joint without a family is reported as such, never guessed.

use crate::circle_edges::{CircleEdge, EdgeConfig, FeatureKind, circle_edges_of, face_normals};
use crate::cylinder_patches::cylinder_patches_of;
pub use crate::line_gap::LineOf;
use crate::line_gap::{apart, within};
use dhx_geom::{DisjointSets, fit_coaxial_circles_weighted};
use dhx_mesh::{Part, WeldedMesh};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;
use std::sync::OnceLock;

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

/// What the caller knows of one joint of a chain besides the meshes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct JointPrior {
    /// The axis the joint is expected near (a URDF's; a slide's has no point): only families
    /// within [`EvidenceConfig::hint_angle`] and [`EvidenceConfig::hint_distance`] of it are
    /// its evidence.
    pub expected: Option<ExpectedAxis>,
    /// An axis given outright (an assembly manifest's, to choose among candidates): the
    /// family nearest it is the joint's, whatever its size. Circles within
    /// [`EvidenceConfig::hint_angle`] and [`EvidenceConfig::hint_distance`] of it make
    /// families whatever their size (a bolt pin), farther ones only with a bearing-sized
    /// circle; only when no family lies near it are all pairs compared.
    pub pinned: Option<LineOf>,
    /// The joint turns. A revolute joint free to choose (neither expected nor pinned) never
    /// takes the line of a revolute neighbour: two revolute joints on one line would turn the
    /// part between them twice, so equal circles there are the parts' shape carrying on (tubes
    /// end to end). Of two neighbours that both show one line, the one whose parts show
    /// another axis gives it up.
    pub revolute: bool,
    /// The caller has the joint's axis and needs no evidence (a manifest's slide): it takes
    /// no family, so none of its neighbours' features.
    pub given: bool,
}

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
    /// The features near the mating point that agree at the data's precision, both sides:
    /// the sharp edges fitted (see [`MeshJoint::circle_ids`]) and the surface rings beside
    /// them (fitted only for a side without edges).
    pub features: Vec<Feature>,
    /// Other candidate families that were not taken.
    pub rivals: usize,
    /// Circles found on the parent and the child.
    pub circles: (usize, usize),
    /// Without a family: the parts' mating circles, when they face each other but are not
    /// coaxial (see [`Split`]).
    pub split: Option<Split>,
    /// (parent, child) feature pairs of the fit that touch along the axis (within the
    /// family's distance tolerance): an Insert's flush rims.
    pub flush: usize,
    /// The features fitted, as indices into the parent's and the child's circle lists
    /// ([`BodyFeatures::circles`]); empty for housing cylinders, which are in neither.
    pub circle_ids: (Vec<usize>, Vec<usize>),
    /// Features of the chosen family near the mating point left out of the fit: their
    /// residual over radius is far above the cleanest one's (see `precision::agrees`).
    pub rejected: Vec<Feature>,
    /// The residual over radius of the cleanest feature fitted.
    pub cleanest: f64,
    /// The runner-up family's first estimate of its axis (a point, a unit direction).
    pub rival_axis: Option<LineOf>,
    /// The neighbouring joint (its index) whose line this joint's families gave up: two
    /// revolute joints on one line would turn the part between them twice.
    pub gave_up: Option<usize>,
    /// The neighbouring joint (its index) whose chosen family took this joint's candidate
    /// features (they are on the part the two share).
    pub taken_by: Option<usize>,
    /// Without a family: the smallest axial gap (m) of a coaxial family refused because its
    /// two parts' features lie farther apart than the parts meet, and that limit
    /// ([`EvidenceConfig::max_gap`] of the median part size).
    pub apart: Option<(f64, f64)>,
}

/// The best family of housing cylinders found around a proposed axis: the family, the
/// parent's and the child's cylinders, and the candidates it was preferred to.
type Housing = (Family, Vec<CircleEdge>, Vec<CircleEdge>, Rival);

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
///
/// Only pairs with an `anchor` circle are compared: a family must have a bearing-sized
/// circle on each side (or lie on a given axis), and other circles only join one (a
/// perforated plate's ten thousand holes would otherwise be compared with each other, 5e7
/// pairs).
fn families(
    parent: &[CircleEdge],
    child: &[CircleEdge],
    cfg: &EvidenceConfig,
    (distance, contact): (f64, f64),
    anchor: impl Fn(&CircleEdge) -> bool,
) -> Vec<Family> {
    // union-find over the circles of both parts, joined when coaxial
    let all: Vec<&CircleEdge> = parent.iter().chain(child).collect();
    let mut sets = DisjointSets::new(all.len());
    let big: Vec<bool> = all.iter().map(|c| anchor(c)).collect();
    for i in (0..all.len()).filter(|&i| big[i]) {
        for j in 0..all.len() {
            // each pair once: a big circle with every small one, big ones in order
            if j == i || (big[j] && j < i) {
                continue;
            }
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
    /// Each part's meshes welded, kept only once a pass needs them again (the housing
    /// search of a joint without a family): a million welded triangles are twice the
    /// memory of the features' whole search.
    welded: Vec<OnceLock<Vec<WeldedMesh>>>,
    /// The weld's tolerance (m).
    weld: f64,
    size: f64,
}

impl BodyFeatures {
    /// Each part's circle features (edge loops and surface rings), in part order: the lists
    /// [`MeshJoint::circle_ids`] index.
    pub fn circles(&self) -> &[Vec<CircleEdge>] {
        &self.circles
    }

    /// The circle lists themselves, once no search needs them any more.
    pub fn into_circles(self) -> Vec<Vec<CircleEdge>> {
        self.circles
    }

    /// Part `k`'s meshes welded (as [`body_features`] welded them), welded on first use.
    fn welded(&self, parts: &[Part], k: usize) -> &[WeldedMesh] {
        self.welded[k].get_or_init(|| {
            parts[k]
                .meshes
                .par_iter()
                .map(|m| m.weld(self.weld))
                .collect()
        })
    }
}

/// Finds every part's features (welded by position first, 1e-5 of the median part size).
pub fn body_features(parts: &[Part], cfg: &EvidenceConfig) -> BodyFeatures {
    features_of(parts, cfg, true)
}

/// [`body_features`] of sharp edges only, without smooth surface patches: an exact CAD
/// export bounds every face with sharp edges, so the patches (the costlier half of the
/// search on a fine mesh) are only worth finding where a joint shows no family of edges.
pub fn edge_features(parts: &[Part], cfg: &EvidenceConfig) -> BodyFeatures {
    features_of(parts, cfg, false)
}

fn features_of(parts: &[Part], cfg: &EvidenceConfig, patches: bool) -> BodyFeatures {
    let size = median_size(parts);
    let weld = 1e-5 * size;
    // each mesh welded, searched and let go: parts and meshes are independent
    let circles = parts
        .par_iter()
        .map(|p| {
            p.meshes
                .par_iter()
                .flat_map_iter(|m| {
                    let w = m.weld(weld);
                    // the faces' normals once, for both passes
                    let normals = face_normals(&w.mesh);
                    let mut found = circle_edges_of(&w, &normals, &cfg.edges);
                    if patches {
                        found.extend(cylinder_patches_of(&w, &normals, &cfg.edges));
                    }
                    found
                })
                .collect()
        })
        .collect();
    BodyFeatures {
        circles,
        welded: parts.iter().map(|_| OnceLock::new()).collect(),
        weld,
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
    let priors: Vec<JointPrior> = hints
        .iter()
        .map(|&expected| JointPrior {
            expected,
            ..JointPrior::default()
        })
        .collect();
    chain_joints(features, parts, cfg, &priors)
}

/// The most axes a joint without an expected one searches housings around: its parts'
/// largest features' (a perforated plate's thousand holes would make as many passes).
const PROPOSALS: usize = 8;

/// Two lines within 1e-2 rad and 1e-2 of `size` of each other (unit directions): one line
/// as two fits of different features see it.
fn same_line(a: &LineOf, b: &LineOf, size: f64) -> bool {
    within(a, b, 1e-2_f64.asin(), 1e-2 * size)
}

/// The one joint-evidence engine: the axis of each joint between consecutive `parts` (base
/// to tip) from their features, with what the caller knows of each joint (`priors`, one per
/// joint; missing ones know nothing). Every mesh source comes here: part folders and glTF
/// assemblies (with the manifest's axes pinned and the joints' types), URDF visuals for
/// `dhx check` (with the URDF's axes expected).
///
/// Each joint's candidates are the coaxial families its two parts share; the best-scoring
/// (joint, family) is taken first, then its circles are taken from the neighbours that share
/// a part with it, and its line from a free revolute neighbour (see [`JointPrior::revolute`]).
pub fn chain_joints(
    features: &BodyFeatures,
    parts: &[Part],
    cfg: &EvidenceConfig,
    priors: &[JointPrior],
) -> Vec<MeshJoint> {
    let prior = |k: usize| priors.get(k).copied().unwrap_or_default();
    // free to choose: a revolute joint that neither expects nor is given an axis
    let free = |k: usize| {
        let p = prior(k);
        p.revolute && p.expected.is_none() && p.pinned.is_none() && !p.given
    };
    let (circles, size) = (&features.circles, features.size);
    let distance = cfg.relative * size;
    let contact = cfg.contact * size;
    let n = parts.len().saturating_sub(1);
    let neighbours = |k: usize| {
        [k.checked_sub(1), Some(k + 1)]
            .into_iter()
            .flatten()
            .filter(move |&j| j < n)
    };
    let limit = cfg.max_gap * size;
    let (mut candidates, apart): (Vec<Vec<Family>>, Vec<Option<f64>>) = (0..n)
        .into_par_iter()
        .map(|k| {
            if prior(k).given {
                return (Vec::new(), None);
            }
            let bearing = cfg.min_bearing * parts[k].size().min(parts[k + 1].size());
            // a given axis is confirmed by any circles on it, pins and screw holes too; away
            // from it only bearings make families, as for every other joint (a pinned joint
            // compared every pair: 152 ms where this takes 19 ms for two plates of 972 bolts)
            let pinned = prior(k).pinned;
            let near_pin = |line: &LineOf| {
                pinned
                    .is_some_and(|pin| within(&pin, line, cfg.hint_angle, cfg.hint_distance * size))
            };
            let mut f = families(
                &circles[k],
                &circles[k + 1],
                cfg,
                (distance, contact),
                |c: &CircleEdge| c.radius >= bearing || near_pin(&(c.center, c.normal)),
            );
            if let Some((q, d)) = pinned {
                f.retain(|f| f.gap <= limit);
                if !f.iter().any(|f| near_pin(&f.axis)) {
                    // nothing where the manifest says: its axis is off (or its units), and
                    // the nearest family of any size is taken, with a warning, as before;
                    // only then is every pair compared
                    f = families(
                        &circles[k],
                        &circles[k + 1],
                        cfg,
                        (distance, contact),
                        |_| true,
                    );
                    f.retain(|f| f.gap <= limit);
                }
                // the family nearest the given axis, in angle and in offsets of its radius
                let d = d.normalize();
                let far = |f: &Family| {
                    let (p, e) = f.axis;
                    let radius = f
                        .parent
                        .iter()
                        .map(|&i| circles[k][i].radius)
                        .fold(distance, f64::max);
                    e.cross(&d).norm() + (p - q).cross(&d).norm() / radius
                };
                f.sort_by(|a, b| far(a).total_cmp(&far(b)));
                return (f, None);
            }
            let largest = |ids: &[usize], cs: &[CircleEdge]| {
                ids.iter().map(|&i| cs[i].radius).fold(0.0, f64::max)
            };
            f.retain(|f| {
                largest(&f.parent, &circles[k]) >= bearing
                    && largest(&f.child, &circles[k + 1]) >= bearing
            });
            if let Some((point, direction)) = prior(k).expected {
                f.retain(|f| {
                    // a slide's expected line has no point: its direction alone
                    let (angle, offset) = apart(&(point.unwrap_or(f.axis.0), direction), &f.axis);
                    angle <= cfg.hint_angle && offset <= cfg.hint_distance * size
                });
            }
            // the nearest family refused for lying where the parts do not meet
            let apart = f
                .iter()
                .filter(|f| f.gap > limit)
                .map(|f| f.gap)
                .min_by(f64::total_cmp);
            f.retain(|f| f.gap <= limit);
            (f, apart)
        })
        .unzip();
    // global assignment: the best-scoring (joint, family) first, the nearer the base on a tie
    let mut chosen: Vec<Option<Family>> = vec![None; n];
    let mut rivals = vec![0usize; n];
    let mut runner_up = vec![0.0f64; n];
    let mut rival_axis: Vec<Option<LineOf>> = vec![None; n];
    let mut gave_up: Vec<Option<usize>> = vec![None; n];
    let mut taken_by: Vec<Option<usize>> = vec![None; n];
    // one line, as the families' own tolerances see it: two families closer than this would
    // have been one (a real pair of parallel axes a millimetre apart is two lines)
    let one_line = |a: &LineOf, b: &LineOf| within(a, b, cfg.angle, distance);
    loop {
        let best = (0..n)
            .filter(|&k| chosen[k].is_none())
            .filter_map(|k| candidates[k].first().map(|f| (k, f.score)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let Some((k, _)) = best else { break };
        let line = candidates[k][0].axis;
        // the free neighbours that would lose this line (between two free revolute joints
        // only: a pinned or expected axis is the caller's word, a slide shares lines freely)
        let sharing: Vec<usize> = if free(k) {
            neighbours(k)
                .filter(|&j| free(j) && chosen[j].is_none())
                .collect()
        } else {
            Vec::new()
        };
        if free(k) {
            // a neighbour that shows only this line keeps it when this joint shows another
            let other = candidates[k][1..].iter().any(|f| !one_line(&f.axis, &line));
            let starved = sharing.iter().copied().find(|&j| {
                !candidates[j].is_empty() && candidates[j].iter().all(|f| one_line(&f.axis, &line))
            });
            if let (true, Some(j)) = (other, starved) {
                candidates[k].remove(0);
                candidates[k].retain(|f| !one_line(&f.axis, &line));
                gave_up[k] = Some(j);
                continue;
            }
        }
        let family = candidates[k].remove(0);
        rivals[k] = candidates[k].len();
        runner_up[k] = candidates[k].first().map_or(0.0, |f| f.score);
        rival_axis[k] = candidates[k].first().map(|f| f.axis);
        // the child part's circles are the next joint's parent circles, and vice versa (a
        // pinned neighbour keeps its candidates: the caller placed it); a free revolute
        // neighbour loses this line too, as the parts' shape carrying on, and it is said so
        for j in neighbours(k).filter(|&j| chosen[j].is_none()) {
            let shares = |f: &Family| {
                prior(j).pinned.is_none()
                    && if j > k {
                        f.parent.iter().any(|i| family.child.contains(i))
                    } else {
                        f.child.iter().any(|i| family.parent.contains(i))
                    }
            };
            let on_line = |f: &Family| sharing.contains(&j) && one_line(&f.axis, &family.axis);
            if candidates[j].iter().any(on_line) {
                gave_up[j] = Some(k);
            } else if candidates[j].iter().any(shares) {
                taken_by[j] = Some(k);
            }
            candidates[j].retain(|f| !shares(f) && !on_line(f));
        }
        chosen[k] = Some(family);
    }
    // the lines a free joint without a family must still avoid: its free neighbours'
    let lines: Vec<Vec<LineOf>> = (0..n)
        .map(|k| {
            if !free(k) {
                return Vec::new();
            }
            neighbours(k)
                .filter(|&j| free(j))
                .filter_map(|j| chosen[j].as_ref().map(|f| f.axis))
                .collect()
        })
        .collect();
    let avoided = |k: usize, line: LineOf| {
        let line = (line.0, line.1.normalize());
        lines[k].iter().any(|l| one_line(l, &line))
    };
    (0..n)
        .into_par_iter()
        .map(|k| {
            let (pc, cc) = (&circles[k], &circles[k + 1]);
            let names = (parts[k].name.as_str(), parts[k + 1].name.as_str());
            let rival = Rival {
                score: runner_up[k],
                count: rivals[k],
                axis: rival_axis[k],
            };
            if let Some(f) = &chosen[k] {
                let mut j = joint_of(f, (pc, cc), names, (distance, contact), rival, true);
                j.gave_up = gave_up[k];
                return j;
            }
            // a pinned axis is searched around as an expected one
            let hint = prior(k)
                .expected
                .or(prior(k).pinned.map(|(q, d)| (Some(q), d)));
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
                let hp = housing_cylinders(features.welded(parts, k), (q, d), cfg);
                let hc = housing_cylinders(features.welded(parts, k + 1), (q, d), cfg);
                // housings are the few cylinders around the proposed line: all compared
                let mut f = families(&hp, &hc, cfg, (distance, contact), |_| true);
                f.retain(|f| {
                    !avoided(k, f.axis)
                        && f.gap <= cfg.max_gap * size
                        && within(&(q, d), &f.axis, cfg.hint_angle, cfg.hint_distance * size)
                        && f.parent.iter().any(|&i| hp[i].radius >= bearing)
                        && f.child.iter().any(|&j| hc[j].radius >= bearing)
                });
                if let Some(best) = f.first()
                    && found.as_ref().is_none_or(|b| best.score > b.0.score)
                {
                    let rival = Rival {
                        score: f.get(1).map_or(0.0, |r| r.score),
                        count: f.len() - 1,
                        axis: f.get(1).map(|r| r.axis),
                    };
                    found = Some((best.clone(), hp, hc, rival));
                }
            }
            if let Some((best, hp, hc, rival)) = found {
                let mut j = joint_of(&best, (&hp, &hc), names, (distance, contact), rival, false);
                j.circles = (pc.len(), cc.len());
                j.gave_up = gave_up[k];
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
                flush: 0,
                circle_ids: (Vec::new(), Vec::new()),
                rejected: Vec::new(),
                cleanest: f64::NAN,
                rival_axis: None,
                gave_up: gave_up[k],
                taken_by: taken_by[k],
                apart: apart[k].map(|gap| (gap, limit)),
            }
        })
        .collect()
}

/// The candidates a joint's chosen family was preferred to: the runner-up's score and first
/// estimate of its axis, and how many there were.
#[derive(Debug, Clone, Copy)]
struct Rival {
    score: f64,
    count: usize,
    axis: Option<LineOf>,
}

/// A joint from its chosen family: the axis fitted near the mating point to the features
/// that agree at the data's precision, with its evidence. `indexed`: the circles are the
/// parts' own lists (not housing cylinders found for this joint), so their indices are kept.
fn joint_of(
    f: &Family,
    (pc, cc): (&[CircleEdge], &[CircleEdge]),
    (parent, child): (&str, &str),
    (distance, contact): (f64, f64),
    rival: Rival,
    indexed: bool,
) -> MeshJoint {
    let all: Vec<Member> = f
        .parent
        .iter()
        .map(|&i| (&pc[i], Side::Parent, parent, i))
        .chain(f.child.iter().map(|&j| (&cc[j], Side::Child, child, j)))
        .collect();
    // the mating point: between the two sides' features nearest each other along the
    // family's axis (its first estimate places them well within the contact window)
    let (p0, d0) = f.axis;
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
    let both = |set: &[Member]| {
        set.iter().any(|u| u.1 == Side::Parent) && set.iter().any(|u| u.1 == Side::Child)
    };
    let near: Vec<Member> = all
        .iter()
        .copied()
        .filter(|(c, ..)| (along(c) - best.1).abs() <= window)
        .collect();
    let near = if both(&near) { near } else { all };
    // of those, the ones that agree at the data's own precision: an arc chain of a rim cut
    // by other material, fitted as one circle, is listed, not fitted (unless a side would
    // be left without features)
    let relative = |c: &CircleEdge| c.rms / c.radius;
    let cleanest = near
        .iter()
        .map(|u| relative(u.0))
        .fold(f64::INFINITY, f64::min);
    let (used, rejected): (Vec<Member>, Vec<Member>) = near
        .iter()
        .partition(|u| crate::precision::agrees(u.0.rms, u.0.radius, &u.0.center, cleanest));
    let (used, rejected) = if both(&used) {
        (used, rejected)
    } else {
        (near, Vec::new())
    };
    // fitted: the sharp edges where both sides have them. A surface ring is a patch's
    // boundary, which follows its cylinder only as far as the patch runs unbroken (where
    // other material crosses the face, its ends are arcs at other heights): rings support
    // the family and stand in for edges a side lacks
    let edges: Vec<Member> = used
        .iter()
        .copied()
        .filter(|u| u.0.kind == FeatureKind::Edge)
        .collect();
    let fitted = if both(&edges) { edges } else { used.clone() };
    let (point, direction, rms, (direction_sigma, position_sigma)) = fit_family(&fitted);
    let best = (best.0, (p0 + d0 * best.1 - point).dot(&direction));
    // the axis is written through the contact: its σ across the axis there is the fit
    // point's grown by the direction's over the distance between them
    let position_sigma = position_sigma.hypot(best.1 * direction_sigma);
    let on_axis = |c: &CircleEdge| (c.center - point).dot(&direction);
    let mut flush = 0;
    for a in fitted.iter().filter(|u| u.1 == Side::Parent) {
        for b in fitted.iter().filter(|u| u.1 == Side::Child) {
            if (on_axis(a.0) - on_axis(b.0)).abs() <= distance {
                flush += 1;
            }
        }
    }
    let ids = |side| {
        if indexed {
            fitted.iter().filter(|u| u.1 == side).map(|u| u.3).collect()
        } else {
            Vec::new()
        }
    };
    let feature = |(c, side, part, _): &Member| Feature::of(c, *side, part);
    MeshJoint {
        axis: Some((point, direction)),
        contact: Some(point + direction * best.1),
        gap: f.gap,
        rms,
        direction_sigma,
        position_sigma,
        confidence: f.score / (f.score + rival.score),
        equal_pairs: f.equal_pairs,
        features: used.iter().map(feature).collect(),
        rivals: rival.count,
        circles: (pc.len(), cc.len()),
        split: None,
        flush,
        circle_ids: (ids(Side::Parent), ids(Side::Child)),
        rejected: rejected.iter().map(feature).collect(),
        cleanest,
        rival_axis: rival.axis,
        gave_up: None,
        taken_by: None,
        apart: None,
    }
}

/// A feature of a family: its circle, side, part and index in that part's list.
type Member<'a> = (&'a CircleEdge, Side, &'a str, usize);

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
        Some((Some(q), d)) => within(
            &(q, d),
            &(c.center, c.normal),
            cfg.hint_angle,
            cfg.hint_distance * size,
        ),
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
fn fit_family(used: &[Member]) -> (Point3<f64>, Vector3<f64>, f64, (f64, f64)) {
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
            let sigma = crate::precision::with_vertex_precision(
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

#[cfg(test)]
mod tests {
    use super::*;
    use dhx_mesh::Mesh;

    /// A circle of `radius` about the Z axis at height `z`, its edge points displaced
    /// radially by `bump(angle)` (a clean rim for zero), as a fit of them would see it.
    fn rim(radius: f64, z: f64, bump: impl Fn(f64) -> f64) -> CircleEdge {
        let points: Vec<Point3<f64>> = (0..64)
            .map(|k| {
                let a = f64::from(k) * std::f64::consts::TAU / 64.0;
                let r = radius + bump(a);
                Point3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect();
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

    /// Two parts 0.4 m across (their size sets the tolerances) with the given circles, and
    /// the engine's joint between them.
    fn joint(parent: Vec<CircleEdge>, child: Vec<CircleEdge>) -> MeshJoint {
        let part = |name: &str, z: f64| Part {
            name: name.into(),
            meshes: vec![Mesh {
                positions: vec![Point3::new(-0.2, -0.2, z), Point3::new(0.2, 0.2, z)],
                triangles: Vec::new(),
            }],
        };
        let parts = [part("parent", -0.1), part("child", 0.1)];
        let features = BodyFeatures {
            circles: vec![parent, child],
            welded: vec![OnceLock::new(), OnceLock::new()],
            weld: 1e-6,
            size: parts[0].size(),
        };
        let prior = JointPrior {
            revolute: true,
            ..JointPrior::default()
        };
        chain_joints(&features, &parts, &EvidenceConfig::default(), &[prior]).remove(0)
    }

    /// Equal rims of two tubes whose far ends share a line (an arm straight at home): the
    /// parts do not meet there, so they are no mate; a rim of the child near the parent's
    /// is. The limit is the gap of the nearest pair, a quarter of the median part size.
    #[test]
    fn equal_rims_far_apart_on_one_line_are_no_insert() {
        let size = 0.4f64.hypot(0.4);
        let limit = EvidenceConfig::default().max_gap * size;
        let parent = || vec![rim(0.05, 0.0, |_| 0.0), rim(0.049, -0.001, |_| 0.0)];
        let far = vec![
            rim(0.05, limit + 0.08, |_| 0.0),
            rim(0.05, limit + 0.01, |_| 0.0),
        ];
        assert!(joint(parent(), far.clone()).axis.is_none());
        let mut near = far.clone();
        near.push(rim(0.05, limit - 1e-3, |_| 0.0));
        let (_, d) = joint(parent(), near.clone())
            .axis
            .expect("the near rim makes a mate");
        assert!(d.cross(&Vector3::z()).norm() < 1e-12);
        near.pop();
        near.push(rim(0.05, limit + 1e-3, |_| 0.0));
        let refused = joint(parent(), near);
        assert!(refused.axis.is_none());
        // and the refusal says how far apart they are, against the limit
        let (gap, max) = refused.apart.expect("the refused family is named");
        assert!((gap - (limit + 1e-3)).abs() < 1e-9 && (max - limit).abs() < 1e-12);
    }

    /// The rims of an Insert, clean on the child, on the parent one clean and one cut by a
    /// beam (its points pushed out over a quarter turn): the axis is the clean rims', not
    /// pulled towards the cut one, which is named as left out.
    #[test]
    fn a_rim_cut_by_other_material_is_left_out_of_the_fit() {
        let cut = |a: f64| {
            if a < std::f64::consts::FRAC_PI_2 {
                2e-3
            } else {
                0.0
            }
        };
        let j = joint(
            vec![rim(0.05, 0.0, |_| 0.0), rim(0.05, -0.01, cut)],
            vec![rim(0.05, 0.0, |_| 0.0)],
        );
        let (p, d) = j.axis.unwrap();
        let off = (p.coords - Vector3::z() * p.z).norm();
        assert!(off < 1e-12, "the axis is {off:e} off");
        assert!(d.cross(&Vector3::z()).norm() < 1e-12);
        assert_eq!(
            j.circle_ids,
            (vec![0], vec![0]),
            "the cut rim is not in the fit"
        );
        assert_eq!(j.rejected.len(), 1, "and it is named as left out");
        assert!(j.rejected[0].rms > 1e-4, "{:?}", j.rejected);
        assert!(j.rms < 1e-12, "{}", j.rms);
        assert!(j.direction_sigma < 1e-6 && j.position_sigma < 1e-6, "{j:?}");
        assert_eq!(j.flush, 1);
        // with every rim clean nothing is left out
        let clean = joint(
            vec![rim(0.05, 0.0, |_| 0.0), rim(0.05, -0.01, |_| 0.0)],
            vec![rim(0.05, 0.0, |_| 0.0)],
        );
        assert!(clean.rejected.is_empty());
        assert_eq!(clean.circle_ids, (vec![0, 1], vec![0]));
    }
}
