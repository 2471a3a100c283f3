//! The flags of `pfbench validate`, turned into the library's options.

use super::prelude::*;

/// Options of `pfbench validate`.
#[derive(Clone, Debug, clap::Args)]
pub struct ValidateArgs {
    /// The scene file of SPHERIC test 2.
    #[arg(default_value = "bench-scenes/validation/spheric_test2.json")]
    pub scene: PathBuf,
    /// The experiment's record (CSV: `t_s` and one column per gauge); default:
    /// `spheric_test2_kleefsman2005_exp.csv` in the scene's folder.
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Solver specs, comma-separated.
    #[arg(long, default_value = "diagonal,chebyshev")]
    pub solvers: String,
    /// Particle radii (m), comma-separated, for a resolution study; default: the scene's.
    #[arg(long, value_delimiter = ',', value_parser = parse_positive)]
    pub radii: Vec<f64>,
    /// Simulated time from the gate's release (s).
    #[arg(long, default_value_t = 6.0, value_parser = parse_seconds)]
    pub duration: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<ValidateArgs> for ValidateOptions {
    fn from(a: ValidateArgs) -> Self {
        Self {
            scene: a.scene,
            record: a.record,
            solvers: a.solvers,
            radii: a.radii,
            duration: a.duration,
            output: a.output.into(),
        }
    }
}
