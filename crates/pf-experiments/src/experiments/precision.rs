//! `pfbench precision` as a plan and a collector (docs/design.md §5.13): one step from
//! every state of a bank, under each formulation and relaxation (a problem), with every
//! solver, every outer iteration measured for accuracy and cost; first, per problem, a
//! search for the step's fixed point, certified by the plain map's own residual. The
//! collector ranks the solvers at equal accuracy and draws performance and data profiles.

use std::path::{Path, PathBuf};

use crate::error::{Context as _, Result, bail};
use serde::{Deserialize, Serialize};

use super::bank::{Bank, BankOptions};
use super::defaults::{exact_iterates, reference_solver};
use super::options::{OutputOptions, split_specs};
use super::precision_diff::precision_diff;
use super::work_precision::{contraction, equal_accuracy, first_reaching, profiles, solver_groups};
use crate::conduct::{AnyExperiment as _, Env, Mode};
use crate::execute::runner::{Results, Runner};
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned, plan_run_collect};
use pf_report::{Chart, precision_charts, precision_markdown, precision_rows, precision_summary};
use pf_scenes::format::{FormulationSpec, RelaxationSpec};
use pf_schema::{
    AccuracyMeasure, BankReport, Certificate, CostMeasure, DiffReport, Metadata, Target,
};
use pf_schema::{Case, Plan, SceneOverrides, SceneSource, Task, TaskOutput, path_safe};
use pf_schema::{PrecisionCurve, PrecisionReport, Problem, SCHEMA_VERSION, write_csv};
use pf_solvers::Registry;

/// The mean density errors of the targets (fractions of rho0).
pub const DENSITY_TARGETS: &[f64] = &[1e-3, 1e-4, 1e-5, 1e-6];
/// The RMS distances to the fixed point of the targets (d): the ladder to 1e-3 d, then on
/// to 1e-5 d, since one outer iteration often lands within 3e-3 d of X* already.
pub const DISTANCE_TARGETS: &[f64] = &[3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5];

/// The solvers measured by default: Table 1's six, the sweep's best rho at 30k beside the
/// paper's, adaptive rho and Anderson.
pub const PRECISION_SOLVERS: &str = "diagonal,jacobi,jacobi-1,cg,cg-1,ldlt,chebyshev,chebyshev:rho=0.89,chebyshev:rho=adaptive,jacobi-1+anderson";

/// The solvers of the main job (no bank given), sized to take about a minute on 2 cores:
/// two of the exact solves, one CG iteration, Chebyshev with fixed and adaptive rho, and
/// Anderson.
pub const QUICK_SOLVERS: &str =
    "jacobi-1,ldlt,cg-1,chebyshev,chebyshev:rho=adaptive,jacobi-1+anderson";

/// The times of the bank made when none is given (s): the wave at the far wall.
pub const QUICK_TIMES: &[f64] = &[0.5];

/// Options of `pfbench precision`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PrecisionOptions {
    /// The bank: its directory or its `bank.json`; none: a bank of the built-in small dam
    /// break at [`QUICK_TIMES`], made in the result directory first (the main job).
    pub bank: Option<PathBuf>,
    /// Only the bank's states at these requested times (s); none: every state.
    pub times: Option<Vec<f64>>,
    /// Solver specs, comma-separated; none: [`PRECISION_SOLVERS`], or [`QUICK_SOLVERS`]
    /// for the main job (no bank given).
    pub solvers: Option<String>,
    /// The global systems' formulations.
    pub formulations: Vec<FormulationSpec>,
    /// The local projection's relaxations.
    pub relaxations: Vec<RelaxationSpec>,
    /// Trials of every measured step, interleaved.
    pub repeat: usize,
    /// `K_max` of every measured step.
    pub max_iterations: usize,
    /// The solver that searches for each fixed point; default: the exact solve with
    /// Anderson acceleration.
    pub certify_solver: Option<String>,
    /// The residual that certifies a fixed point (d).
    pub certify_bound: f64,
    /// `K_max` of the search.
    pub certify_iterations: usize,
    /// The cost the tables rank by.
    pub headline: CostMeasure,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// A problem as planned: its description and the state file it starts from.
struct PlannedProblem {
    problem: Problem,
    source: SceneSource,
    overrides: SceneOverrides,
    exact: String,
    finder: String,
}

/// The bank's manifest file and the directory its files are named from.
fn bank_files(path: Option<&Path>) -> Result<(PathBuf, PathBuf)> {
    let Some(path) = path else {
        bail!("give the bank (a directory written by `pfbench bank`) to plan precision");
    };
    Ok(match path.is_dir() {
        true => (path.join("bank.json"), path.to_path_buf()),
        false => (
            path.to_path_buf(),
            path.parent().unwrap_or(Path::new("")).to_path_buf(),
        ),
    })
}

/// The bank's manifest and the directory its files are named from.
fn read_bank(path: Option<&Path>) -> Result<(BankReport, PathBuf)> {
    let (file, dir) = bank_files(path)?;
    let bank: BankReport = pf_schema::read(&file).context("--bank")?;
    Ok((bank, dir))
}

fn problem_id(scene: &str, time: f64, f: FormulationSpec, r: RelaxationSpec) -> String {
    format!("{scene}@{time:.3}/{}/{}", f.name(), r.name())
}

fn certify_id(problem: &Problem) -> String {
    path_safe(&format!("certify-{}", problem.id))
}

fn curve_id(problem: &Problem, solver: &str, repeat: usize) -> String {
    path_safe(&format!("wp-{}-{solver}-r{repeat}", problem.id))
}

/// Every problem of the options, from the bank.
fn problems(args: &PrecisionOptions) -> Result<Vec<PlannedProblem>> {
    let (bank, dir) = read_bank(args.bank.as_deref())?;
    let mut out = Vec::new();
    for scene in &bank.scenes {
        let wanted = |t: f64| {
            args.times
                .as_ref()
                .is_none_or(|ts| ts.iter().any(|w| (w - t).abs() < 1e-9))
        };
        for state in scene.states.iter().filter(|s| wanted(s.requested_s)) {
            for &f in &args.formulations {
                for &r in &args.relaxations {
                    let exact = reference_solver(f).to_string();
                    out.push(PlannedProblem {
                        problem: Problem {
                            id: problem_id(&scene.scene_name, state.requested_s, f, r),
                            scene_name: scene.scene_name.clone(),
                            time_s: state.time_s,
                            state_file: dir.join(&state.file).display().to_string(),
                            fluid_particles: state.fluid_particles,
                            formulation: f.name().into(),
                            relaxation: r.name(),
                            fixed_point: None,
                            contraction: None,
                        },
                        source: SceneSource::State(dir.join(&state.file)),
                        overrides: SceneOverrides {
                            formulation: Some(f),
                            relaxation: Some(r),
                            ..SceneOverrides::default()
                        },
                        finder: args
                            .certify_solver
                            .clone()
                            .unwrap_or_else(|| format!("{exact}+anderson:m=8")),
                        exact,
                    });
                }
            }
        }
    }
    if out.is_empty() {
        bail!("{}: no state to measure", shown(args));
    }
    Ok(out)
}

/// The targets of the report, density first.
fn targets() -> Vec<Target> {
    let of = |measure, values: &[f64]| {
        values
            .iter()
            .map(move |&value| Target { measure, value })
            .collect::<Vec<_>>()
    };
    let mut all = of(AccuracyMeasure::Density, DENSITY_TARGETS);
    all.extend(of(AccuracyMeasure::Distance, DISTANCE_TARGETS));
    all
}

fn checked(args: &PrecisionOptions, registry: &Registry) -> Result<Vec<String>> {
    let default = match args.bank {
        Some(_) => PRECISION_SOLVERS,
        None => QUICK_SOLVERS,
    };
    let solvers = split_specs(args.solvers.as_deref().unwrap_or(default));
    if solvers.is_empty() {
        bail!("--solvers: no solver given");
    }
    check_specs(registry, "--solvers", &solvers)?;
    if let Some(s) = &args.certify_solver {
        check_specs(registry, "--certify-solver", [s])?;
    }
    if args.formulations.is_empty() || args.relaxations.is_empty() {
        bail!("--formulations and --relaxations: give at least one each");
    }
    if !(args.certify_bound.is_finite() && args.certify_bound > 0.0) {
        bail!("--certify-bound: must be a positive number");
    }
    Ok(solvers)
}

fn plan(
    args: &PrecisionOptions,
    planned: &[PlannedProblem],
    solvers: &[String],
    threads: usize,
) -> Plan {
    let case = |p: &PlannedProblem, id: String, label: String, spec: &str, task: Task| {
        Case::simulate(id, label, p.source.clone(), spec, 0, threads)
            .with_overrides(p.overrides)
            .with_task(task)
    };
    let mut cases: Vec<Case> = planned
        .iter()
        .map(|p| {
            let task = Task::Certify {
                exact: p.exact.clone(),
                bound_d: args.certify_bound,
                max_iterations: args.certify_iterations,
            };
            let label = format!("fixed point of {}", p.problem.id);
            case(p, certify_id(&p.problem), label, &p.finder, task)
        })
        .collect();
    for repeat in 0..args.repeat {
        for p in planned {
            for spec in solvers {
                let task = Task::Precision {
                    exact: p.exact.clone(),
                    max_iterations: args.max_iterations,
                    density_target: DENSITY_TARGETS[DENSITY_TARGETS.len() - 1],
                    distance_target_d: DISTANCE_TARGETS[DISTANCE_TARGETS.len() - 1],
                };
                let label = format!("{spec} on {} trial {}", p.problem.id, repeat + 1);
                let id = curve_id(&p.problem, spec, repeat);
                cases.push(
                    case(p, id, label, spec, task)
                        .with_repeat(repeat)
                        .with_needs(vec![certify_id(&p.problem)]),
                );
            }
        }
    }
    Plan::new("precision", cases)
}

/// The problem with its certificate and contraction, from the results.
fn collected_problem(p: &PlannedProblem, results: &Results, args: &PrecisionOptions) -> Problem {
    let fixed_point = results
        .get(&certify_id(&p.problem))
        .and_then(|s| match &s.output {
            TaskOutput::Certified {
                iterations,
                residual_d,
                certified,
                status,
            } => Some(Certificate {
                solver: p.finder.clone(),
                exact: p.exact.clone(),
                bound_d: args.certify_bound,
                iterations: *iterations,
                residual_d: *residual_d,
                certified: *certified,
                status: *status,
            }),
            _ => None,
        });
    // The plain exact iteration's curve: the exact solve's, or that of a solver with its
    // iterates where the exact solve was not run.
    let same_iterates = p.overrides.formulation.map_or(&[][..], exact_iterates);
    let plain = same_iterates
        .iter()
        .find_map(|s| curve(results, &p.problem, s, 0).filter(|c| !c.points.is_empty()));
    Problem {
        fixed_point,
        contraction: plain.as_ref().and_then(contraction),
        ..p.problem.clone()
    }
}

/// The curve of `solver` on `problem` in `repeat`, if its case ran (a case that failed
/// gives a curve without points and with its reason).
fn curve(
    results: &Results,
    problem: &Problem,
    solver: &str,
    repeat: usize,
) -> Option<PrecisionCurve> {
    let summary = results.get(&curve_id(problem, solver, repeat))?;
    let (points, message) = match &summary.output {
        TaskOutput::Precision {
            points, message, ..
        } => (points.clone(), message.clone()),
        _ => (Vec::new(), summary.message.clone()),
    };
    Some(PrecisionCurve {
        problem: problem.id.clone(),
        solver: solver.to_string(),
        repeat,
        points,
        message,
    })
}

/// Every iteration of a curve kept in the report through this one, then about
/// [`KEPT_PER_DECADE`] per decade (the cases' summaries keep every iteration).
const KEPT_EVERY: usize = 20;
/// Iterations kept per decade beyond [`KEPT_EVERY`].
const KEPT_PER_DECADE: f64 = 20.0;

/// `curve` as the report keeps it: every iteration to [`KEPT_EVERY`], then log-spaced ones,
/// the first to reach each target and the last (the table is computed before thinning).
fn thinned(curve: &PrecisionCurve, targets: &[Target]) -> PrecisionCurve {
    let grid = |k: usize| {
        k <= KEPT_EVERY || {
            let at = |k: usize| ((k as f64).log10() * KEPT_PER_DECADE).floor();
            at(k) != at(k - 1)
        }
    };
    let reaching: Vec<usize> = targets
        .iter()
        .filter_map(|t| first_reaching(curve, t))
        .map(|p| p.iteration)
        .collect();
    let last = curve.points.last().map(|p| p.iteration);
    PrecisionCurve {
        points: curve
            .points
            .iter()
            .filter(|p| {
                grid(p.iteration) || reaching.contains(&p.iteration) || Some(p.iteration) == last
            })
            .cloned()
            .collect(),
        ..curve.clone()
    }
}

/// The bank as the report names it.
fn shown(args: &PrecisionOptions) -> String {
    args.bank
        .as_ref()
        .map_or("(none)".into(), |b| b.display().to_string())
}

/// The bank of the built-in small dam break at [`QUICK_TIMES`], made (or, when complete,
/// kept) in `bank/` of the result directory; returns its directory.
fn quick_bank(context: &Context, quiet: bool) -> Result<PathBuf> {
    let dir = context.dir.join("bank");
    let options = BankOptions {
        scenes: Vec::new(),
        times: QUICK_TIMES.to_vec(),
        solver: None,
        output: OutputOptions {
            threads: Some(context.threads),
            out: Some(dir.clone()),
            force: false,
            resume: true,
            quiet,
        },
    };
    let env = Env {
        registry: context.registry.clone(),
        child_exe: None,
    };
    Bank.conduct(serde_json::to_value(options)?, Mode::Run, &env)?;
    Ok(dir)
}

/// `pfbench precision`: work-precision over a bank of states.
pub(crate) struct Precision;

impl Experiment for Precision {
    type Options = PrecisionOptions;
    type Report = PrecisionReport;

    fn name(&self) -> &'static str {
        "precision"
    }

    fn report_file(&self) -> &'static str {
        "precision.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("precision.md")
    }

    fn output<'a>(&self, options: &'a mut PrecisionOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &PrecisionOptions, registry: &Registry) -> Result<String> {
        checked(args, registry)?;
        match args.bank {
            Some(_) => Ok(problems(args)?[0].problem.scene_name.clone()),
            None => Ok("dam_break_small".into()),
        }
    }

    fn run(
        &self,
        args: &PrecisionOptions,
        context: &Context,
        runner: &mut Runner,
    ) -> Result<PrecisionReport> {
        let args = match args.bank {
            Some(_) => args.clone(),
            None => PrecisionOptions {
                bank: Some(quick_bank(context, args.output.quiet)?),
                solvers: Some(args.solvers.clone().unwrap_or(QUICK_SOLVERS.into())),
                ..args.clone()
            },
        };
        plan_run_collect(self, &args, context, runner)
    }

    fn plan(&self, args: &PrecisionOptions, context: &Context) -> Result<Planned> {
        let solvers = checked(args, &context.registry)?;
        let plan = plan(args, &problems(args)?, &solvers, context.threads);
        // The manifest goes with the states: the collector reads it again.
        let (manifest, _) = bank_files(args.bank.as_deref())?;
        Ok(Planned {
            plan,
            inputs: vec![manifest],
        })
    }

    fn collect(
        &self,
        args: &PrecisionOptions,
        context: &Context,
        results: &Results,
    ) -> Result<PrecisionReport> {
        let solvers = checked(args, &context.registry)?;
        let planned = problems(args)?;
        let problems: Vec<Problem> = planned
            .iter()
            .map(|p| collected_problem(p, results, args))
            .collect();
        let curves: Vec<PrecisionCurve> = (0..args.repeat)
            .flat_map(|r| {
                let solvers = &solvers;
                planned.iter().flat_map(move |p| {
                    solvers
                        .iter()
                        .filter_map(move |s| curve(results, &p.problem, s, r))
                })
            })
            .collect();
        let targets = targets();
        let groups = solver_groups(&problems, &curves);
        let table = equal_accuracy(&problems, &curves, &groups, &targets, args.headline);
        let profiles = profiles(&problems, &curves, &table);
        let curves = curves.iter().map(|c| thinned(c, &targets)).collect();
        Ok(PrecisionReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            bank: shown(args),
            max_iterations: args.max_iterations,
            repeats: args.repeat,
            headline_cost: args.headline,
            targets,
            problems,
            groups,
            curves,
            table,
            profiles,
        })
    }

    fn metadata<'a>(&self, report: &'a PrecisionReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &PrecisionReport) -> String {
        precision_markdown(report)
    }

    fn diff(&self, old: &PrecisionReport, new: &PrecisionReport) -> Option<DiffReport> {
        Some(precision_diff(old, new))
    }

    fn printed(&self, report: &PrecisionReport) -> String {
        precision_summary(report)
    }

    fn charts(&self, report: &PrecisionReport) -> Vec<Chart> {
        precision_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &PrecisionReport) -> Result<usize> {
        write_csv(&dir.join("precision.csv"), precision_rows(report))?;
        Ok(1)
    }
}
