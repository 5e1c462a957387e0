//! `dhx check`: do a URDF's joints agree with its own CAD meshes? Joint by joint, the URDF's
//! axis against the axis its visual meshes show (coaxial features shared by the two bodies
//! the joint connects), measured where the features mate.

use crate::PipelineError;
use crate::input::{SourceOptions, read_text};
use dhx_cad::{EvidenceConfig, MeshJoint};
use dhx_extract::JointKind;
use dhx_formats::{CheckAxis, CheckDocument, CheckFeature, CheckJoint, CheckSplit, CircleCounts};
use dhx_urdf::Chain;
use nalgebra::{Point3, Vector3};
use std::path::{Path, PathBuf};

/// What the check allows before it flags a joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckTolerance {
    /// Angle (rad) between the URDF axis and the meshes' axis; raised to 5 times the fit's
    /// residual over its largest feature's radius where that is larger.
    pub angle: f64,
    /// Distance (m) of the URDF axis from the meshes' axis at the mating features; also
    /// raised to 5 times the fit's own RMS residual where that is larger.
    pub offset: f64,
}

impl Default for CheckTolerance {
    fn default() -> Self {
        Self {
            angle: 2e-3,
            offset: 5e-4,
        }
    }
}

/// Below this confidence a disagreement is reported as ambiguous rather than flagged.
pub const AMBIGUOUS: f64 = 0.6;

/// The verdict on one joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointVerdict {
    /// Within tolerance.
    Agrees,
    /// The URDF axis is off the meshes' axis.
    Disagrees,
    /// The meshes show no coaxial features for this joint: nothing to check against.
    NoEvidence,
    /// Nothing near the URDF axis, but the two bodies share a coaxial family elsewhere (more
    /// than 0.1 rad or 0.1 of the body size away): either the URDF axis is grossly wrong, or
    /// that family is not the joint (links in line). Fails the check.
    Conflicts,
    /// The URDF axis is off the family taken, but a rival family has nearly as much support
    /// (confidence below 0.6): the meshes cannot say which is the joint.
    Ambiguous,
    /// The two bodies' mating circles face each other at the joint but are not coaxial
    /// ([`dhx_cad::Split`]), and the URDF axis is off at least one of them: the visuals do not
    /// mate where the URDF turns them. Fails the check.
    Misaligned,
}

impl JointVerdict {
    /// Whether this verdict fails the check.
    pub fn fails(self) -> bool {
        matches!(
            self,
            JointVerdict::Disagrees | JointVerdict::Conflicts | JointVerdict::Misaligned
        )
    }

    /// `"agrees"`, `"disagrees"`, `"no evidence"`, `"ambiguous"`, `"conflicts"`,
    /// `"misaligned"`.
    pub fn as_str(self) -> &'static str {
        match self {
            JointVerdict::Agrees => "agrees",
            JointVerdict::Disagrees => "disagrees",
            JointVerdict::NoEvidence => "no evidence",
            JointVerdict::Ambiguous => "ambiguous",
            JointVerdict::Conflicts => "conflicts",
            JointVerdict::Misaligned => "misaligned",
        }
    }
}

/// One joint of the check.
#[derive(Debug, Clone)]
pub struct JointCheck {
    /// The URDF joint.
    pub name: String,
    /// The two bodies (their links).
    pub parent: String,
    /// The child body.
    pub child: String,
    /// The URDF axis (point, unit direction) in the base link frame at home.
    pub urdf: (Point3<f64>, Vector3<f64>),
    /// What the meshes show.
    pub mesh: MeshJoint,
    /// Angle between the axes (rad; NaN without evidence).
    pub angle: f64,
    /// Distance of the URDF axis from the meshes' axis at the mating point (m).
    pub offset: f64,
    /// The offset this joint is allowed (m): the tolerance, or 5 times the fit's residual.
    pub allowed_offset: f64,
    /// The angle this joint is allowed (rad): the tolerance, or 5 times the fit's residual
    /// over its largest feature's radius.
    pub allowed_angle: f64,
    /// The verdict.
    pub verdict: JointVerdict,
}

/// The whole check.
#[derive(Debug, Clone)]
pub struct CheckReport {
    /// The URDF.
    pub file: String,
    /// The chain's base and tip.
    pub chain: (String, String),
    /// Per movable joint.
    pub joints: Vec<JointCheck>,
    /// Visuals skipped and other notes.
    pub notes: Vec<dhx_urdf::UrdfNote>,
}

impl CheckReport {
    /// How many joints had mesh evidence to be checked against.
    pub fn checked(&self) -> usize {
        self.joints
            .iter()
            .filter(|j| j.verdict != JointVerdict::NoEvidence)
            .count()
    }

    /// Whether any joint disagrees with the meshes (or conflicts, or is misaligned).
    pub fn disagrees(&self) -> bool {
        self.joints.iter().any(|j| j.verdict.fails())
    }
}

/// A URDF chain's bodies and the joint axes their meshes show.
#[derive(Debug, Clone)]
pub struct MeshEvidence {
    /// The chain.
    pub chain: Chain,
    /// Its rigid bodies (links joined by fixed joints), base to tip, at the home pose.
    pub bodies: Vec<dhx_mesh::Part>,
    /// Per movable joint, what the meshes show near the URDF's axis.
    pub joints: Vec<MeshJoint>,
    /// Per movable joint, what the meshes show wherever it is (no URDF axis to pick the
    /// family): where this has an axis and `joints` has none, the meshes contradict the URDF.
    pub free: Vec<MeshJoint>,
    /// Visuals skipped.
    pub notes: Vec<dhx_urdf::UrdfNote>,
}

/// The chain's bodies and the meshes' joints, for `dhx check` and `dhx axes --from-meshes`.
///
/// # Errors
/// An unreadable or invalid URDF, an unknown base or tip.
pub fn mesh_evidence(
    path: &Path,
    options: &SourceOptions,
    package_path: &[PathBuf],
) -> Result<MeshEvidence, PipelineError> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let urdf_err = |source| PipelineError::Urdf {
        file: file.clone(),
        source,
    };
    let model = crate::input::read_description(&text, path, options)?;
    let chain = dhx_urdf::select_chain(&model, options.base.as_deref(), options.tip.as_deref())
        .map_err(urdf_err)?;
    // only the chain's bodies are read: a whole robot's other meshes would be wasted work
    let body_of = dhx_urdf::chain_body_of(&model, &chain);
    let scene = dhx_urdf::chain_visual_parts(&model, &chain, path, package_path, |l| {
        body_of.contains_key(l)
    });
    let bodies = dhx_urdf::chain_bodies(&model, &chain, &scene);
    if bodies.iter().all(|b| b.meshes.is_empty()) {
        return Err(PipelineError::Options {
            file,
            why: format!(
                "the chain {} → {} has no visual geometry to check its joints against{}",
                chain.base,
                chain.tip,
                scene
                    .notes
                    .first()
                    .map(|n| format!(" ({n})"))
                    .unwrap_or_default()
            ),
        });
    }
    // the URDF's axes tell which coaxial family is each joint's (in-line links share their
    // long axis as well as a bearing shares its joint's); the axes come from the meshes
    let hints: Vec<_> = chain
        .axes()
        .axes
        .iter()
        .map(|a| {
            let point = (a.kind == JointKind::Revolute).then_some(a.point).flatten();
            Some((point, a.direction))
        })
        .collect();
    let cfg = EvidenceConfig::default();
    let features = dhx_cad::body_features(&bodies, &cfg);
    let joints = dhx_cad::joints_from_features(&features, &bodies, &cfg, &hints);
    let free = dhx_cad::joints_from_features(&features, &bodies, &cfg, &[]);
    Ok(MeshEvidence {
        chain,
        bodies,
        joints,
        free,
        notes: scene.notes,
    })
}

/// Checks each movable joint of the chain against the meshes.
///
/// # Errors
/// As [`mesh_evidence`].
pub fn check_urdf(
    path: &Path,
    options: &SourceOptions,
    package_path: &[PathBuf],
    tol: &CheckTolerance,
) -> Result<CheckReport, PipelineError> {
    let MeshEvidence {
        chain,
        bodies,
        joints: meshes,
        free,
        notes,
    } = mesh_evidence(path, options, package_path)?;
    let axes = chain.axes();
    let joints = axes
        .axes
        .iter()
        .zip(meshes.into_iter().zip(free))
        .enumerate()
        .map(|(k, (a, (near, elsewhere)))| {
            // nothing near the URDF axis, not even mating circles that miss each other, but
            // a family elsewhere: the meshes contradict it
            let split = near.axis.is_none() && near.split.is_some();
            let conflict = near.axis.is_none() && !split && elsewhere.axis.is_some();
            let mesh = if conflict { elsewhere } else { near };
            let urdf = (
                a.point.unwrap_or_else(Point3::origin),
                a.direction.normalize(),
            );
            // a slide's line has no position: only its direction is compared
            let slide = a.kind == JointKind::Prismatic;
            let (angle, offset) = match (mesh.axis, mesh.contact, &mesh.split) {
                (Some((_, d)), Some(c), _) => (
                    angle_between(&d, &urdf.1),
                    if slide {
                        f64::NAN
                    } else {
                        (c - urdf.0).cross(&urdf.1).norm()
                    },
                ),
                // mating circles that miss each other: the URDF axis against the farther
                (None, _, Some(s)) => {
                    let (pa, po) = feature_offset(&urdf, &s.parent);
                    let (ca, co) = feature_offset(&urdf, &s.child);
                    (pa.max(ca), po.max(co))
                }
                _ => (f64::NAN, f64::NAN),
            };
            // a fit is only as good as its features: a coarse or noisy circle of radius r
            // and residual s fixes the axis to about s and its direction to about s / r
            // (to no more than 4 times what was asked: beyond, the meshes cannot check it)
            let (rms, radius) = match &mesh.split {
                Some(s) if split => (
                    s.parent.rms.max(s.child.rms),
                    s.parent.radius.max(s.child.radius),
                ),
                _ => (
                    mesh.rms,
                    mesh.features.iter().map(|f| f.radius).fold(0.0, f64::max),
                ),
            };
            // smooth surfaces alone are held to the tolerance as asked: a coarse housing that
            // is off can neither confirm nor refute (ambiguous, below), and must not agree
            let weak = surfaces_only(&mesh);
            let allowed_offset = if weak {
                tol.offset
            } else {
                tol.offset.max(5.0 * rms).min(4.0 * tol.offset)
            };
            let allowed_angle = if radius > 0.0 && !weak {
                tol.angle.max(5.0 * rms / radius).min(4.0 * tol.angle)
            } else {
                tol.angle
            };
            let verdict = if split {
                if angle <= allowed_angle && offset <= allowed_offset {
                    JointVerdict::Agrees
                } else {
                    JointVerdict::Misaligned
                }
            } else if mesh.axis.is_none() {
                JointVerdict::NoEvidence
            } else if conflict {
                JointVerdict::Conflicts
            } else if angle <= allowed_angle && (slide || offset <= allowed_offset) {
                JointVerdict::Agrees
            } else if mesh.confidence < AMBIGUOUS
                || within_own_precision(angle, offset, slide, rms, radius)
                || weak
            {
                JointVerdict::Ambiguous
            } else {
                JointVerdict::Disagrees
            };
            JointCheck {
                name: a.name.clone(),
                parent: bodies[k].name.clone(),
                child: bodies[k + 1].name.clone(),
                urdf,
                mesh,
                angle,
                offset,
                allowed_offset,
                allowed_angle,
                verdict,
            }
        })
        .collect();
    Ok(CheckReport {
        file: path.display().to_string(),
        chain: (chain.base.clone(), chain.tip.clone()),
        joints,
        notes,
    })
}

/// Whether a joint's evidence is smooth surfaces alone (no sharp circle): a housing's outer
/// cylinder may confirm its joint's axis, but a cosmetic shell, a fairing or a draft need not
/// be coaxial with it, so it cannot refute one.
fn surfaces_only(mesh: &MeshJoint) -> bool {
    !mesh.features.is_empty()
        && mesh
            .features
            .iter()
            .all(|f| f.kind == dhx_cad::FeatureKind::Surface)
}

/// Whether a deviation beyond the (capped) tolerance is still within what the fit itself can
/// tell (5 times its residual, over the radius for the angle): a mesh that coarse can neither
/// confirm nor refute the joint.
fn within_own_precision(angle: f64, offset: f64, slide: bool, rms: f64, radius: f64) -> bool {
    radius > 0.0 && angle <= 5.0 * rms / radius && (slide || offset <= 5.0 * rms)
}

/// The angle between two lines' directions (rad, 0 to π/2: a line has no sense).
fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b).abs())
}

/// A circular feature's axis against a line (point, unit direction): the angle between them
/// and the distance of the feature's centre from the line.
fn feature_offset(line: &(Point3<f64>, Vector3<f64>), f: &dhx_cad::Feature) -> (f64, f64) {
    (
        angle_between(&f.normal, &line.1),
        (f.center - line.0).cross(&line.1).norm(),
    )
}

/// The report as the document `dhx check` writes (`dhx-formats`; SI units, `docs/formats.md`).
pub fn check_document(r: &CheckReport) -> CheckDocument {
    let finite = |v: f64| v.is_finite().then_some(v);
    let p3 = |p: &Point3<f64>| [p.x, p.y, p.z];
    let v3 = |v: &Vector3<f64>| [v.x, v.y, v.z];
    let feature = |f: &dhx_cad::Feature| CheckFeature {
        part: f.part.clone(),
        side: match f.side {
            dhx_cad::Side::Parent => "parent",
            dhx_cad::Side::Child => "child",
        }
        .into(),
        kind: match f.kind {
            dhx_cad::FeatureKind::Edge => "edge",
            dhx_cad::FeatureKind::Surface => "surface",
        }
        .into(),
        center: p3(&f.center),
        normal: v3(&f.normal),
        radius: f.radius,
        rms: f.rms,
        coverage: f.coverage,
    };
    CheckDocument {
        file: r.file.clone(),
        base: r.chain.0.clone(),
        tip: r.chain.1.clone(),
        passed: !r.disagrees(),
        checked: r.checked(),
        joints: r
            .joints
            .iter()
            .map(|j| CheckJoint {
                name: j.name.clone(),
                verdict: j.verdict.as_str().into(),
                parent: j.parent.clone(),
                child: j.child.clone(),
                urdf_axis: CheckAxis {
                    point: p3(&j.urdf.0),
                    direction: v3(&j.urdf.1),
                },
                mesh_axis: j.mesh.axis.map(|(p, d)| CheckAxis {
                    point: p3(&p),
                    direction: v3(&d),
                }),
                contact: j.mesh.contact.as_ref().map(p3),
                angle: finite(j.angle),
                offset: finite(j.offset),
                allowed_offset: j.allowed_offset,
                allowed_angle: j.allowed_angle,
                confidence: j.mesh.confidence,
                gap: finite(j.mesh.gap),
                fit_rms: finite(j.mesh.rms),
                equal_radius_pairs: j.mesh.equal_pairs,
                rival_families: j.mesh.rivals,
                circles: CircleCounts {
                    parent: j.mesh.circles.0,
                    child: j.mesh.circles.1,
                },
                features: j.mesh.features.iter().map(feature).collect(),
                split: j.mesh.split.as_ref().map(|s| CheckSplit {
                    parent: feature(&s.parent),
                    child: feature(&s.child),
                    offset: s.offset,
                    angle: s.angle,
                    gap: s.gap,
                }),
            })
            .collect(),
        notes: r.notes.iter().map(ToString::to_string).collect(),
    }
}
