//! Everything the caller may choose about an extraction, with documented defaults.

/// Which DH convention the table is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Convention {
    /// Standard (distal) DH: `A_i = Rz(θ) Tz(d) Tx(a) Rx(α)`, frame i+1 on axis i+1.
    #[default]
    Standard,
    /// Modified (proximal, Craig) DH: `A_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`,
    /// frame i on axis i.
    Modified,
}

impl Convention {
    /// `"standard"` or `"modified"`, as in the machine formats.
    pub fn as_str(self) -> &'static str {
        match self {
            Convention::Standard => "standard",
            Convention::Modified => "modified",
        }
    }
}

/// The rule that fixes the sense of each X axis where geometry leaves it free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum XRule {
    /// The sense that puts the home joint angle θ in (−90°, 90°] (exactly ±90° within the
    /// angular tolerance counts as +90°); `a` may then be negative. This reproduces most
    /// published tables, whose home angles are 0.
    #[default]
    HomeZero,
    /// The paper's rule: X points from axis i to axis i+1 (so `a ≥ 0`), and for intersecting
    /// axes `X = z_i × z_{i+1}` (so `α ∈ (0, π)`).
    APositive,
}

/// What to do with consecutive axes that are nearly but not exactly parallel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NearParallel {
    /// Plain DH rows (with their possibly huge d) and a warning.
    #[default]
    Warn,
    /// Hayati's parameterisation for such rows: `d = 0` and a rotation β about Y.
    /// Standard convention only.
    Hayati,
}

/// Tolerances. Linear ones are relative to the model size unless given absolutely.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToleranceConfig {
    /// Directions closer than this (rad) to parallel are parallel. Default 1e-9: exact input
    /// (a file of f64 numbers) is classified exactly; raise it to treat nearly parallel
    /// axes as parallel.
    pub angular: f64,
    /// Distances below `relative × model size` count as zero. Default 1e-9.
    pub relative: f64,
    /// An absolute linear tolerance (m) that replaces the relative one.
    pub absolute: Option<f64>,
    /// Below this angle (rad) from parallel, and above `angular`, a pair is "nearly
    /// parallel": warned about (or given Hayati rows). Default 1° (0.01745 rad), where the
    /// common normal of axes 0.1 m apart already lies 5.7 m away.
    pub near_parallel: f64,
}

impl Default for ToleranceConfig {
    fn default() -> Self {
        Self {
            angular: 1e-9,
            relative: 1e-9,
            absolute: None,
            near_parallel: 1f64.to_radians(),
        }
    }
}

/// The options of one extraction.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Config {
    /// The convention of the table.
    pub convention: Convention,
    /// The sense rule for X axes.
    pub x_rule: XRule,
    /// Nearly parallel axes: warn, or use Hayati rows.
    pub near_parallel: NearParallel,
    /// Tolerances.
    pub tolerance: ToleranceConfig,
    /// How many seeded random joint positions the verification samples. Default 0 means 8.
    pub verify_samples: usize,
}

impl Config {
    pub(crate) fn samples(&self) -> usize {
        if self.verify_samples == 0 {
            8
        } else {
            self.verify_samples
        }
    }
}
