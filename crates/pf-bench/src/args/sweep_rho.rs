//! The flags of `pfbench sweep-rho`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench sweep-rho`.
#[derive(Clone, Debug, clap::Args)]
pub struct SweepArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The values, `FROM:TO:STEP` (both ends included); for rho, by default 0.80:0.99:0.01.
    #[arg(long, alias = "rho", value_parser = parse_grid)]
    pub values: Option<Grid>,
    /// The parameter swept, of the solver's last part (the accelerator if there is one).
    #[arg(long, default_value = "rho")]
    pub param: String,
    /// The solver; the parameter is added to its spec.
    #[arg(long, default_value = "chebyshev")]
    pub solver: String,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    #[arg(long, value_parser = parse_stop_measure)]
    pub stop_on: Option<StopMeasureSpec>,
    /// Time steps per run (the mean is over these, after the warm-up).
    #[arg(long, default_value_t = 80, value_parser = at_least_one)]
    pub steps: usize,
    /// Steps left out of the timing figures.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Trials per value, interleaved (every value once, then again, ...); the sweep's figure
    /// is the median over them.
    #[arg(long, default_value_t = 1, value_parser = at_least_one)]
    pub repeat: usize,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<SweepArgs> for SweepOptions {
    fn from(a: SweepArgs) -> Self {
        Self {
            scene: a.scene,
            values: a.values,
            param: a.param,
            solver: a.solver,
            stop_on: a.stop_on,
            steps: a.steps,
            warmup: a.warmup,
            repeat: a.repeat,
            output: a.output.into(),
        }
    }
}
