//! Measured robots: traces simulated from known DH tables give those robots back.
//!
//! The truth is the simulating table's own forward kinematics; the reference for noisy data
//! is a full geometric least-squares fit of the same points started at the true circle.

use dhx_extract::{Config, DhTable, JointKind, Pose, extract};
use dhx_geom::{Line, refine_circle};
use dhx_measure::{
    MeasureConfig, MeasureNote, Simulation, axes_from_traces, read_traces, simulate, to_csv,
};
use nalgebra::{Point3, Vector3};
use std::f64::consts::FRAC_PI_2;

fn table(rows: &[(JointKind, f64, f64, f64, f64)]) -> DhTable {
    DhTable {
        base: Pose::translation(0.8, -0.3, 0.1) * Pose::rotation(Vector3::new(0.1, -0.05, 0.3)),
        ..DhTable::standard(rows)
    }
}

fn puma() -> DhTable {
    use JointKind::Revolute as R;
    table(&[
        (R, 0.0, 0.67183, 0.0, FRAC_PI_2),
        (R, 0.0, 0.0, 0.4318, 0.0),
        (R, 0.0, 0.15005, 0.0203, -FRAC_PI_2),
        (R, 0.0, 0.4318, 0.0, FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, 0.0),
    ])
}

/// A Stanford-like arm: a prismatic third joint.
fn stanford() -> DhTable {
    use JointKind::{Prismatic as P, Revolute as R};
    table(&[
        (R, 0.0, 0.412, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.154, 0.0, FRAC_PI_2),
        (P, 0.0, 0.5, 0.0, 0.0),
        (R, 0.0, 0.0, 0.0, -FRAC_PI_2),
        (R, 0.0, 0.0, 0.0, FRAC_PI_2),
        (R, 0.0, 0.263, 0.0, 0.0),
    ])
}

fn sim(span: f64, noise: f64, outliers: f64, seed: u64) -> Simulation {
    Simulation {
        span,
        count: 40,
        noise,
        outliers,
        outlier_size: 5e-3,
        // off every axis, as a tracker target on a tool must be
        target: Point3::new(0.11, -0.07, 0.13),
        seed,
    }
}

fn prismatic_of(t: &DhTable) -> Vec<String> {
    t.rows
        .iter()
        .filter(|r| r.kind == JointKind::Prismatic)
        .map(|r| r.name.clone())
        .collect()
}

/// Angle and distance between a measured axis and the true one.
fn axis_error(t: &DhTable, i: usize, point: Point3<f64>, dir: Vector3<f64>) -> (f64, f64) {
    let f = t.joint_frames(&vec![0.0; t.rows.len()])[i];
    let e = f.rotation * Vector3::z();
    let truth = Line::through(Point3::from(f.translation.vector), e).unwrap();
    let angle = dir
        .normalize()
        .cross(&e)
        .norm()
        .atan2(dir.normalize().dot(&e));
    (angle, truth.distance_to_point(&point))
}

#[test]
fn noise_free_traces_give_the_robot_to_1e_9() {
    for truth in [puma(), stanford()] {
        let traces = simulate(&truth, &sim(1.2, 0.0, 0.0, 1));
        // through the CSV, as a user would
        let traces = read_traces(&to_csv(&traces), None).unwrap();
        let cfg = MeasureConfig {
            prismatic: prismatic_of(&truth),
            ..MeasureConfig::default()
        };
        let m = axes_from_traces(&traces, &cfg).unwrap();
        for (i, a) in m.axes.axes.iter().enumerate() {
            let (ang, dist) = axis_error(&truth, i, a.point.unwrap(), a.direction);
            assert!(ang < 1e-9, "joint {} direction off by {ang:e}", i + 1);
            if a.kind == JointKind::Revolute {
                assert!(dist < 1e-9, "joint {} position off by {dist:e}", i + 1);
            }
            assert!(m.fits[i].rejected_lines.is_empty());
        }
        let x = extract(&m.axes, &Config::default()).unwrap();
        // the measured table moves the target exactly as the true robot does
        let mut s = 7u64;
        for _ in 0..20 {
            let q: Vec<f64> = (0..truth.rows.len())
                .map(|_| {
                    s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                    ((s >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0
                })
                .collect();
            let want = truth.fk(&q) * sim(1.0, 0.0, 0.0, 0).target;
            let got = x.table.fk(&q).translation.vector;
            assert!((want.coords - got).norm() < 1e-9, "{q:?}");
        }
    }
}

/// Over many seeded trials with tracker-like noise, dhx's axes are as good as a full
/// geometric least-squares fit of the same points (started from the truth): within 1.5x.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "a statistical study (40 trials x 6 joints): run in release, as .ci/run does"
)]
fn noisy_traces_are_as_good_as_a_full_geometric_fit() {
    let truth = puma();
    let (mut ours, mut reference) = (0.0, 0.0);
    let (mut ours_pos, mut reference_pos) = (0.0, 0.0);
    let (mut within, mut total) = (0, 0);
    for seed in 0..40 {
        let traces = simulate(&truth, &sim(1.0, 20e-6, 0.0, seed));
        let m = axes_from_traces(&traces, &MeasureConfig::default()).unwrap();
        for (i, joint) in traces.joints.iter().enumerate() {
            let a = &m.axes.axes[i];
            let (ang, dist) = axis_error(&truth, i, a.point.unwrap(), a.direction);
            ours += ang * ang;
            ours_pos += dist * dist;
            total += 1;
            within += usize::from(ang <= 2.0 * m.fits[i].sigma_direction);
            let pts: Vec<Point3<f64>> = joint.points.iter().map(|p| p.point).collect();
            let f = truth.joint_frames(&[0.0; 6])[i];
            let e = f.rotation * Vector3::z();
            let c0 = Line::through(Point3::from(f.translation.vector), e)
                .unwrap()
                .project(&pts[0]);
            let r0 = (pts[0] - c0).norm();
            let best = refine_circle(&pts, c0, e, r0).unwrap();
            let (ra, rd) = axis_error(&truth, i, best.center, best.normal);
            let ra = ra.min(std::f64::consts::PI - ra);
            reference += ra * ra;
            reference_pos += rd * rd;
        }
    }
    let ratio = (ours / reference).sqrt();
    let ratio_pos = (ours_pos / reference_pos).sqrt();
    // figures for docs/PERFORMANCE.md (cargo test -p dhx-measure --release -- --nocapture)
    eprintln!(
        "sigma 20 um, 57 deg arcs, 40 trials x 6 joints: RMS axis error {:.3e} rad / {:.3e} m; full geometric fit {:.3e} rad / {:.3e} m; ratio {ratio:.4} / {ratio_pos:.4}; {within} of {total} within 2 sigma",
        (ours / total as f64).sqrt(),
        (ours_pos / total as f64).sqrt(),
        (reference / total as f64).sqrt(),
        (reference_pos / total as f64).sqrt()
    );
    assert!(
        ratio <= 1.5 && ratio_pos <= 1.5,
        "direction {ratio:.3}, position {ratio_pos:.3}"
    );
    // the stated uncertainty is honest: a Rayleigh-distributed error stays within 2 sigma
    // 98% of the time
    assert!(
        within * 100 >= 90 * total,
        "{within} of {total} within 2 sigma"
    );
}

#[test]
fn ten_percent_outliers_are_rejected_and_named() {
    let truth = puma();
    let clean = simulate(&truth, &sim(1.0, 20e-6, 0.0, 3));
    let dirty = simulate(&truth, &sim(1.0, 20e-6, 0.10, 3));
    let outlier_lines: Vec<u64> = clean
        .joints
        .iter()
        .zip(&dirty.joints)
        .flat_map(|(c, d)| c.points.iter().zip(&d.points))
        .filter(|(a, b)| (a.point - b.point).norm() > 1e-3)
        .map(|(_, b)| b.line)
        .collect();
    assert!(outlier_lines.len() > 10, "the simulation made outliers");
    let m = axes_from_traces(&dirty, &MeasureConfig::default()).unwrap();
    let rejected: Vec<u64> = m
        .fits
        .iter()
        .flat_map(|f| f.rejected_lines.clone())
        .collect();
    for l in &outlier_lines {
        assert!(rejected.contains(l), "outlier on line {l} was kept");
    }
    // the warning names the same lines the fits rejected
    let named: Vec<u64> = m
        .warnings
        .iter()
        .filter_map(|w| match w {
            MeasureNote::Outliers { lines, .. } => Some(lines.clone()),
            _ => None,
        })
        .flatten()
        .collect();
    assert_eq!(named, rejected);
    assert!(
        m.warnings
            .iter()
            .any(|w| w.to_string().contains("rejected as outliers"))
    );
    // what is left is as good as its own stated uncertainty says
    for (i, f) in m.fits.iter().enumerate() {
        let (a, p) = axis_error(
            &truth,
            i,
            m.axes.axes[i].point.unwrap(),
            m.axes.axes[i].direction,
        );
        assert!(
            a < 4.0 * f.sigma_direction,
            "joint {}: {a:e} vs sigma {:e}",
            i + 1,
            f.sigma_direction
        );
        assert!(
            p < 4.0 * f.sigma_position,
            "joint {}: {p:e} vs sigma {:e}",
            i + 1,
            f.sigma_position
        );
    }
}

#[test]
fn short_arcs_warn_with_the_uncertainty_and_too_few_points_are_an_error() {
    let truth = puma();
    let short = simulate(&truth, &sim(20f64.to_radians(), 20e-6, 0.0, 5));
    let m = axes_from_traces(&short, &MeasureConfig::default()).unwrap();
    let w = m
        .warnings
        .iter()
        .find(|w| matches!(w, MeasureNote::ShortArc { .. }))
        .expect("a short-arc warning");
    let MeasureNote::ShortArc {
        sigma_direction, ..
    } = w
    else {
        unreachable!()
    };
    assert_eq!(*sigma_direction, m.fits[0].sigma_direction);
    let w = w.to_string();
    assert!(
        w.contains("spans only") && w.contains("rad in direction"),
        "{w}"
    );
    assert!(
        m.fits[0].sigma_direction > 1e-5,
        "{}",
        m.fits[0].sigma_direction
    );
    let csv = "joint,x,y,z,q\n1,0.5,0,0,0\n1,0,0.5,0,1.57\n1,-0.5,0,0,3.14\n2,1,0,0,0\n2,1,0,1,1\n";
    let e =
        axes_from_traces(&read_traces(csv, None).unwrap(), &MeasureConfig::default()).unwrap_err();
    assert!(
        e.to_string().contains("joint \"J2\"") && e.to_string().contains("too few"),
        "{e}"
    );
}

#[test]
fn the_axis_sense_follows_q() {
    // the same circle traced with q decreasing along the rows: sorted by q, the axis flips
    let mut csv = String::from("joint,x,y,z,q\n");
    for k in 0..10 {
        let t = k as f64 * 0.3;
        csv += &format!("1,{},{},0,{}\n", t.cos(), t.sin(), -t);
    }
    let m = axes_from_traces(&read_traces(&csv, None).unwrap(), &MeasureConfig::default()).unwrap();
    assert!((m.axes.axes[0].direction.z + 1.0).abs() < 1e-12);
    assert!((m.fits[0].q_ratio.unwrap() - 1.0).abs() < 1e-9);
}

/// A row at 1e300 m (a corrupted export) is one more outlier: it must not set the scale
/// of the repeated-position weld (which would merge every row into one) or break the fit.
#[test]
fn a_wild_coordinate_is_an_outlier_named_by_its_line() {
    let truth = puma();
    let mut traces = simulate(&truth, &sim(1.0, 20e-6, 0.0, 5));
    let wild = &mut traces.joints[1].points[7];
    wild.point.x = 1e300;
    let line = wild.line;
    let m = axes_from_traces(&traces, &MeasureConfig::default()).unwrap();
    assert_eq!(m.fits[1].rejected_lines, vec![line]);
    let (ang, dist) = axis_error(
        &truth,
        1,
        m.axes.axes[1].point.unwrap(),
        m.axes.axes[1].direction,
    );
    let f = &m.fits[1];
    assert!(ang < 5.0 * f.sigma_direction && dist < 5.0 * f.sigma_position);
}

/// Beyond 20,000 distinct points a joint is fitted on a sample, then refined over every
/// point it keeps until a step is 1% of the fit's uncertainty: the result is the full
/// geometric least-squares fit of exactly the rows it keeps (refined to f64's limit from
/// the true circle, an independent start) to within a few hundredths of its uncertainty.
#[test]
fn many_rows_give_the_full_fit_of_the_rows_they_keep() {
    let truth = puma();
    let s = Simulation {
        count: 24_000,
        ..sim(1.0, 20e-6, 0.03, 11)
    };
    let traces = simulate(&truth, &s);
    let m = axes_from_traces(&traces, &MeasureConfig::default()).unwrap();
    for (i, (joint, fit)) in traces.joints.iter().zip(&m.fits).enumerate() {
        assert!(joint.points.len() > 20_000);
        let kept: Vec<Point3<f64>> = joint
            .points
            .iter()
            .filter(|p| !fit.rejected_lines.contains(&p.line))
            .map(|p| p.point)
            .collect();
        assert_eq!(kept.len(), fit.points);
        let f = truth.joint_frames(&[0.0; 6])[i];
        let e = f.rotation * Vector3::z();
        let home = traces.joints[i].points[0].point;
        let centre = Point3::from(f.translation.vector)
            + e * (home - Point3::from(f.translation.vector)).dot(&e);
        let full = refine_circle(&kept, centre, e, (home - centre).norm()).unwrap();
        let axis = &m.axes.axes[i];
        let angle = axis.direction.cross(&full.normal).norm();
        let offset = (axis.point.unwrap() - full.center)
            .cross(&full.normal)
            .norm();
        assert!(
            angle < 0.05 * fit.sigma_direction && offset < 0.05 * fit.sigma_position,
            "joint {}: {angle:e} rad ({:.3} sigma), {offset:e} m ({:.3} sigma) from the full fit",
            i + 1,
            angle / fit.sigma_direction,
            offset / fit.sigma_position
        );
    }
}
