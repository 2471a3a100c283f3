//! Every file of a report: its JSON and CSV from the report, then its Markdown, charts (PNG
//! and SVG) and HTML page from the JSON (`report_page`, the same path as `pfbench report`).
//! Each experiment publishes through here.

use std::path::Path;

use anyhow::Result;

use super::csv_rows;
use super::report_page::write_report_page;
use crate::output::files::{write_csv, write_json};
use crate::schema::compare::CompareReport;
use crate::schema::convergence::ConvergenceReport;
use crate::schema::perf::PerfReport;
use crate::schema::stability::StabilityReport;
use crate::schema::sweep::{SweepReport, TuneReport};
use crate::schema::validation::ValidationReport;

/// The report's Markdown file, charts and page, all read back from the JSON just written
/// (render::report_page); returns how many files.
fn page(dir: &Path) -> Result<usize> {
    Ok(write_report_page(dir)?.files)
}

/// table.json, table.csv, table.md, the plots and the page; returns how many files.
pub fn compare(dir: &Path, report: &CompareReport) -> Result<usize> {
    write_json(&dir.join("table.json"), report)?;
    write_csv(&dir.join("table.csv"), csv_rows::table_rows(report))?;
    Ok(2 + page(dir)?)
}

/// sweep.json, sweep.csv, the plots and the page.
pub fn sweep(dir: &Path, report: &SweepReport) -> Result<usize> {
    write_json(&dir.join("sweep.json"), report)?;
    write_csv(&dir.join("sweep.csv"), csv_rows::sweep_rows(report))?;
    Ok(2 + page(dir)?)
}

/// tune.json and the page.
pub fn tune(dir: &Path, report: &TuneReport) -> Result<usize> {
    write_json(&dir.join("tune.json"), report)?;
    Ok(1 + page(dir)?)
}

/// convergence.json, convergence.csv, the plots and the page.
pub fn convergence(dir: &Path, report: &ConvergenceReport) -> Result<usize> {
    write_json(&dir.join("convergence.json"), report)?;
    write_csv(
        &dir.join("convergence.csv"),
        csv_rows::convergence_rows(report),
    )?;
    Ok(2 + page(dir)?)
}

/// stability.json, stability.csv, stability.md, the heat maps and the page.
pub fn stability(dir: &Path, report: &StabilityReport) -> Result<usize> {
    write_json(&dir.join("stability.json"), report)?;
    write_csv(&dir.join("stability.csv"), csv_rows::stability_rows(report))?;
    Ok(2 + page(dir)?)
}

/// perf.json, perf.csv, perf.md and the page.
pub fn perf(dir: &Path, report: &PerfReport) -> Result<usize> {
    write_json(&dir.join("perf.json"), report)?;
    write_csv(&dir.join("perf.csv"), csv_rows::perf_rows(report))?;
    Ok(2 + page(dir)?)
}

/// validate.json, validate.csv, validate.md, the height plots and the page.
pub fn validation(dir: &Path, report: &ValidationReport) -> Result<usize> {
    write_json(&dir.join("validate.json"), report)?;
    write_csv(&dir.join("validate.csv"), csv_rows::validation_rows(report))?;
    Ok(2 + page(dir)?)
}
