//! The interface between the time step and a solver (DESIGN 3): a global-solve backend, called
//! once per outer iteration on the step's fixed [`GlobalSystem`], and an optional outer
//! accelerator that blends the backend's result with the previous iterates.

use crate::Vec3;
use crate::system::GlobalSystem;

/// What one global solve reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InnerStats {
    /// Inner iterations (1 for a direct solve).
    pub iterations: usize,
    /// Relative residual `|b - A x| / |b|` at return (0 for an exact solve; a Jacobi solve
    /// that stops at its iteration cap reports the residual before its last sweep).
    pub residual: f64,
}

/// What a backend's once-per-step preparation reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrepareStats {
    /// Stored entries of a factorisation (0 for backends without one).
    pub factor_entries: usize,
    /// Whether the symbolic analysis of the previous step was reused.
    pub symbolic_reused: bool,
}

/// Errors of a global solve.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum SolveError {
    /// A diagonal-only backend was given a coupled system.
    #[error("this backend solves diagonal systems only, not the '{0}' formulation")]
    NotDiagonal(&'static str),
    /// The backend could not proceed (factorisation failure, memory budget, breakdown).
    #[error("{0}")]
    Failed(String),
}

/// A global-solve backend: solves `A X = b` for the three coordinates.
pub trait GlobalSolver: Send {
    /// Called once per time step with that step's system, before its first solve (a direct
    /// solver factorises here).
    fn prepare(&mut self, system: &GlobalSystem) -> Result<PrepareStats, SolveError>;

    /// Solves `A x = b`; `x` holds the warm start (the current iterate) on entry.
    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError>;
}

/// An outer accelerator (e.g. Chebyshev): turns the global step's result into the next iterate.
pub trait Accelerator: Send {
    /// Called at the start of every time step.
    fn begin_step(&mut self);

    /// On entry `next` holds the global solve's `X~(k+1)`; on return the accelerated `X(k+1)`.
    /// `current` is `X(k)` and `previous` is `X(k-1)` (equal to `X(0)` when k = 0). Returns
    /// whether the accelerator restarted (dropped its momentum) in this iteration.
    fn accelerate(
        &mut self,
        k: usize,
        next: &mut [Vec3],
        current: &[Vec3],
        previous: &[Vec3],
    ) -> bool;

    /// The divergence safeguard's fall-back: no acceleration (omega = 1) for the rest of the
    /// time step.
    fn fall_back(&mut self);

    /// The spectral-radius estimate used in this step (fixed, or estimated online).
    fn rho(&self) -> Option<f64>;
}

/// A solver: a backend plus an optional accelerator, with the spec it was built from.
pub struct Solver {
    /// The spec string, as reported (e.g. `diagonal`).
    pub spec: String,
    /// The global-solve backend.
    pub backend: Box<dyn GlobalSolver>,
    /// The outer accelerator, if any.
    pub accelerator: Option<Box<dyn Accelerator>>,
}

impl Solver {
    /// A solver without accelerator.
    pub fn plain(spec: impl Into<String>, backend: Box<dyn GlobalSolver>) -> Self {
        Self {
            spec: spec.into(),
            backend,
            accelerator: None,
        }
    }
}
