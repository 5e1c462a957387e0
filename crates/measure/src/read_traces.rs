//! The measured-traces CSV (`docs/formats.md`): `joint,x,y,z[,q]`, one row per point.

use crate::MeasureError;
use nalgebra::Point3;

/// One measured point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TracePoint {
    /// 1-based line of the row in the file (for reports of rejected rows).
    pub line: u64,
    /// The target's position (m), in the measuring device's frame.
    pub point: Point3<f64>,
    /// The commanded joint value (rad or m), when the file has a `q` column.
    pub q: Option<f64>,
}

/// The points traced while one joint moved.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceJoint {
    /// The joint's name (`J1`, … for numbered joints).
    pub name: String,
    /// Its points in file order.
    pub points: Vec<TracePoint>,
}

/// All traces of a file, base to tip.
#[derive(Debug, Clone, PartialEq)]
pub struct Traces {
    /// The joints, base to tip.
    pub joints: Vec<TraceJoint>,
}

/// Metres per unit.
fn unit_factor(unit: &str) -> Option<f64> {
    match unit {
        "m" => Some(1.0),
        "mm" => Some(1e-3),
        "cm" => Some(1e-2),
        "um" | "µm" => Some(1e-6),
        "in" => Some(0.0254),
        _ => None,
    }
}

/// A header cell as (name, unit): `x`, `x_mm`, `x [mm]`, `x (mm)`, `x/mm`.
fn split_header(h: &str) -> (String, Option<String>) {
    let h = h.trim().to_ascii_lowercase();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(a), true) = (h.find(open), h.ends_with(close)) {
            return (
                h[..a].trim().to_string(),
                Some(h[a + 1..h.len() - 1].trim().to_string()),
            );
        }
    }
    for sep in ['_', '/'] {
        if let Some(a) = h.find(sep) {
            return (h[..a].to_string(), Some(h[a + 1..].to_string()));
        }
    }
    (h, None)
}

/// Lines of records, counted as the reader goes: each call counts only the newlines since
/// the previous record, so naming every row's line is linear in the file, not quadratic.
struct LineCounter<'a> {
    text: &'a str,
    /// A byte offset already counted up to, and the 1-based line it is on.
    at: usize,
    line: u64,
}

impl<'a> LineCounter<'a> {
    fn new(text: &'a str) -> Self {
        Self {
            text,
            at: 0,
            line: 1,
        }
    }

    /// The 1-based line of the record that starts parsing at byte `at` (never before the
    /// previous one's): the csv crate's offsets include the comment and blank lines it
    /// skipped before the record.
    fn line_of(&mut self, at: usize) -> u64 {
        let text = self.text;
        let mut at = at.clamp(self.at, text.len());
        loop {
            let rest = &text[at..];
            let end = rest.find('\n').map_or(rest.len(), |e| e + 1);
            let line = rest[..end].trim();
            if !(line.is_empty() || line.starts_with('#')) || end == rest.len() {
                break;
            }
            at += end;
        }
        self.line += text.as_bytes()[self.at..at]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64;
        self.at = at;
        self.line
    }
}

/// Reads traces. Lengths are converted to metres: the unit in the x, y, z headers (e.g.
/// `x_mm`), else `units` (metres per file unit), else metres. A `q` header may say `deg`.
/// Blank lines and lines starting with `#` are skipped; extra columns are ignored.
///
/// # Errors
/// A missing column, an unknown or inconsistent unit, a cell that is not a finite number
/// (naming its line), or a file without rows.
///
/// ```
/// let t = dhx_measure::read_traces("joint,x_mm,y_mm,z_mm,q\n1,500,0,700,0\n1,490,100,700,0.2\n", None).unwrap();
/// assert_eq!(t.joints[0].name, "J1");
/// assert_eq!(t.joints[0].points[1].point.y, 0.1);
/// ```
pub fn read_traces(text: &str, units: Option<f64>) -> Result<Traces, MeasureError> {
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let csv_err = |e: csv::Error| MeasureError::Csv {
        line: e.position().map_or(0, |p| p.line()),
        why: e.to_string(),
    };
    let headers = reader.headers().map_err(csv_err)?.clone();
    let cols: Vec<(String, Option<String>)> = headers.iter().map(split_header).collect();
    let find = |name: &'static str| cols.iter().position(|(n, _)| n == name);
    let need = |name: &'static str| find(name).ok_or(MeasureError::MissingColumn { column: name });
    let (jc, xc, yc, zc) = (need("joint")?, need("x")?, need("y")?, need("z")?);
    let qc = find("q");
    let header_units: Vec<&Option<String>> = [xc, yc, zc].iter().map(|&i| &cols[i].1).collect();
    if header_units.iter().any(|u| *u != header_units[0]) {
        return Err(MeasureError::Units(
            "x, y and z must carry the same unit".into(),
        ));
    }
    let scale = match (header_units[0], units) {
        (Some(u), _) => unit_factor(u).ok_or_else(|| {
            MeasureError::Units(format!(
                "unknown length unit {u:?} in the header (m, mm, cm, um, in)"
            ))
        })?,
        (None, Some(s)) => s,
        (None, None) => 1.0,
    };
    let q_scale = match qc.and_then(|i| cols[i].1.as_deref()) {
        None | Some("rad") | Some("m") => 1.0,
        Some("deg") => 1f64.to_radians(),
        Some("mm") => 1e-3,
        Some(u) => {
            return Err(MeasureError::Units(format!(
                "unknown unit {u:?} for q (rad, deg, m, mm)"
            )));
        }
    };
    let mut joints: Vec<TraceJoint> = Vec::new();
    let mut lines = LineCounter::new(text);
    for record in reader.records() {
        let record = record.map_err(csv_err)?;
        let line = record
            .position()
            .map_or(0, |p| lines.line_of(p.byte() as usize));
        if record.iter().all(str::is_empty) {
            continue;
        }
        let cell = |i: usize, what: &str| -> Result<f64, MeasureError> {
            let s = record.get(i).unwrap_or("");
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(MeasureError::Csv {
                    line,
                    why: format!("{what} is {s:?}, not a finite number"),
                }),
            }
        };
        let name = record.get(jc).unwrap_or("").to_string();
        if name.is_empty() {
            return Err(MeasureError::Csv {
                line,
                why: "the joint cell is empty".into(),
            });
        }
        let point = Point3::new(cell(xc, "x")?, cell(yc, "y")?, cell(zc, "z")?) * scale;
        let q = match qc {
            Some(i) if !record.get(i).unwrap_or("").is_empty() => Some(cell(i, "q")? * q_scale),
            _ => None,
        };
        let tp = TracePoint { line, point, q };
        match joints.iter_mut().find(|j| j.name == name) {
            Some(j) => j.points.push(tp),
            None => joints.push(TraceJoint {
                name,
                points: vec![tp],
            }),
        }
    }
    if joints.is_empty() {
        return Err(MeasureError::Empty);
    }
    // numbered joints: order by number, named J1..; named joints: first appearance
    let numbers: Option<Vec<usize>> = joints
        .iter()
        .map(|j| j.name.parse::<usize>().ok())
        .collect();
    if let Some(nums) = numbers {
        let max = *nums.iter().max().unwrap_or(&0);
        if let Some(missing) = (1..=max).find(|k| !nums.contains(k)) {
            return Err(MeasureError::MissingJoint { missing, max });
        }
        if nums.contains(&0) {
            return Err(MeasureError::MissingJoint { missing: 0, max });
        }
        joints.sort_by_key(|j| j.name.parse::<usize>().unwrap_or(0));
        for j in &mut joints {
            j.name = format!("J{}", j.name);
        }
    }
    Ok(Traces { joints })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_units_comments_and_order() {
        let text = "# a tracker export\njoint, x [mm], y [mm], z [mm], q (deg), extra\n\n2,1,2,3,90,x\n1,4,5,6,0,y\n# mid\n1,7,8,9,10,z\n";
        let t = read_traces(text, None).unwrap();
        assert_eq!(t.joints.len(), 2);
        assert_eq!(t.joints[0].name, "J1");
        assert_eq!(t.joints[0].points.len(), 2);
        assert_eq!(
            t.joints[1].points[0].point,
            Point3::new(0.001, 0.002, 0.003)
        );
        assert!((t.joints[1].points[0].q.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(t.joints[0].points[1].line, 7);
    }

    #[test]
    fn errors_name_the_line() {
        let e = read_traces("joint,x,y,z\n1,0,0,0\n1,0,abc,0\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("line 3") && e.contains("abc"), "{e}");
        let e = read_traces("joint,x,y\n1,0,0\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"z\""), "{e}");
        let e = read_traces("joint,x,y,z\n1,0,0,0\n3,0,0,0\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("joint 2 has no rows"), "{e}");
        let e = read_traces("joint,x_mm,y_m,z\n1,0,0,0\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("same unit"), "{e}");
        let named = read_traces("joint,x,y,z\nshoulder,0,0,0\nelbow,1,0,0\n", None).unwrap();
        assert_eq!(named.joints[1].name, "elbow");
    }
}
