//! The one path from an input file to a verified DH document, shared by `dhx extract`,
//! `dhx axes` and `dhx batch`.
//!
//! [`load`] reads any input dhx knows (URDF through `dhx-urdf`, CAD assemblies through `dhx-mesh` and `dhx-cad`, measured traces through
//! `dhx-measure`, axes files through `dhx-formats`) into joint axes; [`extract_loaded`] runs
//! the engine, verifies the table against the source's own kinematics where it has any, and
//! builds the [`DhDocument`](dhx_formats::DhDocument) every output is rendered from.

mod annotate;
mod check;
mod document;
mod error;
mod input;
mod note;
mod outcome;
mod replace;
mod temporaries;

pub use annotate::{Annotated, annotated_gltf, frame_marks};
pub use check::{
    CheckReport, CheckTolerance, JointCheck, JointVerdict, MeshEvidence, check_document,
    check_urdf, mesh_evidence,
};
pub use document::{NOMINAL_SAMPLES, compare_nominal, extract_file, extract_loaded};
pub use error::PipelineError;
pub use input::{
    FoundAxes, InputKind, SOURCE_SAMPLES, SourceOptions, expand_xacro, input_kind, load,
    load_found, package_search_path, read_description, read_text,
};
pub use note::Note;
pub use outcome::{Loaded, Outcome, Source};
pub use replace::unreplaceable;
pub use temporaries::{HeldTemporary, close_temporaries, hold_temporary, pending_temporaries};
