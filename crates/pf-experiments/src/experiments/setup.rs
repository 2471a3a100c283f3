//! What every experiment does before its first case: the result directory (new, or
//! resumed, or forced), the thread count, the runner and the run metadata.

use std::path::PathBuf;
use std::sync::Arc;

use pf_schema::Metadata;
use pf_schema::{create_result_dir, scratch_dir};
use pf_solvers::Registry;

use super::options::OutputOptions;
use crate::error::{ExperimentError, Result};
use crate::execute::runner::{RunMode, Runner};
use crate::experiment::Context;

/// An experiment's directory, context and runner.
pub(crate) struct Setup {
    /// What its plan and collector are given.
    pub context: Context,
    /// The runner of its cases.
    pub runner: Runner,
}

impl Setup {
    /// Opens the result directory of `output` (default: a new one named after `name` and
    /// `what` under results/runs/); cases resolve their solvers in `registry`; `child_exe`
    /// runs isolated cases in their own process; `mode` runs or only collects the cases.
    pub(crate) fn open(
        output: &OutputOptions,
        (name, what): (&str, &str),
        registry: &Arc<Registry>,
        child_exe: Option<PathBuf>,
        mode: RunMode,
    ) -> Result<Self> {
        let dir = output
            .out
            .clone()
            .unwrap_or_else(|| scratch_dir(name, what));
        create_result_dir(&dir, output.force || output.resume)?;
        let cases = dir.join("cases");
        if output.force && cases.exists() {
            std::fs::remove_dir_all(&cases)
                .map_err(ExperimentError::io(&cases, "cannot remove"))?;
        }
        let threads = output.thread_count();
        Ok(Self {
            runner: Runner::new(&dir, output.quiet, child_exe, registry.clone()).with_mode(mode),
            context: Context {
                dir,
                threads,
                metadata: Metadata::collect(threads),
                registry: registry.clone(),
            },
        })
    }
}
