use thiserror::Error;

/// Why an assembly gave no joint axes. Every variant names the part (or the joint and its
/// two parts) and what was looked for.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CadError {
    /// A joint of the manifest is wrong.
    #[error("the manifest {file}: {why}")]
    Manifest {
        /// The manifest file.
        file: String,
        /// What is wrong.
        why: String,
    },
    /// An assembly of fewer than two parts (built by hand: the readers refuse such files).
    #[error("the assembly has {found} part(s): a joint needs two consecutive parts")]
    TooFewParts {
        /// Its parts.
        found: usize,
    },
    /// Two consecutive parts share no coaxial circles: no joint axis can be seen.
    #[error(
        "joint {joint} between parts {parent:?} and {child:?}: no coaxial features (circular edges of any radius, cylindrical surfaces) were found on both parts ({parent_circles} circles on the first, {child_circles} on the second); the joint axis cannot be seen"
    )]
    NoEvidence {
        /// The joint (1-based).
        joint: usize,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// Circles found on the parent.
        parent_circles: usize,
        /// Circles found on the child.
        child_circles: usize,
    },
}
