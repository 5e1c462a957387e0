//! [`UrdfModel`] → URDF text, through urdf-rs's types and writer (the types other Rust
//! robotics crates share).

use crate::UrdfError;
use crate::model::{UrdfJointKind, UrdfModel};

/// Writes a model as URDF text (links carry no geometry or inertia).
///
/// # Errors
/// [`UrdfError::Write`] if the XML writer fails.
pub fn write_urdf(model: &UrdfModel) -> Result<String, UrdfError> {
    let links = model
        .links()
        .iter()
        .map(|name| urdf_rs::Link {
            name: name.clone(),
            inertial: urdf_rs::Inertial::default(),
            visual: Vec::new(),
            collision: Vec::new(),
        })
        .collect();
    let joints = model
        .joints()
        .iter()
        .map(|j| urdf_rs::Joint {
            name: j.name.clone(),
            joint_type: match j.kind {
                UrdfJointKind::Revolute => urdf_rs::JointType::Revolute,
                UrdfJointKind::Continuous => urdf_rs::JointType::Continuous,
                UrdfJointKind::Prismatic => urdf_rs::JointType::Prismatic,
                UrdfJointKind::Fixed => urdf_rs::JointType::Fixed,
                UrdfJointKind::Floating => urdf_rs::JointType::Floating,
                UrdfJointKind::Planar => urdf_rs::JointType::Planar,
                UrdfJointKind::Spherical => urdf_rs::JointType::Spherical,
            },
            origin: urdf_rs::Pose {
                xyz: urdf_rs::Vec3(j.xyz),
                rpy: urdf_rs::Vec3(j.rpy),
            },
            parent: urdf_rs::LinkName {
                link: j.parent.clone(),
            },
            child: urdf_rs::LinkName {
                link: j.child.clone(),
            },
            axis: urdf_rs::Axis {
                xyz: urdf_rs::Vec3(j.axis),
            },
            limit: urdf_rs::JointLimit {
                lower: j.limits.map_or(0.0, |l| l.0),
                upper: j.limits.map_or(0.0, |l| l.1),
                effort: j.drive.map_or(0.0, |d| d.effort),
                velocity: j.drive.map_or(0.0, |d| d.velocity),
                ..urdf_rs::JointLimit::default()
            },
            calibration: None,
            dynamics: None,
            mimic: None,
            safety_controller: None,
        })
        .collect();
    let robot = urdf_rs::Robot {
        name: model.name().to_string(),
        version: None,
        links,
        joints,
        materials: Vec::new(),
    };
    urdf_rs::write_to_string(&robot).map_err(|e| UrdfError::Write {
        message: e.to_string(),
    })
}
