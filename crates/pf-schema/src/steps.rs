//! `steps.csv`: one row per time step (docs/design.md §5), written by every case as it runs
//! and read back by the collectors; the columns are the fields of [`StepRow`], units in
//! their names.

use pf_core::{StepRecord, WorkCount};
use serde::{Deserialize, Serialize};

use super::status::StepOutcome;

/// One time step as `steps.csv` holds it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepRow {
    /// Step number, from 1.
    pub step: usize,
    /// Simulated time at the end of the step (s).
    pub time_s: f64,
    /// Time step size (s).
    pub h_s: f64,
    /// Wall time of the whole step (ms).
    pub total_ms: f64,
    /// Neighbour search (ms).
    pub neighbour_ms: f64,
    /// Local steps (ms).
    pub local_ms: f64,
    /// Global steps, the preparation included (ms).
    pub global_ms: f64,
    /// The backend's once-per-step preparation (ms), part of `global_ms`.
    pub prepare_ms: f64,
    /// Everything else (ms).
    pub other_ms: f64,
    /// Outer (local/global) iterations.
    pub outer_iterations: usize,
    /// Inner iterations of the global solver, summed.
    pub inner_iterations: usize,
    /// Accelerator restarts.
    pub restarts: usize,
    /// Divergence safeguard events.
    pub safeguards: usize,
    /// The outer iteration where a blow-up or a non-finite value began.
    pub failed_iteration: Option<usize>,
    /// The accelerator's rho in this step.
    pub rho: Option<f64>,
    /// The last outer iteration's stop-rule quantity (docs/design.md eq. 5.1a or 5.1b) over `d`.
    pub stop_residual_d: f64,
    /// How the step ended.
    pub status: StepOutcome,
    /// Mean density error `C_i` at the end of the step.
    pub density_error_mean: f64,
    /// Max density error at the end of the step.
    pub density_error_max: f64,
    /// 99th percentile of the density error over the fluid (NaN in steps.csv files written
    /// before it was recorded).
    #[serde(default = "unknown")]
    pub density_error_p99: f64,
    /// Largest fluid speed (m/s).
    pub max_speed_m_s: f64,
    /// Fluid particles outside the container or inside an obstacle.
    pub escaped: usize,
    /// Fluid particles the container's walls put back in this step (0 in steps.csv files
    /// written before it was recorded).
    #[serde(default)]
    pub wall_contacts: usize,
    /// Particles whose correction the bound `max_correction` held in the step's last outer
    /// iteration (0 without it, and in steps.csv files written before it was recorded).
    #[serde(default)]
    pub bounded_corrections: usize,
    /// Particles whose speed the bound `max_speed_gain` held at the end of the step (0 without
    /// it, and in steps.csv files written before it was recorded).
    #[serde(default)]
    pub speed_capped: usize,
    /// Stored entries of the backend's factorisation (0 for none).
    pub factor_entries: usize,
    /// The process's CPU time in the step, every thread (ms; NaN in steps.csv files written
    /// before it was recorded, as for the four parts below).
    #[serde(default = "unknown")]
    pub cpu_ms: f64,
    /// CPU time of the neighbour search (ms).
    #[serde(default = "unknown")]
    pub neighbour_cpu_ms: f64,
    /// CPU time of the local steps (ms).
    #[serde(default = "unknown")]
    pub local_cpu_ms: f64,
    /// CPU time of the global steps (ms).
    #[serde(default = "unknown")]
    pub global_cpu_ms: f64,
    /// CPU time of everything else (ms).
    #[serde(default = "unknown")]
    pub other_cpu_ms: f64,
    /// The step's counted work (docs/design.md §5.12; empty in steps.csv files written before
    /// it was recorded, as for the six parts below): neighbour pairs found.
    #[serde(default)]
    pub work_neighbour_pairs: Option<u64>,
    /// Density sums of the local steps.
    #[serde(default)]
    pub work_density_sums: Option<u64>,
    /// Position updates of active constraints.
    #[serde(default)]
    pub work_projection_updates: Option<u64>,
    /// 3-vector reads of the local steps.
    #[serde(default)]
    pub work_local_reads: Option<u64>,
    /// 3-vector reads of the global steps.
    #[serde(default)]
    pub work_global_reads: Option<u64>,
    /// 3-vector reads of the backend's preparation.
    #[serde(default)]
    pub work_prepare_reads: Option<u64>,
    /// 3-vector reads of the accelerator's blends.
    #[serde(default)]
    pub work_accelerator_reads: Option<u64>,
    /// Candidate pairs the neighbour search tested (the four columns below are empty in
    /// steps.csv files written before they were recorded).
    #[serde(default)]
    pub work_pairs_tested: Option<u64>,
    /// Neighbour terms of the density sums.
    #[serde(default)]
    pub work_density_terms: Option<u64>,
    /// Fluid neighbours moved by the position updates.
    #[serde(default)]
    pub work_update_terms: Option<u64>,
    /// Neighbour moves the active constraints stored.
    #[serde(default)]
    pub work_moves_written: Option<u64>,
}

fn unknown() -> f64 {
    f64::NAN
}

impl StepRow {
    /// The row of a step record.
    pub fn of(r: &StepRecord) -> Self {
        Self {
            step: r.step,
            time_s: r.time,
            h_s: r.h,
            total_ms: r.total_ms(),
            neighbour_ms: r.neighbour_ms,
            local_ms: r.local_ms,
            global_ms: r.global_ms,
            prepare_ms: r.prepare_ms,
            other_ms: r.other_ms,
            outer_iterations: r.outer_iterations,
            inner_iterations: r.inner_iterations,
            restarts: r.restarts,
            safeguards: r.safeguards,
            failed_iteration: r.failed_iteration,
            rho: r.rho,
            stop_residual_d: r.stop_residual,
            status: r.status.into(),
            density_error_mean: r.density_error_mean,
            density_error_max: r.density_error_max,
            density_error_p99: r.density_error_p99,
            max_speed_m_s: r.max_speed,
            escaped: r.escaped,
            wall_contacts: r.wall_contacts,
            bounded_corrections: r.bounded_corrections,
            speed_capped: r.speed_capped,
            factor_entries: r.factor_entries,
            cpu_ms: r.cpu.total_ms(),
            neighbour_cpu_ms: r.cpu.neighbour_ms,
            local_cpu_ms: r.cpu.local_ms,
            global_cpu_ms: r.cpu.global_ms,
            other_cpu_ms: r.cpu.other_ms,
            work_neighbour_pairs: Some(r.work.neighbour_pairs),
            work_density_sums: Some(r.work.density_sums),
            work_projection_updates: Some(r.work.projection_updates),
            work_local_reads: Some(r.work.local_reads),
            work_global_reads: Some(r.work.global_reads),
            work_prepare_reads: Some(r.work.prepare_reads),
            work_accelerator_reads: Some(r.work.accelerator_reads),
            work_pairs_tested: Some(r.work.pairs_tested),
            work_density_terms: Some(r.work.density_terms),
            work_update_terms: Some(r.work.update_terms),
            work_moves_written: Some(r.work.moves_written),
        }
    }

    /// The step's counted work, when its row recorded every part (docs/design.md §5.12).
    pub fn work(&self) -> Option<WorkCount> {
        Some(WorkCount {
            neighbour_pairs: self.work_neighbour_pairs?,
            pairs_tested: self.work_pairs_tested?,
            density_sums: self.work_density_sums?,
            projection_updates: self.work_projection_updates?,
            density_terms: self.work_density_terms?,
            update_terms: self.work_update_terms?,
            moves_written: self.work_moves_written?,
            local_reads: self.work_local_reads?,
            global_reads: self.work_global_reads?,
            prepare_reads: self.work_prepare_reads?,
            accelerator_reads: self.work_accelerator_reads?,
        })
    }

    /// Whether a value became NaN or infinite in this step.
    pub fn non_finite(&self) -> bool {
        self.status == StepOutcome::NonFinite
    }

    /// Whether the run could not go on after this step.
    pub fn diverged(&self) -> bool {
        matches!(self.status, StepOutcome::NonFinite | StepOutcome::Diverged)
    }
}
