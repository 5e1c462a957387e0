//! Least-squares fits of points: planes, lines, and circles in space.
//!
//! A circle is fitted in two steps: an algebraic fit in the best plane of the points (fast,
//! closed form, biased for short arcs and noisy points), then a full geometric least-squares
//! refinement (Levenberg–Marquardt over centre, normal and radius, minimising the true 3D
//! distances of the points from the circle). The refinement also gives the covariance of the
//! parameters, from which the uncertainty of the circle's axis follows.

use crate::GeomError;
use crate::levenberg_marquardt::{Model, Normal, minimise};
use nalgebra::{
    DMatrix, DVector, Dyn, Matrix3, Matrix6, Point3, SymmetricEigen, U6, Vector3, Vector6,
};
use rayon::prelude::*;

/// A fitted plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// The centroid of the points (on the plane).
    pub point: Point3<f64>,
    /// Unit normal (sense arbitrary).
    pub normal: Vector3<f64>,
    /// RMS distance of the points from the plane.
    pub rms: f64,
}

/// A fitted line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedLine {
    /// The centroid of the points (on the line).
    pub point: Point3<f64>,
    /// Unit direction (sense arbitrary).
    pub direction: Vector3<f64>,
    /// RMS distance of the points from the line.
    pub rms: f64,
}

/// A fitted circle in space, with the uncertainty of its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Circle {
    /// Centre.
    pub center: Point3<f64>,
    /// Unit normal of its plane: the circle's axis direction (sense arbitrary).
    pub normal: Vector3<f64>,
    /// Radius.
    pub radius: f64,
    /// RMS 3D distance of the points from the circle.
    pub rms: f64,
    /// Standard uncertainty (rad) of the axis direction.
    pub sigma_direction: f64,
    /// Standard uncertainty of the centre across the axis (the axis' position).
    pub sigma_position: f64,
    /// Standard uncertainty of the radius.
    pub sigma_radius: f64,
}

impl Circle {
    /// The 3D distance of `p` from the circle.
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        let d = p - self.center;
        let h = d.dot(&self.normal);
        let rho = (d - self.normal * h).norm();
        // no overflow guard (hypot's): a point 1e154 m away is an outlier either way
        let e = rho - self.radius;
        (h * h + e * e).sqrt()
    }
}

fn centroid(points: &[Point3<f64>]) -> Point3<f64> {
    let sum = points.iter().fold(Vector3::zeros(), |s, p| s + p.coords);
    Point3::from(sum / points.len() as f64)
}

/// Eigen-decomposition of the points' scatter about their centroid, eigenvalues ascending.
fn scatter(points: &[Point3<f64>]) -> (Point3<f64>, [f64; 3], [Vector3<f64>; 3]) {
    let c = centroid(points);
    let mut m = Matrix3::zeros();
    for p in points {
        let d = p - c;
        m += d * d.transpose();
    }
    let eig = SymmetricEigen::new(m);
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let vals = idx.map(|i| eig.eigenvalues[i].max(0.0));
    let vecs = idx.map(|i| eig.eigenvectors.column(i).into_owned());
    (c, vals, vecs)
}

/// The least-squares plane of `points` (at least 3, not collinear).
///
/// # Errors
/// Too few points, or points that are (numerically) collinear.
pub fn fit_plane(points: &[Point3<f64>]) -> Result<Plane, GeomError> {
    if points.len() < 3 {
        return Err(GeomError::TooFewPoints {
            shape: "plane",
            needed: 3,
            found: points.len(),
        });
    }
    let (c, vals, vecs) = scatter(points);
    if vals[1] <= 1e-24 * vals[2].max(f64::MIN_POSITIVE) || vals[2] == 0.0 {
        return Err(GeomError::Degenerate {
            shape: "plane",
            why: "they are collinear or all equal",
        });
    }
    Ok(Plane {
        point: c,
        normal: vecs[0].normalize(),
        rms: (vals[0] / points.len() as f64).sqrt(),
    })
}

/// The least-squares line of `points` (at least 2, not all equal).
///
/// # Errors
/// Too few points, or all points equal.
pub fn fit_line(points: &[Point3<f64>]) -> Result<FittedLine, GeomError> {
    if points.len() < 2 {
        return Err(GeomError::TooFewPoints {
            shape: "line",
            needed: 2,
            found: points.len(),
        });
    }
    let (c, vals, vecs) = scatter(points);
    if vals[2] == 0.0 {
        return Err(GeomError::Degenerate {
            shape: "line",
            why: "they are all equal",
        });
    }
    Ok(FittedLine {
        point: c,
        direction: vecs[2].normalize(),
        rms: ((vals[0] + vals[1]) / points.len() as f64).sqrt(),
    })
}

/// The circle through three points, or `None` when they are (nearly) collinear.
pub fn circle_through(
    a: &Point3<f64>,
    b: &Point3<f64>,
    c: &Point3<f64>,
) -> Option<(Point3<f64>, Vector3<f64>, f64)> {
    let (u, v) = (b - a, c - a);
    let n = u.cross(&v);
    let nn = n.norm_squared();
    if nn <= 1e-24 * u.norm_squared() * v.norm_squared() || nn == 0.0 {
        return None;
    }
    // centre = a + (|u|² v × n + |v|² n × u) / (2 |n|²)
    let center = a + (v.cross(&n) * u.norm_squared() + n.cross(&u) * v.norm_squared()) / (2.0 * nn);
    Some((center, n / nn.sqrt(), (center - a).norm()))
}

/// Two unit vectors `(e1, e2)` completing the unit vector `n` to a right-handed basis
/// `(e1, e2, n)`: a frame in the plane normal to `n`, e.g. of a circle.
///
/// ```
/// let n = nalgebra::Vector3::new(0.0, 0.6, 0.8);
/// let (e1, e2) = dhx_geom::orthonormal_basis(&n);
/// assert!(e1.dot(&n).abs() < 1e-15 && (e1.cross(&e2) - n).norm() < 1e-15);
/// ```
pub fn orthonormal_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if n.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let e1 = n.cross(&helper).normalize();
    (e1, n.cross(&e1))
}

/// Points summed on one thread: sums over more are formed chunk by chunk (on every core)
/// and added in chunk order, so a fit's result never depends on the number of threads.
const CHUNK: usize = 16_384;

/// Circle residuals `[h, ρ − r]` of every point and their Jacobian (rows of 6: centre,
/// tilt of the normal along e1, e2, radius), as the normal equations `JᵀJ`, `Jᵀr` and the
/// cost `rᵀr`.
fn normal_equations(
    points: &[Point3<f64>],
    c: &Point3<f64>,
    n: &Vector3<f64>,
    r: f64,
) -> (Matrix6<f64>, Vector6<f64>, f64) {
    let (e1, e2) = orthonormal_basis(n);
    let sums: Vec<([f64; 21], [f64; 6], f64)> = points
        .par_chunks(CHUNK)
        .map(|chunk| circle_sums(chunk, c, n, r, &e1, &e2))
        .collect();
    let mut upper = [0.0; 21];
    let mut jtr = Vector6::zeros();
    let mut cost = 0.0;
    for (u, g, k) in &sums {
        for (a, b) in upper.iter_mut().zip(u) {
            *a += b;
        }
        jtr += Vector6::from_column_slice(g);
        cost += k;
    }
    let mut jtj = Matrix6::zeros();
    let mut at = 0;
    for i in 0..6 {
        for j in i..6 {
            jtj[(i, j)] = upper[at];
            jtj[(j, i)] = upper[at];
            at += 1;
        }
    }
    (jtj, jtr, cost)
}

/// One chunk's share of [`normal_equations`]: the upper triangle of `JᵀJ` row by row,
/// `Jᵀr` and the cost.
fn circle_sums(
    points: &[Point3<f64>],
    c: &Point3<f64>,
    n: &Vector3<f64>,
    r: f64,
    e1: &Vector3<f64>,
    e2: &Vector3<f64>,
) -> ([f64; 21], [f64; 6], f64) {
    let mut upper = [0.0; 21];
    let mut jtr = [0.0; 6];
    let mut cost = 0.0;
    for p in points {
        let d = p - c;
        let h = d.dot(n);
        let w = d - n * h;
        let rho = w.norm();
        let wh = if rho > 0.0 { w / rho } else { *e1 };
        let jh = [-n.x, -n.y, -n.z, d.dot(e1), d.dot(e2), 0.0];
        let jr = [-wh.x, -wh.y, -wh.z, -h * wh.dot(e1), -h * wh.dot(e2), -1.0];
        let (rh, rr) = (h, rho - r);
        let mut at = 0;
        for i in 0..6 {
            for j in i..6 {
                upper[at] += jh[i] * jh[j] + jr[i] * jr[j];
                at += 1;
            }
            jtr[i] += jh[i] * rh + jr[i] * rr;
        }
        cost += rh * rh + rr * rr;
    }
    (upper, jtr, cost)
}

fn circle_cost(points: &[Point3<f64>], c: &Point3<f64>, n: &Vector3<f64>, r: f64) -> f64 {
    let sums: Vec<f64> = points
        .par_chunks(CHUNK)
        .map(|chunk| {
            chunk
                .iter()
                .map(|p| {
                    let d = p - c;
                    let h = d.dot(n);
                    let rho = (d - n * h).norm();
                    h * h + (rho - r) * (rho - r)
                })
                .sum::<f64>()
        })
        .collect();
    sums.iter().sum()
}

/// The geometric circle fit as a least-squares model: centre, normal (tilted along the two
/// directions across it), radius.
struct CircleModel<'a> {
    points: &'a [Point3<f64>],
    /// A step this short (in the state's units, m and rad) ends the fit: 0 for "as far as
    /// f64 goes".
    enough: f64,
}

impl Model for CircleModel<'_> {
    type State = (Point3<f64>, Vector3<f64>, f64);
    type D = U6;
    fn normal(&self, (c, n, r): &Self::State) -> Normal<U6> {
        let (jtj, jtr, cost) = normal_equations(self.points, c, n, *r);
        Normal { jtj, jtr, cost }
    }
    fn apply(&self, (c, n, r): &Self::State, step: &Vector6<f64>) -> Self::State {
        let (e1, e2) = orthonormal_basis(n);
        (
            c + Vector3::new(step[0], step[1], step[2]),
            (n + e1 * step[3] + e2 * step[4]).normalize(),
            r + step[5],
        )
    }
    fn cost(&self, (c, n, r): &Self::State) -> f64 {
        circle_cost(self.points, c, n, *r)
    }
    // the cost is the normal equations' residuals: a trial's pass gives both
    const NORMAL_AT_TRIAL: bool = true;
    fn start_damping(&self) -> f64 {
        // a fit told when to stop starts near its minimum (refine_circle_until)
        if self.enough > 0.0 { 1e-9 } else { 1e-3 }
    }
    fn negligible(&self, step: &Vector6<f64>) -> bool {
        self.enough > 0.0 && step.norm() <= self.enough
    }
    fn converged(
        &self,
        (c, _, r): &Self::State,
        step: &Vector6<f64>,
        before: f64,
        after: f64,
    ) -> bool {
        step.norm() <= (1e-15 * (1.0 + r.abs() + c.coords.norm())).max(self.enough)
            || after >= before * (1.0 - 1e-15) && step.norm() < 1e-12 * (1.0 + r)
    }
}

/// Geometric least-squares circle from a starting guess (Levenberg–Marquardt), refined as
/// far as f64 goes.
///
/// # Errors
/// Too few points (a circle needs 3).
pub fn refine_circle(
    points: &[Point3<f64>],
    center: Point3<f64>,
    normal: Vector3<f64>,
    radius: f64,
) -> Result<Circle, GeomError> {
    refine_circle_until(points, center, normal, radius, 0.0)
}

/// [`refine_circle`] from a start near the minimum (a fit of a sample of the points): it
/// begins with Gauss–Newton steps (damping 1e-9, which converge in two or three steps
/// there) and stops once a step is no longer than `enough` (metres for the centre and
/// radius, radians for the normal): for many noisy points, where steps far below the fit's
/// own uncertainty only cost passes over the data. `enough` = 0 is [`refine_circle`].
///
/// # Errors
/// Too few points (a circle needs 3).
///
/// ```
/// use dhx_geom::refine_circle_until;
/// use nalgebra::{Point3, Vector3};
/// let pts: Vec<_> = (0..50).map(|k| {
///     let t = k as f64 * 0.05;
///     Point3::new(2.0 + 0.5 * t.cos(), 0.5 * t.sin(), 1.0 + 1e-6 * (k % 3) as f64)
/// }).collect();
/// let c = refine_circle_until(&pts, Point3::new(2.01, 0.0, 1.0), Vector3::z(), 0.49, 1e-9).unwrap();
/// assert!((c.center.x - 2.0).abs() < 1e-5 && (c.radius - 0.5).abs() < 1e-5);
/// ```
pub fn refine_circle_until(
    points: &[Point3<f64>],
    center: Point3<f64>,
    normal: Vector3<f64>,
    radius: f64,
    enough: f64,
) -> Result<Circle, GeomError> {
    let m = points.len();
    if m < 3 {
        return Err(GeomError::TooFewPoints {
            shape: "circle",
            needed: 3,
            found: m,
        });
    }
    let model = CircleModel {
        points,
        enough: enough.max(0.0),
    };
    let ((c, n, r), normal) = minimise(&model, (center, normal.normalize(), radius), 200);
    let (jtj, cost) = (normal.jtj, normal.cost);
    let dof = (2 * m).saturating_sub(6).max(1) as f64;
    let s2 = cost / dof;
    let cov = jtj
        .try_inverse()
        .unwrap_or_else(|| Matrix6::from_element(f64::INFINITY));
    let p = Matrix3::identity() - n * n.transpose();
    let cc = cov.fixed_view::<3, 3>(0, 0).into_owned();
    let sigma_position = sigma_of(s2 * (p * cc * p).trace());
    let sigma_direction = sigma_of(s2 * (cov[(3, 3)] + cov[(4, 4)]));
    let sigma_radius = sigma_of(s2 * cov[(5, 5)]);
    Ok(Circle {
        center: c,
        normal: n,
        radius: r.abs(),
        rms: (cost / m as f64).sqrt(),
        sigma_direction,
        sigma_position,
        sigma_radius,
    })
}

/// Fits a circle to points in space: plane, algebraic circle in the plane (Kåsa), then the
/// geometric refinement of [`refine_circle`].
///
/// # Errors
/// Fewer than 3 points; points that are collinear or all equal.
///
/// ```
/// use dhx_geom::fit_circle;
/// use nalgebra::Point3;
/// // 40 degrees of a circle of radius 0.5 about the z axis, at height 1
/// let pts: Vec<_> = (0..9).map(|k| {
///     let t = (k as f64 * 5.0_f64).to_radians();
///     Point3::new(0.5 * t.cos(), 0.5 * t.sin(), 1.0)
/// }).collect();
/// let c = fit_circle(&pts).unwrap();
/// assert!((c.radius - 0.5).abs() < 1e-12 && c.normal.z.abs() > 1.0 - 1e-12);
/// ```
pub fn fit_circle(points: &[Point3<f64>]) -> Result<Circle, GeomError> {
    if points.len() < 3 {
        return Err(GeomError::TooFewPoints {
            shape: "circle",
            needed: 3,
            found: points.len(),
        });
    }
    let plane = fit_plane(points).map_err(|_| GeomError::Degenerate {
        shape: "circle",
        why: "they are collinear or all equal",
    })?;
    let (e1, e2) = orthonormal_basis(&plane.normal);
    // Kåsa: u² + v² + A u + B v + C = 0 in least squares, on coordinates scaled to O(1).
    let scale = points
        .iter()
        .map(|p| (p - plane.point).norm())
        .fold(0.0, f64::max);
    let mut ata = Matrix3::zeros();
    let mut atb = Vector3::zeros();
    for p in points {
        let d = (p - plane.point) / scale;
        let (u, v) = (d.dot(&e1), d.dot(&e2));
        let row = Vector3::new(u, v, 1.0);
        ata += row * row.transpose();
        atb += row * -(u * u + v * v);
    }
    let sol = ata.lu().solve(&atb).ok_or(GeomError::Degenerate {
        shape: "circle",
        why: "the algebraic fit is singular",
    })?;
    let (cu, cv) = (-sol[0] / 2.0, -sol[1] / 2.0);
    let r2 = cu * cu + cv * cv - sol[2];
    if r2.is_nan() || r2 <= 0.0 {
        return Err(GeomError::Degenerate {
            shape: "circle",
            why: "no real circle fits",
        });
    }
    let center = plane.point + (e1 * cu + e2 * cv) * scale;
    refine_circle(points, center, plane.normal, r2.sqrt() * scale)
}

/// A common axis fitted to several coaxial circles.
#[derive(Debug, Clone, PartialEq)]
pub struct CoaxialFit {
    /// A point of the axis.
    pub point: Point3<f64>,
    /// Unit direction (the sense of the starting direction).
    pub direction: Vector3<f64>,
    /// Per circle, its position along the axis from `point`, and its radius.
    pub circles: Vec<(f64, f64)>,
    /// RMS 3D distance of all points from their circles.
    pub rms: f64,
    /// 1σ uncertainty of the axis direction (rad): from the fit's covariance, its residual
    /// variance times the inverse normal matrix, both tilts together. Infinite when the
    /// points do not pin the axis (a single circle of 3 points).
    pub direction_sigma: f64,
    /// 1σ uncertainty of the axis' position across it at `point` (m), likewise.
    pub position_sigma: f64,
}

/// The 1σ of a variance from a covariance: infinite, not zero, when it is NaN or negative
/// (a near-singular normal matrix), so that an ill-posed fit never claims certainty.
fn sigma_of(variance: f64) -> f64 {
    if variance.is_finite() && variance >= 0.0 {
        variance.sqrt()
    } else {
        f64::INFINITY
    }
}

/// The full geometric least-squares fit of one axis to the points of several circles that
/// share it (a shaft's rims, a bearing's edges): one direction and position for all, an axial
/// position and radius per circle, minimising every point's 3D distance from its circle
/// (Levenberg–Marquardt from `point`, `direction`). More points on more circles pin the axis
/// better than any one circle.
///
/// # Errors
/// No circle with at least 3 points.
pub fn fit_coaxial_circles(
    circles: &[Vec<Point3<f64>>],
    point: Point3<f64>,
    direction: Vector3<f64>,
) -> Result<CoaxialFit, GeomError> {
    fit_coaxial_circles_weighted(circles, &[], point, direction)
}

/// [`fit_coaxial_circles`] with a weight per circle (1/σ² of its points: a coarse or noisy
/// circle then counts for what it can tell; missing weights are 1). The RMS returned is
/// unweighted.
///
/// # Errors
/// No circle with at least 3 points.
pub fn fit_coaxial_circles_weighted(
    circles: &[Vec<Point3<f64>>],
    weights: &[f64],
    point: Point3<f64>,
    direction: Vector3<f64>,
) -> Result<CoaxialFit, GeomError> {
    // the circles that tell the most (weight times points) carry the fit; beyond 8 more add
    // cost, not accuracy
    let mut weighted: Vec<(&Vec<Point3<f64>>, f64)> = circles
        .iter()
        .enumerate()
        .map(|(i, c)| (c, weights.get(i).copied().unwrap_or(1.0)))
        .filter(|(c, w)| c.len() >= 3 && w.is_finite() && *w > 0.0)
        .collect();
    weighted.sort_by(|a, b| (b.1 * b.0.len() as f64).total_cmp(&(a.1 * a.0.len() as f64)));
    weighted.truncate(8);
    // weights relative to the largest, so that the cost keeps the scale of squared lengths
    let top = weighted.iter().map(|c| c.1).fold(0.0, f64::max);
    let weight: Vec<f64> = weighted.iter().map(|c| c.1 / top).collect();
    let circles: Vec<&Vec<Point3<f64>>> = weighted.iter().map(|c| c.0).collect();
    let k = circles.len();
    if k == 0 {
        return Err(GeomError::TooFewPoints {
            shape: "circle",
            needed: 3,
            found: 0,
        });
    }
    let p = point;
    let n = direction.normalize();
    // per circle: axial offset and radius from the start
    let zr: Vec<(f64, f64)> = circles
        .iter()
        .map(|pts| {
            let (mut z, mut r) = (0.0, 0.0);
            for x in pts.iter() {
                let d = x - p;
                let t = d.dot(&n);
                z += t;
                r += (d - n * t).norm();
            }
            (z / pts.len() as f64, r / pts.len() as f64)
        })
        .collect();
    let model = CoaxialModel {
        circles: &circles,
        weight: &weight,
    };
    // the normal equations come back at the optimum: its covariance needs no further pass
    let ((p, n, zr), normal) = minimise(&model, (p, n, zr), 100);
    let count: usize = circles.iter().map(|c| c.len()).sum();
    let unweighted = CoaxialModel {
        circles: &circles,
        weight: &vec![1.0; k],
    }
    .cost(&(p, n, zr.clone()));
    // covariance at the optimum: s² (JᵀWJ)⁻¹, s² the weighted residual variance over the
    // residuals' degrees of freedom (two residuals a point, 4 + 2k parameters)
    let dof = (2 * count).saturating_sub(4 + 2 * k);
    let cost = normal.cost;
    let (direction_sigma, position_sigma) = match normal.jtj.try_inverse() {
        Some(c) if dof > 0 => {
            let s2 = cost / dof as f64;
            (
                sigma_of(s2 * (c[(2, 2)] + c[(3, 3)])),
                sigma_of(s2 * (c[(0, 0)] + c[(1, 1)])),
            )
        }
        _ => (f64::INFINITY, f64::INFINITY),
    };
    Ok(CoaxialFit {
        point: p,
        direction: n,
        circles: zr,
        rms: (unweighted / count as f64).sqrt(),
        direction_sigma,
        position_sigma,
    })
}

/// Coaxial circles as a least-squares model: a point of the common axis (moved across it),
/// the axis' direction (tilted), and per circle its axial offset and radius; each circle's
/// residuals weighted.
struct CoaxialModel<'a> {
    circles: &'a [&'a Vec<Point3<f64>>],
    weight: &'a [f64],
}

impl Model for CoaxialModel<'_> {
    type State = (Point3<f64>, Vector3<f64>, Vec<(f64, f64)>);
    type D = Dyn;
    fn normal(&self, (p, n, zr): &Self::State) -> Normal<Dyn> {
        let m = 4 + 2 * self.circles.len();
        let (e1, e2) = orthonormal_basis(n);
        let mut jtj = DMatrix::<f64>::zeros(m, m);
        let mut jtr = DVector::<f64>::zeros(m);
        let mut cost = 0.0;
        for (ci, (pts, &(z, r))) in self.circles.iter().zip(zr).enumerate() {
            for x in pts.iter() {
                let d = x - p;
                let t = d.dot(n);
                let w = d - n * t;
                let rho = w.norm();
                let wh = if rho > 0.0 { w / rho } else { e1 };
                // each residual touches the 4 shared parameters (the point's move across the
                // axis, a e1 + b e2, and the tilt of n along e1, e2) and one of its circle's
                let rows = [
                    (
                        [-n.dot(&e1), -n.dot(&e2), d.dot(&e1), d.dot(&e2), -1.0],
                        4 + 2 * ci,
                        t - z,
                    ),
                    (
                        [
                            -wh.dot(&e1),
                            -wh.dot(&e2),
                            -t * wh.dot(&e1),
                            -t * wh.dot(&e2),
                            -1.0,
                        ],
                        5 + 2 * ci,
                        rho - r,
                    ),
                ];
                let wc = self.weight[ci];
                for (v, own, res) in rows {
                    cost += wc * res * res;
                    let idx = [0, 1, 2, 3, own];
                    for (a, &ia) in idx.iter().enumerate() {
                        jtr[ia] += wc * v[a] * res;
                        for (b, &ib) in idx.iter().enumerate() {
                            jtj[(ia, ib)] += wc * v[a] * v[b];
                        }
                    }
                }
            }
        }
        Normal { jtj, jtr, cost }
    }
    fn apply(&self, (p, n, zr): &Self::State, step: &DVector<f64>) -> Self::State {
        let (e1, e2) = orthonormal_basis(n);
        // axial offsets are measured from the moved point along the new axis
        (
            p + e1 * step[0] + e2 * step[1],
            (n + e1 * step[2] + e2 * step[3]).normalize(),
            zr.iter()
                .enumerate()
                .map(|(i, &(z, r))| (z + step[4 + 2 * i], r + step[5 + 2 * i]))
                .collect(),
        )
    }
    fn cost(&self, (p, n, zr): &Self::State) -> f64 {
        self.circles
            .iter()
            .zip(zr)
            .zip(self.weight)
            .flat_map(|((pts, &(z, r)), &w)| {
                pts.iter().map(move |x| {
                    let d = x - p;
                    let t = d.dot(n);
                    let rho = (d - n * t).norm();
                    w * ((t - z).powi(2) + (rho - r).powi(2))
                })
            })
            .sum()
    }
    fn converged(
        &self,
        (p, _, _): &Self::State,
        step: &DVector<f64>,
        before: f64,
        after: f64,
    ) -> bool {
        // the step or the cost's relative decrease is negligible
        step.norm() <= 1e-14 * (1.0 + p.coords.norm()) || before - after <= 1e-12 * before
    }
}

/// The rigid motion `(R, t)` that best maps `from` onto `to` (least squares of
/// `|R a + t − b|`, Kabsch's method), or `None` for fewer than 3 pairs or unequal lengths.
/// Point sets that are collinear leave the rotation about their line free; it is then the
/// smallest rotation that fits.
pub fn register_points(
    from: &[Point3<f64>],
    to: &[Point3<f64>],
) -> Option<(nalgebra::Rotation3<f64>, Vector3<f64>)> {
    if from.len() != to.len() || from.len() < 3 {
        return None;
    }
    let (ca, cb) = (centroid(from), centroid(to));
    let mut h = Matrix3::zeros();
    for (a, b) in from.iter().zip(to) {
        h += (a - ca) * (b - cb).transpose();
    }
    let svd = h.svd(true, true);
    let (u, v_t) = (svd.u?, svd.v_t?);
    let d = (v_t.transpose() * u.transpose()).determinant().signum();
    let fix = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, if d == 0.0 { 1.0 } else { d }));
    let r = nalgebra::Rotation3::from_matrix_unchecked(v_t.transpose() * fix * u.transpose());
    let t = cb.coords - r * ca.coords;
    Some((r, t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Gaussian numbers from a seeded 64-bit LCG (Box–Muller): the test's own noise.
    fn gaussians(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        let mut uniform = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        move || (-2.0 * uniform().ln()).sqrt() * (std::f64::consts::TAU * uniform()).cos()
    }

    /// The stated σ of a coaxial fit is what its errors are: over 300 noisy trials (two
    /// rims of a tilted shaft, 40 points each, σ = 10 µm a coordinate), the RMS direction
    /// and position errors are within 15% of the RMS stated σ; noise-free points state a σ
    /// at f64's rounding.
    #[test]
    fn coaxial_sigma_is_the_spread_of_the_errors() {
        let axis = Vector3::new(0.2, -0.3, 1.0).normalize();
        let (e1, e2) = orthonormal_basis(&axis);
        let centre = Point3::new(0.1, 0.2, 0.3);
        let circle = |z: f64, r: f64, noise: &mut dyn FnMut() -> f64, sigma: f64| {
            (0..40)
                .map(|i| {
                    let a = std::f64::consts::TAU * f64::from(i) / 40.0;
                    let clean = centre + axis * z + (e1 * a.cos() + e2 * a.sin()) * r;
                    clean + Vector3::new(noise(), noise(), noise()) * sigma
                })
                .collect::<Vec<_>>()
        };
        let mut noise = gaussians(17);
        let (mut dir2, mut pos2, mut sdir2, mut spos2) = (0.0, 0.0, 0.0, 0.0);
        let trials = 300;
        for _ in 0..trials {
            let rims = [
                circle(0.0, 0.05, &mut noise, 1e-5),
                circle(0.03, 0.04, &mut noise, 1e-5),
            ];
            let fit = fit_coaxial_circles(&rims, centre + e1 * 1e-3, axis).unwrap();
            let n = if fit.direction.dot(&axis) < 0.0 {
                -fit.direction
            } else {
                fit.direction
            };
            dir2 += n.cross(&axis).norm().powi(2);
            let d = fit.point - centre;
            pos2 += (d - axis * d.dot(&axis)).norm_squared();
            sdir2 += fit.direction_sigma.powi(2);
            spos2 += fit.position_sigma.powi(2);
        }
        let ratio = |e: f64, s: f64| (e / trials as f64).sqrt() / (s / trials as f64).sqrt();
        let (rd, rp) = (ratio(dir2, sdir2), ratio(pos2, spos2));
        eprintln!("errors / stated σ: direction {rd:.4}, position {rp:.4}");
        assert!(
            (0.85..1.15).contains(&rd),
            "direction: errors / stated σ = {rd}"
        );
        assert!(
            (0.85..1.15).contains(&rp),
            "position: errors / stated σ = {rp}"
        );
        let mut none = || 0.0;
        let exact = [
            circle(0.0, 0.05, &mut none, 0.0),
            circle(0.03, 0.04, &mut none, 0.0),
        ];
        let fit = fit_coaxial_circles(&exact, centre, axis).unwrap();
        assert!(
            fit.direction_sigma < 1e-13 && fit.position_sigma < 1e-14,
            "{fit:?}"
        );
    }

    #[test]
    fn registration_recovers_a_rigid_motion() {
        let a: Vec<Point3<f64>> = (0..10)
            .map(|i| Point3::new((i as f64).sin(), (i as f64 * 0.7).cos(), i as f64 * 0.1))
            .collect();
        let r = nalgebra::Rotation3::from_scaled_axis(Vector3::new(0.3, -1.2, 0.5));
        let t = Vector3::new(1.0, -2.0, 0.5);
        let b: Vec<Point3<f64>> = a.iter().map(|p| r * p + t).collect();
        let (r2, t2) = register_points(&a, &b).unwrap();
        assert!((r2.matrix() - r.matrix()).norm() < 1e-12 && (t2 - t).norm() < 1e-12);
    }

    fn arc(
        center: Point3<f64>,
        n: Vector3<f64>,
        r: f64,
        from: f64,
        span: f64,
        k: usize,
    ) -> Vec<Point3<f64>> {
        let n = n.normalize();
        let (e1, e2) = orthonormal_basis(&n);
        (0..k)
            .map(|i| {
                let t = from + span * i as f64 / (k - 1) as f64;
                center + (e1 * t.cos() + e2 * t.sin()) * r
            })
            .collect()
    }

    proptest! {
        /// Exact arcs of any orientation, position and span ≥ 10° give the circle back.
        #[test]
        fn exact_arcs_are_recovered(
            c in prop::array::uniform3(-2.0..2.0f64), n in prop::array::uniform3(-1.0..1.0f64),
            r in 0.01..1.5f64, from in -3.0..3.0f64, span in 0.17..6.2f64, k in 3usize..60,
        ) {
            let n = Vector3::from(n);
            prop_assume!(n.norm() > 0.1);
            let pts = arc(Point3::from(c), n, r, from, span, k);
            let fit = fit_circle(&pts).unwrap();
            let scale = 1.0 + Vector3::from(c).norm();
            prop_assert!((fit.center - Point3::from(c)).norm() < 1e-9 * scale / span.min(1.0));
            prop_assert!(fit.normal.cross(&n.normalize()).norm() < 1e-9 / span.min(1.0));
            prop_assert!((fit.radius - r).abs() < 1e-9 * scale);
        }

        #[test]
        fn circle_through_three_points(c in prop::array::uniform3(-2.0..2.0f64), r in 0.1..2.0f64) {
            let pts = arc(Point3::from(c), Vector3::new(0.3, -0.2, 0.9), r, 0.1, 2.0, 3);
            let (center, _, radius) = circle_through(&pts[0], &pts[1], &pts[2]).unwrap();
            prop_assert!((center - Point3::from(c)).norm() < 1e-9);
            prop_assert!((radius - r).abs() < 1e-9);
        }
    }

    /// Two precise circles and one noisy one on the same axis: weighting by 1/σ² keeps the
    /// noisy circle from tilting the axis, as the unweighted fit lets it.
    #[test]
    fn weights_let_precise_circles_carry_the_axis() {
        let n = Vector3::new(0.2, -0.3, 0.9).normalize();
        let o = Point3::new(0.1, 0.2, -0.3);
        let precise = [
            arc(o, n, 0.05, 0.0, 6.0, 40),
            arc(o + n * 0.01, n, 0.06, 0.0, 6.0, 40),
        ];
        // a half arc far along the axis, its points off by up to 2 mm (a fixed pattern)
        let noisy: Vec<Point3<f64>> = arc(o + n * 0.3, n, 0.08, 0.0, 3.0, 40)
            .into_iter()
            .enumerate()
            .map(|(i, p)| {
                let i = i as f64;
                p + Vector3::new((7.0 * i).sin(), (11.0 * i).cos(), (13.0 * i).sin()) * 2e-3
            })
            .collect();
        let all = vec![precise[0].clone(), precise[1].clone(), noisy];
        let start = (
            o + Vector3::new(1e-3, 0.0, 0.0),
            (n + Vector3::new(0.01, 0.0, 0.0)).normalize(),
        );
        let plain = fit_coaxial_circles(&all, start.0, start.1).unwrap();
        let weighted =
            fit_coaxial_circles_weighted(&all, &[1e12, 1e12, 1.0 / 4e-6], start.0, start.1)
                .unwrap();
        let tilt = |f: &CoaxialFit| f.direction.cross(&n).norm();
        assert!(tilt(&weighted) < 1e-6, "{:e}", tilt(&weighted));
        assert!(
            tilt(&plain) > 10.0 * tilt(&weighted),
            "{:e} vs {:e}",
            tilt(&plain),
            tilt(&weighted)
        );
        assert!((weighted.point - o).cross(&n).norm() < 1e-6);
        // unit weights are the unweighted fit
        let ones = fit_coaxial_circles_weighted(&all, &[1.0; 3], start.0, start.1).unwrap();
        assert_eq!(ones, plain);
    }

    #[test]
    fn degenerate_points_are_refused() {
        let line: Vec<_> = (0..5).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
        assert!(matches!(
            fit_circle(&line),
            Err(GeomError::Degenerate { .. })
        ));
        assert!(matches!(
            fit_circle(&line[..2]),
            Err(GeomError::TooFewPoints { found: 2, .. })
        ));
        let l = fit_line(&line).unwrap();
        assert!(l.direction.x.abs() > 1.0 - 1e-12 && l.rms < 1e-15);
    }

    #[test]
    fn uncertainty_grows_as_the_arc_shrinks() {
        // deterministic "noise": a fixed zig-zag of 1e-5 off the circle
        let noisy = |span: f64| {
            let mut pts = arc(Point3::origin(), Vector3::z(), 0.5, 0.0, span, 41);
            for (i, p) in pts.iter_mut().enumerate() {
                p.z += if i % 2 == 0 { 1e-5 } else { -1e-5 };
                p.x += if i % 3 == 0 { 1e-5 } else { -0.5e-5 };
            }
            fit_circle(&pts).unwrap()
        };
        let (long, short) = (noisy(3.0), noisy(0.35));
        assert!(short.sigma_direction > 3.0 * long.sigma_direction);
        assert!(short.sigma_position > 3.0 * long.sigma_position);
    }
}
