//! The flags of `pfbench compare`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench compare`.
#[derive(Clone, Debug, clap::Args)]
pub struct CompareArgs {
    /// Scene files (JSON); without any, the built-in small dam break.
    pub scenes: Vec<PathBuf>,
    /// Solver specs, comma-separated (a `key=value` after a comma continues the spec before it).
    #[arg(long, default_value = PAPER_SOLVERS)]
    pub solvers: String,
    /// Time steps per run.
    #[arg(long, default_value_t = 80, value_parser = at_least_one, conflicts_with = "duration")]
    pub steps: usize,
    /// Simulated time per run instead of a step count (s): a whole run.
    #[arg(long, value_parser = parse_seconds)]
    pub duration: Option<f64>,
    /// Trials per (scene, solver, tau), interleaved (ABCABC): the table gives their median
    /// and spread. One count for every scene, or one per scene in order (`3,3,1,1`).
    #[arg(long, default_value = "3", value_parser = parse_repeats)]
    pub repeat: Repeats,
    /// Override every scene's time-step control: `cfl` or `fixed:H` (s).
    #[arg(long, value_parser = parse_time_step)]
    pub time_step: Option<TimeStepSpec>,
    /// Override every scene's local-projection relaxation (`none`, `neighbor_count`, `damped:GAMMA`).
    #[arg(long, value_parser = parse_relaxation)]
    pub relaxation: Option<RelaxationSpec>,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    #[arg(long, value_parser = parse_stop_measure)]
    pub stop_on: Option<StopMeasureSpec>,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    #[command(flatten)]
    pub bounds: BoundArgs,
    /// Width of the windows of simulated time the phase table cuts each run into (s).
    #[arg(long, default_value_t = 0.25, value_parser = parse_seconds)]
    pub phase_window: f64,
    /// Steps left out of the timing figures.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Stop tolerances tau (comma-separated); the table uses the first. Default: the scene's
    /// tau, then 3 and 10 times it (the default relaxation stalls near 5e-4 d, so nothing
    /// below the scene's tau by default).
    #[arg(long, value_parser = parse_taus)]
    pub tau: Option<Taus>,
    /// The reference solver (run at the smallest tau / 100); default: `diagonal` for
    /// selection, `ldlt` for centered; `none`: no reference run, so no deviation is measured
    /// (for whole runs, where every trajectory separates from every other).
    #[arg(long)]
    pub reference: Option<String>,
    /// Override every scene's formulation (`selection` or `centered`).
    #[arg(long, value_parser = parse_formulation)]
    pub formulation: Option<FormulationSpec>,
    /// Artifact bound: the largest mean density error of any step (fraction of rho0).
    #[arg(long, default_value_t = 0.01, value_parser = parse_share)]
    pub max_density_error: f64,
    /// Artifact bound: the mean final distance of the particles from the reference run's (d).
    #[arg(long, default_value_t = 0.1, value_parser = parse_non_negative)]
    pub max_deviation: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<CompareArgs> for CompareOptions {
    fn from(a: CompareArgs) -> Self {
        Self {
            scenes: a.scenes,
            solvers: a.solvers,
            steps: a.steps,
            duration: a.duration,
            repeat: a.repeat,
            time_step: a.time_step,
            relaxation: a.relaxation,
            stop_on: a.stop_on,
            bounds: a.bounds.into(),
            phase_window: a.phase_window,
            warmup: a.warmup,
            tau: a.tau,
            reference: a.reference,
            formulation: a.formulation,
            max_density_error: a.max_density_error,
            max_deviation: a.max_deviation,
            output: a.output.into(),
        }
    }
}
