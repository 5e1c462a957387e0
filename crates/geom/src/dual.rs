//! Dual numbers `a + ε b` (ε² = 0) and dual vectors, the algebra of lines.

use nalgebra::Vector3;
use std::ops::{Add, Mul, Neg, Sub};

/// A dual number `re + ε du` with ε² = 0.
///
/// The line dot product of two lines is the dual number `cos θ − ε d sin θ`: its real part is
/// about their directions only, its dual part about their distance.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dual {
    /// Real part.
    pub re: f64,
    /// Dual part (the coefficient of ε).
    pub du: f64,
}

impl Dual {
    /// `re + ε du`.
    pub const fn new(re: f64, du: f64) -> Self {
        Self { re, du }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual::new(self.re + o.re, self.du + o.du)
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual::new(self.re - o.re, self.du - o.du)
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual::new(-self.re, -self.du)
    }
}

impl Mul for Dual {
    type Output = Dual;
    /// `(a + ε b)(c + ε d) = ac + ε (ad + bc)`, since ε² = 0.
    fn mul(self, o: Dual) -> Dual {
        Dual::new(self.re * o.re, self.re * o.du + self.du * o.re)
    }
}

/// A dual vector `re + ε du`: for a line, direction plus ε times moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualVector {
    /// Real part (a line's direction).
    pub re: Vector3<f64>,
    /// Dual part (a line's moment about the origin).
    pub du: Vector3<f64>,
}

impl DualVector {
    /// `re + ε du`.
    pub const fn new(re: Vector3<f64>, du: Vector3<f64>) -> Self {
        Self { re, du }
    }

    /// The dual dot product `a·c + ε (a·d + b·c)`.
    ///
    /// ```
    /// use dhx_geom::DualVector;
    /// use nalgebra::Vector3;
    /// let u = DualVector::new(Vector3::x(), Vector3::y());
    /// let v = DualVector::new(Vector3::x(), Vector3::z());
    /// let d = u.dot(&v);
    /// assert_eq!((d.re, d.du), (1.0, 0.0));
    /// ```
    pub fn dot(&self, o: &DualVector) -> Dual {
        Dual::new(self.re.dot(&o.re), self.re.dot(&o.du) + self.du.dot(&o.re))
    }

    /// The dual cross product `a×c + ε (a×d + b×c)`; for two lines, the dual vector of their
    /// common normal scaled by the dual number `sin θ + ε d cos θ`.
    pub fn cross(&self, o: &DualVector) -> DualVector {
        DualVector::new(
            self.re.cross(&o.re),
            self.re.cross(&o.du) + self.du.cross(&o.re),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn epsilon_squares_to_zero() {
        let eps = Dual::new(0.0, 1.0);
        assert_eq!(eps * eps, Dual::new(0.0, 0.0));
        let x = Dual::new(2.0, 3.0) * Dual::new(5.0, 7.0);
        assert_eq!(x, Dual::new(10.0, 14.0 + 15.0));
        assert_eq!(-(x - x) + x, x);
    }
}
