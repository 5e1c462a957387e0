//! ROS xacro, expanded in process: a `.xacro` robot description becomes URDF text without a
//! ROS or Python install, with the reference implementation's (the `xacro` package, 2.x)
//! semantics — in-order processing, lazy properties, dynamic macro scopes, Python
//! expressions with Python's numbers — and every output line traced to the xacro line it came
//! from, so that a URDF error in the expansion names the line a person wrote.
//!
//! Reads stay inside the model's folder and the package folders ([`Disk`]); a construct dhx
//! does not expand is an error naming the file, the line and the construct, never a partial
//! robot.
//!
//! ```
//! use dhx_xacro::{NoFiles, expand_with};
//! use std::path::Path;
//!
//! let text = r#"<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
//!   <xacro:property name="l" value="0.5"/>
//!   <xacro:macro name="link" params="n">
//!     <link name="link${n}"/>
//!   </xacro:macro>
//!   <xacro:link n="${1}"/>
//!   <joint name="j" type="revolute"><origin xyz="0 0 ${l*2}"/></joint>
//! </robot>"#;
//! let out = expand_with(text, Path::new("arm.urdf.xacro"), &[], &NoFiles).unwrap();
//! assert!(out.text.contains(r#"<link name="link1"/>"#));
//! assert!(out.text.contains(r#"xyz="0 0 1.0""#));
//! // the joint's line in the output came from line 7 of the xacro file
//! let line = out.text.lines().position(|l| l.contains("<joint")).unwrap() + 1;
//! assert_eq!(out.source_of(line), Some((Path::new("arm.urdf.xacro"), 7)));
//! ```

mod builtins;
mod error;
mod expand;
mod expr;
mod files;
mod ops;
mod scope;
mod value;
mod xml;
mod yaml;

pub use error::{XacroError, XacroErrorKind};
pub use files::{Disk, Files, MAX_FILE_BYTES, NoFiles};
pub use xml::Origin;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A xacro file expanded to URDF text.
#[derive(Debug, Clone)]
pub struct Expanded {
    /// The URDF document.
    pub text: String,
    /// The files read: the top file first, then each include in the order read.
    pub files: Vec<PathBuf>,
    /// Where each line of `text` came from (line n at index n − 1).
    pub lines: Vec<Origin>,
    /// What the reference would warn about (`xacro.warning(…)`, an include matching nothing).
    pub warnings: Vec<String>,
}

impl Expanded {
    /// The xacro file and line that line `line` (1-based) of [`Expanded::text`] came from.
    #[must_use]
    pub fn source_of(&self, line: usize) -> Option<(&Path, usize)> {
        let o = self.lines.get(line.checked_sub(1)?)?;
        Some((self.files.get(o.file as usize)?.as_path(), o.line as usize))
    }
}

/// Whether a robot description needs expanding: a `.xacro` name, or xacro elements or
/// `${…}`/`$(…)` in the text.
#[must_use]
pub fn is_xacro(path: &Path, text: &str) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"))
        || text.contains("<xacro:")
        || text.contains("xmlns:xacro")
        || text.contains("${")
        || text.contains("$(")
}

/// Whether a xacro file is a robot rather than a file of macros for others to include: its
/// root `<robot>` has a `name` (macro files, by ROS habit, leave it out). A batch takes the
/// robots among a description package's `.xacro` files by this.
///
/// ```
/// assert!(dhx_xacro::names_a_robot(r#"<?xml version="1.0"?><robot name="ur5" xmlns:xacro="x"/>"#));
/// assert!(!dhx_xacro::names_a_robot(r#"<robot xmlns:xacro="x"><xacro:macro name="arm"/></robot>"#));
/// ```
#[must_use]
pub fn names_a_robot(text: &str) -> bool {
    let mut rest = text;
    // past the declaration, comments and processing instructions to the root's start tag
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if let Some(body) = rest.strip_prefix("<!--") {
            rest = body.find("-->").map_or("", |e| &body[e + 3..]);
        } else if rest.starts_with("<?") || rest.starts_with("<!") {
            rest = rest.find('>').map_or("", |e| &rest[e + 1..]);
        } else {
            let tag = &rest[..rest.find('>').unwrap_or(rest.len())];
            return tag.starts_with("<robot")
                && tag
                    .split_whitespace()
                    .any(|a| a.starts_with("name=") || a.starts_with("name ="));
        }
    }
    false
}

/// Reads `NAME:=VALUE` (xacro's command-line form; `NAME=VALUE` is taken too).
///
/// # Errors
/// A message when there is no `:=` or `=`, or no name.
pub fn parse_arg(s: &str) -> Result<(String, String), String> {
    let (name, value) = s
        .split_once(":=")
        .or_else(|| s.split_once('='))
        .ok_or_else(|| format!("{s:?} is not NAME:=VALUE"))?;
    if name.trim().is_empty() {
        return Err(format!("{s:?} has no argument name before :="));
    }
    // as the `xacro` command reads its NAME:=VALUE arguments: both sides stripped
    Ok((name.trim().to_string(), value.trim().to_string()))
}

/// Expands `text`, the xacro file at `path`, reading includes from the disk confined to its
/// model folder and `package_path` (see [`Disk`]). `args` are the `--xacro-arg` values; they
/// take precedence over `<xacro:arg>` defaults.
///
/// # Errors
/// [`XacroError`] naming the file, line and construct.
pub fn expand(
    text: &str,
    path: &Path,
    args: &[(String, String)],
    package_path: &[PathBuf],
) -> Result<Expanded, XacroError> {
    let disk = Disk::new(path, package_path);
    expand_with(text, path, args, &disk)
}

/// [`expand`] with the files read through `files`.
///
/// # Errors
/// [`XacroError`] naming the file, line and construct.
pub fn expand_with(
    text: &str,
    path: &Path,
    args: &[(String, String)],
    files: &dyn Files,
) -> Result<Expanded, XacroError> {
    // the expansion recurses once per nested element and macro call: on a thread of its own
    // with a stack that holds every bound (`MAX_NESTING`, `xml::MAX_DEPTH`) in a debug build,
    // whatever stack the caller's thread has (rayon's and Python's are 2 MiB)
    std::thread::scope(|scope| {
        std::thread::Builder::new()
            .name("dhx-xacro".into())
            .stack_size(STACK_BYTES)
            .spawn_scoped(scope, || expand_here(text, path, args, files))
            .map_err(|e| {
                XacroError::new(
                    path,
                    1,
                    XacroErrorKind::Limit {
                        message: format!("no thread for the expansion: {e}"),
                    },
                )
            })?
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
    })
}

/// The expansion thread's stack: address space reserved, touched only as deep as a file
/// nests.
const STACK_BYTES: usize = 256 << 20;

fn expand_here(
    text: &str,
    path: &Path,
    args: &[(String, String)],
    files: &dyn Files,
) -> Result<Expanded, XacroError> {
    let root = xml::parse(text, 0, path)?;
    let args: HashMap<String, String> = args.iter().cloned().collect();
    let mut ex = expand::Expander::new(path.to_path_buf(), args, files);
    let out = ex.document(&root)?;
    let (text, lines) = xml::write(&out);
    Ok(Expanded {
        text,
        files: ex.files,
        lines,
        warnings: ex.warnings,
    })
}
