//! One case run alone from its description (docs/design.md §7): its scene built afresh,
//! its solver from the registry, its steps written to `steps.csv` as they come, then the
//! task's last part; returns the case's summary (the caller writes it).

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::time::Instant;

use pf_core::{Solver, Stepper, StopRule, Vec3};
use pf_scenes::{World, start_fluid};

use super::bank_log::BankLog;
use super::gauge_log::GaugeLog;
use super::machine_peaks;
use super::measured::{Measure, Meter, certified_fixed_point, certify, precision};
use super::observed_step::observed_step;
use super::observer::Observer;
use super::perf_counts::phase_counts;
use super::progress::RunProgress;
use super::scene;
use super::simulate::{Ends, Outcome, simulate};
use super::solver::build_solver;
use crate::error::{Context as _, Result, bail};
use pf_schema::RunFigures;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::StepRow;
use pf_schema::StepsCsv;
use pf_schema::{Case, SceneSource, Stop, Task};
use pf_schema::{CaseSummary, FluidStart, IteratePoint, SolverInfo, TaskOutput};
use pf_schema::{MachineState, Metadata, peak_rss_mib};
use pf_schema::{read_positions, read_state, write_positions};

/// The file that marks a case complete.
pub(crate) const SUMMARY: &str = "summary.json";

/// The file of a `Simulate` case's final positions, by particle id.
pub(crate) const FINAL_POSITIONS: &str = "final_positions.bin";
/// The file of a `FixedPoint` case's fixed point (displacements, in the stepper's order).
pub(crate) const FIXED_POINT: &str = "fixed_point.bin";

/// Where and how a case runs.
pub(crate) struct Env<'a> {
    /// The registry its solver spec resolves in.
    pub registry: &'a pf_solvers::Registry,
    /// The directory it writes into.
    pub dir: &'a Path,
    /// The result directories of the cases it needs, in the order of `case.needs`.
    pub needs: &'a [PathBuf],
    /// Its thread pool.
    pub pool: &'a rayon::ThreadPool,
    /// No progress bar.
    pub quiet: bool,
    /// A plain line every tenth of the run when stderr is not a terminal.
    pub plain_progress: bool,
    /// Whether the case has this process to itself (its peak memory is then its own).
    pub own_process: bool,
}

/// The start state of a case, built.
struct Start {
    stepper: Stepper,
    scene_json: serde_json::Value,
    scene_name: String,
    scene_file: Option<String>,
    build_s: f64,
    stop: StopRule,
    /// The fluid at the start, for a case from a scene.
    fluid_start: Option<FluidStart>,
}

fn stop_rule(stop: Stop, scene: StopRule) -> StopRule {
    match stop {
        Stop::Scene => scene,
        Stop::Tau(tau) => StopRule { tau, ..scene },
        Stop::Rule {
            tau,
            max_iterations,
        } => StopRule {
            tau,
            max_iterations,
            ..scene
        },
        Stop::Passes(n) => StopRule::fixed_passes(n),
    }
}

/// The start state of `case` for a solver that keeps `solver_bytes` per fluid particle.
fn start(case: &Case, env: &Env, solver_bytes: u64) -> Result<Start> {
    let (mut scene, scene_file) = scene::load(&case.scene)?;
    case.overrides.apply(&mut scene);
    pf_scenes::validate::validate(&scene).map_err(|e| e.in_scene(&scene.origin))?;
    let built = Instant::now();
    let mut stepper = match &case.scene {
        SceneSource::State(path) => {
            let (saved, _) = read_state(path)?;
            env.pool
                .install(|| pf_scenes::world::resume(&scene, saved.state, solver_bytes))?
        }
        _ => {
            let world = World::build_for(&scene, solver_bytes)?;
            env.pool.install(|| world.into_stepper())?
        }
    };
    let build_s = built.elapsed().as_secs_f64();
    let stop = stop_rule(case.stop, stepper.scheme().stop);
    stepper.set_stop(stop)?;
    // A search refused here fails the first step, with its reason.
    let fluid_start = match &case.scene {
        SceneSource::State(_) => None,
        _ => env.pool.install(|| start_fluid(&scene, &stepper)).ok(),
    };
    Ok(Start {
        stepper,
        scene_json: serde_json::to_value(scene.resolved()).context("cannot record the scene")?,
        scene_name: scene.name.clone(),
        scene_file,
        build_s,
        stop,
        fluid_start: fluid_start.map(|f| FluidStart {
            mass_kg: f.mass_kg,
            interior_density: f.interior_density,
            interior_particles: f.interior_particles,
        }),
    })
}

/// Runs `case` in `env`; a solver failure or divergence is a summary with that status, an
/// error is a case that could not run at all.
pub(crate) fn execute(case: &Case, env: &Env, observer: &mut dyn Observer) -> Result<CaseSummary> {
    let machine = MachineState::start();
    let (info, mut solver) = build_solver(env.registry, &case.solver)?;
    let mut lead = match &case.task {
        Task::Iterates { lead_solver, .. } => Some(build_solver(env.registry, lead_solver)?.1),
        _ => None,
    };
    let mut start = start(case, env, solver.bytes_per_unknown())?;
    let mut log;
    let mut bank = None;
    let observer: &mut dyn Observer = match &case.task {
        Task::Simulate { gauges, .. } if !gauges.is_empty() => {
            log = GaugeLog::create(env.dir, gauges, observer)?;
            &mut log
        }
        Task::Bank { times } => {
            let scene = serde_json::to_string_pretty(&start.scene_json)?;
            bank.insert(BankLog::create(env.dir, times, scene, observer)?)
        }
        _ => observer,
    };
    observer.built(&start.stepper, start.build_s)?;
    let stepping = lead.as_mut().unwrap_or(&mut solver);
    let (rows, outcome) = run_steps(case, env, &mut start.stepper, stepping, observer)?;
    let output = match (&case.task, outcome.status) {
        (Task::Bank { .. }, _) => TaskOutput::Bank {
            states: bank.map(|b| b.states).unwrap_or_default(),
        },
        (_, RunStatus::Completed) => finish_task(case, env, &mut start.stepper, &mut solver)?,
        _ => TaskOutput::Simulate,
    };
    let mut summary = summary(case, env, &start, info, &rows, outcome, output);
    if matches!(case.task, Task::Perf) && summary.status == RunStatus::Completed {
        let peaks = machine_peaks::measure(env.pool);
        let particles = (summary.fluid_particles, summary.boundary_particles);
        let counts = phase_counts(&rows, case.warmup, particles, env.pool);
        summary.output = TaskOutput::Perf { peaks, counts };
    }
    Ok(CaseSummary {
        machine: machine.finish(),
        ..summary
    })
}

/// The case's `steps` steps, each written to `steps.csv` and shown on the progress bar.
fn run_steps(
    case: &Case,
    env: &Env,
    stepper: &mut Stepper,
    solver: &mut Solver,
    observer: &mut dyn Observer,
) -> Result<(Vec<StepRow>, Outcome)> {
    let mut csv = StepsCsv::create(&env.dir.join("steps.csv"))?;
    let until = case.until_time_s;
    let mut progress = RunProgress::new(case.steps, until, env.quiet, env.plain_progress);
    let mut rows = Vec::new();
    let ends = Ends {
        until,
        blow_up: case.blow_up_speed_m_s,
    };
    let outcome = simulate(
        stepper,
        solver,
        case.steps,
        ends,
        env.pool,
        |record, stepper| {
            let row = StepRow::of(record);
            csv.push(&row)?;
            observer.step(record, stepper)?;
            let line = format!(
                "{:.1} ms/step, {} outer it., density error {:.3}%",
                row.total_ms,
                row.outer_iterations,
                100.0 * row.density_error_mean
            );
            progress.step(&case.label, row.step, row.time_s, &line);
            rows.push(row);
            Ok(())
        },
    )?;
    progress.finish();
    Ok((rows, outcome))
}

/// The task's last part, after its steps completed.
fn finish_task(
    case: &Case,
    env: &Env,
    stepper: &mut Stepper,
    solver: &mut Solver,
) -> Result<TaskOutput> {
    match &case.task {
        Task::Simulate { keep_positions, .. } => {
            if *keep_positions {
                write_positions(
                    &env.dir.join(FINAL_POSITIONS),
                    &stepper.fluid().positions_by_id(),
                )?;
            }
            Ok(TaskOutput::Simulate)
        }
        Task::Probe { iterations } => probe(stepper, solver, *iterations, env.pool),
        Task::FixedPoint {
            tau,
            max_iterations,
        } => {
            let stop = StopRule {
                tau: *tau,
                max_iterations: *max_iterations,
                ..stepper.scheme().stop
            };
            fixed_point(stepper, solver, stop, env)
        }
        // Perf's limits are measured after the summary has read the peak memory.
        Task::Bank { .. } | Task::Perf => Ok(TaskOutput::Simulate),
        Task::Certify {
            exact,
            bound_d,
            max_iterations,
        } => {
            let mut meter = Meter::new(env.registry, exact)?;
            let limits = (*bound_d, *max_iterations);
            let file = env.dir.join(FIXED_POINT);
            certify(stepper, solver, &mut meter, limits, &file, env.pool)
        }
        Task::Precision {
            exact,
            max_iterations,
            density_target,
            distance_target_d,
        } => {
            let measure = Measure {
                meter: &mut Meter::new(env.registry, exact)?,
                fixed: needed_fixed_point(env, stepper.fluid().len())?,
                max_iterations: *max_iterations,
                density_target: *density_target,
                distance_target_d: *distance_target_d,
            };
            precision(stepper, solver, measure, env.pool)
        }
        Task::Iterates { iterations, .. } => {
            let Some(dir) = env.needs.first() else {
                bail!(
                    "case {}: an iterates case needs its fixed point's case",
                    case.id
                );
            };
            let fixed = read_positions(&dir.join(FIXED_POINT))?;
            iterates(stepper, solver, *iterations, &fixed, env.pool)
        }
    }
}

/// The certified fixed point of the case this one needs, if it has one and it is certified.
fn needed_fixed_point(env: &Env, particles: usize) -> Result<Option<Vec<Vec3>>> {
    let Some(dir) = env.needs.first() else {
        return Ok(None);
    };
    let summary: CaseSummary = pf_schema::read(&dir.join(SUMMARY))?;
    let certified = matches!(
        summary.output,
        TaskOutput::Certified {
            certified: true,
            ..
        }
    );
    certified_fixed_point(&dir.join(FIXED_POINT), certified, particles)
}

/// The increment ratios `||e_k|| / ||e_k-1||`, `e_k = X(k) - X(k-1)` (Euclidean norm over
/// every particle), of one step of exactly `iterations` outer iterations.
fn probe(
    stepper: &mut Stepper,
    solver: &mut Solver,
    iterations: usize,
    pool: &rayon::ThreadPool,
) -> Result<TaskOutput> {
    let mut previous: Vec<Vec3> = Vec::new();
    let mut norms = Vec::with_capacity(iterations);
    let stop = StopRule::fixed_passes(iterations);
    observed_step(stepper, solver, stop, pool, |o, _| {
        let d = o.iterate;
        if o.iteration > 1 {
            let sq: f64 = d
                .iter()
                .zip(&previous)
                .map(|(a, b)| (a - b).norm_squared())
                .sum();
            norms.push(sq.sqrt());
        }
        previous.clear();
        previous.extend_from_slice(d);
        ControlFlow::Continue(())
    })
    .context("the test step")?;
    let ratios = norms.windows(2).map(|w| w[1] / w[0]).collect();
    Ok(TaskOutput::Probe { ratios })
}

/// One step iterated to `stop`: its last iterate is the fixed point, written to disk.
fn fixed_point(
    stepper: &mut Stepper,
    solver: &mut Solver,
    stop: StopRule,
    env: &Env,
) -> Result<TaskOutput> {
    let mut fixed: Vec<Vec3> = Vec::new();
    let record = observed_step(stepper, solver, stop, env.pool, |o, _| {
        fixed.clear();
        fixed.extend_from_slice(o.iterate);
        ControlFlow::Continue(())
    })
    .context("the fixed point's step")?;
    write_positions(&env.dir.join(FIXED_POINT), &fixed)?;
    Ok(TaskOutput::FixedPoint {
        iterations: record.outer_iterations,
        last_increment_d: record.stop_residual,
        status: record.status.into(),
    })
}

/// Exactly `iterations` outer iterations of one step, each with its wall time,
/// `max_j |X_j(k) - X*_j| / d` and the increment from the iterate before; a solver failure
/// ends the log early.
fn iterates(
    stepper: &mut Stepper,
    solver: &mut Solver,
    iterations: usize,
    fixed: &[Vec3],
    pool: &rayon::ThreadPool,
) -> Result<TaskOutput> {
    if fixed.len() != stepper.fluid().len() {
        bail!(
            "the fixed point has {} particles, the fluid {}",
            fixed.len(),
            stepper.fluid().len()
        );
    }
    let d = stepper.scheme().spacing();
    let mut points = Vec::with_capacity(iterations);
    let mut previous: Vec<Vec3> = Vec::new();
    let stop = StopRule::fixed_passes(iterations);
    let result = observed_step(stepper, solver, stop, pool, |o, t| {
        let (k, x) = (o.iteration, o.iterate);
        let largest = |other: &[Vec3]| {
            let distance = x
                .iter()
                .zip(other)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            if distance.is_finite() {
                distance / d
            } else {
                f64::NAN
            }
        };
        points.push(IteratePoint {
            iteration: k,
            elapsed_ms: t.wall.as_secs_f64() * 1e3,
            error_d: largest(fixed),
            increment_d: (k > 1).then(|| largest(&previous)),
            restarted: o.restarted,
            rho: o.rho,
        });
        previous.clear();
        previous.extend_from_slice(x);
        ControlFlow::Continue(())
    });
    Ok(TaskOutput::Iterates {
        points,
        message: result.err().map(|e| e.chain()),
    })
}

/// The summary of a case that ran.
fn summary(
    case: &Case,
    env: &Env,
    start: &Start,
    info: SolverInfo,
    rows: &[StepRow],
    outcome: Outcome,
    output: TaskOutput,
) -> CaseSummary {
    CaseSummary {
        schema_version: SCHEMA_VERSION,
        case: Some(case.clone()),
        status: outcome.status,
        message: outcome.message,
        scene_name: start.scene_name.clone(),
        scene_file: start.scene_file.clone(),
        solver: Some(info),
        tau: start.stop.tau,
        max_iterations: start.stop.max_iterations,
        fixed_passes: match case.stop {
            Stop::Passes(n) => Some(n),
            _ => None,
        },
        fluid_particles: start.stepper.fluid().len(),
        boundary_particles: start.stepper.boundary().len(),
        spacing_m: start.stepper.scheme().spacing(),
        build_s: start.build_s,
        fluid_start: start.fluid_start,
        figures: RunFigures::of(rows, case.warmup),
        peak_rss_mib: env.own_process.then(peak_rss_mib).flatten(),
        metadata: Metadata::collect(env.pool.current_num_threads()),
        machine: MachineState::default(),
        scene: start.scene_json.clone(),
        output,
    }
}

/// The summary of a case that could not run: `why` in its message.
pub(crate) fn failed_summary(case: &Case, why: String, threads: usize) -> CaseSummary {
    CaseSummary {
        schema_version: SCHEMA_VERSION,
        case: Some(case.clone()),
        status: RunStatus::Failed,
        message: Some(why),
        scene_name: String::new(),
        scene_file: None,
        solver: None,
        tau: f64::NAN,
        max_iterations: 0,
        fixed_passes: None,
        fluid_particles: 0,
        boundary_particles: 0,
        spacing_m: f64::NAN,
        build_s: 0.0,
        fluid_start: None,
        figures: RunFigures::of(&[], case.warmup),
        peak_rss_mib: None,
        metadata: Metadata::collect(threads),
        machine: MachineState::start().finish(),
        scene: serde_json::Value::Null,
        output: TaskOutput::Simulate,
    }
}
