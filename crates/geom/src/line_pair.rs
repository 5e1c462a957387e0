//! How two lines relate: the line dot product, classification, common normal, intersection.

use crate::{Dual, Line, Tolerance};
use nalgebra::{Point3, Vector3};

/// The line dot product of two lines, `cos θ − ε d sin θ`.
///
/// θ ∈ [0, π] is the angle between the directions and `d` the signed distance from `a` to `b`
/// measured along `a.e × b.e`. Its real part is zero for perpendicular lines, its dual part
/// zero for coplanar lines (parallel or intersecting).
///
/// ```
/// use dhx_geom::{line_dot, Line};
/// use nalgebra::{Point3, Vector3};
/// let a = Line::through(Point3::origin(), Vector3::x()).unwrap();
/// let b = Line::through(Point3::new(0.0, 0.0, 2.0), Vector3::y()).unwrap();
/// let s = line_dot(&a, &b);          // θ = 90°, d = 2 along x × y = z
/// assert!(s.re.abs() < 1e-15 && (s.du + 2.0).abs() < 1e-15);
/// ```
pub fn line_dot(a: &Line, b: &Line) -> Dual {
    a.to_dual().dot(&b.to_dual())
}

/// The four ways two lines can lie.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Relation {
    /// Neither parallel nor meeting: one common normal.
    Skew,
    /// Parallel (or antiparallel) and apart: a family of common normals.
    Parallel,
    /// Meeting in one point.
    Intersecting,
    /// The same line (either sense).
    Collinear,
}

impl Relation {
    /// The lower-case name used in dhx's machine formats.
    pub fn as_str(self) -> &'static str {
        match self {
            Relation::Skew => "skew",
            Relation::Parallel => "parallel",
            Relation::Intersecting => "intersecting",
            Relation::Collinear => "collinear",
        }
    }
}

/// Two lines and everything about their relative position, computed once.
#[derive(Debug, Clone, Copy)]
pub struct LinePair {
    a: Line,
    b: Line,
    relation: Relation,
    cos: f64,
    sin: f64,
    distance: f64,
}

impl LinePair {
    /// Classifies `a` against `b` under `tol`.
    ///
    /// The sine of the angle comes from `|a.e × b.e|` (exact near parallel, where `acos` of the
    /// real part is not). Below `tol.angular` the lines are parallel, and the distance is that
    /// of `b`'s point from `a`; otherwise the distance is the dual part over `−sin θ`. Below
    /// `tol.linear` the distance counts as zero: parallel becomes collinear, skew intersecting.
    pub fn new(a: &Line, b: &Line, tol: &Tolerance) -> Self {
        let dot = line_dot(a, b);
        let sin = a.direction().cross(&b.direction()).norm();
        let cos = dot.re;
        let parallel = sin.atan2(cos.abs()) <= tol.angular;
        let (relation, distance) = if parallel {
            let dist = a.distance_to_point(&b.point());
            if dist <= tol.linear {
                (Relation::Collinear, dist)
            } else {
                (Relation::Parallel, dist)
            }
        } else {
            let d = -dot.du / sin;
            if d.abs() <= tol.linear {
                (Relation::Intersecting, d)
            } else {
                (Relation::Skew, d)
            }
        };
        Self {
            a: *a,
            b: *b,
            relation,
            cos,
            sin,
            distance,
        }
    }

    /// The relation found.
    pub fn relation(&self) -> Relation {
        self.relation
    }

    /// The angle θ ∈ [0, π] between the directions.
    pub fn angle(&self) -> f64 {
        self.sin.atan2(self.cos)
    }

    /// `sin θ = |a.e × b.e|`, never negative.
    pub fn sin(&self) -> f64 {
        self.sin
    }

    /// `cos θ = a.e · b.e` (negative for antiparallel lines).
    pub fn cos(&self) -> f64 {
        self.cos
    }

    /// For non-parallel pairs the signed length of the common normal along `a.e × b.e`; for
    /// parallel pairs the (non-negative) distance between the lines.
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// The feet `(p on a, q on b)` of the common normal, or `None` when the directions are
    /// exactly parallel. For nearly parallel lines the feet are far away and ill-conditioned:
    /// their position error grows like 1/sin²θ.
    ///
    /// Derivation: with `w = c_b − c_a` and `n = e_a × e_b`, the conditions
    /// `(q − p)·e_a = (q − p)·e_b = 0` solve to `t_a = ((w × e_b)·n)/|n|²`,
    /// `t_b = ((w × e_a)·n)/|n|²`. No shifted frame is needed for lines through the origin.
    pub fn feet(&self) -> Option<(Point3<f64>, Point3<f64>)> {
        let (ea, eb) = (self.a.direction(), self.b.direction());
        let n = ea.cross(&eb);
        let nn = n.norm_squared();
        if nn == 0.0 {
            return None;
        }
        let (ca, cb) = (self.a.point(), self.b.point());
        let w = cb - ca;
        let ta = w.cross(&eb).dot(&n) / nn;
        let tb = w.cross(&ea).dot(&n) / nn;
        Some((ca + ea * ta, cb + eb * tb))
    }

    /// The common point of two intersecting lines (the midpoint of the feet, which differ by
    /// at most the linear tolerance); `None` unless the relation is [`Relation::Intersecting`].
    pub fn intersection(&self) -> Option<Point3<f64>> {
        if self.relation != Relation::Intersecting {
            return None;
        }
        self.feet().map(|(p, q)| p + (q - p) * 0.5)
    }

    /// The unit common normal `(a.e × b.e)/sin θ` of non-parallel lines, or `None` when the
    /// directions are exactly parallel.
    pub fn normal(&self) -> Option<Vector3<f64>> {
        let n = self.a.direction().cross(&self.b.direction());
        let len = n.norm();
        (len > 0.0).then(|| n / len)
    }

    /// For a parallel pair, the common normal through `point` (a point of `a`): returns its
    /// foot on `b`. The paper's construction (its Section 2.3) reduced to a projection.
    pub fn normal_through(&self, point: &Point3<f64>) -> Point3<f64> {
        self.b.project(point)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn vec3() -> impl Strategy<Value = Vector3<f64>> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
    }

    fn line() -> impl Strategy<Value = Line> {
        (vec3(), vec3())
            .prop_filter("direction", |(_, d)| d.norm() > 0.1)
            .prop_map(|(p, d)| Line::through(Point3::from(p), d).unwrap())
    }

    const TOL: Tolerance = Tolerance::new(1e-9, 1e-9);

    proptest! {
        /// The dual part is −d sin θ with d the distance found by brute-force minimisation
        /// over both line parameters (an independent route).
        #[test]
        fn line_dot_is_cos_minus_eps_d_sin(a in line(), b in line()) {
            let pair = LinePair::new(&a, &b, &TOL);
            prop_assume!(pair.sin() > 0.05);
            let s = line_dot(&a, &b);
            let theta = a.direction().angle(&b.direction());
            prop_assert!((s.re - theta.cos()).abs() < 1e-12);
            // brute force: distance between the lines by solving the 2x2 normal equations.
            let (ca, cb, ea, eb) = (a.point(), b.point(), a.direction(), b.direction());
            let m = nalgebra::Matrix2::new(1.0, -ea.dot(&eb), ea.dot(&eb), -1.0);
            let w = cb - ca;
            let rhs = nalgebra::Vector2::new(w.dot(&ea), w.dot(&eb));
            let t = m.lu().solve(&rhs).unwrap();
            let (p, q) = (ca + ea * t[0], cb + eb * t[1]);
            let dist = (q - p).norm();
            prop_assert!((s.du.abs() - dist * theta.sin()).abs() < 1e-9);
            // the signed distance is measured along ea × eb
            let d = (q - p).dot(&ea.cross(&eb).normalize());
            prop_assert!((s.du + d * theta.sin()).abs() < 1e-9);
            let (fp, fq) = pair.feet().unwrap();
            prop_assert!((fp - p).norm() < 1e-8 && (fq - q).norm() < 1e-8);
            prop_assert!((pair.distance() - d).abs() < 1e-9);
        }

        #[test]
        fn feet_lie_on_their_lines_and_the_normal_is_perpendicular(a in line(), b in line()) {
            let pair = LinePair::new(&a, &b, &TOL);
            prop_assume!(pair.sin() > 1e-3);
            let (p, q) = pair.feet().unwrap();
            prop_assert!(a.distance_to_point(&p) < 1e-9);
            prop_assert!(b.distance_to_point(&q) < 1e-9);
            let n = q - p;
            prop_assert!(n.dot(&a.direction()).abs() < 1e-9);
            prop_assert!(n.dot(&b.direction()).abs() < 1e-9);
        }

        #[test]
        fn lines_through_a_common_point_intersect_there(
            c in vec3(), da in vec3(), db in vec3()
        ) {
            prop_assume!(da.norm() > 0.1 && db.norm() > 0.1);
            prop_assume!(da.normalize().cross(&db.normalize()).norm() > 1e-3);
            let a = Line::through(Point3::from(c), da).unwrap();
            let b = Line::through(Point3::from(c), db).unwrap();
            let pair = LinePair::new(&a, &b, &TOL);
            prop_assert_eq!(pair.relation(), Relation::Intersecting);
            prop_assert!((pair.intersection().unwrap() - Point3::from(c)).norm() < 1e-9);
        }
    }

    #[test]
    fn lines_through_the_origin_intersect_at_the_origin() {
        // The case the paper needs a shifted frame for: both moments vanish.
        let a = Line::through(Point3::origin(), Vector3::x()).unwrap();
        let b = Line::through(Point3::origin(), Vector3::new(1.0, 1.0, 0.0)).unwrap();
        let pair = LinePair::new(&a, &b, &TOL);
        assert_eq!(pair.relation(), Relation::Intersecting);
        assert!(pair.intersection().unwrap().coords.norm() < 1e-15);
    }

    #[test]
    fn parallel_antiparallel_and_collinear() {
        let a = Line::through(Point3::origin(), Vector3::z()).unwrap();
        let b = Line::through(Point3::new(0.3, 0.4, 7.0), -Vector3::z()).unwrap();
        let pair = LinePair::new(&a, &b, &TOL);
        assert_eq!(pair.relation(), Relation::Parallel);
        assert!((pair.distance() - 0.5).abs() < 1e-15);
        assert!((pair.angle() - std::f64::consts::PI).abs() < 1e-15);
        let foot = pair.normal_through(&Point3::new(0.0, 0.0, 1.0));
        assert!((foot - Point3::new(0.3, 0.4, 1.0)).norm() < 1e-15);
        let c = Line::through(Point3::new(0.0, 0.0, 5.0), Vector3::z()).unwrap();
        assert_eq!(LinePair::new(&a, &c, &TOL).relation(), Relation::Collinear);
        // 1e-6 rad off parallel is skew under a 1e-9 tolerance, parallel under 1e-5.
        let d = Line::through(Point3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1e-6, 1.0)).unwrap();
        assert_eq!(LinePair::new(&a, &d, &TOL).relation(), Relation::Skew);
        let loose = Tolerance::new(1e-5, 1e-9);
        assert_eq!(LinePair::new(&a, &d, &loose).relation(), Relation::Parallel);
    }

    #[test]
    fn bad_directions_are_refused() {
        assert!(Line::through(Point3::origin(), Vector3::zeros()).is_err());
        assert!(Line::through(Point3::new(f64::NAN, 0.0, 0.0), Vector3::z()).is_err());
    }
}
