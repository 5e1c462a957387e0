//! What an assembly's axis search tells besides the axes: suspicious parts, axes taken on
//! weaker evidence, a tool point guessed. Typed, so programs can tell them apart; worded
//! here, once.

use nalgebra::{Point3, Vector3};
use std::fmt;

/// A warning about an assembly or one of its joints.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum CadNote {
    /// A part far larger than the typical one (m).
    LargePart {
        /// The part.
        part: String,
        /// Its size (bounding-box diagonal).
        size: f64,
        /// The median part's size.
        typical: f64,
    },
    /// The assembly is so large that its unit is probably not metres (m).
    LargeAssembly {
        /// Its size.
        size: f64,
    },
    /// Zero-area triangles that were ignored.
    DegenerateTriangles {
        /// The part.
        part: String,
        /// How many.
        count: usize,
    },
    /// No coaxial circles between two parts: the manifest's axis is used as given.
    ManifestAxis {
        /// The joint.
        joint: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
    },
    /// The manifest's axis (point and direction) and the one the parts' features show
    /// disagree beyond [`crate::EvidenceConfig::hint_angle`] or
    /// [`crate::EvidenceConfig::hint_distance`]: the features' axis is taken (the manifest
    /// chose among candidates), with the manifest's direction's sense, which at right angles
    /// fixes nothing.
    ManifestAxisAway {
        /// The joint.
        joint: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// Angle between the two lines' directions (rad, 0 to π/2).
        angle: f64,
        /// Distance of the manifest's point from the features' line (m).
        offset: f64,
    },
    /// Two consecutive joints' Inserts lie on one line: one of them (`joint`) gives it up, as
    /// the parts' own shape, and takes the other axis its parts show, or none.
    InsertOnAnotherAxis {
        /// The joint that gives the line up.
        joint: String,
        /// The joint next to it that keeps the line.
        other: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
    },
    /// No equal-radius pair: the axis is a coaxial family of other radii.
    OtherRadii {
        /// The joint.
        joint: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// Features of the family.
        features: usize,
        /// Axial gap between the parts' nearest features (m).
        gap: f64,
        /// The family's confidence.
        confidence: f64,
    },
    /// Another axis has nearly as much support as the one taken.
    RivalAxis {
        /// The joint.
        joint: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// The axis taken: a point and its direction.
        taken: (Point3<f64>, Vector3<f64>),
        /// The rival, where known.
        rival: Option<(Point3<f64>, Vector3<f64>)>,
        /// The rival's share of the support of the one taken (0 to 1).
        support: f64,
    },
    /// Circles of the joint's coaxial cluster that disagree with its cleanest ones (a rim
    /// cut into arcs by material crossing the mating face, fitted as one circle) were left
    /// out of its axis fit.
    RejectedCircles {
        /// The joint.
        joint: String,
        /// Each circle left out: its part, radius (m) and fit residual (m).
        circles: Vec<(String, f64, f64)>,
        /// The residual over radius of the cleanest circle kept.
        cleanest: f64,
    },
    /// A joint's axis fit is far worse than the data's precision: its residual over its
    /// largest radius exceeds [`crate::POOR_FIT`].
    PoorFit {
        /// The joint.
        joint: String,
        /// The fit's RMS residual (m).
        rms: f64,
        /// Its largest circle's radius (m).
        radius: f64,
        /// How many circles of its cluster were left out of the fit.
        rejected: usize,
    },
    /// No tool point given: a circle of the last part was taken.
    FlangeToolPoint {
        /// The circle's radius (m).
        radius: f64,
        /// Its centre, the tool point.
        center: Point3<f64>,
    },
    /// The two parts' surfaces do not meet at a joint's mating point: an Insert is where
    /// parts touch, so its axis may be the parts' shapes lining up, not their joint.
    NoContact {
        /// The joint.
        joint: String,
        /// The parent part.
        parent: String,
        /// The child part.
        child: String,
        /// How far apart their surfaces are near the mating point (m); `None` when one of
        /// them has no surface there at all.
        gap: Option<f64>,
        /// The radius around the mating point searched (m).
        radius: f64,
        /// The gap that still counts as touching (m).
        limit: f64,
    },
    /// No tool point given and no circle of the last part on the last axis: the point of
    /// that axis level with the part's farthest vertex along it is the tool point.
    FlangeOnAxis {
        /// The tool point.
        center: Point3<f64>,
    },
}

impl fmt::Display for CadNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CadNote::LargePart {
                part,
                size,
                typical,
            } => write!(
                f,
                "part {part:?} is {size:.3e} m across, over 100 times the typical part ({typical:.3e} m): a stray vertex or a floor plate?"
            ),
            CadNote::LargeAssembly { size } => write!(
                f,
                "the assembly is {size:.1} m across: are its units millimetres? (--units mm or \"units\": \"mm\" in assembly.json)"
            ),
            CadNote::DegenerateTriangles { part, count } => write!(
                f,
                "part {part:?}: {count} degenerate (zero-area) triangles were ignored"
            ),
            CadNote::ManifestAxis {
                joint,
                parent,
                child,
            } => write!(
                f,
                "joint {joint}: no coaxial circles between {parent:?} and {child:?}; the manifest's axis is used as given"
            ),
            CadNote::ManifestAxisAway {
                joint,
                parent,
                child,
                angle,
                offset,
            } => write!(
                f,
                "joint {joint}: the manifest's axis is {:.2} deg and {offset:.3e} m from the one the features of {parent:?} and {child:?} show; the features' axis is taken (check the manifest's point and direction)",
                angle.to_degrees()
            ),
            CadNote::InsertOnAnotherAxis {
                joint,
                other,
                parent,
                child,
            } => write!(
                f,
                "joint {joint}: the equal-radius circles between {parent:?} and {child:?} lie on joint {other}'s axis, and two revolute joints on one line would turn the same part twice: they are taken as the parts' own shape, not as {joint}'s axis, which is the other axis its parts show, or none (give {joint}'s axis in the manifest if this is wrong)"
            ),
            CadNote::OtherRadii {
                joint,
                parent,
                child,
                features,
                gap,
                confidence,
            } => write!(
                f,
                "joint {joint}: no equal-radius pair between {parent:?} and {child:?}; the axis is the coaxial family of other radii they share ({features} features, gap {gap:.3e} m, confidence {confidence:.2})"
            ),
            CadNote::RivalAxis {
                joint,
                parent,
                child,
                taken: (p, d),
                rival,
                support,
            } => {
                let other = rival
                    .map(|(p, d)| {
                        format!(
                            " (through {:.4}, {:.4}, {:.4} along {:.4}, {:.4}, {:.4})",
                            p.x, p.y, p.z, d.x, d.y, d.z
                        )
                    })
                    .unwrap_or_default();
                write!(
                    f,
                    "joint {joint}: between {parent:?} and {child:?} the axis through {:.4}, {:.4}, {:.4} along {:.4}, {:.4}, {:.4} was taken, but another axis{other} has {:.0}% of its support; check the result or pin the joint with an axis in the manifest",
                    p.x,
                    p.y,
                    p.z,
                    d.x,
                    d.y,
                    d.z,
                    100.0 * support
                )
            }
            CadNote::RejectedCircles {
                joint,
                circles,
                cleanest,
            } => {
                let list: Vec<String> = circles
                    .iter()
                    .map(|(part, r, rms)| format!("{part:?} radius {r:.4} m, residual {rms:.1e} m"))
                    .collect();
                write!(
                    f,
                    "joint {joint}: {} circle(s) left out of the axis fit ({}): their residual over radius is over {:.0} times the cleanest circle's ({cleanest:.1e}); a rim cut into arcs by material crossing the mating face?",
                    circles.len(),
                    list.join("; "),
                    crate::precision::CLEAN_FACTOR
                )
            }
            CadNote::PoorFit {
                joint,
                rms,
                radius,
                rejected,
            } => write!(
                f,
                "joint {joint}: its axis fit is far worse than the data's precision (residual {rms:.1e} m on circles up to {radius:.4} m, {:.1e} of the radius, where f32 vertices give 6e-8; {rejected} circle(s) left out): its stated sigma says how far to trust it",
                rms / radius
            ),
            CadNote::FlangeToolPoint { radius, center: c } => write!(
                f,
                "no tool point given: the flange centre is taken as the tool point, the centre of the largest circle on the last axis at the last part's outermost face (radius {radius:.4} m, at {:.4}, {:.4}, {:.4})",
                c.x, c.y, c.z
            ),
            CadNote::NoContact {
                joint,
                parent,
                child,
                gap,
                radius,
                limit,
            } => {
                let how = match gap {
                    Some(g) => format!("their surfaces are {g:.3e} m apart"),
                    None => "one of them has no surface".to_string(),
                };
                write!(
                    f,
                    "joint {joint}: within {radius:.3e} m of its mating point {how} (touching is within {limit:.3e} m): {parent:?} and {child:?} do not meet where their coaxial features put the joint; check the axis, or give it in the manifest"
                )
            }
            CadNote::FlangeOnAxis { center: c } => write!(
                f,
                "no tool point given and no circle of the last part on the last axis: the point of the axis level with the part's farthest extent along it ({:.4}, {:.4}, {:.4}) is taken as the tool point",
                c.x, c.y, c.z
            ),
        }
    }
}
