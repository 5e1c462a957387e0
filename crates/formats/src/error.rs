use thiserror::Error;

/// Why a document could not be read (or written).
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum FormatError {
    /// Not JSON, or not of the document's shape; serde's message says where.
    #[error("not a valid document (line {line}, column {column}): {message}")]
    Syntax {
        /// 1-based line of the problem.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// The `"dhx"` version is missing or not major version 1. Convert the file or use a dhx
    /// that reads that version.
    #[error("format version {found:?} is not supported (this dhx reads version \"1\")")]
    Version {
        /// What the file says.
        found: String,
    },
    /// One element has a wrong value.
    #[error("{element}: {why}")]
    Invalid {
        /// The JSON path of the element, e.g. `axes[2].direction`.
        element: String,
        /// What is wrong with it.
        why: String,
    },
    /// The table cannot be written in this format (e.g. Hayati rows as a toolbox DHRobot).
    #[error("{0}")]
    Unsupported(String),
    /// Writing CSV or YAML failed.
    #[error("could not write {format}: {message}")]
    Write {
        /// The output format.
        format: &'static str,
        /// The writer's message.
        message: String,
    },
}

impl FormatError {
    pub(crate) fn invalid(element: impl Into<String>, why: impl Into<String>) -> Self {
        FormatError::Invalid {
            element: element.into(),
            why: why.into(),
        }
    }

    pub(crate) fn from_json(e: serde_json::Error) -> Self {
        FormatError::Syntax {
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }
    }
}

/// Reads `text` as a `T`. A document that is not one is named by the JSON path of the element
/// at fault (`joints[1].relation: invalid type …`), found by a second, path-tracking read
/// only after the first has failed, so a good document pays nothing for it.
pub(crate) fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, FormatError> {
    serde_json::from_str(text).map_err(|e| {
        let mut de = serde_json::Deserializer::from_str(text);
        let path = match serde_path_to_error::deserialize::<_, T>(&mut de) {
            Err(at) => at.path().to_string(),
            Ok(_) => String::new(),
        };
        let mut err = FormatError::from_json(e);
        if let FormatError::Syntax { message, .. } = &mut err
            && !path.is_empty()
            && path != "."
        {
            *message = format!("{path}: {message}");
        }
        err
    })
}
