//! The flags of `pfbench perf`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench perf`.
#[derive(Clone, Debug, clap::Args)]
pub struct PerfArgs {
    /// Scene files; default: the five bench scenes from 5k to 298k fluid particles.
    #[arg(long, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Thread counts, comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = at_least_one, default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Outer local/global passes per step (the stop rule is bypassed).
    #[arg(long, value_parser = at_least_one, default_value_t = 3)]
    pub passes: usize,
    /// A second pass count, run too: ms per extra pass = the difference of the mean steps
    /// without their neighbour search (the same work in both runs) over the difference of
    /// the passes (0: not measured).
    #[arg(long, default_value_t = 6)]
    pub extra_passes: usize,
    /// Steps per run (the first two are warm-up, left out of the figures).
    #[arg(long, value_parser = at_least_one, default_value_t = 100)]
    pub steps: usize,
    /// Trials of every case, interleaved (every case once, then again, ...): each figure
    /// of a row is the median over its trials.
    #[arg(long, value_parser = at_least_one, default_value_t = 3)]
    pub repeat: usize,
    /// Solver spec (the reference's: the exact diagonal solve of `selection`).
    #[arg(long, default_value = "diagonal")]
    pub solver: String,
    /// Output directory (scripts/perf.sh writes the committed results/perf), --force,
    /// --resume, --quiet; the thread counts are the list above.
    #[command(flatten)]
    pub output: DirArgs,
}

impl From<PerfArgs> for PerfOptions {
    fn from(a: PerfArgs) -> Self {
        Self {
            scenes: a.scenes,
            threads: a.threads,
            passes: a.passes,
            extra_passes: a.extra_passes,
            steps: a.steps,
            repeat: a.repeat,
            solver: a.solver,
            output: a.output.with_threads(None),
        }
    }
}
