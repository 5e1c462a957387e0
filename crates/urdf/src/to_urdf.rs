//! A DH table written as a URDF: one joint per row about its DH Z axis, so any URDF tool can
//! load the DH model and its kinematics equal the source's.

use crate::Chain;
use crate::dynamics::{chain_dynamics, held_body_of, held_home_poses};
use crate::model::{UrdfInertial, UrdfJoint, UrdfJointKind, UrdfModel, UrdfVisual};
use crate::rpy::xyz_rpy;
use crate::{UrdfError, write_urdf};
use dhx_extract::{Convention, DhTable, JointKind, Pose};
use std::collections::HashMap;

/// Joint i as `pre · M(q) · post`, where `M(q)` is the joint's motion about (along) Z.
/// Standard: `Rz(θ + q) Tz(d) Tx(a) Rx(α) [Ry(β)] = M(q) · A(0)`; modified:
/// `Rx(α) [Ry(β)] Tx(a) Rz(θ + q) Tz(d) = A(0) · M(q)` (Rz(q), Tz(q) commute with Tz(d)).
fn split(table: &DhTable, i: usize) -> (Pose, Pose) {
    let a0 = table.rows[i].transform(table.convention, 0.0);
    match table.convention {
        Convention::Standard => (Pose::identity(), a0),
        Convention::Modified => (a0, Pose::identity()),
    }
}

/// What of the source a written URDF carries over: its joints' effort and velocity limits,
/// its links' inertials, visuals and collisions, re-expressed in the DH links that hold them.
#[derive(Debug, Clone, Copy)]
pub struct UrdfSource<'a> {
    /// The source model.
    pub model: &'a UrdfModel,
    /// The chain the table came from.
    pub chain: &'a Chain,
}

/// The URDF of `table`: links `base_link`, `<joint>_link` for each row, and `tip_link`;
/// joint origins from the table, axes `0 0 1`, position limits carried, the tool as a fixed
/// joint. With a `source`, each joint (by name) gets its effort and velocity limits, and
/// each DH link the mass properties (one `<inertial>` of the links welded into it, as
/// [`chain_dynamics`] finds them) and the visuals and collisions of the source links it
/// carries, placed where they were at the home pose (mesh file names as written); a base
/// link below the source's root keeps the root above it (a fixed joint at the base's home
/// pose), so gravity, the root's −Z, acts as in the source. Without one, the limits are
/// URDF's defaults, 0, and the links bare. A written link whose name the source's base, tip
/// or root already has gets `_dh` appended.
///
/// # Errors
/// [`UrdfError::Write`] if the writer fails.
pub fn dh_to_urdf(
    table: &DhTable,
    robot: &str,
    base_link: &str,
    tip_link: &str,
    source: Option<UrdfSource>,
) -> Result<String, UrdfError> {
    // the source's tree root, kept above the base so gravity (the root's -Z) stays where it
    // was for a base link turned against it
    let root = source
        .map(|s| s.model.root_of(&s.chain.base).to_string())
        .filter(|r| r != base_link && r != tip_link);
    let mut taken: Vec<String> = [base_link, tip_link]
        .into_iter()
        .map(str::to_string)
        .chain(root.clone())
        .collect();
    let mut links = vec![base_link.to_string()];
    let mut joints = Vec::new();
    if let (Some(root), Some(s)) = (&root, source) {
        let (xyz, rpy) = xyz_rpy(&s.model.pose_in_root(&s.chain.base));
        links.insert(0, root.clone());
        joints.push(fixed(
            format!("{root}_to_{base_link}"),
            root,
            base_link,
            xyz,
            rpy,
        ));
    }
    let mut carry = table.base;
    let mut parent = base_link.to_string();
    // each written link's frame at the home pose, in the base link's frame
    let mut frames = vec![Pose::identity()];
    for (i, row) in table.rows.iter().enumerate() {
        let (pre, post) = split(table, i);
        let origin = carry * pre;
        frames.push(frames[i] * origin);
        let (xyz, rpy) = xyz_rpy(&origin);
        let source_joint = source.and_then(|s| s.chain.joints.iter().find(|j| j.name == row.name));
        // a name of its own: `<joint>_link`, unless the source's base, tip or root has it
        let mut child = format!("{}_link", row.name);
        while taken.contains(&child) {
            child.push_str("_dh");
        }
        taken.push(child.clone());
        links.push(child.clone());
        joints.push(UrdfJoint {
            name: row.name.clone(),
            kind: match (row.kind, row.limits) {
                (JointKind::Prismatic, _) => UrdfJointKind::Prismatic,
                (JointKind::Revolute, Some(_)) => UrdfJointKind::Revolute,
                (JointKind::Revolute, None) => UrdfJointKind::Continuous,
            },
            parent: parent.clone(),
            child: child.clone(),
            xyz,
            rpy,
            axis: [0.0, 0.0, row.sign],
            limits: row.limits,
            drive: source_joint.and_then(|j| j.drive),
            friction: source_joint.and_then(|j| j.friction),
            mimic: None,
            line: None,
            exact_origin: None,
        });
        carry = post;
        parent = child;
    }
    let (xyz, rpy) = xyz_rpy(&(carry * table.tool));
    links.push(tip_link.to_string());
    joints.push(fixed(
        format!("{tip_link}_fixed"),
        &parent,
        tip_link,
        xyz,
        rpy,
    ));
    let mut model = UrdfModel::new(robot.to_string(), links, joints, &HashMap::new())?;
    if let Some(source) = source {
        model = carried_over(model, source, &frames, root.is_some());
    }
    write_urdf(&model)
}

fn fixed(name: String, parent: &str, child: &str, xyz: [f64; 3], rpy: [f64; 3]) -> UrdfJoint {
    UrdfJoint {
        name,
        kind: UrdfJointKind::Fixed,
        parent: parent.to_string(),
        child: child.to_string(),
        xyz,
        rpy,
        axis: [1.0, 0.0, 0.0],
        limits: None,
        drive: None,
        mimic: None,
        line: None,
        exact_origin: None,
        friction: None,
    }
}

/// `model` (the DH robot, link k's home frame `frames[k]`) with the source's inertials,
/// visuals and collisions moved into its links.
fn carried_over(model: UrdfModel, source: UrdfSource, frames: &[Pose], rooted: bool) -> UrdfModel {
    // the written links base to tip (after the source's root, when it is kept)
    let written: Vec<String> = model.links()[usize::from(rooted)..].to_vec();
    let inertials = chain_dynamics(source.model, source.chain, &frames[1..])
        .ok()
        .flatten()
        .map(|d| {
            d.links
                .iter()
                .zip(&written[1..])
                .map(|(body, link)| {
                    let i = &body.inertia;
                    UrdfInertial {
                        link: link.clone(),
                        origin: Pose::translation(body.com.x, body.com.y, body.com.z),
                        mass: body.mass,
                        inertia: [
                            i[(0, 0)],
                            i[(0, 1)],
                            i[(0, 2)],
                            i[(1, 1)],
                            i[(1, 2)],
                            i[(2, 2)],
                        ],
                        line: 0,
                        file: None,
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let body_of = held_body_of(source.model, source.chain);
    let home = held_home_poses(source.model, source.chain);
    let moved = |geometry: &[UrdfVisual]| -> Vec<UrdfVisual> {
        geometry
            .iter()
            .filter_map(|v| {
                let (&b, pose) = (body_of.get(&v.link)?, home.get(&v.link)?);
                Some(UrdfVisual {
                    link: written[b].clone(),
                    name: v.name.clone(),
                    origin: frames[b].inverse() * pose * v.origin,
                    geometry: v.geometry.clone(),
                })
            })
            .collect()
    };
    let visuals = moved(source.model.visuals());
    let collisions = moved(source.model.collisions());
    model
        .with_visuals(visuals, Vec::new())
        .with_bodies(collisions, inertials)
}
