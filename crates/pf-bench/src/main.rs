//! `pfbench`: Projective Fluids simulations and solver comparisons from the command line.

mod builtin;
mod frames;
mod meta;
mod output;
mod render;
mod report;
mod run;
mod snapshot;
mod solvers;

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
    /// Simulate one scene with one solver; writes steps.csv and summary.json.
    Run(run::RunArgs),
    /// List the solvers, their parameters and defaults.
    Solvers,
    /// Render a PNG of a scene's start, or of a frame of a run directory written with --frames.
    Snapshot(snapshot::SnapshotArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run(args) => run::run(args).map(|status| match status {
            run::RunStatus::Completed => ExitCode::SUCCESS,
            _ => ExitCode::from(2),
        }),
        Command::Snapshot(args) => snapshot::snapshot(args).map(|()| ExitCode::SUCCESS),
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
