//! The verdict of one run, shared by `stability`'s matrix and its frontiers (docs/design.md
//! §5.5): from its status and its steps, against the suite's bounds.

use super::blow_up::first_blow_up;
use pf_schema::RunFigures;
use pf_schema::RunStatus;
use pf_schema::StepRow;
use pf_schema::{StabilityBounds, StabilityVerdict as Verdict};

/// Whether the share of steps at `K_max` counts against a run: it does, except on the
/// frontier of `K_max` itself, where a small budget is hit in every step by construction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum KmaxRule {
    /// More than `max_kmax_share` of the steps at `K_max` degrades the run.
    Counted,
    /// The share is recorded but judges nothing.
    Ignored,
}

/// The verdict of one run (docs/design.md §5.5): failed, diverged (NaN, the safeguard's
/// give-up, a blow-up past `blow_up_speed`), incomplete, degraded (escapes, the late density
/// error, the share of steps at `K_max` unless `kmax` leaves it out) or stable; with the
/// reason, the late density error and the `K_max` share.
pub(crate) fn judge(
    status: RunStatus,
    message: Option<&str>,
    records: &[StepRow],
    figures: &RunFigures,
    bounds: &StabilityBounds,
    blow_up_speed: f64,
    kmax: KmaxRule,
) -> (Verdict, String, f64, f64) {
    let half = &records[records.len() / 2..];
    let late = if half.is_empty() {
        0.0
    } else {
        half.iter().map(|r| r.density_error_mean).sum::<f64>() / half.len() as f64
    };
    let share = if records.is_empty() {
        0.0
    } else {
        figures.steps_at_max_iterations as f64 / records.len() as f64
    };
    let verdict = |v, why: String| (v, why, late, share);
    match status {
        RunStatus::Failed => return verdict(Verdict::Failed, message.unwrap_or("").into()),
        RunStatus::Diverged => return verdict(Verdict::Diverged, message.unwrap_or("").into()),
        RunStatus::Completed | RunStatus::Interrupted => {}
    }
    if let Some((step, speed)) = first_blow_up(records, blow_up_speed) {
        return verdict(
            Verdict::Diverged,
            format!("blow-up: speed {speed:.1} m/s > {blow_up_speed:.1} m/s in step {step}"),
        );
    }
    if status == RunStatus::Interrupted {
        return verdict(
            Verdict::Incomplete,
            format!("interrupted after {} steps: not judged", records.len()),
        );
    }
    let mut why = Vec::new();
    if let Some(step) = figures.first_escape_step {
        why.push(format!(
            "{} particles escaped (first in step {step})",
            figures.max_escaped
        ));
    }
    if late > bounds.max_density_error {
        why.push(format!(
            "density error {:.2}% > {:.2}% over the second half",
            100.0 * late,
            100.0 * bounds.max_density_error
        ));
    }
    if kmax == KmaxRule::Counted && share > bounds.max_kmax_share {
        why.push(format!(
            "K_max hit in {:.0}% of steps (> {:.0}%)",
            100.0 * share,
            100.0 * bounds.max_kmax_share
        ));
    }
    if why.is_empty() {
        verdict(Verdict::Stable, String::new())
    } else {
        verdict(Verdict::Degraded, why.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(step: usize) -> StepRow {
        serde_json::from_value(serde_json::json!({
            "step": step, "time_s": 0.002 * step as f64, "h_s": 0.002, "total_ms": 1.0,
            "neighbour_ms": 0.1, "local_ms": 0.3, "global_ms": 0.3, "prepare_ms": 0.0,
            "other_ms": 0.3, "outer_iterations": 5, "inner_iterations": 5, "restarts": 0,
            "safeguards": 0, "failed_iteration": null, "rho": null, "stop_residual_d": 1e-4,
            "status": "converged", "density_error_mean": 1e-4, "density_error_max": 1e-3,
            "max_speed_m_s": 1.0, "escaped": 0, "factor_entries": 0
        }))
        .unwrap()
    }

    #[test]
    fn an_interrupted_run_is_not_judged_stable_unless_it_blew_up() {
        let bounds = StabilityBounds {
            max_density_error: 0.01,
            max_kmax_share: 0.5,
            blow_up_factor: 10.0,
        };
        let judged = |status, rows: &[StepRow]| {
            judge(
                status,
                None,
                rows,
                &RunFigures::of(rows, 0),
                &bounds,
                20.0,
                KmaxRule::Counted,
            )
            .0
        };
        let mut rows: Vec<StepRow> = (1..=5).map(row).collect();
        assert_eq!(judged(RunStatus::Completed, &rows), Verdict::Stable);
        assert_eq!(judged(RunStatus::Interrupted, &rows), Verdict::Incomplete);
        rows[3].max_speed_m_s = 50.0;
        assert_eq!(judged(RunStatus::Interrupted, &rows), Verdict::Diverged);
    }
}
