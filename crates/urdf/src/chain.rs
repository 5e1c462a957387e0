//! From a URDF tree to one serial chain: choosing base and tip, joint axes at the home pose,
//! the chain's own forward kinematics, and snapping rounded numbers.

use crate::UrdfError;
use crate::model::{UrdfJoint, UrdfJointKind, UrdfModel};
use crate::note::UrdfNote;
use dhx_extract::{JointAxis, JointKind, Pose, RobotAxes, Tool, ZChain};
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
    /// Every joint from the chain's root (the base, or the link above it where base and tip
    /// branch apart) to the tip.
    pub joints: Vec<UrdfJoint>,
    /// The fixed joints from the root down to the base, when the base is not above the tip
    /// (UR's `base` frame is a fixed child of `base_link`): the chain goes up them first.
    pub up: Vec<UrdfJoint>,
    /// How the tip was chosen, when it was not given.
    pub tip_rule: Option<TipRule>,
}

/// How a default tip was chosen (`docs/conventions.md` §5, "The chain of a URDF").
#[derive(Debug, Clone, PartialEq)]
pub enum TipRule {
    /// The one leaf at the end of the longest chain.
    OnlyLeaf,
    /// Several frames are fixed to the arm's last moving body; `link` was taken by rule
    /// `rule` among `candidates`.
    ToolFrame {
        /// The rule that picked it (`tool0`, `flange`, a TCP-like name, the only leaf, the
        /// body itself).
        rule: &'static str,
        /// The body's links it chose from.
        candidates: Vec<String>,
        /// Branches below the body that were left out (fingers of a gripper), by the link
        /// they start at.
        branches: Vec<String>,
    },
}

impl TipRule {
    /// The choice in words, for the document's `choices`.
    pub fn describe(&self, tip: &str) -> String {
        match self {
            TipRule::OnlyLeaf => {
                format!("tip {tip:?}: the one end of the longest chain (no --tip given)")
            }
            TipRule::ToolFrame {
                rule,
                candidates,
                branches,
            } => {
                let left = if branches.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; the branches below it ({}) are shorter than the arm and left out, as a gripper's",
                        branches.join(", ")
                    )
                };
                format!(
                    "tip {tip:?}: of the frames fixed to the arm's last moving body ({}), the one {rule} (no --tip given){left}",
                    candidates.join(", ")
                )
            }
        }
    }
}

/// Chooses the chain from `base` (default: the root of the tip's tree, or the one root
/// link) to `tip` (default: where the arm ends, by the rule of `docs/conventions.md` §5). The
/// base may hang off the tip's tree by fixed joints (the chain then goes up them first).
///
/// # Errors
/// Unknown links, several roots without `base`, an ambiguous default tip (the message lists
/// the chains), a tip not reachable from the base through fixed joints up and any joints
/// down, a floating/planar/spherical joint in the chain, or a chain without movable joints.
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
    let (tip, tip_rule) = match tip {
        Some(t) => (t.to_string(), None),
        None => {
            // a base frame with nothing moving below it (UR's `base`) looks for the arm
            // from the link its fixed joints hang from
            let mut from = base.as_str();
            while depth_below(model, from) == 0 {
                match model.parent_of(from) {
                    Some(j) if j.kind == UrdfJointKind::Fixed => from = &j.parent,
                    _ => break,
                }
            }
            let (t, rule) = default_tip(model, from)?;
            (t, Some(rule))
        }
    };
    // the tip's ancestors, tip first
    let mut above_tip = vec![tip.as_str()];
    while let Some(j) = model.parent_of(above_tip[above_tip.len() - 1]) {
        above_tip.push(&j.parent);
    }
    // up from the base to the first of them, through fixed joints only
    let mut up = Vec::new();
    let mut root = base.as_str();
    while !above_tip.contains(&root) {
        let Some(j) = model.parent_of(root) else {
            return Err(UrdfError::NotBelow {
                base: base.clone(),
                tip: tip.clone(),
            });
        };
        up.push(j.clone());
        root = &j.parent;
    }
    let moving: Vec<&UrdfJoint> = up
        .iter()
        .filter(|j| j.kind != UrdfJointKind::Fixed)
        .collect();
    if let Some(first) = moving.first() {
        return Err(UrdfError::MovingAbove {
            base: base.clone(),
            tip: tip.clone(),
            joints: moving
                .iter()
                .map(|j| format!("{:?}", j.name))
                .collect::<Vec<_>>()
                .join(", "),
            line: first.line,
        });
    }
    up.reverse();
    let mut joints = Vec::new();
    let mut at = tip.as_str();
    while at != root {
        let j = model
            .parent_of(at)
            .expect("the root is an ancestor of the tip");
        joints.push(j.clone());
        at = &j.parent;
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
    Ok(Chain {
        base,
        tip,
        joints,
        up,
        tip_rule,
    })
}

/// The most movable joints on a path from `link` down to a leaf.
fn depth_below(model: &UrdfModel, link: &str) -> usize {
    model
        .children_of(link)
        .iter()
        .map(|j| usize::from(j.kind.is_movable()) + depth_below(model, &j.child))
        .max()
        .unwrap_or(0)
}

/// Where the arm below `base` ends. Down from the base, a single branch with movable
/// joints is followed; where several branch off, they are a gripper's fingers if each is
/// shorter (in movable joints) than the arm above them, and the arm ends there; otherwise
/// the one longest branch is followed, and several equally long ones are genuinely
/// different arms (an error listing them). The tip is then one of the frames fixed to the
/// arm's last moving body ([`tool_frame`]).
fn default_tip(model: &UrdfModel, base: &str) -> Result<(String, TipRule), UrdfError> {
    descend(model, base.to_string(), base.to_string(), 0).map(|(tip, rule, _)| (tip, rule))
}

/// [`default_tip`] from `at`, with `body` the last moving link above it and `depth` the
/// movable joints from the base to it; gives the tip, its rule, and the tip's depth.
fn descend(
    model: &UrdfModel,
    mut at: String,
    mut body: String,
    mut depth: usize,
) -> Result<(String, TipRule, usize), UrdfError> {
    let mut fixed_path = false;
    loop {
        let children = model.children_of(&at);
        // each child's branch with its movable joints (its own joint included)
        let moving: Vec<(&UrdfJoint, usize)> = children
            .iter()
            .map(|j| {
                (
                    *j,
                    usize::from(j.kind.is_movable()) + depth_below(model, &j.child),
                )
            })
            .filter(|(_, d)| *d > 0)
            .collect();
        let next = match moving.as_slice() {
            [] => None,
            [(j, _)] => Some(*j),
            several => {
                if depth > 0 && several.iter().all(|(_, d)| *d < depth) {
                    // a gripper's fingers: the arm ends at this body
                    let branches = several.iter().map(|(j, _)| j.child.clone()).collect();
                    let (tip, rule) = tool_frame(model, &body, branches);
                    return Ok((tip, rule, depth));
                }
                let best = several.iter().map(|(_, d)| *d).max().unwrap_or(0);
                let longest: Vec<&UrdfJoint> = several
                    .iter()
                    .filter(|(_, d)| *d == best)
                    .map(|(j, _)| *j)
                    .collect();
                match longest.as_slice() {
                    [one] => Some(*one),
                    _ => {
                        // genuinely different arms: each one's own end, as this rule
                        // continues down it (its fingers shorter than it, not than zero)
                        let mut ends: Vec<(String, usize)> = longest
                            .iter()
                            .map(|j| {
                                let (b, d) = if j.kind.is_movable() {
                                    (j.child.clone(), depth + 1)
                                } else {
                                    (body.clone(), depth)
                                };
                                match descend(model, j.child.clone(), b, d) {
                                    Ok((tip, _, d)) => {
                                        (format!("{at} → {tip} ({d} movable joints)"), d)
                                    }
                                    Err(_) => {
                                        (format!("{at} → {} (branching again below)", j.child), d)
                                    }
                                }
                            })
                            .collect();
                        ends.sort();
                        // a message, not a listing: the first dozen, and how many more
                        const SHOWN: usize = 12;
                        let count = ends.len();
                        let mut candidates = ends
                            .iter()
                            .take(SHOWN)
                            .map(|e| e.0.as_str())
                            .collect::<Vec<_>>()
                            .join(", ");
                        if count > SHOWN {
                            candidates.push_str(&format!(", and {} more", count - SHOWN));
                        }
                        return Err(UrdfError::AmbiguousTip {
                            count,
                            joints: ends.iter().map(|e| e.1).max().unwrap_or(depth),
                            candidates,
                        });
                    }
                }
            }
        };
        let Some(j) = next else {
            // the end of the arm: no movable joint below
            let (tip, rule) = if !fixed_path && model.children_of(&at).is_empty() {
                (at, TipRule::OnlyLeaf)
            } else {
                tool_frame(model, &body, Vec::new())
            };
            return Ok((tip, rule, depth));
        };
        if j.kind.is_movable() {
            depth += 1;
            body = j.child.clone();
            fixed_path = false;
        } else {
            fixed_path = true;
        }
        at = j.child.clone();
    }
}

/// Names that mark a tool frame, in order of preference: ROS-Industrial's `tool0` and
/// `flange`, then common TCP and end-effector names.
const TOOL_NAMES: [(&str, &str); 2] = [
    ("tool0", "named tool0 (ROS-Industrial)"),
    ("flange", "named flange (ROS-Industrial)"),
];

/// Parts of names that mark a tool point.
const TOOL_WORDS: [&str; 6] = [
    "tcp",
    "end_effector",
    "endeffector",
    "eef",
    "ee_link",
    "tool",
];

/// The tool frame among the links fixed to `body` (the arm's last moving link and every
/// link it reaches down through fixed joints): `tool0`, then `flange`, then a link whose
/// name holds a TCP or end-effector word (the deepest such), then the body's only leaf,
/// else the body's own link.
fn tool_frame(model: &UrdfModel, body: &str, branches: Vec<String>) -> (String, TipRule) {
    // the body's links with their depth below it, breadth first (file order within a level)
    let mut links: Vec<(String, usize)> = vec![(body.to_string(), 0)];
    let mut i = 0;
    while i < links.len() {
        let (link, d) = links[i].clone();
        for j in model.children_of(&link) {
            if j.kind == UrdfJointKind::Fixed {
                links.push((j.child.clone(), d + 1));
            }
        }
        i += 1;
    }
    let candidates: Vec<String> = links.iter().map(|l| l.0.clone()).collect();
    let rule = |rule: &'static str, link: &str| {
        (
            link.to_string(),
            TipRule::ToolFrame {
                rule,
                candidates: candidates.clone(),
                branches: branches.clone(),
            },
        )
    };
    for (name, why) in TOOL_NAMES {
        if let Some((l, _)) = links.iter().find(|(l, _)| l == name) {
            return rule(why, l);
        }
    }
    let lower = |l: &str| l.to_ascii_lowercase();
    if let Some((l, _)) = links
        .iter()
        .filter(|(l, _)| TOOL_WORDS.iter().any(|w| lower(l).contains(w)))
        .max_by_key(|(_, d)| *d)
    {
        return rule(
            "whose name marks a tool point (tcp, end_effector, eef, ee_link, tool; the deepest)",
            l,
        );
    }
    let leaves: Vec<&String> = links
        .iter()
        .map(|(l, _)| l)
        .filter(|l| model.children_of(l).is_empty())
        .collect();
    if let [one] = leaves.as_slice() {
        return rule("that ends it (its only leaf)", one);
    }
    rule(
        "that moves (the body's own link: no frame stands out)",
        body,
    )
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
    /// The link the joints start from: the base, or the link above it where the chain goes
    /// up to first.
    pub fn root(&self) -> &str {
        self.joints.first().map_or(&self.tip, |j| &j.parent)
    }

    /// The base link's pose in the root's frame: the fixed joints up to it composed.
    pub fn base_pose(&self) -> Pose {
        self.up.iter().fold(Pose::identity(), |t, j| t * j.origin())
    }

    /// The movable joints, base to tip.
    pub fn movable(&self) -> impl Iterator<Item = &UrdfJoint> {
        self.joints.iter().filter(|j| j.kind.is_movable())
    }

    /// The joint axes at the home pose (all q = 0) in the base link frame, and the tip link's
    /// pose as the tool frame. The URDF axis direction is the DH Z direction.
    pub fn axes(&self) -> RobotAxes {
        let mut t = self.base_pose().inverse();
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
                    tolerance: None,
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
        self.kinematics().fk(q)
    }

    /// The chain's forward kinematics prepared for many poses: each joint's origin (three
    /// sines and cosines) and axis worked out once and fixed joints folded into their
    /// neighbours, so a turn costs one sine and cosine (shared with the other side of a
    /// check) and one product ([`ZChain`]), where composing [`UrdfJoint::origin`] and
    /// [`UrdfJoint::motion`] costs four and two. The verification's hundreds of poses call it.
    pub fn kinematics(&self) -> ZChain {
        let mut chain = ZChain::new(self.base_pose().inverse());
        for j in &self.joints {
            chain.fixed(&j.origin());
            match j.kind {
                UrdfJointKind::Revolute | UrdfJointKind::Continuous => {
                    chain.joint_about(JointKind::Revolute, &j.unit_axis());
                }
                UrdfJointKind::Prismatic => {
                    chain.joint_about(JointKind::Prismatic, &j.unit_axis());
                }
                _ => {}
            }
        }
        chain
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
        // pose-written origins (MJCF) have no rounded digits of rpy to measure
        for j in self.joints.iter().filter(|j| j.exact_origin.is_none()) {
            let mut sum = 0.0;
            for v in j.rpy {
                let k = (v / FRAC_PI_2).round();
                let off = (v - k * FRAC_PI_2).abs();
                // within a few ulps of the multiple: exact as far as f64 goes (the digits,
                // which cost a decimal formatting, only for an angle near a right one)
                if off > 4.0 * f64::EPSILON * v.abs().max(1.0)
                    && off <= MAX_ROUNDING
                    && off <= 2.0 * written_unit(v)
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
            // a pose-written origin is snapped through its rpy, which then stand for it
            j.exact_origin = None;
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
                up: self.up.clone(),
                tip_rule: self.tip_rule.clone(),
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
            up: Vec::new(),
            tip_rule: None,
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
                    drive: None,
                    mimic: None,
                    line: None,
                    exact_origin: None,
                    friction: None,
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

    proptest::proptest! {
        /// The prepared FK (Rodrigues folded into each origin) against composing each
        /// joint's origin and motion the URDF way, on random chains of every joint kind,
        /// with the base above the first joint by fixed joints.
        #[test]
        fn prepared_fk_equals_the_urdf_composition(
            seed in proptest::collection::vec(-3.0f64..3.0, 64),
            kinds in proptest::collection::vec(0usize..4, 1..8),
        ) {
            let mut v = seed.iter().cycle().copied();
            let mut next3 = || [v.next().unwrap(), v.next().unwrap(), v.next().unwrap()];
            let joint = |name: String, kind, xyz, rpy, axis: [f64; 3]| UrdfJoint {
                name, kind, parent: "p".into(), child: "c".into(), xyz, rpy,
                axis: if axis.iter().all(|a| a.abs() < 0.1) { [0.0, 0.0, 1.0] } else { axis },
                limits: None, drive: None, mimic: None, line: None, exact_origin: None, friction: None,
            };
            let kinds_of = [
                crate::UrdfJointKind::Revolute,
                crate::UrdfJointKind::Continuous,
                crate::UrdfJointKind::Prismatic,
                crate::UrdfJointKind::Fixed,
            ];
            let joints: Vec<UrdfJoint> = kinds
                .iter()
                .enumerate()
                .map(|(i, &k)| joint(format!("j{i}"), kinds_of[k], next3(), next3(), next3()))
                .collect();
            let up = vec![joint("u".into(), crate::UrdfJointKind::Fixed, next3(), next3(), [1.0, 0.0, 0.0])];
            let q: Vec<f64> = joints.iter().filter(|j| j.kind.is_movable()).map(|_| next3()[0]).collect();
            let chain = Chain { up, tip_rule: None, base: "b".into(), tip: "t".into(), joints };
            let mut plain = chain.base_pose().inverse();
            let mut qs = q.iter();
            for j in &chain.joints {
                plain *= j.origin();
                if j.kind.is_movable() {
                    plain *= j.motion(*qs.next().unwrap());
                }
            }
            let fast = chain.kinematics().fk(&q);
            let scale = 1.0 + plain.translation.vector.norm();
            proptest::prop_assert!((fast.translation.vector - plain.translation.vector).norm() < 1e-13 * scale);
            proptest::prop_assert!((fast.rotation.matrix() - plain.rotation.matrix()).norm() < 1e-13);
        }
    }
}
