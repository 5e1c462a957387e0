//! MuJoCo models (MJCF) for dhx: a `<mujoco>` file read into the same robot-description
//! model as a URDF ([`dhx_urdf::UrdfModel`]), so that chain selection, extraction, the
//! verification against the model's own kinematics, `dhx check` and `--gltf-out` work on it
//! unchanged.
//!
//! What is read: the `<worldbody>` tree with each body's `pos` and orientation (`quat`,
//! `euler` in the compiler's `eulerseq`, `axisangle`, `xyaxes`, `zaxis`), `<frame>`s,
//! `hinge` and `slide` joints with `pos`, `axis`, `range` (and `limited`, `autolimits`) and
//! `ref`; `ball` and `free` joints (errors when a chain crosses them, as in a URDF);
//! `<default>` classes through `class` and `childclass`; `<include>`s inside the model's
//! folder; `compiler angle` (degrees unless it says radians); geoms and mesh assets (with
//! `meshdir` and `scale`) as the visuals. Base and tip are body names; the world body is
//! `world`.
//!
//! ```
//! let xml = r#"<mujoco model="arm"><compiler angle="radian"/>
//!   <worldbody><body name="link1" pos="0 0 0.3">
//!     <joint name="j1" axis="0 0 1" range="-2 2"/>
//!     <body name="link2" pos="0.5 0 0" euler="1.5707963267948966 0 0">
//!       <joint name="j2" axis="0 0 1"/>
//!       <body name="tip" pos="0.4 0 0"/>
//!     </body></body></worldbody></mujoco>"#;
//! let model = dhx_mjcf::read_mjcf(xml, std::path::Path::new("arm.xml")).unwrap();
//! let chain = dhx_urdf::select_chain(&model, None, None).unwrap();
//! assert_eq!((chain.base.as_str(), chain.tip.as_str()), ("world", "tip"));
//! let tip = chain.fk(&[0.0, 0.0]).translation.vector;
//! assert!((tip - nalgebra::Vector3::new(0.9, 0.0, 0.3)).norm() < 1e-15);
//! ```

mod defaults;
mod error;
mod orientation;
mod read;
mod to_model;

pub use error::MjcfError;

use std::path::Path;

/// Reads the MJCF model `text` of the file at `path` (whose folder holds the files it
/// includes and its meshes).
///
/// # Errors
/// [`MjcfError`]: XML that is not well-formed, an element without what MJCF requires of it
/// (naming file, line and element), an include outside the model's folder or in a cycle,
/// and the robot-description checks (two bodies or joints of one name).
pub fn read_mjcf(text: &str, path: &Path) -> Result<dhx_urdf::UrdfModel, MjcfError> {
    let tree = read::read_tree(text, path)?;
    Ok(to_model::to_model(tree)?)
}

/// Whether `text` is an MJCF model: its root element is `<mujoco>`.
///
/// ```
/// assert!(dhx_mjcf::is_mjcf("<?xml version='1.0'?>\n<!-- x --><mujoco model='a'/>"));
/// assert!(!dhx_mjcf::is_mjcf("<robot name='mujoco'/>"));
/// assert!(dhx_mjcf::is_mjcf("<!DOCTYPE mujoco [<!ELEMENT mujoco ANY>]>\n<mujoco/>"));
/// ```
pub fn is_mjcf(text: &str) -> bool {
    let mut rest = text.trim_start_matches('\u{feff}');
    loop {
        rest = rest.trim_start();
        if let Some(r) = rest.strip_prefix("<?") {
            rest = r.split_once("?>").map_or("", |(_, r)| r);
        } else if let Some(r) = rest.strip_prefix("<!--") {
            rest = r.split_once("-->").map_or("", |(_, r)| r);
        } else if let Some(r) = rest.strip_prefix("<!") {
            // a DOCTYPE with an internal subset ends at `]>`, not at the first `>`
            let subset = r.find('[').filter(|&b| r.find('>').is_none_or(|g| b < g));
            rest = match subset {
                Some(b) => r[b..].split_once("]>").map_or("", |(_, r)| r),
                None => r.split_once('>').map_or("", |(_, r)| r),
            };
        } else {
            return rest.strip_prefix("<mujoco").is_some_and(|r| {
                r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/')
            });
        }
    }
}
