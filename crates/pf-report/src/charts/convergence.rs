//! A convergence study's charts, built from its report alone: error against wall time and
//! against the outer iteration.

use super::super::chart::{Body, Chart, Series};
use crate::markdown::numbers::thousands;
use pf_schema::ConvergenceReport;
use pf_schema::IteratePoint;

/// Error against the reference fixed point over one time step, against wall time and
/// against the outer iteration (log error axis).
pub fn convergence_charts(report: &ConvergenceReport) -> Vec<Chart> {
    let what = format!(
        "{} ({} particles), step {}",
        report.scene_name,
        thousands(report.fluid_particles),
        report.step
    );
    let series = |x: &dyn Fn(&IteratePoint) -> f64| -> Vec<Series> {
        report
            .curves
            .iter()
            .map(|c| {
                let points = c.points.iter().map(|p| (x(p), p.error_d)).collect();
                Series::line(c.solver.spec.clone(), points)
            })
            .collect()
    };
    let y_label = "error max_j |X_j(k) - X*_j| (d, the particle spacing)".to_string();
    vec![
        Chart {
            stem: "convergence".into(),
            title: format!("Error against run time in one step: {what}"),
            x_label: format!(
                "wall time since the step began (ms, {} threads)",
                report.metadata.threads
            ),
            y_label: y_label.clone(),
            body: Body::Series {
                series: series(&|p| p.elapsed_ms),
                x_log: false,
                y_log: true,
                mark: None,
            },
        },
        Chart {
            stem: "convergence_iterations".into(),
            title: format!("Error against outer iteration: {what}"),
            x_label: "outer iteration k (count)".into(),
            y_label,
            body: Body::Series {
                series: series(&|p| p.iteration as f64),
                x_log: false,
                y_log: true,
                mark: None,
            },
        },
    ]
}
