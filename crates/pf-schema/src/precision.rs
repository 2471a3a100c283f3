//! The files of work-precision (docs/design.md §5.13): the bank's manifest (`bank.json`),
//! the per-iteration record of one measured step, and `precision.json`, every curve with
//! the equal-accuracy table and the performance and data profiles drawn from them.

use serde::{Deserialize, Serialize};

use super::metadata::Metadata;
use super::real;
use super::spread::Spread;
use super::status::StepOutcome;

/// One saved start state of a bank.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BankState {
    /// The time asked for (s).
    #[serde(with = "real")]
    pub requested_s: f64,
    /// The simulated time of the state: the start of the first step at or after it (s).
    #[serde(with = "real")]
    pub time_s: f64,
    /// Steps done before it.
    pub step: usize,
    /// Its file, relative to the bank's directory.
    pub file: String,
    /// The SHA-256 of the file (hex).
    pub sha256: String,
    /// Fluid particles.
    pub fluid_particles: usize,
}

/// The states of one scene in a bank.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BankScene {
    /// The scene's name.
    pub scene_name: String,
    /// Its file (none: built in).
    pub scene_file: Option<String>,
    /// The solver that ran it.
    pub solver: String,
    /// Its states, by time.
    pub states: Vec<BankState>,
    /// Why it ended before the last time, if it did.
    pub message: Option<String>,
}

/// `bank.json`: the manifest of a bank of start states.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BankReport {
    /// The schema version of this file.
    pub schema_version: u32,
    /// Where and how, the binary's commit among it.
    pub metadata: Metadata,
    /// The times asked for (s).
    #[serde(with = "real::vec")]
    pub times_s: Vec<f64>,
    /// The scenes.
    pub scenes: Vec<BankScene>,
}

/// Counted work (docs/design.md §5.12) as a report keeps it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CountedWork {
    /// Neighbour pairs found.
    pub neighbour_pairs: u64,
    /// Density sums of the local steps.
    pub density_sums: u64,
    /// Position updates of active constraints.
    pub projection_updates: u64,
    /// 3-vector reads of the local steps.
    pub local_reads: u64,
    /// 3-vector reads of the global steps.
    pub global_reads: u64,
    /// 3-vector reads of the backend's preparation.
    pub prepare_reads: u64,
    /// 3-vector reads of the accelerator's blends.
    pub accelerator_reads: u64,
    /// The one scalar (eq. 5.12a).
    pub units: u64,
}

impl From<pf_core::WorkCount> for CountedWork {
    fn from(w: pf_core::WorkCount) -> Self {
        Self {
            neighbour_pairs: w.neighbour_pairs,
            density_sums: w.density_sums,
            projection_updates: w.projection_updates,
            local_reads: w.local_reads,
            global_reads: w.global_reads,
            prepare_reads: w.prepare_reads,
            accelerator_reads: w.accelerator_reads,
            units: w.units(),
        }
    }
}

/// The accuracy of an iterate and the cost of reaching it (one outer iteration).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrecisionPoint {
    /// The outer iteration `k` (1-based).
    pub iteration: usize,
    /// Wall time of the step through iteration `k` (ms), the measurement left out.
    #[serde(with = "real")]
    pub wall_ms: f64,
    /// CPU time of the process (user + system) through iteration `k` (ms), the
    /// measurement left out.
    #[serde(with = "real")]
    pub cpu_ms: f64,
    /// Counted work through iteration `k`.
    pub work: CountedWork,
    /// Mean compression of the iterate (a fraction of rho0).
    #[serde(with = "real")]
    pub density_mean: f64,
    /// Its 99th percentile.
    #[serde(with = "real")]
    pub density_p99: f64,
    /// Its maximum.
    #[serde(with = "real")]
    pub density_max: f64,
    /// The plain map's residual `max_j |G(D)_j - D_j| / d` with the exact backend.
    #[serde(with = "real")]
    pub residual_d: f64,
    /// The RMS distance to the certified fixed point (d), where there is one.
    #[serde(with = "real::option")]
    pub distance_rms_d: Option<f64>,
    /// The largest distance to it (d).
    #[serde(with = "real::option")]
    pub distance_max_d: Option<f64>,
}

impl PrecisionPoint {
    /// Its cost by `measure` (ms, or work units).
    pub fn cost(&self, measure: CostMeasure) -> f64 {
        match measure {
            CostMeasure::Wall => self.wall_ms,
            CostMeasure::Cpu => self.cpu_ms,
            CostMeasure::Work => self.work.units as f64,
        }
    }

    /// Its accuracy by `measure`, if it has one (a distance needs a certified X*).
    pub fn accuracy(&self, measure: AccuracyMeasure) -> Option<f64> {
        match measure {
            AccuracyMeasure::Density => Some(self.density_mean),
            AccuracyMeasure::Distance => self.distance_rms_d,
        }
    }
}

/// The fixed point of one step, as its search ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The solver that searched for it.
    pub solver: String,
    /// The exact backend whose plain map certifies it.
    pub exact: String,
    /// The residual it had to reach (d).
    #[serde(with = "real")]
    pub bound_d: f64,
    /// Outer iterations of the search.
    pub iterations: usize,
    /// The residual of the best iterate, the one kept (d).
    #[serde(with = "real")]
    pub residual_d: f64,
    /// Whether that residual is at most the bound.
    pub certified: bool,
    /// How the search's step ended.
    pub status: StepOutcome,
}

/// One measured step: a solver on a problem, in one repeat.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PrecisionCurve {
    /// The problem's id ([`Problem::id`]).
    pub problem: String,
    /// The solver spec.
    pub solver: String,
    /// The repeat (0-based).
    pub repeat: usize,
    /// After each outer iteration.
    pub points: Vec<PrecisionPoint>,
    /// Why the curve ended early (a solver failure, a case that could not run), if it did.
    pub message: Option<String>,
}

/// One step to solve: a bank state under a formulation and a relaxation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// Its id (`<scene>@<time>/<formulation>/<relaxation>`).
    pub id: String,
    /// The scene's name.
    pub scene_name: String,
    /// The state's simulated time (s).
    #[serde(with = "real")]
    pub time_s: f64,
    /// The state's file, as the plan names it.
    pub state_file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// The global system's formulation.
    pub formulation: String,
    /// The local projection's relaxation.
    pub relaxation: String,
    /// Its fixed point's search, if it ran.
    pub fixed_point: Option<Certificate>,
    /// The plain exact iteration's contraction: the geometric mean of its residual ratios
    /// over the second half of its curve, if that solver ran.
    #[serde(with = "real::option")]
    pub contraction: Option<f64>,
}

/// A cost measure of the profiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CostMeasure {
    /// Wall time (ms).
    Wall,
    /// CPU time of the process (ms).
    Cpu,
    /// Counted work units (eq. 5.12a).
    Work,
}

impl CostMeasure {
    /// All three, in report order.
    pub const ALL: [CostMeasure; 3] = [CostMeasure::Wall, CostMeasure::Cpu, CostMeasure::Work];

    /// Its name in tables.
    pub fn label(self) -> &'static str {
        match self {
            CostMeasure::Wall => "wall ms",
            CostMeasure::Cpu => "CPU ms",
            CostMeasure::Work => "work units",
        }
    }
}

/// An accuracy measure of the targets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AccuracyMeasure {
    /// The mean density error (a fraction of rho0).
    Density,
    /// The RMS distance to the certified fixed point (d).
    Distance,
}

/// An accuracy target: a measure and a value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Target {
    /// Which accuracy.
    pub measure: AccuracyMeasure,
    /// The value to reach (at most).
    #[serde(with = "real")]
    pub value: f64,
}

/// One solver's cost to reach one target on one problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReachedCost {
    /// The solver spec.
    pub solver: String,
    /// Its group (solvers of one group compute the same iterates).
    pub group: usize,
    /// The first iteration that reaches the target (none: not within the curve).
    pub iteration: Option<usize>,
    /// Wall time to it over the repeats (ms).
    pub wall_ms: Option<Spread>,
    /// CPU time to it over the repeats (ms).
    pub cpu_ms: Option<Spread>,
    /// Counted work to it.
    pub work_units: Option<u64>,
    /// Whether its cost by the headline measure cannot be told from the best's.
    pub tied_with_best: bool,
}

impl ReachedCost {
    /// The median cost by `measure` (none: not reached).
    pub fn median_cost(&self, measure: CostMeasure) -> Option<f64> {
        match measure {
            CostMeasure::Wall => self.wall_ms.as_ref().map(|s| s.median),
            CostMeasure::Cpu => self.cpu_ms.as_ref().map(|s| s.median),
            CostMeasure::Work => self.work_units.map(|w| w as f64),
        }
    }
}

/// The equal-accuracy row of a problem and a target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EqualAccuracy {
    /// The problem's id.
    pub problem: String,
    /// The target.
    pub target: Target,
    /// Every solver, cheapest first by the headline measure, those that never reach it
    /// last.
    pub costs: Vec<ReachedCost>,
}

/// The share of problems a solver solves within each factor (a performance profile) or
/// within each budget (a data profile).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProfileCurve {
    /// The solver spec.
    pub solver: String,
    /// `(factor or budget, share of problems)`, by factor.
    pub points: Vec<(f64, f64)>,
}

impl ProfileCurve {
    /// The share at `x`: that of the last point at or below it (0 before the first).
    pub fn share_at(&self, x: f64) -> f64 {
        self.points
            .iter()
            .filter(|(p, _)| *p <= x * (1.0 + 1e-9))
            .map(|(_, y)| *y)
            .next_back()
            .unwrap_or(0.0)
    }
}

/// The performance and data profiles of one formulation under one cost measure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Profiles {
    /// The formulation.
    pub formulation: String,
    /// The cost measure.
    pub cost: CostMeasure,
    /// Problems counted: every (state, relaxation, target) pair.
    pub problems: usize,
    /// The performance profiles (factor f of the best cost, 1 to 100).
    pub performance: Vec<ProfileCurve>,
    /// The data profiles (budget in units of the problem's cheapest first iteration).
    pub data: Vec<ProfileCurve>,
}

/// Solvers whose accuracy curves agree on every problem of a formulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SolverGroup {
    /// The formulation.
    pub formulation: String,
    /// Its number within the formulation.
    pub group: usize,
    /// Its solvers.
    pub solvers: Vec<String>,
}

/// `precision.json`: work-precision over a bank of states.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PrecisionReport {
    /// The schema version of this file.
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The bank's manifest file.
    pub bank: String,
    /// `K_max` of every measured step.
    pub max_iterations: usize,
    /// Repeats of every measured step.
    pub repeats: usize,
    /// The cost measure the tables rank by.
    pub headline_cost: CostMeasure,
    /// The targets of the equal-accuracy table and the profiles.
    pub targets: Vec<Target>,
    /// The problems.
    pub problems: Vec<Problem>,
    /// The solver groups.
    pub groups: Vec<SolverGroup>,
    /// Every curve.
    pub curves: Vec<PrecisionCurve>,
    /// The equal-accuracy table.
    pub table: Vec<EqualAccuracy>,
    /// The profiles.
    pub profiles: Vec<Profiles>,
}
