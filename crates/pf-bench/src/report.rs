//! Reports of a run, read from its step records only: `steps.csv` (one row per step, units in
//! the header) and the run summary of DESIGN 5.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use pf_core::{StepRecord, StepStatus};
use serde::{Deserialize, Serialize};

/// The columns of `steps.csv`, with units in their names (README.md explains each).
pub const STEP_COLUMNS: &[&str] = &[
    "step",
    "time_s",
    "h_s",
    "total_ms",
    "neighbour_ms",
    "local_ms",
    "global_ms",
    "prepare_ms",
    "other_ms",
    "outer_iterations",
    "inner_iterations",
    "restarts",
    "safeguards",
    "failed_iteration",
    "rho",
    "stop_residual_d",
    "status",
    "density_error_mean",
    "density_error_max",
    "max_speed_m_s",
    "escaped",
    "factor_entries",
];

/// The name of a step status in reports.
pub fn status_name(s: StepStatus) -> &'static str {
    match s {
        StepStatus::Converged => "converged",
        StepStatus::MaxIterations => "max_iterations",
        StepStatus::NonFinite => "non_finite",
        StepStatus::Diverged => "diverged",
    }
}

/// Writes `steps.csv` row by row as the run goes (each row flushed).
pub struct StepsCsv {
    writer: csv::Writer<std::fs::File>,
    path: String,
}

impl StepsCsv {
    /// Creates the file and writes the header.
    pub fn create(path: &Path) -> Result<Self> {
        let shown = path.display().to_string();
        let mut writer =
            csv::Writer::from_path(path).with_context(|| format!("{shown}: cannot create"))?;
        writer
            .write_record(STEP_COLUMNS)
            .with_context(|| format!("{shown}: cannot write"))?;
        Ok(Self {
            writer,
            path: shown,
        })
    }

    /// Appends one step.
    pub fn push(&mut self, r: &StepRecord) -> Result<()> {
        let row = [
            r.step.to_string(),
            format!("{:.9}", r.time),
            format!("{:e}", r.h),
            format!("{:.4}", r.total_ms()),
            format!("{:.4}", r.neighbour_ms),
            format!("{:.4}", r.local_ms),
            format!("{:.4}", r.global_ms),
            format!("{:.4}", r.prepare_ms),
            format!("{:.4}", r.other_ms),
            r.outer_iterations.to_string(),
            r.inner_iterations.to_string(),
            r.restarts.to_string(),
            r.safeguards.to_string(),
            r.failed_iteration.map_or(String::new(), |k| k.to_string()),
            r.rho.map_or(String::new(), |v| format!("{v:.6}")),
            format!("{:e}", r.stop_residual),
            status_name(r.status).to_string(),
            format!("{:e}", r.density_error_mean),
            format!("{:e}", r.density_error_max),
            format!("{:e}", r.max_speed),
            r.escaped.to_string(),
            r.factor_entries.to_string(),
        ];
        self.writer
            .write_record(&row)
            .with_context(|| format!("{}: cannot write", self.path))?;
        self.writer
            .flush()
            .with_context(|| format!("{}: cannot write", self.path))?;
        Ok(())
    }
}

/// Aggregates of a run's step records (DESIGN 5); timing figures skip the warm-up steps.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunFigures {
    /// Steps done.
    pub steps: usize,
    /// Steps left out of the timing figures.
    pub warmup_steps: usize,
    /// Simulated time (s).
    pub simulated_time_s: f64,
    /// Mean wall time per step after warm-up (ms).
    pub mean_ms_per_step: f64,
    /// Median wall time per step after warm-up (ms).
    pub median_ms_per_step: f64,
    /// Wall time per simulated second after warm-up (ms).
    pub ms_per_simulated_s: f64,
    /// Mean of the neighbour search per step after warm-up (ms).
    pub mean_neighbour_ms: f64,
    /// Mean of the local steps per step after warm-up (ms).
    pub mean_local_ms: f64,
    /// Mean of the global steps per step after warm-up (ms).
    pub mean_global_ms: f64,
    /// Mean of the rest per step after warm-up (ms).
    pub mean_other_ms: f64,
    /// Mean outer iterations per step (all steps).
    pub outer_iterations_per_step: f64,
    /// Mean inner iterations per step (all steps).
    pub inner_iterations_per_step: f64,
    /// Steps that hit `K_max`.
    pub steps_at_max_iterations: usize,
    /// Accelerator restarts (omega back to 1), all steps.
    pub restarts: usize,
    /// Divergence safeguard events, all steps.
    pub safeguards: usize,
    /// Mean, min and max of the accelerator's per-step rho (none without accelerator).
    pub rho_mean: Option<f64>,
    /// Smallest per-step rho.
    pub rho_min: Option<f64>,
    /// Largest per-step rho.
    pub rho_max: Option<f64>,
    /// Mean over steps of the mean density error.
    pub density_error_mean: f64,
    /// Max over steps of the max density error.
    pub density_error_max: f64,
    /// Max over steps of the mean density error (the artifact bound's figure).
    pub worst_mean_density_error: f64,
    /// Largest speed seen (m/s).
    pub max_speed_m_s: f64,
    /// Largest number of escaped particles in a step.
    pub max_escaped: usize,
    /// First step with an escaped particle.
    pub first_escape_step: Option<usize>,
    /// First step with a NaN or infinite value.
    pub first_non_finite_step: Option<usize>,
    /// First step that diverged (a non-finite value or a blown-up outer iteration).
    pub first_diverged_step: Option<usize>,
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { f64::NAN } else { s / n as f64 }
}

/// The median of `v` (NaN for none).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

impl RunFigures {
    /// Aggregates `records`, leaving the first `warmup` out of the timing (all of them are
    /// used when the run is no longer than its warm-up).
    pub fn of(records: &[StepRecord], warmup: usize) -> Self {
        let warmup = if records.len() > warmup { warmup } else { 0 };
        let timed = &records[warmup..];
        let timed_sim: f64 = timed.iter().map(|r| r.h).sum();
        let timed_ms: f64 = timed.iter().map(|r| r.total_ms()).sum();
        let rhos: Vec<f64> = records.iter().filter_map(|r| r.rho).collect();
        Self {
            steps: records.len(),
            warmup_steps: warmup,
            simulated_time_s: records.last().map_or(0.0, |r| r.time),
            mean_ms_per_step: mean(timed.iter().map(|r| r.total_ms())),
            median_ms_per_step: median(timed.iter().map(|r| r.total_ms()).collect()),
            ms_per_simulated_s: timed_ms / timed_sim,
            mean_neighbour_ms: mean(timed.iter().map(|r| r.neighbour_ms)),
            mean_local_ms: mean(timed.iter().map(|r| r.local_ms)),
            mean_global_ms: mean(timed.iter().map(|r| r.global_ms)),
            mean_other_ms: mean(timed.iter().map(|r| r.other_ms)),
            outer_iterations_per_step: mean(records.iter().map(|r| r.outer_iterations as f64)),
            inner_iterations_per_step: mean(records.iter().map(|r| r.inner_iterations as f64)),
            steps_at_max_iterations: records
                .iter()
                .filter(|r| r.status == StepStatus::MaxIterations)
                .count(),
            restarts: records.iter().map(|r| r.restarts).sum(),
            safeguards: records.iter().map(|r| r.safeguards).sum(),
            rho_mean: rhos.first().map(|_| mean(rhos.iter().copied())),
            rho_min: rhos.iter().copied().reduce(f64::min),
            rho_max: rhos.iter().copied().reduce(f64::max),
            density_error_mean: mean(records.iter().map(|r| r.density_error_mean)),
            density_error_max: records
                .iter()
                .map(|r| r.density_error_max)
                .fold(0.0, f64::max),
            worst_mean_density_error: records
                .iter()
                .map(|r| r.density_error_mean)
                .fold(0.0, f64::max),
            max_speed_m_s: records.iter().map(|r| r.max_speed).fold(0.0, f64::max),
            max_escaped: records.iter().map(|r| r.escaped).max().unwrap_or(0),
            first_escape_step: records.iter().find(|r| r.escaped > 0).map(|r| r.step),
            first_non_finite_step: records.iter().find(|r| r.non_finite()).map(|r| r.step),
            first_diverged_step: records.iter().find(|r| r.diverged()).map(|r| r.step),
        }
    }
}

/// Writes a CSV file atomically: the header, then the rows.
pub fn write_csv(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<String>>,
) -> Result<()> {
    let shown = path.display();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header)
        .with_context(|| format!("{shown}: cannot write"))?;
    for row in rows {
        w.write_record(&row)
            .with_context(|| format!("{shown}: cannot write"))?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| anyhow::anyhow!("{shown}: cannot write: {e}"))?;
    crate::output::write_atomic(path, &bytes)
}

/// Writes any serialisable value as pretty JSON, atomically.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<()> {
    let mut text = serde_json::to_vec_pretty(value).context("cannot serialise the report")?;
    text.write_all(b"\n")?;
    crate::output::write_atomic(path, &text)
}
