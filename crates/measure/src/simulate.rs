//! A test generator: the traces a tracker would record on a robot of known DH table.

use crate::read_traces::{TraceJoint, TracePoint, Traces};
use dhx_extract::DhTable;
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// What to simulate.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// Arc (rad) or travel (m) each joint moves through, centred on its home position.
    pub span: f64,
    /// Points per joint on the arc (the home position is added as its first row).
    pub count: usize,
    /// Standard deviation (m) of the Gaussian noise on each coordinate.
    pub noise: f64,
    /// Fraction of points replaced by outliers.
    pub outliers: f64,
    /// How far (m) an outlier lies from its true position.
    pub outlier_size: f64,
    /// The target in the tip frame (m).
    pub target: Point3<f64>,
    /// Seed.
    pub seed: u64,
}

/// Traces of `table`'s tip target, one joint moving at a time, the others at home. Lines are
/// numbered as a CSV with one header line would be.
pub fn simulate(table: &DhTable, sim: &Simulation) -> Traces {
    let mut rng = ChaCha8Rng::seed_from_u64(sim.seed);
    let noise = Normal::new(0.0, sim.noise.max(0.0)).expect("a finite standard deviation");
    let n = table.rows.len();
    let mut line = 1;
    let joints = (0..n)
        .map(|i| {
            let qs = std::iter::once(0.0)
                .chain((0..sim.count).map(|k| {
                    -sim.span / 2.0 + sim.span * k as f64 / (sim.count.max(2) - 1) as f64
                }));
            let points = qs
                .map(|qi| {
                    let mut q = vec![0.0; n];
                    q[i] = qi;
                    let mut p = table.fk(&q) * sim.target;
                    if sim.noise > 0.0 {
                        p += Vector3::new(
                            noise.sample(&mut rng),
                            noise.sample(&mut rng),
                            noise.sample(&mut rng),
                        );
                    }
                    if qi != 0.0 && rng.random::<f64>() < sim.outliers {
                        let dir = Vector3::new(
                            rng.random::<f64>() - 0.5,
                            rng.random::<f64>() - 0.5,
                            rng.random::<f64>() - 0.5,
                        );
                        p += dir.normalize() * sim.outlier_size;
                    }
                    line += 1;
                    TracePoint {
                        line,
                        point: p,
                        q: Some(qi),
                    }
                })
                .collect();
            TraceJoint {
                name: format!("J{}", i + 1),
                points,
            }
        })
        .collect();
    Traces {
        joints,
        notes: Vec::new(),
    }
}

/// The traces as the CSV of `docs/formats.md` (metres, radians), for examples and assets.
pub fn to_csv(traces: &Traces) -> String {
    let mut out = String::from("joint,x,y,z,q\n");
    for (i, j) in traces.joints.iter().enumerate() {
        for p in &j.points {
            out += &format!(
                "{},{},{},{},{}\n",
                i + 1,
                p.point.x,
                p.point.y,
                p.point.z,
                p.q.map(|q| q.to_string()).unwrap_or_default()
            );
        }
    }
    out
}
