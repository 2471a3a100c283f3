//! `pfbench`: Projective Fluids simulations and solver comparisons from the command line.
//! Argument parsing, printing and exit codes only; the work is pf-experiments'.

mod distributed;
mod solvers;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Result;
use clap::{Parser, Subcommand};
use pf_experiments::execute::interrupt::{catch_interrupt, interrupted};
use pf_experiments::experiments::{
    compare, convergence, diff, perf, single_run, stability, sweep_rho, tune_rho, validate,
};
use pf_experiments::media::snapshot;
use pf_experiments::render::markdown;
use pf_experiments::render::replot::replot;
use pf_experiments::render::report_page::write_reports;
use pf_experiments::schema::status::RunStatus;
use pf_solvers::Registry;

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
    Run(single_run::RunArgs),
    /// Mean time per step against Chebyshev's rho (the paper's Figure 4).
    SweepRho(sweep_rho::SweepArgs),
    /// Choose rho the paper's way: an error-ratio estimate refined by a bounded search.
    TuneRho(tune_rho::TuneArgs),
    /// Error against run time inside one time step, per solver (Wang 2015's plots).
    Convergence(convergence::ConvergenceArgs),
    /// Every solver through the stability suite: a verdict per case, tables and heat maps.
    Stability(stability::StabilityArgs),
    /// Cost of the time step at a fixed number of passes, per scene and thread count.
    Perf(perf::PerfArgs),
    /// SPHERIC test 2 against the experiment: water heights per solver and particle radius.
    Validate(validate::ValidateArgs),
    /// Redraw the plots of a compare, sweep-rho, convergence, stability or validate directory.
    Plot {
        /// A directory written by `compare`, `sweep-rho`, `convergence`, `stability` or
        /// `validate`.
        dir: PathBuf,
    },
    /// Write the HTML page of a result directory from its JSON (or its README.md), or the
    /// page of every result directory below DIR and DIR/index.html linking them.
    Report {
        /// A result directory, or a folder of them (e.g. results/).
        dir: PathBuf,
    },
    /// Two compare reports row by row: the timing ratio with its noise, a verdict, and what
    /// changed besides the time; `--fail-above` for regression checks.
    Diff(diff::DiffArgs),
    /// List the solvers, their parameters and defaults.
    Solvers,
    /// Render a PNG of a scene's start, or of a frame of a run directory written with --frames.
    Snapshot(snapshot::SnapshotArgs),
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
    Work(distributed::WorkArgs),
    /// Write a planned experiment's report (tables, plots, page) from its complete cases.
    Collect {
        /// The experiment directory written by `pfbench plan`.
        dir: PathBuf,
        /// Collect even when this binary is not the build that wrote the plan.
        #[arg(long)]
        any_build: bool,
    },
}

/// `pfbench validate`: the report's tables (unless quiet) and where it went.
fn validated(args: &validate::ValidateArgs, registry: &Arc<Registry>) -> Result<()> {
    let done = validate::validate(args, registry)?;
    if !args.output.quiet {
        print!(
            "{}",
            markdown::validation::validation_markdown(&done.report)
        );
    }
    println!(
        "wrote validate.md, validate.csv, validate.json and the height plots to {}",
        done.dir.display()
    );
    Ok(())
}

/// `pfbench diff`: the table; 3 when `--fail-above` finds a row slower beyond its noise.
fn diffed(args: &diff::DiffArgs) -> Result<ExitCode> {
    let report = diff::diff(args)?;
    print!("{}", markdown::diff::diff_markdown(&report));
    let Some(share) = args.fail_above else {
        return Ok(ExitCode::SUCCESS);
    };
    let slower: Vec<String> = report
        .regressions(share)
        .map(|r| format!("{} {} tau={:e} ({:.3}x)", r.scene, r.solver, r.tau, r.ratio))
        .collect();
    if slower.is_empty() {
        return Ok(ExitCode::SUCCESS);
    }
    eprintln!(
        "slower by more than {:.1}% beyond the noise: {}",
        100.0 * share,
        slower.join(", ")
    );
    Ok(ExitCode::from(3))
}

/// The exit code of a finished experiment: 130 after Ctrl-C.
fn finished() -> ExitCode {
    match interrupted() {
        true => ExitCode::from(130),
        false => ExitCode::SUCCESS,
    }
}

fn dispatch(command: &Command) -> Result<ExitCode> {
    let registry = Arc::new(Registry::builtin());
    match command {
        Command::Compare(args) => {
            let done = compare::compare(args, &registry)?;
            if !args.output.quiet {
                print!("{}", markdown::compare::table1_markdown(&done.report));
            }
            println!(
                "wrote {} files to {}: table.md, table.csv, table.json, cases/, plots",
                done.files,
                done.dir.display()
            );
        }
        Command::SweepRho(args) => {
            let done = sweep_rho::sweep_rho(args, &registry)?;
            print!("{}", markdown::sweep::sweep_text(&done.report));
            println!(
                "wrote sweep.csv, sweep.json, sweep_ms.png/svg, sweep_iterations.png/svg to {}",
                done.dir.display()
            );
        }
        Command::TuneRho(args) => {
            let done = tune_rho::tune_rho(args, &registry)?;
            print!("{}", markdown::sweep::tune_text(&done.report));
            println!("wrote tune.json to {}", done.dir.display());
        }
        Command::Convergence(args) => {
            let done = convergence::convergence(args, &registry)?;
            println!(
                "wrote convergence.csv, convergence.json, convergence.png/svg, convergence_iterations.png/svg to {}",
                done.dir.display()
            );
        }
        Command::Stability(args) => {
            let done = stability::stability(args, &registry)?;
            if !args.output.quiet {
                print!("{}", markdown::stability::matrix_markdown(&done.report));
            }
            println!(
                "wrote stability.md, stability.csv, stability.json and the heat maps to {}",
                done.dir.display()
            );
        }
        Command::Perf(args) => {
            let args = perf::PerfArgs {
                exe: Some(std::env::current_exe()?),
                ..args.clone()
            };
            let done = perf::perf(&args, &registry)?;
            print!("{}", markdown::perf::perf_markdown(&done.report));
            println!("wrote {}/perf.md, perf.csv, perf.json", done.dir.display());
        }
        Command::Validate(args) => validated(args, &registry)?,
        Command::Diff(args) => return diffed(args),
        Command::Report { dir } => {
            for page in write_reports(dir)? {
                println!("wrote {}", page.display());
            }
        }
        Command::Plot { dir } => {
            for file in replot(dir)? {
                println!("wrote {}", file.display());
            }
        }
        Command::Run(args) => return run(args, &registry),
        Command::Snapshot(args) => println!("wrote {}", snapshot::snapshot(args)?.display()),
        Command::Solvers => solvers::print(&registry),
        Command::Plan { experiment } => return distributed::plan(experiment),
        Command::Work(args) => return distributed::run_work(args),
        Command::Collect { dir, any_build } => return distributed::collect(dir, *any_build),
    }
    Ok(finished())
}

/// `pfbench run`: 0 when completed, 130 when interrupted, 2 when it diverged, 1 (an error)
/// when the solver failed.
fn run(args: &single_run::RunArgs, registry: &Arc<Registry>) -> Result<ExitCode> {
    let done = single_run::run(args, registry)?;
    let s = &done.summary;
    if !args.output.quiet {
        print!("{}", markdown::run::run_text(s, &done.dir));
    }
    if let Some(m) = &s.message {
        if s.status == RunStatus::Failed {
            anyhow::bail!("{m}");
        }
        eprintln!("warning: {m}");
    }
    Ok(match s.status {
        RunStatus::Completed => ExitCode::SUCCESS,
        RunStatus::Interrupted => ExitCode::from(130),
        _ => ExitCode::from(2),
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    catch_interrupt();
    dispatch(&cli.command).unwrap_or_else(|e| {
        eprintln!("error: {e:#}");
        ExitCode::FAILURE
    })
}
