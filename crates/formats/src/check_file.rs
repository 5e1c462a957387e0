//! The report of `dhx check`: the JSON other programs read (`docs/formats.md`,
//! "`dhx check --format json`") and the table people read, both from one [`CheckDocument`].

use crate::FormatError;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// A whole check: a URDF's joint axes against its own visual meshes. SI units (m, rad),
/// points in the chain base link's frame at the home pose.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckDocument {
    /// The URDF.
    pub file: String,
    /// The chain's base link.
    pub base: String,
    /// The chain's tip link.
    pub tip: String,
    /// No joint fails (disagrees, conflicts or is misaligned).
    pub passed: bool,
    /// How many joints had mesh evidence to be checked against.
    pub checked: usize,
    /// Per movable joint, base to tip.
    pub joints: Vec<CheckJoint>,
    /// Visuals skipped and other notes.
    pub notes: Vec<String>,
}

/// One joint of the check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckJoint {
    /// The URDF joint.
    pub name: String,
    /// `agrees`, `disagrees`, `conflicts`, `misaligned`, `ambiguous` or `no evidence`.
    pub verdict: String,
    /// The parent body (its first link).
    pub parent: String,
    /// The child body.
    pub child: String,
    /// The URDF's axis.
    pub urdf_axis: CheckAxis,
    /// The axis the meshes show (null without evidence or for a split).
    pub mesh_axis: Option<CheckAxis>,
    /// The mating point of the features.
    pub contact: Option<[f64; 3]>,
    /// Angle between the two axes (rad); null without evidence.
    pub angle: Option<f64>,
    /// Distance of the URDF axis from the meshes' at `contact` (m); null without evidence
    /// and for prismatic joints.
    pub offset: Option<f64>,
    /// The offset this joint was held to (m).
    pub allowed_offset: f64,
    /// The angle this joint was held to (rad).
    pub allowed_angle: f64,
    /// The chosen family's share of the support of it and its best rival.
    pub confidence: f64,
    /// Axial distance between the two bodies' nearest features (m).
    pub gap: Option<f64>,
    /// The axis fit's residual (m).
    pub fit_rms: Option<f64>,
    /// Pairs of mating features of equal radius.
    pub equal_radius_pairs: usize,
    /// Other coaxial families the two bodies share.
    pub rival_families: usize,
    /// Circles found on each body.
    pub circles: CircleCounts,
    /// The features the axis was fitted to.
    pub features: Vec<CheckFeature>,
    /// Mating circles that face each other but miss (a shaft and its bore drawn apart).
    pub split: Option<CheckSplit>,
}

/// A line: a point and a unit direction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CheckAxis {
    /// A point of the line (m).
    pub point: [f64; 3],
    /// Its unit direction.
    pub direction: [f64; 3],
}

/// How many circles each body shows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CircleCounts {
    /// On the parent body.
    pub parent: usize,
    /// On the child body.
    pub child: usize,
}

/// A circular feature of one body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckFeature {
    /// The part (link) it is on.
    pub part: String,
    /// `parent` or `child`.
    pub side: String,
    /// `edge` (a loop of sharp or boundary edges) or `surface` (a ring of a cylindrical
    /// surface patch).
    pub kind: String,
    /// Its centre (m).
    pub center: [f64; 3],
    /// Its unit normal (the circle's axis).
    pub normal: [f64; 3],
    /// Its radius (m).
    pub radius: f64,
    /// The circle fit's residual (m).
    pub rms: f64,
    /// The arc it covers (rad, up to 2π).
    pub coverage: f64,
}

/// Two mating circles that are not coaxial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckSplit {
    /// The parent body's circle.
    pub parent: CheckFeature,
    /// The child body's circle.
    pub child: CheckFeature,
    /// Distance between their axes (m).
    pub offset: f64,
    /// Angle between their normals (rad).
    pub angle: f64,
    /// Their distance along the axis (m).
    pub gap: f64,
}

impl CheckDocument {
    /// The document as pretty JSON, with a final newline.
    ///
    /// # Errors
    /// Never for a document built from finite numbers; the serialiser's message otherwise.
    pub fn to_json(&self) -> Result<String, FormatError> {
        serde_json::to_string_pretty(self)
            .map(|s| s + "\n")
            .map_err(|e| FormatError::Write {
                format: "JSON",
                message: e.to_string(),
            })
    }

    /// Reads a check report written by `dhx check --format json`.
    ///
    /// # Errors
    /// Text that is not such a report; the message says where.
    pub fn from_json(text: &str) -> Result<Self, FormatError> {
        crate::error::parse_json(text)
    }

    /// The table people read: one row per joint (angles in mrad, lengths in mm) with the
    /// evidence in words, then a summary line. `angle` and `offset` are the tolerances asked
    /// for (rad, m), shown in the heading.
    pub fn table(&self, angle: f64, offset: f64) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{}: chain {} → {}, the model's joint axes against its visual meshes (tolerance {:.1} mrad, {:.2} mm or 5× the fit residual)",
            self.file,
            self.base,
            self.tip,
            angle * 1e3,
            offset * 1e3
        );
        let _ = writeln!(
            s,
            "{:<24} {:<12} {:>10} {:>10} {:>6} {:>8} {:>9}  evidence",
            "joint", "verdict", "angle/mrad", "offset/mm", "conf", "gap/mm", "rms/µm"
        );
        let count = |v: &str| self.joints.iter().filter(|j| j.verdict == v).count();
        let fails = self
            .joints
            .iter()
            .filter(|j| matches!(j.verdict.as_str(), "disagrees" | "conflicts" | "misaligned"))
            .count();
        for j in &self.joints {
            let num = |v: Option<f64>, k: f64, p: usize| match v {
                Some(v) if v.is_finite() => format!("{:.*}", p, v * k),
                _ => "-".into(),
            };
            let _ = writeln!(
                s,
                "{:<24} {:<12} {:>10} {:>10} {:>6.2} {:>8} {:>9}  {}",
                j.name,
                j.verdict,
                num(j.angle, 1e3, 3),
                num(j.offset, 1e3, 3),
                j.confidence,
                // a split's gap and residual are its two circles'
                num(j.split.as_ref().map_or(j.gap, |s| Some(s.gap)), 1e3, 2),
                num(
                    j.split
                        .as_ref()
                        .map_or(j.fit_rms, |s| Some(s.parent.rms.max(s.child.rms))),
                    1e6,
                    1
                ),
                j.evidence()
            );
        }
        let _ = writeln!(
            s,
            "{} of {} joints checked against the meshes: {} agree, {fails} disagree (or conflict, or are misaligned), {} ambiguous; {} without evidence",
            self.checked,
            self.joints.len(),
            count("agrees"),
            count("ambiguous"),
            count("no evidence")
        );
        s
    }
}

impl CheckJoint {
    /// The evidence of the table's last column, in words.
    fn evidence(&self) -> String {
        if let (None, Some(sp)) = (&self.mesh_axis, &self.split) {
            return format!(
                "mating circles not coaxial: {} r{:.2} and {} r{:.2} mm face each other {:.2} mm apart across the axis ({:.2} mm along it); the URDF axis is {:.3} and {:.3} mm from them",
                self.parent,
                sp.parent.radius * 1e3,
                self.child,
                sp.child.radius * 1e3,
                sp.offset * 1e3,
                sp.gap * 1e3,
                self.urdf_axis.distance(&sp.parent.center) * 1e3,
                self.urdf_axis.distance(&sp.child.center) * 1e3
            );
        }
        if self.mesh_axis.is_none() {
            return format!(
                "no coaxial features on {} ({} circles) and {} ({} circles)",
                self.parent, self.circles.parent, self.child, self.circles.child
            );
        }
        let radii = |side: &str| {
            self.features
                .iter()
                .filter(|f| f.side == side)
                .map(|f| format!("r{:.1}", f.radius * 1e3))
                .collect::<Vec<_>>()
                .join(" ")
        };
        format!(
            "{}{} [{}] ~ {} [{}] mm{}",
            if self.verdict == "conflicts" {
                "nothing near the URDF axis; the bodies' only family lies elsewhere (a wrong axis, or links in line?): "
            } else {
                ""
            },
            self.parent,
            radii("parent"),
            self.child,
            radii("child"),
            if self.rival_families > 0 {
                format!(", {} other families", self.rival_families)
            } else {
                String::new()
            }
        )
    }
}

impl CheckAxis {
    /// The distance of `p` from the line (m).
    pub fn distance(&self, p: &[f64; 3]) -> f64 {
        let d = nalgebra::Vector3::from(self.direction);
        let w = nalgebra::Vector3::from(*p) - nalgebra::Vector3::from(self.point);
        w.cross(&d).norm() / d.norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn feature(side: &str, z: f64, r: f64) -> CheckFeature {
        CheckFeature {
            part: format!("{side}_link"),
            side: side.into(),
            kind: "edge".into(),
            center: [0.003, 0.0, z],
            normal: [0.0, 0.0, 1.0],
            radius: r,
            rms: 2e-7,
            coverage: std::f64::consts::TAU,
        }
    }

    fn document() -> CheckDocument {
        let joint = CheckJoint {
            name: "j1".into(),
            verdict: "misaligned".into(),
            parent: "base".into(),
            child: "arm".into(),
            urdf_axis: CheckAxis {
                point: [0.0; 3],
                direction: [0.0, 0.0, 2.0],
            },
            mesh_axis: None,
            contact: None,
            angle: Some(0.0),
            offset: Some(0.003),
            allowed_offset: 5e-4,
            allowed_angle: 2e-3,
            confidence: 0.0,
            gap: None,
            fit_rms: None,
            equal_radius_pairs: 0,
            rival_families: 0,
            circles: CircleCounts {
                parent: 4,
                child: 3,
            },
            features: vec![],
            split: Some(CheckSplit {
                parent: feature("parent", 0.1, 0.02),
                child: feature("child", 0.1002, 0.02),
                offset: 0.001,
                angle: 0.0,
                gap: 2e-4,
            }),
        };
        CheckDocument {
            file: "r.urdf".into(),
            base: "base".into(),
            tip: "tool".into(),
            passed: false,
            checked: 1,
            joints: vec![joint],
            notes: vec!["a note".into()],
        }
    }

    #[test]
    fn json_round_trips_and_nulls_stay_null() {
        let doc = document();
        let text = doc.to_json().unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert!(v["joints"][0]["mesh_axis"].is_null() && v["joints"][0]["gap"].is_null());
        assert_eq!(v["joints"][0]["split"]["parent"]["side"], "parent");
        assert_eq!(CheckDocument::from_json(&text).unwrap(), doc);
    }

    #[test]
    fn the_table_words_a_split_with_the_urdf_axis_distances() {
        let t = document().table(2e-3, 5e-4);
        // the URDF axis (along z through the origin) is 3 mm from both circle centres
        assert!(
            t.contains("the URDF axis is 3.000 and 3.000 mm from them"),
            "{t}"
        );
        assert!(t.contains("0.20"), "the split's gap in mm: {t}");
        assert!(t.ends_with("1 of 1 joints checked against the meshes: 0 agree, 1 disagree (or conflict, or are misaligned), 0 ambiguous; 0 without evidence\n"));
    }
}
