//! The flags of `pfbench bank`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench bank`.
#[derive(Clone, Debug, clap::Args)]
pub struct BankArgs {
    /// Scene files (JSON); none: the built-in small dam break.
    pub scenes: Vec<PathBuf>,
    /// The simulated times of the states (s), comma-separated, ascending.
    #[arg(long, value_delimiter = ',', value_parser = parse_non_negative,
          default_value = "0.05,0.15,0.3,0.5,0.75,1.0,1.5,2.0")]
    pub times: Vec<f64>,
    /// The solver that runs the scenes; default: `diagonal` for selection, `ldlt` for
    /// centered.
    #[arg(long)]
    pub solver: Option<String>,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<BankArgs> for BankOptions {
    fn from(a: BankArgs) -> Self {
        Self {
            scenes: a.scenes,
            times: a.times,
            solver: a.solver,
            output: a.output.into(),
        }
    }
}
