//! Reading a report or summary back (docs/design.md §7): the file's `schema_version` is
//! checked first (0 when absent: files written before versions were recorded), then the
//! reader of that version parses it. Version 0 and version 1 share their readers: version 1
//! added fields with defaults, stores the embedded scene as plain JSON (version 0 files
//! embed scene keys that later scene readers reject) and spells non-finite numbers as
//! strings (version 0 wrote them as `null`, which [`super::real`] reads as NaN).

use std::path::Path;

use serde::Deserialize;
use serde::de::DeserializeOwned;

use super::SCHEMA_VERSION;

/// A report that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file cannot be read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The JSON does not parse into the report.
    #[error("{path}: line {line}, column {column}: {message} (at {field})")]
    Json {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The field path (e.g. `scenes[0].runs[2].tau`).
        field: String,
        /// What is wrong.
        message: String,
    },
    /// Written by a newer pfbench.
    #[error(
        "{path}: schema version {found} is newer than this pfbench reads (up to {SCHEMA_VERSION}); use a newer pfbench"
    )]
    Newer {
        /// The file.
        path: String,
        /// The version in the file.
        found: u32,
    },
}

#[derive(Deserialize)]
struct VersionOnly {
    #[serde(default)]
    schema_version: u32,
}

fn parse<T: DeserializeOwned>(path: &str, text: &str) -> Result<T, ReadError> {
    let de = &mut serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        ReadError::Json {
            path: path.to_string(),
            line: inner.line(),
            column: inner.column(),
            field,
            message: inner.to_string(),
        }
    })
}

/// Reads a report or summary of any version this pfbench knows from JSON text.
pub fn from_text<T: DeserializeOwned>(path: &str, text: &str) -> Result<T, ReadError> {
    let version: VersionOnly = parse(path, text)?;
    if version.schema_version > SCHEMA_VERSION {
        return Err(ReadError::Newer {
            path: path.to_string(),
            found: version.schema_version,
        });
    }
    parse(path, text)
}

/// Reads a report or summary file.
pub fn read<T: DeserializeOwned>(path: &Path) -> Result<T, ReadError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ReadError::Io {
        path: shown.clone(),
        source,
    })?;
    from_text(&shown, &text)
}
