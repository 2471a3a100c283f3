//! `pfbench diff`'s report: two reports of one experiment matched row by row (scene,
//! solver, setting: tau for compare, the swept value for sweep-rho, threads and passes for
//! perf), with the ratio of their timings, its interval and a verdict (docs/design.md §5.11).

use serde::{Deserialize, Serialize};

use super::metadata::Metadata;
use super::real;

/// What a row's timing did from the old report to the new one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The ratio's whole interval lies below 1.
    Faster,
    /// The ratio's whole interval lies above 1.
    Slower,
    /// The ratio's interval contains 1: the same within noise.
    Same,
    /// A side has one trial, so its noise is unknown and no verdict is given.
    OneTrial,
}

/// One side of a row: its timing over trials and its physical figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiffSide {
    /// Median over trials of the mean ms per step.
    #[serde(with = "real")]
    pub ms_per_step: f64,
    /// The bootstrap 95% interval of that median (the one value for one trial).
    #[serde(with = "real")]
    pub ms_low: f64,
    /// Its upper end.
    #[serde(with = "real")]
    pub ms_high: f64,
    /// Trials the timing rests on.
    pub trials: usize,
    /// Mean outer iterations per step.
    #[serde(with = "real")]
    pub outer_iterations_per_step: f64,
    /// Steps that ended at K_max.
    pub steps_at_max_iterations: usize,
    /// Mean over steps of the mean density error (fraction; NaN where not measured).
    #[serde(with = "real")]
    pub density_error_mean: f64,
    /// The artifacts found (empty: none).
    pub artifacts: Vec<String>,
}

/// One configuration in both reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiffRow {
    /// Scene name.
    pub scene: String,
    /// Solver spec.
    pub solver: String,
    /// The rest of the row's key, as printed (`1e-3` for tau).
    pub setting: String,
    /// The old report's figures.
    pub old: DiffSide,
    /// The new report's.
    pub new: DiffSide,
    /// New over old median ms per step.
    #[serde(with = "real")]
    pub ratio: f64,
    /// The ratio's interval from the two medians' intervals: new low over old high.
    #[serde(with = "real")]
    pub ratio_low: f64,
    /// New high over old low.
    #[serde(with = "real")]
    pub ratio_high: f64,
    /// Faster, slower, the same within noise, or no verdict.
    pub verdict: Verdict,
}

/// Two reports of one experiment side by side.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct DiffReport {
    /// What the rows' `setting` is (`tau`).
    pub setting: String,
    /// The old report's file.
    pub old: String,
    /// The new report's file.
    pub new: String,
    /// How the old report was made (commit, machine, threads).
    pub old_metadata: Metadata,
    /// How the new one was.
    pub new_metadata: Metadata,
    /// The configurations in both, in the new report's order.
    pub rows: Vec<DiffRow>,
    /// Configurations only in the old report (`scene solver setting=value`).
    pub only_old: Vec<String>,
    /// Configurations only in the new one.
    pub only_new: Vec<String>,
}

impl DiffReport {
    /// Whether the two were measured on different CPU models or thread counts, so that
    /// their timings are not comparable.
    pub fn machines_differ(&self) -> bool {
        let (a, b) = (&self.old_metadata, &self.new_metadata);
        a.cpu != b.cpu || a.threads != b.threads
    }

    /// The rows slower by more than `share` beyond their noise: the ratio's whole interval
    /// above `1 + share`.
    pub fn regressions(&self, share: f64) -> impl Iterator<Item = &DiffRow> {
        self.rows
            .iter()
            .filter(move |r| r.verdict == Verdict::Slower && r.ratio_low > 1.0 + share)
    }
}
