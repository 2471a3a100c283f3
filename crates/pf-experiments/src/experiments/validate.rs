//! `pfbench validate` as a plan and a collector: SPHERIC test 2 (the MARIN dam break with a
//! box) simulated by each solver at each particle radius with the experiment's four
//! water-height gauges, then each gauge's record against the experiment's: the RMS height
//! difference, the first wave's arrival, and over the radii the observed order
//! (docs/design.md §5.10).

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use pf_solvers::Registry;

use super::compare::steps_for;
use super::gauge_metrics::{
    ARRIVAL_RISE_M, arrival, interpolate, observed_order, richardson_extrapolate, richardson_order,
    rms_between, rms_difference,
};
use super::options::{OutputOptions, split_specs};
use super::spheric::{GAUGE_Z, GAUGES, Record, read_record};
use crate::error::Result;
use crate::execute::runner::{Results, case_dir};
use crate::execute::scene;
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::Chart;
use pf_report::{validation_charts, validation_markdown, validation_rows};
use pf_schema::Metadata;
use pf_schema::RunStatus;
use pf_schema::SCHEMA_VERSION;
use pf_schema::path_safe;
use pf_schema::write_csv;
use pf_schema::{Case, GaugeSpec, Plan, SceneOverrides, SceneSource, Task};
use pf_schema::{GAUGES_CSV, read_gauges};
use pf_schema::{
    GaugeError, MeasuredGauge, ObservedOrder, SolutionOrder, ValidationReport, ValidationRun,
};

/// Options of `pfbench validate`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ValidateOptions {
    /// The scene file of SPHERIC test 2.
    pub scene: PathBuf,
    /// The experiment's record (CSV: `t_s` and one column per gauge); default:
    /// `spheric_test2_kleefsman2005_exp.csv` in the scene's folder.
    pub record: Option<PathBuf>,
    /// Solver specs, comma-separated.
    pub solvers: String,
    /// Particle radii (m), comma-separated, for a resolution study; default: the scene's.
    pub radii: Vec<f64>,
    /// Simulated time from the gate's release (s).
    pub duration: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// The record's file name beside the scene, the default of `--record`.
const RECORD_FILE: &str = "spheric_test2_kleefsman2005_exp.csv";

/// `--record`, or the record beside the scene file.
fn record_path(args: &ValidateOptions) -> PathBuf {
    args.record
        .clone()
        .unwrap_or_else(|| args.scene.with_file_name(RECORD_FILE))
}

/// The spacing of the report's height series, the charts' resolution (s).
const SAMPLE_EVERY_S: f64 = 0.01;

fn case_id(radius: f64, solver: &str) -> String {
    path_safe(&format!("spheric_test2-r{radius:.4}-{solver}"))
}

/// The gauges of the plan's cases.
fn gauge_specs() -> Vec<GaugeSpec> {
    GAUGES
        .iter()
        .map(|&(name, x, _)| GaugeSpec {
            name: name.to_string(),
            x,
            z: GAUGE_Z,
        })
        .collect()
}

/// A case per (radius, solver), radius by radius, each to `duration`.
fn plan(
    args: &ValidateOptions,
    radii: &[f64],
    solvers: &[String],
    steps: usize,
    threads: usize,
) -> Plan {
    let mut cases = Vec::new();
    for &radius in radii {
        for solver in solvers {
            let case = Case::simulate(
                case_id(radius, solver),
                format!("spheric_test2 r = {radius} m {solver}"),
                SceneSource::File(args.scene.clone()),
                solver,
                steps,
                threads,
            )
            .with_overrides(SceneOverrides {
                particle_radius: Some(radius),
                ..SceneOverrides::default()
            })
            .until(Some(args.duration))
            .with_task(Task::Simulate {
                keep_positions: false,
                gauges: gauge_specs(),
            });
            cases.push(case);
        }
    }
    Plan::new("validate", cases)
}

/// `pfbench validate`: SPHERIC test 2 against the experiment's water heights.
pub(crate) struct Validate;

/// What a validation runs: its solvers (checked in `registry`), radii and steps.
struct Checked {
    solvers: Vec<String>,
    radii: Vec<f64>,
    steps: usize,
}

fn checked(args: &ValidateOptions, registry: &Registry) -> Result<Checked> {
    read_record(&record_path(args))?;
    let (scene, _) = scene::load(&SceneSource::File(args.scene.clone()))?;
    let solvers = split_specs(&args.solvers);
    check_specs(registry, "--solvers", &solvers)?;
    let radii = match args.radii.is_empty() {
        true => vec![scene.particle_radius],
        false => args.radii.clone(),
    };
    let steps = steps_for(args.duration, &scene.time_step)?;
    Ok(Checked {
        solvers,
        radii,
        steps,
    })
}

impl Experiment for Validate {
    type Options = ValidateOptions;
    type Report = ValidationReport;

    fn name(&self) -> &'static str {
        "validate"
    }

    fn report_file(&self) -> &'static str {
        "validate.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("validate.md")
    }

    fn output<'a>(&self, options: &'a mut ValidateOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &ValidateOptions, registry: &Registry) -> Result<String> {
        checked(args, registry)?;
        Ok("spheric_test2".to_string())
    }

    fn plan(&self, args: &ValidateOptions, context: &Context) -> Result<Planned> {
        let c = checked(args, &context.registry)?;
        let plan = plan(args, &c.radii, &c.solvers, c.steps, context.threads);
        Ok(Planned {
            plan,
            inputs: vec![record_path(args)],
        })
    }

    fn collect(
        &self,
        args: &ValidateOptions,
        context: &Context,
        results: &Results,
    ) -> Result<ValidationReport> {
        let c = checked(args, &context.registry)?;
        let record_file = record_path(args);
        let record = read_record(&record_file)?;
        let mut report = ValidationReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            scene: args.scene.display().to_string(),
            record: record_file.display().to_string(),
            duration_s: args.duration,
            arrival_rise_m: ARRIVAL_RISE_M,
            sample_times: sample_times(args.duration),
            gauges: Vec::new(),
            runs: Vec::new(),
            orders: Vec::new(),
            richardson: Vec::new(),
        };
        report.gauges = measured_gauges(&record, args.duration, &report.sample_times);
        for &radius in &c.radii {
            for solver in &c.solvers {
                let id = case_id(radius, solver);
                if let Some(run) =
                    collect_run(&context.dir, &id, solver, radius, results, &record, &report)?
                {
                    report.runs.push(run);
                }
            }
        }
        report.orders = orders(&report, &c.solvers);
        report.richardson = richardson(&report, &c.solvers);
        Ok(report)
    }

    fn metadata<'a>(&self, report: &'a ValidationReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &ValidationReport) -> String {
        validation_markdown(report)
    }

    fn charts(&self, report: &ValidationReport) -> Vec<Chart> {
        validation_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &ValidationReport) -> Result<usize> {
        write_csv(&dir.join("validate.csv"), validation_rows(report))?;
        Ok(1)
    }
}

/// The record up to `until`: its times and gauge `g`'s heights.
fn record_until(record: &Record, g: usize, until: f64) -> (&[f64], &[f64]) {
    let n = record.times.partition_point(|&t| t <= until);
    (&record.times[..n], &record.heights[g][..n])
}

/// The gauges with the record's arrival and peak over the compared time, and its heights on
/// the grid `at`.
fn measured_gauges(record: &Record, until: f64, at: &[f64]) -> Vec<MeasuredGauge> {
    GAUGES
        .iter()
        .enumerate()
        .map(|(g, &(name, x, _))| {
            let (t, h) = record_until(record, g, until);
            MeasuredGauge {
                name: name.to_string(),
                x,
                z: GAUGE_Z,
                arrival_s: arrival(t, h),
                peak_m: h.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                heights: resample(t, h, at),
            }
        })
        .collect()
}

/// One run's gauges against the record; none if the case did not run.
fn collect_run(
    dir: &Path,
    id: &str,
    solver: &str,
    radius: f64,
    results: &Results,
    record: &Record,
    report: &ValidationReport,
) -> Result<Option<ValidationRun>> {
    let Some(summary) = results.get(id) else {
        return Ok(None);
    };
    let path = case_dir(dir, id).join(GAUGES_CSV);
    let simulated = read_gauges(&path).ok();
    let gauges = report
        .gauges
        .iter()
        .enumerate()
        .map(|(g, measured)| {
            let column = simulated.as_ref().and_then(|s| {
                s.names
                    .iter()
                    .position(|n| *n == measured.name)
                    .map(|c| (s, c))
            });
            let series = column.map(|(s, c)| (&s.times[..], &s.heights[c][..]));
            gauge_error(series, record, g, measured, report)
        })
        .collect();
    Ok(Some(ValidationRun {
        case: id.to_string(),
        solver: solver.to_string(),
        particle_radius: radius,
        fluid_particles: summary.fluid_particles,
        status: summary.status,
        message: summary.message.clone(),
        simulated_s: simulated
            .as_ref()
            .and_then(|s| s.times.last().copied())
            .unwrap_or(0.0),
        figures: summary.figures.clone(),
        gauges,
    }))
}

/// A simulated gauge record (none: missing) against the experiment's gauge `g`.
fn gauge_error(
    simulated: Option<(&[f64], &[f64])>,
    record: &Record,
    g: usize,
    measured: &MeasuredGauge,
    report: &ValidationReport,
) -> GaugeError {
    let until = report.duration_s;
    let (rms, arrival_s, heights) = match simulated {
        Some((t, h)) => (
            rms_difference((t, h), record_until(record, g, until), until),
            arrival(t, h),
            resample(t, h, &report.sample_times),
        ),
        None => (f64::NAN, None, vec![f64::NAN; report.sample_times.len()]),
    };
    GaugeError {
        gauge: measured.name.clone(),
        rms_m: rms,
        rms_of_peak: rms / measured.peak_m,
        arrival_s,
        arrival_error_s: arrival_s.zip(measured.arrival_s).map(|(s, m)| s - m),
        heights,
    }
}

/// Per solver and gauge, the observed order of the RMS error over the radii run.
fn orders(report: &ValidationReport, solvers: &[String]) -> Vec<ObservedOrder> {
    let mut orders = Vec::new();
    for solver in solvers {
        let runs: Vec<&ValidationRun> =
            report.runs.iter().filter(|r| &r.solver == solver).collect();
        if runs.len() < 2 {
            continue;
        }
        for (g, gauge) in report.gauges.iter().enumerate() {
            let radii: Vec<f64> = runs.iter().map(|r| r.particle_radius).collect();
            let errors: Vec<f64> = runs.iter().map(|r| r.gauges[g].rms_m).collect();
            orders.push(ObservedOrder {
                solver: solver.clone(),
                gauge: gauge.name.clone(),
                order: observed_order(&radii, &errors),
            });
        }
    }
    orders
}

/// Per solver, gauge and three successive radii of its completed runs (coarsest first), the
/// solutions against each other (eq. 5.10a, 5.10b): their differences, order and limit.
fn richardson(report: &ValidationReport, solvers: &[String]) -> Vec<SolutionOrder> {
    let mut found = Vec::new();
    for solver in solvers {
        let mut runs: Vec<&ValidationRun> = report
            .runs
            .iter()
            .filter(|r| &r.solver == solver && r.status == RunStatus::Completed)
            .collect();
        runs.sort_by(|a, b| b.particle_radius.total_cmp(&a.particle_radius));
        for triple in runs.windows(3) {
            for (g, gauge) in report.gauges.iter().enumerate() {
                found.push(solution_order(solver, triple, g, gauge));
            }
        }
    }
    found
}

/// Three runs (coarsest first) against each other at gauge `g`.
fn solution_order(
    solver: &str,
    runs: &[&ValidationRun],
    g: usize,
    gauge: &MeasuredGauge,
) -> SolutionOrder {
    let heights = |k: usize| &runs[k].gauges[g].heights[..];
    let radii = [0, 1, 2].map(|k| runs[k].particle_radius);
    let differences = [
        rms_between(heights(0), heights(1)),
        rms_between(heights(1), heights(2)),
    ];
    let order = richardson_order(radii, differences[0], differences[1]);
    let extrapolated = order.map_or_else(Vec::new, |p| {
        richardson_extrapolate((radii[1], heights(1)), (radii[2], heights(2)), p)
    });
    let extrapolated_rms_m = order.map(|_| rms_between(&extrapolated, &gauge.heights));
    SolutionOrder {
        solver: solver.to_string(),
        gauge: gauge.name.clone(),
        radii: radii.to_vec(),
        differences_m: differences.to_vec(),
        order,
        extrapolated,
        extrapolated_rms_m,
    }
}

/// The charts' time grid: every [`SAMPLE_EVERY_S`] from 0 to `until`.
fn sample_times(until: f64) -> Vec<f64> {
    let n = (until / SAMPLE_EVERY_S).floor() as usize;
    (0..=n).map(|k| k as f64 * SAMPLE_EVERY_S).collect()
}

/// `heights` (at `times`) on the grid `at`; NaN outside the record, but a first sample less
/// than one grid step after a point stands for it (the experiment's record starts 22 us
/// after the release, t = 0).
fn resample(times: &[f64], heights: &[f64], at: &[f64]) -> Vec<f64> {
    let early = |t: f64| {
        let first = *times.first()?;
        (t < first && first - t < SAMPLE_EVERY_S).then(|| heights[0])
    };
    at.iter()
        .map(|&t| {
            interpolate(times, heights, t)
                .or_else(|| early(t))
                .unwrap_or(f64::NAN)
        })
        .collect()
}
