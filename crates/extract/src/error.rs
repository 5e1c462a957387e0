use crate::Extraction;
use dhx_geom::GeomError;
use thiserror::Error;

/// Why an extraction produced no table.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExtractError {
    /// The robot has no joint axis. Give at least one.
    #[error("the robot has no joint axes")]
    NoAxes,
    /// An axis could not be made into a line (zero or non-finite direction, non-finite point).
    #[error("axis {index} ({name:?}): {source}")]
    BadAxis {
        /// 1-based position of the axis, base to tip.
        index: usize,
        /// The axis' name.
        name: String,
        /// What is wrong with its numbers.
        source: GeomError,
    },
    /// A revolute axis without a point: its line is unknown. Give a point on the axis.
    #[error("axis {index} ({name:?}) is revolute but has no point, so its line is unknown")]
    MissingPoint {
        /// 1-based position of the axis.
        index: usize,
        /// The axis' name.
        name: String,
    },
    /// The tool point or frame is NaN, infinite or not a rigid transform.
    #[error("the tool {what} is not valid: {why}")]
    BadTool {
        /// `"point"` or `"frame"`.
        what: &'static str,
        /// What is wrong.
        why: String,
    },
    /// A coordinate lies farther from the origin than any robot model can mean.
    #[error("{what} lies {distance:.3e} m from the origin (limit {limit:.0e} m): check the units")]
    TooFar {
        /// Which point.
        what: String,
        /// Its distance from the origin (m).
        distance: f64,
        /// The limit (m).
        limit: f64,
    },
    /// A length of a DH table is beyond what any robot has: the table is in other units, or
    /// no robot's.
    #[error("{what} is {length:.3e} m, beyond the limit of {limit:.0e} m: check the units")]
    TooLong {
        /// Which length.
        what: String,
        /// Its value (m).
        length: f64,
        /// The limit (m).
        limit: f64,
    },
    /// An axis' own bounds ([`crate::AxisTolerance`]) are not numbers, or so loose that no
    /// row could be classified or verified with them.
    #[error(
        "axis {index} ({name:?}) is known only to {angular:.1e} rad and {linear:.1e} m (its own bounds): {why}"
    )]
    ImpreciseAxis {
        /// 1-based position of the axis, base to tip.
        index: usize,
        /// The axis' name.
        name: String,
        /// Its angular bound (rad).
        angular: f64,
        /// Its linear bound (m).
        linear: f64,
        /// What the bounds must be.
        why: String,
    },
    /// A tolerance or count of the configuration that no extraction can use.
    #[error("the configuration's {what} is {value}: {why}")]
    BadConfig {
        /// Which field.
        what: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        why: &'static str,
    },
    /// The option combination is not supported (e.g. Hayati rows in the modified convention).
    #[error("unsupported configuration: {0}")]
    Unsupported(String),
    /// The table did not reproduce its own input within tolerance. The table and its report
    /// are attached so the caller can show them; the input is numerically degenerate for DH
    /// (often nearly parallel axes): loosen `--angular-tol` or use Hayati rows.
    #[error("verification failed: {}", .0.verification.summary())]
    VerificationFailed(Box<Extraction>),
}
