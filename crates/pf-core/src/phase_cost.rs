//! The floating-point operations and the bytes of each phase of a time step, from its counted
//! work (docs/design.md §5.14's counting rule, built on §5.12's counts): the arithmetic the
//! roofline holds against the machine's FMA throughput, and two memory traffics, the
//! compulsory one (every array the phase touches read and written once) and the gathered one
//! (what the pair loops read, neighbour by neighbour). The operation counts are those of the
//! source as written, one per add, multiply, divide or square root; a model, not a measure.

use crate::WorkCount;

/// Flops of one candidate's distance test in the neighbour search: `q - p` and its square.
pub const FLOPS_PER_TESTED_PAIR: f64 = 8.0;
/// Flops of a density sum's neighbour term: the squared distance (8), the kernel from it
/// (square root, `q`, both pieces, 12) and the sum (1); a boundary term has one more, its
/// `psi` weight, counted with the fluid's.
pub const FLOPS_PER_DENSITY_TERM: f64 = 21.0;
/// Flops of a density sum apart from its terms: `m (W(0) + sum) + boundary`, the violation.
pub const FLOPS_PER_DENSITY_SUM: f64 = 5.0;
/// Flops per fluid neighbour of a position update: its displaced position and distance (6),
/// the kernel gradient (18), its `grad_j C`, both norms' terms and `grad_i C` (15), its move
/// (7).
pub const FLOPS_PER_UPDATE_TERM: f64 = 46.0;
/// Flops per boundary neighbour of a position update: the distance, the gradient and its
/// `psi` weight into `grad_i C`.
pub const FLOPS_PER_BOUNDARY_UPDATE_TERM: f64 = 28.0;
/// Flops of a position update apart from its terms: the constraint's position, `lambda`, its
/// own move.
pub const FLOPS_PER_UPDATE: f64 = 18.0;
/// Flops per 3-vector read of the streaming parts (solves, right-hand sides, blends): an
/// add and a multiply per component of every second vector read (`y + a x`, `x . y`).
pub const FLOPS_PER_STREAMED_READ: f64 = 3.0;
/// Bytes of a 3-vector of f64.
const VEC3: f64 = 24.0;
/// Bytes of an index of a neighbour list.
const INDEX: f64 = 4.0;
/// Bytes a counting sort moves per fluid particle: `x, v, t, s` and the id.
const SORTED_RECORD: f64 = 4.0 * VEC3 + 4.0;
/// Bytes of a boundary particle: its position and its weight `psi`.
const BOUNDARY_RECORD: f64 = VEC3 + 8.0;

/// The arithmetic and the memory traffic of one phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhaseCost {
    /// Floating-point operations.
    pub flops: f64,
    /// Bytes if every array the phase touches were read and written once.
    pub compulsory_bytes: f64,
    /// Bytes the phase's loops read and write, every neighbour's data counted at each visit.
    pub gathered_bytes: f64,
}

/// The four timed phases of a step (docs/design.md §5.2's parts).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepCosts {
    /// The neighbour search: the sort, the candidates' distance tests, the lists.
    pub search: PhaseCost,
    /// The local steps: density sums and position updates (one fused loop).
    pub local: PhaseCost,
    /// The global steps: right-hand sides, solves, the backend's preparation.
    pub global: PhaseCost,
    /// The rest: the inertial target, the accelerator's blends, the stop tests, the end of
    /// the step (positions, velocities, densities, density error).
    pub rest: PhaseCost,
}

/// What a step's costs are counted from besides its work.
#[derive(Clone, Copy, Debug)]
pub struct StepShape {
    /// Fluid particles.
    pub fluid: usize,
    /// Boundary particles.
    pub boundary: usize,
    /// Outer iterations of the step.
    pub outer_iterations: usize,
}

impl StepCosts {
    /// The costs of a step that did `work` (docs/design.md §5.14's counting rule).
    pub fn of(work: &WorkCount, shape: StepShape) -> Self {
        let n = shape.fluid as f64;
        let boundary = shape.boundary as f64 * BOUNDARY_RECORD;
        let k = shape.outer_iterations as f64;
        let pairs = work.neighbour_pairs as f64;
        let lists = 2.0 * (n + 1.0) * INDEX + pairs * INDEX;
        Self {
            search: search(work, n, lists, boundary),
            local: local(work, n, k, lists + boundary),
            global: streamed(work.global_reads + work.prepare_reads),
            rest: rest(work, n, k, lists + boundary),
        }
    }

    /// The four phases with their names, in step order.
    pub fn phases(&self) -> [(&'static str, PhaseCost); 4] {
        [
            ("neighbour search", self.search),
            ("local step", self.local),
            ("global step", self.global),
            ("rest of step", self.rest),
        ]
    }
}

/// The search: every tested candidate's position read and its slot written (the scan is
/// branch-free); compulsorily, the sort's records moved, the positions read, the lists (and
/// the fluid's mirror) written.
fn search(work: &WorkCount, n: f64, lists: f64, boundary: f64) -> PhaseCost {
    let tested = work.pairs_tested as f64;
    let mirror = work.neighbour_pairs as f64 * INDEX;
    PhaseCost {
        flops: FLOPS_PER_TESTED_PAIR * tested,
        compulsory_bytes: 2.0 * SORTED_RECORD * n + VEC3 * n + boundary + lists + mirror,
        gathered_bytes: (VEC3 + INDEX) * tested + lists + mirror,
    }
}

/// The local steps: each neighbour term's position (and, in an update, its move, read and
/// written) with its index; compulsorily, per local step the iterate, the lists, the
/// boundary and the constraints' own moves, flags and starts, and every stored neighbour
/// move once.
fn local(work: &WorkCount, n: f64, k: f64, lists_and_boundary: f64) -> PhaseCost {
    let density = work.density_terms as f64;
    let fluid_updates = work.update_terms as f64;
    let boundary_updates =
        work.local_reads
            .saturating_sub(work.density_terms + 2 * work.update_terms) as f64;
    let flops = FLOPS_PER_DENSITY_TERM * density
        + FLOPS_PER_DENSITY_SUM * work.density_sums as f64
        + FLOPS_PER_UPDATE_TERM * fluid_updates
        + FLOPS_PER_BOUNDARY_UPDATE_TERM * boundary_updates
        + FLOPS_PER_UPDATE * work.projection_updates as f64;
    let terms = density + fluid_updates + boundary_updates;
    let per_local_step = VEC3 * n + lists_and_boundary + (VEC3 + 1.0 + INDEX) * n;
    PhaseCost {
        flops,
        compulsory_bytes: k * per_local_step + VEC3 * work.moves_written as f64,
        gathered_bytes: VEC3 * (work.local_reads + work.update_terms) as f64 + INDEX * terms,
    }
}

/// A part that streams n-vectors: `FLOPS_PER_STREAMED_READ` and one 3-vector per read, both
/// traffics alike (the indices of the right-hand side's gather are left out).
fn streamed(reads: u64) -> PhaseCost {
    let reads = reads as f64;
    PhaseCost {
        flops: FLOPS_PER_STREAMED_READ * reads,
        compulsory_bytes: VEC3 * reads,
        gathered_bytes: VEC3 * reads,
    }
}

/// The rest of the step: the accelerator's blends (streamed); per outer iteration the stop
/// test (two iterates read, their difference's squared norm); once, the inertial target (`v`
/// and `x` read, `t` and `s` written: 9 flops), the end of the step (`x`, `D` read, `x`, `v`
/// written: 6 flops) and the density sums at the new positions with their error.
fn rest(work: &WorkCount, n: f64, k: f64, lists_and_boundary: f64) -> PhaseCost {
    let blends = streamed(work.accelerator_reads);
    let pairs = work.neighbour_pairs as f64;
    let stop = 2.0 * VEC3 * n * k;
    let once = (4.0 + 4.0) * VEC3 * n;
    let density = VEC3 * n + lists_and_boundary + 2.0 * 8.0 * n;
    let flops = 8.0 * n * k + 15.0 * n + FLOPS_PER_DENSITY_TERM * pairs + FLOPS_PER_DENSITY_SUM * n;
    PhaseCost {
        flops: blends.flops + flops,
        compulsory_bytes: blends.compulsory_bytes + stop + once + density,
        gathered_bytes: blends.gathered_bytes + stop + once + density + (VEC3 + INDEX) * pairs,
    }
}
