//! The CSV exports of the reports: one serde row struct per file, so the header and the
//! rows cannot drift apart. Built from the schema alone.

use serde::Serialize;

use pf_schema::ConvergenceReport;
use pf_schema::PerfReport;
use pf_schema::PrecisionReport;
use pf_schema::RunStatus;
use pf_schema::ValidationReport;
use pf_schema::{CompareReport, RunResult, SceneResult};
use pf_schema::{FrontierProbe, FrontierReport};
use pf_schema::{StabilityReport, StabilityResult};
use pf_schema::{SweepPoint, SweepReport};

/// A row of `table.csv`: one run of a comparison with every figure and the metadata.
#[derive(Serialize)]
pub struct TableRow<'a> {
    scene: &'a str,
    fluid_particles: usize,
    solver: &'a str,
    /// `reference`, `table` (the table's tau) or `tau` (another tau).
    role: &'static str,
    tau: f64,
    max_iterations: usize,
    status: RunStatus,
    artifact_free: bool,
    /// Bold in Table 1: the fastest artifact-free run, clear of the others' intervals.
    fastest_artifact_free: bool,
    /// Tied with the fastest (intervals overlap).
    tied: bool,
    /// Its deviation verdict is against an unconverged reference.
    judged_by_unconverged_reference: bool,
    artifacts: String,
    steps: usize,
    /// Trials of this configuration.
    trials: usize,
    /// The table's figure: median over the trials of their mean ms per step.
    ms_per_step_median: f64,
    ms_per_step_min: f64,
    ms_per_step_max: f64,
    /// Bootstrap 95% interval of that median.
    ms_per_step_ci_low: f64,
    ms_per_step_ci_high: f64,
    /// Largest share of CPU time stolen by the hypervisor during one of its trials (0-1).
    steal_max: Option<f64>,
    /// The first trial's figures from here on.
    mean_ms_per_step: f64,
    median_ms_per_step: f64,
    mean_neighbour_ms: f64,
    mean_local_ms: f64,
    mean_global_ms: f64,
    mean_other_ms: f64,
    ms_per_simulated_s: f64,
    outer_iterations_per_step: f64,
    inner_iterations_per_step: f64,
    steps_at_max_iterations: usize,
    density_error_mean: f64,
    density_error_max: f64,
    density_error_p99_mean: f64,
    worst_mean_density_error: f64,
    max_speed_m_s: f64,
    max_escaped: usize,
    final_deviation_d: Option<f64>,
    final_deviation_max_d: Option<f64>,
    commit: &'a str,
    cpu: &'a str,
    threads: usize,
    date: &'a str,
}

fn table_row<'a>(
    report: &'a CompareReport,
    scene: &'a SceneResult,
    run: &'a RunResult,
    role: &'static str,
) -> TableRow<'a> {
    let f = &run.figures;
    let m = &report.metadata;
    let ranking = scene.ranking();
    let is = |other: Option<&RunResult>| other.is_some_and(|b| std::ptr::eq(b, run));
    let spread = run.timing.as_ref().map(|t| &t.mean_ms_per_step);
    let (lo, hi) = run.ms_interval();
    TableRow {
        scene: &scene.name,
        fluid_particles: scene.fluid_particles,
        solver: &run.solver.spec,
        role,
        tau: run.tau,
        max_iterations: run.max_iterations,
        status: run.status,
        artifact_free: run.artifact_free(),
        fastest_artifact_free: is(ranking.winner),
        tied: ranking.tied.iter().any(|t| std::ptr::eq(*t, run)),
        judged_by_unconverged_reference: run.judged_by_unconverged_reference,
        artifacts: run.artifacts.join("; "),
        steps: f.steps,
        trials: spread.map_or(1, |s| s.values.len()),
        ms_per_step_median: run.ms_per_step(),
        ms_per_step_min: spread.map_or(run.ms_per_step(), |s| s.min),
        ms_per_step_max: spread.map_or(run.ms_per_step(), |s| s.max),
        ms_per_step_ci_low: lo,
        ms_per_step_ci_high: hi,
        steal_max: run.steal_max(),
        mean_ms_per_step: f.mean_ms_per_step,
        median_ms_per_step: f.median_ms_per_step,
        mean_neighbour_ms: f.mean_neighbour_ms,
        mean_local_ms: f.mean_local_ms,
        mean_global_ms: f.mean_global_ms,
        mean_other_ms: f.mean_other_ms,
        ms_per_simulated_s: f.ms_per_simulated_s,
        outer_iterations_per_step: f.outer_iterations_per_step,
        inner_iterations_per_step: f.inner_iterations_per_step,
        steps_at_max_iterations: f.steps_at_max_iterations,
        density_error_mean: f.density_error_mean,
        density_error_max: f.density_error_max,
        density_error_p99_mean: f.density_error_p99_mean,
        worst_mean_density_error: f.worst_mean_density_error,
        max_speed_m_s: f.max_speed_m_s,
        max_escaped: f.max_escaped,
        final_deviation_d: run.final_deviation_d,
        final_deviation_max_d: run.final_deviation_max_d,
        commit: &m.commit,
        cpu: &m.cpu,
        threads: m.threads,
        date: &m.date,
    }
}

/// The rows of `table.csv`: per scene the reference run, then every run.
pub fn table_rows(report: &CompareReport) -> Vec<TableRow<'_>> {
    let mut rows = Vec::new();
    for scene in &report.scenes {
        if let Some(reference) = &scene.reference {
            rows.push(table_row(report, scene, reference, "reference"));
        }
        for run in &scene.runs {
            let role = match scene.taus.first() == Some(&run.tau) {
                true => "table",
                false => "tau",
            };
            rows.push(table_row(report, scene, run, role));
        }
    }
    rows
}

/// A row of `sweep.csv`.
#[derive(Serialize)]
pub struct SweepRow<'a> {
    /// The swept parameter.
    param: &'a str,
    /// Its value, or `auto`.
    value: String,
    solver: &'a str,
    status: RunStatus,
    mean_ms_per_step: f64,
    median_ms_per_step: f64,
    outer_iterations_per_step: f64,
    steps_at_max_iterations: usize,
    restarts_total: usize,
    density_error_mean: f64,
    density_error_max: f64,
    /// Largest share of CPU time stolen by the hypervisor during one of its trials (0-1).
    steal_max: Option<f64>,
}

fn sweep_row<'a>(param: &'a str, value: String, p: &'a SweepPoint) -> SweepRow<'a> {
    let f = &p.figures;
    SweepRow {
        param,
        value,
        solver: &p.spec,
        status: p.status,
        mean_ms_per_step: p.ms_per_step(),
        median_ms_per_step: f.median_ms_per_step,
        outer_iterations_per_step: f.outer_iterations_per_step,
        steps_at_max_iterations: f.steps_at_max_iterations,
        restarts_total: f.restarts,
        density_error_mean: f.density_error_mean,
        density_error_max: f.density_error_max,
        steal_max: p.steal_max(),
    }
}

/// The rows of `sweep.csv`: every value, then `auto` (rho sweeps).
pub fn sweep_rows(report: &SweepReport) -> Vec<SweepRow<'_>> {
    let param = report.param.as_str();
    let auto = report
        .auto
        .iter()
        .map(|p| sweep_row(param, "auto".into(), p));
    report
        .points
        .iter()
        .map(|p| sweep_row(param, p.value.to_string(), p))
        .chain(auto)
        .collect()
}

/// A row of `convergence.csv`.
#[derive(Serialize)]
pub struct ConvergenceRow<'a> {
    solver: &'a str,
    iteration: usize,
    elapsed_ms: f64,
    error_d: f64,
    increment_d: Option<f64>,
    restarted: bool,
    rho: Option<f64>,
}

/// The rows of `convergence.csv`: every solver's every iteration.
pub fn convergence_rows(report: &ConvergenceReport) -> Vec<ConvergenceRow<'_>> {
    report
        .curves
        .iter()
        .flat_map(|c| {
            c.points.iter().map(|p| ConvergenceRow {
                solver: &c.solver.spec,
                iteration: p.iteration,
                elapsed_ms: p.elapsed_ms,
                error_d: p.error_d,
                increment_d: p.increment_d,
                restarted: p.restarted,
                rho: p.rho,
            })
        })
        .collect()
}

/// A row of `stability.csv`.
#[derive(Serialize)]
pub struct StabilityRow<'a> {
    case: &'a str,
    formulation: &'a str,
    solver: &'a str,
    verdict: pf_schema::StabilityVerdict,
    reason: &'a str,
    steps: usize,
    first_diverged_step: Option<usize>,
    late_density_error: f64,
    worst_mean_density_error: f64,
    kmax_share: f64,
    outer_iterations_per_step: f64,
    safeguards: usize,
    restarts: usize,
    max_speed_m_s: f64,
    max_escaped: usize,
    mean_ms_per_step: f64,
}

fn stability_row(r: &StabilityResult) -> StabilityRow<'_> {
    let f = &r.figures;
    StabilityRow {
        case: &r.case,
        formulation: &r.formulation,
        solver: &r.solver,
        verdict: r.verdict,
        reason: &r.reason,
        steps: f.steps,
        first_diverged_step: f.first_diverged_step,
        late_density_error: r.late_density_error,
        worst_mean_density_error: f.worst_mean_density_error,
        kmax_share: r.kmax_share,
        outer_iterations_per_step: f.outer_iterations_per_step,
        safeguards: f.safeguards,
        restarts: f.restarts,
        max_speed_m_s: f.max_speed_m_s,
        max_escaped: f.max_escaped,
        mean_ms_per_step: f.mean_ms_per_step,
    }
}

/// The rows of `stability.csv`: the suite, then the grid.
pub fn stability_rows(report: &StabilityReport) -> Vec<StabilityRow<'_>> {
    report
        .results
        .iter()
        .chain(&report.grid)
        .map(stability_row)
        .collect()
}

/// The rows of `frontier.csv`: every probe, as the report holds it.
pub fn frontier_rows(report: &FrontierReport) -> &[FrontierProbe] {
    &report.probes
}

/// A row of `perf.csv`: the report's row with its trials' range.
#[derive(Serialize)]
pub struct PerfCsvRow<'a> {
    scene: &'a str,
    fluid_particles: usize,
    boundary_particles: usize,
    threads: usize,
    passes: usize,
    trials: usize,
    /// Median over the trials, as every figure of the row.
    mean_ms_per_step: f64,
    mean_ms_per_step_min: Option<f64>,
    mean_ms_per_step_max: Option<f64>,
    median_ms_per_step: f64,
    cpu_ms_per_step: Option<f64>,
    local_global_ms: f64,
    neighbour_ms: f64,
    other_ms: f64,
    extra_mean_ms_per_step: Option<f64>,
    ms_per_extra_pass: Option<f64>,
    ns_per_particle_per_pass: f64,
    peak_rss_mib: Option<f64>,
    estimated_peak_mib: Option<f64>,
    bytes_per_fluid_particle: Option<f64>,
    speedup_vs_1_thread: Option<f64>,
    /// Largest share of CPU time stolen by the hypervisor during one of its trials (0-1).
    steal_max: Option<f64>,
}

/// The rows of `perf.csv`.
pub fn perf_rows(report: &PerfReport) -> Vec<PerfCsvRow<'_>> {
    report
        .rows
        .iter()
        .map(|r| {
            let spread = r.mean_ms_per_step_spread.as_ref();
            PerfCsvRow {
                scene: &r.scene,
                fluid_particles: r.fluid_particles,
                boundary_particles: r.boundary_particles,
                threads: r.threads,
                passes: r.passes,
                trials: spread.map_or(1, |s| s.values.len()),
                mean_ms_per_step: r.mean_ms_per_step,
                mean_ms_per_step_min: spread.map(|s| s.min),
                mean_ms_per_step_max: spread.map(|s| s.max),
                median_ms_per_step: r.median_ms_per_step,
                cpu_ms_per_step: r.cpu_ms_per_step,
                local_global_ms: r.local_global_ms,
                neighbour_ms: r.neighbour_ms,
                other_ms: r.other_ms,
                extra_mean_ms_per_step: r.extra_mean_ms_per_step,
                ms_per_extra_pass: r.ms_per_extra_pass,
                ns_per_particle_per_pass: r.ns_per_particle_per_pass,
                peak_rss_mib: r.peak_rss_mib,
                estimated_peak_mib: r.estimated_peak_mib,
                bytes_per_fluid_particle: r.bytes_per_fluid_particle,
                speedup_vs_1_thread: r.speedup_vs_1_thread,
                steal_max: r.steal_max,
            }
        })
        .collect()
}

/// A row of `roofline.csv`: one phase of one perf row against the roofs (docs/design.md
/// §5.14).
#[derive(Serialize)]
pub struct RooflineCsvRow<'a> {
    scene: &'a str,
    threads: usize,
    phase: &'a str,
    ms_per_step: f64,
    gflops: f64,
    compulsory_gbs: f64,
    gathered_gbs: f64,
    flops_per_compulsory_byte: f64,
    bound_ms: f64,
    fraction_of_bound: f64,
}

/// The rows of `roofline.csv`: every phase of every perf row that counted them.
pub fn roofline_rows(report: &PerfReport) -> Vec<RooflineCsvRow<'_>> {
    let phases = report
        .rows
        .iter()
        .flat_map(|r| r.roofline.iter().map(move |p| (r, p)));
    phases
        .map(|(r, p)| RooflineCsvRow {
            scene: &r.scene,
            threads: r.threads,
            phase: &p.phase,
            ms_per_step: p.ms,
            gflops: p.gflops,
            compulsory_gbs: p.compulsory_gbs,
            gathered_gbs: p.gathered_gbs,
            flops_per_compulsory_byte: p.intensity,
            bound_ms: p.bound_ms,
            fraction_of_bound: p.fraction_of_bound,
        })
        .collect()
}

/// A row of `validate.csv`: one gauge of one run against the experiment.
#[derive(Serialize)]
pub struct ValidationRow<'a> {
    particle_radius_m: f64,
    fluid_particles: usize,
    solver: &'a str,
    status: RunStatus,
    simulated_s: f64,
    gauge: &'a str,
    x_m: f64,
    rms_m: f64,
    rms_of_peak: f64,
    arrival_s: Option<f64>,
    measured_arrival_s: Option<f64>,
    arrival_error_s: Option<f64>,
    mean_ms_per_step: f64,
    steps: usize,
    max_escaped: usize,
}

/// The rows of `validate.csv`: run by run, gauge by gauge.
pub fn validation_rows(report: &ValidationReport) -> Vec<ValidationRow<'_>> {
    let mut rows = Vec::new();
    for run in &report.runs {
        for (error, gauge) in run.gauges.iter().zip(&report.gauges) {
            rows.push(ValidationRow {
                particle_radius_m: run.particle_radius,
                fluid_particles: run.fluid_particles,
                solver: &run.solver,
                status: run.status,
                simulated_s: run.simulated_s,
                gauge: &gauge.name,
                x_m: gauge.x,
                rms_m: error.rms_m,
                rms_of_peak: error.rms_of_peak,
                arrival_s: error.arrival_s,
                measured_arrival_s: gauge.arrival_s,
                arrival_error_s: error.arrival_error_s,
                mean_ms_per_step: run.figures.mean_ms_per_step,
                steps: run.figures.steps,
                max_escaped: run.figures.max_escaped,
            });
        }
    }
    rows
}

/// A row of `precision.csv`: one outer iteration of one measured step.
#[derive(Serialize)]
pub struct PrecisionRow<'a> {
    problem: &'a str,
    solver: &'a str,
    repeat: usize,
    iteration: usize,
    wall_ms: f64,
    cpu_ms: f64,
    work_units: u64,
    neighbour_pairs: u64,
    density_sums: u64,
    projection_updates: u64,
    local_reads: u64,
    global_reads: u64,
    prepare_reads: u64,
    accelerator_reads: u64,
    density_mean: f64,
    density_p99: f64,
    density_max: f64,
    residual_d: f64,
    distance_rms_d: Option<f64>,
    distance_max_d: Option<f64>,
}

/// The rows of `precision.csv`: every point of every curve.
pub fn precision_rows(r: &PrecisionReport) -> Vec<PrecisionRow<'_>> {
    r.curves
        .iter()
        .flat_map(|c| {
            c.points.iter().map(move |p| PrecisionRow {
                problem: &c.problem,
                solver: &c.solver,
                repeat: c.repeat,
                iteration: p.iteration,
                wall_ms: p.wall_ms,
                cpu_ms: p.cpu_ms,
                work_units: p.work.units,
                neighbour_pairs: p.work.neighbour_pairs,
                density_sums: p.work.density_sums,
                projection_updates: p.work.projection_updates,
                local_reads: p.work.local_reads,
                global_reads: p.work.global_reads,
                prepare_reads: p.work.prepare_reads,
                accelerator_reads: p.work.accelerator_reads,
                density_mean: p.density_mean,
                density_p99: p.density_p99,
                density_max: p.density_max,
                residual_d: p.residual_d,
                distance_rms_d: p.distance_rms_d,
                distance_max_d: p.distance_max_d,
            })
        })
        .collect()
}
