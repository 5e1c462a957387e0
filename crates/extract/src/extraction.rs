//! What the engine returns: the table, its frames, warnings, choices and verification.

use crate::Pose;
use crate::choice::Choice;
use crate::table::DhTable;
use crate::verify::Verification;
use crate::warning::Warning;
use dhx_geom::Tolerance;

/// A verified extraction.
#[derive(Debug, Clone)]
pub struct Extraction {
    /// The DH table.
    pub table: DhTable,
    /// The DH frames in world coordinates at the home pose: standard frames 1..=n+1, or
    /// modified frames 0..=n.
    pub frames: Vec<Pose>,
    /// Warnings about degenerate or ill-conditioned geometry.
    pub warnings: Vec<Warning>,
    /// Every arbitrary choice made, in order, so users can see why a sign or offset is what
    /// it is ([`Extraction::choice_texts`] words them).
    pub choices: Vec<Choice>,
    /// How well the table reproduces its input.
    pub verification: Verification,
    /// The model size (m) the linear tolerance was scaled by.
    pub scale: f64,
    /// The model's tolerance: what every row takes as zero and as parallel unless its axes'
    /// own bounds raise it ([`crate::AxisTolerance`]).
    pub tolerance: Tolerance,
    /// Each row's tolerance (the model's, or its axes' own bounds where larger), as the
    /// rows: row i classifies axes i and i+1, the last row places the tool.
    pub row_tolerances: Vec<Tolerance>,
}

impl Extraction {
    /// The choices in words, naming the joints.
    pub fn choice_texts(&self) -> Vec<String> {
        let names: Vec<&str> = self.table.rows.iter().map(|r| r.name.as_str()).collect();
        self.choices.iter().map(|c| c.describe(&names)).collect()
    }
}
