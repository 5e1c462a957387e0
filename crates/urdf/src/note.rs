//! What reading a URDF and its visuals tells besides the model: what it took to read the
//! file, joints a DH row cannot couple, visuals skipped. Typed, so programs can tell them
//! apart; worded here, once.

use std::fmt;

/// A warning about a URDF or its visuals.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfNote {
    /// A `<limit>` whose `lower` and `upper` are no range (inverted, equal, not numbers): the
    /// joint is taken as unlimited.
    LimitsIgnored {
        /// The joint.
        joint: String,
        /// The joint's line.
        line: usize,
        /// `lower` as written (`0` when missing, URDF's default).
        lower: String,
        /// `upper` as written.
        upper: String,
    },
    /// A `<limit>` whose `effort` and `velocity` are not both numbers at least 0 (URDF
    /// requires both): neither is carried into the outputs.
    DriveIgnored {
        /// The joint.
        joint: String,
        /// The joint's line.
        line: usize,
        /// `effort` as written.
        effort: String,
        /// `velocity` as written.
        velocity: String,
    },
    /// A namespace prefix used without a declaration was declared to read the file.
    UndeclaredPrefix {
        /// The prefix.
        prefix: String,
        /// The line it is first used on.
        line: u32,
    },
    /// A mimic joint: its DH row is an independent joint variable.
    Mimic {
        /// The mimic joint.
        joint: String,
        /// The joint it follows.
        leader: String,
        /// q = multiplier · q(leader) + offset.
        multiplier: f64,
        /// The offset.
        offset: f64,
    },
    /// A note about a file, named.
    InFile {
        /// The file.
        file: String,
        /// The note.
        note: Box<UrdfNote>,
    },
    /// A `<visual>` or `<collision>` that could not be read was left out.
    VisualUnreadable {
        /// The link.
        link: String,
        /// The line of the element at fault.
        line: usize,
        /// The element and its fault.
        why: String,
    },
    /// An `<inertial>` that could not be read: the outputs carry no dynamics.
    InertialUnreadable {
        /// The link.
        link: String,
        /// The line of the element at fault.
        line: usize,
        /// The element and its fault.
        why: String,
    },
    /// An inertia tensor no rigid body can have (a principal moment negative, or larger than
    /// the other two together): carried as written, but a simulator may refuse it.
    InertiaNotPhysical {
        /// The link.
        link: String,
        /// The `<inertial>`'s line.
        line: usize,
    },
    /// Masses or inertias whose sum overflows f64, welded into one DH link: no output
    /// carries masses.
    MassesNotFinite {
        /// The links welded.
        links: Vec<String>,
    },
    /// The chain moves a link whose mass the source gives in a way dhx does not compute
    /// (an MJCF body's geoms): no output carries masses.
    MassUnknown {
        /// Which link, and why.
        why: String,
    },
    /// An attribute the format does not have (a typo: MuJoCo refuses it), not read.
    UnknownAttribute {
        /// The file it is in.
        file: String,
        /// Its line.
        line: usize,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
    },
    /// A visual mesh that could not be read.
    MeshSkipped {
        /// The link.
        link: String,
        /// The mesh's file name as written.
        filename: String,
        /// Why.
        why: String,
    },
    /// A visual whose origin, or scale, is not finite (or the scale zero).
    VisualNotFinite {
        /// The link.
        link: String,
        /// The origin is at fault (else the scale).
        origin: bool,
    },
}

impl UrdfNote {
    /// The line the note names, if it names one.
    pub fn line(&self) -> Option<usize> {
        match self {
            UrdfNote::LimitsIgnored { line, .. }
            | UrdfNote::DriveIgnored { line, .. }
            | UrdfNote::VisualUnreadable { line, .. }
            | UrdfNote::InertialUnreadable { line, .. }
            | UrdfNote::InertiaNotPhysical { line, .. } => Some(*line),
            UrdfNote::UndeclaredPrefix { line, .. } => Some(*line as usize),
            UrdfNote::InFile { note, .. } => note.line(),
            _ => None,
        }
    }

    /// The note with the line it names changed to `to` (a line of the file an expanded
    /// text came from), and named as in `file`.
    #[must_use]
    pub fn moved_to(mut self, file: &str, to: usize) -> UrdfNote {
        match &mut self {
            UrdfNote::LimitsIgnored { line, .. }
            | UrdfNote::DriveIgnored { line, .. }
            | UrdfNote::VisualUnreadable { line, .. }
            | UrdfNote::InertialUnreadable { line, .. }
            | UrdfNote::InertiaNotPhysical { line, .. } => *line = to,
            UrdfNote::UndeclaredPrefix { line, .. } => {
                *line = u32::try_from(to).unwrap_or(u32::MAX)
            }
            _ => return self,
        }
        UrdfNote::InFile {
            file: file.to_string(),
            note: Box::new(self),
        }
    }
}

impl fmt::Display for UrdfNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfNote::LimitsIgnored {
                joint,
                line,
                lower,
                upper,
            } => write!(
                f,
                "line {line}: joint {joint:?}: <limit lower=\"{lower}\" upper=\"{upper}\"> is no range (lower must be below upper, both finite); the joint is taken as unlimited"
            ),
            UrdfNote::DriveIgnored {
                joint,
                line,
                effort,
                velocity,
            } => write!(
                f,
                "line {line}: joint {joint:?}: <limit effort=\"{effort}\" velocity=\"{velocity}\"> are not both numbers at least 0 (URDF requires both): neither is carried into the outputs"
            ),
            UrdfNote::UndeclaredPrefix { prefix, line } => write!(
                f,
                "line {line}: the XML namespace prefix \"{prefix}:\" is used without being declared; it was declared to read the file (URDF gives it no meaning)"
            ),
            UrdfNote::Mimic {
                joint,
                leader,
                multiplier,
                offset,
            } => write!(
                f,
                "joint {joint:?} mimics {leader:?} (q = {multiplier} * q({leader}) + {offset}): its DH row is an independent joint variable; drive it with that q"
            ),
            UrdfNote::InFile { file, note } => write!(f, "{file}: {note}"),
            UrdfNote::UnknownAttribute {
                file,
                line,
                element,
                attribute,
            } => write!(
                f,
                "{file}: line {line}: <{element}> has attribute `{attribute}`, which it does not have in MJCF: not read (a typo? MuJoCo refuses it)"
            ),
            UrdfNote::VisualUnreadable { link, line, why } => {
                write!(f, "line {line}: link {link:?}: geometry left out: {why}")
            }
            UrdfNote::InertialUnreadable { link, line, why } => write!(
                f,
                "line {line}: link {link:?}: its inertial cannot be read ({why}): an output whose chain moves this link carries no masses"
            ),
            UrdfNote::InertiaNotPhysical { link, line } => write!(
                f,
                "line {line}: link {link:?}: its inertia tensor is not one a rigid body can have (a principal moment is negative or exceeds the other two together); carried as written"
            ),
            UrdfNote::MassUnknown { why } => {
                write!(f, "{why}: the outputs carry no masses")
            }
            UrdfNote::MassesNotFinite { links } => write!(
                f,
                "the masses or inertias of links {links:?}, welded into one DH link, overflow (their sum is not a finite number): the outputs carry no masses"
            ),
            UrdfNote::MeshSkipped {
                link,
                filename,
                why,
            } => write!(f, "link {link:?}: visual mesh {filename:?} skipped: {why}"),
            UrdfNote::VisualNotFinite { link, origin } => write!(
                f,
                "link {link:?}: a visual skipped: its {} not finite{}",
                if *origin { "origin is" } else { "scale is" },
                if *origin { "" } else { " and non-zero" }
            ),
        }
    }
}
