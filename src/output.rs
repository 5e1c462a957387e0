//! Writing results: standard output (a closed pipe is not an error) or a file, atomically.

use anyhow::{Context, anyhow};
use std::io::Write;
use std::path::Path;

/// Writes `text` to `path` through a temporary file in the same folder, renamed into place,
/// so a failure never leaves a half-written file.
pub fn write_atomic(path: &Path, text: &str) -> anyhow::Result<()> {
    write_atomic_bytes(path, crate::stdin::shown(text).as_bytes())
}

/// [`write_atomic`] for binary contents (GLB files). Only a regular file is replaced: a
/// device, FIFO, folder or symbolic link at `path`, a read-only file, or one with other hard
/// links is refused (renaming over them would replace the device node, break the link or
/// override the permission), naming what it is.
pub fn write_atomic_bytes(path: &Path, text: &[u8]) -> anyhow::Result<()> {
    if let Some(what) = dhx_pipeline::unreplaceable(path) {
        return Err(anyhow!(
            "cannot write {}: it is {what}, which dhx does not replace; write to a new file",
            path.display()
        ));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().context("the output path names no file")?;
    let tmp = dir.join(format!(
        ".{}.dhx-tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let _held = crate::interrupt::hold(&tmp);
    let result = std::fs::write(&tmp, text).and_then(|()| {
        pause_for_the_interruption_test();
        std::fs::rename(&tmp, path)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(|e| anyhow!("cannot write {}: {e}", path.display()))
}

/// The one way to interrupt a write between the temporary and the rename from outside, for
/// the interruption test: `DHX_TEST_PAUSE_BEFORE_RENAME=MS` sleeps that long there.
fn pause_for_the_interruption_test() {
    if let Some(ms) = std::env::var_os("DHX_TEST_PAUSE_BEFORE_RENAME")
        .and_then(|v| v.to_str().and_then(|s| s.parse::<u64>().ok()))
    {
        std::thread::sleep(std::time::Duration::from_millis(ms));
    }
}

/// Writes `text` to `path`, or to standard output when `path` is `-` (the Unix habit).
pub fn write_or_print(path: &Path, text: &str) -> anyhow::Result<()> {
    if path == Path::new("-") {
        print(text)
    } else {
        write_atomic(path, text)
    }
}

/// Prints to standard output (standard input's staged file shown as `<stdin>`).
pub fn print(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(crate::stdin::shown(text).as_bytes())?;
    out.flush()?;
    Ok(())
}

static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// `--quiet`: warnings are not printed (errors are).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, std::sync::atomic::Ordering::Relaxed);
}

/// Sets when messages are coloured (`--color`; `auto` also honours NO_COLOR).
pub fn set_color(choice: crate::args::ColorArg) {
    let c = match choice {
        crate::args::ColorArg::Auto => anstream::ColorChoice::Auto,
        crate::args::ColorArg::Always => anstream::ColorChoice::Always,
        crate::args::ColorArg::Never => anstream::ColorChoice::Never,
    };
    c.write_global();
}

/// The style of a message's or verdict's word: plain where standard error is not coloured
/// (text that does not go through anstream, like the progress bar's lines, is not stripped).
pub fn style(color: anstyle::AnsiColor) -> anstyle::Style {
    use std::io::IsTerminal;
    let on = match anstream::ColorChoice::global() {
        anstream::ColorChoice::Always | anstream::ColorChoice::AlwaysAnsi => true,
        anstream::ColorChoice::Never => false,
        anstream::ColorChoice::Auto => {
            std::io::stderr().is_terminal()
                && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
        }
    };
    if on {
        anstyle::Style::new().bold().fg_color(Some(color.into()))
    } else {
        anstyle::Style::new()
    }
}

/// Prints a warning on standard error, unless `--quiet` (standard input shown as `<stdin>`).
pub fn warn(message: &str) {
    if !QUIET.load(std::sync::atomic::Ordering::Relaxed) {
        let s = style(anstyle::AnsiColor::Yellow);
        anstream::eprintln!("{s}dhx: warning:{s:#} {}", crate::stdin::shown(message));
    }
}

/// Prints an error on standard error.
pub fn error(message: &str) {
    let s = style(anstyle::AnsiColor::Red);
    anstream::eprintln!("{s}dhx: error:{s:#} {}", crate::stdin::shown(message));
}

/// Whether the error is a closed pipe (`dhx ... | head`), which is not worth reporting.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
