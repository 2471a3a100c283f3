//! `pfbench run`: one simulation of a scene with one solver, with a progress bar, a printed
//! summary, `steps.csv` written as the run goes and `summary.json` at the end.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use pf_core::{Solver, Stepper, StopRule, Vec3};
use pf_scenes::format::FormulationSpec;
use pf_scenes::{Scene, World};
use serde::{Deserialize, Serialize};

use crate::frames::{Frame, FrameFormat, frame_path};
use crate::meta::{Metadata, peak_rss_mib};
use crate::output::{OutputArgs, create_result_dir, scratch_dir};
use crate::render::{Framing, Gif, Picture, View, framing_of};
use crate::report::{RunFigures, StepsCsv, write_json};
use crate::simulate::{RunStatus, simulate, step_bar};

/// The solver used when neither `--solver` nor the scene names one: the exact diagonal solve
/// for `selection`, Jacobi-preconditioned CG for `centered` (any size, no factor in memory).
pub fn default_solver(formulation: FormulationSpec) -> &'static str {
    match formulation {
        FormulationSpec::Selection => "diagonal",
        FormulationSpec::Centered => "cg:precond=jacobi",
    }
}

/// Options of `pfbench run`.
#[derive(Clone, Debug, clap::Args)]
pub struct RunArgs {
    /// Scene file (JSON); without it, the built-in small dam break (about 5,000 particles).
    pub scene: Option<PathBuf>,
    /// Solver spec (see `pfbench solvers`); default: the scene's `solver`, else `diagonal`
    /// (selection) or `cg:precond=jacobi` (centered).
    #[arg(long)]
    pub solver: Option<String>,
    /// Override the scene's formulation (`selection` or `centered`).
    #[arg(long, value_parser = parse_formulation)]
    pub formulation: Option<FormulationSpec>,
    /// Number of time steps; default: the scene's `steps`.
    #[arg(long, value_parser = at_least_one)]
    pub steps: Option<usize>,
    /// Exactly this many outer local/global passes per step, bypassing the scene's stop rule
    /// (tau = 0, K_max = PASSES), for a fixed cost per step; recorded in summary.json.
    #[arg(long, value_parser = at_least_one)]
    pub passes: Option<usize>,
    /// Steps left out of the timing figures (they stay in steps.csv).
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Write a frame of the fluid every this many steps (and the boundary once) to DIR/frames/.
    #[arg(long, value_parser = at_least_one, value_name = "EVERY")]
    pub frames: Option<usize>,
    /// File format of the frames.
    #[arg(long, value_enum, default_value_t = FrameFormat::Vtk)]
    pub format: FrameFormat,
    /// Write an animated GIF of the run (front view) to DIR/run.gif.
    #[arg(long)]
    pub gif: bool,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Parses a count that must be at least 1.
pub fn at_least_one(text: &str) -> Result<usize, String> {
    match text.parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("'{text}' is not a whole number")),
    }
}

/// Parses a formulation name as the scene format spells it.
pub fn parse_formulation(text: &str) -> Result<FormulationSpec, String> {
    match text {
        "selection" => Ok(FormulationSpec::Selection),
        "centered" => Ok(FormulationSpec::Centered),
        _ => Err(format!(
            "'{text}' is not a formulation; use selection or centered"
        )),
    }
}

/// `summary.json`.
#[derive(Debug, Serialize)]
struct Summary<'a> {
    status: RunStatus,
    message: Option<String>,
    scene_name: &'a str,
    scene_file: Option<String>,
    solver: SolverInfo,
    /// `--passes`: fixed outer passes per step (the stop rule bypassed), if given.
    fixed_passes: Option<usize>,
    fluid_particles: usize,
    boundary_particles: usize,
    build_s: f64,
    figures: RunFigures,
    peak_rss_mib: Option<f64>,
    metadata: Metadata,
    scene: Scene,
}

/// The solver as resolved from its spec: every parameter written out.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SolverInfo {
    /// The spec as given.
    pub spec: String,
    /// The backend name.
    pub backend: String,
    /// The backend's parameters.
    pub backend_params: std::collections::BTreeMap<String, String>,
    /// The accelerator name, if any.
    pub accelerator: Option<String>,
    /// The accelerator's parameters.
    pub accelerator_params: std::collections::BTreeMap<String, String>,
}

impl SolverInfo {
    /// Parses and builds a spec, keeping its resolved parameters for the reports.
    pub fn build(spec: &str) -> Result<(Self, Solver)> {
        let resolved = pf_solvers::resolve(spec).context("--solver")?;
        let solver = pf_solvers::from_spec(spec).context("--solver")?;
        let params = |p: &pf_solvers::spec::Part| {
            p.values
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect()
        };
        let info = Self {
            spec: solver.spec.clone(),
            backend: resolved.backend.entry.name.to_string(),
            backend_params: params(&resolved.backend),
            accelerator: resolved
                .accelerator
                .as_ref()
                .map(|a| a.entry.name.to_string()),
            accelerator_params: resolved
                .accelerator
                .as_ref()
                .map(params)
                .unwrap_or_default(),
        };
        Ok((info, solver))
    }
}

fn load_scene(path: Option<&Path>) -> Result<(Scene, Option<String>)> {
    match path {
        Some(p) => Ok((pf_scenes::load(p)?, Some(p.display().to_string()))),
        None => Ok((crate::builtin::default_scene()?, None)),
    }
}

/// A thread pool of `threads` workers (default: every logical CPU).
pub fn thread_pool(threads: Option<usize>) -> Result<rayon::ThreadPool> {
    let n = threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        .build()
        .context("cannot start the worker threads")
}

/// Runs `pfbench run`; returns the run's status.
pub fn run(args: &RunArgs) -> Result<RunStatus> {
    let (mut scene, scene_file) = load_scene(args.scene.as_deref())?;
    if let Some(f) = args.formulation {
        scene.formulation = f;
    }
    let spec = args
        .solver
        .clone()
        .or_else(|| scene.solver.clone())
        .unwrap_or_else(|| default_solver(scene.formulation).to_string());
    let (solver_info, mut solver) = SolverInfo::build(&spec)?;
    let steps = args.steps.unwrap_or(scene.steps);
    let pool = thread_pool(args.output.threads)?;
    let out = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| scratch_dir(&scene.name, &solver_info.spec));
    create_result_dir(&out, args.output.force)?;
    let metadata = Metadata::collect(pool.current_num_threads());

    let built = std::time::Instant::now();
    let world = World::build(&scene)?;
    // Building includes the core's set-up: boundary psi and the boundary grid.
    let mut stepper = pool.install(|| world.into_stepper());
    if let Some(passes) = args.passes {
        stepper.set_stop(StopRule::fixed_passes(passes));
    }
    let build_s = built.elapsed().as_secs_f64();
    let (fluid_n, boundary_n) = (stepper.fluid().len(), stepper.boundary().len());
    if !args.output.quiet {
        eprintln!(
            "{}: {fluid_n} fluid and {boundary_n} boundary particles (built in {build_s:.2} s), solver {}, {} steps, {} threads{}",
            scene.name,
            solver_info.spec,
            steps,
            metadata.threads,
            args.passes.map_or(String::new(), |p| format!(
                ", {p} outer passes per step (stop rule bypassed)"
            ))
        );
    }
    let mut csv = StepsCsv::create(&out.join("steps.csv"))?;
    let gif_path = out.join("run.gif");
    let mut pictures = Pictures::new(args, &scene.name, &out, &gif_path, steps, &stepper)?;
    let bar = step_bar(steps, args.output.quiet);
    let plain_every = (!args.output.quiet && bar.is_hidden()).then(|| (steps / 10).max(1));

    // Each step runs in the pool; the outputs (CSV, frames, GIF) are written from this thread.
    pictures.record(&stepper)?;
    let outcome = simulate(
        &mut stepper,
        &mut solver,
        steps,
        &pool,
        |record, stepper| {
            csv.push(record)?;
            pictures.record(stepper)?;
            let line = format!(
                "{:.1} ms/step, {} outer it., density error {:.3}%",
                record.total_ms(),
                record.outer_iterations,
                100.0 * record.density_error_mean
            );
            bar.set_message(line.clone());
            bar.inc(1);
            if let Some(every) = plain_every
                && record.step % every == 0
            {
                eprintln!("  step {}/{steps}: {line}", record.step);
            }
            Ok(())
        },
    )?;
    bar.finish_and_clear();

    let (status, message) = (outcome.status, outcome.message);
    let figures = RunFigures::of(&outcome.records, args.warmup);
    let summary = Summary {
        status,
        message: message.clone(),
        scene_name: &scene.name,
        scene_file,
        solver: solver_info,
        fixed_passes: args.passes,
        fluid_particles: fluid_n,
        boundary_particles: boundary_n,
        build_s,
        figures,
        peak_rss_mib: peak_rss_mib(),
        metadata,
        scene: scene.resolved(),
    };
    write_json(&out.join("summary.json"), &summary)?;
    if !args.output.quiet {
        print_summary(&summary, &out);
    }
    if let Some(m) = message {
        if status == RunStatus::Failed {
            bail!("{m}");
        }
        eprintln!("warning: {m}");
    }
    Ok(status)
}

/// The frames and the GIF a run writes as it goes.
struct Pictures<'a> {
    frames: Option<(usize, FrameFormat, PathBuf)>,
    gif: Option<(usize, Gif<'a>, Framing, Vec<Vec3>)>,
    radius: f64,
    name: String,
}

impl<'a> Pictures<'a> {
    fn new(
        args: &RunArgs,
        name: &str,
        out: &Path,
        gif_path: &'a Path,
        steps: usize,
        sim: &Stepper,
    ) -> Result<Self> {
        let frames = match args.frames {
            Some(every) => {
                let dir = out.join("frames");
                std::fs::create_dir_all(&dir)
                    .with_context(|| format!("{}: cannot create", dir.display()))?;
                args.format.write(
                    &dir.join(format!("boundary.{}", args.format.extension())),
                    &Frame::of_points(&sim.boundary().x),
                )?;
                Some((every, args.format, dir))
            }
            None => None,
        };
        let gif = if args.gif {
            let every = args.frames.unwrap_or((steps / 60).max(1));
            let framing = framing_of(
                View::Front,
                &sim.boundary().x,
                &sim.fluid().x,
                sim.scheme().gravity.norm(),
            );
            Some((
                every,
                Gif::create(gif_path, 80)?,
                framing,
                sim.boundary().x.clone(),
            ))
        } else {
            None
        };
        Ok(Self {
            frames,
            gif,
            radius: sim.scheme().particle_radius,
            name: name.to_string(),
        })
    }

    fn record(&mut self, sim: &Stepper) -> Result<()> {
        let step = sim.steps();
        if let Some((every, format, dir)) = &self.frames
            && step.is_multiple_of(*every)
        {
            format.write(&frame_path(dir, step, *format), &Frame::of_fluid(sim))?;
        }
        if let Some((every, gif, framing, boundary)) = &mut self.gif
            && step.is_multiple_of(*every)
        {
            let speed: Vec<f64> = sim.fluid().v.iter().map(|v| v.norm()).collect();
            let picture = Picture {
                fluid: &sim.fluid().x,
                speed: &speed,
                boundary,
                radius: self.radius,
                title: format!("{} step {step}, t = {:.3} s", self.name, sim.time()),
            };
            gif.push(&picture, framing)?;
        }
        Ok(())
    }
}

fn print_summary(s: &Summary, out: &Path) {
    let f = &s.figures;
    println!("{} with {}: {:?}", s.scene_name, s.solver.spec, s.status);
    println!(
        "  particles: {} fluid, {} boundary; {} steps, {:.4} s simulated",
        s.fluid_particles, s.boundary_particles, f.steps, f.simulated_time_s
    );
    println!(
        "  ms per step: mean {:.2}, median {:.2} (without {} warm-up steps); {:.0} ms per simulated s",
        f.mean_ms_per_step, f.median_ms_per_step, f.warmup_steps, f.ms_per_simulated_s
    );
    println!(
        "  split (mean ms): neighbour search {:.2}, local {:.2}, global {:.2}, other {:.2}",
        f.mean_neighbour_ms, f.mean_local_ms, f.mean_global_ms, f.mean_other_ms
    );
    println!(
        "  outer iterations per step {:.2} ({} steps at K_max), inner {:.2}",
        f.outer_iterations_per_step, f.steps_at_max_iterations, f.inner_iterations_per_step
    );
    println!(
        "  density error: mean {:.4}%, max {:.4}%; max speed {:.3} m/s; escaped {}",
        100.0 * f.density_error_mean,
        100.0 * f.density_error_max,
        f.max_speed_m_s,
        f.max_escaped
    );
    if let Some(rss) = s.peak_rss_mib {
        println!("  peak memory {rss:.1} MiB");
    }
    println!("  wrote {}/steps.csv and summary.json", out.display());
}
