//! What can go wrong drawing a report: each error names its file (docs/design.md §6).

use std::path::PathBuf;

use pf_schema::{FileError, ReadError};

/// A result of pf-report.
pub(crate) type Result<T, E = ReportError> = std::result::Result<T, E>;

/// A report, chart, page, frame or picture that cannot be drawn, written or read.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Plotters failed to draw (its error, as it prints it).
    #[error("drawing failed: {0}")]
    Draw(String),
    /// A drawing cannot be written out: `why` says how, with plotters' error.
    #[error("{}: {why}", path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// What failed and why.
        why: String,
    },
    /// A result file cannot be written or read.
    #[error(transparent)]
    File(#[from] FileError),
    /// A report cannot be read back.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A directory holds neither a report nor a README.md.
    #[error("{}: no {looked_for} or README.md (not a result directory)", path.display())]
    NotAResultDir {
        /// The directory.
        path: PathBuf,
        /// The report files looked for.
        looked_for: String,
    },
    /// No result directory lies below a folder.
    #[error("{}: no result directory below it", path.display())]
    NoResultDirs {
        /// The folder.
        path: PathBuf,
    },
    /// A file is not a frame pfbench wrote.
    #[error("{}: {why}", path.display())]
    Frame {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: &'static str,
    },
}

impl ReportError {
    /// A plotters drawing error.
    pub(crate) fn draw(e: impl std::fmt::Debug) -> Self {
        Self::Draw(format!("{e:?}"))
    }

    /// A drawing that cannot be written to `path`: `why` with plotters' error.
    pub(crate) fn output(path: &std::path::Path, why: String) -> Self {
        Self::Output {
            path: path.to_path_buf(),
            why,
        }
    }
}
