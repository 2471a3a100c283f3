//! `pfbench diff OLD NEW`: two compare reports of the same experiment matched row by row
//! (scene, solver, tau), each row's timing ratio with the interval its trials' noise allows
//! and a verdict, beside the changes in outer iterations, density error and artifacts
//! (docs/design.md §5.11). Nothing is rerun.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

use super::options::parse_share;
use crate::schema::compare::{CompareReport, RunResult};
use crate::schema::diff::{DiffReport, DiffRow, DiffSide, Verdict};
use crate::schema::read::read;

/// Options of `pfbench diff`.
#[derive(Clone, Debug, clap::Args)]
pub struct DiffArgs {
    /// The old report: a compare directory (its table.json) or the JSON file.
    pub old: PathBuf,
    /// The new report, the same way.
    pub new: PathBuf,
    /// Exit with status 3 when a row is slower by more than this share (0.05: 5%) beyond
    /// its noise: the ratio's whole interval above 1 + share.
    #[arg(long, value_name = "SHARE", value_parser = parse_share)]
    pub fail_above: Option<f64>,
}

/// The report file a path names: the file itself, or `table.json` in a directory.
fn report_file(path: &Path) -> Result<PathBuf> {
    let file = match path.is_dir() {
        true => path.join("table.json"),
        false => path.to_path_buf(),
    };
    if !file.is_file() {
        bail!(
            "{}: no compare report (a directory with table.json, or the JSON file)",
            file.display()
        );
    }
    Ok(file)
}

/// Reads both reports and matches them.
pub fn diff(args: &DiffArgs) -> Result<DiffReport> {
    let (old_file, new_file) = (report_file(&args.old)?, report_file(&args.new)?);
    let old: CompareReport = read(&old_file)?;
    let new: CompareReport = read(&new_file)?;
    Ok(match_reports(
        &old,
        &new,
        old_file.display().to_string(),
        new_file.display().to_string(),
    ))
}

/// A row's key as the report prints it.
fn key(scene: &str, run: &RunResult) -> String {
    format!("{scene} {} tau={:e}", run.solver.spec, run.tau)
}

/// Every run of a report with its key and scene, in the report's order.
fn rows(report: &CompareReport) -> Vec<(String, &str, &RunResult)> {
    report
        .scenes
        .iter()
        .flat_map(|s| {
            s.runs
                .iter()
                .map(move |r| (key(&s.name, r), s.name.as_str(), r))
        })
        .collect()
}

/// Matches the runs of `old` and `new` by scene, solver and tau.
pub fn match_reports(
    old: &CompareReport,
    new: &CompareReport,
    old_name: String,
    new_name: String,
) -> DiffReport {
    let (old_rows, new_rows) = (rows(old), rows(new));
    let old_by_key: BTreeMap<&str, &RunResult> =
        old_rows.iter().map(|(k, _, r)| (k.as_str(), *r)).collect();
    let new_keys: BTreeSet<&str> = new_rows.iter().map(|(k, _, _)| k.as_str()).collect();
    let matched = new_rows
        .iter()
        .filter_map(|(k, scene, run)| old_by_key.get(k.as_str()).map(|b| row(scene, b, run)))
        .collect();
    let unmatched = |rows: &[(String, &str, &RunResult)], in_other: &dyn Fn(&str) -> bool| {
        rows.iter()
            .filter(|(k, _, _)| !in_other(k))
            .map(|(k, _, _)| k.clone())
            .collect()
    };
    DiffReport {
        old: old_name,
        new: new_name,
        old_metadata: old.metadata.clone(),
        new_metadata: new.metadata.clone(),
        rows: matched,
        only_old: unmatched(&old_rows, &|k| new_keys.contains(k)),
        only_new: unmatched(&new_rows, &|k| old_by_key.contains_key(k)),
    }
}

/// One run's side of a row.
fn side(run: &RunResult) -> DiffSide {
    let (ms_low, ms_high) = run.ms_interval();
    DiffSide {
        ms_per_step: run.ms_per_step(),
        ms_low,
        ms_high,
        trials: run.trials(),
        outer_iterations_per_step: run.figures.outer_iterations_per_step,
        steps_at_max_iterations: run.figures.steps_at_max_iterations,
        density_error_mean: run.figures.density_error_mean,
        artifacts: run.artifacts.clone(),
    }
}

/// The row of one configuration: the ratio new / old of the medians, its interval from the
/// two bootstrap intervals (new low / old high to new high / old low), and the verdict.
fn row(scene: &str, old: &RunResult, new: &RunResult) -> DiffRow {
    let (old, new_side) = (side(old), side(new));
    let ratio_low = new_side.ms_low / old.ms_high;
    let ratio_high = new_side.ms_high / old.ms_low;
    let verdict = if old.trials < 2 || new_side.trials < 2 {
        Verdict::OneTrial
    } else if ratio_high < 1.0 {
        Verdict::Faster
    } else if ratio_low > 1.0 {
        Verdict::Slower
    } else {
        Verdict::Same
    };
    DiffRow {
        scene: scene.to_string(),
        solver: new.solver.spec.clone(),
        tau: new.tau,
        ratio: new_side.ms_per_step / old.ms_per_step,
        ratio_low,
        ratio_high,
        verdict,
        old,
        new: new_side,
    }
}
