use thiserror::Error;

/// Why traces could not be turned into joint axes.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MeasureError {
    /// The CSV could not be read; the message names the line.
    #[error("line {line}: {why}")]
    Csv {
        /// 1-based line in the file.
        line: u64,
        /// What is wrong.
        why: String,
    },
    /// A required column is missing.
    #[error("the header has no {column:?} column (it needs joint, x, y, z and optionally q)")]
    MissingColumn {
        /// The column.
        column: &'static str,
    },
    /// Units disagree or are unknown.
    #[error("{0}")]
    Units(String),
    /// The file has no data rows.
    #[error("the file has no measured points")]
    Empty,
    /// Joint indices are not 1..n.
    #[error(
        "joint {missing} has no rows (joints are numbered 1 to {max}): every joint must be traced"
    )]
    MissingJoint {
        /// The joint without rows.
        missing: usize,
        /// The largest index given.
        max: usize,
    },
    /// A joint's points do not give an axis.
    #[error("joint {joint:?}: {why}")]
    Joint {
        /// The joint.
        joint: String,
        /// What is wrong (too few points, collinear points, a target on the axis, …).
        why: String,
    },
    /// A `--prismatic` name is not a joint of the file.
    #[error("--prismatic names {0:?}, which is not a joint of the file")]
    UnknownJoint(String),
}
