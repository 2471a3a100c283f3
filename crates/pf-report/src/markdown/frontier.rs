//! `frontier.md`: per axis, each solver's largest stable value and where it diverges, with
//! their brackets; the axes where solvers differ by a factor of 2 or more; noisy frontiers.

use std::fmt::Write as _;

use pf_schema::{Frontier, FrontierAxis, FrontierEdge, FrontierReport};

/// The safe side of an edge as text: `[below, at]`, `> hard` or `< easy`.
fn edge_text(edge: &FrontierEdge, axis: &FrontierAxis) -> String {
    let v = |x: f64| format!("{}", Number(x));
    match (edge.kind.as_str(), edge.below, edge.at) {
        ("found", Some(b), Some(a)) => format!("{} [{}, {}]", v(b), v(b), v(a)),
        ("beyond_hard_end", _, _) => format!("beyond {}", v(axis.hard)),
        ("at_easy_end", _, _) => format!("not at {}", v(axis.easy)),
        ("failed", _, _) => "failed".to_string(),
        (_, Some(b), Some(a)) => format!("unfinished [{}, {}]", v(b), v(a)),
        _ => "unfinished".to_string(),
    }
}

/// A value with four significant digits, without an exponent where it reads well.
struct Number(f64);

impl std::fmt::Display for Number {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x != 0.0 && (x.abs() < 1e-3 || x.abs() >= 1e5) {
            write!(f, "{x:.3e}")
        } else {
            let digits = (3 - x.abs().log10().floor() as i32).clamp(0, 6) as usize;
            write!(f, "{x:.digits$}")
        }
    }
}

/// Whether two repeats' brackets of an edge are apart (neither contains the other's).
fn apart(a: &FrontierEdge, b: &FrontierEdge) -> bool {
    match (a.kind.as_str(), b.kind.as_str()) {
        ("found", "found") => {
            let range = |e: &FrontierEdge| {
                let (x, y) = (e.below.unwrap_or(f64::NAN), e.at.unwrap_or(f64::NAN));
                (x.min(y), x.max(y))
            };
            let ((a0, a1), (b0, b1)) = (range(a), range(b));
            a1 < b0 || b1 < a0
        }
        (x, y) => x != y,
    }
}

/// The lines of `axis`, `formulation` and `solver`, repeat by repeat.
fn repeats<'a>(
    report: &'a FrontierReport,
    axis: &str,
    formulation: &str,
    solver: &str,
) -> Vec<&'a Frontier> {
    report
        .frontiers
        .iter()
        .filter(|f| f.axis == axis && f.formulation == formulation && f.solver == solver)
        .collect()
}

/// Whether a line's repeats disagree on `edge` by more than its bracket.
fn noisy(lines: &[&Frontier], edge: impl Fn(&Frontier) -> &FrontierEdge) -> bool {
    lines.windows(2).any(|w| apart(edge(w[0]), edge(w[1])))
}

/// The table of one axis: a row per solver and formulation.
fn axis_table(s: &mut String, report: &FrontierReport, axis: &FrontierAxis) {
    let _ = writeln!(
        s,
        "\n## {} ({}, `{}.json`, {} to {})\n",
        axis.name,
        axis.what,
        axis.scene,
        Number(axis.easy),
        Number(axis.hard)
    );
    let _ = writeln!(
        s,
        "| solver | formulation | stable up to [bracket] | diverges [bracket] | repeats agree |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for formulation in &report.formulations {
        for solver in &report.solvers {
            let lines = repeats(report, &axis.name, formulation, solver);
            let Some(first) = lines.first() else { continue };
            let mut agree = Vec::new();
            if noisy(&lines, |f| &f.unstable) {
                agree.push("stable edge noisy");
            }
            if noisy(&lines, |f| &f.diverged) {
                agree.push("divergence noisy");
            }
            if lines.iter().any(|f| f.non_monotone) {
                agree.push("non-monotone");
            }
            let agree = if agree.is_empty() {
                "yes".to_string()
            } else {
                agree.join(", ")
            };
            let _ = writeln!(
                s,
                "| `{solver}` | {formulation} | {} | {} | {agree} |",
                edge_text(&first.unstable, axis),
                edge_text(&first.diverged, axis)
            );
        }
    }
}

/// How far toward the hard end a line stays stable (its safe value; the hard end when beyond).
fn reach(f: &Frontier, axis: &FrontierAxis) -> Option<f64> {
    match f.unstable.kind.as_str() {
        "found" => f.unstable.below,
        "beyond_hard_end" => Some(axis.hard),
        _ => None,
    }
}

/// Per axis and formulation, the solvers' stable reach when it differs by 2x or more.
fn differences(s: &mut String, report: &FrontierReport) {
    let _ = writeln!(
        s,
        "\n## Where the solvers differ by a factor of 2 or more\n"
    );
    let mut any = false;
    for axis in &report.axes {
        let toward_hard = axis.hard > axis.easy;
        for formulation in &report.formulations {
            let mut reaches: Vec<(&str, f64)> = report
                .frontiers
                .iter()
                .filter(|f| f.axis == axis.name && &f.formulation == formulation && f.repeat == 0)
                .filter_map(|f| reach(f, axis).map(|r| (f.solver.as_str(), r)))
                .collect();
            reaches.sort_by(|a, b| a.1.total_cmp(&b.1));
            if !toward_hard {
                reaches.reverse();
            }
            let (Some(least), Some(most)) = (reaches.first(), reaches.last()) else {
                continue;
            };
            let factor = (most.1 / least.1).max(least.1 / most.1);
            if factor >= 2.0 {
                any = true;
                let _ = writeln!(
                    s,
                    "- **{}, {formulation}**: `{}` stays stable to {}, `{}` only to {} ({factor:.1}x).",
                    axis.name,
                    most.0,
                    Number(most.1),
                    least.0,
                    Number(least.1)
                );
            }
        }
    }
    if !any {
        let _ = writeln!(
            s,
            "None: on every axis the solvers' stable reach is within a factor of 2."
        );
    }
}

/// The whole `frontier.md`.
pub fn frontier_markdown(report: &FrontierReport) -> String {
    let m = &report.metadata;
    let b = &report.bounds;
    let repeats = report
        .frontiers
        .iter()
        .map(|f| f.repeat + 1)
        .max()
        .unwrap_or(0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Stability frontiers\n\nSuite `{}`; each probe {} s of simulated time; brackets at most \
         {:.0}% of their value; {repeats} searches per line (the scene's start, then starts \
         jittered by up to {} d); {} threads on \"{}\"; commit {}; {}.\n\nA probe is `stable` \
         with no NaN, no escaped particle, a mean density error over its second half of at most \
         {:.2}% and `K_max` hit in at most {:.0}% of its steps (left out on the `max_iterations` \
         axis); `diverged` with NaN, the safeguard's give-up or a speed above {} times the \
         scene's characteristic speed; `degraded` otherwise. \"stable up to\" is the last value \
         probed stable before the first one that is not, and the bracket is those two values.",
        report.suite,
        report.duration_s,
        100.0 * report.width,
        report.jitter_d,
        m.threads,
        m.cpu,
        m.commit,
        m.date,
        100.0 * b.max_density_error,
        100.0 * b.max_kmax_share,
        b.blow_up_factor
    );
    differences(&mut s, report);
    for axis in &report.axes {
        axis_table(&mut s, report, axis);
    }
    s
}
