//! The only module that touches `urdf-rs`: URDF text ⇄ [`UrdfModel`].

use crate::UrdfError;
use crate::model::{Mimic, UrdfJoint, UrdfJointKind, UrdfModel, UrdfVisual, VisualGeometry};
use crate::note::UrdfNote;
use dhx_extract::Pose;
use nalgebra::{Rotation3, Translation3, Vector3};
use std::collections::HashMap;

/// Reads a URDF document. `file` names it in messages (and `.xacro` files are refused).
///
/// # Errors
/// [`UrdfError::Xacro`] for xacro files, [`UrdfError::Parse`] for XML that is not URDF, and
/// the validation errors of [`UrdfModel::new`].
pub fn read_urdf(text: &str, file: &str) -> Result<UrdfModel, UrdfError> {
    // A xacro file is refused by name, or when what the kinematics needs is unexpanded:
    // expanded files often keep the namespace and stray macros (e.g. in transmissions).
    let xacro = || UrdfError::Xacro {
        file: file.to_string(),
    };
    if file.ends_with(".xacro") {
        return Err(xacro());
    }
    // every XML reader recurses once per level: a file nested deeper than any robot would
    // overflow the stack
    let depth = dhx_mesh::xml_depth(text);
    if depth > dhx_mesh::MAX_XML_DEPTH {
        return Err(UrdfError::Parse {
            message: format!(
                "its elements nest {depth} deep, more than a robot description has ({})",
                dhx_mesh::MAX_XML_DEPTH
            ),
        });
    }
    let unexpanded = |s: &str| s.contains("${") || s.contains("$(");
    let (declared, mut notes) = declare_prefixes(text);
    let text = declared.as_str();
    if let Ok(doc) = roxmltree::Document::parse(text) {
        let root = doc.root_element();
        if let Some(what) = other_format(root.tag_name().name()) {
            return Err(UrdfError::OtherFormat {
                what,
                root: root.tag_name().name().to_string(),
            });
        }
        // includes and macro definitions are gone from an expanded file; a file that still
        // has them (elements, not a comment that mentions them) reads as a robot of one
        // link, which is no robot of it
        let is_xacro = |n: &roxmltree::Node| {
            n.tag_name()
                .namespace()
                .is_some_and(|ns| ns.contains("xacro"))
                && matches!(n.tag_name().name(), "include" | "macro")
        };
        if doc.descendants().any(|n| n.is_element() && is_xacro(&n)) {
            return Err(xacro());
        }
    }
    let mut dropped = None;
    let robot = match urdf_rs::read_from_string(text) {
        Ok(r) => r,
        // what the shapes do not need (a <texture/> without a file, a colour of five
        // numbers) should not cost the robot its geometry, nor geometry the kinematics: retry
        // without textures, then without materials, then without visuals and collisions
        Err(first) => match without_textures(text)
            .map(|t| urdf_rs::read_from_string(&t))
            .filter(Result::is_ok)
            .or_else(|| {
                let r = without_materials(text)
                    .map(|t| urdf_rs::read_from_string(&t))
                    .filter(Result::is_ok);
                if r.is_some() {
                    notes.push(UrdfNote::MaterialsIgnored {
                        bad_colour: bad_colour(text),
                        why: first.to_string(),
                    });
                }
                r
            })
            .or_else(|| {
                dropped = Some(format!("urdf-rs cannot read its geometry: {first}"));
                without_geometry(text).map(|t| urdf_rs::read_from_string(&t))
            }) {
            Some(Ok(r)) => r,
            _ if text.contains("<xacro:") || unexpanded(text) => return Err(xacro()),
            _ => {
                return Err(UrdfError::Parse {
                    message: first.to_string(),
                });
            }
        },
    };
    let names = robot.links.iter().map(|l| &l.name).chain(
        robot
            .joints
            .iter()
            .flat_map(|j| [&j.name, &j.parent.link, &j.child.link]),
    );
    if names.into_iter().any(|n| unexpanded(n)) {
        return Err(xacro());
    }
    let joint_lines = element_lines(text, "joint");
    let link_lines = element_lines(text, "link");
    let joints = robot
        .joints
        .iter()
        .map(|j| {
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => UrdfJointKind::Revolute,
                urdf_rs::JointType::Continuous => UrdfJointKind::Continuous,
                urdf_rs::JointType::Prismatic => UrdfJointKind::Prismatic,
                urdf_rs::JointType::Fixed => UrdfJointKind::Fixed,
                urdf_rs::JointType::Floating => UrdfJointKind::Floating,
                urdf_rs::JointType::Planar => UrdfJointKind::Planar,
                urdf_rs::JointType::Spherical => UrdfJointKind::Spherical,
            };
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            let limits = (matches!(kind, UrdfJointKind::Revolute | UrdfJointKind::Prismatic)
                && lo.is_finite()
                && hi.is_finite()
                && lo < hi)
                .then_some((lo, hi));
            UrdfJoint {
                name: j.name.clone(),
                kind,
                parent: j.parent.link.clone(),
                child: j.child.link.clone(),
                xyz: j.origin.xyz.0,
                rpy: j.origin.rpy.0,
                axis: j.axis.xyz.0,
                limits,
                mimic: j.mimic.as_ref().map(|m| Mimic {
                    joint: m.joint.clone(),
                    multiplier: m.multiplier.unwrap_or(1.0),
                    offset: m.offset.unwrap_or(0.0),
                }),
                line: joint_lines.get(&j.name).copied(),
            }
        })
        .collect();
    let links = robot.links.iter().map(|l| l.name.clone()).collect();
    let visuals = robot
        .links
        .iter()
        .flat_map(|l| l.visual.iter().map(move |v| (l, v)))
        .map(|(l, v)| UrdfVisual {
            link: l.name.clone(),
            name: v.name.clone(),
            origin: Pose::from_parts(
                Translation3::from(Vector3::from(v.origin.xyz.0)),
                Rotation3::from_euler_angles(v.origin.rpy[0], v.origin.rpy[1], v.origin.rpy[2]),
            ),
            geometry: match &v.geometry {
                urdf_rs::Geometry::Box { size } => VisualGeometry::Box { size: size.0 },
                urdf_rs::Geometry::Cylinder { radius, length } => VisualGeometry::Cylinder {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Capsule { radius, length } => VisualGeometry::Capsule {
                    radius: *radius,
                    length: *length,
                },
                urdf_rs::Geometry::Sphere { radius } => VisualGeometry::Sphere { radius: *radius },
                urdf_rs::Geometry::Mesh { filename, scale } => VisualGeometry::Mesh {
                    filename: filename.clone(),
                    scale: scale.map_or([1.0; 3], |s| s.0),
                },
            },
        })
        .collect();
    Ok(UrdfModel::new(robot.name, links, joints, &link_lines)?
        .with_visuals(visuals, dropped)
        .with_notes(notes))
}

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

/// `text` without its `<visual>`, `<collision>` and robot-level `<material>` elements (found
/// by an XML parser, cut out by byte range), or `None` if it is not well-formed XML.
fn without_geometry(text: &str) -> Option<String> {
    without(text, |n| {
        matches!(n.tag_name().name(), "visual" | "collision")
            || (n.tag_name().name() == "material"
                && n.parent().is_some_and(|p| p.tag_name().name() == "robot"))
    })
}

/// `text` without its `<material>` elements (a link's colour, the robot's palette): nothing
/// the shapes or the kinematics need.
fn without_materials(text: &str) -> Option<String> {
    without(text, |n| n.tag_name().name() == "material")
}

/// Where the first `<color rgba>` that is not four numbers is: `"line N: <color rgba=…> … "`.
fn bad_colour(text: &str) -> Option<(usize, String)> {
    let doc = roxmltree::Document::parse(text).ok()?;
    let n = doc.descendants().find(|n| {
        n.tag_name().name() == "color"
            && n.attribute("rgba").is_some_and(|v| {
                let parts: Vec<&str> = v.split_whitespace().collect();
                parts.len() != 4 || parts.iter().any(|p| p.parse::<f64>().is_err())
            })
    })?;
    let pos = doc.text_pos_at(n.range().start);
    Some((
        pos.row as usize,
        n.attribute("rgba").unwrap_or_default().to_string(),
    ))
}

/// Most undeclared prefixes declared before giving up.
const MAX_PREFIXES: usize = 16;

/// `text` with every namespace prefix it uses but does not declare (`drake:acceleration`
/// in Drake's URDFs) declared on its root element, and a note for each, naming the prefix
/// and the line it is first used on. URDF readers that resolve namespaces refuse such files;
/// the prefix means nothing to URDF. Text that is not well-formed otherwise is left as it is,
/// for the reader to report.
fn declare_prefixes(text: &str) -> (String, Vec<UrdfNote>) {
    let mut out = text.to_string();
    let mut notes = Vec::new();
    for _ in 0..MAX_PREFIXES {
        let Err(roxmltree::Error::UnknownNamespace(prefix, pos)) = roxmltree::Document::parse(&out)
        else {
            break;
        };
        // after the root element's name: `<robot` plus a space
        let Some(root) = root_tag_end(&out) else {
            break;
        };
        out.insert_str(
            root,
            &format!(" xmlns:{prefix}=\"urn:dhx:undeclared:{prefix}\""),
        );
        notes.push(UrdfNote::UndeclaredPrefix {
            prefix: prefix.to_string(),
            line: pos.row,
        });
    }
    (out, notes)
}

/// What a robot description that is not URDF is, by its root element.
fn other_format(root: &str) -> Option<&'static str> {
    match root {
        "mujoco" => Some("a MuJoCo (MJCF) model"),
        "sdf" => Some("an SDFormat (Gazebo) model"),
        "COLLADA" => Some("a COLLADA mesh"),
        _ => None,
    }
}

/// The byte offset just after the root element's name.
fn root_tag_end(text: &str) -> Option<usize> {
    let mut at = 0;
    loop {
        let start = at + text[at..].find('<')?;
        let rest = &text[start + 1..];
        // skip the declaration, comments, doctypes and processing instructions
        if rest.starts_with('?') || rest.starts_with('!') {
            at = start + 1;
            continue;
        }
        let name = rest
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .unwrap_or(rest.len());
        return Some(start + 1 + name);
    }
}

/// `text` without its `<texture>` elements: what urdf-rs refuses most often in geometry
/// (a texture without a file), and nothing the shapes need.
fn without_textures(text: &str) -> Option<String> {
    without(text, |n| n.tag_name().name() == "texture")
}

/// `text` without the elements `cut` picks.
fn without(text: &str, cut: impl Fn(&roxmltree::Node) -> bool) -> Option<String> {
    let doc = roxmltree::Document::parse(text).ok()?;
    let mut cuts: Vec<std::ops::Range<usize>> = doc
        .descendants()
        .filter(|n| n.is_element() && cut(n))
        .map(|n| n.range())
        .collect();
    cuts.sort_by_key(|r| r.start);
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for r in cuts {
        if r.start < at {
            continue;
        }
        out.push_str(&text[at..r.start]);
        at = r.end;
    }
    out.push_str(&text[at..]);
    Some(out)
}

/// The 1-based line of each `<tag name="…">` element in `text`.
fn element_lines(text: &str, tag: &str) -> HashMap<String, usize> {
    let open = format!("<{tag}");
    let mut out = HashMap::new();
    let mut from = 0;
    while let Some(pos) = text[from..].find(&open) {
        let start = from + pos;
        from = start + open.len();
        let rest = &text[from..];
        if !rest.starts_with(|c: char| c.is_whitespace()) {
            continue;
        }
        let end = rest.find('>').unwrap_or(rest.len());
        let head = &rest[..end];
        if let Some(n) = head.find("name=") {
            let value = &head[n + 5..];
            if let Some(q) = value.chars().next().filter(|c| *c == '"' || *c == '\'')
                && let Some(close) = value[1..].find(q)
            {
                let line = text[..start].matches('\n').count() + 1;
                out.entry(value[1..1 + close].to_string()).or_insert(line);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undeclared_prefixes_are_declared_and_named() {
        let text = "<?xml version=\"1.0\"?>\n<!-- a -->\n<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\n<limit drake:acceleration=\"1\"/></joint>\n<link name=\"b\"/>\n</robot>";
        let (out, notes) = declare_prefixes(text);
        assert!(roxmltree::Document::parse(&out).is_ok(), "{out}");
        assert_eq!(notes.len(), 1);
        assert_eq!(
            notes[0],
            UrdfNote::UndeclaredPrefix {
                prefix: "drake".into(),
                line: 6
            }
        );
        let text = notes[0].to_string();
        assert!(
            text.contains("\"drake:\"") && text.starts_with("line 6"),
            "{text}"
        );
        // declared prefixes and plain files are left alone
        let plain = "<robot name=\"r\"><link name=\"a\"/></robot>";
        assert_eq!(declare_prefixes(plain), (plain.to_string(), vec![]));
    }

    #[test]
    fn element_lines_are_found() {
        let text =
            "<robot>\n<link name=\"a\"/>\n  <joint type=\"fixed\" name='j'>\n</joint></robot>";
        assert_eq!(element_lines(text, "joint").get("j"), Some(&3));
        assert_eq!(element_lines(text, "link").get("a"), Some(&2));
    }
}
