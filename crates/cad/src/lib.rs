//! Model sources for dhx: robot descriptions in, ordered joint axes out.
//!
//! CAD assemblies: [`load_folder`] reads a folder of STL/OBJ parts (ordered by natural sort
//! or a manifest), [`circle_edges`] finds each part's circular edges (sharp and boundary
//! edges chained into loops and fitted as circles), and [`axes_from_assembly`] takes each
//! joint's axis from the coaxial equal-radius circles of two consecutive parts (Inventor's
//! "Insert"). [`fixture`] generates such assemblies from DH tables for tests.
//!
//! URDF: [`read_urdf`] parses and validates a URDF (through `urdf-rs`, in one module)
//! into a [`UrdfModel`]; [`select_chain`] picks the serial chain from a base link to a tip
//! link; [`Chain::axes`] gives the joint axes at the home pose in the base link frame for the
//! DH engine, and [`Chain::fk`] the chain's own forward kinematics to verify the table
//! against. [`dh_to_urdf`] writes a DH table back as a URDF.
//!
//! ```
//! let urdf = r#"<robot name="r">
//!   <link name="base"/><link name="l1"/><link name="tip"/>
//!   <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
//!     <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/></joint>
//!   <joint name="t" type="fixed"><parent link="l1"/><child link="tip"/>
//!     <origin xyz="0.5 0 0"/></joint>
//! </robot>"#;
//! let model = dhx_cad::read_urdf(urdf, "r.urdf").unwrap();
//! let chain = dhx_cad::select_chain(&model, None, None).unwrap();
//! assert_eq!(chain.tip, "tip");
//! let axes = chain.axes();
//! assert_eq!(axes.axes[0].point.unwrap().z, 0.3);
//! ```

mod assembly;
mod cad_error;
mod circle_edges;
mod cylinder_patches;
mod dh_urdf;
mod error;
pub mod fixture;
mod gltf_annotate;
mod load_collada;
mod load_gltf;
mod load_mesh;
mod mesh;
mod mesh_joints;
mod pair_coaxial;
mod primitives;
mod urdf_chain;
mod urdf_io;
mod urdf_model;
mod urdf_visuals;

pub use assembly::{
    Assembly, AssemblyConfig, CadAxes, FoundCadAxes, JointSpec, Manifest, ManifestJoint,
    axes_from_assembly, found_axes_from_assembly, load_folder, load_gltf_assembly,
};
pub use cad_error::CadError;
pub use circle_edges::{
    CircleEdge, EdgeConfig, FeatureKind, chain_edges, circle_edges, sharp_edges,
};
pub use cylinder_patches::cylinder_patches;
pub use dh_urdf::dh_to_urdf;
pub use error::UrdfError;
pub use gltf_annotate::{Annotation, FRAMES_NODE, FrameMark, SceneSource, annotated_gltf};
pub use load_gltf::load_gltf;
pub use load_mesh::load_part;
pub use mesh::{Mesh, Part};
pub use mesh_joints::{
    BodyFeatures, EvidenceConfig, ExpectedAxis, Feature, MeshJoint, Side, Split, body_features,
    joints_from_features, mesh_joints, mesh_joints_near,
};
pub use pair_coaxial::{CoaxialConfig, JointAxisFit, joint_axis};
pub use urdf_chain::{Chain, select_chain, tree_text};
pub use urdf_io::{read_urdf, write_urdf};
pub use urdf_model::{Mimic, UrdfJoint, UrdfJointKind, UrdfModel, UrdfVisual, VisualGeometry};
pub use urdf_visuals::{
    VisualScene, chain_bodies, chain_body_of, resolve_mesh, visual_parts, visual_parts_of,
};
