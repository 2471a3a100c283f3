//! `summary.json`: what one case measured (docs/design.md §7), written atomically as the
//! last file of its result directory, so that its presence marks the case complete.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::figures::RunFigures;
use super::machine_peaks::MachinePeaks;
use super::metadata::{MachineState, Metadata};
use super::plan::Case;
use super::precision::{BankState, PrecisionPoint};
use super::real;
use super::roofline::PhaseCounts;
use super::status::{RunStatus, StepOutcome};

/// The solver as resolved from its spec: every parameter written out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverInfo {
    /// The spec as given.
    pub spec: String,
    /// The backend name.
    pub backend: String,
    /// The backend's parameters.
    pub backend_params: BTreeMap<String, String>,
    /// The accelerator name, if any.
    pub accelerator: Option<String>,
    /// The accelerator's parameters.
    pub accelerator_params: BTreeMap<String, String>,
    /// Bytes the solver keeps per fluid particle beyond the step's own buffers (an
    /// accelerator's history), counted by the memory check; 0 in results written before.
    #[serde(default)]
    pub bytes_per_particle: u64,
}

/// One outer iteration of a logged step (`Task::Iterates`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct IteratePoint {
    /// The outer iteration `k` (1-based).
    pub iteration: usize,
    /// Wall time from the start of the step to the end of iteration `k` (ms): the neighbour
    /// search, the solver's preparation and k local/global iterations, logging excluded.
    #[serde(with = "real")]
    pub elapsed_ms: f64,
    /// `max_j |X_j(k) - X*_j| / d`.
    #[serde(with = "real")]
    pub error_d: f64,
    /// The increment `max_j |X_j(k) - X_j(k-1)| / d` after acceleration (none for `k = 1`
    /// and in reports written before it was logged).
    #[serde(default, with = "real::option")]
    pub increment_d: Option<f64>,
    /// Whether the accelerator restarted its schedule in iteration `k`.
    #[serde(default)]
    pub restarted: bool,
    /// The accelerator's rho after iteration `k` (none without one).
    #[serde(default, with = "real::option")]
    pub rho: Option<f64>,
}

/// The part of a summary that depends on the task.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "task")]
pub enum TaskOutput {
    /// A simulation: everything is in the figures and steps.csv.
    Simulate,
    /// The increment ratios `||e_k|| / ||e_k-1||` of the test step, k = 3..iterations.
    Probe {
        /// In iteration order.
        #[serde(with = "real::vec")]
        ratios: Vec<f64>,
    },
    /// The fixed point's step.
    FixedPoint {
        /// Outer iterations it ran.
        iterations: usize,
        /// Its last displacement, `max_j |X_j(K) - X_j(K-1)| / d`.
        #[serde(with = "real")]
        last_increment_d: f64,
        /// How its step ended.
        status: StepOutcome,
    },
    /// The logged iterations.
    Iterates {
        /// After each outer iteration.
        points: Vec<IteratePoint>,
        /// Why the log ended early (a solver failure), if it did.
        message: Option<String>,
    },
    /// The saved states, by time.
    Bank {
        /// Each state.
        states: Vec<BankState>,
    },
    /// A fixed point's search and its certificate.
    Certified {
        /// Outer iterations of the search.
        iterations: usize,
        /// The residual of the iterate kept (d).
        #[serde(with = "real")]
        residual_d: f64,
        /// Whether it is at most the bound.
        certified: bool,
        /// How the search's step ended.
        status: StepOutcome,
    },
    /// A measured step.
    Precision {
        /// After each outer iteration.
        points: Vec<PrecisionPoint>,
        /// Whether a certified fixed point gave the distances.
        certified: bool,
        /// Why the step ended early (a solver failure), if it did.
        message: Option<String>,
    },
    /// A timed run, then this machine's limits at its thread count.
    Perf {
        /// The memory bandwidth and floating-point throughput measured after the steps.
        peaks: MachinePeaks,
        /// The phases' counted work and the search's bound (none in summaries written
        /// before they were counted).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        counts: Option<PhaseCounts>,
    },
}

/// The fluid at the start of a run from a scene (docs/design.md §4's mass conventions).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FluidStart {
    /// Total fluid mass (kg).
    #[serde(with = "real")]
    pub mass_kg: f64,
    /// The mean density over the particles at least the kernel support inside their block
    /// on every side, over `rho0`; none without any.
    #[serde(with = "real::option")]
    pub interior_density: Option<f64>,
    /// How many particles that mean is over.
    pub interior_particles: usize,
}

/// `summary.json` of a case (and of `pfbench run`).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseSummary {
    /// The schema version of this file.
    pub schema_version: u32,
    /// The case as planned (none for `pfbench run`).
    pub case: Option<Case>,
    /// How it ended.
    pub status: RunStatus,
    /// Why it ended early.
    pub message: Option<String>,
    /// The scene's name.
    pub scene_name: String,
    /// Its file (none: built in).
    pub scene_file: Option<String>,
    /// The solver, every parameter resolved.
    pub solver: Option<SolverInfo>,
    /// The stop rule's tau (d).
    #[serde(with = "real")]
    pub tau: f64,
    /// The stop rule's `K_max`.
    pub max_iterations: usize,
    /// `--passes`: fixed outer passes per step (the stop rule bypassed), if given.
    pub fixed_passes: Option<usize>,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// The particle spacing d = 2r (m), the unit of tau and of the deviations.
    #[serde(with = "real")]
    pub spacing_m: f64,
    /// Building the start state (s).
    #[serde(with = "real")]
    pub build_s: f64,
    /// The fluid at the start, for a run from a scene (none from a saved state, and in
    /// summaries written before it was recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fluid_start: Option<FluidStart>,
    /// The figures of the steps done.
    pub figures: RunFigures,
    /// Peak resident memory of the process (MiB), when the case had a process of its own.
    #[serde(with = "real::option")]
    pub peak_rss_mib: Option<f64>,
    /// Where and how.
    pub metadata: Metadata,
    /// The machine around the case: host, governor, load before and after.
    #[serde(default)]
    pub machine: MachineState,
    /// The scene as run, every default resolved (kept as JSON: the scene format may
    /// change without making old summaries unreadable).
    pub scene: serde_json::Value,
    /// What the task produced besides the steps.
    pub output: TaskOutput,
}
