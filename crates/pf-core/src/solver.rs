//! The interface between the time step and a solver (docs/design.md §3): a global-solve backend,
//! prepared once per step from a read-only [`PrepareContext`] and called once per outer
//! iteration on the step's fixed [`GlobalSystem`], and an optional outer accelerator that
//! blends the backend's result with the previous iterates.

use crate::Vec3;
use crate::neighbours::Neighbours;
use crate::system::GlobalSystem;

/// What one global solve reports.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InnerStats {
    /// Inner iterations (1 for a direct solve).
    pub iterations: usize,
    /// Relative residual `|b - A x| / |b|` at return (0 for an exact solve; a Jacobi solve
    /// that stops at its iteration cap reports the residual before its last sweep).
    pub residual: f64,
    /// 3-vector reads of the solve: products, sweeps and vector updates (docs/design.md
    /// §5.12; [`GlobalSystem::apply_reads`] is one product's).
    pub reads: u64,
}

/// What a backend's once-per-step preparation reports.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PrepareStats {
    /// Stored entries of a factorisation (0 for backends without one).
    pub factor_entries: usize,
    /// Whether the symbolic analysis of the previous step was reused.
    pub symbolic_reused: bool,
    /// 3-vector reads of the preparation (docs/design.md §5.12; 0 for backends without one).
    pub reads: u64,
}

/// The cause of a backend failure, kept as the error's source.
pub type Cause = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Errors of a global solve.
#[derive(Debug, thiserror::Error)]
pub enum SolveError {
    /// A diagonal-only backend was given a coupled system.
    #[error("this backend solves diagonal systems only, not the '{0}' formulation")]
    NotDiagonal(&'static str),
    /// A stage of the backend failed (e.g. a factorisation); `source` is the library's error.
    #[error("{backend}: {stage}: {source}")]
    Backend {
        /// The backend's name.
        backend: &'static str,
        /// What it was doing, e.g. `numeric factorisation`.
        stage: &'static str,
        /// The underlying error.
        #[source]
        source: Cause,
    },
    /// The backend's memory need, predicted before any numeric work, exceeds its budget.
    #[error(
        "{backend}: the factor of this {unknowns}-unknown system needs {need_mib:.0} MiB, over \
         the budget of {budget_mib:.0} MiB (raise it with {backend}:budget_mib=N, or use an \
         iterative solver)"
    )]
    OverBudget {
        /// The backend's name (and spec key).
        backend: &'static str,
        /// Unknowns per coordinate.
        unknowns: usize,
        /// Predicted need (MiB).
        need_mib: f64,
        /// The budget (MiB).
        budget_mib: f64,
    },
    /// An iterative backend met a direction of non-positive (or non-finite) curvature
    /// `p . A p` while the column's residual was not zero: A is not SPD or the iterate is
    /// not finite.
    #[error(
        "{backend}: breakdown in inner iteration {iteration}: column {column} has curvature \
         p.Ap = {curvature:e} and preconditioned residual r.z = {residual:e}"
    )]
    Breakdown {
        /// The backend's name.
        backend: &'static str,
        /// The inner iteration (from 0).
        iteration: usize,
        /// The column (0, 1, 2 for x, y, z).
        column: usize,
        /// `p . A p` of that column.
        curvature: f64,
        /// `r . z` of that column.
        residual: f64,
    },
    /// `solve` was called before a successful `prepare` of the step.
    #[error("{backend}: solve called before the step's preparation")]
    NotPrepared {
        /// The backend's name.
        backend: &'static str,
    },
}

/// What a backend may read while preparing a step (Algorithm 1, after the neighbour search):
/// the step's global system with its neighbour lists, constraint weight and particle mass,
/// and the fluid's positions at the step's start and at the inertial target, all in the
/// fluid's memory order (the order of the system's unknowns).
#[derive(Clone, Copy)]
pub struct PrepareContext<'a> {
    system: &'a GlobalSystem<'a>,
    start_positions: &'a [Vec3],
    inertial_target: &'a [Vec3],
}

impl<'a> PrepareContext<'a> {
    /// The context of `system`, with the step's start positions `x` and inertial target
    /// `s = x + h v + h^2 g` (absolute positions, one per unknown).
    pub fn new(
        system: &'a GlobalSystem<'a>,
        start_positions: &'a [Vec3],
        inertial_target: &'a [Vec3],
    ) -> Self {
        debug_assert_eq!(start_positions.len(), system.dim());
        debug_assert_eq!(inertial_target.len(), system.dim());
        Self {
            system,
            start_positions,
            inertial_target,
        }
    }

    /// The step's global system.
    pub fn system(&self) -> &'a GlobalSystem<'a> {
        self.system
    }

    /// The step's neighbour lists (fixed for the step; they give the matrix pattern).
    pub fn neighbours(&self) -> &'a Neighbours {
        self.system.neighbours()
    }

    /// The constraint weight `w = h^2 k` (docs/design.md §2.8).
    pub fn weight(&self) -> f64 {
        self.system.weight()
    }

    /// The fluid particle mass `m`.
    pub fn mass(&self) -> f64 {
        self.system.mass()
    }

    /// Unknowns per coordinate (fluid particles).
    pub fn dim(&self) -> usize {
        self.system.dim()
    }

    /// Fluid positions `x` at the step's start.
    pub fn start_positions(&self) -> &'a [Vec3] {
        self.start_positions
    }

    /// The inertial target `s = x + h v + h^2 g`, where the neighbour search was done.
    pub fn inertial_target(&self) -> &'a [Vec3] {
        self.inertial_target
    }
}

/// A global-solve backend: solves `A X = b` for the three coordinates.
pub trait GlobalSolver: Send {
    /// Called once per time step, before its first solve (a direct solver factorises here).
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError>;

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
    /// Called at the start of every time step with the stop rule's tolerance `tau d` (m),
    /// the bound on its measure (docs/design.md §5.1).
    fn begin_step(&mut self, tolerance: f64);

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

    /// 3-vector reads of the last [`Accelerator::accelerate`] on `unknowns` unknowns
    /// (docs/design.md §5.12); by default the three iterates, read once.
    fn reads(&self, unknowns: usize) -> u64 {
        3 * unknowns as u64
    }

    /// Bytes the accelerator keeps per unknown beyond the step's own buffers (its history),
    /// counted by the memory check before a run (docs/design.md §6); none by default.
    fn bytes_per_unknown(&self) -> u64 {
        0
    }
}

/// A solver: a backend plus an optional accelerator, with the spec it was built from.
pub struct Solver {
    spec: String,
    backend: Box<dyn GlobalSolver>,
    accelerator: Option<Box<dyn Accelerator>>,
}

impl Solver {
    /// A solver of `backend` and `accelerator`, reported as `spec`.
    pub fn new(
        spec: impl Into<String>,
        backend: Box<dyn GlobalSolver>,
        accelerator: Option<Box<dyn Accelerator>>,
    ) -> Self {
        Self {
            spec: spec.into(),
            backend,
            accelerator,
        }
    }

    /// A solver without accelerator.
    pub fn plain(spec: impl Into<String>, backend: Box<dyn GlobalSolver>) -> Self {
        Self::new(spec, backend, None)
    }

    /// The spec string, as reported (e.g. `diagonal`).
    pub fn spec(&self) -> &str {
        &self.spec
    }

    /// Bytes the solver keeps per unknown beyond the step's own buffers: its accelerator's
    /// history (docs/design.md §6).
    pub fn bytes_per_unknown(&self) -> u64 {
        self.accelerator
            .as_ref()
            .map_or(0, |a| a.bytes_per_unknown())
    }

    /// The global-solve backend.
    pub fn backend(&self) -> &dyn GlobalSolver {
        self.backend.as_ref()
    }

    /// The global-solve backend, to prepare or solve with.
    pub fn backend_mut(&mut self) -> &mut dyn GlobalSolver {
        self.backend.as_mut()
    }

    /// The outer accelerator, if any.
    pub fn accelerator(&self) -> Option<&dyn Accelerator> {
        self.accelerator.as_deref()
    }

    /// The outer accelerator, if any, to drive.
    pub fn accelerator_mut(&mut self) -> Option<&mut dyn Accelerator> {
        match &mut self.accelerator {
            Some(a) => Some(a.as_mut()),
            None => None,
        }
    }

    /// Whether the solver has an outer accelerator.
    pub fn is_accelerated(&self) -> bool {
        self.accelerator.is_some()
    }
}
