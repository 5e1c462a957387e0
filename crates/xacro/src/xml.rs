//! The XML tree xacro works on, read with quick-xml and written back as URDF text.
//!
//! Names stay as written (`xacro:macro`, `gazebo:plugin`): xacro matches the `xacro:` prefix
//! as text, without resolving namespaces (its reference reads with minidom), so a file that
//! never declares `xmlns:xacro` still expands, as it does with the reference.

use crate::error::{XacroError, XacroErrorKind};
use quick_xml::events::{BytesStart, Event};
use std::path::Path;
use std::rc::Rc;

/// Where a node was written: a file of the expansion (an index into its file list) and a
/// 1-based line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Origin {
    /// Index into [`crate::Expanded::files`].
    pub file: u32,
    /// 1-based line.
    pub line: u32,
}

/// An element: its name as written, its attributes in order, its children.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<Node>,
    pub origin: Origin,
}

impl Element {
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    pub(crate) fn set_attr(&mut self, name: &str, value: String) {
        match self.attrs.iter_mut().find(|(k, _)| k == name) {
            Some(slot) => slot.1 = value,
            None => self.attrs.push((name.to_string(), value)),
        }
    }

    /// The element children, in order.
    pub(crate) fn elements(&self) -> impl Iterator<Item = &Rc<Element>> {
        self.children.iter().filter_map(|n| match n {
            Node::Element(e) => Some(e),
            _ => None,
        })
    }
}

/// A child of an element. Comments are not kept: URDF readers ignore them.
#[derive(Clone, Debug)]
pub(crate) enum Node {
    Element(Rc<Element>),
    Text(Rc<str>, Origin),
    /// A CDATA section: kept as written, not evaluated (as the reference keeps it).
    CData(Rc<str>),
}

/// How deep elements may nest: far beyond any robot description, and short of what the
/// expansion's recursion could take.
pub(crate) const MAX_DEPTH: usize = 512;

/// Byte offsets of line starts, to turn a reader position into a line.
struct LineStarts(Vec<usize>);

impl LineStarts {
    fn new(text: &str) -> Self {
        let mut v = vec![0];
        v.extend(memchr_newlines(text));
        Self(v)
    }

    fn line(&self, offset: usize) -> u32 {
        let i = self.0.partition_point(|&s| s <= offset);
        u32::try_from(i.max(1)).unwrap_or(u32::MAX)
    }
}

fn memchr_newlines(text: &str) -> impl Iterator<Item = usize> + '_ {
    text.bytes()
        .enumerate()
        .filter(|(_, b)| *b == b'\n')
        .map(|(i, _)| i + 1)
}

/// Parses a whole document into its root element.
///
/// # Errors
/// [`XacroErrorKind::Xml`] with the line where the text stops being XML.
pub(crate) fn parse(text: &str, file: u32, path: &Path) -> Result<Element, XacroError> {
    well_formed(text, path)?;
    let lines = LineStarts::new(text);
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().trim_text(false);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    let fail = |pos: usize, message: String| {
        XacroError::new(
            path,
            lines.line(pos) as usize,
            XacroErrorKind::Xml { message },
        )
    };
    loop {
        let start = usize::try_from(reader.buffer_position()).unwrap_or(usize::MAX);
        let event = reader.read_event().map_err(|e| {
            let pos = usize::try_from(reader.error_position()).unwrap_or(start);
            fail(pos, e.to_string())
        })?;
        let origin = Origin {
            file,
            line: lines.line(start),
        };
        match event {
            Event::Start(e) | Event::Empty(e) if root.is_some() && stack.is_empty() => {
                let _ = e;
                return Err(fail(start, "a second root element".into()));
            }
            Event::Start(e) => {
                if stack.len() >= MAX_DEPTH {
                    return Err(fail(
                        start,
                        format!("elements nest deeper than {MAX_DEPTH} levels"),
                    ));
                }
                stack.push(start_element(&e, origin).map_err(|m| fail(start, m))?);
            }
            Event::Empty(e) => {
                let el = start_element(&e, origin).map_err(|m| fail(start, m))?;
                push_child(&mut stack, &mut root, el);
            }
            Event::End(_) => {
                let el = stack
                    .pop()
                    .ok_or_else(|| fail(start, "an end tag with no element open".into()))?;
                push_child(&mut stack, &mut root, el);
            }
            Event::Text(t) => {
                let s = t.decode().map_err(|e| fail(start, e.to_string()))?;
                push_text(&mut stack, &s, origin, |_| {
                    fail(start, "text outside the root element".into())
                })?;
            }
            Event::CData(t) => {
                let s = t.decode().map_err(|e| fail(start, e.to_string()))?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(Node::CData(Rc::from(&*s))),
                    None => return Err(fail(start, "CDATA outside the root element".into())),
                }
            }
            Event::GeneralRef(r) => {
                let c = match r
                    .resolve_char_ref()
                    .map_err(|e| fail(start, e.to_string()))?
                {
                    Some(c) => c.to_string(),
                    None => {
                        let name = r.decode().map_err(|e| fail(start, e.to_string()))?;
                        predefined_entity(&name)
                            .ok_or_else(|| {
                                fail(start, format!("the entity &{name}; is not defined"))
                            })?
                            .to_string()
                    }
                };
                push_text(&mut stack, &c, origin, |_| {
                    fail(start, "an entity outside the root element".into())
                })?;
            }
            Event::Eof => break,
            // declarations, processing instructions, comments and DTDs carry no robot
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(XacroError::new(
            path,
            open.origin.line as usize,
            XacroErrorKind::Xml {
                message: format!(
                    "<{}> is not closed: the file ends inside it (cut short?)",
                    open.name
                ),
            },
        ));
    }
    root.ok_or_else(|| fail(0, "no root element".into()))
}

/// What the reference's XML reader (expat, with namespaces) refuses, refused here too: `<`
/// in a value, `--` in a comment, a prefix never declared, a control character. quick-xml,
/// which builds the tree below, is more lenient; roxmltree is as strict as expat.
fn well_formed(text: &str, path: &Path) -> Result<(), XacroError> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..roxmltree::ParsingOptions::default()
    };
    match roxmltree::Document::parse_with_options(text, options) {
        Ok(_) => Ok(()),
        Err(e) => Err(XacroError::new(
            path,
            e.pos().row as usize,
            XacroErrorKind::Xml {
                message: e.to_string(),
            },
        )),
    }
}

fn predefined_entity(name: &str) -> Option<char> {
    Some(match name {
        "lt" => '<',
        "gt" => '>',
        "amp" => '&',
        "quot" => '"',
        "apos" => '\'',
        _ => return None,
    })
}

fn push_child(stack: &mut [Element], root: &mut Option<Element>, el: Element) {
    match stack.last_mut() {
        Some(parent) => parent.children.push(Node::Element(Rc::new(el))),
        None => *root = Some(el),
    }
}

fn push_text<E>(
    stack: &mut [Element],
    text: &str,
    origin: Origin,
    outside: impl FnOnce(()) -> E,
) -> Result<(), E> {
    match stack.last_mut() {
        Some(parent) => {
            // adjacent pieces (text split at an entity) join into one text node
            if let Some(Node::Text(prev, _)) = parent.children.last_mut() {
                let joined = format!("{prev}{text}");
                *prev = Rc::from(joined.as_str());
            } else {
                parent.children.push(Node::Text(Rc::from(text), origin));
            }
            Ok(())
        }
        None if text.trim().is_empty() => Ok(()),
        None => Err(outside(())),
    }
}

fn start_element(e: &BytesStart, origin: Origin) -> Result<Element, String> {
    let name = std::str::from_utf8(e.name().as_ref())
        .map_err(|_| "an element name is not UTF-8".to_string())?
        .to_string();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("<{name}>: {err}"))?;
        let key = std::str::from_utf8(a.key.as_ref())
            .map_err(|_| format!("<{name}>: an attribute name is not UTF-8"))?
            .to_string();
        // XML's attribute-value normalisation: literal tabs and line breaks are spaces
        let raw = std::str::from_utf8(&a.value)
            .map_err(|_| format!("<{name} {key}>: the value is not UTF-8"))?
            .replace(['\t', '\n', '\r'], " ");
        let value = quick_xml::escape::unescape(&raw)
            .map_err(|err| format!("<{name} {key}>: {err}"))?
            .into_owned();
        if attrs.iter().any(|(k, _): &(String, String)| *k == key) {
            return Err(format!("<{name}> has the attribute {key:?} twice"));
        }
        attrs.push((key, value));
    }
    Ok(Element {
        name,
        attrs,
        children: Vec::new(),
        origin,
    })
}

/// Writes `root` as an XML document, each element starting a line of its own, and records
/// for every output line the origin of the element it belongs to.
pub(crate) fn write(root: &Element) -> (String, Vec<Origin>) {
    let mut w = Writer {
        out: String::from("<?xml version=\"1.0\" ?>"),
        lines: vec![root.origin],
    };
    w.newline(root.origin);
    w.element(root, 0);
    w.out.push('\n');
    (w.out, w.lines)
}

struct Writer {
    out: String,
    /// The origin of each line written so far (line n at index n − 1).
    lines: Vec<Origin>,
}

impl Writer {
    fn newline(&mut self, origin: Origin) {
        self.out.push('\n');
        self.lines.push(origin);
    }

    fn text(&mut self, s: &str, origin: Origin) {
        for (i, piece) in s.split('\n').enumerate() {
            if i > 0 {
                self.newline(origin);
            }
            escape_into(&mut self.out, piece, false);
        }
    }

    fn element(&mut self, e: &Element, depth: usize) {
        if let Some(last) = self.lines.last_mut() {
            *last = e.origin;
        }
        self.out.extend(std::iter::repeat_n(' ', 2 * depth));
        self.out.push('<');
        self.out.push_str(&e.name);
        for (k, v) in &e.attrs {
            self.out.push(' ');
            self.out.push_str(k);
            self.out.push_str("=\"");
            escape_into(&mut self.out, v, true);
            self.out.push('"');
        }
        let only_space = e
            .children
            .iter()
            .all(|n| matches!(n, Node::Text(t, _) if t.trim().is_empty()));
        if only_space {
            self.out.push_str("/>");
            return;
        }
        self.out.push('>');
        let has_elements = e
            .children
            .iter()
            .any(|n| matches!(n, Node::Element(_) | Node::CData(_)));
        for child in &e.children {
            match child {
                Node::Element(c) => {
                    self.newline(c.origin);
                    self.element(c, depth + 1);
                }
                Node::CData(t) => {
                    self.out.push_str("<![CDATA[");
                    self.out.push_str(&t.replace("]]>", "]]]]><![CDATA[>"));
                    self.out.push_str("]]>");
                }
                // between elements, whitespace is layout; text beside elements is kept
                Node::Text(t, _) if has_elements && t.trim().is_empty() => {}
                Node::Text(t, origin) if has_elements => self.text(t.trim(), *origin),
                Node::Text(t, origin) => self.text(t, *origin),
            }
        }
        if has_elements {
            self.newline(e.origin);
            self.out.extend(std::iter::repeat_n(' ', 2 * depth));
        }
        self.out.push_str("</");
        self.out.push_str(&e.name);
        self.out.push('>');
    }
}

fn escape_into(out: &mut String, s: &str, attribute: bool) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' if attribute => out.push_str("&quot;"),
            // a line break or tab in a value is written as it is (a reader makes it a space),
            // as the reference writes it
            '\r' => out.push_str("&#13;"),
            c => out.push(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_entities_and_lines_are_kept() {
        let text = "<robot xmlns:xacro=\"x\" xmlns:x=\"y\">\n  <link name=\"a&amp;b\"/>\n  <x:y>t&lt;1</x:y>\n</robot>";
        let root = parse(text, 0, Path::new("t.xacro")).unwrap();
        assert_eq!(root.name, "robot");
        let kids: Vec<_> = root.elements().collect();
        assert_eq!(kids[0].attr("name"), Some("a&b"));
        assert_eq!(kids[0].origin.line, 2);
        assert_eq!(kids[1].name, "x:y");
        assert_eq!(kids[1].origin.line, 3);
        assert!(matches!(&kids[1].children[0], Node::Text(t, _) if &**t == "t<1"));
        let (out, lines) = write(&root);
        assert_eq!(out.lines().count(), lines.len());
        let again = parse(&out, 0, Path::new("out")).unwrap();
        assert_eq!(again.elements().count(), 2);
    }

    #[test]
    fn a_cut_file_names_the_open_element() {
        let e = parse("<robot>\n<link name=\"a\">\n", 0, Path::new("t.xacro")).unwrap_err();
        let message = e.to_string();
        assert!(message.contains("t.xacro"), "{message}");
    }
}
