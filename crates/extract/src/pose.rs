//! Rigid poses and frame construction.

use nalgebra::{IsometryMatrix3, Matrix3, Point3, Rotation3, Translation3, Vector3};

/// A rigid transform (rotation matrix and translation), f64. Frames are poses of a frame in
/// its parent: columns of the rotation are the frame's X, Y, Z axes.
pub type Pose = IsometryMatrix3<f64>;

/// The pose of a right-handed frame at `origin` with unit axes `x` and `z` (`y = z × x`).
/// The caller guarantees `x ⟂ z`, both unit.
pub(crate) fn frame(origin: Point3<f64>, x: Vector3<f64>, z: Vector3<f64>) -> Pose {
    let y = z.cross(&x);
    let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    IsometryMatrix3::from_parts(Translation3::from(origin.coords), rot)
}

/// The angle of `to` from `from` about `axis` (all unit, both ⟂ `axis`), in (−π, π].
pub(crate) fn angle_about(from: &Vector3<f64>, to: &Vector3<f64>, axis: &Vector3<f64>) -> f64 {
    let a = from.cross(to).dot(axis).atan2(from.dot(to));
    // atan2(−0, −1) = −π: keep the half-open range (−π, π].
    if a <= -std::f64::consts::PI {
        std::f64::consts::PI
    } else {
        a
    }
}

/// The rotation angle (rad) of a rotation matrix, robust near 0 and π.
pub(crate) fn rotation_angle(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    let axis = Vector3::new(
        m[(2, 1)] - m[(1, 2)],
        m[(0, 2)] - m[(2, 0)],
        m[(1, 0)] - m[(0, 1)],
    );
    let trace = m[(0, 0)] + m[(1, 1)] + m[(2, 2)];
    (axis.norm()).atan2(trace - 1.0)
}
