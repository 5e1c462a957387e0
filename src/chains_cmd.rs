//! `dhx chains`: the URDF tree, so a user can choose --base and --tip.

use crate::Failure;
use crate::args::ChainsArgs;
use crate::{output, source};
use anyhow::anyhow;

pub fn run(a: &ChainsArgs) -> Result<(), Failure> {
    let shown = a.input.display().to_string();
    let text = source::read_text(&a.input)?;
    let model =
        dhx_cad::read_urdf(&text, &shown).map_err(|e| Failure::input(anyhow!("{shown}: {e}")))?;
    output::print(&dhx_cad::tree_text(&model))?;
    Ok(())
}
