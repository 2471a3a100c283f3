//! The step loop every command shares: a stepper advanced with a solver for a number of
//! steps inside a thread pool, stopping at a solver failure, a diverged step or Ctrl-C, each
//! record handed to the caller as it comes; between steps it waits while paused (pause.rs).

use pf_core::{Solver, StepRecord, StepStatus, Stepper};

use super::interrupt::interrupted;
use super::pause::wait_while_paused;
use crate::error::Result;
use pf_schema::RunStatus;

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

/// How a run ended.
pub(crate) struct Outcome {
    /// How it ended.
    pub status: RunStatus,
    /// Why it stopped early, for the report.
    pub message: Option<String>,
}

/// Where a run may end before its last step: a simulated time (s) and a blow-up speed (m/s).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Ends {
    /// Stop once the simulated time reaches this.
    pub until: Option<f64>,
    /// Stop as diverged after a step whose fastest particle is faster than this.
    pub blow_up: Option<f64>,
}

/// Advances `stepper` by up to `steps` steps with `solver`, each in `pool`, stopping early
/// at `ends`; `after_step` sees each record and the state after it (its errors end the run
/// with that error).
pub(crate) fn simulate(
    stepper: &mut Stepper,
    solver: &mut Solver,
    steps: usize,
    ends: Ends,
    pool: &rayon::ThreadPool,
    mut after_step: impl FnMut(&StepRecord, &Stepper) -> Result<()>,
) -> Result<Outcome> {
    for done in 0..steps {
        // A relative margin keeps a duration that is a whole number of steps from rounding
        // into one more step.
        if ends
            .until
            .is_some_and(|t| stepper.time() >= t * (1.0 - 1e-12))
        {
            break;
        }
        wait_while_paused();
        if interrupted() {
            return Ok(Outcome {
                message: Some(format!(
                    "interrupted (Ctrl-C) after {done} of {steps} steps"
                )),
                status: RunStatus::Interrupted,
            });
        }
        let record = match pool.install(|| stepper.step(solver)) {
            Ok(r) => r,
            Err(e) => {
                return Ok(Outcome {
                    status: RunStatus::Failed,
                    message: Some(format!("step {}: {e}", stepper.steps() + 1)),
                });
            }
        };
        after_step(&record, stepper)?;
        let blown = ends.blow_up.filter(|&v| record.max_speed > v).map(|v| {
            format!(
                "blow-up: speed {:.1} m/s > {v:.1} m/s in step {}; the run stopped",
                record.max_speed, record.step
            )
        });
        let diverged = record
            .diverged()
            .then(|| divergence_message(&record))
            .or(blown);
        if diverged.is_some() {
            return Ok(Outcome {
                status: RunStatus::Diverged,
                message: diverged,
            });
        }
    }
    Ok(Outcome {
        status: RunStatus::Completed,
        message: None,
    })
}
