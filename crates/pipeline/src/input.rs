//! Reading an input file into the engine's axes, whatever its kind.

use crate::PipelineError;
use crate::note::Note;
use crate::outcome::{Loaded, Source};
use dhx_extract::{JointRange, RobotAxes, compare_fk, model_size};
use dhx_formats::SnapEntry;
use dhx_read::{Opened, open_text};
use std::path::{Path, PathBuf};

/// Joint positions compared between a URDF and its DH table (besides the home pose).
pub const SOURCE_SAMPLES: usize = 100;

/// How an input is read (each option applies to some kinds only).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SourceOptions {
    /// URDF: the chain's base link.
    pub base: Option<String>,
    /// URDF: the chain's tip link.
    pub tip: Option<String>,
    /// URDF: round rpy, axes and lengths (angle rad, length m).
    pub snap: Option<(f64, f64)>,
    /// Axes files and traces: metres per file unit.
    pub units: Option<f64>,
    /// Traces: the prismatic joints.
    pub prismatic: Vec<String>,
    /// URDF: take rounded right angles (1.5708 for π/2) as written, without raising the
    /// angular tolerance to their rounding (the user gave one).
    pub written_angles: bool,
    /// Xacro: the `--xacro-arg NAME:=VALUE` values (before the file's `<xacro:arg>`
    /// defaults).
    pub xacro_args: Vec<(String, String)>,
    /// Xacro: where `$(find pkg)` looks (the `--package-path` folders, then
    /// `ROS_PACKAGE_PATH`; `NAME=DIR` entries name a package outright).
    pub package_path: Vec<PathBuf>,
}

/// The `package://` search path: the folders given, then `ROS_PACKAGE_PATH` (the command
/// and the Python module search alike).
pub fn package_search_path(given: &[PathBuf]) -> Vec<PathBuf> {
    let mut search = given.to_vec();
    if let Some(ros) = std::env::var_os("ROS_PACKAGE_PATH") {
        search.extend(std::env::split_paths(&ros));
    }
    search
}

/// The input kinds dhx reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// An axes JSON file.
    Axes,
    /// A URDF.
    Urdf,
    /// A measured-traces CSV.
    Traces,
    /// A folder of CAD part files (STL, OBJ, glTF), with an optional `assembly.json`.
    Parts,
    /// One glTF/GLB file holding a whole assembly, a node per part.
    Gltf,
}

/// The kind of `path` from its name, else from how `text` starts.
pub fn input_kind(path: &Path, text: &str) -> Option<InputKind> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "json" => Some(InputKind::Axes),
        "urdf" | "xacro" | "xml" => Some(InputKind::Urdf),
        "csv" => Some(InputKind::Traces),
        "glb" | "gltf" => Some(InputKind::Gltf),
        _ if text.trim_start().starts_with('<') => Some(InputKind::Urdf),
        _ if text.trim_start().starts_with('{') => Some(InputKind::Axes),
        _ => None,
    }
}

/// Reads a robot description: a MuJoCo model (root element `<mujoco>`), a xacro file
/// (expanded with `o.xacro_args` and `o.package_path`), or a URDF.
///
/// # Errors
/// [`PipelineError::Mjcf`], [`PipelineError::Xacro`], [`PipelineError::Expanded`] (an
/// expansion that is not a good URDF, with the xacro line at fault) or
/// [`PipelineError::Urdf`], naming the file.
pub fn read_description(
    text: &str,
    path: &Path,
    o: &SourceOptions,
) -> Result<dhx_urdf::UrdfModel, PipelineError> {
    let file = path.display().to_string();
    if dhx_mjcf::is_mjcf(text) {
        return dhx_mjcf::read_mjcf(text, path)
            .map_err(|source| PipelineError::Mjcf { file, source });
    }
    match expand_xacro(text, path, o)? {
        Some(expanded) => dhx_urdf::read_urdf(&expanded.text, &file)
            .map(|model| {
                // warnings name the xacro file and line their element came from
                model.relined(|l| {
                    expanded
                        .source_of(l)
                        .map(|(f, line)| (f.display().to_string(), line))
                })
            })
            .map_err(|source| {
                let origin = source
                    .line()
                    .and_then(|l| expanded.source_of(l))
                    .map(|(f, l)| format!("{}:{l}", f.display()).into_boxed_str());
                PipelineError::Expanded {
                    file,
                    source: Box::new(source),
                    origin,
                }
            }),
        None => {
            dhx_urdf::read_urdf(text, &file).map_err(|source| PipelineError::Urdf { file, source })
        }
    }
}

/// The URDF a xacro file expands to, `None` for a file with no xacro in it.
///
/// # Errors
/// [`PipelineError::Xacro`], naming the xacro file, line and construct.
pub fn expand_xacro(
    text: &str,
    path: &Path,
    o: &SourceOptions,
) -> Result<Option<dhx_xacro::Expanded>, PipelineError> {
    if !dhx_xacro::is_xacro(path, text) {
        return Ok(None);
    }
    let search = package_search_path(&o.package_path);
    dhx_xacro::expand(text, path, &o.xacro_args, &search)
        .map(Some)
        .map_err(|source| PipelineError::Xacro {
            file: path.display().to_string(),
            source: Box::new(source),
        })
}

/// Reads a whole file, naming it in the error.
///
/// # Errors
/// [`PipelineError::Read`], or [`PipelineError::Options`] for a folder (naming the robot
/// descriptions it holds).
pub fn read_text(path: &Path) -> Result<String, PipelineError> {
    match open_text(path) {
        Ok(Opened::Text(text)) => Ok(text),
        Ok(Opened::Folder) => Err(folder_given(path)),
        Err(source) => Err(PipelineError::Read {
            file: path.display().to_string(),
            source,
        }),
    }
}

/// The error for a folder given where a robot description file is wanted.
fn folder_given(path: &Path) -> PipelineError {
    let urdfs = robot_files(path);
    PipelineError::Options {
        file: path.display().to_string(),
        why: if urdfs.is_empty() {
            "a folder, where a robot description file is wanted".into()
        } else {
            format!(
                "a folder, where a robot description file is wanted: it holds {}",
                urdfs.join(", ")
            )
        },
    }
}

fn file_stem(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    stem.strip_suffix(".axes").unwrap_or(&stem).to_string()
}

fn load_parts(path: &Path, o: &SourceOptions, file: String) -> Result<Loaded, PipelineError> {
    let asm = read_assembly(path, o, &file)?;
    let found = dhx_cad::axes_from_assembly(&asm, &dhx_cad::AssemblyConfig::default()).map_err(
        |source| PipelineError::Cad {
            file: file.clone(),
            source,
        },
    )?;
    Ok(loaded_of_assembly(path, file, found, asm.parts))
}

/// A folder of CAD parts or a glTF assembly, read (the URDF and traces options refused).
fn read_assembly(
    path: &Path,
    o: &SourceOptions,
    file: &str,
) -> Result<dhx_mesh::Assembly, PipelineError> {
    if o.base.is_some() || o.tip.is_some() || o.snap.is_some() || !o.prismatic.is_empty() {
        return Err(PipelineError::Options {
            file: file.to_string(),
            why: "--base, --tip, --snap and --prismatic do not apply to a folder of CAD parts"
                .into(),
        });
    }
    if path.is_dir() {
        dhx_mesh::load_folder(path, o.units).map_err(|source| {
            // a robot description's folder, given for its URDF
            let urdfs = robot_files(path);
            match (&source, urdfs.as_slice()) {
                (dhx_mesh::MeshError::TooFewParts { .. }, [_, ..]) => PipelineError::Options {
                    file: file.to_string(),
                    why: format!(
                        "a folder is read as a CAD assembly (its STL, OBJ, glTF and COLLADA parts), and this one has too few; it holds {}: give a robot description file instead",
                        urdfs.join(", ")
                    ),
                },
                _ => PipelineError::Mesh {
                    file: file.to_string(),
                    source,
                },
            }
        })
    } else {
        dhx_mesh::load_gltf_assembly(path, o.units).map_err(|source| PipelineError::Mesh {
            file: file.to_string(),
            source,
        })
    }
}

/// The robot descriptions (`.urdf`, `.xacro`) in a folder or in its `urdf/` and `robots/`
/// subfolders (a ROS description package's layout), by path under it.
fn robot_files(dir: &Path) -> Vec<String> {
    let mut found: Vec<String> = ["", "urdf", "robots"]
        .iter()
        .flat_map(|sub| {
            std::fs::read_dir(dir.join(sub))
                .into_iter()
                .flatten()
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.is_file()
                        && p.extension().is_some_and(|e| {
                            e.eq_ignore_ascii_case("urdf") || e.eq_ignore_ascii_case("xacro")
                        })
                })
                .filter_map(|p| {
                    p.strip_prefix(dir)
                        .ok()
                        .map(|r| r.to_string_lossy().into_owned())
                })
                .collect::<Vec<_>>()
        })
        .collect();
    found.sort();
    found
}

/// The robot an assembly is: its folder's name, or its file's stem.
fn assembly_name(path: &Path) -> String {
    if path.is_dir() {
        path.file_name().map(|n| n.to_string_lossy().into_owned())
    } else {
        path.file_stem().map(|n| n.to_string_lossy().into_owned())
    }
    .unwrap_or_else(|| "assembly".into())
}

/// An assembly's axes as loaded input, its tolerances raised to the meshes' precision.
fn loaded_of_assembly(
    path: &Path,
    file: String,
    found: dhx_cad::CadAxes,
    parts: Vec<dhx_mesh::Part>,
) -> Loaded {
    let robot = assembly_name(path);
    let evidence: Vec<dhx_formats::AxisDiagnostics> = found
        .evidence
        .iter()
        .zip(&found.axes.axes)
        .map(|(e, _)| dhx_formats::AxisDiagnostics {
            radius: Some(e.radius),
            fit_rms: Some(e.rms),
            evidence: Some(e.pairs as u64),
            sigma_direction: Some(e.direction_sigma),
            sigma_position: Some(e.position_sigma),
            confidence: (e.pairs > 0).then(|| e.confidence()),
        })
        .collect();
    let (angular, linear) = mesh_precision(&found.axes);
    let mut notes: Vec<Note> = found.warnings.into_iter().map(Note::Cad).collect();
    notes.push(Note::MeshPrecision { angular, linear });
    let mut axes = found.axes;
    notes.extend(bound_by_fits(&mut axes, &evidence, (angular, linear)));
    Loaded {
        file,
        robot,
        axes,
        source: Source::Assembly {
            parts,
            gltf: !path.is_dir(),
        },
        notes,
        diagnostics: evidence,
        precision: Some((angular, linear)),
    }
}

/// The model-wide precision of axes fitted to mesh circles: what f32 vertices allow, 1e-6 rad
/// and 1e-6 of the model size. A joint whose own fit is poorer raises its own rows only
/// ([`bound_by_fits`]), never the whole model.
fn mesh_precision(axes: &RobotAxes) -> (f64, f64) {
    (1e-6, 1e-6 * dhx_extract::model_size(axes))
}

/// How many standard deviations an axis' bound is: two axes each within it of the truth fail
/// to be taken as parallel once in about 30,000 pairs of Gaussian errors.
const SIGMAS: f64 = 4.0;

/// Each fitted axis' own bounds ([`dhx_extract::AxisTolerance`]): 4σ of its direction and
/// position (the fit's covariance, the vertices' precision included), or 3 times its
/// residual (over its radius for the angle) where larger, for a misfit that is systematic
/// (an arc of another feature in the fit), which a covariance of independent errors does not
/// see. Axes without circles (given by a manifest) have none, and neither have axes within
/// the model's `floor` (rad, m), which its tolerance already allows. Returns a note for each
/// joint given bounds: its rows are loosened, and it says so (the engine refuses bounds too
/// loose to place a joint with, naming it).
fn bound_by_fits(
    axes: &mut RobotAxes,
    diagnostics: &[dhx_formats::AxisDiagnostics],
    floor: (f64, f64),
) -> Vec<Note> {
    let mut notes = Vec::new();
    for (axis, d) in axes.axes.iter_mut().zip(diagnostics) {
        let (Some(rms), Some(radius), Some(n)) = (d.fit_rms, d.radius, d.evidence) else {
            continue;
        };
        if n == 0 || radius.is_nan() || radius <= 0.0 || !rms.is_finite() {
            continue;
        }
        let sigma = |s: Option<f64>| s.filter(|v| v.is_finite()).unwrap_or(0.0);
        let angular = (SIGMAS * sigma(d.sigma_direction)).max(3.0 * rms / radius);
        let linear = (SIGMAS * sigma(d.sigma_position)).max(3.0 * rms);
        // an axis within the meshes' precision is what the model's tolerance already
        // allows: only a poorer one brings bounds of its own
        if angular > floor.0 || linear > floor.1 {
            axis.tolerance = Some(dhx_extract::AxisTolerance { angular, linear });
            notes.push(Note::AxisPrecision {
                joint: axis.name.clone(),
                angular,
                linear,
                rms,
            });
        }
    }
    notes
}

/// Reads `path` into joint axes.
///
/// # Errors
/// The file cannot be read or is not a kind dhx reads, an option does not apply to it, or the
/// file is bad (each error names the file and the element).
pub fn load(path: &Path, o: &SourceOptions) -> Result<Loaded, PipelineError> {
    let file = path.display().to_string();
    if input_kind(path, "") == Some(InputKind::Gltf) {
        return load_parts(path, o, file);
    }
    // one `stat` tells a folder of parts from a file, and the file is read
    let text = match open_text(path) {
        Ok(Opened::Text(text)) => text,
        Ok(Opened::Folder) => return load_parts(path, o, file),
        Err(source) => return Err(PipelineError::Read { file, source }),
    };
    let options = |why: &str| PipelineError::Options {
        file: file.clone(),
        why: why.to_string(),
    };
    let kind =
        input_kind(path, &text).ok_or_else(|| PipelineError::UnknownKind { file: file.clone() })?;
    if kind != InputKind::Urdf && (o.base.is_some() || o.tip.is_some() || o.snap.is_some()) {
        return Err(options("--base, --tip and --snap apply to URDF input"));
    }
    if kind != InputKind::Traces && !o.prismatic.is_empty() {
        return Err(options(
            "--prismatic applies to traces; this input gives each joint's type",
        ));
    }
    match kind {
        InputKind::Parts | InputKind::Gltf => unreachable!("assemblies are read above"),
        InputKind::Axes => {
            let doc =
                dhx_formats::read_axes(&text, o.units).map_err(|source| PipelineError::Format {
                    file: file.clone(),
                    source,
                })?;
            // axes fitted to CAD circles (they record their evidence) are only as precise as
            // the meshes; measured axes keep the engine's tolerances, near-parallel and all
            let from_cad = doc.diagnostics.iter().any(|d| d.evidence.is_some());
            let precision = from_cad.then(|| mesh_precision(&doc.axes));
            let mut notes = Vec::new();
            let mut axes = doc.axes;
            if let Some((angular, linear)) = precision {
                notes.push(Note::RecordedPrecision { angular, linear });
                notes.extend(bound_by_fits(
                    &mut axes,
                    &doc.diagnostics,
                    (angular, linear),
                ));
            }
            Ok(Loaded {
                robot: doc.robot.unwrap_or_else(|| file_stem(path)),
                file,
                axes,
                source: Source::Axes,
                notes,
                diagnostics: doc.diagnostics,
                precision,
            })
        }
        InputKind::Traces => {
            let traces_err = |source| PipelineError::Traces {
                file: file.clone(),
                source,
            };
            let traces = dhx_measure::read_traces(&text, o.units).map_err(traces_err)?;
            let cfg = dhx_measure::MeasureConfig {
                prismatic: o.prismatic.clone(),
                ..dhx_measure::MeasureConfig::default()
            };
            let m = dhx_measure::axes_from_traces(&traces, &cfg).map_err(traces_err)?;
            let diagnostics = m
                .fits
                .iter()
                .map(|f| dhx_formats::AxisDiagnostics {
                    radius: f.radius,
                    fit_rms: Some(f.rms),
                    evidence: None,
                    sigma_direction: Some(f.sigma_direction),
                    sigma_position: Some(f.sigma_position),
                    confidence: None,
                })
                .collect();
            Ok(Loaded {
                diagnostics,
                precision: None,
                robot: file_stem(path),
                file,
                axes: m.axes,
                source: Source::Traces { fits: m.fits },
                notes: m.warnings.into_iter().map(Note::Measure).collect(),
            })
        }
        InputKind::Urdf => {
            let urdf_err = |source| PipelineError::Urdf {
                file: file.clone(),
                source,
            };
            let model = read_description(&text, path, o)?;
            let chain = dhx_urdf::select_chain(&model, o.base.as_deref(), o.tip.as_deref())
                .map_err(urdf_err)?;
            let mut notes: Vec<Note> = model
                .reading_notes()
                .iter()
                .cloned()
                .chain(chain.mimic_notes())
                .map(Note::Urdf)
                .collect();
            let (chain, snap) = match o.snap {
                Some((angle, length)) => {
                    let (snapped, changed) = chain.snapped(angle, length);
                    let axes = chain.axes();
                    let ranges: Vec<JointRange> =
                        axes.axes.iter().map(|x| (x.kind, x.limits)).collect();
                    let (before, after) = (chain.kinematics(), snapped.kinematics());
                    let d = compare_fk(&ranges, &before, &after, SOURCE_SAMPLES, model_size(&axes));
                    notes.push(Note::Snapped {
                        changed,
                        position: d.position,
                        rotation: d.rotation,
                    });
                    let entry = SnapEntry {
                        changed,
                        position_change: d.position,
                        rotation_change: d.rotation,
                    };
                    (snapped, Some(entry))
                }
                None => (chain, None),
            };
            let robot = if model.name().is_empty() {
                file_stem(path)
            } else {
                model.name().to_string()
            };
            // right angles written as 1.5708 leave axes 4e-6 rad off parallel, whose common
            // normal lies kilometres away: the file cannot say they are not parallel
            let rounding = chain.right_angle_rounding().filter(|_| !o.written_angles);
            let precision = rounding.map(|off| {
                // two origins' worth: the axes on either side of a link
                let angular = (2.0 * off).min(RIGHT_ANGLE_CAP);
                notes.push(Note::RoundedRightAngles {
                    per_origin: off,
                    angular,
                });
                (angular, 0.0)
            });
            Ok(Loaded {
                file,
                robot,
                axes: chain.axes(),
                source: Source::Urdf {
                    model: Box::new(model),
                    chain: Box::new(chain),
                    snap,
                },
                notes,
                diagnostics: Vec::new(),
                precision,
            })
        }
    }
}

/// The most a URDF's written right angles raise the angular tolerance (rad): `1.57` is
/// 0.8 mrad off π/2; beyond 2 mrad (as `--snap`'s default) a number is no rounded right angle.
const RIGHT_ANGLE_CAP: f64 = 2e-3;

/// Axes as a source found them, some possibly missing: what `dhx axes` writes.
#[derive(Debug, Clone)]
pub struct FoundAxes {
    /// The robot's name.
    pub robot: String,
    /// Per joint, its axis or none.
    pub axes: Vec<dhx_formats::FoundAxis>,
    /// Per joint, what the file records of its fit.
    pub diagnostics: Vec<dhx_formats::AxisDiagnostics>,
    /// The tool.
    pub tool: dhx_extract::Tool,
    /// Warnings, including one per missing joint naming it and its parts.
    pub notes: Vec<Note>,
}

/// Reads `path` into the axes it shows. For CAD assemblies a joint whose parts share no
/// coaxial features is missing (written null by `dhx axes`); every other input gives all
/// its axes or an error, as [`load`].
///
/// # Errors
/// As [`load`], but for joints without evidence in CAD assemblies.
pub fn load_found(path: &Path, o: &SourceOptions) -> Result<FoundAxes, PipelineError> {
    let cad_input = path.is_dir() || input_kind(path, "") == Some(InputKind::Gltf);
    if !cad_input {
        return load(path, o).map(found_of);
    }
    // the same reading as `load` (read once), keeping the joints without evidence
    let file = path.display().to_string();
    let asm = read_assembly(path, o, &file)?;
    let cad = |source| PipelineError::Cad {
        file: file.clone(),
        source,
    };
    let found = dhx_cad::found_axes_from_assembly(&asm, &dhx_cad::AssemblyConfig::default())
        .map_err(cad)?;
    let missing = found.joints.iter().find_map(|j| j.as_ref().err());
    if !matches!(missing, Some(dhx_cad::CadError::NoEvidence { .. })) {
        // every joint found, or one refused for another reason: as `load` gives it
        let axes = found.complete().map_err(cad)?;
        return Ok(found_of(loaded_of_assembly(path, file, axes, asm.parts)));
    }
    let mut notes: Vec<Note> = found.warnings.into_iter().map(Note::Cad).collect();
    let mut axes = Vec::new();
    let mut diagnostics = Vec::new();
    for (i, j) in found.joints.into_iter().enumerate() {
        match j {
            Ok((a, e)) => {
                axes.push(dhx_formats::FoundAxis {
                    name: a.name,
                    kind: a.kind,
                    line: Some((a.point, a.direction)),
                });
                diagnostics.push(dhx_formats::AxisDiagnostics {
                    radius: Some(e.radius),
                    fit_rms: Some(e.rms),
                    evidence: Some(e.pairs as u64),
                    sigma_direction: Some(e.direction_sigma),
                    sigma_position: Some(e.position_sigma),
                    confidence: (e.pairs > 0).then(|| e.confidence()),
                });
            }
            Err(e) => {
                notes.push(Note::NullAxis(e));
                axes.push(dhx_formats::FoundAxis {
                    name: asm
                        .manifest
                        .joints
                        .as_ref()
                        .and_then(|j| j.get(i))
                        .and_then(|j| match j {
                            dhx_mesh::ManifestJoint::Name(n) => Some(n.clone()),
                            dhx_mesh::ManifestJoint::Spec(s) => s.name.clone(),
                        })
                        .unwrap_or_else(|| format!("J{}", i + 1)),
                    kind: dhx_extract::JointKind::Revolute,
                    line: None,
                });
                diagnostics.push(dhx_formats::AxisDiagnostics::default());
            }
        }
    }
    Ok(FoundAxes {
        robot: assembly_name(path),
        axes,
        diagnostics,
        tool: found.tool,
        notes,
    })
}

fn found_of(l: Loaded) -> FoundAxes {
    FoundAxes {
        robot: l.robot,
        axes: l
            .axes
            .axes
            .iter()
            .map(|a| dhx_formats::FoundAxis {
                name: a.name.clone(),
                kind: a.kind,
                line: Some((a.point, a.direction)),
            })
            .collect(),
        diagnostics: l.diagnostics,
        tool: l.axes.tool,
        notes: l.notes,
    }
}
