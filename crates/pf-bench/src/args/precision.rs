//! The flags of `pfbench precision`, turned into the library's options.

use super::prelude::*;
use pf_schema::CostMeasure;

/// Parses a cost measure: `wall`, `cpu` or `work`.
fn parse_cost(text: &str) -> Result<CostMeasure, String> {
    match text {
        "wall" => Ok(CostMeasure::Wall),
        "cpu" => Ok(CostMeasure::Cpu),
        "work" => Ok(CostMeasure::Work),
        _ => Err(format!("'{text}' is not a cost; use wall, cpu or work")),
    }
}

/// Options of `pfbench precision`.
#[derive(Clone, Debug, clap::Args)]
pub struct PrecisionArgs {
    /// The bank written by `pfbench bank`: its directory or its bank.json; none: a bank of
    /// the built-in small dam break at 0.5 s, made first in OUT/bank (the main job).
    pub bank: Option<PathBuf>,
    /// Only the bank's states at these requested times (s), comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = parse_non_negative)]
    pub times: Option<Vec<f64>>,
    /// Solver specs, comma-separated; default: the Table 1 six, Chebyshev with rho 0.89 and
    /// adaptive, Anderson (without BANK, the main job: jacobi-1, ldlt, cg-1, chebyshev,
    /// chebyshev:rho=adaptive, jacobi-1+anderson).
    #[arg(long)]
    pub solvers: Option<String>,
    /// The global systems' formulations, comma-separated (selection, centered).
    #[arg(long, value_delimiter = ',', value_parser = parse_formulation, default_value = "selection")]
    pub formulations: Vec<FormulationSpec>,
    /// The local projection's relaxations, comma-separated (none, neighbor_count, damped:GAMMA).
    #[arg(long, value_delimiter = ',', value_parser = parse_relaxation,
          default_value = "none,neighbor_count")]
    pub relaxations: Vec<RelaxationSpec>,
    /// Trials of every measured step, interleaved.
    #[arg(long, default_value_t = 3, value_parser = at_least_one)]
    pub repeat: usize,
    /// `K_max` of every measured step.
    #[arg(long, default_value_t = 300, value_parser = at_least_one)]
    pub max_iterations: usize,
    /// The solver that searches for each step's fixed point; default: the formulation's
    /// exact solve with Anderson acceleration (`diagonal+anderson:m=8`, `ldlt+anderson:m=8`).
    #[arg(long)]
    pub certify_solver: Option<String>,
    /// The plain map's residual that certifies a fixed point (d).
    #[arg(long, default_value_t = 1e-9, value_parser = parse_positive)]
    pub certify_bound: f64,
    /// `K_max` of the fixed point's search.
    #[arg(long, default_value_t = 1000, value_parser = at_least_one)]
    pub certify_iterations: usize,
    /// The cost the tables rank by: wall, cpu (user + system of the process) or work
    /// (counted, docs/design.md §5.12).
    #[arg(long, default_value = "cpu", value_parser = parse_cost)]
    pub headline: CostMeasure,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

impl From<PrecisionArgs> for PrecisionOptions {
    fn from(a: PrecisionArgs) -> Self {
        Self {
            bank: a.bank,
            times: a.times,
            solvers: a.solvers,
            formulations: a.formulations,
            relaxations: a.relaxations,
            repeat: a.repeat,
            max_iterations: a.max_iterations,
            certify_solver: a.certify_solver,
            certify_bound: a.certify_bound,
            certify_iterations: a.certify_iterations,
            headline: a.headline,
            output: a.output.into(),
        }
    }
}
