//! One run of an experiment: a solver from a built world's start state, with an optional
//! stop rule of its own, its `steps.csv` written as it goes and a progress bar on a terminal.

use std::path::Path;

use anyhow::{Context, Result};
use pf_core::{Stepper, StopRule};
use pf_scenes::World;

use crate::report::{RunFigures, StepsCsv};
use crate::run::SolverInfo;
use crate::simulate::{Outcome, simulate, step_bar};

/// What a trial runs.
pub struct TrialSpec<'a> {
    /// The solver spec.
    pub solver: &'a str,
    /// The stop rule (default: the scene's).
    pub stop: Option<StopRule>,
    /// Steps to run.
    pub steps: usize,
    /// Steps left out of the timing figures.
    pub warmup: usize,
    /// Where to write its steps.csv (none: not written).
    pub csv: Option<&'a Path>,
    /// The progress bar's message.
    pub label: &'a str,
    /// No progress bar.
    pub quiet: bool,
}

impl<'a> TrialSpec<'a> {
    /// `steps` steps of `solver` under the scene's stop rule, no steps.csv.
    pub fn new(solver: &'a str, steps: usize, warmup: usize, label: &'a str, quiet: bool) -> Self {
        Self {
            solver,
            stop: None,
            steps,
            warmup,
            csv: None,
            label,
            quiet,
        }
    }

    /// The same, writing its steps.csv to `path`.
    pub fn with_csv(self, path: &'a Path) -> Self {
        Self {
            csv: Some(path),
            ..self
        }
    }

    /// The same, under another stop rule.
    pub fn with_stop(self, stop: StopRule) -> Self {
        Self {
            stop: Some(stop),
            ..self
        }
    }
}

/// A finished trial.
pub struct Trial {
    /// The solver as resolved.
    pub info: SolverInfo,
    /// The stop rule used.
    pub stop: StopRule,
    /// The records and how it ended.
    pub outcome: Outcome,
    /// The records aggregated.
    pub figures: RunFigures,
    /// The final state.
    pub stepper: Stepper,
}

/// Runs `spec` from `world`'s start state in `pool`.
pub fn trial(world: &World, spec: &TrialSpec, pool: &rayon::ThreadPool) -> Result<Trial> {
    let (info, mut solver) = SolverInfo::build(spec.solver)?;
    let mut world = world.clone();
    if let Some(stop) = spec.stop {
        world.scheme.stop = stop;
    }
    let stop = world.scheme.stop;
    let mut stepper = pool.install(|| world.into_stepper());
    let mut csv = match spec.csv {
        Some(path) => {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("{}: cannot create", dir.display()))?;
            }
            Some(StepsCsv::create(path)?)
        }
        None => None,
    };
    let progress = step_bar(spec.steps, spec.quiet);
    progress.set_message(spec.label.to_string());
    let outcome = simulate(&mut stepper, &mut solver, spec.steps, pool, |r, _| {
        if let Some(csv) = csv.as_mut() {
            csv.push(r)?;
        }
        progress.inc(1);
        Ok(())
    })?;
    progress.finish_and_clear();
    let figures = RunFigures::of(&outcome.records, spec.warmup);
    Ok(Trial {
        info,
        stop,
        outcome,
        figures,
        stepper,
    })
}
