//! A perf case's phases as counted (docs/design.md §5.14): the mean flops and bytes per step of
//! each phase from the counted work of its timed steps, and the search's bound for the sizes
//! it ran at.

use pf_core::{StepCosts, StepShape};
use pf_schema::{PhaseCounts, PhaseWork, StepRow};

use super::search_bound;

/// The counts of the steps of `rows` after the first `warmup`, for `fluid` and `boundary`
/// particles, with the search's bound measured on `pool`; none when no timed step recorded
/// its work.
pub(crate) fn phase_counts(
    rows: &[StepRow],
    warmup: usize,
    (fluid, boundary): (usize, usize),
    pool: &rayon::ThreadPool,
) -> Option<PhaseCounts> {
    let timed: Vec<(StepCosts, f64)> = rows
        .iter()
        .skip(warmup)
        .filter_map(|row| {
            let work = row.work()?;
            let shape = StepShape {
                fluid,
                boundary,
                outer_iterations: row.outer_iterations,
            };
            Some((StepCosts::of(&work, shape), work.pairs_tested as f64))
        })
        .collect();
    if timed.is_empty() {
        return None;
    }
    let steps = timed.len() as f64;
    let pairs_tested = timed.iter().map(|(_, t)| t).sum::<f64>() / steps;
    let phases = timed[0].0.phases().map(|(phase, _)| phase);
    let phases = phases
        .iter()
        .enumerate()
        .map(|(p, name)| {
            let mean = |f: fn(&pf_core::PhaseCost) -> f64| {
                timed.iter().map(|(c, _)| f(&c.phases()[p].1)).sum::<f64>() / steps
            };
            PhaseWork {
                phase: name.to_string(),
                flops: mean(|c| c.flops),
                compulsory_bytes: mean(|c| c.compulsory_bytes),
                gathered_bytes: mean(|c| c.gathered_bytes),
            }
        })
        .collect();
    Some(PhaseCounts {
        phases,
        pairs_tested,
        search_bound_pairs_per_s: search_bound::pairs_per_s(pool, fluid, pairs_tested),
    })
}
