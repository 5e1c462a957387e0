//! What reading a URDF and its visuals tells besides the model: what it took to read the
//! file, joints a DH row cannot couple, visuals skipped. Typed, so programs can tell them
//! apart; worded here, once.

use std::fmt;

/// A warning about a URDF or its visuals.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfNote {
    /// The `<material>` elements could not be read and were left out.
    MaterialsIgnored {
        /// The first `<color rgba>` that is not four numbers: its line and value.
        bad_colour: Option<(usize, String)>,
        /// urdf-rs's message.
        why: String,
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
    /// No visual could be shown.
    VisualsNotShown {
        /// The URDF.
        file: String,
        /// Why (urdf-rs could not read the geometry).
        why: String,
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

impl fmt::Display for UrdfNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UrdfNote::MaterialsIgnored { bad_colour, why } => {
                if let Some((line, rgba)) = bad_colour {
                    write!(
                        f,
                        "line {line}: <color rgba=\"{rgba}\"> is not four numbers; "
                    )?;
                }
                write!(
                    f,
                    "its <material> elements are ignored: urdf-rs cannot read them ({why})"
                )
            }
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
            UrdfNote::VisualsNotShown { file, why } => {
                write!(f, "{file}: visuals not shown: {why}")
            }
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
