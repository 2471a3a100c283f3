//! `pfbench`: Projective Fluids simulations and solver comparisons from the command line.

mod builtin;
mod charts;
mod compare;
mod convergence;
mod frames;
mod meta;
mod output;
mod perf;
mod plot;
mod render;
mod replot;
mod report;
mod run;
mod simulate;
mod snapshot;
mod solvers;
mod stability;
mod sweep;
mod table;
mod trial;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Projective Fluids solver benchmark.
#[derive(Parser)]
#[command(version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Compare solvers on scenes (the paper's Table 1): tables, CSV/JSON and plots.
    Compare(compare::CompareArgs),
    /// Simulate one scene with one solver; writes steps.csv and summary.json.
    Run(run::RunArgs),
    /// Mean time per step against Chebyshev's rho (the paper's Figure 4).
    SweepRho(sweep::SweepArgs),
    /// Choose rho the paper's way: an error-ratio estimate refined by a bounded search.
    TuneRho(sweep::TuneArgs),
    /// Error against run time inside one time step, per solver (Wang 2015's plots).
    Convergence(convergence::ConvergenceArgs),
    /// Every solver through the stability suite: a verdict per case, tables and heat maps.
    Stability(stability::StabilityArgs),
    /// Cost of the time step at a fixed number of passes, per scene and thread count.
    Perf(perf::PerfArgs),
    /// Redraw the plots of a compare, sweep-rho, convergence or stability directory.
    Plot(replot::PlotArgs),
    /// List the solvers, their parameters and defaults.
    Solvers,
    /// Render a PNG of a scene's start, or of a frame of a run directory written with --frames.
    Snapshot(snapshot::SnapshotArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    simulate::catch_interrupt();
    // Ctrl-C ends an experiment after its current step, with its reports written; exit 130.
    let done = |r: anyhow::Result<()>| {
        r.map(|()| match simulate::interrupted() {
            true => ExitCode::from(130),
            false => ExitCode::SUCCESS,
        })
    };
    let result = match &cli.command {
        Command::Compare(args) => done(compare::compare(args)),
        Command::SweepRho(args) => done(sweep::sweep_rho(args)),
        Command::TuneRho(args) => done(sweep::tune_rho(args)),
        Command::Convergence(args) => done(convergence::convergence(args)),
        Command::Plot(args) => done(replot::plot(args)),
        Command::Perf(args) => done(perf::perf(args)),
        Command::Stability(args) => done(stability::stability(args)),
        Command::Run(args) => run::run(args).map(|status| match status {
            simulate::RunStatus::Completed => ExitCode::SUCCESS,
            simulate::RunStatus::Interrupted => ExitCode::from(130),
            _ => ExitCode::from(2),
        }),
        Command::Snapshot(args) => done(snapshot::snapshot(args)),
        Command::Solvers => {
            solvers::print();
            Ok(ExitCode::SUCCESS)
        }
    };
    result.unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::FAILURE
    })
}
