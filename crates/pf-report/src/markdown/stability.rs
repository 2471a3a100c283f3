//! `stability.md`, read from the suite's report only: the case x solver matrix, the bounds,
//! the reasons, the accelerator grid (Chebyshev, Anderson).

use std::fmt::Write as _;

use pf_schema::{StabilityReport, StabilityResult, StabilityVerdict as Verdict, find};

/// The case x solver matrix (a row per case and formulation).
pub fn matrix_markdown(report: &StabilityReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| case | formulation | {} |", report.solvers.join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(report.solvers.len()));
    for case in &report.cases {
        for formulation in &report.formulations {
            let _ = write!(s, "| {} | {formulation} |", case.name);
            for solver in &report.solvers {
                let cell = find(&report.results, &case.name, formulation, solver)
                    .map_or("-", |r| r.verdict.name());
                let _ = write!(s, " {cell} |");
            }
            let _ = writeln!(s);
        }
    }
    s
}

/// The whole `stability.md`: the matrix, the bounds, the reasons, the accelerator grid.
pub fn stability_markdown(report: &StabilityReport) -> String {
    let m = &report.metadata;
    let b = &report.bounds;
    let mut s = String::new();
    let _ = writeln!(s, "# Stability suite\n");
    let _ = writeln!(
        s,
        "Suite `{}`; {} threads on \"{}\"; commit {}; {}.\n",
        report.suite, m.threads, m.cpu, m.commit, m.date
    );
    s.push_str(&matrix_markdown(report));
    let _ = writeln!(
        s,
        "\n`stable`: no NaN, no escaped particle, mean density error over the second half of \
         the run at most {:.2}%, `K_max` hit in at most {:.0}% of the steps. `degraded`: \
         finite but over one of those bounds. `diverged`: NaN/Inf, a blown-up outer \
         iteration (the safeguard), or a speed above {} times the scene's characteristic \
         speed. `failed`: the solver could not run. `incomplete`: interrupted before its last \
         step without a blow-up, not judged.\n",
        100.0 * b.max_density_error,
        100.0 * b.max_kmax_share,
        b.blow_up_factor
    );
    let _ = match report.max_correction {
        Some(bound) => writeln!(
            s,
            "Every run bounds a particle's correction per step to {bound} d \
             (`--max-correction`, docs/design.md eq. 2.17a)."
        ),
        None => writeln!(s, "No correction bound (the paper's method)."),
    };
    let _ = match report.max_speed_gain {
        Some(gain) => writeln!(
            s,
            "Every run bounds the speed a step's correction adds to a particle to {gain} d / h \
             (`--max-speed-gain`, docs/design.md eq. 2.18c).\n"
        ),
        None => writeln!(s, "No speed-gain bound.\n"),
    };
    let _ = writeln!(s, "| case | particles | steps | blow-up speed (m/s) |");
    let _ = writeln!(s, "|---|---:|---:|---:|");
    for c in &report.cases {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} |",
            c.name, c.fluid_particles, c.steps, c.blow_up_speed
        );
    }
    let _ = writeln!(s, "\n## Why not stable\n");
    for r in report.results.iter().chain(&report.grid) {
        if r.verdict != Verdict::Stable {
            let _ = writeln!(
                s,
                "- {} / {} / `{}`: **{}**: {}",
                r.case,
                r.formulation,
                r.solver,
                r.verdict.name(),
                r.reason
            );
        }
    }
    if report.max_correction.is_some() || report.max_speed_gain.is_some() {
        bound_markdown(&mut s, report);
    }
    grid_markdown(&mut s, report);
    s
}

/// How often the bounds acted: the runs in which the correction bound held a particle at the
/// end of some step, or the speed-gain bound held one's speed.
fn bound_markdown(s: &mut String, report: &StabilityReport) {
    let _ = writeln!(s, "\n## Where the bounds acted\n");
    let acted: Vec<&StabilityResult> = report
        .results
        .iter()
        .chain(&report.grid)
        .filter(|r| r.figures.bounded_steps > 0 || r.figures.speed_capped_steps > 0)
        .collect();
    if acted.is_empty() {
        let _ = writeln!(s, "In no step of any run.");
        return;
    }
    let _ = writeln!(
        s,
        "| case | formulation | solver | steps | correction bounded: steps | most particles | speed capped: steps | most particles |"
    );
    let _ = writeln!(s, "|---|---|---|---:|---:|---:|---:|---:|");
    for r in acted {
        let f = &r.figures;
        let _ = writeln!(
            s,
            "| {} | {} | `{}` | {} | {} | {} | {} | {} |",
            r.case,
            r.formulation,
            r.solver,
            f.steps,
            f.bounded_steps,
            f.max_bounded,
            f.speed_capped_steps,
            f.max_speed_capped
        );
    }
}

/// The accelerator grid's table: a row per spec, a verdict per formulation.
fn grid_markdown(s: &mut String, report: &StabilityReport) {
    if report.grid.is_empty() {
        return;
    }
    let _ = writeln!(s, "\n## Accelerator parameters on `base`\n");
    let _ = writeln!(
        s,
        "| spec | {} | outer it./step ({}) |",
        report.formulations.join(" | "),
        report.formulations.join(", ")
    );
    let _ = writeln!(s, "|---|{}---|", "---|".repeat(report.formulations.len()));
    for spec in report.grid_specs() {
        let runs: Vec<Option<&StabilityResult>> = report
            .formulations
            .iter()
            .map(|f| find(&report.grid, "base", f, spec))
            .collect();
        let verdicts: Vec<&str> = runs
            .iter()
            .map(|r| r.map_or("-", |r| r.verdict.name()))
            .collect();
        let iterations: Vec<String> = runs
            .iter()
            .map(|r| {
                r.map_or("-".into(), |r| {
                    format!("{:.1}", r.figures.outer_iterations_per_step)
                })
            })
            .collect();
        let _ = writeln!(
            s,
            "| `{spec}` | {} | {} |",
            verdicts.join(" | "),
            iterations.join(", ")
        );
    }
}
