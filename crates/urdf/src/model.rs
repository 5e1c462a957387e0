//! A URDF robot as dhx needs it: links, joints with their raw numbers, and the tree.

use crate::UrdfError;
use crate::note::UrdfNote;
use dhx_extract::Pose;
use dhx_geom::RigidInertia;
use nalgebra::{Matrix3, Rotation3, Translation3, Unit, Vector3};
use std::collections::HashMap;

/// URDF joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfJointKind {
    /// Rotation within limits.
    Revolute,
    /// Rotation without limits.
    Continuous,
    /// Translation.
    Prismatic,
    /// No motion: folded into its neighbours.
    Fixed,
    /// Six degrees of freedom (not a DH joint).
    Floating,
    /// Two translations and a rotation (not a DH joint).
    Planar,
    /// Three rotations (not a DH joint).
    Spherical,
}

impl UrdfJointKind {
    /// The URDF type name.
    pub fn as_str(self) -> &'static str {
        match self {
            UrdfJointKind::Revolute => "revolute",
            UrdfJointKind::Continuous => "continuous",
            UrdfJointKind::Prismatic => "prismatic",
            UrdfJointKind::Fixed => "fixed",
            UrdfJointKind::Floating => "floating",
            UrdfJointKind::Planar => "planar",
            UrdfJointKind::Spherical => "spherical",
        }
    }

    /// Whether the joint is one DH row (revolute, continuous or prismatic).
    pub fn is_movable(self) -> bool {
        matches!(
            self,
            UrdfJointKind::Revolute | UrdfJointKind::Continuous | UrdfJointKind::Prismatic
        )
    }
}

/// A joint's own dynamics besides the links' inertia: URDF's `<dynamics>`, MJCF's joint
/// `damping`, `frictionloss` and `armature`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDynamics {
    /// `damping` (default 0): torque (force) per unit speed.
    pub damping: f64,
    /// `friction` (default 0): Coulomb friction, against the direction of motion.
    pub friction: f64,
    /// MJCF `armature` (default 0; URDF has none): the rotor inertia (or mass) the joint
    /// adds to its own diagonal of the mass matrix.
    pub armature: f64,
}

/// A `<mimic>` element: `q = multiplier · q(joint) + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint mimicked.
    pub joint: String,
    /// Defaults to 1.
    pub multiplier: f64,
    /// Defaults to 0.
    pub offset: f64,
}

/// One `<joint>`, with the numbers exactly as written (metres, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// `name`.
    pub name: String,
    /// `type`.
    pub kind: UrdfJointKind,
    /// `<parent link>`.
    pub parent: String,
    /// `<child link>`.
    pub child: String,
    /// `<origin xyz>`.
    pub xyz: [f64; 3],
    /// `<origin rpy>`: fixed-axis roll about X, then pitch about Y, then yaw about Z.
    pub rpy: [f64; 3],
    /// `<axis xyz>` in the joint frame (default `1 0 0`), not normalised.
    pub axis: [f64; 3],
    /// `<limit lower upper>` when both are finite and `lower < upper`.
    pub limits: Option<(f64, f64)>,
    /// `<limit effort velocity>`, when both are given, finite and not negative: what a
    /// controller (ros2_control, MoveIt) reads as the joint's force or torque and speed.
    pub drive: Option<Drive>,
    /// `<mimic>`.
    pub mimic: Option<Mimic>,
    /// 1-based line of the element in its file, when known.
    pub line: Option<usize>,
    /// The origin as a pose, when the description writes it as one (MJCF's quaternions and
    /// axes): [`UrdfJoint::origin`] is then this, exactly, and `xyz`, `rpy` are derived from
    /// it for display and URDF output (rpy loses up to 1e-8 rad near pitch ±90°, which
    /// MJCF's quarter turns about Y are). `None` for a URDF joint, whose numbers are its
    /// origin.
    pub exact_origin: Option<Pose>,
    /// `<dynamics damping friction>` (MJCF: `damping`, `frictionloss`, `armature`), when
    /// the joint has them.
    pub friction: Option<JointDynamics>,
}

/// A joint's `<limit effort velocity>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    /// Largest force (N) or torque (N m).
    pub effort: f64,
    /// Largest speed (m/s or rad/s).
    pub velocity: f64,
}

impl UrdfJoint {
    /// The joint frame in the parent link frame: `Trans(xyz) · Rz(yaw) Ry(pitch) Rx(roll)`
    /// (or [`UrdfJoint::exact_origin`] where the description gives one).
    pub fn origin(&self) -> Pose {
        if let Some(o) = self.exact_origin {
            return o;
        }
        let [r, p, y] = self.rpy;
        let [x, yy, z] = self.xyz;
        Pose::from_parts(
            Translation3::new(x, yy, z),
            Rotation3::from_euler_angles(r, p, y),
        )
    }

    /// The unit axis in the joint frame.
    pub fn unit_axis(&self) -> Vector3<f64> {
        Vector3::from(self.axis).normalize()
    }

    /// The joint's motion at position `q` (identity for fixed joints).
    pub fn motion(&self, q: f64) -> Pose {
        match self.kind {
            UrdfJointKind::Revolute | UrdfJointKind::Continuous => Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&Unit::new_normalize(Vector3::from(self.axis)), q),
            ),
            UrdfJointKind::Prismatic => {
                let t = self.unit_axis() * q;
                Pose::translation(t.x, t.y, t.z)
            }
            _ => Pose::identity(),
        }
    }
}

/// A `<visual>` element's geometry, in its own frame (metres).
#[derive(Debug, Clone, PartialEq)]
pub enum VisualGeometry {
    /// `<box size>`, centred.
    Box {
        /// Edge lengths.
        size: [f64; 3],
    },
    /// `<cylinder>` along Z, centred.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// `<capsule>` along Z, centred (length between the hemispheres' centres).
    Capsule {
        /// Radius.
        radius: f64,
        /// Length.
        length: f64,
    },
    /// `<sphere>`.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// `<mesh filename scale>`.
    Mesh {
        /// The file, as written (`package://`, `file://` or relative).
        filename: String,
        /// Per-axis scale (default 1).
        scale: [f64; 3],
    },
}

/// One `<visual>` of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfVisual {
    /// The link it belongs to.
    pub link: String,
    /// `name`, if any.
    pub name: Option<String>,
    /// `<origin>`: the geometry's frame in the link frame.
    pub origin: Pose,
    /// The geometry.
    pub geometry: VisualGeometry,
}

/// One `<inertial>` of a link, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfInertial {
    /// The link it belongs to.
    pub link: String,
    /// `<origin>`: the centre of mass and the inertia's axes, in the link frame.
    pub origin: Pose,
    /// `<mass value>` (kg), finite and not negative.
    pub mass: f64,
    /// `<inertia ixx ixy ixz iyy iyz izz>` (kg m²) about the centre of mass, in the origin's
    /// axes.
    pub inertia: [f64; 6],
    /// The element's line.
    pub line: usize,
    /// The file that line is in, when it is not the model's own (an expanded xacro's
    /// include or macro file).
    pub file: Option<String>,
}

impl UrdfInertial {
    /// The mass properties in the link frame.
    pub fn in_link(&self) -> RigidInertia {
        let [xx, xy, xz, yy, yz, zz] = self.inertia;
        let tensor = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
        RigidInertia::new(self.mass, Vector3::zeros(), tensor).transformed(&self.origin)
    }
}

/// A validated URDF: every joint joins existing links, every link has at most one parent,
/// and there are no cycles.
#[derive(Debug, Clone)]
pub struct UrdfModel {
    name: String,
    links: Vec<String>,
    joints: Vec<UrdfJoint>,
    /// child link → index of the joint above it.
    parent_joint: foldhash::HashMap<String, usize>,
    /// parent link → indices of the joints below it, in file order (a tree of 20,000
    /// siblings is walked in linear time, not by a scan of every joint per link).
    child_joints: foldhash::HashMap<String, Vec<usize>>,
    visuals: Vec<UrdfVisual>,
    collisions: Vec<UrdfVisual>,
    inertials: Vec<UrdfInertial>,
    /// Links whose mass the source gives only in a way dhx does not compute, with why.
    unknown_masses: Vec<(String, String)>,
    /// Visuals that could not be read, each named.
    visual_notes: Vec<UrdfNote>,
    reading_notes: Vec<UrdfNote>,
}

impl UrdfModel {
    /// Validates and indexes a robot. `link_lines` gives the line of each link, if known.
    ///
    /// # Errors
    /// No links, duplicate names, a joint with a missing link, NaN or infinite numbers, a
    /// zero axis on a movable joint, a link with two parents, a cycle.
    pub fn new(
        name: String,
        links: Vec<String>,
        joints: Vec<UrdfJoint>,
        link_lines: &HashMap<String, usize>,
    ) -> Result<Self, UrdfError> {
        if links.is_empty() {
            return Err(UrdfError::NoLinks);
        }
        let mut seen = foldhash::HashMap::default();
        for l in &links {
            if seen.insert(l.as_str(), ()).is_some() {
                return Err(UrdfError::Duplicate {
                    element: "link",
                    name: l.clone(),
                    line: link_lines.get(l).copied(),
                });
            }
        }
        let mut joint_names = foldhash::HashMap::default();
        let mut parent_joint: foldhash::HashMap<String, usize> = foldhash::HashMap::default();
        for (i, j) in joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), ()).is_some() {
                return Err(UrdfError::Duplicate {
                    element: "joint",
                    name: j.name.clone(),
                    line: j.line,
                });
            }
            for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
                if !seen.contains_key(link.as_str()) {
                    return Err(UrdfError::MissingLink {
                        joint: j.name.clone(),
                        role,
                        link: link.clone(),
                        line: j.line,
                    });
                }
            }
            let bad = |why: String| UrdfError::BadJoint {
                joint: j.name.clone(),
                why,
                line: j.line,
            };
            if !j.xyz.iter().chain(&j.rpy).all(|v| v.is_finite()) {
                return Err(bad("<origin> has a number that is NaN or infinite".into()));
            }
            if j.kind.is_movable() {
                if !j.axis.iter().all(|v| v.is_finite()) {
                    return Err(bad("<axis> has a number that is NaN or infinite".into()));
                }
                let norm = Vector3::from(j.axis).norm();
                if norm < 1e-12 {
                    return Err(bad(format!("<axis xyz> has zero length ({norm:e})")));
                }
            }
            if let Some(&other) = parent_joint.get(&j.child) {
                return Err(UrdfError::NotATree {
                    link: j.child.clone(),
                    why: format!(
                        "is the child of joints {:?} and {:?}",
                        joints[other].name, j.name
                    ),
                });
            }
            parent_joint.insert(j.child.clone(), i);
        }
        let mut child_joints: foldhash::HashMap<String, Vec<usize>> = foldhash::HashMap::default();
        for (i, j) in joints.iter().enumerate() {
            child_joints.entry(j.parent.clone()).or_default().push(i);
        }
        let model = Self {
            name,
            links,
            joints,
            parent_joint,
            child_joints,
            visuals: Vec::new(),
            collisions: Vec::new(),
            inertials: Vec::new(),
            unknown_masses: Vec::new(),
            visual_notes: Vec::new(),
            reading_notes: Vec::new(),
        };
        for link in &model.links {
            let mut at = link.as_str();
            let mut steps = 0;
            while let Some(j) = model.parent_of(at) {
                at = &j.parent;
                steps += 1;
                if steps > model.joints.len() {
                    return Err(UrdfError::NotATree {
                        link: link.clone(),
                        why: "is in a cycle of joints".into(),
                    });
                }
            }
        }
        Ok(model)
    }

    /// The model with its links' visuals, and a note for each that could not be read.
    pub fn with_visuals(mut self, visuals: Vec<UrdfVisual>, notes: Vec<UrdfNote>) -> Self {
        self.visuals = visuals;
        self.visual_notes = notes;
        self
    }

    /// The model with its links' `<collision>` geometry and `<inertial>`s.
    pub fn with_bodies(
        mut self,
        collisions: Vec<UrdfVisual>,
        inertials: Vec<UrdfInertial>,
    ) -> Self {
        self.collisions = collisions;
        self.inertials = inertials;
        self
    }

    /// The model with links whose mass is not known to dhx (an MJCF body whose mass MuJoCo
    /// takes from its geoms), each with why: a chain that moves one has no dynamics.
    pub fn with_unknown_masses(mut self, unknown: Vec<(String, String)>) -> Self {
        self.unknown_masses = unknown;
        self
    }

    /// The links whose mass is not known, each with why.
    pub fn unknown_masses(&self) -> &[(String, String)] {
        &self.unknown_masses
    }

    /// Every `<collision>`, in file order (the geometry types are a visual's).
    pub fn collisions(&self) -> &[UrdfVisual] {
        &self.collisions
    }

    /// Every readable `<inertial>`, in file order, at most one a link.
    pub fn inertials(&self) -> &[UrdfInertial] {
        &self.inertials
    }

    /// The model with the line of every note and inertial moved by `to` (the file and line
    /// an expanded text's line came from, `None` to leave it): a URDF expanded from xacro
    /// names the xacro lines in its warnings. Joints keep their lines (an error about one is
    /// traced by the pipeline).
    #[must_use]
    pub fn relined(mut self, to: impl Fn(usize) -> Option<(String, usize)>) -> Self {
        let note = |n: UrdfNote| match n.line().and_then(&to) {
            Some((file, line)) => n.moved_to(&file, line),
            None => n,
        };
        self.reading_notes = std::mem::take(&mut self.reading_notes)
            .into_iter()
            .map(note)
            .collect();
        self.visual_notes = std::mem::take(&mut self.visual_notes)
            .into_iter()
            .map(note)
            .collect();
        for i in &mut self.inertials {
            if let Some((file, line)) = to(i.line) {
                i.line = line;
                i.file = Some(file);
            }
        }
        self
    }

    /// The model with what reading it took (a namespace declared, limits ignored).
    pub fn with_notes(mut self, notes: Vec<UrdfNote>) -> Self {
        self.reading_notes = notes;
        self
    }

    /// What reading the file took beyond its text as written: undeclared namespace prefixes
    /// declared, joint limits that are no range ignored. Each names what, where and why.
    pub fn reading_notes(&self) -> &[UrdfNote] {
        &self.reading_notes
    }

    /// Every `<visual>`, in file order.
    pub fn visuals(&self) -> &[UrdfVisual] {
        &self.visuals
    }

    /// The `<visual>` elements that could not be read (a mesh without a file, a box of two
    /// numbers), each naming its link, line and fault: they cost the pictures and the mesh
    /// checks, never the kinematics.
    pub fn visual_notes(&self) -> &[UrdfNote] {
        &self.visual_notes
    }

    /// Every link's pose at the home position (all joints at 0) in the frame of `base`,
    /// for the links of `base`'s tree.
    pub fn home_poses(&self, base: &str) -> HashMap<String, Pose> {
        // a link's pose in its tree's root frame, and that root
        let up = |link: &str| (self.pose_in_root(link), self.root_of(link).to_string());
        let (base_pose, base_root) = up(base);
        let inv = base_pose.inverse();
        self.links
            .iter()
            .filter_map(|l| {
                let (p, root) = up(l);
                (root == base_root).then(|| (l.clone(), inv * p))
            })
            .collect()
    }

    /// The root of `link`'s tree (the link itself if it has no parent).
    pub fn root_of<'a>(&'a self, link: &'a str) -> &'a str {
        let mut at = link;
        while let Some(j) = self.parent_of(at) {
            at = &j.parent;
        }
        at
    }

    /// `link`'s pose at the home position in its tree root's frame.
    pub fn pose_in_root(&self, link: &str) -> Pose {
        let mut pose = Pose::identity();
        let mut at = link;
        while let Some(j) = self.parent_of(at) {
            pose = j.origin() * pose;
            at = &j.parent;
        }
        pose
    }

    /// The robot's `name`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// All links, in file order.
    pub fn links(&self) -> &[String] {
        &self.links
    }

    /// All joints, in file order.
    pub fn joints(&self) -> &[UrdfJoint] {
        &self.joints
    }

    /// The joint whose child is `link`.
    pub fn parent_of(&self, link: &str) -> Option<&UrdfJoint> {
        self.parent_joint.get(link).map(|&i| &self.joints[i])
    }

    /// The joints whose parent is `link`, in file order.
    pub fn children_of(&self, link: &str) -> Vec<&UrdfJoint> {
        self.child_joints
            .get(link)
            .map(|c| c.iter().map(|&i| &self.joints[i]).collect())
            .unwrap_or_default()
    }

    /// Links that are no joint's child.
    pub fn roots(&self) -> Vec<&str> {
        self.links
            .iter()
            .filter(|l| !self.parent_joint.contains_key(l.as_str()))
            .map(String::as_str)
            .collect()
    }

    pub(crate) fn has_link(&self, link: &str) -> bool {
        self.links.iter().any(|l| l == link)
    }

    pub(crate) fn no_such_link(&self, link: &str) -> UrdfError {
        let mut known: Vec<&str> = self.links.iter().map(String::as_str).take(12).collect();
        if self.links.len() > 12 {
            known.push("...");
        }
        // a typo: the closest name, if it is within a third of the name's length
        let nearest = self
            .links
            .iter()
            .map(|l| (edit_distance(&l.to_lowercase(), &link.to_lowercase()), l))
            .min_by_key(|(d, l)| (*d, l.len()))
            .filter(|(d, _)| *d <= (link.chars().count() / 3).max(2))
            .map(|(_, l)| l.clone());
        UrdfError::NoSuchLink {
            link: link.to_string(),
            nearest,
            count: self.links.len(),
            known: known.join(", "),
        }
    }
}

/// Levenshtein distance between two names (insertions, deletions and substitutions of
/// characters).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod edit_distance_tests {
    use super::edit_distance;

    #[test]
    fn distances_count_edits() {
        assert_eq!(edit_distance("tool0", "tool0"), 0);
        assert_eq!(edit_distance("tool0", "tol0"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("flange", "flagne"), 2);
    }
}
