//! Every warning a source gives besides its axes, typed: the sources' own notes, and what the
//! pipeline itself did to the tolerances or the model. The documents carry them as text
//! (their `Display`, worded in the crate that raises them).

use std::fmt;

/// A warning about an input.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Note {
    /// From the CAD axis search.
    Cad(dhx_cad::CadNote),
    /// From the fits of measured traces.
    Measure(dhx_measure::MeasureNote),
    /// From reading a URDF or its visuals.
    Urdf(dhx_urdf::UrdfNote),
    /// The engine's tolerances raised to what f32 meshes and circle fits can tell.
    MeshPrecision {
        /// rad.
        angular: f64,
        /// m.
        linear: f64,
    },
    /// A joint whose own fit is poorer than the meshes' precision: the rows it belongs to
    /// take its bounds ([`dhx_extract::AxisTolerance`]), the rest of the model does not.
    AxisPrecision {
        /// The joint.
        joint: String,
        /// Its direction's bound (rad).
        angular: f64,
        /// Its position's bound (m).
        linear: f64,
        /// Its fit's RMS residual (m).
        rms: f64,
    },
    /// The engine's tolerances raised to the CAD fits' precision an axes file records.
    RecordedPrecision {
        /// rad.
        angular: f64,
        /// m.
        linear: f64,
    },
    /// `--snap` rounded the URDF's numbers, moving the tip.
    Snapped {
        /// Numbers changed.
        changed: usize,
        /// Largest tip displacement (m).
        position: f64,
        /// Largest tip rotation (rad).
        rotation: f64,
    },
    /// The URDF's right angles are rounded: near-parallel axes are taken as parallel.
    RoundedRightAngles {
        /// Largest rounding per origin (rad).
        per_origin: f64,
        /// The angular tolerance it raises to (rad).
        angular: f64,
    },
    /// A CAD joint without evidence, written as a null axis by `dhx axes`.
    NullAxis(dhx_cad::CadError),
}

impl fmt::Display for Note {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Note::Cad(n) => n.fmt(f),
            Note::Measure(n) => n.fmt(f),
            Note::Urdf(n) => n.fmt(f),
            Note::MeshPrecision { angular, linear } => write!(
                f,
                "tolerances raised to the meshes' precision: {angular:.1e} rad and {linear:.1e} m (f32 vertices)"
            ),
            Note::AxisPrecision {
                joint,
                angular,
                linear,
                rms,
            } => write!(
                f,
                "joint {joint}'s axis is known to {angular:.1e} rad and {linear:.1e} m (4 sigma of its fit, or 3 times its residual of {rms:.1e} m): the tolerances of its rows are raised to that, the rest of the model's are not"
            ),
            Note::RecordedPrecision { angular, linear } => write!(
                f,
                "tolerances raised to the CAD fits' precision recorded in the file: {angular:.1e} rad and {linear:.1e} m"
            ),
            Note::Snapped {
                changed,
                position,
                rotation,
            } => write!(
                f,
                "--snap rounded {changed} numbers of the URDF; against the file as written the tip moves by up to {position:.3e} m and {rotation:.3e} rad"
            ),
            Note::RoundedRightAngles {
                per_origin,
                angular,
            } => write!(
                f,
                "the URDF's right angles are rounded (e.g. 1.5708 for π/2), up to {per_origin:.1e} rad per origin: axes within {angular:.1e} rad of parallel are taken as parallel (--snap makes them exact)"
            ),
            Note::NullAxis(e) => write!(f, "{e}: its axis is written null"),
        }
    }
}
