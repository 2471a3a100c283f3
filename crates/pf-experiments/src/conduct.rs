//! The one driver of every experiment (docs/design.md §7.4, §7.5): it opens the result
//! directory, asks the experiment for its plan, then writes that plan (`pfbench plan`),
//! runs it here, or collects it from complete cases (`pfbench collect`), and publishes the
//! report: its JSON, its CSV files, its Markdown, charts and page. [`AnyExperiment`] is the
//! same experiment with its options and report as JSON, so that one list holds them all.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pf_report::{ReportContent, ReportError, write_report_page};
use pf_schema::DiffReport;
use pf_schema::Metadata;
use pf_schema::PlanOrigin;
use pf_schema::read;
use pf_schema::write_json;
use pf_solvers::Registry;
use serde_json::Value;

use crate::error::{Context as _, ExperimentError, Result, bail};
use crate::execute::runner::RunMode;
use crate::experiment::Experiment;
use crate::experiments::options::default_threads;
use crate::experiments::setup::Setup;

/// The solvers every case resolves its spec in, and the binary that runs isolated cases
/// (`BIN work DIR --case ID`; none: they run in this process).
#[derive(Clone)]
pub struct Env {
    /// The solver registry.
    pub registry: Arc<Registry>,
    /// The binary for isolated cases: one whose registry is `registry`.
    pub child_exe: Option<PathBuf>,
}

/// What the driver is asked to do.
#[derive(Clone, Debug)]
pub enum Mode {
    /// Plan, run and report (the single-machine commands).
    Run,
    /// Write the plan and copy its inputs, running nothing; the command line is recorded.
    Plan {
        /// The experiment's command line, for the record.
        invocation: Vec<String>,
    },
    /// Report from the complete cases of a plan, running nothing.
    Collect,
}

/// What a conducted experiment left.
pub enum Conducted {
    /// Its report is written.
    Reported {
        /// The result directory.
        dir: PathBuf,
        /// Files written besides `cases/`.
        files: usize,
        /// What the command prints.
        printed: String,
    },
    /// Its plan is written.
    Planned {
        /// The experiment directory.
        dir: PathBuf,
        /// Cases planned.
        cases: usize,
    },
}

/// An experiment with its options and report as JSON: what the list holds.
pub trait AnyExperiment: Send + Sync {
    /// The command's name.
    fn name(&self) -> &'static str;
    /// The report's JSON file.
    fn report_file(&self) -> &'static str;
    /// Plans, runs or collects with `options` (the experiment's options as JSON).
    fn conduct(&self, options: Value, mode: Mode, env: &Env) -> Result<Conducted, ExperimentError>;
    /// The report in `dir` as its page shows it.
    fn content(&self, dir: &Path) -> Result<ReportContent, ReportError>;
    /// Two of its report files row by row; an error when it defines no such comparison.
    fn diff(&self, old: &Path, new: &Path) -> Result<DiffReport, ExperimentError>;
}

impl<E: Experiment> AnyExperiment for E {
    fn name(&self) -> &'static str {
        Experiment::name(self)
    }

    fn report_file(&self) -> &'static str {
        Experiment::report_file(self)
    }

    fn conduct(&self, options: Value, mode: Mode, env: &Env) -> Result<Conducted> {
        let options = serde_json::from_value(options).map_err(|e| {
            ExperimentError::Invalid(format!("the options of {}: {e}", self.name()))
        })?;
        conduct(self, options, mode, env)
    }

    fn content(&self, dir: &Path) -> Result<ReportContent, ReportError> {
        let report = self.upgraded(read(&dir.join(self.report_file()))?, dir);
        Ok(ReportContent {
            experiment: self.name().to_string(),
            metadata: self.metadata(&report).clone(),
            markdown: self.markdown(&report),
            markdown_file: self.markdown_file(),
            charts: self.charts(&report),
        })
    }

    fn diff(&self, old: &Path, new: &Path) -> Result<DiffReport> {
        let (a, b): (E::Report, E::Report) = (read(old)?, read(new)?);
        let mut report = Experiment::diff(self, &a, &b).with_context(|| {
            format!("{}: {} reports define no diff", old.display(), self.name())
        })?;
        report.old = old.display().to_string();
        report.new = new.display().to_string();
        Ok(report)
    }
}

/// Plans, runs or collects `experiment` with `options`.
fn conduct<E: Experiment>(
    experiment: &E,
    mut options: E::Options,
    mode: Mode,
    env: &Env,
) -> Result<Conducted> {
    let run_mode = match mode {
        Mode::Collect => RunMode::Collect,
        Mode::Run => RunMode::Run,
        Mode::Plan { invocation } => return planned(experiment, options, invocation, env),
    };
    let subject = experiment.subject(&options, &env.registry)?;
    let output = experiment.output(&mut options).clone();
    let mut setup = Setup::open(
        &output,
        (&subject, experiment.name()),
        &env.registry,
        env.child_exe.clone(),
        run_mode,
    )?;
    let report = experiment.run(&options, &setup.context, &mut setup.runner)?;
    let dir = setup.context.dir;
    let files = publish(experiment, &dir, &report)?;
    Ok(Conducted::Reported {
        printed: experiment.printed(&report),
        dir,
        files,
    })
}

/// `pfbench plan`: the plan written and its inputs copied into `--out` (required), with the
/// thread count written out, so that a node with another CPU count plans the same cases; a
/// directory this made is removed again when planning fails.
fn planned<E: Experiment>(
    experiment: &E,
    mut options: E::Options,
    invocation: Vec<String>,
    env: &Env,
) -> Result<Conducted> {
    let output = experiment.output(&mut options);
    let Some(dir) = output.out.clone() else {
        bail!("pfbench plan: give the experiment directory with --out DIR");
    };
    let threads = *output.threads.get_or_insert_with(default_threads);
    let output = output.clone();
    let existed = dir.exists();
    let attempt = || -> Result<usize> {
        let names = (experiment.name(), "plan");
        let mut setup = Setup::open(&output, names, &env.registry, None, RunMode::Run)?;
        let planned = experiment.plan(&options, &setup.context)?;
        let origin = PlanOrigin {
            invocation,
            options: Some(serde_json::to_value(&options)?),
            built_by: Metadata::collect(threads),
            inputs: Vec::new(),
        };
        setup
            .runner
            .write_plan(&planned.plan, &planned.inputs, origin)?;
        Ok(planned.plan.cases.len())
    };
    match attempt() {
        Ok(cases) => Ok(Conducted::Planned { dir, cases }),
        Err(e) => {
            // A directory this command made holds nothing worth keeping.
            if !existed {
                let _ = std::fs::remove_dir_all(&dir);
            }
            Err(e)
        }
    }
}

/// Writes the report's JSON and CSV files, then its Markdown, charts and page from the JSON
/// just written (the path `pfbench report` takes); returns how many files.
fn publish<E: Experiment>(experiment: &E, dir: &Path, report: &E::Report) -> Result<usize> {
    write_json(&dir.join(experiment.report_file()), report)?;
    let csv = experiment
        .write_csv(dir, report)
        .with_context(|| format!("{}: cannot write the CSV files", dir.display()))?;
    let content = AnyExperiment::content(experiment, dir)?;
    Ok(1 + csv + write_report_page(dir, Some(content))?.files)
}
