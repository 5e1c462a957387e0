use thiserror::Error;

/// What can be wrong with the numbers handed to the geometry: a line that is no line, points
/// too few or too degenerate for the shape fitted to them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum GeomError {
    /// A direction vector had (numerically) zero length, so it names no line. Give a
    /// non-zero direction.
    #[error("the direction has zero length (|v| = {norm:e})")]
    ZeroDirection {
        /// The length that was found.
        norm: f64,
    },
    /// A coordinate was NaN or infinite. Every coordinate must be a finite number.
    #[error("a coordinate is not a finite number")]
    NotFinite,
    /// Fewer points than the shape needs.
    #[error("{found} points are too few: a {shape} needs at least {needed}")]
    TooFewPoints {
        /// The shape.
        shape: &'static str,
        /// Points needed.
        needed: usize,
        /// Points given.
        found: usize,
    },
    /// The points do not determine the shape (all equal, collinear, …).
    #[error("the points do not determine a {shape}: {why}")]
    Degenerate {
        /// The shape.
        shape: &'static str,
        /// Why.
        why: &'static str,
    },
}
