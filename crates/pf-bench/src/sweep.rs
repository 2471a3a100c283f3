//! `pfbench sweep-rho` (the paper's Figure 4: mean time per step of the first N steps against
//! Chebyshev's rho) and `pfbench tune-rho` (the paper's procedure: rho from the error ratio
//! `||e_K|| / ||e_{K-1}||` of a test run, refined by a bounded search on mean step time).

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use pf_core::{StopRule, Vec3};
use pf_scenes::{Scene, World};
use serde::{Deserialize, Serialize};

use crate::charts::sweep_charts;
use crate::meta::Metadata;
use crate::output::{OutputArgs, create_result_dir, scratch_dir};
use crate::plot::write_chart;
use crate::report::{RunFigures, write_csv, write_json};
use crate::run::{SolverInfo, at_least_one, thread_pool};
use crate::simulate::{RunStatus, interrupted};
use crate::trial::{TrialSpec, trial};

/// Options of `pfbench sweep-rho`.
#[derive(Clone, Debug, clap::Args)]
pub struct SweepArgs {
    /// Scene file (JSON).
    pub scene: PathBuf,
    /// The rho values, `FROM:TO:STEP` (both ends included).
    #[arg(long, default_value = "0.80:0.99:0.01", value_parser = parse_grid)]
    pub rho: Grid,
    /// The Chebyshev-accelerated solver; rho is added to its spec.
    #[arg(long, default_value = "chebyshev")]
    pub solver: String,
    /// Time steps per run (the mean is over these, after the warm-up).
    #[arg(long, default_value_t = 80, value_parser = at_least_one)]
    pub steps: usize,
    /// Steps left out of the timing figures.
    #[arg(long, default_value_t = 2)]
    pub warmup: usize,
    /// Threads, output directory, --force, --quiet.
    #[command(flatten)]
    pub output: OutputArgs,
}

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
    /// Worker threads; default: every logical CPU.
    #[arg(long, value_parser = at_least_one)]
    pub threads: Option<usize>,
    /// No progress output.
    #[arg(long, short)]
    pub quiet: bool,
}

/// A grid of values `from, from + step, ..., to`.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid(pub Vec<f64>);

/// Parses `FROM:TO:STEP` (`from <= to`, `step > 0`, at most 10,000 points).
pub fn parse_grid(text: &str) -> Result<Grid, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [from, to, step] = parts.as_slice() else {
        return Err(format!("'{text}' is not FROM:TO:STEP"));
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{s}' is not a number"))
    };
    let (from, to, step) = (number(from)?, number(to)?, number(step)?);
    if step <= 0.0 || from > to {
        return Err(format!("'{text}': need FROM <= TO and STEP > 0"));
    }
    let n = ((to - from) / step + 1e-9).floor() as usize + 1;
    if n > 10_000 {
        return Err(format!("'{text}' has {n} points; at most 10,000"));
    }
    Ok(Grid((0..n).map(|k| from + step * k as f64).collect()))
}

/// `spec` with `rho=value` added to its accelerator part; an error if it has none or sets
/// rho already.
pub fn with_rho(spec: &str, rho: f64) -> Result<String> {
    with_rho_text(spec, &rho.to_string())
}

/// [`with_rho`] with the value as written (`auto` or a number).
pub fn with_rho_text(spec: &str, rho: &str) -> Result<String> {
    let resolved = pf_solvers::resolve(spec).context("--solver")?;
    let accelerated = resolved.accelerator.is_some() || resolved.backend.entry.name == "chebyshev";
    if !accelerated {
        bail!(
            "--solver '{spec}': not Chebyshev-accelerated (use chebyshev or <backend>+chebyshev)"
        );
    }
    let last = spec.rsplit('+').next().unwrap_or(spec);
    if last.contains("rho=") {
        bail!("--solver '{spec}': rho is what is searched; leave it out of the spec");
    }
    let sep = if last.contains(':') { ',' } else { ':' };
    let out = format!("{spec}{sep}rho={rho}");
    pf_solvers::resolve(&out).context("--solver")?;
    Ok(out)
}

/// The unaccelerated solver under a Chebyshev spec (`chebyshev` runs `jacobi-1`).
pub fn unaccelerated(spec: &str) -> String {
    match spec.split_once('+') {
        Some((backend, _)) => backend.to_string(),
        None => "jacobi-1".to_string(),
    }
}

/// The index of the smallest finite cost (none if there is none).
pub fn argmin(costs: &[f64]) -> Option<usize> {
    costs
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_finite())
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| k)
}

/// The points a search evaluated, `(x, cost)`, in order, and the best of them.
pub struct Search {
    /// Every evaluation.
    pub seen: Vec<(f64, f64)>,
    /// The one with the smallest finite cost.
    pub best: (f64, f64),
}

/// Golden-section search for the minimum of `cost` on `[lo, hi]` with `evaluations` calls.
pub fn golden_section(
    lo: f64,
    hi: f64,
    evaluations: usize,
    mut cost: impl FnMut(f64) -> Result<f64>,
) -> Result<Search> {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut seen = Vec::with_capacity(evaluations);
    let mut eval = |x: f64, seen: &mut Vec<(f64, f64)>| -> Result<f64> {
        let c = cost(x)?;
        seen.push((x, c));
        // A failed or diverged run counts as infinitely slow.
        Ok(if c.is_finite() { c } else { f64::INFINITY })
    };
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let mut f1 = eval(x1, &mut seen)?;
    let mut f2 = if evaluations > 1 {
        eval(x2, &mut seen)?
    } else {
        f64::INFINITY
    };
    while seen.len() < evaluations {
        if f1 <= f2 {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - g * (b - a);
            f1 = eval(x1, &mut seen)?;
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + g * (b - a);
            f2 = eval(x2, &mut seen)?;
        }
    }
    let best = seen
        .iter()
        .copied()
        .min_by(|p, q| {
            let key = |c: f64| if c.is_finite() { c } else { f64::INFINITY };
            key(p.1).total_cmp(&key(q.1))
        })
        .unwrap_or((f64::NAN, f64::NAN));
    Ok(Search { seen, best })
}

/// One rho of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The value.
    pub rho: f64,
    /// The solver spec run.
    pub spec: String,
    /// How the run ended.
    pub status: RunStatus,
    /// Why it ended early.
    pub message: Option<String>,
    /// Its figures.
    pub figures: RunFigures,
}

/// The best rho of a sweep.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepBest {
    /// The value.
    pub rho: f64,
    /// Its mean ms per step.
    pub mean_ms_per_step: f64,
    /// Its outer iterations per step.
    pub outer_iterations_per_step: f64,
}

/// `sweep.json`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SweepReport {
    /// Where and how.
    pub metadata: Metadata,
    /// The scene's name.
    pub scene_name: String,
    /// Its file.
    pub scene_file: String,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// The solver spec rho was added to.
    pub solver: String,
    /// Steps per run.
    pub steps: usize,
    /// Warm-up steps left out.
    pub warmup: usize,
    /// Every rho, in order.
    pub points: Vec<SweepPoint>,
    /// The completed run with the smallest mean ms per step.
    pub best: Option<SweepBest>,
    /// The same solver with `rho=auto` (the online estimate), for comparison.
    pub auto: Option<SweepPoint>,
    /// The scene as run.
    pub scene: Scene,
}

/// The columns of `sweep.csv`.
pub const SWEEP_COLUMNS: &[&str] = &[
    "rho",
    "solver",
    "status",
    "mean_ms_per_step",
    "median_ms_per_step",
    "outer_iterations_per_step",
    "steps_at_max_iterations",
    "restarts_total",
    "density_error_mean",
    "density_error_max",
];

/// Writes sweep.json, sweep.csv and the plots of a sweep into `out`.
pub fn write_sweep_reports(out: &std::path::Path, report: &SweepReport) -> Result<()> {
    write_json(&out.join("sweep.json"), report)?;
    let auto = report.auto.iter().map(|p| ("auto".to_string(), p));
    let rows = report
        .points
        .iter()
        .map(|p| (p.rho.to_string(), p))
        .chain(auto)
        .map(|(rho, p)| {
            let f = &p.figures;
            vec![
                rho,
                p.spec.clone(),
                format!("{:?}", p.status).to_lowercase(),
                format!("{:.4}", f.mean_ms_per_step),
                format!("{:.4}", f.median_ms_per_step),
                format!("{:.4}", f.outer_iterations_per_step),
                f.steps_at_max_iterations.to_string(),
                f.restarts.to_string(),
                format!("{:e}", f.density_error_mean),
                format!("{:e}", f.density_error_max),
            ]
        });
    write_csv(&out.join("sweep.csv"), SWEEP_COLUMNS, rows)?;
    for chart in sweep_charts(report) {
        write_chart(out, &chart)?;
    }
    Ok(())
}

/// Runs `pfbench sweep-rho`.
pub fn sweep_rho(args: &SweepArgs) -> Result<()> {
    let scene = pf_scenes::load(&args.scene)?;
    let specs: Vec<(f64, String)> = args
        .rho
        .0
        .iter()
        .map(|&rho| {
            if !(rho > 0.0 && rho < 1.0) {
                bail!("--rho: {rho} is outside (0, 1)");
            }
            Ok((rho, with_rho(&args.solver, rho)?))
        })
        .collect::<Result<_>>()?;
    let pool = thread_pool(args.output.threads)?;
    let out = args
        .output
        .out
        .clone()
        .unwrap_or_else(|| scratch_dir(&scene.name, "sweep-rho"));
    create_result_dir(&out, args.output.force)?;
    let metadata = Metadata::collect(pool.current_num_threads());
    let world = World::build(&scene)?;
    if !args.output.quiet {
        eprintln!(
            "{}: {} fluid particles, {} rho values, {} steps each",
            scene.name,
            world.fluid.len(),
            specs.len(),
            args.steps
        );
    }
    let mut points = Vec::with_capacity(specs.len());
    for (k, (rho, spec)) in specs.iter().enumerate() {
        let csv = out
            .join("runs")
            .join(format!("rho-{rho:.4}"))
            .join("steps.csv");
        let label = format!("rho = {rho:.4}");
        let t = trial(
            &world,
            &TrialSpec::new(spec, args.steps, args.warmup, &label, args.output.quiet)
                .with_csv(&csv),
            &pool,
        )?;
        if !args.output.quiet {
            eprintln!(
                "[{}/{}] {label}: {:?}, {:.2} ms/step, {:.2} outer it./step",
                k + 1,
                specs.len(),
                t.outcome.status,
                t.figures.mean_ms_per_step,
                t.figures.outer_iterations_per_step
            );
        }
        points.push(SweepPoint {
            rho: *rho,
            spec: t.info.spec,
            status: t.outcome.status,
            message: t.outcome.message,
            figures: t.figures,
        });
        if interrupted() {
            eprintln!("interrupted: writing the reports of the runs done");
            break;
        }
    }
    let auto = if interrupted() {
        None
    } else {
        let spec = with_rho_text(&args.solver, "auto")?;
        let csv = out.join("runs").join("rho-auto").join("steps.csv");
        let t = trial(
            &world,
            &TrialSpec::new(
                &spec,
                args.steps,
                args.warmup,
                "rho = auto",
                args.output.quiet,
            )
            .with_csv(&csv),
            &pool,
        )?;
        Some(SweepPoint {
            rho: t.figures.rho_mean.unwrap_or(f64::NAN),
            spec: t.info.spec,
            status: t.outcome.status,
            message: t.outcome.message,
            figures: t.figures,
        })
    };
    let costs: Vec<f64> = points
        .iter()
        .map(|p| match p.status {
            RunStatus::Completed => p.figures.mean_ms_per_step,
            _ => f64::NAN,
        })
        .collect();
    let best = argmin(&costs).map(|k| SweepBest {
        rho: points[k].rho,
        mean_ms_per_step: points[k].figures.mean_ms_per_step,
        outer_iterations_per_step: points[k].figures.outer_iterations_per_step,
    });
    let report = SweepReport {
        metadata,
        scene_name: scene.name.clone(),
        scene_file: args.scene.display().to_string(),
        fluid_particles: world.fluid.len(),
        solver: args.solver.clone(),
        steps: args.steps,
        warmup: args.warmup,
        points,
        best,
        auto,
        scene: scene.resolved(),
    };
    write_sweep_reports(&out, &report)?;
    println!("rho      ms/step  outer it./step  status");
    for p in &report.points {
        println!(
            "{:<8.4} {:>7.2}  {:>14.2}  {:?}",
            p.rho, p.figures.mean_ms_per_step, p.figures.outer_iterations_per_step, p.status
        );
    }
    match &report.best {
        Some(b) => println!(
            "best rho = {:.4}: {:.2} ms per step, {:.2} outer iterations per step",
            b.rho, b.mean_ms_per_step, b.outer_iterations_per_step
        ),
        None => println!("no run completed; no best rho"),
    }
    if let Some(a) = &report.auto {
        let f = &a.figures;
        println!(
            "rho = auto: {:.2} ms per step, {:.2} outer iterations per step ({:?}); estimates mean {:.4}, from {:.4} to {:.4}",
            f.mean_ms_per_step,
            f.outer_iterations_per_step,
            a.status,
            f.rho_mean.unwrap_or(f64::NAN),
            f.rho_min.unwrap_or(f64::NAN),
            f.rho_max.unwrap_or(f64::NAN)
        );
    }
    println!(
        "wrote sweep.csv, sweep.json, sweep_ms.png/svg, sweep_iterations.png/svg to {}",
        out.display()
    );
    Ok(())
}

/// The error ratios `||e_k|| / ||e_{k-1}||` of an unaccelerated test step, `e_k = X(k) -
/// X(k-1)` (Euclidean norm over every particle).
fn probe_ratios(world: &World, args: &TuneArgs, pool: &rayon::ThreadPool) -> Result<Vec<f64>> {
    let base = unaccelerated(&args.solver);
    let mut t = trial(
        world,
        &TrialSpec::new(&base, args.probe_steps, 0, "probe", args.quiet),
        pool,
    )?;
    if t.outcome.status != RunStatus::Completed {
        bail!(
            "the test run with {base} did not complete: {}",
            t.outcome.message.unwrap_or_default()
        );
    }
    t.stepper.set_stop(StopRule {
        tau: 0.0,
        max_iterations: args.probe_iterations,
    });
    let (_, mut solver) = SolverInfo::build(&base)?;
    let mut previous: Vec<Vec3> = Vec::new();
    let mut norms = Vec::with_capacity(args.probe_iterations);
    pool.install(|| {
        t.stepper.step_observed(&mut solver, &mut |k, d| {
            if k > 1 {
                let sq: f64 = d
                    .iter()
                    .zip(&previous)
                    .map(|(a, b)| (a - b).norm_squared())
                    .sum();
                norms.push(sq.sqrt());
            }
            previous.clear();
            previous.extend_from_slice(d);
        })
    })?;
    Ok(norms.windows(2).map(|w| w[1] / w[0]).collect())
}

/// Runs `pfbench tune-rho`: prints the chosen rho and what finding it cost.
pub fn tune_rho(args: &TuneArgs) -> Result<()> {
    with_rho(&args.solver, 0.5)?;
    let scene = pf_scenes::load(&args.scene)?;
    let pool = thread_pool(args.threads)?;
    let world = World::build(&scene)?;
    let started = Instant::now();
    let ratios = probe_ratios(&world, args, &pool)?;
    let Some(&last) = ratios.last().filter(|r| r.is_finite()) else {
        bail!(
            "the test step gave no error ratio (it needs --probe-iterations of at least 3 and a moving fluid)"
        );
    };
    let initial = last.clamp(0.5, 0.995);
    let probe_s = started.elapsed().as_secs_f64();
    println!(
        "{}: {} fluid particles; test step {} with {} outer iterations after {} steps: ||e_K|| / ||e_K-1|| = {last:.4}, rho_0 = {initial:.4} ({probe_s:.1} s)",
        scene.name,
        world.fluid.len(),
        unaccelerated(&args.solver),
        args.probe_iterations,
        args.probe_steps
    );
    let (lo, hi) = ((initial - 0.1).max(0.5), (initial + 0.05).min(0.995));
    let mut wall = 0.0;
    let Search { seen, best } = golden_section(lo, hi, args.evaluations, |rho| {
        let spec = with_rho(&args.solver, rho)?;
        let label = format!("rho = {rho:.4}");
        let t = trial(
            &world,
            &TrialSpec::new(&spec, args.steps, args.warmup, &label, args.quiet),
            &pool,
        )?;
        wall += t.outcome.records.iter().map(|r| r.total_ms()).sum::<f64>() / 1e3;
        let cost = match t.outcome.status {
            RunStatus::Completed => t.figures.mean_ms_per_step,
            _ => f64::NAN,
        };
        if !args.quiet {
            eprintln!(
                "  {label}: {cost:.2} ms/step, {:.2} outer it./step",
                t.figures.outer_iterations_per_step
            );
        }
        Ok(cost)
    })?;
    println!(
        "chosen rho = {:.4} ({:.2} ms per step over {} steps); search on [{lo:.4}, {hi:.4}]: {} runs of {} steps, {:.1} s of stepping, {:.1} s in all",
        best.0,
        best.1,
        args.steps,
        seen.len(),
        args.steps,
        wall,
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_includes_both_ends() {
        let Grid(g) = parse_grid("0.80:0.99:0.01").unwrap();
        assert_eq!(g.len(), 20);
        assert!((g[19] - 0.99).abs() < 1e-12);
        assert!(parse_grid("0.9:0.8:0.01").is_err());
        assert!(parse_grid("0.8:0.9:0").is_err());
        assert!(parse_grid("0.8:0.9").is_err());
    }

    #[test]
    fn sweep_finds_the_minimum_of_a_convex_cost() {
        let Grid(g) = parse_grid("0.80:0.99:0.01").unwrap();
        let costs: Vec<f64> = g
            .iter()
            .map(|r| 50.0 + 900.0 * (r - 0.93).powi(2))
            .collect();
        assert!((g[argmin(&costs).unwrap()] - 0.93).abs() < 1e-9);
        let mut with_nan = costs.clone();
        with_nan[13] = f64::NAN;
        assert!((g[argmin(&with_nan).unwrap()] - 0.93).abs() > 1e-3);
        assert_eq!(argmin(&[f64::NAN]), None);
    }

    #[test]
    fn golden_section_finds_the_minimum_of_a_convex_cost() {
        let Search { seen, best } =
            golden_section(0.8, 0.995, 20, |r| Ok((r - 0.925f64).powi(2))).unwrap();
        assert_eq!(seen.len(), 20);
        assert!((best.0 - 0.925).abs() < 1e-3, "{best:?}");
        // A failing region (NaN) pushes the search away.
        let Search { best, .. } = golden_section(0.8, 0.995, 20, |r| {
            Ok(if r > 0.95 {
                f64::NAN
            } else {
                (r - 0.96f64).powi(2)
            })
        })
        .unwrap();
        assert!(best.0 <= 0.95 && best.0 > 0.94, "{best:?}");
    }

    #[test]
    fn rho_is_added_to_the_accelerator() {
        assert_eq!(with_rho("chebyshev", 0.9).unwrap(), "chebyshev:rho=0.9");
        assert_eq!(
            with_rho("ldlt+chebyshev:S=0", 0.9).unwrap(),
            "ldlt+chebyshev:S=0,rho=0.9"
        );
        assert!(with_rho("cg", 0.9).is_err());
        assert!(with_rho("chebyshev:rho=0.8", 0.9).is_err());
        assert_eq!(unaccelerated("chebyshev:S=0"), "jacobi-1");
        assert_eq!(unaccelerated("ldlt+chebyshev"), "ldlt");
    }
}
