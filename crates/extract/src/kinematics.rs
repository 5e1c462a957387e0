//! Forward kinematics prepared for many poses: the form every serial chain takes.
//!
//! A DH row in either convention (with Hayati's β too) and a URDF joint alike are a motion
//! about or along one local axis between fixed transforms, and a motion about an axis `k`
//! is `B·Rz(q)·Bᵀ` for any rotation `B` that takes z to `k`. So any serial chain is
//!
//! `FK(q) = H · Z1(q1) · F1 · Z2(q2) · F2 ⋯ Zn(qn) · Fn`
//!
//! with fixed poses `H`, `Fi` (fixed joints folded in) and `Zi` a turn about or a slide
//! along the local z axis. The verification evaluates both sides of every check at hundreds
//! of poses; in this form a turn mixes two columns (one sine and cosine, which both sides
//! of a check share) and each fixed pose is one product, with nothing allocated.

use crate::axes::JointKind;
use crate::pose::Pose;
use crate::trig::{LANES, Lanes, sin_cos_lanes};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3};

/// A pose as plain columns: the form the hot loop composes without nalgebra's generic
/// machinery (the verification's cost was half in it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frame {
    /// Rotation columns: the frame's x, y, z axes.
    r: [[f64; 3]; 3],
    p: [f64; 3],
}

impl Frame {
    fn from_pose(pose: &Pose) -> Self {
        let m = pose.rotation.matrix();
        let col = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
        let t = &pose.translation.vector;
        Self {
            r: [col(0), col(1), col(2)],
            p: [t.x, t.y, t.z],
        }
    }

    fn to_pose(self) -> Pose {
        let c = |j: usize| Vector3::from(self.r[j]);
        let m = Matrix3::from_columns(&[c(0), c(1), c(2)]);
        Pose::from_parts(
            Translation3::from(Vector3::from(self.p)),
            Rotation3::from_matrix_unchecked(m),
        )
    }

    /// `self · other`.
    #[inline(always)]
    fn then(&self, other: &Frame) -> Frame {
        let apply = |v: &[f64; 3]| {
            let mut out = [0.0; 3];
            for (i, o) in out.iter_mut().enumerate() {
                *o = self.r[0][i] * v[0] + self.r[1][i] * v[1] + self.r[2][i] * v[2];
            }
            out
        };
        let mut p = apply(&other.p);
        for (pi, si) in p.iter_mut().zip(self.p) {
            *pi += si;
        }
        Frame {
            r: [apply(&other.r[0]), apply(&other.r[1]), apply(&other.r[2])],
            p,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct ZStep {
    kind: JointKind,
    /// The motion is `rate · q`: a DH row's sign (±1; a turn at another rate takes a sine
    /// of its own).
    rate: f64,
    /// The fixed pose after the motion.
    after: Frame,
}

/// A serial chain's forward kinematics as `H · Z1(q1) · F1 ⋯ Zn(qn) · Fn` (see the module's
/// doc), built from the base out with [`ZChain::fixed`] and [`ZChain::joint`].
///
/// ```
/// use dhx_extract::{JointKind, Kinematics, Pose, ZChain};
/// use nalgebra::Vector3;
/// // a turn about z, 0.5 m out along x, then a slide along the new z
/// let mut chain = ZChain::new(Pose::identity());
/// chain.joint(JointKind::Revolute, 1.0);
/// chain.fixed(&Pose::translation(0.5, 0.0, 0.0));
/// chain.joint(JointKind::Prismatic, 1.0);
/// let tip = chain.fk(&[std::f64::consts::FRAC_PI_2, 0.2]);
/// assert!((tip.translation.vector - Vector3::new(0.0, 0.5, 0.2)).norm() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ZChain {
    head: Frame,
    steps: Vec<ZStep>,
}

impl ZChain {
    /// A chain that starts at `head` and has no joints yet.
    pub fn new(head: Pose) -> Self {
        Self {
            head: Frame::from_pose(&head),
            steps: Vec::new(),
        }
    }

    /// Appends a fixed transform at the chain's end.
    pub fn fixed(&mut self, pose: &Pose) -> &mut Self {
        let f = Frame::from_pose(pose);
        let end = self
            .steps
            .last_mut()
            .map_or(&mut self.head, |s| &mut s.after);
        *end = end.then(&f);
        self
    }

    /// Appends a joint moving `rate · q` about (revolute) or along (prismatic) the local z
    /// axis at the chain's end.
    pub fn joint(&mut self, kind: JointKind, rate: f64) -> &mut Self {
        self.steps.push(ZStep {
            kind,
            rate,
            after: Frame::from_pose(&Pose::identity()),
        });
        self
    }

    /// Appends a joint moving `q` about (revolute) or along (prismatic) the axis `axis` (made
    /// unit) of the chain's end frame: `B·Z(q)·Bᵀ` with `B` a rotation taking z to it.
    pub fn joint_about(&mut self, kind: JointKind, axis: &Vector3<f64>) -> &mut Self {
        // u × v = axis: B is a rotation (of a unit axis: one a little off is made one)
        let axis = axis.normalize();
        let (u, v) = dhx_geom::orthonormal_basis(&axis);
        let b = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[u, v, axis]));
        let b = Pose::from_parts(Translation3::identity(), b);
        self.fixed(&b);
        self.joint(kind, 1.0);
        self.fixed(&b.inverse())
    }

    /// The number of joints.
    pub fn joints(&self) -> usize {
        self.steps.len()
    }
}

/// Forward kinematics that can take the sines and cosines of the joint positions from the
/// caller: a check evaluates both of its sides at one pose with one `sin_cos` a joint.
/// Every `Fn(&[f64]) -> Pose` is one (it works them out itself if it needs them).
pub trait Kinematics {
    /// The tip pose at joint positions `q`, given `sin_cos[i] = q[i].sin_cos()` for every
    /// revolute joint (a prismatic joint's entry is not read).
    fn fk_sin_cos(&self, q: &[f64], sin_cos: &[(f64, f64)]) -> Pose;

    /// The tip poses of [`LANES`] joint positions at once: `q[i][l]` is joint i's position
    /// in lane l, `sin_cos[i]` its sines and cosines lane by lane (as in
    /// [`Kinematics::fk_sin_cos`]). The default evaluates the lanes one by one; a
    /// [`ZChain`] takes each step for all lanes together, with the same operations in the
    /// same order, so each lane's pose is bit for bit its `fk_sin_cos` (where every rate is
    /// ±1: a turn at another rate takes its own sine, here from [`sin_cos_lanes`]).
    fn fk_lanes(&self, q: &[Lanes], sin_cos: &[(Lanes, Lanes)]) -> PoseLanes {
        let mut out = PoseLanes::default();
        let mut one = vec![0.0; q.len()];
        let mut one_sc = vec![(0.0, 1.0); q.len()];
        for l in 0..LANES {
            for ((o, sc), (qi, (s, c))) in
                one.iter_mut().zip(&mut one_sc).zip(q.iter().zip(sin_cos))
            {
                (*o, *sc) = (qi[l], (s[l], c[l]));
            }
            out.set(l, &self.fk_sin_cos(&one, &one_sc));
        }
        out
    }
}

/// [`LANES`] poses as plain columns, lane by lane: what [`Kinematics::fk_lanes`] gives.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseLanes {
    /// The rotation's columns (the frame's x, y, z axes), each coordinate lane by lane.
    pub r: [[Lanes; 3]; 3],
    /// The position, each coordinate lane by lane.
    pub p: [Lanes; 3],
}

impl PoseLanes {
    /// Lane `l` as a [`Pose`].
    pub fn get(&self, l: usize) -> Pose {
        let frame = Frame {
            r: self.r.map(|col| col.map(|v| v[l])),
            p: self.p.map(|v| v[l]),
        };
        frame.to_pose()
    }

    /// Sets lane `l` to `pose`.
    pub fn set(&mut self, l: usize, pose: &Pose) {
        let f = Frame::from_pose(pose);
        for (col, fcol) in self.r.iter_mut().zip(&f.r) {
            for (v, fv) in col.iter_mut().zip(fcol) {
                v[l] = *fv;
            }
        }
        for (v, fv) in self.p.iter_mut().zip(&f.p) {
            v[l] = *fv;
        }
    }
}

impl<F: Fn(&[f64]) -> Pose> Kinematics for F {
    fn fk_sin_cos(&self, q: &[f64], _: &[(f64, f64)]) -> Pose {
        self(q)
    }
}

impl ZChain {
    /// The tip pose at joint positions `q`.
    ///
    /// # Panics
    /// If `q` does not have one value per joint (a programming error).
    pub fn fk(&self, q: &[f64]) -> Pose {
        let sin_cos = |(s, qi): (&ZStep, &f64)| match s.kind {
            JointKind::Revolute => qi.sin_cos(),
            JointKind::Prismatic => (0.0, 1.0),
        };
        // no allocation for a chain of an arm's length
        let mut small = [(0.0, 1.0); 16];
        if q.len() <= small.len() {
            for (o, v) in small.iter_mut().zip(self.steps.iter().zip(q)) {
                *o = sin_cos(v);
            }
            self.fk_sin_cos(q, &small[..q.len()])
        } else {
            let sc: Vec<(f64, f64)> = self.steps.iter().zip(q).map(sin_cos).collect();
            self.fk_sin_cos(q, &sc)
        }
    }
}

impl Kinematics for ZChain {
    /// # Panics
    /// If `q` or `sin_cos` does not have one value per joint (a programming error).
    fn fk_sin_cos(&self, q: &[f64], sin_cos: &[(f64, f64)]) -> Pose {
        assert!(
            q.len() == self.steps.len() && sin_cos.len() == q.len(),
            "one joint position per joint"
        );
        // the running frame as locals: the compiler keeps them in registers
        let [mut x, mut y, mut z] = self.head.r;
        let mut p = self.head.p;
        let mix = |a: &[f64; 3], ka: f64, b: &[f64; 3], kb: f64, c: &[f64; 3], kc: f64| {
            [
                a[0] * ka + b[0] * kb + c[0] * kc,
                a[1] * ka + b[1] * kb + c[1] * kc,
                a[2] * ka + b[2] * kb + c[2] * kc,
            ]
        };
        for ((step, &qi), &(s, c)) in self.steps.iter().zip(q).zip(sin_cos) {
            match step.kind {
                JointKind::Revolute => {
                    let (s, c) = if step.rate == 1.0 {
                        (s, c)
                    } else if step.rate == -1.0 {
                        (-s, c)
                    } else {
                        (step.rate * qi).sin_cos()
                    };
                    // R·Rz: the x and y columns turn, z stays
                    let (x0, y0) = (x, y);
                    for i in 0..3 {
                        x[i] = x0[i] * c + y0[i] * s;
                        y[i] = y0[i] * c - x0[i] * s;
                    }
                }
                JointKind::Prismatic => {
                    let d = step.rate * qi;
                    for i in 0..3 {
                        p[i] += z[i] * d;
                    }
                }
            }
            let f = &step.after;
            let t = mix(&x, f.p[0], &y, f.p[1], &z, f.p[2]);
            for i in 0..3 {
                p[i] += t[i];
            }
            let [a, b, e] = &f.r;
            (x, y, z) = (
                mix(&x, a[0], &y, a[1], &z, a[2]),
                mix(&x, b[0], &y, b[1], &z, b[2]),
                mix(&x, e[0], &y, e[1], &z, e[2]),
            );
        }
        Frame { r: [x, y, z], p }.to_pose()
    }

    /// # Panics
    /// If `q` or `sin_cos` does not have one entry per joint (a programming error).
    fn fk_lanes(&self, q: &[Lanes], sin_cos: &[(Lanes, Lanes)]) -> PoseLanes {
        assert!(
            q.len() == self.steps.len() && sin_cos.len() == q.len(),
            "one joint position per joint"
        );
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2, detected just now
            return unsafe { self.lanes_avx2(q, sin_cos) };
        }
        self.lanes(q, sin_cos)
    }
}

impl ZChain {
    /// [`ZChain::lanes`] compiled for AVX2: SSE2's two-operand form spends more
    /// instructions copying registers than multiplying. No FMA: the products round as on
    /// every other processor, so reports do not depend on the machine.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn lanes_avx2(&self, q: &[Lanes], sin_cos: &[(Lanes, Lanes)]) -> PoseLanes {
        self.lanes(q, sin_cos)
    }

    /// The body of [`Kinematics::fk_lanes`] for a chain.
    #[inline(always)]
    fn lanes(&self, q: &[Lanes], sin_cos: &[(Lanes, Lanes)]) -> PoseLanes {
        // the operations of `fk_sin_cos`, in its order, on every lane: the same bits
        let splat = |col: [f64; 3]| col.map(|v| [v; LANES]);
        let [mut x, mut y, mut z] = self.head.r.map(splat);
        let mut p = splat(self.head.p);
        let mix = |a: &[Lanes; 3], ka: f64, b: &[Lanes; 3], kb: f64, c: &[Lanes; 3], kc: f64| {
            let mut out = [[0.0; LANES]; 3];
            for (i, o) in out.iter_mut().enumerate() {
                for l in 0..LANES {
                    o[l] = a[i][l] * ka + b[i][l] * kb + c[i][l] * kc;
                }
            }
            out
        };
        for ((step, qi), &(s, c)) in self.steps.iter().zip(q).zip(sin_cos) {
            match step.kind {
                JointKind::Revolute => {
                    let (s, c) = if step.rate == 1.0 {
                        (s, c)
                    } else if step.rate == -1.0 {
                        (s.map(|v| -v), c)
                    } else {
                        sin_cos_lanes(qi.map(|v| step.rate * v))
                    };
                    let (x0, y0) = (x, y);
                    for i in 0..3 {
                        for l in 0..LANES {
                            x[i][l] = x0[i][l] * c[l] + y0[i][l] * s[l];
                            y[i][l] = y0[i][l] * c[l] - x0[i][l] * s[l];
                        }
                    }
                }
                JointKind::Prismatic => {
                    for (pi, zi) in p.iter_mut().zip(&z) {
                        for l in 0..LANES {
                            pi[l] += zi[l] * (step.rate * qi[l]);
                        }
                    }
                }
            }
            let f = &step.after;
            let t = mix(&x, f.p[0], &y, f.p[1], &z, f.p[2]);
            for (pi, ti) in p.iter_mut().zip(&t) {
                for l in 0..LANES {
                    pi[l] += ti[l];
                }
            }
            let [a, b, e] = &f.r;
            (x, y, z) = (
                mix(&x, a[0], &y, a[1], &z, a[2]),
                mix(&x, b[0], &y, b[1], &z, b[2]),
                mix(&x, e[0], &y, e[1], &z, e[2]),
            );
        }
        PoseLanes { r: [x, y, z], p }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;
    use proptest::prelude::*;

    fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
        Pose::from_parts(
            Translation3::new(xyz[0], xyz[1], xyz[2]),
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        )
    }

    proptest! {
        /// A chain of fixed origins and joints about arbitrary axes, against the plain
        /// product of nalgebra's axis-angle rotations and translations.
        #[test]
        fn joints_about_any_axis_match_the_plain_product(
            origins in prop::collection::vec(
                (prop::array::uniform3(-1.0..1.0f64), prop::array::uniform3(-3.2..3.2f64)), 1..8),
            axes in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 8),
            prismatic in prop::collection::vec(any::<bool>(), 8),
            q in prop::collection::vec(-4.0..4.0f64, 8),
        ) {
            let mut chain = ZChain::new(pose([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]));
            let mut plain = pose([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
            let n = origins.len();
            for i in 0..n {
                let o = pose(origins[i].0, origins[i].1);
                let a = Vector3::from(axes[i]);
                prop_assume!(a.norm() > 0.1);
                let a = a.normalize();
                let kind = if prismatic[i] { JointKind::Prismatic } else { JointKind::Revolute };
                chain.fixed(&o).joint_about(kind, &a);
                plain *= o;
                plain *= match kind {
                    JointKind::Revolute => Pose::from_parts(
                        Translation3::identity(),
                        Rotation3::from_axis_angle(&Unit::new_unchecked(a), q[i]),
                    ),
                    JointKind::Prismatic => Pose::from_parts(
                        Translation3::from(a * q[i]),
                        Rotation3::identity(),
                    ),
                };
            }
            let tip = chain.fk(&q[..n]);
            prop_assert!((tip.translation.vector - plain.translation.vector).norm() < 1e-13);
            prop_assert!((tip.rotation.matrix() - plain.rotation.matrix()).norm() < 1e-13);
            prop_assert_eq!(chain.joints(), n);
        }

        /// A rate other than ±1 turns at that rate (its own sine), and −1 backwards.
        #[test]
        fn rates_scale_the_motion(q in -4.0..4.0f64, rate in prop::sample::select(vec![-1.0, 1.0, 0.5, -2.0])) {
            let mut chain = ZChain::new(Pose::identity());
            chain.joint(JointKind::Revolute, rate).fixed(&Pose::translation(1.0, 0.0, 0.0));
            let tip = chain.fk(&[q]);
            let (s, c) = (rate * q).sin_cos();
            prop_assert!((tip.translation.vector - Vector3::new(c, s, 0.0)).norm() < 1e-15);
        }
    }

    #[test]
    fn a_closure_is_kinematics_and_ignores_the_sines() {
        let f = |q: &[f64]| Pose::translation(q[0], 0.0, 0.0);
        let k: &dyn Kinematics = &f;
        assert_eq!(k.fk_sin_cos(&[2.0], &[(9.0, 9.0)]).translation.x, 2.0);
    }
}
