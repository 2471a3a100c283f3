//! The flags of `pfbench tune-rho`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench tune-rho`.
#[derive(Clone, Debug, clap::Args)]
pub struct TuneArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The Chebyshev-accelerated solver; rho is added to its spec.
    #[arg(long, default_value = "chebyshev")]
    pub solver: String,
    /// Steps simulated (unaccelerated) before the test step.
    #[arg(long, default_value_t = 10)]
    pub probe_steps: usize,
    /// Outer iterations of the unaccelerated test step.
    #[arg(long, default_value_t = 30, value_parser = at_least_one)]
    pub probe_iterations: usize,
    /// Time steps per evaluation of the search.
    #[arg(long, default_value_t = 20, value_parser = at_least_one)]
    pub steps: usize,
    /// Steps of each evaluation left out of its mean.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Runs the search may spend.
    #[arg(long, default_value_t = 8, value_parser = at_least_one)]
    pub evaluations: usize,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<TuneArgs> for TuneOptions {
    fn from(a: TuneArgs) -> Self {
        Self {
            scene: a.scene,
            solver: a.solver,
            probe_steps: a.probe_steps,
            probe_iterations: a.probe_iterations,
            steps: a.steps,
            warmup: a.warmup,
            evaluations: a.evaluations,
            output: a.output.into(),
        }
    }
}
