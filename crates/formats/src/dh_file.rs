//! The DH-table JSON (`dhx extract --format json`), one document for every output.

use crate::matrix::{from_rows, to_rows};
use crate::{FORMAT_VERSION, FormatError, check_version};
use dhx_extract::{Convention, DhRow, DhTable, Extraction, JointKind, RowRelation, Verification};
use dhx_geom::Relation;
use serde::{Deserialize, Serialize};

/// `"units"`: always SI in machine output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Units {
    /// `"m"`.
    pub length: String,
    /// `"rad"`.
    pub angle: String,
}

/// One row of `"joints"`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointEntry {
    /// The joint's name in the source.
    pub name: String,
    /// `"revolute"` or `"prismatic"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Joint angle at the home pose (rad).
    pub theta: f64,
    /// Joint offset at the home pose (m).
    pub d: f64,
    /// Link length (m).
    pub a: f64,
    /// Twist (rad).
    pub alpha: f64,
    /// Hayati's β (rad), only on rows that use it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// +1 or −1.
    pub sign: i8,
    /// `"skew"`, `"parallel"`, `"intersecting"`, `"collinear"` or `"tool"`.
    pub relation: String,
    /// The joint position range `[lower, upper]` of q (rad or m), when the source gives one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<[f64; 2]>,
    /// The largest joint speed (rad/s or m/s), when the source gives one (URDF
    /// `<limit velocity>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    /// The largest joint torque or force (N m or N), when the source gives one (URDF
    /// `<limit effort>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub effort: Option<f64>,
    /// Viscous damping (N m s/rad or N s/m), when the source gives one (URDF
    /// `<dynamics damping>`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// Coulomb friction (N m or N), when the source gives one (URDF `<dynamics friction>`,
    /// MJCF `frictionloss`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction: Option<f64>,
    /// Rotor inertia (kg m²) or mass (kg) on the joint's own diagonal of the mass matrix
    /// (MJCF `armature`; URDF has none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub armature: Option<f64>,
    /// The link this joint moves, as one rigid body, when the source has masses (a URDF's
    /// `<inertial>`s); absent for kinematic-only sources.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertial: Option<InertialEntry>,
    /// 1σ of the joint axis' direction (rad), where its source states one (a fit to mesh
    /// circles or to measured points).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_direction: Option<f64>,
    /// 1σ of the joint axis' position across it (m), likewise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_position: Option<f64>,
    /// The share of the joint's candidate support its axis has, where the source weighs
    /// rivals (CAD and mesh evidence): 1 without a rival, 0.5 for a tie.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub confidence: Option<f64>,
    /// This row's own tolerance, where its axes' own bounds raised it above the document's
    /// `tolerance` (row i took axes i and i+1 as parallel, intersecting or collinear within
    /// it; the last row, the tool point as on the last axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<ToleranceEntry>,
}

/// `"inertial"` of a row: the mass properties of the link the joint moves (everything
/// rigidly attached to it included), in the frame that link carries (`base · A1 ⋯ Ai` at the
/// home pose: for standard DH the frame at the link's far end, for modified the frame at
/// its joint), as the Robotics Toolbox's `m`, `r` and `I` take them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InertialEntry {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link frame (m).
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, axes of the link frame, row-major (kg m²).
    pub inertia: [[f64; 3]; 3],
    /// The source's links welded into this one.
    pub links: Vec<String>,
}

impl InertialEntry {
    /// The entry of `body`, made of the source links `links`.
    pub fn new(body: &dhx_geom::RigidInertia, links: Vec<String>) -> Self {
        let i = &body.inertia;
        Self {
            mass: body.mass + 0.0,
            com: [body.com.x + 0.0, body.com.y + 0.0, body.com.z + 0.0],
            inertia: std::array::from_fn(|r| std::array::from_fn(|c| i[(r, c)] + 0.0)),
            links,
        }
    }
}

/// `"verification"`: the residuals of the table against its own input.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VerificationEntry {
    /// Whether every residual is within its limit.
    pub passed: bool,
    /// Random joint positions sampled (besides the home pose).
    pub samples: usize,
    /// Largest position error of any kind (m).
    pub max_position_error: f64,
    /// Largest rotation error of any kind (rad).
    pub max_rotation_error: f64,
    /// The position limit (m).
    pub position_tolerance: f64,
    /// The rotation limit (rad).
    pub rotation_tolerance: f64,
    /// Largest angle between a rebuilt and an input axis (rad).
    pub axis_angle: f64,
    /// Largest distance of a rebuilt frame origin from its input axis (m).
    pub axis_offset: f64,
    /// Rebuilt tip against the input tool point (m).
    pub tool_position: f64,
    /// Rebuilt tip against the input tool frame (rad).
    pub tool_angle: f64,
    /// DH forward kinematics against the axes' product of exponentials (m).
    pub fk_position: f64,
    /// The same, rotation (rad).
    pub fk_angle: f64,
    /// DH forward kinematics against the source's own (e.g. the URDF chain) (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source_position: Option<f64>,
    /// The same, rotation (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source_rotation: Option<f64>,
    /// Joint positions compared with the source (the home pose included).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source_samples: Option<usize>,
}

/// `"snap"`: what `--snap` rounded, and how far that moves the robot.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SnapEntry {
    /// How many numbers of the source were rounded.
    pub changed: usize,
    /// Largest tip position change between the source and the snapped source (m).
    pub position_change: f64,
    /// Largest tip rotation change (rad).
    pub rotation_change: f64,
}

impl From<&Verification> for VerificationEntry {
    fn from(v: &Verification) -> Self {
        Self {
            passed: v.passed(),
            samples: v.samples,
            max_position_error: v.max_position(),
            max_rotation_error: v.max_rotation(),
            position_tolerance: v.length_tolerance,
            rotation_tolerance: v.angle_tolerance,
            axis_angle: v.axis_angle,
            axis_offset: v.axis_offset,
            tool_position: v.tool_position,
            tool_angle: v.tool_angle,
            fk_position: v.fk_position,
            fk_angle: v.fk_angle,
            source_position: v.source.map(|s| s.position),
            source_rotation: v.source.map(|s| s.rotation),
            source_samples: v.source.map(|s| s.samples),
        }
    }
}

/// The DH-table document of `docs/formats.md`, plus dhx's own `verification` and `choices`
/// (readers ignore keys they do not know).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DhDocument {
    /// Format version, `"1"`.
    pub dhx: String,
    /// The robot's name.
    pub robot: String,
    /// The input it came from.
    pub source: String,
    /// `"standard"` or `"modified"`.
    pub convention: String,
    /// SI units.
    pub units: Units,
    /// World → first DH frame, 4x4 row-major.
    pub base: [[f64; 4]; 4],
    /// Last DH frame → tip, 4x4 row-major.
    pub tool: [[f64; 4]; 4],
    /// The rows, base to tip.
    pub joints: Vec<JointEntry>,
    /// Warnings about the geometry.
    pub warnings: Vec<String>,
    /// How the table reproduces its input.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub verification: Option<VerificationEntry>,
    /// The arbitrary choices made, in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub choices: Vec<String>,
    /// What `--snap` rounded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub snap: Option<SnapEntry>,
    /// For tree sources (URDF): the chain's base and tip links.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub chain: Option<ChainEntry>,
    /// For measured traces: the fit of each joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement: Option<Vec<MeasurementEntry>>,
    /// With `--nominal`: the table against the nominal one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nominal: Option<NominalEntry>,
    /// The tolerances the extraction took as zero. This document keeps every number at full
    /// precision; the table and Markdown print a value within them of zero as zero
    /// ([`DhDocument::cleaned`]), CSV and Python only arithmetic noise
    /// ([`DhDocument::denoised`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<ToleranceEntry>,
    /// Why the rows carry no masses although the source has some (an MJCF body's mass from
    /// its geoms), for the outputs that would carry them to say; not part of the JSON.
    #[serde(skip)]
    pub no_dynamics: Option<String>,
}

/// `"tolerance"`: what the extraction took as zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ToleranceEntry {
    /// Distances up to this are zero (m).
    pub linear: f64,
    /// Angles up to this are zero, and directions this close are parallel (rad).
    pub angular: f64,
}

/// One joint's fit from measured traces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementEntry {
    /// The joint.
    pub name: String,
    /// `"revolute"` (circle fit) or `"prismatic"` (line fit).
    #[serde(rename = "type")]
    pub kind: String,
    /// Points used.
    pub points: usize,
    /// File lines of the rows rejected as outliers.
    pub rejected_lines: Vec<u64>,
    /// Circle radius (m), revolute joints only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// RMS distance of the used points from the fit (m).
    pub rms: f64,
    /// Arc angle (rad) or travel (m) traced.
    pub span: f64,
    /// Standard uncertainty of the axis direction (rad).
    pub sigma_direction: f64,
    /// Standard uncertainty of the axis position (m).
    pub sigma_position: f64,
    /// Measured over commanded motion, when the file has q.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q_ratio: Option<f64>,
}

/// One row measured minus nominal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DeviationEntry {
    /// The joint.
    pub name: String,
    /// Δθ (rad).
    pub theta: f64,
    /// Δd (m).
    pub d: f64,
    /// Δa (m).
    pub a: f64,
    /// Δα (rad).
    pub alpha: f64,
}

/// `"nominal"`: the measured table against a nominal table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NominalEntry {
    /// The nominal table's file.
    pub source: String,
    /// Row by row, measured minus nominal.
    pub deviations: Vec<DeviationEntry>,
    /// Largest distance between the robots' target positions after registration (m).
    pub position_max: f64,
    /// RMS of that distance (m).
    pub position_rms: f64,
    /// Joint positions compared.
    pub samples: usize,
    /// The target in the nominal tip frame, as registered (m).
    pub target: [f64; 3],
}

/// `"chain"`: which part of a tree the table describes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainEntry {
    /// The base link (`base` is relative to it).
    pub base: String,
    /// The tip link (`tool` ends at it).
    pub tip: String,
    /// Gravity in the base link's frame (m/s²): 9.81 along the source root's −Z (the value
    /// Pinocchio and the Robotics Toolbox take), turned by the base's home pose in the root.
    /// `[0, 0, -9.81]` unless the base is turned against the root.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gravity: Option<[f64; 3]>,
}

impl DhDocument {
    /// The document of an extraction of `robot` read from `source`.
    pub fn new(robot: &str, source: &str, x: &Extraction) -> Self {
        let t = &x.table;
        Self {
            dhx: FORMAT_VERSION.into(),
            robot: robot.into(),
            source: source.into(),
            convention: t.convention.as_str().into(),
            units: Units {
                length: "m".into(),
                angle: "rad".into(),
            },
            base: to_rows(&t.base),
            tool: to_rows(&t.tool),
            joints: t
                .rows
                .iter()
                .zip(
                    x.row_tolerances
                        .iter()
                        .map(Some)
                        .chain(std::iter::repeat(None)),
                )
                .map(|(r, own)| JointEntry {
                    tolerance: own
                        .filter(|own| **own != x.tolerance)
                        .map(|own| ToleranceEntry {
                            linear: own.linear,
                            angular: own.angular,
                        }),
                    ..entry(r)
                })
                .collect(),
            warnings: x.warnings.iter().map(|w| w.message.clone()).collect(),
            verification: Some((&x.verification).into()),
            choices: x.choice_texts(),
            snap: None,
            chain: None,
            measurement: None,
            nominal: None,
            tolerance: Some(ToleranceEntry {
                linear: x.tolerance.linear,
                angular: x.tolerance.angular,
            }),
            no_dynamics: None,
        }
    }

    /// For people (table, Markdown): every value within the extraction's tolerance of zero
    /// made zero (and `-0` made `0`): a θ of `-1.8e-9` rad left by a URDF's rounded π/2,
    /// which the extraction took as zero, reads `0`. Lengths are compared with the linear
    /// tolerance, angles and the base and tool rotations' entries with the angular one. A
    /// document without a `tolerance` is returned as it is.
    #[must_use]
    pub fn cleaned(&self) -> DhDocument {
        match self.tolerance {
            Some(tol) => self.zeroed(tol),
            None => self.clone(),
        }
    }

    /// For code (CSV, Python): only arithmetic noise made zero — lengths within a thousandth
    /// of the linear tolerance (1e-12 of the model's size by default), angles within 1e-12
    /// rad (`a = -3.5e-17`, `d = 3.1e-33`). Code rebuilds the robot from these numbers, so
    /// a value the file really holds (the θ of a rounded π/2) stays: the model's FK stays
    /// within 1e-9 of its source.
    #[must_use]
    pub fn denoised(&self) -> DhDocument {
        match self.tolerance {
            Some(tol) => self.zeroed(ToleranceEntry {
                linear: tol.linear * 1e-3,
                angular: 1e-12,
            }),
            None => self.clone(),
        }
    }

    fn zeroed(&self, tol: ToleranceEntry) -> DhDocument {
        let zero = |v: f64, t: f64| if v.abs() <= t { 0.0 } else { v + 0.0 };
        let len = |v: f64| zero(v, tol.linear);
        let ang = |v: f64| zero(v, tol.angular);
        let pose = |m: &[[f64; 4]; 4]| {
            let mut out = *m;
            for row in out.iter_mut().take(3) {
                for (c, v) in row.iter_mut().enumerate() {
                    *v = if c == 3 { len(*v) } else { ang(*v) };
                }
            }
            out
        };
        let mut doc = self.clone();
        doc.base = pose(&self.base);
        doc.tool = pose(&self.tool);
        for j in &mut doc.joints {
            j.theta = ang(j.theta);
            j.d = len(j.d);
            j.a = len(j.a);
            j.alpha = ang(j.alpha);
            j.beta = j.beta.map(ang);
            if let Some(m) = &mut j.inertial {
                // a tensor's rotation noise: entries a trillionth of its largest
                let scale = m
                    .inertia
                    .iter()
                    .flatten()
                    .fold(0.0f64, |s, v| s.max(v.abs()));
                for v in m.inertia.iter_mut().flatten() {
                    *v = zero(*v, scale * 1e-12);
                }
                for v in &mut m.com {
                    *v = len(*v);
                }
            }
        }
        doc
    }

    /// The table this document describes.
    ///
    /// # Errors
    /// A wrong version, convention, joint type, sign or relation, or a base/tool that is not
    /// a rigid transform, named by element.
    pub fn table(&self) -> Result<DhTable, FormatError> {
        check_version(&self.dhx)?;
        let convention = match self.convention.as_str() {
            "standard" => Convention::Standard,
            "modified" => Convention::Modified,
            other => {
                return Err(FormatError::invalid(
                    "convention",
                    format!("unknown convention {other:?} (standard or modified)"),
                ));
            }
        };
        if self.units.length != "m" || self.units.angle != "rad" {
            return Err(FormatError::invalid(
                "units",
                "machine documents are SI: {\"length\": \"m\", \"angle\": \"rad\"}",
            ));
        }
        let rows = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| row(i, j))
            .collect::<Result<_, _>>()?;
        let base = from_rows(&self.base.map(|r| r.to_vec()), "base")?;
        let tool = from_rows(&self.tool.map(|r| r.to_vec()), "tool")?;
        Ok(DhTable {
            convention,
            base,
            tool,
            rows,
        })
    }
}

fn entry(r: &DhRow) -> JointEntry {
    JointEntry {
        name: r.name.clone(),
        kind: r.kind.as_str().into(),
        theta: r.theta + 0.0,
        d: r.d + 0.0,
        a: r.a + 0.0,
        alpha: r.alpha + 0.0,
        beta: r.beta.map(|b| b + 0.0),
        sign: if r.sign < 0.0 { -1 } else { 1 },
        relation: r.relation.as_str().into(),
        limits: r.limits.map(|(lo, hi)| [lo, hi]),
        velocity: None,
        effort: None,
        damping: None,
        friction: None,
        armature: None,
        inertial: None,
        sigma_direction: None,
        sigma_position: None,
        confidence: None,
        tolerance: None,
    }
}

fn row(i: usize, j: &JointEntry) -> Result<DhRow, FormatError> {
    let at = |f: &str| format!("joints[{i}].{f}");
    let kind = match j.kind.as_str() {
        "revolute" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        other => {
            return Err(FormatError::invalid(
                at("type"),
                format!("unknown joint type {other:?}"),
            ));
        }
    };
    let relation = match j.relation.as_str() {
        "skew" => RowRelation::Axes(Relation::Skew),
        "parallel" => RowRelation::Axes(Relation::Parallel),
        "intersecting" => RowRelation::Axes(Relation::Intersecting),
        "collinear" => RowRelation::Axes(Relation::Collinear),
        "tool" => RowRelation::Tool,
        other => {
            return Err(FormatError::invalid(
                at("relation"),
                format!("unknown relation {other:?}"),
            ));
        }
    };
    if j.sign != 1 && j.sign != -1 {
        return Err(FormatError::invalid(at("sign"), "must be 1 or -1"));
    }
    Ok(DhRow {
        name: j.name.clone(),
        kind,
        theta: j.theta,
        d: j.d,
        a: j.a,
        alpha: j.alpha,
        beta: j.beta,
        sign: f64::from(j.sign),
        relation,
        limits: j.limits.map(|[lo, hi]| (lo, hi)),
    })
}

/// Reads a DH-table JSON document.
///
/// # Errors
/// Syntax errors with their line and column, and a wrong major version.
pub fn read_dh(text: &str) -> Result<DhDocument, FormatError> {
    let doc: DhDocument = crate::error::parse_json(text)?;
    check_version(&doc.dhx)?;
    Ok(doc)
}
