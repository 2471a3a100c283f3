//! One time step of Projective Fluids (docs/design.md §2.5, the paper's Algorithm 1): inertial target
//! with gravity applied once, one neighbour search, outer local/global iterations under the
//! common stop rule `max_j |X_j(k+1) - X_j(k)| < tau d` (capped at `K_max`), velocity update,
//! optional XSPH viscosity, and the next time step by CFL or a fixed `h`.
//!
//! The outer iterates are kept as displacements `D = X - x` from the step's start positions:
//! the global system is affine, so `A D = b(P) - A x` is the same gather with displacements in
//! place of positions, and `v = D / h` then carries no cancellation error of `(x + D) - x`.

use std::ops::ControlFlow;
use std::sync::Arc;

use rayon::prelude::*;

use crate::activity::Activity;
use crate::constraint::{ConstraintSet, Projections};
use crate::density::{boundary_psi, densities};
use crate::metrics::{StageCpu, StageTimer, StepRecord, StepStatus};
use crate::neighbours::{NeighbourSearch, Neighbours};
use crate::observe::{Observed, StepView};
use crate::parallel::{deterministic_sum, max_and_finite};
use crate::particles::permute;
use crate::scheme::{Scheme, StopMeasure, StopRule, TimeStepControl, bound_corrections};
use crate::setup::{SetupError, TooManyPairs};
use crate::solver::{
    Accelerator, GlobalSolver, InnerStats, PrepareContext, PrepareStats, SolveError, Solver,
};
use crate::system::{GlobalSystem, SystemBuffers};
use crate::walls::{self, Walls};
use crate::work_count::WorkCount;
use crate::{Aabb, Boundary, CubicSpline, Fluid, Region, Vec3};

/// Consecutive outer iterations of growing displacement that the divergence safeguard takes
/// as a blow-up once the displacement also exceeds the step's first one: the first time in a
/// step the accelerator falls back to omega = 1, the second time the step ends as diverged.
pub const GROWTH_LIMIT: usize = 5;

/// The room a grown neighbour grid leaves on every side, as a share of the size of what it
/// must hold along that axis (docs/design.md §2.6).
pub const GRID_HEADROOM: f64 = 0.25;

/// The most cells per particle a grown neighbour grid may have, beyond
/// [`GRID_CELLS_FLOOR`] (docs/design.md §2.6).
pub const GRID_CELLS_PER_PARTICLE: usize = 64;

/// A grown neighbour grid may always have this many cells (about 20 MB, a millisecond of
/// sorting per step), whatever the particle count.
pub const GRID_CELLS_FLOOR: usize = 1 << 20;

/// Errors of a time step.
#[derive(Debug, thiserror::Error)]
pub enum StepError {
    /// The global solver failed.
    #[error("global solve failed: {0}")]
    Solve(#[from] SolveError),
    /// The neighbour search found more pairs than its lists index.
    #[error("neighbour search: {0}")]
    Neighbours(#[from] TooManyPairs),
}

/// Work buffers of a step, kept between steps so that stepping does not allocate.
#[derive(Default)]
struct Work {
    /// Inertial target displacement `s - x = h v + h^2 g`.
    target: Vec<Vec3>,
    /// Absolute positions `x + D` of the current iterate (the local step's input); the
    /// inertial target `s` itself until the first outer iteration.
    positions: Vec<Vec3>,
    previous: Vec<Vec3>,
    current: Vec<Vec3>,
    next: Vec<Vec3>,
    rhs: Vec<Vec3>,
    projections: Projections,
    /// The local steps' proofs of inactivity (docs/design.md §2.7.1).
    activity: Activity,
    density: Vec<f64>,
    /// The end-of-step density errors, partly ordered for their 99th percentile.
    errors: Vec<f64>,
    ids: Vec<u32>,
    system: SystemBuffers,
}

/// Work buffers are scratch that every step refills: a clone starts with empty ones and
/// keeps only the last densities.
impl Clone for Work {
    fn clone(&self) -> Self {
        Self {
            density: self.density.clone(),
            ..Self::default()
        }
    }
}

/// The wall-time split of one step (docs/design.md §5).
#[derive(Clone, Copy, Default)]
struct StageTimers {
    neighbour: StageTimer,
    local: StageTimer,
    global: StageTimer,
    other: StageTimer,
}

/// What the outer iterations of one step did.
struct OuterOutcome {
    outer: usize,
    inner: usize,
    restarts: usize,
    safeguards: usize,
    failed_iteration: Option<usize>,
    /// Particles the correction bound held in the last iteration.
    bounded: usize,
    /// The last iteration's stop-rule quantity (eq. 5.1a or 5.1b) over `d`.
    residual: f64,
    status: StepStatus,
    /// The step's work so far (docs/design.md §5.12).
    work: WorkCount,
}

impl Default for OuterOutcome {
    fn default() -> Self {
        Self {
            outer: 0,
            inner: 0,
            restarts: 0,
            safeguards: 0,
            failed_iteration: None,
            bounded: 0,
            residual: 0.0,
            status: StepStatus::MaxIterations,
            work: WorkCount::default(),
        }
    }
}

/// The state at the end of a step: density error, speed and escapes.
struct EndOfStep {
    density_error_mean: f64,
    density_error_max: f64,
    density_error_p99: f64,
    max_speed: f64,
    escaped: usize,
    wall_contacts: usize,
    /// Particles whose speed the bound `max_speed_gain` held.
    speed_capped: usize,
}

/// A running simulation: the state, the fixed boundary and everything a step reuses. A clone
/// is a snapshot that continues exactly as the original would.
#[derive(Clone)]
pub struct Stepper {
    scheme: Scheme,
    kernel: CubicSpline,
    fluid: Fluid,
    boundary: Boundary,
    search: NeighbourSearch,
    neighbours: Neighbours,
    work: Work,
    steps: usize,
    time: f64,
    obstacles: Vec<Arc<dyn Region>>,
}

/// Everything the next step reads from a stepper, bit for bit (docs/design.md §2.12): the
/// fluid in its memory order with its ids, the boundary in grid order with its weights, the
/// neighbour grid's domain (it grows with fluid that leaves it), the time and the steps done.
/// Solver state (an accelerator's estimates) is not part of it.
#[derive(Clone, Debug, PartialEq)]
pub struct StartState {
    /// The fluid, in memory order.
    pub fluid: Fluid,
    /// The boundary, in the grid order of `domain`, with its `psi`.
    pub boundary: Boundary,
    /// The box the neighbour grid covers.
    pub domain: Aabb,
    /// Simulated time (s).
    pub time: f64,
    /// Steps done.
    pub steps: usize,
}

/// The first particle of `points` with a non-finite coordinate.
fn first_non_finite(points: &[Vec3]) -> Option<usize> {
    points.iter().position(|p| !p.iter().all(|c| c.is_finite()))
}

/// Checks that every fluid and boundary value is finite.
fn validate_state(fluid: &Fluid, boundary_x: &[Vec3]) -> Result<(), SetupError> {
    countable("fluid", fluid.x.len())?;
    countable("boundary", boundary_x.len())?;
    let checks = [
        ("fluid", "position", &fluid.x[..]),
        ("fluid", "velocity", &fluid.v[..]),
        ("boundary", "position", boundary_x),
    ];
    for (set, quantity, values) in checks {
        if let Some(index) = first_non_finite(values) {
            return Err(SetupError::NonFinite {
                set,
                quantity,
                index,
            });
        }
    }
    Ok(())
}

/// Refuses a particle set larger than its u32 indices (neighbour lists, sort orders) count.
fn countable(set: &'static str, count: usize) -> Result<(), SetupError> {
    if count > u32::MAX as usize {
        return Err(SetupError::TooManyParticles {
            set,
            count,
            limit: u32::MAX as usize,
        });
    }
    Ok(())
}

impl Stepper {
    /// A simulation of `fluid` inside the fixed boundary particles at `boundary_x`; sorts the
    /// boundary into its grid once (its order changes) and computes its `psi`. Refuses a
    /// scheme out of range, a non-finite particle, and a domain too large for the grid.
    pub fn new(
        scheme: Scheme,
        fluid: Fluid,
        mut boundary_x: Vec<Vec3>,
    ) -> Result<Self, SetupError> {
        scheme.validate()?;
        validate_state(&fluid, &boundary_x)?;
        let kernel = CubicSpline::new(scheme.support());
        let boxes = [
            scheme.container,
            Aabb::around(&fluid.x),
            Aabb::around(&boundary_x),
        ];
        let domain = boxes
            .into_iter()
            .flatten()
            .reduce(|a, b| a.union(&b))
            .unwrap_or(Aabb::new(Vec3::zeros(), Vec3::zeros()))
            .expanded(scheme.support());
        let mut search = NeighbourSearch::new(&domain, scheme.support())?;
        let order = search.sort_boundary(&boundary_x).to_vec();
        permute(&mut boundary_x, &order, &mut Vec::new());
        let psi = boundary_psi(&search, &boundary_x, scheme.rest_density, &kernel);
        let boundary = Boundary { x: boundary_x, psi };
        Ok(Self {
            scheme,
            kernel,
            fluid,
            boundary,
            search,
            neighbours: Neighbours::default(),
            work: Work::default(),
            steps: 0,
            time: 0.0,
            obstacles: Vec::new(),
        })
    }

    /// The simulation that goes on from `state` (from [`Stepper::start_state`] of a stepper
    /// with the same `scheme`): its next step is bitwise the step the saving stepper takes
    /// with the same solver. Refuses what [`Stepper::new`] refuses, and a boundary that is
    /// not in its domain's grid order.
    pub fn resume(scheme: Scheme, state: StartState) -> Result<Self, SetupError> {
        scheme.validate()?;
        validate_state(&state.fluid, &state.boundary.x)?;
        let mut search = NeighbourSearch::new(&state.domain, scheme.support())?;
        let order = search.sort_boundary(&state.boundary.x);
        if order.iter().enumerate().any(|(k, &o)| o as usize != k) {
            return Err(SetupError::State {
                what: "boundary is not in the grid order of its domain".into(),
            });
        }
        Ok(Self {
            kernel: CubicSpline::new(scheme.support()),
            scheme,
            fluid: state.fluid,
            boundary: state.boundary,
            search,
            neighbours: Neighbours::default(),
            work: Work::default(),
            steps: state.steps,
            time: state.time,
            obstacles: Vec::new(),
        })
    }

    /// Everything the next step reads (see [`StartState`]), to resume from.
    pub fn start_state(&self) -> StartState {
        StartState {
            fluid: self.fluid.clone(),
            boundary: self.boundary.clone(),
            domain: *self.search.domain(),
            time: self.time,
            steps: self.steps,
        }
    }

    /// The same simulation with solid obstacles: fluid particles a step carries inside one are
    /// put back out with `walls: collide` and count as escaped otherwise (their boundary
    /// particles must be part of the boundary given to [`Stepper::new`]).
    pub fn with_obstacles(mut self, obstacles: Vec<Arc<dyn Region>>) -> Self {
        self.obstacles = obstacles;
        self
    }

    /// The densities at the end of the last step, in the fluid's memory order.
    pub fn densities(&self) -> &[f64] {
        &self.work.density
    }

    /// The densities (eq. 2.4) at the fluid's present positions, in its memory order, from
    /// a neighbour search of their own (a start state's, before any step); the search's
    /// refusal if the lists would be too long.
    pub fn densities_now(&self) -> Result<Vec<f64>, TooManyPairs> {
        let mut search = self.search.clone();
        let mut x = self.fluid.x.clone();
        let order = search.sort_fluid(&x).to_vec();
        permute(&mut x, &order, &mut Vec::new());
        let mut nb = Neighbours::default();
        search.search(&x, &self.boundary.x, &mut nb)?;
        let (mass, b) = (self.scheme.particle_mass(), &self.boundary);
        let mut sorted = Vec::new();
        densities(&x, mass, &nb, &b.x, &b.psi, &self.kernel, &mut sorted);
        let mut out = vec![0.0; sorted.len()];
        for (&slot, rho) in order.iter().zip(sorted) {
            out[slot as usize] = rho;
        }
        Ok(out)
    }

    /// The parameters.
    pub fn scheme(&self) -> &Scheme {
        &self.scheme
    }

    /// The box the neighbour grid covers now (it grows with fluid that leaves it).
    pub fn grid_domain(&self) -> &Aabb {
        self.search.domain()
    }

    /// The fluid state (in memory order; use its `ids()` or `positions_by_id()` for stable
    /// output).
    pub fn fluid(&self) -> &Fluid {
        &self.fluid
    }

    /// The boundary particles (in the order of their grid cells).
    pub fn boundary(&self) -> &Boundary {
        &self.boundary
    }

    /// The neighbourhoods of the last step.
    pub fn neighbours(&self) -> &Neighbours {
        &self.neighbours
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps done so far.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The size of the next time step.
    pub fn next_h(&self) -> f64 {
        match self.scheme.time_step {
            TimeStepControl::Fixed(h) => h,
            TimeStepControl::Cfl { cfl, min, max } => {
                let (vmax, _) = max_and_finite(self.fluid.len(), |i| self.fluid.v[i].norm());
                if vmax > 0.0 {
                    (cfl * 0.4 * self.scheme.spacing() / vmax).clamp(min, max)
                } else {
                    max
                }
            }
        }
    }

    /// Replaces the outer stop rule (e.g. `tau = 0` and `K_max = N` for exactly N passes);
    /// refuses a negative or non-finite `tau` and `K_max = 0`.
    pub fn set_stop(&mut self, stop: StopRule) -> Result<(), SetupError> {
        stop.validate()?;
        self.scheme.stop = stop;
        Ok(())
    }

    /// Advances the simulation by one time step with `solver`.
    pub fn step(&mut self, solver: &mut Solver) -> Result<StepRecord, StepError> {
        self.step_observed(solver, &mut |_| ControlFlow::Continue(()))
    }

    /// [`Stepper::step`], calling `observe` after each outer iteration `k = 1, 2, ...` with
    /// the iterate `D(k)`, what the accelerator did, the work so far and a view of the step;
    /// `ControlFlow::Break` ends the iterations there (status [`StepStatus::Stopped`]) and
    /// the step finishes on `D(k)`.
    pub fn step_observed(
        &mut self,
        solver: &mut Solver,
        observe: &mut dyn FnMut(&Observed) -> ControlFlow<()>,
    ) -> Result<StepRecord, StepError> {
        let h = self.next_h();
        let mut timers = StageTimers::default();
        timers.other.time(|| self.prepare_targets(h));
        timers.neighbour.time(|| self.find_neighbours())?;
        let accelerated = solver.accelerator().is_some();
        timers.other.time(|| self.start_iterates(accelerated));
        let (prepared, outcome) = self.outer_loop(h, solver, &mut timers, observe);
        let outcome = outcome?;
        let end = timers.other.time(|| self.finish(h));
        self.steps += 1;
        self.time += h;
        let rho = solver.accelerator().and_then(|a| a.rho());
        Ok(self.record(h, &timers, prepared, outcome, rho, end))
    }

    /// Builds the step's global system at the neighbourhoods of the inertial target, prepares
    /// the backend on it, and runs the outer iterations; gives the system's buffers back to
    /// the work buffers. Returns the preparation's report and time (ms) and the outcome.
    fn outer_loop(
        &mut self,
        h: f64,
        solver: &mut Solver,
        timers: &mut StageTimers,
        observe: &mut dyn FnMut(&Observed) -> ControlFlow<()>,
    ) -> ((PrepareStats, StageTimer), Result<OuterOutcome, SolveError>) {
        let Self {
            scheme,
            kernel,
            fluid,
            boundary,
            neighbours,
            work,
            ..
        } = self;
        let mass = scheme.particle_mass();
        let system = timers.global.time(|| {
            GlobalSystem::new(
                scheme.formulation,
                h * h * scheme.stiffness,
                mass,
                neighbours,
                &boundary.psi,
                std::mem::take(&mut work.system),
            )
        });
        let context = PrepareContext::new(&system, &fluid.x, &work.positions);
        let mut start_work = WorkCount {
            neighbour_pairs: (neighbours.fluid.indices.len() + neighbours.boundary.indices.len())
                as u64,
            pairs_tested: neighbours.pairs_tested(),
            ..WorkCount::default()
        };
        let prepared = match prepare_backend(solver.backend_mut(), &context) {
            Ok(p) => p,
            Err(e) => {
                work.system = system.into_buffers();
                return ((PrepareStats::default(), StageTimer::default()), Err(e));
            }
        };
        if let Some(acc) = solver.accelerator_mut() {
            acc.begin_step(scheme.stop.tau * scheme.spacing());
        }
        let mut iteration = OuterIteration {
            scheme,
            start: &fluid.x,
            constraints: ConstraintSet {
                mass,
                rest_density: scheme.rest_density,
                kernel,
                neighbours,
                boundary_x: &boundary.x,
                psi: &boundary.psi,
            },
            system: &system,
            work,
        };
        start_work.prepare_reads = prepared.0.reads;
        let outcome = iteration.run(solver, timers, start_work, observe);
        work.system = system.into_buffers();
        (prepared, outcome)
    }

    /// The step's record from its parts (`prepared`: the backend's report and its time).
    fn record(
        &self,
        h: f64,
        timers: &StageTimers,
        (prepared, prepare): (PrepareStats, StageTimer),
        outcome: OuterOutcome,
        rho: Option<f64>,
        end: EndOfStep,
    ) -> StepRecord {
        StepRecord {
            step: self.steps,
            time: self.time,
            h,
            neighbour_ms: timers.neighbour.ms(),
            local_ms: timers.local.ms(),
            global_ms: timers.global.ms() + prepare.ms(),
            prepare_ms: prepare.ms(),
            cpu: StageCpu {
                neighbour_ms: timers.neighbour.cpu_ms(),
                local_ms: timers.local.cpu_ms(),
                global_ms: timers.global.cpu_ms() + prepare.cpu_ms(),
                other_ms: timers.other.cpu_ms(),
            },
            factor_entries: prepared.factor_entries,
            other_ms: timers.other.ms(),
            outer_iterations: outcome.outer,
            inner_iterations: outcome.inner,
            restarts: outcome.restarts,
            safeguards: outcome.safeguards,
            failed_iteration: outcome.failed_iteration,
            rho,
            stop_residual: outcome.residual,
            status: outcome.status,
            density_error_mean: end.density_error_mean,
            density_error_max: end.density_error_max,
            density_error_p99: end.density_error_p99,
            max_speed: end.max_speed,
            escaped: end.escaped,
            wall_contacts: end.wall_contacts,
            bounded_corrections: outcome.bounded,
            speed_capped: end.speed_capped,
            work: outcome.work,
        }
    }

    /// Sets the inertial target `s = x + h v + h^2 g` (gravity's only entry) as the
    /// displacement `s - x`, and the predicted positions `s`.
    fn prepare_targets(&mut self, h: f64) {
        let g = self.scheme.gravity * (h * h);
        let w = &mut self.work;
        w.target.clear();
        w.target
            .par_extend(self.fluid.v.par_iter().map(|v| v * h + g));
        absolute(&self.fluid.x, &w.target, &mut w.positions);
    }

    /// The step's one neighbour search, at the inertial target (Algorithm 1, line 2): sorts
    /// the fluid into the grid, then finds every neighbourhood.
    fn find_neighbours(&mut self) -> Result<(), TooManyPairs> {
        self.fit_grid();
        self.sort_fluid();
        self.search
            .search(&self.work.positions, &self.boundary.x, &mut self.neighbours)
    }

    /// Grows the neighbour grid when a predicted position lies outside it (docs/design.md
    /// §2.6: a scene without a container, or fluid the walls let pass), to the union with
    /// the fluid's box plus `GRID_HEADROOM` of its size on every side, so that a spreading
    /// fluid does not rebuild it every step; the boundary is sorted into the new grid. A
    /// grid of more than [`GRID_CELLS_PER_PARTICLE`] cells per particle (above
    /// [`GRID_CELLS_FLOOR`]) or than
    /// [`crate::neighbours::MAX_GRID_CELLS`]) is not built: the old one stays, and the
    /// points outside it are clamped into its border cells (correct, slower for them).
    fn fit_grid(&mut self) {
        let Some(fluid) = Aabb::around(&self.work.positions) else {
            return;
        };
        let domain = *self.search.domain();
        if domain.holds(&fluid) {
            return;
        }
        let united = domain.union(&fluid);
        let room = (united.max - united.min) * GRID_HEADROOM;
        let grown = Aabb::new(united.min - room, united.max + room);
        // A few strays must not buy a grid far larger than the particles need: beyond
        // GRID_CELLS_PER_PARTICLE cells per particle (and the floor) they stay clamped.
        let particles = self.fluid.len() + self.boundary.x.len();
        let cells = crate::grid::GridGeometry::cells_needed(&grown, self.scheme.support());
        if cells > (GRID_CELLS_PER_PARTICLE * particles).max(GRID_CELLS_FLOOR) as f64 {
            return;
        }
        let Ok(mut search) = NeighbourSearch::new(&grown, self.scheme.support()) else {
            return;
        };
        let order = search.sort_boundary(&self.boundary.x).to_vec();
        permute(&mut self.boundary.x, &order, &mut Vec::new());
        permute(&mut self.boundary.psi, &order, &mut Vec::new());
        self.search = search;
    }

    /// Sorts the fluid by the grid cell of its predicted position (the neighbour search's
    /// order), carrying the state and this step's target with it.
    fn sort_fluid(&mut self) {
        let order = self.search.sort_fluid(&self.work.positions);
        if order.iter().enumerate().all(|(k, &i)| k == i as usize) {
            return;
        }
        let w = &mut self.work;
        self.fluid.permute(order, &mut w.next, &mut w.ids);
        permute(&mut w.target, order, &mut w.next);
        permute(&mut w.positions, order, &mut w.next);
    }

    /// The start iterates `X(0) = X(-1) = s`, as displacements from `x`; `X(-1)` only for an
    /// accelerator, the one reader of the previous iterate (without one, the buffer is not
    /// kept: 24 bytes per particle less).
    fn start_iterates(&mut self, accelerated: bool) {
        let w = &mut self.work;
        if !accelerated {
            w.previous = Vec::new();
        }
        let previous = accelerated.then_some(&mut w.previous);
        let buffers = [&mut w.current, &mut w.next, &mut w.rhs].into_iter();
        for buffer in buffers.chain(previous) {
            buffer.clear();
            buffer.extend_from_slice(&w.target);
        }
    }

    /// `v = D / h`, `x = x + D`, the container's walls and the obstacles (docs/design.md
    /// §2.9), then XSPH viscosity; returns the mean and max density error, the max speed,
    /// the number of escaped particles and of those the walls or obstacles put back.
    fn finish(&mut self, h: f64) -> EndOfStep {
        let w = &mut self.work;
        let fluid = &mut self.fluid;
        let gain = self
            .scheme
            .max_speed_gain
            .map(|g| g * self.scheme.spacing() / h);
        let speed_capped = fluid
            .v
            .par_iter_mut()
            .zip(fluid.x.par_iter_mut())
            .zip(w.current.par_iter().zip(w.target.par_iter()))
            .map(|((v, x), (d, t))| {
                *v = d / h;
                *x += d;
                gain.map_or(0, |g| usize::from(cap_speed(v, t.norm() / h + g)))
            })
            .sum();
        let holders = walls::Holders {
            container: self.scheme.container.as_ref(),
            obstacles: &self.obstacles,
            clearance: walls::OBSTACLE_CLEARANCE * self.scheme.spacing(),
        };
        let wall_contacts = match self.scheme.walls {
            Walls::Collide => holders.hold(&mut fluid.x, &mut fluid.v),
            Walls::Pass => 0,
        };
        let mass = self.scheme.particle_mass();
        densities(
            &fluid.x,
            mass,
            &self.neighbours,
            &self.boundary.x,
            &self.boundary.psi,
            &self.kernel,
            &mut w.density,
        );
        if self.scheme.viscosity > 0.0 {
            xsph(
                self.scheme.viscosity,
                mass,
                &self.kernel,
                &self.neighbours,
                fluid,
                &w.density,
                &mut w.next,
            );
        }
        self.end_of_step(wall_contacts, speed_capped)
    }

    /// The density error `C_i = max(rho_i/rho0 - 1, 0)` (mean, 99th percentile and max),
    /// the max speed and the escaped particles of the state after [`Stepper::finish`]'s
    /// update.
    fn end_of_step(&mut self, wall_contacts: usize, speed_capped: usize) -> EndOfStep {
        let p99 = self.density_error_p99();
        let n = self.fluid.len();
        let (density, fluid) = (&self.work.density, &self.fluid);
        let rho0 = self.scheme.rest_density;
        let error = |i: usize| (density[i] / rho0 - 1.0).max(0.0);
        let mean = if n > 0 {
            deterministic_sum(n, error) / n as f64
        } else {
            0.0
        };
        let (max, finite) = max_and_finite(n, error);
        let (speed, speed_finite) = max_and_finite(n, |i| fluid.v[i].norm());
        let (container, obstacles) = (&self.scheme.container, &self.obstacles);
        let escaped = fluid
            .x
            .par_iter()
            .filter(|p| {
                container.as_ref().is_some_and(|b| !b.contains(p))
                    || obstacles.iter().any(|o| o.contains(p))
            })
            .count();
        let nan_or = |v: f64, ok: bool| if ok { v } else { f64::NAN };
        EndOfStep {
            density_error_mean: mean,
            density_error_max: nan_or(max, finite),
            density_error_p99: nan_or(p99, finite),
            max_speed: nan_or(speed, speed_finite),
            escaped,
            wall_contacts,
            speed_capped,
        }
    }
}

/// Scales `v` down to the speed `cap` if it is faster (docs/design.md eq. 2.18c); returns
/// whether it did.
fn cap_speed(v: &mut Vec3, cap: f64) -> bool {
    let speed = v.norm();
    if speed > cap {
        *v *= cap / speed;
        true
    } else {
        false
    }
}

impl Stepper {
    /// The 99th percentile of the end-of-step density error over the fluid, in a reused
    /// buffer.
    fn density_error_p99(&mut self) -> f64 {
        let rho0 = self.scheme.rest_density;
        let errors = &mut self.work.errors;
        errors.clear();
        errors.extend(self.work.density.iter().map(|d| (d / rho0 - 1.0).max(0.0)));
        crate::metrics::percentile_in_place(errors, 0.99)
    }
}

/// The backend's once-per-step preparation, timed on its own (part of the global time).
fn prepare_backend(
    backend: &mut dyn GlobalSolver,
    context: &PrepareContext<'_>,
) -> Result<(PrepareStats, StageTimer), SolveError> {
    let mut timer = StageTimer::default();
    let prepared = timer.time(|| backend.prepare(context))?;
    Ok((prepared, timer))
}

/// The outer local/global iterations of one step (Algorithm 1, line 3) on its fixed system,
/// with the iterates `D(k-1)`, `D(k)`, `D(k+1)` kept as displacements in `work`.
struct OuterIteration<'a> {
    scheme: &'a Scheme,
    /// The step's start positions `x`.
    start: &'a [Vec3],
    constraints: ConstraintSet<'a>,
    system: &'a GlobalSystem<'a>,
    work: &'a mut Work,
}

impl OuterIteration<'_> {
    /// Iterates until the common stop rule, `K_max`, a non-finite value or a blow-up.
    fn run(
        &mut self,
        solver: &mut Solver,
        timers: &mut StageTimers,
        work: WorkCount,
        observe: &mut dyn FnMut(&Observed) -> ControlFlow<()>,
    ) -> Result<OuterOutcome, SolveError> {
        let spacing = self.scheme.spacing();
        let tolerance = self.scheme.stop.tau * spacing;
        let mut out = OuterOutcome {
            work,
            ..OuterOutcome::default()
        };
        let mut guard = GrowthGuard::default();
        while out.outer < self.scheme.stop.max_iterations {
            timers.local.time(|| self.local_step(out.outer));
            let stats = timers
                .global
                .time(|| self.global_step(solver.backend_mut()))?;
            out.inner += stats.iterations;
            let advance = timers
                .other
                .time(|| self.accelerate(solver.accelerator_mut(), out.outer, tolerance));
            out.work += self.iteration_work(&stats, solver.accelerator());
            out.restarts += usize::from(advance.restarted);
            out.bounded = advance.bounded;
            out.outer += 1;
            let flow = observe(&Observed {
                iteration: out.outer,
                iterate: &self.work.current,
                restarted: advance.restarted,
                rho: solver.accelerator().and_then(|a| a.rho()),
                work: out.work,
                step: StepView {
                    scheme: self.scheme,
                    start: self.start,
                    target: &self.work.target,
                    constraints: &self.constraints,
                    system: self.system,
                },
            });
            out.residual = advance.change / spacing;
            if out.stops(advance.change, advance.finite, tolerance) {
                break;
            }
            if flow.is_break() {
                out.status = StepStatus::Stopped;
                break;
            }
            if out.safeguard(&mut guard, solver.accelerator_mut(), advance.increment) {
                break;
            }
        }
        Ok(out)
    }

    /// The work of the outer iteration just done: its local step's, its right-hand side's
    /// and solve's (`stats`), and its blend's (docs/design.md §5.12).
    fn iteration_work(
        &self,
        stats: &InnerStats,
        accelerator: Option<&dyn Accelerator>,
    ) -> WorkCount {
        let n = self.work.current.len();
        WorkCount {
            global_reads: self.system.rhs_reads() + stats.reads,
            accelerator_reads: accelerator.map_or(0, |a| a.reads(n)),
            ..self.work.projections.work()
        }
    }

    /// The local step: projects every constraint of the iterate `x + D(k)`.
    fn local_step(&mut self, k: usize) {
        let w = &mut *self.work;
        if k > 0 {
            absolute(self.start, &w.current, &mut w.positions);
        }
        let (params, x) = (&self.scheme.projection, &w.positions);
        self.constraints
            .project(params, x, &mut w.activity, &mut w.projections)
    }

    /// The global step: `A D~(k+1) = b(P) - A x`, warm-started from `D(k)`.
    fn global_step(&mut self, backend: &mut dyn GlobalSolver) -> Result<InnerStats, SolveError> {
        let w = &mut *self.work;
        self.system
            .rhs(&w.target, &w.current, &w.projections, &mut w.rhs);
        w.next.copy_from_slice(&w.current);
        backend.solve(self.system, &w.rhs, &mut w.next)
    }

    /// The acceleration (if any) of `D~(k+1)` into `D(k+1)`, then the shift of the iterates.
    /// Under [`StopMeasure::Residual`] an iterate whose plain residual `|D~(k+1) - D(k)|` is
    /// already below `tolerance` is left unaccelerated: the step ends on `G(X(k))`.
    fn accelerate(
        &mut self,
        accelerator: Option<&mut dyn Accelerator>,
        k: usize,
        tolerance: f64,
    ) -> Advance {
        let w = &mut *self.work;
        let n = w.current.len();
        let bound = self
            .scheme
            .max_correction
            .map(|b| b * self.scheme.spacing());
        let mut bounded = bound.map_or(0, |b| bound_corrections(&w.target, &mut w.next, b));
        let has_accelerator = accelerator.is_some();
        let residual = self.scheme.stop.measure == StopMeasure::Residual && tolerance > 0.0;
        let plain = (residual && has_accelerator)
            .then(|| max_and_finite(n, |j| (w.next[j] - w.current[j]).norm()));
        let settled = plain.is_some_and(|(r, finite)| finite && r < tolerance);
        let accelerated = !settled && accelerator.is_some();
        let restarted = !settled
            && accelerator
                .is_some_and(|acc| acc.accelerate(k, &mut w.next, &w.current, &w.previous));
        if let Some(b) = bound.filter(|_| accelerated) {
            bounded = bound_corrections(&w.target, &mut w.next, b);
        }
        let (current, next) = (&w.current, &w.next);
        let (increment, finite) = max_and_finite(n, |j| (next[j] - current[j]).norm());
        if has_accelerator {
            std::mem::swap(&mut w.previous, &mut w.current);
        }
        std::mem::swap(&mut w.current, &mut w.next);
        let (change, plain_finite) = plain.unwrap_or((increment, finite));
        Advance {
            change,
            increment,
            finite: finite && plain_finite,
            restarted,
            bounded,
        }
    }
}

/// What one outer iteration's acceleration and shift found.
struct Advance {
    /// The stop rule's quantity (eq. 5.1a or 5.1b).
    change: f64,
    /// `max_j |D_j(k+1) - D_j(k)|`, the increment the divergence safeguard watches.
    increment: f64,
    /// Whether the iterate (and the plain residual, if measured) is finite.
    finite: bool,
    /// Whether the accelerator restarted.
    restarted: bool,
    /// Particles the correction bound moved (in the iteration's last application).
    bounded: usize,
}

impl OuterOutcome {
    /// The stop test after iteration `outer`: a non-finite iterate, or the common rule
    /// (the measured change below `tau d`) met.
    fn stops(&mut self, displacement: f64, finite: bool, tolerance: f64) -> bool {
        if !finite {
            self.status = StepStatus::NonFinite;
            self.residual = f64::NAN;
            self.failed_iteration = Some(self.outer);
            true
        } else if displacement < tolerance {
            self.status = StepStatus::Converged;
            true
        } else {
            false
        }
    }

    /// The divergence safeguard: on a blow-up the accelerator falls back to omega = 1 the
    /// first time; without one (or the second time) the step ends as diverged.
    fn safeguard(
        &mut self,
        guard: &mut GrowthGuard,
        accelerator: Option<&mut dyn Accelerator>,
        displacement: f64,
    ) -> bool {
        let Some(began) = guard.blow_up(self.outer, displacement) else {
            return false;
        };
        self.safeguards += 1;
        match accelerator.filter(|_| !guard.fell_back) {
            Some(acc) => {
                acc.fall_back();
                guard.fell_back = true;
                false
            }
            None => {
                self.status = StepStatus::Diverged;
                self.failed_iteration = Some(began);
                true
            }
        }
    }
}

/// The divergence safeguard's memory within a step: the first and the last displacement and
/// how many iterations in a row it grew.
#[derive(Default)]
struct GrowthGuard {
    first: f64,
    last: f64,
    growing: usize,
    /// The accelerator was switched off in this step.
    fell_back: bool,
}

impl GrowthGuard {
    /// Records iteration `k`'s displacement; after [`GROWTH_LIMIT`] growths in a row to above
    /// the first displacement returns the iteration where the growth began (and starts
    /// counting again).
    fn blow_up(&mut self, k: usize, displacement: f64) -> Option<usize> {
        if k == 1 {
            self.first = displacement;
        }
        self.growing = if k > 1 && displacement > self.last {
            self.growing + 1
        } else {
            0
        };
        self.last = displacement;
        if self.growing >= GROWTH_LIMIT && displacement > self.first {
            self.growing = 0;
            Some(k - GROWTH_LIMIT)
        } else {
            None
        }
    }
}

/// `out = x + d`: absolute positions of a displacement iterate.
fn absolute(x: &[Vec3], d: &[Vec3], out: &mut Vec<Vec3>) {
    out.clear();
    out.par_extend(x.par_iter().zip(d.par_iter()).map(|(x, d)| x + d));
}

/// XSPH viscosity: `v_i += c sum_j (m / rho_j) (v_j - v_i) W_ij`, with `scratch` for the new
/// velocities.
fn xsph(
    c: f64,
    mass: f64,
    kernel: &CubicSpline,
    neighbours: &Neighbours,
    fluid: &mut Fluid,
    density: &[f64],
    scratch: &mut Vec<Vec3>,
) {
    let (x, v) = (&fluid.x, &fluid.v);
    scratch.clear();
    scratch.par_extend((0..fluid.len()).into_par_iter().map(|i| {
        let correction: Vec3 = neighbours
            .fluid
            .row(i)
            .iter()
            .map(|&j| {
                let j = j as usize;
                (v[j] - v[i]) * (mass / density[j] * kernel.w((x[i] - x[j]).norm()))
            })
            .sum();
        v[i] + correction * c
    }));
    std::mem::swap(&mut fluid.v, scratch);
}

#[cfg(test)]
mod tests {
    use super::{GROWTH_LIMIT, GrowthGuard, countable};
    use crate::SetupError;

    #[test]
    fn a_set_beyond_u32_indices_is_refused() {
        assert!(countable("fluid", u32::MAX as usize).is_ok());
        match countable("boundary", u32::MAX as usize + 1) {
            Err(SetupError::TooManyParticles { set, count, .. }) => {
                assert_eq!((set, count), ("boundary", u32::MAX as usize + 1));
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn safeguard_fires_only_on_sustained_growth_above_the_first_displacement() {
        // Growing for GROWTH_LIMIT iterations, but still below the first displacement: a slow
        // start, not a blow-up.
        let mut guard = GrowthGuard::default();
        let slow = [1.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7];
        assert!(
            slow.iter()
                .enumerate()
                .all(|(k, &d)| guard.blow_up(k + 1, d).is_none())
        );
        // Growing past the first: reported at the iteration where the growth began.
        let mut guard = GrowthGuard::default();
        let blow_up = [1.0, 0.5, 0.8, 1.2, 2.0, 4.0, 8.0];
        let fired: Vec<Option<usize>> = blow_up
            .iter()
            .enumerate()
            .map(|(k, &d)| guard.blow_up(k + 1, d))
            .collect();
        assert_eq!(fired[..6], [None; 6]);
        assert_eq!(fired[6], Some(7 - GROWTH_LIMIT));
        // One shrinking iteration resets the count.
        let mut guard = GrowthGuard::default();
        let wobble = [1.0, 2.0, 3.0, 4.0, 5.0, 4.5, 6.0, 7.0, 8.0, 9.0];
        assert!(
            wobble
                .iter()
                .enumerate()
                .all(|(k, &d)| guard.blow_up(k + 1, d).is_none())
        );
    }
}
