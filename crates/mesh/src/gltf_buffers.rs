//! The bytes of a glTF file's buffers: the GLB binary chunk, `data:` URIs and files beside
//! the model. Written here rather than taken from the `gltf` crate's `import` feature, which
//! also decodes every image (the whole `image` stack, a sixth of dhx's build) that dhx never
//! looks at, and which opens any path a URI names.

use base64::Engine;
use std::path::{Component, Path, PathBuf};

/// Decodes a base64 `data:` URI into its MIME type and bytes; `None` if `uri` is not one.
///
/// ```
/// let (mime, bytes) = dhx_mesh::decode_data_uri("data:application/octet-stream;base64,AAEC").unwrap();
/// assert_eq!((mime.as_str(), bytes), ("application/octet-stream", vec![0, 1, 2]));
/// assert!(dhx_mesh::decode_data_uri("mesh.bin").is_none());
/// ```
pub fn decode_data_uri(uri: &str) -> Option<(String, Vec<u8>)> {
    let rest = uri.strip_prefix("data:")?;
    let (head, data) = rest.split_once(',')?;
    let mime = head.strip_suffix(";base64")?;
    let bytes = base64::engine::general_purpose::STANDARD
        .decode(data)
        .ok()?;
    Some((mime.to_string(), bytes))
}

/// The file a relative URI names inside `dir`, percent-decoded. URIs with a scheme, absolute
/// paths and paths that climb out of `dir` are refused: a model file must not make dhx read
/// (and copy into its output) files elsewhere on the machine.
///
/// # Errors
/// The reason, for the caller to prefix with the element that holds the URI.
pub(crate) fn resolve_relative_uri(uri: &str, dir: &Path) -> Result<PathBuf, String> {
    let decoded = percent_encoding::percent_decode_str(uri)
        .decode_utf8()
        .map_err(|_| format!("the URI {uri:?} is not UTF-8 once percent-decoded"))?;
    if decoded.contains("://") || decoded.starts_with("file:") {
        return Err(format!(
            "the URI {uri:?} has a scheme: only data URIs and files beside the model are read"
        ));
    }
    relative_inside(Path::new(decoded.as_ref()), dir).ok_or_else(|| {
        format!(
            "the URI {uri:?} points outside the model's folder: only files beside the model are read"
        )
    })
}

/// `dir.join(rel)` when `rel` is relative and never climbs above `dir` (lexically).
pub(crate) fn relative_inside(rel: &Path, dir: &Path) -> Option<PathBuf> {
    let mut depth = 0usize;
    for c in rel.components() {
        match c {
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
            Component::ParentDir if depth > 0 => depth -= 1,
            _ => return None,
        }
    }
    Some(dir.join(rel))
}

/// Reads a regular file (never a device, FIFO or folder: those can block or never end).
fn read_regular(path: &Path) -> Result<Vec<u8>, String> {
    dhx_read::read_bytes(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The bytes of every buffer of `document`, in order: the GLB chunk (`blob`) for a buffer
/// without a URI, a decoded `data:` URI, or a file relative to `dir` (the model's folder).
/// Each is at least as long as the buffer's declared `byteLength` (the rest is cut off, as
/// glTF allows trailing padding).
///
/// # Errors
/// The reason, naming `buffers[i]`: a missing chunk, a URI that is not readable or points
/// outside `dir`, or fewer bytes than declared.
pub(crate) fn gltf_buffers(
    document: &gltf::Document,
    dir: &Path,
    blob: Option<&[u8]>,
) -> Result<Vec<Vec<u8>>, String> {
    document
        .buffers()
        .map(|b| {
            let i = b.index();
            let mut bytes = match b.source() {
                gltf::buffer::Source::Bin => blob
                    .ok_or_else(|| {
                        format!("buffers[{i}] has no URI, but the file has no binary chunk")
                    })?
                    .to_vec(),
                gltf::buffer::Source::Uri(uri) if uri.starts_with("data:") => {
                    decode_data_uri(uri)
                        .ok_or_else(|| format!("buffers[{i}]: a data URI that is not base64"))?
                        .1
                }
                gltf::buffer::Source::Uri(uri) => {
                    let path =
                        resolve_relative_uri(uri, dir).map_err(|e| format!("buffers[{i}]: {e}"))?;
                    read_regular(&path).map_err(|e| format!("buffers[{i}]: {e}"))?
                }
            };
            if bytes.len() < b.length() {
                return Err(format!(
                    "buffers[{i}] declares {} bytes but holds {}",
                    b.length(),
                    bytes.len()
                ));
            }
            bytes.truncate(b.length());
            Ok(bytes)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_uris_stay_inside_the_folder() {
        let dir = Path::new("/models/arm");
        assert_eq!(
            resolve_relative_uri("meshes/link%201.bin", dir).unwrap(),
            dir.join("meshes/link 1.bin")
        );
        assert_eq!(
            resolve_relative_uri("meshes/../a.bin", dir).unwrap(),
            dir.join("meshes/../a.bin")
        );
        for bad in [
            "../secret.bin",
            "/etc/passwd",
            "a/../../b",
            "file:///etc/passwd",
            "http://x/y",
        ] {
            assert!(resolve_relative_uri(bad, dir).is_err(), "{bad}");
        }
    }

    #[test]
    fn data_uris_decode_and_others_do_not() {
        assert_eq!(
            decode_data_uri("data:application/gltf-buffer;base64,AQID")
                .unwrap()
                .1,
            vec![1, 2, 3]
        );
        assert!(decode_data_uri("data:text/plain,hello").is_none());
    }
}
