use thiserror::Error;

/// Why the annotated glTF could not be written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum AnnotateError {
    /// The annotated glTF cannot be written from this input (the message names the output
    /// when the output is at fault; the caller names the input).
    #[error("{why}")]
    Write {
        /// The file concerned (the input, or the output's name).
        file: String,
        /// What is wrong.
        why: String,
    },
}
