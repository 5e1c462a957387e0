//! URDF robots for dhx: URDF text in, joint axes and the chain's own kinematics out, and a
//! DH table back out as URDF.
//!
//! [`read_urdf`] parses and validates a URDF (one pass of roxmltree, every error naming
//! its line) into a [`UrdfModel`]; [`select_chain`] picks the serial chain from a base link to a tip
//! link; [`Chain::axes`] gives the joint axes at the home pose in the base link frame for the
//! DH engine, and [`Chain::fk`] the chain's own forward kinematics to verify the table
//! against. [`visual_parts`] poses the visual geometry at the home pose (meshes read through
//! `dhx-mesh`), [`chain_bodies`] groups it into the chain's rigid bodies, and [`dh_to_urdf`]
//! writes a DH table back as a URDF.
//!
//! ```
//! let urdf = r#"<robot name="r">
//!   <link name="base"/><link name="l1"/><link name="tip"/>
//!   <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
//!     <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/></joint>
//!   <joint name="t" type="fixed"><parent link="l1"/><child link="tip"/>
//!     <origin xyz="0.5 0 0"/></joint>
//! </robot>"#;
//! let model = dhx_urdf::read_urdf(urdf, "r.urdf").unwrap();
//! let chain = dhx_urdf::select_chain(&model, None, None).unwrap();
//! assert_eq!(chain.tip, "tip");
//! let axes = chain.axes();
//! assert_eq!(axes.axes[0].point.unwrap().z, 0.3);
//! ```

mod chain;
mod dynamics;
mod error;
mod model;
mod note;
mod read;
mod rpy;
mod to_urdf;
mod visuals;
mod write;

pub use chain::{Chain, TipRule, select_chain, tree_text};
pub use dynamics::{ChainDynamics, chain_dynamics};
pub use error::UrdfError;
pub use model::{
    Drive, JointDynamics, Mimic, UrdfInertial, UrdfJoint, UrdfJointKind, UrdfModel, UrdfVisual,
    VisualGeometry,
};
pub use note::UrdfNote;
pub use read::read_urdf;
pub use to_urdf::{UrdfSource, dh_to_urdf};
pub use visuals::{
    VisualScene, chain_bodies, chain_body_of, chain_visual_parts, visual_parts, visual_parts_of,
};
pub use write::write_urdf;
