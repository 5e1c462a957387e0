//! Measured robots for dhx: DH parameters from traced end-effector circles.
//!
//! A laser tracker or CMM records a target on the end-effector while one joint moves at a
//! time, the others held at home. Each revolute joint's points lie on a circle whose axis
//! (the normal through its centre) is the joint axis (Barker's method, circle point
//! analysis); a prismatic joint's points lie on a line along its axis. [`read_traces`] reads
//! the CSV, [`axes_from_traces`] fits every joint robustly (least median of squares, then a
//! full geometric least-squares fit of the points it keeps, flagging the rejected rows),
//! with the uncertainty of each axis from the fit's covariance, and hands the axes to the
//! DH engine. [`simulate`] makes traces of a known robot for tests.
//!
//! ```
//! use dhx_measure::{axes_from_traces, read_traces, MeasureConfig};
//! // a one-joint robot: the target turns on a circle of radius 0.5 about the z axis
//! let mut csv = String::from("joint,x,y,z,q\n");
//! for k in 0..12 {
//!     let q = k as f64 * 0.2;
//!     csv += &format!("1,{},{},0.3,{q}\n", 0.5 * q.cos(), 0.5 * q.sin());
//! }
//! let m = axes_from_traces(&read_traces(&csv, None).unwrap(), &MeasureConfig::default()).unwrap();
//! let axis = &m.axes.axes[0];
//! assert!((axis.direction.z - 1.0).abs() < 1e-12);      // counter-clockwise: +z
//! assert!(axis.point.unwrap().coords.xy().norm() < 1e-12);
//! ```

mod error;
mod fit_joints;
mod note;
mod read_traces;
mod simulate;

pub use error::MeasureError;
pub use fit_joints::{JointFit, MeasureConfig, Measured, axes_from_traces};
pub use note::MeasureNote;
pub use read_traces::{TraceJoint, TracePoint, Traces, read_traces};
pub use simulate::{Simulation, simulate, to_csv};
