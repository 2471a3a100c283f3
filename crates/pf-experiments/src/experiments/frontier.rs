//! `pfbench frontier`: where each solver's stable region ends along each stress axis
//! (docs/design.md §5.5.1). Per solver, formulation, axis and repeat, short runs (probes)
//! bisect the value at which the suite's verdict (§5.5) turns degraded and diverged. The
//! search is a function of the probes already complete in the directory, so every round is
//! a plan of cases: it resumes, and `pfbench plan` writes the next round for a cluster.

use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use pf_scenes::Scene;
use pf_scenes::format::{FormulationSpec, JitterSpec};
use pf_solvers::Registry;

use super::blow_up::{BLOW_UP_FACTOR, characteristic_speed};
use super::compare::steps_for;
use super::frontier_axes::{AXES, Axis, find_axis};
use super::frontier_search::{Edge, Span, edge, next_positions, non_monotone};
use super::options::{OutputOptions, split_specs};
use super::stability::{STABILITY_SOLVERS, parse_formulations};
use super::verdict::judge;
use crate::error::{Result, bail};
use crate::execute::runner::{Results, Runner, case_dir, complete};
use crate::execute::solver::check_specs;
use crate::experiment::{Context, Experiment, Planned};
use pf_report::{Chart, frontier_charts, frontier_markdown, frontier_rows};
use pf_schema::{
    Case, CaseSummary, Frontier, FrontierAxis, FrontierEdge, FrontierProbe, FrontierReport,
    Metadata, Plan, SCHEMA_VERSION, SceneSource, StabilityBounds, StabilityVerdict as Verdict,
    path_safe, read_steps, write_csv,
};

/// The largest displacement of a repeat's jittered start, in d.
const JITTER_D: f64 = 0.01;
/// The verdict levels whose edges are searched: degraded or worse, and diverged.
const LEVELS: [u8; 2] = [1, 2];

/// Options of `pfbench frontier`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FrontierOptions {
    /// The suite directory: the axes change its `base.json` and `impact.json`.
    pub suite: PathBuf,
    /// Solver specs, comma-separated.
    pub solvers: String,
    /// Formulations, comma-separated.
    pub formulations: String,
    /// Axes, comma-separated (default: every one).
    pub axes: String,
    /// Simulated time per probe (s).
    pub duration: f64,
    /// Searches per line: the scene's start, then starts jittered by 0.01 d.
    pub repeats: usize,
    /// The widest bracket accepted, a fraction of its value.
    pub width: f64,
    /// Bound on the mean density error over a probe's second half (fraction of rho0).
    pub max_density_error: f64,
    /// Largest share of steps at `K_max` of a stable probe.
    pub max_kmax_share: f64,
    /// Threads, output directory, --force, --resume, --quiet.
    pub output: OutputOptions,
}

/// The default axes: every one.
pub fn default_axes() -> String {
    AXES.map(|a| a.name).join(",")
}

/// The default solvers: the stability suite's.
pub const FRONTIER_SOLVERS: &str = STABILITY_SOLVERS;

/// The options, checked: axes, solvers, formulations and the scenes the axes change.
struct Checked {
    axes: Vec<Axis>,
    solvers: Vec<String>,
    formulations: Vec<FormulationSpec>,
    scenes: BTreeMap<&'static str, (PathBuf, Scene)>,
    bounds: StabilityBounds,
}

/// One search: a solver, formulation, axis and repeat.
struct Line<'a> {
    axis: &'a Axis,
    formulation: FormulationSpec,
    solver: &'a str,
    repeat: usize,
}

/// A line's probes so far (position, probe), and the cases of its next round not yet run.
struct Searched {
    probes: Vec<(f64, FrontierProbe)>,
    pending: Vec<Case>,
    cases: Vec<Case>,
}

fn checked(args: &FrontierOptions, registry: &Registry) -> Result<Checked> {
    let mut axes = Vec::new();
    for name in split_specs(&args.axes) {
        let Some(axis) = find_axis(&name) else {
            bail!("--axes: no axis '{name}'; there are: {}", default_axes());
        };
        axes.push(axis);
    }
    let solvers = split_specs(&args.solvers);
    check_specs(registry, "--solvers", &solvers)?;
    let formulations = parse_formulations(&args.formulations)?;
    if !(args.duration > 0.0 && args.duration.is_finite()) {
        bail!("--duration must be positive, got {}", args.duration);
    }
    if !(args.width > 0.0 && args.width < 1.0) {
        bail!("--width must lie in (0, 1), got {}", args.width);
    }
    if args.repeats == 0 {
        bail!("--repeats must be at least 1");
    }
    let mut scenes = BTreeMap::new();
    for axis in &axes {
        let file = args.suite.join(format!("{}.json", axis.scene));
        let scene = pf_scenes::load(&file)?;
        if let Some(why) = axis.refusal(&scene) {
            bail!("{}: axis {}: {why}", file.display(), axis.name);
        }
        scenes.insert(axis.scene, (file, scene));
    }
    let bounds = StabilityBounds {
        max_density_error: args.max_density_error,
        max_kmax_share: args.max_kmax_share,
        blow_up_factor: BLOW_UP_FACTOR,
    };
    Ok(Checked {
        axes,
        solvers,
        formulations,
        scenes,
        bounds,
    })
}

/// Every line of the options, axis by axis.
fn lines(c: &Checked, repeats: usize) -> Vec<Line<'_>> {
    let mut lines = Vec::new();
    for axis in &c.axes {
        for &formulation in &c.formulations {
            for solver in &c.solvers {
                for repeat in 0..repeats {
                    lines.push(Line {
                        axis,
                        formulation,
                        solver,
                        repeat,
                    });
                }
            }
        }
    }
    lines
}

/// `x` to six significant digits: a decimal that JSON stores and reads back bit for bit, so
/// a case read from its summary equals the case planned (serde_json's fast path is exact
/// for such numbers, not for every 17-digit one).
fn decimal(x: f64) -> f64 {
    format!("{x:.5e}").parse().unwrap_or(x)
}

/// The value of `line`'s axis at position `u`, as probed and reported.
fn probed_value(line: &Line, u: f64) -> f64 {
    decimal(line.axis.span.value(u))
}

/// The probe of `line` at position `u`: its case and the scene it runs, as changed.
fn probe_case(
    line: &Line,
    u: f64,
    c: &Checked,
    args: &FrontierOptions,
    threads: usize,
) -> Result<(Case, Scene)> {
    let (file, scene) = &c.scenes[line.axis.scene];
    let value = probed_value(line, u);
    let (mut overrides, stop) = line.axis.apply(value, scene);
    overrides.stiffness = overrides.stiffness.map(decimal);
    overrides.block_spacing = overrides.block_spacing.map(decimal);
    overrides.formulation = Some(line.formulation);
    if line.repeat > 0 {
        overrides.jitter = Some(JitterSpec {
            amplitude: JITTER_D,
            seed: line.repeat as u64,
        });
    }
    let mut changed = scene.clone();
    overrides.apply(&mut changed);
    let steps = steps_for(args.duration, &changed.time_step)?;
    let blow_up = decimal(BLOW_UP_FACTOR * characteristic_speed(&changed));
    // Positions are dyadic with at most 10 halvings: 1024 u is a whole number.
    let id = path_safe(&format!(
        "{}-{}-{}-r{}-u{:04}",
        line.axis.name,
        line.formulation.name(),
        line.solver,
        line.repeat,
        (1024.0 * u).round() as u32
    ));
    let label = format!(
        "{} = {value:.4} {} {} (repeat {})",
        line.axis.name,
        line.formulation.name(),
        line.solver,
        line.repeat
    );
    let case = Case::simulate(
        id,
        label,
        SceneSource::File(file.clone()),
        line.solver,
        steps,
        threads,
    )
    .with_overrides(overrides)
    .with_stop(stop)
    .until(Some(args.duration))
    .stop_at_blow_up(blow_up)
    .with_repeat(line.repeat);
    Ok((case, changed))
}

/// The level of a verdict for the search: stable 0, degraded 1, diverged or failed 2; none
/// for a probe not yet judged.
fn level(verdict: Verdict) -> Option<u8> {
    match verdict {
        Verdict::Stable => Some(0),
        Verdict::Degraded => Some(1),
        Verdict::Diverged | Verdict::Failed => Some(2),
        Verdict::Incomplete => None,
    }
}

/// The judged probes' positions and verdict levels, for the search.
fn levels(probes: &[(f64, FrontierProbe)]) -> Vec<(f64, u8)> {
    probes
        .iter()
        .filter_map(|(u, p)| level(p.verdict).map(|l| (*u, l)))
        .collect()
}

/// A complete probe judged (§5.5).
fn judged(
    dir: &Path,
    line: &Line,
    case: &Case,
    scene: &Scene,
    summary: &CaseSummary,
    bounds: &StabilityBounds,
) -> FrontierProbe {
    let rows = read_steps(&case_dir(dir, &case.id).join("steps.csv")).unwrap_or_default();
    let speed = characteristic_speed(scene);
    let (verdict, reason, late, share) = judge(
        summary.status,
        summary.message.as_deref(),
        &rows,
        &summary.figures,
        bounds,
        bounds.blow_up_factor * speed,
        line.axis.kmax,
    );
    FrontierProbe {
        case: case.id.clone(),
        axis: line.axis.name.to_string(),
        formulation: line.formulation.name().to_string(),
        solver: line.solver.to_string(),
        repeat: line.repeat,
        value: 0.0,
        verdict,
        reason,
        late_density_error: late,
        max_escaped: summary.figures.max_escaped,
        speed_ratio: summary.figures.max_speed_m_s / speed,
        kmax_share: share,
        start_density: summary
            .fluid_start
            .as_ref()
            .and_then(|f| f.interior_density),
        steps: rows.len(),
    }
}

/// The search of `line` as far as the complete probes in `dir` take it.
fn search(
    line: &Line,
    c: &Checked,
    args: &FrontierOptions,
    dir: &Path,
    threads: usize,
) -> Result<Searched> {
    let mut found = Searched {
        probes: Vec::new(),
        pending: Vec::new(),
        cases: Vec::new(),
    };
    let span = &line.axis.span;
    loop {
        let levels = levels(&found.probes);
        let next = next_positions(span, &levels, &LEVELS, args.width);
        if next.is_empty() {
            return Ok(found);
        }
        for u in next {
            let (case, scene) = probe_case(line, u, c, args, threads)?;
            match complete(dir, &case) {
                Some(summary) if summary.status != pf_schema::RunStatus::Interrupted => {
                    let mut probe = judged(dir, line, &case, &scene, &summary, &c.bounds);
                    probe.value = probed_value(line, u);
                    found.probes.push((u, probe));
                }
                _ => found.pending.push(case.clone()),
            }
            found.cases.push(case);
        }
        if !found.pending.is_empty() {
            return Ok(found);
        }
    }
}

/// An edge in values.
fn edge_report(
    span: &Span,
    probes: &[(f64, u8)],
    level: u8,
    width: f64,
    failed: bool,
) -> FrontierEdge {
    let value = |u: f64| decimal(span.value(u));
    let (kind, below, at) = match edge(span, probes, level, width) {
        Edge::Unprobed => ("unfinished", None, None),
        Edge::AtEasyEnd if failed => ("failed", None, None),
        Edge::AtEasyEnd => ("at_easy_end", None, Some(value(0.0))),
        Edge::BeyondHardEnd => ("beyond_hard_end", Some(value(1.0)), None),
        Edge::Found { below, at } => ("found", Some(value(below)), Some(value(at))),
        Edge::Open { below, at } => ("unfinished", Some(value(below)), Some(value(at))),
    };
    FrontierEdge {
        kind: kind.to_string(),
        below,
        at,
    }
}

/// A line's frontier from its probes.
fn frontier(line: &Line, searched: &Searched, width: f64) -> Frontier {
    let levels = levels(&searched.probes);
    let failed = searched
        .probes
        .iter()
        .any(|(u, p)| *u == 0.0 && p.verdict == Verdict::Failed);
    let span = &line.axis.span;
    Frontier {
        axis: line.axis.name.to_string(),
        formulation: line.formulation.name().to_string(),
        solver: line.solver.to_string(),
        repeat: line.repeat,
        unstable: edge_report(span, &levels, 1, width, failed),
        diverged: edge_report(span, &levels, 2, width, failed),
        non_monotone: LEVELS.iter().any(|&l| non_monotone(&levels, l)),
    }
}

/// `pfbench frontier`.
pub(crate) struct StabilityFrontier;

impl Experiment for StabilityFrontier {
    type Options = FrontierOptions;
    type Report = FrontierReport;

    fn name(&self) -> &'static str {
        "frontier"
    }

    fn report_file(&self) -> &'static str {
        "frontier.json"
    }

    fn markdown_file(&self) -> Option<&'static str> {
        Some("frontier.md")
    }

    fn output<'a>(&self, options: &'a mut FrontierOptions) -> &'a mut OutputOptions {
        &mut options.output
    }

    fn subject(&self, args: &FrontierOptions, registry: &Registry) -> Result<String> {
        checked(args, registry)?;
        Ok("frontier".to_string())
    }

    /// Every probe complete so far and the next round's.
    fn plan(&self, args: &FrontierOptions, context: &Context) -> Result<Planned> {
        let c = checked(args, &context.registry)?;
        let mut cases = Vec::new();
        for line in lines(&c, args.repeats) {
            cases.extend(search(&line, &c, args, &context.dir, context.threads)?.cases);
        }
        Ok(Plan::new("frontier", cases).into())
    }

    /// Round after round until no line needs a probe (or Ctrl-C).
    fn run(
        &self,
        args: &FrontierOptions,
        context: &Context,
        runner: &mut Runner,
    ) -> Result<FrontierReport> {
        let c = checked(args, &context.registry)?;
        let mut recorded = HashSet::new();
        loop {
            let mut round = Vec::new();
            let mut pending = 0;
            for line in lines(&c, args.repeats) {
                let searched = search(&line, &c, args, &context.dir, context.threads)?;
                pending += searched.pending.len();
                round.extend(
                    searched
                        .cases
                        .into_iter()
                        .filter(|case| recorded.insert(case.id.clone())),
                );
            }
            if pending == 0 {
                break;
            }
            if runner.collecting() {
                bail!(
                    "{}: the search needs {pending} more probes (its next round): plan them with \
                     `pfbench plan frontier ... --resume --out {}`, run them, then collect again",
                    context.dir.display(),
                    context.dir.display()
                );
            }
            if round.is_empty() {
                bail!(
                    "{}: {pending} probes ran but their summaries do not read back as the cases \
                     planned; the search cannot go on",
                    context.dir.display()
                );
            }
            if runner.run(&Plan::new("frontier", round))?.interrupted {
                break;
            }
        }
        self.collect(args, context, &Results::default())
    }

    fn collect(
        &self,
        args: &FrontierOptions,
        context: &Context,
        _results: &Results,
    ) -> Result<FrontierReport> {
        let c = checked(args, &context.registry)?;
        let mut report = FrontierReport {
            schema_version: SCHEMA_VERSION,
            metadata: context.metadata.clone(),
            suite: args.suite.display().to_string(),
            bounds: c.bounds,
            duration_s: args.duration,
            width: args.width,
            jitter_d: JITTER_D,
            solvers: c.solvers.clone(),
            formulations: c
                .formulations
                .iter()
                .map(|f| f.name().to_string())
                .collect(),
            axes: c.axes.iter().map(axis_info).collect(),
            frontiers: Vec::new(),
            probes: Vec::new(),
        };
        for line in lines(&c, args.repeats) {
            let searched = search(&line, &c, args, &context.dir, context.threads)?;
            report
                .frontiers
                .push(frontier(&line, &searched, args.width));
            let mut probes: Vec<FrontierProbe> =
                searched.probes.into_iter().map(|(_, p)| p).collect();
            probes.sort_by(|a, b| a.value.total_cmp(&b.value));
            report.probes.extend(probes);
        }
        Ok(report)
    }

    fn metadata<'a>(&self, report: &'a FrontierReport) -> &'a Metadata {
        &report.metadata
    }

    fn markdown(&self, report: &FrontierReport) -> String {
        frontier_markdown(report)
    }

    fn charts(&self, report: &FrontierReport) -> Vec<Chart> {
        frontier_charts(report)
    }

    fn write_csv(&self, dir: &Path, report: &FrontierReport) -> Result<usize> {
        write_csv(&dir.join("frontier.csv"), frontier_rows(report))?;
        Ok(1)
    }
}

/// An axis as the report describes it.
fn axis_info(axis: &Axis) -> FrontierAxis {
    FrontierAxis {
        name: axis.name.to_string(),
        what: axis.what.to_string(),
        scene: axis.scene.to_string(),
        easy: axis.span.easy,
        hard: axis.span.hard,
        scale: format!("{:?}", axis.span.scale).to_lowercase(),
    }
}
