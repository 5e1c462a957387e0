//! Triangle meshes of robot parts and the files they come in, in f64 metres.
//!
//! A [`Part`] is a name and its [`Mesh`]es in world coordinates. [`load_part`] reads one part
//! file (STL through `stl_io`, OBJ through `tobj`, glTF/GLB through `gltf` with the buffers
//! read here (the GLB chunk, data URIs, files beside the model), COLLADA through `dae-parser` with the scene graph walked here);
//! [`load_folder`] and [`load_gltf_assembly`] read a whole [`Assembly`] (a folder of parts,
//! ordered by natural sort or a manifest, or one glTF file with a node per part).
//! [`primitives`] tessellates boxes, cylinders, spheres and capsules. What the meshes show
//! (circles, axes) is `dhx-cad`'s; this crate only reads and welds.
//!
//! ```
//! let mesh = dhx_mesh::primitives::box_mesh([1.0, 2.0, 3.0]);
//! let part = dhx_mesh::Part { name: "block".into(), meshes: vec![mesh] };
//! assert!((part.size() - 14f64.sqrt()).abs() < 1e-12);
//! ```

mod assembly;
mod attribute_numbers;
mod collada;
mod error;
mod gltf_buffers;
mod gltf_read;
mod limits;
mod line_index;
mod mesh;
mod part_file;
pub mod primitives;
mod xml_depth;

pub use assembly::{Assembly, JointSpec, Manifest, ManifestJoint, load_folder, load_gltf_assembly};
pub use attribute_numbers::{attribute_numbers, attribute_numbers_into};
pub use error::MeshError;
pub use gltf_buffers::decode_data_uri;
pub use gltf_read::{FRAMES_NODE, is_frames_node, load_gltf, parse_gltf};
pub use limits::{Limits, limits, set_limits};
pub use line_index::LineIndex;
pub use mesh::{Mesh, Part, WeldedMesh};
pub use part_file::load_part;
pub use xml_depth::{MAX_XML_DEPTH, xml_depth};
