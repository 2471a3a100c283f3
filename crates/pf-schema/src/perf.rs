//! `perf.json`: the cost of the time step at a fixed number of outer passes, per scene and
//! thread count (docs/design.md §5).

use serde::{Deserialize, Serialize};

use super::machine_peaks::MachinePeaks;

use super::metadata::Metadata;
use super::real;
use super::roofline::PhaseRoofline;
use super::spread::Spread;

/// One scene on one thread count: the figures of the `passes` run and, when measured, of the
/// `extra_passes` run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfRow {
    /// Scene name.
    pub scene: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Worker threads.
    pub threads: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// Mean wall time per step (ms).
    #[serde(with = "real")]
    pub mean_ms_per_step: f64,
    /// Median wall time per step (ms).
    #[serde(with = "real")]
    pub median_ms_per_step: f64,
    /// The process's CPU time per step, every thread, user + system (ms; none in reports
    /// whose cases did not record it).
    #[serde(
        default,
        with = "real::option",
        skip_serializing_if = "Option::is_none"
    )]
    pub cpu_ms_per_step: Option<f64>,
    /// Local + global steps per step (ms; SPlisHSPlasH's `solvePDConstraints`).
    #[serde(with = "real")]
    pub local_global_ms: f64,
    /// Neighbour search per step (ms).
    #[serde(with = "real")]
    pub neighbour_ms: f64,
    /// The rest of the step (ms).
    #[serde(with = "real")]
    pub other_ms: f64,
    /// Mean step with `extra_passes` passes (ms), if measured.
    #[serde(with = "real::option")]
    pub extra_mean_ms_per_step: Option<f64>,
    /// The two runs' difference of mean step minus neighbour search, over the difference of
    /// their passes (ms).
    #[serde(with = "real::option")]
    pub ms_per_extra_pass: Option<f64>,
    /// Local + global per pass and fluid particle (ns).
    #[serde(with = "real")]
    pub ns_per_particle_per_pass: f64,
    /// Peak resident memory of the `passes` run (MiB).
    #[serde(with = "real::option")]
    pub peak_rss_mib: Option<f64>,
    /// That peak per fluid particle (bytes).
    #[serde(with = "real::option")]
    pub bytes_per_fluid_particle: Option<f64>,
    /// The peak the memory budget estimates before a run from its particle counts (MiB;
    /// docs/design.md §6; none in reports written before it was recorded).
    #[serde(
        default,
        with = "real::option",
        skip_serializing_if = "Option::is_none"
    )]
    pub estimated_peak_mib: Option<f64>,
    /// This row's mean step against the same scene's 1-thread row.
    #[serde(with = "real::option")]
    pub speedup_vs_1_thread: Option<f64>,
    /// The trials' mean ms per step and their spread (none in version 0 reports).
    #[serde(default)]
    pub mean_ms_per_step_spread: Option<Spread>,
    /// The machines its trials ran on, `host (CPU model)` (empty in reports written before
    /// they were recorded); the speed-up and the extra-pass cost are left out when the runs
    /// they compare were timed on different machines.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub machines: Vec<String>,
    /// The largest share of CPU time the hypervisor stole during one of its trials (0-1;
    /// none in reports whose cases did not record it).
    #[serde(
        default,
        with = "real::option",
        skip_serializing_if = "Option::is_none"
    )]
    pub steal_max: Option<f64>,
    /// Each phase against the roofs of this thread count (empty in reports written before
    /// the phases were counted).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub roofline: Vec<PhaseRoofline>,
}

/// A case that did not give figures.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfFailure {
    /// Scene file.
    pub scene: String,
    /// Worker threads.
    pub threads: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// What went wrong.
    pub error: String,
}

/// `perf.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfReport {
    /// The schema version (0: written before versions were recorded).
    #[serde(default)]
    pub schema_version: u32,
    /// Solver spec.
    pub solver: String,
    /// Steps per run.
    pub steps: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// The second pass count (0: not measured).
    pub extra_passes: usize,
    /// Trials per case (1 in version 0 reports); each figure is the median over them.
    #[serde(default = "one")]
    pub repeat: usize,
    /// One row per scene and thread count.
    pub rows: Vec<PerfRow>,
    /// This machine's limits per thread count, measured in the cases' processes (none in
    /// reports written before they were measured).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub machine_limits: Vec<MachinePeaks>,
    /// Cases without figures.
    pub failures: Vec<PerfFailure>,
    /// Where and how (threads: the largest count used).
    pub metadata: Metadata,
}

fn one() -> usize {
    1
}
