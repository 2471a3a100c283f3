//! The machine's limits of a perf report: per thread count, the median over its cases of
//! the limits each measured in its own process after its steps (docs/design.md §5.14).

use pf_schema::{CaseSummary, MachinePeaks, TaskOutput, median};

/// One entry per thread count among `cases` (ascending), each figure the median over the
/// cases of that count that measured it.
pub(crate) fn machine_limits<'a>(
    cases: impl Iterator<Item = &'a CaseSummary>,
) -> Vec<MachinePeaks> {
    let mut measured: Vec<&MachinePeaks> = cases
        .filter_map(|s| match &s.output {
            TaskOutput::Perf { peaks, .. } => Some(peaks),
            _ => None,
        })
        .collect();
    measured.sort_by_key(|p| p.threads);
    measured
        .chunk_by(|a, b| a.threads == b.threads)
        .map(medians)
        .collect()
}

/// The median of each figure of `all` (one thread count).
fn medians(all: &[&MachinePeaks]) -> MachinePeaks {
    let of = |f: fn(&MachinePeaks) -> f64| median(all.iter().map(|p| f(p)).collect());
    let of_some = |f: fn(&MachinePeaks) -> Option<f64>| {
        let values: Vec<f64> = all.iter().filter_map(|p| f(p)).collect();
        (!values.is_empty()).then(|| median(values))
    };
    MachinePeaks {
        threads: all[0].threads,
        triad_array_bytes: all[0].triad_array_bytes,
        triad_gbs_1: of(|p| p.triad_gbs_1),
        triad_gbs: of(|p| p.triad_gbs),
        fma_gflops_1: of_some(|p| p.fma_gflops_1),
        fma_gflops: of_some(|p| p.fma_gflops),
        portable_gflops_1: of(|p| p.portable_gflops_1),
        portable_gflops: of(|p| p.portable_gflops),
    }
}
