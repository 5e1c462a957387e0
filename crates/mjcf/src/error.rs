use thiserror::Error;

/// Why a MuJoCo model could not be read. Every variant names the file (an included one where
/// it is at fault) and, where there is one, the line and element.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MjcfError {
    /// Not well-formed XML, or nested deeper than a model is.
    #[error("{file}: not a valid MJCF file: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message (with its position).
        message: String,
    },
    /// An element without what MJCF requires of it, or with numbers that are not numbers.
    #[error("{file}: line {line}: {element} {why}")]
    Malformed {
        /// The file.
        file: String,
        /// The line.
        line: usize,
        /// The element (`<joint name="j2">`).
        element: String,
        /// What is wrong.
        why: String,
    },
    /// An `<include>` that cannot be followed.
    #[error("{file}: line {line}: <include file={target:?}> {why}")]
    Include {
        /// The including file.
        file: String,
        /// Its line.
        line: usize,
        /// The `file` attribute.
        target: String,
        /// Why (outside the model's folder, missing, a cycle).
        why: String,
    },
    /// The model's tree as a robot description is not valid (two joints of one name, …).
    #[error(transparent)]
    Model(#[from] dhx_urdf::UrdfError),
}
