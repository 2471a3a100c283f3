//! Matrix-free conjugate gradient on the three right-hand sides (one step length per column),
//! warm-started from the current iterate, preconditioner `none` or `jacobi` (docs/design.md §3).

use pf_core::{
    GlobalSolver, GlobalSystem, InnerStats, PrepareContext, PrepareStats, SolveError, Vec3,
};

use crate::inner::{InnerStop, TOLERANCE, max_iterations};
use crate::ops::{axpy, column_norms, dot3, fit, masked_ratio, scale_by_inverse};
use crate::spec::{BackendEntry, Param, Part, Range, SpecError};

const PRECONDITIONER: Param = Param::new(
    "precond",
    "none",
    "preconditioner: none or jacobi",
    Range::Choice(&["none", "jacobi"]),
);

/// The `cg` backend.
pub const ENTRY: BackendEntry = BackendEntry::new(
    "cg",
    "matrix-free conjugate gradient to tol, warm-started from the current iterate",
    &[
        PRECONDITIONER,
        TOLERANCE,
        max_iterations("1000", "cap on CG iterations per global solve"),
    ],
    |part| {
        let cg = ConjugateGradient::new(InnerStop::of(part)?, Preconditioner::of(part)?);
        Ok(Box::new(cg))
    },
);

/// The `cg-1` backend.
pub const ONE_ITERATION: BackendEntry = BackendEntry::new(
    "cg-1",
    "exactly one CG iteration per outer iteration",
    &[PRECONDITIONER],
    |part| {
        let cg = ConjugateGradient::new(InnerStop::ONE, Preconditioner::of(part)?);
        Ok(Box::new(cg))
    },
);

/// The preconditioner of CG.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preconditioner {
    /// None.
    None,
    /// The exact diagonal of A.
    Jacobi,
}

impl Preconditioner {
    /// The `precond` parameter of a part.
    fn of(part: &Part) -> Result<Self, SpecError> {
        part.choice(
            "precond",
            &[
                ("none", Preconditioner::None),
                ("jacobi", Preconditioner::Jacobi),
            ],
        )
    }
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
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        for buffer in [&mut self.r, &mut self.z, &mut self.p, &mut self.q] {
            fit(buffer, context.dim());
        }
        Ok(PrepareStats::default())
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        let b_norm = column_norms(b);
        system.residual(b, x, &mut self.r);
        self.precondition(system);
        self.p.copy_from_slice(&self.z);
        let mut rz = dot3(&self.r, &self.z);
        let mut r_norm = column_norms(&self.r);
        let mut iterations = 0;
        while iterations < self.stop.max_iterations && !self.stop.met(&r_norm, &b_norm) {
            // A column that met its target (or is solved exactly) is left as it is.
            let live = [0, 1, 2].map(|c| {
                rz[c] != 0.0 && !(self.stop.tol > 0.0 && self.stop.column_met(&r_norm, &b_norm, c))
            });
            system.apply(&self.p, &mut self.q);
            let curvature = dot3(&self.p, &self.q);
            breakdown(iterations, &rz, &curvature, live)?;
            let alpha = masked_ratio(&rz, &curvature, live);
            axpy(&alpha, &self.p, x);
            axpy(&-alpha, &self.q, &mut self.r);
            self.precondition(system);
            let rz_next = dot3(&self.r, &self.z);
            let beta = masked_ratio(&rz_next, &rz, live);
            for (p, z) in self.p.iter_mut().zip(&self.z) {
                *p = z + beta.component_mul(p);
            }
            rz = Vec3::from_fn(|c, _| if live[c] { rz_next[c] } else { rz[c] });
            r_norm = column_norms(&self.r);
            iterations += 1;
        }
        // The first residual (a product and b) and its preconditioning; per iteration a
        // product, two dot products, two updates, the preconditioning, a dot product, the
        // new direction and the norms (docs/design.md §5.12).
        let n = x.len() as u64;
        let product = system.apply_reads();
        Ok(InnerStats {
            iterations,
            residual: InnerStop::relative(&r_norm, &b_norm),
            reads: product + 3 * n + iterations as u64 * (product + 13 * n),
        })
    }
}

/// A breakdown: a live column whose `r . z` or curvature `p . A p` is not positive and finite
/// (A or the preconditioner not SPD, or a non-finite iterate).
fn breakdown(
    iteration: usize,
    rz: &Vec3,
    curvature: &Vec3,
    live: [bool; 3],
) -> Result<(), SolveError> {
    let healthy = |c: usize| {
        rz[c] > 0.0 && curvature[c] > 0.0 && curvature[c].is_finite() && rz[c].is_finite()
    };
    match (0..3).find(|&c| live[c] && !healthy(c)) {
        None => Ok(()),
        Some(column) => Err(SolveError::Breakdown {
            backend: "cg",
            iteration,
            column,
            curvature: curvature[column],
            residual: rz[column],
        }),
    }
}
