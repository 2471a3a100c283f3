//! `table.json`: what `compare` measured (docs/design.md §5, §7): per scene a reference run
//! and every (solver, tau) run with its artifact verdict.

use serde::{Deserialize, Serialize};

use super::case::SolverInfo;
use super::figures::RunFigures;
use super::metadata::Metadata;
use super::plan::SceneOverrides;
use super::real;
use super::spread::Spread;
use super::status::RunStatus;

/// The artifact bounds (docs/design.md §5).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Bounds {
    /// Largest mean density error of any step (fraction).
    #[serde(with = "real")]
    pub max_density_error: f64,
    /// Largest mean final deviation from the reference (d).
    #[serde(with = "real")]
    pub max_deviation_d: f64,
}

/// The per-step series a plot needs.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct StepSeries {
    /// Simulated time at the end of each step (s).
    #[serde(with = "real::vec")]
    pub time_s: Vec<f64>,
    /// Wall time of each step (ms).
    #[serde(with = "real::vec")]
    pub total_ms: Vec<f64>,
    /// Outer iterations of each step.
    pub outer_iterations: Vec<usize>,
}

/// A window of simulated time of one run (docs/design.md §5: phases).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Phase {
    /// Start of the window (s).
    #[serde(with = "real")]
    pub start_s: f64,
    /// End of the window (s).
    #[serde(with = "real")]
    pub end_s: f64,
    /// Steps that ended in it.
    pub steps: usize,
    /// Mean wall time of those steps (ms; warm-up steps included).
    #[serde(with = "real")]
    pub mean_ms_per_step: f64,
    /// Mean outer iterations per step.
    #[serde(with = "real")]
    pub outer_iterations_per_step: f64,
    /// Steps at `K_max`.
    pub steps_at_max_iterations: usize,
    /// Mean over its steps of the mean density error.
    #[serde(with = "real")]
    pub density_error_mean: f64,
    /// Most escaped particles in a step.
    pub max_escaped: usize,
    /// Particles the container's walls put back, summed over its steps.
    #[serde(default)]
    pub wall_contacts: usize,
    /// Largest speed (m/s).
    #[serde(with = "real")]
    pub max_speed_m_s: f64,
}

/// How well the reference run converged: a reference is only a reference if it did.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct ReferenceConvergence {
    /// Its tau (d).
    #[serde(with = "real")]
    pub tau: f64,
    /// Its steps.
    pub steps: usize,
    /// Its steps that ended at `K_max` instead of meeting tau.
    pub steps_at_max_iterations: usize,
    /// Median over its steps of the last outer increment `max_j |X_j(K) - X_j(K-1)| / d`.
    #[serde(with = "real")]
    pub last_increment_median_d: f64,
    /// Largest last increment of a step (d).
    #[serde(with = "real")]
    pub last_increment_max_d: f64,
}

impl ReferenceConvergence {
    /// Every step met its tau.
    pub fn converged(&self) -> bool {
        self.steps > 0 && self.steps_at_max_iterations == 0
    }
}

/// The timing of a configuration over its repeated trials.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Timing {
    /// Mean ms per step (after warm-up) of each trial, and their spread.
    pub mean_ms_per_step: Spread,
    /// Each trial's mean CPU time of the process per step (ms, every thread), and their
    /// spread (none in reports whose cases did not record it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cpu_ms_per_step: Option<Spread>,
    /// The machines its trials ran on, `host (CPU model)`, sorted, each once (empty in
    /// reports written before they were recorded: one machine).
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
}

/// One run of a comparison.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunResult {
    /// The solver, every parameter resolved.
    pub solver: SolverInfo,
    /// The stop tolerance.
    #[serde(with = "real")]
    pub tau: f64,
    /// `K_max`.
    pub max_iterations: usize,
    /// How it ended.
    pub status: RunStatus,
    /// Why it ended early.
    pub message: Option<String>,
    /// The aggregated figures.
    pub figures: RunFigures,
    /// Mean final distance of the particles from the reference run's (d); none if either
    /// run ended early.
    #[serde(with = "real::option")]
    pub final_deviation_d: Option<f64>,
    /// Largest final distance of a particle from the reference run's (d).
    #[serde(with = "real::option")]
    pub final_deviation_max_d: Option<f64>,
    /// What makes it not artifact-free (empty: artifact-free).
    pub artifacts: Vec<String>,
    /// Its steps.csv, relative to the comparison directory.
    pub steps_csv: String,
    /// Per-step figures for the plots.
    pub series: StepSeries,
    /// The timing over the repeated trials (none in version 0 reports: one trial).
    #[serde(default)]
    pub timing: Option<Timing>,
    /// The run cut into windows of simulated time.
    #[serde(default)]
    pub phases: Vec<Phase>,
    /// Its deviation verdict rests on a reference that did not converge.
    #[serde(default)]
    pub judged_by_unconverged_reference: bool,
    /// The first step faster than the scene's blow-up speed (none: never; and in reports
    /// written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blow_up: Option<BlowUp>,
}

/// A speed blow-up (docs/design.md §5): the first step whose fastest particle exceeded
/// `BLOW_UP_FACTOR` times the scene's characteristic speed.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct BlowUp {
    /// The step.
    pub step: usize,
    /// Its largest speed (m/s).
    #[serde(with = "real")]
    pub speed_m_s: f64,
    /// The limit (m/s).
    #[serde(with = "real")]
    pub limit_m_s: f64,
}

impl RunResult {
    /// No artifact (docs/design.md §5).
    pub fn artifact_free(&self) -> bool {
        self.artifacts.is_empty()
    }

    /// The table's figure: the median over trials of the mean ms per step (the one trial's
    /// mean in version 0 reports).
    pub fn ms_per_step(&self) -> f64 {
        self.timing
            .as_ref()
            .map_or(self.figures.mean_ms_per_step, |t| t.mean_ms_per_step.median)
    }

    /// The largest share of CPU time stolen during one of its trials (none where unrecorded).
    pub fn steal_max(&self) -> Option<f64> {
        self.timing.as_ref().and_then(|t| t.steal_max)
    }

    /// The interval the ranking compares: the bootstrap 95% interval of that median (the
    /// one value in version 0 reports).
    pub fn ms_interval(&self) -> (f64, f64) {
        self.timing.as_ref().map_or(
            (self.figures.mean_ms_per_step, self.figures.mean_ms_per_step),
            |t| (t.mean_ms_per_step.ci_low, t.mean_ms_per_step.ci_high),
        )
    }

    /// The trials its timing rests on (one in version 0 reports).
    pub fn trials(&self) -> usize {
        self.timing
            .as_ref()
            .map_or(1, |t| t.mean_ms_per_step.values.len())
    }
}

/// The fastest artifact-free run of a scene and the runs it cannot be told apart from.
pub struct Ranking<'a> {
    /// The fastest, when its interval lies clear of every other's (bold in Table 1).
    pub winner: Option<&'a RunResult>,
    /// The fastest and those whose interval overlaps its interval, when there is no clear
    /// winner (marked tied).
    pub tied: Vec<&'a RunResult>,
}

/// One scene of a comparison.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneResult {
    /// The scene's name.
    pub name: String,
    /// Its file (none: built in).
    pub file: Option<String>,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// The tolerances run; the table uses the first.
    #[serde(with = "real::vec")]
    pub taus: Vec<f64>,
    /// The reference run (none with `--reference none`).
    pub reference: Option<RunResult>,
    /// Every (tau, solver) run.
    pub runs: Vec<RunResult>,
    /// The scene as run, every default resolved.
    pub scene: serde_json::Value,
    /// How well the reference converged (none in version 0 reports).
    #[serde(default)]
    pub reference_convergence: Option<ReferenceConvergence>,
    /// Trials per configuration of this scene (none: the report's `repeat`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat: Option<usize>,
}

impl SceneResult {
    /// The runs at the table's tolerance, in solver order.
    pub fn table_runs(&self) -> impl Iterator<Item = &RunResult> {
        let tau = self.taus.first().copied().unwrap_or(f64::NAN);
        self.runs.iter().filter(move |r| r.tau == tau)
    }

    /// The fastest artifact-free run at the table's tolerance (by the table's figure).
    pub fn fastest_artifact_free(&self) -> Option<&RunResult> {
        self.table_runs()
            .filter(|r| r.artifact_free())
            .min_by(|a, b| a.ms_per_step().total_cmp(&b.ms_per_step()))
    }

    /// The machines the table's runs were timed on (more than one: no winner is declared).
    pub fn machines(&self) -> Vec<&str> {
        super::metadata::distinct(
            self.table_runs()
                .filter_map(|r| r.timing.as_ref())
                .flat_map(|t| t.machines.iter().map(String::as_str)),
        )
    }

    /// The winner, or the runs tied with the fastest: an interval overlapping the fastest's;
    /// neither when the fastest has one trial (one timing cannot be told from noise) or when
    /// the runs were timed on more than one machine (host or CPU model).
    pub fn ranking(&self) -> Ranking<'_> {
        let one_machine = self.machines().len() <= 1;
        let best = self
            .fastest_artifact_free()
            .filter(|b| b.trials() > 1 && one_machine);
        let Some(best) = best else {
            return Ranking {
                winner: None,
                tied: Vec::new(),
            };
        };
        let (lo, hi) = best.ms_interval();
        let tied: Vec<&RunResult> = self
            .table_runs()
            .filter(|r| r.artifact_free())
            .filter(|r| {
                let (a, b) = r.ms_interval();
                a <= hi && lo <= b
            })
            .collect();
        match tied.len() {
            1 => Ranking {
                winner: Some(best),
                tied: Vec::new(),
            },
            _ => Ranking { winner: None, tied },
        }
    }
}

/// `table.json`: everything a comparison measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CompareReport {
    /// The schema version (0: written before versions were recorded).
    #[serde(default)]
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// Steps per run.
    pub steps: usize,
    /// Warm-up steps left out of the timings.
    pub warmup: usize,
    /// The solver specs, in table order.
    pub solvers: Vec<String>,
    /// The artifact bounds.
    pub bounds: Bounds,
    /// Trials per configuration (1 in version 0 reports).
    #[serde(default = "one")]
    pub repeat: usize,
    /// Simulated time each run covers, when it was set instead of a step count (s).
    #[serde(default, with = "real::option")]
    pub duration_s: Option<f64>,
    /// The width of the phase windows (s).
    #[serde(default, with = "real::option")]
    pub phase_window_s: Option<f64>,
    /// What every scene was changed in (time-step control, relaxation, formulation).
    #[serde(default)]
    pub overrides: SceneOverrides,
    /// Per scene.
    pub scenes: Vec<SceneResult>,
}

fn one() -> usize {
    1
}
