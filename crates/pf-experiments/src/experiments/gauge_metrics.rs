//! How a simulated water-height record is compared with an experiment's (docs/design.md
//! §5.10): the RMS difference over the experiment's samples, the arrival time of the first
//! wave, the observed order of a resolution study's error against the experiment, and the
//! order and extrapolation of its solutions against each other (Richardson).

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

/// `(a^p - b^p) / (b^p - c^p)` for radii `a > b > c` (its limit at p = 0 below 1e-9).
fn difference_ratio([a, b, c]: [f64; 3], p: f64) -> f64 {
    if p.abs() < 1e-9 {
        return (a / b).ln() / (b / c).ln();
    }
    (a.powf(p) - b.powf(p)) / (b.powf(p) - c.powf(p))
}

/// The order `p` at which solutions at radii `a > b > c` converge like `h_r = h + C r^p`
/// (eq. 5.10a): the root of `difference_ratio(p) = d_ab / d_bc`, where `d_ab` is the RMS
/// difference of the solutions at `a` and `b`; none unless it lies in (0, 8], that is unless
/// the differences shrink.
pub(crate) fn richardson_order(radii: [f64; 3], d_ab: f64, d_bc: f64) -> Option<f64> {
    let ratio = d_ab / d_bc;
    let (mut low, mut high) = (1e-6, 8.0);
    if !ratio.is_finite() || ratio <= difference_ratio(radii, low) {
        return None;
    }
    if ratio > difference_ratio(radii, high) {
        return None;
    }
    // The ratio grows with p: bisect.
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if difference_ratio(radii, mid) < ratio {
            low = mid;
        } else {
            high = mid;
        }
    }
    Some(0.5 * (low + high))
}

/// The solution at radius 0 from those at `b > c` converging at order `p` (eq. 5.10b):
/// `h_c + (h_c - h_b) c^p / (b^p - c^p)`, sample by sample.
pub(crate) fn richardson_extrapolate(
    (b, h_b): (f64, &[f64]),
    (c, h_c): (f64, &[f64]),
    p: f64,
) -> Vec<f64> {
    let factor = c.powf(p) / (b.powf(p) - c.powf(p));
    h_b.iter()
        .zip(h_c)
        .map(|(hb, hc)| hc + (hc - hb) * factor)
        .collect()
}

/// The RMS of `a - b` over the samples where both are finite; NaN where none is.
pub(crate) fn rms_between(a: &[f64], b: &[f64]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (x, y) in a.iter().zip(b) {
        if x.is_finite() && y.is_finite() {
            sum += (x - y).powi(2);
            n += 1;
        }
    }
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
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

    #[test]
    fn richardson_recovers_the_order_and_the_limit_of_a_power_law_family() {
        // h_r(t) = h(t) + C r^p g(t): the order and the limit come back exactly.
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
        let exact: Vec<f64> = t.iter().map(|t| 0.3 + 0.1 * (2.0 * t).sin()).collect();
        let solution = |r: f64| -> Vec<f64> {
            t.iter()
                .zip(&exact)
                .map(|(t, h)| h + 40.0 * r.powf(1.7) * (1.0 + t.cos()))
                .collect()
        };
        let radii = [0.025, 0.02, 0.015];
        let [a, b, c] = radii.map(solution);
        let p = richardson_order(radii, rms_between(&a, &b), rms_between(&b, &c)).unwrap();
        assert!((p - 1.7).abs() < 1e-9, "{p}");
        let limit = richardson_extrapolate((0.02, &b), (0.015, &c), p);
        assert!(rms_between(&limit, &exact) < 1e-9);
        // Differences that grow give no order; equal ones do (the radii's steps shrink).
        assert_eq!(richardson_order(radii, 1.0, 2.0), None);
        assert!(richardson_order(radii, 1.0, 1.0).is_some());
        assert_eq!(richardson_order(radii, 1.0, 0.0), None);
        assert!(rms_between(&[f64::NAN], &[1.0]).is_nan());
    }
}
