//! What a caller of [`crate::Stepper::step_observed`] sees of each outer iteration:
//! the iterate, what the accelerator did, the work so far, and a view of the step's fixed
//! parts with which an iterate can be measured (its density error, the plain local/global
//! map's residual) outside the hot loop's buffers, for per-iteration studies (`pfbench
//! convergence`, `pfbench precision`).

use rayon::prelude::*;

use crate::activity::Activity;
use crate::constraint::{ConstraintSet, Projections};
use crate::density::densities;
use crate::metrics::percentile_in_place;
use crate::parallel::{deterministic_sum, max_and_finite};
use crate::scheme::{Scheme, bound_corrections};
use crate::solver::{GlobalSolver, InnerStats, PrepareContext, SolveError};
use crate::system::GlobalSystem;
use crate::{Vec3, WorkCount};

/// One outer iteration as [`crate::Stepper::step_observed`] shows it.
pub struct Observed<'a> {
    /// The outer iteration `k` (1-based).
    pub iteration: usize,
    /// The iterate `D(k)` as displacements from the step's start, in memory order.
    pub iterate: &'a [Vec3],
    /// Whether the accelerator restarted its schedule in this iteration.
    pub restarted: bool,
    /// The accelerator's rho after this iteration (none without an accelerator that has one).
    pub rho: Option<f64>,
    /// The step's counted work through this iteration, the neighbour search and the
    /// backend's preparation included (docs/design.md §5.12).
    pub work: WorkCount,
    /// The step's fixed parts.
    pub step: StepView<'a>,
}

/// The fixed parts of a step in progress: its start, its inertial target, its constraints
/// and its global system.
pub struct StepView<'a> {
    pub(crate) scheme: &'a Scheme,
    pub(crate) start: &'a [Vec3],
    pub(crate) target: &'a [Vec3],
    pub(crate) constraints: &'a ConstraintSet<'a>,
    pub(crate) system: &'a GlobalSystem<'a>,
}

/// The compression `max(rho_i / rho0 - 1, 0)` of an iterate over the fluid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DensityError {
    /// Its mean.
    pub mean: f64,
    /// Its 99th percentile.
    pub p99: f64,
    /// Its maximum.
    pub max: f64,
}

/// Buffers for measuring iterates (allocated once per study, not per iteration).
#[derive(Default)]
pub struct IterateScratch {
    positions: Vec<Vec3>,
    density: Vec<f64>,
    activity: Activity,
    projections: Projections,
    rhs: Vec<Vec3>,
    image: Vec<Vec3>,
}

impl IterateScratch {
    /// `G(D)` of the last [`StepView::plain_map`].
    pub fn image(&self) -> &[Vec3] {
        &self.image
    }
}

impl<'a> StepView<'a> {
    /// The particle spacing `d` (m), the unit of distances.
    pub fn spacing(&self) -> f64 {
        self.scheme.spacing()
    }

    /// The step's global system.
    pub fn system(&self) -> &'a GlobalSystem<'a> {
        self.system
    }

    /// The context a backend is prepared with for this step; `inertial` is a buffer for the
    /// inertial target's positions.
    pub fn context<'b>(&'b self, inertial: &'b mut Vec<Vec3>) -> PrepareContext<'b> {
        absolute(self.start, self.target, inertial);
        PrepareContext::new(self.system, self.start, inertial)
    }

    /// The density error of the iterate `x + d`, on the step's neighbourhoods (the
    /// end-of-step density error's definition, docs/design.md §5).
    pub fn density_error(&self, d: &[Vec3], scratch: &mut IterateScratch) -> DensityError {
        let c = self.constraints;
        absolute(self.start, d, &mut scratch.positions);
        let x = &scratch.positions;
        densities(
            x,
            c.mass,
            c.neighbours,
            c.boundary_x,
            c.psi,
            c.kernel,
            &mut scratch.density,
        );
        let rho0 = c.rest_density;
        let errors = &mut scratch.density;
        errors
            .par_iter_mut()
            .for_each(|rho| *rho = (*rho / rho0 - 1.0).max(0.0));
        let n = errors.len();
        let mean = if n > 0 {
            deterministic_sum(n, |i| errors[i]) / n as f64
        } else {
            0.0
        };
        let (max, finite) = max_and_finite(n, |i| errors[i]);
        let p99 = percentile_in_place(errors, 0.99);
        let nan_or = |v: f64| if finite { v } else { f64::NAN };
        DensityError {
            mean: nan_or(mean),
            p99: nan_or(p99),
            max: nan_or(max),
        }
    }

    /// The plain local/global map `G(d)` with `backend` (prepared on [`StepView::context`]):
    /// the local step at `x + d`, the right-hand side, the solve warm-started from `d` and
    /// the correction bound, as the step's own iteration does before any acceleration; the
    /// image is left in `scratch`. With an exact backend, `|G(d) - d|` is the fixed-point
    /// residual of `d` (docs/design.md §5.1, eq. 5.1b).
    pub fn plain_map(
        &self,
        backend: &mut dyn GlobalSolver,
        d: &[Vec3],
        scratch: &mut IterateScratch,
    ) -> Result<InnerStats, SolveError> {
        absolute(self.start, d, &mut scratch.positions);
        let s = &mut *scratch;
        let params = &self.scheme.projection;
        self.constraints
            .project(params, &s.positions, &mut s.activity, &mut s.projections);
        s.rhs.resize(d.len(), Vec3::zeros());
        self.system.rhs(self.target, d, &s.projections, &mut s.rhs);
        s.image.clear();
        s.image.extend_from_slice(d);
        let stats = backend.solve(self.system, &s.rhs, &mut s.image)?;
        if let Some(b) = self.scheme.max_correction {
            bound_corrections(self.target, &mut s.image, b * self.scheme.spacing());
        }
        Ok(stats)
    }
}

/// `out = x + d`.
fn absolute(x: &[Vec3], d: &[Vec3], out: &mut Vec<Vec3>) {
    out.clear();
    out.par_extend(x.par_iter().zip(d.par_iter()).map(|(x, d)| x + d));
}
