//! The axes of the series charts: the range an axis spans, the ticks of a log axis (a label
//! at every power of ten it spans) and the tick labels.

use std::ops::Range;

/// The range of `values` with a margin (a factor on a log axis); a unit range for none.
pub(crate) fn padded(values: impl Iterator<Item = f64>, log: bool) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return if log { 0.1..10.0 } else { 0.0..1.0 };
    }
    if log {
        let (lo, hi) = if hi / lo < 1.5 {
            (lo / 1.5, hi * 1.5)
        } else {
            (lo, hi)
        };
        lo / 1.15..hi * 1.15
    } else {
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        lo - 0.06 * span..hi + 0.06 * span
    }
}

/// The mantissas of the labelled ticks of a log axis, sparsest first: the powers of ten;
/// 1, 2 and 5 times them; every multiple 1-9.
const MANTISSAS: [&[u32]; 3] = [&[1], &[1, 2, 5], &[1, 2, 3, 4, 5, 6, 7, 8, 9]];

/// Labelled ticks a log axis needs from each set of [`MANTISSAS`] (else the next is used).
const MIN_LOG_LABELS: [usize; 3] = [4, 3, 0];

/// The ticks of a log axis over `range`: the labelled ones (every power of ten in range;
/// with fewer than four of those, also 2 and 5 times each; with fewer than three then,
/// every multiple 1-9) and the unlabelled minor ones (the other multiples 1-9 of each
/// power).
pub(crate) fn log_ticks(range: &Range<f64>) -> (Vec<f64>, Vec<f64>) {
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    let at = |mantissas: &[u32]| -> Vec<f64> {
        (first..=last)
            .flat_map(|e| mantissas.iter().map(move |m| format!("{m}e{e}")))
            // "5e-7" parses to the double nearest 5e-7, so the labels print back exactly.
            .filter_map(|text| text.parse::<f64>().ok())
            .filter(|v| range.contains(v))
            .collect()
    };
    let labelled = (MANTISSAS.iter().zip(MIN_LOG_LABELS))
        .map(|(m, least)| (at(m), least))
        .find(|(ticks, least)| ticks.len() >= *least)
        .map_or_else(Vec::new, |(ticks, _)| ticks);
    let minor = at(MANTISSAS[2])
        .into_iter()
        .filter(|v| !labelled.contains(v))
        .collect();
    (labelled, minor)
}

/// The label of a tick of a log axis: plain when every label of the axis is between 0.01
/// and 1e5 (`0.05`, `200`), else in exponent form (`5e-7`), so one axis never mixes both.
pub(crate) fn log_label(v: f64, plain: bool) -> String {
    if plain { short(v) } else { format!("{v:e}") }
}

/// Whether every tick of a log axis can be written plainly (see [`log_label`]).
pub(crate) fn plain_log_labels(ticks: &[f64]) -> bool {
    ticks.iter().all(|v| (1e-2..1e5).contains(v))
}

/// A tick label of a linear axis: at most four decimals, exponent form for very large or
/// small values.
pub(crate) fn short(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-2..1e5).contains(&a) {
        let text = format!("{v:.1e}");
        text.replace(".0e", "e")
    } else {
        let text = format!("{v:.4}");
        let text = text.trim_end_matches('0').trim_end_matches('.');
        if text == "-0" {
            "0".into()
        } else {
            text.to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seven decades get a label each, in exponent form, and eight minor ticks each
    /// between them.
    #[test]
    fn a_log_axis_over_seven_decades_is_labelled_at_each() {
        let (labelled, minor) = log_ticks(&(8e-8..1.25e-2));
        let labels: Vec<String> = labelled
            .iter()
            .map(|&v| log_label(v, plain_log_labels(&labelled)))
            .collect();
        assert_eq!(labels, ["1e-7", "1e-6", "1e-5", "1e-4", "1e-3", "1e-2"]);
        assert!(minor.contains(&9e-8) && minor.contains(&2e-3) && !minor.contains(&1e-3));
    }

    /// Less than a decade (an axis from 40 to 230 ms) still gets labels: 50, 100, 200.
    #[test]
    fn a_narrow_log_axis_gets_one_two_five_labels() {
        let (labelled, _) = log_ticks(&(40.0..230.0));
        assert_eq!(labelled, [50.0, 100.0, 200.0]);
        assert!(plain_log_labels(&labelled));
        let (labelled, _) = log_ticks(&(1.1..2.9));
        assert_eq!(labelled, [2.0]);
    }
}
