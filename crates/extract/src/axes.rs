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
    /// How far the axis may be from the truth, where its source knows (a fit to mesh
    /// circles or to measured points): see [`AxisTolerance`]. `None`: exact, as the model's
    /// tolerance says.
    pub tolerance: Option<AxisTolerance>,
}

/// How far one joint axis may be from the truth: its source's own precision (a fit to mesh
/// circles, a measurement), as bounds rather than a standard deviation.
///
/// A model's tolerance is one number for every row; an axis known less well than the rest
/// would raise it for the whole robot. With these bounds the engine takes two axes as
/// parallel (intersecting, collinear) within the model's tolerance or the sum of their own
/// bounds, whichever is larger, puts the tool on the last axis within its bound, and adds
/// each row's tolerance to the verification limits: a poor axis loosens its own rows only.
///
/// ```
/// use dhx_extract::{AxisTolerance, JointAxis};
/// use nalgebra::{Point3, Vector3};
/// let j = JointAxis::revolute("J1", Point3::origin(), Vector3::z())
///     .with_tolerance(AxisTolerance { angular: 1e-4, linear: 2e-5 });
/// assert_eq!(j.tolerance.unwrap().linear, 2e-5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisTolerance {
    /// The bound on the direction's error (rad).
    pub angular: f64,
    /// The bound on the position's error normal to the axis (m).
    pub linear: f64,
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
            tolerance: None,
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
            tolerance: None,
        }
    }

    /// The axis with its own bounds (see [`AxisTolerance`]).
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: AxisTolerance) -> Self {
        self.tolerance = Some(tolerance);
        self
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
