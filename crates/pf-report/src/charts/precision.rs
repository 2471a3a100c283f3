//! Work-precision charts, built from the report alone: accuracy against cost per problem
//! (log-log, every solver, the trials' spread as horizontal bars; the density error against
//! the headline cost, the distance to X* against each cost), and the performance and data
//! profiles of each formulation and cost measure.

use super::super::chart::{Body, Chart, Series};
use pf_schema::{
    CostMeasure, PrecisionCurve, PrecisionPoint, PrecisionReport, Problem, ProfileCurve, Profiles,
};

/// One solver's work-precision series on `problem`: the first trial's accuracy at each
/// iteration against the median cost of the trials there, the trials' range as bars.
fn series(
    curves: &[&PrecisionCurve],
    measure: CostMeasure,
    accuracy: fn(&PrecisionPoint) -> Option<f64>,
) -> Series {
    let first = curves[0];
    let mut s = Series::line(first.solver.clone(), Vec::new());
    for (k, p) in first.points.iter().enumerate() {
        let Some(y) = accuracy(p) else { continue };
        let mut costs: Vec<f64> = curves
            .iter()
            .filter_map(|c| c.points.get(k))
            .map(|q| q.cost(measure))
            .collect();
        costs.sort_by(f64::total_cmp);
        let median = costs[costs.len() / 2];
        s.points.push((median, y));
        if costs.len() > 1 {
            s.x_bars.push((costs[0], costs[costs.len() - 1], y));
        }
    }
    s
}

/// The work-precision chart of one problem and one accuracy against cost `measure` (the
/// headline cost's chart is `STEM-PROBLEM`, the others' `STEM_COST-PROBLEM`).
fn problem_chart(
    r: &PrecisionReport,
    problem: &Problem,
    (stem, y_label): (&str, &str),
    accuracy: fn(&PrecisionPoint) -> Option<f64>,
    measure: CostMeasure,
) -> Chart {
    let mut solvers: Vec<&str> = Vec::new();
    for c in r.curves.iter().filter(|c| c.problem == problem.id) {
        if !solvers.contains(&c.solver.as_str()) {
            solvers.push(&c.solver);
        }
    }
    let series = solvers
        .iter()
        .filter_map(|s| {
            let trials: Vec<&PrecisionCurve> = r
                .curves
                .iter()
                .filter(|c| c.problem == problem.id && c.solver == *s && !c.points.is_empty())
                .collect();
            (!trials.is_empty()).then(|| series(&trials, measure, accuracy))
        })
        .collect();
    let stem = match measure == r.headline_cost {
        true => stem.to_string(),
        false => format!("{stem}_{measure:?}").to_lowercase(),
    };
    Chart {
        stem: format!("{stem}-{}", pf_schema::path_safe(&problem.id)),
        title: format!(
            "Work-precision: {} ({} particles)",
            problem.id, problem.fluid_particles
        ),
        x_label: format!(
            "cost to iteration k ({}, {} threads)",
            measure.label(),
            r.metadata.threads
        ),
        y_label: y_label.to_string(),
        body: Body::Series {
            series,
            x_log: true,
            y_log: true,
            mark: None,
        },
    }
}

/// Every chart of the report.
pub fn precision_charts(r: &PrecisionReport) -> Vec<Chart> {
    let mut charts = Vec::new();
    for p in &r.problems {
        let density = ("precision_density", "mean density error (fraction of rho0)");
        let headline = r.headline_cost;
        charts.push(problem_chart(
            r,
            p,
            density,
            |q| Some(q.density_mean),
            headline,
        ));
        if p.fixed_point.as_ref().is_some_and(|f| f.certified) {
            let distance = (
                "precision_distance",
                "RMS distance to the fixed point X* (d)",
            );
            let others = CostMeasure::ALL.into_iter().filter(|&m| m != headline);
            for measure in std::iter::once(headline).chain(others) {
                charts.push(problem_chart(r, p, distance, |q| q.distance_rms_d, measure));
            }
        }
    }
    for prof in &r.profiles {
        charts.push(profile_chart(prof, PERFORMANCE));
        charts.push(profile_chart(prof, DATA));
    }
    charts
}

/// What a profile chart shows: its stem and title, its x axis, and its curves.
struct ProfileKind {
    stem: &'static str,
    title: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    curves: fn(&Profiles) -> &[ProfileCurve],
}

const PERFORMANCE: ProfileKind = ProfileKind {
    stem: "performance_profile",
    title: "Performance profile",
    x_label: "factor f of the best solver's cost (ratio)",
    y_label: "share of problems solved within f (fraction)",
    curves: |p| &p.performance,
};

const DATA: ProfileKind = ProfileKind {
    stem: "data_profile",
    title: "Data profile",
    x_label: "budget (multiples of the problem's cheapest first iteration)",
    y_label: "share of problems solved within the budget (fraction)",
    curves: |p| &p.data,
};

/// One profile of a formulation and cost measure, each solver a line on a log x axis.
fn profile_chart(prof: &Profiles, kind: ProfileKind) -> Chart {
    let name = format!("{}-{:?}", prof.formulation, prof.cost).to_lowercase();
    let series = (kind.curves)(prof)
        .iter()
        .map(|c| Series::line(c.solver.clone(), c.points.clone()))
        .collect();
    Chart {
        stem: format!("{}-{name}", kind.stem),
        title: format!(
            "{}, {} ({}, {} problems)",
            kind.title,
            prof.formulation,
            prof.cost.label(),
            prof.problems
        ),
        x_label: kind.x_label.into(),
        y_label: kind.y_label.into(),
        body: Body::Series {
            series,
            x_log: true,
            y_log: false,
            mark: None,
        },
    }
}
