//! Comparing a robot's table with its expected one: parameter by parameter, then whether the
//! kinematics differ or only the representation.

use dhx_extract::{DhTable, JointRange, compare_fk};
use dhx_formats::DhDocument;
use serde::{Deserialize, Serialize};

/// Tolerances of a comparison (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Lengths: d, a, and the translations of base and tool.
    pub length: f64,
    /// Angles: θ, α, β, and the rotations of base and tool.
    pub angle: f64,
}

/// One parameter that differs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Difference {
    /// The joint's name (or `base`, `tool`, `structure`).
    pub joint: String,
    /// The parameter (`theta`, `d`, `a`, `alpha`, `beta`, `type`, `name`, `position`, `rotation`,
    /// `joints`, `convention`).
    pub parameter: String,
    /// The expected value.
    pub expected: serde_json::Value,
    /// The value now.
    pub actual: serde_json::Value,
}

/// The verdict of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Every parameter within tolerance.
    Same,
    /// Parameters differ but the forward kinematics agree within tolerance: another valid
    /// choice of X axes, signs or frames.
    Representation,
    /// The robot moves differently.
    Kinematics,
}

/// What a comparison found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// The verdict.
    pub verdict: Verdict,
    /// Every parameter outside tolerance.
    pub differences: Vec<Difference>,
    /// Largest tip position difference of the two tables over sampled joint positions (m),
    /// when parameters differ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fk_position: Option<f64>,
    /// The same for rotation (rad).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fk_rotation: Option<f64>,
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

fn pose_diff(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> (f64, f64) {
    let t = (0..3)
        .map(|i| (a[i][3] - b[i][3]).powi(2))
        .sum::<f64>()
        .sqrt();
    // rotation angle of Aᵀ B from its trace and axis vector
    let m = |i: usize, j: usize| (0..3).map(|k| a[k][i] * b[k][j]).sum::<f64>();
    let axis = [m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)];
    let s = axis.iter().map(|v| v * v).sum::<f64>().sqrt();
    (t, s.atan2(m(0, 0) + m(1, 1) + m(2, 2) - 1.0))
}

/// Joint positions sampled for the kinematic comparison.
pub const FK_SAMPLES: usize = 64;

/// Compares `actual` with `expected`.
pub fn compare(expected: &DhDocument, actual: &DhDocument, tol: &Tolerances) -> Comparison {
    let mut diffs = Vec::new();
    let mut push = |joint: &str, parameter: &str, e: serde_json::Value, a: serde_json::Value| {
        diffs.push(Difference {
            joint: joint.to_string(),
            parameter: parameter.to_string(),
            expected: e,
            actual: a,
        });
    };
    let structural = expected.joints.len() != actual.joints.len()
        || expected
            .joints
            .iter()
            .zip(&actual.joints)
            .any(|(e, a)| e.kind != a.kind);
    if expected.joints.len() != actual.joints.len() {
        push(
            "structure",
            "joints",
            expected.joints.len().into(),
            actual.joints.len().into(),
        );
    }
    if expected.convention != actual.convention {
        push(
            "structure",
            "convention",
            expected.convention.clone().into(),
            actual.convention.clone().into(),
        );
    }
    for (e, a) in expected.joints.iter().zip(&actual.joints) {
        if e.kind != a.kind {
            push(
                &a.name,
                "type",
                e.kind.clone().into(),
                a.kind.clone().into(),
            );
        }
        if e.name != a.name {
            push(
                &a.name,
                "name",
                e.name.clone().into(),
                a.name.clone().into(),
            );
        }
        for (p, x, y, angle) in [
            ("theta", e.theta, a.theta, true),
            ("d", e.d, a.d, false),
            ("a", e.a, a.a, false),
            ("alpha", e.alpha, a.alpha, true),
            ("beta", e.beta.unwrap_or(0.0), a.beta.unwrap_or(0.0), true),
        ] {
            let off = if angle {
                wrap(y - x).abs()
            } else {
                (y - x).abs()
            };
            let limit = if angle { tol.angle } else { tol.length };
            // NaN is never within tolerance
            if off.is_nan() || off > limit {
                push(&a.name, p, x.into(), y.into());
            }
        }
        if e.sign != a.sign {
            push(&a.name, "sign", e.sign.into(), a.sign.into());
        }
        if e.relation != a.relation {
            push(
                &a.name,
                "relation",
                e.relation.clone().into(),
                a.relation.clone().into(),
            );
        }
        if e.limits != a.limits {
            push(
                &a.name,
                "limits",
                serde_json::to_value(e.limits).unwrap_or_default(),
                serde_json::to_value(a.limits).unwrap_or_default(),
            );
        }
    }
    for (name, e, a) in [
        ("base", &expected.base, &actual.base),
        ("tool", &expected.tool, &actual.tool),
    ] {
        let (dt, dr) = pose_diff(e, a);
        if dt.is_nan() || dt > tol.length {
            push(name, "position", dt.into(), 0.0.into());
        }
        if dr.is_nan() || dr > tol.angle {
            push(name, "rotation", dr.into(), 0.0.into());
        }
    }
    if diffs.is_empty() {
        return Comparison {
            verdict: Verdict::Same,
            differences: diffs,
            fk_position: None,
            fk_rotation: None,
        };
    }
    let tables: Option<(DhTable, DhTable)> = if structural {
        None
    } else {
        expected.table().ok().zip(actual.table().ok())
    };
    let Some((te, ta)) = tables else {
        return Comparison {
            verdict: Verdict::Kinematics,
            differences: diffs,
            fk_position: None,
            fk_rotation: None,
        };
    };
    let ranges: Vec<JointRange> = ta.rows.iter().map(|r| (r.kind, r.limits)).collect();
    let scale = 1.0;
    let (ke, ka) = (te.kinematics(), ta.kinematics());
    let fk = compare_fk(&ranges, &ke, &ka, FK_SAMPLES, scale);
    let only_limits = diffs.iter().all(|d| d.parameter == "limits");
    let verdict = if only_limits || (fk.position <= tol.length && fk.rotation <= tol.angle) {
        Verdict::Representation
    } else {
        Verdict::Kinematics
    };
    Comparison {
        verdict,
        differences: diffs,
        fk_position: Some(fk.position),
        fk_rotation: Some(fk.rotation),
    }
}
