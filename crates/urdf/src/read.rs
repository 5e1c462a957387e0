//! URDF text → [`UrdfModel`], in one pass of one XML parser (roxmltree, which keeps every
//! element's position): each element is read for what dhx uses, and everything wrong with it
//! is an error, or a note for what the kinematics does not need, naming its line.
//!
//! Why not urdf-rs's reader: it goes through serde-xml-rs and an element tree of its own
//! (half the time of a batch of URDFs), knows no line numbers, and refuses a whole robot for
//! a colour of five numbers or a `<texture/>` without a file, which cost a cascade of
//! retries. Materials, transmissions and vendor extensions are not read here, and a collision
//! or inertial that cannot be read is a note (it costs the outputs' geometry or dynamics),
//! so nothing in them can refuse a robot.

use crate::UrdfError;
use crate::model::{
    Mimic, UrdfInertial, UrdfJoint, UrdfJointKind, UrdfModel, UrdfVisual, VisualGeometry,
};
use crate::note::UrdfNote;
use dhx_extract::Pose;
use nalgebra::{Rotation3, Translation3};
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::HashMap;

/// Reads a URDF document. `file` names it in messages.
///
/// # Errors
/// [`UrdfError::Xacro`] for unexpanded xacro, [`UrdfError::OtherFormat`] for MJCF, SDF and
/// COLLADA, [`UrdfError::Parse`] for text that is not well-formed XML,
/// [`UrdfError::Malformed`] for an element without what URDF requires of it (naming its
/// line), and the validation errors of [`UrdfModel::new`].
pub fn read_urdf(text: &str, file: &str) -> Result<UrdfModel, UrdfError> {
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
    match parse(text) {
        Ok(doc) => read_document(&doc, text, file, Vec::new()),
        // a prefix used without a declaration (Drake's `drake:acceleration`) means nothing
        // to URDF: declare it, say so, and read the file
        Err(roxmltree::Error::UnknownNamespace(..)) => {
            let (declared, notes) = declare_prefixes(text);
            let doc = parse(&declared).map_err(|e| parse_error(&e, text, file))?;
            read_document(&doc, &declared, file, notes)
        }
        Err(e) => Err(parse_error(&e, text, file)),
    }
}

fn parse(text: &str) -> Result<Document<'_>, roxmltree::Error> {
    // a DTD is harmless to roxmltree (entity expansion is bounded); some exporters write one
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    Document::parse_with_options(text, options)
}

fn xacro(file: &str) -> UrdfError {
    UrdfError::Xacro {
        file: file.to_string(),
    }
}

fn unexpanded(s: &str) -> bool {
    // every attribute is asked: one pass over its bytes, not a substring search set up twice
    s.as_bytes()
        .windows(2)
        .any(|w| w[0] == b'$' && matches!(w[1], b'{' | b'('))
}

/// Why text is not XML, and where; a xacro file that is not XML either is called xacro.
fn parse_error(e: &roxmltree::Error, text: &str, file: &str) -> UrdfError {
    if text.contains("<xacro:") || unexpanded(text) {
        return xacro(file);
    }
    let message = match e {
        roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => format!(
            "the file ends at line {} inside an element: it is cut short",
            text.lines().count().max(1)
        ),
        _ => e.to_string(),
    };
    UrdfError::Parse { message }
}

/// Line numbers of elements.
struct Lines(dhx_mesh::LineIndex);

impl Lines {
    fn new(text: &str) -> Self {
        Self(dhx_mesh::LineIndex::new(text))
    }

    fn of(&self, node: &Node) -> usize {
        self.0.line_of(node.range().start)
    }
}

/// What reading one document needs at hand.
struct Reader<'a, 'input> {
    lines: Lines,
    file: &'a str,
    /// The root element's namespace: URDF elements are in it, vendor ones (`drake:joint`)
    /// are not.
    ns: Option<&'input str>,
}

impl<'input> Reader<'_, 'input> {
    /// The element children of `node` named `tag`, in URDF's namespace.
    fn children<'n>(
        &self,
        node: Node<'n, 'input>,
        tag: &'static str,
    ) -> impl Iterator<Item = Node<'n, 'input>> + use<'n, 'input, '_> {
        node.children().filter(move |n| {
            n.is_element() && n.tag_name().name() == tag && n.tag_name().namespace() == self.ns
        })
    }

    fn child<'n>(&self, node: Node<'n, 'input>, tag: &'static str) -> Option<Node<'n, 'input>> {
        self.children(node, tag).next()
    }

    fn malformed(&self, node: &Node, owner: &str, why: String) -> UrdfError {
        UrdfError::Malformed {
            line: self.lines.of(node),
            element: if owner.is_empty() {
                format!("<{}>", node.tag_name().name())
            } else {
                format!("<{}> of {owner}", node.tag_name().name())
            },
            why,
        }
    }

    /// An attribute's value; unexpanded xacro is the file's fault, not the element's.
    fn attribute<'n>(
        &self,
        node: &Node<'n, 'input>,
        name: &str,
    ) -> Result<Option<&'n str>, UrdfError> {
        match node.attribute(name) {
            Some(v) if unexpanded(v) => Err(xacro(self.file)),
            v => Ok(v),
        }
    }

    fn required<'n>(
        &self,
        node: &Node<'n, 'input>,
        name: &str,
        owner: &str,
    ) -> Result<&'n str, UrdfError> {
        self.attribute(node, name)?
            .ok_or_else(|| self.malformed(node, owner, format!("has no `{name}` attribute")))
    }

    /// `N` numbers in attribute `name` (or `default` without it); each must be finite.
    fn numbers<const N: usize>(
        &self,
        node: &Node<'_, 'input>,
        name: &str,
        default: [f64; N],
        owner: &str,
    ) -> Result<[f64; N], UrdfError> {
        let Some(value) = self.attribute(node, name)? else {
            return Ok(default);
        };
        numbers(value).map_err(|why| self.malformed(node, owner, format!("`{name}` {why}")))
    }

    /// An `<origin>` child's `xyz` and `rpy` (zero without it).
    fn origin(&self, node: Node<'_, 'input>, owner: &str) -> Result<[[f64; 3]; 2], UrdfError> {
        let Some(o) = self.child(node, "origin") else {
            return Ok([[0.0; 3]; 2]);
        };
        Ok([
            self.numbers(&o, "xyz", [0.0; 3], owner)?,
            self.numbers(&o, "rpy", [0.0; 3], owner)?,
        ])
    }
}

/// Exactly `N` finite numbers separated by white space.
fn numbers<const N: usize>(value: &str) -> Result<[f64; N], String> {
    let mut out = [0.0; N];
    let count = dhx_mesh::attribute_numbers_into(value, &mut out)?;
    if count != N {
        let what = if count == 1 { "number" } else { "numbers" };
        return Err(format!("is {value:?}: {count} {what} where URDF has {N}"));
    }
    Ok(out)
}

fn read_document(
    doc: &Document,
    text: &str,
    file: &str,
    mut notes: Vec<UrdfNote>,
) -> Result<UrdfModel, UrdfError> {
    let root = doc.root_element();
    let root_name = root.tag_name().name();
    if let Some(what) = other_format(root_name) {
        return Err(UrdfError::OtherFormat {
            what,
            root: root_name.to_string(),
        });
    }
    // includes and macro definitions are gone from an expanded file; a file that still has
    // them (elements, not a comment that mentions them) is no robot of its own
    let is_xacro = |n: &Node| {
        n.is_element()
            && n.tag_name()
                .namespace()
                .is_some_and(|ns| ns.contains("xacro"))
            && matches!(n.tag_name().name(), "include" | "macro")
    };
    if doc.descendants().any(|n| is_xacro(&n)) {
        return Err(xacro(file));
    }
    let r = Reader {
        lines: Lines::new(text),
        file,
        ns: root.tag_name().namespace(),
    };
    if root_name != "robot" {
        return Err(r.malformed(&root, "", "is the root element: a URDF's is <robot>".into()));
    }
    let name = r.attribute(&root, "name")?.unwrap_or_default().to_string();
    let mut links = Vec::new();
    let mut link_lines = HashMap::new();
    let mut visuals = Vec::new();
    let mut visual_notes = Vec::new();
    let mut collisions = Vec::new();
    let mut inertials = Vec::new();
    for link in r.children(root, "link") {
        let link_name = r.required(&link, "name", "")?;
        links.push(link_name.to_string());
        link_lines
            .entry(link_name.to_string())
            .or_insert(r.lines.of(&link));
        for (role, into) in [("visual", &mut visuals), ("collision", &mut collisions)] {
            for v in r.children(link, role) {
                match read_visual(&r, v, link_name) {
                    Ok(Some(visual)) => into.push(visual),
                    Ok(None) => {}
                    Err(UrdfError::Malformed { line, element, why }) => {
                        visual_notes.push(UrdfNote::VisualUnreadable {
                            link: link_name.to_string(),
                            line,
                            why: format!("{element} {why}"),
                        });
                    }
                    Err(e) => return Err(e),
                }
            }
        }
        for (k, i) in r.children(link, "inertial").enumerate() {
            let read = if k == 0 {
                read_inertial(&r, i, link_name)
            } else {
                Err(r.malformed(
                    &i,
                    &format!("link {link_name:?}"),
                    "is a second one: a URDF link has at most one".into(),
                ))
            };
            match read {
                Ok(inertial) => inertials.push(inertial),
                Err(UrdfError::Malformed { line, element, why }) => {
                    notes.push(UrdfNote::InertialUnreadable {
                        link: link_name.to_string(),
                        line,
                        why: format!("{element} {why}"),
                    });
                }
                Err(e) => return Err(e),
            }
        }
    }
    let joints = r
        .children(root, "joint")
        .map(|j| read_joint(&r, j, &mut notes))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(UrdfModel::new(name, links, joints, &link_lines)?
        .with_visuals(visuals, visual_notes)
        .with_bodies(collisions, inertials)
        .with_notes(notes))
}

fn read_joint(r: &Reader, j: Node, notes: &mut Vec<UrdfNote>) -> Result<UrdfJoint, UrdfError> {
    let name = r.required(&j, "name", "")?;
    let owner = format!("joint {name:?}");
    let kind = match r.required(&j, "type", &owner)? {
        "revolute" => UrdfJointKind::Revolute,
        "continuous" => UrdfJointKind::Continuous,
        "prismatic" => UrdfJointKind::Prismatic,
        "fixed" => UrdfJointKind::Fixed,
        "floating" => UrdfJointKind::Floating,
        "planar" => UrdfJointKind::Planar,
        "spherical" => UrdfJointKind::Spherical,
        other => {
            return Err(r.malformed(
                &j,
                "",
                format!(
                    "{name:?} has type {other:?}, which URDF does not have (revolute, continuous, prismatic, fixed, floating, planar)"
                ),
            ));
        }
    };
    let link_of = |role: &'static str| -> Result<String, UrdfError> {
        let e = r
            .child(j, role)
            .ok_or_else(|| r.malformed(&j, "", format!("{name:?} has no <{role}> element")))?;
        Ok(r.required(&e, "link", &owner)?.to_string())
    };
    let (parent, child) = (link_of("parent")?, link_of("child")?);
    let [xyz, rpy] = r.origin(j, &owner)?;
    let axis = match r.child(j, "axis") {
        Some(a) => r.numbers(&a, "xyz", [1.0, 0.0, 0.0], &owner)?,
        None => [1.0, 0.0, 0.0],
    };
    let line = r.lines.of(&j);
    let mut limits = None;
    let mut drive = None;
    if let Some(l) = r.child(j, "limit")
        && kind.is_movable()
    {
        // URDF's defaults are 0 and 0: a joint that cannot move, which nobody means; a
        // missing range is no range, a range written but unusable is said
        let bound = |name: &str| -> Result<Option<f64>, UrdfError> {
            match r.attribute(&l, name)? {
                None => Ok(None),
                Some(v) => Ok(Some(v.trim().parse::<f64>().unwrap_or(f64::NAN))),
            }
        };
        // effort and velocity, which URDF requires of revolute and prismatic joints (and a
        // continuous one may give): carried when both are numbers a controller can use
        match (bound("effort")?, bound("velocity")?) {
            (Some(effort), Some(velocity))
                if effort.is_finite()
                    && velocity.is_finite()
                    && effort >= 0.0
                    && velocity >= 0.0 =>
            {
                drive = Some(crate::model::Drive { effort, velocity });
            }
            (None, None) if kind == UrdfJointKind::Continuous => {}
            _ => notes.push(UrdfNote::DriveIgnored {
                joint: name.to_string(),
                line,
                effort: l.attribute("effort").unwrap_or("(none)").to_string(),
                velocity: l.attribute("velocity").unwrap_or("(none)").to_string(),
            }),
        }
        // a continuous joint has no range (urdfdom ignores one written)
        let range = if kind == UrdfJointKind::Continuous {
            (None, None)
        } else {
            (bound("lower")?, bound("upper")?)
        };
        match range {
            (None, None) => {}
            (lo, hi) => {
                let (lo, hi) = (lo.unwrap_or(0.0), hi.unwrap_or(0.0));
                if lo.is_finite() && hi.is_finite() && lo < hi {
                    limits = Some((lo, hi));
                } else {
                    notes.push(UrdfNote::LimitsIgnored {
                        joint: name.to_string(),
                        line,
                        lower: l.attribute("lower").unwrap_or("0").to_string(),
                        upper: l.attribute("upper").unwrap_or("0").to_string(),
                    });
                }
            }
        }
    }
    // damping and friction, read as urdfdom reads them (each defaults to 0); a number that
    // is not one is the element's fault
    let friction = match r.child(j, "dynamics").filter(|_| kind.is_movable()) {
        None => None,
        Some(d) => {
            let [damping] = r.numbers(&d, "damping", [0.0], &owner)?;
            let [friction] = r.numbers(&d, "friction", [0.0], &owner)?;
            Some(crate::model::JointDynamics {
                damping,
                friction,
                armature: 0.0,
            })
        }
    };
    let mimic = match r.child(j, "mimic") {
        None => None,
        Some(m) => Some(Mimic {
            joint: r.required(&m, "joint", &owner)?.to_string(),
            multiplier: r.numbers(&m, "multiplier", [1.0], &owner)?[0],
            offset: r.numbers(&m, "offset", [0.0], &owner)?[0],
        }),
    };
    Ok(UrdfJoint {
        name: name.to_string(),
        kind,
        parent,
        child,
        xyz,
        rpy,
        axis,
        limits,
        drive,
        mimic,
        line: Some(line),
        exact_origin: None,
        friction,
    })
}

/// A link's `<inertial>`: `<mass value>` and all six `<inertia>` numbers are required (as
/// urdfdom requires them), the mass must not be negative.
fn read_inertial(r: &Reader, i: Node, link: &str) -> Result<UrdfInertial, UrdfError> {
    let owner = format!("link {link:?}");
    let [xyz, rpy] = r.origin(i, &owner)?;
    let mass_node = r
        .child(i, "mass")
        .ok_or_else(|| r.malformed(&i, &owner, "has no <mass>".into()))?;
    let [mass] = r.numbers(&mass_node, "value", [f64::NAN], &owner)?;
    if mass.is_nan() {
        return Err(r.malformed(&mass_node, &owner, "has no `value`".into()));
    }
    if mass < 0.0 {
        return Err(r.malformed(
            &mass_node,
            &owner,
            format!("`value` is {mass}: a mass is not negative"),
        ));
    }
    let tensor = r
        .child(i, "inertia")
        .ok_or_else(|| r.malformed(&i, &owner, "has no <inertia>".into()))?;
    let mut inertia = [0.0; 6];
    for (v, name) in inertia
        .iter_mut()
        .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
    {
        [*v] = r.numbers(&tensor, name, [f64::NAN], &owner)?;
        if v.is_nan() {
            return Err(r.malformed(&tensor, &owner, format!("has no `{name}`")));
        }
    }
    Ok(UrdfInertial {
        link: link.to_string(),
        origin: Pose::from_parts(
            Translation3::from(nalgebra::Vector3::from(xyz)),
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ),
        mass,
        inertia,
        line: r.lines.of(&i),
        file: None,
    })
}

/// One `<visual>` or `<collision>`; `None` for one without geometry (URDF requires it, nothing is lost).
fn read_visual(r: &Reader, v: Node, link: &str) -> Result<Option<UrdfVisual>, UrdfError> {
    let owner = format!("a {} of link {link:?}", v.tag_name().name());
    let [xyz, rpy] = r.origin(v, &owner)?;
    let Some(g) = r.child(v, "geometry") else {
        return Ok(None);
    };
    let Some(shape) = g.children().find(Node::is_element) else {
        return Err(r.malformed(&g, &owner, "has no shape in it".into()));
    };
    let one = |name: &str| r.numbers(&shape, name, [f64::NAN], &owner).map(|[v]| v);
    let positive = |name: &str| -> Result<f64, UrdfError> {
        let v = one(name)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(r.malformed(
                &shape,
                &owner,
                if v.is_nan() {
                    format!("has no `{name}`")
                } else {
                    format!("`{name}` is {v}: it must be positive")
                },
            ))
        }
    };
    let geometry = match shape.tag_name().name() {
        "box" => VisualGeometry::Box {
            size: r
                .numbers(&shape, "size", [f64::NAN; 3], &owner)
                .and_then(|s| {
                    if s.iter().all(|v| *v > 0.0) {
                        Ok(s)
                    } else {
                        Err(r.malformed(&shape, &owner, "has no positive `size`".into()))
                    }
                })?,
        },
        "cylinder" => VisualGeometry::Cylinder {
            radius: positive("radius")?,
            length: positive("length")?,
        },
        "capsule" => VisualGeometry::Capsule {
            radius: positive("radius")?,
            length: positive("length")?,
        },
        "sphere" => VisualGeometry::Sphere {
            radius: positive("radius")?,
        },
        "mesh" => VisualGeometry::Mesh {
            filename: r.required(&shape, "filename", &owner)?.to_string(),
            scale: r.numbers(&shape, "scale", [1.0; 3], &owner)?,
        },
        other => {
            return Err(r.malformed(
                &shape,
                &owner,
                format!("<{other}> is not a URDF shape (box, cylinder, capsule, sphere, mesh)"),
            ));
        }
    };
    Ok(Some(UrdfVisual {
        link: link.to_string(),
        name: r.attribute(&v, "name")?.map(str::to_string),
        origin: Pose::from_parts(
            Translation3::from(nalgebra::Vector3::from(xyz)),
            Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        ),
        geometry,
    }))
}

/// Most undeclared prefixes declared before giving up.
const MAX_PREFIXES: usize = 16;

/// `text` with every namespace prefix it uses but does not declare (`drake:acceleration`
/// in Drake's URDFs) declared on its root element, and a note for each, naming the prefix
/// and the line it is first used on. Text that is not well-formed otherwise is left as it is,
/// for the reader to report.
fn declare_prefixes(text: &str) -> (String, Vec<UrdfNote>) {
    let mut out = text.to_string();
    let mut notes = Vec::new();
    for _ in 0..MAX_PREFIXES {
        let Err(roxmltree::Error::UnknownNamespace(prefix, pos)) = parse(&out) else {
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
    fn numbers_are_counted_and_finite() {
        assert_eq!(numbers::<3>(" 1 -2.5e-3\t3 "), Ok([1.0, -2.5e-3, 3.0]));
        assert!(
            numbers::<3>("1 2")
                .unwrap_err()
                .contains("2 numbers where URDF has 3")
        );
        assert!(numbers::<3>("1 2 3 4").is_err());
        assert!(numbers::<3>("1 nan 3").unwrap_err().contains("not finite"));
        assert!(numbers::<1>("1,5").unwrap_err().contains("not a number"));
    }

    #[test]
    fn lines_are_found_by_offset() {
        let text =
            "<robot>\n<link name=\"a\"/>\n  <joint type=\"fixed\" name='j'>\n</joint></robot>";
        let doc = roxmltree::Document::parse(text).unwrap();
        let lines = Lines::new(text);
        let line_of = |tag: &str| {
            let n = doc.descendants().find(|n| n.has_tag_name(tag)).unwrap();
            (lines.of(&n), doc.text_pos_at(n.range().start).row as usize)
        };
        for tag in ["robot", "link", "joint"] {
            let (ours, theirs) = line_of(tag);
            assert_eq!(ours, theirs, "{tag}");
        }
        assert_eq!(line_of("joint").0, 3);
    }
}
