use thiserror::Error;

/// Why an assembly gave no joint axes. Every variant names the part (or the joint and its
/// two parts) and what was looked for.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CadError {
    /// A joint of the manifest is wrong.
    #[error("the manifest {file}: {why}")]
    Manifest {
        /// The manifest file.
        file: String,
        /// What is wrong.
        why: String,
    },
    /// An assembly of fewer than two parts (built by hand: the readers refuse such files).
    #[error("the assembly has {found} part(s): a joint needs two consecutive parts")]
    TooFewParts {
        /// Its parts.
        found: usize,
    },
    /// Two consecutive parts share no coaxial circles: no joint axis can be seen.
    #[error(
        "joint {joint} between parts {parent:?} and {child:?}: {}; the joint axis cannot be seen",
        match refused.as_deref() {
            Some(Refusal::Apart { gap, limit }) => format!("their coaxial features lie {gap:.4e} m apart along their axis at the nearest, where the parts do not meet (a mate is within {limit:.4e} m, a quarter of the median part)"),
            Some(Refusal::OnLine { other }) => format!("the coaxial features they share lie on joint {other}'s axis, and two revolute joints on one line would turn the same part twice (give both axes in the manifest if both joints are there)"),
            Some(Refusal::Taken { other }) => format!("the coaxial features they share are joint {other}'s evidence, on the part the two joints share"),
            None => format!("no coaxial features (circular edges of any radius, cylindrical surfaces) were found on both parts ({parent_circles} circles on the first, {child_circles} on the second)"),
        }
    )]
    NoEvidence {
        /// The joint (1-based).
        joint: usize,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// Circles found on the parent.
        parent_circles: usize,
        /// Circles found on the child.
        child_circles: usize,
        /// Why the coaxial features the parts do share are no joint, if they share any.
        refused: Option<Box<Refusal>>,
    },
}

/// Why coaxial features two parts share are not their joint's evidence.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Refusal {
    /// They lie farther apart along their axis than the parts meet.
    Apart {
        /// The smallest axial gap of such a family (m).
        gap: f64,
        /// The largest a mate has (m).
        limit: f64,
    },
    /// They lie on a revolute neighbour's axis.
    OnLine {
        /// The neighbouring joint.
        other: String,
    },
    /// A neighbouring joint's chosen family holds them.
    Taken {
        /// The neighbouring joint.
        other: String,
    },
}
