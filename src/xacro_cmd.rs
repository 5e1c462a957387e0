//! `dhx xacro`: a xacro file expanded to URDF, for tools that read only URDF.

use crate::args::XacroCmdArgs;
use crate::extract_cmd::input_failure;
use crate::{Failure, output};

pub fn run(a: &XacroCmdArgs) -> Result<(), Failure> {
    let text = dhx_pipeline::read_text(&a.input).map_err(input_failure)?;
    let options = dhx_pipeline::SourceOptions {
        xacro_args: a.xacro.xacro_args.clone(),
        package_path: a.package_path.clone(),
        ..dhx_pipeline::SourceOptions::default()
    };
    let urdf = match dhx_pipeline::expand_xacro(&text, &a.input, &options).map_err(input_failure)? {
        Some(expanded) => {
            for w in &expanded.warnings {
                crate::warn!("{w}");
            }
            expanded.text
        }
        // nothing to expand: the file as it is
        None => text,
    };
    match &a.output {
        Some(path) => output::write_atomic(path, &urdf).map_err(Failure::from)?,
        None => output::print(&urdf)?,
    }
    Ok(())
}
