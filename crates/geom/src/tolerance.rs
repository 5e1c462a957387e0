/// The two thresholds that decide how a pair of lines is classified.
///
/// They are separate because they measure different things: `angular` (radians) is the
/// largest angle between two directions that still counts as parallel, `linear` (the length
/// unit of the points, metres in dhx) the largest distance that still counts as zero. The
/// caller scales `linear` to the model (dhx: a relative tolerance times the model size), so a
/// robot drawn in millimetres and one drawn in metres are classified alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest angle (rad) between two directions that counts as parallel.
    pub angular: f64,
    /// Largest distance (length unit of the points) that counts as zero.
    pub linear: f64,
}

impl Tolerance {
    /// A tolerance from its two thresholds (radians and length).
    pub const fn new(angular: f64, linear: f64) -> Self {
        Self { angular, linear }
    }
}
