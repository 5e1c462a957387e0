//! Lines in Plücker coordinates.

use crate::{DualVector, GeomError};
use nalgebra::{Point3, Vector3};

/// A directed line in space, in Plücker coordinates: unit direction `e` and moment
/// `k = c × e` about the origin, for any point `c` of the line.
///
/// The sense of `e` is part of the line: a joint axis `e` and its reverse `−e` are the same
/// set of points but rotate the other way, and the DH tables they give differ in sign.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line {
    dir: Vector3<f64>,
    moment: Vector3<f64>,
}

/// Shorter than this, a direction is taken to be no direction at all.
const MIN_DIRECTION_NORM: f64 = 1e-12;

impl Line {
    /// The line through `point` along `direction` (any non-zero length; it is normalised).
    ///
    /// # Errors
    /// [`GeomError::NotFinite`] for NaN or infinite input, [`GeomError::ZeroDirection`] for a
    /// direction shorter than 1e-12.
    ///
    /// ```
    /// use dhx_geom::Line;
    /// use nalgebra::{Point3, Vector3};
    /// let l = Line::through(Point3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 2.0)).unwrap();
    /// assert_eq!(l.direction(), Vector3::z());
    /// assert!((l.moment() - Vector3::new(0.0, -1.0, 0.0)).norm() < 1e-15);
    /// ```
    pub fn through(point: Point3<f64>, direction: Vector3<f64>) -> Result<Self, GeomError> {
        if !point
            .coords
            .iter()
            .chain(direction.iter())
            .all(|v| v.is_finite())
        {
            return Err(GeomError::NotFinite);
        }
        // scale by the largest component first: |v| of [1e200, 0, 0] overflows, of
        // [1e-170, 0, 0] underflows, though both are directions
        let big = direction.amax();
        if big == 0.0 {
            return Err(GeomError::ZeroDirection { norm: 0.0 });
        }
        let unit = direction / big;
        let dir = unit / unit.norm();
        let norm = direction.norm();
        if norm < MIN_DIRECTION_NORM && big < MIN_DIRECTION_NORM {
            return Err(GeomError::ZeroDirection { norm });
        }
        Ok(Self {
            dir,
            moment: point.coords.cross(&dir),
        })
    }

    /// The unit direction `e`.
    pub fn direction(&self) -> Vector3<f64> {
        self.dir
    }

    /// The moment `k = c × e` about the origin (zero for a line through the origin).
    pub fn moment(&self) -> Vector3<f64> {
        self.moment
    }

    /// The point of the line nearest the origin, `e × k`.
    pub fn point(&self) -> Point3<f64> {
        Point3::from(self.dir.cross(&self.moment))
    }

    /// The same set of points with the opposite sense.
    pub fn reversed(&self) -> Self {
        Self {
            dir: -self.dir,
            moment: -self.moment,
        }
    }

    /// The foot of the perpendicular from `p` onto the line.
    pub fn project(&self, p: &Point3<f64>) -> Point3<f64> {
        let c = self.point();
        c + self.dir * (p - c).dot(&self.dir)
    }

    /// The distance of `p` from the line.
    pub fn distance_to_point(&self, p: &Point3<f64>) -> f64 {
        (p - self.point()).cross(&self.dir).norm()
    }

    /// The dual vector `e + ε k`.
    pub fn to_dual(&self) -> DualVector {
        DualVector::new(self.dir, self.moment)
    }
}
