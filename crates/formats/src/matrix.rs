//! 4x4 row-major nested lists ⇄ poses.

use crate::FormatError;
use dhx_extract::Pose;
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

/// A pose as the formats write it: 4x4, row-major, nested lists; −0 written as 0.
pub(crate) fn to_rows(p: &Pose) -> [[f64; 4]; 4] {
    let m = p.to_homogeneous();
    let mut out = [[0.0; 4]; 4];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = m[(r, c)] + 0.0;
        }
    }
    out
}

/// Reads a 4x4 rigid transform, checking it is one (orthonormal right-handed rotation
/// within 1e-6, last row 0 0 0 1).
pub(crate) fn from_rows(rows: &[Vec<f64>], element: &str) -> Result<Pose, FormatError> {
    if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
        return Err(FormatError::invalid(
            element,
            "must be a 4x4 matrix (four rows of four numbers)",
        ));
    }
    let last = &rows[3];
    if last[0].abs() > 1e-9
        || last[1].abs() > 1e-9
        || last[2].abs() > 1e-9
        || (last[3] - 1.0).abs() > 1e-9
    {
        return Err(FormatError::invalid(
            element,
            "the last row must be [0, 0, 0, 1]",
        ));
    }
    let r = Matrix3::from_fn(|i, j| rows[i][j]);
    let err = (r.transpose() * r - Matrix3::identity()).norm();
    if err > 1e-6 || r.determinant() < 0.0 {
        return Err(FormatError::invalid(
            element,
            format!(
                "the rotation part is not orthonormal and right-handed (|R^T R - I| = {err:.1e})"
            ),
        ));
    }
    // The nearest rotation (polar decomposition R = U Vᵀ), exact to rounding, so that the
    // file's last digits do not propagate; for an orthonormal input it changes nothing.
    let svd = r.svd(true, true);
    let (u, v_t) = (svd.u.expect("requested"), svd.v_t.expect("requested"));
    let rot = Rotation3::from_matrix_unchecked(u * v_t);
    let t = Vector3::new(rows[0][3], rows[1][3], rows[2][3]);
    Ok(Pose::from_parts(Translation3::from(t), rot))
}
