//! Assemblies to ordered joint axes: circular edges per part, the Insert axis between each
//! pair of consecutive parts, the axis sense, the tool point.

use crate::CadError;
use crate::circle_edges::{CircleEdge, EdgeConfig, circle_edges};
use crate::mesh_joints::{EvidenceConfig, ExpectedAxis, Side, mesh_joints_avoiding};
use crate::note::CadNote;
use crate::pair_coaxial::{CoaxialConfig, JointAxisFit, joint_axis};
use dhx_extract::{JointAxis, RobotAxes, Tool};
use dhx_mesh::{Assembly, JointSpec, ManifestJoint, Part};
use nalgebra::Point3;
use rayon::prelude::*;

/// Options of the axis search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssemblyConfig {
    /// Circle-edge search.
    pub edges: EdgeConfig,
    /// Distances below this fraction of the assembly size count as zero (weld, coaxial,
    /// flush). Default 1e-4: f32 exports of exact geometry agree to ~1e-7 of their size.
    pub relative: f64,
    /// Largest angle (rad) between coaxial circles' normals. Default 1e-3.
    pub angle: f64,
    /// Largest relative radius difference of a mating pair. Default 0.02.
    pub radius: f64,
}

impl Default for AssemblyConfig {
    fn default() -> Self {
        Self {
            edges: EdgeConfig::default(),
            relative: 1e-4,
            angle: 1e-3,
            radius: 0.02,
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
        let mut lo = nalgebra::Vector3::repeat(f64::INFINITY);
        let mut hi = nalgebra::Vector3::repeat(f64::NEG_INFINITY);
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
    // parts (and their meshes) are independent: in parallel
    let circles: Vec<Vec<CircleEdge>> = asm
        .parts
        .par_iter()
        .map(|p| {
            p.meshes
                .par_iter()
                .flat_map_iter(|m| circle_edges(&m.weld(tol * 0.1), &cfg.edges))
                .collect()
        })
        .collect();
    let co = CoaxialConfig {
        angle: cfg.angle,
        distance: tol,
        radius: cfg.radius,
        max_gap: EvidenceConfig::default().max_gap * if typical > 0.0 { typical } else { size },
    };
    // every joint's Insert pair, as the manifest leaves it (no hint): joints are independent
    let mut inserts: Vec<Option<JointAxisFit>> = (0..asm.parts.len() - 1)
        .into_par_iter()
        .map(|i| joint_axis(&circles[i], &circles[i + 1], &co, None))
        .collect();
    // two revolute joints on one line would turn the same part twice: an Insert on the
    // previous joint's line is the parts' own shape carrying on (tubes end to end), not a joint
    let on_line = |a: (Point3<f64>, nalgebra::Vector3<f64>),
                   b: (Point3<f64>, nalgebra::Vector3<f64>)| {
        let (ea, eb) = (a.1.normalize(), b.1.normalize());
        let off = b.0 - a.0;
        ea.cross(&eb).norm() <= cfg.angle && (off - ea * off.dot(&ea)).norm() <= tol
    };
    // a pair of consecutive Inserts on one line: the joint whose parts show another axis
    // (off that line) takes it and the other keeps the line; where neither does, the first
    // keeps it and the second has none (a Panda's elbow tubes carry on its J3's line)
    let n = inserts.len();
    let revolute = |k: usize| !is_prismatic(asm, k);
    // the lines a joint's mesh evidence must not lie on: a revolute joint's revolute
    // neighbours' (their Inserts or manifest axes) and the line of a pair in conflict
    let mut avoid: Vec<Vec<(Point3<f64>, nalgebra::Vector3<f64>)>> = vec![Vec::new(); n];
    // base to tip, the second of a pair gives the line up first, so a third Insert on the
    // line meets no conflict with the one that gave it up (a Panda's J3, J4 and J5)
    let mut conflicts = Vec::new();
    let mut given_up: Vec<Option<JointAxisFit>> = vec![None; n];
    for k in 1..n {
        let (Some(prev), Some(this)) = (&inserts[k - 1], &inserts[k]) else {
            continue;
        };
        if manifest_hint(asm, k).is_none()
            && manifest_hint(asm, k - 1).is_none()
            && revolute(k)
            && revolute(k - 1)
            && on_line((prev.point, prev.direction), (this.point, this.direction))
        {
            let line = (prev.point, prev.direction);
            avoid[k - 1].push(line);
            avoid[k].push(line);
            conflicts.push(k);
            given_up[k] = inserts[k].take();
        }
    }
    for (k, lines) in avoid.iter_mut().enumerate() {
        for j in [k.checked_sub(1), Some(k + 1)].into_iter().flatten() {
            if j < n && revolute(k) && revolute(j) {
                let line = manifest_hint(asm, j)
                    .or_else(|| inserts[j].as_ref().map(|f| (f.point, f.direction)));
                lines.extend(line);
            }
        }
    }
    let hints_of = |inserts: &[Option<JointAxisFit>]| -> Vec<Option<ExpectedAxis>> {
        (0..inserts.len())
            .map(|k| {
                manifest_hint(asm, k)
                    .or_else(|| inserts[k].as_ref().map(|f| (f.point, f.direction)))
                    .map(|(p, d)| (Some(p), d))
            })
            .collect()
    };
    let mut mesh_evidence: Option<Vec<crate::MeshJoint>> = None;
    if !conflicts.is_empty() {
        let hints = hints_of(&inserts);
        let mesh = mesh_joints_avoiding(&asm.parts, &EvidenceConfig::default(), &hints, &avoid);
        for &k in &conflicts {
            // the joint that gives up the line takes its parts' other axis (or none): the
            // first, where only its parts show another
            let (yield_k, keep_k) = if mesh[k - 1].axis.is_some() && mesh[k].axis.is_none() {
                inserts[k] = given_up[k].take();
                inserts[k - 1] = None;
                (k - 1, k)
            } else {
                (k, k - 1)
            };
            warnings.push(CadNote::InsertOnAnotherAxis {
                joint: joint_name(asm, yield_k),
                other: joint_name(asm, keep_k),
                parent: asm.parts[yield_k].name.clone(),
                child: asm.parts[yield_k + 1].name.clone(),
            });
        }
        // a swap gives joint k its line back: a third Insert on it, at k+1, gives it up too
        for k in 1..n {
            if let (Some(prev), Some(this)) = (&inserts[k - 1], &inserts[k])
                && manifest_hint(asm, k).is_none()
                && revolute(k)
                && revolute(k - 1)
                && on_line((prev.point, prev.direction), (this.point, this.direction))
            {
                warnings.push(CadNote::InsertOnAnotherAxis {
                    joint: joint_name(asm, k),
                    other: joint_name(asm, k - 1),
                    parent: asm.parts[k].name.clone(),
                    child: asm.parts[k + 1].name.clone(),
                });
                inserts[k] = None;
            }
        }
        mesh_evidence = Some(mesh);
    }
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
                direction.map(nalgebra::Vector3::from),
            ),
            None => (format!("J{}", i + 1), None, None, None),
        };
        let manifest_err = |why: String| CadError::Manifest {
            file: "assembly manifest".into(),
            why: format!("joint {} ({name}): {why}", i + 1),
        };
        let no_evidence = |point: Point3<f64>, direction: nalgebra::Vector3<f64>| JointAxisFit {
            point,
            direction,
            pairs: 0,
            flush: 0,
            radius: 0.0,
            rms: 0.0,
            direction_sigma: f64::INFINITY,
            position_sigma: f64::INFINITY,
            runner_up: 0.0,
            runner_up_axis: None,
            circles: (Vec::new(), Vec::new()),
            rejected: Vec::new(),
            cleanest: 0.0,
        };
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
        let insert = match hint {
            None => inserts[i].clone(),
            Some(_) => joint_axis(pc, cc, &co, hint),
        };
        let fit = match (insert, hint) {
            (Some(f), _) => f,
            (None, Some((p, d))) => {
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
            (None, None) => {
                // no equal-radius Insert: the evidence real exports carry (coaxial features of
                // other radii, cylindrical surfaces, ranked by contact along the whole chain)
                // the joints that have an Insert (or a manifest axis) are held to it, so their
                // families cannot take the features of the joints that have none
                let mesh = mesh_evidence.get_or_insert_with(|| {
                    let hints = hints_of(&inserts);
                    mesh_joints_avoiding(&asm.parts, &EvidenceConfig::default(), &hints, &avoid)
                });
                let previous = (i > 0
                    && !missing.iter().any(|(m, _)| *m == i - 1)
                    && axes[i - 1].kind == dhx_extract::JointKind::Revolute)
                    .then(|| (axes[i - 1].point, axes[i - 1].direction));
                let after_previous = |line| match previous {
                    Some((Some(p), d)) => on_line((p, d), line),
                    _ => false,
                };
                if let (Some((p, d)), Some(c)) = (mesh[i].axis, mesh[i].contact)
                    && !after_previous((p, d))
                {
                    let mean = |side: Side| {
                        let f: Vec<_> =
                            mesh[i].features.iter().filter(|f| f.side == side).collect();
                        f.iter().map(|f| (f.center - p).dot(&d)).sum::<f64>()
                            / f.len().max(1) as f64
                    };
                    let mut step = mean(Side::Child) - mean(Side::Parent);
                    if step.abs() <= tol {
                        step = (asm.parts[i + 1].centroid() - asm.parts[i].centroid()).dot(&d);
                    }
                    let direction = if step < 0.0 { -d } else { d };
                    let parents = mesh[i]
                        .features
                        .iter()
                        .filter(|f| f.side == Side::Parent)
                        .count();
                    warnings.push(CadNote::OtherRadii {
                        joint: name.clone(),
                        parent: asm.parts[i].name.clone(),
                        child: asm.parts[i + 1].name.clone(),
                        features: mesh[i].features.len(),
                        gap: mesh[i].gap,
                        confidence: mesh[i].confidence,
                    });
                    axes.push(JointAxis::revolute(name.clone(), c, direction));
                    evidence.push(JointAxisFit {
                        point: c,
                        direction,
                        pairs: parents * (mesh[i].features.len() - parents),
                        flush: 0,
                        radius: mesh[i]
                            .features
                            .iter()
                            .map(|f| f.radius)
                            .fold(0.0, f64::max),
                        rms: mesh[i].rms,
                        direction_sigma: mesh[i].direction_sigma,
                        position_sigma: mesh[i].position_sigma,
                        // the family's share of the support, as a runner-up's fraction
                        runner_up: if mesh[i].confidence > 0.0 {
                            (1.0 - mesh[i].confidence) / mesh[i].confidence
                        } else {
                            f64::INFINITY
                        },
                        runner_up_axis: None,
                        circles: (Vec::new(), Vec::new()),
                        rejected: Vec::new(),
                        cleanest: 0.0,
                    });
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
                    },
                ));
                // a placeholder, never returned: the joint is reported as missing
                let z = nalgebra::Vector3::z();
                axes.push(JointAxis::revolute(name.clone(), Point3::origin(), z));
                evidence.push(no_evidence(Point3::origin(), z));
                continue;
            }
        };
        let along = |ids: &[usize], cs: &[CircleEdge]| {
            ids.iter()
                .map(|&k| (cs[k].center - fit.point).dot(&fit.direction))
                .sum::<f64>()
                / ids.len() as f64
        };
        let step = along(&fit.circles.1, cc) - along(&fit.circles.0, pc);
        let step = if step.abs() > tol {
            step
        } else {
            (asm.parts[i + 1].centroid() - asm.parts[i].centroid()).dot(&fit.direction)
        };
        // the manifest's direction, when given, fixes the sense
        let step = match hint_dir {
            Some(d) => d.dot(&fit.direction),
            None => step,
        };
        let direction = if step < 0.0 {
            -fit.direction
        } else {
            fit.direction
        };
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
        if !fit.rejected.is_empty() {
            warnings.push(CadNote::RejectedCircles {
                joint: name.clone(),
                circles: fit
                    .rejected
                    .iter()
                    .map(|&(on_parent, k)| {
                        let (part, c) = if on_parent {
                            (i, &pc[k])
                        } else {
                            (i + 1, &cc[k])
                        };
                        (asm.parts[part].name.clone(), c.radius, c.rms)
                    })
                    .collect(),
                cleanest: fit.cleanest,
            });
        }
        if fit.radius > 0.0 && fit.rms > crate::POOR_FIT * fit.radius {
            warnings.push(CadNote::PoorFit {
                joint: name.clone(),
                rms: fit.rms,
                radius: fit.radius,
                rejected: fit.rejected.len(),
            });
        }
        axes.push(JointAxis::revolute(name.clone(), fit.point, direction));
        evidence.push(JointAxisFit { direction, ..fit });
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
            let (tool, note) = flange_centre(&circles[last], &asm.parts[last], ev, tol, cfg.angle);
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

/// The tool point of an assembly without one: the flange centre, the centre of the largest
/// circle coaxial with the last axis (normal within `angle`, centre within `tol` of the axis)
/// on the last part's outermost face along it, not a mating circle of the last joint; a
/// recess or spigot on the axis beats any bolt hole off it. Without a coaxial circle, the
/// point of the last axis level with the part's farthest vertex along it, said so.
fn flange_centre(
    circles: &[CircleEdge],
    part: &Part,
    ev: &JointAxisFit,
    tol: f64,
    angle: f64,
) -> (Tool, Option<CadNote>) {
    let along = |p: &Point3<f64>| (p - ev.point).dot(&ev.direction);
    let on_axis = |c: &CircleEdge| {
        let off = (c.center - ev.point) - ev.direction * along(&c.center);
        c.normal.cross(&ev.direction).norm() <= angle && off.norm() <= tol
    };
    let coaxial: Vec<(usize, &CircleEdge)> = circles
        .iter()
        .enumerate()
        .filter(|(k, c)| !ev.circles.1.contains(k) && on_axis(c))
        .collect();
    if let Some(far) = coaxial
        .iter()
        .map(|(_, c)| along(&c.center))
        .max_by(f64::total_cmp)
    {
        // on the outermost face (level with the farthest within the tolerance), the largest
        let (_, c) = coaxial
            .iter()
            .filter(|(_, c)| along(&c.center) >= far - tol)
            .max_by(|a, b| a.1.radius.total_cmp(&b.1.radius))
            .expect("the farthest circle is among them");
        // its centre on the axis: the fit's own centre is off it by the fit's noise
        let centre = ev.point + ev.direction * along(&c.center);
        let note = CadNote::FlangeToolPoint {
            radius: c.radius,
            center: centre,
        };
        return (Tool::Point(centre), Some(note));
    }
    let far = part
        .meshes
        .iter()
        .flat_map(|m| m.positions.iter())
        .map(along)
        .max_by(f64::total_cmp);
    match far {
        Some(far) => {
            let centre = ev.point + ev.direction * far;
            (
                Tool::Point(centre),
                Some(CadNote::FlangeOnAxis { center: centre }),
            )
        }
        None => (Tool::None, None),
    }
}

/// The axis the manifest gives joint `k` (point and direction), if it gives one; its
/// errors are reported where the joint is read.
fn manifest_hint(asm: &Assembly, k: usize) -> Option<(Point3<f64>, nalgebra::Vector3<f64>)> {
    match asm.manifest.joints.as_ref()?.get(k)? {
        ManifestJoint::Spec(JointSpec {
            point: Some(p),
            direction: Some(d),
            ..
        }) if d.iter().all(|v| v.is_finite()) && d.iter().any(|v| *v != 0.0) => Some((
            Point3::from(*p) * asm.scale,
            nalgebra::Vector3::from(*d).normalize(),
        )),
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
            rejected: Vec::new(),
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
        let (tool, note) = flange_centre(&circles, &part(0.5), &last_axis(), 1e-4, 1e-3);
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
        let (tool, note) = flange_centre(&circles, &part(0.52), &last_axis(), 1e-4, 1e-3);
        let Tool::Point(p) = tool else {
            panic!("{tool:?}")
        };
        assert!((p - Point3::new(0.1, 0.2, 0.52)).norm() < 1e-15, "{p}");
        assert!(matches!(note, Some(CadNote::FlangeOnAxis { .. })));
    }
}
