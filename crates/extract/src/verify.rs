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
use crate::{DhTable, JointKind, Pose, RobotAxes, Tool, poe_fk};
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
    /// The angular limit applied.
    pub angle_tolerance: f64,
    /// The linear limit applied (m).
    pub length_tolerance: f64,
}

impl Verification {
    /// Largest position error of any kind (m).
    pub fn max_position(&self) -> f64 {
        self.axis_offset
            .max(self.tool_position)
            .max(self.fk_position)
    }

    /// Largest rotation error of any kind (rad).
    pub fn max_rotation(&self) -> f64 {
        self.axis_angle.max(self.tool_angle).max(self.fk_angle)
    }

    /// Whether every residual is within its limit.
    pub fn passed(&self) -> bool {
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

/// Seed of the verification samples: fixed, so reports are reproducible.
const SEED: u64 = 0x0d4c_5eed;

pub(crate) fn verify(
    table: &DhTable,
    robot: &RobotAxes,
    lines: &[Line],
    cfg: &Config,
    tol: &Tolerance,
    scale: f64,
) -> Verification {
    let n = table.rows.len();
    let home = vec![0.0; n];
    let mut axis_angle: f64 = 0.0;
    let mut axis_offset: f64 = 0.0;
    for (f, line) in table.joint_frames(&home).iter().zip(lines) {
        let z = f.rotation * Vector3::z();
        let e = line.direction();
        axis_angle = axis_angle.max(z.cross(&e).norm().atan2(z.dot(&e)));
        axis_offset = axis_offset.max(line.distance_to_point(&Point3::from(f.translation.vector)));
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
    for _ in 0..samples {
        for (qi, (kind, _)) in q.iter_mut().zip(&joints) {
            *qi = match kind {
                JointKind::Revolute => rng.uniform(-std::f64::consts::PI, std::f64::consts::PI),
                JointKind::Prismatic => rng.uniform(-0.5 * scale, 0.5 * scale),
            };
        }
        let dh = table.fk(&q);
        let poe = poe_fk(&joints, &q, &tip_home);
        fk_position = fk_position.max((dh.translation.vector - poe.translation.vector).norm());
        fk_angle = fk_angle.max(rotation_angle(&(dh.rotation.inverse() * poe.rotation)));
    }
    let rows = (n + 1) as f64;
    Verification {
        axis_angle,
        axis_offset,
        tool_position,
        tool_angle,
        fk_position,
        fk_angle,
        samples,
        angle_tolerance: rows * (tol.angular + 1e-12),
        length_tolerance: rows * (tol.linear + tol.angular * scale + 1e-12 * scale),
    }
}
