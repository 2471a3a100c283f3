//! A backend of your own through the whole `pfbench` command line: `half-jacobi`, a fixed
//! number of half-damped Jacobi sweeps per outer iteration, registered beside the built-in
//! solvers; every command (compare, plan / work / collect, the SLURM path) then knows it.
//!
//! ```text
//! cargo run --example custom_backend -p pf-bench -- compare --solvers diagonal,half-jacobi:sweeps=40
//! ```

use std::process::ExitCode;

use pf_core::{
    GlobalSolver, GlobalSystem, InnerStats, PrepareContext, PrepareStats, SolveError, Vec3,
};
use pf_solvers::Registry;
use pf_solvers::spec::{BackendEntry, Param, Part, Range, SpecError};

/// `x += D^-1 (b - A x) / 2`, `sweeps` times per global solve.
struct HalfJacobi {
    sweeps: usize,
    r: Vec<Vec3>,
}

impl GlobalSolver for HalfJacobi {
    fn prepare(&mut self, context: &PrepareContext<'_>) -> Result<PrepareStats, SolveError> {
        self.r.resize(context.dim(), Vec3::zeros());
        Ok(PrepareStats::default())
    }

    fn solve(
        &mut self,
        system: &GlobalSystem,
        b: &[Vec3],
        x: &mut [Vec3],
    ) -> Result<InnerStats, SolveError> {
        let d = system.diagonal();
        for _ in 0..self.sweeps {
            system.residual(b, x, &mut self.r);
            let half_step = |(j, xj): (usize, &mut Vec3)| *xj += self.r[j] * (0.5 / d[j]);
            x.iter_mut().enumerate().for_each(half_step);
        }
        let iterations = self.sweeps;
        // What it read, for the counted work: per sweep a product and three vectors.
        let reads = iterations as u64 * (system.apply_reads() + 3 * x.len() as u64);
        Ok(InnerStats {
            iterations,
            residual: f64::NAN,
            reads,
        })
    }
}

fn half_jacobi(part: &Part) -> Result<Box<dyn GlobalSolver>, SpecError> {
    Ok(Box::new(HalfJacobi {
        sweeps: part.count("sweeps")?,
        r: Vec::new(),
    }))
}

const HALF_JACOBI: BackendEntry = BackendEntry::new(
    "half-jacobi",
    "half-damped Jacobi sweeps, a fixed number per outer iteration",
    &[Param::new(
        "sweeps",
        "1",
        "sweeps per global solve",
        Range::Count { min: 1 },
    )],
    half_jacobi,
);

fn main() -> ExitCode {
    let mut registry = Registry::builtin();
    if let Err(e) = registry.register_backend(HALF_JACOBI) {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    pf_bench::main_with(registry)
}
