//! A measured table against a nominal one: parameter deviations, and how far apart the two
//! robots put the measured target.

use crate::engine::MAX_COORDINATE;
use crate::sample::SplitMix64;
use crate::verify::{JointRange, ranges, sample_joints};
use crate::{DhTable, ExtractError};
use dhx_geom::register_points;
use nalgebra::{Point3, Vector3};

/// One row's deviation, measured minus nominal (angles wrapped to (−π, π]).
#[derive(Debug, Clone, PartialEq)]
pub struct RowDeviation {
    /// The measured row's name.
    pub name: String,
    /// Δθ (rad).
    pub theta: f64,
    /// Δd (m).
    pub d: f64,
    /// Δa (m).
    pub a: f64,
    /// Δα (rad).
    pub alpha: f64,
}

/// How a measured table differs from a nominal one.
#[derive(Debug, Clone, PartialEq)]
pub struct TableComparison {
    /// Row by row.
    pub rows: Vec<RowDeviation>,
    /// Largest distance between the two robots' target positions over the samples (m).
    pub position_max: f64,
    /// RMS of that distance (m).
    pub position_rms: f64,
    /// Joint positions compared.
    pub samples: usize,
    /// The target's position in the nominal tip frame, as the registration found it (m).
    pub target: Vector3<f64>,
}

fn wrap(a: f64) -> f64 {
    let w =
        (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        std::f64::consts::PI
    } else {
        w
    }
}

/// Compares `measured` (whose tip is the measured target, in the measuring device's frame)
/// with `nominal` (in the robot's own base frame, tip at its flange or tool).
///
/// The two frames and the target's place on the nominal tip are unknown to each other, so
/// the comparison first finds them: the rigid motion device → base and the target offset
/// that best map the measured target positions onto the nominal robot's, over the home
/// pose and `samples` seeded random joint positions (alternating Kabsch registration and a
/// linear solve for the offset). What remains is the kinematic difference.
///
/// # Errors
/// [`ExtractError::Unsupported`] when the tables differ in convention or row count.
pub fn compare_tables(
    measured: &DhTable,
    nominal: &DhTable,
    samples: usize,
    scale: f64,
) -> Result<TableComparison, ExtractError> {
    if measured.convention != nominal.convention || measured.rows.len() != nominal.rows.len() {
        return Err(ExtractError::Unsupported(format!(
            "the nominal table has {} {} rows, the measured one {} {} rows",
            nominal.rows.len(),
            nominal.convention.as_str(),
            measured.rows.len(),
            measured.convention.as_str()
        )));
    }
    // a length beyond the engine's limit on coordinates (1e6 m) makes the comparison's poses
    // overflow to inf and NaN: it is refused by name, as the engine refuses such an axis
    for (what, table) in [("nominal", nominal), ("measured", measured)] {
        let lengths = table
            .rows
            .iter()
            .flat_map(|r| [(r.d, "d", &r.name), (r.a, "a", &r.name)])
            .map(|(v, p, n)| (v.abs(), format!("the {what} table's {p} of joint {n}")))
            .chain([
                (
                    table.base.translation.vector.norm(),
                    format!("the {what} table's base offset"),
                ),
                (
                    table.tool.translation.vector.norm(),
                    format!("the {what} table's tool offset"),
                ),
            ]);
        for (length, what) in lengths {
            if length.is_nan() || length > MAX_COORDINATE {
                return Err(ExtractError::TooLong {
                    what,
                    length,
                    limit: MAX_COORDINATE,
                });
            }
        }
    }
    let rows = measured
        .rows
        .iter()
        .zip(&nominal.rows)
        .map(|(m, n)| RowDeviation {
            name: m.name.clone(),
            theta: wrap(m.theta - n.theta),
            d: m.d - n.d,
            a: m.a - n.a,
            alpha: wrap(m.alpha - n.alpha),
        })
        .collect();
    let joints: Vec<JointRange> = ranges(nominal);
    let mut rng = SplitMix64::new(0x00c0_ffee);
    let mut q = vec![0.0; joints.len()];
    let mut measured_points = Vec::with_capacity(samples + 1);
    let mut nominal_poses = Vec::with_capacity(samples + 1);
    for k in 0..=samples {
        if k > 0 {
            sample_joints(&mut rng, &joints, scale, &mut q);
        }
        measured_points.push(Point3::from(measured.fk(&q).translation.vector));
        nominal_poses.push(nominal.fk(&q));
    }
    let mut target = Vector3::zeros();
    let mut mapped = measured_points.clone();
    for _ in 0..100 {
        let goal: Vec<Point3<f64>> = nominal_poses
            .iter()
            .map(|t| t * Point3::from(target))
            .collect();
        let Some((r, t)) = register_points(&measured_points, &goal) else {
            break;
        };
        mapped = measured_points.iter().map(|p| r * p + t).collect();
        let next = nominal_poses
            .iter()
            .zip(&mapped)
            .fold(Vector3::zeros(), |s, (pose, p)| {
                s + pose.inverse_transform_point(p).coords
            })
            / mapped.len() as f64;
        let moved = (next - target).norm();
        target = next;
        if moved <= 1e-15 * (1.0 + scale) {
            break;
        }
    }
    let dist: Vec<f64> = nominal_poses
        .iter()
        .zip(&mapped)
        .map(|(pose, p)| (pose * Point3::from(target) - p).norm())
        .collect();
    let position_max = dist.iter().copied().fold(0.0, f64::max);
    let position_rms = (dist.iter().map(|d| d * d).sum::<f64>() / dist.len() as f64).sqrt();
    Ok(TableComparison {
        rows,
        position_max,
        position_rms,
        samples: dist.len(),
        target,
    })
}
