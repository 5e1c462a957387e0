use thiserror::Error;

/// Why a part file or an assembly could not be read. Every variant names the part (or the
/// manifest) and what is wrong.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A part file could not be read.
    #[error("part {part:?}: {why}")]
    Read {
        /// The part.
        part: String,
        /// Why.
        why: String,
    },
    /// A part's mesh is unusable.
    #[error("part {part:?}: {why}")]
    Mesh {
        /// The part.
        part: String,
        /// Why.
        why: String,
    },
    /// The folder has fewer than two parts.
    #[error(
        "the assembly has {found} part(s) (.stl, .obj, .gltf, .glb and .dae files of the folder, or those its assembly.json lists): a joint needs two consecutive parts"
    )]
    TooFewParts {
        /// Parts found.
        found: usize,
    },
    /// The manifest is unreadable or wrong.
    #[error("the manifest {file}: {why}")]
    Manifest {
        /// The manifest file.
        file: String,
        /// What is wrong.
        why: String,
    },
}
