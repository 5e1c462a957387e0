//! Writes `assets/traces/puma560_tracker.csv`: what a laser tracker would record on a PUMA 560
//! whose real geometry differs from its published table by a few tenths of a millimetre and
//! hundredths of a degree, with 20 um noise and a few bad shots.
//!
//! ```text
//! cargo run -p dhx-measure --example make_traces
//! ```

use dhx_extract::{Convention, DhRow, DhTable, JointKind, Pose};
use dhx_measure::{Simulation, simulate, to_csv};
use nalgebra::{Point3, Vector3};
use std::f64::consts::FRAC_PI_2;

fn main() -> std::io::Result<()> {
    let r = JointKind::Revolute;
    // the published PUMA 560 (assets/published-dh.json) with "as built" errors
    let rows = [
        (0.0004, 0.67183, 0.0, FRAC_PI_2),
        (-0.0011, 0.0, 0.4318 + 0.0003, 0.0002),
        (0.0007, 0.15005 - 0.0002, 0.0203, -FRAC_PI_2 + 0.0009),
        (0.0, 0.4318 - 0.0002, 0.0001, FRAC_PI_2 - 0.0004),
        (0.0015, 0.0, 0.0, -FRAC_PI_2 + 0.0006),
        (0.0, 0.0, 0.0, 0.0),
    ];
    let table = DhTable {
        convention: Convention::Standard,
        // the tracker stands 2.1 m away, turned 30 degrees about its vertical
        base: Pose::translation(2.1, -0.4, -0.8)
            * Pose::rotation(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_6)),
        tool: Pose::translation(0.0, 0.0, 0.05625),
        rows: rows
            .iter()
            .enumerate()
            .map(|(i, &(t, d, a, al))| DhRow::new(format!("J{}", i + 1), r, t, d, a, al))
            .collect(),
    };
    // `make_traces ROWS_PER_JOINT OUT.csv` writes a large file for the benchmarks instead
    let args: Vec<String> = std::env::args().skip(1).collect();
    let count = args.first().and_then(|a| a.parse().ok()).unwrap_or(36);
    let sim = Simulation {
        span: 70f64.to_radians(),
        count,
        noise: 20e-6,
        outliers: 0.03,
        outlier_size: 2e-3,
        target: Point3::new(0.09, 0.06, 0.04),
        seed: 560,
    };
    let traces = simulate(&table, &sim);
    let header = "# A laser-tracker export (simulated by `cargo run -p dhx-measure --example make_traces`):\n\
# a PUMA 560 whose geometry departs from its published table by tenths of a millimetre and\n\
# hundredths of a degree, one joint moved at a time through 70 degrees about home, 20 um noise,\n\
# 3% bad shots. Metres and radians; the tracker's frame is not the robot's.\n";
    let path = args.get(1).map_or(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/traces/puma560_tracker.csv"
        ),
        String::as_str,
    );
    std::fs::write(path, format!("{header}{}", to_csv(&traces)))?;
    println!("wrote {path}");
    Ok(())
}
