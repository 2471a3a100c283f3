//! A comparison's charts, built from its report alone: per scene the ms per step of each
//! solver, outer iterations and ms per step over simulated time, and accuracy against run
//! time (a point per tau, the trials' range as error bars).

use super::super::chart::{Body, Chart, Series};
use crate::markdown::numbers::thousands;
use pf_schema::compare::{CompareReport, RunResult, SceneResult};
use pf_schema::output::dir::path_safe;

/// Per scene: ms per step per solver (bars), outer iterations and ms per step over
/// simulated time, density error and deviation from the reference against ms per step.
pub fn compare_charts(report: &CompareReport) -> Vec<Chart> {
    let mut charts = Vec::new();
    let threads = report.metadata.threads;
    for scene in &report.scenes {
        charts.push(ms_chart(scene, threads));
        charts.push(over_time_chart(scene, "outer_iterations", |r| {
            let s = &r.series;
            let k = s.outer_iterations.iter().map(|&k| k as f64);
            s.time_s.iter().copied().zip(k).collect()
        }));
        if report.duration_s.is_some() {
            charts.push(over_time_chart(scene, "ms_per_step_over_time", |r| {
                smoothed(&r.series.time_s, &r.series.total_ms, 5)
            }));
        }
        charts.push(accuracy_chart(report, scene, "error_vs_time", |r| {
            Some(r.figures.density_error_mean)
        }));
        // Version 0 reports have neither the p99 nor the reference's convergence.
        let current = scene.reference_convergence.is_some() || scene.reference.is_none();
        if current {
            charts.push(accuracy_chart(report, scene, "error_p99_vs_time", |r| {
                Some(r.figures.density_error_p99_mean)
            }));
        }
        if scene.reference_convergence.is_some() {
            charts.push(accuracy_chart(report, scene, "deviation_vs_time", |r| {
                r.final_deviation_d
            }));
        }
    }
    charts
}

/// `scene (N particles), tau = ...`
fn what(scene: &SceneResult) -> String {
    format!(
        "{} ({} particles), tau = {:e}",
        scene.name,
        thousands(scene.fluid_particles),
        scene.taus.first().copied().unwrap_or(f64::NAN)
    )
}

/// The table's figure per solver, as bars.
fn ms_chart(scene: &SceneResult, threads: usize) -> Chart {
    Chart {
        stem: format!("ms_per_step-{}", path_safe(&scene.name)),
        title: format!("Mean time per step: {}", what(scene)),
        x_label: format!("solver ({threads} threads)"),
        y_label: "mean wall time per step (ms; median of the trials)".into(),
        body: Body::Bars(
            scene
                .table_runs()
                .map(|r| (r.solver.spec.clone(), r.ms_per_step()))
                .collect(),
        ),
    }
}

/// The running mean of `v` over `2 half + 1` steps, against `t`.
fn smoothed(t: &[f64], v: &[f64], half: usize) -> Vec<(f64, f64)> {
    (0..v.len().min(t.len()))
        .map(|k| {
            let window = &v[k.saturating_sub(half)..(k + half + 1).min(v.len())];
            (t[k], window.iter().sum::<f64>() / window.len() as f64)
        })
        .collect()
}

/// A per-step figure of the table's runs (first trial) against simulated time.
fn over_time_chart(
    scene: &SceneResult,
    stem: &str,
    points: impl Fn(&RunResult) -> Vec<(f64, f64)>,
) -> Chart {
    let (title, y_label) = match stem {
        "outer_iterations" => ("Outer iterations per step", "outer iterations in the step"),
        _ => (
            "Time per step (running mean over 11 steps)",
            "wall time per step (ms)",
        ),
    };
    Chart {
        stem: format!("{stem}-{}", path_safe(&scene.name)),
        title: format!("{title}: {}", what(scene)),
        x_label: "simulated time (s)".into(),
        y_label: y_label.into(),
        body: Body::Series {
            series: scene
                .table_runs()
                .map(|r| Series {
                    name: r.solver.spec.clone(),
                    points: points(r),
                    line: true,
                    x_bars: Vec::new(),
                })
                .collect(),
            x_log: false,
            y_log: false,
            mark: None,
        },
    }
}

/// An accuracy figure against ms per step: a point per tau and solver, the trials' range
/// as a horizontal bar (log axes: down and to the left is better).
fn accuracy_chart(
    report: &CompareReport,
    scene: &SceneResult,
    stem: &str,
    accuracy: impl Fn(&RunResult) -> Option<f64>,
) -> Chart {
    let (title, y_label) = match (stem, &scene.reference_convergence) {
        ("error_vs_time", _) => (
            "Density error vs. run time".to_string(),
            "mean density error (fraction of rho0)",
        ),
        ("error_p99_vs_time", _) => (
            "p99 density error vs. run time".to_string(),
            "mean over steps of the 99th percentile (fraction of rho0)",
        ),
        (_, Some(c)) if c.converged() => (
            "Deviation from the converged reference vs. run time".to_string(),
            "mean final distance from the reference (d)",
        ),
        _ => (
            "Deviation from the UNCONVERGED reference vs. run time".to_string(),
            "mean final distance from the reference (d)",
        ),
    };
    let series = report
        .solvers
        .iter()
        .map(|spec| {
            let mut runs: Vec<&RunResult> = scene
                .runs
                .iter()
                .filter(|r| &r.solver.spec == spec)
                .collect();
            runs.sort_by(|a, b| b.tau.total_cmp(&a.tau));
            let kept: Vec<(&RunResult, f64)> = runs
                .into_iter()
                .filter_map(|r| accuracy(r).map(|y| (r, y)))
                .collect();
            Series {
                name: spec.clone(),
                points: kept.iter().map(|(r, y)| (r.ms_per_step(), *y)).collect(),
                line: true,
                x_bars: kept
                    .iter()
                    .filter_map(|(r, y)| {
                        let m = &r.timing.as_ref()?.mean_ms_per_step;
                        Some((m.min, m.max, *y))
                    })
                    .collect(),
            }
        })
        .collect();
    Chart {
        stem: format!("{stem}-{}", path_safe(&scene.name)),
        title: format!("{title}: {}", scene.name),
        x_label: "mean wall time per step (ms; a point per tau, bars: the trials' range)".into(),
        y_label: y_label.into(),
        body: Body::Series {
            series,
            x_log: true,
            y_log: true,
            mark: None,
        },
    }
}
