//! The tables of a comparison, read from its report only: `table.md` (the paper's Table 1
//! layout and a table of iterations, density errors and deviations) and `table.csv` (one row
//! per run, every figure and the metadata).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;

use crate::compare::{CompareReport, RunResult, SceneResult};
use crate::output::write_atomic;
use crate::report::write_csv;

/// The columns of `table.csv`.
pub const TABLE_COLUMNS: &[&str] = &[
    "scene",
    "fluid_particles",
    "solver",
    "role",
    "tau",
    "max_iterations",
    "status",
    "artifact_free",
    "fastest_artifact_free",
    "artifacts",
    "steps",
    "mean_ms_per_step",
    "median_ms_per_step",
    "mean_neighbour_ms",
    "mean_local_ms",
    "mean_global_ms",
    "mean_other_ms",
    "ms_per_simulated_s",
    "outer_iterations_per_step",
    "inner_iterations_per_step",
    "steps_at_max_iterations",
    "density_error_mean",
    "density_error_max",
    "worst_mean_density_error",
    "max_speed_m_s",
    "max_escaped",
    "final_deviation_d",
    "final_deviation_max_d",
    "commit",
    "cpu",
    "threads",
    "date",
];

fn optional(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:e}"))
}

fn csv_row(
    report: &CompareReport,
    scene: &SceneResult,
    run: &RunResult,
    role: &str,
) -> Vec<String> {
    let f = &run.figures;
    let m = &report.metadata;
    let fastest = scene
        .fastest_artifact_free()
        .is_some_and(|b| std::ptr::eq(b, run));
    vec![
        scene.name.clone(),
        scene.fluid_particles.to_string(),
        run.solver.spec.clone(),
        role.to_string(),
        format!("{:e}", run.tau),
        run.max_iterations.to_string(),
        format!("{:?}", run.status).to_lowercase(),
        run.artifact_free().to_string(),
        fastest.to_string(),
        run.artifacts.join("; "),
        f.steps.to_string(),
        format!("{:.4}", f.mean_ms_per_step),
        format!("{:.4}", f.median_ms_per_step),
        format!("{:.4}", f.mean_neighbour_ms),
        format!("{:.4}", f.mean_local_ms),
        format!("{:.4}", f.mean_global_ms),
        format!("{:.4}", f.mean_other_ms),
        format!("{:.2}", f.ms_per_simulated_s),
        format!("{:.4}", f.outer_iterations_per_step),
        format!("{:.4}", f.inner_iterations_per_step),
        f.steps_at_max_iterations.to_string(),
        format!("{:e}", f.density_error_mean),
        format!("{:e}", f.density_error_max),
        format!("{:e}", f.worst_mean_density_error),
        format!("{:e}", f.max_speed_m_s),
        f.max_escaped.to_string(),
        optional(run.final_deviation_d),
        optional(run.final_deviation_max_d),
        m.commit.clone(),
        m.cpu.clone(),
        m.threads.to_string(),
        m.date.clone(),
    ]
}

/// Writes `table.csv`: per scene the reference run, then every run.
pub fn write_table_csv(path: &Path, report: &CompareReport) -> Result<()> {
    let rows = report.scenes.iter().flat_map(|scene| {
        let reference = csv_row(report, scene, &scene.reference, "reference");
        let runs = scene.runs.iter().map(move |run| {
            let role = if run.tau == scene.taus[0] {
                "table"
            } else {
                "tau"
            };
            csv_row(report, scene, run, role)
        });
        std::iter::once(reference).chain(runs)
    });
    write_csv(path, TABLE_COLUMNS, rows)
}

/// The paper's Table 1: solvers as rows, scenes as columns, mean ms per step; the fastest
/// artifact-free entry of each scene in bold, entries with artifacts marked `†`.
pub fn table1_markdown(report: &CompareReport) -> String {
    let mut s = String::new();
    let _ = write!(s, "| solver |");
    for scene in &report.scenes {
        let _ = write!(
            s,
            " {} ({} particles) |",
            scene.name,
            thousands(scene.fluid_particles)
        );
    }
    let _ = writeln!(s);
    let _ = writeln!(s, "|---|{}", "---:|".repeat(report.scenes.len()));
    for spec in &report.solvers {
        let _ = write!(s, "| {spec} |");
        for scene in &report.scenes {
            let best = scene.fastest_artifact_free();
            let cell = match scene.table_runs().find(|r| &r.solver.spec == spec) {
                None => "-".to_string(),
                Some(r) => {
                    let ms = format!("{:.1} ms", r.figures.mean_ms_per_step);
                    if best.is_some_and(|b| std::ptr::eq(b, r)) {
                        format!("**{ms}**")
                    } else if r.artifact_free() {
                        ms
                    } else {
                        format!("{ms} †")
                    }
                }
            };
            let _ = write!(s, " {cell} |");
        }
        let _ = writeln!(s);
    }
    s
}

/// `12345` as `12,345`.
pub fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

fn details_row(s: &mut String, scene: &str, run: &RunResult, role: &str) {
    let f = &run.figures;
    let deviation = match (run.final_deviation_d, run.final_deviation_max_d) {
        (Some(mean), Some(max)) => format!("{mean:.3} / {max:.2}"),
        _ => "-".to_string(),
    };
    let artifacts = if run.artifacts.is_empty() {
        "none".to_string()
    } else {
        run.artifacts.join("; ")
    };
    let _ = writeln!(
        s,
        "| {scene} | {}{role} | {:e} | {:.1} | {:.2} | {} | {:.1} | {:.3}% | {:.3}% | {deviation} | {artifacts} |",
        run.solver.spec,
        run.tau,
        f.mean_ms_per_step,
        f.outer_iterations_per_step,
        f.steps_at_max_iterations,
        f.inner_iterations_per_step,
        100.0 * f.density_error_mean,
        100.0 * f.density_error_max,
    );
}

/// The whole `table.md`: Table 1, its footer, and the detail table of every run.
pub fn table_markdown(report: &CompareReport) -> String {
    let m = &report.metadata;
    let b = &report.bounds;
    let mut s = String::new();
    let _ = writeln!(s, "# Solver comparison\n");
    let _ = writeln!(
        s,
        "Mean wall time per time step (ms), {} steps, the first {} left out; {} threads on \"{}\"; commit {}; {}.\n",
        report.steps, report.warmup, m.threads, m.cpu, m.commit, m.date
    );
    s.push_str(&table1_markdown(report));
    let _ = writeln!(
        s,
        "\nBold: the fastest artifact-free solver of the scene. †: not artifact-free (see below). \
         A run is artifact-free when no value is NaN, no particle leaves the container or enters \
         an obstacle, the mean density error of every step stays at or under {:.2}%, and the \
         particles end on average at most {} d from where the scene's reference run puts them \
         (DESIGN 5; the largest single distance is in the table below).",
        100.0 * b.max_density_error,
        b.max_deviation_d
    );
    for scene in &report.scenes {
        let r = &scene.reference;
        let _ = writeln!(
            s,
            "\n{}: stop rule tau = {:e} for the table (K_max {}); reference run `{}` at tau = {:e}, {:.1} outer iterations per step, {} of {} steps at K_max.",
            scene.name,
            scene.taus[0],
            r.max_iterations,
            r.solver.spec,
            r.tau,
            r.figures.outer_iterations_per_step,
            r.figures.steps_at_max_iterations,
            r.figures.steps
        );
    }
    let _ = writeln!(s, "\n## Every run\n");
    let _ = writeln!(
        s,
        "| scene | solver | tau | ms/step | outer it./step | steps at K_max | inner it./step | density error mean | max | final deviation mean / max (d) | artifacts |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    for scene in &report.scenes {
        details_row(&mut s, &scene.name, &scene.reference, " (reference)");
        for run in &scene.runs {
            details_row(&mut s, &scene.name, run, "");
        }
    }
    s
}

/// Writes `table.md`.
pub fn write_table_md(path: &Path, report: &CompareReport) -> Result<()> {
    write_atomic(path, table_markdown(report).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::thousands;

    #[test]
    fn thousands_are_separated() {
        assert_eq!(thousands(0), "0");
        assert_eq!(thousands(999), "999");
        assert_eq!(thousands(5000), "5,000");
        assert_eq!(thousands(297754), "297,754");
        assert_eq!(thousands(1234567), "1,234,567");
    }
}
