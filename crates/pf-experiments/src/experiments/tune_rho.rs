//! `pfbench tune-rho`, the paper's procedure, as a sequential search of one-case plans: a
//! test step of the unaccelerated solver gives `rho_0 = ||e_K|| / ||e_K-1||`, then a
//! golden-section search around it on mean ms per step, a plan per evaluation.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::time::Instant;

use pf_solvers::Registry;

use super::options::OutputOptions;
use super::rho::{Search, golden_section, unaccelerated, with_rho};
use super::sweep_rho::{RhoRuns, point};
use crate::error::{Result, bail};
use crate::execute::runner::{Results, Runner};
use crate::execute::scene;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::tune_text;
use pf_schema::Metadata;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::TaskOutput;
use pf_schema::TuneReport;
use pf_schema::{Case, Plan, SceneOverrides, SceneSource, Task};

/// Options of `pfbench tune-rho`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TuneOptions {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The Chebyshev-accelerated solver; rho is added to its spec.
    pub solver: String,
    /// Steps simulated (unaccelerated) before the test step.
    pub probe_steps: usize,
    /// Outer iterations of the unaccelerated test step.
    pub probe_iterations: usize,
    /// Time steps per evaluation of the search.
    pub steps: usize,
    /// Steps of each evaluation left out of its mean.
    pub warmup: usize,
    /// Runs the search may spend.
    pub evaluations: usize,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// The test step's last finite increment ratio.
fn probe(args: &TuneOptions, threads: usize, runner: &mut Runner) -> Result<(f64, usize, String)> {
    let base = unaccelerated(&args.solver);
    let source = SceneSource::File(args.scene.clone());
    let label = format!("test step of {base}");
    let case = Case::simulate(
        "probe".into(),
        label,
        source,
        &base,
        args.probe_steps,
        threads,
    )
    .with_task(Task::Probe {
        iterations: args.probe_iterations,
    });
    let results = runner.run(&Plan::new("tune-rho", vec![case]))?;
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

/// The search: the test step, then a golden-section search of one-case plans.
fn search(args: &TuneOptions, context: &Context, runner: &mut Runner) -> Result<TuneReport> {
    let registry = &context.registry;
    let (scene, _) = scene::load(&SceneSource::File(args.scene.clone()))?;
    let started = Instant::now();
    let (ratio, fluid_particles, probe_solver) = probe(args, context.threads, runner)?;
    let rho_0 = ratio.clamp(0.5, 0.995);
    let (lo, hi) = ((rho_0 - 0.1).max(0.5), (rho_0 + 0.05).min(0.995));
    let runs = RhoRuns {
        scene: &args.scene,
        steps: args.steps,
        warmup: args.warmup,
        threads: context.threads,
        overrides: SceneOverrides::default(),
    };
    let mut evaluations = Vec::new();
    let Search { best, .. } = golden_section(lo, hi, args.evaluations, |rho| {
        let spec = with_rho(registry, &args.solver, rho)?;
        let id = format!("eval-{}-rho-{rho:.6}", evaluations.len() + 1);
        let case = runs.case(id.clone(), format!("rho = {rho:.4}"), &spec);
        let results = runner.run(&Plan::new("tune-rho", vec![case]))?;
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
        metadata: context.metadata.clone(),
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
    Ok(report)
}

/// `pfbench tune-rho`: rho chosen the paper's way, by a sequential search.
pub(crate) struct TuneRho;

impl Experiment for TuneRho {
    type Options = TuneOptions;
    type Report = TuneReport;

    fn name(&self) -> &'static str {
        "tune-rho"
    }

    fn report_file(&self) -> &'static str {
        "tune.json"
    }

    fn output<'a>(&self, options: &'a mut TuneOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &TuneOptions, registry: &Registry) -> Result<String> {
        with_rho(registry, &args.solver, 0.5)?;
        Ok(scene::load(&SceneSource::File(args.scene.clone()))?.0.name)
    }

    fn plan(&self, _args: &TuneOptions, _context: &Context) -> Result<Planned> {
        bail!(
            "tune-rho plans each round of its search from the results of the one before, so \
             it cannot be planned ahead; run it on one machine, or plan a sweep-rho"
        )
    }

    fn collect(&self, _: &TuneOptions, _: &Context, _: &Results) -> Result<TuneReport> {
        bail!("tune-rho is never planned, so there is no plan of it to collect")
    }

    fn run(
        &self,
        args: &TuneOptions,
        context: &Context,
        runner: &mut Runner,
    ) -> Result<TuneReport> {
        search(args, context, runner)
    }

    fn metadata<'a>(&self, report: &'a TuneReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &TuneReport) -> String {
        tune_text(report)
    }
}
