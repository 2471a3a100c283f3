//! The step loop every command shares: a stepper advanced with a solver for a number of
//! steps inside a thread pool, stopping at a solver failure, a diverged step or Ctrl-C, each
//! record handed to the caller as it comes.

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use pf_core::{Solver, StepRecord, StepStatus, Stepper};
use serde::{Deserialize, Serialize};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// Every step was done.
    Completed,
    /// A value became NaN or infinite; the run stopped at that step.
    Diverged,
    /// The solver failed; the run stopped.
    Failed,
    /// Ctrl-C (SIGINT) stopped the run after the steps done.
    Interrupted,
}

/// A progress bar over `steps` steps on stderr (hidden when `quiet` or stderr is not a
/// terminal); its message is set by the caller.
pub fn step_bar(steps: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(steps as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} steps  {msg}  [{elapsed_precise}, eta {eta}]",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Makes Ctrl-C (SIGINT) end the current run after its step instead of killing the process.
pub fn catch_interrupt() {
    // Without a handler (e.g. one already set) Ctrl-C still ends the process, only abruptly.
    let _ = ctrlc::set_handler(|| INTERRUPTED.store(true, Ordering::SeqCst));
}

/// Whether Ctrl-C was pressed.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Why a diverged step ended the run.
fn divergence_message(r: &StepRecord) -> String {
    let at = r
        .failed_iteration
        .map_or(String::new(), |k| format!(" from outer iteration {k}"));
    match r.status {
        StepStatus::Diverged => format!(
            "the outer iteration blew up in step {}{at}: its displacement grew for {} iterations in a row, also without acceleration; the run stopped",
            r.step,
            pf_core::step::GROWTH_LIMIT
        ),
        _ => format!(
            "NaN or infinite positions in step {}{at}; the run stopped",
            r.step
        ),
    }
}

/// The records of a run and how it ended.
pub struct Outcome {
    /// One record per step done.
    pub records: Vec<StepRecord>,
    /// How it ended.
    pub status: RunStatus,
    /// Why it stopped early, for the report.
    pub message: Option<String>,
}

/// Advances `stepper` by up to `steps` steps with `solver`, each in `pool`; `after_step` sees
/// each record and the state after it (its errors end the run with that error).
pub fn simulate(
    stepper: &mut Stepper,
    solver: &mut Solver,
    steps: usize,
    pool: &rayon::ThreadPool,
    mut after_step: impl FnMut(&StepRecord, &Stepper) -> Result<()>,
) -> Result<Outcome> {
    let mut records = Vec::with_capacity(steps);
    for _ in 0..steps {
        if interrupted() {
            return Ok(Outcome {
                message: Some(format!(
                    "interrupted (Ctrl-C) after {} of {steps} steps",
                    records.len()
                )),
                records,
                status: RunStatus::Interrupted,
            });
        }
        let record = match pool.install(|| stepper.step(solver)) {
            Ok(r) => r,
            Err(e) => {
                return Ok(Outcome {
                    records,
                    status: RunStatus::Failed,
                    message: Some(format!("step {}: {e}", stepper.steps() + 1)),
                });
            }
        };
        after_step(&record, stepper)?;
        let diverged = record.diverged().then(|| divergence_message(&record));
        records.push(record);
        if diverged.is_some() {
            return Ok(Outcome {
                records,
                status: RunStatus::Diverged,
                message: diverged,
            });
        }
    }
    Ok(Outcome {
        records,
        status: RunStatus::Completed,
        message: None,
    })
}
