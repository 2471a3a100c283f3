//! Counted work: a machine-independent cost of a time step, in 3-vector reads of the gathers
//! and sweeps that dominate it (docs/design.md §5.12). Every part of the step counts its own:
//! the neighbour search the pairs it finds, the local step its neighbourhood visits, the
//! system its products and right-hand sides, a backend its solves, an accelerator its
//! blends. [`WorkCount::units`] sums them into the one scalar that cost profiles rank by.

use std::ops::AddAssign;

/// The work of (part of) a time step, by where it is done (docs/design.md §5.12).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WorkCount {
    /// Fluid-fluid and fluid-boundary pairs the neighbour search found.
    pub neighbour_pairs: u64,
    /// Candidate pairs whose distance the neighbour search computed (§2.6: the fluid's upper
    /// rows and the boundary's); not part of [`WorkCount::units`].
    pub pairs_tested: u64,
    /// Density sums the local steps evaluated (a constraint proved inactive needs none).
    pub density_sums: u64,
    /// Position updates of active constraints (a projection is one or more updates).
    pub projection_updates: u64,
    /// Neighbour terms (fluid and boundary) of the density sums: their part of `local_reads`.
    pub density_terms: u64,
    /// Fluid neighbours moved by the position updates (each read twice, its position and its
    /// move; the rest of the updates' `local_reads` are boundary neighbours, read once).
    pub update_terms: u64,
    /// Neighbour moves the active constraints stored (one per fluid neighbour of each).
    pub moves_written: u64,
    /// 3-vector reads of the local steps: one per neighbour in each density sum and in each
    /// update's gradient and move.
    pub local_reads: u64,
    /// 3-vector reads of the global steps: the right-hand sides and the backend's solves.
    pub global_reads: u64,
    /// 3-vector reads of the backend's once-per-step preparation (a factorisation).
    pub prepare_reads: u64,
    /// 3-vector reads of the accelerator's blends.
    pub accelerator_reads: u64,
}

impl WorkCount {
    /// The one scalar: every 3-vector read plus the neighbour pairs found (docs/design.md
    /// eq. 5.12a).
    pub fn units(&self) -> u64 {
        self.neighbour_pairs
            + self.local_reads
            + self.global_reads
            + self.prepare_reads
            + self.accelerator_reads
    }
}

impl AddAssign for WorkCount {
    fn add_assign(&mut self, other: Self) {
        self.neighbour_pairs += other.neighbour_pairs;
        self.pairs_tested += other.pairs_tested;
        self.density_sums += other.density_sums;
        self.projection_updates += other.projection_updates;
        self.density_terms += other.density_terms;
        self.update_terms += other.update_terms;
        self.moves_written += other.moves_written;
        self.local_reads += other.local_reads;
        self.global_reads += other.global_reads;
        self.prepare_reads += other.prepare_reads;
        self.accelerator_reads += other.accelerator_reads;
    }
}
