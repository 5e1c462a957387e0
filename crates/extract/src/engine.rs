//! The engine's top level: validate, place frames, read off the table, verify.

use crate::config::{Config, Convention, NearParallel};
use crate::extraction::Extraction;
use crate::frames::{Frame, Placement, place};
use crate::pose::{angle_about, frame};
use crate::table::{DhRow, DhTable};
use crate::verify::verify;
use crate::warning::{Warning, WarningKind};
use crate::{ExtractError, Pose, RobotAxes, Tool};
use dhx_geom::{Line, Tolerance};
use nalgebra::Point3;

/// Points farther than this from the origin (m) are refused: no robot model means them, and
/// f64 keeps only about 1e-10 m of precision there.
pub const MAX_COORDINATE: f64 = 1.0e6;

/// The largest linear bound an axis may bring of its own ([`crate::AxisTolerance`]), as a
/// fraction of the model size.
const MAX_AXIS_BOUND: f64 = 1e-2;

/// Above this size (m) a model gets a warning about its length unit.
const LARGE_MODEL: f64 = 50.0;

impl Extraction {
    /// Checks the table against the source's own forward kinematics `source_fk` (tip pose in
    /// the source's world frame, for joint positions ordered as the rows: a prepared
    /// [`crate::ZChain`] or any `Fn(&[f64]) -> Pose`) at the home pose
    /// and `samples` seeded random joint positions within the joints' limits, and records
    /// the result in [`Extraction::verification`].
    ///
    /// # Errors
    /// [`ExtractError::VerificationFailed`] when the errors exceed the verification limits.
    pub fn check_source(
        mut self,
        source_fk: &dyn crate::Kinematics,
        samples: usize,
    ) -> Result<Self, ExtractError> {
        let table = &self.table;
        let kinematics = table.kinematics();
        let check = crate::verify::compare_fk(
            &crate::verify::ranges(table),
            &kinematics,
            source_fk,
            samples,
            self.scale,
        );
        self.verification.source = Some(check);
        if self.verification.passed() {
            Ok(self)
        } else {
            Err(ExtractError::VerificationFailed(Box::new(self)))
        }
    }
}

/// Extracts the DH table of `robot`, verified.
///
/// # Errors
/// Bad input ([`ExtractError::NoAxes`], [`ExtractError::BadAxis`], …) or a table that does
/// not reproduce its input ([`ExtractError::VerificationFailed`], which carries the table).
pub fn extract(robot: &RobotAxes, cfg: &Config) -> Result<Extraction, ExtractError> {
    if robot.axes.is_empty() {
        return Err(ExtractError::NoAxes);
    }
    validate_config(cfg)?;
    if cfg.convention == Convention::Modified && cfg.near_parallel == NearParallel::Hayati {
        return Err(ExtractError::Unsupported(
            "Hayati rows are defined for the standard convention only".into(),
        ));
    }
    let scale = validate_and_scale(robot)?;
    validate_bounds(robot, cfg, scale)?;
    let linear = cfg
        .tolerance
        .absolute
        .unwrap_or(cfg.tolerance.relative * scale);
    let tol = Tolerance::new(cfg.tolerance.angular, linear);
    let mut placement = place(robot, cfg, &tol)?;
    if scale > LARGE_MODEL {
        placement.warnings.push(Warning {
            joint: None,
            kind: WarningKind::ModelSize,
            message: format!(
                "the model is {scale:.1} m across: lengths must be metres (millimetres? use --units mm)"
            ),
        });
    }
    let std_poses: Vec<Pose> = placement.frames.iter().map(to_pose).collect();
    let n = robot.axes.len();
    let tool_std = match robot.tool {
        Tool::Frame(f) => std_poses[n].inverse() * f,
        _ => Pose::identity(),
    };
    let (table, frames) = match cfg.convention {
        Convention::Standard => (standard(robot, &placement, &std_poses, tool_std), std_poses),
        Convention::Modified => modified(robot, &placement, &std_poses, tool_std),
    };
    let verification = verify(
        &table,
        robot,
        &placement.lines,
        cfg,
        &tol,
        &placement.tolerances,
        scale,
    );
    let Placement {
        warnings,
        choices,
        tolerances,
        ..
    } = placement;
    let out = Extraction {
        table,
        frames,
        warnings,
        choices,
        verification,
        scale,
        tolerance: tol,
        row_tolerances: tolerances,
    };
    if out.verification.passed() {
        Ok(out)
    } else {
        Err(ExtractError::VerificationFailed(Box::new(out)))
    }
}

fn to_pose(f: &Frame) -> Pose {
    frame(f.o, f.x, f.z)
}

/// A configuration built by hand (the command and the Python module check theirs): a NaN
/// or negative tolerance would make every comparison false, or true, without a word.
fn validate_config(cfg: &Config) -> Result<(), ExtractError> {
    let t = &cfg.tolerance;
    let fields = [
        ("angular tolerance", t.angular),
        ("relative tolerance", t.relative),
        ("absolute tolerance", t.absolute.unwrap_or(0.0)),
    ];
    for (what, value) in fields {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ExtractError::BadConfig {
                what,
                value,
                why: "a tolerance is a finite number at least 0",
            });
        }
    }
    if !(t.near_parallel.is_finite()
        && t.near_parallel >= 0.0
        && t.near_parallel < std::f64::consts::FRAC_PI_2)
    {
        return Err(ExtractError::BadConfig {
            what: "near-parallel threshold",
            value: t.near_parallel,
            why: "an angle from 0 to under 90 degrees (in radians)",
        });
    }
    Ok(())
}

/// The model size (m) that linear tolerances scale with: the diagonal of the bounding box of
/// the world origin, the axis points and the tool point, or 1 m where that is zero (a lone
/// axis through the origin has no length of its own). Non-finite points are skipped.
pub fn model_size(robot: &RobotAxes) -> f64 {
    let mut lo = Point3::origin();
    let mut hi = Point3::origin();
    let tool = match robot.tool {
        Tool::Point(p) => Some(p),
        Tool::Frame(f) => Some(Point3::from(f.translation.vector)),
        Tool::None => None,
    };
    for p in robot.axes.iter().filter_map(|a| a.point).chain(tool) {
        if p.coords.iter().all(|v| v.is_finite()) {
            lo = lo.inf(&p);
            hi = hi.sup(&p);
        }
    }
    let diag = (hi - lo).norm();
    if diag > 0.0 { diag } else { 1.0 }
}

/// Checks each axis' own bounds ([`crate::AxisTolerance`]) against what a table can be
/// placed and verified with in a model of `size` (m).
fn validate_bounds(robot: &RobotAxes, cfg: &Config, size: f64) -> Result<(), ExtractError> {
    for (i, axis) in robot.axes.iter().enumerate() {
        if let Some(t) = axis.tolerance {
            let bad = |why: String| ExtractError::ImpreciseAxis {
                index: i + 1,
                name: axis.name.clone(),
                angular: t.angular,
                linear: t.linear,
                why,
            };
            let numbers = [t.angular, t.linear];
            if !numbers.iter().all(|v| v.is_finite() && *v >= 0.0) {
                return Err(bad("bounds are finite numbers at least 0".into()));
            }
            // over these, a pair's relation and the verification limits would mean nothing:
            // two axes at their bounds reach the near-parallel threshold, and a hundredth of
            // the model is no longer a joint's place
            let max_angular = cfg.tolerance.near_parallel / 2.0;
            let max_linear = MAX_AXIS_BOUND * size;
            if t.angular > max_angular || t.linear > max_linear {
                return Err(bad(format!(
                    "over the {max_angular:.1e} rad (half the near-parallel threshold) and {max_linear:.1e} m ({MAX_AXIS_BOUND} of the model's size) a DH table can be placed and verified with; the fit is too poor to place a joint"
                )));
            }
        }
    }
    Ok(())
}

/// Checks every number and returns the model size: the diagonal of the bounding box of the
/// world origin, the axis points and the tool point (1 m if that is zero, e.g. a lone axis
/// through the origin, which has no length of its own).
fn validate_and_scale(robot: &RobotAxes) -> Result<f64, ExtractError> {
    let include = |p: &Point3<f64>, what: &dyn Fn() -> String| -> Result<(), ExtractError> {
        let dist = p.coords.norm();
        if dist > MAX_COORDINATE {
            return Err(ExtractError::TooFar {
                what: what(),
                distance: dist,
                limit: MAX_COORDINATE,
            });
        }
        Ok(())
    };
    for (i, axis) in robot.axes.iter().enumerate() {
        // Line::through validates finiteness and the direction length.
        Line::through(axis.point.unwrap_or_else(Point3::origin), axis.direction).map_err(
            |source| ExtractError::BadAxis {
                index: i + 1,
                name: axis.name.clone(),
                source,
            },
        )?;
        if let Some(p) = &axis.point {
            include(p, &|| format!("axis {} ({:?})'s point", i + 1, axis.name))?;
        }
    }
    match &robot.tool {
        Tool::None => {}
        Tool::Point(p) => {
            if !p.coords.iter().all(|v| v.is_finite()) {
                return Err(ExtractError::BadTool {
                    what: "point",
                    why: "a coordinate is not a finite number".into(),
                });
            }
            include(p, &|| "the tool point".into())?;
        }
        Tool::Frame(f) => {
            let m = f.to_homogeneous();
            if !m.iter().all(|v| v.is_finite()) {
                return Err(ExtractError::BadTool {
                    what: "frame",
                    why: "an entry is not a finite number".into(),
                });
            }
            let r = f.rotation.matrix();
            let err = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
            if err > 1e-6 || r.determinant() < 0.0 {
                return Err(ExtractError::BadTool {
                    what: "frame",
                    why: format!(
                        "its rotation is not orthonormal and right-handed (|R^T R - I| = {err:.1e}, det = {:.6})",
                        r.determinant()
                    ),
                });
            }
            include(&Point3::from(f.translation.vector), &|| {
                "the tool frame's origin".into()
            })?;
        }
    }
    Ok(model_size(robot))
}

fn row(robot: &RobotAxes, p: &Placement, i: usize) -> DhRow {
    DhRow {
        name: robot.axes[i].name.clone(),
        kind: robot.axes[i].kind,
        theta: 0.0,
        d: 0.0,
        a: 0.0,
        alpha: 0.0,
        beta: None,
        sign: 1.0,
        relation: p.relations[i],
        limits: robot.axes[i].limits,
    }
}

/// Standard rows between consecutive standard frames:
/// `d = (O' − O)·Z`, `θ = ∠(X, X')` about Z, `a = (O' − O)·X'`, `α = ∠(Z, Z')` about X'.
fn standard(robot: &RobotAxes, p: &Placement, poses: &[Pose], tool: Pose) -> DhTable {
    let rows = (0..robot.axes.len())
        .map(|i| {
            let mut r = row(robot, p, i);
            if let Some(h) = p.hayati[i] {
                (r.theta, r.a, r.alpha, r.beta) = (h.theta, h.a, h.alpha, Some(h.beta));
                return r;
            }
            let (f, g) = (&p.frames[i], &p.frames[i + 1]);
            let v = g.o - f.o;
            r.d = v.dot(&f.z);
            r.theta = angle_about(&f.x, &g.x, &f.z);
            r.a = v.dot(&g.x);
            r.alpha = angle_about(&f.z, &g.z, &g.x);
            r
        })
        .collect();
    DhTable {
        convention: Convention::Standard,
        base: poses[0],
        tool,
        rows,
    }
}

/// Modified (Craig) frames from the same construction: frame i sits at the foot on axis i of
/// the common normal to axis i+1, with Z along axis i and X along that normal (the standard
/// X_{i+1}); frame 0 is standard frame 1. Rows between consecutive modified frames:
/// `α = ∠(Z, Z')` about X, `a = (O' − O)·X`, `θ = ∠(X, X')` about Z', `d = (O' − O)·Z'`.
fn modified(
    robot: &RobotAxes,
    p: &Placement,
    std_poses: &[Pose],
    tool_std: Pose,
) -> (DhTable, Vec<Pose>) {
    let n = robot.axes.len();
    let mut frames = Vec::with_capacity(n + 1);
    frames.push(p.frames[0]);
    frames.extend((0..n).map(|i| Frame {
        o: p.feet[i],
        x: p.frames[i + 1].x,
        z: p.frames[i].z,
    }));
    let rows = (0..n)
        .map(|i| {
            let mut r = row(robot, p, i);
            let (f, g) = (&frames[i], &frames[i + 1]);
            let v = g.o - f.o;
            r.alpha = angle_about(&f.z, &g.z, &f.x);
            r.a = v.dot(&f.x);
            r.theta = angle_about(&f.x, &g.x, &g.z);
            r.d = v.dot(&g.z);
            r
        })
        .collect();
    let poses: Vec<Pose> = frames.iter().map(to_pose).collect();
    let tool = poses[n].inverse() * std_poses[n] * tool_std;
    (
        DhTable {
            convention: Convention::Modified,
            base: poses[0],
            tool,
            rows,
        },
        poses,
    )
}
