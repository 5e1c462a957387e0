//! From a URDF tree to one serial chain: choosing base and tip, joint axes at the home pose,
//! the chain's own forward kinematics, and snapping rounded numbers.

use crate::UrdfError;
use crate::model::{UrdfJoint, UrdfJointKind, UrdfModel};
use crate::note::UrdfNote;
use dhx_extract::{JointAxis, JointKind, Pose, RobotAxes, Tool};
use nalgebra::Point3;
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write as _;

/// The joints from a base link to a tip link, in order (fixed joints included).
#[derive(Debug, Clone)]
pub struct Chain {
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
    /// Every joint from base to tip.
    pub joints: Vec<UrdfJoint>,
}

/// Chooses the chain from `base` (default: the root of the tip's tree, or the one root
/// link) to `tip` (default: the one leaf at the end of the longest chain, counted in movable
/// joints).
///
/// # Errors
/// Unknown links, several roots without `base`, an ambiguous default tip (the message lists
/// the candidates), a tip not below the base, a floating/planar/spherical joint in the chain,
/// or a chain without movable joints.
pub fn select_chain(
    model: &UrdfModel,
    base: Option<&str>,
    tip: Option<&str>,
) -> Result<Chain, UrdfError> {
    for name in base.iter().chain(tip.iter()) {
        if !model.has_link(name) {
            return Err(model.no_such_link(name));
        }
    }
    let base = match (base, tip) {
        (Some(b), _) => b.to_string(),
        // the root of the tip's own tree, whatever else the file holds
        (None, Some(t)) => {
            let mut at = t;
            while let Some(j) = model.parent_of(at) {
                at = &j.parent;
            }
            at.to_string()
        }
        (None, None) => {
            let roots = model.roots();
            match roots.as_slice() {
                [one] => one.to_string(),
                _ => {
                    return Err(UrdfError::SeveralRoots {
                        roots: roots.join(", "),
                    });
                }
            }
        }
    };
    let tip = match tip {
        Some(t) => t.to_string(),
        None => default_tip(model, &base)?,
    };
    let mut joints = Vec::new();
    let mut at = tip.as_str();
    while at != base {
        match model.parent_of(at) {
            Some(j) => {
                joints.push(j.clone());
                at = &j.parent;
            }
            None => {
                return Err(UrdfError::NotBelow {
                    base: base.clone(),
                    tip: tip.clone(),
                });
            }
        }
    }
    joints.reverse();
    for j in &joints {
        if !j.kind.is_movable() && j.kind != UrdfJointKind::Fixed {
            return Err(UrdfError::UnsupportedJoint {
                joint: j.name.clone(),
                kind: j.kind.as_str(),
                line: j.line,
            });
        }
    }
    if !joints.iter().any(|j| j.kind.is_movable()) {
        return Err(UrdfError::NoMovableJoint { base, tip });
    }
    Ok(Chain { base, tip, joints })
}

/// The leaves below `base` with their movable-joint depth.
fn leaves(model: &UrdfModel, base: &str) -> Vec<(String, usize)> {
    let mut out = Vec::new();
    let mut stack = vec![(base.to_string(), 0usize)];
    while let Some((link, depth)) = stack.pop() {
        let mut any = false;
        for j in model.children_of(&link) {
            any = true;
            stack.push((j.child.clone(), depth + usize::from(j.kind.is_movable())));
        }
        if !any {
            out.push((link, depth));
        }
    }
    out
}

fn default_tip(model: &UrdfModel, base: &str) -> Result<String, UrdfError> {
    let leaves = leaves(model, base);
    let best = leaves.iter().map(|l| l.1).max().unwrap_or(0);
    let mut candidates: Vec<&str> = leaves
        .iter()
        .filter(|l| l.1 == best)
        .map(|l| l.0.as_str())
        .collect();
    candidates.sort_unstable();
    match candidates.as_slice() {
        [one] => Ok(one.to_string()),
        _ => Err(UrdfError::AmbiguousTip {
            count: candidates.len(),
            joints: best,
            candidates: candidates.join(", "),
        }),
    }
}

/// The tree below each root, one link a line, with its movable-joint depth; leaves are
/// marked as tips with the number of movable joints to them.
pub fn tree_text(model: &UrdfModel) -> String {
    let mut out = format!("robot {:?}\n", model.name());
    for root in model.roots() {
        let mut stack = vec![(root.to_string(), 0usize, 0usize, None::<&UrdfJoint>)];
        while let Some((link, indent, depth, via)) = stack.pop() {
            let pad = "  ".repeat(indent);
            let children = model.children_of(&link);
            let joint = via
                .map(|j| format!("--[{} {}]--> ", j.name, j.kind.as_str()))
                .unwrap_or_default();
            let leaf = if children.is_empty() {
                format!("   (tip candidate: {depth} movable joints)")
            } else {
                String::new()
            };
            let _ = writeln!(out, "{pad}{joint}{link}{leaf}");
            for j in children.into_iter().rev() {
                let d = depth + usize::from(j.kind.is_movable());
                stack.push((j.child.clone(), indent + 1, d, Some(j)));
            }
        }
    }
    out
}

impl Chain {
    /// The movable joints, base to tip.
    pub fn movable(&self) -> impl Iterator<Item = &UrdfJoint> {
        self.joints.iter().filter(|j| j.kind.is_movable())
    }

    /// The joint axes at the home pose (all q = 0) in the base link frame, and the tip link's
    /// pose as the tool frame. The URDF axis direction is the DH Z direction.
    pub fn axes(&self) -> RobotAxes {
        let mut t = Pose::identity();
        let mut axes = Vec::new();
        for j in &self.joints {
            t *= j.origin();
            if j.kind.is_movable() {
                axes.push(JointAxis {
                    name: j.name.clone(),
                    kind: if j.kind == UrdfJointKind::Prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    },
                    point: Some(Point3::from(t.translation.vector)),
                    direction: t.rotation * j.unit_axis(),
                    limits: j.limits,
                });
            }
        }
        RobotAxes {
            axes,
            tool: Tool::Frame(t),
        }
    }

    /// The tip link's pose in the base link frame at movable-joint positions `q`, composed
    /// the URDF way (origin, then the joint's motion about its own axis), independent of DH.
    ///
    /// # Panics
    /// If `q` does not have one value per movable joint.
    pub fn fk(&self, q: &[f64]) -> Pose {
        let mut t = Pose::identity();
        let mut qs = q.iter();
        for j in &self.joints {
            t *= j.origin();
            if j.kind.is_movable() {
                let qi = qs.next().expect("one joint position per movable joint");
                t *= j.motion(*qi);
            }
        }
        assert!(qs.next().is_none(), "one joint position per movable joint");
        t
    }

    /// Messages about joints the DH table can only express as independent rows.
    pub fn mimic_notes(&self) -> Vec<UrdfNote> {
        self.movable()
            .filter_map(|j| {
                j.mimic.as_ref().map(|m| UrdfNote::Mimic {
                    joint: j.name.clone(),
                    leader: m.joint.clone(),
                    multiplier: m.multiplier,
                    offset: m.offset,
                })
            })
            .collect()
    }

    /// How far its right angles are from exact: URDFs spell π/2 as `1.5708` or π as
    /// `3.141592653`, which parse to numbers 4e-6 and 6e-10 rad off. Of every joint origin,
    /// the sum of how far its rpy angles are from the multiple of π/2 they are to the digits
    /// written (within two units of the last digit of their shortest decimal form, which
    /// f64 keeps, so that truncated and sloppy last digits count); the largest such sum, or
    /// `None` when every right angle is exact to f64 (or there is none). Consecutive axes
    /// can be that far from parallel by the writing alone. A number more than 1 mrad off
    /// (`1.6`) is no rounded right angle, whatever its digits.
    pub fn right_angle_rounding(&self) -> Option<f64> {
        let mut worst: Option<f64> = None;
        for j in &self.joints {
            let mut sum = 0.0;
            for v in j.rpy {
                let k = (v / FRAC_PI_2).round();
                let off = (v - k * FRAC_PI_2).abs();
                // within a few ulps of the multiple: exact as far as f64 goes
                if off > 4.0 * f64::EPSILON * v.abs().max(1.0)
                    && off <= 2.0 * written_unit(v)
                    && off <= MAX_ROUNDING
                {
                    sum += off;
                }
            }
            if sum > 0.0 {
                worst = Some(worst.map_or(sum, |w: f64| w.max(sum)));
            }
        }
        worst
    }

    /// A copy whose rounded numbers are made exact: rpy angles within `angle` (rad) of a
    /// multiple of π/2 become that multiple, axes within `angle` of a coordinate axis become
    /// it, and origin coordinates smaller than `length` (m) become zero. Returns the copy and
    /// how many numbers changed.
    pub fn snapped(&self, angle: f64, length: f64) -> (Chain, usize) {
        let mut count = 0;
        let mut joints = self.joints.clone();
        for j in &mut joints {
            for v in &mut j.rpy {
                let k = (*v / FRAC_PI_2).round();
                if (*v - k * FRAC_PI_2).abs() <= angle && *v != k * FRAC_PI_2 {
                    *v = k * FRAC_PI_2;
                    count += 1;
                }
            }
            for v in &mut j.xyz {
                if v.abs() <= length && *v != 0.0 {
                    *v = 0.0;
                    count += 1;
                }
            }
            let a = nalgebra::Vector3::from(j.axis);
            let n = a.norm();
            if n > 0.0 {
                let abs = a.abs();
                let i = abs.imax();
                let m = abs[i];
                let off = (a.norm_squared() - m * m).max(0.0).sqrt().atan2(m);
                if off <= angle && a.iter().enumerate().any(|(k, &v)| k != i && v != 0.0) {
                    let mut axis = [0.0; 3];
                    axis[i] = a[i].signum();
                    j.axis = axis;
                    count += 1;
                }
            }
        }
        (
            Chain {
                base: self.base.clone(),
                tip: self.tip.clone(),
                joints,
            },
            count,
        )
    }
}

/// The most a written right angle may be off to count as one (rad): `1.57` is 0.8 mrad off.
const MAX_ROUNDING: f64 = 1e-3;

/// A unit of the last decimal digit of `v` as written (its shortest round-trip decimal
/// form): 1e-4 for `1.5708`, 1e-9 for `3.141592653`.
fn written_unit(v: f64) -> f64 {
    let text = format!("{:e}", v.abs());
    // d.ddddde±x: the digits after the point, less the exponent
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let decimals = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i32;
    let exponent: i32 = exponent.parse().unwrap_or(0);
    10f64.powi(exponent - decimals)
}

#[cfg(test)]
mod tests {
    use super::*;

    // the rounded constants URDFs carry are what this tests
    #[allow(clippy::approx_constant)]
    #[test]
    fn written_right_angles_are_measured_by_how_far_they_are_off() {
        assert_eq!(written_unit(1.5708), 1e-4);
        assert!((written_unit(3.141592653) - 1e-9).abs() < 1e-24);
        assert!((written_unit(-0.000123) - 1e-6).abs() < 1e-21);
        let chain = |rpys: &[[f64; 3]]| Chain {
            base: "b".into(),
            tip: "t".into(),
            joints: rpys
                .iter()
                .map(|&rpy| UrdfJoint {
                    name: "j".into(),
                    kind: crate::UrdfJointKind::Revolute,
                    parent: "b".into(),
                    child: "t".into(),
                    xyz: [0.0; 3],
                    rpy,
                    axis: [0.0, 0.0, 1.0],
                    limits: None,
                    mimic: None,
                    line: None,
                })
                .collect(),
        };
        // exact right angles and angles that are no right angle: nothing
        assert_eq!(
            chain(&[[FRAC_PI_2, 0.0, -std::f64::consts::PI]]).right_angle_rounding(),
            None
        );
        assert_eq!(chain(&[[0.5, 1.2345, 0.0]]).right_angle_rounding(), None);
        // 1.5708 twice in one origin: the offsets add
        let off = 1.5708 - FRAC_PI_2;
        let r = chain(&[[1.5708, 0.0, 1.5708], [1.5708, 0.0, 0.0]]).right_angle_rounding();
        assert!((r.unwrap() - 2.0 * off).abs() < 1e-15, "{r:?}");
        // a truncated pi counts; 1.571 is pi/2 to its 3 decimals
        assert!(
            chain(&[[3.141592653, 0.0, 0.0]])
                .right_angle_rounding()
                .is_some()
        );
        assert!(chain(&[[1.571, 0.0, 0.0]]).right_angle_rounding().is_some());
        // 1.57 is 0.8 mrad off and counts; 1.6 (29 mrad off) means 1.6; 1.5709 (1.0e-4
        // off) is within two units of its last digit, 1.5711 (3.0e-4) is not
        assert!(chain(&[[1.57, 0.0, 0.0]]).right_angle_rounding().is_some());
        assert_eq!(chain(&[[1.6, 0.0, 0.0]]).right_angle_rounding(), None);
        assert!(
            chain(&[[1.5709, 0.0, 0.0]])
                .right_angle_rounding()
                .is_some()
        );
        assert_eq!(chain(&[[1.5711, 0.0, 0.0]]).right_angle_rounding(), None);
    }
}
