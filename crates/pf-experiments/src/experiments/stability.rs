//! `pfbench stability` as a plan and a collector: every scene of a suite directory with
//! every solver, in each formulation, plus a grid of accelerator parameters (Chebyshev's,
//! then Anderson's history) on the suite's `base.json`; a verdict per run (stable, degraded, diverged, failed) from its steps. No run
//! can stop the suite: a diverged or failed run is recorded and the next runs.

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_scenes::format::FormulationSpec;
use pf_solvers::Registry;

use super::blow_up::{BLOW_UP_FACTOR, characteristic_speed};
use super::options::{BoundOptions, OutputOptions, parse_formulation, split_specs};
use super::verdict::{KmaxRule, judge};
use crate::error::{ExperimentError, Result, bail};
use crate::execute::runner::{Results, case_dir};
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::Chart;
use pf_report::{matrix_markdown, stability_charts, stability_markdown, stability_rows};
use pf_schema::Metadata;
use pf_schema::SCHEMA_VERSION;
use pf_schema::path_safe;
use pf_schema::read_steps;
use pf_schema::write_csv;
use pf_schema::{Case, Plan, SceneOverrides, SceneSource};
use pf_schema::{CaseInfo, StabilityBounds, StabilityReport, StabilityResult};

/// The solvers a suite runs by default: every backend, Chebyshev with a fixed and with an
/// adaptive rho, and Anderson.
pub const STABILITY_SOLVERS: &str =
    "diagonal,cg,cg-1,jacobi,jacobi-1,ldlt,chebyshev,chebyshev:rho=adaptive,jacobi-1+anderson";

/// The Chebyshev part of the parameter grid run on the suite's `base.json`: rho.
pub(crate) const GRID_RHO: [&str; 4] = ["0.9", "0.99", "0.999", "0.9999"];
/// The grid's schedules.
pub(crate) const GRID_SCHEDULE: [&str; 2] = ["golub-varga", "wscg"];
/// The grid's delays.
pub(crate) const GRID_S: [&str; 3] = ["0", "5", "10"];
/// The grid's under-relaxations.
pub(crate) const GRID_GAMMA: [&str; 2] = ["0.6", "1"];
/// The Anderson histories of the grid.
pub(crate) const GRID_ANDERSON_M: [&str; 4] = ["1", "3", "5", "10"];

/// Options of `pfbench stability`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityOptions {
    /// The suite: a directory of scene files (the accelerator grid runs on its base.json).
    pub suite: PathBuf,
    /// Solver specs, comma-separated (as for `compare`).
    pub solvers: String,
    /// Formulations to run every case in, comma-separated.
    pub formulations: String,
    /// Steps per run; default: each scene's `steps`.
    pub steps: Option<usize>,
    /// Leave out the accelerator parameter grid.
    pub no_grid: bool,
    /// Bound on the mean density error over the second half of a run (fraction of rho0).
    pub max_density_error: f64,
    /// Largest share of steps at `K_max` of a stable run.
    pub max_kmax_share: f64,
    /// The correction and speed-gain bounds (off by default, the paper's method).
    pub bounds: BoundOptions,
    /// Threads, output directory, --force, --quiet.
    pub output: OutputOptions,
}

/// The formulations of a comma-separated list.
pub(crate) fn parse_formulations(text: &str) -> Result<Vec<FormulationSpec>> {
    text.split(',')
        .map(|f| {
            parse_formulation(f.trim())
                .map_err(|e| ExperimentError::Invalid(format!("--formulations: {e}")))
        })
        .collect()
}

fn suite_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(ExperimentError::io(dir, "cannot read the suite directory"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no scene files (*.json) in the suite", dir.display());
    }
    Ok(files)
}

/// Every spec of the grid: Chebyshev's parameters, then Anderson's history.
pub(crate) fn grid_specs() -> Vec<String> {
    let mut specs = Vec::new();
    for rho in GRID_RHO {
        for schedule in GRID_SCHEDULE {
            for s in GRID_S {
                for gamma in GRID_GAMMA {
                    specs.push(format!(
                        "chebyshev:rho={rho},schedule={schedule},S={s},gamma={gamma}"
                    ));
                }
            }
        }
    }
    specs.extend(GRID_ANDERSON_M.map(|m| format!("jacobi-1+anderson:m={m}")));
    specs
}

/// A scene of the suite, loaded.
struct SuiteCase {
    name: String,
    file: PathBuf,
    steps: usize,
    blow_up_speed: f64,
}

fn load_suite(args: &StabilityOptions, bounds: &StabilityBounds) -> Result<Vec<SuiteCase>> {
    suite_files(&args.suite)?
        .into_iter()
        .map(|file| {
            let name = file
                .file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned());
            let scene = pf_scenes::load(&file)?;
            let steps = args.steps.unwrap_or(scene.steps);
            let blow_up_speed = bounds.blow_up_factor * characteristic_speed(&scene);
            Ok(SuiteCase {
                name,
                file,
                steps,
                blow_up_speed,
            })
        })
        .collect()
}

fn case_id(case: &str, formulation: FormulationSpec, spec: &str) -> String {
    path_safe(&format!("{case}-{}-{spec}", formulation.name()))
}

/// Every case x formulation x solver, the grid after the solvers on `base`.
fn plan(
    args: &StabilityOptions,
    suite: &[SuiteCase],
    formulations: &[FormulationSpec],
    solvers: &[String],
    threads: usize,
) -> Plan {
    let mut cases = Vec::new();
    for c in suite {
        let grid = match c.name == "base" && !args.no_grid {
            true => grid_specs(),
            false => Vec::new(),
        };
        for &f in formulations {
            for spec in solvers.iter().chain(&grid) {
                let label = format!("{} {} {spec}", c.name, f.name());
                let source = SceneSource::File(c.file.clone());
                let case = Case::simulate(
                    case_id(&c.name, f, spec),
                    label,
                    source,
                    spec,
                    c.steps,
                    threads,
                )
                .with_overrides(SceneOverrides {
                    formulation: Some(f),
                    max_correction: args.bounds.max_correction,
                    max_speed_gain: args.bounds.max_speed_gain,
                    ..SceneOverrides::default()
                });
                cases.push(case);
            }
        }
    }
    Plan::new("stability", cases)
}

/// `pfbench stability`: every solver through the stability suite, a verdict per case.
pub(crate) struct Stability;

/// The verdicts' bounds of `args`.
fn bounds(args: &StabilityOptions) -> StabilityBounds {
    StabilityBounds {
        max_density_error: args.max_density_error,
        max_kmax_share: args.max_kmax_share,
        blow_up_factor: BLOW_UP_FACTOR,
    }
}

/// The suite, the solvers (checked in `registry`) and the formulations of `args`.
fn checked(
    args: &StabilityOptions,
    registry: &Registry,
) -> Result<(Vec<SuiteCase>, Vec<String>, Vec<FormulationSpec>)> {
    let suite = load_suite(args, &bounds(args))?;
    let solvers = split_specs(&args.solvers);
    check_specs(registry, "--solvers", &solvers)?;
    let formulations = parse_formulations(&args.formulations)?;
    Ok((suite, solvers, formulations))
}

impl Experiment for Stability {
    type Options = StabilityOptions;
    type Report = StabilityReport;

    fn name(&self) -> &'static str {
        "stability"
    }

    fn report_file(&self) -> &'static str {
        "stability.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("stability.md")
    }

    fn output<'a>(&self, options: &'a mut StabilityOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &StabilityOptions, registry: &Registry) -> Result<String> {
        checked(args, registry)?;
        Ok("suite".to_string())
    }

    fn plan(&self, args: &StabilityOptions, context: &Context) -> Result<Planned> {
        let (suite, solvers, formulations) = checked(args, &context.registry)?;
        Ok(plan(args, &suite, &formulations, &solvers, context.threads).into())
    }

    fn collect(
        &self,
        args: &StabilityOptions,
        context: &Context,
        results: &Results,
    ) -> Result<StabilityReport> {
        let (suite, solvers, formulations) = checked(args, &context.registry)?;
        let mut report = StabilityReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            suite: args.suite.display().to_string(),
            bounds: bounds(args),
            max_correction: args.bounds.max_correction,
            max_speed_gain: args.bounds.max_speed_gain,
            solvers: solvers.clone(),
            formulations: formulations.iter().map(|f| f.name().to_string()).collect(),
            cases: Vec::new(),
            results: Vec::new(),
            grid: Vec::new(),
        };
        for c in &suite {
            collect_case(
                &context.dir,
                c,
                &formulations,
                &solvers,
                results,
                &mut report,
            )?;
        }
        Ok(report)
    }

    fn metadata<'a>(&self, report: &'a StabilityReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &StabilityReport) -> String {
        stability_markdown(report)
    }

    fn printed(&self, report: &StabilityReport) -> String {
        matrix_markdown(report)
    }

    fn charts(&self, report: &StabilityReport) -> Vec<Chart> {
        stability_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &StabilityReport) -> Result<usize> {
        write_csv(&dir.join("stability.csv"), stability_rows(report))?;
        Ok(1)
    }
}

/// Judges the runs of one suite case into `report`.
fn collect_case(
    dir: &Path,
    c: &SuiteCase,
    formulations: &[FormulationSpec],
    solvers: &[String],
    results: &Results,
    report: &mut StabilityReport,
) -> Result<()> {
    let mut fluid_particles = 0;
    let mut ran = false;
    for &f in formulations {
        for spec in solvers.iter().chain(&grid_specs()) {
            let id = case_id(&c.name, f, spec);
            let Some(summary) = results.get(&id) else {
                continue;
            };
            ran = true;
            fluid_particles = fluid_particles.max(summary.fluid_particles);
            let steps_csv = format!("cases/{id}/steps.csv");
            let rows = read_steps(&case_dir(dir, &id).join("steps.csv")).unwrap_or_default();
            let (verdict, reason, late, share) = judge(
                summary.status,
                summary.message.as_deref(),
                &rows,
                &summary.figures,
                &report.bounds,
                c.blow_up_speed,
                KmaxRule::Counted,
            );
            let result = StabilityResult {
                case: c.name.clone(),
                formulation: f.name().to_string(),
                solver: spec.clone(),
                verdict,
                reason,
                late_density_error: late,
                kmax_share: share,
                figures: summary.figures.clone(),
                steps_csv,
            };
            match solvers.contains(spec) {
                true => report.results.push(result),
                false => report.grid.push(result),
            }
        }
    }
    if ran {
        report.cases.push(CaseInfo {
            name: c.name.clone(),
            file: c.file.display().to_string(),
            fluid_particles,
            steps: c.steps,
            blow_up_speed: c.blow_up_speed,
        });
    }
    Ok(())
}
