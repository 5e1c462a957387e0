//! Line numbers of byte offsets in a text: what every XML reader here needs to name the line
//! of an element (roxmltree gives byte ranges; its own `text_pos_at` scans from the start of
//! the text on every call).

/// The start of every line of a text, searched by bisection.
///
/// ```
/// let lines = dhx_mesh::LineIndex::new("a\nbc\n\nd");
/// assert_eq!(lines.line_of(0), 1);
/// assert_eq!(lines.line_of(3), 2);
/// assert_eq!(lines.line_of(6), 4);
/// ```
#[derive(Debug, Clone)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// Indexes `text` in one pass.
    pub fn new(text: &str) -> Self {
        let starts = std::iter::once(0)
            .chain(memchr::memchr_iter(b'\n', text.as_bytes()).map(|i| i + 1))
            .collect();
        Self { starts }
    }

    /// The 1-based line and column (in bytes) of byte offset `at`.
    pub fn position(&self, at: usize) -> (usize, usize) {
        let line = self.line_of(at);
        (line, at - self.starts[line - 1] + 1)
    }

    /// The 1-based line of byte offset `at`.
    pub fn line_of(&self, at: usize) -> usize {
        self.starts.partition_point(|&s| s <= at)
    }
}
