//! `table.md`, read from a comparison's report only: the paper's Table 1 layout and a table
//! of iterations, density errors and deviations of every run.

use std::fmt::Write as _;

use super::numbers::thousands;
use super::steal::most_stolen;
use pf_schema::{CompareReport, Ranking, RunResult, SceneResult};

/// Whether every entry of the table was judged against an unconverged reference: then the
/// `‡` would mark them all and tell none apart, and the legend says it once instead.
fn every_entry_unconverged(report: &CompareReport) -> bool {
    let mut runs = report
        .scenes
        .iter()
        .flat_map(|sc| sc.table_runs())
        .peekable();
    runs.peek().is_some() && runs.all(|r| r.judged_by_unconverged_reference)
}

/// A Table 1 entry: the median over trials of the mean ms per step with its range, bold
/// for a clear winner, `≈` when tied with the fastest, `†` with artifacts, `‡` when judged
/// against an unconverged reference (`mark_unconverged`: unless every entry is).
fn cell(ranking: &Ranking, run: &RunResult, mark_unconverged: bool) -> String {
    let ms = match &run.timing {
        Some(t) if t.mean_ms_per_step.values.len() > 1 => format!(
            "{:.1} ms [{:.1}-{:.1}]",
            t.mean_ms_per_step.median, t.mean_ms_per_step.min, t.mean_ms_per_step.max
        ),
        _ => format!("{:.1} ms", run.ms_per_step()),
    };
    let unconverged = if mark_unconverged && run.judged_by_unconverged_reference {
        " ‡"
    } else {
        ""
    };
    let is = |other: Option<&RunResult>| other.is_some_and(|b| std::ptr::eq(b, run));
    if is(ranking.winner) {
        format!("**{ms}**{unconverged}")
    } else if ranking.tied.iter().any(|t| std::ptr::eq(*t, run)) {
        format!("{ms} ≈{unconverged}")
    } else if run.artifact_free() {
        format!("{ms}{unconverged}")
    } else {
        format!("{ms} †{unconverged}")
    }
}

/// The paper's Table 1: solvers as rows, scenes as columns, mean ms per step (the median
/// over trials, with their range); the fastest artifact-free entry of each scene in bold
/// when its interval lies clear of the others', the entries tied with it marked `≈`.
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
    let rankings: Vec<Ranking> = report.scenes.iter().map(|sc| sc.ranking()).collect();
    let mark_unconverged = !every_entry_unconverged(report);
    for spec in &report.solvers {
        let _ = write!(s, "| {spec} |");
        for (scene, ranking) in report.scenes.iter().zip(&rankings) {
            let entry = match scene.table_runs().find(|r| &r.solver.spec == spec) {
                None => "-".to_string(),
                Some(r) if scene.machines().len() > 1 => {
                    let on = r
                        .timing
                        .as_ref()
                        .map_or(String::new(), |t| t.machines.join("; "));
                    format!("{} (on {on})", cell(ranking, r, mark_unconverged))
                }
                Some(r) => cell(ranking, r, mark_unconverged),
            };
            let _ = write!(s, " {entry} |");
        }
        let _ = writeln!(s);
    }
    s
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
    let spread = match &run.timing {
        Some(t) => {
            let m = &t.mean_ms_per_step;
            format!(
                "{:.1}-{:.1} ({:.1}-{:.1})",
                m.min, m.max, m.ci_low, m.ci_high
            )
        }
        None => "-".into(),
    };
    let cpu = run
        .timing
        .as_ref()
        .and_then(|t| t.cpu_ms_per_step.as_ref())
        .map_or("-".into(), |c| format!("{:.1}", c.median));
    let _ = writeln!(
        s,
        "| {scene} | {}{role} | {:e} | {:.1} | {spread} | {cpu} | {:.1} | {} | {:.2} | {:.2} | {} | {:.1} | {:.3}% | {:.3}% | {:.3}% | {deviation} | {artifacts} |",
        run.solver.spec,
        run.tau,
        run.ms_per_step(),
        f.median_ms_per_step,
        f.steps,
        f.ms_per_simulated_s / 1e3,
        f.outer_iterations_per_step,
        f.steps_at_max_iterations,
        f.inner_iterations_per_step,
        100.0 * f.density_error_mean,
        100.0 * f.density_error_p99_mean,
        100.0 * f.density_error_max,
    );
}

/// What the marks of Table 1 mean, and the artifact test.
fn legend(report: &CompareReport) -> String {
    let b = &report.bounds;
    format!(
        "\nEach entry: the median over {} of the mean ms per step, [smallest-largest]. \
         Bold: the fastest artifact-free solver of the scene, when the bootstrap 95% interval of \
         its median lies clear of every other artifact-free solver's; ≈: tied with the fastest \
         (the intervals overlap, so the data cannot tell them apart; with 3 trials the interval \
         is about the range; with one trial neither mark is given). †: not artifact-free (see below). {} A run is \
         artifact-free when no value is NaN, no particle leaves the container or enters an \
         obstacle, the mean density error of every step stays at or under {:.2}%, and (in a \
         scene with a reference run) the particles end on average at most {} d from where the \
         reference run puts them (docs/design.md §5; the largest single distance is in the \
         table below).",
        trials_text(report),
        match every_entry_unconverged(report) {
            true =>
                "Every entry's deviation verdict is against a reference that did not converge (see the caveats below), so no entry is marked for it.",
            false =>
                "‡: its deviation verdict is against a reference that did not converge (see the caveats below).",
        },
        100.0 * b.max_density_error,
        b.max_deviation_d
    )
}

/// How many trials each entry has: one count for every scene, or the count per scene.
fn trials_text(report: &CompareReport) -> String {
    let count = |scene: &SceneResult| scene.repeat.unwrap_or(report.repeat);
    if report.scenes.iter().all(|sc| count(sc) == report.repeat) {
        return format!("{} trials", report.repeat);
    }
    let per_scene: Vec<String> = report
        .scenes
        .iter()
        .map(|sc| format!("{} at {}", count(sc), sc.name))
        .collect();
    format!("trials ({})", per_scene.join(", "))
}

/// The caveats that hold for the whole table, once each, in one list under it: the steal
/// (its largest share per scene), the scenes timed on more than one machine, and the stop
/// rule with the reference's convergence (one item when every scene shares them).
fn caveats(s: &mut String, report: &CompareReport) {
    let _ = writeln!(s, "\n**Caveats.**\n");
    let stolen: Vec<(f64, String)> = report
        .scenes
        .iter()
        .filter_map(|scene| {
            let (run, share) = most_stolen(scene.table_runs().map(|r| (r, r.steal_max())))?;
            let at = format!("{} ({} at tau {:e})", scene.name, run.solver.spec, run.tau);
            Some((100.0 * share, at))
        })
        .collect();
    if let Some(((first, at), rest)) = stolen.split_first() {
        let others: String = rest
            .iter()
            .map(|(share, at)| format!(", {share:.1}% at {at}"))
            .collect();
        let _ = writeln!(
            s,
            "- Steal: the hypervisor stole up to {first:.1}% of the machine's CPU time during a \
             trial at {at}{others}; a trial timed under steal is slower by about its share \
             (each entry's largest share is `steal_max` in table.csv)."
        );
    }
    for scene in &report.scenes {
        let machines = scene.machines();
        if machines.len() > 1 {
            let _ = writeln!(
                s,
                "- {}: the runs were timed on {} machines ({}), so no winner or tie is marked: timings from different hosts or CPU models are not compared.",
                scene.name,
                machines.len(),
                machines.join("; ")
            );
        }
    }
    let lines: Vec<(String, String, Option<String>)> = report
        .scenes
        .iter()
        .map(|sc| {
            let (line, count) = reference_line(sc);
            (sc.name.clone(), line, count)
        })
        .collect();
    let shared = lines.len() > 1 && lines.iter().all(|l| l.1 == lines[0].1);
    if shared {
        let counts: Vec<String> = lines
            .iter()
            .filter_map(|(name, _, count)| count.as_ref().map(|c| format!("{c} at {name}")))
            .collect();
        let counts = match counts.is_empty() {
            true => String::new(),
            false => format!(" Steps at K_max of the reference: {}.", counts.join(", ")),
        };
        let _ = writeln!(s, "- Every scene: {}{counts}", lines[0].1);
    } else {
        for (name, line, count) in lines {
            let count = count.map_or(String::new(), |c| {
                format!(" Steps at K_max of the reference: {c}.")
            });
            let _ = writeln!(s, "- {name}: {line}{count}");
        }
    }
}

/// A scene's stop rule for the table and how well its reference converged, and (where it
/// did not) how many of its steps ended at `K_max`.
fn reference_line(scene: &SceneResult) -> (String, Option<String>) {
    let Some(r) = &scene.reference else {
        let k_max = scene.runs.first().map_or(0, |r| r.max_iterations);
        let line = format!(
            "stop rule tau = {:e} for the table (K_max {k_max}); no reference run (`--reference none`), so no deviation is measured: the artifacts are the physical ones.",
            scene.taus[0],
        );
        return (line, None);
    };
    let (convergence, count) = match &scene.reference_convergence {
        Some(c) if c.converged() => ("converged in every step".to_string(), None),
        Some(c) => (
            "NOT converged, so deviations are measured against a point of a stalled iteration"
                .to_string(),
            Some(format!("{} of {}", c.steps_at_max_iterations, c.steps)),
        ),
        None => (
            "its convergence was not recorded".to_string(),
            Some(format!(
                "{} of {}",
                r.figures.steps_at_max_iterations, r.figures.steps
            )),
        ),
    };
    let line = format!(
        "stop rule tau = {:e} for the table (K_max {}); reference run `{}` at tau = {:e}: {convergence}.",
        scene.taus[0], r.max_iterations, r.solver.spec, r.tau,
    );
    (line, count)
}

/// Per scene with more than one phase: a row per solver and window of simulated time.
fn phase_table(s: &mut String, report: &CompareReport) {
    for scene in &report.scenes {
        let runs: Vec<&RunResult> = scene.table_runs().filter(|r| r.phases.len() > 1).collect();
        if runs.is_empty() {
            continue;
        }
        let _ = writeln!(
            s,
            "\n## Phases: {} at tau = {:e}\n",
            scene.name, scene.taus[0]
        );
        let _ = writeln!(
            s,
            "| solver | simulated time (s) | steps | ms/step | outer it./step | steps at K_max | density error mean | escaped | wall contacts | max speed (m/s) |"
        );
        let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
        for run in runs {
            for p in &run.phases {
                let _ = writeln!(
                    s,
                    "| {} | {:.2}-{:.2} | {} | {:.1} | {:.2} | {} | {:.3}% | {} | {} | {:.2} |",
                    run.solver.spec,
                    p.start_s,
                    p.end_s,
                    p.steps,
                    p.mean_ms_per_step,
                    p.outer_iterations_per_step,
                    p.steps_at_max_iterations,
                    100.0 * p.density_error_mean,
                    p.max_escaped,
                    p.wall_contacts,
                    p.max_speed_m_s
                );
            }
        }
    }
}

/// Where the table's runs were timed: their machine, every machine when they ran on more
/// than one (each entry then names its own), or, without a record, the report's.
fn where_timed(report: &CompareReport) -> String {
    let machines = pf_schema::distinct(report.scenes.iter().flat_map(|sc| sc.machines()));
    match machines.as_slice() {
        [] => format!("the report written on \"{}\"", report.metadata.cpu),
        [one] => format!("timed on {one}"),
        many => format!(
            "timed on {} machines ({}), each entry naming its own, not compared across them",
            many.len(),
            many.join("; ")
        ),
    }
}

/// The whole `table.md`: Table 1, its footer, the detail table of every run, the phases.
pub fn table_markdown(report: &CompareReport) -> String {
    let m = &report.metadata;
    let mut s = String::new();
    let _ = writeln!(s, "# Solver comparison\n");
    let length = match report.duration_s {
        Some(t) => format!("{t} s of simulated time"),
        None => format!("{} steps", report.steps),
    };
    let _ = writeln!(
        s,
        "Mean wall time per time step (ms), {length}, the first {} steps left out, {} per entry{}; {} threads; {}; commit {}; {}.\n",
        report.warmup,
        trials_text(report),
        if report.repeat > 1 {
            ", interleaved"
        } else {
            ""
        },
        m.threads,
        where_timed(report),
        m.commit,
        m.date
    );
    s.push_str(&table1_markdown(report));
    s.push_str(&legend(report));
    s.push('\n');
    caveats(&mut s, report);
    let _ = writeln!(s, "\n## Every run\n");
    if report.duration_s.is_some() {
        let _ = writeln!(
            s,
            "Runs of a duration under a CFL step take different numbers of steps of different sizes: the wall time per simulated second compares them, the ms per step does not.\n"
        );
    }
    let _ = writeln!(
        s,
        "| scene | solver | tau | ms/step (median of trials) | range (95% interval) | CPU ms/step (median of trials) | median step (ms, first trial) | steps | wall s per simulated s (first trial) | outer it./step | steps at K_max | inner it./step | density error mean | p99 (mean over steps) | max | final deviation mean / max (d) | artifacts |"
    );
    let _ = writeln!(
        s,
        "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    );
    for scene in &report.scenes {
        if let Some(reference) = &scene.reference {
            details_row(&mut s, &scene.name, reference, " (reference)");
        }
        for run in &scene.runs {
            details_row(&mut s, &scene.name, run, "");
        }
    }
    phase_table(&mut s, report);
    s
}
