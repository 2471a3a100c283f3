//! `convergence.json`: error against run time inside one time step, per solver, against
//! the reference fixed point `X*` (docs/design.md §5).

use serde::{Deserialize, Serialize};

use super::case::{IteratePoint, SolverInfo};
use super::metadata::Metadata;
use super::real;
use super::status::StepOutcome;

/// One solver's curve.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Curve {
    /// The solver.
    pub solver: SolverInfo,
    /// Why it stopped early (a solver failure), if it did.
    pub message: Option<String>,
    /// After each iteration.
    pub points: Vec<IteratePoint>,
}

/// The reference fixed point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FixedPoint {
    /// The solver.
    pub solver: String,
    /// Its tau.
    #[serde(with = "real")]
    pub tau: f64,
    /// Its `K_max`.
    pub max_iterations: usize,
    /// Outer iterations it ran.
    pub iterations: usize,
    /// Its last displacement, `max_j |X_j(K) - X_j(K-1)| / d`.
    #[serde(with = "real")]
    pub last_increment_d: f64,
    /// How its step ended (`converged`: a fixed point to tau; `max_iterations`: not).
    pub status: StepOutcome,
}

/// `convergence.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConvergenceReport {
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
    /// The studied step is the one after this many.
    pub step: usize,
    /// Outer iterations per solver.
    pub iterations: usize,
    /// The fixed point the errors are measured against.
    pub reference: FixedPoint,
    /// One per solver.
    pub curves: Vec<Curve>,
}
