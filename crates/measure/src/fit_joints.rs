//! From traced points to joint axes: a robust geometric fit per joint, the axis sense from
//! the commanded values, uncertainties, and the home position of the target as tool point.

use crate::MeasureError;
use crate::note::MeasureNote;
use crate::read_traces::{TraceJoint, TracePoint, Traces};
use dhx_extract::{JointAxis, JointKind, RobotAxes, Tool};
use dhx_geom::orthonormal_basis;
use dhx_geom::{Circle, FittedLine, circle_through, fit_circle, fit_line, refine_circle_until};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Options of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasureConfig {
    /// Joints (names as in the file, or `J<k>` / `<k>` for numbered ones) that are prismatic.
    pub prismatic: Vec<String>,
    /// Arcs spanning less than this (rad) get a warning with the axis uncertainty. Default 45°.
    pub short_arc: f64,
    /// Seed of the robust step's random samples (fixed: results are reproducible).
    pub seed: u64,
}

impl Default for MeasureConfig {
    fn default() -> Self {
        Self {
            prismatic: Vec::new(),
            short_arc: 45f64.to_radians(),
            seed: 0x0d4c_7ace,
        }
    }
}

/// What the fit of one joint found.
#[derive(Debug, Clone, PartialEq)]
pub struct JointFit {
    /// The joint.
    pub name: String,
    /// Revolute (circle) or prismatic (line).
    pub kind: JointKind,
    /// Points used.
    pub points: usize,
    /// File lines of the points rejected as outliers.
    pub rejected_lines: Vec<u64>,
    /// Radius of the traced circle (m); `None` for prismatic joints.
    pub radius: Option<f64>,
    /// RMS distance of the used points from the fitted circle or line (m).
    pub rms: f64,
    /// The motion traced: arc angle (rad) or travel (m).
    pub span: f64,
    /// Standard uncertainty of the axis direction (rad).
    pub sigma_direction: f64,
    /// Standard uncertainty of the axis position across the axis (m).
    pub sigma_position: f64,
    /// Measured motion over commanded motion (1 for a controller whose q is right), when
    /// the file has `q`.
    pub q_ratio: Option<f64>,
}

/// Joint axes measured from traces.
#[derive(Debug, Clone)]
pub struct Measured {
    /// The axes (device frame, metres) and the home target position as tool point.
    pub axes: RobotAxes,
    /// One fit per joint.
    pub fits: Vec<JointFit>,
    /// Short arcs, rejected points, disagreeing q, assumed home positions.
    pub warnings: Vec<MeasureNote>,
}

/// Most points the least-median-of-squares search looks at: beyond this the median is no
/// better determined, and the search would cost time in proportion to the rows.
const LMEDS_SAMPLE: usize = 2000;

/// Most distinct points the robust fit and its refits see: beyond this they run on an
/// evenly spaced sample, and one last refinement takes every point the sample's circle
/// keeps. 20,000 points fix σ to 0.5%, and the outlier threshold with it.
const FIT_SAMPLE: usize = 20_000;

/// Points farther than this many standard deviations from the fit are outliers: for a
/// residual of two Gaussian components (across the circle's plane and radially) 99.9% of
/// good points lie within √χ²₂(0.999) = 3.72 σ.
const OUTLIER_SIGMAS: f64 = 3.72;

/// Median of χ²₂, to turn a median squared distance into σ².
const MEDIAN_CHI2_2: f64 = 1.386_294_361_119_890_6;

/// LMedS, then refit and re-flag: the circle of the points, robust to a minority of
/// outliers. Returns the circle and which points it kept.
fn robust_circle(
    points: &[Point3<f64>],
    rng: &mut ChaCha8Rng,
    exact: bool,
) -> Result<(Circle, Vec<bool>), String> {
    let m = points.len();
    let fit = |pts: &[Point3<f64>]| fit_circle(pts).map_err(|e| e.to_string());
    if m < 7 {
        return Ok((fit(points)?, vec![true; m]));
    }
    // the least median of squares is found on at most LMEDS_SAMPLE points, evenly spaced
    // through the rows (a trace is in acquisition order, so they span the whole arc); the
    // refits below use every point
    let sample: Vec<Point3<f64>> = if m > LMEDS_SAMPLE {
        (0..LMEDS_SAMPLE)
            .map(|k| points[k * m / LMEDS_SAMPLE])
            .collect()
    } else {
        points.to_vec()
    };
    let s = sample.len();
    let mut best: Option<(f64, Point3<f64>, Vector3<f64>, f64)> = None;
    let mut d2 = vec![0.0; s];
    let mut others: Vec<f64> = Vec::with_capacity(s);
    for _ in 0..400 {
        let (a, b, c) = (
            rng.random_range(0..s),
            rng.random_range(0..s),
            rng.random_range(0..s),
        );
        if a == b || b == c || a == c {
            continue;
        }
        let Some((center, normal, radius)) = circle_through(&sample[a], &sample[b], &sample[c])
        else {
            continue;
        };
        for (d, p) in d2.iter_mut().zip(&sample) {
            let v = p - center;
            let h = v.dot(&normal);
            let rho = (v - normal * h).norm();
            *d = h * h + (rho - radius) * (rho - radius);
        }
        // the median of the other points: the three that define the circle are exact zeros
        others.clear();
        others.extend(
            d2.iter()
                .enumerate()
                .filter(|(k, _)| *k != a && *k != b && *k != c)
                .map(|(_, d)| *d),
        );
        let mid = others.len() / 2;
        let med = *others.select_nth_unstable_by(mid, f64::total_cmp).1;
        if best.is_none_or(|b| med < b.0) {
            best = Some((med, center, normal, radius));
        }
    }
    let Some((med, center, normal, radius)) = best else {
        return Ok((fit(points)?, vec![true; m]));
    };
    let floor = 1e-12 * (1.0 + center.coords.norm() + radius);
    // Rousseeuw and Leroy's small-sample correction of the median scale
    let sigma = (1.0 + 5.0 / (s as f64 - 3.0)) * (med / MEDIAN_CHI2_2).sqrt();
    let seed = Circle {
        center,
        normal,
        radius,
        rms: sigma,
        sigma_direction: 0.0,
        sigma_position: 0.0,
        sigma_radius: 0.0,
    };
    let mut keep = within(&seed, points, sigma, floor);
    let mut circle = seed;
    let mut used = Vec::new();
    for _ in 0..5 {
        kept_on_circle(points, &keep, &mut used)?;
        // a sample's circle only starts the full fit: a step of a thousandth of its
        // position uncertainty (σ / √n) is enough there
        let enough = if exact {
            0.0
        } else {
            1e-3 * circle.rms / (used.len() as f64).sqrt()
        };
        circle = refine_circle_until(&used, circle.center, circle.normal, circle.radius, enough)
            .map_err(|e| e.to_string())?;
        let next = within(&circle, points, point_sigma(circle.rms, used.len()), floor);
        if next == keep {
            break;
        }
        keep = next;
    }
    Ok((circle, keep))
}

/// [`robust_circle`] of many points: on an evenly spaced sample of [`FIT_SAMPLE`], then
/// refined over every point within the outlier threshold (until a step is a hundredth of
/// the full fit's expected uncertainty), and again while the threshold of the new circle
/// keeps another set.
fn robust_circle_of_many(points: &[Point3<f64>], rng: &mut ChaCha8Rng) -> Result<Circle, String> {
    let m = points.len();
    if m <= FIT_SAMPLE {
        return robust_circle(points, rng, true).map(|c| c.0);
    }
    let sample: Vec<Point3<f64>> = (0..FIT_SAMPLE)
        .map(|k| points[k * m / FIT_SAMPLE])
        .collect();
    let (mut c, _) = robust_circle(&sample, rng, false)?;
    // the uncertainty of a fit of n points scales as 1/√n: how far from the sample's
    // circle the full fit can be
    let sample_sigmas = (
        c.sigma_position,
        c.sigma_direction * c.radius,
        c.sigma_radius,
    );
    let floor = 1e-12 * (1.0 + c.center.coords.norm() + c.radius);
    let mut keep: Vec<bool> = Vec::new();
    let mut used = Vec::new();
    // the fit and the rows it keeps must agree: refit until the kept set is the one the
    // circle keeps (as fit_joint will flag the rows: σ from the distinct points' count)
    for _ in 0..4 {
        let next = within(&c, points, point_sigma(c.rms, m), floor);
        if next == keep {
            break;
        }
        keep = next;
        kept_on_circle(points, &keep, &mut used)?;
        let finest = sample_sigmas.0.min(sample_sigmas.1).min(sample_sigmas.2);
        // Gauss-Newton on a circle converges at about the residual-to-radius ratio a step
        // (1e-4 for 20 um on 0.2 m): after a step of 1% of the full fit's uncertainty what
        // is left is orders below it
        let enough = 1e-2 * finest * (FIT_SAMPLE as f64 / used.len() as f64).sqrt();
        c = refine_circle_until(&used, c.center, c.normal, c.radius, enough)
            .map_err(|e| e.to_string())?;
    }
    Ok(c)
}

/// σ of one coordinate of a point's residual, from a circle fit's RMS over `n` points (two
/// residuals a point, six parameters).
fn point_sigma(rms: f64, n: usize) -> f64 {
    let n = n as f64;
    rms * (2.0 * n / (2.0 * n - 6.0).max(1.0)).sqrt() / 2f64.sqrt()
}

/// Which points lie within the outlier threshold of `circle` (`sigma` per coordinate, never
/// under `floor`).
fn within(circle: &Circle, points: &[Point3<f64>], sigma: f64, floor: f64) -> Vec<bool> {
    let limit = (OUTLIER_SIGMAS * sigma).max(floor);
    points.iter().map(|p| circle.distance(p) <= limit).collect()
}

/// The points flagged `true` in `keep`, at least the three a circle needs.
fn kept_on_circle(
    points: &[Point3<f64>],
    keep: &[bool],
    used: &mut Vec<Point3<f64>>,
) -> Result<(), String> {
    // one vector for every refit of a joint: each fresh one faulted in its pages again
    flagged_into(points, keep, used);
    if used.len() < 3 {
        return Err(format!(
            "only {} of {} points agree on one circle",
            used.len(),
            points.len()
        ));
    }
    Ok(())
}

/// The items flagged `true` in `keep`, in a vector of exactly their number: a collected
/// filter grows by doubling, and each step copied its millions of points into fresh pages.
fn flagged<T: Copy>(items: &[T], keep: &[bool]) -> Vec<T> {
    let mut out = Vec::new();
    flagged_into(items, keep, &mut out);
    out
}

/// [`flagged`] into `out`, whose room is kept for the next call.
fn flagged_into<T: Copy>(items: &[T], keep: &[bool], out: &mut Vec<T>) {
    out.clear();
    out.reserve(keep.iter().filter(|k| **k).count());
    out.extend(items.iter().zip(keep).filter(|k| *k.1).map(|k| *k.0));
}

/// Iterative rejection for lines (σ from the RMS of the kept points).
fn robust_line(points: &[Point3<f64>]) -> Result<(FittedLine, Vec<bool>), String> {
    let mut keep = vec![true; points.len()];
    let mut line = fit_line(points).map_err(|e| e.to_string())?;
    for _ in 0..5 {
        let floor = 1e-12 * (1.0 + line.point.coords.norm());
        let next: Vec<bool> = points
            .iter()
            .map(|p| {
                let d = (p - line.point).cross(&line.direction).norm();
                d <= (OUTLIER_SIGMAS * line.rms / 2f64.sqrt()).max(floor)
            })
            .collect();
        if next == keep {
            break;
        }
        keep = next;
        let used = flagged(points, &keep);
        line = fit_line(&used).map_err(|e| e.to_string())?;
    }
    Ok((line, keep))
}

fn is_prismatic(cfg: &MeasureConfig, name: &str, index: usize) -> bool {
    cfg.prismatic.iter().any(|p| {
        p == name || p.parse::<usize>().ok() == Some(index + 1) || *p == format!("J{}", index + 1)
    })
}

/// The points in the order of increasing motion: by q when every point has one, else as
/// the rows come.
fn ordered(points: &[TracePoint], keep: &[bool]) -> Vec<TracePoint> {
    let mut used = flagged(points, keep);
    let by_q = |a: &TracePoint, b: &TracePoint| a.q.unwrap_or(0.0).total_cmp(&b.q.unwrap_or(0.0));
    if used.iter().all(|p| p.q.is_some()) && !used.is_sorted_by(|a, b| by_q(a, b).is_le()) {
        used.sort_by(by_q);
    }
    used
}

fn fit_joint(
    joint: &TraceJoint,
    index: usize,
    cfg: &MeasureConfig,
    rng: &mut ChaCha8Rng,
    warnings: &mut Vec<MeasureNote>,
) -> Result<(JointAxis, JointFit), MeasureError> {
    let name = &joint.name;
    let err = |why: String| MeasureError::Joint {
        joint: name.clone(),
        why,
    };
    let m = joint.points.len();
    let prismatic = is_prismatic(cfg, name, index);
    let needed = if prismatic { 2 } else { 3 };
    if m < needed {
        return Err(err(format!(
            "{m} point(s) are too few: a {} joint needs at least {needed}",
            if prismatic { "prismatic" } else { "revolute" }
        )));
    }
    let pts: Vec<Point3<f64>> = joint.points.iter().map(|p| p.point).collect();
    let has_q = joint.points.iter().all(|p| p.q.is_some());
    let (axis, fit) = if prismatic {
        let (line, keep) = robust_line(&pts).map_err(err)?;
        let seq = ordered(&joint.points, &keep);
        let (first, last) = (seq[0], seq[seq.len() - 1]);
        let travel = (last.point - first.point).dot(&line.direction);
        let dir = if travel < 0.0 {
            -line.direction
        } else {
            line.direction
        };
        let span = travel.abs();
        let q_ratio = match (has_q, first.q, last.q) {
            (true, Some(a), Some(b)) if b > a => Some(span / (b - a)),
            _ => None,
        };
        let n = seq.len() as f64;
        let sigma_direction = if span > 0.0 {
            line.rms * (12.0 / n).sqrt() / span
        } else {
            f64::INFINITY
        };
        (
            JointAxis::prismatic(name.clone(), Some(line.point), dir),
            JointFit {
                name: name.clone(),
                kind: JointKind::Prismatic,
                points: seq.len(),
                rejected_lines: rejected(&joint.points, &keep),
                radius: None,
                rms: line.rms,
                span,
                sigma_direction,
                sigma_position: line.rms / n.sqrt(),
                q_ratio,
            },
        )
    } else {
        // repeated positions (a tracker logging while the joint holds still) would make any
        // circle through them look perfect to the robust step: it sees each position once
        let (distinct, _) = dhx_geom::weld_points(&pts, 1e-12 * typical_size(&pts));
        let circle = robust_circle_of_many(&distinct, rng).map_err(err)?;
        // every row is kept or rejected by its distance from that circle
        let floor = 1e-12 * (1.0 + circle.center.coords.norm() + circle.radius);
        let keep = within(
            &circle,
            &pts,
            point_sigma(circle.rms, distinct.len()),
            floor,
        );
        if circle.radius <= (10.0 * circle.rms).max(1e-9) {
            return Err(err(format!(
                "the traced circle has radius {:.3e} m: the target lies on this joint's axis; fix it off every axis",
                circle.radius
            )));
        }
        let seq = ordered(&joint.points, &keep);
        let (e1, e2) = orthonormal_basis(&circle.normal);
        let angle = |p: &Point3<f64>| {
            let d = p - circle.center;
            d.dot(&e2).atan2(d.dot(&e1))
        };
        let mut sweep = 0.0;
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        let mut angles = seq.iter().map(|p| angle(&p.point));
        let mut previous = angles.next().unwrap_or(0.0);
        for at in angles {
            let mut step = at - previous;
            previous = at;
            step = (step + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            sweep += step;
            lo = lo.min(sweep);
            hi = hi.max(sweep);
        }
        let normal = if sweep < 0.0 {
            -circle.normal
        } else {
            circle.normal
        };
        let span = hi - lo;
        let q_ratio = match (
            has_q,
            seq.first().and_then(|p| p.q),
            seq.last().and_then(|p| p.q),
        ) {
            (true, Some(a), Some(b)) if b > a => Some(sweep.abs() / (b - a)),
            _ => None,
        };
        if span < cfg.short_arc {
            warnings.push(MeasureNote::ShortArc {
                joint: name.clone(),
                span,
                sigma_direction: circle.sigma_direction,
                sigma_position: circle.sigma_position,
            });
        }
        (
            JointAxis::revolute(name.clone(), circle.center, normal),
            JointFit {
                name: name.clone(),
                kind: JointKind::Revolute,
                points: seq.len(),
                rejected_lines: rejected(&joint.points, &keep),
                radius: Some(circle.radius),
                rms: circle.rms,
                span,
                sigma_direction: circle.sigma_direction,
                sigma_position: circle.sigma_position,
                q_ratio,
            },
        )
    };
    if !fit.rejected_lines.is_empty() {
        warnings.push(MeasureNote::Outliers {
            joint: name.clone(),
            lines: fit.rejected_lines.clone(),
        });
    }
    if let Some(r) = fit.q_ratio
        && (r - 1.0).abs() > 0.05
    {
        warnings.push(MeasureNote::MotionRatio {
            joint: name.clone(),
            ratio: r,
        });
    }
    Ok((axis, fit))
}

/// The median distance of the points from the origin (at least 1 m): the scale of the
/// weld's tolerance, which one wild coordinate (a row at 1e300 m) must not set.
fn typical_size(points: &[Point3<f64>]) -> f64 {
    let step = points.len().div_ceil(1001).max(1);
    let mut norms: Vec<f64> = points
        .iter()
        .step_by(step)
        .map(|p| p.coords.norm())
        .collect();
    if norms.is_empty() {
        return 1.0;
    }
    let mid = norms.len() / 2;
    let (_, median, _) = norms.select_nth_unstable_by(mid, f64::total_cmp);
    median.max(1.0)
}

fn rejected(points: &[TracePoint], keep: &[bool]) -> Vec<u64> {
    points
        .iter()
        .zip(keep)
        .filter(|t| !*t.1)
        .map(|t| t.0.line)
        .collect()
}

/// The largest distance of a point from the points' mean (0 for none).
fn spread_from_mean(points: &[Point3<f64>]) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let mean = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / points.len() as f64;
    points
        .iter()
        .map(|p| (p.coords - mean).norm())
        .fold(0.0, f64::max)
}

/// Fits every joint's axis and finds the target's home position (the tool point).
///
/// Axis sense: rotation (or travel) with increasing q — or, without q, along the rows — is
/// positive about (along) the direction, so the DH sign matches the controller.
///
/// # Errors
/// A joint with too few points, collinear points, a target on its axis, or a `--prismatic`
/// name that is not a joint.
pub fn axes_from_traces(traces: &Traces, cfg: &MeasureConfig) -> Result<Measured, MeasureError> {
    for p in &cfg.prismatic {
        let known = traces.joints.iter().enumerate().any(|(i, j)| {
            *p == j.name || p.parse::<usize>().ok() == Some(i + 1) || *p == format!("J{}", i + 1)
        });
        if !known {
            return Err(MeasureError::UnknownJoint(p.clone()));
        }
    }
    // joints are fitted side by side, each with its own stream of the seeded generator, so
    // the result does not depend on the number of threads
    type Fitted = (JointAxis, JointFit, Vec<MeasureNote>);
    let fitted: Vec<Result<Fitted, MeasureError>> = traces
        .joints
        .par_iter()
        .enumerate()
        .map(|(i, joint)| {
            let mut rng = ChaCha8Rng::seed_from_u64(cfg.seed);
            rng.set_stream(i as u64);
            let mut notes = Vec::new();
            fit_joint(joint, i, cfg, &mut rng, &mut notes).map(|(a, f)| (a, f, notes))
        })
        .collect();
    let mut warnings = traces.notes.clone();
    let mut axes = Vec::new();
    let mut fits = Vec::new();
    for r in fitted {
        let (axis, fit, notes) = r?;
        axes.push(axis);
        fits.push(fit);
        warnings.extend(notes);
    }
    // Each joint's rows at q = 0 must be one position (the home pose): several distinct ones
    // mean a q column that does not move with the joint.
    for (joint, fit) in traces.joints.iter().zip(&fits) {
        let home: Vec<Point3<f64>> = joint
            .points
            .iter()
            .filter(|p| p.q.is_some_and(|q| q.abs() <= 1e-12))
            .map(|p| p.point)
            .collect();
        let spread = spread_from_mean(&home);
        if spread > 10.0 * fit.rms + 1e-9 {
            warnings.push(MeasureNote::HomeSpread {
                joint: joint.name.clone(),
                spread,
            });
        }
    }
    // The target at the home pose: rows with q = 0 (every joint starts from home), averaged;
    // without q, the first row of the first joint.
    let home: Vec<Point3<f64>> = traces
        .joints
        .iter()
        .flat_map(|j| j.points.iter())
        .filter(|p| p.q.is_some_and(|q| q.abs() <= 1e-12))
        .map(|p| p.point)
        .collect();
    let tool = if home.is_empty() {
        warnings.push(MeasureNote::NoHomeRow);
        traces.joints[0].points[0].point
    } else {
        Point3::from(home.iter().fold(Vector3::zeros(), |s, p| s + p.coords) / home.len() as f64)
    };
    Ok(Measured {
        axes: RobotAxes {
            axes,
            tool: Tool::Point(tool),
        },
        fits,
        warnings,
    })
}
