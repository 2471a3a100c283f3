//! `pfbench perf` as a plan and a collector: the cost of the time step itself, in the
//! reference setting of a fixed number of outer passes per step (`run --passes`): ms per
//! step, the local+global share, the neighbour search, the cost of one extra pass, ns per
//! particle per pass, and peak memory, for each scene and thread count. Every case runs in a
//! process of its own, so its peak memory is its own; a failed case is recorded and the next
//! one runs.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Result, bail};
use pf_solvers::Registry;

use super::options::{OutputArgs, at_least_one};
use super::setup::Setup;
use super::stats::{machines, spread_of, steal_max};
use crate::execute::runner::{Results, RunMode};
use crate::output::dir::path_safe;
use crate::render::publish;
use crate::schema::SCHEMA_VERSION;
use crate::schema::case::CaseSummary;
use crate::schema::figures::{RunFigures, median};
use crate::schema::perf::{PerfFailure, PerfReport, PerfRow};
use crate::schema::plan::{Case, Plan, SceneSource, Stop};
use crate::schema::status::RunStatus;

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
    /// Trials of every case, interleaved (every case once, then again, ...): each figure
    /// of a row is the median over its trials.
    #[arg(long, value_parser = at_least_one, default_value_t = 3)]
    pub repeat: usize,
    /// Solver spec (the reference's: the exact diagonal solve of `selection`).
    #[arg(long, default_value = "diagonal")]
    pub solver: String,
    /// Output directory; default: a new directory under results/runs/ (scripts/perf.sh
    /// writes the committed results/perf).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Write into a non-empty output directory (its earlier cases are removed).
    #[arg(long, conflicts_with = "resume")]
    pub force: bool,
    /// Go on with a perf run in a non-empty --out: its complete cases are kept.
    #[arg(long)]
    pub resume: bool,
    /// No progress lines.
    #[arg(long, short)]
    pub quiet: bool,
    /// The `pfbench` binary that runs each case in a process of its own (set by the
    /// binary; none: every case runs in this process and no peak memory is recorded).
    #[arg(skip)]
    pub exe: Option<PathBuf>,
    /// Run, only plan (`pfbench plan`) or only collect (`pfbench collect`); not an option.
    #[arg(skip)]
    pub mode: RunMode,
}

/// What `perf` did.
pub struct PerfOutcome {
    /// The report.
    pub report: PerfReport,
    /// The result directory.
    pub dir: PathBuf,
}

fn case_id(scene: &Path, threads: usize, passes: usize, repeat: usize) -> String {
    let name = scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().to_string());
    path_safe(&format!("{name}-{threads}t-{passes}p-r{repeat}"))
}

/// The pass counts run: `passes`, then `extra_passes` when measured.
fn pass_counts(args: &PerfArgs) -> Vec<usize> {
    std::iter::once(args.passes)
        .chain((args.extra_passes > 0).then_some(args.extra_passes))
        .collect()
}

fn plan(args: &PerfArgs, scenes: &[PathBuf]) -> Plan {
    let mut cases = Vec::new();
    for repeat in 0..args.repeat {
        for scene in scenes {
            for &threads in &args.threads {
                for passes in pass_counts(args) {
                    let label = format!(
                        "{}, {threads} threads, {passes} passes, trial {}",
                        scene.display(),
                        repeat + 1
                    );
                    let source = SceneSource::File(scene.clone());
                    let id = case_id(scene, threads, passes, repeat);
                    let case = Case::simulate(id, label, source, &args.solver, args.steps, threads)
                        .with_warmup(2)
                        .with_stop(Stop::Passes(passes))
                        .with_repeat(repeat)
                        .isolated();
                    cases.push(case);
                }
            }
        }
    }
    Plan::new("perf", cases)
}

/// Runs `pfbench perf`.
pub fn perf(args: &PerfArgs, registry: &Arc<Registry>) -> Result<PerfOutcome> {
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
    let output = OutputArgs {
        threads: None,
        out: args.out.clone(),
        force: args.force,
        resume: args.resume,
        quiet: args.quiet,
        mode: args.mode.clone(),
    };
    let mut setup = Setup::open(&output, "perf", "perf", registry, args.exe.clone())?;
    let results = setup.runner.run(&plan(args, &scenes))?;
    let report = collect(args, &scenes, &results);
    publish::perf(&setup.dir, &report)?;
    Ok(PerfOutcome {
        report,
        dir: setup.dir,
    })
}

fn collect(args: &PerfArgs, scenes: &[PathBuf], results: &Results) -> PerfReport {
    let (mut rows, mut failures) = (Vec::new(), Vec::new());
    for scene in scenes {
        for &threads in &args.threads {
            let mut runs: Vec<Vec<&CaseSummary>> = Vec::new();
            for passes in pass_counts(args) {
                let mut trials = Vec::new();
                for repeat in 0..args.repeat {
                    let Some(s) = results.get(&case_id(scene, threads, passes, repeat)) else {
                        continue;
                    };
                    match s.status {
                        RunStatus::Completed => trials.push(s),
                        status => failures.push(PerfFailure {
                            scene: scene.display().to_string(),
                            threads,
                            passes,
                            error: format!(
                                "trial {}: {}: {}",
                                repeat + 1,
                                status.name(),
                                s.message.as_deref().unwrap_or("the run did not complete")
                            ),
                        }),
                    }
                }
                runs.push(trials);
            }
            if let Some(base) = runs.first().filter(|t| !t.is_empty()) {
                let extra = runs.get(1).filter(|t| !t.is_empty());
                rows.push(row_of(base, extra.map(Vec::as_slice), threads, args));
            }
        }
    }
    set_speedups(&mut rows);
    PerfReport {
        schema_version: SCHEMA_VERSION,
        solver: args.solver.clone(),
        steps: args.steps,
        passes: args.passes,
        extra_passes: args.extra_passes,
        repeat: args.repeat,
        rows,
        failures,
        metadata: crate::schema::metadata::Metadata::collect(
            args.threads.iter().copied().max().unwrap_or(1),
        ),
    }
}

/// The median over `trials` of a figure.
fn median_of(trials: &[&CaseSummary], f: impl Fn(&RunFigures) -> f64) -> f64 {
    median(trials.iter().map(|t| f(&t.figures)).collect())
}

/// The row of one scene and thread count from the trials of its `passes` run and, when
/// measured, of its `extra_passes` run: every figure the median over the trials.
fn row_of(
    base: &[&CaseSummary],
    extra: Option<&[&CaseSummary]>,
    threads: usize,
    args: &PerfArgs,
) -> PerfRow {
    let first = base[0];
    let without_search = |t: &[&CaseSummary]| {
        median_of(t, |f| f.mean_ms_per_step) - median_of(t, |f| f.mean_neighbour_ms)
    };
    let local_global_ms = median_of(base, |f| f.mean_local_ms + f.mean_global_ms);
    let n = first.fluid_particles.max(1) as f64;
    let peak = base.iter().filter_map(|t| t.peak_rss_mib).reduce(f64::max);
    let means: Vec<f64> = base.iter().map(|t| t.figures.mean_ms_per_step).collect();
    let trials = || base.iter().chain(extra.into_iter().flatten()).copied();
    let timed_on = machines(trials());
    let stolen = steal_max(trials());
    let extra = extra.filter(|_| timed_on.len() <= 1);
    PerfRow {
        scene: first.scene_name.clone(),
        fluid_particles: first.fluid_particles,
        boundary_particles: first.boundary_particles,
        threads,
        passes: args.passes,
        mean_ms_per_step: median_of(base, |f| f.mean_ms_per_step),
        median_ms_per_step: median_of(base, |f| f.median_ms_per_step),
        local_global_ms,
        neighbour_ms: median_of(base, |f| f.mean_neighbour_ms),
        other_ms: median_of(base, |f| f.mean_other_ms),
        extra_mean_ms_per_step: extra.map(|e| median_of(e, |f| f.mean_ms_per_step)),
        ms_per_extra_pass: extra.map(|e| {
            (without_search(e) - without_search(base)) / (args.extra_passes - args.passes) as f64
        }),
        ns_per_particle_per_pass: local_global_ms * 1e6 / (args.passes as f64 * n),
        peak_rss_mib: peak,
        bytes_per_fluid_particle: peak.map(|m| m * 1024.0 * 1024.0 / n),
        speedup_vs_1_thread: None,
        mean_ms_per_step_spread: Some(spread_of(&means)),
        machines: timed_on,
        steal_max: stolen,
    }
}

/// Fills each row's speed-up against the 1-thread row of its scene, when both were timed on
/// the same one machine.
fn set_speedups(rows: &mut [PerfRow]) {
    let single: Vec<(String, f64, Vec<String>)> = rows
        .iter()
        .filter(|r| r.threads == 1)
        .map(|r| (r.scene.clone(), r.mean_ms_per_step, r.machines.clone()))
        .collect();
    for row in rows.iter_mut() {
        row.speedup_vs_1_thread = single
            .iter()
            .find(|(s, _, m)| *s == row.scene && *m == row.machines && m.len() <= 1)
            .map(|(_, one, _)| one / row.mean_ms_per_step);
    }
}
