//! Errors of setting up a simulation: a `Scheme` value out of its range, an
//! inconsistent or non-finite particle state, or a neighbour grid too large for the domain.
//! Library callers get these as values, never as panics (docs/design.md §6).

/// Why a simulation (or its neighbour search) cannot be set up.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum SetupError {
    /// A simulation whose estimated peak memory is more than the memory available.
    #[error(
        "{fluid} fluid and {boundary} boundary particles need about {estimate_gib:.1} GiB{} (docs/design.md §6), more than the {available_gib:.1} GiB left under {limit}: use a larger particle_radius or smaller fluid blocks, or free memory",
        solver_share(.solver_gib)
    )]
    MemoryBudget {
        /// Fluid particles.
        fluid: usize,
        /// Boundary particles.
        boundary: usize,
        /// The estimated peak (GiB).
        estimate_gib: f64,
        /// The part of it the solver keeps of its own, an accelerator's history (GiB).
        solver_gib: f64,
        /// The memory available (GiB).
        available_gib: f64,
        /// Which limit.
        limit: &'static str,
    },
    /// A scheme parameter outside its range.
    #[error("scheme field '{field}' = {value}: must be {expected}")]
    Scheme {
        /// The field path, e.g. `stiffness` or `time_step.min`.
        field: &'static str,
        /// The value given, as written by `{}`.
        value: String,
        /// The range it must lie in.
        expected: &'static str,
    },
    /// Fluid positions and velocities of different lengths.
    #[error("the fluid has {positions} positions but {velocities} velocities")]
    FluidLengths {
        /// Number of positions.
        positions: usize,
        /// Number of velocities.
        velocities: usize,
    },
    /// A saved state whose arrays do not fit together: ids that are not a permutation of
    /// the slots, or boundary weights not one per boundary particle.
    #[error("the saved state's {what}")]
    State {
        /// What does not fit.
        what: String,
    },
    /// A particle position or velocity that is NaN or infinite.
    #[error("{set} particle {index} has a non-finite {quantity}")]
    NonFinite {
        /// `fluid` or `boundary`.
        set: &'static str,
        /// `position` or `velocity`.
        quantity: &'static str,
        /// The particle's index in the given order.
        index: usize,
    },
    /// More particles in a set than its u32 indices count.
    #[error("{count} {set} particles, more than the {limit} the neighbour lists index")]
    TooManyParticles {
        /// `fluid` or `boundary`.
        set: &'static str,
        /// The particles given.
        count: usize,
        /// The most a set may hold.
        limit: usize,
    },
    /// The neighbour lists of the set-up would hold more pairs than they index.
    #[error(transparent)]
    Pairs(#[from] TooManyPairs),
    /// A neighbour search radius that is not a positive finite number.
    #[error("neighbour search radius {radius}: must be a positive finite number")]
    Radius {
        /// The radius given.
        radius: f64,
    },
    /// The uniform grid over the domain would hold too many cells.
    #[error(
        "the neighbour grid over the domain {min:?}..{max:?} with cells of {cell} m would need \
         {cells:.3e} cells, more than the limit of {limit}: is a particle far outside the container?"
    )]
    GridTooLarge {
        /// The domain's lower corner.
        min: [f64; 3],
        /// The domain's upper corner.
        max: [f64; 3],
        /// The cell size (the kernel support H).
        cell: f64,
        /// The cells the grid would need.
        cells: f64,
        /// The most cells a grid may have.
        limit: usize,
    },
}

/// The neighbour lists hold more pairs than their u32 offsets can index: the fluid is
/// packed far beyond rest density (a collapse), not a state to simulate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "{pairs} neighbour pairs, more than the {limit} the lists can index: the fluid has collapsed"
)]
pub struct TooManyPairs {
    /// The pairs found.
    pub pairs: u64,
    /// The most the lists hold.
    pub limit: u64,
}

/// The solver's share of a memory estimate, where it has one.
fn solver_share(solver_gib: &f64) -> String {
    if *solver_gib > 0.0 {
        format!(", {solver_gib:.1} GiB of them the solver's own")
    } else {
        String::new()
    }
}
