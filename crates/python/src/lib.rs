//! dhx for Python: the extension module `dhx._dhx` behind the `dhx` package
//! (`python/dhx/__init__.py`).
//!
//! It is glue, like the binary: each call goes through `dhx-pipeline`, the same reading,
//! engine and verification as `dhx extract`, and hands back the JSON document that
//! `dhx extract -f json` prints (docs/formats.md). The Python side turns it into a result
//! object. Extraction runs with the interpreter released, so other Python threads go on.
//! Bad input raises `InputError` with the pipeline's message (it names the file and the
//! element); a table that fails its own verification is still returned, flagged, for the
//! Python side to raise `VerificationError` carrying it.

use dhx_extract::{Config, Convention, NearParallel, ToleranceConfig, XRule};
use dhx_formats::{LengthUnit, OutputFormat};
use dhx_pipeline::{PipelineError, SourceOptions};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;

create_exception!(
    _dhx,
    DhxError,
    PyException,
    "Anything dhx refuses or cannot do."
);
create_exception!(
    _dhx,
    InputError,
    DhxError,
    "Bad input: an unreadable or malformed file, a wrong version, a degenerate axis. The message names the file and the element."
);
create_exception!(
    _dhx,
    VerificationError,
    DhxError,
    "The table does not reproduce its source (its own axes, or the URDF chain's forward kinematics); `result` holds it."
);

/// Most verification samples (as the command line: a million take about a second).
const MAX_SAMPLES: usize = 1_000_000;

/// A tolerance must be a number at least 0: NaN or a negative one would make every
/// comparison false (or true) without a word.
fn tolerance(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{name} = {v} is not a finite number at least 0"
        )))
    }
}

/// One row as Python receives it: name, type, theta, d, a, alpha, sign, relation, beta,
/// limits.
type Row = (
    String,
    String,
    f64,
    f64,
    f64,
    f64,
    i8,
    String,
    Option<f64>,
    Option<[f64; 2]>,
);

/// What an extraction hands to Python: whether it passed, the JSON document, why it failed
/// (empty when it passed), and the document's most read parts built directly (the rows,
/// base, tool, robot, convention, warnings), so that a result costs no JSON parse until
/// the whole document is asked for.
type Extracted = (
    bool,
    String,
    String,
    Vec<Row>,
    [[f64; 4]; 4],
    [[f64; 4]; 4],
    String,
    String,
    Vec<String>,
);

/// Extracts the DH table of the file at `path` (see [`Extracted`]).
#[pyfunction]
#[pyo3(signature = (
    path, *, base=None, tip=None, convention="standard", x_rule="home-zero", hayati=false,
    snap=None, units=None, prismatic=None, samples=8, angular_tol=None, rel_tol=1e-9,
    linear_tol=None, near_parallel_deg=1.0, xacro_args=None, package_path=None,
))]
#[allow(clippy::too_many_arguments)]
fn extract_json(
    py: Python<'_>,
    path: PathBuf,
    base: Option<String>,
    tip: Option<String>,
    convention: &str,
    x_rule: &str,
    hayati: bool,
    snap: Option<(f64, f64)>,
    units: Option<f64>,
    prismatic: Option<Vec<String>>,
    samples: usize,
    angular_tol: Option<f64>,
    rel_tol: f64,
    linear_tol: Option<f64>,
    near_parallel_deg: f64,
    xacro_args: Option<Vec<(String, String)>>,
    package_path: Option<Vec<PathBuf>>,
) -> PyResult<Extracted> {
    let convention = match convention {
        "standard" => Convention::Standard,
        "modified" => Convention::Modified,
        other => {
            return Err(PyValueError::new_err(format!(
                "convention = {other:?}: it is \"standard\" or \"modified\""
            )));
        }
    };
    let x_rule = match x_rule {
        "home-zero" => XRule::HomeZero,
        "a-positive" => XRule::APositive,
        other => {
            return Err(PyValueError::new_err(format!(
                "x_rule = {other:?}: it is \"home-zero\" or \"a-positive\""
            )));
        }
    };
    if !(1..=MAX_SAMPLES).contains(&samples) {
        return Err(PyValueError::new_err(format!(
            "samples = {samples}: it is 1 to {MAX_SAMPLES}"
        )));
    }
    let near = tolerance("near_parallel_deg", near_parallel_deg)?;
    if near >= 90.0 {
        return Err(PyValueError::new_err(format!(
            "near_parallel_deg = {near}: it is under 90"
        )));
    }
    if let Some(u) = units
        && !(u.is_finite() && u > 0.0)
    {
        return Err(PyValueError::new_err(format!(
            "units = {u}: metres per file unit is a positive number"
        )));
    }
    let snap = match snap {
        Some((a, l)) => Some((tolerance("snap angle", a)?, tolerance("snap length", l)?)),
        None => None,
    };
    let cfg = Config {
        convention,
        x_rule,
        near_parallel: if hayati {
            NearParallel::Hayati
        } else {
            NearParallel::Warn
        },
        tolerance: ToleranceConfig {
            angular: match angular_tol {
                Some(a) => tolerance("angular_tol", a)?,
                None => ToleranceConfig::default().angular,
            },
            relative: tolerance("rel_tol", rel_tol)?,
            absolute: linear_tol.map(|l| tolerance("linear_tol", l)).transpose()?,
            near_parallel: near.to_radians(),
        },
        verify_samples: samples,
    };
    let options = SourceOptions {
        base,
        tip,
        snap,
        units,
        prismatic: prismatic.unwrap_or_default(),
        written_angles: angular_tol.is_some(),
        xacro_args: xacro_args.unwrap_or_default(),
        package_path: package_path.unwrap_or_default(),
    };
    let run = py.detach(|| dhx_pipeline::extract_file(&path, &options, &cfg));
    let (outcome, message) = match run {
        Ok(o) => (o, String::new()),
        Err(PipelineError::Verification {
            file,
            summary,
            outcome,
        }) => {
            let message = PipelineError::Verification {
                file,
                summary,
                outcome: outcome.clone(),
            }
            .to_string();
            (*outcome, message)
        }
        Err(e) => return Err(InputError::new_err(e.to_string())),
    };
    let doc = &outcome.document;
    let json = dhx_formats::render(doc, OutputFormat::Json, LengthUnit::Metre)
        .map_err(|e| InputError::new_err(format!("{}: {e}", path.display())))?;
    let rows = doc
        .joints
        .iter()
        .map(|j| {
            (
                j.name.clone(),
                j.kind.clone(),
                j.theta,
                j.d,
                j.a,
                j.alpha,
                j.sign,
                j.relation.clone(),
                j.beta,
                j.limits,
            )
        })
        .collect();
    Ok((
        message.is_empty(),
        json,
        message,
        rows,
        doc.base,
        doc.tool,
        doc.robot.clone(),
        doc.convention.clone(),
        doc.warnings.clone(),
    ))
}

/// The joint axes `path` shows (as `dhx axes`): `(json, warnings)`, `json` the axes file
/// of docs/formats.md, a CAD joint without evidence written null (and warned about).
#[pyfunction]
#[pyo3(signature = (path, *, base=None, tip=None, units=None, prismatic=None, xacro_args=None, package_path=None))]
#[allow(clippy::too_many_arguments)]
fn axes_json(
    py: Python<'_>,
    path: PathBuf,
    base: Option<String>,
    tip: Option<String>,
    units: Option<f64>,
    prismatic: Option<Vec<String>>,
    xacro_args: Option<Vec<(String, String)>>,
    package_path: Option<Vec<PathBuf>>,
) -> PyResult<(String, Vec<String>)> {
    if let Some(u) = units
        && !(u.is_finite() && u > 0.0)
    {
        return Err(PyValueError::new_err(format!(
            "units = {u}: metres per file unit is a positive number"
        )));
    }
    let options = SourceOptions {
        base,
        tip,
        units,
        prismatic: prismatic.unwrap_or_default(),
        xacro_args: xacro_args.unwrap_or_default(),
        package_path: package_path.unwrap_or_default(),
        ..SourceOptions::default()
    };
    let found = py
        .detach(|| dhx_pipeline::load_found(&path, &options))
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let about = format!("joint axes of {}, written by dhx axes", path.display());
    let json = dhx_formats::write_found_axes(
        Some(&found.robot),
        Some(&about),
        &found.axes,
        &found.diagnostics,
        &found.tool,
    );
    Ok((json, found.notes.iter().map(ToString::to_string).collect()))
}

/// A robot description's tree (as `dhx chains`): `(text, tips)`, each tip candidate as
/// `(root, tip, movable joints from the root to it)`.
#[pyfunction]
#[pyo3(signature = (path, *, xacro_args=None, package_path=None))]
#[allow(clippy::type_complexity)]
fn chains(
    path: PathBuf,
    xacro_args: Option<Vec<(String, String)>>,
    package_path: Option<Vec<PathBuf>>,
) -> PyResult<(String, Vec<(String, String, Vec<String>)>)> {
    let input = |e: PipelineError| InputError::new_err(e.to_string());
    let text = dhx_pipeline::read_text(&path).map_err(input)?;
    let options = SourceOptions {
        xacro_args: xacro_args.unwrap_or_default(),
        package_path: package_path.unwrap_or_default(),
        ..SourceOptions::default()
    };
    let model = dhx_pipeline::read_description(&text, &path, &options).map_err(input)?;
    let mut tips = Vec::new();
    for root in model.roots() {
        // depth first, iteratively (a tree may be deep), children in file order
        let mut stack: Vec<(String, Vec<String>)> = vec![(root.to_string(), Vec::new())];
        while let Some((link, joints)) = stack.pop() {
            let children = model.children_of(&link);
            if children.is_empty() {
                tips.push((root.to_string(), link, joints));
                continue;
            }
            for j in children.into_iter().rev() {
                let mut next = joints.clone();
                if j.kind.is_movable() {
                    next.push(j.name.clone());
                }
                stack.push((j.child.clone(), next));
            }
        }
    }
    Ok((dhx_urdf::tree_text(&model), tips))
}

/// A URDF's joints against its own visual meshes (as `dhx check`): `(json, disagrees,
/// warnings)`, `json` the check document of docs/check.md.
#[pyfunction]
#[pyo3(signature = (path, *, base=None, tip=None, package_path=None, tol_angle=2e-3, tol_offset=5e-4))]
fn check_json(
    py: Python<'_>,
    path: PathBuf,
    base: Option<String>,
    tip: Option<String>,
    package_path: Option<Vec<PathBuf>>,
    tol_angle: f64,
    tol_offset: f64,
) -> PyResult<(String, bool, Vec<String>)> {
    for (name, v) in [("tol_angle", tol_angle), ("tol_offset", tol_offset)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(PyValueError::new_err(format!(
                "{name} = {v} is not a positive number"
            )));
        }
    }
    let tol = dhx_pipeline::CheckTolerance {
        angle: tol_angle,
        offset: tol_offset,
    };
    let options = SourceOptions {
        base,
        tip,
        ..SourceOptions::default()
    };
    let search = dhx_pipeline::package_search_path(&package_path.unwrap_or_default());
    let report = py
        .detach(|| dhx_pipeline::check_urdf(&path, &options, &search, &tol))
        .map_err(|e| InputError::new_err(e.to_string()))?;
    let json = dhx_pipeline::check_document(&report)
        .to_json()
        .map_err(|e| InputError::new_err(format!("{}: {e}", path.display())))?;
    let mut notes: Vec<String> = report.notes.iter().map(ToString::to_string).collect();
    if report.checked() == 0 {
        notes.push(format!(
            "{}: no joint has mesh evidence: nothing was checked",
            report.file
        ));
    }
    Ok((json, report.disagrees(), notes))
}

/// The extension module.
#[pymodule]
fn _dhx(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(extract_json, m)?)?;
    m.add_function(wrap_pyfunction!(axes_json, m)?)?;
    m.add_function(wrap_pyfunction!(chains, m)?)?;
    m.add_function(wrap_pyfunction!(check_json, m)?)?;
    m.add("DhxError", m.py().get_type::<DhxError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("VerificationError", m.py().get_type::<VerificationError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
