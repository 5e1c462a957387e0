//! DH tables and their forward kinematics.

use crate::{Convention, JointAxis, JointKind, Pose, RobotAxes, Tool, ZChain};
use dhx_geom::Relation;
use nalgebra::{Matrix3, Point3, Rotation3, Translation3, Vector3};

/// How a row's axis relates to the next one (the last row relates to the tool).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowRelation {
    /// Axis i against axis i+1.
    Axes(Relation),
    /// The last axis against the tool.
    Tool,
}

impl RowRelation {
    /// The name used in the machine formats.
    pub fn as_str(self) -> &'static str {
        match self {
            RowRelation::Axes(r) => r.as_str(),
            RowRelation::Tool => "tool",
        }
    }
}

/// One row of a DH table (metres, radians).
///
/// In the standard convention `a`, `alpha` are between axes i and i+1; in the modified
/// convention between axes i−1 and i (Craig's `a_{i−1}`, `α_{i−1}`).
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// The joint's name.
    pub name: String,
    /// Revolute (θ varies) or prismatic (d varies).
    pub kind: JointKind,
    /// Joint angle at the home pose.
    pub theta: f64,
    /// Joint offset at the home pose (the paper's b).
    pub d: f64,
    /// Link length.
    pub a: f64,
    /// Twist.
    pub alpha: f64,
    /// Hayati's rotation about Y, for nearly parallel axes; `None` for a plain DH row.
    pub beta: Option<f64>,
    /// How the source's joint position maps onto the DH variable (+1 or −1).
    pub sign: f64,
    /// How this row's axis relates to the next.
    pub relation: RowRelation,
    /// The source joint's position range `(lower, upper)` (rad or m), if known.
    pub limits: Option<(f64, f64)>,
}

impl DhRow {
    /// A plain DH row (no β, `sign = +1`); `relation` is `Tool` until an extraction sets it.
    pub fn new(
        name: impl Into<String>,
        kind: JointKind,
        theta: f64,
        d: f64,
        a: f64,
        alpha: f64,
    ) -> Self {
        Self {
            name: name.into(),
            kind,
            theta,
            d,
            a,
            alpha,
            beta: None,
            sign: 1.0,
            relation: RowRelation::Tool,
            limits: None,
        }
    }

    /// The row's transform at joint position `q`, in `convention`.
    ///
    /// Standard: `Rz(θ + s q) Tz(d) Tx(a) Rx(α) [Ry(β)]` (prismatic: `d + s q`).
    /// Modified: `Rx(α) [Ry(β)] Tx(a) Rz(θ + s q) Tz(d)`.
    ///
    /// ```
    /// use dhx_extract::{Convention, DhRow, JointKind};
    /// let row = DhRow::new("J1", JointKind::Revolute, 0.0, 0.1, 0.5, 0.0);
    /// let t = row.transform(Convention::Standard, std::f64::consts::FRAC_PI_2);
    /// assert!((t.translation.vector - nalgebra::Vector3::new(0.0, 0.5, 0.1)).norm() < 1e-15);
    /// ```
    pub fn transform(&self, convention: Convention, q: f64) -> Pose {
        RowFk::new(self, convention).transform(q)
    }
}

/// A row with what does not change with `q` worked out once (the twist's sines and
/// cosines): the same arithmetic as [`DhRow::transform`], so the same bits.
#[derive(Debug, Clone, Copy)]
struct RowFk {
    convention: Convention,
    kind: JointKind,
    theta: f64,
    d: f64,
    a: f64,
    sign: f64,
    twist: Rotation3<f64>,
}

impl RowFk {
    fn new(row: &DhRow, convention: Convention) -> Self {
        let rx = rot_x(row.alpha);
        Self {
            convention,
            kind: row.kind,
            theta: row.theta,
            d: row.d,
            a: row.a,
            sign: row.sign,
            twist: match row.beta {
                Some(beta) => rx * rot_y(beta),
                None => rx,
            },
        }
    }

    fn transform(&self, q: f64) -> Pose {
        let (theta, d) = match self.kind {
            JointKind::Revolute => (self.theta + self.sign * q, self.d),
            JointKind::Prismatic => (self.theta, self.d + self.sign * q),
        };
        let rz = rot_z(theta);
        let twist = self.twist;
        match self.convention {
            Convention::Standard => {
                let rzt = rz * Vector3::new(self.a, 0.0, 0.0) + Vector3::new(0.0, 0.0, d);
                Pose::from_parts(Translation3::from(rzt), rz * twist)
            }
            Convention::Modified => {
                let t = Vector3::new(self.a, 0.0, 0.0) + twist * Vector3::new(0.0, 0.0, d);
                Pose::from_parts(Translation3::from(t), twist * rz)
            }
        }
    }
}

fn rot_z(t: f64) -> Rotation3<f64> {
    let (s, c) = t.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

fn rot_x(t: f64) -> Rotation3<f64> {
    let (s, c) = t.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

fn rot_y(t: f64) -> Rotation3<f64> {
    let (s, c) = t.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// A DH table: base pose, rows, tool pose.
///
/// `FK(q) = base · A_1(q_1) ⋯ A_n(q_n) · tool`. `base` is DH frame 1 in the world for the
/// standard convention (frame 0 for the modified one), `tool` the tip frame in the last DH
/// frame.
#[derive(Debug, Clone, PartialEq)]
pub struct DhTable {
    /// The convention of the rows.
    pub convention: Convention,
    /// World → first DH frame.
    pub base: Pose,
    /// Last DH frame → tip.
    pub tool: Pose,
    /// The rows, base to tip.
    pub rows: Vec<DhRow>,
}

impl DhTable {
    /// A standard table of joints named `J1`, `J2`, … from `(kind, θ, d, a, α)` rows, with
    /// identity base and tool (set them with struct update syntax).
    ///
    /// ```
    /// use dhx_extract::{DhTable, JointKind::Revolute};
    /// let planar = DhTable::standard(&[(Revolute, 0.0, 0.0, 0.5, 0.0), (Revolute, 0.0, 0.0, 0.3, 0.0)]);
    /// assert!((planar.fk(&[0.0, 0.0]).translation.x - 0.8).abs() < 1e-15);
    /// ```
    pub fn standard(rows: &[(JointKind, f64, f64, f64, f64)]) -> Self {
        Self {
            convention: Convention::Standard,
            base: Pose::identity(),
            tool: Pose::identity(),
            rows: rows
                .iter()
                .enumerate()
                .map(|(i, &(kind, theta, d, a, alpha))| {
                    DhRow::new(format!("J{}", i + 1), kind, theta, d, a, alpha)
                })
                .collect(),
        }
    }

    /// The tip pose at joint positions `q` (one per row).
    ///
    /// # Panics
    /// If `q.len()` differs from the number of rows (a programming error).
    pub fn fk(&self, q: &[f64]) -> Pose {
        assert_eq!(q.len(), self.rows.len(), "one joint position per DH row");
        let mut t = self.base;
        for (row, &qi) in self.rows.iter().zip(q) {
            t *= row.transform(self.convention, qi);
        }
        t * self.tool
    }

    /// The forward kinematics prepared for many poses: each row's fixed part worked out
    /// once, a revolute row then costs one sine and cosine (shared with the other side of a
    /// check) and one product. A standard row is `Z(±q)·A(0)` and a modified one `A(0)·Z(±q)`
    /// (a turn about z commutes with a slide along it). Its poses are those of
    /// [`DhTable::fk`] to rounding.
    ///
    /// ```
    /// use dhx_extract::{DhTable, JointKind::Revolute};
    /// let t = DhTable::standard(&[(Revolute, 0.1, 0.2, 0.5, 1.0), (Revolute, 0.0, 0.0, 0.3, -0.4)]);
    /// let (a, b) = (t.kinematics().fk(&[0.3, -1.2]), t.fk(&[0.3, -1.2]));
    /// assert!((a.translation.vector - b.translation.vector).norm() < 1e-15);
    /// assert!((a.rotation.matrix() - b.rotation.matrix()).norm() < 1e-15);
    /// ```
    pub fn kinematics(&self) -> ZChain {
        let mut chain = ZChain::new(self.base);
        for row in &self.rows {
            let fixed = row.transform(self.convention, 0.0);
            match self.convention {
                Convention::Standard => chain.joint(row.kind, row.sign).fixed(&fixed),
                Convention::Modified => chain.fixed(&fixed).joint(row.kind, row.sign),
            };
        }
        chain.fixed(&self.tool);
        chain
    }

    /// The world pose, at `q`, of the DH frame whose Z is joint i's axis, for each joint:
    /// standard frames 1..n, modified frames 1..n.
    pub fn joint_frames(&self, q: &[f64]) -> Vec<Pose> {
        assert_eq!(q.len(), self.rows.len(), "one joint position per DH row");
        let mut t = self.base;
        let mut out = Vec::with_capacity(self.rows.len());
        for (row, &qi) in self.rows.iter().zip(q) {
            match self.convention {
                Convention::Standard => {
                    out.push(t);
                    t *= row.transform(self.convention, qi);
                }
                Convention::Modified => {
                    t *= row.transform(self.convention, qi);
                    out.push(t);
                }
            }
        }
        out
    }

    /// The world pose, at `q`, of the frame each link carries, links 1..n (the body joint i
    /// moves): `base · A1 ⋯ Ai` in both conventions. A standard link's frame sits at its
    /// far end (Z on the next joint's axis), a modified link's at its own joint; the
    /// Robotics Toolbox gives a link's centre of mass and inertia in this frame.
    pub fn link_frames(&self, q: &[f64]) -> Vec<Pose> {
        assert_eq!(q.len(), self.rows.len(), "one joint position per DH row");
        let mut t = self.base;
        self.rows
            .iter()
            .zip(q)
            .map(|(row, &qi)| {
                t *= row.transform(self.convention, qi);
                t
            })
            .collect()
    }

    /// The joint axes of this table at the home pose, and its tool frame: the input the
    /// engine would need to rebuild the table. Used to make assets from published tables and
    /// as one side of round-trip tests.
    pub fn axes(&self) -> RobotAxes {
        let q = vec![0.0; self.rows.len()];
        let axes = self
            .joint_frames(&q)
            .iter()
            .zip(&self.rows)
            .map(|(f, row)| JointAxis {
                name: row.name.clone(),
                kind: row.kind,
                point: Some(Point3::from(f.translation.vector)),
                direction: f.rotation * Vector3::z(),
                limits: row.limits,
                tolerance: None,
            })
            .collect();
        RobotAxes {
            axes,
            tool: Tool::Frame(self.fk(&q)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        /// The prepared FK (rows composed column by column) against the product of each
        /// row's own transform, in both conventions, with prismatic rows, signs −1 and
        /// Hayati β, under a random base and tool.
        #[test]
        fn prepared_fk_equals_the_product_of_row_transforms(
            v in proptest::collection::vec(-3.0f64..3.0, 80),
            n in 1usize..8,
            modified: bool,
        ) {
            let mut it = v.iter().cycle().copied();
            let mut x = || it.next().unwrap();
            let convention = if modified { Convention::Modified } else { Convention::Standard };
            let rows: Vec<DhRow> = (0..n)
                .map(|i| DhRow {
                    kind: if x() > 1.0 { JointKind::Prismatic } else { JointKind::Revolute },
                    beta: (i % 3 == 1).then(&mut x),
                    sign: if x() > 0.0 { 1.0 } else { -1.0 },
                    ..DhRow::new("J", JointKind::Revolute, x(), x(), x(), x())
                })
                .collect();
            let pose = |x: &mut dyn FnMut() -> f64| {
                Pose::from_parts(
                    Translation3::new(x(), x(), x()),
                    Rotation3::from_euler_angles(x(), x(), x()),
                )
            };
            let table = DhTable { convention, base: pose(&mut x), tool: pose(&mut x), rows };
            let q: Vec<f64> = (0..n).map(|_| x()).collect();
            let mut plain = table.base;
            for (row, &qi) in table.rows.iter().zip(&q) {
                plain *= row.transform(convention, qi);
            }
            plain *= table.tool;
            let fast = table.kinematics().fk(&q);
            let scale = 1.0 + plain.translation.vector.norm();
            proptest::prop_assert!((fast.translation.vector - plain.translation.vector).norm() < 1e-13 * scale);
            proptest::prop_assert!((fast.rotation.matrix() - plain.rotation.matrix()).norm() < 1e-13);
        }
    }

    fn row(theta: f64, d: f64, a: f64, alpha: f64) -> DhRow {
        DhRow::new("J", JointKind::Revolute, theta, d, a, alpha)
    }

    /// The closed-form planar two-link arm: x = l1 cos q1 + l2 cos(q1+q2), y likewise.
    #[test]
    fn planar_arm_matches_closed_form() {
        for convention in [Convention::Standard, Convention::Modified] {
            let (l1, l2) = (0.7, 0.4);
            let rows = match convention {
                Convention::Standard => vec![row(0.0, 0.0, l1, 0.0), row(0.0, 0.0, l2, 0.0)],
                Convention::Modified => vec![row(0.0, 0.0, 0.0, 0.0), row(0.0, 0.0, l1, 0.0)],
            };
            let tool = match convention {
                Convention::Standard => Pose::identity(),
                Convention::Modified => Pose::translation(l2, 0.0, 0.0),
            };
            let table = DhTable {
                convention,
                base: Pose::identity(),
                tool,
                rows,
            };
            for &(q1, q2) in &[(0.3, -1.1), (2.0, 0.5), (-3.0, 3.0)] {
                let p = table.fk(&[q1, q2]).translation.vector;
                let x = l1 * f64::cos(q1) + l2 * f64::cos(q1 + q2);
                let y = l1 * f64::sin(q1) + l2 * f64::sin(q1 + q2);
                assert!(
                    (p - Vector3::new(x, y, 0.0)).norm() < 1e-14,
                    "{convention:?}"
                );
            }
        }
    }

    /// The standard transform written out as the textbook matrix.
    #[test]
    fn standard_transform_is_the_textbook_matrix() {
        let (t, d, a, al) = (0.3, 0.2, 0.5, -0.8);
        let m = row(t, d, a, al)
            .transform(Convention::Standard, 0.0)
            .to_homogeneous();
        let (st, ct, sa, ca) = (t.sin(), t.cos(), al.sin(), al.cos());
        let want = nalgebra::Matrix4::new(
            ct,
            -st * ca,
            st * sa,
            a * ct,
            st,
            ct * ca,
            -ct * sa,
            a * st,
            0.0,
            sa,
            ca,
            d,
            0.0,
            0.0,
            0.0,
            1.0,
        );
        assert!((m - want).norm() < 1e-15);
        let m = row(t, d, a, al)
            .transform(Convention::Modified, 0.0)
            .to_homogeneous();
        let want = nalgebra::Matrix4::new(
            ct,
            -st,
            0.0,
            a,
            st * ca,
            ct * ca,
            -sa,
            -sa * d,
            st * sa,
            ct * sa,
            ca,
            ca * d,
            0.0,
            0.0,
            0.0,
            1.0,
        );
        assert!((m - want).norm() < 1e-15);
    }
}
