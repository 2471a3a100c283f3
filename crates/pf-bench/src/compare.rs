//! `pfbench compare`: every (scene, solver, tau) from the same start state under the same stop
//! rule, a tightly converged reference run per scene, the artifact test of DESIGN 5, and the
//! reports: the paper's Table 1 layout, CSV/JSON of every figure, per-run `steps.csv`, plots.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use pf_core::{StopRule, Vec3};
use pf_scenes::format::FormulationSpec;
use pf_scenes::{Scene, World};
use serde::{Deserialize, Serialize};

use crate::charts::compare_charts;
use crate::meta::Metadata;
use crate::output::{OutputArgs, create_result_dir, path_safe, scratch_dir};
use crate::plot::write_chart;
use crate::report::{RunFigures, write_json};
use crate::run::{SolverInfo, at_least_one, default_solver, parse_formulation, thread_pool};
use crate::simulate::{RunStatus, interrupted};
use crate::table::{write_table_csv, write_table_md};
use crate::trial::{TrialSpec, trial};

/// The paper's six rows of Table 1, in its order.
pub const PAPER_SOLVERS: &str = "cg-1,cg,ldlt,jacobi-1,jacobi,chebyshev";

/// Options of `pfbench compare`.
#[derive(Clone, Debug, clap::Args)]
pub struct CompareArgs {
    /// Scene files (JSON); without any, the built-in small dam break.
    pub scenes: Vec<PathBuf>,
    /// Solver specs, comma-separated (a `key=value` after a comma continues the spec before it).
    #[arg(long, default_value = PAPER_SOLVERS)]
    pub solvers: String,
    /// Time steps per run.
    #[arg(long, default_value_t = 80, value_parser = at_least_one)]
    pub steps: usize,
    /// Steps left out of the timing figures.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Stop tolerances tau (comma-separated); the table uses the first. Default: the scene's
    /// tau, then 10 and 1/10 times it.
    #[arg(long, value_parser = parse_taus)]
    pub tau: Option<Taus>,
    /// The reference solver (run at the smallest tau / 100); default: `diagonal` for
    /// selection, `ldlt` for centered.
    #[arg(long)]
    pub reference: Option<String>,
    /// Override every scene's formulation (`selection` or `centered`).
    #[arg(long, value_parser = parse_formulation)]
    pub formulation: Option<FormulationSpec>,
    /// Artifact bound: the largest mean density error of any step (fraction of rho0).
    #[arg(long, default_value_t = 0.01)]
    pub max_density_error: f64,
    /// Artifact bound: the mean final distance of the particles from the reference run's (d).
    #[arg(long, default_value_t = 0.1)]
    pub max_deviation: f64,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// A list of stop tolerances.
#[derive(Clone, Debug, PartialEq)]
pub struct Taus(pub Vec<f64>);

/// Parses `1e-3,1e-2,...`: positive finite numbers.
pub fn parse_taus(text: &str) -> Result<Taus, String> {
    let taus = text
        .split(',')
        .map(|t| match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(format!("'{t}' is not a positive number")),
        })
        .collect::<Result<Vec<f64>, String>>()?;
    Ok(Taus(taus))
}

/// Splits a comma-separated list of solver specs; a piece with `=` but no `:` or `+` is a
/// further parameter of the spec before it (`chebyshev:rho=0.9,S=0,cg`).
pub fn split_specs(text: &str) -> Vec<String> {
    let mut specs: Vec<String> = Vec::new();
    for piece in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let continues = piece.contains('=') && !piece.contains(':') && !piece.contains('+');
        match specs.last_mut() {
            Some(last) if continues => {
                last.push(',');
                last.push_str(piece);
            }
            _ => specs.push(piece.to_string()),
        }
    }
    specs
}

/// The artifact bounds of DESIGN 5.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Bounds {
    /// Largest mean density error of any step (fraction).
    pub max_density_error: f64,
    /// Largest mean final deviation from the reference (d).
    pub max_deviation_d: f64,
}

/// The per-step series a plot needs.
#[derive(Clone, Debug, Default, Serialize, Deserialize, PartialEq)]
pub struct StepSeries {
    /// Simulated time at the end of each step (s).
    pub time_s: Vec<f64>,
    /// Wall time of each step (ms).
    pub total_ms: Vec<f64>,
    /// Outer iterations of each step.
    pub outer_iterations: Vec<usize>,
}

/// One run of a comparison.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunResult {
    /// The solver, every parameter resolved.
    pub solver: SolverInfo,
    /// The stop tolerance.
    pub tau: f64,
    /// `K_max`.
    pub max_iterations: usize,
    /// How it ended.
    pub status: RunStatus,
    /// Why it ended early.
    pub message: Option<String>,
    /// The aggregated figures.
    pub figures: RunFigures,
    /// Mean final distance of the particles from the reference run's (d); none if either
    /// run ended early.
    pub final_deviation_d: Option<f64>,
    /// Largest final distance of a particle from the reference run's (d).
    pub final_deviation_max_d: Option<f64>,
    /// What makes it not artifact-free (empty: artifact-free).
    pub artifacts: Vec<String>,
    /// Its steps.csv, relative to the comparison directory.
    pub steps_csv: String,
    /// Per-step figures for the plots.
    pub series: StepSeries,
}

impl RunResult {
    /// No artifact (DESIGN 5).
    pub fn artifact_free(&self) -> bool {
        self.artifacts.is_empty()
    }
}

/// One scene of a comparison.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SceneResult {
    /// The scene's name.
    pub name: String,
    /// Its file (none: built in).
    pub file: Option<String>,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// The tolerances run; the table uses the first.
    pub taus: Vec<f64>,
    /// The reference run.
    pub reference: RunResult,
    /// Every (tau, solver) run.
    pub runs: Vec<RunResult>,
    /// The scene as run, every default resolved.
    pub scene: Scene,
}

impl SceneResult {
    /// The runs at the table's tolerance, in solver order.
    pub fn table_runs(&self) -> impl Iterator<Item = &RunResult> {
        let tau = self.taus[0];
        self.runs.iter().filter(move |r| r.tau == tau)
    }

    /// The fastest artifact-free run at the table's tolerance.
    pub fn fastest_artifact_free(&self) -> Option<&RunResult> {
        self.table_runs()
            .filter(|r| r.artifact_free())
            .min_by(|a, b| {
                a.figures
                    .mean_ms_per_step
                    .total_cmp(&b.figures.mean_ms_per_step)
            })
    }
}

/// `table.json`: everything a comparison measured.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CompareReport {
    /// Where and how.
    pub metadata: Metadata,
    /// Steps per run.
    pub steps: usize,
    /// Warm-up steps left out of the timings.
    pub warmup: usize,
    /// The solver specs, in table order.
    pub solvers: Vec<String>,
    /// The artifact bounds.
    pub bounds: Bounds,
    /// Per scene.
    pub scenes: Vec<SceneResult>,
}

/// One simulation to run.
struct Job<'a> {
    world: &'a World,
    spec: &'a str,
    tau: f64,
    csv: PathBuf,
    label: String,
}

/// A finished job: its result and the final positions by id (none if it ended early).
struct Done {
    result: RunResult,
    positions: Option<Vec<Vec3>>,
}

/// Runs `pfbench compare`; prints where the reports went.
pub fn compare(args: &CompareArgs) -> Result<()> {
    let mut scenes = load_scenes(&args.scenes)?;
    if let Some(f) = args.formulation {
        for (scene, _) in &mut scenes {
            scene.formulation = f;
        }
    }
    let solvers = split_specs(&args.solvers);
    if solvers.is_empty() {
        bail!("--solvers: no solver given");
    }
    for spec in &solvers {
        SolverInfo::build(spec).with_context(|| format!("--solvers '{spec}'"))?;
    }
    if let Some(r) = &args.reference {
        SolverInfo::build(r).context("--reference")?;
    }
    let pool = thread_pool(args.output.threads)?;
    let out = match &args.output.out {
        Some(o) => o.clone(),
        None => scratch_dir(
            &scenes
                .first()
                .map_or(String::new(), |(s, _)| s.name.clone()),
            "compare",
        ),
    };
    create_result_dir(&out, args.output.force)?;
    let metadata = Metadata::collect(pool.current_num_threads());
    let bounds = Bounds {
        max_density_error: args.max_density_error,
        max_deviation_d: args.max_deviation,
    };
    let runs_per_scene = |scene: &Scene| 1 + solvers.len() * taus_of(args, scene).len();
    let total: usize = scenes.iter().map(|(s, _)| runs_per_scene(s)).sum();
    let mut counter = Counter {
        done: 0,
        total,
        quiet: args.output.quiet,
    };

    let mut results = Vec::with_capacity(scenes.len());
    for (scene, file) in &scenes {
        let world = World::build(scene)?;
        let taus = taus_of(args, scene);
        let scene_dir = PathBuf::from("runs").join(path_safe(&scene.name));
        std::fs::create_dir_all(out.join(&scene_dir))
            .with_context(|| format!("{}: cannot create", out.join(&scene_dir).display()))?;
        if !args.output.quiet {
            eprintln!(
                "{}: {} fluid particles, {} solvers x {} tau values + reference, {} steps each",
                scene.name,
                world.fluid.len(),
                solvers.len(),
                taus.len(),
                args.steps
            );
        }
        let reference_spec = args
            .reference
            .clone()
            .unwrap_or_else(|| reference_solver(scene.formulation).to_string());
        let reference_tau = taus.iter().copied().fold(f64::INFINITY, f64::min) / 100.0;
        let reference = run_job(
            &Job {
                world: &world,
                spec: &reference_spec,
                tau: reference_tau,
                csv: scene_dir.join("reference").join("steps.csv"),
                label: format!("{} reference {reference_spec}", scene.name),
            },
            args,
            &out,
            &pool,
            &mut counter,
        )?;
        let mut runs = Vec::with_capacity(taus.len() * solvers.len());
        for (k, &tau) in taus.iter().enumerate() {
            for spec in &solvers {
                let name = if k == 0 {
                    "steps.csv".to_string()
                } else {
                    format!("steps-tau-{tau:e}.csv")
                };
                let done = run_job(
                    &Job {
                        world: &world,
                        spec,
                        tau,
                        csv: scene_dir.join(path_safe(spec)).join(name),
                        label: format!("{} {spec} tau={tau:e}", scene.name),
                    },
                    args,
                    &out,
                    &pool,
                    &mut counter,
                )?;
                runs.push(judge(done, reference.positions.as_deref(), &world, &bounds));
                if interrupted() {
                    break;
                }
            }
        }
        let fluid_particles = world.fluid.len();
        let boundary_particles = world.boundary.len();
        results.push(SceneResult {
            name: scene.name.clone(),
            file: file.clone(),
            fluid_particles,
            boundary_particles,
            taus,
            reference: judge(reference, None, &world, &bounds),
            runs,
            scene: scene.resolved(),
        });
        if interrupted() {
            eprintln!("interrupted: writing the reports of the runs done");
            break;
        }
    }

    let report = CompareReport {
        metadata,
        steps: args.steps,
        warmup: args.warmup,
        solvers,
        bounds,
        scenes: results,
    };
    let written = write_compare_reports(&out, &report)?;
    if !args.output.quiet {
        print!("{}", crate::table::table1_markdown(&report));
    }
    println!(
        "wrote {} files to {}: table.md, table.csv, table.json, runs/, plots",
        written,
        out.display()
    );
    Ok(())
}

/// Writes table.md, table.csv, table.json and every plot; returns how many files.
pub fn write_compare_reports(out: &Path, report: &CompareReport) -> Result<usize> {
    write_json(&out.join("table.json"), report)?;
    write_table_csv(&out.join("table.csv"), report)?;
    write_table_md(&out.join("table.md"), report)?;
    let mut files = 3;
    for chart in compare_charts(report) {
        write_chart(out, &chart)?;
        files += 2;
    }
    Ok(files)
}

/// The reference solver of a formulation: an exact global solve.
pub fn reference_solver(formulation: FormulationSpec) -> &'static str {
    match formulation {
        FormulationSpec::Selection => default_solver(formulation),
        FormulationSpec::Centered => "ldlt",
    }
}

fn taus_of(args: &CompareArgs, scene: &Scene) -> Vec<f64> {
    match &args.tau {
        Some(Taus(t)) => t.clone(),
        None => {
            let tau = scene.stop.tau;
            vec![tau, 10.0 * tau, tau / 10.0]
        }
    }
}

fn load_scenes(paths: &[PathBuf]) -> Result<Vec<(Scene, Option<String>)>> {
    if paths.is_empty() {
        return Ok(vec![(crate::builtin::default_scene()?, None)]);
    }
    paths
        .iter()
        .map(|p| Ok((pf_scenes::load(p)?, Some(p.display().to_string()))))
        .collect()
}

/// Counts the runs done, for the progress lines.
struct Counter {
    done: usize,
    total: usize,
    quiet: bool,
}

/// Runs one job from the world's start state, writing its steps.csv as it goes.
fn run_job(
    job: &Job,
    args: &CompareArgs,
    out: &Path,
    pool: &rayon::ThreadPool,
    counter: &mut Counter,
) -> Result<Done> {
    let stop = StopRule {
        tau: job.tau,
        ..job.world.scheme.stop
    };
    let t = trial(
        job.world,
        &TrialSpec::new(job.spec, args.steps, args.warmup, &job.label, counter.quiet)
            .with_csv(&out.join(&job.csv))
            .with_stop(stop),
        pool,
    )?;
    counter.done += 1;
    if !counter.quiet {
        eprintln!(
            "[{}/{}] {}: {:?}, {:.2} ms/step, {:.2} outer it./step, density error {:.3}%",
            counter.done,
            counter.total,
            job.label,
            t.outcome.status,
            t.figures.mean_ms_per_step,
            t.figures.outer_iterations_per_step,
            100.0 * t.figures.density_error_mean
        );
    }
    let records = &t.outcome.records;
    let series = StepSeries {
        time_s: records.iter().map(|r| r.time).collect(),
        total_ms: records.iter().map(|r| r.total_ms()).collect(),
        outer_iterations: records.iter().map(|r| r.outer_iterations).collect(),
    };
    let complete = t.outcome.status == RunStatus::Completed;
    Ok(Done {
        positions: complete.then(|| t.stepper.fluid().positions_by_id()),
        result: RunResult {
            solver: t.info,
            tau: job.tau,
            max_iterations: t.stop.max_iterations,
            status: t.outcome.status,
            message: t.outcome.message,
            figures: t.figures,
            final_deviation_d: None,
            final_deviation_max_d: None,
            artifacts: Vec::new(),
            steps_csv: job.csv.display().to_string(),
            series,
        },
    })
}

/// Fills in the final deviation from `reference` (the reference itself: none) and the
/// artifacts of DESIGN 5.
fn judge(done: Done, reference: Option<&[Vec3]>, world: &World, bounds: &Bounds) -> RunResult {
    let mut r = done.result;
    let d = world.scheme.spacing();
    if let (Some(x), Some(x_ref)) = (&done.positions, reference) {
        let distance = |(a, b): (&Vec3, &Vec3)| (a - b).norm() / d;
        let n = x.len().max(1) as f64;
        r.final_deviation_d = Some(x.iter().zip(x_ref).map(distance).sum::<f64>() / n);
        r.final_deviation_max_d = Some(x.iter().zip(x_ref).map(distance).fold(0.0, f64::max));
    }
    let f = &r.figures;
    let mut artifacts = Vec::new();
    // A NaN or a blow-up ends the run (status diverged), its message naming the step.
    if r.status != RunStatus::Completed {
        artifacts.push(r.message.clone().unwrap_or_else(|| "ended early".into()));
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
    if reference.is_some() {
        match r.final_deviation_d {
            Some(dev) if dev > bounds.max_deviation_d => artifacts.push(format!(
                "mean final deviation {dev:.3} d > {:.3} d",
                bounds.max_deviation_d
            )),
            Some(_) => {}
            None => artifacts.push("no final state to compare with the reference".into()),
        }
    }
    r.artifacts = artifacts;
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_split_on_commas_but_keep_their_parameters() {
        assert_eq!(
            split_specs("cg-1, chebyshev:rho=0.9,S=0,ldlt+chebyshev:rho=0.8,cg:precond=jacobi"),
            vec![
                "cg-1",
                "chebyshev:rho=0.9,S=0",
                "ldlt+chebyshev:rho=0.8",
                "cg:precond=jacobi"
            ]
        );
    }

    #[test]
    fn taus_must_be_positive_numbers() {
        assert_eq!(parse_taus("1e-3,0.01"), Ok(Taus(vec![1e-3, 0.01])));
        assert!(parse_taus("1e-3,0").is_err());
        assert!(parse_taus("x").is_err());
        assert!(parse_taus("nan").is_err());
    }
}
