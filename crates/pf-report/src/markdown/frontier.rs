//! `frontier.md`: per axis, each solver's largest stable value and where it diverges, with
//! their brackets; the axes where solvers differ by a factor of 2 or more; noisy frontiers.

use std::fmt::Write as _;

use crate::frontier_lines::{Line, axis_lines};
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

/// A repeat's own stable reach, briefly: its safe value without the bracket, else the edge's text.
fn repeat_reach(f: &Frontier, axis: &FrontierAxis) -> String {
    match (f.unstable.kind.as_str(), f.unstable.below) {
        ("found", Some(b)) => format!("{}", Number(b)),
        _ => edge_text(&f.unstable, axis),
    }
}

/// Whether the line's repeats agree, or on what they do not.
fn agreement(line: &Line) -> String {
    let mut notes = Vec::new();
    if line.noisy(|f| &f.unstable) {
        notes.push("stable edge noisy");
    }
    if line.noisy(|f| &f.diverged) {
        notes.push("divergence noisy");
    }
    if line.repeats.iter().any(|f| f.non_monotone) {
        notes.push("non-monotone");
    }
    if notes.is_empty() {
        "yes".to_string()
    } else {
        notes.join(", ")
    }
}

/// The table of one axis: a row per solver and formulation, its edges those that hold in
/// every repeat.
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
        "| solver | formulation | stable in every repeat up to [bracket] | each repeat's | \
         diverges first at [bracket] | repeats agree |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for line in axis_lines(report, axis) {
        let each: Vec<String> = line.repeats.iter().map(|f| repeat_reach(f, axis)).collect();
        let _ = writeln!(
            s,
            "| `{}` | {} | {} | {} | {} | {} |",
            line.solver,
            line.formulation,
            edge_text(&line.first(|f| &f.unstable).unstable, axis),
            each.join("; "),
            edge_text(&line.first(|f| &f.diverged).diverged, axis),
            agreement(&line)
        );
    }
}

/// Per axis and formulation, the solvers' stable reach in every repeat when it differs by 2x
/// or more, with a word where an end of the comparison is noisy.
fn differences(s: &mut String, report: &FrontierReport) {
    let _ = writeln!(
        s,
        "\n## Where the solvers differ by a factor of 2 or more\n\nEach solver's reach is \
         the one that holds in every repeat.\n"
    );
    let mut any = false;
    for axis in &report.axes {
        for formulation in &report.formulations {
            let mut reaches: Vec<(Line, f64)> = axis_lines(report, axis)
                .into_iter()
                .filter(|l| l.formulation == formulation)
                .filter_map(|l| l.reach().map(|r| (l, r)))
                .collect();
            reaches.sort_by(|a, b| a.1.total_cmp(&b.1));
            if axis.hard < axis.easy {
                reaches.reverse();
            }
            let (Some((least, low)), Some((most, high))) = (reaches.first(), reaches.last()) else {
                continue;
            };
            let factor = (high / low).max(low / high);
            if factor < 2.0 {
                continue;
            }
            any = true;
            let noisy: Vec<String> = [least, most]
                .iter()
                .filter(|l| l.any_noisy())
                .map(|l| format!("`{}`", l.solver))
                .collect();
            let noisy = if noisy.is_empty() {
                String::new()
            } else {
                format!("; the repeats disagree for {}", noisy.join(" and "))
            };
            let _ = writeln!(
                s,
                "- **{}, {formulation}**: `{}` stays stable to {}, `{}` only to {} \
                 ({factor:.1}x{noisy}).",
                axis.name,
                most.solver,
                Number(*high),
                least.solver,
                Number(*low)
            );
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
         probed stable before the first one that is not, and the bracket is those two values; \
         a line's edge is the one every repeat passes, its repeats' own beside it.",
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
