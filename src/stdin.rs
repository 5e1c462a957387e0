//! Input `-`: standard input, kept in a temporary file of its own kind so that every
//! command reads it as it reads a file, and shown as `<stdin>` wherever that file's name would
//! appear (messages, the document's `source`).

use crate::Failure;
use crate::args::InputKindArg;
use anyhow::anyhow;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The largest standard input read: beyond any robot description or traces file a pipe
/// would carry (a file that large is better named).
const MAX_STDIN_BYTES: u64 = 1 << 30;

/// What messages show for standard input.
pub const SHOWN: &str = "<stdin>";

/// The temporary file standard input went to, once staged.
static STAGED: OnceLock<String> = OnceLock::new();

/// Standard input, staged: the temporary folder lives as long as this.
pub struct Staged {
    // dropped first: the folder is let go of, then removed
    _held: crate::interrupt::Held,
    _dir: tempfile::TempDir,
    pub path: PathBuf,
}

/// If `input` is `-`, standard input in a temporary file named for its kind (`kind`, else
/// from how it starts); `None` for any other input.
pub fn stage(input: &Path, kind: Option<InputKindArg>) -> Result<Option<Staged>, Failure> {
    if input != Path::new("-") {
        return Ok(None);
    }
    let mut bytes = Vec::new();
    std::io::stdin()
        .take(MAX_STDIN_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Failure::input(anyhow!("{SHOWN}: cannot read standard input: {e}")))?;
    if bytes.len() as u64 > MAX_STDIN_BYTES {
        return Err(Failure::input(anyhow!(
            "{SHOWN}: more than {MAX_STDIN_BYTES} bytes on standard input: give the file's name instead"
        )));
    }
    let kind = match kind.or_else(|| sniff(&bytes)) {
        Some(k) => k,
        None => {
            return Err(Failure::usage(anyhow!(
                "{SHOWN}: cannot tell what kind of input this is from how it starts: say it with --input-kind"
            )));
        }
    };
    let dir = tempfile::tempdir()
        .map_err(|e| Failure::from(anyhow!("no temporary folder for standard input: {e}")))?;
    let held = crate::interrupt::hold(dir.path());
    let path = dir.path().join(format!("stdin.{}", kind.extension()));
    std::fs::write(&path, &bytes)
        .map_err(|e| Failure::from(anyhow!("cannot keep standard input: {e}")))?;
    let _ = STAGED.set(path.display().to_string());
    Ok(Some(Staged {
        _held: held,
        _dir: dir,
        path,
    }))
}

/// The kind of input from its first bytes.
fn sniff(bytes: &[u8]) -> Option<InputKindArg> {
    if bytes.starts_with(b"glTF") {
        return Some(InputKindArg::Glb);
    }
    let text = std::str::from_utf8(bytes).ok()?;
    let t = text.trim_start_matches('\u{feff}').trim_start();
    if t.starts_with('<') {
        return Some(if t.contains("<mujoco") {
            InputKindArg::Mjcf
        } else if dhx_xacro::is_xacro(Path::new("stdin.urdf"), t) {
            InputKindArg::Xacro
        } else {
            InputKindArg::Urdf
        });
    }
    if t.starts_with('{') {
        return Some(if t.contains("\"asset\"") {
            InputKindArg::Gltf
        } else {
            InputKindArg::Axes
        });
    }
    let header = t
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))?;
    header
        .to_ascii_lowercase()
        .contains("joint")
        .then_some(InputKindArg::Traces)
}

/// `text` with the staged file's name shown as `<stdin>`.
pub fn shown(text: &str) -> std::borrow::Cow<'_, str> {
    match STAGED.get() {
        Some(p) if text.contains(p.as_str()) => text.replace(p.as_str(), SHOWN).into(),
        _ => text.into(),
    }
}
