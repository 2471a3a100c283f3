//! The plug-in point of experiments (docs/design.md §1, §7.5): an experiment is one type
//! implementing [`Experiment`] in its own files, plus one line in [`crate::list`]. The
//! driver (`conduct`) opens its directory, asks it for a plan, runs or plans or collects
//! that plan, and publishes its report; `report`, `plot` and `diff` read the report back
//! through the same trait. Nothing outside an experiment's files names it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pf_report::Chart;
use pf_schema::DiffReport;
use pf_schema::Metadata;
use pf_schema::Plan;
use pf_solvers::Registry;
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::ExperimentError;
use crate::execute::runner::{Results, Runner};
use crate::experiments::options::OutputOptions;

/// What an experiment plans and collects with: its directory, its thread count, the run's
/// metadata and the solvers its specs resolve in.
pub struct Context {
    /// The result directory.
    pub dir: PathBuf,
    /// Worker threads of every case (an experiment with a list of its own ignores it).
    pub threads: usize,
    /// Where and how the experiment runs (for its report).
    pub metadata: Metadata,
    /// The solver registry.
    pub registry: Arc<Registry>,
}

/// A plan and the files besides its scenes (and their meshes) that its cases read.
pub struct Planned {
    /// The cases, in run order.
    pub plan: Plan,
    /// Further inputs a planned copy must carry (validate's measured record).
    pub inputs: Vec<PathBuf>,
}

impl From<Plan> for Planned {
    fn from(plan: Plan) -> Self {
        Self {
            plan,
            inputs: Vec::new(),
        }
    }
}

/// One experiment: its options, its plan and collector, and the faces of its report. Its
/// methods fail with an [`ExperimentError`]; its own checks with [`ExperimentError::Invalid`].
pub trait Experiment: Send + Sync + 'static {
    /// Its options as plain data (the CLI builds them from its flags); recorded in
    /// plan.json, so that `collect` rebuilds the report from the same options.
    type Options: Serialize + DeserializeOwned;
    /// Its report, the JSON file [`Experiment::report_file`].
    type Report: Serialize + DeserializeOwned;

    /// The command's name (`compare`).
    fn name(&self) -> &'static str;
    /// The report's JSON file in the result directory (`table.json`).
    fn report_file(&self) -> &'static str;
    /// The Markdown file written beside it, if any (`table.md`).
    fn markdown_file(&self) -> Option<&'static str> {
        None
    }
    /// The output options inside `options`.
    fn output<'a>(&self, options: &'a mut Self::Options) -> &'a mut OutputOptions;
    /// What the default result directory is named after (a scene's name); checks the
    /// options that need no plan.
    fn subject(
        &self,
        options: &Self::Options,
        registry: &Registry,
    ) -> Result<String, ExperimentError>;
    /// The cases to run, or an error when the options are invalid.
    fn plan(&self, options: &Self::Options, context: &Context) -> Result<Planned, ExperimentError>;
    /// The report from the results of the plan's cases (complete ones only after Ctrl-C).
    fn collect(
        &self,
        options: &Self::Options,
        context: &Context,
        results: &Results,
    ) -> Result<Self::Report, ExperimentError>;
    /// Plans, runs and collects; an experiment that plans from earlier results (a search)
    /// runs its rounds here instead.
    fn run(
        &self,
        options: &Self::Options,
        context: &Context,
        runner: &mut Runner,
    ) -> Result<Self::Report, ExperimentError> {
        plan_run_collect(self, options, context, runner)
    }
    /// A report as its page shows it: one written before a rule of the report existed is
    /// brought up to it from the cases beside it in `dir` (default: as it is).
    fn upgraded(&self, report: Self::Report, _dir: &Path) -> Self::Report {
        report
    }
    /// The report's metadata.
    fn metadata<'a>(&self, report: &'a Self::Report) -> &'a Metadata;
    /// The report's Markdown: its `.md` file and the body of its page.
    fn markdown(&self, report: &Self::Report) -> String;
    /// What the command prints when it is done (default: the Markdown).
    fn printed(&self, report: &Self::Report) -> String {
        self.markdown(report)
    }
    /// The report's charts.
    fn charts(&self, _report: &Self::Report) -> Vec<Chart> {
        Vec::new()
    }
    /// Writes the report's CSV files into `dir`; returns how many.
    fn write_csv(&self, _dir: &Path, _report: &Self::Report) -> Result<usize, ExperimentError> {
        Ok(0)
    }
    /// Two of its reports row by row, if it defines how they compare.
    fn diff(&self, _old: &Self::Report, _new: &Self::Report) -> Option<DiffReport> {
        None
    }
}

/// An experiment's plan, run here, then collected (complete cases only after Ctrl-C): what
/// [`Experiment::run`] does unless an experiment runs rounds of its own.
pub fn plan_run_collect<E: Experiment + ?Sized>(
    experiment: &E,
    options: &E::Options,
    context: &Context,
    runner: &mut Runner,
) -> Result<E::Report, ExperimentError> {
    let planned = experiment.plan(options, context)?;
    let results = runner.run(&planned.plan)?;
    if results.interrupted {
        eprintln!("interrupted: writing the reports of the runs done");
    }
    experiment.collect(options, context, &results)
}
