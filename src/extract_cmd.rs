//! `dhx extract`: one input to a rendered, verified DH table.

use crate::Failure;
use crate::args::{
    ConventionArg, EngineArgs, ExtractArgs, FormatArg, LengthArg, SourceArgs, XRuleArg,
};
use crate::output;
use anyhow::anyhow;
use dhx_extract::{Config, Convention, NearParallel, ToleranceConfig, XRule};
use dhx_formats::{LengthUnit, OutputFormat};
use dhx_pipeline::{Outcome, PipelineError, SourceOptions};

/// The engine's options from the arguments (clap has checked the numbers).
pub fn config(a: &EngineArgs) -> Config {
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
            angular: a.angular_tol.unwrap_or(ToleranceConfig::default().angular),
            relative: a.rel_tol,
            absolute: a.linear_tol,
            near_parallel: a.near_parallel.to_radians(),
        },
        verify_samples: a.samples.max(1),
    }
}

/// How the input is read, from the arguments, with the engine's: an angular tolerance given
/// is used as given, for a URDF's rounded right angles too.
pub fn extract_source_options(
    s: &SourceArgs,
    e: &EngineArgs,
    package_path: &[std::path::PathBuf],
) -> SourceOptions {
    SourceOptions {
        written_angles: e.angular_tol.is_some(),
        ..source_options(s, package_path)
    }
}

/// How the input is read, from the arguments (`package_path`: the command's
/// `--package-path`, for xacro's `$(find pkg)`).
pub fn source_options(s: &SourceArgs, package_path: &[std::path::PathBuf]) -> SourceOptions {
    SourceOptions {
        base: s.chain.base.clone(),
        tip: s.chain.tip.clone(),
        snap: s.snap.then_some((s.snap_angle, s.snap_length)),
        units: s.units.map(|u| u.metres()),
        prismatic: s.prismatic.clone(),
        written_angles: false,
        xacro_args: s.chain.xacro.xacro_args.clone(),
        package_path: package_path.to_vec(),
    }
}

/// The `package://` search path: the folders given, then `ROS_PACKAGE_PATH`.
pub fn package_path(given: &[std::path::PathBuf]) -> Vec<std::path::PathBuf> {
    dhx_pipeline::package_search_path(given)
}

/// A pipeline error as the binary reports it: bad input is exit 3.
pub fn input_failure(e: PipelineError) -> Failure {
    Failure::input(anyhow!(e))
}

pub fn run(a: &ExtractArgs) -> Result<(), Failure> {
    let cfg = config(&a.engine);
    let (mut outcome, failure): (Outcome, Option<Failure>) = match dhx_pipeline::extract_file(
        &a.input,
        &extract_source_options(&a.source, &a.engine, &a.package_path),
        &cfg,
    ) {
        Ok(o) => (o, None),
        Err(PipelineError::Verification {
            file,
            summary,
            outcome,
        }) => {
            let e = PipelineError::Verification {
                file,
                summary,
                outcome: outcome.clone(),
            };
            (*outcome, Some(Failure::verification(anyhow!(e))))
        }
        Err(e) => return Err(input_failure(e)),
    };
    if let Some(path) = &a.nominal {
        outcome.document.nominal =
            Some(dhx_pipeline::compare_nominal(path, &outcome.extraction).map_err(input_failure)?);
    }
    let dh = &outcome.document;
    let unit = match a.length_unit {
        LengthArg::M => LengthUnit::Metre,
        LengthArg::Mm => LengthUnit::Millimetre,
    };
    let rendered = match a.format {
        FormatArg::Table => dhx_formats::render(dh, OutputFormat::Table, unit),
        FormatArg::Json => dhx_formats::render(dh, OutputFormat::Json, unit),
        FormatArg::Csv => dhx_formats::render(dh, OutputFormat::Csv, unit),
        FormatArg::Markdown => dhx_formats::render(dh, OutputFormat::Markdown, unit),
        FormatArg::Yaml => dhx_formats::render(dh, OutputFormat::Yaml, unit),
        FormatArg::Python => {
            if !dh.joints.iter().any(|j| j.inertial.is_some()) {
                no_dynamics(
                    dh,
                    "the toolbox model written has no dynamics (robot.rne needs them)",
                );
            }
            dhx_formats::render_python(dh)
        }
        FormatArg::Urdf => {
            if let Some(source) = outcome.loaded.urdf_source() {
                // what the written URDF cannot carry over, said
                for n in source.model.visual_notes() {
                    crate::warn!("{n}");
                }
            }
            if !dh.joints.iter().any(|j| j.inertial.is_some()) {
                no_dynamics(
                    dh,
                    "the URDF written has no dynamics (its links no <inertial>)",
                );
            }
            let armatures: Vec<&str> = dh
                .joints
                .iter()
                .filter(|j| j.armature.is_some())
                .map(|j| j.name.as_str())
                .collect();
            if !armatures.is_empty() {
                crate::warn!(
                    "joints {armatures:?} have an armature (rotor inertia), which URDF cannot hold: the URDF written leaves it out (the JSON and Python outputs keep it)"
                );
            }
            let (base, tip) = match outcome.loaded.chain() {
                Some(c) => (c.base.clone(), c.tip.clone()),
                None => ("base_link".to_string(), "tool".to_string()),
            };
            let text = dhx_urdf::dh_to_urdf(
                &outcome.extraction.table,
                &dh.robot,
                &base,
                &tip,
                outcome.loaded.urdf_source(),
            )
            .map_err(|e| Failure::from(anyhow!(e)))?;
            Ok(text)
        }
    };
    let text = rendered.map_err(|e| match e {
        dhx_formats::FormatError::Unsupported(_) => Failure::usage(anyhow!("{}: {e}", dh.source)),
        e => Failure::input(anyhow!("{}: {e}", dh.source)),
    })?;
    if !matches!(a.format, FormatArg::Table | FormatArg::Markdown) {
        for w in &dh.warnings {
            crate::warn!("{w}");
        }
    }
    if let Some(glb) = &a.gltf_out {
        let search = package_path(&a.package_path);
        let annotated = dhx_pipeline::annotated_gltf(
            &a.input,
            &source_options(&a.source, &a.package_path),
            &outcome,
            glb,
            &search,
            a.gltf_opacity,
        )
        .map_err(input_failure)?;
        for n in &annotated.notes {
            crate::warn!("{n}");
        }
        output::write_atomic_bytes(glb, &annotated.bytes)?;
    }
    match &a.output {
        Some(file) => output::write_or_print(file, &text)?,
        None => output::print(&text)?,
    }
    match failure {
        Some(f) => Err(f),
        None => Ok(()),
    }
}

/// The warning of an output that would carry masses and has none: why, where the document
/// knows (an MJCF body's mass from its geoms), else that the source has none.
fn no_dynamics(dh: &dhx_formats::DhDocument, what: &str) {
    match &dh.no_dynamics {
        Some(why) => crate::warn!("{why}; {what}"),
        None => crate::warn!("no masses in the source (or none read): {what}"),
    }
}
