//! Rho as the paper chooses it, and as the sweeps vary it: rho added to a Chebyshev spec,
//! the unaccelerated solver under it, the argmin of a sweep and a golden-section search.

use pf_solvers::Registry;

use crate::error::{Context as _, Result, bail};

/// `spec` with `rho=value` added to its accelerator part; an error if it has none or sets
/// rho already.
pub(crate) fn with_rho(registry: &Registry, spec: &str, rho: f64) -> Result<String> {
    with_rho_text(registry, spec, &rho.to_string())
}

/// [`with_rho`] with the value as written (`auto`, `adaptive` or a number).
pub(crate) fn with_rho_text(registry: &Registry, spec: &str, rho: &str) -> Result<String> {
    let resolved = registry.resolve(spec).context("--solver")?;
    if !resolved.is_accelerated() {
        bail!(
            "--solver '{spec}': not Chebyshev-accelerated (use chebyshev or <backend>+chebyshev)"
        );
    }
    with_param(registry, spec, "rho", rho)
}

/// `spec` with `name=value` added to its last part (the accelerator if there is one, else
/// the backend); an error if the part sets it already or the registry refuses the result
/// (an unknown parameter, a value out of its range).
pub(crate) fn with_param(
    registry: &Registry,
    spec: &str,
    name: &str,
    value: &str,
) -> Result<String> {
    let last = spec.rsplit('+').next().unwrap_or(spec);
    let sets = last.split_once(':').is_some_and(|(_, params)| {
        params
            .split(',')
            .any(|kv| kv.split('=').next() == Some(name))
    });
    if sets {
        bail!("--solver '{spec}': {name} is what is varied; leave it out of the spec");
    }
    let sep = if last.contains(':') { ',' } else { ':' };
    let out = format!("{spec}{sep}{name}={value}");
    registry
        .resolve(&out)
        .with_context(|| format!("--solver '{spec}' with {name}={value}"))?;
    Ok(out)
}

/// The unaccelerated solver under a Chebyshev spec (`chebyshev` runs `jacobi-1`).
pub(crate) fn unaccelerated(spec: &str) -> String {
    match spec.split_once('+') {
        Some((backend, _)) => backend.to_string(),
        None => "jacobi-1".to_string(),
    }
}

/// The index of the smallest finite cost (none if there is none).
pub(crate) fn argmin(costs: &[f64]) -> Option<usize> {
    costs
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| k)
}

/// The best point a search evaluated.
pub(crate) struct Search {
    /// The `(x, cost)` with the smallest finite cost.
    pub best: (f64, f64),
}

/// Golden-section search for the minimum of `cost` on `[lo, hi]` with `evaluations` calls.
pub(crate) fn golden_section(
    lo: f64,
    hi: f64,
    evaluations: usize,
    mut cost: impl FnMut(f64) -> Result<f64>,
) -> Result<Search> {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut seen = Vec::with_capacity(evaluations);
    let mut eval = |x: f64, seen: &mut Vec<(f64, f64)>| -> Result<f64> {
        let c = cost(x)?;
        seen.push((x, c));
        // A failed or diverged run counts as infinitely slow.
        Ok(if c.is_finite() { c } else { f64::INFINITY })
    };
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let mut f1 = eval(x1, &mut seen)?;
    let mut f2 = if evaluations > 1 {
        eval(x2, &mut seen)?
    } else {
        f64::INFINITY
    };
    while seen.len() < evaluations {
        if f1 <= f2 {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - g * (b - a);
            f1 = eval(x1, &mut seen)?;
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + g * (b - a);
            f2 = eval(x2, &mut seen)?;
        }
    }
    let best = seen
        .iter()
        .copied()
        .min_by(|p, q| {
            let key = |c: f64| if c.is_finite() { c } else { f64::INFINITY };
            key(p.1).total_cmp(&key(q.1))
        })
        .unwrap_or((f64::NAN, f64::NAN));
    Ok(Search { best })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::options::{Grid, parse_grid};

    #[test]
    fn sweep_finds_the_minimum_of_a_convex_cost() {
        let Grid(g) = parse_grid("0.80:0.99:0.01").unwrap();
        let costs: Vec<f64> = g
            .iter()
            .map(|r| 50.0 + 900.0 * (r - 0.93).powi(2))
            .collect();
        assert!((g[argmin(&costs).unwrap()] - 0.93).abs() < 1e-9);
        let mut with_nan = costs.clone();
        with_nan[13] = f64::NAN;
        assert!((g[argmin(&with_nan).unwrap()] - 0.93).abs() > 1e-3);
        assert_eq!(argmin(&[f64::NAN]), None);
    }

    #[test]
    fn golden_section_finds_the_minimum_of_a_convex_cost() {
        let mut calls = 0;
        let Search { best } = golden_section(0.8, 0.995, 20, |r| {
            calls += 1;
            Ok((r - 0.925f64).powi(2))
        })
        .unwrap();
        assert_eq!(calls, 20);
        assert!((best.0 - 0.925).abs() < 1e-3, "{best:?}");
        // A failing region (NaN) pushes the search away.
        let Search { best } = golden_section(0.8, 0.995, 20, |r| {
            Ok(if r > 0.95 {
                f64::NAN
            } else {
                (r - 0.96f64).powi(2)
            })
        })
        .unwrap();
        assert!(best.0 <= 0.95 && best.0 > 0.94, "{best:?}");
    }

    #[test]
    fn rho_is_added_to_the_accelerator() {
        let builtin = Registry::builtin();
        assert_eq!(
            with_rho(&builtin, "chebyshev", 0.9).unwrap(),
            "chebyshev:rho=0.9"
        );
        assert_eq!(
            with_rho(&builtin, "ldlt+chebyshev:S=0", 0.9).unwrap(),
            "ldlt+chebyshev:S=0,rho=0.9"
        );
        assert!(with_rho(&builtin, "cg", 0.9).is_err());
        assert!(with_rho(&builtin, "chebyshev:rho=0.8", 0.9).is_err());
        assert_eq!(
            with_param(&builtin, "jacobi-1+anderson", "m", "3").unwrap(),
            "jacobi-1+anderson:m=3"
        );
        assert_eq!(
            with_param(&builtin, "chebyshev:rho=adaptive", "gate", "2").unwrap(),
            "chebyshev:rho=adaptive,gate=2"
        );
        let unknown = with_param(&builtin, "chebyshev", "m", "3").unwrap_err();
        assert!(
            unknown.chain().contains("has no parameter 'm'"),
            "{}",
            unknown.chain()
        );
        assert!(with_param(&builtin, "chebyshev:S=1", "S", "2").is_err());
        assert!(with_param(&builtin, "jacobi-1+anderson", "m", "0").is_err());
        assert_eq!(unaccelerated("chebyshev:S=0"), "jacobi-1");
        assert_eq!(unaccelerated("ldlt+chebyshev"), "ldlt");
    }
}
