//! Poses as URDF writes them: `xyz` and fixed-axis `rpy`, exact to rounding.

use dhx_extract::Pose;

/// URDF's fixed-axis roll, pitch, yaw of `m` (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
///
/// The pitch comes from `atan2(−r20, √(r00² + r10²))`, not `asin(−r20)`, which loses half
/// the digits near ±90°; at ±90° exactly (gimbal lock) roll is 0 and yaw takes the rest.
/// The recomposed rotation is exact to rounding everywhere.
pub(crate) fn rpy(m: &nalgebra::Matrix3<f64>) -> [f64; 3] {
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

pub(crate) fn xyz_rpy(p: &Pose) -> ([f64; 3], [f64; 3]) {
    let t = p.translation.vector;
    let [r, pi, y] = rpy(p.rotation.matrix());
    (
        [t.x + 0.0, t.y + 0.0, t.z + 0.0],
        [r + 0.0, pi + 0.0, y + 0.0],
    )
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
