//! The text of a bank and of work-precision: the answer first (per formulation, which
//! solver reaches the targets at the least cost, from the performance profiles), then the
//! problems and their fixed points, the solver groups, where the cost measures disagree,
//! the profiles, and the equal-accuracy table.

use std::fmt::Write as _;

use pf_schema::{
    AccuracyMeasure, BankReport, CostMeasure, EqualAccuracy, PrecisionReport, Profiles,
    ReachedCost, Spread, Target,
};

use super::numbers::thousands;

/// The bank's states, one row each (Markdown).
pub fn bank_markdown(r: &BankReport) -> String {
    let mut s = String::from(
        "Start states saved at the start of the first step at or after each requested time; a step taken from one of them is the original run's step, bit for bit. The state files are regenerated, not committed: the hashes below identify them.\n\n| scene | solver | requested (s) | time (s) | step | fluid particles | file | SHA-256 |\n|---|---|---:|---:|---:|---:|---|---|\n",
    );
    for scene in &r.scenes {
        for st in &scene.states {
            let _ = writeln!(
                s,
                "| {} | `{}` | {:.3} | {:.4} | {} | {} | `{}` | `{}` |",
                scene.scene_name,
                scene.solver,
                st.requested_s,
                st.time_s,
                st.step,
                thousands(st.fluid_particles),
                st.file,
                &st.sha256[..16.min(st.sha256.len())]
            );
        }
        if let Some(m) = &scene.message {
            let _ = writeln!(s, "\n{}: {m}\n", scene.scene_name);
        }
    }
    s
}

/// A target as the tables print it.
pub fn target_label(t: &Target) -> String {
    match t.measure {
        AccuracyMeasure::Density => format!("density {:.0e}", t.value),
        AccuracyMeasure::Distance => format!("distance {:.0e} d", t.value),
    }
}

/// A cost by `measure` as the tables print it: the median and, for timed costs, the
/// interval of the median.
fn cost_text(r: &ReachedCost, measure: CostMeasure) -> String {
    let timed = |s: &Option<Spread>| {
        s.as_ref().map_or("-".into(), |s| {
            format!("{:.1} [{:.1}, {:.1}] ms", s.median, s.ci_low, s.ci_high)
        })
    };
    match measure {
        CostMeasure::Wall => timed(&r.wall_ms),
        CostMeasure::Cpu => timed(&r.cpu_ms),
        CostMeasure::Work => r
            .work_units
            .map_or("-".into(), |w| format!("{:.3e} units", w as f64)),
    }
}

/// The share at factor 1 of each solver's performance profile, best first.
fn winners(p: &Profiles) -> Vec<(String, f64, f64)> {
    let mut w: Vec<(String, f64, f64)> = p
        .performance
        .iter()
        .map(|c| (c.solver.clone(), c.share_at(1.0), c.share_at(2.0)))
        .collect();
    w.sort_by(|a, b| b.1.total_cmp(&a.1).then(b.2.total_cmp(&a.2)));
    w
}

/// The answer: per formulation and cost measure, the performance-profile winner at factor
/// 1 and who solves the most problems within a factor 2.
fn answer(r: &PrecisionReport, s: &mut String) {
    s.push_str("## At equal accuracy\n\n");
    let _ = writeln!(
        s,
        "Every solver takes one step from every bank state; a problem is a (state, relaxation, accuracy target) pair, and a solver's cost on it is its median cost over {} trials to the first iteration that reaches the target. The headline cost is {}.\n",
        r.repeats,
        r.headline_cost.label()
    );
    s.push_str("| formulation | cost | problems | best at factor 1 (share of problems) | within 2x of the best |\n|---|---|---:|---|---|\n");
    for p in &r.profiles {
        let w = winners(p);
        let top = w.first().map_or("-".into(), |(n, f1, _)| {
            format!("`{n}` ({:.0}%)", 100.0 * f1)
        });
        let mut within: Vec<&(String, f64, f64)> = w.iter().collect();
        within.sort_by(|a, b| b.2.total_cmp(&a.2));
        let within = within
            .iter()
            .take(3)
            .map(|(n, _, f2)| format!("`{n}` {:.0}%", 100.0 * f2))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            s,
            "| {} | {} | {} | {top} | {within} |",
            p.formulation,
            p.cost.label(),
            p.problems
        );
    }
    s.push('\n');
}

/// The problems: each state, its fixed point's certificate and the contraction.
fn problems(r: &PrecisionReport, s: &mut String) {
    s.push_str("## Problems and their fixed points\n\n");
    s.push_str("A fixed point X* is certified when the plain map's own residual at it, max_j |G(X*)_j - X*_j|, is at most the bound; distances are shown only against a certified X*. The contraction is the plain exact iteration's mean residual ratio over the second half of its curve.\n\n| problem | fluid particles | X* searched with | iterations | residual (d) | certified | contraction |\n|---|---:|---|---:|---:|---|---:|\n");
    for p in &r.problems {
        let (solver, iterations, residual, certified) = match &p.fixed_point {
            Some(f) => (
                format!("`{}`", f.solver),
                f.iterations.to_string(),
                format!("{:.2e}", f.residual_d),
                if f.certified { "yes" } else { "no" }.to_string(),
            ),
            None => (
                "-".into(),
                "-".into(),
                "-".into(),
                "no (search failed)".into(),
            ),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {solver} | {iterations} | {residual} | {certified} | {} |",
            p.id,
            thousands(p.fluid_particles),
            p.contraction.map_or("-".into(), |c| format!("{c:.4}"))
        );
    }
    let of = |relaxation: &str| {
        let all: Vec<_> = r
            .problems
            .iter()
            .filter(|p| p.relaxation == relaxation)
            .collect();
        let yes = all
            .iter()
            .filter(|p| p.fixed_point.as_ref().is_some_and(|f| f.certified))
            .count();
        (yes, all.len())
    };
    let mut relaxations: Vec<&str> = Vec::new();
    for p in &r.problems {
        if !relaxations.contains(&p.relaxation.as_str()) {
            relaxations.push(&p.relaxation);
        }
    }
    for relaxation in relaxations {
        let (yes, all) = of(relaxation);
        let _ = writeln!(
            s,
            "\nRelaxation `{relaxation}`: a certified fixed point on {yes} of {all} problems."
        );
    }
    s.push('\n');
}

/// The groups of solvers that compute the same iterates.
fn groups(r: &PrecisionReport, s: &mut String) {
    s.push_str("## Solver groups\n\nSolvers whose accuracy agrees at every iteration of every problem of a formulation compute the same iterates: within a group only cost differs.\n\n| formulation | group | solvers |\n|---|---:|---|\n");
    for g in &r.groups {
        let names: Vec<String> = g.solvers.iter().map(|n| format!("`{n}`")).collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            g.formulation,
            g.group,
            names.join(", ")
        );
    }
    s.push('\n');
}

/// One equal-accuracy row: the solvers cheapest first, `=` before those tied with the
/// best, the unreached last.
fn row_text(row: &EqualAccuracy, measure: CostMeasure) -> String {
    let reached: Vec<String> = row
        .costs
        .iter()
        .filter(|c| c.iteration.is_some())
        .map(|c| {
            let tie = if c.tied_with_best { "= " } else { "" };
            format!(
                "{tie}`{}` (g{}) {}",
                c.solver,
                c.group,
                cost_text(c, measure)
            )
        })
        .collect();
    let missed: Vec<String> = row
        .costs
        .iter()
        .filter(|c| c.iteration.is_none())
        .map(|c| format!("`{}`", c.solver))
        .collect();
    let missed = match missed.is_empty() {
        true => "-".to_string(),
        false => missed.join(", "),
    };
    format!("{} | {missed}", reached.join("; "))
}

/// The equal-accuracy table.
fn table(r: &PrecisionReport, s: &mut String) {
    s.push_str("## Equal-accuracy table\n\nPer problem and target: every solver that reaches it, cheapest first by the headline cost (median over the trials and the bootstrap 95% interval of the median; `=` marks a cost that cannot be told from the best's), with its group; then the solvers that do not reach it within K_max.\n\n| problem | target | cost to reach it | not reached |\n|---|---|---|---|\n");
    for row in &r.table {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            row.problem,
            target_label(&row.target),
            row_text(row, r.headline_cost)
        );
    }
    s.push('\n');
}

/// The profiles: each solver's share of problems within factors 1, 2, 5 and 10 of the
/// best, and within 10, 100 and 1,000 first iterations.
fn profile_tables(r: &PrecisionReport, s: &mut String) {
    s.push_str("## Performance and data profiles\n\nShare of problems a solver solves within a factor f of the best solver's cost (performance profile), and within a budget of B times the problem's cheapest first iteration (data profile); a problem a solver never reaches counts as failed.\n\n");
    for p in &r.profiles {
        let _ = writeln!(
            s,
            "### {}, {} ({} problems)\n\n| solver | f=1 | f=2 | f=5 | f=10 | B=10 | B=100 | B=1000 |\n|---|---:|---:|---:|---:|---:|---:|---:|",
            p.formulation,
            p.cost.label(),
            p.problems
        );
        for (perf, data) in p.performance.iter().zip(&p.data) {
            let pct = |v: f64| format!("{:.0}%", 100.0 * v);
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {} | {} | {} | {} |",
                perf.solver,
                pct(perf.share_at(1.0)),
                pct(perf.share_at(2.0)),
                pct(perf.share_at(5.0)),
                pct(perf.share_at(10.0)),
                pct(data.share_at(10.0)),
                pct(data.share_at(100.0)),
                pct(data.share_at(1000.0)),
            );
        }
        s.push('\n');
    }
}

/// What the command prints: the answer, the cost measures side by side and the problems
/// (the whole report is in `precision.md`).
pub fn precision_summary(r: &PrecisionReport) -> String {
    let mut s = String::new();
    answer(r, &mut s);
    problems(r, &mut s);
    s.push_str(
        "The equal-accuracy table, the solver groups and the profiles are in precision.md.\n",
    );
    s
}

/// The whole report (Markdown).
pub fn precision_markdown(r: &PrecisionReport) -> String {
    let mut s = format!(
        "Work-precision over the bank `{}`: {} problems, K_max {} per measured step, {} trials each, interleaved. Accuracy is the mean density error of the iterate (a fraction of rho0) and, where the step's fixed point is certified, the RMS distance to it (d); cost is wall time, CPU time of the process and counted work.\n\n",
        r.bank,
        r.problems.len(),
        r.max_iterations,
        r.repeats
    );
    answer(r, &mut s);
    super::precision_groups::disagreements(r, &mut s);
    problems(r, &mut s);
    groups(r, &mut s);
    profile_tables(r, &mut s);
    table(r, &mut s);
    s
}
