//! `pfbench perf` as a plan and a collector: the cost of the time step itself, in the
//! reference setting of a fixed number of outer passes per step (`run --passes`): ms per
//! step, the local+global share, the neighbour search, the cost of one extra pass, ns per
//! particle per pass, and peak memory, for each scene and thread count. Every case runs in a
//! process of its own, so its peak memory is its own; a failed case is recorded and the next
//! one runs.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_core::memory_budget::estimated_peak_bytes;
use pf_solvers::Registry;

use super::diff::{Keyed, Sides, match_rows, timing};
use super::options::OutputOptions;
use super::perf_limits::machine_limits;
use super::perf_roofline::roofline;
use super::stats::{machines, spread_of, steal_max};
use crate::error::{Result, bail};
use crate::execute::runner::Results;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::{Chart, perf_charts, perf_markdown, perf_rows, roofline_rows};
use pf_schema::CaseSummary;
use pf_schema::Metadata;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::path_safe;
use pf_schema::write_csv;
use pf_schema::{Case, Plan, SceneSource, Stop, Task};
use pf_schema::{DiffReport, DiffSide};
use pf_schema::{PerfFailure, PerfReport, PerfRow};
use pf_schema::{RunFigures, median};

/// The scenes `perf` measures by default, 5,000 to 298,000 fluid particles.
pub(crate) const PERF_SCENES: [&str; 5] = [
    "bench-scenes/dam_break_small.json",
    "bench-scenes/dam_break_30k.json",
    "bench-scenes/dam_break_88k.json",
    "bench-scenes/double_dam_break_128k.json",
    "bench-scenes/obstacle_298k.json",
];

/// Options of `pfbench perf`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PerfOptions {
    /// Scene files; default: the five bench scenes from 5k to 298k fluid particles.
    pub scenes: Vec<PathBuf>,
    /// Thread counts, comma-separated.
    pub threads: Vec<usize>,
    /// Outer local/global passes per step (the stop rule is bypassed).
    pub passes: usize,
    /// A second pass count, run too: ms per extra pass = the difference of the mean steps
    /// without their neighbour search (the same work in both runs) over the difference of
    /// the passes (0: not measured).
    pub extra_passes: usize,
    /// Steps per run (the first two are warm-up, left out of the figures).
    pub steps: usize,
    /// Trials of every case, interleaved (every case once, then again, ...): each figure
    /// of a row is the median over its trials.
    pub repeat: usize,
    /// Solver spec (the reference's: the exact diagonal solve of `selection`).
    pub solver: String,
    /// Output directory, --force, --resume, --quiet (its `threads` unused: the list above).
    pub output: OutputOptions,
}

fn case_id(scene: &Path, threads: usize, passes: usize, repeat: usize) -> String {
    let name = scene
        .file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().to_string());
    path_safe(&format!("{name}-{threads}t-{passes}p-r{repeat}"))
}

/// The pass counts run: `passes`, then `extra_passes` when measured.
fn pass_counts(args: &PerfOptions) -> Vec<usize> {
    std::iter::once(args.passes)
        .chain((args.extra_passes > 0).then_some(args.extra_passes))
        .collect()
}

fn plan(args: &PerfOptions, scenes: &[PathBuf]) -> Plan {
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
                        .with_task(Task::Perf)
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

/// `pfbench perf`: the cost of the time step at a fixed number of passes, per scene and
/// thread count, each case in a process of its own.
pub(crate) struct Perf;

/// The scenes of `args` (default: [`PERF_SCENES`]), each checked to exist.
fn scenes(args: &PerfOptions) -> Result<Vec<PathBuf>> {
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
    Ok(scenes)
}

impl Experiment for Perf {
    type Options = PerfOptions;
    type Report = PerfReport;

    fn name(&self) -> &'static str {
        "perf"
    }

    fn report_file(&self) -> &'static str {
        "perf.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("perf.md")
    }

    fn output<'a>(&self, options: &'a mut PerfOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &PerfOptions, _registry: &Registry) -> Result<String> {
        scenes(args)?;
        Ok("perf".to_string())
    }

    fn plan(&self, args: &PerfOptions, _context: &Context) -> Result<Planned> {
        Ok(plan(args, &scenes(args)?).into())
    }

    fn collect(
        &self,
        args: &PerfOptions,
        _context: &Context,
        results: &Results,
    ) -> Result<PerfReport> {
        Ok(collect(args, &scenes(args)?, results))
    }

    fn metadata<'a>(&self, report: &'a PerfReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &PerfReport) -> String {
        perf_markdown(report)
    }

    fn charts(&self, report: &PerfReport) -> Vec<Chart> {
        perf_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &PerfReport) -> Result<usize> {
        write_csv(&dir.join("perf.csv"), perf_rows(report))?;
        if report.rows.iter().any(|r| !r.roofline.is_empty()) {
            write_csv(&dir.join("roofline.csv"), roofline_rows(report))?;
            return Ok(2);
        }
        Ok(1)
    }

    fn diff(&self, old: &PerfReport, new: &PerfReport) -> Option<DiffReport> {
        let side = |r: &PerfReport| Sides {
            rows: r.rows.iter().map(|row| keyed(&r.solver, row)).collect(),
            metadata: r.metadata.clone(),
        };
        Some(match_rows("threads, passes", side(old), side(new)))
    }
}

/// A row of a perf report as a diff row's side (a fixed pass count: no density error).
fn keyed(solver: &str, row: &PerfRow) -> Keyed {
    let spread = row.mean_ms_per_step_spread.as_ref();
    let (ms_per_step, ms_low, ms_high, trials) = timing(spread, row.mean_ms_per_step);
    Keyed {
        scene: row.scene.clone(),
        solver: solver.to_string(),
        setting: format!("{} threads, {} passes", row.threads, row.passes),
        side: DiffSide {
            ms_per_step,
            ms_low,
            ms_high,
            trials,
            outer_iterations_per_step: row.passes as f64,
            steps_at_max_iterations: 0,
            density_error_mean: f64::NAN,
            artifacts: Vec::new(),
        },
    }
}

fn collect(args: &PerfOptions, scenes: &[PathBuf], results: &Results) -> PerfReport {
    let (mut rows, mut failures) = (Vec::new(), Vec::new());
    let limits = machine_limits(results.done.iter().map(|(_, s)| s));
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
                let peaks = limits.iter().find(|p| p.threads == threads);
                let mut row = row_of(base, extra.map(Vec::as_slice), threads, args);
                row.roofline = roofline(base, peaks);
                rows.push(row);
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
        machine_limits: limits,
        failures,
        metadata: Metadata::collect(args.threads.iter().copied().max().unwrap_or(1)),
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
    args: &PerfOptions,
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
        cpu_ms_per_step: Some(median_of(base, |f| f.mean_cpu_ms_per_step))
            .filter(|c| c.is_finite()),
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
        estimated_peak_mib: Some(
            estimated_peak_bytes(
                first.fluid_particles,
                first.boundary_particles,
                first.solver.as_ref().map_or(0, |s| s.bytes_per_particle),
            ) as f64
                / f64::from(1u32 << 20),
        ),
        speedup_vs_1_thread: None,
        mean_ms_per_step_spread: Some(spread_of(&means)),
        machines: timed_on,
        steal_max: stolen,
        roofline: Vec::new(),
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
