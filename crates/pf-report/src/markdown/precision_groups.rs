//! Where the three cost measures rank two solver groups differently: per pair of groups,
//! the geometric mean over the problems both reach of the ratio of their cheapest
//! members' costs, by wall time, CPU time and counted work.

use std::fmt::Write as _;

use pf_schema::{CostMeasure, EqualAccuracy, PrecisionReport};

/// The cheapest cost of `group`'s solvers in `row` by `measure`.
fn group_best(row: &EqualAccuracy, group: usize, measure: CostMeasure) -> Option<f64> {
    row.costs
        .iter()
        .filter(|c| c.group == group)
        .filter_map(|c| c.median_cost(measure))
        .min_by(f64::total_cmp)
}

/// The geometric mean of `a / b` over `rows` that both groups reach, and their count.
fn mean_ratio(rows: &[&EqualAccuracy], a: usize, b: usize, m: CostMeasure) -> Option<(f64, usize)> {
    let logs: Vec<f64> = rows
        .iter()
        .filter_map(|r| Some((group_best(r, a, m)? / group_best(r, b, m)?).ln()))
        .filter(|v| v.is_finite())
        .collect();
    (!logs.is_empty()).then(|| {
        (
            (logs.iter().sum::<f64>() / logs.len() as f64).exp(),
            logs.len(),
        )
    })
}

/// The table of group pairs (Markdown), under its heading.
pub(crate) fn disagreements(r: &PrecisionReport, s: &mut String) {
    s.push_str("## Cost measures side by side\n\nFor each pair of solver groups: the geometric mean, over the problems both reach, of the cost of group A's cheapest solver over group B's (below 1: A is cheaper). A row whose ratios lie on both sides of 1 is ranked differently by different costs.\n\n| formulation | A | B | problems | wall | CPU | work | same order |\n|---|---:|---:|---:|---:|---:|---:|---|\n");
    let mut formulations: Vec<&str> = r.groups.iter().map(|g| g.formulation.as_str()).collect();
    formulations.dedup();
    for f in formulations {
        let rows: Vec<&EqualAccuracy> = r
            .table
            .iter()
            .filter(|row| {
                r.problems
                    .iter()
                    .any(|p| p.id == row.problem && p.formulation == f)
            })
            .collect();
        let ids: Vec<usize> = r
            .groups
            .iter()
            .filter(|g| g.formulation == f)
            .map(|g| g.group)
            .collect();
        for (i, &a) in ids.iter().enumerate() {
            for &b in &ids[i + 1..] {
                let ratios: Vec<Option<(f64, usize)>> = CostMeasure::ALL
                    .iter()
                    .map(|&m| mean_ratio(&rows, a, b, m))
                    .collect();
                let Some(count) = ratios.iter().flatten().map(|(_, n)| *n).max() else {
                    continue;
                };
                let below: Vec<bool> = ratios.iter().flatten().map(|(q, _)| *q < 1.0).collect();
                let same = below.iter().all(|&x| x == below[0]);
                let cell =
                    |q: &Option<(f64, usize)>| q.map_or("-".into(), |(q, _)| format!("{q:.2}"));
                let _ = writeln!(
                    s,
                    "| {f} | {a} | {b} | {count} | {} | {} | {} | {} |",
                    cell(&ratios[0]),
                    cell(&ratios[1]),
                    cell(&ratios[2]),
                    if same { "yes" } else { "**no**" }
                );
            }
        }
    }
    s.push('\n');
}
