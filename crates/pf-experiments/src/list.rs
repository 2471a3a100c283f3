//! The list of experiments, as the solver registry lists backends: `pfbench`'s commands,
//! `plan`, `work`, `collect`, `report`, `plot` and `diff` find an experiment here, by its
//! name or by the report file a directory holds. Adding an experiment is its own files plus
//! one line in [`Experiments::builtin`]; a crate of its own adds one with
//! [`Experiments::with`].

use std::path::Path;

use pf_report::{ReportContent, ReportError, ReportReader};

use crate::conduct::AnyExperiment;
use crate::error::{Context as _, Result};
use crate::experiment::Experiment;
use crate::experiments::{
    bank, compare, convergence, frontier, perf, precision, stability, sweep_rho, tune_rho, validate,
};

/// Every experiment a `pfbench` knows.
#[derive(Default)]
pub struct Experiments {
    list: Vec<Box<dyn AnyExperiment>>,
}

impl Experiments {
    /// The experiments of this crate.
    pub fn builtin() -> Self {
        Self::default()
            .with(compare::Compare)
            .with(sweep_rho::SweepRho)
            .with(tune_rho::TuneRho)
            .with(convergence::Convergence)
            .with(stability::Stability)
            .with(frontier::StabilityFrontier)
            .with(perf::Perf)
            .with(validate::Validate)
            .with(bank::Bank)
            .with(precision::Precision)
    }

    /// The same list with `experiment` added (it replaces one of the same name).
    pub fn with(mut self, experiment: impl Experiment) -> Self {
        self.list.retain(|e| e.name() != experiment.name());
        self.list.push(Box::new(experiment));
        self
    }

    /// The experiment called `name`.
    pub fn find(&self, name: &str) -> Result<&dyn AnyExperiment> {
        self.list
            .iter()
            .find(|e| e.name() == name)
            .map(|e| e.as_ref())
            .with_context(|| format!("no experiment '{name}'; there are: {}", self.names()))
    }

    /// The experiment whose report `dir` holds (the first in the list whose file is there).
    pub fn of_dir(&self, dir: &Path) -> Option<&dyn AnyExperiment> {
        self.list
            .iter()
            .find(|e| dir.join(e.report_file()).is_file())
            .map(|e| e.as_ref())
    }

    /// The experiment whose report is the file `file` (by its name).
    pub fn of_file(&self, file: &Path) -> Option<&dyn AnyExperiment> {
        let name = file.file_name()?;
        self.list
            .iter()
            .find(|e| name == e.report_file())
            .map(|e| e.as_ref())
    }

    /// The experiments' names, comma-separated.
    pub fn names(&self) -> String {
        let names: Vec<&str> = self.list.iter().map(|e| e.name()).collect();
        names.join(", ")
    }
}

impl ReportReader for Experiments {
    fn report_in(&self, dir: &Path) -> Option<Result<ReportContent, ReportError>> {
        self.of_dir(dir).map(|e| e.content(dir))
    }

    fn report_files(&self) -> String {
        let files: Vec<&str> = self.list.iter().map(|e| e.report_file()).collect();
        files.join(", ")
    }
}
