//! `pfbench tune-rho`, the paper's procedure, as a sequential search of one-case plans: a
//! test step of the unaccelerated solver gives `rho_0 = ||e_K|| / ||e_K-1||`, then a
//! golden-section search around it on mean ms per step, a plan per evaluation.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Result, bail};
use pf_solvers::Registry;

use super::options::{OutputArgs, at_least_one};
use super::rho::{Search, golden_section, unaccelerated, with_rho};
use super::setup::Setup;
use super::sweep_rho::{RhoRuns, point};
use crate::execute::scene;
use crate::render::publish;
use crate::schema::SCHEMA_VERSION;
use crate::schema::case::TaskOutput;
use crate::schema::plan::{Case, Plan, SceneOverrides, SceneSource, Task};
use crate::schema::status::RunStatus;
use crate::schema::sweep::TuneReport;

/// Options of `pfbench tune-rho`.
#[derive(Clone, Debug, clap::Args)]
pub struct TuneArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The Chebyshev-accelerated solver; rho is added to its spec.
    #[arg(long, default_value = "chebyshev")]
    pub solver: String,
    /// Steps simulated (unaccelerated) before the test step.
    #[arg(long, default_value_t = 10)]
    pub probe_steps: usize,
    /// Outer iterations of the unaccelerated test step.
    #[arg(long, default_value_t = 30, value_parser = at_least_one)]
    pub probe_iterations: usize,
    /// Time steps per evaluation of the search.
    #[arg(long, default_value_t = 20, value_parser = at_least_one)]
    pub steps: usize,
    /// Steps of each evaluation left out of its mean.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Runs the search may spend.
    #[arg(long, default_value_t = 8, value_parser = at_least_one)]
    pub evaluations: usize,
    /// Threads, output directory, --force, --resume, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// What `tune-rho` did.
pub struct TuneOutcome {
    /// The report.
    pub report: TuneReport,
    /// The result directory.
    pub dir: PathBuf,
}

/// The test step's last finite increment ratio.
fn probe(args: &TuneArgs, setup: &mut Setup) -> Result<(f64, usize, String)> {
    let base = unaccelerated(&args.solver);
    let source = SceneSource::File(args.scene.clone());
    let label = format!("test step of {base}");
    let case = Case::simulate(
        "probe".into(),
        label,
        source,
        &base,
        args.probe_steps,
        setup.threads,
    )
    .with_task(Task::Probe {
        iterations: args.probe_iterations,
    });
    let results = setup.runner.run(&Plan::new("tune-rho", vec![case]))?;
    let Some(summary) = results.get("probe") else {
        bail!("interrupted during the test step");
    };
    if summary.status != RunStatus::Completed {
        bail!(
            "the test run with {base} did not complete: {}",
            summary.message.clone().unwrap_or_default()
        );
    }
    let ratio = match &summary.output {
        TaskOutput::Probe { ratios } => ratios.last().copied().filter(|r| r.is_finite()),
        _ => None,
    };
    let Some(ratio) = ratio else {
        bail!(
            "the test step gave no error ratio (it needs --probe-iterations of at least 3 and a moving fluid)"
        );
    };
    Ok((ratio, summary.fluid_particles, base))
}

/// Runs `pfbench tune-rho`.
pub fn tune_rho(args: &TuneArgs, registry: &Arc<Registry>) -> Result<TuneOutcome> {
    with_rho(registry, &args.solver, 0.5)?;
    let (scene, _) = scene::load(&SceneSource::File(args.scene.clone()))?;
    let mut setup = Setup::open(&args.output, &scene.name, "tune-rho", registry, None)?;
    let started = Instant::now();
    let (ratio, fluid_particles, probe_solver) = probe(args, &mut setup)?;
    let rho_0 = ratio.clamp(0.5, 0.995);
    let (lo, hi) = ((rho_0 - 0.1).max(0.5), (rho_0 + 0.05).min(0.995));
    let runs = RhoRuns {
        scene: &args.scene,
        steps: args.steps,
        warmup: args.warmup,
        threads: setup.threads,
        overrides: SceneOverrides::default(),
    };
    let mut evaluations = Vec::new();
    let Search { best, .. } = golden_section(lo, hi, args.evaluations, |rho| {
        let spec = with_rho(registry, &args.solver, rho)?;
        let id = format!("eval-{}-rho-{rho:.6}", evaluations.len() + 1);
        let case = runs.case(id.clone(), format!("rho = {rho:.4}"), &spec);
        let results = setup.runner.run(&Plan::new("tune-rho", vec![case]))?;
        let Some(summary) = results.get(&id) else {
            bail!("interrupted during the search");
        };
        let p = point(rho, &[summary]);
        let cost = match p.status {
            RunStatus::Completed => p.figures.mean_ms_per_step,
            _ => f64::NAN,
        };
        evaluations.push(p);
        Ok(cost)
    })?;
    let stepping_s = evaluations
        .iter()
        .map(|p| p.figures.mean_ms_per_step * p.figures.steps as f64 / 1e3)
        .filter(|s| s.is_finite())
        .sum();
    let report = TuneReport {
        schema_version: SCHEMA_VERSION,
        metadata: setup.metadata.clone(),
        scene_name: scene.name.clone(),
        fluid_particles,
        solver: args.solver.clone(),
        probe_solver,
        probe_ratio: ratio,
        rho_0,
        interval: vec![lo, hi],
        chosen_rho: best.1.is_finite().then_some(best.0),
        evaluations,
        stepping_s,
        total_s: started.elapsed().as_secs_f64(),
    };
    publish::tune(&setup.dir, &report)?;
    Ok(TuneOutcome {
        report,
        dir: setup.dir,
    })
}
