//! What a mesh fit can be trusted to: the precision of f32 vertices, the residual at which
//! features agree with the cleanest of their family, and the residual that is warned of.

use nalgebra::Point3;

/// The precision of a mesh vertex relative to its coordinates: file formats store f32
/// (binary STL, glTF; text formats rarely write more digits), half an f32 ulp.
const VERTEX_PRECISION: f64 = f32::EPSILON as f64 / 2.0;

/// A fitted axis' 1σ (direction rad, position m at `point`) with the data's own precision
/// added: a fit's covariance sees the vertices' scatter about their circles, not what all of
/// a part's vertices share (its node transform rounded to f32 tilts and moves them
/// together, by about [`VERTEX_PRECISION`] in angle and that times the size of the
/// coordinates, here the axis point's distance from the origin plus the circles' radius).
/// On the bundled PUMA 560 GLB the fit alone stated 1.7–2.6e-9 m against offsets of
/// 5–9e-8 m (30–40 of its σ).
pub(crate) fn with_vertex_precision(
    (direction, position): (f64, f64),
    point: &Point3<f64>,
    radius: f64,
) -> (f64, f64) {
    let floor = VERTEX_PRECISION * (point.coords.norm() + radius.abs());
    (direction.hypot(VERTEX_PRECISION), position.hypot(floor))
}

/// A feature agrees with its family when its relative residual (over its radius) is within
/// this factor of the cleanest feature's, or below [`CLEAN_FLOOR`]: a rim cut into arcs by
/// material crossing a mating face, fitted as one circle, has a residual orders of magnitude
/// above the clean rims' and would pull the axis by it.
pub(crate) const CLEAN_FACTOR: f64 = 10.0;

/// Relative residuals below this always agree: ten times an f32 export's own precision.
pub(crate) const CLEAN_FLOOR: f64 = 1e-6;

/// Whether a circle of residual `rms` and `radius` centred at `center` agrees with a family
/// whose cleanest feature's relative residual is `cleanest`: within [`CLEAN_FACTOR`] of it
/// over its radius, under [`CLEAN_FLOOR`] of its radius, or within ten times what f32
/// vertices allow at its coordinates (an absolute amount: a 2 mm hole half a metre from the
/// origin has a residual of 1e-6 of its radius from rounding alone).
pub(crate) fn agrees(rms: f64, radius: f64, center: &Point3<f64>, cleanest: f64) -> bool {
    let rounding = 10.0 * VERTEX_PRECISION * (center.coords.norm() + radius.abs());
    rms <= (CLEAN_FACTOR * cleanest * radius)
        .max(CLEAN_FLOOR * radius)
        .max(rounding)
}

/// A joint's fit whose residual over its largest radius exceeds this is far worse than its
/// data's precision (f32 vertices: 6e-8), and is warned of.
pub const POOR_FIT: f64 = 1e-5;
