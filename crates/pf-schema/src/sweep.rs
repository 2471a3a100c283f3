//! `sweep.json` (the paper's Figure 4, or any other parameter swept) and `tune.json`: what
//! `sweep-rho` and `tune-rho` measured.

use serde::{Deserialize, Serialize};

use super::compare::Timing;
use super::figures::RunFigures;
use super::metadata::Metadata;
use super::real;
use super::status::RunStatus;

/// One value of a sweep (or one evaluation of the tuning search).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The swept parameter's value (for `rho=auto`: the mean of its per-step estimates).
    #[serde(with = "real", alias = "rho")]
    pub value: f64,
    /// The solver spec run.
    pub spec: String,
    /// How the run ended.
    pub status: RunStatus,
    /// Why it ended early.
    pub message: Option<String>,
    /// Its figures (the first trial's).
    pub figures: RunFigures,
    /// Mean ms per step over the trials (none in version 0 reports: one trial).
    #[serde(default)]
    pub timing: Option<Timing>,
}

impl SweepPoint {
    /// The sweep's figure: the median over trials of the mean ms per step.
    pub fn ms_per_step(&self) -> f64 {
        self.timing
            .as_ref()
            .map_or(self.figures.mean_ms_per_step, |t| t.mean_ms_per_step.median)
    }

    /// The largest share of CPU time stolen during one of its trials (none where unrecorded).
    pub fn steal_max(&self) -> Option<f64> {
        self.timing.as_ref().and_then(|t| t.steal_max)
    }
}

/// The best value of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepBest {
    /// The value.
    #[serde(with = "real", alias = "rho")]
    pub value: f64,
    /// Its mean ms per step.
    #[serde(with = "real")]
    pub mean_ms_per_step: f64,
    /// Its outer iterations per step.
    #[serde(with = "real")]
    pub outer_iterations_per_step: f64,
}

/// `sweep.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepReport {
    /// The schema version (0: written before versions were recorded).
    #[serde(default)]
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The scene's name.
    pub scene_name: String,
    /// Its file.
    pub scene_file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// The solver spec the parameter was added to.
    pub solver: String,
    /// The swept parameter of the solver's last part (`rho` in reports before it was
    /// recorded).
    #[serde(default = "rho")]
    pub param: String,
    /// Steps per run.
    pub steps: usize,
    /// Warm-up steps left out.
    pub warmup: usize,
    /// Trials per value (1 in version 0 reports).
    #[serde(default = "one")]
    pub repeat: usize,
    /// Every value, in order.
    pub points: Vec<SweepPoint>,
    /// The completed run with the smallest mean ms per step (none when the runs were timed
    /// on more than one machine).
    pub best: Option<SweepBest>,
    /// The machines its runs were timed on, `host (CPU model)` (empty in reports written
    /// before they were recorded).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub machines: Vec<String>,
    /// The same solver with `rho=auto` (the online estimate), for comparison (rho sweeps
    /// only).
    pub auto: Option<SweepPoint>,
    /// The scene as run.
    pub scene: serde_json::Value,
}

/// `tune.json`: the paper's procedure for rho, as `tune-rho` ran it.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneReport {
    /// The schema version.
    #[serde(default)]
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The scene's name.
    pub scene_name: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// The solver spec rho was added to.
    pub solver: String,
    /// The unaccelerated solver of the test step.
    pub probe_solver: String,
    /// The last increment ratio of the test step.
    #[serde(with = "real")]
    pub probe_ratio: f64,
    /// The ratio clamped to [0.5, 0.995]: the search's starting estimate.
    #[serde(with = "real")]
    pub rho_0: f64,
    /// The searched interval.
    #[serde(with = "real::vec")]
    pub interval: Vec<f64>,
    /// Every evaluation, in order.
    pub evaluations: Vec<SweepPoint>,
    /// The chosen rho (the fastest completed evaluation), if any.
    #[serde(with = "real::option")]
    pub chosen_rho: Option<f64>,
    /// Wall time of the evaluations' steps (s).
    #[serde(with = "real")]
    pub stepping_s: f64,
    /// Wall time of the whole procedure (s).
    #[serde(with = "real")]
    pub total_s: f64,
}

fn one() -> usize {
    1
}

fn rho() -> String {
    "rho".into()
}
