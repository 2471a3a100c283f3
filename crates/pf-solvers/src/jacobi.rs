//! Jacobi sweeps `x += D^-1 (b - A x)` to the inner tolerance, or a fixed number (docs/design.md §3).

use pf_core::{
    GlobalSolver, GlobalSystem, InnerStats, PrepareContext, PrepareStats, SolveError, Vec3,
};
use rayon::prelude::*;

use crate::inner::{InnerStop, TOLERANCE, max_iterations};
use crate::ops::{column_norms, fit};
use crate::spec::BackendEntry;

/// The `jacobi` backend.
pub const ENTRY: BackendEntry = BackendEntry::new(
    "jacobi",
    "Jacobi sweeps x += D^-1 (b - Ax) to tol",
    &[
        TOLERANCE,
        max_iterations("10000", "cap on sweeps per global solve"),
    ],
    |part| Ok(Box::new(Jacobi::new(InnerStop::of(part)?))),
);

/// The `jacobi-1` backend.
pub const ONE_SWEEP: BackendEntry = BackendEntry::new(
    "jacobi-1",
    "exactly one Jacobi sweep per outer iteration",
    &[],
    |_| Ok(Box::new(Jacobi::new(InnerStop::ONE))),
);

/// Jacobi iteration with its residual buffer.
#[derive(Debug)]
pub struct Jacobi {
    stop: InnerStop,
    r: Vec<Vec3>,
}

impl Jacobi {
    /// Jacobi stopping by `stop`.
    pub fn new(stop: InnerStop) -> Self {
        Self {
            stop,
            r: Vec::new(),
        }
    }
}

impl GlobalSolver for Jacobi {
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        fit(&mut self.r, context.dim());
        Ok(PrepareStats::default())
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        let b_norm = column_norms(b);
        let mut iterations = 0;
        // Each residual: a product and b; each sweep: r and x (docs/design.md §5.12).
        let n = x.len() as u64;
        let (residual_reads, sweep_reads) = (system.apply_reads() + n, 2 * n);
        loop {
            system.residual(b, x, &mut self.r);
            let r_norm = column_norms(&self.r);
            let relative = InnerStop::relative(&r_norm, &b_norm);
            if self.stop.met(&r_norm, &b_norm) {
                return Ok(InnerStats {
                    iterations,
                    residual: relative,
                    reads: (iterations as u64 + 1) * residual_reads
                        + iterations as u64 * sweep_reads,
                });
            }
            x.par_iter_mut()
                .zip(self.r.par_iter().zip(system.diagonal().par_iter()))
                .for_each(|(x, (r, d))| *x += r / *d);
            iterations += 1;
            if iterations >= self.stop.max_iterations {
                // The cap is reached: report the residual before this sweep rather than pay
                // one more product (this keeps `jacobi-1` at one product per solve).
                return Ok(InnerStats {
                    iterations,
                    residual: relative,
                    reads: iterations as u64 * (residual_reads + sweep_reads),
                });
            }
        }
    }
}
