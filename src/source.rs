//! Reading an input file into the engine's axes, whatever its kind.

use crate::Failure;
use crate::args::{InputUnitArg, SourceArgs};
use anyhow::anyhow;
use dhx_cad::Chain;
use dhx_extract::{JointRange, RobotAxes, compare_fk, model_size};
use dhx_formats::SnapEntry;
use std::path::Path;

/// Joint positions compared between a URDF and its DH table (besides the home pose).
pub const SOURCE_SAMPLES: usize = 100;

/// An input, read.
pub struct Loaded {
    /// The robot's name.
    pub robot: String,
    /// The joint axes at the home pose.
    pub axes: RobotAxes,
    /// The URDF chain the axes came from (after `--snap`), to verify the table against.
    pub chain: Option<Chain>,
    /// Warnings the source itself gives (mimic joints, snapping).
    pub notes: Vec<String>,
    /// What `--snap` did.
    pub snap: Option<SnapEntry>,
    /// Traces: the fit of each joint.
    pub measurement: Option<Vec<dhx_measure::JointFit>>,
}

/// The input kinds dhx reads.
enum Kind {
    Axes,
    Urdf,
    Traces,
}

fn kind(path: &Path, text: &str) -> Option<Kind> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "json" => Some(Kind::Axes),
        "urdf" | "xacro" | "xml" => Some(Kind::Urdf),
        "csv" => Some(Kind::Traces),
        _ if text.trim_start().starts_with('<') => Some(Kind::Urdf),
        _ if text.trim_start().starts_with('{') => Some(Kind::Axes),
        _ => None,
    }
}

pub fn read_text(path: &Path) -> Result<String, Failure> {
    std::fs::read_to_string(path)
        .map_err(|e| Failure::input(anyhow!("{}: cannot read: {e}", path.display())))
}

fn file_stem(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.strip_suffix(".axes").unwrap_or(&stem).to_string()
}

fn units(a: &SourceArgs) -> Option<f64> {
    a.units.map(|u| match u {
        InputUnitArg::M => 1.0,
        InputUnitArg::Mm => 1e-3,
        InputUnitArg::Cm => 1e-2,
        InputUnitArg::In => 0.0254,
    })
}

fn only_urdf(a: &SourceArgs, shown: &str) -> Result<(), Failure> {
    if a.base.is_some() || a.tip.is_some() || a.snap {
        return Err(Failure::input(anyhow!(
            "{shown}: --base, --tip and --snap apply to URDF input"
        )));
    }
    Ok(())
}

pub fn load(path: &Path, a: &SourceArgs) -> Result<Loaded, Failure> {
    let shown = path.display().to_string();
    let text = read_text(path)?;
    let bad = |e: &dyn std::fmt::Display| Failure::input(anyhow!("{shown}: {e}"));
    match kind(path, &text) {
        Some(Kind::Axes) => {
            only_urdf(a, &shown)?;
            if !a.prismatic.is_empty() {
                return Err(Failure::input(anyhow!(
                    "{shown}: --prismatic applies to traces; an axes file gives each axis' type"
                )));
            }
            let doc = dhx_formats::read_axes(&text, units(a)).map_err(|e| bad(&e))?;
            Ok(Loaded {
                robot: doc.robot.unwrap_or_else(|| file_stem(path)),
                axes: doc.axes,
                chain: None,
                notes: Vec::new(),
                snap: None,
                measurement: None,
            })
        }
        Some(Kind::Traces) => {
            only_urdf(a, &shown)?;
            let traces = dhx_measure::read_traces(&text, units(a)).map_err(|e| bad(&e))?;
            let cfg = dhx_measure::MeasureConfig {
                prismatic: a.prismatic.clone(),
                ..dhx_measure::MeasureConfig::default()
            };
            let m = dhx_measure::axes_from_traces(&traces, &cfg).map_err(|e| bad(&e))?;
            Ok(Loaded {
                robot: file_stem(path),
                axes: m.axes,
                chain: None,
                notes: m.warnings,
                snap: None,
                measurement: Some(m.fits),
            })
        }
        Some(Kind::Urdf) => {
            let model = dhx_cad::read_urdf(&text, &shown).map_err(|e| bad(&e))?;
            let chain = dhx_cad::select_chain(&model, a.base.as_deref(), a.tip.as_deref())
                .map_err(|e| bad(&e))?;
            let mut notes = chain.mimic_notes();
            let (chain, snap) = if a.snap {
                let (snapped, changed) = chain.snapped(a.snap_angle, a.snap_length);
                let axes = chain.axes();
                let ranges: Vec<JointRange> =
                    axes.axes.iter().map(|x| (x.kind, x.limits)).collect();
                let d = compare_fk(
                    &ranges,
                    &|q| chain.fk(q),
                    &|q| snapped.fk(q),
                    SOURCE_SAMPLES,
                    model_size(&axes),
                );
                notes.push(format!(
                    "--snap rounded {changed} numbers of the URDF; against the file as written the tip moves by up to {:.3e} m and {:.3e} rad",
                    d.position, d.rotation
                ));
                let entry = SnapEntry {
                    changed,
                    position_change: d.position,
                    rotation_change: d.rotation,
                };
                (snapped, Some(entry))
            } else {
                (chain, None)
            };
            let robot = if model.name().is_empty() {
                file_stem(path)
            } else {
                model.name().to_string()
            };
            if !a.prismatic.is_empty() {
                return Err(Failure::input(anyhow!(
                    "{shown}: --prismatic applies to traces; a URDF gives each joint's type"
                )));
            }
            Ok(Loaded {
                robot,
                axes: chain.axes(),
                chain: Some(chain),
                notes,
                snap,
                measurement: None,
            })
        }
        None => Err(Failure::input(anyhow!(
            "{shown}: not a file dhx reads: give a URDF (.urdf), measured traces (.csv) or an axes JSON file (.json)"
        ))),
    }
}
