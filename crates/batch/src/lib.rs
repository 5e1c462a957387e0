//! `dhx batch`: many robots in one call, for CI jobs that must fail when a kinematic
//! parameter moves.
//!
//! [`discover`] finds the robots under some paths (URDFs, traces, axes files); [`run_batch`]
//! extracts and verifies them in parallel, each independently, and compares each with its
//! expected DH document ([`compare`]: parameter by parameter, then whether the forward
//! kinematics differ or only the representation); [`BatchReport`] writes the JSON and JUnit
//! reports.

mod config;
mod diff;
mod discover;
mod report;
mod run;

pub use config::{
    BatchConfig, BatchError, CONFIG_FILE, ChainPick, ChainUsed, RobotRule, glob_match,
    stray_configs,
};
pub use diff::{Comparison, Difference, FK_SAMPLES, Tolerances, Verdict, compare};
pub use discover::{Found, discover};
pub use report::{BatchReport, Summary};
pub use run::{BatchOptions, RobotResult, Status, expected_path, run_batch};
