//! The one glTF writer of dhx: a model written back as glTF/GLB with its DH frames inserted
//! (a triad, the joint axis and the DH row in `extras` for each frame; layout in
//! `docs/gltf.md`). A glTF input is carried through unchanged (objects only appended, the
//! file's own numbers kept); parts become one node each.

mod error;
mod gltf_write;

pub use error::AnnotateError;
pub use gltf_write::{
    Annotation, FrameMark, PlacedPart, SceneSource, Z_UP_NODE, annotated_gltf, assembly_glb,
};
