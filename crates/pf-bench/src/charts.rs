//! The charts of each experiment, built from its report alone (so `pfbench plot` redraws
//! them from the JSON): a comparison's ms per step, outer iterations over time and error
//! against run time; a rho sweep's cost curves; a convergence study's error curves; a
//! stability suite's heat maps.

use crate::compare::CompareReport;
use crate::convergence::ConvergenceReport;
use crate::output::path_safe;
use plotters::style::RGBColor;

use crate::plot::{Body, Chart, Mark, Series};
use crate::stability::{StabilityReport, Verdict, find};
use crate::sweep::SweepReport;

/// Per scene: mean ms per step per solver (bars), outer iterations per step over simulated
/// time, and mean density error against mean ms per step, a point per tau (log axes).
pub fn compare_charts(report: &CompareReport) -> Vec<Chart> {
    let mut charts = Vec::new();
    let threads = report.metadata.threads;
    for scene in &report.scenes {
        let name = path_safe(&scene.name);
        let what = format!(
            "{} ({} particles), tau = {:e}",
            scene.name,
            crate::table::thousands(scene.fluid_particles),
            scene.taus[0]
        );
        charts.push(Chart {
            stem: format!("ms_per_step-{name}"),
            title: format!("Mean time per step: {what}"),
            x_label: format!("solver ({threads} threads)"),
            y_label: "mean wall time per step (ms)".into(),
            body: Body::Bars(
                scene
                    .table_runs()
                    .map(|r| (r.solver.spec.clone(), r.figures.mean_ms_per_step))
                    .collect(),
            ),
        });
        charts.push(Chart {
            stem: format!("outer_iterations-{name}"),
            title: format!("Outer iterations per step: {what}"),
            x_label: "simulated time (s)".into(),
            y_label: "outer iterations in the step".into(),
            body: Body::Series {
                series: scene
                    .table_runs()
                    .map(|r| Series {
                        name: r.solver.spec.clone(),
                        points: r
                            .series
                            .time_s
                            .iter()
                            .zip(&r.series.outer_iterations)
                            .map(|(&t, &k)| (t, k as f64))
                            .collect(),
                        line: true,
                    })
                    .collect(),
                x_log: false,
                y_log: false,
                mark: None,
            },
        });
        charts.push(Chart {
            stem: format!("error_vs_time-{name}"),
            title: format!(
                "Density error against run time: {} (a point per tau)",
                scene.name
            ),
            x_label: "mean wall time per step (ms)".into(),
            y_label: "mean density error (fraction of rho0)".into(),
            body: Body::Series {
                series: report
                    .solvers
                    .iter()
                    .map(|spec| {
                        let mut runs: Vec<_> = scene
                            .runs
                            .iter()
                            .filter(|r| &r.solver.spec == spec)
                            .collect();
                        runs.sort_by(|a, b| b.tau.total_cmp(&a.tau));
                        Series {
                            name: spec.clone(),
                            points: runs
                                .iter()
                                .map(|r| (r.figures.mean_ms_per_step, r.figures.density_error_mean))
                                .collect(),
                            line: true,
                        }
                    })
                    .collect(),
                x_log: true,
                y_log: true,
                mark: None,
            },
        });
    }
    charts
}

/// Mean ms per step and outer iterations per step against rho, the minimum marked.
pub fn sweep_charts(report: &SweepReport) -> Vec<Chart> {
    let what = format!(
        "{} ({} particles), {}, first {} steps",
        report.scene_name,
        crate::table::thousands(report.fluid_particles),
        report.solver,
        report.steps
    );
    let curve = |f: &dyn Fn(&crate::sweep::SweepPoint) -> f64, name: &str| Series {
        name: name.into(),
        points: report.points.iter().map(|p| (p.rho, f(p))).collect(),
        line: true,
    };
    let mut ms_series = vec![curve(&|p| p.figures.mean_ms_per_step, "fixed rho")];
    let mut it_series = vec![curve(&|p| p.figures.outer_iterations_per_step, "fixed rho")];
    // rho = auto is one run: a level line across the sweep, named with its mean estimate.
    if let Some(auto) = &report.auto {
        let (lo, hi) = report
            .points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.rho), hi.max(p.rho))
            });
        let name = format!("rho = auto (mean estimate {:.3})", auto.rho);
        let level = |v: f64| Series {
            name: name.clone(),
            points: vec![(lo, v), (hi, v)],
            line: true,
        };
        ms_series.push(level(auto.figures.mean_ms_per_step));
        it_series.push(level(auto.figures.outer_iterations_per_step));
    }
    let mark = report.best.as_ref().map(|b| Mark {
        at: (b.rho, b.mean_ms_per_step),
        label: format!("  min at rho = {:.3}: {:.1} ms", b.rho, b.mean_ms_per_step),
    });
    vec![
        Chart {
            stem: "sweep_ms".into(),
            title: format!("Mean time per step against rho: {what}"),
            x_label: "rho (spectral radius estimate)".into(),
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
            title: format!("Outer iterations per step against rho: {what}"),
            x_label: "rho (spectral radius estimate)".into(),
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

/// Error against the reference fixed point over one time step, against wall time and
/// against the outer iteration (log error axis).
pub fn convergence_charts(report: &ConvergenceReport) -> Vec<Chart> {
    let what = format!(
        "{} ({} particles), step {}",
        report.scene_name,
        crate::table::thousands(report.fluid_particles),
        report.step
    );
    let series = |x: &dyn Fn(&crate::convergence::IteratePoint) -> f64| -> Vec<Series> {
        report
            .curves
            .iter()
            .map(|c| Series {
                name: c.solver.spec.clone(),
                points: c.points.iter().map(|p| (x(p), p.error_d)).collect(),
                line: true,
            })
            .collect()
    };
    let y_label = "max_j |X_j(k) - X*_j| / d".to_string();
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
            x_label: "outer iteration k".into(),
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

/// The colour of a verdict in the heat maps.
fn verdict_colour(v: Verdict) -> RGBColor {
    match v {
        Verdict::Stable => RGBColor(120, 200, 120),
        Verdict::Degraded => RGBColor(240, 190, 70),
        Verdict::Diverged => RGBColor(220, 80, 70),
        Verdict::Failed => RGBColor(170, 170, 170),
    }
}

/// The suite's heat maps: case and formulation against solver; the Chebyshev grid against
/// formulation.
pub fn stability_charts(report: &StabilityReport) -> Vec<Chart> {
    let legend: Vec<(String, RGBColor)> = Verdict::ALL
        .iter()
        .map(|&v| (v.name().to_string(), verdict_colour(v)))
        .collect();
    let index = |r: Option<&crate::stability::StabilityResult>| {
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
        x_label: String::new(),
        y_label: String::new(),
        body: Body::Matrix {
            rows,
            columns: report.solvers.clone(),
            cells,
            legend: legend.clone(),
        },
    }];
    if !report.grid.is_empty() {
        let specs: Vec<String> = crate::stability::grid_specs()
            .into_iter()
            .filter(|s| report.grid.iter().any(|r| &r.solver == s))
            .collect();
        charts.push(Chart {
            stem: "stability_chebyshev".into(),
            title: "Stability: Chebyshev parameters on the base case".into(),
            x_label: String::new(),
            y_label: String::new(),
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
