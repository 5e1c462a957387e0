//! `dhx axes`: the joint axes of any input, as an axes JSON file.

use crate::args::AxesArgs;
use crate::extract_cmd::{input_failure, package_path, source_options};
use crate::{Failure, output};
use dhx_extract::JointKind;
use dhx_formats::{AxisDiagnostics, FoundAxis};

pub fn run(a: &AxesArgs) -> Result<(), Failure> {
    if a.from_meshes {
        return from_meshes(a);
    }
    let found = dhx_pipeline::load_found(&a.input, &source_options(&a.source, &a.package_path))
        .map_err(input_failure)?;
    for w in &found.notes {
        crate::warn!("{w}");
    }
    let about = format!("joint axes of {}, written by dhx axes", a.input.display());
    let text = dhx_formats::write_found_axes(
        Some(&found.robot),
        Some(&about),
        &found.axes,
        &found.diagnostics,
        &found.tool,
    );
    match &a.output {
        Some(file) => output::write_or_print(file, &text)?,
        None => output::print(&text)?,
    }
    Ok(())
}

/// `--from-meshes`: the axes a URDF's visual meshes show, joint by joint; a joint without
/// evidence is written null. The URDF's axis picks which coaxial family is the joint's (within
/// 0.1 rad and 0.1 of the body size); the sense of each axis (which meshes cannot show) is
/// the URDF's, its point the mating point of the features, and the tool frame the URDF's tip.
fn from_meshes(a: &AxesArgs) -> Result<(), Failure> {
    let ev = dhx_pipeline::mesh_evidence(
        &a.input,
        &source_options(&a.source, &a.package_path),
        &package_path(&a.package_path),
    )
    .map_err(input_failure)?;
    for n in &ev.notes {
        crate::warn!("{n}");
    }
    let urdf = ev.chain.axes();
    let mut found = Vec::new();
    let mut diagnostics = Vec::new();
    for (k, ((u, m), free)) in urdf.axes.iter().zip(&ev.joints).zip(&ev.free).enumerate() {
        // a slide's line has no position of its own: its direction alone
        let line = match (m.axis, m.contact) {
            (Some((_, d)), Some(c)) => Some((
                (u.kind == JointKind::Revolute).then_some(c),
                if d.dot(&u.direction) < 0.0 { -d } else { d },
            )),
            _ => None,
        };
        if let (None, Some(s)) = (line, &m.split) {
            crate::warn!(
                "joint {}: the mating circles of {} (r{:.2} mm at {:.4}, {:.4}, {:.4}) and {} (r{:.2} mm at {:.4}, {:.4}, {:.4}) face each other but are {:.2} mm apart across the axis: the meshes do not mate, so no axis can be taken from them; it is written null",
                u.name,
                ev.bodies[k].name,
                s.parent.radius * 1e3,
                s.parent.center.x,
                s.parent.center.y,
                s.parent.center.z,
                ev.bodies[k + 1].name,
                s.child.radius * 1e3,
                s.child.center.x,
                s.child.center.y,
                s.child.center.z,
                s.offset * 1e3
            );
        } else if line.is_none()
            && let Some((p, d)) = free.axis
        {
            crate::warn!(
                "joint {}: nothing near the URDF axis in the meshes of {} and {}, but they share a coaxial family through {:.4}, {:.4}, {:.4} along {:.4}, {:.4}, {:.4} (a wrong URDF axis, or links in line?); its axis is written null",
                u.name,
                ev.bodies[k].name,
                ev.bodies[k + 1].name,
                p.x,
                p.y,
                p.z,
                d.x,
                d.y,
                d.z
            );
        } else if line.is_none() {
            crate::warn!(
                "joint {}: no evidence in the meshes of {} ({} circles) and {} ({} circles){}; its axis is written null",
                u.name,
                ev.bodies[k].name,
                m.circles.0,
                ev.bodies[k + 1].name,
                m.circles.1,
                if u.kind == JointKind::Prismatic {
                    " (a slide shows circles only where a tube telescopes)"
                } else {
                    ""
                }
            );
        }
        let parents = m
            .features
            .iter()
            .filter(|f| f.side == dhx_cad::Side::Parent)
            .count();
        diagnostics.push(AxisDiagnostics {
            radius: m.features.iter().map(|f| f.radius).reduce(f64::max),
            fit_rms: m.rms.is_finite().then_some(m.rms),
            evidence: Some((parents * (m.features.len() - parents)) as u64),
            sigma_direction: Some(m.direction_sigma),
            sigma_position: Some(m.position_sigma),
            confidence: m.axis.is_some().then_some(m.confidence),
        });
        found.push(FoundAxis {
            name: u.name.clone(),
            kind: u.kind,
            line,
        });
    }
    let about = format!(
        "joint axes of {} fitted from its visual meshes at the home pose by dhx axes --from-meshes (senses and tool frame from the URDF)",
        a.input.display()
    );
    let text = dhx_formats::write_found_axes(
        Some(&urdf_name(&a.input)),
        Some(&about),
        &found,
        &diagnostics,
        &urdf.tool,
    );
    match &a.output {
        Some(file) => output::write_or_print(file, &text)?,
        None => output::print(&text)?,
    }
    Ok(())
}

fn urdf_name(p: &std::path::Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}
