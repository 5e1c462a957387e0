//! A DH table written as a URDF: one joint per row about its DH Z axis, so any URDF tool can
//! load the DH model and its kinematics equal the source's.

use crate::Chain;
use crate::dynamics::{chain_dynamics, held_body_of};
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
/// carries, placed where they were at the home pose (mesh file names as written). Without
/// one, the limits are URDF's defaults, 0, and the links bare.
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
    let mut links = vec![base_link.to_string()];
    let mut joints = Vec::new();
    let mut carry = table.base;
    let mut parent = base_link.to_string();
    // each written link's frame at the home pose, in the base link's frame
    let mut frames = vec![Pose::identity()];
    for (i, row) in table.rows.iter().enumerate() {
        let (pre, post) = split(table, i);
        let origin = carry * pre;
        frames.push(frames[i] * origin);
        let (xyz, rpy) = xyz_rpy(&origin);
        let child = format!("{}_link", row.name);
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
            drive: source
                .and_then(|s| s.chain.joints.iter().find(|j| j.name == row.name))
                .and_then(|j| j.drive),
            mimic: None,
            line: None,
            exact_origin: None,
        });
        carry = post;
        parent = child;
    }
    let (xyz, rpy) = xyz_rpy(&(carry * table.tool));
    links.push(tip_link.to_string());
    joints.push(UrdfJoint {
        name: format!("{tip_link}_fixed"),
        kind: UrdfJointKind::Fixed,
        parent,
        child: tip_link.to_string(),
        xyz,
        rpy,
        axis: [1.0, 0.0, 0.0],
        limits: None,
        drive: None,
        mimic: None,
        line: None,
        exact_origin: None,
    });
    let mut model = UrdfModel::new(robot.to_string(), links, joints, &HashMap::new())?;
    if let Some(source) = source {
        model = carried_over(model, source, &frames);
    }
    write_urdf(&model)
}

/// `model` (the DH robot, link k's home frame `frames[k]`) with the source's inertials,
/// visuals and collisions moved into its links.
fn carried_over(model: UrdfModel, source: UrdfSource, frames: &[Pose]) -> UrdfModel {
    let written: Vec<String> = model.links().to_vec();
    let inertials = chain_dynamics(source.model, source.chain, &frames[1..])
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
                    }
                })
                .collect()
        })
        .unwrap_or_default();
    let body_of = held_body_of(source.model, source.chain);
    let home = source.model.home_poses(&source.chain.base);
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
