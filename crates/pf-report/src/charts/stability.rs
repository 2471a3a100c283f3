//! A stability suite's heat maps, built from its report alone.

use plotters::style::RGBColor;

use super::super::chart::{Body, Chart};
use pf_schema::{StabilityReport, StabilityResult, StabilityVerdict as Verdict, find};

/// The colour of a verdict in the heat maps.
fn verdict_colour(v: Verdict) -> RGBColor {
    match v {
        Verdict::Stable => RGBColor(120, 200, 120),
        Verdict::Degraded => RGBColor(240, 190, 70),
        Verdict::Diverged => RGBColor(220, 80, 70),
        Verdict::Failed => RGBColor(170, 170, 170),
        Verdict::Incomplete => RGBColor(230, 230, 230),
    }
}

/// The suite's heat maps: case and formulation against solver; the Chebyshev grid against
/// formulation.
pub fn stability_charts(report: &StabilityReport) -> Vec<Chart> {
    let legend: Vec<(String, RGBColor)> = Verdict::ALL
        .iter()
        .map(|&v| (v.name().to_string(), verdict_colour(v)))
        .collect();
    let index = |r: Option<&StabilityResult>| {
        r.and_then(|r| Verdict::ALL.iter().position(|&v| v == r.verdict))
    };
    let mut rows = Vec::new();
    let mut cells = Vec::new();
    for case in &report.cases {
        for f in &report.formulations {
            rows.push(format!("{} ({f})", case.name));
            cells.push(
                report
                    .solvers
                    .iter()
                    .map(|s| index(find(&report.results, &case.name, f, s)))
                    .collect(),
            );
        }
    }
    let mut charts = vec![Chart {
        stem: "stability".into(),
        title: format!(
            "Stability: case x solver ({} threads)",
            report.metadata.threads
        ),
        x_label: "solver".into(),
        y_label: "case (formulation)".into(),
        body: Body::Matrix {
            rows,
            columns: report.solvers.clone(),
            cells,
            legend: legend.clone(),
        },
    }];
    if !report.grid.is_empty() {
        let specs = report.grid_specs();
        charts.push(Chart {
            stem: "stability_chebyshev".into(),
            title: "Stability: accelerator parameters on the base case".into(),
            x_label: "formulation".into(),
            y_label: "accelerator and its parameters".into(),
            body: Body::Matrix {
                cells: specs
                    .iter()
                    .map(|s| {
                        report
                            .formulations
                            .iter()
                            .map(|f| index(find(&report.grid, "base", f, s)))
                            .collect()
                    })
                    .collect(),
                rows: specs
                    .iter()
                    .map(|s| s.trim_start_matches("chebyshev:").to_string())
                    .collect(),
                columns: report.formulations.clone(),
                legend,
            },
        });
    }
    charts
}
