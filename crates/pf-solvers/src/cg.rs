//! Matrix-free conjugate gradient on the three right-hand sides (one step length per column),
//! warm-started from the current iterate, preconditioner `none` or `jacobi` (DESIGN 3).

use pf_core::{GlobalSolver, GlobalSystem, InnerStats, PrepareStats, SolveError, Vec3};

use crate::inner::InnerStop;
use crate::ops::{axpy, dot3, fit, norm, safe_ratio, scale_by_inverse};

/// The preconditioner of CG.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preconditioner {
    /// None.
    None,
    /// The exact diagonal of A.
    Jacobi,
}

/// Conjugate gradient with its work buffers.
#[derive(Debug)]
pub struct ConjugateGradient {
    stop: InnerStop,
    preconditioner: Preconditioner,
    r: Vec<Vec3>,
    z: Vec<Vec3>,
    p: Vec<Vec3>,
    q: Vec<Vec3>,
}

impl ConjugateGradient {
    /// CG stopping by `stop`.
    pub fn new(stop: InnerStop, preconditioner: Preconditioner) -> Self {
        Self {
            stop,
            preconditioner,
            r: Vec::new(),
            z: Vec::new(),
            p: Vec::new(),
            q: Vec::new(),
        }
    }

    fn precondition(&mut self, system: &GlobalSystem) {
        match self.preconditioner {
            Preconditioner::None => self.z.copy_from_slice(&self.r),
            Preconditioner::Jacobi => scale_by_inverse(system.diagonal(), &self.r, &mut self.z),
        }
    }
}

impl GlobalSolver for ConjugateGradient {
    fn prepare(&mut self, system: &GlobalSystem) -> Result<PrepareStats, SolveError> {
        for buffer in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            fit(buffer, system.dim());
        }
        Ok(PrepareStats::default())
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        let b_norm = norm(b);
        system.residual(b, x, &mut self.r);
        self.precondition(system);
        self.p.copy_from_slice(&self.z);
        let mut rz = dot3(&self.r, &self.z);
        let mut r_norm = norm(&self.r);
        let mut iterations = 0;
        while iterations < self.stop.max_iterations && !self.stop.met(r_norm, b_norm) {
            system.apply(&self.p, &mut self.q);
            let alpha = safe_ratio(&rz, &dot3(&self.p, &self.q));
            axpy(&alpha, &self.p, x);
            axpy(&-alpha, &self.q, &mut self.r);
            self.precondition(system);
            let rz_next = dot3(&self.r, &self.z);
            let beta = safe_ratio(&rz_next, &rz);
            for (p, z) in self.p.iter_mut().zip(&self.z) {
                *p = z + beta.component_mul(p);
            }
            rz = rz_next;
            r_norm = norm(&self.r);
            iterations += 1;
        }
        Ok(InnerStats {
            iterations,
            residual: InnerStop::relative(r_norm, b_norm),
        })
    }
}
