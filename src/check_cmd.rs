//! `dhx check`: a URDF's joints against its own visual meshes.

use crate::args::{CheckArgs, CheckFormatArg};
use crate::extract_cmd::{input_failure, package_path, source_options};
use crate::{Failure, output};
use anyhow::anyhow;
use dhx_pipeline::{CheckReport, CheckTolerance, JointVerdict};
use std::fmt::Write as _;

pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let tol = CheckTolerance {
        angle: a.tol_angle,
        offset: a.tol_offset,
    };
    let report = dhx_pipeline::check_urdf(
        &a.input,
        &source_options(&a.source),
        &package_path(&a.package_path),
        &tol,
    )
    .map_err(input_failure)?;
    for n in &report.notes {
        eprintln!("dhx: warning: {n}");
    }
    if report.checked() == 0 {
        eprintln!(
            "dhx: warning: {}: no joint has mesh evidence: nothing was checked",
            report.file
        );
    }
    let text = match a.format {
        CheckFormatArg::Table => table(&report, &tol),
        CheckFormatArg::Json => {
            serde_json::to_string_pretty(&dhx_pipeline::check_json(&report))
                .map_err(|e| Failure::from(anyhow!(e)))?
                + "\n"
        }
    };
    output::print(&text)?;
    if report.disagrees() {
        let bad: Vec<&str> = report
            .joints
            .iter()
            .filter(|j| j.verdict.fails())
            .map(|j| j.name.as_str())
            .collect();
        return Err(Failure::verification(anyhow!(
            "{}: the URDF disagrees with its meshes at joint(s) {}",
            report.file,
            bad.join(", ")
        )));
    }
    Ok(())
}

fn table(r: &CheckReport, tol: &CheckTolerance) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: chain {} → {}, URDF joint axes against the visual meshes (tolerance {:.1} mrad, {:.2} mm or 5× the fit residual)",
        r.file,
        r.chain.0,
        r.chain.1,
        tol.angle * 1e3,
        tol.offset * 1e3
    );
    let _ = writeln!(
        s,
        "{:<24} {:<12} {:>10} {:>10} {:>6} {:>8} {:>9}  evidence",
        "joint", "verdict", "angle/mrad", "offset/mm", "conf", "gap/mm", "rms/µm"
    );
    let count = |v: JointVerdict| r.joints.iter().filter(|j| j.verdict == v).count();
    let summary = format!(
        "{} of {} joints checked against the meshes: {} agree, {} disagree (or conflict, or are misaligned), {} ambiguous; {} without evidence\n",
        r.checked(),
        r.joints.len(),
        count(JointVerdict::Agrees),
        r.joints.iter().filter(|j| j.verdict.fails()).count(),
        count(JointVerdict::Ambiguous),
        count(JointVerdict::NoEvidence)
    );
    for j in &r.joints {
        let m = &j.mesh;
        let evidence = if let (None, Some(sp)) = (m.axis, &m.split) {
            let (_, po) = dhx_pipeline::feature_offset(&j.urdf, &sp.parent);
            let (_, co) = dhx_pipeline::feature_offset(&j.urdf, &sp.child);
            format!(
                "mating circles not coaxial: {} r{:.2} and {} r{:.2} mm face each other {:.2} mm apart across the axis ({:.2} mm along it); the URDF axis is {:.3} and {:.3} mm from them",
                j.parent,
                sp.parent.radius * 1e3,
                j.child,
                sp.child.radius * 1e3,
                sp.offset * 1e3,
                sp.gap * 1e3,
                po * 1e3,
                co * 1e3
            )
        } else if m.axis.is_none() {
            format!(
                "no coaxial features on {} ({} circles) and {} ({} circles)",
                j.parent, m.circles.0, j.child, m.circles.1
            )
        } else {
            let radii = |side| {
                m.features
                    .iter()
                    .filter(|f| f.side == side)
                    .map(|f| format!("r{:.1}", f.radius * 1e3))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            format!(
                "{}{} [{}] ~ {} [{}] mm{}",
                if j.verdict == JointVerdict::Conflicts {
                    "nothing near the URDF axis; the bodies' only family lies elsewhere (a wrong axis, or links in line?): "
                } else {
                    ""
                },
                j.parent,
                radii(dhx_cad::Side::Parent),
                j.child,
                radii(dhx_cad::Side::Child),
                if m.rivals > 0 {
                    format!(", {} other families", m.rivals)
                } else {
                    String::new()
                }
            )
        };
        let num = |v: f64, k: f64, p: usize| {
            if v.is_finite() {
                format!("{:.*}", p, v * k)
            } else {
                "-".into()
            }
        };
        let _ = writeln!(
            s,
            "{:<24} {:<12} {:>10} {:>10} {:>6.2} {:>8} {:>9}  {}",
            j.name,
            j.verdict.as_str(),
            num(j.angle, 1e3, 3),
            num(j.offset, 1e3, 3),
            m.confidence,
            // a split's gap and residual are its two circles'
            num(m.split.as_ref().map_or(m.gap, |s| s.gap), 1e3, 2),
            num(
                m.split
                    .as_ref()
                    .map_or(m.rms, |s| s.parent.rms.max(s.child.rms)),
                1e6,
                1
            ),
            evidence
        );
    }
    s.push_str(&summary);
    s
}
