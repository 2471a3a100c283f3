//! How a simulated water-height record is compared with an experiment's (docs/design.md
//! §5.10): the RMS difference over the experiment's samples, the arrival time of the first
//! wave, and the observed order of convergence of a resolution study.

/// The rise above the lowest height so far that marks a wave's arrival (m).
pub(crate) const ARRIVAL_RISE_M: f64 = 0.05;

/// `values` (at increasing `times`) at `t`, linearly interpolated; none outside the range.
pub(crate) fn interpolate(times: &[f64], values: &[f64], t: f64) -> Option<f64> {
    let (first, last) = (*times.first()?, *times.last()?);
    if !(first..=last).contains(&t) {
        return None;
    }
    let k = times.partition_point(|&s| s <= t).clamp(1, times.len() - 1);
    let (t0, t1) = (times[k - 1], times[k]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    Some(values[k - 1] + w * (values[k] - values[k - 1]))
}

/// The root mean square of `simulated - measured` over the measured samples up to `until`
/// that the simulated record covers; NaN if it covers none.
pub(crate) fn rms_difference(
    simulated: (&[f64], &[f64]),
    measured: (&[f64], &[f64]),
    until: f64,
) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (&t, &m) in measured
        .0
        .iter()
        .zip(measured.1)
        .filter(|(t, _)| **t <= until)
    {
        if let Some(s) = interpolate(simulated.0, simulated.1, t) {
            sum += (s - m).powi(2);
            n += 1;
        }
    }
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
}

/// The first time the height rises [`ARRIVAL_RISE_M`] above the lowest height before it: the
/// front at a dry gauge, the returning wave at one that drains first; none if it never does.
pub(crate) fn arrival(times: &[f64], heights: &[f64]) -> Option<f64> {
    let mut lowest = f64::INFINITY;
    for (&t, &h) in times.iter().zip(heights) {
        lowest = lowest.min(h);
        if h >= lowest + ARRIVAL_RISE_M {
            return Some(t);
        }
    }
    None
}

/// The observed order `p` of errors `e ~ C r^p` over particle radii: the least-squares
/// slope of `log e` against `log r`; none with fewer than two finite positive pairs.
pub(crate) fn observed_order(radii: &[f64], errors: &[f64]) -> Option<f64> {
    let points: Vec<(f64, f64)> = radii
        .iter()
        .zip(errors)
        .filter(|(r, e)| **r > 0.0 && e.is_finite() && **e > 0.0)
        .map(|(r, e)| (r.ln(), e.ln()))
        .collect();
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_linear_between_samples_and_none_outside() {
        let t = [0.0, 1.0, 3.0];
        let v = [0.0, 2.0, 6.0];
        assert_eq!(interpolate(&t, &v, 0.5), Some(1.0));
        assert_eq!(interpolate(&t, &v, 2.0), Some(4.0));
        assert_eq!(interpolate(&t, &v, 3.0), Some(6.0));
        assert_eq!(interpolate(&t, &v, 3.5), None);
        assert_eq!(interpolate(&t, &v, -0.1), None);
    }

    #[test]
    fn the_rms_of_an_offset_is_the_offset_and_of_a_copy_zero() {
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let h: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
        let up: Vec<f64> = h.iter().map(|h| h + 0.02).collect();
        assert!(rms_difference((&t, &h), (&t, &h), 1.0) < 1e-15);
        assert!((rms_difference((&t, &up), (&t, &h), 1.0) - 0.02).abs() < 1e-12);
        // Samples past `until` or outside the simulated record do not count.
        let short = &t[..10];
        assert!((rms_difference((short, &up[..10]), (&t, &h), 10.0) - 0.02).abs() < 1e-12);
        assert!(rms_difference((&t, &h), (&t, &h), -1.0).is_nan());
    }

    #[test]
    fn a_wave_arrives_when_it_rises_five_centimetres_above_the_lowest_level() {
        let t: Vec<f64> = (0..=100).map(|k| k as f64 * 0.01).collect();
        // A dry gauge reached by a front rising at 1 m/s from t = 0.3 s.
        let dry: Vec<f64> = t.iter().map(|t| (t - 0.3).max(0.0)).collect();
        assert!((arrival(&t, &dry).unwrap() - 0.35).abs() < 1e-9);
        // A column that drains to 0.1 m at t = 0.6, then the returning wave.
        let wet: Vec<f64> = t.iter().map(|t| 0.1 + (t - 0.6).abs()).collect();
        assert!((arrival(&t, &wet).unwrap() - 0.65).abs() < 1e-9);
        assert_eq!(arrival(&t, &vec![0.0; t.len()]), None);
    }

    #[test]
    fn the_order_of_a_power_law_is_its_exponent() {
        let r = [0.02, 0.014, 0.01];
        let e: Vec<f64> = r.iter().map(|r: &f64| 3.0 * r.powf(1.5)).collect();
        assert!((observed_order(&r, &e).unwrap() - 1.5).abs() < 1e-12);
        assert_eq!(observed_order(&r[..1], &e[..1]), None);
        assert_eq!(observed_order(&[0.02, 0.01], &[f64::NAN, 1.0]), None);
    }
}
