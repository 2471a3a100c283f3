//! `frontier.json`: per solver, formulation and stress axis, where the verdict of the
//! stability suite changes from stable to degraded and to diverged, found by bisection
//! (docs/design.md §5.5.1), with every probe.

use serde::{Deserialize, Serialize};

use super::metadata::Metadata;
use super::real;
use super::stability::{StabilityBounds, Verdict};

/// A stress axis: what it changes, in which scene, between which values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontierAxis {
    /// Its name (`time_step`).
    pub name: String,
    /// What its value is, with the unit.
    pub what: String,
    /// The suite scene it changes (a file stem).
    pub scene: String,
    /// The value at its easy end.
    #[serde(with = "real")]
    pub easy: f64,
    /// The value at its hard end.
    #[serde(with = "real")]
    pub hard: f64,
    /// `log`, `linear` or `integer`.
    pub scale: String,
}

/// Where one level of verdict begins along an axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontierEdge {
    /// `found` (a bracket), `at_easy_end`, `beyond_hard_end`, `failed` (the solver cannot
    /// run the scene) or `unfinished` (probes still to run).
    pub kind: String,
    /// The last value probed below the level (the frontier's safe side).
    #[serde(with = "real::option")]
    pub below: Option<f64>,
    /// The first value probed at the level.
    #[serde(with = "real::option")]
    pub at: Option<f64>,
}

/// One search line: a solver, formulation, axis and repeat.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Frontier {
    /// The axis's name.
    pub axis: String,
    /// The formulation.
    pub formulation: String,
    /// The solver spec.
    pub solver: String,
    /// The repeat (0: the scene's start; k: its start jittered with seed k).
    pub repeat: usize,
    /// Where it stops being stable (degraded or worse).
    pub unstable: FrontierEdge,
    /// Where it diverges.
    pub diverged: FrontierEdge,
    /// Whether a probe contradicted a single edge (stable past a non-stable one).
    pub non_monotone: bool,
}

/// One probe: a short run at one value of an axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrontierProbe {
    /// The case id (`cases/<id>/`).
    pub case: String,
    /// The axis's name.
    pub axis: String,
    /// The formulation.
    pub formulation: String,
    /// The solver spec.
    pub solver: String,
    /// The repeat.
    pub repeat: usize,
    /// The axis's value.
    #[serde(with = "real")]
    pub value: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// Why it is not stable.
    pub reason: String,
    /// Mean density error over the run's second half (fraction of rho0).
    #[serde(with = "real")]
    pub late_density_error: f64,
    /// The most particles outside the container at once.
    pub max_escaped: usize,
    /// The fastest particle over the scene's characteristic speed (eq. 5.3).
    #[serde(with = "real")]
    pub speed_ratio: f64,
    /// The share of steps at `K_max`.
    #[serde(with = "real")]
    pub kmax_share: f64,
    /// The interior density at the start (over rho0), where measured.
    #[serde(with = "real::option")]
    pub start_density: Option<f64>,
    /// Steps run.
    pub steps: usize,
}

/// `frontier.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FrontierReport {
    /// The schema version.
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The suite directory.
    pub suite: String,
    /// The verdicts' bounds.
    pub bounds: StabilityBounds,
    /// Simulated time per probe (s).
    #[serde(with = "real")]
    pub duration_s: f64,
    /// The widest bracket accepted, a fraction of its value.
    #[serde(with = "real")]
    pub width: f64,
    /// The jitter of a repeat's start (in d).
    #[serde(with = "real")]
    pub jitter_d: f64,
    /// The solvers, in order.
    pub solvers: Vec<String>,
    /// The formulations, in order.
    pub formulations: Vec<String>,
    /// The axes, in order.
    pub axes: Vec<FrontierAxis>,
    /// Every search line.
    pub frontiers: Vec<Frontier>,
    /// Every probe run.
    pub probes: Vec<FrontierProbe>,
}
