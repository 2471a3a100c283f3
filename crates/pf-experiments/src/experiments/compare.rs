//! `pfbench compare` as a plan and a collector: every (scene, solver, tau) from the same
//! start state under the same stop rule, a tightly converged reference run per scene; the
//! collector applies the artifact test of docs/design.md §5 and builds the report that
//! `render` turns into the paper's Table 1, CSV/JSON and plots.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_core::Vec3;
use pf_scenes::Scene;
use pf_scenes::format::{FormulationSpec, RelaxationSpec, StopMeasureSpec, TimeStepSpec};
use pf_solvers::Registry;

use super::blow_up::{BLOW_UP_FACTOR, characteristic_speed, first_blow_up};
use super::defaults::reference_solver;
use super::diff::{Keyed, Sides, match_rows};
use super::options::{BoundOptions, OutputOptions, Repeats, Taus, split_specs};
use super::phases::phases;
use super::stats::{machines, timing_of};
use crate::error::{ExperimentError, Result, bail};
use crate::execute::case::FINAL_POSITIONS;
use crate::execute::runner::{Results, case_dir};
use crate::execute::scene;
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::Chart;
use pf_report::{compare_charts, table_markdown, table_rows, table1_markdown};
use pf_schema::CaseSummary;
use pf_schema::Metadata;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::StepRow;
use pf_schema::path_safe;
use pf_schema::read_positions;
use pf_schema::read_steps;
use pf_schema::write_csv;
use pf_schema::{
    BlowUp, Bounds, CompareReport, ReferenceConvergence, RunResult, SceneResult, StepSeries,
};
use pf_schema::{Case, Plan, SceneOverrides, SceneSource, Stop, Task};
use pf_schema::{DiffReport, DiffSide};

/// Options of `pfbench compare`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CompareOptions {
    /// Scene files (JSON); without any, the built-in small dam break.
    pub scenes: Vec<PathBuf>,
    /// Solver specs, comma-separated (a `key=value` after a comma continues the spec before it).
    pub solvers: String,
    /// Time steps per run.
    pub steps: usize,
    /// Simulated time per run instead of a step count (s): a whole run.
    pub duration: Option<f64>,
    /// Trials per (scene, solver, tau), interleaved (ABCABC): the table gives their median
    /// and spread. One count for every scene, or one per scene in order (`3,3,1,1`).
    pub repeat: Repeats,
    /// Override every scene's time-step control: `cfl` or `fixed:H` (s).
    pub time_step: Option<TimeStepSpec>,
    /// Override every scene's local-projection relaxation (`none` or `neighbor_count`).
    pub relaxation: Option<RelaxationSpec>,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    pub stop_on: Option<StopMeasureSpec>,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    pub bounds: BoundOptions,
    /// Width of the windows of simulated time the phase table cuts each run into (s).
    pub phase_window: f64,
    /// Steps left out of the timing figures.
    pub warmup: usize,
    /// Stop tolerances tau (comma-separated); the table uses the first. Default: the scene's
    /// tau, then 3 and 10 times it (the default relaxation stalls near 5e-4 d, so nothing
    /// below the scene's tau by default).
    pub tau: Option<Taus>,
    /// The reference solver (run at the smallest tau / 100); default: `diagonal` for
    /// selection, `ldlt` for centered; `none`: no reference run, so no deviation is measured
    /// (for whole runs, where every trajectory separates from every other).
    pub reference: Option<String>,
    /// Override every scene's formulation (`selection` or `centered`).
    pub formulation: Option<FormulationSpec>,
    /// Artifact bound: the largest mean density error of any step (fraction of rho0).
    pub max_density_error: f64,
    /// Artifact bound: the mean final distance of the particles from the reference run's (d).
    pub max_deviation: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// A scene of the comparison, loaded.
struct ComparedScene {
    source: SceneSource,
    scene: Scene,
    file: Option<String>,
    taus: Vec<f64>,
    /// The reference solver; none with `--reference none`.
    reference: Option<String>,
    steps: usize,
    repeat: usize,
}

fn load_scenes(args: &CompareOptions) -> Result<Vec<ComparedScene>> {
    let sources: Vec<SceneSource> = match args.scenes.is_empty() {
        true => vec![SceneSource::Builtin],
        false => args.scenes.iter().cloned().map(SceneSource::File).collect(),
    };
    let count = sources.len();
    sources
        .into_iter()
        .enumerate()
        .map(|(index, source)| {
            let (mut scene, file) = scene::load(&source)?;
            overrides(args).apply(&mut scene);
            let taus = match &args.tau {
                Some(Taus(t)) => t.clone(),
                None => vec![scene.stop.tau, 3.0 * scene.stop.tau, 10.0 * scene.stop.tau],
            };
            let steps = match args.duration {
                Some(t) => steps_for(t, &scene.time_step)?,
                None => args.steps,
            };
            let reference = match args.reference.as_deref() {
                Some(NO_REFERENCE) => None,
                Some(spec) => Some(spec.to_string()),
                None => Some(reference_solver(scene.formulation).to_string()),
            };
            let repeat = args
                .repeat
                .for_scene(index, count)
                .map_err(|e| ExperimentError::Invalid(format!("--repeat: {e}")))?;
            Ok(ComparedScene {
                source,
                scene,
                file,
                taus,
                reference,
                steps,
                repeat,
            })
        })
        .collect()
}

/// What every case changes in its scene.
fn overrides(args: &CompareOptions) -> SceneOverrides {
    SceneOverrides {
        formulation: args.formulation,
        time_step: args.time_step,
        relaxation: args.relaxation,
        stop_measure: args.stop_on,
        max_correction: args.bounds.max_correction,
        max_speed_gain: args.bounds.max_speed_gain,
        ..SceneOverrides::default()
    }
}

/// The most steps a run of `duration` seconds can take under `time_step` (the case stops
/// at the duration itself).
pub(crate) fn steps_for(duration: f64, time_step: &TimeStepSpec) -> Result<usize> {
    let r = time_step.resolved();
    let Some(h) = r.fixed.or(r.min) else {
        bail!("--duration: the time step has neither a fixed size nor a minimum");
    };
    let steps = (duration / h).ceil() + 1.0;
    if !steps.is_finite() || steps >= 1e7 {
        bail!("--duration {duration} s takes more than 10 million steps of {h} s");
    }
    Ok(steps as usize)
}

/// The `--reference` value that runs no reference.
const NO_REFERENCE: &str = "none";

/// The reference's tolerance: a hundredth of the smallest tau run.
fn reference_tau(taus: &[f64]) -> f64 {
    taus.iter().copied().fold(f64::INFINITY, f64::min) / 100.0
}

fn reference_id(scene: &Scene) -> String {
    path_safe(&format!("{}-reference", scene.name))
}

fn run_id(scene: &Scene, spec: &str, tau: f64, repeat: usize) -> String {
    path_safe(&format!("{}-{spec}-tau{tau:e}-r{repeat}", scene.name))
}

/// The plan: per scene the reference, then the trials, interleaved: every tau x solver of
/// the first trial, then of the second, and so on (ABCABC), so that drift of the machine
/// spreads over every solver.
fn plan(
    args: &CompareOptions,
    scenes: &[ComparedScene],
    solvers: &[String],
    threads: usize,
) -> Plan {
    let mut cases = Vec::new();
    for s in scenes {
        let case = |id: String, label: String, spec: &str, tau: f64| {
            Case::simulate(id, label, s.source.clone(), spec, s.steps, threads)
                .with_overrides(overrides(args))
                .until(args.duration)
                .with_warmup(args.warmup)
                .with_stop(Stop::Tau(tau))
                .with_task(Task::Simulate {
                    keep_positions: true,
                    gauges: Vec::new(),
                })
        };
        let name = &s.scene.name;
        if let Some(reference) = &s.reference {
            cases.push(case(
                reference_id(&s.scene),
                format!("{name} reference {reference}"),
                reference,
                reference_tau(&s.taus),
            ));
        }
        for repeat in 0..s.repeat {
            for &tau in &s.taus {
                for spec in solvers {
                    let label = format!("{name} {spec} tau={tau:e} trial {}", repeat + 1);
                    let id = run_id(&s.scene, spec, tau, repeat);
                    cases.push(case(id, label, spec, tau).with_repeat(repeat));
                }
            }
        }
    }
    Plan::new("compare", cases)
}

/// `pfbench compare`: every solver of a list on every scene from the same start state under
/// the same stop rule, judged against a reference run (the paper's Table 1).
pub(crate) struct Compare;

/// The solver specs of `--solvers`, checked in `registry`, with the reference's.
fn solvers(args: &CompareOptions, registry: &Registry) -> Result<Vec<String>> {
    let solvers = split_specs(&args.solvers);
    if solvers.is_empty() {
        bail!("--solvers: no solver given");
    }
    check_specs(registry, "--solvers", &solvers)?;
    let reference = args.reference.iter().filter(|r| *r != NO_REFERENCE);
    check_specs(registry, "--reference", reference)?;
    Ok(solvers)
}

/// The machines a run's trials were timed on, from their summaries in `dir` (the trials of
/// the run whose first trial's steps are `steps_csv`, `cases/<id>-r0/steps.csv`).
fn trial_machines(dir: &Path, steps_csv: &str) -> Vec<String> {
    let Some(first) = steps_csv
        .strip_prefix("cases/")
        .and_then(|p| p.strip_suffix("/steps.csv"))
    else {
        return Vec::new();
    };
    let stem = first.trim_end_matches(|c: char| c.is_ascii_digit());
    let Ok(entries) = std::fs::read_dir(dir.join("cases")) else {
        return Vec::new();
    };
    let summaries: Vec<CaseSummary> = entries
        .flatten()
        .filter(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.strip_prefix(stem)
                .is_some_and(|k| !k.is_empty() && k.chars().all(|c| c.is_ascii_digit()))
        })
        .filter_map(|e| pf_schema::read(&e.path().join("summary.json")).ok())
        .collect();
    machines(summaries.iter())
}

impl Experiment for Compare {
    type Options = CompareOptions;
    type Report = CompareReport;

    /// Reports written before runs recorded their machines get them from their cases, so
    /// that a scene timed on several machines says so and declares no winner.
    fn upgraded(&self, mut report: CompareReport, dir: &Path) -> CompareReport {
        for scene in &mut report.scenes {
            for run in scene.runs.iter_mut() {
                if let Some(timing) = run.timing.as_mut().filter(|t| t.machines.is_empty()) {
                    timing.machines = trial_machines(dir, &run.steps_csv);
                }
            }
        }
        report
    }

    fn name(&self) -> &'static str {
        "compare"
    }

    fn report_file(&self) -> &'static str {
        "table.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("table.md")
    }

    fn output<'a>(&self, options: &'a mut CompareOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &CompareOptions, registry: &Registry) -> Result<String> {
        solvers(args, registry)?;
        let scenes = load_scenes(args)?;
        Ok(scenes
            .first()
            .map_or(String::new(), |s| s.scene.name.clone()))
    }

    fn plan(&self, args: &CompareOptions, context: &Context) -> Result<Planned> {
        let solvers = solvers(args, &context.registry)?;
        let scenes = load_scenes(args)?;
        Ok(plan(args, &scenes, &solvers, context.threads).into())
    }

    fn collect(
        &self,
        args: &CompareOptions,
        context: &Context,
        results: &Results,
    ) -> Result<CompareReport> {
        let solvers = solvers(args, &context.registry)?;
        let scenes = load_scenes(args)?;
        let bounds = Bounds {
            max_density_error: args.max_density_error,
            max_deviation_d: args.max_deviation,
        };
        let mut report = CompareReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            steps: args.steps,
            warmup: args.warmup,
            solvers: solvers.clone(),
            bounds,
            repeat: args.repeat.most(),
            duration_s: args.duration,
            phase_window_s: Some(args.phase_window),
            overrides: overrides(args),
            scenes: Vec::new(),
        };
        for s in &scenes {
            if let Some(r) = collect_scene(&context.dir, s, args, &solvers, results, &bounds)? {
                report.scenes.push(r);
            }
        }
        Ok(report)
    }

    fn metadata<'a>(&self, report: &'a CompareReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &CompareReport) -> String {
        table_markdown(report)
    }

    fn printed(&self, report: &CompareReport) -> String {
        table1_markdown(report)
    }

    fn charts(&self, report: &CompareReport) -> Vec<Chart> {
        compare_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &CompareReport) -> Result<usize> {
        write_csv(&dir.join("table.csv"), table_rows(report))?;
        Ok(1)
    }

    fn diff(&self, old: &CompareReport, new: &CompareReport) -> Option<DiffReport> {
        let sides = |r: &CompareReport| -> Vec<Keyed> {
            r.scenes
                .iter()
                .flat_map(|s| s.runs.iter().map(|run| keyed(&s.name, run)))
                .collect()
        };
        let side = |r| Sides {
            rows: sides(r),
            metadata: r.metadata.clone(),
        };
        Some(match_rows("tau", side(old), side(new)))
    }
}

/// A run of a compare report as a diff row's side.
fn keyed(scene: &str, run: &RunResult) -> Keyed {
    let (ms_low, ms_high) = run.ms_interval();
    Keyed {
        scene: scene.to_string(),
        solver: run.solver.spec.clone(),
        setting: format!("{:e}", run.tau),
        side: DiffSide {
            ms_per_step: run.ms_per_step(),
            ms_low,
            ms_high,
            trials: run.trials(),
            outer_iterations_per_step: run.figures.outer_iterations_per_step,
            steps_at_max_iterations: run.figures.steps_at_max_iterations,
            density_error_mean: run.figures.density_error_mean,
            artifacts: run.artifacts.clone(),
        },
    }
}

/// A finished run and its final positions by id (none if it ended early).
struct Judged {
    result: RunResult,
    positions: Option<Vec<Vec3>>,
}

/// The reference run of a scene, read, with how well it converged.
struct Reference<'a> {
    run: Judged,
    summary: &'a CaseSummary,
    convergence: ReferenceConvergence,
}

/// The runs of one scene, judged; none when its reference (if it has one) did not run, or
/// no case of it did.
fn collect_scene(
    dir: &Path,
    s: &ComparedScene,
    args: &CompareOptions,
    solvers: &[String],
    results: &Results,
    bounds: &Bounds,
) -> Result<Option<SceneResult>> {
    let limit = BLOW_UP_FACTOR * characteristic_speed(&s.scene);
    let read =
        |id: &str, summary: &CaseSummary| read_run(dir, id, summary, args.phase_window, limit);
    let reference = match &s.reference {
        Some(_) => {
            let id = reference_id(&s.scene);
            let Some(summary) = results.get(&id) else {
                return Ok(None);
            };
            let (run, rows) = read(&id, summary)?;
            let convergence = reference_convergence(summary.tau, &rows);
            Some(Reference {
                run,
                summary,
                convergence,
            })
        }
        None => None,
    };
    let against = reference.as_ref().map(|r| Against {
        positions: r.run.positions.as_deref(),
        convergence: &r.convergence,
    });
    let mut any = reference.as_ref().map(|r| r.summary);
    let mut runs = Vec::new();
    for &tau in &s.taus {
        for spec in solvers {
            let trials: Vec<(String, &CaseSummary)> = (0..s.repeat)
                .map(|k| run_id(&s.scene, spec, tau, k))
                .filter_map(|id| results.get(&id).map(|summary| (id, summary)))
                .collect();
            let Some((id, first)) = trials.first() else {
                continue;
            };
            any.get_or_insert(first);
            let (run, _) = read(id, first)?;
            let mut result = judge(run, against.as_ref(), first, bounds);
            let summaries: Vec<&CaseSummary> = trials.iter().map(|(_, t)| *t).collect();
            result.timing = Some(timing_of(&summaries));
            runs.push(result);
        }
    }
    let Some(summary) = any else {
        return Ok(None);
    };
    let reference_convergence = reference.as_ref().map(|r| r.convergence.clone());
    Ok(Some(SceneResult {
        name: s.scene.name.clone(),
        file: s.file.clone(),
        fluid_particles: summary.fluid_particles,
        boundary_particles: summary.boundary_particles,
        taus: s.taus.clone(),
        reference: reference.map(|r| judge(r.run, None, r.summary, bounds)),
        runs,
        scene: summary.scene.clone(),
        reference_convergence,
        repeat: Some(s.repeat),
    }))
}

/// How the reference's steps ended: a reference is only a reference if every step met its
/// tau.
fn reference_convergence(tau: f64, rows: &[StepRow]) -> ReferenceConvergence {
    let increments: Vec<f64> = rows.iter().map(|r| r.stop_residual_d).collect();
    ReferenceConvergence {
        tau,
        steps: rows.len(),
        steps_at_max_iterations: rows
            .iter()
            .filter(|r| r.status == pf_schema::StepOutcome::MaxIterations)
            .count(),
        last_increment_median_d: pf_schema::median(increments.clone()),
        last_increment_max_d: increments.iter().copied().fold(0.0, f64::max),
    }
}

/// A case's result as a comparison run (not yet judged), with its per-step series, phases
/// and first step faster than `blow_up_speed` (m/s), and its steps.
fn read_run(
    dir: &Path,
    id: &str,
    summary: &CaseSummary,
    phase_window: f64,
    blow_up_speed: f64,
) -> Result<(Judged, Vec<StepRow>)> {
    let case = case_dir(dir, id);
    let rows = read_steps(&case.join("steps.csv")).unwrap_or_default();
    let positions = case.join(FINAL_POSITIONS);
    let complete = summary.status == RunStatus::Completed && positions.is_file();
    let judged = Judged {
        positions: if complete {
            Some(read_positions(&positions)?)
        } else {
            None
        },
        result: RunResult {
            solver: summary
                .solver
                .clone()
                .unwrap_or_else(|| unresolved(summary)),
            tau: summary.tau,
            max_iterations: summary.max_iterations,
            status: summary.status,
            message: summary.message.clone(),
            figures: summary.figures.clone(),
            final_deviation_d: None,
            final_deviation_max_d: None,
            artifacts: Vec::new(),
            steps_csv: format!("cases/{id}/steps.csv"),
            series: StepSeries {
                time_s: rows.iter().map(|r| r.time_s).collect(),
                total_ms: rows.iter().map(|r| r.total_ms).collect(),
                outer_iterations: rows.iter().map(|r| r.outer_iterations).collect(),
            },
            timing: None,
            phases: phases(&rows, phase_window),
            judged_by_unconverged_reference: false,
            blow_up: first_blow_up(&rows, blow_up_speed).map(|(step, speed_m_s)| BlowUp {
                step,
                speed_m_s,
                limit_m_s: blow_up_speed,
            }),
        },
    };
    Ok((judged, rows))
}

/// The reference a run is judged against.
struct Against<'a> {
    positions: Option<&'a [Vec3]>,
    convergence: &'a ReferenceConvergence,
}

/// The solver of a case that failed before its spec was resolved: the spec alone.
fn unresolved(summary: &CaseSummary) -> pf_schema::SolverInfo {
    let spec = summary
        .case
        .as_ref()
        .map_or(String::new(), |c| c.solver.clone());
    pf_schema::SolverInfo {
        backend: spec.clone(),
        spec,
        backend_params: Default::default(),
        accelerator: None,
        accelerator_params: Default::default(),
        bytes_per_particle: 0,
    }
}

/// Fills in the final deviation from `reference` (the reference itself: none) and the
/// artifacts of docs/design.md §5; a deviation verdict against an unconverged reference
/// says so.
fn judge(
    run: Judged,
    reference: Option<&Against>,
    summary: &CaseSummary,
    bounds: &Bounds,
) -> RunResult {
    let mut r = run.result;
    let d = summary.spacing_m;
    if let (Some(x), Some(x_ref)) = (&run.positions, reference.and_then(|a| a.positions)) {
        let distance = |(a, b): (&Vec3, &Vec3)| (a - b).norm() / d;
        let n = x.len().max(1) as f64;
        r.final_deviation_d = Some(x.iter().zip(x_ref).map(distance).sum::<f64>() / n);
        r.final_deviation_max_d = Some(x.iter().zip(x_ref).map(distance).fold(0.0, f64::max));
    }
    let mut artifacts = physical_artifacts(&r, bounds);
    if let Some(against) = reference {
        let c = against.convergence;
        let unconverged = match c.converged() {
            true => String::new(),
            false => format!(
                " (against an unconverged reference: {} of {} steps at K_max)",
                c.steps_at_max_iterations, c.steps
            ),
        };
        r.judged_by_unconverged_reference = !c.converged();
        match r.final_deviation_d {
            Some(dev) if dev > bounds.max_deviation_d => artifacts.push(format!(
                "mean final deviation {dev:.3} d > {:.3} d{unconverged}",
                bounds.max_deviation_d
            )),
            Some(_) => {}
            None => artifacts.push("no final state to compare with the reference".into()),
        }
    }
    r.artifacts = artifacts;
    r
}

/// The artifacts that need no reference: an early end, escaped particles, density error.
fn physical_artifacts(r: &RunResult, bounds: &Bounds) -> Vec<String> {
    let f = &r.figures;
    let mut artifacts = Vec::new();
    // A NaN or a blow-up ends the run (status diverged), its message naming the step.
    if r.status != RunStatus::Completed {
        artifacts.push(r.message.clone().unwrap_or_else(|| "ended early".into()));
    }
    if let Some(b) = r.blow_up {
        artifacts.push(format!(
            "blow-up: speed {:.1} m/s > {:.1} m/s ({BLOW_UP_FACTOR} x the scene's characteristic \
             speed) from step {}",
            b.speed_m_s, b.limit_m_s, b.step
        ));
    }
    if let Some(step) = f.first_escape_step {
        artifacts.push(format!(
            "{} particles escaped (first in step {step})",
            f.max_escaped
        ));
    }
    if f.worst_mean_density_error > bounds.max_density_error {
        artifacts.push(format!(
            "mean density error {:.2}% > {:.2}%",
            100.0 * f.worst_mean_density_error,
            100.0 * bounds.max_density_error
        ));
    }
    artifacts
}
