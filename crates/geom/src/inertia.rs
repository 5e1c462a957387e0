//! A rigid body's mass properties, moved between frames and lumped together.
//!
//! Rigid bodies joined by fixed joints (or joints held still) are one body for dynamics:
//! their masses add, the centre of mass is the mass-weighted mean, and the inertia about it
//! is each part's rotated inertia plus its parallel-axis term. Writing a robot in DH links
//! needs exactly that: the inertia of every source link welded to a DH link, in that link's
//! frame.

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};
use std::ops::Add;

/// Mass (kg), centre of mass (m, in the frame the body is expressed in) and the inertia
/// tensor about the centre of mass with axes parallel to that frame's (kg m²).
///
/// ```
/// use dhx_geom::RigidInertia;
/// use nalgebra::{IsometryMatrix3, Matrix3, Vector3};
///
/// // two point masses of 1 kg at x = ±1: 2 kg at the origin, 2 kg m² about Y and Z
/// let p = |x: f64| RigidInertia::new(1.0, Vector3::new(x, 0.0, 0.0), Matrix3::zeros());
/// let both = p(1.0) + p(-1.0);
/// assert_eq!(both.mass, 2.0);
/// assert!(both.com.norm() < 1e-15);
/// assert!((both.inertia - Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))).norm() < 1e-15);
/// // seen from a frame one metre along Y, the centre of mass is at y = -1; the tensor stays
/// let moved = both.expressed_in(&IsometryMatrix3::translation(0.0, 1.0, 0.0));
/// assert!((moved.com - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass (kg m²), symmetric.
    pub inertia: Matrix3<f64>,
}

impl RigidInertia {
    /// A body of `mass` at `com` with `inertia` about it.
    pub fn new(mass: f64, com: Vector3<f64>, inertia: Matrix3<f64>) -> Self {
        Self { mass, com, inertia }
    }

    /// No mass at all: the unit of [`Add`].
    pub fn zero() -> Self {
        Self::new(0.0, Vector3::zeros(), Matrix3::zeros())
    }

    /// The body given in frame `B`, expressed in frame `A`, where `a_from_b` maps B
    /// coordinates to A: the centre moves, the tensor turns (`R I Rᵀ`).
    #[must_use]
    pub fn transformed(&self, a_from_b: &IsometryMatrix3<f64>) -> Self {
        let r = a_from_b.rotation;
        let i = r.matrix() * self.inertia * r.matrix().transpose();
        Self::new(
            self.mass,
            a_from_b.transform_vector(&self.com) + a_from_b.translation.vector,
            (i + i.transpose()) * 0.5,
        )
    }

    /// The body given in the outer frame, expressed in the frame whose pose in it is
    /// `frame`: [`transformed`](Self::transformed) by `frame⁻¹`.
    #[must_use]
    pub fn expressed_in(&self, frame: &IsometryMatrix3<f64>) -> Self {
        self.transformed(&frame.inverse())
    }

    /// The inertia about point `p` (parallel-axis theorem): `I + m (|r|² 1 − r rᵀ)`,
    /// `r = com − p`.
    pub fn inertia_about(&self, p: &Vector3<f64>) -> Matrix3<f64> {
        let r = self.com - p;
        self.inertia + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * self.mass
    }

    /// Whether the tensor is one a body can have: symmetric, its principal moments not
    /// negative and each at most the sum of the other two (to `tol` relative to the largest).
    pub fn is_physical(&self, tol: f64) -> bool {
        let i = (self.inertia + self.inertia.transpose()) * 0.5;
        let e = i.symmetric_eigenvalues();
        let scale = e.amax().max(f64::MIN_POSITIVE);
        let slack = tol * scale;
        self.mass >= 0.0
            && (self.inertia - self.inertia.transpose()).amax() <= slack
            && e.iter().all(|&v| v >= -slack)
            && (e[0] <= e[1] + e[2] + slack)
            && (e[1] <= e[0] + e[2] + slack)
            && (e[2] <= e[0] + e[1] + slack)
    }
}

impl Add for RigidInertia {
    type Output = Self;

    /// The two bodies welded together (both in the same frame).
    fn add(self, o: Self) -> Self {
        let mass = self.mass + o.mass;
        if mass <= 0.0 {
            return Self::new(0.0, Vector3::zeros(), self.inertia + o.inertia);
        }
        let com = (self.com * self.mass + o.com * o.mass) / mass;
        let inertia = self.inertia_about(&com) + o.inertia_about(&com);
        Self::new(mass, com, (inertia + inertia.transpose()) * 0.5)
    }
}

impl std::iter::Sum for RigidInertia {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::zero(), Add::add)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Translation3};
    use proptest::prelude::*;

    fn body(m: f64, c: [f64; 3], d: [f64; 3], q: [f64; 3]) -> RigidInertia {
        let r = Rotation3::from_euler_angles(q[0], q[1], q[2]);
        let i = r.matrix() * Matrix3::from_diagonal(&Vector3::from(d)) * r.matrix().transpose();
        RigidInertia::new(m, Vector3::from(c), i)
    }

    /// The second moment of a body about a frame's origin, from its parts: Σ m r rᵀ and the
    /// tensor, independent of the composition rules above (the pseudo-inertia route).
    fn pseudo(b: &RigidInertia) -> (f64, Vector3<f64>, Matrix3<f64>) {
        let sigma = Matrix3::identity() * b.inertia.trace() * 0.5 - b.inertia;
        (
            b.mass,
            b.com * b.mass,
            sigma + b.com * b.com.transpose() * b.mass,
        )
    }

    proptest! {
        /// Welding and moving agree with the pseudo-inertia (m, m c, Σ + m c cᵀ), which is
        /// linear in the bodies and moves as `R J Rᵀ` with a translation term.
        #[test]
        fn weld_and_move_match_pseudo_inertia(
            m1 in 0.1..10.0f64, m2 in 0.0..10.0f64,
            c1 in prop::array::uniform3(-1.0..1.0f64), c2 in prop::array::uniform3(-1.0..1.0f64),
            d1 in prop::array::uniform3(0.01..1.0f64), q1 in prop::array::uniform3(-3.0..3.0f64),
            t in prop::array::uniform3(-2.0..2.0f64), q in prop::array::uniform3(-3.0..3.0f64),
        ) {
            // a physical tensor: principal moments from a point cloud's shape
            let d = [d1[1] + d1[2], d1[0] + d1[2], d1[0] + d1[1]];
            let a = body(m1, c1, d, q1);
            let b = body(m2, c2, [0.0; 3], [0.0; 3]);
            let iso = IsometryMatrix3::from_parts(
                Translation3::from(Vector3::from(t)),
                Rotation3::from_euler_angles(q[0], q[1], q[2]),
            );
            let welded = (a + b).transformed(&iso);
            let (pa, pb) = (pseudo(&a.transformed(&iso)), pseudo(&b.transformed(&iso)));
            let pw = pseudo(&welded);
            prop_assert!((pw.0 - (pa.0 + pb.0)).abs() < 1e-12);
            prop_assert!((pw.1 - (pa.1 + pb.1)).norm() < 1e-12);
            prop_assert!((pw.2 - (pa.2 + pb.2)).norm() < 1e-11);
            // the pseudo-inertia about the origin moves as R J Rᵀ + translation terms
            let (m, h, j) = pseudo(&a);
            let r = iso.rotation;
            let tv = iso.translation.vector;
            let moved = r.matrix() * j * r.matrix().transpose()
                + (r.matrix() * h) * tv.transpose()
                + tv * (r.matrix() * h).transpose()
                + tv * tv.transpose() * m;
            prop_assert!((pa.2 - moved).norm() < 1e-11);
            prop_assert!(welded.is_physical(1e-9));
            // and moving back restores the body
            let back = welded.expressed_in(&iso);
            prop_assert!(((a + b).inertia - back.inertia).norm() < 1e-11);
            prop_assert!(((a + b).com - back.com).norm() < 1e-12);
        }
    }

    #[test]
    fn unphysical_tensors_are_named() {
        let bad = RigidInertia::new(
            1.0,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(1.0, 0.1, 0.1)),
        );
        assert!(!bad.is_physical(1e-9));
        let negative = RigidInertia::new(1.0, Vector3::zeros(), -Matrix3::identity());
        assert!(!negative.is_physical(1e-9));
        assert!(RigidInertia::new(1.0, Vector3::zeros(), Matrix3::identity()).is_physical(1e-9));
    }
}
