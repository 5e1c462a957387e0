use thiserror::Error;

/// Why a URDF could not be turned into joint axes. Every variant names the element; `line`
/// is the 1-based line of the element in the file where it could be found.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The XML could not be parsed as URDF; the parser's message says where.
    #[error("not a valid URDF: {message}")]
    Parse {
        /// The parser's message.
        message: String,
    },
    /// An element without what URDF requires of it, or with numbers that are not numbers.
    #[error("line {line}: {element} {why}")]
    Malformed {
        /// Its line.
        line: usize,
        /// The element, and the link or joint it is in (`<origin> of joint "j2"`).
        element: String,
        /// What is wrong (`` `xyz` is "1 2": 2 numbers where URDF has 3 ``).
        why: String,
    },
    /// Text with xacro in it, given to the URDF reader unexpanded (dhx's pipeline expands
    /// xacro with `dhx-xacro` before it reads a URDF).
    #[error(
        "this is a xacro macro file, not a URDF: read it with dhx (which expands xacro), or expand it first (`dhx xacro {file} -o robot.urdf`)"
    )]
    Xacro {
        /// The file name.
        file: String,
    },
    /// Another robot-description format, recognised by its root element.
    #[error("this is {what} (root element <{root}>), not a URDF: dhx reads URDF robots")]
    OtherFormat {
        /// What it is.
        what: &'static str,
        /// Its root element.
        root: String,
    },
    /// The robot has no links.
    #[error("the URDF has no <link> elements")]
    NoLinks,
    /// Two links or two joints share a name.
    #[error("{element} {name:?} is defined twice{}", at(*.line))]
    Duplicate {
        /// `link` or `joint`.
        element: &'static str,
        /// The name.
        name: String,
        /// Line of the second definition.
        line: Option<usize>,
    },
    /// A joint names a parent or child link that does not exist.
    #[error("joint {joint:?}{}: its {role} link {link:?} does not exist", at(*.line))]
    MissingLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link.
        link: String,
        /// Line of the joint.
        line: Option<usize>,
    },
    /// A link is the child of two joints, or the joints form a loop: URDF must be a tree.
    #[error("link {link:?} {why}: a URDF must be a tree")]
    NotATree {
        /// The link.
        link: String,
        /// What is wrong (`is the child of joints "a" and "b"`, `is in a cycle`).
        why: String,
    },
    /// A number in a joint is NaN or infinite, or its axis has zero length.
    #[error("joint {joint:?}{}: {why}", at(*.line))]
    BadJoint {
        /// The joint.
        joint: String,
        /// What is wrong.
        why: String,
        /// Line of the joint.
        line: Option<usize>,
    },
    /// A joint type dhx cannot turn into one DH row.
    #[error("joint {joint:?}{} is {kind}: a DH chain has only revolute and prismatic joints (one degree of freedom each)", at(*.line))]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type.
        kind: &'static str,
        /// Line of the joint.
        line: Option<usize>,
    },
    /// A named link does not exist.
    #[error(
        "there is no link {link:?}{} ({count} links: {known}; `dhx chains FILE` shows them all in their tree)",
        nearest.as_ref().map(|n| format!("; did you mean {n:?}?")).unwrap_or_default()
    )]
    NoSuchLink {
        /// The name asked for.
        link: String,
        /// The nearest link name, when one is close (a typo).
        nearest: Option<String>,
        /// How many links there are.
        count: usize,
        /// Some of the links that exist.
        known: String,
    },
    /// The tip is not below the base.
    #[error("link {tip:?} is not in the tree of link {base:?}: choose a --tip in the same tree")]
    NotBelow {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// The base hangs off the tip's tree by a movable joint: the chain cannot go up it.
    #[error(
        "link {base:?} is not above {tip:?}, and the way up from it to the tip's branch crosses the movable joints {joints}{}: a chain goes up fixed joints only; choose a --base above the tip or on fixed joints beside it", at(*.line)
    )]
    MovingAbove {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// The movable joints on the way up, quoted, from the base up.
        joints: String,
        /// The first one's line.
        line: Option<usize>,
    },
    /// Several root links: say which is the base.
    #[error("the URDF has several root links ({roots}): choose one with --base")]
    SeveralRoots {
        /// The roots.
        roots: String,
    },
    /// The longest chain is not unique: say which tip.
    #[error(
        "the tip is ambiguous: {count} arms branch apart: {candidates}; choose one with --tip LINK (`dhx chains FILE` shows the tree)"
    )]
    AmbiguousTip {
        /// How many candidates.
        count: usize,
        /// The most movable joints of them.
        joints: usize,
        /// The candidate links.
        candidates: String,
    },
    /// The chain from base to tip has no movable joint.
    #[error("the chain from {base:?} to {tip:?} has no revolute or prismatic joint")]
    NoMovableJoint {
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// Writing a URDF failed.
    #[error("could not write the URDF: {message}")]
    Write {
        /// The writer's message.
        message: String,
    },
}

impl UrdfError {
    /// The line the error names, if it names one (to trace it back through an expansion).
    #[must_use]
    pub fn line(&self) -> Option<usize> {
        match self {
            UrdfError::Malformed { line, .. } => Some(*line),
            UrdfError::Duplicate { line, .. }
            | UrdfError::MissingLink { line, .. }
            | UrdfError::BadJoint { line, .. }
            | UrdfError::UnsupportedJoint { line, .. }
            | UrdfError::MovingAbove { line, .. } => *line,
            _ => None,
        }
    }
}

fn at(line: Option<usize>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}
