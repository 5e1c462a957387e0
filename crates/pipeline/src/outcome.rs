//! What the pipeline holds of one file: the input as read, and the verified result.

use dhx_extract::{Extraction, RobotAxes};
use dhx_formats::{DhDocument, SnapEntry};
use dhx_urdf::Chain;

/// An input, read.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The file as shown in messages.
    pub file: String,
    /// The robot's name.
    pub robot: String,
    /// The joint axes at the home pose.
    pub axes: RobotAxes,
    /// The URDF chain the axes came from (after `--snap`), to verify the table against.
    pub chain: Option<Chain>,
    /// Warnings the source itself gives (mimic joints, snapping, outliers).
    pub notes: Vec<String>,
    /// What `--snap` did.
    pub snap: Option<SnapEntry>,
    /// Traces: the fit of each joint.
    pub measurement: Option<Vec<dhx_measure::JointFit>>,
    /// Per axis, what the axes file records of its fit (traces and CAD parts).
    pub diagnostics: Vec<dhx_formats::AxisDiagnostics>,
    /// The data's own precision `(angular rad, linear m)`, below which differences mean
    /// nothing: the engine's tolerances are raised to it (CAD meshes: f32 vertices).
    pub precision: Option<(f64, f64)>,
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
