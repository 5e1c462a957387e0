//! Warnings: degenerate or ill-conditioned geometry the engine met, typed so that programs
//! can filter them, worded where they are raised.

/// What kind of thing a warning is about, for programs that filter warnings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum WarningKind {
    /// Consecutive axes nearly but not exactly parallel: DH is ill-conditioned.
    NearlyParallel,
    /// Consecutive axes collinear: their DH row is a choice, not geometry.
    Collinear,
    /// The tool point lies on the last axis.
    ToolOnAxis,
    /// No tool point or frame was given.
    NoTool,
    /// The model is implausibly large (a unit mistake?).
    ModelSize,
}

/// A warning: something degenerate or suspicious the user should know about.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// The 0-based row it concerns, if any.
    pub joint: Option<usize>,
    /// What kind of warning.
    pub kind: WarningKind,
    /// The message, naming joints and values.
    pub message: String,
}
