//! Options the experiments share, as plain data (the `pfbench` binary builds them from its
//! flags, with these parsers): threads, output directory, counts, formulations, solver
//! lists, tau lists, grids.

use std::path::PathBuf;

use pf_scenes::format::{FormulationSpec, RelaxationSpec, StopMeasureSpec, TimeStepSpec};
use serde::{Deserialize, Serialize};

/// The two optional bounds of a step (docs/design.md eq. 2.17a and 2.18c), off by default
/// (the paper's method); `run`, `compare` and `stability` take them.
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct BoundOptions {
    /// Bound every particle's correction per step to B d (docs/design.md eq. 2.17a).
    pub max_correction: Option<f64>,
    /// Bound the speed a step's correction may add to a particle to G d / h; the rest of the
    /// correction moves it without velocity (docs/design.md eq. 2.18c).
    pub max_speed_gain: Option<f64>,
}

/// The options every command that writes a result directory shares.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct OutputOptions {
    /// Worker threads; default: every logical CPU.
    pub threads: Option<usize>,
    /// Output directory; default: a new directory under results/runs/.
    pub out: Option<PathBuf>,
    /// Write into a non-empty output directory (its earlier cases are removed).
    pub force: bool,
    /// Go on with an experiment in a non-empty --out: its complete cases are kept, the rest run.
    pub resume: bool,
    /// No progress output (and, for `run`, no summary).
    pub quiet: bool,
}

impl OutputOptions {
    /// The thread count: as given, else every logical CPU.
    pub fn thread_count(&self) -> usize {
        self.threads.unwrap_or_else(default_threads)
    }
}

/// The thread count without `--threads`: every logical CPU.
pub(crate) fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Parses a count that must be at least 1.
pub fn at_least_one(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("'{text}' is not a whole number")),
    }
}

/// Parses a formulation name as the scene format spells it.
pub fn parse_formulation(text: &str) -> Result<FormulationSpec, String> {
    match text {
        "selection" => Ok(FormulationSpec::Selection),
        "centered" => Ok(FormulationSpec::Centered),
        _ => Err(format!(
            "'{text}' is not a formulation; use selection or centered"
        )),
    }
}

/// Parses a time-step control: `cfl` (the scene format's CFL defaults) or `fixed:H` (s).
pub fn parse_time_step(text: &str) -> Result<TimeStepSpec, String> {
    match text.split_once(':') {
        None if text == "cfl" => Ok(TimeStepSpec::default().resolved()),
        Some(("fixed", h)) => match h.trim().parse::<f64>() {
            Ok(h) if h.is_finite() && h > 0.0 => Ok(TimeStepSpec {
                fixed: Some(h),
                ..TimeStepSpec::default()
            }),
            _ => Err(format!("'{h}' is not a positive time step in seconds")),
        },
        _ => Err(format!(
            "'{text}' is not a time-step control; use cfl or fixed:H (s)"
        )),
    }
}

/// Parses a relaxation: `none`, `neighbor_count` or `damped:GAMMA` (0 < GAMMA <= 1).
pub fn parse_relaxation(text: &str) -> Result<RelaxationSpec, String> {
    match text.split_once(':') {
        None if text == "none" => Ok(RelaxationSpec::None),
        None if text == "neighbor_count" => Ok(RelaxationSpec::NeighborCount),
        Some(("damped", g)) => match g.parse::<f64>() {
            Ok(gamma) if gamma > 0.0 && gamma <= 1.0 => Ok(RelaxationSpec::Damped(gamma)),
            _ => Err(format!(
                "'{text}': the damping of damped:GAMMA must be a number in (0, 1]"
            )),
        },
        _ => Err(format!(
            "'{text}' is not a relaxation; use none, neighbor_count or damped:GAMMA"
        )),
    }
}

/// Parses a stop-rule measure as the scene format spells it (`stop.measure`).
pub fn parse_stop_measure(text: &str) -> Result<StopMeasureSpec, String> {
    match text {
        "increment" => Ok(StopMeasureSpec::Increment),
        "residual" => Ok(StopMeasureSpec::Residual),
        _ => Err(format!(
            "'{text}' is not a stop measure; use increment or residual"
        )),
    }
}

/// Parses a positive finite number.
pub fn parse_positive(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("'{text}' is not a positive number")),
    }
}

/// Parses a share: a number at least 0 (0.05 for 5%).
pub fn parse_share(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "'{text}' is not a share (a number >= 0, e.g. 0.05)"
        )),
    }
}

/// Parses a finite number of at least 0 (a bound in d, a tolerance).
pub fn parse_non_negative(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{text}' is not a number >= 0")),
    }
}

/// Parses a positive number of seconds.
pub fn parse_seconds(text: &str) -> Result<f64, String> {
    parse_positive(text).map_err(|_| format!("'{text}' is not a positive number of seconds"))
}

/// Splits a comma-separated list of solver specs; a piece with `=` but no `:` or `+` is a
/// further parameter of the spec before it (`chebyshev:rho=0.9,S=0,cg`).
pub(crate) fn split_specs(text: &str) -> Vec<String> {
    let mut specs: Vec<String> = Vec::new();
    for piece in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let continues = piece.contains('=') && !piece.contains(':') && !piece.contains('+');
        match specs.last_mut() {
            Some(last) if continues => {
                last.push(',');
                last.push_str(piece);
            }
            _ => specs.push(piece.to_string()),
        }
    }
    specs
}

/// Trials per configuration: one count for every scene, or one per scene in order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Repeats(pub Vec<usize>);

/// Parses `3` or `3,3,1,1`: whole numbers of at least 1.
pub fn parse_repeats(text: &str) -> Result<Repeats, String> {
    let counts = text
        .split(',')
        .map(|t| at_least_one(t.trim()).map_err(|e| format!("'{t}': {e}")))
        .collect::<Result<Vec<usize>, String>>()?;
    Ok(Repeats(counts))
}

impl Repeats {
    /// The trials of scene `index` of `scenes`: the one count, or the scene's own; an error
    /// when there are neither one count nor one per scene.
    pub fn for_scene(&self, index: usize, scenes: usize) -> Result<usize, String> {
        match self.0.as_slice() {
            [n] => Ok(*n),
            counts if counts.len() == scenes => Ok(counts[index]),
            counts => Err(format!(
                "{} counts for {scenes} scenes; give one count, or one per scene",
                counts.len()
            )),
        }
    }

    /// The most trials of any scene.
    pub fn most(&self) -> usize {
        self.0.iter().copied().max().unwrap_or(1)
    }
}

/// A list of stop tolerances.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Taus(pub Vec<f64>);

/// Parses `1e-3,1e-2,...`: positive finite numbers.
pub fn parse_taus(text: &str) -> Result<Taus, String> {
    let taus = text
        .split(',')
        .map(parse_positive)
        .collect::<Result<Vec<f64>, String>>()?;
    Ok(Taus(taus))
}

/// A grid of values `from, from + step, ..., to`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grid(pub Vec<f64>);

/// Parses `FROM:TO:STEP` (`from <= to`, `step > 0`, at most 10,000 points).
pub fn parse_grid(text: &str) -> Result<Grid, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, step] = parts.as_slice() else {
        return Err(format!("'{text}' is not FROM:TO:STEP"));
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{s}' is not a number"))
    };
    let (from, to, step) = (number(from)?, number(to)?, number(step)?);
    if step <= 0.0 || from > to {
        return Err(format!("'{text}': need FROM <= TO and STEP > 0"));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > 10_000 {
        return Err(format!("'{text}' has {n} points; at most 10,000"));
    }
    // Rounded to 12 decimals, so that 0.77 + 2 * 0.03 is written 0.83 in specs and reports.
    let value = |k: usize| ((from + step * k as f64) * 1e12).round() / 1e12;
    Ok(Grid((0..n).map(value).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_split_on_commas_but_keep_their_parameters() {
        assert_eq!(
            split_specs("cg-1, chebyshev:rho=0.9,S=0,ldlt+chebyshev:rho=0.8,cg:precond=jacobi"),
            vec![
                "cg-1",
                "chebyshev:rho=0.9,S=0",
                "ldlt+chebyshev:rho=0.8",
                "cg:precond=jacobi"
            ]
        );
    }

    #[test]
    fn taus_must_be_positive_numbers() {
        assert_eq!(parse_taus("1e-3,0.01"), Ok(Taus(vec![1e-3, 0.01])));
        assert!(parse_taus("1e-3,0").is_err());
        assert!(parse_taus("x").is_err());
        assert!(parse_taus("nan").is_err());
    }

    #[test]
    fn relaxations_are_named_or_damped_in_range() {
        assert_eq!(parse_relaxation("none"), Ok(RelaxationSpec::None));
        assert_eq!(
            parse_relaxation("damped:0.5"),
            Ok(RelaxationSpec::Damped(0.5))
        );
        for bad in [
            "damped:0",
            "damped:1.5",
            "damped:x",
            "damped",
            "neighbour_count",
        ] {
            assert!(parse_relaxation(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn time_steps_are_cfl_or_fixed() {
        assert_eq!(parse_time_step("fixed:0.002").unwrap().fixed, Some(0.002));
        assert!(parse_time_step("cfl").unwrap().cfl.is_some());
        assert!(parse_time_step("fixed:0").is_err());
        assert!(parse_time_step("fixed").is_err());
        assert!(parse_time_step("adaptive").is_err());
    }

    #[test]
    fn grid_includes_both_ends() {
        let Grid(g) = parse_grid("0.80:0.99:0.01").unwrap();
        assert_eq!(g.len(), 20);
        assert!((g[19] - 0.99).abs() < 1e-12);
        let Grid(g) = parse_grid("0.77:0.98:0.03").unwrap();
        assert_eq!(g[2].to_string(), "0.83", "written as the user would: {g:?}");
        assert_eq!(parse_grid("1:3:1").unwrap().0, [1.0, 2.0, 3.0]);
        assert!(parse_grid("0.9:0.8:0.01").is_err());
        assert!(parse_grid("0.8:0.9:0").is_err());
        assert!(parse_grid("0.8:0.9").is_err());
    }
}
