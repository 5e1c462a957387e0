//! Forward kinematics of the axes themselves: the product of exponentials.
//!
//! This is the source's own kinematics, independent of any DH frame: each joint turns (or
//! slides) everything after it about (along) its home-pose axis, so
//! `T(q) = exp(ξ_1 q_1) ⋯ exp(ξ_n q_n) · T(0)`. The verification compares a DH table against
//! it at random joint positions.

use crate::ZChain;
use crate::{JointKind, Pose};
use dhx_geom::Line;
use nalgebra::{Rotation3, Translation3, Unit};

/// The pose at joint positions `q` of a body whose pose at the home pose is `home`, moved by
/// joints `(kind, axis line at home)` ordered base to tip (world frame, metres, radians).
///
/// ```
/// use dhx_extract::{poe_fk, JointKind, Pose};
/// use dhx_geom::Line;
/// use nalgebra::{Point3, Vector3};
/// let j = [(JointKind::Revolute, Line::through(Point3::new(1.0, 0.0, 0.0), Vector3::z()).unwrap())];
/// let tip = poe_fk(&j, &[std::f64::consts::PI], &Pose::identity());
/// assert!((tip.translation.vector - Vector3::new(2.0, 0.0, 0.0)).norm() < 1e-12);
/// ```
///
/// # Panics
/// If `q` and `joints` differ in length (a programming error).
pub fn poe_fk(joints: &[(JointKind, Line)], q: &[f64], home: &Pose) -> Pose {
    assert_eq!(joints.len(), q.len(), "one joint position per joint");
    let mut t = Pose::identity();
    for ((kind, line), &qi) in joints.iter().zip(q) {
        let e = line.direction();
        let step = match kind {
            JointKind::Revolute => {
                let r = Rotation3::from_axis_angle(&Unit::new_unchecked(e), qi);
                let c = line.point().coords;
                Pose::from_parts(Translation3::from(c - r * c), r)
            }
            JointKind::Prismatic => Pose::translation(e.x * qi, e.y * qi, e.z * qi),
        };
        t *= step;
    }
    t * home
}

/// [`poe_fk`] as a [`ZChain`]: each turn about a line through `c` is `T(c)·R(q)·T(−c)`, each
/// slide a motion along its line, then `home`. The verification evaluates it at its poses
/// in blocks, beside the table's chain.
pub(crate) fn poe_chain(joints: &[(JointKind, Line)], home: &Pose) -> ZChain {
    let mut chain = ZChain::new(Pose::identity());
    for (kind, line) in joints {
        let c = line.point().coords;
        match kind {
            JointKind::Revolute => chain
                .fixed(&Pose::translation(c.x, c.y, c.z))
                .joint_about(*kind, &line.direction())
                .fixed(&Pose::translation(-c.x, -c.y, -c.z)),
            JointKind::Prismatic => chain.joint_about(*kind, &line.direction()),
        };
    }
    chain.fixed(home);
    chain
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};
    use proptest::prelude::*;

    proptest! {
        /// The chain is the product of exponentials: the same pose as [`poe_fk`] at any
        /// joint values, for turning and sliding joints on lines anywhere.
        #[test]
        fn the_chain_is_the_product_of_exponentials(
            lines in prop::collection::vec(prop::array::uniform6(-2.0..2.0f64), 1..8),
            kinds in prop::collection::vec(any::<bool>(), 8),
            q in prop::collection::vec(-4.0..4.0f64, 8),
            home in prop::array::uniform6(-1.0..1.0f64),
        ) {
            let joints: Vec<(JointKind, Line)> = lines.iter().zip(&kinds).map(|(l, p)| {
                let kind = if *p { JointKind::Prismatic } else { JointKind::Revolute };
                let dir = Vector3::new(l[3], l[4], l[5]) + Vector3::new(0.0, 0.0, 2.5);
                (kind, Line::through(Point3::new(l[0], l[1], l[2]), dir).unwrap())
            }).collect();
            let home = Pose::from_parts(
                Translation3::new(home[0], home[1], home[2]),
                Rotation3::from_euler_angles(home[3], home[4], home[5]),
            );
            let n = joints.len();
            let want = poe_fk(&joints, &q[..n], &home);
            let got = poe_chain(&joints, &home).fk(&q[..n]);
            let d = (got.translation.vector - want.translation.vector).norm();
            let r = (got.rotation.matrix() - want.rotation.matrix()).norm();
            prop_assert!(d < 1e-13 && r < 1e-13, "{} {}", d, r);
        }
    }
}
