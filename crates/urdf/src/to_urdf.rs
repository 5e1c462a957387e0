//! A DH table written as a URDF: one joint per row about its DH Z axis, so any URDF tool can
//! load the DH model and its kinematics equal the source's.

use crate::Chain;
use crate::model::{UrdfJoint, UrdfJointKind, UrdfModel};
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

/// URDF's fixed-axis roll, pitch, yaw of `m` (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
///
/// The pitch comes from `atan2(−r20, √(r00² + r10²))`, not `asin(−r20)`, which loses half
/// the digits near ±90°; at ±90° exactly (gimbal lock) roll is 0 and yaw takes the rest.
/// The recomposed rotation is exact to rounding everywhere.
fn rpy(m: &nalgebra::Matrix3<f64>) -> [f64; 3] {
    let c = m[(0, 0)].hypot(m[(1, 0)]);
    let pitch = (-m[(2, 0)]).atan2(c);
    if c > 1e-12 {
        [
            m[(2, 1)].atan2(m[(2, 2)]),
            pitch,
            m[(1, 0)].atan2(m[(0, 0)]),
        ]
    } else {
        [0.0, pitch, (-m[(0, 1)]).atan2(m[(1, 1)])]
    }
}

fn xyz_rpy(p: &Pose) -> ([f64; 3], [f64; 3]) {
    let t = p.translation.vector;
    let [r, pi, y] = rpy(p.rotation.matrix());
    (
        [t.x + 0.0, t.y + 0.0, t.z + 0.0],
        [r + 0.0, pi + 0.0, y + 0.0],
    )
}

/// The URDF of `table`: links `base_link`, `<joint>_link` for each row, and `tip_link`;
/// joint origins from the table, axes `0 0 1`, position limits carried, the tool as a fixed
/// joint. `source`, the chain the table came from, gives each joint (by name) its effort
/// and velocity limits; without one they are written as URDF's defaults, 0.
///
/// # Errors
/// [`UrdfError::Write`] if the writer fails.
pub fn dh_to_urdf(
    table: &DhTable,
    robot: &str,
    base_link: &str,
    tip_link: &str,
    source: Option<&Chain>,
) -> Result<String, UrdfError> {
    let mut links = vec![base_link.to_string()];
    let mut joints = Vec::new();
    let mut carry = table.base;
    let mut parent = base_link.to_string();
    for (i, row) in table.rows.iter().enumerate() {
        let (pre, post) = split(table, i);
        let (xyz, rpy) = xyz_rpy(&(carry * pre));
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
                .and_then(|c| c.joints.iter().find(|j| j.name == row.name))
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
    let model = UrdfModel::new(robot.to_string(), links, joints, &HashMap::new())?;
    write_urdf(&model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;
    use proptest::prelude::*;

    proptest! {
        /// rpy → matrix → rpy → matrix is exact, near gimbal lock too.
        #[test]
        fn rpy_recomposes_exactly(r in -3.1..3.1f64, p in -1.0..1.0f64, y in -3.1..3.1f64, near in any::<bool>()) {
            // half the cases within 1e-6 of pitch = ±90°
            let p = if near { p.signum() * (std::f64::consts::FRAC_PI_2 - 1e-6 * p.abs()) } else { p * 1.5 };
            let m = Rotation3::from_euler_angles(r, p, y);
            let [a, b, c] = rpy(m.matrix());
            let back = Rotation3::from_euler_angles(a, b, c);
            prop_assert!((back.matrix() - m.matrix()).norm() < 1e-14);
        }
    }
}
