//! The flags of `pfbench output`, turned into the library's options.

use super::prelude::*;

/// The two optional bounds of a step (docs/design.md eq. 2.17a and 2.18c), off by default
/// (the paper's method); `run`, `compare` and `stability` take them.
#[derive(Clone, Copy, Debug, Default, clap::Args)]
pub struct BoundArgs {
    /// Bound every particle's correction per step to B d (docs/design.md eq. 2.17a).
    #[arg(long, value_name = "B", value_parser = parse_positive)]
    pub max_correction: Option<f64>,
    /// Bound the speed a step's correction may add to a particle to G d / h; the rest of the
    /// correction moves it without velocity (docs/design.md eq. 2.18c).
    #[arg(long, value_name = "G", value_parser = parse_positive)]
    pub max_speed_gain: Option<f64>,
}

impl From<BoundArgs> for BoundOptions {
    fn from(a: BoundArgs) -> Self {
        Self {
            max_correction: a.max_correction,
            max_speed_gain: a.max_speed_gain,
        }
    }
}

/// Where a command writes its result directory, and how loudly.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct DirArgs {
    /// Output directory; default: a new directory under results/runs/.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write into a non-empty output directory (its earlier cases are removed).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Go on with an experiment in a non-empty --out: its complete cases are kept, the rest run.
    #[arg(long)]
    pub resume: bool,
    /// No progress output (and, for `run`, no summary).
    #[arg(long, short)]
    pub quiet: bool,
}

impl DirArgs {
    /// The library's output options with `threads` worker threads (none: every CPU).
    pub fn with_threads(self, threads: Option<usize>) -> OutputOptions {
        OutputOptions {
            threads,
            out: self.out,
            force: self.force,
            resume: self.resume,
            quiet: self.quiet,
        }
    }
}

/// The options every command that writes a result directory shares.
#[derive(Clone, Debug, Default, clap::Args)]
pub struct OutputArgs {
    /// Worker threads; default: every logical CPU.
    #[arg(long, value_parser = at_least_one)]
    pub threads: Option<usize>,
    /// Output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub dir: DirArgs,
}

impl From<OutputArgs> for OutputOptions {
    fn from(a: OutputArgs) -> Self {
        a.dir.with_threads(a.threads)
    }
}
