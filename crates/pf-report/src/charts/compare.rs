//! A comparison's charts, built from its report alone: per scene the ms per step of each
//! solver (the median of the trials, a whisker over their range), outer iterations and ms
//! per step over simulated time, and accuracy against run time (a point per tau, the
//! trials' range as error bars).

use super::super::chart::{Bar, Body, Chart, Series};
use crate::markdown::numbers::thousands;
use pf_schema::path_safe;
use pf_schema::{CompareReport, RunResult, SceneResult};

/// Per scene: ms per step per solver (bars), outer iterations and ms per step over
/// simulated time, density error and deviation from the reference against ms per step.
pub fn compare_charts(report: &CompareReport) -> Vec<Chart> {
    let mut charts = Vec::new();
    let threads = report.metadata.threads;
    for scene in &report.scenes {
        charts.push(ms_chart(scene, threads));
        // A whole run has thousands of steps: six raw per-step lines would hide each other,
        // so it shows their running means.
        let whole = report.duration_s.is_some();
        charts.push(over_time_chart(scene, "outer_iterations", whole, |r| {
            let s = &r.series;
            let k: Vec<f64> = s.outer_iterations.iter().map(|&k| k as f64).collect();
            let half = if whole { SMOOTHING } else { 0 };
            smoothed(&s.time_s, &k, half)
        }));
        if whole {
            charts.push(over_time_chart(
                scene,
                "ms_per_step_over_time",
                whole,
                |r| smoothed(&r.series.time_s, &r.series.total_ms, SMOOTHING),
            ));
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

/// Steps either side of a step in the running means of a whole run's per-step figures.
const SMOOTHING: usize = 5;

/// `scene (N particles), tau = ...`
fn what(scene: &SceneResult) -> String {
    format!(
        "{} ({} particles), tau = {:e}",
        scene.name,
        thousands(scene.fluid_particles),
        scene.taus.first().copied().unwrap_or(f64::NAN)
    )
}

/// What a scene's timings rest on: the median of how many trials, the whiskers over their
/// range (the most trials of a run of the scene).
fn spread(scene: &SceneResult) -> String {
    match scene.runs.iter().map(RunResult::trials).max().unwrap_or(1) {
        1 => "one trial, no spread".to_string(),
        n => format!("median of {n} trials, whiskers: their range"),
    }
}

/// The table's figure per solver, as bars: the median of the trials, a whisker over their
/// range.
fn ms_chart(scene: &SceneResult, threads: usize) -> Chart {
    Chart {
        stem: format!("ms_per_step-{}", path_safe(&scene.name)),
        title: format!("Mean time per step: {}", what(scene)),
        x_label: format!("mean wall time per step (ms; bar: {})", spread(scene)),
        y_label: format!("solver ({threads} threads)"),
        body: Body::Bars(
            scene
                .table_runs()
                .map(|r| Bar {
                    label: r.solver.spec.clone(),
                    value: r.ms_per_step(),
                    whisker: r
                        .timing
                        .as_ref()
                        .map(|t| (t.mean_ms_per_step.min, t.mean_ms_per_step.max)),
                })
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

/// A per-step figure of the table's runs (first trial) against simulated time;
/// `running_mean`: the figure is a running mean (the title says so).
fn over_time_chart(
    scene: &SceneResult,
    stem: &str,
    running_mean: bool,
    points: impl Fn(&RunResult) -> Vec<(f64, f64)>,
) -> Chart {
    let (title, y_label) = match stem {
        "outer_iterations" => (
            "Outer iterations per step",
            "outer iterations in the step (count)",
        ),
        _ => ("Time per step", "wall time per step (ms)"),
    };
    let mean = if running_mean {
        format!(" (running mean over {} steps)", 2 * SMOOTHING + 1)
    } else {
        String::new()
    };
    Chart {
        stem: format!("{stem}-{}", path_safe(&scene.name)),
        title: format!("{title}{mean}: {}", what(scene)),
        x_label: "simulated time (s)".into(),
        y_label: y_label.into(),
        body: Body::Series {
            series: scene
                .table_runs()
                .map(|r| Series::line(r.solver.spec.clone(), points(r)))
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
            "99th percentile over the fluid, mean over steps (fraction of rho0)",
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
                y_bars: Vec::new(),
            }
        })
        .collect();
    Chart {
        stem: format!("{stem}-{}", path_safe(&scene.name)),
        title: format!("{title}: {}", scene.name),
        x_label: format!(
            "mean wall time per step (ms; a point per tau, {})",
            spread(scene)
        ),
        y_label: y_label.into(),
        body: Body::Series {
            series,
            x_log: true,
            y_log: true,
            mark: None,
        },
    }
}
