//! `pfbench perf`: the cost of the time step itself, in the reference setting of a fixed
//! number of outer passes per step (`run --passes`): ms per step, the local+global share,
//! the neighbour search, the cost of one extra pass, ns per particle per pass, and peak
//! memory, for each scene and thread count. Every case runs in a child `pfbench run`, so its
//! peak RSS is its own; a failed case is recorded and the next one runs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde::{Deserialize, Serialize};

use crate::meta::Metadata;
use crate::output::{create_result_dir, path_safe};
use crate::report::{RunFigures, write_csv, write_json};
use crate::run::at_least_one;
use crate::simulate::{RunStatus, interrupted};

/// The scenes `perf` measures by default, 5,000 to 298,000 fluid particles.
pub const PERF_SCENES: [&str; 5] = [
    "bench-scenes/dam_break_small.json",
    "bench-scenes/dam_break_30k.json",
    "bench-scenes/dam_break_88k.json",
    "bench-scenes/double_dam_break_128k.json",
    "bench-scenes/obstacle_298k.json",
];

/// Options of `pfbench perf`.
#[derive(Clone, Debug, clap::Args)]
pub struct PerfArgs {
    /// Scene files; default: the five bench scenes from 5k to 298k fluid particles.
    #[arg(long, num_args = 1..)]
    pub scenes: Vec<PathBuf>,
    /// Thread counts, comma-separated.
    #[arg(long, value_delimiter = ',', value_parser = at_least_one, default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Outer local/global passes per step (the stop rule is bypassed).
    #[arg(long, value_parser = at_least_one, default_value_t = 3)]
    pub passes: usize,
    /// A second pass count, run too: ms per extra pass = the difference of the mean steps
    /// without their neighbour search (the same work in both runs) over the difference of
    /// the passes (0: not measured).
    #[arg(long, default_value_t = 6)]
    pub extra_passes: usize,
    /// Steps per run (the first two are warm-up, left out of the figures).
    #[arg(long, value_parser = at_least_one, default_value_t = 100)]
    pub steps: usize,
    /// Solver spec (the reference's: the exact diagonal solve of `selection`).
    #[arg(long, default_value = "diagonal")]
    pub solver: String,
    /// Output directory.
    #[arg(long, default_value = "results/perf")]
    pub out: PathBuf,
    /// Write into a non-empty output directory.
    #[arg(long)]
    pub force: bool,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The part of a child run's `summary.json` that `perf` reads.
#[derive(Debug, Deserialize)]
struct ChildSummary {
    status: RunStatus,
    message: Option<String>,
    scene_name: String,
    fluid_particles: usize,
    boundary_particles: usize,
    figures: RunFigures,
    peak_rss_mib: Option<f64>,
}

/// One scene on one thread count: the figures of the `passes` run and, when measured, of the
/// `extra_passes` run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfRow {
    /// Scene name.
    pub scene: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Worker threads.
    pub threads: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// Mean wall time per step (ms).
    pub mean_ms_per_step: f64,
    /// Median wall time per step (ms).
    pub median_ms_per_step: f64,
    /// Local + global steps per step (ms; SPlisHSPlasH's `solvePDConstraints`).
    pub local_global_ms: f64,
    /// Neighbour search per step (ms).
    pub neighbour_ms: f64,
    /// The rest of the step (ms).
    pub other_ms: f64,
    /// Mean step with `extra_passes` passes (ms), if measured.
    pub extra_mean_ms_per_step: Option<f64>,
    /// The two runs' difference of mean step minus neighbour search, over the difference of
    /// their passes (ms).
    pub ms_per_extra_pass: Option<f64>,
    /// Local + global per pass and fluid particle (ns).
    pub ns_per_particle_per_pass: f64,
    /// Peak resident memory of the `passes` run (MiB).
    pub peak_rss_mib: Option<f64>,
    /// That peak per fluid particle (bytes).
    pub bytes_per_fluid_particle: Option<f64>,
    /// This row's mean step against the same scene's 1-thread row.
    pub speedup_vs_1_thread: Option<f64>,
}

/// A case that did not give figures.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfFailure {
    /// Scene file.
    pub scene: String,
    /// Worker threads.
    pub threads: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// What went wrong.
    pub error: String,
}

/// `perf.json`.
#[derive(Debug, Serialize, Deserialize)]
pub struct PerfReport {
    /// Solver spec.
    pub solver: String,
    /// Steps per run.
    pub steps: usize,
    /// Outer passes per step.
    pub passes: usize,
    /// The second pass count (0: not measured).
    pub extra_passes: usize,
    /// One row per scene and thread count.
    pub rows: Vec<PerfRow>,
    /// Cases without figures.
    pub failures: Vec<PerfFailure>,
    /// Where and how (threads: the largest count used).
    pub metadata: Metadata,
}

/// Runs `pfbench perf`.
pub fn perf(args: &PerfArgs) -> Result<()> {
    if args.extra_passes != 0 && args.extra_passes <= args.passes {
        bail!(
            "--extra-passes {} must be larger than --passes {} (or 0)",
            args.extra_passes,
            args.passes
        );
    }
    let scenes: Vec<PathBuf> = if args.scenes.is_empty() {
        PERF_SCENES.iter().map(PathBuf::from).collect()
    } else {
        args.scenes.clone()
    };
    for scene in &scenes {
        if !scene.is_file() {
            bail!("{}: no such scene file", scene.display());
        }
    }
    create_result_dir(&args.out, args.force)?;
    let exe = std::env::current_exe().context("cannot find the pfbench executable")?;
    let pass_counts: Vec<usize> = std::iter::once(args.passes)
        .chain((args.extra_passes > 0).then_some(args.extra_passes))
        .collect();
    let total = scenes.len() * args.threads.len() * pass_counts.len();
    let (mut rows, mut failures, mut done) = (Vec::new(), Vec::new(), 0);
    'cases: for scene in &scenes {
        for &threads in &args.threads {
            let mut runs = Vec::new();
            for &passes in &pass_counts {
                if interrupted() {
                    break 'cases;
                }
                done += 1;
                let dir = run_dir(&args.out, scene, threads, passes);
                match run_case(&exe, args, scene, threads, passes, &dir) {
                    Ok(summary) => {
                        if !args.quiet {
                            eprintln!(
                                "[{done}/{total}] {}, {threads} threads, {passes} passes: {:.2} ms/step (median {:.2}), neighbour search {:.2} ms, peak {:.1} MiB",
                                summary.scene_name,
                                summary.figures.mean_ms_per_step,
                                summary.figures.median_ms_per_step,
                                summary.figures.mean_neighbour_ms,
                                summary.peak_rss_mib.unwrap_or(f64::NAN)
                            );
                        }
                        runs.push(summary);
                    }
                    Err(e) => {
                        let error = format!("{e:#}");
                        eprintln!(
                            "[{done}/{total}] {}, {threads} threads, {passes} passes: {error}",
                            scene.display()
                        );
                        failures.push(PerfFailure {
                            scene: scene.display().to_string(),
                            threads,
                            passes,
                            error,
                        });
                    }
                }
            }
            if let Some(row) = row_of(&runs, threads, args) {
                rows.push(row);
            }
        }
    }
    set_speedups(&mut rows);
    let report = PerfReport {
        solver: args.solver.clone(),
        steps: args.steps,
        passes: args.passes,
        extra_passes: args.extra_passes,
        rows,
        failures,
        metadata: Metadata::collect(args.threads.iter().copied().max().unwrap_or(1)),
    };
    write_reports(&args.out, &report)?;
    print!("{}", markdown(&report));
    println!("wrote {}/perf.md, perf.csv, perf.json", args.out.display());
    Ok(())
}

/// The run directory of one case.
fn run_dir(out: &Path, scene: &Path, threads: usize, passes: usize) -> PathBuf {
    let name = scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().to_string());
    out.join("runs")
        .join(path_safe(&name))
        .join(format!("{threads}t_{passes}p"))
}

/// Runs one case in a child `pfbench run` and reads its summary.
fn run_case(
    exe: &Path,
    args: &PerfArgs,
    scene: &Path,
    threads: usize,
    passes: usize,
    dir: &Path,
) -> Result<ChildSummary> {
    let output = Command::new(exe)
        .arg("run")
        .arg(scene)
        .args(["--solver", &args.solver])
        .args(["--passes", &passes.to_string()])
        .args(["--steps", &args.steps.to_string()])
        .args(["--threads", &threads.to_string()])
        .arg("--out")
        .arg(dir)
        .args(["--force", "--quiet"])
        .output()
        .with_context(|| format!("cannot start {}", exe.display()))?;
    let summary_path = dir.join("summary.json");
    if !summary_path.is_file() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        bail!(
            "{}",
            stderr.trim().lines().last().unwrap_or("the run failed")
        );
    }
    let text = std::fs::read_to_string(&summary_path)
        .with_context(|| format!("{}: cannot read", summary_path.display()))?;
    let summary: ChildSummary = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a run summary", summary_path.display()))?;
    if summary.status != RunStatus::Completed {
        bail!(
            "{:?}: {}",
            summary.status,
            summary
                .message
                .as_deref()
                .unwrap_or("the run did not complete")
        );
    }
    Ok(summary)
}

/// The row of one scene and thread count from its runs (the `passes` run first).
fn row_of(runs: &[ChildSummary], threads: usize, args: &PerfArgs) -> Option<PerfRow> {
    let base = runs.first()?;
    let f = &base.figures;
    let extra = runs.get(1).map(|r| &r.figures);
    let without_search = |f: &RunFigures| f.mean_ms_per_step - f.mean_neighbour_ms;
    let local_global_ms = f.mean_local_ms + f.mean_global_ms;
    let n = base.fluid_particles.max(1) as f64;
    Some(PerfRow {
        scene: base.scene_name.clone(),
        fluid_particles: base.fluid_particles,
        boundary_particles: base.boundary_particles,
        threads,
        passes: args.passes,
        mean_ms_per_step: f.mean_ms_per_step,
        median_ms_per_step: f.median_ms_per_step,
        local_global_ms,
        neighbour_ms: f.mean_neighbour_ms,
        other_ms: f.mean_other_ms,
        extra_mean_ms_per_step: extra.map(|e| e.mean_ms_per_step),
        ms_per_extra_pass: extra.map(|e| {
            (without_search(e) - without_search(f)) / (args.extra_passes - args.passes) as f64
        }),
        ns_per_particle_per_pass: local_global_ms * 1e6 / (args.passes as f64 * n),
        peak_rss_mib: base.peak_rss_mib,
        bytes_per_fluid_particle: base.peak_rss_mib.map(|m| m * 1024.0 * 1024.0 / n),
        speedup_vs_1_thread: None,
    })
}

/// Fills each row's speed-up against the 1-thread row of its scene.
fn set_speedups(rows: &mut [PerfRow]) {
    let single: Vec<(String, f64)> = rows
        .iter()
        .filter(|r| r.threads == 1)
        .map(|r| (r.scene.clone(), r.mean_ms_per_step))
        .collect();
    for row in rows.iter_mut() {
        row.speedup_vs_1_thread = single
            .iter()
            .find(|(s, _)| *s == row.scene)
            .map(|(_, one)| one / row.mean_ms_per_step);
    }
}

/// perf.md, perf.csv and perf.json.
fn write_reports(out: &Path, report: &PerfReport) -> Result<()> {
    write_json(&out.join("perf.json"), report)?;
    let opt = |v: Option<f64>, digits: usize| fixed(v, digits, "");
    let header = [
        "scene",
        "fluid_particles",
        "boundary_particles",
        "threads",
        "passes",
        "mean_ms_per_step",
        "median_ms_per_step",
        "local_global_ms",
        "neighbour_ms",
        "other_ms",
        "extra_mean_ms_per_step",
        "ms_per_extra_pass",
        "ns_per_particle_per_pass",
        "peak_rss_mib",
        "bytes_per_fluid_particle",
        "speedup_vs_1_thread",
    ];
    let rows = report.rows.iter().map(|r| {
        vec![
            r.scene.clone(),
            r.fluid_particles.to_string(),
            r.boundary_particles.to_string(),
            r.threads.to_string(),
            r.passes.to_string(),
            format!("{:.3}", r.mean_ms_per_step),
            format!("{:.3}", r.median_ms_per_step),
            format!("{:.3}", r.local_global_ms),
            format!("{:.3}", r.neighbour_ms),
            format!("{:.3}", r.other_ms),
            opt(r.extra_mean_ms_per_step, 3),
            opt(r.ms_per_extra_pass, 3),
            format!("{:.1}", r.ns_per_particle_per_pass),
            opt(r.peak_rss_mib, 1),
            opt(r.bytes_per_fluid_particle, 0),
            opt(r.speedup_vs_1_thread, 3),
        ]
    });
    write_csv(&out.join("perf.csv"), &header, rows)?;
    crate::output::write_atomic(&out.join("perf.md"), markdown(report).as_bytes())
}

/// `v` with `digits` decimals, or `missing` for none.
fn fixed(v: Option<f64>, digits: usize, missing: &str) -> String {
    v.map_or(missing.to_string(), |v| format!("{v:.digits$}"))
}

/// The table as Markdown, with the setting and the machine.
fn markdown(report: &PerfReport) -> String {
    let m = &report.metadata;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# pfbench perf\n\nSolver `{}`, {} outer passes per step (stop rule bypassed), {} steps (2 warm-up steps left out); extra-pass cost from a second run with {} passes. Machine: {} ({} logical CPUs), commit {}, {}, {} build, {}.\n",
        report.solver,
        report.passes,
        report.steps,
        report.extra_passes,
        m.cpu,
        m.cpus,
        m.commit,
        m.rustc,
        m.profile,
        m.date
    );
    let _ = writeln!(
        s,
        "| scene | fluid | boundary | threads | ms/step (mean) | median | local+global | neighbour search | other | ms per extra pass | ns per particle per pass | peak RSS MiB | bytes per fluid particle | speed-up vs 1 thread |"
    );
    let _ = writeln!(
        s,
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    let opt = |v: Option<f64>, digits: usize| fixed(v, digits, "-");
    for r in &report.rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {} | {:.1} | {} | {} | {} |",
            r.scene,
            r.fluid_particles,
            r.boundary_particles,
            r.threads,
            r.mean_ms_per_step,
            r.median_ms_per_step,
            r.local_global_ms,
            r.neighbour_ms,
            r.other_ms,
            opt(r.ms_per_extra_pass, 2),
            r.ns_per_particle_per_pass,
            opt(r.peak_rss_mib, 1),
            opt(r.bytes_per_fluid_particle, 0),
            opt(r.speedup_vs_1_thread, 2)
        );
    }
    for f in &report.failures {
        let _ = writeln!(
            s,
            "\nFailed: {} with {} threads, {} passes: {}",
            f.scene, f.threads, f.passes, f.error
        );
    }
    s
}
