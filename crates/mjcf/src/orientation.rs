//! MJCF's five ways of writing a frame's orientation, turned into one rotation the way
//! MuJoCo's compiler does (quaternions normalised, axes orthonormalised), and its `compiler`
//! settings that change what the numbers mean.

use nalgebra::{Matrix3, Quaternion, Rotation3, Unit, UnitQuaternion, Vector3};

/// `<compiler>` settings that change how numbers read.
#[derive(Debug, Clone)]
pub(crate) struct Compiler {
    /// `angle="degree"` (MuJoCo's default) or `"radian"`.
    pub degrees: bool,
    /// `eulerseq`: three of `xyzXYZ`; lower case rotates with the frame, upper case about
    /// the fixed axes. Default `xyz`.
    pub eulerseq: [u8; 3],
    /// `meshdir` (else `assetdir`), relative to the model's folder.
    pub meshdir: String,
    /// `autolimits` (default true): a joint with a `range` and no `limited` is limited.
    pub autolimits: bool,
    /// `inertiafromgeom`: `"auto"` (MuJoCo's default: a body's `<inertial>` if it has one,
    /// else its geoms), `"true"` (always the geoms) or `"false"` (the `<inertial>` only).
    pub inertiafromgeom: String,
    /// A compiler setting that changes the masses written (`settotalmass`, `boundmass`,
    /// `boundinertia`, `balanceinertia`), named: dhx does not apply it.
    pub mass_rewrite: Option<String>,
}

impl Default for Compiler {
    fn default() -> Self {
        Self {
            degrees: true,
            eulerseq: *b"xyz",
            meshdir: String::new(),
            autolimits: true,
            inertiafromgeom: "auto".into(),
            mass_rewrite: None,
        }
    }
}

impl Compiler {
    /// An angle as written, in radians.
    pub fn angle(&self, v: f64) -> f64 {
        if self.degrees { v.to_radians() } else { v }
    }
}

/// Which orientation attribute a frame uses, with its numbers.
pub(crate) enum Written<'a> {
    Quat(&'a [f64]),
    AxisAngle(&'a [f64]),
    Euler(&'a [f64]),
    XyAxes(&'a [f64]),
    ZAxis(&'a [f64]),
}

/// The rotation `written` stands for; `Err` says what is degenerate.
pub(crate) fn rotation(written: Written, compiler: &Compiler) -> Result<Rotation3<f64>, String> {
    match written {
        Written::Quat(q) => {
            // scaled first: four numbers near 1e300 have a length that overflows
            let big = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if big == 0.0 {
                return Err("`quat` has zero length".into());
            }
            let q = Quaternion::new(q[0] / big, q[1] / big, q[2] / big, q[3] / big);
            Ok(UnitQuaternion::from_quaternion(q).to_rotation_matrix())
        }
        Written::AxisAngle(v) => {
            let axis = Unit::try_new(Vector3::new(v[0], v[1], v[2]), 1e-12)
                .ok_or("`axisangle` has a zero axis")?;
            Ok(Rotation3::from_axis_angle(&axis, compiler.angle(v[3])))
        }
        Written::Euler(e) => {
            let mut r = Rotation3::identity();
            for (&c, &angle) in compiler.eulerseq.iter().zip(e) {
                let axis = match c.to_ascii_lowercase() {
                    b'x' => Vector3::x_axis(),
                    b'y' => Vector3::y_axis(),
                    _ => Vector3::z_axis(),
                };
                let step = Rotation3::from_axis_angle(&axis, compiler.angle(angle));
                r = if c.is_ascii_lowercase() {
                    r * step
                } else {
                    step * r
                };
            }
            Ok(r)
        }
        Written::XyAxes(v) => {
            let x = Vector3::new(v[0], v[1], v[2]);
            let x = x.try_normalize(1e-12).ok_or("`xyaxes` has a zero X axis")?;
            let y = Vector3::new(v[3], v[4], v[5]);
            let y = (y - x * x.dot(&y))
                .try_normalize(1e-12)
                .ok_or("`xyaxes` has a Y axis along its X axis")?;
            let z = x.cross(&y);
            Ok(Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
                x, y, z,
            ])))
        }
        Written::ZAxis(v) => {
            let z = Vector3::new(v[0], v[1], v[2])
                .try_normalize(1e-12)
                .ok_or("`zaxis` has zero length")?;
            // the smallest rotation taking Z onto z; a half turn about X for −Z. Within 1e-7
            // of ±Z counts as ±Z, as in MuJoCo's compiler: a float32 sin(π) (-8.7e-8) written
            // for −Z must turn about X as it does there
            let cross = Vector3::z().cross(&z);
            let s = cross.norm();
            if s < 1e-7 {
                return Ok(if z.z > 0.0 {
                    Rotation3::identity()
                } else {
                    Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
                });
            }
            Ok(Rotation3::from_axis_angle(
                &Unit::new_unchecked(cross / s),
                s.atan2(z.z),
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Rotation3<f64>, b: &Rotation3<f64>) -> bool {
        (a.matrix() - b.matrix()).norm() < 1e-12
    }

    // the rounded 0.707107 that MJCF files carry is what this tests
    #[allow(clippy::approx_constant)]
    #[test]
    fn every_form_of_one_rotation_agrees() {
        let radians = Compiler {
            degrees: false,
            ..Compiler::default()
        };
        // a quarter turn about X, five ways
        let want = Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let forms = [
            rotation(Written::Quat(&[h, h, 0.0, 0.0]), &radians),
            rotation(Written::Quat(&[0.707107, 0.707107, 0.0, 0.0]), &radians),
            rotation(
                Written::AxisAngle(&[2.0, 0.0, 0.0, 90.0]),
                &Compiler::default(),
            ),
            rotation(
                Written::Euler(&[std::f64::consts::FRAC_PI_2, 0.0, 0.0]),
                &radians,
            ),
            rotation(Written::XyAxes(&[1.0, 0.0, 0.0, 0.0, 0.0, 3.0]), &radians),
            rotation(Written::ZAxis(&[0.0, -1.0, 0.0]), &radians),
        ];
        for (i, r) in forms.into_iter().enumerate() {
            assert!(close(&r.unwrap(), &want), "form {i}");
        }
    }

    #[test]
    fn euler_sequences_rotate_with_the_frame_or_about_fixed_axes() {
        let (a, b) = (0.3, -1.1);
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), a);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), b);
        let moving = Compiler {
            degrees: false,
            eulerseq: *b"xyz",
            ..Compiler::default()
        };
        let fixed = Compiler {
            eulerseq: *b"XYZ",
            ..moving.clone()
        };
        let e = [a, b, 0.0];
        assert!(close(
            &rotation(Written::Euler(&e), &moving).unwrap(),
            &(rx * ry)
        ));
        assert!(close(
            &rotation(Written::Euler(&e), &fixed).unwrap(),
            &(ry * rx)
        ));
    }

    #[test]
    fn degenerate_orientations_are_named() {
        let c = Compiler::default();
        assert!(rotation(Written::Quat(&[0.0; 4]), &c).is_err());
        assert!(rotation(Written::XyAxes(&[1.0, 0.0, 0.0, 2.0, 0.0, 0.0]), &c).is_err());
        assert!(rotation(Written::ZAxis(&[0.0; 3]), &c).is_err());
        let flip = rotation(Written::ZAxis(&[0.0, 0.0, -2.0]), &c).unwrap();
        assert!((flip * Vector3::z() + Vector3::z()).norm() < 1e-15);
        // float32's sin(π) off −Z is −Z, turned about X as MuJoCo does
        let near = rotation(Written::ZAxis(&[-8.742278e-8, 0.0, -1.0]), &c).unwrap();
        assert!((near * Vector3::y() + Vector3::y()).norm() < 1e-15);
        // a quaternion of huge numbers is still a rotation
        let big = rotation(Written::Quat(&[1e300, 1e300, 0.0, 0.0]), &c).unwrap();
        assert!((big * Vector3::y() - Vector3::z()).norm() < 1e-15);
    }
}
