//! `pfbench bank` as a plan and a collector (docs/design.md §5.13): each scene run once
//! with a robust solver, its complete start-of-step state saved at chosen simulated times,
//! and a manifest (`bank.json`) of the states with their hashes. A solver's own state
//! (adaptive rho's estimate, warm starts) is not saved: every step taken from a bank state
//! starts it fresh.

use std::path::PathBuf;

use crate::error::{Result, bail};
use serde::{Deserialize, Serialize};

use super::defaults::reference_solver;
use super::options::OutputOptions;
use crate::execute::runner::{Results, case_dir};
use crate::execute::scene;
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::bank_markdown;
use pf_scenes::Scene;
use pf_schema::{BankReport, BankScene, BankState, Metadata, SCHEMA_VERSION, TaskOutput};
use pf_schema::{Case, Plan, SceneSource, Task, path_safe};
use pf_solvers::Registry;

/// The times of a bank when none are given: calm fall, first impact, the wave at the far
/// wall, splash and settling of the paper's scenes (s).
pub const BANK_TIMES: &[f64] = &[0.05, 0.15, 0.3, 0.5, 0.75, 1.0, 1.5, 2.0];

/// Options of `pfbench bank`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BankOptions {
    /// Scene files (JSON); none: the built-in small dam break.
    pub scenes: Vec<PathBuf>,
    /// The simulated times of the states (s), ascending.
    pub times: Vec<f64>,
    /// The solver that runs the scenes; default: the formulation's exact solve.
    pub solver: Option<String>,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// A scene of the bank, loaded.
struct Banked {
    source: SceneSource,
    scene: Scene,
    solver: String,
}

fn load(args: &BankOptions, registry: &Registry) -> Result<Vec<Banked>> {
    if args.times.is_empty() || args.times.windows(2).any(|w| w[1] <= w[0]) {
        bail!("--times: give one or more times in ascending order");
    }
    if args.times.iter().any(|t| !t.is_finite() || *t < 0.0) {
        bail!("--times: every time must be a finite number >= 0");
    }
    let sources: Vec<SceneSource> = match args.scenes.is_empty() {
        true => vec![SceneSource::Builtin],
        false => args.scenes.iter().cloned().map(SceneSource::File).collect(),
    };
    let mut banked = Vec::new();
    for source in sources {
        let (scene, file) = scene::load(&source)?;
        if let Some(mesh) = pf_scenes::world::mesh_files(&scene).first() {
            bail!(
                "{}: reads the mesh file {}; a bank state embeds its scene, which can only \
                 name built-in meshes",
                file.unwrap_or_default(),
                mesh.display()
            );
        }
        let solver = args
            .solver
            .clone()
            .unwrap_or_else(|| reference_solver(scene.formulation).to_string());
        check_specs(registry, "--solver", [&solver])?;
        banked.push(Banked {
            source,
            scene,
            solver,
        });
    }
    Ok(banked)
}

fn case_id(scene: &Scene) -> String {
    path_safe(&format!("bank-{}", scene.name))
}

/// More steps than any bank run takes: the run ends at the last time.
const STEP_CAP: usize = 10_000_000;

fn plan(args: &BankOptions, banked: &[Banked], threads: usize) -> Plan {
    let last = args.times.last().copied();
    let cases = banked
        .iter()
        .map(|b| {
            let label = format!("bank of {} with {}", b.scene.name, b.solver);
            let mut case = Case::simulate(
                case_id(&b.scene),
                label,
                b.source.clone(),
                &b.solver,
                STEP_CAP,
                threads,
            )
            .with_task(Task::Bank {
                times: args.times.clone(),
            });
            case.until_time_s = last;
            case
        })
        .collect();
    Plan::new("bank", cases)
}

/// `pfbench bank`: start states saved from one run per scene.
pub(crate) struct Bank;

impl Experiment for Bank {
    type Options = BankOptions;
    type Report = BankReport;

    fn name(&self) -> &'static str {
        "bank"
    }

    fn report_file(&self) -> &'static str {
        "bank.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("bank.md")
    }

    fn output<'a>(&self, options: &'a mut BankOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &BankOptions, registry: &Registry) -> Result<String> {
        let banked = load(args, registry)?;
        Ok(format!("bank-{}", banked[0].scene.name))
    }

    fn plan(&self, args: &BankOptions, context: &Context) -> Result<Planned> {
        let banked = load(args, &context.registry)?;
        Ok(plan(args, &banked, context.threads).into())
    }

    fn collect(
        &self,
        args: &BankOptions,
        context: &Context,
        results: &Results,
    ) -> Result<BankReport> {
        let banked = load(args, &context.registry)?;
        let scenes = banked
            .iter()
            .map(|b| {
                let id = case_id(&b.scene);
                let summary = results.get(&id);
                let states = match summary.map(|s| &s.output) {
                    Some(TaskOutput::Bank { states }) => states
                        .iter()
                        .map(|s| in_bank(s, &id))
                        .collect::<Result<_>>()?,
                    _ => Vec::new(),
                };
                let missing = states.len() < args.times.len();
                Ok(BankScene {
                    scene_name: b.scene.name.clone(),
                    scene_file: summary.and_then(|s| s.scene_file.clone()),
                    solver: b.solver.clone(),
                    states,
                    message: summary
                        .and_then(|s| s.message.clone())
                        .or_else(|| missing.then(|| "the run did not reach every time".into())),
                })
            })
            .collect::<Result<_>>()?;
        Ok(BankReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            times_s: args.times.clone(),
            scenes,
        })
    }

    fn metadata<'a>(&self, report: &'a BankReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &BankReport) -> String {
        bank_markdown(report)
    }
}

/// A case's state with its file named from the bank's directory.
fn in_bank(state: &BankState, id: &str) -> Result<BankState> {
    let file = case_dir(std::path::Path::new(""), id).join(&state.file);
    let Some(file) = file.to_str() else {
        bail!("case {id}: its state file's name is not UTF-8");
    };
    Ok(BankState {
        file: file.to_string(),
        ..state.clone()
    })
}
