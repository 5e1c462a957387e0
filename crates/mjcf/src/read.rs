//! MJCF text → a tree of bodies with their joints and geoms, posed in their parent body's
//! frame: `<include>`s followed (inside the model's folder only), `<default>` classes
//! applied (`class`, `childclass`), `<frame>`s folded into what they hold, angles in radians.
//!
//! Two passes over the document: the first reads `<compiler>`, `<default>` and `<asset>`
//! (which may come after the bodies, or in included files), the second the `<worldbody>`.

use crate::MjcfError;
use crate::defaults::{Defaults, MAIN};
use crate::orientation::{Compiler, Written, rotation};
use dhx_extract::Pose;
use dhx_urdf::VisualGeometry;
use nalgebra::{Rotation3, Translation3, Vector3};
use roxmltree::{Document, Node, ParsingOptions};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Includes nested deeper than this are refused (MuJoCo models nest two or three).
const MAX_INCLUDE_DEPTH: usize = 32;

/// Bodies and frames nested deeper than this are refused (the tree walk recurses once per
/// level, across included files too).
const MAX_BODY_DEPTH: usize = 256;

/// A joint's type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointType {
    Hinge,
    Slide,
    Ball,
    Free,
}

/// A `<joint>` (or `<freejoint>`), in its body's frame.
#[derive(Debug, Clone)]
pub(crate) struct Joint {
    pub name: String,
    pub line: usize,
    pub kind: JointType,
    pub pos: Vector3<f64>,
    pub axis: Vector3<f64>,
    /// The range when the joint is limited (radians or metres).
    pub range: Option<(f64, f64)>,
    /// `ref`: the joint position at which the model is written (radians or metres).
    pub reference: f64,
    /// `damping`, `frictionloss`, `armature` (each 0 unless written or defaulted).
    pub dynamics: [f64; 3],
}

/// A `<geom>`, in its body's frame.
#[derive(Debug, Clone)]
pub(crate) struct Geom {
    pub line: usize,
    pub pose: Pose,
    /// What it shows, or why it is not drawn (an ellipsoid, a plane, a height field).
    pub shape: Result<VisualGeometry, String>,
}

/// A body's `<inertial>`, in its body's frame.
#[derive(Debug, Clone)]
pub(crate) struct Inertial {
    pub line: usize,
    /// The centre of mass and the inertia's axes.
    pub pose: Pose,
    pub mass: f64,
    /// `[ixx, ixy, ixz, iyy, iyz, izz]` in the pose's axes.
    pub inertia: [f64; 6],
}

/// A `<body>` (or the world body), posed in its parent's frame.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    pub name: String,
    pub line: usize,
    pub pose: Pose,
    pub joints: Vec<Joint>,
    pub geoms: Vec<Geom>,
    pub children: Vec<Body>,
    pub inertial: Option<Inertial>,
    /// Every `<geom>` of the body, drawn or not: under `inertiafromgeom` they give its mass.
    pub geom_count: usize,
}

/// A whole model: its name and the world body.
#[derive(Debug)]
pub(crate) struct Tree {
    /// Attributes MJCF does not have: `(file, line, element, attribute)`.
    pub unknown: Vec<(String, usize, String, String)>,
    pub name: String,
    pub world: Body,
    /// The compiler's `inertiafromgeom`.
    pub inertiafromgeom: String,
    /// A compiler setting that rewrites masses, if any.
    pub mass_rewrite: Option<String>,
}

/// One file being read: its name in messages and its line index.
struct Src {
    file: String,
    lines: dhx_mesh::LineIndex,
}

impl Src {
    fn line(&self, node: &Node) -> usize {
        self.lines.line_of(node.range().start)
    }
}

/// A mesh asset: its file (relative to the mesh folder) and scale.
struct MeshAsset {
    file: String,
    scale: [f64; 3],
}

/// How deep the walk is (bodies and frames), and whether it is in the world body.
#[derive(Clone, Copy)]
struct Level {
    depth: usize,
    world: bool,
}

struct Reader {
    /// The model's folder, canonical: includes are read inside it only.
    dir: PathBuf,
    compiler: Compiler,
    defaults: Defaults,
    meshes: HashMap<String, MeshAsset>,
    /// The includes being read, outermost first (cycles are refused).
    stack: Vec<PathBuf>,
    /// Every file included in this pass: MuJoCo refuses a file included twice, which also
    /// keeps a file including another ten times, ten deep, from being read 10^10 times.
    included: std::collections::HashSet<PathBuf>,
    /// Attributes MJCF does not have, each named: `(file, line, element, attribute)`.
    unknown: Vec<(String, usize, String, String)>,
}

/// Reads the MJCF `text` of the file at `path` (its folder holds what it includes).
pub(crate) fn read_tree(text: &str, path: &Path) -> Result<Tree, MjcfError> {
    let file = path.display().to_string();
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    let dir = dir.unwrap_or(Path::new("."));
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    let mut r = Reader {
        dir,
        compiler: Compiler::default(),
        defaults: Defaults::default(),
        meshes: HashMap::new(),
        stack: Vec::new(),
        included: std::collections::HashSet::new(),
        unknown: Vec::new(),
    };
    r.defaults.declare(MAIN, None);
    let doc = parse(text, &file)?;
    let src = Src {
        file,
        lines: dhx_mesh::LineIndex::new(text),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "mujoco" {
        return Err(malformed(
            &src,
            &root,
            "is the root element: an MJCF model's is <mujoco>".into(),
        ));
    }
    r.each_child(root, &src, &mut |r, n, src| r.scan(n, src))?;
    r.included.clear();
    let mut world = Body {
        name: "world".into(),
        line: src.line(&root),
        pose: Pose::identity(),
        joints: Vec::new(),
        geoms: Vec::new(),
        children: Vec::new(),
        inertial: None,
        geom_count: 0,
    };
    r.each_child(root, &src, &mut |r, n, src| {
        if n.tag_name().name() == "worldbody" {
            if n.attribute("childclass").is_some() {
                return Err(malformed(
                    src,
                    &n,
                    "has a childclass: MJCF's <worldbody> takes none".into(),
                ));
            }
            r.read_children(
                n,
                src,
                MAIN,
                &Pose::identity(),
                &mut world,
                Level {
                    depth: 0,
                    world: true,
                },
            )?;
        }
        Ok(())
    })?;
    if world.children.is_empty() {
        return Err(malformed(
            &src,
            &root,
            "has no <body> in its <worldbody>: a model without bodies has no joints to extract"
                .into(),
        ));
    }
    Ok(Tree {
        unknown: r.unknown,
        name: root.attribute("model").unwrap_or("").to_string(),
        world,
        inertiafromgeom: r.compiler.inertiafromgeom.clone(),
        mass_rewrite: r.compiler.mass_rewrite.clone(),
    })
}

fn parse<'t>(text: &'t str, file: &str) -> Result<Document<'t>, MjcfError> {
    let depth = dhx_mesh::xml_depth(text);
    if depth > dhx_mesh::MAX_XML_DEPTH {
        return Err(MjcfError::Parse {
            file: file.to_string(),
            message: format!(
                "its elements nest {depth} deep, more than a model has ({})",
                dhx_mesh::MAX_XML_DEPTH
            ),
        });
    }
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    Document::parse_with_options(text, options).map_err(|e| MjcfError::Parse {
        file: file.to_string(),
        message: match e {
            roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
                format!(
                    "the file ends at line {} inside an element: it is cut short",
                    text.lines().count().max(1)
                )
            }
            e => e.to_string(),
        },
    })
}

fn malformed(src: &Src, node: &Node, why: String) -> MjcfError {
    let tag = node.tag_name().name();
    MjcfError::Malformed {
        file: src.file.clone(),
        line: src.line(node),
        element: match node.attribute("name") {
            Some(name) => format!("<{tag} name={name:?}>"),
            None => format!("<{tag}>"),
        },
        why,
    }
}

/// Exactly `n` finite numbers (or, with `up_to`, between 1 and `n`).
fn numbers(value: &str, n: usize, up_to: bool) -> Result<Vec<f64>, String> {
    let out = dhx_mesh::attribute_numbers(value)?;
    let fits = if up_to {
        (1..=n).contains(&out.len())
    } else {
        out.len() == n
    };
    if !fits {
        let want = if up_to {
            format!("1 to {n}")
        } else {
            n.to_string()
        };
        return Err(format!(
            "is {value:?}: {} numbers where MJCF has {want}",
            out.len()
        ));
    }
    Ok(out)
}

/// The synthesized name of an unnamed element: its kind and where it is.
fn unnamed(src: &Src, node: &Node, kind: &str) -> String {
    let (line, column) = src.lines.position(node.range().start);
    format!("{kind} at {}:{line}:{column}", src.file)
}

/// The attributes MJCF gives the elements dhx reads: any other is a typo MuJoCo refuses,
/// and dhx names (it would otherwise read a default where the user meant a value).
fn known_attributes(tag: &str) -> &'static [&'static str] {
    match tag {
        "body" => &[
            "name",
            "childclass",
            "pos",
            "quat",
            "axisangle",
            "xyaxes",
            "zaxis",
            "euler",
            "mocap",
            "gravcomp",
            "user",
        ],
        "inertial" => &[
            "pos",
            "quat",
            "axisangle",
            "xyaxes",
            "zaxis",
            "euler",
            "mass",
            "diaginertia",
            "fullinertia",
        ],
        "frame" => &[
            "name",
            "childclass",
            "pos",
            "quat",
            "axisangle",
            "xyaxes",
            "zaxis",
            "euler",
        ],
        "joint" => &[
            "name",
            "class",
            "type",
            "group",
            "pos",
            "axis",
            "springdamper",
            "limited",
            "actuatorfrclimited",
            "solreflimit",
            "solimplimit",
            "solreffriction",
            "solimpfriction",
            "stiffness",
            "range",
            "actuatorfrcrange",
            "actuatorgravcomp",
            "margin",
            "ref",
            "springref",
            "armature",
            "damping",
            "frictionloss",
            "user",
        ],
        "freejoint" => &["name", "group", "align"],
        "geom" => &[
            "name",
            "class",
            "type",
            "contype",
            "conaffinity",
            "condim",
            "group",
            "priority",
            "size",
            "material",
            "friction",
            "mass",
            "density",
            "shellinertia",
            "solmix",
            "solref",
            "solimp",
            "margin",
            "gap",
            "fromto",
            "pos",
            "quat",
            "axisangle",
            "xyaxes",
            "zaxis",
            "euler",
            "hfield",
            "mesh",
            "fitscale",
            "rgba",
            "fluidshape",
            "fluidcoef",
            "user",
        ],
        _ => &[],
    }
}

/// The elements a `<body>`, `<frame>` or `<worldbody>` may hold.
const BODY_CHILDREN: &[&str] = &[
    "body",
    "joint",
    "freejoint",
    "geom",
    "site",
    "camera",
    "light",
    "frame",
    "inertial",
    "replicate",
    "attach",
    "composite",
    "flexcomp",
    "plugin",
];

impl Reader {
    /// Calls `f` on every element child of `node`, with `<include>`s replaced by the
    /// children of the root of the file they name.
    fn each_child(
        &mut self,
        node: Node,
        src: &Src,
        f: &mut dyn FnMut(&mut Self, Node, &Src) -> Result<(), MjcfError>,
    ) -> Result<(), MjcfError> {
        for child in node.children().filter(Node::is_element) {
            if child.tag_name().name() != "include" {
                f(self, child, src)?;
                continue;
            }
            let (path, text) = self.include(&child, src)?;
            let inc = Src {
                file: path.display().to_string(),
                lines: dhx_mesh::LineIndex::new(&text),
            };
            let doc = parse(&text, &inc.file)?;
            let inc_root = doc.root_element();
            if inc_root.tag_name().name() != "mujoco" {
                return Err(malformed(
                    &inc,
                    &inc_root,
                    "is the root element of an included file: MJCF's is <mujoco>".into(),
                ));
            }
            self.included.insert(path.clone());
            self.stack.push(path);
            let done = self.each_child(doc.root_element(), &inc, f);
            self.stack.pop();
            done?;
        }
        Ok(())
    }

    /// The file an `<include>` names, read: inside the model's folder, a regular file, not
    /// one being read already.
    fn include(&self, node: &Node, src: &Src) -> Result<(PathBuf, String), MjcfError> {
        let target = node.attribute("file").unwrap_or_default();
        let fail = |why: String| MjcfError::Include {
            file: src.file.clone(),
            line: src.line(node),
            target: target.to_string(),
            why,
        };
        if target.is_empty() {
            return Err(fail("has no file".into()));
        }
        if Path::new(target).is_absolute() {
            return Err(fail(
                "is an absolute path: includes are read only inside the model's folder".into(),
            ));
        }
        let joined = self.dir.join(target);
        let path = std::fs::canonicalize(&joined)
            .map_err(|e| fail(format!("cannot be read ({}: {e})", joined.display())))?;
        if !path.starts_with(&self.dir) {
            return Err(fail(format!(
                "is outside the model's folder {} (includes are read only inside it)",
                self.dir.display()
            )));
        }
        if !path.is_file() {
            return Err(fail("is not a regular file".into()));
        }
        if let Some(at) = self.stack.iter().position(|p| *p == path) {
            let cycle: Vec<String> = self.stack[at..]
                .iter()
                .chain([&path])
                .map(|p| p.display().to_string())
                .collect();
            return Err(fail(format!(
                "includes a file being included (a cycle: {})",
                cycle.join(" -> ")
            )));
        }
        if self.included.contains(&path) {
            return Err(fail(
                "is included a second time (MuJoCo refuses a file included twice)".into(),
            ));
        }
        if self.stack.len() >= MAX_INCLUDE_DEPTH {
            return Err(fail(format!(
                "nests includes more than {MAX_INCLUDE_DEPTH} deep"
            )));
        }
        let text = dhx_read::read_text(&path).map_err(|e| fail(format!("cannot be read: {e}")))?;
        Ok((path, text))
    }

    /// The first pass: compiler settings, default classes, mesh assets.
    fn scan(&mut self, node: Node, src: &Src) -> Result<(), MjcfError> {
        match node.tag_name().name() {
            "compiler" => {
                if let Some(a) = node.attribute("angle") {
                    self.compiler.degrees = match a {
                        "degree" => true,
                        "radian" => false,
                        other => {
                            return Err(malformed(
                                src,
                                &node,
                                format!("has angle={other:?}: MJCF has \"degree\" or \"radian\""),
                            ));
                        }
                    };
                }
                if let Some(seq) = node.attribute("eulerseq") {
                    let b = seq.as_bytes();
                    if b.len() != 3 || !b.iter().all(|c| b"xyzXYZ".contains(c)) {
                        return Err(malformed(
                            src,
                            &node,
                            format!("has eulerseq={seq:?}: three of x, y, z, X, Y, Z"),
                        ));
                    }
                    self.compiler.eulerseq = [b[0], b[1], b[2]];
                }
                if let Some(d) = node.attribute("meshdir").or(node.attribute("assetdir")) {
                    self.compiler.meshdir = d.to_string();
                }
                if let Some(a) = node.attribute("autolimits") {
                    self.compiler.autolimits = a == "true";
                }
                if let Some(a) = node.attribute("inertiafromgeom") {
                    if !matches!(a, "auto" | "true" | "false") {
                        return Err(malformed(
                            src,
                            &node,
                            format!(
                                "has inertiafromgeom={a:?}: MJCF has \"auto\", \"true\" or \"false\""
                            ),
                        ));
                    }
                    self.compiler.inertiafromgeom = a.to_string();
                }
                // settings that rewrite the masses written, unless at what leaves them alone
                for (name, inert) in [
                    ("settotalmass", -1.0),
                    ("boundmass", 0.0),
                    ("boundinertia", 0.0),
                ] {
                    if let Some(v) = node.attribute(name)
                        && v.trim().parse::<f64>().ok() != Some(inert)
                        && !(name == "settotalmass"
                            && v.trim().parse::<f64>().is_ok_and(|m| m <= 0.0))
                    {
                        self.compiler.mass_rewrite = Some(format!("{name}=\"{v}\""));
                    }
                }
                if node.attribute("balanceinertia") == Some("true") {
                    self.compiler.mass_rewrite = Some("balanceinertia=\"true\"".into());
                }
            }
            "default" => {
                let class = node.attribute("class").unwrap_or(MAIN);
                if class != MAIN {
                    return Err(malformed(
                        src,
                        &node,
                        format!(
                            "at the top has class {class:?}: the top default class is \"main\"; nest <default class={class:?}> inside it"
                        ),
                    ));
                }
                self.defaults.declare(class, None);
                self.read_default(node, src, class)?;
            }
            "asset" => self.each_child(node, src, &mut |r, n, src| {
                if n.tag_name().name() == "mesh" {
                    r.read_mesh(n, src)?;
                }
                Ok(())
            })?,
            _ => {}
        }
        Ok(())
    }

    fn read_default(&mut self, node: Node, src: &Src, class: &str) -> Result<(), MjcfError> {
        self.each_child(node, src, &mut |r, n, src| {
            if n.tag_name().name() == "default" {
                let Some(inner) = n.attribute("class") else {
                    return Err(malformed(src, &n, "has no class".into()));
                };
                if !r.defaults.declare(inner, Some(class)) {
                    return Err(malformed(
                        src,
                        &n,
                        format!("declares class {inner:?} a second time"),
                    ));
                }
                r.read_default(n, src, inner)
            } else {
                let kind = n.tag_name().name();
                for a in n.attributes() {
                    r.defaults.set(class, kind, a.name(), a.value());
                }
                Ok(())
            }
        })
    }

    fn read_mesh(&mut self, node: Node, src: &Src) -> Result<(), MjcfError> {
        let class = self.class_of(&node, src, MAIN)?;
        let Some(file) = self.value(&node, "mesh", &class, "file") else {
            // a mesh of vertices written inline: nothing to draw from a file
            return Ok(());
        };
        let name = match node.attribute("name") {
            Some(n) => n.to_string(),
            None => Path::new(&file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
        };
        let scale = self.numbers(&node, src, "mesh", &class, "scale", 3)?;
        let scale = scale.map_or([1.0; 3], |s| [s[0], s[1], s[2]]);
        self.meshes.insert(name, MeshAsset { file, scale });
        Ok(())
    }

    /// An attribute of `node` as written, else from its default class.
    fn value(&self, node: &Node, kind: &str, class: &str, name: &str) -> Option<String> {
        node.attribute(name)
            .or_else(|| self.defaults.get(class, kind, name))
            .map(str::to_string)
    }

    /// `n` numbers of an attribute (as written or from its class), if it is there.
    fn numbers(
        &self,
        node: &Node,
        src: &Src,
        kind: &str,
        class: &str,
        name: &str,
        n: usize,
    ) -> Result<Option<Vec<f64>>, MjcfError> {
        self.value(node, kind, class, name)
            .map(|v| {
                numbers(&v, n, false).map_err(|why| malformed(src, node, format!("`{name}` {why}")))
            })
            .transpose()
    }

    /// The class an element's defaults come from: its `class`, else the enclosing
    /// `childclass`, which must exist.
    fn class_of(&self, node: &Node, src: &Src, inherited: &str) -> Result<String, MjcfError> {
        self.class_of_name(node, src, node.attribute("class").unwrap_or(inherited))
    }

    /// An element's `pos` and orientation (one of `quat`, `axisangle`, `euler`, `xyaxes`,
    /// `zaxis`), as written or, for elements with defaults, from `class`.
    fn pose(
        &self,
        node: &Node,
        src: &Src,
        defaults: Option<(&str, &str)>,
    ) -> Result<Pose, MjcfError> {
        let get = |name: &str| match defaults {
            Some((kind, class)) => self.value(node, kind, class, name),
            None => node.attribute(name).map(str::to_string),
        };
        let bad = |why: String| malformed(src, node, why);
        let pos = match get("pos") {
            Some(v) => numbers(&v, 3, false).map_err(|w| bad(format!("`pos` {w}")))?,
            None => vec![0.0; 3],
        };
        let forms = [
            ("quat", 4),
            ("axisangle", 4),
            ("euler", 3),
            ("xyaxes", 6),
            ("zaxis", 3),
        ];
        // an orientation written on the element replaces its class's, whichever form each
        // uses; two on one element (or, without one there, in one class) are an error
        let own = forms
            .iter()
            .any(|&(name, _)| node.attribute(name).is_some());
        let written: Vec<(&str, Vec<f64>)> = forms
            .iter()
            .filter_map(|&(name, n)| {
                let v = if own {
                    node.attribute(name).map(str::to_string)
                } else {
                    get(name)
                };
                v.map(|v| (name, v, n))
            })
            .map(|(name, v, n)| {
                numbers(&v, n, false)
                    .map(|x| (name, x))
                    .map_err(|w| bad(format!("`{name}` {w}")))
            })
            .collect::<Result<_, _>>()?;
        if written.len() > 1 {
            let names: Vec<&str> = written.iter().map(|(n, _)| *n).collect();
            return Err(bad(format!(
                "has {} orientations ({}): MJCF takes one",
                names.len(),
                names.join(", ")
            )));
        }
        let rot = match written.first() {
            None => Rotation3::identity(),
            Some((name, v)) => {
                let w = match *name {
                    "quat" => Written::Quat(v),
                    "axisangle" => Written::AxisAngle(v),
                    "euler" => Written::Euler(v),
                    "xyaxes" => Written::XyAxes(v),
                    _ => Written::ZAxis(v),
                };
                rotation(w, &self.compiler).map_err(bad)?
            }
        };
        Ok(Pose::from_parts(
            Translation3::new(pos[0], pos[1], pos[2]),
            rot,
        ))
    }

    /// The bodies, joints, geoms and frames inside `node` into `body`; `frame` is the pose
    /// of the `<frame>`s around them in `body`'s frame.
    fn read_children(
        &mut self,
        node: Node,
        src: &Src,
        childclass: &str,
        frame: &Pose,
        body: &mut Body,
        level: Level,
    ) -> Result<(), MjcfError> {
        let Level {
            depth,
            world: is_world,
        } = level;
        if depth > MAX_BODY_DEPTH {
            return Err(malformed(
                src,
                &node,
                format!("nests bodies and frames more than {MAX_BODY_DEPTH} deep"),
            ));
        }
        self.each_child(node, src, &mut |r, n, src| {
            let tag = n.tag_name().name();
            if !BODY_CHILDREN.contains(&tag) {
                return Err(malformed(
                    src,
                    &n,
                    format!(
                        "is not an element MJCF's <{}> holds (a typo? MuJoCo refuses it; what is in it would be lost)",
                        node.tag_name().name()
                    ),
                ));
            }
            for a in n.attributes() {
                if !known_attributes(tag).is_empty() && !known_attributes(tag).contains(&a.name()) {
                    r.unknown.push((src.file.clone(), src.line(&n), tag.to_string(), a.name().to_string()));
                }
            }
            match tag {
                "body" => {
                    let class = match n.attribute("childclass") {
                        Some(c) => r.class_of_name(&n, src, c)?,
                        None => childclass.to_string(),
                    };
                    let mut child = Body {
                        name: n
                            .attribute("name")
                            .map_or_else(|| unnamed(src, &n, "body"), str::to_string),
                        line: src.line(&n),
                        pose: frame * r.pose(&n, src, None)?,
                        joints: Vec::new(),
                        geoms: Vec::new(),
                        children: Vec::new(),
                        inertial: None,
                        geom_count: 0,
                    };
                    r.read_children(n, src, &class, &Pose::identity(), &mut child, Level { depth: depth + 1, world: false })?;
                    body.children.push(child);
                }
                "joint" | "freejoint" if is_world => {
                    return Err(malformed(
                        src,
                        &n,
                        "is in <worldbody>: the world cannot move".into(),
                    ));
                }
                "joint" => {
                    let class = r.class_of(&n, src, childclass)?;
                    let joint = r.read_joint(&n, src, &class, frame)?;
                    body.joints.push(joint);
                }
                "freejoint" => body.joints.push(Joint {
                    name: n
                        .attribute("name")
                        .map_or_else(|| unnamed(src, &n, "freejoint"), str::to_string),
                    line: src.line(&n),
                    kind: JointType::Free,
                    pos: Vector3::zeros(),
                    axis: Vector3::z(),
                    range: None,
                    reference: 0.0,
                    dynamics: [0.0; 3],
                }),
                "inertial" if is_world => {
                    return Err(malformed(src, &n, "is in <worldbody>: the world has no mass (MuJoCo refuses it)".into()));
                }
                "inertial" => {
                    if body.inertial.is_some() {
                        return Err(malformed(src, &n, "is a second one: a body has at most one".into()));
                    }
                    body.inertial = Some(r.read_inertial(&n, src, frame)?);
                }
                "geom" => {
                    body.geom_count += 1;
                    let class = r.class_of(&n, src, childclass)?;
                    if let Some(g) = r.read_geom(&n, src, &class, frame)? {
                        body.geoms.push(g);
                    }
                }
                "frame" => {
                    let class = match n.attribute("childclass") {
                        Some(c) => r.class_of_name(&n, src, c)?,
                        None => childclass.to_string(),
                    };
                    let inner = frame * r.pose(&n, src, None)?;
                    r.read_children(n, src, &class, &inner, body, Level { depth: depth + 1, world: is_world })?;
                }
                tag @ ("replicate" | "attach" | "composite" | "flexcomp") => {
                    return Err(malformed(
                        src,
                        &n,
                        format!(
                            "makes bodies at compile time, which dhx does not: compile the model and save it (`mujoco.MjModel.from_xml_path(...)`, `mj_saveLastXML`) to read its <{tag}> as bodies"
                        ),
                    ));
                }
                _ => {}
            }
            Ok(())
        })
    }

    /// An `<inertial>`: `pos` and an orientation, `mass`, and `diaginertia` or
    /// `fullinertia` (`ixx iyy izz ixy ixz iyz`), as MuJoCo requires them.
    fn read_inertial(&self, node: &Node, src: &Src, frame: &Pose) -> Result<Inertial, MjcfError> {
        let bad = |why: String| malformed(src, node, why);
        if node.attribute("pos").is_none() {
            return Err(bad(
                "has no `pos`, which MJCF requires of an <inertial>".into()
            ));
        }
        let pose = frame * self.pose(node, src, None)?;
        let mass = match node.attribute("mass") {
            None => return Err(bad("has no `mass`".into())),
            Some(v) => numbers(v, 1, false).map_err(|w| bad(format!("`mass` {w}")))?[0],
        };
        if mass < 0.0 {
            return Err(bad(format!("has mass {mass}: a mass is not negative")));
        }
        let inertia = match (node.attribute("diaginertia"), node.attribute("fullinertia")) {
            (Some(d), None) => {
                let d = numbers(d, 3, false).map_err(|w| bad(format!("`diaginertia` {w}")))?;
                [d[0], 0.0, 0.0, d[1], 0.0, d[2]]
            }
            (None, Some(f)) => {
                if ["quat", "axisangle", "xyaxes", "zaxis", "euler"]
                    .iter()
                    .any(|o| node.attribute(*o).is_some())
                {
                    return Err(bad("has `fullinertia` and an orientation: MJCF takes no orientation with a full tensor (MuJoCo refuses it)".into()));
                }
                let f = numbers(f, 6, false).map_err(|w| bad(format!("`fullinertia` {w}")))?;
                [f[0], f[3], f[4], f[1], f[5], f[2]]
            }
            (Some(_), Some(_)) => {
                return Err(bad(
                    "has both `diaginertia` and `fullinertia`: MJCF takes one".into(),
                ));
            }
            (None, None) => return Err(bad("has neither `diaginertia` nor `fullinertia`".into())),
        };
        Ok(Inertial {
            line: src.line(node),
            pose,
            mass,
            inertia,
        })
    }

    fn class_of_name(&self, node: &Node, src: &Src, class: &str) -> Result<String, MjcfError> {
        if self.defaults.has(class) {
            Ok(class.to_string())
        } else {
            Err(malformed(
                src,
                node,
                format!("names default class {class:?}, which the model does not declare"),
            ))
        }
    }

    fn read_joint(
        &self,
        n: &Node,
        src: &Src,
        class: &str,
        frame: &Pose,
    ) -> Result<Joint, MjcfError> {
        let bad = |why: String| malformed(src, n, why);
        let kind = match self.value(n, "joint", class, "type").as_deref() {
            None | Some("hinge") => JointType::Hinge,
            Some("slide") => JointType::Slide,
            Some("ball") => JointType::Ball,
            Some("free") => JointType::Free,
            Some(other) => {
                return Err(bad(format!(
                    "has type {other:?}, which MJCF does not have (hinge, slide, ball, free)"
                )));
            }
        };
        let three = |name: &str, default: Vector3<f64>| -> Result<Vector3<f64>, MjcfError> {
            Ok(self
                .numbers(n, src, "joint", class, name, 3)?
                .map_or(default, |v| Vector3::new(v[0], v[1], v[2])))
        };
        let pos = three("pos", Vector3::zeros())?;
        let axis = three("axis", Vector3::z())?;
        if kind != JointType::Free && kind != JointType::Ball && axis.norm() < 1e-12 {
            return Err(bad("has a zero `axis`".into()));
        }
        let angle = |v: f64| {
            if kind == JointType::Hinge {
                self.compiler.angle(v)
            } else {
                v
            }
        };
        let range = self.numbers(n, src, "joint", class, "range", 2)?;
        let limited = match self.value(n, "joint", class, "limited").as_deref() {
            Some("true") => true,
            Some("false") => false,
            None | Some("auto") => self.compiler.autolimits && range.is_some(),
            Some(other) => {
                return Err(bad(format!(
                    "has limited={other:?}: MJCF has \"true\", \"false\" or \"auto\""
                )));
            }
        };
        let explicit = self
            .value(n, "joint", class, "limited")
            .is_some_and(|l| l == "true");
        let range = match (limited, range) {
            (true, None) => {
                return Err(bad("is limited=\"true\" with no `range`".into()));
            }
            (true, Some(r)) => {
                let (lo, hi) = (angle(r[0]), angle(r[1]));
                if lo < hi {
                    Some((lo, hi))
                } else if explicit {
                    return Err(bad(format!(
                        "is limited to `range` {} {}, which is no range (lower must be below upper)",
                        r[0], r[1]
                    )));
                } else {
                    // autolimits: MuJoCo leaves a joint whose range is empty unlimited
                    None
                }
            }
            (false, Some(_))
                if !self.compiler.autolimits
                    && self.value(n, "joint", class, "limited").is_none() =>
            {
                return Err(bad(
                    "has a `range` but no `limited`, and the compiler's autolimits is off (MuJoCo refuses this)".into(),
                ));
            }
            _ => None,
        };
        let reference = self
            .numbers(n, src, "joint", class, "ref", 1)?
            .map_or(0.0, |v| angle(v[0]));
        // a joint inside <frame>s: its anchor and axis are in the frame's coordinates
        Ok(Joint {
            name: n
                .attribute("name")
                .map_or_else(|| unnamed(src, n, "joint"), str::to_string),
            line: src.line(n),
            kind,
            pos: frame.transform_point(&pos.into()).coords,
            axis: frame.rotation * axis,
            range,
            reference,
            dynamics: [
                self.numbers(n, src, "joint", class, "damping", 1)?
                    .map_or(0.0, |v| v[0]),
                self.numbers(n, src, "joint", class, "frictionloss", 1)?
                    .map_or(0.0, |v| v[0]),
                self.numbers(n, src, "joint", class, "armature", 1)?
                    .map_or(0.0, |v| v[0]),
            ],
        })
    }

    fn read_geom(
        &self,
        n: &Node,
        src: &Src,
        class: &str,
        frame: &Pose,
    ) -> Result<Option<Geom>, MjcfError> {
        let bad = |why: String| malformed(src, n, why);
        let mesh = self.value(n, "geom", class, "mesh");
        let kind = self
            .value(n, "geom", class, "type")
            .unwrap_or_else(|| if mesh.is_some() { "mesh" } else { "sphere" }.into());
        let size = match self.value(n, "geom", class, "size") {
            Some(v) => numbers(&v, 3, true).map_err(|w| bad(format!("`size` {w}")))?,
            None => Vec::new(),
        };
        let size_at = |i: usize| -> Result<f64, MjcfError> {
            match size.get(i) {
                Some(&v) if v > 0.0 => Ok(v),
                Some(&v) => Err(bad(format!(
                    "`size` has {v}, where a {kind} needs a positive size"
                ))),
                None => Err(bad(format!("has no `size` for its {kind}"))),
            }
        };
        let mut pose = frame * self.pose(n, src, Some(("geom", class)))?;
        let fromto = self.numbers(n, src, "geom", class, "fromto", 6)?;
        // a capsule or cylinder from one point to another: centred between them, Z along them
        let half_length = match (&fromto, kind.as_str()) {
            (Some(ft), "capsule" | "cylinder" | "box" | "ellipsoid") => {
                let (a, b) = (
                    Vector3::new(ft[0], ft[1], ft[2]),
                    Vector3::new(ft[3], ft[4], ft[5]),
                );
                let along = b - a;
                let Some(z) = along.try_normalize(1e-12) else {
                    return Err(bad("has `fromto` of two equal points".into()));
                };
                let r = rotation(Written::ZAxis(&[z.x, z.y, z.z]), &self.compiler)
                    .unwrap_or_else(|_| Rotation3::identity());
                pose = frame * Pose::from_parts(Translation3::from((a + b) / 2.0), r);
                Some(along.norm() / 2.0)
            }
            _ => None,
        };
        let half =
            |i: usize| -> Result<f64, MjcfError> { half_length.map_or_else(|| size_at(i), Ok) };
        let shape = match kind.as_str() {
            "sphere" => VisualGeometry::Sphere {
                radius: size_at(0)?,
            },
            "box" => VisualGeometry::Box {
                size: [2.0 * size_at(0)?, 2.0 * size_at(1)?, 2.0 * half(2)?],
            },
            "cylinder" => VisualGeometry::Cylinder {
                radius: size_at(0)?,
                length: 2.0 * half(1)?,
            },
            "capsule" => VisualGeometry::Capsule {
                radius: size_at(0)?,
                length: 2.0 * half(1)?,
            },
            "mesh" => {
                let Some(name) = mesh else {
                    return Err(bad("is of type mesh with no `mesh`".into()));
                };
                let Some(asset) = self.meshes.get(&name) else {
                    return Err(bad(format!(
                        "names mesh {name:?}, which no <asset> declares"
                    )));
                };
                let file = if self.compiler.meshdir.is_empty() {
                    asset.file.clone()
                } else {
                    Path::new(&self.compiler.meshdir)
                        .join(&asset.file)
                        .to_string_lossy()
                        .into_owned()
                };
                VisualGeometry::Mesh {
                    filename: file,
                    scale: asset.scale,
                }
            }
            "ellipsoid" | "plane" | "hfield" | "sdf" => {
                return Ok(Some(Geom {
                    line: src.line(n),
                    pose,
                    shape: Err(format!("a {kind} geom is not drawn")),
                }));
            }
            other => {
                return Err(bad(format!("has type {other:?}, which MJCF does not have")));
            }
        };
        Ok(Some(Geom {
            line: src.line(n),
            pose,
            shape: Ok(shape),
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::numbers;

    #[test]
    fn numbers_are_counted_and_finite() {
        assert_eq!(numbers("1 2 3", 3, false), Ok(vec![1.0, 2.0, 3.0]));
        assert_eq!(numbers("0.5", 3, true), Ok(vec![0.5]));
        assert!(
            numbers("1 2", 3, false)
                .unwrap_err()
                .contains("2 numbers where MJCF has 3")
        );
        assert!(numbers("", 3, true).is_err());
        assert!(
            numbers("1 inf", 2, false)
                .unwrap_err()
                .contains("not finite")
        );
    }
}
