//! The analysis of work-precision curves (docs/design.md §5.13), pure functions of the
//! curves: each solver's cost to reach each accuracy target, the groups of solvers that
//! compute the same iterates, ties, the plain iteration's contraction, and performance
//! profiles (Dolan and Moré 2002) and data profiles (Moré and Wild 2009) over every
//! (problem, target) pair.

use std::collections::BTreeMap;

use pf_schema::{
    AccuracyMeasure, CostMeasure, EqualAccuracy, PrecisionCurve, PrecisionPoint, Problem,
    ProfileCurve, Profiles, ReachedCost, SolverGroup, Target,
};

use super::stats::spread_of;

/// Two accuracy curves agree when every common point differs by at most this share of the
/// larger: solvers that compute the same iterates in exact arithmetic differ by rounding,
/// which a non-contracting iteration (`neighbor_count`) amplifies to about 1e-3 over 300
/// iterations, while an accelerator changes the accuracy by far more within a few.
const SAME_ITERATES: f64 = 1e-3;

/// Curves of the same iterates may stop (at the finest target) this many iterations apart.
const SAME_LENGTH: usize = 2;

/// The iterations two curves are compared over: rounding, which a non-contracting
/// iteration amplifies, separates the exact solves beyond about 100 iterations of
/// `neighbor_count` (measured on the 30k dam break), while an accelerator changes the
/// accuracy within a few.
const SAME_PREFIX: usize = 50;

/// Work counts within this share of the best are tied with it (the count is exact; the
/// share only absorbs a constant difference such as a preparation).
const WORK_TIE: f64 = 0.01;

/// The factors of a performance profile: 1 to 100, 12 per decade.
pub(crate) fn profile_factors() -> Vec<f64> {
    (0..=24).map(|i| 10f64.powf(i as f64 / 12.0)).collect()
}

/// The budgets of a data profile: 1 to 10,000 first iterations, 8 per decade.
pub(crate) fn data_budgets() -> Vec<f64> {
    (0..=32).map(|i| 10f64.powf(i as f64 / 8.0)).collect()
}

/// The first point of `curve` that reaches `target`.
pub(crate) fn first_reaching<'a>(
    curve: &'a PrecisionCurve,
    target: &Target,
) -> Option<&'a PrecisionPoint> {
    curve.points.iter().find(|p| {
        p.accuracy(target.measure)
            .is_some_and(|a| a <= target.value)
    })
}

/// The curves of one solver on one problem, by repeat.
type Trials<'a> = Vec<&'a PrecisionCurve>;

/// The curves by problem, then by solver (in the order the solvers first appear).
fn by_problem(curves: &[PrecisionCurve]) -> BTreeMap<&str, Vec<(&str, Trials<'_>)>> {
    let mut out: BTreeMap<&str, Vec<(&str, Trials)>> = BTreeMap::new();
    for c in curves {
        let solvers = out.entry(c.problem.as_str()).or_default();
        match solvers.iter_mut().find(|(s, _)| *s == c.solver) {
            Some((_, trials)) => trials.push(c),
            None => solvers.push((c.solver.as_str(), vec![c])),
        }
    }
    out
}

/// A solver's cost to reach `target` over its trials: reached only if every trial reaches
/// it (at the same iteration, since the iterates do not depend on the timing).
fn reached(solver: &str, group: usize, trials: &[&PrecisionCurve], target: &Target) -> ReachedCost {
    let firsts: Option<Vec<&PrecisionPoint>> =
        trials.iter().map(|c| first_reaching(c, target)).collect();
    let spread = |m: CostMeasure, f: &[&PrecisionPoint]| {
        spread_of(&f.iter().map(|p| p.cost(m)).collect::<Vec<_>>())
    };
    match firsts.filter(|f| !f.is_empty()) {
        Some(f) => ReachedCost {
            solver: solver.to_string(),
            group,
            iteration: Some(f[0].iteration),
            wall_ms: Some(spread(CostMeasure::Wall, &f)),
            cpu_ms: Some(spread(CostMeasure::Cpu, &f)),
            work_units: Some(f[0].work.units),
            tied_with_best: false,
        },
        None => ReachedCost {
            solver: solver.to_string(),
            group,
            iteration: None,
            wall_ms: None,
            cpu_ms: None,
            work_units: None,
            tied_with_best: false,
        },
    }
}

/// Whether `r`'s cost by `measure` cannot be told from `best`'s: overlapping intervals of
/// the median for the timed measures, within [`WORK_TIE`] for counted work.
fn tied(r: &ReachedCost, best: &ReachedCost, measure: CostMeasure) -> bool {
    match measure {
        CostMeasure::Wall => {
            matches!((&r.wall_ms, &best.wall_ms), (Some(a), Some(b)) if a.overlaps(b))
        }
        CostMeasure::Cpu => {
            matches!((&r.cpu_ms, &best.cpu_ms), (Some(a), Some(b)) if a.overlaps(b))
        }
        CostMeasure::Work => match (r.work_units, best.work_units) {
            (Some(a), Some(b)) => (a as f64) <= (b as f64) * (1.0 + WORK_TIE),
            _ => false,
        },
    }
}

/// The targets that apply to `problem`: every density target; the distance targets only
/// where its fixed point is certified.
fn targets_of<'a>(problem: &Problem, targets: &'a [Target]) -> impl Iterator<Item = &'a Target> {
    let certified = problem.fixed_point.as_ref().is_some_and(|f| f.certified);
    targets
        .iter()
        .filter(move |t| t.measure == AccuracyMeasure::Density || certified)
}

/// The equal-accuracy rows: per problem and applicable target, every solver's cost, the
/// cheapest by `headline` first, those tied with it marked, those that never reach it last.
pub(crate) fn equal_accuracy(
    problems: &[Problem],
    curves: &[PrecisionCurve],
    groups: &[SolverGroup],
    targets: &[Target],
    headline: CostMeasure,
) -> Vec<EqualAccuracy> {
    let by = by_problem(curves);
    let mut rows = Vec::new();
    for problem in problems {
        let Some(solvers) = by.get(problem.id.as_str()) else {
            continue;
        };
        for target in targets_of(problem, targets) {
            let mut costs: Vec<ReachedCost> = solvers
                .iter()
                .map(|(s, trials)| {
                    let group = group_of(groups, &problem.formulation, s);
                    reached(s, group, trials, target)
                })
                .collect();
            let key = |r: &ReachedCost| r.median_cost(headline).unwrap_or(f64::INFINITY);
            costs.sort_by(|a, b| key(a).total_cmp(&key(b)));
            if let Some(best) = costs.first().cloned().filter(|b| b.iteration.is_some()) {
                for r in &mut costs {
                    r.tied_with_best = tied(r, &best, headline);
                }
            }
            rows.push(EqualAccuracy {
                problem: problem.id.clone(),
                target: *target,
                costs,
            });
        }
    }
    rows
}

/// The group of `solver` in `formulation` (0 when it is in none).
fn group_of(groups: &[SolverGroup], formulation: &str, solver: &str) -> usize {
    groups
        .iter()
        .find(|g| g.formulation == formulation && g.solvers.iter().any(|s| s == solver))
        .map_or(0, |g| g.group)
}

/// Whether two curves have the same accuracy at every common iteration of the first
/// [`SAME_PREFIX`] and about the same length there.
fn same_iterates(a: &PrecisionCurve, b: &PrecisionCurve) -> bool {
    let close = |x: f64, y: f64| (x - y).abs() <= SAME_ITERATES * x.abs().max(y.abs()) + 1e-300;
    let prefix = |n: usize| n.min(SAME_PREFIX);
    prefix(a.points.len()).abs_diff(prefix(b.points.len())) <= SAME_LENGTH
        && !a.points.is_empty()
        && !b.points.is_empty()
        && a.points
            .iter()
            .zip(&b.points)
            .take(SAME_PREFIX)
            .all(|(p, q)| {
                close(p.density_mean, q.density_mean)
                    && match (p.distance_rms_d, q.distance_rms_d) {
                        (Some(x), Some(y)) => close(x, y),
                        (None, None) => true,
                        _ => false,
                    }
            })
}

/// The groups of solvers whose first trials agree on every problem of a formulation, each
/// group's solvers in the order they first appear, groups numbered from 1 per formulation.
pub(crate) fn solver_groups(problems: &[Problem], curves: &[PrecisionCurve]) -> Vec<SolverGroup> {
    let by = by_problem(curves);
    let mut formulations: Vec<&str> = problems.iter().map(|p| p.formulation.as_str()).collect();
    formulations.dedup();
    let mut groups = Vec::new();
    for formulation in formulations {
        let of_it: Vec<&Vec<(&str, Trials)>> = problems
            .iter()
            .filter(|p| p.formulation == formulation)
            .filter_map(|p| by.get(p.id.as_str()))
            .collect();
        let mut solvers: Vec<&str> = of_it
            .iter()
            .flat_map(|s| s.iter().map(|(n, _)| *n))
            .collect();
        let mut seen = std::collections::BTreeSet::new();
        solvers.retain(|s| seen.insert(*s));
        let agree = |a: &str, b: &str| {
            of_it.iter().all(|list| {
                let first = |n: &str| list.iter().find(|(s, _)| *s == n).map(|(_, t)| t[0]);
                matches!((first(a), first(b)), (Some(x), Some(y)) if same_iterates(x, y))
            })
        };
        let mut formed: Vec<Vec<String>> = Vec::new();
        for s in solvers {
            match formed.iter_mut().find(|g| agree(&g[0], s)) {
                Some(g) => g.push(s.to_string()),
                None => formed.push(vec![s.to_string()]),
            }
        }
        groups.extend(
            formed
                .into_iter()
                .enumerate()
                .map(|(i, solvers)| SolverGroup {
                    formulation: formulation.to_string(),
                    group: i + 1,
                    solvers,
                }),
        );
    }
    groups
}

/// The plain iteration's contraction on one curve: the geometric mean of the residual
/// ratios `r(k+1) / r(k)` over the second half of the curve (none below 4 points or with a
/// non-positive residual).
pub(crate) fn contraction(curve: &PrecisionCurve) -> Option<f64> {
    let r: Vec<f64> = curve.points.iter().map(|p| p.residual_d).collect();
    if r.len() < 4 || r.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    let half = &r[r.len() / 2..];
    let logs: f64 = half.windows(2).map(|w| (w[1] / w[0]).ln()).sum();
    Some((logs / (half.len() - 1) as f64).exp())
}

/// The performance and data profiles of every formulation under every cost measure, over
/// the equal-accuracy rows that some solver reaches (each row one problem; a target below
/// what even the fixed point reaches tells no solver from another); a solver that never
/// reaches a row's target fails it.
pub(crate) fn profiles(
    problems: &[Problem],
    curves: &[PrecisionCurve],
    rows: &[EqualAccuracy],
) -> Vec<Profiles> {
    let formulation_of = |id: &str| {
        problems
            .iter()
            .find(|p| p.id == id)
            .map(|p| p.formulation.clone())
    };
    let mut formulations: Vec<String> = problems.iter().map(|p| p.formulation.clone()).collect();
    formulations.dedup();
    let firsts = first_iteration_costs(curves);
    let mut out = Vec::new();
    for formulation in &formulations {
        let of_it: Vec<&EqualAccuracy> = rows
            .iter()
            .filter(|r| formulation_of(&r.problem).as_ref() == Some(formulation))
            .filter(|r| r.costs.iter().any(|c| c.iteration.is_some()))
            .collect();
        for measure in CostMeasure::ALL {
            let unit = |r: &EqualAccuracy| firsts.get(&(r.problem.clone(), measure)).copied();
            out.push(Profiles {
                formulation: formulation.clone(),
                cost: measure,
                problems: of_it.len(),
                performance: performance_profile(&of_it, measure),
                data: data_profile(&of_it, measure, &unit),
            });
        }
    }
    out
}

/// The cheapest first-iteration cost of each problem, by measure: the unit of its data
/// profile (the cost of one iteration of the cheapest solver).
fn first_iteration_costs(curves: &[PrecisionCurve]) -> BTreeMap<(String, CostMeasure), f64> {
    let mut out: BTreeMap<(String, CostMeasure), f64> = BTreeMap::new();
    for c in curves {
        let Some(first) = c.points.first() else {
            continue;
        };
        for m in CostMeasure::ALL {
            let v = first.cost(m);
            let e = out.entry((c.problem.clone(), m)).or_insert(f64::INFINITY);
            *e = e.min(v);
        }
    }
    out
}

/// The solvers of `rows`, in the order they first appear.
fn solvers_of(rows: &[&EqualAccuracy]) -> Vec<String> {
    let mut solvers: Vec<String> = Vec::new();
    for r in rows {
        for c in &r.costs {
            if !solvers.contains(&c.solver) {
                solvers.push(c.solver.clone());
            }
        }
    }
    solvers
}

/// The cost of `solver` in `row` by `measure` (none: failed or absent).
fn cost_in(row: &EqualAccuracy, solver: &str, measure: CostMeasure) -> Option<f64> {
    row.costs
        .iter()
        .find(|c| c.solver == solver)
        .and_then(|c| c.median_cost(measure))
}

/// `rho_s(f)`: the share of rows in which solver s's cost is at most f times the row's
/// best.
pub(crate) fn performance_profile(
    rows: &[&EqualAccuracy],
    measure: CostMeasure,
) -> Vec<ProfileCurve> {
    let best: Vec<Option<f64>> = rows
        .iter()
        .map(|r| {
            r.costs
                .iter()
                .filter_map(|c| c.median_cost(measure))
                .min_by(f64::total_cmp)
        })
        .collect();
    share_curves(rows, measure, &profile_factors(), |i, f| {
        best[i].map(|b| f * b)
    })
}

/// `d_s(alpha)`: the share of rows in which solver s's cost is at most alpha units of the
/// row's problem (its cheapest first iteration).
fn data_profile(
    rows: &[&EqualAccuracy],
    measure: CostMeasure,
    unit: &dyn Fn(&EqualAccuracy) -> Option<f64>,
) -> Vec<ProfileCurve> {
    let units: Vec<Option<f64>> = rows.iter().map(|r| unit(r)).collect();
    share_curves(rows, measure, &data_budgets(), |i, a| {
        units[i].map(|u| a * u)
    })
}

/// For each solver and each x of `xs`, the share of rows whose cost is at most
/// `limit(row, x)` (a row without a limit counts as failed).
fn share_curves(
    rows: &[&EqualAccuracy],
    measure: CostMeasure,
    xs: &[f64],
    limit: impl Fn(usize, f64) -> Option<f64>,
) -> Vec<ProfileCurve> {
    let n = rows.len().max(1) as f64;
    solvers_of(rows)
        .into_iter()
        .map(|solver| {
            let points = xs
                .iter()
                .map(|&x| {
                    let solved = rows
                        .iter()
                        .enumerate()
                        .filter(|(i, r)| {
                            // A relative margin keeps a cost equal to the limit inside it.
                            matches!((cost_in(r, &solver, measure), limit(*i, x)),
                                (Some(c), Some(l)) if c <= l * (1.0 + 1e-12))
                        })
                        .count();
                    (x, solved as f64 / n)
                })
                .collect();
            ProfileCurve { solver, points }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use pf_schema::CountedWork;

    fn point(iteration: usize, cpu_ms: f64, density_mean: f64) -> PrecisionPoint {
        PrecisionPoint {
            iteration,
            wall_ms: cpu_ms,
            cpu_ms,
            work: CountedWork {
                units: (cpu_ms * 10.0) as u64,
                ..CountedWork::default()
            },
            density_mean,
            density_p99: density_mean,
            density_max: density_mean,
            residual_d: density_mean,
            distance_rms_d: None,
            distance_max_d: None,
        }
    }

    /// A curve whose iteration k costs `step * k` ms and reaches density 10^-k.
    fn curve(problem: &str, solver: &str, step: f64, iterations: usize) -> PrecisionCurve {
        PrecisionCurve {
            problem: problem.into(),
            solver: solver.into(),
            repeat: 0,
            points: (1..=iterations)
                .map(|k| point(k, step * k as f64, 10f64.powi(-(k as i32))))
                .collect(),
            message: None,
        }
    }

    fn problem(id: &str) -> Problem {
        Problem {
            id: id.into(),
            scene_name: "s".into(),
            time_s: 0.0,
            state_file: String::new(),
            fluid_particles: 1,
            formulation: "selection".into(),
            relaxation: "none".into(),
            fixed_point: None,
            contraction: None,
        }
    }

    #[test]
    fn profiles_of_a_hand_made_table_are_known() {
        // Two problems, one target (1e-3: iteration 3 of every curve). On p1, A costs 3 ms and
        // B 6 ms; on p2, A stops after 2 iterations (fails) and B costs 6 ms.
        let problems = [problem("p1"), problem("p2")];
        let curves = [
            curve("p1", "A", 1.0, 5),
            curve("p1", "B", 2.0, 5),
            curve("p2", "A", 1.0, 2),
            curve("p2", "B", 2.0, 5),
        ];
        let target = [Target {
            measure: AccuracyMeasure::Density,
            value: 1e-3,
        }];
        let groups = solver_groups(&problems, &curves);
        let rows = equal_accuracy(&problems, &curves, &groups, &target, CostMeasure::Cpu);
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].costs[0].solver, "A");
        assert_eq!(rows[0].costs[0].cpu_ms.as_ref().unwrap().median, 3.0);
        assert_eq!(rows[1].costs[0].solver, "B");
        assert_eq!(rows[1].costs[1].iteration, None);
        let all = profiles(&problems, &curves, &rows);
        let cpu = all.iter().find(|p| p.cost == CostMeasure::Cpu).unwrap();
        let at = |c: &ProfileCurve, f: f64| {
            c.points
                .iter()
                .find(|(x, _)| (x - f).abs() < 1e-9)
                .unwrap()
                .1
        };
        let (a, b) = (&cpu.performance[0], &cpu.performance[1]);
        assert_eq!((a.solver.as_str(), b.solver.as_str()), ("A", "B"));
        // A is best on p1 and fails p2: 1/2 at every factor. B is best on p2 and within a
        // factor 2 on p1: 1/2 below 2, 1 from 2 on.
        assert_eq!(at(a, 1.0), 0.5);
        assert_eq!(at(a, 100.0), 0.5);
        assert_eq!(at(b, 1.0), 0.5);
        assert_eq!(at(b, 10f64.powf(3.0 / 12.0)), 0.5);
        assert_eq!(at(b, 10f64.powf(4.0 / 12.0)), 1.0);
        // The data profile's unit is the cheapest first iteration, 1 ms on both problems:
        // A solves p1 within 3 units; B both within 6.
        let (da, db) = (&cpu.data[0], &cpu.data[1]);
        let budget = |i: i32| 10f64.powf(i as f64 / 8.0);
        assert_eq!(at(da, budget(3)), 0.0); // 2.37 units
        assert_eq!(at(da, budget(4)), 0.5); // 3.16 units
        assert_eq!(at(db, budget(6)), 0.0); // 5.62 units
        assert_eq!(at(db, budget(7)), 1.0); // 7.50 units
        // The same accuracies on p1, but A's curve on p2 ends three iterations early: two
        // groups. With A's p2 curve as long as B's they would be one.
        assert_eq!(groups.len(), 2);
        let whole = [
            curves[0].clone(),
            curves[1].clone(),
            curve("p2", "A", 1.0, 5),
            curves[3].clone(),
        ];
        assert_eq!(solver_groups(&problems, &whole).len(), 1);
    }

    #[test]
    fn the_contraction_is_the_mean_ratio_of_the_late_residuals() {
        let mut c = curve("p", "A", 1.0, 8);
        for (k, p) in c.points.iter_mut().enumerate() {
            p.residual_d = 0.9f64.powi(k as i32);
        }
        assert!((contraction(&c).unwrap() - 0.9).abs() < 1e-12);
    }
}
