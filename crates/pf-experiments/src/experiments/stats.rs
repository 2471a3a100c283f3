//! Statistics of repeated trials: the median and a percentile bootstrap interval of it
//! (docs/design.md §5), drawn from a fixed pseudo-random sequence so that the same values
//! give the same interval on every machine; and the machines trials ran on.

use pf_core::random::Sequence;

use pf_schema::CaseSummary;
use pf_schema::Spread;
use pf_schema::Timing;
use pf_schema::distinct;
use pf_schema::median;

/// Bootstrap resamples per interval.
pub(crate) const RESAMPLES: usize = 2000;

/// The spread of `values` (non-finite values left out; all NaN for none): median, min,
/// max and the 2.5% and 97.5% percentiles of the medians of `RESAMPLES` resamples with
/// replacement. With three trials the interval is close to [min, max].
pub(crate) fn spread_of(values: &[f64]) -> Spread {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    let nan = f64::NAN;
    if finite.is_empty() {
        return Spread {
            values: values.to_vec(),
            median: nan,
            min: nan,
            max: nan,
            ci_low: nan,
            ci_high: nan,
        };
    }
    let mut rng = Sequence::new(0x5eed_b007);
    let n = finite.len();
    let mut medians: Vec<f64> = (0..RESAMPLES)
        .map(|_| {
            let sample = (0..n)
                .map(|_| finite[((rng.unit() * n as f64) as usize).min(n - 1)])
                .collect();
            median(sample)
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    let at = |q: f64| medians[((q * (RESAMPLES - 1) as f64).round() as usize).min(RESAMPLES - 1)];
    Spread {
        values: values.to_vec(),
        median: median(finite.clone()),
        min: finite.iter().copied().fold(f64::INFINITY, f64::min),
        max: finite.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ci_low: at(0.025),
        ci_high: at(0.975),
    }
}

/// The largest share of CPU time stolen during one of `summaries` (none where none recorded it).
pub(crate) fn steal_max<'a>(summaries: impl Iterator<Item = &'a CaseSummary>) -> Option<f64> {
    summaries
        .filter_map(|s| s.machine.steal)
        .max_by(f64::total_cmp)
}

/// The machines `summaries` ran on, `host (CPU model)`, sorted, each once.
pub(crate) fn machines<'a>(summaries: impl Iterator<Item = &'a CaseSummary>) -> Vec<String> {
    let labels: Vec<String> = summaries
        .map(|s| format!("{} ({})", s.machine.host, s.metadata.cpu))
        .collect();
    let once = distinct(labels.iter().map(String::as_str));
    once.into_iter().map(str::to_owned).collect()
}

/// The timing of a configuration from the summaries of its trials: each trial's mean wall
/// and CPU ms per step with their spreads, the machines, the largest steal.
pub(crate) fn timing_of(trials: &[&CaseSummary]) -> Timing {
    let wall: Vec<f64> = trials.iter().map(|t| t.figures.mean_ms_per_step).collect();
    let cpu: Vec<f64> = trials
        .iter()
        .map(|t| t.figures.mean_cpu_ms_per_step)
        .collect();
    Timing {
        mean_ms_per_step: spread_of(&wall),
        cpu_ms_per_step: cpu.iter().all(|c| c.is_finite()).then(|| spread_of(&cpu)),
        machines: machines(trials.iter().copied()),
        steal_max: steal_max(trials.iter().copied()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_interval_holds_the_median_and_lies_within_the_values() {
        let s = spread_of(&[10.0, 12.0, 11.0, 30.0, 10.5, 11.5, 10.2, 11.8, 10.8]);
        assert_eq!(s.median, 11.0);
        assert_eq!((s.min, s.max), (10.0, 30.0));
        assert!(s.ci_low <= s.median && s.median <= s.ci_high, "{s:?}");
        assert!(s.ci_low >= 10.0, "{s:?}");
        // A resample's median is the outlier only when 5 of its 9 draws are: probability
        // about 0.0014, under the interval's 2.5% tail.
        assert!(s.ci_high <= 12.0, "{s:?}");
    }

    #[test]
    fn a_wide_sample_gives_a_wider_interval_than_a_tight_one() {
        let tight = spread_of(&[10.0, 10.1, 9.9, 10.05, 9.95, 10.0, 10.02]);
        let wide = spread_of(&[10.0, 13.0, 7.0, 11.5, 8.5, 10.0, 12.0]);
        assert!(wide.ci_high - wide.ci_low > 5.0 * (tight.ci_high - tight.ci_low));
        assert!(!tight.overlaps(&spread_of(&[12.0, 12.1, 11.9])));
        assert!(wide.overlaps(&spread_of(&[12.0, 12.1, 11.9])));
    }

    #[test]
    fn one_value_or_none() {
        let one = spread_of(&[5.0]);
        assert_eq!((one.median, one.ci_low, one.ci_high), (5.0, 5.0, 5.0));
        assert!(spread_of(&[f64::NAN]).median.is_nan());
    }
}
