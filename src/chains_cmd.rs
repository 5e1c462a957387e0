//! `dhx chains`: the URDF tree, so a user can choose --base and --tip.

use crate::args::ChainsArgs;
use crate::extract_cmd::input_failure;
use crate::{Failure, output};
use anyhow::anyhow;

pub fn run(a: &ChainsArgs) -> Result<(), Failure> {
    let shown = a.input.display().to_string();
    let text = dhx_pipeline::read_text(&a.input).map_err(input_failure)?;
    let model =
        dhx_urdf::read_urdf(&text, &shown).map_err(|e| Failure::input(anyhow!("{shown}: {e}")))?;
    output::print(&dhx_urdf::tree_text(&model))?;
    Ok(())
}
