//! The per-step metrics record (docs/design.md §5): wall-time split, iteration counts, stop residual,
//! density error, speed, time step and the NaN and escape flags.

use std::time::{Duration, Instant};

use crate::WorkCount;
use crate::cpu_time::process_cpu_time;

/// How a time step ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepStatus {
    /// The stop rule was met.
    Converged,
    /// `K_max` outer iterations were done without meeting the stop rule.
    MaxIterations,
    /// A position became NaN or infinite; the state is not usable any more.
    NonFinite,
    /// The outer iteration blew up: its displacement kept growing even unaccelerated.
    Diverged,
    /// The observer of [`crate::Stepper::step_observed`] ended the iterations.
    Stopped,
}

/// The process's CPU time (user + system of every thread, ms) in each part of a step, read
/// around the same stages as the wall times: idle worker threads waiting for work count
/// while they spin, not while they sleep (docs/design.md §5.13).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageCpu {
    /// The neighbour search.
    pub neighbour_ms: f64,
    /// The local steps.
    pub local_ms: f64,
    /// The global steps, the backend's preparation included.
    pub global_ms: f64,
    /// Everything else.
    pub other_ms: f64,
}

impl StageCpu {
    /// The whole step.
    pub fn total_ms(&self) -> f64 {
        self.neighbour_ms + self.local_ms + self.global_ms + self.other_ms
    }
}

/// Everything measured in one time step.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Step number, from 1.
    pub step: usize,
    /// Simulated time at the end of the step (s).
    pub time: f64,
    /// Time step size used (s).
    pub h: f64,
    /// Wall time of the neighbour search (ms).
    pub neighbour_ms: f64,
    /// Wall time of all local steps (ms).
    pub local_ms: f64,
    /// Wall time of all global steps, including the backend's per-step preparation (ms).
    pub global_ms: f64,
    /// The backend's once-per-step preparation (assembly, factorisation), part of `global_ms`.
    pub prepare_ms: f64,
    /// Stored entries of the backend's factorisation this step (0 for none).
    pub factor_entries: usize,
    /// Wall time of everything else: inertial target, acceleration, stop test, velocity
    /// update, density error, reordering (ms).
    pub other_ms: f64,
    /// The process's CPU time (every thread, user + system) in the same four parts.
    pub cpu: StageCpu,
    /// Outer (local/global) iterations.
    pub outer_iterations: usize,
    /// Inner iterations of the global solver, summed over the outer iterations.
    pub inner_iterations: usize,
    /// Accelerator restarts (omega back to 1 after a growing displacement).
    pub restarts: usize,
    /// Divergence safeguard events: the accelerator switched off after the displacement grew
    /// for `GROWTH_LIMIT` iterations (see the step module), and the final divergence, if any.
    pub safeguards: usize,
    /// The outer iteration where a blow-up or a non-finite value began (1-based), if any.
    pub failed_iteration: Option<usize>,
    /// The accelerator's spectral-radius estimate in this step (none without accelerator).
    pub rho: Option<f64>,
    /// The last outer iteration's stop-rule quantity over `d` (docs/design.md eq. 5.1a or 5.1b;
    /// by default `max_j |X_j(k+1) - X_j(k)| / d`; compare with tau).
    pub stop_residual: f64,
    /// How the step ended.
    pub status: StepStatus,
    /// Mean of `C_i = max(rho_i/rho0 - 1, 0)` over the fluid at the end of the step.
    pub density_error_mean: f64,
    /// Max of `C_i` at the end of the step.
    pub density_error_max: f64,
    /// 99th percentile of `C_i` over the fluid at the end of the step.
    pub density_error_p99: f64,
    /// Largest fluid speed at the end of the step (m/s).
    pub max_speed: f64,
    /// Fluid particles outside the container or inside an obstacle at the end of the step.
    pub escaped: usize,
    /// Fluid particles the container's walls or an obstacle put back in this step
    /// ([`crate::Walls`]).
    pub wall_contacts: usize,
    /// Particles whose correction the bound `max_correction` held in the step's last outer
    /// iteration (0 without the bound).
    pub bounded_corrections: usize,
    /// Particles whose speed the bound `max_speed_gain` held at the end of the step (0
    /// without the bound).
    pub speed_capped: usize,
    /// The step's counted work (docs/design.md §5.12).
    pub work: WorkCount,
}

impl StepRecord {
    /// Total wall time of the step (ms).
    pub fn total_ms(&self) -> f64 {
        self.neighbour_ms + self.local_ms + self.global_ms + self.other_ms
    }

    /// Whether any value became NaN or infinite.
    pub fn non_finite(&self) -> bool {
        self.status == StepStatus::NonFinite
    }

    /// Whether the run cannot go on: a non-finite value or a blown-up outer iteration.
    pub fn diverged(&self) -> bool {
        matches!(self.status, StepStatus::NonFinite | StepStatus::Diverged)
    }
}

/// Accumulates the wall time and the process's CPU time of one stage over many calls.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct StageTimer {
    wall: Duration,
    cpu: Duration,
}

impl StageTimer {
    /// Runs `f`, adding its wall time and CPU time to this stage.
    #[inline]
    pub(crate) fn time<T>(&mut self, f: impl FnOnce() -> T) -> T {
        let (start, cpu) = (Instant::now(), process_cpu_time());
        let out = f();
        self.wall += start.elapsed();
        self.cpu += process_cpu_time().saturating_sub(cpu);
        out
    }

    /// The accumulated wall time in milliseconds.
    pub(crate) fn ms(&self) -> f64 {
        self.wall.as_secs_f64() * 1e3
    }

    /// The accumulated CPU time of the process (every thread) in milliseconds.
    pub(crate) fn cpu_ms(&self) -> f64 {
        self.cpu.as_secs_f64() * 1e3
    }
}

/// The `q` quantile of `values` (the value at rank `ceil(q n)`, 1-based; 0 for none), found
/// by selection, which reorders `values`.
pub(crate) fn percentile_in_place(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let rank = ((q * values.len() as f64).ceil() as usize).clamp(1, values.len()) - 1;
    *values.select_nth_unstable_by(rank, f64::total_cmp).1
}

#[cfg(test)]
mod tests {
    use super::percentile_in_place;
    use crate::random::Sequence;

    #[test]
    fn percentile_by_selection_matches_sorting() {
        let mut rng = Sequence::new(7);
        for n in [1usize, 2, 99, 100, 101, 1000, 4321] {
            let values: Vec<f64> = (0..n).map(|_| rng.unit()).collect();
            let mut sorted = values.clone();
            sorted.sort_by(f64::total_cmp);
            let expected = sorted[((0.99 * n as f64).ceil() as usize).max(1) - 1];
            assert_eq!(
                percentile_in_place(&mut values.clone(), 0.99),
                expected,
                "n = {n}"
            );
        }
        assert_eq!(percentile_in_place(&mut [], 0.99), 0.0);
    }
}
