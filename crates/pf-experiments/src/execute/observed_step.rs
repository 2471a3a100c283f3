//! One step of a case observed after every outer iteration, with the time spent observing
//! left out of the times the observer is given (the per-iteration studies' common loop).

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use crate::error::Result;
use pf_core::observe::Observed;
use pf_core::{Solver, StepRecord, Stepper, StopRule};

use pf_core::cpu_time::process_cpu_time;

/// The cost of a step so far, the time spent observing it left out.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Elapsed {
    /// Wall time.
    pub wall: Duration,
    /// The process's CPU time (every thread, user + system).
    pub cpu: Duration,
}

/// Steps `stepper` once more under `stop`, calling `observe(iteration, since)` after each
/// outer iteration, `since` being the wall and CPU time from the start of the step minus
/// the time spent in earlier calls of `observe`; `observe` breaks to end the iterations
/// there.
pub(crate) fn observed_step(
    stepper: &mut Stepper,
    solver: &mut Solver,
    stop: StopRule,
    pool: &rayon::ThreadPool,
    mut observe: impl FnMut(&Observed, Elapsed) -> ControlFlow<()> + Send,
) -> Result<StepRecord> {
    stepper.set_stop(stop)?;
    let record = pool.install(|| {
        let (start, cpu_start) = (Instant::now(), process_cpu_time());
        let mut paused = Elapsed {
            wall: Duration::ZERO,
            cpu: Duration::ZERO,
        };
        stepper.step_observed(solver, &mut |o| {
            let (now, cpu_now) = (Instant::now(), process_cpu_time());
            let since = Elapsed {
                wall: now - start - paused.wall,
                cpu: (cpu_now - cpu_start).saturating_sub(paused.cpu),
            };
            let flow = observe(o, since);
            paused.wall += now.elapsed();
            paused.cpu += process_cpu_time().saturating_sub(cpu_now);
            flow
        })
    })?;
    Ok(record)
}
