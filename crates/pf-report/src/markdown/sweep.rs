//! The text a rho sweep and a tuning search print, read from their reports only.

use std::fmt::Write as _;

use super::steal::{most_stolen, stolen_sentence};
use pf_schema::{SweepReport, TuneReport};

/// The sweep's table (Markdown), its best value and the `rho=auto` run.
pub fn sweep_text(report: &SweepReport) -> String {
    let mut s = String::new();
    let name = &report.param;
    let _ = writeln!(s, "| {name} | ms/step | outer it./step | status |");
    let _ = writeln!(s, "|---:|---:|---:|---|");
    for p in &report.points {
        let _ = writeln!(
            s,
            "| {:.4} | {:.2} | {:.2} | {} |",
            p.value,
            p.ms_per_step(),
            p.figures.outer_iterations_per_step,
            p.status.name()
        );
    }
    steal_line(&mut s, report);
    s.push('\n');
    match &report.best {
        Some(b) => {
            let _ = writeln!(
                s,
                "best {name} = {:.4}: {:.2} ms per step, {:.2} outer iterations per step\n",
                b.value, b.mean_ms_per_step, b.outer_iterations_per_step
            );
        }
        None if report.machines.len() > 1 => {
            let _ = writeln!(
                s,
                "timed on {} machines ({}): no best {name} is declared across hosts or CPU models\n",
                report.machines.len(),
                report.machines.join("; ")
            );
        }
        None => {
            let _ = writeln!(s, "no run completed; no best {name}\n");
        }
    }
    if let Some(a) = &report.auto {
        let f = &a.figures;
        let _ = writeln!(
            s,
            "rho = auto: {:.2} ms per step, {:.2} outer iterations per step ({}); estimates mean {:.4}, from {:.4} to {:.4}",
            f.mean_ms_per_step,
            f.outer_iterations_per_step,
            a.status.name(),
            f.rho_mean.unwrap_or(f64::NAN),
            f.rho_min.unwrap_or(f64::NAN),
            f.rho_max.unwrap_or(f64::NAN)
        );
    }
    s
}

/// The line naming the largest share of CPU time stolen during one of the sweep's trials.
fn steal_line(s: &mut String, report: &SweepReport) {
    let points = report.points.iter().map(|p| (format!("{:.4}", p.value), p));
    let auto = report.auto.iter().map(|p| ("auto".to_string(), p));
    let shares = points.chain(auto).map(|(value, p)| (value, p.steal_max()));
    if let Some((value, steal)) = most_stolen(shares) {
        let which = format!(
            "at {} = {value}; each value's largest share is `steal_max` in sweep.csv",
            report.param
        );
        let _ = writeln!(
            s,
            "\n{}: {}",
            report.scene_name,
            stolen_sentence(steal, &which)
        );
    }
}

/// The tuning search: its start, a table of the evaluations in search order, the choice and what it cost.
pub fn tune_text(report: &TuneReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} fluid particles; test step {}: ||e_K|| / ||e_K-1|| = {:.4}, rho_0 = {:.4}\n",
        report.scene_name,
        report.fluid_particles,
        report.probe_solver,
        report.probe_ratio,
        report.rho_0
    );
    let _ = writeln!(
        s,
        "| evaluation | rho | ms/step | outer it./step | status |"
    );
    let _ = writeln!(s, "|---:|---:|---:|---:|---|");
    for (i, p) in report.evaluations.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {:.4} | {:.2} | {:.2} | {} |",
            i + 1,
            p.value,
            p.figures.mean_ms_per_step,
            p.figures.outer_iterations_per_step,
            p.status.name()
        );
    }
    let steps: usize = report.evaluations.iter().map(|p| p.figures.steps).sum();
    let interval = match report.interval.as_slice() {
        [lo, hi] => format!("[{lo:.4}, {hi:.4}]"),
        _ => "-".into(),
    };
    match report.chosen_rho {
        Some(rho) => {
            let _ = write!(s, "\nchosen rho = {rho:.4}");
        }
        None => {
            let _ = write!(s, "\nno evaluation completed; no rho chosen");
        }
    }
    let _ = writeln!(
        s,
        "; search on {interval}: {} runs, {steps} steps, {:.1} s of stepping, {:.1} s in all",
        report.evaluations.len(),
        report.stepping_s,
        report.total_s
    );
    s
}
