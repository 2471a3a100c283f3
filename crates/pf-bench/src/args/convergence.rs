//! The flags of `pfbench convergence`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench convergence`.
#[derive(Clone, Debug, clap::Args)]
pub struct ConvergenceArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// Study the step after this many steps of the reference solver.
    #[arg(long)]
    pub step: usize,
    /// Solver specs, comma-separated (as for `compare`).
    #[arg(long, default_value = PAPER_SOLVERS)]
    pub solvers: String,
    /// Outer iterations each solver runs in the studied step.
    #[arg(long, default_value_t = 50, value_parser = at_least_one)]
    pub iterations: usize,
    /// The reference solver; default: `diagonal` for selection, `ldlt` for centered.
    #[arg(long)]
    pub reference: Option<String>,
    /// tau of the reference fixed point.
    #[arg(long, default_value_t = 1e-10, value_parser = parse_non_negative)]
    pub reference_tau: f64,
    /// `K_max` of the reference fixed point.
    #[arg(long, default_value_t = 2000, value_parser = at_least_one)]
    pub reference_iterations: usize,
    /// Override the scene's local-projection relaxation (`none`, `neighbor_count`, `damped:GAMMA`).
    #[arg(long, value_parser = parse_relaxation)]
    pub relaxation: Option<RelaxationSpec>,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<ConvergenceArgs> for ConvergenceOptions {
    fn from(a: ConvergenceArgs) -> Self {
        Self {
            scene: a.scene,
            step: a.step,
            solvers: a.solvers,
            iterations: a.iterations,
            reference: a.reference,
            reference_tau: a.reference_tau,
            reference_iterations: a.reference_iterations,
            relaxation: a.relaxation,
            output: a.output.into(),
        }
    }
}
