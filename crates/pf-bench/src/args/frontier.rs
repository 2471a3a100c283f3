//! The flags of `pfbench frontier`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench frontier`.
#[derive(Clone, Debug, clap::Args)]
pub struct FrontierArgs {
    /// The suite directory whose base.json and impact.json the axes change.
    #[arg(long, default_value = "bench-scenes/stability")]
    pub suite: PathBuf,
    /// Solver specs, comma-separated (as for `compare`).
    #[arg(long, default_value = FRONTIER_SOLVERS)]
    pub solvers: String,
    /// Formulations, comma-separated.
    #[arg(long, default_value = "selection,centered")]
    pub formulations: String,
    /// Stress axes, comma-separated: time_step, cfl, stiffness_soft, stiffness_stiff,
    /// impact_speed, over_density, max_iterations.
    #[arg(long, default_value_t = default_axes())]
    pub axes: String,
    /// Simulated time per probe (s).
    #[arg(long, default_value_t = 0.5, value_parser = parse_positive)]
    pub duration: f64,
    /// Searches per line: the scene's start, then starts jittered by up to 0.01 d.
    #[arg(long, default_value_t = 2, value_parser = at_least_one)]
    pub repeats: usize,
    /// The widest bracket accepted, a fraction of its value.
    #[arg(long, default_value_t = 0.1, value_parser = parse_share)]
    pub width: f64,
    /// Bound on the mean density error over a probe's second half (fraction of rho0).
    #[arg(long, default_value_t = 0.01, value_parser = parse_share)]
    pub max_density_error: f64,
    /// Largest share of steps at `K_max` of a stable probe.
    #[arg(long, default_value_t = 0.25, value_parser = parse_share)]
    pub max_kmax_share: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<FrontierArgs> for FrontierOptions {
    fn from(a: FrontierArgs) -> Self {
        Self {
            suite: a.suite,
            solvers: a.solvers,
            formulations: a.formulations,
            axes: a.axes,
            duration: a.duration,
            repeats: a.repeats,
            width: a.width,
            max_density_error: a.max_density_error,
            max_kmax_share: a.max_kmax_share,
            output: a.output.into(),
        }
    }
}
