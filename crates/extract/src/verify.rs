//! Every extraction checks itself by two independent routes.
//!
//! 1. Rebuild: the table's frames at the home pose must lie on the input axes, with Z along
//!    each axis' direction, and its tip must sit at the input tool.
//! 2. Kinematics: at seeded random joint positions, the table's forward kinematics must equal
//!    the product of exponentials of the input axes ([`crate::poe_fk`]), which knows nothing
//!    of DH frames.
//!
//! Tolerances: each of the n+1 rows may round a relation by up to the classification
//! tolerance (a pair treated as parallel is off by up to `angular`), so the residuals may
//! reach `(n+1)·angular` and `(n+1)·(linear + angular·size)`, plus a 1e-12 relative floor
//! for rounding.

use crate::config::Config;
use crate::pose::rotation_angle;
use crate::sample::SplitMix64;
use crate::trig::{LANES, sin_cos_lanes};
use crate::{DhTable, JointKind, Kinematics, Pose, RobotAxes, Tool};
use dhx_geom::{Line, Tolerance};
use nalgebra::{Point3, Vector3};

/// The residuals of an extraction against its own input (metres, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verification {
    /// Largest angle between a rebuilt joint axis and the input axis.
    pub axis_angle: f64,
    /// Largest distance of a rebuilt frame origin from its input axis.
    pub axis_offset: f64,
    /// Distance of the rebuilt tip from the input tool point (0 without one).
    pub tool_position: f64,
    /// Rotation between the rebuilt tip and the input tool frame (0 without one).
    pub tool_angle: f64,
    /// Largest tip position error against the axes' own kinematics over the samples.
    pub fk_position: f64,
    /// Largest tip rotation error against the axes' own kinematics over the samples.
    pub fk_angle: f64,
    /// How many random joint positions were sampled (plus the home pose).
    pub samples: usize,
    /// The table against the source's own kinematics (e.g. a URDF's chain of origins and
    /// axis motions), when the caller ran [`crate::Extraction::check_source`].
    pub source: Option<SourceCheck>,
    /// The angular limit applied.
    pub angle_tolerance: f64,
    /// The linear limit applied (m).
    pub length_tolerance: f64,
}

/// The largest tip errors of a table against a source's own forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SourceCheck {
    /// Largest tip position error (m).
    pub position: f64,
    /// Largest tip rotation error (rad).
    pub rotation: f64,
    /// Joint positions compared: the home pose and this many minus one random ones.
    pub samples: usize,
}

impl Verification {
    /// Largest position error of any kind (m).
    pub fn max_position(&self) -> f64 {
        let source = self.source.map_or(0.0, |s| s.position);
        worst(
            worst(self.axis_offset, self.tool_position),
            worst(self.fk_position, source),
        )
    }

    /// Largest rotation error of any kind (rad).
    pub fn max_rotation(&self) -> f64 {
        let source = self.source.map_or(0.0, |s| s.rotation);
        worst(
            worst(self.axis_angle, self.tool_angle),
            worst(self.fk_angle, source),
        )
    }

    /// Whether every residual is within its limit.
    pub fn passed(&self) -> bool {
        // `<=` is false for NaN: a table with NaN in it never passes
        self.max_position() <= self.length_tolerance && self.max_rotation() <= self.angle_tolerance
    }

    /// One line for messages.
    pub fn summary(&self) -> String {
        format!(
            "largest position error {:.3e} m (limit {:.3e} m), largest rotation error {:.3e} rad (limit {:.3e} rad) over {} samples",
            self.max_position(),
            self.length_tolerance,
            self.max_rotation(),
            self.angle_tolerance,
            self.samples
        )
    }
}

/// The larger of two errors, NaN if either is: a NaN residual must fail, never vanish.
pub(crate) fn worst(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// Seed of the verification samples: fixed, so reports are reproducible.
const SEED: u64 = 0x0d4c_5eed;

/// A joint as the sampler sees it: its kind and its position range, if known.
pub type JointRange = (JointKind, Option<(f64, f64)>);

/// Fills `q` with a random joint position: within the joint's limits where it has finite
/// ones, else a full turn (revolute) or ±half the model size (prismatic). Revolute samples
/// are reduced to (−π, π] (the kinematics repeat every turn, and limits of ±1e9 rad would
/// only measure rounding); prismatic ranges are clipped to ±10 model sizes.
pub(crate) fn sample_joints(
    rng: &mut SplitMix64,
    joints: &[JointRange],
    scale: f64,
    q: &mut [f64],
) {
    for (qi, (kind, limits)) in q.iter_mut().zip(joints) {
        *qi = match (limits, kind) {
            (Some((lo, hi)), JointKind::Revolute)
                if lo.is_finite() && hi.is_finite() && lo < hi =>
            {
                let q = rng.uniform(*lo, *hi);
                let pi = std::f64::consts::PI;
                if q.abs() > pi {
                    (q + pi).rem_euclid(2.0 * pi) - pi
                } else {
                    q
                }
            }
            (Some((lo, hi)), JointKind::Prismatic)
                if lo.is_finite()
                    && hi.is_finite()
                    && lo.max(-10.0 * scale) < hi.min(10.0 * scale) =>
            {
                rng.uniform(lo.max(-10.0 * scale), hi.min(10.0 * scale))
            }
            (_, JointKind::Revolute) => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
            (_, JointKind::Prismatic) => rng.uniform(-0.5 * scale, 0.5 * scale),
        };
    }
}

/// The largest difference between two forward kinematics of the same joints (prepared
/// [`crate::ZChain`]s, or any `Fn(&[f64]) -> Pose`), at the home pose and `samples` seeded
/// random joint positions (within limits where known; prismatic joints without limits move
/// ±`scale`/2). Each pose's sines and cosines are worked out once, for both sides.
///
/// ```
/// use dhx_extract::{compare_fk, JointKind, Pose};
/// let joints = [(JointKind::Revolute, Some((-1.0, 1.0)))];
/// let a = |q: &[f64]| Pose::rotation(nalgebra::Vector3::z() * q[0]);
/// let b = |q: &[f64]| Pose::rotation(nalgebra::Vector3::z() * (q[0] + 1e-6));
/// let d = compare_fk(&joints, &a, &b, 10, 1.0);
/// assert!((d.rotation - 1e-6).abs() < 1e-12 && d.samples == 11);
/// ```
pub fn compare_fk(
    joints: &[JointRange],
    a: &dyn Kinematics,
    b: &dyn Kinematics,
    samples: usize,
    scale: f64,
) -> SourceCheck {
    let rng = SplitMix64::new(SEED ^ 0x5eed_50c3);
    compare_poses(joints, a, b, rng, true, samples, scale)
}

/// [`compare_fk`] with its generator and with or without the home pose first: the poses
/// go through both sides [`LANES`] at a time.
pub(crate) fn compare_poses(
    joints: &[JointRange],
    a: &dyn Kinematics,
    b: &dyn Kinematics,
    mut rng: SplitMix64,
    home: bool,
    samples: usize,
    scale: f64,
) -> SourceCheck {
    let n = joints.len();
    let mut one = vec![0.0; n];
    // the poses go through both sides `LANES` at a time, lane by lane in sampling order: the
    // home pose first, then the seeded ones; a last block short of poses repeats its first
    let mut q = vec![[0.0; LANES]; n];
    let mut sin_cos = vec![([0.0; LANES], [1.0; LANES]); n];
    // the squares of the largest tip distance and of the largest Frobenius distance of the
    // rotations (‖Ra − Rb‖ = 2√2·sin(θ/2): monotone in the angle θ between them, and exact
    // where they nearly agree, the case that matters)
    let (mut distance2, mut frobenius2): (f64, f64) = (0.0, 0.0);
    let total = samples + usize::from(home);
    let mut done = 0;
    while done < total {
        let filled = (total - done).min(LANES);
        for l in 0..filled {
            if home && done + l == 0 {
                one.fill(0.0);
            } else {
                sample_joints(&mut rng, joints, scale, &mut one);
            }
            for (qi, v) in q.iter_mut().zip(&one) {
                qi[l] = *v;
            }
        }
        for qi in &mut q {
            for l in filled..LANES {
                qi[l] = qi[0];
            }
        }
        // every joint's, whatever kind the ranges say: a side whose joint turns must not
        // read a stale entry
        for (sc, qi) in sin_cos.iter_mut().zip(&q) {
            *sc = sin_cos_lanes(*qi);
        }
        let (x, y) = (a.fk_lanes(&q, &sin_cos), b.fk_lanes(&q, &sin_cos));
        for l in 0..filled {
            let d2: f64 = (0..3).map(|i| (x.p[i][l] - y.p[i][l]).powi(2)).sum();
            let f2: f64 = (0..3)
                .flat_map(|j| (0..3).map(move |i| (j, i)))
                .map(|(j, i)| (x.r[j][i][l] - y.r[j][i][l]).powi(2))
                .sum();
            distance2 = worst(distance2, d2);
            frobenius2 = worst(frobenius2, f2);
        }
        done += filled;
    }
    SourceCheck {
        position: distance2.sqrt(),
        // NaN stays NaN (`min` would drop it); past 2√2 (θ = π) is rounding
        rotation: if frobenius2.is_nan() {
            f64::NAN
        } else {
            2.0 * (frobenius2 / 8.0).sqrt().min(1.0).asin()
        },
        samples: total,
    }
}

/// The joints of a table as the sampler sees them.
pub(crate) fn ranges(table: &DhTable) -> Vec<JointRange> {
    table.rows.iter().map(|r| (r.kind, r.limits)).collect()
}

pub(crate) fn verify(
    table: &DhTable,
    robot: &RobotAxes,
    lines: &[Line],
    cfg: &Config,
    tol: &Tolerance,
    rows_tol: &[Tolerance],
    scale: f64,
) -> Verification {
    let n = table.rows.len();
    let home = vec![0.0; n];
    let mut axis_angle: f64 = 0.0;
    let mut axis_offset: f64 = 0.0;
    for (f, line) in table.joint_frames(&home).iter().zip(lines) {
        let z = f.rotation * Vector3::z();
        let e = line.direction();
        axis_angle = worst(axis_angle, z.cross(&e).norm().atan2(z.dot(&e)));
        axis_offset = worst(
            axis_offset,
            line.distance_to_point(&Point3::from(f.translation.vector)),
        );
    }
    let tip0 = table.fk(&home);
    let (tool_position, tool_angle, tip_home) = match robot.tool {
        Tool::Frame(f) => (
            (tip0.translation.vector - f.translation.vector).norm(),
            rotation_angle(&(tip0.rotation.inverse() * f.rotation)),
            f,
        ),
        Tool::Point(p) => (
            (tip0.translation.vector - p.coords).norm(),
            0.0,
            Pose::from_parts(p.coords.into(), tip0.rotation),
        ),
        Tool::None => (0.0, 0.0, tip0),
    };
    let joints: Vec<(JointKind, Line)> = robot
        .axes
        .iter()
        .zip(lines)
        .map(|(a, l)| (a.kind, *l))
        .collect();
    let samples = cfg.samples();
    // the axes' own kinematics, the product of exponentials of their lines (as
    // [`crate::poe_fk`]), as a chain: both sides in blocks of poses
    let poe = crate::screw::poe_chain(&joints, &tip_home);
    let rng = SplitMix64::new(SEED);
    let fk = compare_poses(
        &ranges(table),
        &table.kinematics(),
        &poe,
        rng,
        false,
        samples,
        scale,
    );
    let (fk_position, fk_angle) = (fk.position, fk.rotation);
    // rounding grows with how far the frames reach (nearly parallel pairs put frames far
    // away): the floor scales with the largest frame distance, not only the model size
    let reach = table
        .joint_frames(&home)
        .iter()
        .map(|f| f.translation.vector.norm())
        .fold(scale, f64::max);
    // one term for the base and one for each row, each at its own tolerance: a row whose axes
    // are known less well (their own bounds) loosens the limits by its share only
    let terms = (n + 1) as f64;
    let angular: f64 = tol.angular + rows_tol.iter().map(|t| t.angular).sum::<f64>();
    let linear: f64 = tol.linear + rows_tol.iter().map(|t| t.linear).sum::<f64>();
    Verification {
        axis_angle,
        axis_offset,
        tool_position,
        tool_angle,
        fk_position,
        fk_angle,
        samples,
        source: None,
        angle_tolerance: angular + terms * 1e-12,
        length_tolerance: linear + angular * reach + terms * 1e-12 * reach,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ZChain;
    use nalgebra::{Rotation3, Translation3};
    use proptest::prelude::*;

    /// The comparison as it was before the poses went through in blocks: pose by pose,
    /// libm's sines, the angle of `Raᵀ·Rb` by its axis and trace.
    fn one_by_one(
        joints: &[JointRange],
        a: &dyn Kinematics,
        b: &dyn Kinematics,
        samples: usize,
        scale: f64,
    ) -> SourceCheck {
        let mut rng = SplitMix64::new(SEED ^ 0x5eed_50c3);
        let mut q = vec![0.0; joints.len()];
        let mut sin_cos = vec![(0.0, 1.0); joints.len()];
        let (mut position, mut rotation): (f64, f64) = (0.0, 0.0);
        for k in 0..=samples {
            if k > 0 {
                sample_joints(&mut rng, joints, scale, &mut q);
                for (sc, qi) in sin_cos.iter_mut().zip(&q) {
                    *sc = qi.sin_cos();
                }
            }
            let (x, y) = (a.fk_sin_cos(&q, &sin_cos), b.fk_sin_cos(&q, &sin_cos));
            let d = (x.translation.vector - y.translation.vector).norm();
            position = worst(position, d);
            let r = rotation_angle(&(x.rotation.inverse() * y.rotation));
            rotation = worst(rotation, r);
        }
        SourceCheck {
            position,
            rotation,
            samples: samples + 1,
        }
    }

    fn pose(v: &[f64]) -> Pose {
        Pose::from_parts(
            Translation3::new(v[0], v[1], v[2]),
            Rotation3::from_euler_angles(v[3], v[4], v[5]),
        )
    }

    /// A chain of `origins` with a joint about each `axes` entry, and the same chain with
    /// every origin moved by `nudge` (metres and radians): the pair a check compares.
    fn pair(
        origins: &[[f64; 6]],
        axes: &[[f64; 3]],
        kinds: &[bool],
        nudge: f64,
    ) -> (ZChain, ZChain) {
        let mut a = ZChain::new(Pose::identity());
        let mut b = ZChain::new(Pose::identity());
        for ((o, axis), prismatic) in origins.iter().zip(axes).zip(kinds) {
            let kind = if *prismatic {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            };
            let moved: Vec<f64> = o.iter().map(|v| v + nudge).collect();
            let axis = Vector3::from(*axis) + Vector3::new(0.3, 0.0, 0.0);
            a.fixed(&pose(o)).joint_about(kind, &axis);
            b.fixed(&pose(&moved)).joint_about(kind, &axis);
        }
        (a, b)
    }

    proptest! {
        /// The blocks compare the same poses as the pose-by-pose loop: the same largest
        /// errors, to rounding (the sines differ from libm's by under an ulp, the angle comes
        /// from the Frobenius distance), over agreeing, nearly agreeing and disagreeing pairs,
        /// any number of samples (whole blocks and short ones).
        #[test]
        fn blocks_find_the_errors_pose_by_pose_finds(
            origins in prop::collection::vec(prop::array::uniform6(-1.0..1.0f64), 1..8),
            axes in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 8),
            kinds in prop::collection::vec(any::<bool>(), 8),
            limits in prop::collection::vec(prop::option::of((-4.0..0.0f64, 0.1..4.0f64)), 8),
            nudge in prop::sample::select(vec![0.0, 1e-12, 1e-7, 1e-3, 0.5]),
            samples in 0usize..11,
        ) {
            let n = origins.len();
            let (a, b) = pair(&origins, &axes[..n], &kinds[..n], nudge);
            let joints: Vec<JointRange> = kinds[..n].iter().zip(&limits)
                .map(|(p, l)| (if *p { JointKind::Prismatic } else { JointKind::Revolute }, *l))
                .collect();
            let got = compare_fk(&joints, &a, &b, samples, 2.0);
            let want = one_by_one(&joints, &a, &b, samples, 2.0);
            prop_assert_eq!(got.samples, want.samples);
            let close = |g: f64, w: f64| (g - w).abs() <= 1e-14 + 1e-9 * w;
            prop_assert!(close(got.position, want.position), "{:?} {:?}", got, want);
            prop_assert!(close(got.rotation, want.rotation), "{:?} {:?}", got, want);
            if nudge == 0.0 {
                prop_assert!(got.position < 1e-14 && got.rotation < 1e-14);
            } else {
                prop_assert!(got.position > 0.0 || got.rotation > 0.0);
            }
        }

        /// A chain's lanes are its poses one by one, bit for bit.
        #[test]
        fn a_chains_lanes_are_its_poses(
            origins in prop::collection::vec(prop::array::uniform6(-1.0..1.0f64), 1..8),
            axes in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 8),
            kinds in prop::collection::vec(any::<bool>(), 8),
            q in prop::collection::vec(prop::array::uniform::<_, LANES>(-4.0..4.0f64), 8),
        ) {
            let n = origins.len();
            let (a, _) = pair(&origins, &axes[..n], &kinds[..n], 0.0);
            let sc: Vec<_> = q[..n].iter().map(|v| sin_cos_lanes(*v)).collect();
            let lanes = a.fk_lanes(&q[..n], &sc);
            // the trait's own lane-by-lane default, through a closure
            let closure = |v: &[f64]| a.fk(v);
            let by_default = closure.fk_lanes(&q[..n], &sc);
            for l in 0..LANES {
                let one: Vec<f64> = q[..n].iter().map(|v| v[l]).collect();
                let one_sc: Vec<(f64, f64)> = sc.iter().map(|(s, c)| (s[l], c[l])).collect();
                let want = a.fk_sin_cos(&one, &one_sc);
                prop_assert_eq!(lanes.get(l), want);
                // `fk` takes libm's sines: within rounding of the lanes
                let d = (by_default.get(l).translation.vector - want.translation.vector).norm();
                prop_assert!(d < 1e-14);
            }
        }
    }

    #[test]
    fn a_nan_on_one_side_fails_the_comparison() {
        let joints = [(JointKind::Revolute, None)];
        let a = |q: &[f64]| Pose::rotation(Vector3::z() * q[0]);
        let b = |q: &[f64]| Pose::translation(if q[0] > 3.0 { f64::NAN } else { 0.0 }, 0.0, 0.0);
        let b2 = |q: &[f64]| Pose::rotation(Vector3::z() * q[0]) * b(q);
        // 200 samples: some lands past 3 rad
        let d = compare_fk(&joints, &a, &b2, 200, 1.0);
        assert!(d.position.is_nan() && d.rotation.is_finite());
        let d = compare_fk(&joints, &a, &a, 200, 1.0);
        assert_eq!((d.position, d.rotation), (0.0, 0.0));
    }
}
