//! `pfbench plan`, `pfbench work` and `pfbench collect`: an experiment split into its plan,
//! its cases run anywhere (a SLURM array task per group) and its report (docs/design.md §7.4).
//! The single-machine commands are the three in one process.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;
use pf_experiments::execute::runner::{PlanWritten, RunMode};
use pf_experiments::execute::work::{
    Selection, check_build, group_table, load_plan, missing, parse_shard, work, working_directory,
};
use pf_experiments::experiments::options::{OutputArgs, default_threads};
use pf_experiments::schema::metadata::Metadata;
use pf_experiments::schema::plan::PlanOrigin;
use pf_experiments::schema::status::RunStatus;

use crate::{Cli, Command, dispatch};

/// Options of `pfbench work`.
#[derive(clap::Args)]
pub struct WorkArgs {
    /// The experiment directory (written by `pfbench plan`, or by any experiment).
    dir: PathBuf,
    /// Run this case alone, in this process.
    #[arg(long, conflicts_with_all = ["shard", "array"])]
    case: Option<String>,
    /// Run shard K of N: the groups whose index is K-1 modulo N.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "array")]
    shard: Option<(usize, usize)>,
    /// Run the group given by SLURM_ARRAY_TASK_ID (one array task per group).
    #[arg(long)]
    array: bool,
    /// List the selected cases that are not complete before running them.
    #[arg(long)]
    missing: bool,
    /// Print the plan's groups (index, threads, cases complete, cases, ids) and run nothing.
    #[arg(long, conflicts_with_all = ["case", "shard", "array", "missing"])]
    groups: bool,
    /// Run even when this binary is not the build that wrote the plan.
    #[arg(long)]
    any_build: bool,
    /// No progress output.
    #[arg(long, short)]
    quiet: bool,
}

/// What `plan` and `collect` set in an experiment's options.
struct Controls<'a> {
    out: &'a mut Option<PathBuf>,
    force: &'a mut bool,
    resume: &'a mut bool,
    mode: &'a mut RunMode,
    /// The thread count of every case (none: perf's list, given or defaulted).
    threads: Option<&'a mut Option<usize>>,
}

impl<'a> Controls<'a> {
    fn of(o: &'a mut OutputArgs) -> Self {
        Self {
            out: &mut o.out,
            force: &mut o.force,
            resume: &mut o.resume,
            mode: &mut o.mode,
            threads: Some(&mut o.threads),
        }
    }
}

/// The options of a command `pfbench plan` can split; an error for the others.
fn plannable(command: &mut Command) -> Result<Controls<'_>> {
    Ok(match command {
        Command::Compare(a) => Controls::of(&mut a.output),
        Command::SweepRho(a) => Controls::of(&mut a.output),
        Command::Convergence(a) => Controls::of(&mut a.output),
        Command::Stability(a) => Controls::of(&mut a.output),
        Command::Validate(a) => Controls::of(&mut a.output),
        Command::Perf(a) => Controls {
            out: &mut a.out,
            force: &mut a.force,
            resume: &mut a.resume,
            mode: &mut a.mode,
            threads: None,
        },
        Command::TuneRho(_) => bail!(
            "tune-rho plans each round of its search from the results of the one before, so \
             it cannot be planned ahead; run it on one machine, or plan a sweep-rho"
        ),
        _ => bail!(
            "only an experiment can be planned: compare, sweep-rho, convergence, stability, \
             perf or validate"
        ),
    })
}

/// Parses an experiment's command line as `pfbench` would.
fn parse_experiment(args: &[String]) -> Result<Command> {
    let argv = std::iter::once("pfbench".to_string()).chain(args.iter().cloned());
    Cli::try_parse_from(argv)
        .map(|cli| cli.command)
        .map_err(|e| anyhow::anyhow!("{}", e.render().to_string().trim_end()))
}

/// `pfbench plan EXPERIMENT ARGS... --out DIR`.
pub fn plan(experiment: &[String]) -> Result<ExitCode> {
    let mut command = parse_experiment(experiment)?;
    let controls = plannable(&mut command)?;
    let Some(dir) = controls.out.clone() else {
        bail!("pfbench plan: give the experiment directory with --out DIR");
    };
    let mut invocation = experiment.to_vec();
    let mut threads = 1;
    if let Some(t) = controls.threads {
        threads = t.unwrap_or_else(default_threads);
        if t.is_none() {
            invocation.extend(["--threads".to_string(), threads.to_string()]);
            *t = Some(threads);
        }
    }
    *controls.mode = RunMode::Plan(Box::new(PlanOrigin {
        invocation,
        built_by: Metadata::collect(threads),
        inputs: Vec::new(),
    }));
    let existed = dir.exists();
    let refused = match dispatch(&command) {
        Err(e) if e.downcast_ref::<PlanWritten>().is_some() => None,
        Err(e) => Some(e),
        Ok(_) => Some(anyhow::anyhow!(
            "pfbench plan: the experiment ran instead of being planned"
        )),
    };
    if let Some(e) = refused {
        // A directory this command made holds nothing worth keeping.
        if !existed {
            let _ = std::fs::remove_dir_all(&dir);
        }
        return Err(e);
    }
    let plan = load_plan(&dir)?;
    print!("{}", group_table(&dir, &plan));
    let d = dir.display();
    println!(
        "planned {} cases into {d}; run them with `pfbench work {d}` (here), `pfbench work {d} \
         --shard K/N`, or `scripts/slurm/submit.sh {d}`; then `pfbench collect {d}`",
        plan.cases.len()
    );
    Ok(ExitCode::SUCCESS)
}

/// The absolute form of the experiment directory `dir`.
fn absolute(dir: &Path) -> Result<PathBuf> {
    std::path::absolute(dir).with_context(|| format!("{}: cannot resolve", dir.display()))
}

/// Makes `dir`'s working directory (its `inputs/`, for a planned experiment) the process's.
fn enter(dir: &Path, plan: &pf_experiments::schema::plan::Plan) -> Result<()> {
    if let Some(wd) = working_directory(dir, plan) {
        std::env::set_current_dir(&wd)
            .with_context(|| format!("{}: cannot enter the inputs folder", wd.display()))?;
    }
    Ok(())
}

/// `pfbench work DIR ...`: 0 when every selected case has its result (whatever its status),
/// 1 when some are still incomplete.
pub fn run_work(args: &WorkArgs) -> Result<ExitCode> {
    let dir = absolute(&args.dir)?;
    let plan = load_plan(&dir)?;
    if args.groups {
        print!("{}", group_table(&dir, &plan));
        return Ok(ExitCode::SUCCESS);
    }
    check_build(&plan, args.any_build)?;
    enter(&dir, &plan)?;
    let selection = Selection {
        case: args.case.clone(),
        shard: args.shard,
        array: args.array,
    };
    if args.missing {
        let ids = missing(&dir, &plan, &selection)?;
        println!("not complete ({}): {}", ids.len(), ids.join(" "));
    }
    let exe = std::env::current_exe().ok();
    let done = work(&dir, &plan, &selection, args.quiet, exe)?;
    let run: Vec<_> = done.results.done.iter().map(|(_, s)| s.status).collect();
    let completed = run.iter().filter(|s| **s == RunStatus::Completed).count();
    println!(
        "cases with results: {} of the {} selected ({} completed, {} ended early; {} were not complete before)",
        run.len(),
        done.selected,
        completed,
        run.len() - completed,
        done.missing.len()
    );
    let left = missing(&dir, &plan, &selection)?;
    if left.is_empty() {
        return Ok(ExitCode::SUCCESS);
    }
    eprintln!(
        "still not complete ({}): {} (a case that failed without a summary, ran elsewhere at \
         the same time or was interrupted); run `pfbench work {} --missing` again",
        left.len(),
        left.join(" "),
        dir.display()
    );
    Ok(ExitCode::FAILURE)
}

/// `pfbench collect DIR`: the planned experiment's report from its complete cases.
pub fn collect(dir: &Path, any_build: bool) -> Result<ExitCode> {
    let dir = absolute(dir)?;
    let plan = load_plan(&dir)?;
    let Some(origin) = &plan.origin else {
        bail!(
            "{}: plan.json was not written by `pfbench plan`; run its experiment again with \
             --resume --out {} to report it",
            dir.display(),
            dir.display()
        );
    };
    check_build(&plan, any_build)?;
    let mut command = parse_experiment(&origin.invocation)
        .with_context(|| format!("{}: plan.json's invocation", dir.display()))?;
    let controls = plannable(&mut command)?;
    *controls.out = Some(dir.clone());
    *controls.resume = true;
    *controls.force = false;
    *controls.mode = RunMode::Collect;
    enter(&dir, &plan)?;
    dispatch(&command)
}
