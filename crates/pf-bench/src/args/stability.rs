//! The flags of `pfbench stability`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench stability`.
#[derive(Clone, Debug, clap::Args)]
pub struct StabilityArgs {
    /// The suite: a directory of scene files (the accelerator grid runs on its base.json).
    #[arg(long, default_value = "bench-scenes/stability")]
    pub suite: PathBuf,
    /// Solver specs, comma-separated (as for `compare`).
    #[arg(long, default_value = STABILITY_SOLVERS)]
    pub solvers: String,
    /// Formulations to run every case in, comma-separated.
    #[arg(long, default_value = "selection,centered")]
    pub formulations: String,
    /// Steps per run; default: each scene's `steps`.
    #[arg(long, value_parser = at_least_one)]
    pub steps: Option<usize>,
    /// Leave out the accelerator parameter grid.
    #[arg(long)]
    pub no_grid: bool,
    /// Bound on the mean density error over the second half of a run (fraction of rho0).
    #[arg(long, default_value_t = 0.01, value_parser = parse_share)]
    pub max_density_error: f64,
    /// Largest share of steps at `K_max` of a stable run.
    #[arg(long, default_value_t = 0.25, value_parser = parse_share)]
    pub max_kmax_share: f64,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    #[command(flatten)]
    pub bounds: BoundArgs,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<StabilityArgs> for StabilityOptions {
    fn from(a: StabilityArgs) -> Self {
        Self {
            suite: a.suite,
            solvers: a.solvers,
            formulations: a.formulations,
            steps: a.steps,
            no_grid: a.no_grid,
            max_density_error: a.max_density_error,
            max_kmax_share: a.max_kmax_share,
            bounds: a.bounds.into(),
            output: a.output.into(),
        }
    }
}
