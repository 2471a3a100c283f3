//! `pfbench sweep-rho` as a plan and a collector (the paper's Figure 4): mean time per step
//! of the first N steps against Chebyshev's rho, a case per rho and one with `rho=auto`; or
//! against any other numeric parameter of the solver's last part (`--param S`, `m`, `gate`).

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_solvers::Registry;

use pf_scenes::format::StopMeasureSpec;

use super::diff::{Keyed, Sides, match_rows, timing};
use super::options::{Grid, OutputOptions, parse_grid};
use super::rho::{argmin, with_param, with_rho_text};
use super::stats::{machines, timing_of};
use crate::error::{ExperimentError, Result, bail};
use crate::execute::runner::Results;
use crate::execute::scene;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::Chart;
use pf_report::{sweep_charts, sweep_rows, sweep_text};
use pf_schema::CaseSummary;
use pf_schema::Metadata;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::write_csv;
use pf_schema::{Case, Plan, SceneOverrides, SceneSource};
use pf_schema::{DiffReport, DiffSide};
use pf_schema::{SweepBest, SweepPoint, SweepReport};

/// Options of `pfbench sweep-rho`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepOptions {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The values, `FROM:TO:STEP` (both ends included); for rho, by default 0.80:0.99:0.01.
    pub values: Option<Grid>,
    /// The parameter swept, of the solver's last part (the accelerator if there is one).
    pub param: String,
    /// The solver; the parameter is added to its spec.
    pub solver: String,
    /// What the outer stop rule measures: `increment` (the paper's) or `residual` (the plain
    /// map's fixed-point residual; the same bound for every accelerator).
    pub stop_on: Option<StopMeasureSpec>,
    /// Time steps per run (the mean is over these, after the warm-up).
    pub steps: usize,
    /// Steps left out of the timing figures.
    pub warmup: usize,
    /// Trials per value, interleaved (every value once, then again, ...); the sweep's figure
    /// is the median over them.
    pub repeat: usize,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// A sweep's point from its cases' summaries (the first trial's figures, every trial's
/// mean ms per step).
pub(crate) fn point(value: f64, trials: &[&CaseSummary]) -> SweepPoint {
    let s = trials[0];
    SweepPoint {
        value,
        spec: s.case.as_ref().map_or(String::new(), |c| c.solver.clone()),
        status: s.status,
        message: s.message.clone(),
        figures: s.figures.clone(),
        timing: Some(timing_of(trials)),
    }
}

/// The summaries of the trials that ran, trial `k` being case `id(k)`.
fn trials(results: &Results, id: impl Fn(usize) -> String, repeat: usize) -> Vec<&CaseSummary> {
    (0..repeat).filter_map(|k| results.get(&id(k))).collect()
}

/// How the sweep and the search run each value.
pub(crate) struct RhoRuns<'a> {
    /// The scene file.
    pub scene: &'a std::path::Path,
    /// Steps per run.
    pub steps: usize,
    /// Warm-up steps left out of the timings.
    pub warmup: usize,
    /// Worker threads.
    pub threads: usize,
    /// What every run changes in the scene.
    pub overrides: SceneOverrides,
}

impl RhoRuns<'_> {
    /// The case running `spec`, labelled `label`.
    pub(crate) fn case(&self, id: String, label: String, spec: &str) -> Case {
        let scene = SceneSource::File(self.scene.into());
        Case::simulate(id, label, scene, spec, self.steps, self.threads)
            .with_warmup(self.warmup)
            .with_overrides(self.overrides)
    }
}

/// The rho values of Figure 4.
const DEFAULT_RHO: &str = "0.80:0.99:0.01";

/// The case id of trial `k` of `name = value` (`rho-0.9250-r0`).
fn point_id(name: &str, value: f64, k: usize) -> String {
    pf_schema::path_safe(&format!("{name}-{value:.4}-r{k}"))
}

/// `pfbench sweep-rho`: mean time per step against Chebyshev's rho (the paper's Figure 4)
/// or another parameter of the solver's last part.
pub(crate) struct SweepRho;

/// The swept values with their solver specs.
type Specs = Vec<(f64, String)>;

/// The swept values with their solver specs, and the `rho=auto` spec (rho only).
fn specs(args: &SweepOptions, registry: &Registry) -> Result<(Specs, Option<String>)> {
    let name = args.param.as_str();
    let values = match (&args.values, name) {
        (Some(Grid(v)), _) => v.clone(),
        (None, "rho") => parse_grid(DEFAULT_RHO).map_err(ExperimentError::Invalid)?.0,
        (None, _) => bail!("--values: give the values of {name} (FROM:TO:STEP)"),
    };
    let specs: Vec<(f64, String)> = values
        .iter()
        .map(|&v| {
            let value = v.to_string();
            let spec = match name {
                "rho" => with_rho_text(registry, &args.solver, &value)?,
                _ => with_param(registry, &args.solver, name, &value)?,
            };
            Ok((v, spec))
        })
        .collect::<Result<_>>()?;
    let auto_spec = match name {
        "rho" => Some(with_rho_text(registry, &args.solver, "auto")?),
        _ => None,
    };
    Ok((specs, auto_spec))
}

impl Experiment for SweepRho {
    type Options = SweepOptions;
    type Report = SweepReport;

    fn name(&self) -> &'static str {
        "sweep-rho"
    }

    fn report_file(&self) -> &'static str {
        "sweep.json"
    }

    fn output<'a>(&self, options: &'a mut SweepOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &SweepOptions, registry: &Registry) -> Result<String> {
        let (scene, _) = scene::load(&SceneSource::File(args.scene.clone()))?;
        specs(args, registry)?;
        Ok(scene.name)
    }

    fn plan(&self, args: &SweepOptions, context: &Context) -> Result<Planned> {
        let (specs, auto_spec) = specs(args, &context.registry)?;
        let name = args.param.as_str();
        let runs = RhoRuns {
            scene: &args.scene,
            steps: args.steps,
            warmup: args.warmup,
            threads: context.threads,
            overrides: SceneOverrides {
                stop_measure: args.stop_on,
                ..SceneOverrides::default()
            },
        };
        let mut cases: Vec<Case> = Vec::new();
        for k in 0..args.repeat {
            for (v, spec) in &specs {
                let case = runs.case(point_id(name, *v, k), format!("{name} = {v:.4}"), spec);
                cases.push(case.with_repeat(k));
            }
            if let Some(auto) = &auto_spec {
                let case = runs.case(format!("rho-auto-r{k}"), "rho = auto".into(), auto);
                cases.push(case.with_repeat(k));
            }
        }
        Ok(Plan::new("sweep-rho", cases).into())
    }

    fn collect(
        &self,
        args: &SweepOptions,
        context: &Context,
        results: &Results,
    ) -> Result<SweepReport> {
        let (specs, _) = specs(args, &context.registry)?;
        Ok(collect(args, &specs, results, &context.metadata))
    }

    fn metadata<'a>(&self, report: &'a SweepReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &SweepReport) -> String {
        sweep_text(report)
    }

    fn charts(&self, report: &SweepReport) -> Vec<Chart> {
        sweep_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &SweepReport) -> Result<usize> {
        write_csv(&dir.join("sweep.csv"), sweep_rows(report))?;
        Ok(1)
    }

    fn diff(&self, old: &SweepReport, new: &SweepReport) -> Option<DiffReport> {
        let side = |r: &SweepReport| {
            let points = r
                .points
                .iter()
                .map(|p| keyed(r, p, format!("{:.4}", p.value)));
            let auto = r.auto.iter().map(|p| keyed(r, p, "auto".to_string()));
            Sides {
                rows: points.chain(auto).collect(),
                metadata: r.metadata.clone(),
            }
        };
        Some(match_rows(&new.param, side(old), side(new)))
    }
}

/// A point of a sweep as a diff row's side, its value printed as `setting`.
fn keyed(report: &SweepReport, p: &SweepPoint, setting: String) -> Keyed {
    let spread = p.timing.as_ref().map(|t| &t.mean_ms_per_step);
    let (ms_per_step, ms_low, ms_high, trials) = timing(spread, p.figures.mean_ms_per_step);
    let artifacts = p.message.iter().cloned().collect();
    Keyed {
        scene: report.scene_name.clone(),
        solver: report.solver.clone(),
        setting,
        side: DiffSide {
            ms_per_step,
            ms_low,
            ms_high,
            trials,
            outer_iterations_per_step: p.figures.outer_iterations_per_step,
            steps_at_max_iterations: p.figures.steps_at_max_iterations,
            density_error_mean: p.figures.density_error_mean,
            artifacts,
        },
    }
}

fn collect(
    args: &SweepOptions,
    specs: &[(f64, String)],
    results: &Results,
    metadata: &Metadata,
) -> SweepReport {
    let name = args.param.as_str();
    let points: Vec<SweepPoint> = specs
        .iter()
        .map(|(v, _)| (v, trials(results, |k| point_id(name, *v, k), args.repeat)))
        .filter(|(_, t)| !t.is_empty())
        .map(|(v, t)| point(*v, &t))
        .collect();
    let auto = Some(trials(results, |k| format!("rho-auto-r{k}"), args.repeat))
        .filter(|t| !t.is_empty())
        .map(|t| point(t[0].figures.rho_mean.unwrap_or(f64::NAN), &t));
    let costs: Vec<f64> = points
        .iter()
        .map(|p| match p.status {
            RunStatus::Completed => p.ms_per_step(),
            _ => f64::NAN,
        })
        .collect();
    let timed_on = machines(results.done.iter().map(|(_, s)| s));
    let best = argmin(&costs)
        .filter(|_| timed_on.len() <= 1)
        .map(|k| SweepBest {
            value: points[k].value,
            mean_ms_per_step: points[k].ms_per_step(),
            outer_iterations_per_step: points[k].figures.outer_iterations_per_step,
        });
    let first = results.done.first().map(|(_, s)| s);
    SweepReport {
        schema_version: SCHEMA_VERSION,
        metadata: metadata.clone(),
        scene_name: first.map_or(String::new(), |s| s.scene_name.clone()),
        scene_file: args.scene.display().to_string(),
        fluid_particles: first.map_or(0, |s| s.fluid_particles),
        solver: args.solver.clone(),
        param: args.param.clone(),
        steps: args.steps,
        warmup: args.warmup,
        repeat: args.repeat,
        points,
        best,
        auto,
        machines: timed_on,
        scene: first.map_or(serde_json::Value::Null, |s| s.scene.clone()),
    }
}
