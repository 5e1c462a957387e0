//! What a measurement tells besides the axes: uncertain arcs, rejected shots, a q column
//! that disagrees with the motion. Typed, so programs can tell them apart; worded here, once.

use std::fmt;

/// Rejected lines a warning names; the rest are counted (the JSON output lists them all).
const OUTLIER_LINES_SHOWN: usize = 20;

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
    /// Rows at q = 0 that should coincide lie apart.
    HomeSpread {
        /// The joint.
        joint: String,
        /// The largest distance of one of them from their mean (m).
        spread: f64,
    },
    /// The file's last line has no line break after it: if the file was cut short, rows
    /// after it are missing.
    Unterminated {
        /// That line.
        line: u64,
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
            MeasureNote::Outliers { joint, lines } => {
                let shown: Vec<String> = lines
                    .iter()
                    .take(OUTLIER_LINES_SHOWN)
                    .map(u64::to_string)
                    .collect();
                write!(
                    f,
                    "joint {joint}: {} point(s) rejected as outliers (file lines {}",
                    lines.len(),
                    shown.join(", ")
                )?;
                if lines.len() > OUTLIER_LINES_SHOWN {
                    write!(
                        f,
                        " and {} more: the JSON output's measurement lists them all",
                        lines.len() - OUTLIER_LINES_SHOWN
                    )?;
                }
                f.write_str(")")
            }
            MeasureNote::MotionRatio { joint, ratio } => write!(
                f,
                "joint {joint}: the measured motion is {ratio:.4} times the commanded one: check the unit of q (rad for revolute, m for prismatic) or the joint's gearing"
            ),
            MeasureNote::HomeSpread { joint, spread } => write!(
                f,
                "joint {joint}: its rows at q = 0 lie up to {spread:.3e} m from their mean: they should all be the home position; check the q column"
            ),
            MeasureNote::Unterminated { line } => write!(
                f,
                "line {line}, the last, has no line break after it: if the file was cut short, rows after it are missing"
            ),
            MeasureNote::NoHomeRow => f.write_str(
                "no row has q = 0: the first row of the first joint is taken as the target's home position",
            ),
        }
    }
}
