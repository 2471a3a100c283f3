//! The figures of one run, aggregated from its `steps.csv` rows alone (docs/design.md §5):
//! timing figures skip the warm-up steps, every other figure covers every step.

use serde::{Deserialize, Serialize};

use super::real;
use super::status::StepOutcome;
use super::steps::StepRow;

/// Aggregates of a run's steps.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunFigures {
    /// Steps done.
    pub steps: usize,
    /// Steps left out of the timing figures.
    pub warmup_steps: usize,
    /// Simulated time (s).
    #[serde(with = "real")]
    pub simulated_time_s: f64,
    /// Mean wall time per step after warm-up (ms).
    #[serde(with = "real")]
    pub mean_ms_per_step: f64,
    /// Median wall time per step after warm-up (ms).
    #[serde(with = "real")]
    pub median_ms_per_step: f64,
    /// Wall time per simulated second after warm-up (ms).
    #[serde(with = "real")]
    pub ms_per_simulated_s: f64,
    /// Mean of the neighbour search per step after warm-up (ms).
    #[serde(with = "real")]
    pub mean_neighbour_ms: f64,
    /// Mean of the local steps per step after warm-up (ms).
    #[serde(with = "real")]
    pub mean_local_ms: f64,
    /// Mean of the global steps per step after warm-up (ms).
    #[serde(with = "real")]
    pub mean_global_ms: f64,
    /// Mean of the rest per step after warm-up (ms).
    #[serde(with = "real")]
    pub mean_other_ms: f64,
    /// Mean CPU time of the process per step after warm-up (ms; NaN when not recorded).
    #[serde(default = "unknown", with = "real")]
    pub mean_cpu_ms_per_step: f64,
    /// Mean CPU time of the neighbour search per step after warm-up (ms).
    #[serde(default = "unknown", with = "real")]
    pub mean_neighbour_cpu_ms: f64,
    /// Mean CPU time of the local steps per step after warm-up (ms).
    #[serde(default = "unknown", with = "real")]
    pub mean_local_cpu_ms: f64,
    /// Mean CPU time of the global steps per step after warm-up (ms).
    #[serde(default = "unknown", with = "real")]
    pub mean_global_cpu_ms: f64,
    /// Mean outer iterations per step (all steps).
    #[serde(with = "real")]
    pub outer_iterations_per_step: f64,
    /// Mean inner iterations per step (all steps).
    #[serde(with = "real")]
    pub inner_iterations_per_step: f64,
    /// Steps that hit `K_max`.
    pub steps_at_max_iterations: usize,
    /// Accelerator restarts (omega back to 1), all steps.
    pub restarts: usize,
    /// Divergence safeguard events, all steps.
    pub safeguards: usize,
    /// Mean of the accelerator's per-step rho (none without accelerator).
    #[serde(with = "real::option")]
    pub rho_mean: Option<f64>,
    /// Smallest per-step rho.
    #[serde(with = "real::option")]
    pub rho_min: Option<f64>,
    /// Largest per-step rho.
    #[serde(with = "real::option")]
    pub rho_max: Option<f64>,
    /// Mean over steps of the mean density error.
    #[serde(with = "real")]
    pub density_error_mean: f64,
    /// Max over steps of the max density error.
    #[serde(with = "real")]
    pub density_error_max: f64,
    /// Mean over steps of the 99th percentile of the density error (NaN when not recorded).
    #[serde(default = "unknown", with = "real")]
    pub density_error_p99_mean: f64,
    /// Max over steps of the mean density error (the artifact bound's figure).
    #[serde(with = "real")]
    pub worst_mean_density_error: f64,
    /// Largest speed seen (m/s).
    #[serde(with = "real")]
    pub max_speed_m_s: f64,
    /// Largest number of escaped particles in a step.
    pub max_escaped: usize,
    /// First step with an escaped particle.
    pub first_escape_step: Option<usize>,
    /// Particles the container's walls put back, summed over steps (0 in reports written
    /// before it was recorded).
    #[serde(default)]
    pub wall_contacts: usize,
    /// First step in which the walls put a particle back.
    #[serde(default)]
    pub first_wall_contact_step: Option<usize>,
    /// Steps in which the correction bound held a particle at the end (0 without it).
    #[serde(default)]
    pub bounded_steps: usize,
    /// The most particles the correction bound held at the end of a step.
    #[serde(default)]
    pub max_bounded: usize,
    /// Steps in which the speed-gain bound held a particle (0 without it).
    #[serde(default)]
    pub speed_capped_steps: usize,
    /// The most particles the speed-gain bound held in a step.
    #[serde(default)]
    pub max_speed_capped: usize,
    /// First step with a NaN or infinite value.
    pub first_non_finite_step: Option<usize>,
    /// First step that diverged (a non-finite value or a blown-up outer iteration).
    pub first_diverged_step: Option<usize>,
}

fn unknown() -> f64 {
    f64::NAN
}

/// The mean of `v` (NaN for none).
pub fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 { f64::NAN } else { s / n as f64 }
}

/// The median of `v` (NaN for none).
pub fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

impl RunFigures {
    /// Aggregates `rows`, leaving the first `warmup` out of the timing (all of them are
    /// used when the run is no longer than its warm-up).
    pub fn of(rows: &[StepRow], warmup: usize) -> Self {
        let warmup = if rows.len() > warmup { warmup } else { 0 };
        let timed = &rows[warmup..];
        let timed_sim: f64 = timed.iter().map(|r| r.h_s).sum();
        let timed_ms: f64 = timed.iter().map(|r| r.total_ms).sum();
        let rhos: Vec<f64> = rows.iter().filter_map(|r| r.rho).collect();
        let worst = |f: fn(&StepRow) -> f64| rows.iter().map(f).fold(0.0, f64::max);
        Self {
            steps: rows.len(),
            warmup_steps: warmup,
            simulated_time_s: rows.last().map_or(0.0, |r| r.time_s),
            mean_ms_per_step: mean(timed.iter().map(|r| r.total_ms)),
            median_ms_per_step: median(timed.iter().map(|r| r.total_ms).collect()),
            ms_per_simulated_s: timed_ms / timed_sim,
            mean_neighbour_ms: mean(timed.iter().map(|r| r.neighbour_ms)),
            mean_local_ms: mean(timed.iter().map(|r| r.local_ms)),
            mean_global_ms: mean(timed.iter().map(|r| r.global_ms)),
            mean_other_ms: mean(timed.iter().map(|r| r.other_ms)),
            mean_cpu_ms_per_step: mean(timed.iter().map(|r| r.cpu_ms)),
            mean_neighbour_cpu_ms: mean(timed.iter().map(|r| r.neighbour_cpu_ms)),
            mean_local_cpu_ms: mean(timed.iter().map(|r| r.local_cpu_ms)),
            mean_global_cpu_ms: mean(timed.iter().map(|r| r.global_cpu_ms)),
            outer_iterations_per_step: mean(rows.iter().map(|r| r.outer_iterations as f64)),
            inner_iterations_per_step: mean(rows.iter().map(|r| r.inner_iterations as f64)),
            steps_at_max_iterations: rows
                .iter()
                .filter(|r| r.status == StepOutcome::MaxIterations)
                .count(),
            restarts: rows.iter().map(|r| r.restarts).sum(),
            safeguards: rows.iter().map(|r| r.safeguards).sum(),
            rho_mean: rhos.first().map(|_| mean(rhos.iter().copied())),
            rho_min: rhos.iter().copied().reduce(f64::min),
            rho_max: rhos.iter().copied().reduce(f64::max),
            density_error_mean: mean(rows.iter().map(|r| r.density_error_mean)),
            density_error_max: worst(|r| r.density_error_max),
            density_error_p99_mean: mean(rows.iter().map(|r| r.density_error_p99)),
            worst_mean_density_error: worst(|r| r.density_error_mean),
            max_speed_m_s: worst(|r| r.max_speed_m_s),
            max_escaped: rows.iter().map(|r| r.escaped).max().unwrap_or(0),
            first_escape_step: rows.iter().find(|r| r.escaped > 0).map(|r| r.step),
            wall_contacts: rows.iter().map(|r| r.wall_contacts).sum(),
            first_wall_contact_step: rows.iter().find(|r| r.wall_contacts > 0).map(|r| r.step),
            bounded_steps: rows.iter().filter(|r| r.bounded_corrections > 0).count(),
            max_bounded: rows
                .iter()
                .map(|r| r.bounded_corrections)
                .max()
                .unwrap_or(0),
            speed_capped_steps: rows.iter().filter(|r| r.speed_capped > 0).count(),
            max_speed_capped: rows.iter().map(|r| r.speed_capped).max().unwrap_or(0),
            first_non_finite_step: rows.iter().find(|r| r.non_finite()).map(|r| r.step),
            first_diverged_step: rows.iter().find(|r| r.diverged()).map(|r| r.step),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: usize, ms: f64, outer: usize, status: StepOutcome) -> StepRow {
        StepRow {
            status,
            density_error_mean: 0.001 * step as f64,
            ..StepRow {
                step,
                time_s: 0.002 * step as f64,
                h_s: 0.002,
                total_ms: ms,
                local_ms: ms,
                outer_iterations: outer,
                inner_iterations: outer,
                ..StepRow::default()
            }
        }
    }

    #[test]
    fn warmup_is_left_out_of_timings_only() {
        let rows = [
            row(1, 100.0, 10, StepOutcome::MaxIterations),
            row(2, 10.0, 4, StepOutcome::Converged),
            row(3, 20.0, 2, StepOutcome::Converged),
            row(4, 60.0, 2, StepOutcome::Converged),
        ];
        let f = RunFigures::of(&rows, 1);
        assert_eq!(f.mean_ms_per_step, 30.0);
        assert_eq!(f.median_ms_per_step, 20.0);
        assert_eq!(f.outer_iterations_per_step, 4.5);
        assert_eq!(f.steps_at_max_iterations, 1);
        assert!((f.ms_per_simulated_s - 90.0 / 0.006).abs() < 1e-9);
        assert!((f.worst_mean_density_error - 0.004).abs() < 1e-15);
        // A run no longer than its warm-up times every step.
        assert_eq!(RunFigures::of(&rows[..1], 2).mean_ms_per_step, 100.0);
    }
}
