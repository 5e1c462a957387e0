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
use crate::{DhTable, JointKind, Kinematics, Pose, RobotAxes, Tool, poe_fk};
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
    let mut rng = SplitMix64::new(SEED ^ 0x5eed_50c3);
    let mut q = vec![0.0; joints.len()];
    // the sines and cosines of a pose, worked out once for both sides
    let mut sin_cos = vec![(0.0, 1.0); joints.len()];
    let (mut position, mut rotation): (f64, f64) = (0.0, 0.0);
    for k in 0..=samples {
        if k > 0 {
            sample_joints(&mut rng, joints, scale, &mut q);
            // every joint's, whatever kind the ranges say: a side whose joint turns must not
            // read a stale entry
            for (sc, qi) in sin_cos.iter_mut().zip(&q) {
                *sc = qi.sin_cos();
            }
        }
        let (x, y) = (a.fk_sin_cos(&q, &sin_cos), b.fk_sin_cos(&q, &sin_cos));
        position = worst(
            position,
            (x.translation.vector - y.translation.vector).norm(),
        );
        rotation = worst(
            rotation,
            rotation_angle(&(x.rotation.inverse() * y.rotation)),
        );
    }
    SourceCheck {
        position,
        rotation,
        samples: samples + 1,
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
    let mut rng = SplitMix64::new(SEED);
    let mut q = home.clone();
    let (mut fk_position, mut fk_angle): (f64, f64) = (0.0, 0.0);
    let samples = cfg.samples();
    let joint_ranges = ranges(table);
    let kinematics = table.kinematics();
    for _ in 0..samples {
        sample_joints(&mut rng, &joint_ranges, scale, &mut q);
        let dh = kinematics.fk(&q);
        let poe = poe_fk(&joints, &q, &tip_home);
        fk_position = worst(
            fk_position,
            (dh.translation.vector - poe.translation.vector).norm(),
        );
        fk_angle = worst(
            fk_angle,
            rotation_angle(&(dh.rotation.inverse() * poe.rotation)),
        );
    }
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
