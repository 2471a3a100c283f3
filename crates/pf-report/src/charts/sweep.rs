//! A sweep's charts, built from its report alone: cost (the median of the trials, bars over
//! their range) and outer iterations against the swept parameter (rho for the paper's
//! Figure 4).

use super::super::chart::{Body, Chart, Mark, Series};
use super::axes::short;
use crate::markdown::numbers::thousands;
use pf_schema::{SweepPoint, SweepReport};

/// Mean ms per step and outer iterations per step against the parameter, the minimum marked.
pub fn sweep_charts(report: &SweepReport) -> Vec<Chart> {
    let name = report.param.as_str();
    let x_label = param_label(name);
    let what = format!(
        "{} ({} particles), {}, first {} steps",
        report.scene_name,
        thousands(report.fluid_particles),
        report.solver,
        report.steps
    );
    let curve = |f: &dyn Fn(&SweepPoint) -> f64, name: &str| {
        Series::line(
            name,
            report.points.iter().map(|p| (p.value, f(p))).collect(),
        )
    };
    let fixed = format!("fixed {name}");
    let ms_curve = Series {
        y_bars: report
            .points
            .iter()
            .filter_map(|p| {
                let m = &p.timing.as_ref()?.mean_ms_per_step;
                Some((p.value, m.min, m.max))
            })
            .collect(),
        ..curve(&|p| p.ms_per_step(), &fixed)
    };
    let mut ms_series = vec![ms_curve];
    let mut it_series = vec![curve(&|p| p.figures.outer_iterations_per_step, &fixed)];
    // rho = auto is one run: a level line across the sweep, named with its mean estimate.
    if let Some(auto) = &report.auto {
        let (lo, hi) = report
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.value), hi.max(p.value))
            });
        let label = format!("rho = auto (mean estimate {:.3})", auto.value);
        let level = |v: f64| Series::line(label.clone(), vec![(lo, v), (hi, v)]);
        ms_series.push(level(auto.ms_per_step()));
        it_series.push(level(auto.figures.outer_iterations_per_step));
    }
    let mark = report.best.as_ref().map(|b| Mark {
        at: (b.value, b.mean_ms_per_step),
        label: format!(
            "fastest: {name} = {}, {:.1} ms",
            short(b.value),
            b.mean_ms_per_step
        ),
    });
    vec![
        Chart {
            stem: "sweep_ms".into(),
            title: format!("Mean time per step against {name}: {what}"),
            x_label: x_label.clone(),
            y_label: format!(
                "mean wall time per step (ms, {} threads; {})",
                report.metadata.threads,
                spread(report)
            ),
            body: Body::Series {
                series: ms_series,
                x_log: false,
                y_log: false,
                mark,
            },
        },
        Chart {
            stem: "sweep_iterations".into(),
            title: format!("Outer iterations per step against {name}: {what}"),
            x_label,
            y_label: "outer iterations per step (count)".into(),
            body: Body::Series {
                series: it_series,
                x_log: false,
                y_log: false,
                mark: None,
            },
        },
    ]
}

/// The swept parameter's axis label, with its unit.
fn param_label(name: &str) -> String {
    match name {
        "rho" => "rho (spectral radius estimate, no unit)".to_string(),
        "m" => "m (Anderson's history, residual differences)".to_string(),
        "gate" => "gate (predicted plain iterations)".to_string(),
        _ => format!("{name} (the solver parameter)"),
    }
}

/// How the sweep's timings spread: the median of how many trials, and its bars.
fn spread(report: &SweepReport) -> String {
    let trials = (report.points.iter())
        .filter_map(|p| Some(p.timing.as_ref()?.mean_ms_per_step.values.len()))
        .max()
        .unwrap_or(1);
    if trials > 1 {
        format!("median of {trials} trials, bars: their range")
    } else {
        "one trial".to_string()
    }
}
