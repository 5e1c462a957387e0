//! From axes to the verified document every output is rendered from.

use crate::PipelineError;
use crate::input::{SOURCE_SAMPLES, SourceOptions, load, read_text};
use crate::outcome::{Loaded, Outcome, Source};
use dhx_extract::{Config, ExtractError, Extraction};
use dhx_formats::{
    ChainEntry, DeviationEntry, DhDocument, InertialEntry, MeasurementEntry, NominalEntry,
};
use std::path::Path;

/// Joint positions at which a measured and a nominal robot are compared.
pub const NOMINAL_SAMPLES: usize = 200;

fn measurement(fits: &[dhx_measure::JointFit]) -> Vec<MeasurementEntry> {
    fits.iter()
        .map(|f| MeasurementEntry {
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
}

/// The measured (or extracted) table against a nominal DH table file.
///
/// # Errors
/// The nominal file cannot be read, is not a DH table, or does not match the table.
pub fn compare_nominal(path: &Path, x: &Extraction) -> Result<NominalEntry, PipelineError> {
    let file = path.display().to_string();
    let text = read_text(path)?;
    let fmt = |source| PipelineError::Format {
        file: file.clone(),
        source,
    };
    let table = dhx_formats::read_dh(&text)
        .and_then(|d| d.table())
        .map_err(fmt)?;
    let c = dhx_extract::compare_tables(&x.table, &table, NOMINAL_SAMPLES, x.scale).map_err(
        |source| PipelineError::Extract {
            file: file.clone(),
            source,
        },
    )?;
    Ok(NominalEntry {
        source: file,
        deviations: c
            .rows
            .iter()
            .map(|r| DeviationEntry {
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

/// Gravity's magnitude (m/s²) as Pinocchio and the Robotics Toolbox take it by default.
const STANDARD_GRAVITY: f64 = 9.81;

/// Extracts the DH table of loaded axes, verifies it (against the URDF chain too), and builds
/// its document.
///
/// # Errors
/// Axes the engine refuses, or [`PipelineError::Verification`] (with the outcome) when the
/// table does not reproduce its source.
pub fn extract_loaded(loaded: Loaded, cfg: &Config) -> Result<Outcome, PipelineError> {
    let file = loaded.file.clone();
    let engine = |source| PipelineError::Extract {
        file: file.clone(),
        source,
    };
    let mut cfg = *cfg;
    if let Some((angular, linear)) = loaded.precision {
        cfg.tolerance.angular = cfg.tolerance.angular.max(angular);
        let scaled = cfg.tolerance.relative * dhx_extract::model_size(&loaded.axes);
        cfg.tolerance.absolute = Some(cfg.tolerance.absolute.unwrap_or(scaled).max(linear));
    }
    let (extraction, failed) = match dhx_extract::extract(&loaded.axes, &cfg) {
        Ok(x) => (x, false),
        Err(ExtractError::VerificationFailed(x)) => (*x, true),
        Err(e) => return Err(engine(e)),
    };
    let (extraction, failed) = match (loaded.chain(), failed) {
        (Some(chain), false) => {
            let kinematics = chain.kinematics();
            match extraction.check_source(&kinematics, SOURCE_SAMPLES) {
                Ok(x) => (x, false),
                Err(ExtractError::VerificationFailed(x)) => (*x, true),
                Err(e) => return Err(engine(e)),
            }
        }
        (_, failed) => (extraction, failed),
    };
    let mut document = DhDocument::new(&loaded.robot, &loaded.file, &extraction);
    // each axis' stated 1σ (CAD and mesh fits, traces, an axes file that records them)
    for (j, d) in document.joints.iter_mut().zip(&loaded.diagnostics) {
        let finite = |v: Option<f64>| v.filter(|v| v.is_finite());
        j.sigma_direction = finite(d.sigma_direction);
        j.sigma_position = finite(d.sigma_position);
        j.confidence = finite(d.confidence);
    }
    document
        .warnings
        .extend(loaded.notes.iter().map(ToString::to_string));
    match &loaded.source {
        Source::Urdf { model, chain, snap } => {
            let table = &extraction.table;
            let frames = table.link_frames(&vec![0.0; table.rows.len()]);
            match dhx_urdf::chain_dynamics(model, chain, &frames) {
                Ok(Some(dynamics)) => {
                    let pairs = dynamics.links.iter().zip(dynamics.sources);
                    for (j, (body, links)) in document.joints.iter_mut().zip(pairs) {
                        j.inertial = Some(InertialEntry::new(body, links));
                    }
                    document
                        .warnings
                        .extend(dynamics.notes.iter().map(ToString::to_string));
                }
                Ok(None) => {}
                Err(note @ dhx_urdf::UrdfNote::MassUnknown { .. }) => {
                    document.no_dynamics = Some(note.to_string());
                }
                Err(note) => document.warnings.push(note.to_string()),
            }
            for (j, source) in document.joints.iter_mut().zip(chain.movable()) {
                if let Some(drive) = source.drive {
                    j.velocity = Some(drive.velocity);
                    j.effort = Some(drive.effort);
                }
                if let Some(f) = source.friction {
                    j.damping = Some(f.damping);
                    j.friction = Some(f.friction);
                    j.armature = (f.armature != 0.0).then_some(f.armature);
                }
            }
            if let Some(rule) = &chain.tip_rule {
                document.choices.push(rule.describe(&chain.tip));
            }
            document.snap.clone_from(snap);
            let turn = model.pose_in_root(&chain.base).rotation;
            let g = turn.inverse() * nalgebra::Vector3::new(0.0, 0.0, -STANDARD_GRAVITY);
            document.chain = Some(ChainEntry {
                base: chain.base.clone(),
                tip: chain.tip.clone(),
                gravity: Some([g.x + 0.0, g.y + 0.0, g.z + 0.0]),
            });
        }
        Source::Traces { fits } => document.measurement = Some(measurement(fits)),
        Source::Axes | Source::Assembly { .. } => {}
    }
    let outcome = Outcome {
        loaded,
        extraction,
        document,
    };
    if failed {
        Err(PipelineError::Verification {
            file,
            summary: outcome.extraction.verification.summary(),
            outcome: Box::new(outcome),
        })
    } else {
        Ok(outcome)
    }
}

/// [`load`] then [`extract_loaded`]: one file to a verified document.
///
/// # Errors
/// As [`load`] and [`extract_loaded`].
pub fn extract_file(
    path: &Path,
    o: &SourceOptions,
    cfg: &Config,
) -> Result<Outcome, PipelineError> {
    extract_loaded(load(path, o)?, cfg)
}
