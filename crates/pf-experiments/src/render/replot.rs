//! `pfbench plot DIR`: the charts of the report found in a result directory, read from its
//! JSON (any schema version this pfbench knows), without rerunning anything.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

use super::chart::{Chart, write_chart};
use super::charts;
use super::report_kind::ReportKind;
use crate::schema::read::read;

/// The charts of the report found in `dir` (none for perf and tune-rho, which draw none).
pub fn charts_in(dir: &Path) -> Result<Vec<Chart>> {
    let Some(kind) = ReportKind::of(dir) else {
        bail!(
            "{}: no {} (not a result directory)",
            dir.display(),
            ReportKind::file_list()
        );
    };
    let file = dir.join(kind.json_file());
    Ok(match kind {
        ReportKind::Compare => charts::compare::compare_charts(&read(&file)?),
        ReportKind::Sweep => charts::sweep::sweep_charts(&read(&file)?),
        ReportKind::Convergence => charts::convergence::convergence_charts(&read(&file)?),
        ReportKind::Stability => charts::stability::stability_charts(&read(&file)?),
        ReportKind::Validate => charts::validation::validation_charts(&read(&file)?),
        ReportKind::Perf | ReportKind::Tune => Vec::new(),
    })
}

/// Redraws every chart of `dir` in place; returns the files written.
pub fn replot(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for chart in charts_in(dir)? {
        written.extend(write_chart(dir, &chart)?);
    }
    Ok(written)
}
