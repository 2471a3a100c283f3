//! Scene errors: every one names the file (or other origin), and the field path or, for JSON
//! syntax, the line and column.

/// An error reading, parsing or validating a scene.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read. (The reason is in the message and not a source, so that
    /// a chain of errors printed with `{:#}` says it once.)
    #[error("{origin}: cannot read the scene file: {io}")]
    Read {
        /// The file.
        origin: String,
        /// The I/O error.
        io: std::io::Error,
    },
    /// Malformed JSON, an unknown key or a value of the wrong type.
    #[error("{origin}:{line}:{column}: {location}{message}")]
    Json {
        /// The file.
        origin: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// `field 'a.b[0]': ` or empty when the error is not inside a field.
        location: String,
        /// What is wrong.
        message: String,
    },
    /// An obstacle mesh that cannot be read or is not closed.
    #[error("{file}: obstacles[{index}]: {message}")]
    Mesh {
        /// The mesh file (or built-in name).
        file: String,
        /// Which obstacle.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// A scene whose particles the core refuses (e.g. a domain too large for the neighbour
    /// grid).
    #[error("{origin}: {reason}")]
    Setup {
        /// The file.
        origin: String,
        /// The core's reason (in the message, not a source, as for `Read`).
        reason: pf_core::SetupError,
    },
    /// A value that parses but makes no valid scene.
    #[error("{origin}: field '{field}': {message}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field path, e.g. `fluid_blocks[0].max`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

impl SceneError {
    /// Wraps a serde error found at the field `path` (empty or `.` for none).
    pub(crate) fn from_json(origin: &str, path: &str, inner: serde_json::Error) -> Self {
        let location = if path.is_empty() || path == "." || path == "?" {
            String::new()
        } else {
            format!("field '{path}': ")
        };
        // serde_json appends " at line L column C"; we report those separately.
        let text = inner.to_string();
        let message = text
            .rsplit_once(" at line ")
            .map(|(m, _)| m.to_string())
            .unwrap_or(text);
        SceneError::Json {
            origin: origin.to_string(),
            line: inner.line(),
            column: inner.column(),
            location,
            message,
        }
    }

    /// The field path of the error, if it has one.
    pub fn field(&self) -> Option<&str> {
        match self {
            SceneError::Invalid { field, .. } => Some(field),
            SceneError::Json { location, .. } if !location.is_empty() => location
                .strip_prefix("field '")
                .and_then(|s| s.strip_suffix("': ")),
            _ => None,
        }
    }
}
