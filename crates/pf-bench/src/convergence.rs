//! `pfbench convergence`: error against run time inside one time step, as Wang 2015 plots it.
//! The scene runs K steps with the reference solver; from that one snapshot the reference
//! solver is iterated to a tight tau (the fixed point `X*`), then each solver runs a fixed
//! number of outer iterations, logging after each the wall time since the step began and
//! `max_j |X_j(k) - X*_j| / d` (the logging itself is not timed).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail};
use pf_core::{Stepper, StopRule, Vec3};
use pf_scenes::World;
use serde::{Deserialize, Serialize};

use crate::charts::convergence_charts;
use crate::compare::{PAPER_SOLVERS, reference_solver, split_specs};
use crate::meta::Metadata;
use crate::output::{OutputArgs, create_result_dir, scratch_dir};
use crate::plot::write_chart;
use crate::report::{status_name, write_csv, write_json};
use crate::run::{SolverInfo, at_least_one, thread_pool};
use crate::simulate::RunStatus;
use crate::trial::{TrialSpec, trial};

/// Options of `pfbench convergence`.
#[derive(Clone, Debug, clap::Args)]
pub struct ConvergenceArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// Study the step after this many steps of the reference solver.
    #[arg(long)]
    pub step: usize,
    /// Solver specs, comma-separated (as for `compare`).
    #[arg(long, default_value = PAPER_SOLVERS)]
    pub solvers: String,
    /// Outer iterations each solver runs in the studied step.
    #[arg(long, default_value_t = 50, value_parser = at_least_one)]
    pub iterations: usize,
    /// The reference solver; default: `diagonal` for selection, `ldlt` for centered.
    #[arg(long)]
    pub reference: Option<String>,
    /// tau of the reference fixed point.
    #[arg(long, default_value_t = 1e-10)]
    pub reference_tau: f64,
    /// `K_max` of the reference fixed point.
    #[arg(long, default_value_t = 2000, value_parser = at_least_one)]
    pub reference_iterations: usize,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// One outer iteration of a solver.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct IteratePoint {
    /// The outer iteration `k` (1-based).
    pub iteration: usize,
    /// Wall time from the start of the step to the end of iteration `k` (ms): the neighbour
    /// search, the solver's preparation and k local/global iterations.
    pub elapsed_ms: f64,
    /// `max_j |X_j(k) - X*_j| / d`.
    pub error_d: f64,
}

/// One solver's curve.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Curve {
    /// The solver.
    pub solver: SolverInfo,
    /// Why it stopped early (a solver failure), if it did.
    pub message: Option<String>,
    /// After each iteration.
    pub points: Vec<IteratePoint>,
}

/// The reference fixed point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FixedPoint {
    /// The solver.
    pub solver: String,
    /// Its tau.
    pub tau: f64,
    /// Its `K_max`.
    pub max_iterations: usize,
    /// Outer iterations it ran.
    pub iterations: usize,
    /// Its last displacement, `max_j |X_j(K) - X_j(K-1)| / d`.
    pub last_increment_d: f64,
    /// Its step status (`converged` or `max_iterations`).
    pub status: String,
}

/// `convergence.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConvergenceReport {
    /// Where and how.
    pub metadata: Metadata,
    /// The scene's name.
    pub scene_name: String,
    /// Its file.
    pub scene_file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// The studied step is the one after this many.
    pub step: usize,
    /// Outer iterations per solver.
    pub iterations: usize,
    /// The fixed point the errors are measured against.
    pub reference: FixedPoint,
    /// One per solver.
    pub curves: Vec<Curve>,
}

/// The columns of `convergence.csv`.
pub const CONVERGENCE_COLUMNS: &[&str] = &["solver", "iteration", "elapsed_ms", "error_d"];

/// Writes convergence.json, convergence.csv and the plots into `out`.
pub fn write_convergence_reports(out: &Path, report: &ConvergenceReport) -> Result<()> {
    write_json(&out.join("convergence.json"), report)?;
    let rows = report.curves.iter().flat_map(|c| {
        c.points.iter().map(|p| {
            vec![
                c.solver.spec.clone(),
                p.iteration.to_string(),
                format!("{:.4}", p.elapsed_ms),
                format!("{:e}", p.error_d),
            ]
        })
    });
    write_csv(&out.join("convergence.csv"), CONVERGENCE_COLUMNS, rows)?;
    for chart in convergence_charts(report) {
        write_chart(out, &chart)?;
    }
    Ok(())
}

/// Steps `snapshot` once more with `spec` under `stop`, calling `observe(k, D(k), since)`
/// after each outer iteration, `since` being the wall time from the start of the step minus
/// the time spent in earlier calls of `observe`.
fn observed_step(
    snapshot: &Stepper,
    spec: &str,
    stop: StopRule,
    pool: &rayon::ThreadPool,
    mut observe: impl FnMut(usize, &[Vec3], Duration) + Send,
) -> Result<(
    SolverInfo,
    Result<pf_core::StepRecord, pf_core::step::StepError>,
)> {
    let (info, mut solver) = SolverInfo::build(spec)?;
    let mut stepper = snapshot.clone();
    stepper.set_stop(stop);
    let result = pool.install(|| {
        let start = Instant::now();
        let mut paused = Duration::ZERO;
        stepper.step_observed(&mut solver, &mut |k, d| {
            let now = Instant::now();
            observe(k, d, now - start - paused);
            paused += now.elapsed();
        })
    });
    Ok((info, result))
}

/// Runs `pfbench convergence`.
pub fn convergence(args: &ConvergenceArgs) -> Result<()> {
    let scene = pf_scenes::load(&args.scene)?;
    let solvers = split_specs(&args.solvers);
    if solvers.is_empty() {
        bail!("--solvers: no solver given");
    }
    for spec in &solvers {
        SolverInfo::build(spec).with_context(|| format!("--solvers '{spec}'"))?;
    }
    if args.reference_tau.is_nan() || args.reference_tau < 0.0 {
        bail!("--reference-tau: must be a number >= 0");
    }
    let reference = args
        .reference
        .clone()
        .unwrap_or_else(|| reference_solver(scene.formulation).to_string());
    SolverInfo::build(&reference).context("--reference")?;
    let pool = thread_pool(args.output.threads)?;
    let out = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| scratch_dir(&scene.name, "convergence"));
    create_result_dir(&out, args.output.force)?;
    let metadata = Metadata::collect(pool.current_num_threads());
    let world = World::build(&scene)?;
    let d = world.scheme.spacing();
    if !args.output.quiet {
        eprintln!(
            "{}: {} fluid particles; {} steps with {reference}, then the fixed point and {} solvers",
            scene.name,
            world.fluid.len(),
            args.step,
            solvers.len()
        );
    }
    let lead = trial(
        &world,
        &TrialSpec::new(
            &reference,
            args.step,
            0,
            "to the studied step",
            args.output.quiet,
        ),
        &pool,
    )?;
    if lead.outcome.status != RunStatus::Completed {
        bail!(
            "the run to step {} did not complete: {}",
            args.step,
            lead.outcome.message.unwrap_or_default()
        );
    }
    let snapshot = lead.stepper;

    let reference_stop = StopRule {
        tau: args.reference_tau,
        max_iterations: args.reference_iterations,
    };
    let mut fixed: Vec<Vec3> = Vec::new();
    let (_, record) = observed_step(&snapshot, &reference, reference_stop, &pool, |_, x, _| {
        fixed.clear();
        fixed.extend_from_slice(x);
    })?;
    let record = record.with_context(|| format!("the reference step with {reference}"))?;
    let fixed_point = FixedPoint {
        solver: reference.clone(),
        tau: args.reference_tau,
        max_iterations: args.reference_iterations,
        iterations: record.outer_iterations,
        last_increment_d: record.stop_residual,
        status: status_name(record.status).to_string(),
    };
    if !args.output.quiet {
        eprintln!(
            "fixed point: {} outer iterations of {reference}, last increment {:.3e} d ({})",
            fixed_point.iterations, fixed_point.last_increment_d, fixed_point.status
        );
    }

    let fixed_run = StopRule {
        tau: 0.0,
        max_iterations: args.iterations,
    };
    let mut curves = Vec::with_capacity(solvers.len());
    for spec in &solvers {
        let mut points = Vec::with_capacity(args.iterations);
        let (solver, record) = observed_step(&snapshot, spec, fixed_run, &pool, |k, x, t| {
            let error = x
                .iter()
                .zip(&fixed)
                .map(|(a, b)| (a - b).norm())
                .fold(0.0, f64::max);
            points.push(IteratePoint {
                iteration: k,
                elapsed_ms: t.as_secs_f64() * 1e3,
                error_d: if error.is_finite() {
                    error / d
                } else {
                    f64::NAN
                },
            });
        })?;
        let message = record.err().map(|e| e.to_string());
        if !args.output.quiet {
            let last = points.last().map_or(f64::NAN, |p| p.error_d);
            eprintln!(
                "  {spec}: {} iterations, error {last:.3e} d after {:.1} ms{}",
                points.len(),
                points.last().map_or(0.0, |p| p.elapsed_ms),
                message
                    .as_ref()
                    .map_or(String::new(), |m| format!(" ({m})"))
            );
        }
        curves.push(Curve {
            solver,
            message,
            points,
        });
    }
    let report = ConvergenceReport {
        metadata,
        scene_name: scene.name.clone(),
        scene_file: args.scene.display().to_string(),
        fluid_particles: world.fluid.len(),
        step: args.step,
        iterations: args.iterations,
        reference: fixed_point,
        curves,
    };
    write_convergence_reports(&out, &report)?;
    println!(
        "wrote convergence.csv, convergence.json, convergence.png/svg, convergence_iterations.png/svg to {}",
        out.display()
    );
    Ok(())
}
