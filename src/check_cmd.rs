//! `dhx check`: a URDF's joints against its own visual meshes.

use crate::args::{CheckArgs, CheckFormatArg};
use crate::extract_cmd::{input_failure, package_path};
use crate::{Failure, output};
use anyhow::anyhow;
use dhx_pipeline::CheckTolerance;

pub fn run(a: &CheckArgs) -> Result<(), Failure> {
    let tol = CheckTolerance {
        angle: a.tol_angle,
        offset: a.tol_offset,
    };
    let report = dhx_pipeline::check_urdf(
        &a.input,
        &dhx_pipeline::SourceOptions {
            base: a.chain.base.clone(),
            tip: a.chain.tip.clone(),
            xacro_args: a.chain.xacro.xacro_args.clone(),
            package_path: a.package_path.clone(),
            ..dhx_pipeline::SourceOptions::default()
        },
        &package_path(&a.package_path),
        &tol,
    )
    .map_err(input_failure)?;
    for n in &report.notes {
        crate::warn!("{n}");
    }
    if report.checked() == 0 {
        crate::warn!(
            "{}: no joint has mesh evidence: nothing was checked",
            report.file
        );
    }
    let document = dhx_pipeline::check_document(&report);
    let text = match a.format {
        CheckFormatArg::Table => document.table(tol.angle, tol.offset),
        CheckFormatArg::Json => document.to_json().map_err(|e| Failure::from(anyhow!(e)))?,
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
