use thiserror::Error;

/// What can be wrong with the numbers handed to the geometry.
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
}
