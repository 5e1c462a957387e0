//! What the pipeline holds of one file: the input as read, and the verified result.

use crate::note::Note;
use dhx_extract::{Extraction, RobotAxes};
use dhx_formats::{DhDocument, SnapEntry};
use dhx_mesh::Part;
use dhx_urdf::{Chain, UrdfModel};

/// An input, read: the joint axes, and what of the source the later steps need.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The file as shown in messages.
    pub file: String,
    /// The robot's name.
    pub robot: String,
    /// The joint axes at the home pose.
    pub axes: RobotAxes,
    /// The source the axes came from, with its geometry.
    pub source: Source,
    /// Warnings the source itself gives (mimic joints, snapping, outliers).
    pub notes: Vec<Note>,
    /// Per axis, what the axes file records of its fit (traces and CAD parts).
    pub diagnostics: Vec<dhx_formats::AxisDiagnostics>,
    /// The data's own precision `(angular rad, linear m)`, below which differences mean
    /// nothing: the engine's tolerances are raised to it (CAD meshes: f32 vertices).
    pub precision: Option<(f64, f64)>,
}

/// What a kind of input keeps of itself past reading: what verifies the table (a URDF's
/// chain), what fills the document (a trace fit, a snap) and what the annotated glTF draws
/// (a URDF's visuals, an assembly's parts), so that no later step reads the file again.
#[derive(Debug, Clone)]
pub enum Source {
    /// An axes file: the axes are all there is.
    Axes,
    /// A URDF.
    Urdf {
        /// The validated model (its visuals are read from it for the annotated glTF).
        model: Box<UrdfModel>,
        /// The chain the axes came from (after `--snap`), to verify the table against.
        chain: Box<Chain>,
        /// What `--snap` did.
        snap: Option<SnapEntry>,
    },
    /// Measured traces.
    Traces {
        /// The fit of each joint.
        fits: Vec<dhx_measure::JointFit>,
    },
    /// A CAD assembly: a part folder, or one glTF file.
    Assembly {
        /// The parts in metres, base to tip.
        parts: Vec<Part>,
        /// Whether it is one glTF file (the annotated glTF carries that file through).
        gltf: bool,
    },
}

impl Loaded {
    /// The URDF chain the axes came from, if any.
    pub fn chain(&self) -> Option<&Chain> {
        match &self.source {
            Source::Urdf { chain, .. } => Some(chain),
            _ => None,
        }
    }

    /// What of a URDF (or MJCF) source `--format urdf` carries over, if it is one.
    pub fn urdf_source(&self) -> Option<dhx_urdf::UrdfSource<'_>> {
        match &self.source {
            Source::Urdf { model, chain, .. } => Some(dhx_urdf::UrdfSource { model, chain }),
            _ => None,
        }
    }
}

/// A verified extraction of one file.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// What was read.
    pub loaded: Loaded,
    /// The engine's result.
    pub extraction: Extraction,
    /// The document of every output.
    pub document: DhDocument,
}
