//! Joint evidence from meshes: where two parts turn about a common axis, the axis as they
//! show it. Works on [`dhx_mesh::Part`]s already read; no file access.
//!
//! [`circle_edges`] finds each part's circular edges (sharp and boundary edges chained into
//! loops and fitted as circles) and [`cylinder_patches`] its smooth cylindrical surfaces;
//! [`chain_joints`] is the one joint-evidence engine: coaxial families of any radii shared by
//! consecutive parts (equal radii, Inventor's "Insert", as a bonus), ranked by contact,
//! assigned along the chain, each axis fitted to the features that agree at the data's
//! precision. [`axes_from_assembly`] runs it on an assembly (with the manifest's axes and
//! joint types) and adds the axis sense and the tool point; `dhx check` runs it on a URDF's
//! visuals ([`mesh_joints_near`]) to compare with the URDF's axes.
//!
//! ```
//! use dhx_mesh::Mesh;
//! use nalgebra::Point3;
//! // a 24-sided disc: its rim is a circle of radius 1 about Z
//! let k = 24;
//! let mut positions = vec![Point3::origin()];
//! for i in 0..k {
//!     let t = i as f64 * std::f64::consts::TAU / k as f64;
//!     positions.push(Point3::new(t.cos(), t.sin(), 0.0));
//! }
//! let triangles = (0..k as u32).map(|i| [0, 1 + i, 1 + (i + 1) % k as u32]).collect();
//! let disc = Mesh { positions, triangles };
//! let circles = dhx_cad::circle_edges(&disc.weld(1e-9), &dhx_cad::EdgeConfig::default());
//! assert_eq!(circles.len(), 1);
//! assert!((circles[0].radius - 1.0).abs() < 1e-9);
//! assert!(circles[0].normal.z.abs() > 1.0 - 1e-12);
//! ```

mod axes;
mod circle_edges;
mod contact;
mod cylinder_patches;
mod error;
mod joint_fit;
mod line_gap;
mod mesh_joints;
mod note;
mod precision;

pub use axes::{
    AssemblyConfig, CadAxes, FoundCadAxes, axes_from_assembly, found_axes_from_assembly,
};
pub use circle_edges::{
    CircleEdge, EdgeConfig, FeatureKind, chain_edges, circle_edges, sharp_edges,
};
pub use cylinder_patches::cylinder_patches;
pub use error::{CadError, Refusal};
pub use joint_fit::JointAxisFit;
pub use mesh_joints::{
    BodyFeatures, EvidenceConfig, ExpectedAxis, Feature, JointPrior, LineOf, MeshJoint, Side,
    Split, body_features, chain_joints, edge_features, joints_from_features, mesh_joints,
    mesh_joints_near,
};
pub use note::CadNote;
pub use precision::POOR_FIT;
