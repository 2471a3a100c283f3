//! What every experiment does before its first case: the result directory (new, or
//! resumed, or forced), the thread count, the runner and the run metadata.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result};
use pf_solvers::Registry;

use super::options::OutputArgs;
use crate::execute::runner::Runner;
use crate::output::dir::{create_result_dir, scratch_dir};
use crate::schema::metadata::Metadata;

/// An experiment's directory and runner.
pub struct Setup {
    /// The result directory.
    pub dir: PathBuf,
    /// Worker threads of every case.
    pub threads: usize,
    /// The runner of its cases.
    pub runner: Runner,
    /// Where and how (for the report).
    pub metadata: Metadata,
    /// No progress output.
    pub quiet: bool,
}

impl Setup {
    /// Opens the result directory of `output` (default: a new one named after `name` and
    /// `what` under results/runs/); cases resolve their solvers in `registry`; `child_exe`
    /// runs isolated cases in their own process.
    pub fn open(
        output: &OutputArgs,
        name: &str,
        what: &str,
        registry: &Arc<Registry>,
        child_exe: Option<PathBuf>,
    ) -> Result<Self> {
        let dir = output
            .out
            .clone()
            .unwrap_or_else(|| scratch_dir(name, what));
        create_result_dir(&dir, output.force || output.resume)?;
        let cases = dir.join("cases");
        if output.force && cases.exists() {
            std::fs::remove_dir_all(&cases)
                .with_context(|| format!("{}: cannot remove", cases.display()))?;
        }
        let threads = output.thread_count();
        Ok(Self {
            runner: Runner::new(&dir, output.quiet, child_exe, registry.clone())
                .with_mode(output.mode.clone()),
            dir,
            threads,
            metadata: Metadata::collect(threads),
            quiet: output.quiet,
        })
    }
}
