//! A perf row's phases against the roofs of its thread count (docs/design.md §5.14): the
//! attained rates of the counted flops and bytes in the measured times, and the fraction of
//! the roofline's bound each phase reaches.

use pf_schema::{CaseSummary, MachinePeaks, PhaseCounts, PhaseRoofline, RunFigures};
use pf_schema::{TaskOutput, median};

/// Each phase's wall time per step in a run's figures, in the order of the counted phases.
const PHASE_MS: [fn(&RunFigures) -> f64; 4] = [
    |f| f.mean_neighbour_ms,
    |f| f.mean_local_ms,
    |f| f.mean_global_ms,
    |f| f.mean_other_ms,
];

/// The phases of a row from its trials (each figure the median over them) against `peaks`,
/// the limits of its thread count; empty when the trials counted no phases or no limits
/// were measured.
pub(crate) fn roofline(
    trials: &[&CaseSummary],
    peaks: Option<&MachinePeaks>,
) -> Vec<PhaseRoofline> {
    let counts: Vec<&PhaseCounts> = trials
        .iter()
        .filter_map(|s| match &s.output {
            TaskOutput::Perf { counts, .. } => counts.as_ref(),
            _ => None,
        })
        .collect();
    let (Some(first), Some(peaks)) = (counts.first(), peaks) else {
        return Vec::new();
    };
    let of = |f: &dyn Fn(&PhaseCounts) -> f64| median(counts.iter().map(|c| f(c)).collect());
    let flop_roof = peaks.fma_gflops.unwrap_or(peaks.portable_gflops);
    let search_rate = of(&|c| c.search_bound_pairs_per_s);
    let pairs_tested = of(&|c| c.pairs_tested);
    let phases = first.phases.iter().zip(PHASE_MS).enumerate();
    phases
        .map(|(p, (phase, ms_of))| {
            let flops = of(&|c| c.phases[p].flops);
            let compulsory = of(&|c| c.phases[p].compulsory_bytes);
            let gathered = of(&|c| c.phases[p].gathered_bytes);
            let ms = median(trials.iter().map(|t| ms_of(&t.figures)).collect());
            let bound_ms = if p == 0 {
                1e3 * pairs_tested / search_rate
            } else {
                1e3 * (flops / (flop_roof * 1e9)).max(compulsory / (peaks.triad_gbs * 1e9))
            };
            let per_s = |x: f64| x / (ms * 1e-3) / 1e9;
            PhaseRoofline {
                phase: phase.phase.clone(),
                ms,
                gflops: per_s(flops),
                compulsory_gbs: per_s(compulsory),
                gathered_gbs: per_s(gathered),
                intensity: flops / compulsory,
                bound_ms,
                fraction_of_bound: bound_ms / ms,
            }
        })
        .collect()
}
