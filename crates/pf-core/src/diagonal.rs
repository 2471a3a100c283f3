//! The exact solve of a diagonal global system, `x_j = b_j / A_jj` (docs/design.md §2.8: the `selection`
//! formulation, whose matrix is `A_jj = m + w n_j`). A backend of its own module, so that the
//! system and the solver interface do not depend on each other.

use rayon::prelude::*;

use crate::Vec3;
use crate::solver::{GlobalSolver, InnerStats, PrepareContext, PrepareStats, SolveError};
use crate::system::GlobalSystem;

/// The exact solve of a diagonal system, `x_j = b_j / A_jj` (the `selection` formulation).
#[derive(Clone, Copy, Debug, Default)]
pub struct DiagonalSolve;

impl GlobalSolver for DiagonalSolve {
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        let system = context.system();
        if system.is_diagonal() {
            Ok(PrepareStats::default())
        } else {
            Err(SolveError::NotDiagonal(system.formulation().name()))
        }
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        x.par_iter_mut()
            .zip(b.par_iter().zip(system.diagonal().par_iter()))
            .for_each(|(x, (b, d))| *x = b / *d);
        Ok(InnerStats {
            iterations: 1,
            residual: 0.0,
            reads: x.len() as u64,
        })
    }
}
