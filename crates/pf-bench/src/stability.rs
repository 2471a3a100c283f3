//! `pfbench stability`: every scene of a suite directory with every solver, in each
//! formulation, plus a grid of Chebyshev parameters on the suite's `base.json`; a verdict per
//! run (stable, degraded, diverged, failed), and the matrix as Markdown, CSV, JSON and a
//! heat map. No run can stop the suite: a diverged or failed run is recorded and the next runs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use pf_core::Vec3;
use pf_scenes::format::FormulationSpec;
use pf_scenes::{Scene, World};
use serde::{Deserialize, Serialize};

use crate::charts::stability_charts;
use crate::compare::split_specs;
use crate::meta::Metadata;
use crate::output::{OutputArgs, create_result_dir, path_safe, scratch_dir, write_atomic};
use crate::plot::write_chart;
use crate::report::{RunFigures, write_csv, write_json};
use crate::run::{SolverInfo, at_least_one, thread_pool};
use crate::simulate::{RunStatus, interrupted};
use crate::trial::{TrialSpec, trial};

/// The solvers a suite runs by default: every backend, and Chebyshev.
pub const STABILITY_SOLVERS: &str = "diagonal,cg,cg-1,jacobi,jacobi-1,ldlt,chebyshev";

/// The Chebyshev parameter grid run on the suite's `base.json`.
pub const GRID_RHO: [&str; 4] = ["0.9", "0.99", "0.999", "0.9999"];
/// The grid's schedules.
pub const GRID_SCHEDULE: [&str; 2] = ["golub-varga", "wscg"];
/// The grid's delays.
pub const GRID_S: [&str; 3] = ["0", "5", "10"];
/// The grid's under-relaxations.
pub const GRID_GAMMA: [&str; 2] = ["0.6", "1"];

/// Options of `pfbench stability`.
#[derive(Clone, Debug, clap::Args)]
pub struct StabilityArgs {
    /// The suite: a directory of scene files (the Chebyshev grid runs on its base.json).
    #[arg(long, default_value = "bench-scenes/stability")]
    pub suite: PathBuf,
    /// Solver specs, comma-separated (as for `compare`).
    #[arg(long, default_value = STABILITY_SOLVERS)]
    pub solvers: String,
    /// Formulations to run every case in, comma-separated.
    #[arg(long, default_value = "selection,centered")]
    pub formulations: String,
    /// Steps per run; default: each scene's `steps`.
    #[arg(long, value_parser = at_least_one)]
    pub steps: Option<usize>,
    /// Leave out the Chebyshev parameter grid.
    #[arg(long)]
    pub no_grid: bool,
    /// Bound on the mean density error over the second half of a run (fraction of rho0).
    #[arg(long, default_value_t = 0.01)]
    pub max_density_error: f64,
    /// Largest share of steps at `K_max` of a stable run.
    #[arg(long, default_value_t = 0.25)]
    pub max_kmax_share: f64,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// A run's verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// No NaN, no escape, density error under the bound, `K_max` rarely hit.
    Stable,
    /// Finite, but over the density bound, with escaped particles, or often at `K_max`.
    Degraded,
    /// NaN/Inf, a blown-up outer iteration, or a blow-up of the speed.
    Diverged,
    /// The solver could not run (e.g. `diagonal` on a coupled system, a refused factor).
    Failed,
}

impl Verdict {
    /// The word in reports.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Stable => "stable",
            Verdict::Degraded => "degraded",
            Verdict::Diverged => "diverged",
            Verdict::Failed => "failed",
        }
    }

    /// Every verdict, in the legend's order.
    pub const ALL: [Verdict; 4] = [
        Verdict::Stable,
        Verdict::Degraded,
        Verdict::Diverged,
        Verdict::Failed,
    ];
}

/// The bounds the verdicts use.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct StabilityBounds {
    /// Mean density error over the second half of the run.
    pub max_density_error: f64,
    /// Share of steps at `K_max`.
    pub max_kmax_share: f64,
    /// A speed above this many times the scene's characteristic speed is a blow-up.
    pub blow_up_factor: f64,
}

/// One run of the suite.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityResult {
    /// The case (scene file stem).
    pub case: String,
    /// `selection` or `centered`.
    pub formulation: String,
    /// The solver spec.
    pub solver: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why (empty for stable).
    pub reason: String,
    /// Mean density error over the second half of the steps done.
    pub late_density_error: f64,
    /// Share of steps at `K_max`.
    pub kmax_share: f64,
    /// The run's figures.
    pub figures: RunFigures,
    /// Its steps.csv, relative to the output directory.
    pub steps_csv: String,
}

/// A case of the suite.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CaseInfo {
    /// The file stem.
    pub name: String,
    /// The file.
    pub file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Steps per run.
    pub steps: usize,
    /// The blow-up speed (m/s).
    pub blow_up_speed: f64,
}

/// `stability.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StabilityReport {
    /// Where and how.
    pub metadata: Metadata,
    /// The suite directory.
    pub suite: String,
    /// The bounds.
    pub bounds: StabilityBounds,
    /// The solvers, in column order.
    pub solvers: Vec<String>,
    /// The formulations run.
    pub formulations: Vec<String>,
    /// The cases.
    pub cases: Vec<CaseInfo>,
    /// Every case x formulation x solver.
    pub results: Vec<StabilityResult>,
    /// The Chebyshev grid on base.json (case `base`), per formulation.
    pub grid: Vec<StabilityResult>,
}

/// The scene's characteristic speed: its fastest block plus free fall over its height.
fn characteristic_speed(scene: &Scene) -> f64 {
    let g = Vec3::from(scene.gravity).norm();
    let height = scene.container.map_or(1.0, |c| c.max[1] - c.min[1]);
    let block = scene
        .fluid_blocks
        .iter()
        .map(|b| Vec3::from(b.velocity).norm())
        .fold(0.0, f64::max);
    block + (2.0 * g * height).sqrt()
}

/// The verdict of one run.
fn judge(
    status: RunStatus,
    message: Option<&str>,
    records: &[pf_core::StepRecord],
    figures: &RunFigures,
    bounds: &StabilityBounds,
    blow_up_speed: f64,
) -> (Verdict, String, f64, f64) {
    let half = &records[records.len() / 2..];
    let late = if half.is_empty() {
        0.0
    } else {
        half.iter().map(|r| r.density_error_mean).sum::<f64>() / half.len() as f64
    };
    let share = if records.is_empty() {
        0.0
    } else {
        figures.steps_at_max_iterations as f64 / records.len() as f64
    };
    let verdict = |v, why: String| (v, why, late, share);
    match status {
        RunStatus::Failed => return verdict(Verdict::Failed, message.unwrap_or("").into()),
        RunStatus::Diverged => return verdict(Verdict::Diverged, message.unwrap_or("").into()),
        RunStatus::Completed | RunStatus::Interrupted => {}
    }
    if let Some(r) = records.iter().find(|r| r.max_speed > blow_up_speed) {
        return verdict(
            Verdict::Diverged,
            format!(
                "blow-up: speed {:.1} m/s > {blow_up_speed:.1} m/s in step {}",
                r.max_speed, r.step
            ),
        );
    }
    let mut why = Vec::new();
    if let Some(step) = figures.first_escape_step {
        why.push(format!(
            "{} particles escaped (first in step {step})",
            figures.max_escaped
        ));
    }
    if late > bounds.max_density_error {
        why.push(format!(
            "density error {:.2}% > {:.2}% over the second half",
            100.0 * late,
            100.0 * bounds.max_density_error
        ));
    }
    if share > bounds.max_kmax_share {
        why.push(format!(
            "K_max hit in {:.0}% of steps (> {:.0}%)",
            100.0 * share,
            100.0 * bounds.max_kmax_share
        ));
    }
    if why.is_empty() {
        verdict(Verdict::Stable, String::new())
    } else {
        verdict(Verdict::Degraded, why.join("; "))
    }
}

fn parse_formulations(text: &str) -> Result<Vec<FormulationSpec>> {
    text.split(',')
        .map(|f| {
            crate::run::parse_formulation(f.trim())
                .map_err(|e| anyhow::anyhow!("--formulations: {e}"))
        })
        .collect()
}

fn suite_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("{}: cannot read the suite directory", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        bail!("{}: no scene files (*.json) in the suite", dir.display());
    }
    Ok(files)
}

/// Every spec of the Chebyshev grid.
pub fn grid_specs() -> Vec<String> {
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
    specs
}

/// What one suite run needs besides its solver.
struct CaseRun<'a> {
    name: &'a str,
    formulation: FormulationSpec,
    world: &'a World,
    steps: usize,
    blow_up_speed: f64,
}

fn run_case(
    case: &CaseRun,
    spec: &str,
    args: &StabilityArgs,
    bounds: &StabilityBounds,
    out: &Path,
    pool: &rayon::ThreadPool,
) -> Result<StabilityResult> {
    let formulation = case.formulation.name();
    let csv = PathBuf::from("runs")
        .join(path_safe(case.name))
        .join(formulation)
        .join(path_safe(spec))
        .join("steps.csv");
    let label = format!("{} {formulation} {spec}", case.name);
    let t = trial(
        case.world,
        &TrialSpec::new(spec, case.steps, 0, &label, args.output.quiet).with_csv(&out.join(&csv)),
        pool,
    )?;
    let (verdict, reason, late, share) = judge(
        t.outcome.status,
        t.outcome.message.as_deref(),
        &t.outcome.records,
        &t.figures,
        bounds,
        case.blow_up_speed,
    );
    if !args.output.quiet {
        eprintln!(
            "{label}: {}{}",
            verdict.name(),
            if reason.is_empty() {
                String::new()
            } else {
                format!(" ({reason})")
            }
        );
    }
    Ok(StabilityResult {
        case: case.name.to_string(),
        formulation: formulation.to_string(),
        solver: spec.to_string(),
        verdict,
        reason,
        late_density_error: late,
        kmax_share: share,
        figures: t.figures,
        steps_csv: csv.display().to_string(),
    })
}

/// Runs `pfbench stability`.
pub fn stability(args: &StabilityArgs) -> Result<()> {
    let files = suite_files(&args.suite)?;
    let scenes: Vec<(String, PathBuf, Scene)> = files
        .iter()
        .map(|f| {
            let name = f
                .file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned());
            Ok((name, f.clone(), pf_scenes::load(f)?))
        })
        .collect::<Result<_>>()?;
    let solvers = split_specs(&args.solvers);
    for spec in &solvers {
        SolverInfo::build(spec).with_context(|| format!("--solvers '{spec}'"))?;
    }
    let formulations = parse_formulations(&args.formulations)?;
    let pool = thread_pool(args.output.threads)?;
    let out = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| scratch_dir("stability", "suite"));
    create_result_dir(&out, args.output.force)?;
    let metadata = Metadata::collect(pool.current_num_threads());
    let bounds = StabilityBounds {
        max_density_error: args.max_density_error,
        max_kmax_share: args.max_kmax_share,
        blow_up_factor: 10.0,
    };

    let (mut cases, mut results, mut grid) = (Vec::new(), Vec::new(), Vec::new());
    'cases: for (name, file, scene) in &scenes {
        let steps = args.steps.unwrap_or(scene.steps);
        let blow_up_speed = bounds.blow_up_factor * characteristic_speed(scene).max(1.0);
        let mut fluid_particles = 0;
        for &formulation in &formulations {
            let mut scene = scene.clone();
            scene.formulation = formulation;
            let world = World::build(&scene)?;
            fluid_particles = world.fluid.len();
            let case = CaseRun {
                name,
                formulation,
                world: &world,
                steps,
                blow_up_speed,
            };
            let grid_specs = if name == "base" && !args.no_grid {
                grid_specs()
            } else {
                Vec::new()
            };
            for spec in &solvers {
                results.push(run_case(&case, spec, args, &bounds, &out, &pool)?);
                if interrupted() {
                    break 'cases;
                }
            }
            for spec in &grid_specs {
                grid.push(run_case(&case, spec, args, &bounds, &out, &pool)?);
                if interrupted() {
                    break 'cases;
                }
            }
        }
        cases.push(CaseInfo {
            name: name.clone(),
            file: file.display().to_string(),
            fluid_particles,
            steps,
            blow_up_speed,
        });
    }
    let report = StabilityReport {
        metadata,
        suite: args.suite.display().to_string(),
        bounds,
        solvers,
        formulations: formulations.iter().map(|f| f.name().to_string()).collect(),
        cases,
        results,
        grid,
    };
    write_stability_reports(&out, &report)?;
    if !args.output.quiet {
        print!("{}", matrix_markdown(&report));
    }
    println!(
        "wrote stability.md, stability.csv, stability.json and the heat maps to {}",
        out.display()
    );
    Ok(())
}

/// The columns of `stability.csv`.
pub const STABILITY_COLUMNS: &[&str] = &[
    "case",
    "formulation",
    "solver",
    "verdict",
    "reason",
    "steps",
    "first_diverged_step",
    "late_density_error",
    "worst_mean_density_error",
    "kmax_share",
    "outer_iterations_per_step",
    "safeguards",
    "restarts",
    "max_speed_m_s",
    "max_escaped",
    "mean_ms_per_step",
];

/// Writes stability.md, stability.csv, stability.json and the heat maps into `out`.
pub fn write_stability_reports(out: &Path, report: &StabilityReport) -> Result<()> {
    write_json(&out.join("stability.json"), report)?;
    let rows = report.results.iter().chain(&report.grid).map(|r| {
        let f = &r.figures;
        vec![
            r.case.clone(),
            r.formulation.clone(),
            r.solver.clone(),
            r.verdict.name().to_string(),
            r.reason.clone(),
            f.steps.to_string(),
            f.first_diverged_step
                .map_or(String::new(), |s| s.to_string()),
            format!("{:e}", r.late_density_error),
            format!("{:e}", f.worst_mean_density_error),
            format!("{:.4}", r.kmax_share),
            format!("{:.3}", f.outer_iterations_per_step),
            f.safeguards.to_string(),
            f.restarts.to_string(),
            format!("{:e}", f.max_speed_m_s),
            f.max_escaped.to_string(),
            format!("{:.3}", f.mean_ms_per_step),
        ]
    });
    write_csv(&out.join("stability.csv"), STABILITY_COLUMNS, rows)?;
    write_atomic(
        &out.join("stability.md"),
        stability_markdown(report).as_bytes(),
    )?;
    for chart in stability_charts(report) {
        write_chart(out, &chart)?;
    }
    Ok(())
}

/// The verdict of `case` in `formulation` with `solver`, if it ran.
pub fn find<'a>(
    results: &'a [StabilityResult],
    case: &str,
    formulation: &str,
    solver: &str,
) -> Option<&'a StabilityResult> {
    results
        .iter()
        .find(|r| r.case == case && r.formulation == formulation && r.solver == solver)
}

/// The case x solver matrix (a row per case and formulation).
pub fn matrix_markdown(report: &StabilityReport) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "| case | formulation | {} |", report.solvers.join(" | "));
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(report.solvers.len()));
    for case in &report.cases {
        for formulation in &report.formulations {
            let _ = write!(s, "| {} | {formulation} |", case.name);
            for solver in &report.solvers {
                let cell = find(&report.results, &case.name, formulation, solver)
                    .map_or("-", |r| r.verdict.name());
                let _ = write!(s, " {cell} |");
            }
            let _ = writeln!(s);
        }
    }
    s
}

/// The whole `stability.md`: the matrix, the bounds, the reasons, the Chebyshev grid.
pub fn stability_markdown(report: &StabilityReport) -> String {
    let m = &report.metadata;
    let b = &report.bounds;
    let mut s = String::new();
    let _ = writeln!(s, "# Stability suite\n");
    let _ = writeln!(
        s,
        "Suite `{}`; {} threads on \"{}\"; commit {}; {}.\n",
        report.suite, m.threads, m.cpu, m.commit, m.date
    );
    s.push_str(&matrix_markdown(report));
    let _ = writeln!(
        s,
        "\n`stable`: no NaN, no escaped particle, mean density error over the second half of \
         the run at most {:.2}%, `K_max` hit in at most {:.0}% of the steps. `degraded`: \
         finite but over one of those bounds. `diverged`: NaN/Inf, a blown-up outer \
         iteration (the safeguard), or a speed above {} times the scene's characteristic \
         speed. `failed`: the solver could not run.\n",
        100.0 * b.max_density_error,
        100.0 * b.max_kmax_share,
        b.blow_up_factor
    );
    let _ = writeln!(s, "| case | particles | steps | blow-up speed (m/s) |");
    let _ = writeln!(s, "|---|---:|---:|---:|");
    for c in &report.cases {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.1} |",
            c.name, c.fluid_particles, c.steps, c.blow_up_speed
        );
    }
    let _ = writeln!(s, "\n## Why not stable\n");
    for r in report.results.iter().chain(&report.grid) {
        if r.verdict != Verdict::Stable {
            let _ = writeln!(
                s,
                "- {} / {} / `{}`: **{}**: {}",
                r.case,
                r.formulation,
                r.solver,
                r.verdict.name(),
                r.reason
            );
        }
    }
    if !report.grid.is_empty() {
        let _ = writeln!(s, "\n## Chebyshev parameters on `base`\n");
        let _ = writeln!(
            s,
            "| spec | {} | outer it./step ({}) |",
            report.formulations.join(" | "),
            report.formulations.join(", ")
        );
        let _ = writeln!(s, "|---|{}---|", "---|".repeat(report.formulations.len()));
        for spec in grid_specs() {
            let runs: Vec<Option<&StabilityResult>> = report
                .formulations
                .iter()
                .map(|f| find(&report.grid, "base", f, &spec))
                .collect();
            if runs.iter().all(Option::is_none) {
                continue;
            }
            let verdicts: Vec<&str> = runs
                .iter()
                .map(|r| r.map_or("-", |r| r.verdict.name()))
                .collect();
            let iterations: Vec<String> = runs
                .iter()
                .map(|r| {
                    r.map_or("-".into(), |r| {
                        format!("{:.1}", r.figures.outer_iterations_per_step)
                    })
                })
                .collect();
            let _ = writeln!(
                s,
                "| `{spec}` | {} | {} |",
                verdicts.join(" | "),
                iterations.join(", ")
            );
        }
    }
    s
}
