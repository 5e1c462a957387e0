//! The annotated glTF of an extraction: the input's own geometry (a glTF carried through,
//! CAD parts, a URDF's visuals at the home pose) with the DH frames inserted.

use crate::PipelineError;
use crate::input::SourceOptions;
use crate::outcome::{Outcome, Source};
use dhx_annotate::{Annotation, FrameMark, SceneSource};
use dhx_extract::{Convention, Extraction, Pose};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// The annotated file's bytes, and what of the input could not be shown.
#[derive(Debug, Clone)]
pub struct Annotated {
    /// The `.glb` or `.gltf` file's contents.
    pub bytes: Vec<u8>,
    /// Geometry skipped (URDF meshes missing or unreadable), each naming what.
    pub notes: Vec<dhx_urdf::UrdfNote>,
}

/// The frames of `x` to insert: frame 1..n+1 (standard) or 0..n (modified), then the tool.
pub fn frame_marks(x: &Extraction) -> Vec<FrameMark> {
    let t = &x.table;
    let convention = t.convention.as_str();
    let n = t.rows.len();
    let mut marks: Vec<FrameMark> = x
        .frames
        .iter()
        .enumerate()
        .map(|(i, pose)| {
            // the frame's number, and the row of the joint whose axis is its Z
            let (k, joint) = match t.convention {
                Convention::Standard => (i + 1, (i < n).then_some(i)),
                Convention::Modified => (i, i.checked_sub(1)),
            };
            let extras = match joint.and_then(|j| t.rows.get(j)) {
                Some(row) => {
                    let mut e = json!({
                        "frame": k,
                        "convention": convention,
                        "joint": row.name,
                        "type": row.kind.as_str(),
                        "theta": row.theta,
                        "d": row.d,
                        "a": row.a,
                        "alpha": row.alpha,
                        "relation": row.relation.as_str(),
                    });
                    if let Some(beta) = row.beta {
                        e["beta"] = json!(beta);
                    }
                    e
                }
                None => json!({
                    "frame": k,
                    "convention": convention,
                    "role": if k == 0 { "base" } else { "end" },
                }),
            };
            FrameMark {
                name: match joint.and_then(|j| t.rows.get(j)) {
                    Some(row) => format!("frame {k} ({})", row.name),
                    None => format!("frame {k}"),
                },
                pose: *pose,
                joint_axis: joint.is_some(),
                extras,
            }
        })
        .collect();
    let tool = t.fk(&vec![0.0; n]);
    marks.push(FrameMark {
        name: "tool frame".into(),
        pose: tool,
        joint_axis: false,
        extras: json!({
            "frame": "tool",
            "convention": convention,
            "tool": matrix(&t.tool),
        }),
    });
    marks
}

/// A pose as a row-major 4×4 matrix.
fn matrix(p: &Pose) -> Value {
    let m = p.to_homogeneous();
    json!(
        (0..4)
            .map(|r| (0..4).map(|c| m[(r, c)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

/// Writes the annotated glTF of `outcome`, read from `input`, for the output name `out`,
/// from the geometry the outcome kept of its source (a URDF's visual meshes are read now;
/// `package_path` is searched for their `package://` files).
///
/// # Errors
/// The input cannot be carried through (each naming the file and what).
pub fn annotated_gltf(
    input: &Path,
    options: &SourceOptions,
    outcome: &Outcome,
    out: &Path,
    package_path: &[PathBuf],
    opacity: f32,
) -> Result<Annotated, PipelineError> {
    let file = input.display().to_string();
    let x = &outcome.extraction;
    let mut notes = Vec::new();
    let mut scene_unit = 1.0;
    let visuals;
    let source = match &outcome.loaded.source {
        Source::Assembly { gltf: true, .. } => {
            scene_unit = options.units.unwrap_or(1.0);
            SceneSource::Gltf(input)
        }
        Source::Assembly { parts, .. } => SceneSource::Parts(parts),
        Source::Urdf { model, chain, .. } => {
            let scene = dhx_urdf::chain_visual_parts(model, chain, input, package_path, |_| true);
            notes = scene.notes;
            visuals = scene.parts;
            SceneSource::Parts(&visuals)
        }
        Source::Axes | Source::Traces { .. } => SceneSource::Empty,
    };
    let annotation = Annotation {
        frames: frame_marks(x),
        size: x.scale,
        scene_unit,
        extras: json!({
            "generator": format!("dhx {}", env!("CARGO_PKG_VERSION")),
            "source": outcome.document.source,
            "robot": outcome.document.robot,
            "convention": x.table.convention.as_str(),
            "joints": x.table.rows.len(),
            "units": { "length": "m", "angle": "rad" },
        }),
        opacity,
    };
    let bytes = dhx_annotate::annotated_gltf(source, &annotation, out)
        .map_err(|source| PipelineError::Annotate { file, source })?;
    Ok(Annotated { bytes, notes })
}
