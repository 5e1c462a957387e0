//! The measured-traces CSV (`docs/formats.md`): `joint,x,y,z[,q]`, one row per point.

use crate::{MeasureError, MeasureNote};
use nalgebra::Point3;
use rayon::prelude::*;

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
    /// What reading found besides the rows (a last line without a line break).
    pub notes: Vec<MeasureNote>,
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

/// Where the needed cells are and how their numbers scale.
struct Columns {
    joint: usize,
    xyz: [usize; 3],
    q: Option<usize>,
    /// Metres per file unit of x, y, z.
    scale: f64,
    /// Radians (or metres) per file unit of q.
    q_scale: f64,
    /// Cells the header has.
    width: usize,
    /// Cells a row must have to hold every named column.
    needed: usize,
}

impl Columns {
    fn cell_name(&self, i: usize) -> &'static str {
        if i == self.joint {
            "joint"
        } else if i == self.xyz[0] {
            "x"
        } else if i == self.xyz[1] {
            "y"
        } else if i == self.xyz[2] {
            "z"
        } else {
            "q"
        }
    }

    /// One row's point, from its trimmed cells: `None` for a row of empty cells (skipped,
    /// as the CSV reader skips blank lines). `cells` holds at least the first `needed` cells
    /// the row has; `all_empty` tells whether every cell of the row is empty.
    fn point<'c>(
        &self,
        cells: &[&'c str],
        all_empty: impl FnOnce() -> bool,
        line: u64,
    ) -> Result<Option<(&'c str, TracePoint)>, (u64, String)> {
        let name = cells.get(self.joint).copied().unwrap_or("");
        if name.is_empty() {
            if all_empty() {
                return Ok(None);
            }
            return Err((line, "the joint cell is empty".into()));
        }
        if cells.len() < self.needed {
            let missing = self.cell_name(cells.len());
            return Err((
                line,
                format!(
                    "the row has {} cell(s) and no {missing} cell (the header names {} column(s))",
                    cells.len(),
                    self.width
                ),
            ));
        }
        let number = |i: usize, what: &str| -> Result<f64, (u64, String)> {
            let s = cells[i];
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err((line, format!("{what} is {s:?}, not a finite number"))),
            }
        };
        let [xc, yc, zc] = self.xyz;
        let raw = Point3::new(number(xc, "x")?, number(yc, "y")?, number(zc, "z")?);
        let point = raw * self.scale;
        if !point.coords.iter().all(|v| v.is_finite()) {
            return Err((
                line,
                "the point overflows when converted to metres".to_string(),
            ));
        }
        let q = match self.q {
            Some(i) if !cells[i].is_empty() => Some(number(i, "q")? * self.q_scale),
            _ => None,
        };
        Ok(Some((name, TracePoint { line, point, q })))
    }
}

/// Points gathered by joint name, in order of first appearance.
#[derive(Default)]
struct Gather {
    joints: Vec<Gathered>,
    /// The joint of the previous row: rows come in runs of one joint.
    last: usize,
}

/// One joint's points as they are read: blocks that double up to [`BLOCK_MAX`] points and
/// are never moved. A vector grown by doubling copied each of its millions of points into
/// fresh pages at every step (most of a 10-million-row file's page faults); blocks waste
/// at most one block a joint, and a joint's first block is as small as a vector's first
/// room, so a hostile file naming thousands of joints costs what it cost before.
struct Gathered {
    name: String,
    blocks: Vec<Vec<TracePoint>>,
}

/// The first block's points (what a `Vec` of these first makes room for).
const BLOCK_FIRST: usize = 4;

/// The largest block's points (3 MB).
const BLOCK_MAX: usize = 1 << 16;

impl Gathered {
    fn len(&self) -> usize {
        self.blocks.iter().map(Vec::len).sum()
    }

    fn push(&mut self, tp: TracePoint) {
        match self.blocks.last_mut() {
            Some(b) if b.len() < b.capacity() => b.push(tp),
            last => {
                let room = last.map_or(BLOCK_FIRST, |b| (2 * b.capacity()).min(BLOCK_MAX));
                let mut b = Vec::with_capacity(room);
                b.push(tp);
                self.blocks.push(b);
            }
        }
    }
}

impl Gather {
    fn push(&mut self, name: &str, tp: TracePoint) {
        if self.joints.get(self.last).is_none_or(|j| j.name != name) {
            match self.joints.iter().position(|j| j.name == name) {
                Some(k) => self.last = k,
                None => {
                    self.joints.push(Gathered {
                        name: name.to_string(),
                        blocks: Vec::new(),
                    });
                    self.last = self.joints.len() - 1;
                }
            }
        }
        self.joints[self.last].push(tp);
    }

    /// The pieces' rows joined in order, each joint's points copied once into a vector of
    /// their total length, each piece's lines moved by the lines before it.
    fn join(parts: Vec<(Gather, u64)>) -> Vec<TraceJoint> {
        let mut all: Vec<TraceJoint> = Vec::new();
        for (g, _) in &parts {
            for j in &g.joints {
                match all.iter_mut().find(|k| k.name == j.name) {
                    Some(k) => k.points.reserve(j.len()),
                    None => all.push(TraceJoint {
                        name: j.name.clone(),
                        points: Vec::with_capacity(j.len()),
                    }),
                }
            }
        }
        for (g, base) in parts {
            for j in g.joints {
                if let Some(k) = all.iter_mut().find(|k| k.name == j.name) {
                    for b in j.blocks {
                        k.points.extend(b.into_iter().map(|p| TracePoint {
                            line: p.line + base,
                            ..p
                        }));
                    }
                }
            }
        }
        all
    }
}

/// Rows of a body without quotes and without bare carriage returns, one per line: what
/// the CSV reader would give (cells split at commas, trimmed; `#` lines and empty rows
/// skipped), with lines counted from `first_line`.
fn gather_lines(
    body: &str,
    first_line: u64,
    cols: &Columns,
) -> Result<(Gather, u64), (u64, String)> {
    let mut out = Gather::default();
    let mut line = first_line;
    let mut cells: Vec<&str> = Vec::with_capacity(cols.needed);
    // rows found by a vector search for line feeds (`str::split` searched byte-word by
    // byte-word: a seventh of a 1 M-row read)
    let mut start = 0;
    let ends = memchr::memchr_iter(b'\n', body.as_bytes()).chain(std::iter::once(body.len()));
    for end in ends {
        let row = &body[start..end];
        start = end + 1;
        if !row.starts_with('#') {
            cells.clear();
            let bytes = row.as_bytes();
            let mut from = 0;
            // cells are cut by a byte loop: they are short, and a search call per cell costs
            // more than the scan
            for (k, &b) in bytes.iter().enumerate() {
                if cells.len() == cols.needed {
                    break;
                }
                if b == b',' {
                    cells.push(trim(&row[from..k]));
                    from = k + 1;
                }
            }
            if cells.len() < cols.needed {
                cells.push(trim(&row[from..]));
            }
            let all_empty = || row.split(',').all(|c| c.trim().is_empty());
            if let Some((name, tp)) = cols.point(&cells, all_empty, line)? {
                out.push(name, tp);
            }
        }
        line += 1;
    }
    Ok((out, line - first_line))
}

/// `str::trim` (as the CSV reader trims), by bytes where the cell's ends are ASCII: the
/// ASCII characters Unicode calls white space are `u8::is_ascii_whitespace`'s and the
/// vertical tab (which a fuzzer found).
fn trim(cell: &str) -> &str {
    // the common cell, a number: its ends are ASCII and above the space, which is above
    // every ASCII white-space byte
    if let (Some(&a), Some(&b)) = (cell.as_bytes().first(), cell.as_bytes().last())
        && a > b' '
        && b > b' '
        && a.is_ascii()
        && b.is_ascii()
    {
        return cell;
    }
    let space = |c: char| c.is_ascii_whitespace() || c == '\u{b}';
    let t = cell.trim_matches(space);
    match (t.as_bytes().first(), t.as_bytes().last()) {
        (Some(a), Some(b)) if !a.is_ascii() || !b.is_ascii() => cell.trim(),
        _ => t,
    }
}

/// Bodies smaller than this are read on one thread.
const PARALLEL_BYTES: usize = 1 << 20;

/// The body cut after line breaks into about `parts` pieces, each with its first line.
fn pieces(body: &str, parts: usize) -> Vec<&str> {
    let mut out = Vec::with_capacity(parts);
    let mut rest = body;
    let size = body.len().div_ceil(parts.max(1));
    while rest.len() > size {
        let cut = rest[size..].find('\n').map_or(rest.len(), |k| size + k);
        if cut == rest.len() {
            break;
        }
        out.push(&rest[..cut]);
        rest = &rest[cut + 1..];
    }
    out.push(rest);
    out
}

/// The rows of a quote-free body, read in pieces on every core: lines are counted per
/// piece and the first error in file order is the one reported.
fn gather_fast(
    body: &str,
    first_line: u64,
    cols: &Columns,
) -> Result<Vec<TraceJoint>, (u64, String)> {
    let parts = if body.len() < PARALLEL_BYTES {
        vec![body]
    } else {
        pieces(body, 4 * rayon::current_num_threads())
    };
    // each piece's lines are counted by the piece itself; a second pass gives them their
    // place in the file
    let read: Vec<Result<(Gather, u64), (u64, String)>> =
        parts.par_iter().map(|p| gather_lines(p, 0, cols)).collect();
    let mut done = Vec::with_capacity(read.len());
    let mut line = first_line;
    for r in read {
        match r {
            Ok((g, lines)) => {
                done.push((g, line));
                line += lines;
            }
            Err((l, why)) => return Err((l + line, why)),
        }
    }
    Ok(Gather::join(done))
}

/// The rows through the CSV reader, for bodies with quoted cells or bare carriage returns.
fn gather_csv(
    reader: &mut csv::Reader<&[u8]>,
    text: &str,
    cols: &Columns,
) -> Result<Vec<TraceJoint>, MeasureError> {
    let mut out = Gather::default();
    let mut lines = LineCounter::new(text);
    let mut record = csv::StringRecord::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(csv_error(e)),
        }
        let line = record
            .position()
            .map_or(0, |p| lines.line_of(p.byte() as usize));
        let cells: Vec<&str> = record.iter().take(cols.needed).collect();
        let all_empty = || record.iter().all(str::is_empty);
        match cols.point(&cells, all_empty, line) {
            Ok(Some((name, tp))) => out.push(name, tp),
            Ok(None) => {}
            Err((line, why)) => return Err(MeasureError::Csv { line, why }),
        }
    }
    Ok(Gather::join(vec![(out, 0)]))
}

fn csv_error(e: csv::Error) -> MeasureError {
    MeasureError::Csv {
        line: e.position().map_or(0, |p| p.line()),
        why: e.to_string(),
    }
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
            // as the csv crate skips them: a `#` in the line's first byte (a `#` after
            // blanks or a vertical tab starts a record) or an empty line
            let line = &rest[..end];
            let empty = line.trim_end_matches(['\n', '\r']).is_empty();
            if !(empty || line.starts_with('#')) || end == rest.len() {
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

/// Whether the body can be read line by line: no quoted cells (which may hold commas or
/// line breaks) and no carriage return other than before a line feed.
fn plain(body: &str) -> bool {
    let b = body.as_bytes();
    memchr::memchr(b'"', b).is_none()
        && memchr::memchr_iter(b'\r', b).all(|k| b.get(k + 1) == Some(&b'\n'))
}

/// A last line without a line break: an error when it has fewer cells than the header (a
/// file cut in the middle of a row), else a note (rows after it may be missing).
fn check_last_line(text: &str, cols: &Columns) -> Result<Option<MeasureNote>, MeasureError> {
    if text.is_empty() || text.ends_with('\n') {
        return Ok(None);
    }
    let start = text.rfind('\n').map_or(0, |k| k + 1);
    let last = &text[start..];
    let row = last.trim();
    if row.is_empty() || last.starts_with('#') {
        return Ok(None);
    }
    let line = text.as_bytes().iter().filter(|&&b| b == b'\n').count() as u64 + 1;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(last.as_bytes());
    let cells = match reader.records().next() {
        Some(Ok(r)) => r.len(),
        _ => return Ok(None),
    };
    if cells < cols.width {
        return Err(MeasureError::Csv {
            line,
            why: format!(
                "the file ends inside this row ({cells} of the header's {} cells, no line break after it): it looks cut short",
                cols.width
            ),
        });
    }
    Ok(Some(MeasureNote::Unterminated { line }))
}

/// Reads traces. Lengths are converted to metres: the unit in the x, y, z headers (e.g.
/// `x_mm`), else `units` (metres per file unit), else metres. A `q` header may say `deg`.
/// Blank lines and lines starting with `#` are skipped; extra columns are ignored.
///
/// Linear in the file: a body without quoted cells is read in pieces on every core, one
/// with them through the CSV reader; both give the same rows, lines and errors.
///
/// # Errors
/// A missing column, an unknown or inconsistent unit, a cell that is not a finite number
/// (naming its line), a row without a cell for a named column, a last row cut short, or a
/// file without rows.
///
/// ```
/// let t = dhx_measure::read_traces("joint,x_mm,y_mm,z_mm,q\n1,500,0,700,0\n1,490,100,700,0.2\n", None).unwrap();
/// assert_eq!(t.joints[0].name, "J1");
/// assert_eq!(t.joints[0].points[1].point.y, 0.1);
/// ```
pub fn read_traces(text: &str, units: Option<f64>) -> Result<Traces, MeasureError> {
    // lines that end in bare carriage returns only (classic Mac OS exports): each is a line
    // end, as the CSV reader takes one, which its comment skipping and the line numbers do
    // not; read as line feeds, every line keeps its number
    let converted;
    let bytes = text.as_bytes();
    let text = if memchr::memchr(b'\n', bytes).is_none() && memchr::memchr(b'\r', bytes).is_some() {
        converted = text.replace('\r', "\n");
        converted.as_str()
    } else {
        text
    };
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(text.as_bytes());
    let headers = reader.headers().map_err(csv_error)?.clone();
    let cols = columns(&headers, units)?;
    // a last row cut short is named as such, before its missing cells are
    let notes: Vec<MeasureNote> = check_last_line(text, &cols)?.into_iter().collect();
    let body_at = (reader.position().byte() as usize).min(text.len());
    let gathered = match text.get(body_at..) {
        Some(body) if plain(body) => {
            let first_line = text.as_bytes()[..body_at]
                .iter()
                .filter(|&&b| b == b'\n')
                .count() as u64
                + 1;
            gather_fast(body, first_line, &cols)
                .map_err(|(line, why)| MeasureError::Csv { line, why })?
        }
        _ => gather_csv(&mut reader, text, &cols)?,
    };
    let mut joints = gathered;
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
    Ok(Traces { joints, notes })
}

/// The header's columns and units.
fn columns(headers: &csv::StringRecord, units: Option<f64>) -> Result<Columns, MeasureError> {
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
    let needed = [jc, xc, yc, zc].into_iter().chain(qc).max().unwrap_or(0) + 1;
    Ok(Columns {
        joint: jc,
        xyz: [xc, yc, zc],
        q: qc,
        scale,
        q_scale,
        width: cols.len(),
        needed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file whose lines end in bare carriage returns reads as the same file with line
    /// feeds: the same rows, and an error on the same line.
    #[test]
    fn bare_carriage_returns_end_lines() {
        let text =
            "# comment\njoint,x_mm,y_mm,z_mm,q\n\n1,500,0,700,0\n1,490,100,700,0.2\n2,1,2,3,0\n";
        let cr = text.replace('\n', "\r");
        assert_eq!(
            read_traces(&cr, None).unwrap(),
            read_traces(text, None).unwrap()
        );
        let bad = text.replace("490", "4x0");
        let (lf, cr) = (
            read_traces(&bad, None).unwrap_err().to_string(),
            read_traces(&bad.replace('\n', "\r"), None)
                .unwrap_err()
                .to_string(),
        );
        assert_eq!(lf, cr);
        assert!(lf.contains("line 5"), "{lf}");
    }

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

    /// The same rows, read line by line and through the CSV reader: a comment line with a
    /// quote after the header sends the body to the CSV reader and moves every line by one.
    fn both_ways(header: &str, body: &str) -> (Result<Traces, String>, Result<Traces, String>) {
        let fast = read_traces(&format!("{header}\n{body}"), None).map_err(|e| e.to_string());
        let slow = read_traces(&format!("{header}\n# \"\n{body}"), None)
            .map(|mut t| {
                for j in &mut t.joints {
                    for p in &mut j.points {
                        p.line -= 1;
                    }
                }
                for n in &mut t.notes {
                    if let MeasureNote::Unterminated { line } = n {
                        *line -= 1;
                    }
                }
                t
            })
            .map_err(|e| {
                // the CSV reader's line is one more
                let e = e.to_string();
                match e.strip_prefix("line ").and_then(|r| r.split_once(':')) {
                    Some((l, rest)) => format!("line {}:{rest}", l.parse::<u64>().unwrap() - 1),
                    None => e,
                }
            });
        (fast, slow)
    }

    proptest::proptest! {
        /// Rows of numbers, blanks, comments, spaces, CRLF, short and long rows, bad cells and
        /// a missing final line break: the line-by-line reader gives what the CSV reader does.
        #[test]
        fn line_reader_is_the_csv_reader(
            rows in proptest::collection::vec(
                (0usize..3, -1e3..1e3f64, -1e3..1e3f64, -1e3..1e3f64, proptest::option::of(-3.0..3.0f64), 0usize..14),
                1..40,
            ),
            final_break in proptest::bool::ANY,
        ) {
            let mut body = String::new();
            for (j, x, y, z, q, style) in &rows {
                let q = q.map(|q| q.to_string()).unwrap_or_default();
                body += &match style {
                    0 => String::new(),
                    1 => "# a remark, with commas\n".to_string(),
                    2 => format!(" {} , {x} ,{y}, {z} ,{q} \r\n", j + 1),
                    3 => format!("{},{x},{y},{z}\n", j + 1),
                    4 => format!("{},{x},{y}\n", j + 1),
                    5 => format!("{},{x},abc,{z},{q}\n", j + 1),
                    6 => "  \t ,, \n".to_string(),
                    7 => format!("{},{x},{y},{z},{q},extra,cells\n", j + 1),
                    8 => format!(",{x},{y},{z},{q}\n"),
                    9 => format!("{}\u{a0},{x},{y},{z},\u{b}{q}\u{c}\n", j + 1),
                    // a `#` after blanks is no comment to the csv crate: a record of one cell
                    // (found by the traces_csv fuzz target, 2026-12-22)
                    10 => "\u{b}\u{b}# not a comment\n".to_string(),
                    11 => "  # nor this, a,b\n".to_string(),
                    _ => format!("{},{x},{y},{z},{q}\n", j + 1),
                };
            }
            if !final_break {
                body = body.trim_end_matches(['\n', '\r']).to_string();
            }
            let (fast, slow) = both_ways("joint,x,y,z,q", &body);
            proptest::prop_assert_eq!(fast, slow);
        }
    }

    #[test]
    fn large_bodies_are_read_in_pieces_with_their_lines() {
        let mut body = String::new();
        for k in 0..80_000 {
            body += &format!("{},{}.25,{}.5,0.125,{k}e-4\n", 1 + k % 3, k, k + 1);
            if k % 997 == 0 {
                body += "# tracker re-homed\n\n";
            }
        }
        assert!(body.len() > 2 * PARALLEL_BYTES);
        let (fast, slow) = both_ways("joint,x,y,z,q", &body);
        let fast = fast.unwrap();
        assert_eq!(Ok(&fast), slow.as_ref());
        // 80,000 rows, 81 comment lines with a blank after each, the header on line 1
        let last = fast
            .joints
            .iter()
            .flat_map(|j| &j.points)
            .map(|p| p.line)
            .max();
        assert_eq!(last, Some(80_000 + 2 * 81 + 1));
        // a bad cell near the end is named by its line on both ways
        let bad = body.replacen("79998.25", "79998.2.5", 1);
        let (fast, slow) = both_ways("joint,x,y,z,q", &bad);
        let e = fast.unwrap_err();
        assert_eq!(Err(&e), slow.as_ref().map(|_| ()));
        let line = bad.lines().position(|l| l.contains("79998.2.5")).unwrap() + 2;
        assert!(e.starts_with(&format!("line {line}:")), "{e}");
    }

    #[test]
    fn a_file_cut_short_is_an_error_and_an_unterminated_one_a_note() {
        let e = read_traces(
            "joint,x,y,z,q\n1,0,0,0,0\n1,1,0,0,0.5\n1,0,1,0,1\n2,0,0",
            None,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("line 5:") && e.contains("cut short"), "{e}");
        let t = read_traces("joint,x,y,z,q\n1,0,0,0,0\n1,1,0,0,0.5", None).unwrap();
        assert_eq!(t.notes, vec![MeasureNote::Unterminated { line: 3 }]);
        assert!(
            read_traces("joint,x,y,z,q\n1,0,0,0,0\n", None)
                .unwrap()
                .notes
                .is_empty()
        );
        // a row without its q cell (not an empty one) is an error
        let e = read_traces("joint,x,y,z,q\n1,0,0,0,0\n1,1,0,0\n1,0,1,0,\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("line 3:") && e.contains("no q cell"), "{e}");
        // a number that overflows in metres
        let e = read_traces("joint,x,y,z\n1,1e308,0,0\n", Some(1e3))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("line 2:") && e.contains("overflows"), "{e}");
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
