//! One document, five renderings: JSON, YAML, CSV for programs (SI), a text table and
//! Markdown for people (degrees, metres or millimetres).

use crate::{DhDocument, FormatError};
use std::fmt::Write as _;

/// The output formats of `dhx extract`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputFormat {
    /// Aligned text for a terminal.
    Table,
    /// The JSON document of the formats.
    Json,
    /// One row per joint, SI units.
    Csv,
    /// A Markdown table for reports and pull requests.
    Markdown,
    /// The JSON document as YAML.
    Yaml,
}

/// The length unit of the human renderings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LengthUnit {
    /// Metres, six decimals (micrometres).
    Metre,
    /// Millimetres, three decimals.
    Millimetre,
}

impl LengthUnit {
    fn factor(self) -> f64 {
        match self {
            LengthUnit::Metre => 1.0,
            LengthUnit::Millimetre => 1e3,
        }
    }
    fn name(self) -> &'static str {
        match self {
            LengthUnit::Metre => "m",
            LengthUnit::Millimetre => "mm",
        }
    }
    fn decimals(self) -> usize {
        match self {
            LengthUnit::Metre => 6,
            LengthUnit::Millimetre => 3,
        }
    }
}

/// Renders `doc` in `format`; `unit` applies to the human renderings only.
///
/// # Errors
/// Only if the CSV or YAML writer fails.
pub fn render(
    doc: &DhDocument,
    format: OutputFormat,
    unit: LengthUnit,
) -> Result<String, FormatError> {
    match format {
        OutputFormat::Json => {
            let mut s = serde_json::to_string_pretty(doc).expect("plain data serialises");
            s.push('\n');
            Ok(s)
        }
        #[cfg(feature = "yaml")]
        OutputFormat::Yaml => serde_saphyr::to_string(doc).map_err(|e| FormatError::Write {
            format: "yaml",
            message: e.to_string(),
        }),
        #[cfg(not(feature = "yaml"))]
        OutputFormat::Yaml => Err(FormatError::Unsupported(
            "this dhx was built without YAML output (the `yaml` feature): use --format json".into(),
        )),
        // for code: arithmetic noise printed as zero; for people: what is zero within the
        // extraction's tolerance
        OutputFormat::Csv => csv(&doc.denoised()),
        OutputFormat::Table => Ok(table(&doc.cleaned(), unit)),
        OutputFormat::Markdown => Ok(markdown(&doc.cleaned(), unit)),
    }
}

/// The CSV layout (docs/formats.md): one rectangular table, a row per joint between a `base`
/// row and a `tool` row that carry those frames as a position and a unit quaternion, so that
/// the CSV alone reproduces the forward kinematics. Joint rows carry their limits; every row
/// its convention. Numbers in their shortest round-trip form (SI).
fn csv(doc: &DhDocument) -> Result<String, FormatError> {
    let err = |e: csv::Error| FormatError::Write {
        format: "csv",
        message: e.to_string(),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(CSV_COLUMNS).map_err(err)?;
    let frame = |name: &str, m: &[[f64; 4]; 4]| -> Vec<String> {
        let rot =
            nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_fn(|r, c| m[r][c]));
        let q = nalgebra::UnitQuaternion::from_rotation_matrix(&rot);
        // one sign of the two that name the rotation: w >= 0
        let q = if q.w < 0.0 {
            -q.into_inner()
        } else {
            q.into_inner()
        };
        let mut row = vec![name.to_string(), name.to_string()];
        row.extend(std::iter::repeat_n(String::new(), 9));
        row.extend([m[0][3], m[1][3], m[2][3], q.i, q.j, q.k, q.w].map(csv_num));
        row.push(doc.convention.clone());
        row
    };
    w.write_record(frame("base", &doc.base)).map_err(err)?;
    for j in &doc.joints {
        let (lower, upper) = j.limits.map_or((String::new(), String::new()), |[l, u]| {
            (csv_num(l), csv_num(u))
        });
        let mut row = vec![
            j.name.clone(),
            j.kind.clone(),
            csv_num(j.theta),
            csv_num(j.d),
            csv_num(j.a),
            csv_num(j.alpha),
            j.beta.map(csv_num).unwrap_or_default(),
            j.sign.to_string(),
            j.relation.clone(),
            lower,
            upper,
        ];
        row.extend(std::iter::repeat_n(String::new(), 7));
        row.push(doc.convention.clone());
        w.write_record(row).map_err(err)?;
    }
    w.write_record(frame("tool", &doc.tool)).map_err(err)?;
    let bytes = w.into_inner().map_err(|e| FormatError::Write {
        format: "csv",
        message: e.to_string(),
    })?;
    Ok(String::from_utf8(bytes).expect("csv of UTF-8 fields is UTF-8"))
}

/// A CSV number: the shortest text that reads back to the same f64, with an exponent for
/// the very small and large (`-1.7948965189957027e-9`, not 26 decimals), `-0` as `0`.
fn csv_num(v: f64) -> String {
    format!("{:?}", v + 0.0)
}

/// The CSV columns, in order (docs/formats.md).
pub const CSV_COLUMNS: [&str; 19] = [
    "name",
    "type",
    "theta",
    "d",
    "a",
    "alpha",
    "beta",
    "sign",
    "relation",
    "lower",
    "upper",
    "x",
    "y",
    "z",
    "qx",
    "qy",
    "qz",
    "qw",
    "convention",
];

/// Column headers: modified rows hold a, alpha of the previous axis.
fn headers(doc: &DhDocument, unit: LengthUnit) -> [String; 9] {
    let u = unit.name();
    let (a, alpha) = if doc.convention == "modified" {
        (format!("a(i-1) ({u})"), "alpha(i-1) (deg)".to_string())
    } else {
        (format!("a ({u})"), "alpha (deg)".to_string())
    };
    [
        "#".into(),
        "joint".into(),
        "type".into(),
        "theta (deg)".into(),
        format!("d ({u})"),
        a,
        alpha,
        "beta (deg)".into(),
        "relation".into(),
    ]
}

fn cells(doc: &DhDocument, unit: LengthUnit) -> Vec<[String; 9]> {
    let (f, p) = (unit.factor(), unit.decimals());
    let deg = |v: f64| fixed(v.to_degrees(), 4);
    let len = |v: f64| fixed(v * f, p);
    doc.joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            [
                (i + 1).to_string(),
                j.name.clone(),
                j.kind.clone(),
                deg(j.theta),
                len(j.d),
                len(j.a),
                deg(j.alpha),
                j.beta.map(deg).unwrap_or_else(|| "-".into()),
                j.relation.clone(),
            ]
        })
        .collect()
}

/// `v` with `decimals` decimals, without the sign of a value that rounds to zero.
fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// `x y z` in the unit and roll/pitch/yaw (URDF's fixed-axis XYZ) in degrees.
fn pose_text(m: &[[f64; 4]; 4], unit: LengthUnit) -> String {
    let r = nalgebra::Matrix3::from_fn(|i, j| m[i][j]);
    let identity = (r - nalgebra::Matrix3::identity()).norm() < 1e-12
        && m.iter().take(3).all(|row| row[3].abs() < 1e-12);
    if identity {
        return "identity".into();
    }
    let (roll, pitch, yaw) = nalgebra::Rotation3::from_matrix_unchecked(r).euler_angles();
    let (f, p) = (unit.factor(), unit.decimals());
    format!(
        "xyz = ({}, {}, {}) {}, rpy = ({}, {}, {}) deg",
        fixed(m[0][3] * f, p),
        fixed(m[1][3] * f, p),
        fixed(m[2][3] * f, p),
        unit.name(),
        fixed(roll.to_degrees(), 4),
        fixed(pitch.to_degrees(), 4),
        fixed(yaw.to_degrees(), 4)
    )
}

fn verification_text(doc: &DhDocument) -> String {
    match &doc.verification {
        Some(v) => format!(
            "{}: largest position error {:.2e} m (limit {:.2e}), rotation {:.2e} rad (limit {:.2e}), {} random poses",
            if v.passed { "passed" } else { "FAILED" },
            v.max_position_error,
            v.position_tolerance,
            v.max_rotation_error,
            v.rotation_tolerance,
            v.samples
        ),
        None => "not run".into(),
    }
}

fn table(doc: &DhDocument, unit: LengthUnit) -> String {
    let head = headers(doc, unit);
    let body = cells(doc, unit);
    let has_beta = doc.joints.iter().any(|j| j.beta.is_some());
    let cols: Vec<usize> = (0..9).filter(|&c| c != 7 || has_beta).collect();
    let width = |c: usize| {
        body.iter()
            .map(|r| r[c].chars().count())
            .chain(std::iter::once(head[c].chars().count()))
            .max()
            .unwrap_or(0)
    };
    let widths: Vec<usize> = (0..9).map(width).collect();
    let numeric = |c: usize| (3..=7).contains(&c) || c == 0;
    let line = |row: &[String; 9]| {
        let mut s = String::new();
        for &c in &cols {
            let w = widths[c];
            if numeric(c) {
                let _ = write!(s, "{:>w$}  ", row[c]);
            } else {
                let _ = write!(s, "{:<w$}  ", row[c]);
            }
        }
        s.trim_end().to_string() + "\n"
    };
    let mut out = format!(
        "{} ({}): {} DH, lengths in {}, angles in degrees\n\n",
        doc.robot,
        doc.source,
        doc.convention,
        unit.name()
    );
    out += &line(&head);
    for r in &body {
        out += &line(r);
    }
    let _ = writeln!(out, "\nbase: {}", pose_text(&doc.base, unit));
    let _ = writeln!(out, "tool: {}", pose_text(&doc.tool, unit));
    let _ = writeln!(out, "verification: {}", verification_text(doc));
    out += &precision_text(doc);
    if let Some(m) = &doc.measurement {
        out += &measurement_text(m, unit);
    }
    if let Some(n) = &doc.nominal {
        out += &nominal_text(n, unit);
    }
    if !doc.warnings.is_empty() {
        out += "\nwarnings:\n";
        for w in &doc.warnings {
            let _ = writeln!(out, "  - {w}");
        }
    }
    if !doc.choices.is_empty() {
        out += "\nchoices:\n";
        for c in &doc.choices {
            let _ = writeln!(out, "  - {c}");
        }
    }
    out
}

fn measurement_text(m: &[crate::MeasurementEntry], unit: LengthUnit) -> String {
    let (f, u) = (unit.factor(), unit.name());
    let mut out = format!(
        "\nmeasured axes (1 sigma):\n  {:<10} {:>6} {:>9} {:>12} {:>12} {:>14} {:>14} {:>8}\n",
        "joint",
        "points",
        "rejected",
        format!("radius ({u})"),
        format!("rms ({u})"),
        "sigma dir (rad)",
        format!("sigma pos ({u})"),
        "span"
    );
    for j in m {
        let span = if j.kind == "prismatic" {
            format!("{} {u}", fixed(j.span * f, 3))
        } else {
            format!("{} deg", fixed(j.span.to_degrees(), 1))
        };
        let _ = writeln!(
            out,
            "  {:<10} {:>6} {:>9} {:>12} {:>12} {:>14.3e} {:>14} {:>8}",
            j.name,
            j.points,
            j.rejected_lines.len(),
            j.radius
                .map(|r| fixed(r * f, 4))
                .unwrap_or_else(|| "-".into()),
            format!("{:.2e}", j.rms * f),
            j.sigma_direction,
            format!("{:.2e}", j.sigma_position * f),
            span
        );
    }
    out
}

fn nominal_text(n: &crate::NominalEntry, unit: LengthUnit) -> String {
    let (f, u) = (unit.factor(), unit.name());
    let mut out = format!(
        "\nagainst the nominal table {} (measured - nominal):\n  {:<10} {:>12} {:>12} {:>12} {:>12}\n",
        n.source,
        "joint",
        "theta (deg)",
        format!("d ({u})"),
        format!("a ({u})"),
        "alpha (deg)"
    );
    for d in &n.deviations {
        let _ = writeln!(
            out,
            "  {:<10} {:>12} {:>12} {:>12} {:>12}",
            d.name,
            fixed(d.theta.to_degrees(), 4),
            fixed(d.d * f, unit.decimals()),
            fixed(d.a * f, unit.decimals()),
            fixed(d.alpha.to_degrees(), 4)
        );
    }
    out += "  (the first and last rows also hold the placement of the base and tool frames, which a\n  measurement and a nominal table do not share)\n";
    let _ = writeln!(
        out,
        "  target position error after registering the two robots: max {} {u}, RMS {} {u} over {} poses",
        fixed(n.position_max * f, unit.decimals()),
        fixed(n.position_rms * f, unit.decimals()),
        n.samples
    );
    out
}

fn markdown(doc: &DhDocument, unit: LengthUnit) -> String {
    let head = headers(doc, unit);
    let has_beta = doc.joints.iter().any(|j| j.beta.is_some());
    let cols: Vec<usize> = (0..9).filter(|&c| c != 7 || has_beta).collect();
    let row = |r: &[String; 9]| {
        let parts: Vec<&str> = cols.iter().map(|&c| r[c].as_str()).collect();
        format!("| {} |\n", parts.join(" | "))
    };
    let mut out = format!(
        "### {} — {} DH\n\nSource: `{}`. Lengths in {}, angles in degrees.\n\n",
        doc.robot,
        doc.convention,
        doc.source,
        unit.name()
    );
    out += &row(&head);
    let sep: Vec<&str> = cols
        .iter()
        .map(|&c| {
            if (3..=7).contains(&c) || c == 0 {
                "---:"
            } else {
                "---"
            }
        })
        .collect();
    let _ = writeln!(out, "| {} |", sep.join(" | "));
    for r in &cells(doc, unit) {
        out += &row(r);
    }
    let _ = writeln!(out, "\n- base: {}", pose_text(&doc.base, unit));
    let _ = writeln!(out, "- tool: {}", pose_text(&doc.tool, unit));
    let _ = writeln!(out, "- verification: {}", verification_text(doc));
    for l in precision_text(doc).lines() {
        let _ = writeln!(out, "- {l}");
    }
    for w in &doc.warnings {
        let _ = writeln!(out, "- warning: {w}");
    }
    out
}

/// Each axis' stated 1σ and the rows whose own tolerance its bounds raised, one line each
/// (nothing for sources that state none: URDF, MJCF, a plain axes file). Traces state theirs
/// in the measurement table.
fn precision_text(doc: &DhDocument) -> String {
    let mut out = String::new();
    if doc.measurement.is_none() {
        let sigmas: Vec<String> = doc
            .joints
            .iter()
            .filter_map(|j| match (j.sigma_direction, j.sigma_position) {
                (Some(d), Some(p)) => Some(format!("{} {d:.1e} rad {p:.1e} m", j.name)),
                _ => None,
            })
            .collect();
        if !sigmas.is_empty() {
            let _ = writeln!(out, "axes' 1σ (direction, position): {}", sigmas.join(", "));
        }
    }
    let own: Vec<String> = doc
        .joints
        .iter()
        .filter_map(|j| {
            j.tolerance
                .map(|t| format!("{} {:.1e} rad {:.1e} m", j.name, t.angular, t.linear))
        })
        .collect();
    if !own.is_empty() {
        let _ = writeln!(
            out,
            "rows with their own tolerance (their axes' bounds): {}",
            own.join(", ")
        );
    }
    out
}
