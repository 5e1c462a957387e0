//! `dhx chains`: the URDF tree, so a user can choose --base and --tip.

use crate::args::ChainsArgs;
use crate::extract_cmd::input_failure;
use crate::{Failure, output};

pub fn run(a: &ChainsArgs) -> Result<(), Failure> {
    let text = dhx_pipeline::read_text(&a.input).map_err(input_failure)?;
    let options = dhx_pipeline::SourceOptions {
        xacro_args: a.xacro.xacro_args.clone(),
        package_path: a.package_path.clone(),
        ..dhx_pipeline::SourceOptions::default()
    };
    let model = dhx_pipeline::read_description(&text, &a.input, &options).map_err(input_failure)?;
    output::print(&dhx_urdf::tree_text(&model))?;
    Ok(())
}
