//! The one recursive DH engine of dhx.
//!
//! [`extract`] takes ordered joint axes in world coordinates at the home pose ([`RobotAxes`]:
//! lines, joint types, an optional tool point or frame) and walks them from base to tool as in
//! Rajeevlochana, Saha and Kumar (2012): each consecutive pair of axes is classified by the
//! line dot product (skew, parallel, intersecting, collinear), which places the next frame's
//! origin and X axis; the DH parameters then follow by vector algebra. The paper's gaps are
//! closed by documented rules (see `docs/conventions.md`): the first frame when axis 1 is not
//! the world Z, collinear axes, the tool frame, prismatic joints, antiparallel and nearly
//! parallel axes (optionally with Hayati's β).
//!
//! Both the standard (distal) and the modified (Craig) tables are computed from the same
//! geometric construction, and every extraction is verified before it is returned: the axes
//! are rebuilt from the table, and the table's forward kinematics is compared with the
//! product of exponentials of the input axes at seeded random joint positions.
//!
//! ```
//! use dhx_extract::{extract, Config, JointAxis, JointKind, RobotAxes, Tool};
//! use nalgebra::{Point3, Vector3};
//!
//! // A planar two-link arm: two parallel vertical axes 0.5 m apart, tool 0.3 m further out.
//! let axes = RobotAxes {
//!     axes: vec![
//!         JointAxis::revolute("J1", Point3::origin(), Vector3::z()),
//!         JointAxis::revolute("J2", Point3::new(0.5, 0.0, 0.0), Vector3::z()),
//!     ],
//!     tool: Tool::Point(Point3::new(0.8, 0.0, 0.0)),
//! };
//! let out = extract(&axes, &Config::default()).unwrap();
//! let a: Vec<f64> = out.table.rows.iter().map(|r| r.a).collect();
//! assert!((a[0] - 0.5).abs() < 1e-12 && (a[1] - 0.3).abs() < 1e-12);
//! assert!(out.verification.passed());
//! ```

mod axes;
mod choice;
mod compare;
mod config;
mod engine;
mod error;
mod extraction;
mod frames;
mod kinematics;
mod pose;
mod sample;
mod screw;
mod table;
pub mod trig;
mod verify;
mod warning;

pub use axes::{AxisTolerance, JointAxis, JointKind, RobotAxes, Tool};
pub use choice::Choice;
pub use compare::{RowDeviation, TableComparison, compare_tables};
pub use config::{Config, Convention, NearParallel, ToleranceConfig, XRule};
pub use engine::{extract, model_size};
pub use error::ExtractError;
pub use extraction::Extraction;
pub use kinematics::{Kinematics, PoseLanes, ZChain};
pub use pose::Pose;
pub use screw::poe_fk;
pub use table::{DhRow, DhTable, RowRelation};
pub use verify::{JointRange, SourceCheck, Verification, compare_fk};
pub use warning::{Warning, WarningKind};
