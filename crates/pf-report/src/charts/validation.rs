//! The validation's charts, built from its report alone: per particle radius and gauge, the
//! water height against time, the experiment's and each solver's (the axes of Kleefsman et
//! al.'s figures: time in s, height in m).

use super::super::chart::{Body, Chart, Series};
use pf_schema::ValidationReport;

/// A chart per (radius, gauge): `heights_r<mm>_<gauge>`.
pub fn validation_charts(report: &ValidationReport) -> Vec<Chart> {
    let mut radii: Vec<f64> = report.runs.iter().map(|r| r.particle_radius).collect();
    radii.dedup();
    let series = |name: String, heights: &[f64]| {
        let times = report.sample_times.iter().copied();
        Series::line(name, times.zip(heights.iter().copied()).collect())
    };
    let mut charts = Vec::new();
    for radius in radii {
        for (g, gauge) in report.gauges.iter().enumerate() {
            let mut lines = vec![series(
                "experiment (Kleefsman et al. 2005)".into(),
                &gauge.heights,
            )];
            for run in report.runs.iter().filter(|r| r.particle_radius == radius) {
                lines.push(series(run.solver.clone(), &run.gauges[g].heights));
            }
            charts.push(Chart {
                stem: format!("heights_r{:.1}mm_{}", 1e3 * radius, gauge.name),
                title: format!(
                    "SPHERIC test 2, gauge {} (x = {:.3} m), r = {} mm",
                    gauge.name,
                    gauge.x,
                    1e3 * radius
                ),
                x_label: "time since the gate's release (s)".into(),
                y_label: "water height (m)".into(),
                body: Body::Series {
                    series: lines,
                    x_log: false,
                    y_log: false,
                    mark: None,
                },
            });
        }
    }
    charts
}
