//! The commands that read a result directory back, through the experiments' list: `plot`
//! (the charts again), `report` (the pages again), `diff` (two reports row by row) and
//! `collect` (a planned experiment's report from its complete cases). With
//! [`crate::conduct`] and [`crate::execute::work`], what the `pfbench` binary calls.

use std::path::{Path, PathBuf};

use pf_report::write_chart;
use pf_report::{ReportReader, write_reports};
use pf_schema::DiffReport;

use crate::conduct::{AnyExperiment, Conducted, Env, Mode};
use crate::error::{Context as _, Result, bail};
use crate::execute::work::{check_build, load_plan};
use crate::list::Experiments;

/// `pfbench plot DIR`: redraws every chart of the report in `dir`; returns the files written.
pub fn plot(experiments: &Experiments, dir: &Path) -> Result<Vec<PathBuf>> {
    let Some(content) = experiments.report_in(dir) else {
        bail!(
            "{}: no {} (not a result directory)",
            dir.display(),
            experiments.report_files()
        );
    };
    let mut written = Vec::new();
    for chart in content?.charts {
        written.extend(write_chart(dir, &chart)?);
    }
    Ok(written)
}

/// `pfbench report DIR`: the page of the report in `dir`, or of every result directory
/// below it and `dir/index.html` linking them; returns the pages written.
pub fn report(experiments: &Experiments, dir: &Path) -> Result<Vec<PathBuf>> {
    Ok(write_reports(dir, experiments)?)
}

/// The experiment and report file a diff side names: a result directory, its report file,
/// or a report file under another name (read as `other`'s experiment's report).
fn report_of<'a>(
    experiments: &'a Experiments,
    path: &Path,
    other: Option<&'a dyn AnyExperiment>,
) -> Result<(&'a dyn AnyExperiment, PathBuf)> {
    let found = match path.is_dir() {
        true => experiments
            .of_dir(path)
            .map(|e| (e, path.join(e.report_file()))),
        false => experiments
            .of_file(path)
            .or(other)
            .filter(|_| path.is_file())
            .map(|e| (e, path.to_path_buf())),
    };
    found.with_context(|| {
        format!(
            "{}: no report (a result directory, or its report file: {})",
            path.display(),
            experiments.report_files()
        )
    })
}

/// `pfbench diff OLD NEW`: two reports of one experiment row by row (a file of another name
/// is read as a report of the other side's experiment).
pub fn diff(experiments: &Experiments, old: &Path, new: &Path) -> Result<DiffReport> {
    let named = |p: &Path| experiments.of_file(p).or_else(|| experiments.of_dir(p));
    let (a, old_file) = report_of(experiments, old, named(new))?;
    let (b, new_file) = report_of(experiments, new, Some(a))?;
    if a.name() != b.name() {
        bail!(
            "{} is a {} report, {} a {} report: diff compares two reports of one experiment",
            old_file.display(),
            a.name(),
            new_file.display(),
            b.name()
        );
    }
    a.diff(&old_file, &new_file)
}

/// `pfbench collect DIR`: the report of the experiment planned in `dir` (absolute), from
/// its complete cases, with the options it was planned with; `dir/inputs` must already be
/// the working directory.
pub fn collect(
    experiments: &Experiments,
    dir: &Path,
    any_build: bool,
    env: &Env,
) -> Result<Conducted> {
    let plan = load_plan(dir)?;
    let options = plan.origin.as_ref().and_then(|o| o.options.clone());
    let Some(mut options) = options else {
        bail!(
            "{}: plan.json was not written by `pfbench plan` of this version; run its \
             experiment again with --resume --out {} to report it",
            dir.display(),
            dir.display()
        );
    };
    check_build(&plan, any_build)?;
    let experiment = experiments
        .find(&plan.experiment)
        .with_context(|| format!("{}: plan.json's experiment", dir.display()))?;
    options["output"]["out"] = serde_json::json!(dir);
    options["output"]["resume"] = true.into();
    options["output"]["force"] = false.into();
    experiment.conduct(options, Mode::Collect, env)
}
