//! [`UrdfModel`] → URDF text, through urdf-rs's types and writer (the types other Rust
//! robotics crates share).

use crate::UrdfError;
use crate::model::{UrdfInertial, UrdfJointKind, UrdfModel, VisualGeometry};
use crate::rpy::xyz_rpy;
use dhx_extract::Pose;
use std::collections::HashMap;

fn pose(p: &Pose) -> urdf_rs::Pose {
    let (xyz, rpy) = xyz_rpy(p);
    urdf_rs::Pose {
        xyz: urdf_rs::Vec3(xyz),
        rpy: urdf_rs::Vec3(rpy),
    }
}

fn geometry(g: &VisualGeometry) -> urdf_rs::Geometry {
    match g {
        VisualGeometry::Box { size } => urdf_rs::Geometry::Box {
            size: urdf_rs::Vec3(*size),
        },
        VisualGeometry::Cylinder { radius, length } => urdf_rs::Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        VisualGeometry::Capsule { radius, length } => urdf_rs::Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        VisualGeometry::Sphere { radius } => urdf_rs::Geometry::Sphere { radius: *radius },
        VisualGeometry::Mesh { filename, scale } => urdf_rs::Geometry::Mesh {
            filename: filename.clone(),
            scale: (*scale != [1.0; 3]).then_some(urdf_rs::Vec3(*scale)),
        },
    }
}

/// Writes a model as URDF text: links with their inertial, visuals and collisions, joints
/// with their limits.
///
/// # Errors
/// [`UrdfError::Write`] if the XML writer fails.
pub fn write_urdf(model: &UrdfModel) -> Result<String, UrdfError> {
    let mut inertials: HashMap<&str, &UrdfInertial> = HashMap::new();
    for i in model.inertials() {
        inertials.entry(i.link.as_str()).or_insert(i);
    }
    let mut visuals: HashMap<&str, Vec<urdf_rs::Visual>> = HashMap::new();
    for v in model.visuals() {
        visuals
            .entry(v.link.as_str())
            .or_default()
            .push(urdf_rs::Visual {
                name: v.name.clone(),
                origin: pose(&v.origin),
                geometry: geometry(&v.geometry),
                material: None,
            });
    }
    let mut collisions: HashMap<&str, Vec<urdf_rs::Collision>> = HashMap::new();
    for c in model.collisions() {
        collisions
            .entry(c.link.as_str())
            .or_default()
            .push(urdf_rs::Collision {
                name: c.name.clone(),
                origin: pose(&c.origin),
                geometry: geometry(&c.geometry),
            });
    }
    let links = model
        .links()
        .iter()
        .map(|name| urdf_rs::Link {
            name: name.clone(),
            inertial: inertials
                .get(name.as_str())
                .map_or_else(urdf_rs::Inertial::default, |i| {
                    let [ixx, ixy, ixz, iyy, iyz, izz] = i.inertia;
                    urdf_rs::Inertial {
                        origin: pose(&i.origin),
                        mass: urdf_rs::Mass { value: i.mass },
                        inertia: urdf_rs::Inertia {
                            ixx,
                            ixy,
                            ixz,
                            iyy,
                            iyz,
                            izz,
                        },
                    }
                }),
            visual: visuals.remove(name.as_str()).unwrap_or_default(),
            collision: collisions.remove(name.as_str()).unwrap_or_default(),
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
            dynamics: j.friction.map(|f| urdf_rs::Dynamics {
                damping: f.damping,
                friction: f.friction,
            }),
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
    let text = urdf_rs::write_to_string(&robot).map_err(|e| UrdfError::Write {
        message: e.to_string(),
    })?;
    // urdf-rs writes an <inertial> for every link; a link without one gets none, as URDF
    // means (massless) and as KDL wants of a root link, not a mass of 0 written out
    Ok(text.replace(NO_INERTIAL, ""))
}

/// What urdf-rs writes for a link whose inertial is the default (every number 0).
const NO_INERTIAL: &str = "    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"0\"/>\n      <inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/>\n    </inertial>\n";
