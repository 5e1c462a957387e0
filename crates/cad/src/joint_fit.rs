//! A CAD joint's axis and the evidence behind it, as the axes JSON, the tables and
//! `--format json` report it.

use crate::mesh_joints::MeshJoint;
use nalgebra::{Point3, Vector3};

/// The axis of one joint and its evidence.
#[derive(Debug, Clone, PartialEq)]
pub struct JointAxisFit {
    /// A point of the axis (m): the mating point, between the two parts' nearest features.
    pub point: Point3<f64>,
    /// Unit direction, in the joint's sense.
    pub direction: Vector3<f64>,
    /// (parent, child) feature pairs fitted.
    pub pairs: usize,
    /// Of which flush (touching along the axis).
    pub flush: usize,
    /// The radius of its largest supporting feature (m).
    pub radius: f64,
    /// RMS fit residual of its features (m).
    pub rms: f64,
    /// 1σ of the axis direction (rad): its fit's covariance with the vertices' own
    /// precision added; infinite when nothing was fitted.
    pub direction_sigma: f64,
    /// 1σ of the axis position across it, at `point` (m), likewise.
    pub position_sigma: f64,
    /// The runner-up family's score as a fraction of this one's (0 when there is none).
    pub runner_up: f64,
    /// The runner-up axis (a first estimate of its line), if there is one.
    pub runner_up_axis: Option<(Point3<f64>, Vector3<f64>)>,
    /// Indices of the parent's and the child's circles fitted (into the parts' circle
    /// lists; empty for housing cylinders and axes given by a manifest).
    pub circles: (Vec<usize>, Vec<usize>),
    /// How many of the family's features near the mating point were left out of the fit
    /// (they disagree with its cleanest).
    pub rejected: usize,
    /// The residual over radius of the cleanest feature kept.
    pub cleanest: f64,
}

impl JointAxisFit {
    /// The share of the joint's candidate support this axis has: 1 without a runner-up,
    /// 0.5 for a tie.
    pub fn confidence(&self) -> f64 {
        1.0 / (1.0 + self.runner_up)
    }

    /// An axis without evidence (a manifest's, or a slide's): infinite σ, no pairs.
    pub(crate) fn none(point: Point3<f64>, direction: Vector3<f64>) -> Self {
        JointAxisFit {
            point,
            direction,
            pairs: 0,
            flush: 0,
            radius: 0.0,
            rms: 0.0,
            direction_sigma: f64::INFINITY,
            position_sigma: f64::INFINITY,
            runner_up: 0.0,
            runner_up_axis: None,
            circles: (Vec::new(), Vec::new()),
            rejected: 0,
            cleanest: 0.0,
        }
    }

    /// The evidence engine's joint, written through its mating point `contact` in the sense
    /// `direction` (the joint's fitted direction or its opposite).
    pub(crate) fn of_mesh(j: &MeshJoint, contact: Point3<f64>, direction: Vector3<f64>) -> Self {
        let parents = j
            .features
            .iter()
            .filter(|f| f.side == crate::Side::Parent)
            .count();
        JointAxisFit {
            point: contact,
            direction,
            pairs: parents * (j.features.len() - parents),
            flush: j.flush,
            radius: j.features.iter().map(|f| f.radius).fold(0.0, f64::max),
            rms: j.rms,
            direction_sigma: j.direction_sigma,
            position_sigma: j.position_sigma,
            // the family's share of the support, as a runner-up's fraction
            runner_up: if j.confidence > 0.0 {
                (1.0 - j.confidence) / j.confidence
            } else {
                f64::INFINITY
            },
            runner_up_axis: j.rival_axis,
            circles: j.circle_ids.clone(),
            rejected: j.rejected.len(),
            cleanest: j.cleanest,
        }
    }
}
