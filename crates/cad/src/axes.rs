//! Assemblies to ordered joint axes: each part's features, the one evidence engine
//! ([`crate::chain_joints`]) over the chain with the manifest's axes pinned and its joint
//! types, the axis sense, the tool point.

use crate::CadError;
use crate::circle_edges::{CircleEdge, FeatureKind};
use crate::error::Refusal;
use crate::joint_fit::JointAxisFit;
use crate::mesh_joints::{
    EvidenceConfig, JointPrior, Side, body_features, chain_joints, edge_features,
};
use crate::note::CadNote;
use dhx_extract::{JointAxis, RobotAxes, Tool};
use dhx_mesh::{Assembly, JointSpec, ManifestJoint, Part};
use nalgebra::{Point3, Vector3};
use rayon::prelude::*;

/// Options of the axis search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssemblyConfig {
    /// The evidence engine's tolerances (feature search, coaxial families, contact).
    pub evidence: EvidenceConfig,
    /// Distances below this fraction of the median part size count as zero (flush mating
    /// features, a flange circle on the last axis). Default 1e-4: f32 exports of exact
    /// geometry agree to ~1e-7 of their size.
    pub relative: f64,
    /// Largest angle (rad) between the last axis and a flange circle's normal. Default 1e-3.
    pub angle: f64,
}

impl Default for AssemblyConfig {
    fn default() -> Self {
        Self {
            evidence: EvidenceConfig::default(),
            relative: 1e-4,
            angle: 1e-3,
        }
    }
}

/// The joint axes found and their evidence.
#[derive(Debug, Clone)]
pub struct CadAxes {
    /// The axes and the tool point.
    pub axes: RobotAxes,
    /// Per joint, the evidence.
    pub evidence: Vec<JointAxisFit>,
    /// Per part, the circles found.
    pub circles: Vec<Vec<CircleEdge>>,
    /// Ambiguities, unit guesses, the flange taken as tool point.
    pub warnings: Vec<CadNote>,
}

/// The joints an assembly shows, each found or missing.
#[derive(Debug)]
pub struct FoundCadAxes {
    /// Per joint, its axis and evidence, or why it has none.
    pub joints: Vec<Result<(JointAxis, JointAxisFit), CadError>>,
    /// The tool point (none when the last joint is missing and no manifest gives it).
    pub tool: Tool,
    /// Per part, the circles found.
    pub circles: Vec<Vec<CircleEdge>>,
    /// Ambiguities, unit guesses, the flange taken as tool point.
    pub warnings: Vec<CadNote>,
}

/// The joint axes of an assembly: joint i between parts i−1 and i.
///
/// Axis sense (a documented rule): from the parent's mating circles towards the child's along
/// the axis (so positive rotation follows the right-hand rule about the direction pointing
/// into the child part).
///
/// # Errors
/// [`CadError::NoEvidence`] naming the joint and its parts when two consecutive parts share
/// no coaxial circles.
pub fn axes_from_assembly(asm: &Assembly, cfg: &AssemblyConfig) -> Result<CadAxes, CadError> {
    found_axes_from_assembly(asm, cfg)?.complete()
}

impl FoundCadAxes {
    /// Every joint's axis, or the first joint's reason for having none.
    ///
    /// # Errors
    /// The first joint without an axis, as [`axes_from_assembly`].
    pub fn complete(self) -> Result<CadAxes, CadError> {
        let mut axes = Vec::with_capacity(self.joints.len());
        let mut evidence = Vec::with_capacity(self.joints.len());
        for j in self.joints {
            let (a, e) = j?;
            axes.push(a);
            evidence.push(e);
        }
        Ok(CadAxes {
            axes: RobotAxes {
                axes,
                tool: self.tool,
            },
            evidence,
            circles: self.circles,
            warnings: self.warnings,
        })
    }
}

/// The joint axes an assembly shows, joint by joint: a joint whose parts share no coaxial
/// features is its [`CadError::NoEvidence`], the others are found as by
/// [`axes_from_assembly`] (for `dhx axes`, which writes such joints as null axes).
///
/// # Errors
/// A bad manifest joint.
pub fn found_axes_from_assembly(
    asm: &Assembly,
    cfg: &AssemblyConfig,
) -> Result<FoundCadAxes, CadError> {
    if asm.parts.len() < 2 {
        return Err(CadError::TooFewParts {
            found: asm.parts.len(),
        });
    }
    let size = {
        let mut lo = Vector3::repeat(f64::INFINITY);
        let mut hi = Vector3::repeat(f64::NEG_INFINITY);
        for p in asm.parts.iter().flat_map(|p| p.points()) {
            lo = lo.inf(&p.coords);
            hi = hi.sup(&p.coords);
        }
        (hi - lo).norm()
    };
    // tolerances from the median part, so one huge part (a floor plate, a stray vertex)
    // does not blur every other part
    let mut part_sizes: Vec<f64> = asm.parts.iter().map(Part::size).collect();
    part_sizes.sort_by(f64::total_cmp);
    let typical = part_sizes[part_sizes.len() / 2];
    let tol = cfg.relative * if typical > 0.0 { typical } else { size };
    let mut warnings = Vec::new();
    if let Some(big) = asm
        .parts
        .iter()
        .find(|p| p.size() > 100.0 * typical.max(f64::MIN_POSITIVE))
    {
        warnings.push(CadNote::LargePart {
            part: big.name.clone(),
            size: big.size(),
            typical,
        });
    }
    if size > 20.0 {
        warnings.push(CadNote::LargeAssembly { size });
    }
    for p in &asm.parts {
        let degenerate: usize = p
            .meshes
            .iter()
            .map(|m| {
                m.triangles
                    .iter()
                    .filter(|t| {
                        let [a, b, c] = t.map(|i| m.positions[i as usize]);
                        (b - a).cross(&(c - a)).norm() <= f64::EPSILON * tol * tol
                    })
                    .count()
            })
            .sum();
        if degenerate > 0 {
            warnings.push(CadNote::DegenerateTriangles {
                part: p.name.clone(),
                count: degenerate,
            });
        }
    }
    let n = asm.parts.len() - 1;
    let priors: Vec<JointPrior> = (0..n)
        .map(|k| JointPrior {
            expected: None,
            pinned: manifest_hint(asm, k),
            revolute: !is_prismatic(asm, k),
            // a slide is the manifest's: it needs no evidence and takes none of its
            // neighbours' (a SCARA's quill is its roll joint's too)
            given: is_prismatic(asm, k),
        })
        .collect();
    // sharp edges first; where a joint shows no family of them, the search again with the
    // parts' smooth surfaces too (one engine either way, the patches found only if needed)
    let mut features = edge_features(&asm.parts, &cfg.evidence);
    let mut mesh = chain_joints(&features, &asm.parts, &cfg.evidence, &priors);
    if mesh.iter().any(|j| j.axis.is_none()) {
        features = body_features(&asm.parts, &cfg.evidence);
        mesh = chain_joints(&features, &asm.parts, &cfg.evidence, &priors);
    }
    // moved, not copied: a fine rim's circle carries its thousands of edge points
    let circles: Vec<Vec<CircleEdge>> = features.into_circles();
    // do the parts meet where each joint's features put it? Flush features (a parent's and
    // a child's touching along the axis, the Insert) say so themselves; otherwise their
    // surfaces must come within the contact scale inside a ball reaching past the features'
    // rims
    let reach = cfg.evidence.contact * typical;
    let flush = cfg.evidence.relative * typical;
    let touch: Vec<Option<CadNote>> = (0..n)
        .into_par_iter()
        .map(|k| {
            let j = &mesh[k];
            let (Some(c), false) = (j.contact, j.features.is_empty()) else {
                return None;
            };
            if j.gap <= flush {
                return None;
            }
            let radius = 1.5 * j.features.iter().map(|f| f.radius).fold(0.0, f64::max) + reach;
            let gap = crate::contact::gap_near(&asm.parts[k], &asm.parts[k + 1], &c, radius, reach);
            gap.is_none_or(|g| g > reach).then(|| CadNote::NoContact {
                joint: joint_name(asm, k),
                parent: asm.parts[k].name.clone(),
                child: asm.parts[k + 1].name.clone(),
                gap,
                radius,
                limit: reach,
            })
        })
        .collect();
    let mut axes = Vec::new();
    let mut evidence = Vec::new();
    let mut missing: Vec<(usize, CadError)> = Vec::new();
    for i in 0..asm.parts.len() - 1 {
        let spec = asm.manifest.joints.as_ref().and_then(|j| j.get(i));
        let (name, kind, hint_point, hint_dir) = match spec {
            Some(ManifestJoint::Name(n)) => (n.clone(), None, None, None),
            Some(ManifestJoint::Spec(JointSpec {
                name,
                kind,
                point,
                direction,
            })) => (
                name.clone().unwrap_or_else(|| format!("J{}", i + 1)),
                kind.clone(),
                point.map(|p| Point3::from(p) * asm.scale),
                direction.map(Vector3::from),
            ),
            None => (format!("J{}", i + 1), None, None, None),
        };
        let manifest_err = |why: String| CadError::Manifest {
            file: "assembly manifest".into(),
            why: format!("joint {} ({name}): {why}", i + 1),
        };
        let no_evidence = JointAxisFit::none;
        match kind.as_deref() {
            Some("prismatic") => {
                // a slide shows no circles: the manifest gives its direction
                let d = hint_dir
                    .ok_or_else(|| manifest_err("a prismatic joint needs a direction".into()))?;
                if d.norm().is_nan() || d.norm() <= 0.0 {
                    return Err(manifest_err("its direction has zero length".into()));
                }
                let d = d.normalize();
                axes.push(JointAxis::prismatic(name.clone(), hint_point, d));
                evidence.push(no_evidence(
                    hint_point.unwrap_or_else(|| asm.parts[i + 1].centroid()),
                    d,
                ));
                continue;
            }
            None | Some("revolute") => {}
            Some(other) => {
                return Err(manifest_err(format!(
                    "unknown type {other:?} (revolute or prismatic)"
                )));
            }
        }
        if hint_point.is_some() != hint_dir.is_some() {
            return Err(manifest_err(
                "a hint needs both a point and a direction".into(),
            ));
        }
        if let Some(d) = hint_dir
            && !(d.iter().all(|v| v.is_finite()) && d.norm() > 0.0)
        {
            return Err(manifest_err(
                "its direction has zero length or is not finite".into(),
            ));
        }
        let hint = hint_point.zip(hint_dir);
        let (pc, cc) = (&circles[i], &circles[i + 1]);
        let joint = &mesh[i];
        if let Some(k) = joint.gave_up {
            warnings.push(CadNote::InsertOnAnotherAxis {
                joint: name.clone(),
                other: joint_name(asm, k),
                parent: asm.parts[i].name.clone(),
                child: asm.parts[i + 1].name.clone(),
            });
        }
        let (Some((point, d)), Some(contact)) = (joint.axis, joint.contact) else {
            if let Some((p, d)) = hint {
                warnings.push(CadNote::ManifestAxis {
                    joint: name.clone(),
                    parent: asm.parts[i].name.clone(),
                    child: asm.parts[i + 1].name.clone(),
                });
                let d = d.normalize();
                axes.push(JointAxis::revolute(name.clone(), p, d));
                evidence.push(no_evidence(p, d));
                continue;
            }
            missing.push((
                i,
                CadError::NoEvidence {
                    joint: i + 1,
                    parent: asm.parts[i].name.clone(),
                    child: asm.parts[i + 1].name.clone(),
                    parent_circles: pc.len(),
                    child_circles: cc.len(),
                    // the neighbour's line, then features a neighbour took, then a mate
                    // too far apart: the first reason that applies
                    refused: match (joint.gave_up, joint.taken_by, joint.apart) {
                        (Some(k), ..) => Some(Box::new(Refusal::OnLine {
                            other: joint_name(asm, k),
                        })),
                        (None, Some(k), _) => Some(Box::new(Refusal::Taken {
                            other: joint_name(asm, k),
                        })),
                        (None, None, Some((gap, limit))) => {
                            Some(Box::new(Refusal::Apart { gap, limit }))
                        }
                        (None, None, None) => None,
                    },
                },
            ));
            // a placeholder, never returned: the joint is reported as missing
            let z = Vector3::z();
            axes.push(JointAxis::revolute(name.clone(), Point3::origin(), z));
            evidence.push(no_evidence(Point3::origin(), z));
            continue;
        };
        // a manifest's axis far from the features' is the manifest's mistake or the
        // features' (another axis chosen): either way said
        if let Some(hint) = hint {
            let (angle, offset) = crate::line_gap::apart(&(point, d), &hint);
            if angle > cfg.evidence.hint_angle || offset > cfg.evidence.hint_distance * typical {
                warnings.push(CadNote::ManifestAxisAway {
                    joint: name.clone(),
                    parent: asm.parts[i].name.clone(),
                    child: asm.parts[i + 1].name.clone(),
                    angle,
                    offset,
                });
            }
        }
        // the sense: from the parent's mating circles towards the child's along the axis,
        // or the manifest's direction when given
        let step = match hint_dir {
            Some(h) => h.dot(&d),
            None => sense_step(joint, (pc, cc), (point, d), tol, cfg)
                .unwrap_or_else(|| (asm.parts[i + 1].centroid() - asm.parts[i].centroid()).dot(&d)),
        };
        let direction = if step < 0.0 { -d } else { d };
        let fit = JointAxisFit::of_mesh(joint, contact, direction);
        if let Some(note) = touch[i].clone() {
            warnings.push(note);
        }
        if joint.equal_pairs == 0 {
            warnings.push(CadNote::OtherRadii {
                joint: name.clone(),
                parent: asm.parts[i].name.clone(),
                child: asm.parts[i + 1].name.clone(),
                features: joint.features.len(),
                gap: joint.gap,
                confidence: joint.confidence,
            });
        }
        if fit.runner_up >= 0.8 && hint.is_none() {
            warnings.push(CadNote::RivalAxis {
                joint: name.clone(),
                parent: asm.parts[i].name.clone(),
                child: asm.parts[i + 1].name.clone(),
                taken: (fit.point, direction),
                rival: fit.runner_up_axis,
                support: fit.runner_up,
            });
        }
        if !joint.rejected.is_empty() {
            warnings.push(CadNote::RejectedCircles {
                joint: name.clone(),
                circles: joint
                    .rejected
                    .iter()
                    .map(|f| (f.part.clone(), f.radius, f.rms))
                    .collect(),
                cleanest: joint.cleanest,
            });
        }
        if fit.radius > 0.0 && fit.rms > crate::POOR_FIT * fit.radius {
            warnings.push(CadNote::PoorFit {
                joint: name.clone(),
                rms: fit.rms,
                radius: fit.radius,
                rejected: joint.rejected.len(),
            });
        }
        axes.push(JointAxis::revolute(name.clone(), fit.point, direction));
        evidence.push(fit);
    }
    let last_missing = missing
        .last()
        .is_some_and(|(i, _)| *i + 1 == evidence.len());
    let tool = match asm.manifest.tool_point {
        Some(p) => Tool::Point(Point3::from(p) * asm.scale),
        // the flange is found along the last axis: without that axis there is none
        None if last_missing => Tool::None,
        None => {
            let last = circles.len() - 1;
            let ev = &evidence[evidence.len() - 1];
            let (tool, note) = flange_centre(
                &circles[last],
                &asm.parts[last],
                ev,
                &ev.circles.1,
                (tol, cfg.angle),
            );
            warnings.extend(note);
            tool
        }
    };
    let mut joints: Vec<Result<(JointAxis, JointAxisFit), CadError>> =
        axes.into_iter().zip(evidence).map(Ok).collect();
    for (i, e) in missing {
        joints[i] = Err(e);
    }
    Ok(FoundCadAxes {
        joints,
        tool,
        circles,
        warnings,
    })
}

/// How far the child's mating circles lie beyond the parent's along the axis `(point, d)`
/// (m), `None` where they are level within `tol`. The mating circles are every sharp circle
/// of either part on the axis with an equal-radius partner on the other (the Insert's rims
/// along the whole line, as deep as the bore and shaft go, not only the fit's near the
/// contact, which are level when the parts are flush); without such pairs, the fit's
/// features.
fn sense_step(
    joint: &crate::MeshJoint,
    (pc, cc): (&[CircleEdge], &[CircleEdge]),
    (point, d): (Point3<f64>, Vector3<f64>),
    tol: f64,
    cfg: &AssemblyConfig,
) -> Option<f64> {
    let along = |c: &Point3<f64>| (c - point).dot(&d);
    let on_axis = |c: &&CircleEdge| {
        let off = (c.center - point) - d * along(&c.center);
        c.kind == FeatureKind::Edge
            && c.normal.cross(&d).norm() <= cfg.angle.max(3.0 * c.rms / c.radius)
            && off.norm() <= tol.max(3.0 * c.rms)
    };
    let (p_on, c_on): (Vec<&CircleEdge>, Vec<&CircleEdge>) = (
        pc.iter().filter(on_axis).collect(),
        cc.iter().filter(on_axis).collect(),
    );
    let equal = |a: &CircleEdge, b: &CircleEdge| {
        (a.radius - b.radius).abs() <= cfg.evidence.equal_radius * a.radius.max(b.radius) + tol
    };
    let mean = |v: &[f64]| (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64);
    let parents: Vec<f64> = p_on
        .iter()
        .filter(|a| c_on.iter().any(|b| equal(a, b)))
        .map(|a| along(&a.center))
        .collect();
    let children: Vec<f64> = c_on
        .iter()
        .filter(|b| p_on.iter().any(|a| equal(a, b)))
        .map(|b| along(&b.center))
        .collect();
    let fitted = |side: Side| -> Vec<f64> {
        joint
            .features
            .iter()
            .filter(|f| f.side == side)
            .map(|f| along(&f.center))
            .collect()
    };
    let step = match (mean(&parents), mean(&children)) {
        (Some(p), Some(c)) => c - p,
        _ => mean(&fitted(Side::Child))? - mean(&fitted(Side::Parent))?,
    };
    (step.abs() > tol).then_some(step)
}

/// The tool point of an assembly without one: the flange centre, the centre of the largest
/// circle coaxial with the last axis (normal within `angle`, centre within `tol` of the axis)
/// on the last part's outermost face along it (level with its farthest vertex along the
/// axis, within `tol`, whatever its radius: a hub's far rim or a neck short of the end is no
/// flange), not one the last joint's axis was fitted to (`own`); a recess or spigot on the
/// axis beats any bolt hole off it. Without such a circle, the point of the last axis level
/// with the part's farthest vertex along it, said so.
fn flange_centre(
    circles: &[CircleEdge],
    part: &Part,
    ev: &JointAxisFit,
    own: &[usize],
    (tol, angle): (f64, f64),
) -> (Tool, Option<CadNote>) {
    let along = |p: &Point3<f64>| (p - ev.point).dot(&ev.direction);
    let on_axis = |c: &CircleEdge| {
        let off = (c.center - ev.point) - ev.direction * along(&c.center);
        c.normal.cross(&ev.direction).norm() <= angle && off.norm() <= tol
    };
    // the part's far end along the axis: a flange circle is on it (a hub's far rim or a
    // neck short of it is not), whatever its radius
    let far = part
        .meshes
        .iter()
        .flat_map(|m| m.positions.iter())
        .map(along)
        .max_by(f64::total_cmp);
    let Some(far) = far else {
        return (Tool::None, None);
    };
    let on_face: Vec<&CircleEdge> = circles
        .iter()
        .enumerate()
        .filter(|(k, c)| {
            c.kind == FeatureKind::Edge
                && !own.contains(k)
                && on_axis(c)
                && along(&c.center) >= far - tol
        })
        .map(|(_, c)| c)
        .collect();
    if let Some(c) = on_face.iter().max_by(|a, b| a.radius.total_cmp(&b.radius)) {
        // its centre on the axis: the fit's own centre is off it by the fit's noise
        let centre = ev.point + ev.direction * along(&c.center);
        let note = CadNote::FlangeToolPoint {
            radius: c.radius,
            center: centre,
        };
        return (Tool::Point(centre), Some(note));
    }
    let centre = ev.point + ev.direction * far;
    (
        Tool::Point(centre),
        Some(CadNote::FlangeOnAxis { center: centre }),
    )
}

/// The axis the manifest gives joint `k` (point and direction), if it gives one; its
/// errors are reported where the joint is read.
fn manifest_hint(asm: &Assembly, k: usize) -> Option<(Point3<f64>, Vector3<f64>)> {
    match asm.manifest.joints.as_ref()?.get(k)? {
        ManifestJoint::Spec(JointSpec {
            point: Some(p),
            direction: Some(d),
            ..
        }) if d.iter().all(|v| v.is_finite()) && d.iter().any(|v| *v != 0.0) => {
            Some((Point3::from(*p) * asm.scale, Vector3::from(*d).normalize()))
        }
        _ => None,
    }
}

/// Whether the manifest says joint `k` slides.
fn is_prismatic(asm: &Assembly, k: usize) -> bool {
    matches!(
        asm.manifest.joints.as_ref().and_then(|j| j.get(k)),
        Some(ManifestJoint::Spec(JointSpec { kind: Some(kind), .. })) if kind == "prismatic"
    )
}

/// Joint `k`'s name: the manifest's, or `J{k+1}`.
fn joint_name(asm: &Assembly, k: usize) -> String {
    match asm.manifest.joints.as_ref().and_then(|j| j.get(k)) {
        Some(ManifestJoint::Name(n)) => n.clone(),
        Some(ManifestJoint::Spec(JointSpec { name: Some(n), .. })) => n.clone(),
        _ => format!("J{}", k + 1),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::circle_edges::FeatureKind;
    use dhx_mesh::Mesh;
    use nalgebra::Vector3;

    fn circle(center: [f64; 3], radius: f64) -> CircleEdge {
        CircleEdge {
            center: Point3::from(center),
            normal: Vector3::z(),
            radius,
            rms: 1e-9,
            points: 32,
            coverage: std::f64::consts::TAU,
            edge_points: Vec::new(),
            kind: FeatureKind::Edge,
        }
    }

    fn last_axis() -> JointAxisFit {
        JointAxisFit {
            point: Point3::new(0.1, 0.2, 0.0),
            direction: Vector3::z(),
            pairs: 1,
            flush: 1,
            radius: 0.03,
            rms: 1e-9,
            direction_sigma: 1e-10,
            position_sigma: 1e-11,
            runner_up: 0.0,
            runner_up_axis: None,
            // circle 0 is the joint's own mating circle
            circles: (vec![0], vec![0]),
            rejected: 0,
            cleanest: 1e-9 / 0.03,
        }
    }

    fn part(top: f64) -> Part {
        Part {
            name: "06_link6".into(),
            meshes: vec![Mesh {
                positions: vec![
                    Point3::new(0.1, 0.2, 0.0),
                    Point3::new(0.16, 0.2, top),
                    Point3::new(0.1, 0.26, 0.3),
                ],
                triangles: vec![[0, 1, 2]],
            }],
        }
    }

    /// On the flange face a bolt circle of small holes (one a hair farther out than the
    /// rim, as a CAD kernel's tessellation leaves them), the rim, and a smaller spigot; a
    /// larger bore further in; the joint's own mating circle lowest. The rim is the tool
    /// point, its centre put on the axis.
    #[test]
    fn the_flange_centre_beats_bolt_holes_and_inner_bores() {
        let mut circles = vec![circle([0.1, 0.2, 0.0], 0.03)];
        for k in 0..6 {
            let a = f64::from(k) * std::f64::consts::FRAC_PI_3;
            circles.push(circle(
                [0.1 + 0.045 * a.cos(), 0.2 + 0.045 * a.sin(), 0.50002],
                0.004,
            ));
        }
        circles.push(circle([0.1, 0.2 + 2e-7, 0.5], 0.06));
        circles.push(circle([0.1, 0.2, 0.49999], 0.02));
        circles.push(circle([0.1, 0.2, 0.4], 0.08));
        let (tool, note) = flange_centre(&circles, &part(0.5), &last_axis(), &[0], (1e-4, 1e-3));
        let Tool::Point(p) = tool else {
            panic!("{tool:?}")
        };
        assert!((p - Point3::new(0.1, 0.2, 0.5)).norm() < 1e-15, "{p}");
        assert!(matches!(note, Some(CadNote::FlangeToolPoint { radius, .. }) if radius == 0.06));
    }

    /// No circle on the last axis (only bolt holes): the axis point level with the part's
    /// farthest vertex, said so.
    #[test]
    fn without_a_coaxial_circle_the_tool_is_on_the_axis_at_the_part_end() {
        let circles = vec![
            circle([0.1, 0.2, 0.0], 0.03),
            circle([0.145, 0.2, 0.5], 0.004),
        ];
        let (tool, note) = flange_centre(&circles, &part(0.52), &last_axis(), &[0], (1e-4, 1e-3));
        let Tool::Point(p) = tool else {
            panic!("{tool:?}")
        };
        assert!((p - Point3::new(0.1, 0.2, 0.52)).norm() < 1e-15, "{p}");
        assert!(matches!(note, Some(CadNote::FlangeOnAxis { .. })));
    }
}
