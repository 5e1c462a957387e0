//! `dhx axes`: the joint axes of any input, as an axes JSON file.

use crate::args::AxesArgs;
use crate::extract_cmd::{input_failure, source_options};
use crate::{Failure, output};

pub fn run(a: &AxesArgs) -> Result<(), Failure> {
    let loaded = dhx_pipeline::load(&a.input, &source_options(&a.source)).map_err(input_failure)?;
    for w in &loaded.notes {
        eprintln!("dhx: warning: {w}");
    }
    let about = format!("joint axes of {}, written by dhx axes", a.input.display());
    let text = dhx_formats::write_axes(
        Some(&loaded.robot),
        Some(&about),
        &loaded.axes,
        &loaded.diagnostics,
    );
    match &a.output {
        Some(file) => output::write_atomic(file, &text)?,
        None => output::print(&text)?,
    }
    Ok(())
}
