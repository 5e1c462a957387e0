use crate::outcome::Outcome;
use thiserror::Error;

/// Why a file gave no verified DH table. Every message starts with the file.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PipelineError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not a kind of file dhx reads.
    #[error(
        "{file}: not a file dhx reads: give a URDF (.urdf), a CAD assembly (a folder of STL, OBJ, glTF or COLLADA parts, or one .glb/.gltf), measured traces (.csv) or an axes JSON file (.json)"
    )]
    UnknownKind {
        /// The file.
        file: String,
    },
    /// An option that does not apply to this kind of input.
    #[error("{file}: {why}")]
    Options {
        /// The file.
        file: String,
        /// Which option and why.
        why: String,
    },
    /// A bad axes file or DH table.
    #[error("{file}: {source}")]
    Format {
        /// The file.
        file: String,
        /// What is wrong.
        source: dhx_formats::FormatError,
    },
    /// A bad URDF.
    #[error("{file}: {source}")]
    Urdf {
        /// The file.
        file: String,
        /// What is wrong.
        source: dhx_urdf::UrdfError,
    },
    /// A xacro file that cannot be expanded (the message names the xacro file and line).
    #[error("{source}")]
    Xacro {
        /// The file given.
        file: String,
        /// What stopped the expansion, and where.
        source: Box<dhx_xacro::XacroError>,
    },
    /// A xacro file whose expansion is not a good URDF: the URDF error, with the xacro line
    /// its element came from.
    #[error("{file}: {source}{}", origin.as_ref().map(|o| format!(" (the expansion's line {} comes from {o})", source.line().unwrap_or(0))).unwrap_or_default())]
    Expanded {
        /// The file given.
        file: String,
        /// What is wrong with the expansion.
        source: Box<dhx_urdf::UrdfError>,
        /// `FILE:LINE` of the xacro element the error's line came from.
        origin: Option<Box<str>>,
    },
    /// A bad MuJoCo model (the message names the file at fault: an included one, or this).
    #[error("{}", mjcf_message(file, source))]
    Mjcf {
        /// The file.
        file: String,
        /// What is wrong.
        source: dhx_mjcf::MjcfError,
    },
    /// An unreadable part file or assembly.
    #[error("{file}: {source}")]
    Mesh {
        /// The file or folder.
        file: String,
        /// What is wrong.
        source: dhx_mesh::MeshError,
    },
    /// The annotated glTF cannot be written.
    #[error("{file}: {source}")]
    Annotate {
        /// The input.
        file: String,
        /// What is wrong.
        source: dhx_annotate::AnnotateError,
    },
    /// An assembly whose joints cannot be seen.
    #[error("{file}: {source}")]
    Cad {
        /// The folder.
        file: String,
        /// What is wrong.
        source: dhx_cad::CadError,
    },
    /// Bad traces.
    #[error("{file}: {source}")]
    Traces {
        /// The file.
        file: String,
        /// What is wrong.
        source: dhx_measure::MeasureError,
    },
    /// Axes the engine refuses.
    #[error("{file}: {source}")]
    Extract {
        /// The file.
        file: String,
        /// What is wrong.
        source: dhx_extract::ExtractError,
    },
    /// The table does not reproduce its source; the outcome is attached to be shown.
    #[error(
        "{file}: the DH table does not reproduce its source: {summary}; the axes are numerically degenerate for DH here (often nearly parallel axes): raise --angular-tol to treat them as parallel, or use --hayati"
    )]
    Verification {
        /// The file.
        file: String,
        /// The verification's summary.
        summary: String,
        /// The table and its report.
        outcome: Box<Outcome>,
    },
}

impl PipelineError {
    /// Whether the input itself is at fault (rather than the verification).
    pub fn is_input(&self) -> bool {
        !matches!(self, PipelineError::Verification { .. })
    }
}

/// An MJCF error's message, starting with the file: the reader names the file (an included
/// one where it is at fault) in all but the model checks.
fn mjcf_message(file: &str, source: &dhx_mjcf::MjcfError) -> String {
    match source {
        dhx_mjcf::MjcfError::Model(e) => format!("{file}: {e}"),
        e => e.to_string(),
    }
}
