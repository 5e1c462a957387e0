//! The joint-axes JSON: `{"dhx": "1", "units": …, "axes": […], "tool_point", "tool_frame"}`.

use crate::matrix::{from_rows, to_rows};
use crate::{FORMAT_VERSION, FormatError, check_version};
use dhx_extract::{JointAxis, JointKind, RobotAxes, Tool};
use nalgebra::{Point3, Vector3};
use serde::{Deserialize, Serialize};

/// An axes file as read: the engine's input plus what the file says about itself.
#[derive(Debug, Clone, PartialEq)]
pub struct AxesDocument {
    /// The robot's name, if the file gives one (`"robot"`).
    pub robot: Option<String>,
    /// The axes in metres.
    pub axes: RobotAxes,
    /// Per axis, what the file records of its fit (`radius`, `fit_rms`, `evidence`).
    pub diagnostics: Vec<AxisDiagnostics>,
}

#[derive(Deserialize, Serialize)]
struct Units {
    length: String,
}

#[derive(Deserialize, Serialize)]
struct AxisEntry {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(rename = "type", default, skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    #[serde(default)]
    point: Option<Vec<f64>>,
    #[serde(default)]
    direction: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    radius: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fit_rms: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    evidence: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma_direction: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma_position: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    confidence: Option<f64>,
}

/// Optional per-axis diagnostics of an axes file (`radius`, `fit_rms`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisDiagnostics {
    /// Radius of the circle the axis was fitted from (m).
    pub radius: Option<f64>,
    /// RMS distance of the fitted points from it (m).
    pub fit_rms: Option<f64>,
    /// How many coaxial circle pairs support it (CAD).
    pub evidence: Option<u64>,
    /// 1σ of its direction from the fit's covariance (rad).
    pub sigma_direction: Option<f64>,
    /// 1σ of its position across the axis, at its point (m).
    pub sigma_position: Option<f64>,
    /// The share of the joint's candidate support its axis has (CAD and mesh evidence):
    /// 1 without a rival, 0.5 for a tie.
    pub confidence: Option<f64>,
}

#[derive(Deserialize, Serialize)]
struct AxesFile {
    dhx: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    robot: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    about: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    units: Option<Units>,
    axes: Vec<AxisEntry>,
    #[serde(default)]
    tool_point: Option<Vec<f64>>,
    #[serde(default)]
    tool_frame: Option<Vec<Vec<f64>>>,
}

/// Metres per unit of a length unit name.
fn metres_per(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1.0),
        "mm" => Some(1e-3),
        "cm" => Some(1e-2),
        "in" => Some(0.0254),
        _ => None,
    }
}

fn vec3(v: &[f64], element: &str) -> Result<[f64; 3], FormatError> {
    match v {
        [x, y, z] => Ok([*x, *y, *z]),
        _ => Err(FormatError::invalid(
            element,
            format!("must be three numbers, found {}", v.len()),
        )),
    }
}

/// Reads an axes file (JSON text). Lengths are converted to metres from `units.length`
/// (`m`, `mm`, `cm`, `in`; default `m`) unless `units_override` gives metres per file unit.
///
/// # Errors
/// [`FormatError`] naming the element: syntax, version, a missing or zero direction, a
/// wrong vector length, an unknown joint type or unit, an axis without evidence.
///
/// ```
/// let doc = dhx_formats::read_axes(r#"{"dhx": "1", "units": {"length": "mm"},
///   "axes": [{"name": "J1", "type": "revolute", "point": [0, 0, 100], "direction": [0, 0, 1]}],
///   "tool_point": [200, 0, 100]}"#, None).unwrap();
/// assert_eq!(doc.axes.axes[0].point.unwrap().z, 0.1);
/// ```
pub fn read_axes(text: &str, units_override: Option<f64>) -> Result<AxesDocument, FormatError> {
    let file: AxesFile = crate::error::parse_json(text)?;
    check_version(&file.dhx)?;
    let scale = match (units_override, &file.units) {
        (Some(s), _) => s,
        (None, Some(u)) => metres_per(&u.length).ok_or_else(|| {
            FormatError::invalid(
                "units.length",
                format!("unknown length unit {:?} (use m, mm, cm or in)", u.length),
            )
        })?,
        (None, None) => 1.0,
    };
    if file.axes.is_empty() {
        return Err(FormatError::invalid(
            "axes",
            "has no axis: give at least one",
        ));
    }
    let mut axes = Vec::with_capacity(file.axes.len());
    for (i, entry) in file.axes.iter().enumerate() {
        let at = |field: &str| format!("axes[{i}].{field}");
        let name = entry.name.clone().unwrap_or_else(|| format!("J{}", i + 1));
        let kind = match entry.kind.as_deref() {
            None | Some("revolute") | Some("continuous") => JointKind::Revolute,
            Some("prismatic") => JointKind::Prismatic,
            Some(other) => {
                return Err(FormatError::invalid(
                    at("type"),
                    format!("unknown joint type {other:?} (use revolute or prismatic)"),
                ));
            }
        };
        let Some(direction) = &entry.direction else {
            let why = if entry.evidence == Some(0) || entry.point.is_none() {
                format!(
                    "axis {name:?} has no direction: its source found no evidence for it; supply the axis"
                )
            } else {
                format!("axis {name:?} has no direction")
            };
            return Err(FormatError::invalid(at("direction"), why));
        };
        let d = vec3(direction, &at("direction"))?;
        let dir = Vector3::from(d);
        if dir.amax() < 1e-12 {
            return Err(FormatError::invalid(
                at("direction"),
                format!("axis {name:?}: the direction has zero length"),
            ));
        }
        let point = match &entry.point {
            Some(p) => Some(Point3::from(vec3(p, &at("point"))?) * scale),
            None if kind == JointKind::Prismatic => None,
            None => {
                return Err(FormatError::invalid(
                    at("point"),
                    format!("revolute axis {name:?} has no point, so its line is unknown"),
                ));
            }
        };
        axes.push(JointAxis {
            name,
            kind,
            point,
            direction: dir,
            limits: None,
            tolerance: None,
        });
    }
    let tool = match (&file.tool_frame, &file.tool_point) {
        (Some(rows), _) => {
            let mut f = from_rows(rows, "tool_frame")?;
            f.translation.vector *= scale;
            Tool::Frame(f)
        }
        (None, Some(p)) => Tool::Point(Point3::from(vec3(p, "tool_point")?) * scale),
        (None, None) => Tool::None,
    };
    // a share of support: a value outside [0, 1] would be carried into every document
    if let Some(i) = file
        .axes
        .iter()
        .position(|e| e.confidence.is_some_and(|c| !(0.0..=1.0).contains(&c)))
    {
        return Err(FormatError::invalid(
            format!("axes[{i}].confidence"),
            "a share of the joint's support, from 0 to 1".to_string(),
        ));
    }
    let diagnostics = file
        .axes
        .iter()
        .map(|e| AxisDiagnostics {
            radius: e.radius.map(|r| r * scale),
            fit_rms: e.fit_rms.map(|r| r * scale),
            evidence: e.evidence,
            sigma_direction: e.sigma_direction,
            sigma_position: e.sigma_position.map(|r| r * scale),
            confidence: e.confidence,
        })
        .collect();
    Ok(AxesDocument {
        robot: file.robot,
        axes: RobotAxes { axes, tool },
        diagnostics,
    })
}

/// An axis as a source found it: its name and type are known, its line may not be (a CAD
/// joint without evidence), and is then written as `"point": null, "direction": null`.
#[derive(Debug, Clone, PartialEq)]
pub struct FoundAxis {
    /// The joint's name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// The axis: a point (optional for prismatic joints) and a direction; `None` when the
    /// source shows no evidence for it.
    pub line: Option<(Option<Point3<f64>>, Vector3<f64>)>,
}

/// Writes an axes file (metres). `about` documents where the values come from;
/// `diagnostics` (one per axis, or empty) adds `radius` and `fit_rms`.
pub fn write_axes(
    robot: Option<&str>,
    about: Option<&str>,
    axes: &RobotAxes,
    diagnostics: &[AxisDiagnostics],
) -> String {
    let found: Vec<FoundAxis> = axes
        .axes
        .iter()
        .map(|a| FoundAxis {
            name: a.name.clone(),
            kind: a.kind,
            line: Some((a.point, a.direction)),
        })
        .collect();
    write_found_axes(robot, about, &found, diagnostics, &axes.tool)
}

/// Writes an axes file in which some axes may be missing (`"point": null, "direction":
/// null, "evidence": 0`), so that a reader stops on them by name.
pub fn write_found_axes(
    robot: Option<&str>,
    about: Option<&str>,
    axes: &[FoundAxis],
    diagnostics: &[AxisDiagnostics],
    tool: &Tool,
) -> String {
    let file = AxesFile {
        dhx: FORMAT_VERSION.into(),
        robot: robot.map(str::to_string),
        about: about.map(str::to_string),
        units: Some(Units { length: "m".into() }),
        axes: axes
            .iter()
            .enumerate()
            .map(|(i, a)| AxisEntry {
                name: Some(a.name.clone()),
                radius: diagnostics.get(i).and_then(|d| d.radius),
                fit_rms: diagnostics.get(i).and_then(|d| d.fit_rms),
                // only a fit's finite σ: JSON has no infinity
                sigma_direction: diagnostics
                    .get(i)
                    .and_then(|d| d.sigma_direction)
                    .filter(|v| v.is_finite()),
                sigma_position: diagnostics
                    .get(i)
                    .and_then(|d| d.sigma_position)
                    .filter(|v| v.is_finite()),
                confidence: a
                    .line
                    .and(diagnostics.get(i).and_then(|d| d.confidence))
                    .filter(|v| v.is_finite()),
                kind: Some(a.kind.as_str().into()),
                point: a
                    .line
                    .and_then(|(p, _)| p)
                    .map(|p| p.coords.iter().map(|v| v + 0.0).collect()),
                direction: a
                    .line
                    .map(|(_, d)| d.normalize().iter().map(|v| v + 0.0).collect()),
                evidence: match a.line {
                    None => Some(0),
                    Some(_) => diagnostics.get(i).and_then(|d| d.evidence),
                },
            })
            .collect(),
        tool_point: match tool {
            Tool::Point(p) => Some(p.coords.iter().copied().collect()),
            Tool::Frame(f) => Some(f.translation.vector.iter().copied().collect()),
            Tool::None => None,
        },
        tool_frame: match tool {
            Tool::Frame(f) => Some(to_rows(f).iter().map(|r| r.to_vec()).collect()),
            _ => None,
        },
    };
    let mut s = serde_json::to_string_pretty(&file).expect("plain data serialises");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> String {
        read_axes(text, None).unwrap_err().to_string()
    }

    #[test]
    fn errors_name_the_element() {
        assert!(err("{").contains("line 1"));
        assert!(err(r#"{"dhx": "2", "axes": []}"#).contains("version \"2\""));
        assert!(err(r#"{"dhx": "1", "axes": []}"#).starts_with("axes:"));
        let e = err(
            r#"{"dhx": "1", "axes": [{"point": [0,0,0], "direction": [0,0,1]},
            {"point": [0,0,0], "direction": [0,0,0]}]}"#,
        );
        assert!(
            e.starts_with("axes[1].direction") && e.contains("zero length"),
            "{e}"
        );
        let e = err(r#"{"dhx": "1", "axes": [{"point": [0,0], "direction": [0,0,1]}]}"#);
        assert!(
            e.starts_with("axes[0].point") && e.contains("three numbers"),
            "{e}"
        );
        let e = err(
            r#"{"dhx": "1", "axes": [{"name": "J9", "point": null, "direction": null, "evidence": 0}]}"#,
        );
        assert!(e.contains("J9") && e.contains("no evidence"), "{e}");
        let e = err(
            r#"{"dhx": "1", "axes": [{"type": "ball", "point": [0,0,0], "direction": [0,0,1]}]}"#,
        );
        assert!(e.starts_with("axes[0].type"), "{e}");
        let e = err(
            r#"{"dhx": "1", "units": {"length": "furlong"}, "axes": [{"point": [0,0,0], "direction": [0,0,1]}]}"#,
        );
        assert!(e.starts_with("units.length"), "{e}");
        let e = err(
            r#"{"dhx": "1", "axes": [{"point": [0,0,0], "direction": [0,0,1]}],
            "tool_frame": [[1,0,0,0],[0,2,0,0],[0,0,1,0],[0,0,0,1]]}"#,
        );
        assert!(
            e.starts_with("tool_frame") && e.contains("orthonormal"),
            "{e}"
        );
    }

    /// A value of the wrong type is named by its JSON path, in the axes file and in a DH
    /// document, as well as by its line and column.
    #[test]
    fn wrong_types_are_named_by_their_path() {
        let e = err(
            r#"{"dhx": "1", "axes": [{"point": [0,0,0], "direction": [0,0,1]},
            {"point": [0,"x",0], "direction": [0,0,1]}]}"#,
        );
        assert!(
            e.contains("line 2") && e.contains("axes[1].point[1]: invalid type"),
            "{e}"
        );
        let dh = r#"{"dhx": "1", "robot": "r", "source": "s", "convention": "standard",
            "units": {"length": "m", "angle": "rad"},
            "base": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
            "tool": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]],
            "joints": [], "warnings": [], "verification": "bogus"}"#;
        let e = crate::read_dh(dh).unwrap_err().to_string();
        assert!(
            e.contains("line 5") && e.contains("verification: invalid type"),
            "{e}"
        );
        // a syntax error has no path to name
        let e = crate::read_dh("{\"dhx\": ").unwrap_err().to_string();
        assert!(e.starts_with("not a valid document (line 1"), "{e}");
    }

    #[test]
    fn axes_without_evidence_are_written_null_and_stop_the_reader() {
        let found = [
            FoundAxis {
                name: "J1".into(),
                kind: JointKind::Revolute,
                line: Some((Some(Point3::new(0.0, 0.0, 0.3)), Vector3::z())),
            },
            FoundAxis {
                name: "J2".into(),
                kind: JointKind::Revolute,
                line: None,
            },
        ];
        let text = write_found_axes(Some("r"), None, &found, &[], &Tool::None);
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["axes"][1]["point"], serde_json::Value::Null);
        assert_eq!(v["axes"][1]["direction"], serde_json::Value::Null);
        assert_eq!(v["axes"][1]["evidence"], 0);
        assert_eq!(v["axes"][0]["point"][2], 0.3);
        let e = read_axes(&text, None).unwrap_err().to_string();
        assert!(
            e.starts_with("axes[1].direction") && e.contains("\"J2\"") && e.contains("no evidence"),
            "{e}"
        );
    }

    #[test]
    fn unknown_keys_are_ignored_and_the_round_trip_is_exact() {
        let text = r#"{"dhx": "1.3", "future": {"x": 1}, "axes": [
            {"name": "A", "type": "revolute", "point": [0.1, 0.2, 0.3], "direction": [0, 0, 2], "radius": 0.05},
            {"name": "B", "type": "prismatic", "direction": [1, 0, 0]}],
            "tool_point": [1, 2, 3]}"#;
        let doc = read_axes(text, None).unwrap();
        assert_eq!(doc.axes.axes[1].point, None);
        let again = read_axes(&write_axes(None, None, &doc.axes, &[]), None).unwrap();
        assert_eq!(again.axes.axes[0].point, doc.axes.axes[0].point);
        assert_eq!(again.axes.axes[0].direction, Vector3::z());
        assert_eq!(again.axes.tool, doc.axes.tool);
    }
}
