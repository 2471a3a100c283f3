//! What can go wrong with the files of `output/`: each error names its file (docs/design.md §6).

use std::path::PathBuf;

/// A result file or directory that cannot be written or read back.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// A file system operation failed: `action` says which (`cannot write`, ...).
    #[error("{}: {action}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done, as the message says it.
        action: &'static str,
        /// Why.
        source: std::io::Error,
    },
    /// An input file cannot be copied into an experiment directory.
    #[error("cannot copy the input {} to {}", from.display(), to.display())]
    Copy {
        /// The input.
        from: PathBuf,
        /// Its copy.
        to: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A CSV file cannot be created, written or read: `action` says which.
    #[error("{}: {action}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What was being done (`cannot write`, `row 3`, ...).
        action: String,
        /// Why.
        source: csv::Error,
    },
    /// A value of a CSV file is not a number.
    #[error("{}: row {row}: not a number", path.display())]
    Number {
        /// The file.
        path: PathBuf,
        /// 1-based data row.
        row: usize,
        /// Why.
        source: std::num::ParseFloatError,
    },
    /// A report cannot be serialised to JSON.
    #[error("{}: cannot serialise the report", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// Why.
        source: serde_json::Error,
    },
    /// A file or path is not what it must be: `why` says how.
    #[error("{}: {why}", path.display())]
    Invalid {
        /// The file or directory.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
}

impl FileError {
    /// An I/O failure on `path` while doing `action`.
    pub(crate) fn io(
        path: &std::path::Path,
        action: &'static str,
    ) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.to_path_buf();
        move |source| Self::Io {
            path,
            action,
            source,
        }
    }

    /// A CSV failure on `path` while doing `action`.
    pub(crate) fn csv(
        path: &std::path::Path,
        action: impl Into<String>,
    ) -> impl FnOnce(csv::Error) -> Self {
        let (path, action) = (path.to_path_buf(), action.into());
        move |source| Self::Csv {
            path,
            action,
            source,
        }
    }

    /// `path` is not what it must be.
    pub(crate) fn invalid(path: &std::path::Path, why: impl Into<String>) -> Self {
        Self::Invalid {
            path: path.to_path_buf(),
            why: why.into(),
        }
    }
}
