//! A sweep's charts, built from its report alone: cost and outer iterations against the
//! swept parameter (rho for the paper's Figure 4).

use super::super::chart::{Body, Chart, Mark, Series};
use crate::markdown::numbers::thousands;
use pf_schema::sweep::{SweepPoint, SweepReport};

/// Mean ms per step and outer iterations per step against the parameter, the minimum marked.
pub fn sweep_charts(report: &SweepReport) -> Vec<Chart> {
    let name = report.param.as_str();
    let x_label = match name {
        "rho" => "rho (spectral radius estimate)".to_string(),
        _ => name.to_string(),
    };
    let what = format!(
        "{} ({} particles), {}, first {} steps",
        report.scene_name,
        thousands(report.fluid_particles),
        report.solver,
        report.steps
    );
    let curve = |f: &dyn Fn(&SweepPoint) -> f64, name: &str| Series {
        name: name.into(),
        points: report.points.iter().map(|p| (p.value, f(p))).collect(),
        line: true,
        x_bars: Vec::new(),
    };
    let fixed = format!("fixed {name}");
    let mut ms_series = vec![curve(&|p| p.ms_per_step(), &fixed)];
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
        let level = |v: f64| Series {
            name: label.clone(),
            points: vec![(lo, v), (hi, v)],
            line: true,
            x_bars: Vec::new(),
        };
        ms_series.push(level(auto.ms_per_step()));
        it_series.push(level(auto.figures.outer_iterations_per_step));
    }
    let mark = report.best.as_ref().map(|b| Mark {
        at: (b.value, b.mean_ms_per_step),
        label: format!(
            "  min at {name} = {:.3}: {:.1} ms",
            b.value, b.mean_ms_per_step
        ),
    });
    vec![
        Chart {
            stem: "sweep_ms".into(),
            title: format!("Mean time per step against {name}: {what}"),
            x_label: x_label.clone(),
            y_label: format!(
                "mean wall time per step (ms, {} threads)",
                report.metadata.threads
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
            y_label: "outer iterations per step".into(),
            body: Body::Series {
                series: it_series,
                x_log: false,
                y_log: false,
                mark: None,
            },
        },
    ]
}
