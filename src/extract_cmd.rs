//! `dhx extract`: read the input, run the engine, verify against the source, render.

use crate::Failure;
use crate::args::{ConventionArg, ExtractArgs, FormatArg, LengthArg, XRuleArg};
use crate::output;
use crate::source::{self, SOURCE_SAMPLES};
use anyhow::anyhow;
use dhx_extract::{
    Config, Convention, ExtractError, Extraction, NearParallel, ToleranceConfig, XRule,
};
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

fn failed(shown: &str, x: Box<Extraction>) -> (Extraction, Option<Failure>) {
    let msg = format!(
        "{shown}: the DH table does not reproduce its source: {}; the axes are numerically degenerate for DH here (often nearly parallel axes): raise --angular-tol to treat them as parallel, or use --hayati",
        x.verification.summary()
    );
    (*x, Some(Failure::verification(anyhow!(msg))))
}

/// Joint positions at which a measured and a nominal robot are compared.
const NOMINAL_SAMPLES: usize = 200;

fn nominal(path: &std::path::Path, x: &Extraction) -> Result<dhx_formats::NominalEntry, Failure> {
    let shown = path.display().to_string();
    let text = source::read_text(path)?;
    let bad = |e: &dyn std::fmt::Display| Failure::input(anyhow!("{shown}: {e}"));
    let doc = dhx_formats::read_dh(&text).map_err(|e| bad(&e))?;
    let table = doc.table().map_err(|e| bad(&e))?;
    let c = dhx_extract::compare_tables(&x.table, &table, NOMINAL_SAMPLES, x.scale)
        .map_err(|e| bad(&e))?;
    Ok(dhx_formats::NominalEntry {
        source: shown,
        deviations: c
            .rows
            .iter()
            .map(|r| dhx_formats::DeviationEntry {
                name: r.name.clone(),
                theta: r.theta,
                d: r.d,
                a: r.a,
                alpha: r.alpha,
            })
            .collect(),
        position_max: c.position_max,
        position_rms: c.position_rms,
        samples: c.samples,
        target: [c.target.x, c.target.y, c.target.z],
    })
}

pub fn run(a: &ExtractArgs) -> Result<(), Failure> {
    let cfg = config(a);
    let shown = a.input.display().to_string();
    let loaded = source::load(&a.input, &a.source)?;
    let (mut extraction, mut failure) = match dhx_extract::extract(&loaded.axes, &cfg) {
        Ok(x) => (x, None),
        Err(ExtractError::VerificationFailed(x)) => failed(&shown, x),
        Err(e) => return Err(Failure::input(anyhow!("{shown}: {e}"))),
    };
    if let (Some(chain), None) = (&loaded.chain, &failure) {
        match extraction.check_source(&|q| chain.fk(q), SOURCE_SAMPLES) {
            Ok(x) => extraction = x,
            Err(ExtractError::VerificationFailed(x)) => (extraction, failure) = failed(&shown, x),
            Err(e) => return Err(Failure::input(anyhow!("{shown}: {e}"))),
        }
    }
    let mut dh = DhDocument::new(&loaded.robot, &shown, &extraction);
    dh.warnings.extend(loaded.notes.iter().cloned());
    dh.snap = loaded.snap.clone();
    dh.measurement = loaded.measurement.as_ref().map(|fits| {
        fits.iter()
            .map(|f| dhx_formats::MeasurementEntry {
                name: f.name.clone(),
                kind: f.kind.as_str().into(),
                points: f.points,
                rejected_lines: f.rejected_lines.clone(),
                radius: f.radius,
                rms: f.rms,
                span: f.span,
                sigma_direction: f.sigma_direction,
                sigma_position: f.sigma_position,
                q_ratio: f.q_ratio,
            })
            .collect()
    });
    if let Some(path) = &a.nominal {
        dh.nominal = Some(nominal(path, &extraction)?);
    }
    dh.chain = loaded.chain.as_ref().map(|c| dhx_formats::ChainEntry {
        base: c.base.clone(),
        tip: c.tip.clone(),
    });
    let unit = match a.length_unit {
        LengthArg::M => LengthUnit::Metre,
        LengthArg::Mm => LengthUnit::Millimetre,
    };
    let rendered = match a.format {
        FormatArg::Table => dhx_formats::render(&dh, OutputFormat::Table, unit),
        FormatArg::Json => dhx_formats::render(&dh, OutputFormat::Json, unit),
        FormatArg::Csv => dhx_formats::render(&dh, OutputFormat::Csv, unit),
        FormatArg::Markdown => dhx_formats::render(&dh, OutputFormat::Markdown, unit),
        FormatArg::Yaml => dhx_formats::render(&dh, OutputFormat::Yaml, unit),
        FormatArg::Python => dhx_formats::render_python(&dh),
        FormatArg::Urdf => {
            let (base, tip) = match &loaded.chain {
                Some(c) => (c.base.clone(), c.tip.clone()),
                None => ("base_link".to_string(), "tool".to_string()),
            };
            let text = dhx_cad::dh_to_urdf(&extraction.table, &loaded.robot, &base, &tip)
                .map_err(|e| Failure::from(anyhow!(e)))?;
            Ok(text)
        }
    };
    let text = rendered.map_err(|e| Failure::input(anyhow!("{shown}: {e}")))?;
    if !matches!(a.format, FormatArg::Table | FormatArg::Markdown) {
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
