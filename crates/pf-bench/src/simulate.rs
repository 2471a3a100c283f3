//! The step loop every command shares: a stepper advanced with a solver for a number of
//! steps inside a thread pool, stopping at a solver failure or a non-finite state, each
//! record handed to the caller as it comes.

use anyhow::Result;
use pf_core::{Solver, StepRecord, Stepper};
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
        let diverged = record.non_finite().then(|| {
            format!(
                "NaN or infinite positions in step {} (outer iteration {}); the run stopped",
                record.step, record.outer_iterations
            )
        });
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
