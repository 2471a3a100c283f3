//! `stability.json`: a verdict per (case, formulation, solver) of the stability suite and
//! of the accelerator parameter grid (docs/design.md §5).

use serde::{Deserialize, Serialize};

use super::figures::RunFigures;
use super::metadata::Metadata;
use super::real;

/// A run's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// No NaN, no escape, density error under the bound, `K_max` rarely hit.
    Stable,
    /// Finite, but over the density bound, with escaped particles, or often at `K_max`.
    Degraded,
    /// NaN/Inf, a blown-up outer iteration, or a blow-up of the speed.
    Diverged,
    /// The solver could not run (e.g. `diagonal` on a coupled system, a refused factor).
    Failed,
    /// The run was interrupted before its last step with no blow-up in the steps it ran:
    /// too short to judge.
    Incomplete,
}

impl Verdict {
    /// The word in reports.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Degraded => "degraded",
            Verdict::Diverged => "diverged",
            Verdict::Failed => "failed",
            Verdict::Incomplete => "incomplete",
        }
    }

    /// Every verdict, in the legend's order.
    pub const ALL: [Verdict; 5] = [
        Verdict::Stable,
        Verdict::Degraded,
        Verdict::Diverged,
        Verdict::Failed,
        Verdict::Incomplete,
    ];
}

/// The bounds the verdicts use.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct StabilityBounds {
    /// Mean density error over the second half of the run.
    #[serde(with = "real")]
    pub max_density_error: f64,
    /// Share of steps at `K_max`.
    #[serde(with = "real")]
    pub max_kmax_share: f64,
    /// A speed above this many times the scene's characteristic speed is a blow-up.
    #[serde(with = "real")]
    pub blow_up_factor: f64,
}

/// One run of the suite.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityResult {
    /// The case (scene file stem).
    pub case: String,
    /// `selection` or `centered`.
    pub formulation: String,
    /// The solver spec.
    pub solver: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why (empty for stable).
    pub reason: String,
    /// Mean density error over the second half of the steps done.
    #[serde(with = "real")]
    pub late_density_error: f64,
    /// Share of steps at `K_max`.
    #[serde(with = "real")]
    pub kmax_share: f64,
    /// The run's figures.
    pub figures: RunFigures,
    /// Its steps.csv, relative to the output directory.
    pub steps_csv: String,
}

/// A case of the suite.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    /// The file stem.
    pub name: String,
    /// The file.
    pub file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Steps per run.
    pub steps: usize,
    /// The blow-up speed (m/s).
    #[serde(with = "real")]
    pub blow_up_speed: f64,
}

/// `stability.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityReport {
    /// The schema version (0: written before versions were recorded).
    #[serde(default)]
    pub schema_version: u32,
    /// Where and how.
    pub metadata: Metadata,
    /// The suite directory.
    pub suite: String,
    /// The bounds.
    pub bounds: StabilityBounds,
    /// The correction bound every run had (`--max-correction`, in d); none: the paper's
    /// unbounded method.
    #[serde(default)]
    pub max_correction: Option<f64>,
    /// The speed-gain bound every run had (`--max-speed-gain`, in d / h); none: unbounded.
    #[serde(default)]
    pub max_speed_gain: Option<f64>,
    /// The solvers, in column order.
    pub solvers: Vec<String>,
    /// The formulations run.
    pub formulations: Vec<String>,
    /// The cases.
    pub cases: Vec<CaseInfo>,
    /// Every case x formulation x solver.
    pub results: Vec<StabilityResult>,
    /// The accelerator grid (Chebyshev, then Anderson) on the base case, per formulation, in the order run.
    pub grid: Vec<StabilityResult>,
}

impl StabilityReport {
    /// The grid's specs, each once, in the order they ran.
    pub fn grid_specs(&self) -> Vec<&str> {
        let mut specs: Vec<&str> = Vec::new();
        for r in &self.grid {
            if !specs.contains(&r.solver.as_str()) {
                specs.push(&r.solver);
            }
        }
        specs
    }
}

/// The result of `case` in `formulation` with `solver`, if it ran.
pub fn find<'a>(
    results: &'a [StabilityResult],
    case: &str,
    formulation: &str,
    solver: &str,
) -> Option<&'a StabilityResult> {
    results
        .iter()
        .find(|r| r.case == case && r.formulation == formulation && r.solver == solver)
}
