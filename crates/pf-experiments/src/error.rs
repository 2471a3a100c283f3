//! What can go wrong planning, running, collecting or reading back an experiment: each
//! error names its file, option or case (docs/design.md §6). The errors of the crates below
//! pass through unchanged; [`ExperimentError::Context`] puts a message before one, as
//! anyhow's `context` did, so that an error and its sources read `outer: inner: innermost`.

use std::path::{Path, PathBuf};

use pf_report::ReportError;
use pf_scenes::SceneError;
use pf_schema::{FileError, ReadError};
use pf_solvers::SpecError;

/// A result of pf-experiments.
pub(crate) type Result<T, E = ExperimentError> = std::result::Result<T, E>;

/// An experiment that cannot be planned, run, collected or read back, or a case that
/// cannot run.
///
/// An experiment defined outside this crate reports its own failures as
/// [`ExperimentError::Invalid`] (`ExperimentError::Invalid(format!("--steps: {why}"))`) and
/// converts the errors of pf-schema, pf-report, pf-scenes, pf-core and pf-solvers with `?`.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// Options or input that make no experiment, plan or case: the message says which.
    #[error("{0}")]
    Invalid(String),
    /// `source`, with `context` (what was being done) before it.
    #[error("{context}")]
    Context {
        /// What was being done, as the message says it.
        context: String,
        /// Why it failed.
        #[source]
        source: Box<ExperimentError>,
    },
    /// A file system operation failed: `action` says which (`cannot create`, ...).
    #[error("{}: {action}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done, as the message says it.
        action: &'static str,
        /// Why.
        source: std::io::Error,
    },
    /// The experimental record (CSV) cannot be read: `action` says where.
    #[error("{}: {action}", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// What was being read (`no header`, `row 3`, ...).
        action: String,
        /// Why.
        source: csv::Error,
    },
    /// A value of the experimental record is not a number.
    #[error("{}: row {row}, column {column}: `{text}` is not a number", path.display())]
    Number {
        /// The file.
        path: PathBuf,
        /// 1-based row of the file (the header is row 1).
        row: usize,
        /// 1-based column.
        column: usize,
        /// The value as written.
        text: String,
        /// Why.
        source: std::num::ParseFloatError,
    },
    /// `--array` outside a SLURM array task.
    #[error("--array: SLURM_ARRAY_TASK_ID is not set (run it as a SLURM array task)")]
    NoArrayTask(#[source] std::env::VarError),
    /// `SLURM_ARRAY_TASK_ID` is not a group index.
    #[error("--array: SLURM_ARRAY_TASK_ID '{text}' is not a group index")]
    ArrayIndex {
        /// The variable's value.
        text: String,
        /// Why.
        source: std::num::ParseIntError,
    },
    /// A result file cannot be written or read.
    #[error(transparent)]
    File(#[from] FileError),
    /// A report, plan or summary cannot be read back.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A report, chart, page, frame or picture cannot be drawn, written or read.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// A scene cannot be read, parsed, validated or built.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The core refuses a start state or stop rule.
    #[error(transparent)]
    Setup(#[from] pf_core::SetupError),
    /// A time step failed.
    #[error(transparent)]
    Step(#[from] pf_core::StepError),
    /// A solver spec that names no solver or holds a bad parameter.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// Options or a scene that cannot be turned into JSON.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// The worker threads of a case cannot be started.
    #[error(transparent)]
    Threads(#[from] rayon::ThreadPoolBuildError),
}

impl ExperimentError {
    /// An I/O failure on `path` while doing `action`.
    pub(crate) fn io(path: &Path, action: &'static str) -> impl FnOnce(std::io::Error) -> Self {
        let path = path.to_path_buf();
        move |source| Self::Io {
            path,
            action,
            source,
        }
    }

    /// A CSV failure reading the experimental record `path` at `action`.
    pub(crate) fn csv(path: &Path, action: impl Into<String>) -> impl FnOnce(csv::Error) -> Self {
        let (path, action) = (path.to_path_buf(), action.into());
        move |source| Self::Csv {
            path,
            action,
            source,
        }
    }

    /// The message and its sources, `outer: inner: innermost`, as anyhow's `{:#}` prints
    /// them (what a case's summary records).
    pub(crate) fn chain(&self) -> String {
        let mut text = self.to_string();
        let mut source = std::error::Error::source(self);
        while let Some(e) = source {
            text.push_str(&format!(": {e}"));
            source = e.source();
        }
        text
    }
}

/// Context before an error, as anyhow's `Context`: the message shows first, the error
/// stays its source; a missing value becomes [`ExperimentError::Invalid`] of the message.
pub(crate) trait Context<T> {
    /// The error, if any, with `context` before it.
    fn context(self, context: impl Into<String>) -> Result<T>;
    /// The error, if any, with the context `f` makes before it.
    fn with_context<C: Into<String>>(self, f: impl FnOnce() -> C) -> Result<T>;
}

impl<T, E: Into<ExperimentError>> Context<T> for std::result::Result<T, E> {
    fn context(self, context: impl Into<String>) -> Result<T> {
        self.with_context(|| context)
    }

    fn with_context<C: Into<String>>(self, f: impl FnOnce() -> C) -> Result<T> {
        self.map_err(|e| ExperimentError::Context {
            context: f().into(),
            source: Box::new(e.into()),
        })
    }
}

impl<T> Context<T> for Option<T> {
    fn context(self, context: impl Into<String>) -> Result<T> {
        self.with_context(|| context)
    }

    fn with_context<C: Into<String>>(self, f: impl FnOnce() -> C) -> Result<T> {
        self.ok_or_else(|| ExperimentError::Invalid(f().into()))
    }
}

/// Returns early with [`ExperimentError::Invalid`] of the formatted message.
macro_rules! bail {
    ($($arg:tt)*) => {
        return Err($crate::error::ExperimentError::Invalid(format!($($arg)*)))
    };
}
pub(crate) use bail;
