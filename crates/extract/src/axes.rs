//! The engine's input: ordered joint axes in world coordinates at the home pose.

use crate::Pose;
use nalgebra::{Point3, Vector3};

/// What a joint does along its axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the axis; θ is the joint variable.
    Revolute,
    /// Translation along the axis; d is the joint variable.
    Prismatic,
}

impl JointKind {
    /// `"revolute"` or `"prismatic"`, as in the machine formats.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        }
    }
}

/// One joint axis, world coordinates, home pose (all joint positions zero).
///
/// The direction's sense is the DH Z direction: positive joint motion turns right-handed
/// about it (or moves along it), so every extracted row has `sign = +1`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAxis {
    /// The joint's name in the source.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// A point of the axis (metres). Required for revolute joints; a prismatic joint's line
    /// may be anywhere, so without a point dhx places it through the previous frame's origin.
    pub point: Option<Point3<f64>>,
    /// The axis direction (any non-zero length).
    pub direction: Vector3<f64>,
    /// The joint's position range `(lower, upper)` (rad or m), if the source gives one;
    /// carried into the table and used to sample verification poses.
    pub limits: Option<(f64, f64)>,
}

impl JointAxis {
    /// A revolute axis through `point` along `direction`.
    pub fn revolute(name: impl Into<String>, point: Point3<f64>, direction: Vector3<f64>) -> Self {
        Self {
            name: name.into(),
            kind: JointKind::Revolute,
            point: Some(point),
            direction,
            limits: None,
        }
    }

    /// A prismatic axis along `direction`, through `point` when given.
    pub fn prismatic(
        name: impl Into<String>,
        point: Option<Point3<f64>>,
        direction: Vector3<f64>,
    ) -> Self {
        Self {
            name: name.into(),
            kind: JointKind::Prismatic,
            point,
            direction,
            limits: None,
        }
    }
}

/// Where the tool is at the home pose, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Tool {
    /// Nothing known: frame n+1 is put on frame n (with a warning).
    #[default]
    None,
    /// The tool centre point: the origin of frame n+1.
    Point(Point3<f64>),
    /// The full tool frame: its origin is the tool point, and `tool` in the table carries the
    /// rest of its orientation.
    Frame(Pose),
}

/// A serial robot as ordered joint axes, base to tip.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobotAxes {
    /// Joint axes from base to tip.
    pub axes: Vec<JointAxis>,
    /// The tool at the home pose.
    pub tool: Tool,
}
