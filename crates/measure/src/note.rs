//! What a measurement tells besides the axes: uncertain arcs, rejected shots, a q column
//! that disagrees with the motion. Typed, so programs can tell them apart; worded here, once.

use std::fmt;

/// A warning about measured traces.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum MeasureNote {
    /// A short arc: its axis is uncertain.
    ShortArc {
        /// The joint.
        joint: String,
        /// The arc's span (rad).
        span: f64,
        /// 1-sigma uncertainty of the axis direction (rad).
        sigma_direction: f64,
        /// 1-sigma uncertainty of its position (m).
        sigma_position: f64,
    },
    /// Points rejected as outliers, by file line.
    Outliers {
        /// The joint.
        joint: String,
        /// Their lines in the file.
        lines: Vec<u64>,
    },
    /// The measured motion is not the commanded one.
    MotionRatio {
        /// The joint.
        joint: String,
        /// Measured over commanded motion.
        ratio: f64,
    },
    /// Rows at q = 0 that should coincide lie apart (m).
    HomeSpread {
        /// The joint.
        joint: String,
        /// How far apart.
        spread: f64,
    },
    /// No row has q = 0: the first row is taken as the home position.
    NoHomeRow,
}

impl fmt::Display for MeasureNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MeasureNote::ShortArc {
                joint,
                span,
                sigma_direction,
                sigma_position,
            } => write!(
                f,
                "joint {joint}: the arc spans only {:.1} deg, so its axis is uncertain by {sigma_direction:.2e} rad in direction and {sigma_position:.2e} m in position (1 sigma); trace a longer arc",
                span.to_degrees()
            ),
            MeasureNote::Outliers { joint, lines } => write!(
                f,
                "joint {joint}: {} point(s) rejected as outliers (file lines {})",
                lines.len(),
                lines
                    .iter()
                    .map(u64::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            MeasureNote::MotionRatio { joint, ratio } => write!(
                f,
                "joint {joint}: the measured motion is {ratio:.4} times the commanded one: check the unit of q (rad for revolute, m for prismatic) or the joint's gearing"
            ),
            MeasureNote::HomeSpread { joint, spread } => write!(
                f,
                "joint {joint}: its rows at q = 0 lie up to {spread:.3e} m apart: they should all be the home position; check the q column"
            ),
            MeasureNote::NoHomeRow => f.write_str(
                "no row has q = 0: the first row of the first joint is taken as the target's home position",
            ),
        }
    }
}
