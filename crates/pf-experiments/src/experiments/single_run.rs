//! `pfbench run`: one simulation of a scene with one solver, as one case written straight
//! into its directory (`steps.csv` as it goes, `summary.json` at the end), with frames and a
//! GIF when asked.

use std::path::PathBuf;
use std::sync::Arc;

use pf_core::{StepRecord, Stepper};
use pf_scenes::format::{FormulationSpec, StopMeasureSpec};
use pf_solvers::Registry;

use super::defaults::default_solver;
use super::options::{BoundOptions, OutputOptions};
use crate::error::Result;
use crate::execute::case::{Env, execute};
use crate::execute::observer::Observer;
use crate::execute::recorder::{RecordOptions, Recorder};
use crate::execute::scene;
use crate::execute::solver::build_solver;
use pf_report::FrameFormat;
use pf_schema::CaseSummary;
use pf_schema::write_json;
use pf_schema::{Case, SceneOverrides, SceneSource, Stop};
use pf_schema::{create_result_dir, scratch_dir};

/// Options of `pfbench run`.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Scene file (JSON); without it, the built-in small dam break (about 5,000 particles).
    pub scene: Option<PathBuf>,
    /// Solver spec (see `pfbench solvers`); default: the scene's `solver`, else `diagonal`
    /// (selection) or `cg:precond=jacobi` (centered).
    pub solver: Option<String>,
    /// Override the scene's formulation (`selection` or `centered`).
    pub formulation: Option<FormulationSpec>,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    pub stop_on: Option<StopMeasureSpec>,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    pub bounds: BoundOptions,
    /// Number of time steps; default: the scene's `steps`.
    pub steps: Option<usize>,
    /// Exactly this many outer local/global passes per step, bypassing the scene's stop rule
    /// (tau = 0, K_max = PASSES), for a fixed cost per step; recorded in summary.json.
    pub passes: Option<usize>,
    /// Steps left out of the timing figures (they stay in steps.csv).
    pub warmup: usize,
    /// Write a frame of the fluid every this many steps (and the boundary once) to DIR/frames/.
    pub frames: Option<usize>,
    /// File format of the frames.
    pub format: FrameFormat,
    /// Write an animated GIF of the run (front view) to DIR/run.gif.
    pub gif: bool,
    /// Threads, output directory, --force, --quiet.
    pub output: OutputOptions,
}

/// What `pfbench run` did.
pub struct RunOutcome {
    /// Its summary (also in `dir/summary.json`).
    pub summary: CaseSummary,
    /// The run directory.
    pub dir: PathBuf,
}

/// The recorder, plus the line that says what is about to run.
struct Announce<'a> {
    recorder: Recorder<'a>,
    quiet: bool,
    name: String,
    what: String,
}

impl Observer for Announce<'_> {
    fn built(&mut self, stepper: &Stepper, build_s: f64) -> Result<()> {
        if !self.quiet {
            eprintln!(
                "{}: {} fluid and {} boundary particles (built in {build_s:.2} s), {}",
                self.name,
                stepper.fluid().len(),
                stepper.boundary().len(),
                self.what
            );
        }
        self.recorder.built(stepper, build_s)
    }

    fn step(&mut self, record: &StepRecord, stepper: &Stepper) -> Result<()> {
        self.recorder.step(record, stepper)
    }
}

/// Runs `pfbench run` with the solvers of `registry`.
pub fn run_single(args: &RunOptions, registry: &Arc<Registry>) -> Result<RunOutcome> {
    let source = args
        .scene
        .clone()
        .map_or(SceneSource::Builtin, SceneSource::File);
    let (mut scene, _) = scene::load(&source)?;
    if let Some(f) = args.formulation {
        scene.formulation = f;
    }
    let spec = args
        .solver
        .clone()
        .or_else(|| scene.solver.clone())
        .unwrap_or_else(|| default_solver(scene.formulation).to_string());
    build_solver(registry, &spec)?;
    let steps = args.steps.unwrap_or(scene.steps);
    let threads = args.output.thread_count();
    let stop = args.passes.map_or(Stop::Scene, Stop::Passes);
    let case = Case::simulate(
        "run".into(),
        scene.name.clone(),
        source,
        &spec,
        steps,
        threads,
    )
    .with_overrides(SceneOverrides {
        formulation: args.formulation,
        stop_measure: args.stop_on,
        max_correction: args.bounds.max_correction,
        max_speed_gain: args.bounds.max_speed_gain,
        ..SceneOverrides::default()
    })
    .with_warmup(args.warmup)
    .with_stop(stop);
    let dir = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| scratch_dir(&scene.name, &spec));
    create_result_dir(&dir, args.output.force)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()?;
    let passes = args.passes.map_or(String::new(), |p| {
        format!(", {p} outer passes per step (stop rule bypassed)")
    });
    let gif_path = dir.join("run.gif");
    let options = RecordOptions {
        frames: args.frames,
        format: args.format,
        gif: args.gif,
        steps,
    };
    let mut observer = Announce {
        recorder: Recorder::new(options, &dir, &gif_path, &scene.name),
        quiet: args.output.quiet,
        name: scene.name.clone(),
        what: format!("solver {spec}, {steps} steps, {threads} threads{passes}"),
    };
    let env = Env {
        registry,
        dir: &dir,
        needs: &[],
        pool: &pool,
        quiet: args.output.quiet,
        plain_progress: true,
        own_process: true,
    };
    let summary = execute(&case, &env, &mut observer)?;
    drop(observer);
    write_json(&dir.join("summary.json"), &summary)?;
    Ok(RunOutcome { summary, dir })
}
