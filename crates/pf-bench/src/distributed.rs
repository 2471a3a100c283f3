//! `pfbench plan`, `pfbench work` and `pfbench collect`: an experiment split into its plan,
//! its cases run anywhere (a SLURM array task per group) and its report (docs/design.md §7.4).
//! The single-machine commands are the three in one process.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::Parser;
use pf_experiments::{Conducted, Mode, commands};
use pf_experiments::{
    Selection, check_build, group_table, load_plan, missing, work, working_directory,
};
use pf_schema::RunStatus;

use crate::args::work::WorkArgs;
use crate::cli::{Cli, Command};
use crate::{Pfbench, announce, finished};

/// The absolute form of the experiment directory `dir`.
fn absolute(dir: &Path) -> Result<PathBuf> {
    std::path::absolute(dir).with_context(|| format!("{}: cannot resolve", dir.display()))
}

/// Makes `dir`'s working directory (its `inputs/`, for a planned experiment) the process's.
fn enter(dir: &Path, plan: &pf_schema::Plan) -> Result<()> {
    if let Some(wd) = working_directory(dir, plan) {
        std::env::set_current_dir(&wd)
            .with_context(|| format!("{}: cannot enter the inputs folder", wd.display()))?;
    }
    Ok(())
}

/// Parses an experiment's command line as `pfbench` would.
fn parse_experiment(args: &[String]) -> Result<Command> {
    let argv = std::iter::once("pfbench".to_string()).chain(args.iter().cloned());
    Cli::try_parse_from(argv)
        .map(|cli| cli.command)
        .map_err(|e| anyhow::anyhow!("{}", e.render().to_string().trim_end()))
}

impl Pfbench {
    /// `pfbench plan EXPERIMENT ARGS... --out DIR`.
    pub(crate) fn plan(&self, experiment: &[String]) -> Result<ExitCode> {
        let command = parse_experiment(experiment)?;
        let Some((name, options)) = command.experiment() else {
            bail!(
                "only an experiment can be planned: {}",
                self.experiments.names()
            );
        };
        let mode = Mode::Plan {
            invocation: experiment.to_vec(),
        };
        let Conducted::Planned { dir, cases } = self
            .experiments
            .find(name)?
            .conduct(options, mode, &self.env)?
        else {
            bail!("pfbench plan: the experiment ran instead of being planned");
        };
        let plan = load_plan(&dir)?;
        print!("{}", group_table(&dir, &plan));
        let d = dir.display();
        println!(
            "planned {cases} cases into {d}; run them with `pfbench work {d}` (here), `pfbench \
             work {d} --shard K/N`, or `scripts/slurm/submit.sh {d}`; then `pfbench collect {d}`"
        );
        Ok(ExitCode::SUCCESS)
    }

    /// `pfbench work DIR ...`: 0 when every selected case has its result (whatever its
    /// status), 1 when some are still incomplete.
    pub(crate) fn work(&self, args: &WorkArgs) -> Result<ExitCode> {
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
        let env = (self.env.registry.clone(), self.env.child_exe.clone());
        let done = work(&dir, &plan, &selection, args.quiet, env)?;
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
    pub(crate) fn collect(&self, dir: &Path, any_build: bool) -> Result<ExitCode> {
        let dir = absolute(dir)?;
        enter(&dir, &load_plan(&dir)?)?;
        announce(&commands::collect(
            &self.experiments,
            &dir,
            any_build,
            &self.env,
        )?);
        Ok(finished())
    }
}
