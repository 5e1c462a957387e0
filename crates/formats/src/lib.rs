//! dhx's machine formats (version "1", `docs/formats.md`): the contracts other programs
//! rely on.
//!
//! - [`read_axes`] / [`write_axes`]: the joint-axes JSON, in and out of the engine's
//!   [`RobotAxes`](dhx_extract::RobotAxes).
//! - [`DhDocument`]: the DH-table JSON, built from an extraction ([`DhDocument::new`]) or
//!   read back ([`read_dh`]); the same document feeds JSON, YAML and CSV, and the
//!   human renderings ([`render`]), so every output says the same thing.
//!
//! Readers ignore unknown keys and reject a wrong major version; every error names the
//! element that is wrong (e.g. `axes[2].direction`).

mod axes_file;
mod check_file;
mod dh_file;
mod error;
mod matrix;
mod python;
mod render;

pub use axes_file::{
    AxesDocument, AxisDiagnostics, FoundAxis, read_axes, write_axes, write_found_axes,
};
pub use check_file::{
    CheckAxis, CheckDocument, CheckFeature, CheckJoint, CheckSplit, CircleCounts,
};
pub use dh_file::{
    ChainEntry, DeviationEntry, DhDocument, InertialEntry, JointEntry, MeasurementEntry,
    NominalEntry, SnapEntry, ToleranceEntry, VerificationEntry, read_dh,
};
pub use error::FormatError;
pub use python::render_python;
pub use render::{CSV_COLUMNS, LengthUnit, OutputFormat, render};

/// The format version dhx writes; readers accept any `"1"` or `"1.x"`.
pub const FORMAT_VERSION: &str = "1";

/// Checks a document's `"dhx"` version string.
fn check_version(found: &str) -> Result<(), FormatError> {
    let major = found.split('.').next().unwrap_or("");
    if major == FORMAT_VERSION {
        Ok(())
    } else {
        Err(FormatError::Version {
            found: found.to_string(),
        })
    }
}
