//! Forward kinematics of the axes themselves: the product of exponentials.
//!
//! This is the source's own kinematics, independent of any DH frame: each joint turns (or
//! slides) everything after it about (along) its home-pose axis, so
//! `T(q) = exp(ξ_1 q_1) ⋯ exp(ξ_n q_n) · T(0)`. The verification compares a DH table against
//! it at random joint positions.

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
