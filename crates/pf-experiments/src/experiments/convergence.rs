//! `pfbench convergence` as a plan and a collector: error against run time inside one time
//! step, as Wang 2015 plots it. A first case runs K steps with the reference solver and
//! iterates the next step to a tight tau (the fixed point `X*`); then a case per solver runs
//! the same K steps and exactly N outer iterations of the next, each logged with its wall
//! time and `max_j |X_j(k) - X*_j| / d` (the logging itself not timed).

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_scenes::Scene;
use pf_scenes::format::RelaxationSpec;
use pf_solvers::Registry;

use super::defaults::reference_solver;
use super::options::{OutputOptions, split_specs};
use crate::error::{Result, bail};
use crate::execute::runner::Results;
use crate::execute::scene;
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::Chart;
use pf_report::{convergence_charts, convergence_markdown, convergence_rows};
use pf_schema::Metadata;
use pf_schema::SCHEMA_VERSION;
use pf_schema::TaskOutput;
use pf_schema::path_safe;
use pf_schema::write_csv;
use pf_schema::{Case, Plan, SceneOverrides, SceneSource, Task};
use pf_schema::{ConvergenceReport, Curve, FixedPoint};

/// Options of `pfbench convergence`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ConvergenceOptions {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// Study the step after this many steps of the reference solver.
    pub step: usize,
    /// Solver specs, comma-separated (as for `compare`).
    pub solvers: String,
    /// Outer iterations each solver runs in the studied step.
    pub iterations: usize,
    /// The reference solver; default: `diagonal` for selection, `ldlt` for centered.
    pub reference: Option<String>,
    /// tau of the reference fixed point.
    pub reference_tau: f64,
    /// `K_max` of the reference fixed point.
    pub reference_iterations: usize,
    /// Override the scene's local-projection relaxation (`none` or `neighbor_count`).
    pub relaxation: Option<RelaxationSpec>,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

const FIXED_POINT_ID: &str = "fixed-point";

fn plan(args: &ConvergenceOptions, reference: &str, solvers: &[String], threads: usize) -> Plan {
    let source = SceneSource::File(args.scene.clone());
    let overrides = SceneOverrides {
        relaxation: args.relaxation,
        ..SceneOverrides::default()
    };
    let case = |id: String, label: String, spec: &str, task: Task| {
        Case::simulate(id, label, source.clone(), spec, args.step, threads)
            .with_overrides(overrides)
            .with_task(task)
    };
    let mut cases = vec![case(
        FIXED_POINT_ID.into(),
        format!("fixed point of step {} with {reference}", args.step + 1),
        reference,
        Task::FixedPoint {
            tau: args.reference_tau,
            max_iterations: args.reference_iterations,
        },
    )];
    for spec in solvers {
        let task = Task::Iterates {
            lead_solver: reference.to_string(),
            iterations: args.iterations,
        };
        let id = path_safe(&format!("iterates-{spec}"));
        cases.push(
            case(id, format!("{spec} in step {}", args.step + 1), spec, task)
                .with_needs(vec![FIXED_POINT_ID.into()]),
        );
    }
    Plan::new("convergence", cases)
}

/// `pfbench convergence`: error against run time inside one time step, per solver.
pub(crate) struct Convergence;

/// The scene, the solvers and the reference solver of `args`, checked in `registry`.
fn checked(args: &ConvergenceOptions, registry: &Registry) -> Result<(Scene, Vec<String>, String)> {
    let (scene, _) = scene::load(&SceneSource::File(args.scene.clone()))?;
    let solvers = split_specs(&args.solvers);
    if solvers.is_empty() {
        bail!("--solvers: no solver given");
    }
    check_specs(registry, "--solvers", &solvers)?;
    if args.reference_tau.is_nan() || args.reference_tau < 0.0 {
        bail!("--reference-tau: must be a number >= 0");
    }
    let reference = args
        .reference
        .clone()
        .unwrap_or_else(|| reference_solver(scene.formulation).to_string());
    check_specs(registry, "--reference", [&reference])?;
    Ok((scene, solvers, reference))
}

impl Experiment for Convergence {
    type Options = ConvergenceOptions;
    type Report = ConvergenceReport;

    fn name(&self) -> &'static str {
        "convergence"
    }

    fn report_file(&self) -> &'static str {
        "convergence.json"
    }

    fn output<'a>(&self, options: &'a mut ConvergenceOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &ConvergenceOptions, registry: &Registry) -> Result<String> {
        Ok(checked(args, registry)?.0.name)
    }

    fn plan(&self, args: &ConvergenceOptions, context: &Context) -> Result<Planned> {
        let (_, solvers, reference) = checked(args, &context.registry)?;
        Ok(plan(args, &reference, &solvers, context.threads).into())
    }

    fn collect(
        &self,
        args: &ConvergenceOptions,
        context: &Context,
        results: &Results,
    ) -> Result<ConvergenceReport> {
        let (scene, _, reference) = checked(args, &context.registry)?;
        let Some(fixed) = results.get(FIXED_POINT_ID) else {
            bail!("interrupted before the fixed point was found");
        };
        let TaskOutput::FixedPoint {
            iterations,
            last_increment_d,
            status,
        } = &fixed.output
        else {
            bail!(
                "the run to step {} or its fixed point did not complete: {}",
                args.step,
                fixed.message.clone().unwrap_or_default()
            );
        };
        let curves = results
            .done
            .iter()
            .filter(|(c, _)| c.id != FIXED_POINT_ID)
            .map(|(_, s)| s)
            .filter_map(|s| match (&s.output, &s.solver) {
                (TaskOutput::Iterates { points, message }, Some(solver)) => Some(Curve {
                    solver: solver.clone(),
                    message: message.clone(),
                    points: points.clone(),
                }),
                _ => None,
            })
            .collect();
        let report = ConvergenceReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            scene_name: scene.name.clone(),
            scene_file: args.scene.display().to_string(),
            fluid_particles: fixed.fluid_particles,
            step: args.step,
            iterations: args.iterations,
            reference: FixedPoint {
                solver: reference,
                tau: args.reference_tau,
                max_iterations: args.reference_iterations,
                iterations: *iterations,
                last_increment_d: *last_increment_d,
                status: *status,
            },
            curves,
        };
        Ok(report)
    }

    fn metadata<'a>(&self, report: &'a ConvergenceReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &ConvergenceReport) -> String {
        convergence_markdown(report)
    }

    fn printed(&self, _report: &ConvergenceReport) -> String {
        String::new()
    }

    fn charts(&self, report: &ConvergenceReport) -> Vec<Chart> {
        convergence_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &ConvergenceReport) -> Result<usize> {
        write_csv(&dir.join("convergence.csv"), convergence_rows(report))?;
        Ok(1)
    }
}
