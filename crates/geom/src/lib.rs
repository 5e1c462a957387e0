//! Line geometry for dhx: the pure mathematics of joint axes.
//!
//! A joint axis is a [`Line`] in Plücker coordinates (unit direction `e`, moment `k = c × e`),
//! which is also the dual vector `e + ε k` ([`DualVector`]). The line dot product of two axes
//! ([`line_dot`]) is the dual number `cos θ − ε d sin θ`, where θ is the angle between the lines
//! and `d` the signed length of their common normal; [`LinePair`] uses it to classify a pair as
//! skew, parallel, intersecting or collinear under an explicit [`Tolerance`], and to build the
//! feet of the common normal, the intersection point, or the normal through a chosen point of a
//! parallel pair.
//!
//! The fits of [`fit_plane`], [`fit_line`] and [`fit_circle`] (algebraic start, geometric
//! least-squares refinement with the parameters' covariance) turn measured or tessellated
//! points into these lines: a circle's axis is a joint axis.
//!
//! Everything is `f64` and unit-free: lengths are in whatever unit the caller's points are in
//! (dhx uses metres). No I/O happens here.
//!
//! ```
//! use dhx_geom::{Line, LinePair, Relation, Tolerance};
//! use nalgebra::{Point3, Vector3};
//!
//! let z = Line::through(Point3::origin(), Vector3::z()).unwrap();
//! let y = Line::through(Point3::new(0.0, 0.0, 0.4), Vector3::y()).unwrap();
//! let pair = LinePair::new(&z, &y, &Tolerance::new(1e-9, 1e-9));
//! assert_eq!(pair.relation(), Relation::Intersecting);
//! let p = pair.intersection().unwrap();
//! assert!((p - Point3::new(0.0, 0.0, 0.4)).norm() < 1e-12);
//! ```

mod disjoint_sets;
mod dual;
mod error;
mod fit;
mod inertia;
mod levenberg_marquardt;
mod line;
mod line_pair;
mod tolerance;
mod weld;

pub use disjoint_sets::DisjointSets;
pub use dual::{Dual, DualVector};
pub use error::GeomError;
pub use fit::{
    Circle, CoaxialFit, FittedLine, Plane, circle_through, fit_circle, fit_coaxial_circles,
    fit_coaxial_circles_weighted, fit_line, fit_plane, orthonormal_basis, refine_circle,
    refine_circle_until, register_points,
};
pub use inertia::RigidInertia;
pub use line::Line;
pub use line_pair::{LinePair, Relation, line_dot};
pub use tolerance::Tolerance;
pub use weld::{PreMixed, mix, weld_points};
