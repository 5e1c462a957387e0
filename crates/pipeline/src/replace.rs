//! What a write may replace. Every output (`-o`, reports, expected tables) is written to a
//! temporary beside its path and renamed over it, and a rename replaces whatever name is
//! there: a symbolic link would be replaced rather than written through, a device node or
//! FIFO removed, another hard link's file left behind unchanged, a read-only file overridden.
//! So only a plain regular file, or nothing, is replaced.

use std::path::Path;

/// What is at `path` that a write must not replace, in words for an error ("a symbolic
/// link"), or `None` when nothing is there or it is a plain, writable regular file.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let file = dir.path().join("table.json");
/// assert_eq!(dhx_pipeline::unreplaceable(&file), None);
/// std::fs::write(&file, "{}").unwrap();
/// assert_eq!(dhx_pipeline::unreplaceable(&file), None);
/// assert_eq!(dhx_pipeline::unreplaceable(dir.path()), Some("a folder"));
/// ```
pub fn unreplaceable(path: &Path) -> Option<&'static str> {
    let meta = std::fs::symlink_metadata(path).ok()?;
    if meta.file_type().is_symlink() {
        Some("a symbolic link")
    } else if meta.is_dir() {
        Some("a folder")
    } else if !meta.is_file() {
        Some("not a regular file (a device, FIFO or socket)")
    } else if meta.permissions().readonly() {
        Some("read-only")
    } else if hard_links(&meta) > 1 {
        Some("a file with other hard links")
    } else {
        None
    }
}

/// How many names the file has (1 where the platform does not say).
fn hard_links(meta: &std::fs::Metadata) -> u64 {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        meta.nlink()
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        1
    }
}
