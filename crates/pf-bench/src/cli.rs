//! The command line: every command with its flags (clap), and the experiment commands as
//! the library's options (`Command::experiment`).

use std::path::PathBuf;

use clap::{Parser, Subcommand};
use serde_json::Value;

use crate::args::work::WorkArgs;
use crate::args::{
    bank::BankArgs, compare::CompareArgs, convergence::ConvergenceArgs, diff::DiffArgs,
    frontier::FrontierArgs, perf::PerfArgs, precision::PrecisionArgs, single_run::RunArgs,
    snapshot::SnapshotArgs, stability::StabilityArgs, sweep_rho::SweepArgs, tune_rho::TuneArgs,
    validate::ValidateArgs,
};

/// Projective Fluids solver benchmark.
#[derive(Parser)]
#[command(name = "pfbench", version, about, long_about = None)]
pub(crate) struct Cli {
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Every command of `pfbench`.
#[derive(Subcommand)]
pub(crate) enum Command {
    /// Compare solvers on scenes (the paper's Table 1): tables, CSV/JSON and plots.
    Compare(CompareArgs),
    /// Simulate one scene with one solver; writes steps.csv and summary.json.
    Run(RunArgs),
    /// Mean time per step against Chebyshev's rho (the paper's Figure 4).
    SweepRho(SweepArgs),
    /// Choose rho the paper's way: an error-ratio estimate refined by a bounded search.
    TuneRho(TuneArgs),
    /// Error against run time inside one time step, per solver (Wang 2015's plots).
    Convergence(ConvergenceArgs),
    /// Every solver through the stability suite: a verdict per case, tables and heat maps.
    Stability(StabilityArgs),
    /// Where each solver's stable region ends along each stress axis, found by bisection.
    Frontier(FrontierArgs),
    /// Cost of the time step at a fixed number of passes, per scene and thread count.
    Perf(PerfArgs),
    /// SPHERIC test 2 against the experiment: water heights per solver and particle radius.
    Validate(ValidateArgs),
    /// Save start-of-step states of scenes at chosen times (a bank for `precision`).
    Bank(BankArgs),
    /// Work-precision over a bank: every solver's accuracy against its cost after every
    /// outer iteration, equal-accuracy tables and performance profiles.
    Precision(PrecisionArgs),
    /// Redraw the plots of a result directory from its report's JSON.
    Plot {
        /// A directory written by an experiment (compare, sweep-rho, convergence, stability,
        /// validate, ...).
        dir: PathBuf,
    },
    /// Write the HTML page of a result directory from its JSON (or its README.md), or the
    /// page of every result directory below DIR and DIR/index.html linking them.
    Report {
        /// A result directory, or a folder of them (e.g. results/).
        dir: PathBuf,
    },
    /// Two reports of one experiment (compare, sweep-rho, perf, precision) row by row: the ratio
    /// with its noise, a verdict, and what changed besides the time; `--fail-above` for
    /// regression checks.
    Diff(DiffArgs),
    /// List the solvers, their parameters and defaults.
    Solvers,
    /// Render a PNG of a scene's start, or of a frame of a run directory written with --frames.
    Snapshot(SnapshotArgs),
    /// Write an experiment's plan.json and copy its inputs into DIR, running nothing: then
    /// `pfbench work DIR` (here, by shard, or as SLURM array tasks) and `pfbench collect DIR`.
    Plan {
        /// The experiment and its options as for the command itself, `--out DIR` required
        /// (e.g. `compare bench-scenes/dam_break_small.json --repeat 2 --out DIR`).
        #[arg(
            trailing_var_arg = true,
            allow_hyphen_values = true,
            required = true,
            value_name = "EXPERIMENT ARGS"
        )]
        experiment: Vec<String>,
    },
    /// Run cases of an experiment directory's plan.json: one case, one group (--array), a
    /// shard, or every case not complete.
    Work(WorkArgs),
    /// Write a planned experiment's report (tables, plots, page) from its complete cases.
    Collect {
        /// The experiment directory written by `pfbench plan`.
        dir: PathBuf,
        /// Collect even when this binary is not the build that wrote the plan.
        #[arg(long)]
        any_build: bool,
    },
}

/// Options as the library takes them, as JSON.
fn json<T: serde::Serialize>(options: T) -> Value {
    serde_json::to_value(options).expect("options are plain data")
}

impl Command {
    /// The experiment this command runs and its options, or none for the other commands.
    pub(crate) fn experiment(&self) -> Option<(&'static str, Value)> {
        use pf_experiments::{
            BankOptions as B, CompareOptions as C, ConvergenceOptions as Cv, FrontierOptions as F,
            PerfOptions as P, PrecisionOptions as Pr, StabilityOptions as St, SweepOptions as Sw,
            TuneOptions as T, ValidateOptions as V,
        };
        Some(match self {
            Command::Compare(a) => ("compare", json(C::from(a.clone()))),
            Command::SweepRho(a) => ("sweep-rho", json(Sw::from(a.clone()))),
            Command::TuneRho(a) => ("tune-rho", json(T::from(a.clone()))),
            Command::Convergence(a) => ("convergence", json(Cv::from(a.clone()))),
            Command::Stability(a) => ("stability", json(St::from(a.clone()))),
            Command::Frontier(a) => ("frontier", json(F::from(a.clone()))),
            Command::Perf(a) => ("perf", json(P::from(a.clone()))),
            Command::Validate(a) => ("validate", json(V::from(a.clone()))),
            Command::Bank(a) => ("bank", json(B::from(a.clone()))),
            Command::Precision(a) => ("precision", json(Pr::from(a.clone()))),
            _ => return None,
        })
    }
}
