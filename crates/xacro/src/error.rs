//! Why a xacro file could not be expanded: always the file and line of the construct, and
//! the macro calls that led there.

use std::fmt;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// An expansion that stopped: `file:line: what`, then the chain of macro calls that led to
/// it (innermost first).
#[derive(Debug)]
pub struct XacroError {
    /// The xacro file holding the construct (an included file, where it is in one).
    pub file: PathBuf,
    /// Its 1-based line.
    pub line: usize,
    /// What is wrong.
    pub kind: XacroErrorKind,
    /// `macro "arm" called at robot.xacro:12`, innermost first.
    pub calls: Vec<String>,
}

impl XacroError {
    pub(crate) fn new(file: &Path, line: usize, kind: XacroErrorKind) -> Self {
        Self {
            file: file.to_path_buf(),
            line,
            kind,
            calls: Vec::new(),
        }
    }
}

impl fmt::Display for XacroError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.file.display(), self.line, self.kind)?;
        for call in &self.calls {
            write!(f, "\n  in {call}")?;
        }
        Ok(())
    }
}

impl std::error::Error for XacroError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            XacroErrorKind::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// What stopped an expansion. Each names the construct as written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum XacroErrorKind {
    /// A file could not be read (missing, not a regular file, not UTF-8, outside the model).
    #[error("cannot read {path}: {source}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The text is not well-formed XML.
    #[error("not well-formed XML: {message}")]
    Xml {
        /// The parser's message.
        message: String,
    },
    /// A `${…}` expression failed: undefined name, bad syntax, wrong types.
    #[error("in `${{{expression}}}`: {message}")]
    Expression {
        /// The expression, without `${` and `}`.
        expression: String,
        /// Why (`name 'width' is not defined`).
        message: String,
    },
    /// A `$(…)` substitution failed: unknown command, undefined argument.
    #[error("in `$({text})`: {message}")]
    Substitution {
        /// The substitution, without `$(` and `)`.
        text: String,
        /// Why.
        message: String,
    },
    /// A macro call that cannot be expanded: unknown macro, missing or unknown parameters,
    /// blocks missing or left over, recursion without end.
    #[error("macro call <xacro:{name}>: {message}")]
    Macro {
        /// The macro's name as called.
        name: String,
        /// Why.
        message: String,
    },
    /// `$(find pkg)` found no package folder.
    #[error("package {package:?} not found: {searched}")]
    Package {
        /// The package.
        package: String,
        /// Where dhx looked, and how to point it there (`--package-path`).
        searched: String,
    },
    /// An include that cannot be followed: a missing file, an include cycle.
    #[error("<xacro:include filename={filename:?}>: {message}")]
    Include {
        /// The filename as evaluated.
        filename: String,
        /// Why.
        message: String,
    },
    /// A xacro element used wrongly: a missing attribute, a condition that is not a
    /// boolean, a block that is not defined, an element dhx's xacro does not know.
    #[error("<{element}>: {message}")]
    Directive {
        /// The element (`xacro:if`).
        element: String,
        /// Why.
        message: String,
    },
    /// The expansion grew past a bound no robot description reaches (elements, nesting,
    /// macro depth): a runaway macro or a hostile file.
    #[error("{message}")]
    Limit {
        /// Which bound, and its value.
        message: String,
    },
}
