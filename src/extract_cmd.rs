//! `dhx extract`: read axes, run the engine, render.

use crate::Failure;
use crate::args::{ConventionArg, ExtractArgs, FormatArg, InputUnitArg, LengthArg, XRuleArg};
use crate::output;
use anyhow::anyhow;
use dhx_extract::{Config, Convention, ExtractError, NearParallel, ToleranceConfig, XRule};
use dhx_formats::{DhDocument, LengthUnit, OutputFormat};

/// The engine's options from the arguments (clap has checked the numbers).
fn config(a: &ExtractArgs) -> Config {
    Config {
        convention: match a.convention {
            ConventionArg::Standard => Convention::Standard,
            ConventionArg::Modified => Convention::Modified,
        },
        x_rule: match a.x_rule {
            XRuleArg::HomeZero => XRule::HomeZero,
            XRuleArg::APositive => XRule::APositive,
        },
        near_parallel: if a.hayati {
            NearParallel::Hayati
        } else {
            NearParallel::Warn
        },
        tolerance: ToleranceConfig {
            angular: a.angular_tol,
            relative: a.rel_tol,
            absolute: a.linear_tol,
            near_parallel: a.near_parallel.to_radians(),
        },
        verify_samples: a.samples.max(1),
    }
}

pub fn run(a: &ExtractArgs) -> Result<(), Failure> {
    let cfg = config(a);
    let path = &a.input;
    let shown = path.display().to_string();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "json" {
        return Err(Failure::input(anyhow!(
            "{shown}: cannot read a {:?} file; dhx extract reads axes JSON files (docs/formats.md)",
            ext
        )));
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::input(anyhow!("{shown}: cannot read: {e}")))?;
    let units = a.units.map(|u| match u {
        InputUnitArg::M => 1.0,
        InputUnitArg::Mm => 1e-3,
        InputUnitArg::Cm => 1e-2,
        InputUnitArg::In => 0.0254,
    });
    let doc = dhx_formats::read_axes(&text, units)
        .map_err(|e| Failure::input(anyhow!("{shown}: {e}")))?;
    let robot = doc.robot.clone().unwrap_or_else(|| {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        stem.strip_suffix(".axes").unwrap_or(&stem).to_string()
    });
    let (extraction, failure) = match dhx_extract::extract(&doc.axes, &cfg) {
        Ok(x) => (x, None),
        Err(ExtractError::VerificationFailed(x)) => {
            let msg = format!(
                "{shown}: the DH table does not reproduce the input axes: {}; the axes are numerically degenerate for DH here (often nearly parallel axes): raise --angular-tol to treat them as parallel, or use --hayati",
                x.verification.summary()
            );
            (*x, Some(Failure::verification(anyhow!(msg))))
        }
        Err(e) => return Err(Failure::input(anyhow!("{shown}: {e}"))),
    };
    let dh = DhDocument::new(&robot, &shown, &extraction);
    let format = match a.format {
        FormatArg::Table => OutputFormat::Table,
        FormatArg::Json => OutputFormat::Json,
        FormatArg::Csv => OutputFormat::Csv,
        FormatArg::Markdown => OutputFormat::Markdown,
        FormatArg::Yaml => OutputFormat::Yaml,
    };
    let unit = match a.length_unit {
        LengthArg::M => LengthUnit::Metre,
        LengthArg::Mm => LengthUnit::Millimetre,
    };
    let text = dhx_formats::render(&dh, format, unit).map_err(|e| Failure::from(anyhow!(e)))?;
    if format != OutputFormat::Table && format != OutputFormat::Markdown {
        for w in &dh.warnings {
            eprintln!("dhx: warning: {w}");
        }
    }
    match &a.output {
        Some(file) => output::write_atomic(file, &text)?,
        None => output::print(&text)?,
    }
    match failure {
        Some(f) => Err(f),
        None => Ok(()),
    }
}
