//! How far one line is from another, as the evidence engine asks it.
//!
//! Every "is this the same line" question of the engine (two families that would have been
//! one, two fits of one axis, a family or circle near an expected or manifest axis, a manifest
//! axis far from the one found) is asked in the same two numbers, each against limits of its
//! own: the angle between the directions and the distance of one line's point from the
//! other line. Near-parallel lines are the only ones compared, and for them the distance
//! between the lines themselves is ill-conditioned where a point's distance is not.

use nalgebra::{Point3, Vector3};

/// A line: a point of it and its direction.
pub type LineOf = (Point3<f64>, Vector3<f64>);

/// The angle (rad, 0 to π/2: either sense) between the lines' directions, and the distance of
/// `b`'s point from `a`'s line. Directions need not be unit.
pub(crate) fn apart(a: &LineOf, b: &LineOf) -> (f64, f64) {
    let (ea, eb) = (a.1.normalize(), b.1.normalize());
    let angle = ea.cross(&eb).norm().atan2(ea.dot(&eb).abs());
    (angle, (b.0 - a.0).cross(&ea).norm())
}

/// Whether `b` lies within `angle` (rad) and `distance` of `a` (see [`apart`]).
pub(crate) fn within(a: &LineOf, b: &LineOf, angle: f64, distance: f64) -> bool {
    let (t, o) = apart(a, b);
    t <= angle && o <= distance
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Against the construction: a line turned by a known angle about a perpendicular
        /// through a point a known distance from the first line.
        #[test]
        fn the_angle_and_offset_are_those_built(
            t in 0.0f64..1.5,
            off in 0.0f64..10.0,
            along in -10.0f64..10.0,
            flip in any::<bool>(),
            scale in 0.1f64..10.0,
        ) {
            let a = (Point3::new(1.0, 2.0, 3.0), Vector3::z() * scale);
            let e = Vector3::new(t.sin(), 0.0, t.cos()) * if flip { -1.0 } else { 1.0 };
            let b = (a.0 + Vector3::y() * off + Vector3::z() * along, e);
            let (angle, offset) = apart(&a, &b);
            prop_assert!((angle - t).abs() < 1e-12, "{angle} {t}");
            prop_assert!((offset - off).abs() < 1e-12 * (1.0 + off + along.abs()));
            prop_assert!(within(&a, &b, t + 1e-9, off + 1e-9));
            prop_assert!(!within(&a, &b, t - 1e-6, off + 1e-9) || t < 1e-6);
        }
    }
}
