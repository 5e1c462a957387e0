//! The recursion of the paper's Section 3: DH frame placement from base to tool.
//!
//! Each standard frame i+1 is placed from frame i and the relation of axes i and i+1; the
//! foot of the common normal on axis i is kept too, since the modified (Craig) frame i sits
//! there. Every rule that geometry leaves open is written into `choices`.

use crate::choice::Choice;
use crate::config::{Config, NearParallel, XRule};
use crate::pose::angle_about;
use crate::table::RowRelation;
use crate::warning::{Warning, WarningKind};
use crate::{ExtractError, JointAxis, JointKind, RobotAxes, Tool};
use dhx_geom::{Line, LinePair, Relation, Tolerance};
use nalgebra::{Point3, Vector3};

/// A DH frame in world coordinates: origin and unit X, Z (Y = Z × X).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub o: Point3<f64>,
    pub x: Vector3<f64>,
    pub z: Vector3<f64>,
}

/// Hayati's parameters of a nearly parallel row (d = 0).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Hayati {
    pub theta: f64,
    pub a: f64,
    pub alpha: f64,
    pub beta: f64,
}

/// The placed frames and everything learnt while placing them.
pub(crate) struct Placement {
    /// Standard frames 1..=n+1.
    pub frames: Vec<Frame>,
    /// Foot of the common normal (i, i+1) on axis i, for i = 1..=n (axis n: towards the tool).
    pub feet: Vec<Point3<f64>>,
    /// The axis lines as used (prismatic axes without a point resolved).
    pub lines: Vec<Line>,
    pub relations: Vec<RowRelation>,
    pub hayati: Vec<Option<Hayati>>,
    pub warnings: Vec<Warning>,
    pub choices: Vec<Choice>,
    /// Each row's tolerance: the model's, raised to its axes' own bounds (row i: axes i and
    /// i+1; the last row: the last axis and the tool point).
    pub tolerances: Vec<Tolerance>,
}

/// The tolerance of a row: the model's, or the sum of its axes' own bounds where larger (two
/// axes each within its bound of the truth may be that far from parallel or intersecting
/// when the truth is).
pub(crate) fn row_tolerance(tol: &Tolerance, axes: &[&JointAxis]) -> Tolerance {
    let (mut angular, mut linear) = (0.0, 0.0);
    for t in axes.iter().filter_map(|a| a.tolerance) {
        angular += t.angular;
        linear += t.linear;
    }
    Tolerance::new(tol.angular.max(angular), tol.linear.max(linear))
}

/// Places all frames. `tol` is already scaled to the model.
pub(crate) fn place(
    robot: &RobotAxes,
    cfg: &Config,
    tol: &Tolerance,
) -> Result<Placement, ExtractError> {
    let axes = &robot.axes;
    let n = axes.len();
    let mut out = Placement {
        frames: Vec::with_capacity(n + 1),
        feet: Vec::with_capacity(n),
        lines: Vec::with_capacity(n),
        relations: Vec::with_capacity(n),
        hayati: Vec::with_capacity(n),
        warnings: Vec::new(),
        choices: Vec::new(),
        tolerances: Vec::with_capacity(n),
    };
    let first = line_of(robot, 0, Point3::origin())?;
    let z1 = first.direction();
    let x1 = first_x(&z1);
    out.frames.push(Frame {
        o: first.project(&Point3::origin()),
        x: x1,
        z: z1,
    });
    out.choices.push(Choice::FirstFrame {
        x_from_world_y: z1.x.abs() > std::f64::consts::FRAC_1_SQRT_2,
    });
    let mut line_i = first;
    out.lines.push(first);
    for i in 0..n.saturating_sub(1) {
        let prev = out.frames[i];
        let next = line_of(robot, i + 1, prev.o)?;
        let row_tol = row_tolerance(tol, &[&axes[i], &axes[i + 1]]);
        let tol = &row_tol;
        out.tolerances.push(row_tol);
        let pair = LinePair::new(&line_i, &next, tol);
        let off_parallel = pair.sin().atan2(pair.cos().abs());
        let nearly = matches!(pair.relation(), Relation::Skew | Relation::Intersecting)
            && off_parallel < cfg.tolerance.near_parallel;
        if nearly && cfg.near_parallel == NearParallel::Hayati && pair.cos().abs() > 0.5 {
            let (frame, h) = hayati(&prev, &next, cfg, tol);
            out.choices.push(Choice::Hayati {
                row: i,
                off_parallel,
            });
            out.feet.push(prev.o);
            out.frames.push(frame);
            out.hayati.push(Some(h));
        } else {
            let (frame, foot) = next_frame(
                &prev,
                &line_i,
                &next,
                &pair,
                axes[i + 1].point,
                cfg,
                tol.linear,
            );
            out.choices.push(Choice::Pair {
                row: i,
                relation: pair.relation(),
                antiparallel: next.direction().dot(&prev.z) < 0.0,
                rule: cfg.x_rule,
            });
            if nearly {
                let d = (frame.o - prev.o).dot(&prev.z);
                out.warnings.push(Warning {
                    joint: Some(i),
                    kind: WarningKind::NearlyParallel,
                    message: format!(
                        "axes {} and {} are {:.3e} rad from parallel (angular tolerance {:.1e} rad): their common normal lies {:.4} m from frame {}'s origin and d = {:.6} m; DH is ill-conditioned here: treat them as parallel with a larger angular tolerance, or use Hayati rows",
                        axes[i].name,
                        axes[i + 1].name,
                        off_parallel,
                        tol.angular,
                        (foot - prev.o).norm(),
                        i + 1,
                        d
                    ),
                });
            }
            if pair.relation() == Relation::Collinear {
                out.warnings.push(Warning {
                    joint: Some(i),
                    kind: WarningKind::Collinear,
                    message: format!(
                        "axes {} and {} are collinear: a = 0, X{} = X{}, and the offset between the joints is put in d",
                        axes[i].name,
                        axes[i + 1].name,
                        i + 2,
                        i + 1
                    ),
                });
            }
            out.feet.push(foot);
            out.frames.push(frame);
            out.hayati.push(None);
        }
        out.relations.push(RowRelation::Axes(pair.relation()));
        out.lines.push(next);
        // the next pair starts from axis i+1 as the frame holds it: where a pair was rounded
        // to parallel, that is the rounded line, so later frames stay consistent with Z
        let placed = out.frames[i + 1];
        line_i = Line::through(placed.o, placed.z).unwrap_or(next);
    }
    let last = out.frames[n - 1];
    let tool_tol = row_tolerance(tol, &[&axes[n - 1]]);
    out.tolerances.push(tool_tol);
    let (frame, foot) = tool_frame(&last, &line_i, robot, cfg, &tool_tol, &mut out);
    out.frames.push(frame);
    out.feet.push(foot);
    out.relations.push(RowRelation::Tool);
    out.hayati.push(None);
    Ok(out)
}

/// The line of axis `i`; a prismatic axis without a point goes through `fallback`.
fn line_of(robot: &RobotAxes, i: usize, fallback: Point3<f64>) -> Result<Line, ExtractError> {
    let axis = &robot.axes[i];
    let point = match (axis.point, axis.kind) {
        (Some(p), _) => p,
        (None, JointKind::Prismatic) => fallback,
        (None, JointKind::Revolute) => {
            return Err(ExtractError::MissingPoint {
                index: i + 1,
                name: axis.name.clone(),
            });
        }
    };
    Line::through(point, axis.direction).map_err(|source| ExtractError::BadAxis {
        index: i + 1,
        name: axis.name.clone(),
        source,
    })
}

/// X of frame 1: the world X projected onto the plane normal to axis 1, or, when axis 1 is
/// within 45° of world X, `world Y × axis 1`. For axis 1 along ±world Z this is world X.
fn first_x(z: &Vector3<f64>) -> Vector3<f64> {
    if z.x.abs() <= std::f64::consts::FRAC_1_SQRT_2 {
        (Vector3::x() - z * z.x).normalize()
    } else {
        Vector3::y().cross(z).normalize()
    }
}

/// Applies the X sense rule to a candidate X (unit, normal to `prev.z`).
fn orient(u: Vector3<f64>, prev: &Frame, cfg: &Config) -> Vector3<f64> {
    match cfg.x_rule {
        XRule::APositive => u,
        XRule::HomeZero => {
            let c = u.dot(&prev.x);
            let tie = cfg.tolerance.angular.max(1e-12);
            let keep = if c.abs() > tie {
                c > 0.0
            } else {
                prev.x.cross(&u).dot(&prev.z) >= 0.0
            };
            if keep { u } else { -u }
        }
    }
}

/// Frame i+1 from frame i and the pair (axis i, axis i+1); also the foot on axis i.
fn next_frame(
    prev: &Frame,
    line_i: &Line,
    next: &Line,
    pair: &LinePair,
    given: Option<Point3<f64>>,
    cfg: &Config,
    tol_linear: f64,
) -> (Frame, Point3<f64>) {
    let e = next.direction();
    match pair.relation() {
        Relation::Skew => {
            let (p, q) = pair.feet().expect("skew lines are not parallel");
            let n = pair.normal().expect("skew lines are not parallel");
            let u = n * pair.distance().signum();
            let x = orient(u, prev, cfg);
            (orthonormal(Frame { o: q, x, z: e }), p)
        }
        Relation::Intersecting => {
            let (p, q) = pair.feet().expect("intersecting lines are not parallel");
            let n = pair.normal().expect("intersecting lines are not parallel");
            let x = orient(n, prev, cfg);
            (orthonormal(Frame { o: q, x, z: e }), p)
        }
        Relation::Parallel => {
            let q = pair.normal_through(&prev.o);
            let v = q - prev.o;
            let v = v - prev.z * v.dot(&prev.z);
            // a pair parallel within a loose angular tolerance may still pass through O_i:
            // then it is collinear there, and X is kept
            let x = if v.norm() <= tol_linear {
                prev.x
            } else {
                orient(v.normalize(), prev, cfg)
            };
            let z = prev.z * e.dot(&prev.z).signum();
            (Frame { o: q, x, z }, prev.o)
        }
        Relation::Collinear => {
            let at = given.unwrap_or(prev.o);
            let o = line_i.project(&at);
            let z = prev.z * e.dot(&prev.z).signum();
            (Frame { o, x: prev.x, z }, o)
        }
    }
}

/// Re-orthonormalises X against Z (removing rounding of the order of 1e-16).
fn orthonormal(f: Frame) -> Frame {
    let z = f.z.normalize();
    let x = (f.x - z * f.x.dot(&z)).normalize();
    Frame { o: f.o, x, z }
}

/// Hayati's frame i+1 for a nearly parallel pair: origin where axis i+1 meets the plane
/// through O_i normal to z_i (so d = 0); `A = Rz(θ) Tx(a) Rx(α) Ry(β)`.
fn hayati(prev: &Frame, next: &Line, cfg: &Config, tol: &Tolerance) -> (Frame, Hayati) {
    let e = next.direction();
    let c = next.point();
    let t = (prev.o - c).dot(&prev.z) / e.dot(&prev.z);
    let o = c + e * t;
    let v = o - prev.o;
    let v = v - prev.z * v.dot(&prev.z);
    let xp = if v.norm() <= tol.linear {
        prev.x
    } else {
        orient(v.normalize(), prev, cfg)
    };
    let a = v.dot(&xp);
    let yp = prev.z.cross(&xp);
    let beta = e.dot(&xp).clamp(-1.0, 1.0).asin();
    let alpha = (-e.dot(&yp)).atan2(e.dot(&prev.z));
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let x = xp * cb + yp * (sa * sb) - prev.z * (ca * sb);
    let theta = angle_about(&prev.x, &xp, &prev.z);
    (
        orthonormal(Frame { o, x, z: e }),
        Hayati {
            theta,
            a,
            alpha,
            beta,
        },
    )
}

/// Frame n+1 at the tool, Z parallel to axis n; also the foot on axis n.
fn tool_frame(
    last: &Frame,
    line_n: &Line,
    robot: &RobotAxes,
    cfg: &Config,
    tol: &Tolerance,
    out: &mut Placement,
) -> (Frame, Point3<f64>) {
    let n = robot.axes.len();
    let name = &robot.axes[n - 1].name;
    let point = match robot.tool {
        Tool::Point(p) => Some(p),
        Tool::Frame(f) => Some(Point3::from(f.translation.vector)),
        Tool::None => None,
    };
    match point {
        Some(t) if line_n.distance_to_point(&t) > tol.linear => {
            let foot = line_n.project(&t);
            let x = orient((t - foot).normalize(), last, cfg);
            out.choices.push(Choice::ToolOffAxis { rule: cfg.x_rule });
            (orthonormal(Frame { o: t, x, z: last.z }), foot)
        }
        Some(t) => {
            let o = line_n.project(&t);
            let from_tool = match robot.tool {
                Tool::Frame(f) => {
                    let r = f.rotation.matrix();
                    let mut x: Vector3<f64> = r.column(0).into();
                    x -= last.z * x.dot(&last.z);
                    if x.norm() < 1e-6 {
                        x = r.column(2).into();
                        x -= last.z * x.dot(&last.z);
                    }
                    Some(x.normalize())
                }
                _ => None,
            };
            let (x, how) = match from_tool {
                Some(x) => (
                    x,
                    "the tool frame's X (its Z if X lies along the axis) projected normal to the axis",
                ),
                None => (last.x, "kept from the previous frame"),
            };
            out.warnings.push(Warning {
                joint: Some(n - 1),
                kind: WarningKind::ToolOnAxis,
                message: format!(
                    "the tool point lies on the last axis ({name}): X{} is not fixed by geometry and is {how}",
                    n + 1
                ),
            });
            out.choices.push(Choice::ToolOnAxis {
                from_tool_frame: from_tool.is_some(),
            });
            (orthonormal(Frame { o, x, z: last.z }), o)
        }
        None => {
            out.warnings.push(Warning {
                joint: Some(n - 1),
                kind: WarningKind::NoTool,
                message: format!(
                    "no tool point or frame given: frame {} is frame {} and the last row is zero",
                    n + 1,
                    n
                ),
            });
            out.choices.push(Choice::NoTool);
            (*last, last.o)
        }
    }
}
