//! Two work-precision reports row by row (`pfbench diff`): per problem, target and solver
//! that both reach, the timed cost to reach the target (the headline measure, CPU time when
//! the headline is counted work) with its interval, and the iteration that reaches it.

use pf_report::target_label;
use pf_schema::{CostMeasure, DiffReport, DiffSide, PrecisionReport, ReachedCost, Spread};

use super::diff::{Keyed, Sides, match_rows, timing};

/// The timed spread of `cost` by `measure` (CPU time for counted work).
fn timed(cost: &ReachedCost, measure: CostMeasure) -> Option<&Spread> {
    match measure {
        CostMeasure::Wall => cost.wall_ms.as_ref(),
        CostMeasure::Cpu | CostMeasure::Work => cost.cpu_ms.as_ref(),
    }
}

/// The reached rows of `r` as a diff's side.
fn sides(r: &PrecisionReport) -> Sides {
    let rows = r
        .table
        .iter()
        .flat_map(|row| {
            row.costs.iter().filter_map(move |c| {
                let spread = timed(c, r.headline_cost)?;
                let (ms_per_step, ms_low, ms_high, trials) = timing(Some(spread), spread.median);
                Some(Keyed {
                    scene: row.problem.clone(),
                    solver: c.solver.clone(),
                    setting: target_label(&row.target),
                    side: DiffSide {
                        ms_per_step,
                        ms_low,
                        ms_high,
                        trials,
                        outer_iterations_per_step: c.iteration.unwrap_or(0) as f64,
                        steps_at_max_iterations: 0,
                        density_error_mean: f64::NAN,
                        artifacts: Vec::new(),
                    },
                })
            })
        })
        .collect();
    Sides {
        rows,
        metadata: r.metadata.clone(),
    }
}

/// The diff of two work-precision reports: the cost to each target, row by row.
pub(crate) fn precision_diff(old: &PrecisionReport, new: &PrecisionReport) -> DiffReport {
    match_rows("target", sides(old), sides(new))
}
