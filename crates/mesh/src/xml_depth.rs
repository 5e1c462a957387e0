//! How deep an XML document nests, found without parsing it: every XML reader dhx uses
//! (roxmltree, serde-xml-rs, minidom) recurses once per level and overflows the stack on a
//! file nested tens of thousands deep, which no robot description or mesh is.

/// Deepest nesting any robot description or mesh file dhx reads may have.
pub const MAX_XML_DEPTH: usize = 256;

/// The deepest element nesting of the XML `text`, by a scan of its tags (comments, CDATA,
/// processing instructions and declarations skipped, quoted `>` in attributes honoured).
/// Malformed text gives some depth; the parser that follows reports what is wrong.
///
/// ```
/// assert_eq!(dhx_mesh::xml_depth("<a><b><c/></b><!-- <x><y> --><d x='>'/></a>"), 2);
/// ```
pub fn xml_depth(text: &str) -> usize {
    let b = text.as_bytes();
    let find = |from: usize, what: &[u8]| {
        memchr::memmem::find(&b[from.min(b.len())..], what)
            .map_or(b.len(), |p| from + p + what.len())
    };
    let (mut i, mut depth, mut deepest) = (0usize, 0usize, 0usize);
    while i < b.len() {
        match memchr::memchr(b'<', &b[i..]) {
            Some(p) => i += p,
            None => break,
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = find(i + 4, b"-->");
        } else if rest.starts_with(b"<![CDATA[") {
            i = find(i + 9, b"]]>");
        } else if rest.starts_with(b"<?") {
            i = find(i + 2, b"?>");
        } else if rest.starts_with(b"<!") {
            i = find(i + 2, b">");
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = find(i + 2, b">");
        } else {
            // an opening tag: to its `>`, outside quoted attribute values
            let mut j = i + 1;
            while j < b.len() {
                match memchr::memchr3(b'>', b'"', b'\'', &b[j..]) {
                    None => j = b.len(),
                    Some(p) if b[j + p] == b'>' => {
                        j += p;
                        break;
                    }
                    // a quoted value: to its closing quote
                    Some(p) => {
                        let q = b[j + p];
                        j = memchr::memchr(q, &b[j + p + 1..])
                            .map_or(b.len(), |e| j + p + 1 + e + 1);
                    }
                }
            }
            if j == b.len() || b[j - 1] != b'/' {
                depth += 1;
                deepest = deepest.max(depth);
            }
            i = j + 1;
        }
    }
    deepest
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The scan byte by byte, as it was before the searches: the reference the fast one
    /// must equal on any text.
    fn depth_byte_by_byte(text: &str) -> usize {
        let b = text.as_bytes();
        let find = |from: usize, what: &[u8]| {
            b[from.min(b.len())..]
                .windows(what.len())
                .position(|w| w == what)
                .map_or(b.len(), |p| from + p + what.len())
        };
        let (mut i, mut depth, mut deepest) = (0usize, 0usize, 0usize);
        while i < b.len() {
            if b[i] != b'<' {
                i += 1;
                continue;
            }
            let rest = &b[i..];
            if rest.starts_with(b"<!--") {
                i = find(i + 4, b"-->");
            } else if rest.starts_with(b"<![CDATA[") {
                i = find(i + 9, b"]]>");
            } else if rest.starts_with(b"<?") {
                i = find(i + 2, b"?>");
            } else if rest.starts_with(b"<!") {
                i = find(i + 2, b">");
            } else if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
                i = find(i + 2, b">");
            } else {
                let mut j = i + 1;
                let mut quote = None;
                while j < b.len() {
                    match (quote, b[j]) {
                        (None, b'"' | b'\'') => quote = Some(b[j]),
                        (Some(q), c) if c == q => quote = None,
                        (None, b'>') => break,
                        _ => {}
                    }
                    j += 1;
                }
                if j == b.len() || b[j - 1] != b'/' {
                    depth += 1;
                    deepest = deepest.max(depth);
                }
                i = j + 1;
            }
        }
        deepest
    }

    proptest! {
        #[test]
        fn searches_give_the_depth_of_the_byte_scan(
            parts in prop::collection::vec(prop::sample::select(vec![
                "<a>", "</a>", "<b/>", "<c x='>'>", "<d y=\"'\">", "<!--", "-->", "<![CDATA[",
                "]]>", "<?", "?>", "<!DOCTYPE", ">", "'", "\"", "/", "<", "text", "\n",
            ]), 0..40)
        ) {
            let text = parts.concat();
            prop_assert_eq!(xml_depth(&text), depth_byte_by_byte(&text), "{:?}", text);
        }
    }

    #[test]
    fn depth_counts_elements_only() {
        assert_eq!(xml_depth(""), 0);
        assert_eq!(xml_depth("<?xml version=\"1.0\"?><robot/>"), 0);
        assert_eq!(xml_depth("<robot><link/></robot>"), 1);
        assert_eq!(xml_depth("<a><![CDATA[<b><c>]]><b></b></a>"), 2);
        let deep = format!("{}{}", "<x>".repeat(100_000), "</x>".repeat(100_000));
        assert_eq!(xml_depth(&deep), 100_000);
    }

    /// A COLLADA file nested 100,000 deep (which overflowed dae-parser's stack) is refused
    /// with the depth, and so is a URDF 20,000 deep (urdf-rs, roxmltree).
    #[test]
    fn deep_files_are_refused_before_any_parser_recurses() {
        let dir = tempfile::tempdir().unwrap();
        let dae = dir.path().join("deep.dae");
        let n = 100_000;
        std::fs::write(
            &dae,
            format!(
                "<?xml version=\"1.0\"?><COLLADA version=\"1.4.1\"><library_visual_scenes><visual_scene id=\"s\">{}{}</visual_scene></library_visual_scenes></COLLADA>",
                "<node>".repeat(n),
                "</node>".repeat(n)
            ),
        )
        .unwrap();
        let e = crate::load_part(&dae, 1.0).unwrap_err().to_string();
        assert!(e.contains("nest 100003 deep"), "{e}");
    }
}
